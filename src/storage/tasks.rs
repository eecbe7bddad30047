//! The `tasks` table.

use serde::Serialize;
use sqlx::any::AnyRow;
use sqlx::{AnyConnection, Row};

use super::{StorageError, from_json, now_ms, to_json};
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
    /// The task itself.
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

fn row(row: &AnyRow) -> Result<TaskRow, StorageError> {
    Ok(TaskRow {
        id: row.try_get("id")?,
        name: row.try_get("name")?,
        catalog_id: row.try_get("catalog_id")?,
        task: from_json("task", row.try_get("spec")?)?,
        created_at: row.try_get("created_at")?,
    })
}

/// Inserts a task.
pub async fn insert(conn: &mut AnyConnection, task: &Task, catalog_id: Option<&str>) -> Result<TaskRow, StorageError> {
    let r = sqlx::query("INSERT INTO tasks (name, catalog_id, spec, created_at) VALUES ($1, $2, $3, $4) RETURNING *")
        .bind(&task.id)
        .bind(catalog_id)
        .bind(to_json(task))
        .bind(now_ms())
        .fetch_one(conn)
        .await?;
    row(&r)
}

/// One task.
pub async fn get(conn: &mut AnyConnection, id: i64) -> Result<Option<TaskRow>, StorageError> {
    let r = sqlx::query("SELECT * FROM tasks WHERE id = $1").bind(id).fetch_optional(conn).await?;
    r.as_ref().map(row).transpose()
}

/// A page of tasks, by id.
pub async fn list(conn: &mut AnyConnection, after: i64, limit: i64) -> Result<Vec<TaskRow>, StorageError> {
    let rows = sqlx::query("SELECT * FROM tasks WHERE id > $1 ORDER BY id LIMIT $2")
        .bind(after)
        .bind(limit)
        .fetch_all(conn)
        .await?;
    rows.iter().map(row).collect()
}

/// The first stored task made from a catalog instance.
pub async fn find_catalog(conn: &mut AnyConnection, catalog_id: &str) -> Result<Option<TaskRow>, StorageError> {
    let r = sqlx::query("SELECT * FROM tasks WHERE catalog_id = $1 ORDER BY id LIMIT 1")
        .bind(catalog_id)
        .fetch_optional(conn)
        .await?;
    r.as_ref().map(row).transpose()
}
