//! What a learner has learned: network versions, training targets, learned policies, failed
//! attempts, and the progress events that record how it got there.

use serde::Serialize;
use sqlx::any::AnyRow;
use sqlx::{AnyConnection, Row};

use super::{StorageError, from_json, now_ms, to_json};
use crate::learning::StoredTarget;
use crate::learning::derivation::PathPair;
use crate::network::{DistanceNetwork, NetworkError};
use crate::world::Action;

/// A network version without its weights.
#[derive(Debug, Clone, Serialize)]
pub struct NetworkVersionRow {
    /// The version number.
    pub version: i64,
    /// The version it was retrained from.
    pub parent_version: Option<i64>,
    /// The retraining job that wrote it.
    pub job_id: Option<i64>,
    /// Training statistics.
    pub stats: serde_json::Value,
    /// When it was written.
    pub created_at: i64,
}

fn version_row(row: &AnyRow) -> Result<NetworkVersionRow, StorageError> {
    Ok(NetworkVersionRow {
        version: row.try_get("version")?,
        parent_version: row.try_get("parent_version")?,
        job_id: row.try_get("job_id")?,
        stats: from_json("network stats", row.try_get("stats")?)?,
        created_at: row.try_get("created_at")?,
    })
}

/// Stores a network version.
pub async fn insert_version(
    conn: &mut AnyConnection,
    learner_id: i64,
    version: i64,
    parent_version: Option<i64>,
    job_id: Option<i64>,
    network: &DistanceNetwork,
    stats: &serde_json::Value,
) -> Result<(), StorageError> {
    sqlx::query(
        "INSERT INTO network_versions (learner_id, version, parent_version, job_id, weights, stats, created_at)
         VALUES ($1, $2, $3, $4, $5, $6, $7)",
    )
    .bind(learner_id)
    .bind(version)
    .bind(parent_version)
    .bind(job_id)
    .bind(to_json(network))
    .bind(to_json(stats))
    .bind(now_ms())
    .execute(conn)
    .await?;
    Ok(())
}

/// A learner's versions, oldest first.
pub async fn list_versions(conn: &mut AnyConnection, learner_id: i64) -> Result<Vec<NetworkVersionRow>, StorageError> {
    let rows = sqlx::query(
        "SELECT version, parent_version, job_id, stats, created_at FROM network_versions
         WHERE learner_id = $1 ORDER BY version",
    )
    .bind(learner_id)
    .fetch_all(conn)
    .await?;
    rows.iter().map(version_row).collect()
}

/// One version's metadata.
pub async fn get_version(
    conn: &mut AnyConnection,
    learner_id: i64,
    version: i64,
) -> Result<Option<NetworkVersionRow>, StorageError> {
    let r = sqlx::query(
        "SELECT version, parent_version, job_id, stats, created_at FROM network_versions
         WHERE learner_id = $1 AND version = $2",
    )
    .bind(learner_id)
    .bind(version)
    .fetch_optional(conn)
    .await?;
    r.as_ref().map(version_row).transpose()
}

/// One version's weights, as stored JSON (what export hands out).
pub async fn weights_json(
    conn: &mut AnyConnection,
    learner_id: i64,
    version: i64,
) -> Result<Option<String>, StorageError> {
    Ok(sqlx::query_scalar("SELECT weights FROM network_versions WHERE learner_id = $1 AND version = $2")
        .bind(learner_id)
        .bind(version)
        .fetch_optional(conn)
        .await?)
}

/// One version's network.
pub async fn network(
    conn: &mut AnyConnection,
    learner_id: i64,
    version: i64,
) -> Result<Option<DistanceNetwork>, StorageError> {
    let Some(weights) = weights_json(conn, learner_id, version).await? else { return Ok(None) };
    match DistanceNetwork::from_json(&weights) {
        Ok(network) => Ok(Some(network)),
        Err(NetworkError::EncodingVersion { found, expected }) => Err(StorageError::OtherEncoding { found, expected }),
        // Anything else is what a malformed document would give: say so the same way.
        Err(_) => from_json("network weights", &weights).map(Some),
    }
}

/// Every accepted target of a learner, by input key as bytes: the order a retraining fits
/// them in, and so part of what makes it reproducible. Sorted here, not by the database,
/// whose text order is its collation's (PostgreSQL's need not be SQLite's byte order).
pub async fn targets(conn: &mut AnyConnection, learner_id: i64) -> Result<Vec<StoredTarget>, StorageError> {
    let rows = sqlx::query("SELECT input_key, target FROM training_targets WHERE learner_id = $1")
        .bind(learner_id)
        .fetch_all(conn)
        .await?;
    let mut keyed = rows
        .iter()
        .map(|r| Ok((r.try_get::<String, _>("input_key")?, r.try_get::<f64, _>("target")?)))
        .collect::<Result<Vec<_>, StorageError>>()?;
    keyed.sort_unstable_by(|a, b| a.0.as_bytes().cmp(b.0.as_bytes()));
    Ok(keyed
        .into_iter()
        .map(|(key, value)| {
            let active = key.split(',').filter(|s| !s.is_empty()).filter_map(|s| s.parse().ok()).collect();
            StoredTarget { active, value }
        })
        .collect())
}

/// How many targets a learner has.
pub async fn count_targets(conn: &mut AnyConnection, learner_id: i64) -> Result<i64, StorageError> {
    Ok(sqlx::query_scalar("SELECT COUNT(*) FROM training_targets WHERE learner_id = $1")
        .bind(learner_id)
        .fetch_one(conn)
        .await?)
}

/// Adds or overwrites targets, accepted by `version`.
pub async fn upsert_targets(
    conn: &mut AnyConnection,
    learner_id: i64,
    version: i64,
    targets: &[StoredTarget],
) -> Result<(), StorageError> {
    for t in targets {
        let key = t.active.iter().map(u32::to_string).collect::<Vec<_>>().join(",");
        sqlx::query(
            "INSERT INTO training_targets (learner_id, input_key, target, network_version) VALUES ($1, $2, $3, $4)
             ON CONFLICT (learner_id, input_key) DO UPDATE SET target = excluded.target,
                 network_version = excluded.network_version",
        )
        .bind(learner_id)
        .bind(key)
        .bind(t.value)
        .bind(version)
        .execute(&mut *conn)
        .await?;
    }
    Ok(())
}

/// A learned policy as stored.
#[derive(Debug, Clone)]
pub struct LearnedRow {
    /// The task.
    pub task_id: i64,
    /// What the policy earned.
    pub reward: f64,
    /// Its actions.
    pub actions: Vec<Action>,
    /// Its state pairs.
    pub path: Vec<PathPair>,
    /// The version that last wrote it: the one whose verification it passed (or, for a
    /// greedy reward, the version that planned it).
    pub network_version: i64,
}

/// Every learned policy of a learner.
pub async fn learned(conn: &mut AnyConnection, learner_id: i64) -> Result<Vec<LearnedRow>, StorageError> {
    let rows = sqlx::query("SELECT * FROM learned_policies WHERE learner_id = $1 ORDER BY task_id")
        .bind(learner_id)
        .fetch_all(conn)
        .await?;
    rows.iter()
        .map(|r| {
            Ok(LearnedRow {
                task_id: r.try_get("task_id")?,
                reward: r.try_get("reward")?,
                actions: from_json("learned actions", r.try_get("actions")?)?,
                path: from_json("learned path", r.try_get("path")?)?,
                network_version: r.try_get("network_version")?,
            })
        })
        .collect()
}

/// The reward of one task's learned policy, if it has one.
pub async fn learned_reward(
    conn: &mut AnyConnection,
    learner_id: i64,
    task_id: i64,
) -> Result<Option<f64>, StorageError> {
    Ok(sqlx::query_scalar("SELECT reward FROM learned_policies WHERE learner_id = $1 AND task_id = $2")
        .bind(learner_id)
        .bind(task_id)
        .fetch_optional(conn)
        .await?)
}

/// Adds a task's learned policy, or replaces the stored one by one that earns at least as
/// much; or, with `lowered_from`, by one that earns less, if the stored one still earns
/// `lowered_from` (the best a trade gave up). False, and nothing changed, when the stored
/// policy stays.
pub async fn upsert_learned(
    conn: &mut AnyConnection,
    learner_id: i64,
    policy: &LearnedRow,
    lowered_from: Option<f64>,
) -> Result<bool, StorageError> {
    // Without `lowered_from` only a rise replaces. Two statements rather than one binding an
    // optional float: sqlx's `Any` driver sends a missing f64 to PostgreSQL as a float4, and
    // a statement first prepared that way then refuses an f64 ("incorrect binary data
    // format").
    let lowering = lowered_from.map(|_| format!("{UPSERT_LEARNED} OR learned_policies.reward = $7"));
    let query = sqlx::query(lowering.as_deref().unwrap_or(UPSERT_LEARNED))
        .bind(learner_id)
        .bind(policy.task_id)
        .bind(policy.reward)
        .bind(to_json(&policy.actions))
        .bind(to_json(&policy.path))
        .bind(policy.network_version);
    let query = match lowered_from {
        Some(from) => query.bind(from),
        None => query,
    };
    let done = query.execute(conn).await?;
    Ok(done.rows_affected() == 1)
}

/// [`upsert_learned`]'s statement: a learned policy, replacing the task's only if its
/// reward is no lower.
pub(crate) const UPSERT_LEARNED: &str =
    "INSERT INTO learned_policies (learner_id, task_id, reward, actions, path, network_version)
     VALUES ($1, $2, $3, $4, $5, $6)
     ON CONFLICT (learner_id, task_id) DO UPDATE SET reward = excluded.reward, actions = excluded.actions,
         path = excluded.path, network_version = excluded.network_version
     WHERE excluded.reward >= learned_policies.reward";

/// An improvement that failed verification, as stored.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FailedAttemptRow {
    /// The task (its row id: the service gives learning its learner's key for it).
    pub task_id: i64,
    /// The better policy's actions.
    pub actions: Vec<Action>,
    /// The network version at which learning it failed.
    pub version: u64,
}

/// Every failed attempt of a learner.
pub async fn failed_attempts(conn: &mut AnyConnection, learner_id: i64) -> Result<Vec<FailedAttemptRow>, StorageError> {
    let rows = sqlx::query("SELECT task_id, actions, network_version FROM failed_attempts WHERE learner_id = $1")
        .bind(learner_id)
        .fetch_all(conn)
        .await?;
    // In the order of the primary key as bytes, whatever the database's collation.
    let mut keyed = rows
        .iter()
        .map(|r| {
            let actions: String = r.try_get("actions")?;
            Ok((r.try_get::<i64, _>("task_id")?, actions, r.try_get::<i64, _>("network_version")?))
        })
        .collect::<Result<Vec<_>, StorageError>>()?;
    keyed.sort_unstable_by(|a, b| (a.0, a.1.as_bytes(), a.2).cmp(&(b.0, b.1.as_bytes(), b.2)));
    keyed
        .into_iter()
        .map(|(task_id, actions, version)| {
            Ok(FailedAttemptRow { task_id, actions: from_json("failed actions", &actions)?, version: version as u64 })
        })
        .collect()
}

/// Records a failed attempt (once).
pub async fn insert_failed_attempt(
    conn: &mut AnyConnection,
    learner_id: i64,
    task_id: i64,
    actions: &[Action],
    version: i64,
) -> Result<(), StorageError> {
    sqlx::query(
        "INSERT INTO failed_attempts (learner_id, task_id, actions, network_version) VALUES ($1, $2, $3, $4)
         ON CONFLICT DO NOTHING",
    )
    .bind(learner_id)
    .bind(task_id)
    .bind(to_json(&actions))
    .bind(version)
    .execute(conn)
    .await?;
    Ok(())
}

/// One progress event.
#[derive(Debug, Clone, Serialize)]
pub struct ProgressEvent {
    /// When (ms since the epoch).
    pub at: i64,
    /// What happened: `derivation`, `retraining`, `version`.
    pub kind: String,
    /// The details.
    pub data: serde_json::Value,
}

/// Records a progress event.
pub async fn insert_event(
    conn: &mut AnyConnection,
    learner_id: i64,
    kind: &str,
    data: &serde_json::Value,
) -> Result<(), StorageError> {
    sqlx::query("INSERT INTO progress_events (learner_id, at, kind, data) VALUES ($1, $2, $3, $4)")
        .bind(learner_id)
        .bind(now_ms())
        .bind(kind)
        .bind(to_json(data))
        .execute(conn)
        .await?;
    Ok(())
}

/// The latest `limit` progress events of a learner, oldest first.
pub async fn events(conn: &mut AnyConnection, learner_id: i64, limit: i64) -> Result<Vec<ProgressEvent>, StorageError> {
    let rows = sqlx::query(
        "SELECT * FROM (SELECT * FROM progress_events WHERE learner_id = $1 ORDER BY id DESC LIMIT $2) latest ORDER BY id",
    )
    .bind(learner_id)
    .bind(limit)
    .fetch_all(conn)
    .await?;
    rows.iter()
        .map(|r| {
            Ok(ProgressEvent {
                at: r.try_get("at")?,
                kind: r.try_get("kind")?,
                data: from_json("progress event", r.try_get("data")?)?,
            })
        })
        .collect()
}
