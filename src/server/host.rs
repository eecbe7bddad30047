//! DNS rebinding: a server without a write token answers only requests addressed to a
//! loopback name.
//!
//! Such a server listens on loopback only, and anything on the machine may write to it.
//! So may a web page in a browser on the machine, through DNS rebinding: its name
//! (`attacker.example`) is made to resolve to 127.0.0.1 after the page has loaded, and the
//! page's requests then reach the server as same-origin requests, with `Host:
//! attacker.example`. A browser always sends the name it resolved, so refusing every `Host`
//! that is not `localhost`, a loopback IPv4 address or `[::1]` (with or without a port)
//! refuses those requests and no other. With a token, writes need the token, which the page
//! does not have, and the server may sit behind a proxy or a DNS name: no restriction.

use std::net::{Ipv4Addr, Ipv6Addr};

use axum::extract::{Request, State};
use axum::http::header;
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};

use super::{ApiError, AppState};

/// Middleware: 400 for a request with more than one `Host` (RFC 9112 §3.2: which would the
/// server believe?), on every server; and, on a server without a token, 421 for a request
/// addressed to a name that is not a loopback name.
///
/// The name a request is addressed to is the authority of an absolute-form target
/// (`POST http://evil.example/v1/learners`) when it has one, whatever its `Host` says: RFC
/// 9112 §3.2.2 has a server ignore `Host` then, and a proxy forwards by the target, so
/// checking `Host` alone would let such a request past.
pub(super) async fn loopback_names_only(State(state): State<AppState>, request: Request, next: Next) -> Response {
    let mut hosts = request.headers().get_all(header::HOST).iter();
    if let (Some(_), Some(_)) = (hosts.next(), hosts.next()) {
        return ApiError::bad_request(
            "bad_host",
            "the request has more than one Host header; HTTP/1.1 allows exactly one (RFC 9112, section 3.2)",
        )
        .into_response();
    }
    if state.token().is_some() {
        return next.run(request).await;
    }
    let host = match request.uri().authority() {
        Some(authority) => Some(authority.as_str()),
        None => request.headers().get(header::HOST).and_then(|value| value.to_str().ok()),
    };
    if host.is_some_and(is_loopback_name) {
        return next.run(request).await;
    }
    let shown = host.map_or_else(|| "none".to_owned(), |h| format!("{h:?}"));
    ApiError::MisdirectedRequest(format!(
        "this server has no write token, so it answers only requests addressed to a loopback name \
         (localhost, 127.0.0.1, [::1], with or without the port); this one is addressed to {shown}"
    ))
    .into_response()
}

/// Whether `host` (a `Host` header: a name or address, then `:port` or nothing) names this
/// machine's loopback interface.
fn is_loopback_name(host: &str) -> bool {
    let (name, port) = if host.starts_with('[') {
        match host.find(']') {
            Some(end) => (&host[..=end], &host[end + 1..]),
            None => return false,
        }
    } else {
        match host.rfind(':') {
            Some(colon) => (&host[..colon], &host[colon..]),
            None => (host, ""),
        }
    };
    let port_ok = port.is_empty()
        || port.strip_prefix(':').is_some_and(|p| (1..=5).contains(&p.len()) && p.bytes().all(|b| b.is_ascii_digit()));
    let loopback = match name.strip_prefix('[').and_then(|n| n.strip_suffix(']')) {
        Some(v6) => v6.parse::<Ipv6Addr>().is_ok_and(|a| a.is_loopback()),
        None => {
            let name = name.strip_suffix('.').unwrap_or(name);
            name.eq_ignore_ascii_case("localhost") || name.parse::<Ipv4Addr>().is_ok_and(|a| a.is_loopback())
        }
    };
    port_ok && loopback
}

#[cfg(test)]
mod tests {
    use super::is_loopback_name;

    #[test]
    fn loopback_names_with_or_without_a_port_and_nothing_else() {
        for host in [
            "localhost",
            "LOCALHOST:8080",
            "localhost.",
            "127.0.0.1",
            "127.0.0.1:80",
            "127.1.2.3:9",
            "[::1]",
            "[::1]:8080",
            "[0:0:0:0:0:0:0:1]:1",
        ] {
            assert!(is_loopback_name(host), "{host}");
        }
        for host in [
            "",
            ":8080",
            "attacker.example",
            "attacker.example:8080",
            "localhost.attacker.example",
            "127.0.0.1.attacker.example",
            "localhost:http",
            "localhost:",
            "localhost:8080:80",
            "[::1",
            "[::2]:80",
            "[::1]x",
            "0.0.0.0",
            "2130706433",
            "::1",
        ] {
            assert!(!is_loopback_name(host), "{host}");
        }
    }
}
