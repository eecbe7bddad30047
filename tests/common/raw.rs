//! HTTP/1.1 by hand over one TCP connection, for what a client library hides: keep-alive,
//! `Connection: close`, a `Host` header of our choosing, a request head sent a byte at a
//! time. Blocking (std) I/O with a read timeout on every call, so a test never hangs; call it
//! from `spawn_blocking` when the server runs in the same process.

use std::io::{ErrorKind, Read, Write};
use std::net::TcpStream;
use std::time::{Duration, Instant};

/// One response as read off the wire.
pub struct Response {
    /// The status code.
    pub status: u16,
    /// The headers, names lower-cased, in order.
    pub headers: Vec<(String, String)>,
    /// The body (by `Content-Length`; the server sends no chunked responses to these requests).
    pub body: Vec<u8>,
}

impl std::fmt::Debug for Response {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Response")
            .field("status", &self.status)
            .field("headers", &self.headers)
            .field("body", &String::from_utf8_lossy(&self.body))
            .finish()
    }
}

impl Response {
    /// The first value of a header.
    pub fn header(&self, name: &str) -> Option<&str> {
        self.headers.iter().find(|(n, _)| n == name).map(|(_, v)| v.as_str())
    }

    /// The body as JSON (Null if it is not).
    pub fn json(&self) -> serde_json::Value {
        serde_json::from_slice(&self.body).unwrap_or(serde_json::Value::Null)
    }

    /// Whether the server said it closes the connection after this response.
    pub fn says_close(&self) -> bool {
        self.header("connection").is_some_and(|v| v.eq_ignore_ascii_case("close"))
    }
}

/// What reading from the connection found.
#[derive(Debug, PartialEq, Eq)]
pub enum Got {
    /// Bytes arrived.
    Data,
    /// The server closed the connection (EOF or reset).
    Closed,
    /// Nothing within the read timeout.
    Silent,
}

/// One client connection.
pub struct Connection {
    stream: TcpStream,
    buffer: Vec<u8>,
}

impl Connection {
    /// Connects to `addr` (`127.0.0.1:PORT`).
    pub fn open(addr: &str) -> Self {
        let stream = TcpStream::connect(addr).expect("connects");
        stream.set_nodelay(true).expect("nodelay");
        Self { stream, buffer: Vec::new() }
    }

    /// Sends bytes; false if the server has closed the connection.
    pub fn send(&mut self, bytes: &[u8]) -> bool {
        self.stream.write_all(bytes).and_then(|()| self.stream.flush()).is_ok()
    }

    /// Reads once, waiting at most `limit`.
    fn read_some(&mut self, limit: Duration) -> Got {
        self.stream.set_read_timeout(Some(limit)).expect("read timeout");
        let mut chunk = [0u8; 8192];
        match self.stream.read(&mut chunk) {
            Ok(0) => Got::Closed,
            Ok(n) => {
                self.buffer.extend_from_slice(&chunk[..n]);
                Got::Data
            }
            Err(e) if matches!(e.kind(), ErrorKind::WouldBlock | ErrorKind::TimedOut) => Got::Silent,
            Err(_) => Got::Closed,
        }
    }

    /// Reads one response, waiting at most `limit` in all; None if the connection closed or
    /// went silent first.
    pub fn response(&mut self, limit: Duration) -> Option<Response> {
        let deadline = Instant::now() + limit;
        loop {
            if let Some(response) = self.parse() {
                return Some(response);
            }
            let left = deadline.saturating_duration_since(Instant::now());
            if left.is_zero() || self.read_some(left) != Got::Data {
                return None;
            }
        }
    }

    /// Waits at most `limit` for the server to close the connection, reading (and keeping)
    /// whatever it sends first; true if it closed.
    pub fn closed_within(&mut self, limit: Duration) -> bool {
        let deadline = Instant::now() + limit;
        loop {
            let left = deadline.saturating_duration_since(Instant::now());
            if left.is_zero() {
                return false;
            }
            match self.read_some(left) {
                Got::Closed => return true,
                Got::Data => {}
                Got::Silent => return false,
            }
        }
    }

    /// Whether the server has closed the connection, looking for at most 50 ms.
    pub fn is_closed(&mut self) -> bool {
        self.read_some(Duration::from_millis(50)) == Got::Closed
    }

    /// One request: `head` without its final blank line, then `body`; waits for the response.
    pub fn request(&mut self, head: &str, body: &str) -> Option<Response> {
        let text = format!("{head}\r\nContent-Length: {}\r\n\r\n{body}", body.len());
        if !self.send(text.as_bytes()) {
            return None;
        }
        self.response(Duration::from_secs(30))
    }

    /// Parses a whole response off the front of the buffer, if one is there.
    fn parse(&mut self) -> Option<Response> {
        let end = self.buffer.windows(4).position(|w| w == b"\r\n\r\n")?;
        let head = String::from_utf8_lossy(&self.buffer[..end]).into_owned();
        let mut lines = head.split("\r\n");
        let status = lines.next()?.split_whitespace().nth(1)?.parse().ok()?;
        let headers: Vec<(String, String)> = lines
            .filter_map(|l| l.split_once(':'))
            .map(|(n, v)| (n.trim().to_ascii_lowercase(), v.trim().to_owned()))
            .collect();
        let length: usize =
            headers.iter().find(|(n, _)| n == "content-length").and_then(|(_, v)| v.parse().ok()).unwrap_or(0);
        if self.buffer.len() < end + 4 + length {
            return None;
        }
        let body = self.buffer[end + 4..end + 4 + length].to_vec();
        self.buffer.drain(..end + 4 + length);
        Some(Response { status, headers, body })
    }
}
