//! The `tasks` table.

use serde::Serialize;
use sqlx::AnyConnection;

use std::sync::Arc;

use super::columns::Columns;
use super::domains::{self, HOUSEHOLD_ID};
use super::{StorageError, now_ms, to_json};
use crate::domain::Domain;
use crate::task::Task;

/// One stored task.
#[derive(Debug, Clone, Serialize)]
pub struct TaskRow {
    /// Its id.
    pub id: i64,
    /// The task's own name (the catalog id, or the client's).
    pub name: String,
    /// The catalog instance it came from, if any.
    pub catalog_id: Option<String>,
    /// Its domain's id ([`HOUSEHOLD_ID`] for the built-in household).
    pub domain_id: i64,
    /// The task itself, built in its domain.
    pub task: Task,
    /// When it was created (ms since the epoch).
    pub created_at: i64,
}

impl TaskRow {
    /// The task under its row id, for planning and executing an episode (whose errors name
    /// the task as clients know it), so that two tasks made from the same catalog instance
    /// are still two tasks. A learner restored for a job sees its tasks under keys of its
    /// own instead (`service::jobs`): row ids depend on what else the database holds.
    pub fn learning_task(&self) -> Task {
        let mut task = self.task.clone();
        task.id = self.id.to_string();
        task
    }
}

/// What every read of tasks selects: the task and its domain's file beside it.
pub(crate) const SELECT: &str =
    "SELECT tasks.*, domains.spec AS domain_spec FROM tasks LEFT JOIN domains ON domains.id = tasks.domain_id";

pub(crate) fn row(row: &impl Columns, domain: Option<Arc<Domain>>) -> Result<TaskRow, StorageError> {
    let domain = match domain {
        Some(domain) => domain,
        None => domains::of_row(row)?,
    };
    let task = Task::from_json_in(row.text("spec")?, &domain)
        .map_err(|message| StorageError::OutOfDomain { what: "task", message })?;
    Ok(TaskRow {
        id: row.int("id")?,
        name: row.text("name")?.to_owned(),
        catalog_id: row.opt_text("catalog_id")?.map(str::to_owned),
        domain_id: row.opt_int("domain_id")?.unwrap_or(HOUSEHOLD_ID),
        task,
        created_at: row.int("created_at")?,
    })
}

/// Inserts a task of the domain stored as `domain_id` ([`HOUSEHOLD_ID`]: the household);
/// the task was built in that domain.
pub async fn insert(
    conn: &mut AnyConnection,
    task: &Task,
    catalog_id: Option<&str>,
    domain_id: i64,
) -> Result<TaskRow, StorageError> {
    let r = sqlx::query(
        "INSERT INTO tasks (name, catalog_id, spec, created_at, domain_id) VALUES ($1, $2, $3, $4, $5) RETURNING *",
    )
    .bind(&task.id)
    .bind(catalog_id)
    .bind(to_json(task))
    .bind(now_ms())
    .bind((domain_id != HOUSEHOLD_ID).then_some(domain_id))
    .fetch_one(conn)
    .await?;
    row(&r, Some(task.environment.world().shared_domain().clone()))
}

/// One task.
pub async fn get(conn: &mut AnyConnection, id: i64) -> Result<Option<TaskRow>, StorageError> {
    let r = sqlx::query(&format!("{SELECT} WHERE tasks.id = $1")).bind(id).fetch_optional(conn).await?;
    r.as_ref().map(|r| row(r, None)).transpose()
}

/// A page of tasks, by id.
pub async fn list(conn: &mut AnyConnection, after: i64, limit: i64) -> Result<Vec<TaskRow>, StorageError> {
    let rows = sqlx::query(&format!("{SELECT} WHERE tasks.id > $1 ORDER BY tasks.id LIMIT $2"))
        .bind(after)
        .bind(limit)
        .fetch_all(conn)
        .await?;
    rows.iter().map(|r| row(r, None)).collect()
}

/// The first stored task made from a catalog instance.
pub async fn find_catalog(conn: &mut AnyConnection, catalog_id: &str) -> Result<Option<TaskRow>, StorageError> {
    let r = sqlx::query(&format!("{SELECT} WHERE tasks.catalog_id = $1 ORDER BY tasks.id LIMIT 1"))
        .bind(catalog_id)
        .fetch_optional(conn)
        .await?;
    r.as_ref().map(|r| row(r, None)).transpose()
}
