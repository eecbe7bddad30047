//! Whether a request's body was read, and what that means for its connection.
//!
//! A response sent before the request body was read to its end (a 401 before the body of a
//! write, a 404, 405, 413 or 415) leaves the rest of the body on the connection. hyper then
//! reads on if the rest is already buffered and keeps the connection, and closes it
//! otherwise, without a word either way. [`close_unless_read`] makes that consistent: such a
//! response carries `Connection: close`, and hyper closes the connection after it, so a
//! client always knows whether it may send the next request on it. A request without a body,
//! or whose body was read, keeps its connection.
//!
//! [`refuse_declared_oversize`] answers 413 at once to a request whose `Content-Length`
//! already says its body is over the limit: reading would only find that out once the limit's
//! worth had arrived, and a client that declares 10 GB and sends nothing would hold the
//! request until the request timeout (408) instead.

use std::pin::Pin;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::task::{Context, Poll};

use axum::body::{Body, Bytes, HttpBody};
use axum::extract::{Request, State};
use axum::http::{HeaderValue, StatusCode, header};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use http_body::{Frame, SizeHint};

use super::ApiError;

/// Middleware: 413 `too_large` for a request whose declared length (`Content-Length`, which
/// hyper turns into the body's exact size hint) exceeds `limit` bytes. A chunked body, whose
/// length nobody knows beforehand, is left to the limit applied while reading.
pub(super) async fn refuse_declared_oversize(State(limit): State<usize>, request: Request, next: Next) -> Response {
    let declared = request.body().size_hint().lower();
    if declared > limit as u64 {
        return ApiError::BadRequest {
            code: "too_large",
            message: format!("the body is declared as {declared} bytes; this server accepts at most {limit}"),
            status: StatusCode::PAYLOAD_TOO_LARGE,
        }
        .into_response();
    }
    next.run(request).await
}

/// Middleware: `Connection: close` on the response to a request whose body was not read to
/// its end.
pub(super) async fn close_unless_read(request: Request, next: Next) -> Response {
    let (parts, body) = request.into_parts();
    if body.is_end_stream() {
        return next.run(Request::from_parts(parts, body)).await;
    }
    let read = Arc::new(AtomicBool::new(false));
    let body = Body::new(Watched { inner: body, read: Arc::clone(&read) });
    let mut response = next.run(Request::from_parts(parts, body)).await;
    if !read.load(Ordering::Acquire) {
        response.headers_mut().insert(header::CONNECTION, HeaderValue::from_static("close"));
    }
    response
}

/// A request body that notes when it has been read to its end.
struct Watched {
    inner: Body,
    read: Arc<AtomicBool>,
}

impl HttpBody for Watched {
    type Data = Bytes;
    type Error = axum::Error;

    fn poll_frame(mut self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<Option<Result<Frame<Bytes>, axum::Error>>> {
        let polled = Pin::new(&mut self.inner).poll_frame(cx);
        let ended = match &polled {
            Poll::Ready(None) => true,
            Poll::Ready(Some(Ok(_))) => self.inner.is_end_stream(),
            _ => false,
        };
        if ended {
            self.read.store(true, Ordering::Release);
        }
        polled
    }

    fn is_end_stream(&self) -> bool {
        self.inner.is_end_stream()
    }

    fn size_hint(&self) -> SizeHint {
        self.inner.size_hint()
    }
}
