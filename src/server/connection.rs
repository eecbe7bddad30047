//! Accepting and serving connections (HTTP/1.1), with the timeouts `axum::serve` lacks.
//!
//! hyper serves each connection; around it, each connection's task watches what the
//! connection is doing ([`Activity`]) and closes it when
//!
//! * a request head has been arriving for longer than the header-read timeout, counted from
//!   its first byte (a client that sends its headers a byte a second is dropped); or
//! * no request has been in flight for the idle timeout (a keep-alive connection waiting for
//!   a next request that does not come).
//!
//! A request is in flight from its complete head until its response has been written; the
//! timeouts never cut one (the request itself is bounded by
//! [`super::REQUEST_TIMEOUT`]). hyper's own `header_read_timeout` is not used: its clock runs
//! from the end of the previous response, so it would also be the idle timeout.
//!
//! At shutdown the listener is closed, every connection with no request in flight and no
//! response left to send is closed at once (the server owes it nothing: an idle keep-alive
//! connection, one that never sent a byte, one in the middle of a request head), and the
//! others finish their request and close, within the caller's drain limit.

use std::convert::Infallible;
use std::io;
use std::pin::{Pin, pin};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::task::{Context, Poll};
use std::time::Duration;

use axum::Router;
use axum::body::{Body, Bytes, HttpBody};
use axum::extract::Request;
use axum::response::Response;
use http_body::{Frame, SizeHint};
use hyper::body::Incoming;
use hyper_util::rt::TokioIo;
use tokio::io::{AsyncRead, AsyncWrite, ReadBuf};
use tokio::net::{TcpListener, TcpStream};
use tokio::sync::{Notify, watch};
use tokio::time::Instant;
use tower_service::Service;

/// How long a connection may take over what.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Timeouts {
    /// From the first byte of a request head to its end.
    pub header_read: Duration,
    /// With no request in flight.
    pub idle: Duration,
}

/// Serves `router` on `listener` until `shutdown` completes, then closes the idle
/// connections and waits for the others to finish their requests.
pub(super) async fn serve(
    listener: TcpListener,
    router: Router,
    timeouts: Timeouts,
    shutdown: impl Future<Output = ()>,
) -> io::Result<()> {
    let (stop, stopped) = watch::channel(false);
    // Every connection task holds a receiver; `closed()` completes when the last is gone.
    let (all_closed, connection_open) = watch::channel(());
    let mut shutdown = pin!(shutdown);
    loop {
        tokio::select! {
            () = &mut shutdown => break,
            accepted = listener.accept() => match accepted {
                Ok((stream, _)) => {
                    let connection = serve_connection(stream, router.clone(), timeouts, stopped.clone());
                    let open = connection_open.clone();
                    tokio::spawn(async move {
                        connection.await;
                        drop(open);
                    });
                }
                Err(error) => accept_failed(error).await,
            },
        }
    }
    drop(listener);
    let _ = stop.send(true);
    drop(connection_open);
    all_closed.closed().await;
    Ok(())
}

/// An error of `accept`: a connection the peer reset before it was accepted is nothing; for
/// anything else (out of file descriptors, most likely) wait a moment rather than spin.
async fn accept_failed(error: io::Error) {
    use io::ErrorKind::{ConnectionAborted, ConnectionRefused, ConnectionReset};
    if matches!(error.kind(), ConnectionAborted | ConnectionRefused | ConnectionReset) {
        return;
    }
    tracing::error!(%error, "cannot accept a connection; retrying in 1 s");
    tokio::time::sleep(Duration::from_secs(1)).await;
}

/// Why a connection was closed by its watcher.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Expired {
    /// A request head took too long.
    HeaderRead,
    /// No request for too long.
    Idle,
}

async fn serve_connection(stream: TcpStream, router: Router, timeouts: Timeouts, mut stopped: watch::Receiver<bool>) {
    let activity = Arc::new(Activity::new());
    let io = TokioIo::new(Watched::new(stream, Arc::clone(&activity)));
    let service = {
        let activity = Arc::clone(&activity);
        hyper::service::service_fn(move |request: Request<Incoming>| {
            let in_flight = activity.begin();
            let mut router = router.clone();
            async move {
                let response: Response = router.call(request.map(Body::new)).await?;
                Ok::<_, Infallible>(response.map(|body| Body::new(UntilWritten { body, in_flight: Some(in_flight) })))
            }
        })
    };
    let connection = hyper::server::conn::http1::Builder::new()
        // Ours, from the first byte of a head (see the module docs), not hyper's.
        .header_read_timeout(None)
        .serve_connection(io, service);
    let mut connection = pin!(connection);
    let mut draining = false;
    loop {
        let deadline = activity.deadline(timeouts);
        tokio::select! {
            served = connection.as_mut() => {
                if let Err(error) = served {
                    tracing::debug!(%error, "connection ended with an error");
                }
                return;
            }
            () = sleep_until(deadline) => {
                if let Some(expired) = activity.expired(timeouts) {
                    tracing::debug!(?expired, "closing the connection");
                    return;
                }
            }
            () = activity.changed.notified() => {}
            _ = stopped.wait_for(|stop| *stop), if !draining => {
                draining = true;
                if activity.owes_nothing() {
                    return;
                }
                // Finish the request in flight (or the response still being sent), then close.
                connection.as_mut().graceful_shutdown();
            }
        }
    }
}

async fn sleep_until(deadline: Option<Instant>) {
    match deadline {
        Some(deadline) => tokio::time::sleep_until(deadline).await,
        None => std::future::pending().await,
    }
}

/// No head being read: the value of [`Activity::head_since`] between requests.
const NO_HEAD: u64 = u64::MAX;

/// What one connection is doing, shared by its socket, its requests and its watcher. Times
/// are milliseconds since `epoch`.
struct Activity {
    epoch: Instant,
    /// Requests whose head has arrived and whose response is not yet written.
    in_flight: AtomicUsize,
    /// When the connection last had no request in flight: accepted, or a response written.
    idle_since: AtomicU64,
    /// When the first byte of the next request head arrived, or [`NO_HEAD`].
    head_since: AtomicU64,
    /// Whether the socket refused the last write (hyper still holds bytes to send).
    write_pending: AtomicBool,
    /// Wakes the watcher when a deadline moves.
    changed: Notify,
}

impl Activity {
    fn new() -> Self {
        Self {
            epoch: Instant::now(),
            in_flight: AtomicUsize::new(0),
            idle_since: AtomicU64::new(0),
            head_since: AtomicU64::new(NO_HEAD),
            write_pending: AtomicBool::new(false),
            changed: Notify::new(),
        }
    }

    fn now(&self) -> u64 {
        self.epoch.elapsed().as_millis() as u64
    }

    fn in_flight(&self) -> usize {
        self.in_flight.load(Ordering::Acquire)
    }

    /// `n` bytes arrived: with no request in flight, they start a request head.
    fn read(&self, n: usize) {
        if n > 0 && self.in_flight() == 0 && self.head_since.load(Ordering::Acquire) == NO_HEAD {
            self.head_since.store(self.now(), Ordering::Release);
            self.changed.notify_one();
        }
    }

    /// A write to the socket was accepted, or refused for now (`pending`).
    fn wrote(&self, pending: bool) {
        if self.write_pending.swap(pending, Ordering::AcqRel) && !pending {
            self.changed.notify_one();
        }
    }

    /// Whether closing the connection now loses nothing the server owes its client: no
    /// request in flight and nothing left to send.
    fn owes_nothing(&self) -> bool {
        self.in_flight() == 0 && !self.write_pending.load(Ordering::Acquire)
    }

    /// A request's head has arrived: it is in flight until the guard is dropped.
    fn begin(self: &Arc<Self>) -> InFlight {
        self.in_flight.fetch_add(1, Ordering::AcqRel);
        self.head_since.store(NO_HEAD, Ordering::Release);
        InFlight(Arc::clone(self))
    }

    /// When the connection times out if nothing happens meanwhile; None while a request
    /// is in flight.
    fn deadline(&self, timeouts: Timeouts) -> Option<Instant> {
        if self.in_flight() > 0 {
            return None;
        }
        let (since, limit) = match self.head_since.load(Ordering::Acquire) {
            NO_HEAD => (self.idle_since.load(Ordering::Acquire), timeouts.idle),
            head => (head, timeouts.header_read),
        };
        Some(self.epoch + Duration::from_millis(since) + limit)
    }

    /// Whether a deadline has passed, and which.
    fn expired(&self, timeouts: Timeouts) -> Option<Expired> {
        let deadline = self.deadline(timeouts)?;
        if Instant::now() < deadline {
            return None;
        }
        Some(if self.head_since.load(Ordering::Acquire) == NO_HEAD { Expired::Idle } else { Expired::HeaderRead })
    }
}

/// A request in flight; dropped when its response has been written (or abandoned).
struct InFlight(Arc<Activity>);

impl Drop for InFlight {
    fn drop(&mut self) {
        let activity = &self.0;
        if activity.in_flight.fetch_sub(1, Ordering::AcqRel) == 1 {
            activity.idle_since.store(activity.now(), Ordering::Release);
            activity.head_since.store(NO_HEAD, Ordering::Release);
            activity.changed.notify_one();
        }
    }
}

/// A response body that holds its request in flight until it has been written: hyper drops
/// it after its last frame.
struct UntilWritten {
    body: Body,
    in_flight: Option<InFlight>,
}

impl HttpBody for UntilWritten {
    type Data = Bytes;
    type Error = axum::Error;

    fn poll_frame(mut self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<Option<Result<Frame<Bytes>, axum::Error>>> {
        let polled = Pin::new(&mut self.body).poll_frame(cx);
        if let Poll::Ready(None) = polled {
            self.in_flight = None;
        }
        polled
    }

    fn is_end_stream(&self) -> bool {
        self.body.is_end_stream()
    }

    fn size_hint(&self) -> SizeHint {
        self.body.size_hint()
    }
}

/// The socket, telling [`Activity`] when bytes arrive, and giving hyper's own error
/// responses the API's JSON body.
///
/// hyper answers a request head it cannot parse itself, before any service sees it: 400 (a
/// malformed request line or header, two `Content-Length`s, a negative one, `HTTP/3.0`), 414
/// (the target is too long), 431 (the head is too large), each with an empty body, and then
/// closes the connection. It has no hook to shape that answer, so it is recognised where it
/// is written: a response head alone, with `content-length: 0` and one of those statuses,
/// written while no request is in flight (every response of the router is written with its
/// request in flight, and every error of the router has a body). It is replaced by the same
/// status with the documented `{"error": {"code", "message"}}` body.
struct Watched {
    stream: TcpStream,
    activity: Arc<Activity>,
    /// The replacement of hyper's error response and how much of it has been sent.
    rewritten: Option<(Vec<u8>, usize)>,
}

impl Watched {
    fn new(stream: TcpStream, activity: Arc<Activity>) -> Self {
        Self { stream, activity, rewritten: None }
    }

    /// Sends what is left of a replacement response, if any.
    fn poll_rewritten(&mut self, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        if self.rewritten.is_none() {
            return Poll::Ready(Ok(()));
        }
        while let Some((bytes, sent)) = &mut self.rewritten {
            if *sent == bytes.len() {
                self.rewritten = None;
                break;
            }
            match Pin::new(&mut self.stream).poll_write(cx, &bytes[*sent..]) {
                Poll::Ready(Ok(0)) => return Poll::Ready(Err(io::ErrorKind::WriteZero.into())),
                Poll::Ready(Ok(n)) => *sent += n,
                Poll::Ready(Err(error)) => return Poll::Ready(Err(error)),
                Poll::Pending => {
                    self.activity.wrote(true);
                    return Poll::Pending;
                }
            }
        }
        self.activity.wrote(false);
        Poll::Ready(Ok(()))
    }

    /// If `data` is hyper's answer to an unparsable request, takes it over (see the type's
    /// docs): true when it did.
    fn takes_over(&mut self, data: &[u8]) -> bool {
        if self.activity.in_flight() > 0 {
            return false;
        }
        match parse_error_response(data) {
            Some(replacement) => {
                self.rewritten = Some((replacement, 0));
                true
            }
            None => false,
        }
    }
}

/// The JSON replacement of `data` if it is one of hyper's automatic error responses: a
/// response head with no body, `content-length: 0`, and status 400, 414 or 431.
fn parse_error_response(data: &[u8]) -> Option<Vec<u8>> {
    let head = std::str::from_utf8(data).ok()?.strip_suffix("\r\n\r\n")?;
    let mut lines = head.split("\r\n");
    let status_line = lines.next()?;
    let status = status_line.strip_prefix("HTTP/1.1 ")?.get(..3)?;
    let (code, message) = match status {
        "400" => (
            "bad_request",
            "the request could not be parsed: a malformed request line, HTTP version (HTTP/1.0 and HTTP/1.1 are \
             served), header or body length (more than one Content-Length, or one that is not a non-negative number)",
        ),
        "414" => ("uri_too_long", "the request target is longer than this server reads"),
        "431" => ("headers_too_large", "the request head has more or larger header fields than this server reads"),
        _ => return None,
    };
    let headers: Vec<&str> = lines.collect();
    if !headers.iter().any(|h| h.eq_ignore_ascii_case("content-length: 0")) {
        return None;
    }
    let body = serde_json::json!({ "error": { "code": code, "message": message } }).to_string();
    tracing::info!(target: "imitate::access", status, code, "request refused before routing");
    let mut out = format!("{status_line}\r\n");
    for header in headers.iter().filter(|h| {
        let name = h.split(':').next().unwrap_or("").trim();
        !name.eq_ignore_ascii_case("content-length") && !name.eq_ignore_ascii_case("connection")
    }) {
        out.push_str(header);
        out.push_str("\r\n");
    }
    // hyper closes the connection after such an answer: say so.
    out.push_str(&format!(
        "content-type: application/json\r\ncontent-length: {}\r\nconnection: close\r\n\r\n{body}",
        body.len()
    ));
    Some(out.into_bytes())
}

impl AsyncRead for Watched {
    fn poll_read(mut self: Pin<&mut Self>, cx: &mut Context<'_>, buf: &mut ReadBuf<'_>) -> Poll<io::Result<()>> {
        let before = buf.filled().len();
        let polled = Pin::new(&mut self.stream).poll_read(cx, buf);
        if let Poll::Ready(Ok(())) = polled {
            self.activity.read(buf.filled().len() - before);
        }
        polled
    }
}

impl AsyncWrite for Watched {
    fn poll_write(mut self: Pin<&mut Self>, cx: &mut Context<'_>, data: &[u8]) -> Poll<io::Result<usize>> {
        if self.rewritten.is_some() {
            std::task::ready!(self.poll_rewritten(cx))?;
        }
        if self.takes_over(data) {
            // Accepted whole: what is left of the replacement goes out on the next calls.
            return match self.poll_rewritten(cx) {
                Poll::Ready(Err(error)) => Poll::Ready(Err(error)),
                _ => Poll::Ready(Ok(data.len())),
            };
        }
        let polled = Pin::new(&mut self.stream).poll_write(cx, data);
        self.activity.wrote(polled.is_pending());
        polled
    }

    fn poll_write_vectored(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        data: &[io::IoSlice<'_>],
    ) -> Poll<io::Result<usize>> {
        if self.rewritten.is_some() {
            std::task::ready!(self.poll_rewritten(cx))?;
        }
        let total: usize = data.iter().map(|slice| slice.len()).sum();
        let alone = data.iter().find(|slice| !slice.is_empty()).filter(|first| first.len() == total);
        if alone.is_some_and(|first| self.takes_over(first)) {
            return match self.poll_rewritten(cx) {
                Poll::Ready(Err(error)) => Poll::Ready(Err(error)),
                _ => Poll::Ready(Ok(total)),
            };
        }
        let polled = Pin::new(&mut self.stream).poll_write_vectored(cx, data);
        self.activity.wrote(polled.is_pending());
        polled
    }

    fn is_write_vectored(&self) -> bool {
        self.stream.is_write_vectored()
    }

    fn poll_flush(mut self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        std::task::ready!(self.poll_rewritten(cx))?;
        Pin::new(&mut self.stream).poll_flush(cx)
    }

    fn poll_shutdown(mut self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        std::task::ready!(self.poll_rewritten(cx))?;
        Pin::new(&mut self.stream).poll_shutdown(cx)
    }
}

#[cfg(test)]
mod tests {
    use super::parse_error_response;

    #[test]
    fn only_hypers_body_less_error_heads_are_replaced() {
        let hyper_400 = "HTTP/1.1 400 Bad Request\r\ncontent-length: 0\r\nconnection: close\r\ndate: Fri, 18 Dec 2026 15:00:00 GMT\r\n\r\n";
        let replaced = parse_error_response(hyper_400.as_bytes()).expect("replaced");
        let text = String::from_utf8(replaced).expect("text");
        let (head, body) = text.split_once("\r\n\r\n").expect("a head and a body");
        assert!(head.starts_with("HTTP/1.1 400 Bad Request\r\n"), "{head}");
        assert!(head.contains("\r\ndate: Fri, 18 Dec 2026 15:00:00 GMT"), "the other headers stay: {head}");
        assert_eq!(head.matches("connection: close").count(), 1, "{head}");
        assert!(head.contains(&format!("content-length: {}", body.len())), "{head}");
        let json: serde_json::Value = serde_json::from_str(body).expect("JSON");
        assert_eq!(json["error"]["code"], "bad_request");
        for (status, code) in
            [("414 URI Too Long", "uri_too_long"), ("431 Request Header Fields Too Large", "headers_too_large")]
        {
            let head = format!("HTTP/1.1 {status}\r\ncontent-length: 0\r\n\r\n");
            let replaced = parse_error_response(head.as_bytes()).expect("replaced");
            assert!(String::from_utf8_lossy(&replaced).contains(code), "{status}");
        }
        for untouched in [
            // A response with a body, a body-less response of another status, a head without
            // its end, a 400 that declares a body.
            "HTTP/1.1 400 Bad Request\r\ncontent-length: 2\r\n\r\n{}",
            "HTTP/1.1 204 No Content\r\ncontent-length: 0\r\n\r\n",
            "HTTP/1.1 400 Bad Request\r\ncontent-length: 0\r\n",
            "HTTP/1.1 400 Bad Request\r\ncontent-length: 17\r\n\r\n",
            "not HTTP at all\r\n\r\n",
        ] {
            assert!(parse_error_response(untouched.as_bytes()).is_none(), "{untouched:?}");
        }
    }
}
