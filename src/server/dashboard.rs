//! The learning dashboard: one page and its two assets, compiled into the binary (no CDN,
//! no network access), served with a content security policy that lets the page talk to
//! this server only.

use axum::http::{HeaderValue, header};
use axum::response::{IntoResponse, Response};

use super::ApiError;
use super::extract::ApiPath;

const PAGE: &str = include_str!("dashboard/index.html");
const SCRIPT: &str = include_str!("dashboard/app.js");
const STYLE: &str = include_str!("dashboard/style.css");

/// Everything from this origin, nothing from anywhere else.
const POLICY: &str = "default-src 'self'; img-src 'self' data:; connect-src 'self'; frame-ancestors 'none'";

fn asset(body: &'static str, content_type: &'static str) -> Response {
    let mut response = body.into_response();
    let headers = response.headers_mut();
    headers.insert(header::CONTENT_TYPE, HeaderValue::from_static(content_type));
    headers.insert(header::CONTENT_SECURITY_POLICY, HeaderValue::from_static(POLICY));
    headers.insert(header::CACHE_CONTROL, HeaderValue::from_static("no-cache"));
    response
}

/// `GET /`: the page.
pub(super) async fn dashboard_page() -> Response {
    asset(PAGE, "text/html; charset=utf-8")
}

/// `GET /dashboard/{asset}`: its script and style sheet.
pub(super) async fn dashboard_asset(ApiPath(name): ApiPath<String>) -> Result<Response, ApiError> {
    match name.as_str() {
        "app.js" => Ok(asset(SCRIPT, "text/javascript; charset=utf-8")),
        "style.css" => Ok(asset(STYLE, "text/css; charset=utf-8")),
        _ => Err(ApiError::NotFound(format!("no dashboard asset {name:?}"))),
    }
}
