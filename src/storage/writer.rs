//! The statements of a request's one write (an episode stored, a reward recorded), on the
//! connection of its transaction: sqlx's on PostgreSQL, the SQLite committer's own on SQLite.
//!
//! The service writes each request's logic once, against [`Writer`]. On PostgreSQL a
//! statement is the table module's own function; on SQLite it runs on the committer's
//! rusqlite connection, in the committer's thread, with no hand-off to another thread per
//! statement (see [`super::group`] for why that mattered). Both arms run the same SQL text
//! (the table modules' constants; SQLite binds their `$n` by name, as sqlx does) and decode
//! rows with the same functions ([`super::columns`]). The SQLite arm never waits: a
//! [`Writer`] future on SQLite is ready the first time it is polled.

use rusqlite::ToSql;
use sqlx::AnyConnection;

use super::columns::Columns;
use super::episodes::{self, EpisodeRow, PreparedEpisode};
use super::jobs::{self, JobKind, JobRow};
use super::networks::{self, LearnedRow};
use super::tasks::{self, TaskRow};
use super::{Backend, Lock, StorageError, dialect, now_ms, to_json};
use crate::world::Action;

/// The connection a request's write runs on.
pub enum Writer<'c> {
    /// A transaction of sqlx's own (PostgreSQL; SQLite only in tests of this module).
    Sqlx {
        /// Its connection.
        conn: &'c mut AnyConnection,
        /// Its backend, for what the dialects do apart (locks).
        backend: Backend,
    },
    /// The SQLite committer's connection, inside its group's transaction and the write's
    /// savepoint.
    Sqlite(&'c mut rusqlite::Connection),
}

impl std::fmt::Debug for Writer<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Writer::Sqlx { backend, .. } => f.debug_struct("Writer::Sqlx").field("backend", backend).finish(),
            Writer::Sqlite(_) => f.write_str("Writer::Sqlite"),
        }
    }
}

impl Writer<'_> {
    /// [`episodes::insert_prepared`].
    pub async fn insert_episode(&mut self, prepared: &PreparedEpisode) -> Result<Option<EpisodeRow>, StorageError> {
        let conn = match self {
            Writer::Sqlx { conn, .. } => return episodes::insert_prepared(conn, prepared).await,
            Writer::Sqlite(conn) => &**conn,
        };
        let e = &prepared.episode;
        let created_at = now_ms();
        let id = query_optional(
            conn,
            episodes::INSERT,
            &[
                &e.learner_id,
                &e.task_id,
                &e.mode.as_str(),
                &e.network_version,
                &e.sigma,
                &(e.search_seed as i64),
                &prepared.actions,
                &prepared.path,
                &prepared.greedy_actions,
                &e.total_cost,
                &(e.nodes_expanded as i64),
                &e.job_id,
                &created_at,
                &e.exploration,
            ],
            |r| r.int("id"),
        )?;
        let Some(id) = id else { return Ok(None) };
        execute(conn, episodes::COUNT_HANDED_OUT, &[&e.learner_id, &e.exploration.unwrap_or(-1)])?;
        if execute(conn, episodes::COUNT_OF_TASK, &[&e.learner_id, &e.task_id, &id])? == 0 {
            execute(conn, episodes::FIRST_OF_TASK, &[&e.learner_id, &e.task_id, &id])?;
        }
        Ok(Some(EpisodeRow { id, planned: e.clone(), reward: None, rewarded_at: None, created_at }))
    }

    /// [`episodes::get`].
    pub async fn episode(&mut self, id: i64) -> Result<Option<EpisodeRow>, StorageError> {
        match self {
            Writer::Sqlx { conn, .. } => episodes::get(conn, id).await,
            Writer::Sqlite(conn) => query_optional(conn, episodes::GET, &[&id], |r| episodes::row(r)),
        }
    }

    /// [`tasks::get`].
    pub async fn task(&mut self, id: i64) -> Result<Option<TaskRow>, StorageError> {
        match self {
            Writer::Sqlx { conn, .. } => tasks::get(conn, id).await,
            Writer::Sqlite(conn) => {
                query_optional(conn, &format!("{} WHERE tasks.id = $1", tasks::SELECT), &[&id], |r| tasks::row(r, None))
            }
        }
    }

    /// [`episodes::set_reward`].
    pub async fn set_reward(&mut self, id: i64, reward: f64) -> Result<bool, StorageError> {
        let conn = match self {
            Writer::Sqlx { conn, .. } => return episodes::set_reward(conn, id, reward).await,
            Writer::Sqlite(conn) => &**conn,
        };
        if execute(conn, episodes::SET_REWARD, &[&id, &reward, &now_ms()])? == 0 {
            return Ok(false);
        }
        execute(conn, episodes::KEEP_POLICY_REWARD, &[&id])?;
        Ok(true)
    }

    /// [`episodes::count_reward`].
    pub async fn count_reward(&mut self, learner_id: i64) -> Result<(), StorageError> {
        match self {
            Writer::Sqlx { conn, .. } => episodes::count_reward(conn, learner_id).await,
            Writer::Sqlite(conn) => execute(conn, episodes::COUNT_REWARD, &[&learner_id]).map(|_| ()),
        }
    }

    /// [`episodes::reward_context`].
    pub async fn reward_context(
        &mut self,
        learner_id: i64,
        task_id: i64,
        greedy_actions: &[Action],
    ) -> Result<(Option<f64>, Option<f64>, Option<i64>), StorageError> {
        match self {
            Writer::Sqlx { conn, .. } => episodes::reward_context(conn, learner_id, task_id, greedy_actions).await,
            Writer::Sqlite(conn) => {
                let row = query_optional(
                    conn,
                    episodes::REWARD_CONTEXT,
                    &[&learner_id, &task_id, &to_json(&greedy_actions)],
                    |r| Ok((r.opt_float("expected")?, r.opt_float("best")?, r.opt_int("version")?)),
                )?;
                // One row always: three scalar subqueries.
                Ok(row.unwrap_or((None, None, None)))
            }
        }
    }

    /// [`super::Database::lock`]: SQLite's group transaction already holds the one write lock.
    pub async fn lock(&mut self, lock: Lock) -> Result<(), StorageError> {
        match self {
            Writer::Sqlx { conn, backend } => dialect::lock(conn, *backend, lock).await,
            Writer::Sqlite(_) => Ok(()),
        }
    }

    /// [`networks::upsert_learned`] of a rise (no `lowered_from`).
    pub async fn upsert_learned(&mut self, learner_id: i64, policy: &LearnedRow) -> Result<bool, StorageError> {
        match self {
            Writer::Sqlx { conn, .. } => networks::upsert_learned(conn, learner_id, policy, None).await,
            Writer::Sqlite(conn) => {
                let changed = execute(
                    conn,
                    networks::UPSERT_LEARNED,
                    &[
                        &learner_id,
                        &policy.task_id,
                        &policy.reward,
                        &to_json(&policy.actions),
                        &to_json(&policy.path),
                        &policy.network_version,
                    ],
                )?;
                Ok(changed == 1)
            }
        }
    }

    /// [`jobs::find_queued`].
    pub async fn find_queued(
        &mut self,
        learner_id: i64,
        kind: JobKind,
        subject: &str,
    ) -> Result<Option<JobRow>, StorageError> {
        match self {
            Writer::Sqlx { conn, .. } => jobs::find_queued(conn, learner_id, kind, subject).await,
            Writer::Sqlite(conn) => {
                query_optional(conn, jobs::FIND_QUEUED, &[&learner_id, &kind.as_str(), &subject], |r| jobs::row(r))
            }
        }
    }

    /// [`jobs::replace_queued_payload`].
    pub async fn replace_queued_payload(
        &mut self,
        id: i64,
        payload: &serde_json::Value,
    ) -> Result<Option<JobRow>, StorageError> {
        match self {
            Writer::Sqlx { conn, .. } => jobs::replace_queued_payload(conn, id, payload).await,
            Writer::Sqlite(conn) => {
                query_optional(conn, jobs::REPLACE_QUEUED_PAYLOAD, &[&id, &to_json(payload)], |r| jobs::row(r))
            }
        }
    }

    /// [`jobs::enqueue`].
    pub async fn enqueue(
        &mut self,
        learner_id: i64,
        kind: JobKind,
        subject: Option<&str>,
        payload: &serde_json::Value,
        max_attempts: i64,
    ) -> Result<JobRow, StorageError> {
        match self {
            Writer::Sqlx { conn, .. } => jobs::enqueue(conn, learner_id, kind, subject, payload, max_attempts).await,
            Writer::Sqlite(conn) => {
                // SQLite's clock is this process's (`dialect::clock_ms`).
                let now = now_ms();
                let params: [&dyn ToSql; 7] = [
                    &learner_id,
                    &kind.as_str(),
                    &subject,
                    &to_json(payload),
                    &max_attempts,
                    &jobs::MAX_TAKEOVERS,
                    &now,
                ];
                query_optional(conn, jobs::ENQUEUE, &params, |r| jobs::row(r))?
                    .ok_or(StorageError::Sqlite(rusqlite::Error::QueryReturnedNoRows))
            }
        }
    }
}

#[cfg(test)]
impl Writer<'_> {
    /// A statement of the tests' own, with integer parameters.
    pub(crate) async fn execute(&mut self, sql: &str, params: &[i64]) -> Result<u64, StorageError> {
        match self {
            Writer::Sqlx { conn, .. } => {
                let mut query = sqlx::query(sql);
                for p in params {
                    query = query.bind(*p);
                }
                Ok(query.execute(&mut **conn).await?.rows_affected())
            }
            Writer::Sqlite(conn) => {
                let params: Vec<&dyn ToSql> = params.iter().map(|p| p as &dyn ToSql).collect();
                Ok(execute(conn, sql, &params)? as u64)
            }
        }
    }
}

/// The names of the parameters [`statement`] binds, `$1` first: the most any statement of
/// the table modules takes (the episode insert's 14) and some to spare.
const PARAMETER_NAMES: [&str; 16] =
    ["$1", "$2", "$3", "$4", "$5", "$6", "$7", "$8", "$9", "$10", "$11", "$12", "$13", "$14", "$15", "$16"];

/// A cached statement of `sql` with `params` bound: `params[i]` to `$i+1`, by name, as sqlx
/// binds them (SQLite numbers named parameters in the order they first appear, which need
/// not be theirs). A parameter the statement does not name is left out.
fn statement<'c>(
    conn: &'c rusqlite::Connection,
    sql: &str,
    params: &[&dyn ToSql],
) -> Result<rusqlite::CachedStatement<'c>, StorageError> {
    let mut statement = conn.prepare_cached(sql)?;
    if params.len() > PARAMETER_NAMES.len() {
        return Err(StorageError::Sqlite(rusqlite::Error::InvalidParameterCount(params.len(), PARAMETER_NAMES.len())));
    }
    for (name, value) in PARAMETER_NAMES.iter().zip(params) {
        if let Some(index) = statement.parameter_index(name)? {
            statement.raw_bind_parameter(index, value)?;
        }
    }
    Ok(statement)
}

/// Runs a statement that returns no rows; how many rows it changed.
fn execute(conn: &rusqlite::Connection, sql: &str, params: &[&dyn ToSql]) -> Result<usize, StorageError> {
    Ok(statement(conn, sql, params)?.raw_execute()?)
}

/// Runs a statement and decodes its first row, if it returns one.
fn query_optional<T>(
    conn: &rusqlite::Connection,
    sql: &str,
    params: &[&dyn ToSql],
    decode: impl FnOnce(&rusqlite::Row<'_>) -> Result<T, StorageError>,
) -> Result<Option<T>, StorageError> {
    let mut statement = statement(conn, sql, params)?;
    let mut rows = statement.raw_query();
    let first = match rows.next()? {
        Some(row) => Some(decode(row)?),
        None => None,
    };
    // A statement that writes (RETURNING) is stepped to its end before it is reset.
    while rows.next()?.is_some() {}
    Ok(first)
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use serde_json::json;

    use super::super::episodes::{EpisodeMode, NewEpisode};
    use super::super::{Database, domains, learners, test_database};
    use super::*;
    use crate::learning::LearningConfig;
    use crate::task::catalog::Catalog;
    use crate::world::AgentSpec;

    /// Runs `work` as a request's write ([`Database::transact`]: on SQLite the committer's
    /// own connection, on PostgreSQL sqlx's).
    async fn write<T: Send + 'static>(
        db: &Database,
        work: impl for<'c> Fn(Writer<'c>) -> super::super::BoxFuture<'c, Result<T, StorageError>> + Send + Sync + 'static,
    ) -> T {
        db.transact(work).await.expect("the write commits")
    }

    async fn insert(db: &Database, prepared: &Arc<PreparedEpisode>) -> Option<EpisodeRow> {
        let prepared = Arc::clone(prepared);
        write(db, move |mut w| {
            let p = Arc::clone(&prepared);
            Box::pin(async move { w.insert_episode(&p).await })
        })
        .await
    }

    /// What the request writes store reads back the same through sqlx's rows (every read of
    /// the service), field by field: an episode (its seed past `i64::MAX` included), the
    /// learner's counts its insert moved (a statement that names `$2` before `$1`), its
    /// reward, the task with its domain, and a derivation job queued and replaced.
    #[tokio::test(flavor = "multi_thread", worker_threads = 2)]
    async fn the_writes_read_back_as_sqlx_reads_them() {
        let dir = tempfile::tempdir().expect("temp dir");
        let db = test_database(dir.path()).await;
        let task = Catalog::builtin().get("trash-metal").expect("a catalog task").clone();
        let (learner, task) = {
            let mut tx = db.write().await.expect("tx");
            let household = domains::DomainRow::household();
            let config = LearningConfig::default();
            let learner = learners::insert(&mut tx, &household, "l", &AgentSpec::imitator(), &config, 1).await;
            let task = tasks::insert(&mut tx, &task, Some("trash-metal"), domains::HOUSEHOLD_ID).await;
            let (learner, task) = (learner.expect("learner"), task.expect("task"));
            tx.commit().await.expect("commit");
            (learner.id, task.id)
        };
        let prepared = Arc::new(PreparedEpisode::new(NewEpisode {
            learner_id: learner,
            task_id: task,
            mode: EpisodeMode::Explore,
            network_version: 0,
            sigma: 0.25,
            search_seed: u64::MAX - 3,
            exploration: Some(4),
            actions: Vec::new(),
            path: Vec::new(),
            greedy_actions: Vec::new(),
            total_cost: 1.5,
            nodes_expanded: 7,
            job_id: None,
        }));
        let stored = insert(&db, &prepared).await.expect("stored");
        assert_eq!(insert(&db, &prepared).await.map(|e| e.id), None, "exploration 4 is taken");

        let mut conn = db.pool().acquire().await.expect("a connection");
        let read = episodes::get(&mut conn, stored.id).await.expect("read").expect("the episode");
        assert_eq!(format!("{read:?}"), format!("{stored:?}"));
        let id = stored.id;
        let through_writer = write(&db, move |mut w| Box::pin(async move { w.episode(id).await })).await;
        assert_eq!(format!("{through_writer:?}"), format!("{:?}", Some(&read)));
        let row = learners::get(&mut conn, learner).await.expect("read").expect("the learner");
        assert_eq!((row.explorations, row.counters.steps), (5, 1), "the learner's counts");

        let set = || write(&db, move |mut w| Box::pin(async move { w.set_reward(id, 0.75).await }));
        assert!(set().await, "the first reward is set");
        assert!(!set().await, "a second is not");
        let context =
            write(&db, move |mut w| Box::pin(async move { w.reward_context(learner, task, &[]).await })).await;
        assert_eq!(context, (Some(0.75), None, Some(0)), "the policy's reward, no learned best, version 0");
        let read = episodes::get(&mut conn, id).await.expect("read").expect("the episode");
        assert_eq!(read.reward, Some(0.75));

        let by_writer = write(&db, move |mut w| Box::pin(async move { w.task(task).await })).await.expect("the task");
        let by_pool = tasks::get(&mut conn, task).await.expect("read").expect("the task");
        assert_eq!(
            (by_writer.id, &by_writer.name, &by_writer.catalog_id, by_writer.domain_id, by_writer.created_at),
            (by_pool.id, &by_pool.name, &by_pool.catalog_id, by_pool.domain_id, by_pool.created_at)
        );
        assert_eq!(to_json(&by_writer.task), to_json(&by_pool.task));

        let queued = write(&db, move |mut w| {
            Box::pin(async move {
                let first = json!({ "episode_id": 1, "reward": 0.5 });
                w.enqueue(learner, JobKind::Derivation, Some("task:1"), &first, 3).await?;
                let found = w.find_queued(learner, JobKind::Derivation, "task:1").await?.expect("queued");
                w.replace_queued_payload(found.id, &json!({ "episode_id": 2, "reward": 0.9 })).await
            })
        })
        .await
        .expect("replaced");
        let read = jobs::get(&mut conn, queued.id).await.expect("read").expect("the job");
        assert_eq!(format!("{read:?}"), format!("{queued:?}"));
        assert_eq!(read.payload, json!({ "episode_id": 2, "reward": 0.9 }));
    }
}
