//! The routes and their handlers. [`ROUTES`] lists every route, with whether it writes
//! (and so needs the token): the router is built from it, and a test checks that the
//! OpenAPI document in `openapi/` describes exactly these.

use std::time::Instant;

use axum::body::Body;
use axum::extract::{FromRequestParts, State};
use axum::http::request::Parts;
use axum::http::{HeaderValue, StatusCode, Uri, header};
use axum::response::{IntoResponse, Response};
use axum::routing::{MethodRouter, get, post};
use axum::{Json, Router};
use serde::Deserialize;
use serde_json::{Value, json};

use super::dashboard::{dashboard_asset, dashboard_page};
use super::extract::{ApiJson, ApiPath, ApiQuery};
use super::{ApiError, AppState};
use crate::service::episodes::{CreateEpisode, PostReward, RewardOutcome};
use crate::service::jobs::StartPractice;
use crate::service::progress::Progress;
use crate::service::{CreateLearner, CreateTask, views};
use crate::storage::jobs::JobStatus;
use crate::task::{Task, TaskSummary};

/// One route: method, path (axum syntax), and whether it needs the write token.
pub struct Route {
    /// `GET` or `POST`.
    pub method: &'static str,
    /// The path, with `{param}` placeholders.
    pub path: &'static str,
    /// Whether a configured token is required.
    pub write: bool,
}

macro_rules! routes {
    ($($method:ident $path:literal $write:literal => $handler:ident;)*) => {
        /// Every route of the API.
        pub const ROUTES: &[Route] = &[
            $(Route { method: stringify!($method), path: $path, write: $write },)*
        ];

        fn method_routers() -> Vec<(&'static str, MethodRouter<AppState>)> {
            vec![$(($path, routes!(@method $method $handler)),)*]
        }
    };
    (@method GET $handler:ident) => { get($handler) };
    (@method POST $handler:ident) => { post($handler) };
}

routes! {
    GET "/" false => dashboard_page;
    GET "/dashboard/{asset}" false => dashboard_asset;
    GET "/healthz" false => healthz;
    GET "/metrics" false => metrics;
    GET "/openapi.json" false => openapi_document;
    GET "/v1/catalog" false => list_catalog;
    GET "/v1/catalog/{id}" false => get_catalog_task;
    POST "/v1/domains" true => create_domain;
    GET "/v1/domains" false => list_domains;
    GET "/v1/domains/{id}" false => get_domain;
    POST "/v1/learners" true => create_learner;
    GET "/v1/learners" false => list_learners;
    GET "/v1/learners/{id}" false => get_learner;
    GET "/v1/learners/{id}/progress" false => get_progress;
    POST "/v1/learners/{id}/episodes" true => create_episode;
    GET "/v1/learners/{id}/episodes" false => list_episodes;
    POST "/v1/learners/{id}/practice" true => start_practice;
    GET "/v1/learners/{id}/networks" false => list_networks;
    GET "/v1/learners/{id}/networks/{version}" false => get_network;
    GET "/v1/learners/{id}/networks/{version}/export" false => export_network;
    POST "/v1/tasks" true => create_task;
    GET "/v1/tasks" false => list_tasks;
    GET "/v1/tasks/{id}" false => get_task;
    GET "/v1/episodes/{id}" false => get_episode;
    POST "/v1/episodes/{id}/reward" true => post_reward;
    GET "/v1/jobs" false => list_jobs;
    GET "/v1/jobs/{id}" false => get_job;
}

pub(super) fn router() -> Router<AppState> {
    let mut router = Router::new();
    for (path, method_router) in method_routers() {
        router = router.route(path, method_router);
    }
    router.fallback(no_route).method_not_allowed_fallback(method_not_allowed)
}

/// Proof that a write request carries the token (when one is configured).
pub struct WriteAccess;

impl FromRequestParts<AppState> for WriteAccess {
    type Rejection = ApiError;

    async fn from_request_parts(parts: &mut Parts, state: &AppState) -> Result<Self, Self::Rejection> {
        let Some(token) = state.token() else { return Ok(WriteAccess) };
        let given =
            parts.headers.get(header::AUTHORIZATION).and_then(|v| v.to_str().ok()).and_then(bearer).unwrap_or("");
        // Constant-time comparison: the time taken says nothing about how much matched.
        let (a, b) = (given.as_bytes(), token.as_bytes());
        let mut diff = a.len() ^ b.len();
        for i in 0..a.len().max(b.len()) {
            diff |= usize::from(a.get(i).copied().unwrap_or(0) ^ b.get(i).copied().unwrap_or(0));
        }
        if diff == 0 { Ok(WriteAccess) } else { Err(ApiError::Unauthorized) }
    }
}

/// The token of `Authorization: Bearer <token>`. The scheme is matched whatever its case and
/// may be followed by more than one space (RFC 7235: `auth-scheme 1*SP token68`).
fn bearer(credentials: &str) -> Option<&str> {
    let (scheme, token) = credentials.trim().split_once(' ')?;
    scheme.eq_ignore_ascii_case("bearer").then(|| token.trim_start_matches(' '))
}

/// Pagination: items with ids after `after`, at most `limit` (1–1000, default 100).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Page {
    #[serde(default)]
    after: i64,
    #[serde(default = "default_limit")]
    limit: i64,
}

fn default_limit() -> i64 {
    100
}

impl Page {
    fn checked(&self) -> Result<(i64, i64), ApiError> {
        if !(1..=1000).contains(&self.limit) {
            return Err(ApiError::bad_request("bad_query", "limit must be between 1 and 1000"));
        }
        Ok((self.after, self.limit))
    }
}

async fn healthz(State(state): State<AppState>) -> Json<Value> {
    Json(json!({ "status": "ok", "uptime_seconds": state.started().elapsed().as_secs() }))
}

/// The OpenAPI document, as it is in the repository: compiled in, so what a server serves is
/// the description of the very routes it has.
const OPENAPI: &str = include_str!("../../openapi/openapi.json");

async fn openapi_document() -> Response {
    let mut response = OPENAPI.into_response();
    response.headers_mut().insert(header::CONTENT_TYPE, HeaderValue::from_static("application/json"));
    response
}

/// Prometheus text: this process's own series (see `telemetry`: every one with its
/// `process` label), then the database-wide gauges, read now, without one.
async fn metrics(State(state): State<AppState>) -> Result<Response, ApiError> {
    let started = Instant::now();
    let totals = state.service().stored_totals().await?;
    let (learner_count, n_episodes, rewarded, job_counts) =
        (totals.learners, totals.episodes, totals.rewarded, totals.jobs);
    let mut out = super::telemetry::recorder().map(|r| r.render()).unwrap_or_default();
    let mut metric = |name: &str, kind: &str, help: &str, lines: &[(String, f64)]| {
        out.push_str(&format!("# HELP {name} {help}\n# TYPE {name} {kind}\n"));
        for (labels, value) in lines {
            out.push_str(&format!("{name}{labels} {value}\n"));
        }
    };
    metric("imitate_learners", "gauge", "Learners stored (database-wide).", &[(String::new(), learner_count as f64)]);
    metric("imitate_episodes", "gauge", "Episodes handed out (database-wide).", &[(String::new(), n_episodes as f64)]);
    metric(
        "imitate_rewards",
        "gauge",
        "Episodes whose reward was accepted (database-wide).",
        &[(String::new(), rewarded as f64)],
    );
    let jobs_lines: Vec<(String, f64)> = [
        ("queued", job_counts.queued),
        ("running", job_counts.running),
        ("succeeded", job_counts.succeeded),
        ("failed", job_counts.failed),
    ]
    .iter()
    .map(|(s, n)| (format!("{{status=\"{s}\"}}"), *n as f64))
    .collect();
    metric("imitate_jobs", "gauge", "Jobs by status (database-wide).", &jobs_lines);
    let process = format!("{{process=\"{}\"}}", super::telemetry::process_name());
    metric(
        "imitate_workers_busy",
        "gauge",
        "Workers of this process running a job now.",
        &[(process.clone(), state.busy_workers() as f64)],
    );
    let searches = state.service().search_stats();
    metric(
        "imitate_episode_searches_running",
        "gauge",
        "Episode searches (requests and practice jobs) running in this process now.",
        &[(process.clone(), searches.running as f64)],
    );
    let gave_up: Vec<(String, f64)> =
        [("cancelled", searches.cancelled), ("time_limit", searches.time_limit), ("node_budget", searches.node_budget)]
            .iter()
            .map(|(reason, n)| {
                (format!("{{process=\"{}\",reason=\"{reason}\"}}", super::telemetry::process_name()), *n as f64)
            })
            .collect();
    metric(
        "imitate_episode_searches_given_up_total",
        "counter",
        "Episode searches of this process that gave up: their client disconnected (cancelled), the planning time limit passed, or the node budget ran out.",
        &gave_up,
    );
    if let Some((groups, writes, running, committing)) = state.service().db().group_stats() {
        metric(
            "imitate_sqlite_group_commits_total",
            "counter",
            "SQLite: transactions the committer of this process committed, each holding the writes of the requests that arrived meanwhile.",
            &[(process.clone(), groups as f64)],
        );
        metric(
            "imitate_sqlite_group_commit_writes_total",
            "counter",
            "SQLite: request writes (episodes, rewards) those transactions held; over imitate_sqlite_group_commits_total, the mean group.",
            &[(process.clone(), writes as f64)],
        );
        metric(
            "imitate_sqlite_group_commit_seconds_total",
            "counter",
            "SQLite: seconds the committer of this process spent, by phase: running the writes' statements, committing (the fsync).",
            &[
                (format!("{{process=\"{}\",phase=\"statements\"}}", super::telemetry::process_name()), running),
                (format!("{{process=\"{}\",phase=\"commit\"}}", super::telemetry::process_name()), committing),
            ],
        );
    }
    metric(
        "imitate_metrics_scrape_seconds",
        "gauge",
        "Time taken to gather these metrics.",
        &[(process, started.elapsed().as_secs_f64())],
    );
    let mut response = out.into_response();
    response
        .headers_mut()
        .insert(header::CONTENT_TYPE, HeaderValue::from_static("text/plain; version=0.0.4; charset=utf-8"));
    Ok(response)
}

async fn list_catalog(State(state): State<AppState>) -> Json<Vec<TaskSummary<'static>>> {
    Json(state.service().catalog().tasks().iter().map(TaskSummary::from).collect())
}

async fn get_catalog_task(
    State(state): State<AppState>,
    ApiPath(id): ApiPath<String>,
) -> Result<Json<&'static Task>, ApiError> {
    state.service().catalog().get(&id).map(Json).ok_or_else(|| ApiError::NotFound(format!("no catalog task {id:?}")))
}

/// Stores a domain file: 201 when new, 200 when the same file was stored before (or is the
/// household's).
async fn create_domain(
    State(state): State<AppState>,
    _: WriteAccess,
    ApiJson(file): ApiJson<Value>,
) -> Result<(StatusCode, Json<views::Domain>), ApiError> {
    let (row, created) = state.service().create_domain(file).await?;
    Ok((if created { StatusCode::CREATED } else { StatusCode::OK }, Json(views::Domain::from(row))))
}

async fn list_domains(
    State(state): State<AppState>,
    ApiQuery(page): ApiQuery<Page>,
) -> Result<Json<Vec<views::Domain>>, ApiError> {
    let (after, limit) = page.checked()?;
    Ok(Json(state.service().domains(after, limit).await?.into_iter().map(views::Domain::from).collect()))
}

async fn get_domain(State(state): State<AppState>, ApiPath(id): ApiPath<i64>) -> Result<Json<views::Domain>, ApiError> {
    Ok(Json(views::Domain::from(state.service().domain(id).await?)))
}

async fn create_learner(
    State(state): State<AppState>,
    _: WriteAccess,
    ApiJson(request): ApiJson<CreateLearner>,
) -> Result<(StatusCode, Json<views::Learner>), ApiError> {
    Ok((StatusCode::CREATED, Json(state.service().create_learner(request).await?)))
}

async fn list_learners(
    State(state): State<AppState>,
    ApiQuery(page): ApiQuery<Page>,
) -> Result<Json<Vec<views::Learner>>, ApiError> {
    let (after, limit) = page.checked()?;
    Ok(Json(state.service().learners(after, limit).await?))
}

async fn get_learner(
    State(state): State<AppState>,
    ApiPath(id): ApiPath<i64>,
) -> Result<Json<views::Learner>, ApiError> {
    Ok(Json(state.service().learner(id).await?))
}

async fn get_progress(State(state): State<AppState>, ApiPath(id): ApiPath<i64>) -> Result<Json<Progress>, ApiError> {
    Ok(Json(state.service().progress(id).await?))
}

async fn create_episode(
    State(state): State<AppState>,
    _: WriteAccess,
    ApiPath(id): ApiPath<i64>,
    ApiJson(request): ApiJson<CreateEpisode>,
) -> Result<(StatusCode, Json<views::Episode>), ApiError> {
    let (episode, _) = state.service().create_episode(id, request, None).await?;
    Ok((StatusCode::CREATED, Json(episode)))
}

async fn list_episodes(
    State(state): State<AppState>,
    ApiPath(id): ApiPath<i64>,
    ApiQuery(page): ApiQuery<Page>,
) -> Result<Json<Vec<views::Episode>>, ApiError> {
    let (after, limit) = page.checked()?;
    Ok(Json(state.service().episodes(id, after, limit).await?))
}

async fn start_practice(
    State(state): State<AppState>,
    _: WriteAccess,
    ApiPath(id): ApiPath<i64>,
    ApiJson(request): ApiJson<StartPractice>,
) -> Result<(StatusCode, Json<views::Job>), ApiError> {
    Ok((StatusCode::ACCEPTED, Json(state.service().start_practice(id, request).await?)))
}

async fn list_networks(
    State(state): State<AppState>,
    ApiPath(id): ApiPath<i64>,
) -> Result<Json<Vec<views::NetworkVersion>>, ApiError> {
    Ok(Json(state.service().network_versions(id).await?))
}

async fn get_network(
    State(state): State<AppState>,
    ApiPath((id, version)): ApiPath<(i64, i64)>,
) -> Result<Json<views::NetworkVersion>, ApiError> {
    Ok(Json(state.service().network_version(id, version).await?))
}

async fn export_network(
    State(state): State<AppState>,
    ApiPath((id, version)): ApiPath<(i64, i64)>,
) -> Result<Response, ApiError> {
    let weights = state.service().network_file(id, version).await?;
    let disposition = format!("attachment; filename=\"learner-{id}-network-{version}.json\"");
    let mut response = Response::new(Body::from(weights));
    let headers = response.headers_mut();
    headers.insert(header::CONTENT_TYPE, HeaderValue::from_static("application/json"));
    if let Ok(value) = HeaderValue::from_str(&disposition) {
        headers.insert(header::CONTENT_DISPOSITION, value);
    }
    Ok(response)
}

async fn create_task(
    State(state): State<AppState>,
    _: WriteAccess,
    ApiJson(request): ApiJson<CreateTask>,
) -> Result<(StatusCode, Json<views::Task>), ApiError> {
    Ok((StatusCode::CREATED, Json(state.service().create_task(request).await?)))
}

async fn list_tasks(
    State(state): State<AppState>,
    ApiQuery(page): ApiQuery<Page>,
) -> Result<Json<Vec<views::Task>>, ApiError> {
    let (after, limit) = page.checked()?;
    Ok(Json(state.service().tasks(after, limit).await?))
}

async fn get_task(State(state): State<AppState>, ApiPath(id): ApiPath<i64>) -> Result<Json<views::Task>, ApiError> {
    Ok(Json(views::Task::from(state.service().task(id).await?)))
}

async fn get_episode(
    State(state): State<AppState>,
    ApiPath(id): ApiPath<i64>,
) -> Result<Json<views::Episode>, ApiError> {
    Ok(Json(state.service().episode(id).await?))
}

async fn post_reward(
    State(state): State<AppState>,
    _: WriteAccess,
    ApiPath(id): ApiPath<i64>,
    ApiJson(request): ApiJson<PostReward>,
) -> Result<Json<RewardOutcome>, ApiError> {
    Ok(Json(state.service().post_reward(id, request).await?))
}

/// Job filters and pagination.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct JobQuery {
    #[serde(default)]
    learner_id: Option<i64>,
    #[serde(default)]
    status: Option<JobStatus>,
    #[serde(default)]
    after: i64,
    #[serde(default = "default_limit")]
    limit: i64,
}

async fn list_jobs(
    State(state): State<AppState>,
    ApiQuery(q): ApiQuery<JobQuery>,
) -> Result<Json<Vec<views::Job>>, ApiError> {
    let (after, limit) = Page { after: q.after, limit: q.limit }.checked()?;
    Ok(Json(state.service().jobs(q.learner_id, q.status, after, limit).await?))
}

async fn get_job(State(state): State<AppState>, ApiPath(id): ApiPath<i64>) -> Result<Json<views::Job>, ApiError> {
    Ok(Json(state.service().job(id).await?))
}

async fn no_route(uri: Uri) -> ApiError {
    ApiError::NoRoute(uri.path().to_owned())
}

async fn method_not_allowed() -> ApiError {
    ApiError::MethodNotAllowed
}
