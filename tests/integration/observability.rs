//! What an operator runs the service by, over real HTTP: `/metrics` with its latency and job
//! histograms and `process` labels, `/openapi.json`, and one access-log line per request in
//! both log formats (the binary itself, its stderr read).
//!
//! The metrics recorder is one per process, shared by every server this test binary starts,
//! so the metric checks compare counts before and after their own requests instead of
//! expecting exact values.

use std::time::Duration;

use crate::common::service::{
    Client, ServerProcess, TOKEN, create_catalog_task, create_learner, fresh_database, spawn, wait_for,
};
use serde_json::{Value, json};

/// The sum of the samples of `name` whose labels include every one of `labels`; None when
/// no sample matches.
fn sample(text: &str, name: &str, labels: &[(&str, &str)]) -> Option<f64> {
    let mut found = None;
    for line in text.lines().filter(|l| !l.starts_with('#')) {
        let Some(rest) = line.strip_prefix(name) else { continue };
        let (label_text, value) = match rest.strip_prefix('{') {
            Some(rest) => match rest.split_once("} ") {
                Some((labels, value)) => (labels, value),
                None => continue,
            },
            None => match rest.strip_prefix(' ') {
                Some(value) => ("", value),
                None => continue,
            },
        };
        if labels.iter().all(|(k, v)| label_text.split(',').any(|pair| pair == format!("{k}=\"{v}\""))) {
            let value: f64 = value.trim().parse().unwrap_or_else(|_| panic!("not a number: {line}"));
            found = Some(found.unwrap_or(0.0) + value);
        }
    }
    found
}

async fn metrics_text(c: &Client) -> String {
    let response = c.http().get(format!("{}/metrics", c.base)).send().await.expect("answered");
    assert_eq!(response.status(), 200);
    response.text().await.expect("text")
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn metrics_have_latency_by_route_job_durations_and_tell_processes_from_the_database() {
    let server = spawn(1).await;
    let c = &server.client;
    let learner = create_learner(c, json!({})).await;
    let by_id = [("method", "GET"), ("route", "/v1/learners/{id}"), ("status", "2xx")];
    let unmatched = [("method", "GET"), ("route", "unmatched"), ("status", "4xx")];
    let practice = [("kind", "practice"), ("outcome", "succeeded")];
    let before = metrics_text(c).await;
    let count = |text: &str, labels: &[(&str, &str)], name: &str| sample(text, name, labels).unwrap_or(0.0);
    for _ in 0..3 {
        c.get_ok(&format!("/v1/learners/{learner}")).await;
    }
    assert_eq!(c.get("/v1/nowhere/12345").await.0, 404);
    create_catalog_task(c, "trash-metal").await;
    let job = c
        .post_ok(
            &format!("/v1/learners/{learner}/practice"),
            &json!({ "episodes": 1, "catalog_ids": ["trash-metal"] }),
            202,
        )
        .await;
    wait_for(c, &format!("/v1/jobs/{}", job["id"]), Duration::from_secs(120), |j| j["status"] == "succeeded").await;
    let text = metrics_text(c).await;

    let latency = "imitate_http_request_duration_seconds_count";
    assert!(count(&text, &by_id, latency) >= count(&before, &by_id, latency) + 3.0, "{text}");
    assert!(count(&text, &unmatched, latency) >= count(&before, &unmatched, latency) + 1.0, "{text}");
    assert!(text.contains("# TYPE imitate_http_request_duration_seconds histogram"), "{text}");
    let bucket = sample(
        &text,
        "imitate_http_request_duration_seconds_bucket",
        &[("route", "/v1/learners/{id}"), ("le", "+Inf")],
    );
    assert!(bucket.is_some_and(|n| n >= 3.0), "{text}");
    // Route templates only: no raw path (with its ids) became a label.
    assert!(!text.contains(&format!("/v1/learners/{learner}\"")) && !text.contains("12345"), "{text}");

    let jobs = "imitate_job_duration_seconds_count";
    assert!(count(&text, &practice, jobs) >= count(&before, &practice, jobs) + 1.0, "{text}");
    assert!(text.contains("# TYPE imitate_job_duration_seconds histogram"), "{text}");

    // Per-process series carry the process label; database-wide gauges do not.
    let process = imitate::server::process_name();
    for line in text.lines().filter(|l| !l.starts_with('#') && !l.is_empty()) {
        let database_wide = ["imitate_learners", "imitate_episodes", "imitate_rewards", "imitate_jobs"]
            .iter()
            .any(|name| line.starts_with(&format!("{name} ")) || line.starts_with(&format!("{name}{{")));
        let labelled = line.contains(&format!("process=\"{process}\""));
        assert_eq!(labelled, !database_wide, "{line}");
    }
    // The names of before are still there.
    assert!(sample(&text, "imitate_http_requests_total", &[("status", "2xx")]).is_some_and(|n| n >= 3.0), "{text}");
    assert!(sample(&text, "imitate_workers_busy", &[]).is_some(), "{text}");
    assert_eq!(sample(&text, "imitate_learners", &[]), Some(1.0), "{text}");
    assert!(sample(&text, "imitate_jobs", &[("status", "succeeded")]).is_some_and(|n| n >= 1.0), "{text}");
}

#[tokio::test]
async fn openapi_json_is_the_document_byte_for_byte() {
    let server = spawn(0).await;
    let c = &server.client;
    let response = c.http().get(format!("{}/openapi.json", c.base)).send().await.expect("answered");
    assert_eq!(response.status(), 200);
    let declared = response.headers().get("content-type").and_then(|v| v.to_str().ok()).map(str::to_owned);
    assert_eq!(declared.as_deref(), Some("application/json"));
    let served = response.bytes().await.expect("body");
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/openapi/openapi.json");
    let file = std::fs::read(path).expect("the document");
    assert!(
        served.as_ref() == file.as_slice(),
        "GET /openapi.json differs from {path} ({} bytes served, {} in the file)",
        served.len(),
        file.len()
    );
}

/// Starts `imitate serve` with `IMITATE_LOG_FORMAT=format`, sends one request with a known
/// request id, and returns every log line that names that id.
async fn access_lines(format: &str) -> Vec<String> {
    let dir = tempfile::tempdir().expect("a temp dir");
    let token_file = dir.path().join("token");
    std::fs::write(&token_file, format!("{TOKEN}\n")).expect("token file");
    let db = fresh_database(dir.path());
    let server =
        ServerProcess::start_with_env(&token_file, &db, &["--workers", "0"], &[("IMITATE_LOG_FORMAT", format)]);
    let id = format!("access-{format}-1");
    let c = server.client();
    let response =
        c.http().get(format!("{}/v1/learners/999", c.base)).header("x-request-id", &id).send().await.expect("answered");
    assert_eq!(response.status(), 404);
    assert_eq!(response.headers().get("x-request-id").and_then(|v| v.to_str().ok()), Some(id.as_str()));
    // A second request, so that the line of the first is surely out before we stop reading.
    c.get_ok("/healthz").await;
    let mut lines = Vec::new();
    let deadline = std::time::Instant::now() + Duration::from_secs(10);
    while let Ok(line) = server.log.recv_timeout(deadline.saturating_duration_since(std::time::Instant::now())) {
        if line.contains("/healthz") {
            break;
        }
        if line.contains(&id) {
            lines.push(line);
        }
    }
    lines
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn one_access_line_per_request_in_text_and_in_json() {
    let text = access_lines("text").await;
    assert_eq!(text.len(), 1, "{text:#?}");
    let line = &text[0];
    for part in [
        "imitate::access",
        "method=GET",
        "route=/v1/learners/{id}",
        "request_id=access-text-1",
        "status=404",
        "duration_ms=",
    ] {
        assert!(line.contains(part), "{part} missing from {line}");
    }
    assert!(!line.contains("/v1/learners/999"), "the raw path is not logged: {line}");

    let json_lines = access_lines("json").await;
    assert_eq!(json_lines.len(), 1, "{json_lines:#?}");
    let line: Value =
        serde_json::from_str(&json_lines[0]).unwrap_or_else(|e| panic!("not JSON ({e}): {}", json_lines[0]));
    assert_eq!(line["target"], "imitate::access", "{line}");
    assert_eq!(line["fields"]["status"], 404, "{line}");
    assert!(line["fields"]["duration_ms"].as_f64().is_some_and(|ms| ms >= 0.0), "{line}");
    assert_eq!(line["span"]["method"], "GET", "{line}");
    assert_eq!(line["span"]["route"], "/v1/learners/{id}", "{line}");
    assert_eq!(line["span"]["request_id"], "access-json-1", "{line}");
}
