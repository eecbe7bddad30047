//! What an operator runs the service by: the per-process metrics recorder behind `/metrics`,
//! the request metrics and access log of every request, and its request id.
//!
//! **Metrics.** Series that the process itself records as it runs (request latency by route
//! and method, requests by status class, job duration by kind and outcome) go through the
//! `metrics` facade into one Prometheus recorder per process ([`recorder`]), which renders
//! them with their histogram buckets. Every one carries the label `process` (host and pid):
//! they are this process's own, so an operator sums them over processes, and two processes
//! behind one scrape address (a load balancer, a restarted container) stay two series
//! instead of one that seems to reset. The database-wide gauges (`imitate_learners`,
//! `imitate_episodes`, `imitate_rewards`, `imitate_jobs`) are read from the database at
//! scrape time and carry no `process` label: every process reports the same values, so they
//! are aggregated with `max`, never `sum`. They stay on every process, rather than on one
//! chosen to export them, so that a scrape of any one process is complete and no process
//! has to stay up for them.
//!
//! **Access log.** One `INFO` event per request, target `imitate::access`, when its response
//! is ready: method, route (the matched template, `/v1/learners/{id}`, never the raw path,
//! which would hold ids), status, duration in milliseconds and the request id. Its format is
//! the log's (`IMITATE_LOG_FORMAT`: text or json).
//!
//! **Request id.** A request's `x-request-id` is kept when it is sane (1 to 128 characters
//! of letters, digits and `-_.:`), else replaced by a fresh UUID; either way the response
//! carries it, and the access log names it, so a client's report and the log meet.

use std::sync::OnceLock;
use std::time::{Duration, Instant};

use axum::body::Body;
use axum::extract::{MatchedPath, Request};
use axum::http::{HeaderName, Method};
use axum::middleware::Next;
use axum::response::Response;
use metrics_exporter_prometheus::{Matcher, PrometheusBuilder, PrometheusHandle};
use tracing::Span;

/// The request id header, read and written.
pub(super) const REQUEST_ID: HeaderName = HeaderName::from_static("x-request-id");

/// Request latencies, in seconds: from a cached read (about a millisecond) to an episode
/// whose planning runs for many seconds, up to the request time limit (60 s).
const REQUEST_BUCKETS: &[f64] =
    &[0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1.0, 2.5, 5.0, 10.0, 30.0, 60.0];

/// Job durations, in seconds: a derivation takes well under a second, a retraining seconds
/// to minutes, a practice job of many episodes up to hours.
const JOB_BUCKETS: &[f64] = &[0.1, 0.5, 1.0, 2.5, 5.0, 10.0, 30.0, 60.0, 300.0, 900.0, 3600.0, 14400.0];

/// How often the recorder is tidied (histogram samples folded into their buckets), so that
/// memory stays bounded even when nobody scrapes.
const UPKEEP: Duration = Duration::from_secs(5);

/// This process's name in the `process` label: host and pid.
pub fn process_name() -> &'static str {
    static NAME: OnceLock<String> = OnceLock::new();
    NAME.get_or_init(|| {
        let host = std::fs::read_to_string("/proc/sys/kernel/hostname").unwrap_or_default();
        let host = host.trim();
        let host = if host.is_empty() { "host" } else { host };
        format!("{host}-{}", std::process::id())
    })
}

/// The process's recorder, installed as the global `metrics` recorder on first use; None if
/// the program embedding the library installed another one first (then its recorder gets
/// the series, and `/metrics` shows the database gauges only).
pub fn recorder() -> Option<&'static PrometheusHandle> {
    static HANDLE: OnceLock<Option<PrometheusHandle>> = OnceLock::new();
    HANDLE.get_or_init(install).as_ref()
}

fn install() -> Option<PrometheusHandle> {
    let built = PrometheusBuilder::new()
        .add_global_label("process", process_name())
        .set_buckets_for_metric(Matcher::Full("imitate_http_request_duration_seconds".to_owned()), REQUEST_BUCKETS)
        .and_then(|b| b.set_buckets_for_metric(Matcher::Full("imitate_job_duration_seconds".to_owned()), JOB_BUCKETS));
    let recorder = match built {
        Ok(builder) => builder.build_recorder(),
        Err(error) => {
            tracing::warn!(%error, "cannot configure the metrics recorder; /metrics shows database gauges only");
            return None;
        }
    };
    let handle = recorder.handle();
    if let Err(error) = metrics::set_global_recorder(recorder) {
        tracing::warn!(%error, "another metrics recorder is installed; /metrics shows database gauges only");
        return None;
    }
    describe();
    let upkeep = handle.clone();
    let spawned = std::thread::Builder::new().name("metrics-upkeep".to_owned()).spawn(move || {
        loop {
            std::thread::sleep(UPKEEP);
            upkeep.run_upkeep();
        }
    });
    if let Err(error) = spawned {
        tracing::warn!(%error, "cannot start the metrics upkeep thread; histograms are tidied at scrape time only");
    }
    Some(handle)
}

fn describe() {
    metrics::describe_histogram!(
        "imitate_http_request_duration_seconds",
        metrics::Unit::Seconds,
        "HTTP request latency, from the request head to the response head, by method, matched route and status class."
    );
    metrics::describe_counter!("imitate_http_requests_total", "HTTP requests answered, by status class.");
    metrics::describe_histogram!(
        "imitate_job_duration_seconds",
        metrics::Unit::Seconds,
        "How long jobs ran, from claim to end, by kind and outcome (succeeded, failed, handed_back, lost_lease)."
    );
}

/// A request's route for labels and the log: the matched template, or `unmatched` (a 404
/// has no route, and its raw path must not become a label value).
fn route_of(request: &Request) -> &str {
    request.extensions().get::<MatchedPath>().map_or("unmatched", MatchedPath::as_str)
}

/// A method for labels: the standard ones by name, anything else as `other` (a client may
/// send any token as a method, and each would be a new series).
fn method_label(method: &Method) -> &'static str {
    match *method {
        Method::GET => "GET",
        Method::POST => "POST",
        Method::PUT => "PUT",
        Method::DELETE => "DELETE",
        Method::HEAD => "HEAD",
        Method::OPTIONS => "OPTIONS",
        Method::PATCH => "PATCH",
        Method::TRACE => "TRACE",
        Method::CONNECT => "CONNECT",
        _ => "other",
    }
}

fn status_class(status: u16) -> &'static str {
    match status / 100 {
        1 => "1xx",
        2 => "2xx",
        3 => "3xx",
        4 => "4xx",
        _ => "5xx",
    }
}

/// Middleware: records each request's latency and status class.
pub(super) async fn record_request(request: Request, next: Next) -> Response {
    let started = Instant::now();
    let method = method_label(request.method());
    let route = route_of(&request).to_owned();
    let response = next.run(request).await;
    let status = status_class(response.status().as_u16());
    metrics::histogram!("imitate_http_request_duration_seconds", "method" => method, "route" => route, "status" => status)
        .record(started.elapsed().as_secs_f64());
    metrics::counter!("imitate_http_requests_total", "status" => status).increment(1);
    response
}

/// Whether a client's request id may be kept as it is: short, and only characters that need
/// no quoting in a log line or a header.
fn is_sane_request_id(id: &[u8]) -> bool {
    (1..=128).contains(&id.len()) && id.iter().all(|b| b.is_ascii_alphanumeric() || b"-_.:".contains(b))
}

/// Middleware: drops a request id that is not sane (or given twice), so that a fresh one is
/// made for the request.
pub(super) async fn sane_request_id(mut request: Request, next: Next) -> Response {
    let mut given = request.headers().get_all(&REQUEST_ID).iter();
    let keep = match (given.next(), given.next()) {
        (Some(id), None) => is_sane_request_id(id.as_bytes()),
        (None, _) => true,
        (Some(_), Some(_)) => false,
    };
    if !keep {
        request.headers_mut().remove(&REQUEST_ID);
    }
    next.run(request).await
}

/// The access log's span of a request (tower-http's `TraceLayer`): what every line of the
/// request, the access line among them, is about.
pub(super) fn request_span(request: &Request<Body>) -> Span {
    let id = request.headers().get(&REQUEST_ID).and_then(|v| v.to_str().ok()).unwrap_or("");
    tracing::info_span!(
        target: "imitate::access",
        "request",
        // Display, not Debug: `route=/v1/learners/{id}`, not `route="/v1/learners/{id}"`.
        method = %request.method(),
        route = %route_of(request),
        request_id = %id,
    )
}

/// The access line, once the response is ready.
pub(super) fn log_response(response: &Response, latency: Duration, _span: &Span) {
    tracing::info!(
        target: "imitate::access",
        status = response.status().as_u16(),
        duration_ms = (latency.as_secs_f64() * 1e6).round() / 1e3,
        "answered"
    );
}

#[cfg(test)]
mod tests {
    use super::is_sane_request_id;

    #[test]
    fn a_request_id_is_kept_only_when_short_and_plain() {
        for id in ["a", "0f8e4c2a-5b1d-4c3e-9a7f-123456789abc", "trainer-7.run:3_x", &"x".repeat(128)] {
            assert!(is_sane_request_id(id.as_bytes()), "{id}");
        }
        for id in ["", " ", "a b", "a\"b", "line\nbreak", "ünï", &"x".repeat(129), "a;b", "{}"] {
            assert!(!is_sane_request_id(id.as_bytes()), "{id:?}");
        }
    }
}
