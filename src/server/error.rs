//! The one error type of the HTTP API: every failure becomes a JSON body
//! `{"error": {"code", "message"}}` with a 4xx or 5xx status.

use axum::Json;
use axum::http::{HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
use serde_json::json;

use crate::service::ServiceError;

/// An error a handler returns.
#[derive(Debug, thiserror::Error)]
pub enum ApiError {
    /// The request is malformed (JSON syntax, a path or query parameter of the wrong type).
    #[error("{message}")]
    BadRequest {
        /// A stable code: `bad_request`, `bad_json`, `bad_path`, `bad_query`, …
        code: &'static str,
        /// What is wrong.
        message: String,
        /// The status (400, 413, 415, 422).
        status: StatusCode,
    },
    /// A write without the right bearer token.
    #[error("this request needs the header `Authorization: Bearer <token>` with the server's write token")]
    Unauthorized,
    /// No such resource.
    #[error("{0}")]
    NotFound(String),
    /// No such route.
    #[error("no route for {0}")]
    NoRoute(String),
    /// A server without a token was asked under a name that is not a loopback name (DNS
    /// rebinding).
    #[error("{0}")]
    MisdirectedRequest(String),
    /// The body is in a content coding the server does not decode (gzip, …): the codings.
    #[error("the body's Content-Encoding is {0}; this server reads only unencoded (identity) JSON bodies")]
    UnsupportedEncoding(String),
    /// The method is not allowed on this route.
    #[error("method not allowed")]
    MethodNotAllowed,
    /// The content contradicts what is stored.
    #[error("{0}")]
    Conflict(String),
    /// Well-formed but refused content.
    #[error("{0}")]
    Unprocessable(String),
    /// Well-formed content for which the search gave up (node budget, time limit): 422
    /// like [`ApiError::Unprocessable`], as the same request on the same learner would fail
    /// again, but with its own code, since nothing in the request is wrong.
    #[error("{0}")]
    SearchGaveUp(String),
    /// Anything unexpected: the details go to the log, not to the client.
    #[error("internal error")]
    Internal(String),
}

impl ApiError {
    fn status_code(&self) -> StatusCode {
        match self {
            ApiError::BadRequest { status, .. } => *status,
            ApiError::Unauthorized => StatusCode::UNAUTHORIZED,
            ApiError::NotFound(_) | ApiError::NoRoute(_) => StatusCode::NOT_FOUND,
            ApiError::MethodNotAllowed => StatusCode::METHOD_NOT_ALLOWED,
            ApiError::UnsupportedEncoding(_) => StatusCode::UNSUPPORTED_MEDIA_TYPE,
            ApiError::MisdirectedRequest(_) => StatusCode::MISDIRECTED_REQUEST,
            ApiError::Conflict(_) => StatusCode::CONFLICT,
            ApiError::Unprocessable(_) | ApiError::SearchGaveUp(_) => StatusCode::UNPROCESSABLE_ENTITY,
            ApiError::Internal(_) => StatusCode::INTERNAL_SERVER_ERROR,
        }
    }

    fn code(&self) -> &'static str {
        match self {
            ApiError::BadRequest { code, .. } => code,
            ApiError::Unauthorized => "unauthorized",
            ApiError::NotFound(_) => "not_found",
            ApiError::NoRoute(_) => "no_route",
            ApiError::MethodNotAllowed => "method_not_allowed",
            ApiError::UnsupportedEncoding(_) => "unsupported_encoding",
            ApiError::MisdirectedRequest(_) => "misdirected_request",
            ApiError::Conflict(_) => "conflict",
            ApiError::Unprocessable(_) => "invalid",
            ApiError::SearchGaveUp(_) => "search_gave_up",
            ApiError::Internal(_) => "internal",
        }
    }

    /// A 400 with a code.
    pub fn bad_request(code: &'static str, message: impl Into<String>) -> Self {
        ApiError::BadRequest { code, message: message.into(), status: StatusCode::BAD_REQUEST }
    }
}

impl From<ServiceError> for ApiError {
    fn from(error: ServiceError) -> Self {
        match error {
            ServiceError::NotFound(m) => ApiError::NotFound(m),
            ServiceError::Invalid(m) | ServiceError::Planning(m) => ApiError::Unprocessable(m),
            ServiceError::Conflict(m) => ApiError::Conflict(m),
            ServiceError::SearchGaveUp(m) => ApiError::SearchGaveUp(m),
            other @ (ServiceError::Storage(_) | ServiceError::Learning(_) | ServiceError::Background(_)) => {
                ApiError::Internal(other.to_string())
            }
        }
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        if let ApiError::Internal(detail) = &self {
            tracing::error!(%detail, "request failed");
        }
        let body = json!({ "error": { "code": self.code(), "message": self.to_string() } });
        let mut response = (self.status_code(), Json(body)).into_response();
        if let ApiError::Unauthorized = self {
            // RFC 7235: a 401 names the scheme it wants (RFC 6750 for bearer tokens).
            response
                .headers_mut()
                .insert(header::WWW_AUTHENTICATE, HeaderValue::from_static("Bearer realm=\"imitate\""));
        }
        if let ApiError::UnsupportedEncoding(_) = self {
            // RFC 9110 §15.5.16: a 415 for a content coding says which codings would do.
            response.headers_mut().insert(header::ACCEPT_ENCODING, HeaderValue::from_static("identity"));
        }
        response
    }
}
