//! The routes and their handlers.

use axum::extract::{Path, State};
use axum::http::Uri;
use axum::routing::get;
use axum::{Json, Router};
use serde_json::{Value, json};

use super::{ApiError, AppState};
use crate::task::{Task, TaskSummary};

pub(super) fn router() -> Router<AppState> {
    Router::new()
        .route("/healthz", get(healthz))
        .route("/v1/catalog", get(list_catalog))
        .route("/v1/catalog/{id}", get(get_catalog_task))
        .fallback(no_route)
}

async fn healthz() -> Json<Value> {
    Json(json!({ "status": "ok" }))
}

async fn list_catalog(State(state): State<AppState>) -> Json<Vec<TaskSummary<'static>>> {
    Json(state.catalog().tasks().iter().map(TaskSummary::from).collect())
}

async fn get_catalog_task(
    State(state): State<AppState>,
    Path(id): Path<String>,
) -> Result<Json<&'static Task>, ApiError> {
    state.catalog().get(&id).map(Json).ok_or_else(|| ApiError::NotFound(format!("no catalog task {id:?}")))
}

async fn no_route(uri: Uri) -> ApiError {
    ApiError::NoRoute(uri.path().to_owned())
}
