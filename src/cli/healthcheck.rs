//! `imitate healthcheck`: asks a running server on this host whether it is healthy, for a
//! container's `HEALTHCHECK` (the image has no curl): one `GET /healthz` over loopback,
//! exit status 0 when it answers 200 with `"status": "ok"`, 1 otherwise.
//!
//! Blocking std sockets rather than an async client: one request, one connection, and the
//! process ends; a runtime and an HTTP client crate would only add to the image's binary.
//! The answer is parsed by `httparse` (already in the tree through hyper), the body by
//! serde_json.

use std::io::{ErrorKind, Read, Write};
use std::net::{IpAddr, Ipv4Addr, Ipv6Addr, SocketAddr, TcpStream};
use std::time::{Duration, Instant};

use clap::Args;

use super::CliError;

/// The route `imitate serve` answers health on (src/server/routes.rs).
const HEALTH_PATH: &str = "/healthz";

/// More than any health answer: a server that sends more is not ours.
const MAX_ANSWER_BYTES: usize = 64 * 1024;

#[derive(Debug, Args)]
pub struct HealthcheckArgs {
    /// The address the server listens on, as given to `serve --bind` (the same environment
    /// variable, so a container's `IMITATE_BIND` serves both); an unspecified address
    /// (0.0.0.0 or [::]) is asked on loopback.
    #[arg(long, env = "IMITATE_BIND", default_value = "127.0.0.1:8080")]
    addr: SocketAddr,
    /// Seconds the whole check may take (connect, send, answer).
    #[arg(long, default_value_t = 5.0)]
    timeout: f64,
}

pub fn run(args: &HealthcheckArgs) -> Result<(), CliError> {
    if !(args.timeout.is_finite() && (0.05..=3600.0).contains(&args.timeout)) {
        return Err(format!("--timeout must be a number of seconds from 0.05 to 3600, not {}", args.timeout).into());
    }
    let addr = loopback_if_unspecified(args.addr);
    let timeout = Duration::from_secs_f64(args.timeout);
    let answer = get(addr, timeout)?;
    let url = format!("http://{addr}{HEALTH_PATH}");
    let (status, body) = parse(&answer).map_err(|why| format!("{url}: {why}"))?;
    let shown = String::from_utf8_lossy(body);
    if status != 200 {
        return Err(format!("{url} answered {status}: {}", shown.trim()).into());
    }
    let healthy = serde_json::from_slice::<serde_json::Value>(body)
        .ok()
        .is_some_and(|value| value.get("status").and_then(serde_json::Value::as_str) == Some("ok"));
    if !healthy {
        return Err(format!("{url} answered 200 without \"status\": \"ok\": {}", shown.trim()).into());
    }
    // Docker keeps the check's output beside its status (`docker inspect`): say what answered.
    say!("healthy: {url} {}", shown.trim());
    Ok(())
}

/// The server cannot be asked on 0.0.0.0 or [::] (those mean "every address" to `bind`):
/// ask it on the loopback address of the same family and port.
fn loopback_if_unspecified(addr: SocketAddr) -> SocketAddr {
    match addr.ip() {
        IpAddr::V4(ip) if ip.is_unspecified() => SocketAddr::new(IpAddr::V4(Ipv4Addr::LOCALHOST), addr.port()),
        IpAddr::V6(ip) if ip.is_unspecified() => SocketAddr::new(IpAddr::V6(Ipv6Addr::LOCALHOST), addr.port()),
        _ => addr,
    }
}

/// Sends the request and reads the answer until the server closes the connection (the
/// request asks it to), all within `timeout`.
fn get(addr: SocketAddr, timeout: Duration) -> Result<Vec<u8>, CliError> {
    let deadline = Instant::now() + timeout;
    let mut stream =
        TcpStream::connect_timeout(&addr, timeout).map_err(|e| format!("cannot connect to {addr}: {e}"))?;
    let late = || format!("{addr} did not answer {HEALTH_PATH} within {} s", timeout.as_secs_f64());
    let remaining = || deadline.checked_duration_since(Instant::now()).filter(|d| !d.is_zero());
    stream.set_write_timeout(Some(remaining().ok_or_else(late)?))?;
    // `Host` is the loopback address itself: a server without a token refuses other hosts.
    let request = format!(
        "GET {HEALTH_PATH} HTTP/1.1\r\nHost: {addr}\r\nUser-Agent: imitate-healthcheck\r\nConnection: close\r\n\r\n"
    );
    stream.write_all(request.as_bytes()).map_err(|e| format!("cannot send to {addr}: {e}"))?;
    let mut answer = Vec::new();
    let mut buffer = [0u8; 4096];
    loop {
        // A read timeout alone would let a server that trickles bytes hold the check forever.
        stream.set_read_timeout(Some(remaining().ok_or_else(late)?))?;
        match stream.read(&mut buffer) {
            Ok(0) => return Ok(answer),
            Ok(n) => {
                answer.extend_from_slice(&buffer[..n]);
                if answer.len() > MAX_ANSWER_BYTES {
                    return Err(format!("{addr} answered more than {MAX_ANSWER_BYTES} bytes").into());
                }
                // The answer may be complete before the server closes: stop when it is.
                if matches!(parse(&answer), Ok((_, body)) if complete(&answer, body)) {
                    return Ok(answer);
                }
            }
            Err(e) if e.kind() == ErrorKind::Interrupted => {}
            Err(e) if matches!(e.kind(), ErrorKind::WouldBlock | ErrorKind::TimedOut) => return Err(late().into()),
            Err(e) => return Err(format!("reading the answer of {addr}: {e}").into()),
        }
    }
}

/// Whether the body holds everything its `Content-Length` announced.
fn complete(answer: &[u8], body: &[u8]) -> bool {
    let mut headers = [httparse::EMPTY_HEADER; 32];
    let mut response = httparse::Response::new(&mut headers);
    if !matches!(response.parse(answer), Ok(httparse::Status::Complete(_))) {
        return false;
    }
    content_length(response.headers).is_some_and(|length| body.len() >= length)
}

fn content_length(headers: &[httparse::Header<'_>]) -> Option<usize> {
    headers
        .iter()
        .find(|h| h.name.eq_ignore_ascii_case("content-length"))
        .and_then(|h| std::str::from_utf8(h.value).ok())
        .and_then(|v| v.trim().parse().ok())
}

/// The status and the body (cut at its `Content-Length`, when it has one) of an answer.
fn parse(answer: &[u8]) -> Result<(u16, &[u8]), String> {
    let mut headers = [httparse::EMPTY_HEADER; 32];
    let mut response = httparse::Response::new(&mut headers);
    match response.parse(answer) {
        Ok(httparse::Status::Complete(head)) => {
            let status = response.code.ok_or("an answer without a status")?;
            if response.headers.iter().any(|h| h.name.eq_ignore_ascii_case("transfer-encoding")) {
                // The health answer is a small JSON object with a length; anything else is
                // not the server this check is for.
                return Err(format!("answered {status} with a Transfer-Encoding, not a plain body"));
            }
            let body = &answer[head..];
            let body = match content_length(response.headers) {
                Some(length) => body.get(..length).unwrap_or(body),
                None => body,
            };
            Ok((status, body))
        }
        Ok(httparse::Status::Partial) if answer.is_empty() => Err("closed the connection without an answer".into()),
        Ok(httparse::Status::Partial) => Err("closed the connection in the middle of its answer".into()),
        Err(e) => Err(format!("not an HTTP answer ({e})")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_unspecified_address_is_asked_on_loopback_of_its_family() {
        let v4: SocketAddr = "0.0.0.0:8080".parse().expect("address");
        let v6: SocketAddr = "[::]:9000".parse().expect("address");
        let given: SocketAddr = "10.1.2.3:7000".parse().expect("address");
        assert_eq!(loopback_if_unspecified(v4).to_string(), "127.0.0.1:8080");
        assert_eq!(loopback_if_unspecified(v6).to_string(), "[::1]:9000");
        assert_eq!(loopback_if_unspecified(given), given);
    }

    #[test]
    fn answers_are_cut_at_their_length_and_refused_when_not_http() {
        let answer = b"HTTP/1.1 200 OK\r\nContent-Length: 15\r\n\r\n{\"status\":\"ok\"}trailing";
        let (status, body) = parse(answer).expect("parsed");
        assert_eq!((status, body), (200, &b"{\"status\":\"ok\"}"[..]));
        assert!(complete(answer, body));
        let short = b"HTTP/1.1 200 OK\r\nContent-Length: 15\r\n\r\n{\"sta";
        let (_, body) = parse(short).expect("a head");
        assert!(!complete(short, body));
        assert!(parse(b"").is_err());
        assert!(parse(b"HTTP/1.1 200 OK\r\nContent-").is_err());
        assert!(parse(b"SSH-2.0-OpenSSH_9.2\r\n").is_err());
        assert!(parse(b"HTTP/1.1 200 OK\r\nTransfer-Encoding: chunked\r\n\r\n0\r\n\r\n").is_err());
    }
}
