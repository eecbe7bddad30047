//! Extractors whose rejections are [`ApiError`]s, so malformed JSON, paths and queries get
//! the same JSON error body as everything else.

use axum::body::Bytes;
use axum::extract::rejection::{PathRejection, QueryRejection};
use axum::extract::{FromRequest, FromRequestParts, Request};
use axum::http::request::Parts;
use axum::http::{StatusCode, header};
use serde::de::DeserializeOwned;

use super::{ApiError, strict};

/// A JSON body: `Content-Type: application/json` without a `Content-Encoding` (else 415
/// `unsupported_encoding`), valid JSON (else 400 `bad_json`) with no
/// key twice in one object (else 400 `duplicate_key`), and the expected shape (else 422
/// `invalid_json`), with arrays refused where objects are expected.
pub struct ApiJson<T>(pub T);

impl<S: Send + Sync, T: DeserializeOwned> FromRequest<S> for ApiJson<T> {
    type Rejection = ApiError;

    async fn from_request(req: Request, state: &S) -> Result<Self, Self::Rejection> {
        let is_json = req
            .headers()
            .get(header::CONTENT_TYPE)
            .and_then(|v| v.to_str().ok())
            .and_then(|v| v.split(';').next())
            .is_some_and(|mime| {
                let mime = mime.trim();
                mime == "application/json" || (mime.starts_with("application/") && mime.ends_with("+json"))
            });
        if !is_json {
            return Err(ApiError::BadRequest {
                code: "unsupported_media_type",
                message: "Expected request with `Content-Type: application/json`".to_owned(),
                status: StatusCode::UNSUPPORTED_MEDIA_TYPE,
            });
        }
        // RFC 9110 §8.4: a body in a content coding the server does not decode is refused with
        // 415 rather than parsed as if it were plain JSON; `identity` is no coding at all.
        let encodings: Vec<&str> = req
            .headers()
            .get_all(header::CONTENT_ENCODING)
            .iter()
            .flat_map(|v| v.to_str().unwrap_or("?").split(','))
            .map(str::trim)
            .filter(|coding| !coding.is_empty() && !coding.eq_ignore_ascii_case("identity"))
            .collect();
        if !encodings.is_empty() {
            return Err(ApiError::UnsupportedEncoding(encodings.join(", ")));
        }
        let bytes = Bytes::from_request(req, state).await.map_err(|rejection| {
            let status = rejection.status();
            let code = if status == StatusCode::PAYLOAD_TOO_LARGE { "too_large" } else { "bad_request" };
            ApiError::BadRequest { code, message: rejection.body_text(), status }
        })?;
        let value = strict::parse_unique(&bytes).map_err(|e| match e {
            strict::JsonError::Syntax(e) => {
                ApiError::bad_request("bad_json", format!("the body is not valid JSON: {e}"))
            }
            strict::JsonError::DuplicateKey { error, .. } => {
                ApiError::bad_request("duplicate_key", format!("the body names a key twice: {error}"))
            }
        })?;
        strict::from_value(value).map(ApiJson).map_err(|e| ApiError::BadRequest {
            code: "invalid_json",
            message: format!("the body does not have the expected shape: {e}"),
            status: StatusCode::UNPROCESSABLE_ENTITY,
        })
    }
}

/// Path parameters.
pub struct ApiPath<T>(pub T);

impl<S: Send + Sync, T: DeserializeOwned + Send> FromRequestParts<S> for ApiPath<T> {
    type Rejection = ApiError;

    async fn from_request_parts(parts: &mut Parts, state: &S) -> Result<Self, Self::Rejection> {
        match axum::extract::Path::<T>::from_request_parts(parts, state).await {
            Ok(axum::extract::Path(value)) => Ok(ApiPath(value)),
            Err(rejection) => Err(path_rejection(rejection)),
        }
    }
}

fn path_rejection(rejection: PathRejection) -> ApiError {
    ApiError::BadRequest { code: "bad_path", message: rejection.body_text(), status: StatusCode::BAD_REQUEST }
}

/// Query parameters.
pub struct ApiQuery<T>(pub T);

impl<S: Send + Sync, T: DeserializeOwned> FromRequestParts<S> for ApiQuery<T> {
    type Rejection = ApiError;

    async fn from_request_parts(parts: &mut Parts, state: &S) -> Result<Self, Self::Rejection> {
        match axum::extract::Query::<T>::from_request_parts(parts, state).await {
            Ok(axum::extract::Query(value)) => Ok(ApiQuery(value)),
            Err(rejection) => Err(query_rejection(rejection)),
        }
    }
}

fn query_rejection(rejection: QueryRejection) -> ApiError {
    ApiError::BadRequest { code: "bad_query", message: rejection.body_text(), status: StatusCode::BAD_REQUEST }
}
