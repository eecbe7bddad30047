//! The `learners` table.

use serde::Serialize;
use sqlx::any::AnyRow;
use sqlx::{AnyConnection, Row};

use std::sync::Arc;

use super::domains::{self, DomainRow, HOUSEHOLD_ID};
use super::{StorageError, from_json, now_ms, to_json};
use crate::domain::Domain;
use crate::learning::{Counters, LearningConfig};
use crate::world::{AgentSpec, AgentSpecFile};

/// One stored learner.
#[derive(Debug, Clone, Serialize)]
pub struct LearnerRow {
    /// Its id.
    pub id: i64,
    /// A name for people.
    pub name: String,
    /// Its domain's id ([`HOUSEHOLD_ID`] for the built-in household): every task it
    /// practises is of that domain.
    pub domain_id: i64,
    /// Its domain, shown by its name (`domain_name`, for people: ids name domains, and two
    /// may share a name).
    #[serde(rename = "domain_name", serialize_with = "domain_name")]
    pub domain: Arc<Domain>,
    /// Its actions (of its domain) and their costs.
    pub agent: AgentSpec,
    /// Its hyper-parameters.
    pub config: LearningConfig,
    /// The seed of its network's initial weights and of its searches.
    pub seed: u64,
    /// The current network version.
    pub network_version: i64,
    /// Table 4.1's counters, with the training steps and practical experiences counted
    /// from the episodes.
    pub counters: Counters,
    /// Exploratory episodes handed out so far.
    pub explorations: i64,
    /// When it was created (ms since the epoch).
    pub created_at: i64,
}

fn domain_name<S: serde::Serializer>(domain: &Arc<Domain>, serializer: S) -> Result<S::Ok, S::Error> {
    serializer.serialize_str(&domain.name)
}

/// What every read of learners selects: the learner and its domain's file beside it.
const SELECT: &str =
    "SELECT learners.*, domains.spec AS domain_spec FROM learners LEFT JOIN domains ON domains.id = learners.domain_id";

fn row(row: &AnyRow, domain: Option<Arc<Domain>>) -> Result<LearnerRow, StorageError> {
    let domain = match domain {
        Some(domain) => domain,
        None => domains::of_row(row)?,
    };
    let agent: AgentSpecFile = from_json("learner agent", row.try_get("agent")?)?;
    let agent = AgentSpec::in_domain(&domain, agent.actions)
        .map_err(|e| StorageError::OutOfDomain { what: "learner agent", message: e.to_string() })?;
    let mut counters: Counters = from_json("learner counters", row.try_get("counters")?)?;
    // Training steps (episodes handed out) and p (rewarded episodes) change with every
    // request: they are counted in their own columns as episodes and rewards are written,
    // and the stored counters' copies are only what a job last wrote.
    counters.steps = row.try_get::<i64, _>("episodes_handed_out")? as u64;
    counters.practical_experiences = row.try_get::<i64, _>("episodes_rewarded")? as u64;
    Ok(LearnerRow {
        id: row.try_get("id")?,
        name: row.try_get("name")?,
        domain_id: row.try_get::<Option<i64>, _>("domain_id")?.unwrap_or(HOUSEHOLD_ID),
        domain,
        agent,
        config: from_json("learner config", row.try_get("config")?)?,
        seed: row.try_get::<i64, _>("seed")? as u64,
        network_version: row.try_get("network_version")?,
        counters,
        explorations: row.try_get("explorations")?,
        created_at: row.try_get("created_at")?,
    })
}

/// Inserts a learner of `domain` at network version 0.
pub async fn insert(
    conn: &mut AnyConnection,
    domain: &DomainRow,
    name: &str,
    agent: &AgentSpec,
    config: &LearningConfig,
    seed: u64,
) -> Result<LearnerRow, StorageError> {
    let r = sqlx::query(
        "INSERT INTO learners (name, agent, config, seed, network_version, counters, explorations, created_at, domain_id)
         VALUES ($1, $2, $3, $4, 0, $5, 0, $6, $7) RETURNING *",
    )
    .bind(name)
    .bind(to_json(agent))
    .bind(to_json(config))
    .bind(seed as i64)
    .bind(to_json(&Counters::default()))
    .bind(now_ms())
    .bind((domain.id != HOUSEHOLD_ID).then_some(domain.id))
    .fetch_one(conn)
    .await?;
    row(&r, Some(domain.domain.clone()))
}

/// One learner.
pub async fn get(conn: &mut AnyConnection, id: i64) -> Result<Option<LearnerRow>, StorageError> {
    let r = sqlx::query(&format!("{SELECT} WHERE learners.id = $1")).bind(id).fetch_optional(conn).await?;
    r.as_ref().map(|r| row(r, None)).transpose()
}

/// A page of learners, by id.
pub async fn list(conn: &mut AnyConnection, after: i64, limit: i64) -> Result<Vec<LearnerRow>, StorageError> {
    let rows = sqlx::query(&format!("{SELECT} WHERE learners.id > $1 ORDER BY learners.id LIMIT $2"))
        .bind(after)
        .bind(limit)
        .fetch_all(conn)
        .await?;
    rows.iter().map(|r| row(r, None)).collect()
}

/// How many learners there are.
pub async fn count(conn: &mut AnyConnection) -> Result<i64, StorageError> {
    Ok(sqlx::query_scalar("SELECT COUNT(*) FROM learners").fetch_one(conn).await?)
}

/// Sets the counters (a job that writes no version).
pub async fn set_counters(conn: &mut AnyConnection, id: i64, counters: &Counters) -> Result<(), StorageError> {
    sqlx::query("UPDATE learners SET counters = $2 WHERE id = $1")
        .bind(id)
        .bind(to_json(counters))
        .execute(conn)
        .await?;
    Ok(())
}

/// Moves the learner from version `base` to `version`, with its counters; false (and
/// nothing written) if its version is no longer `base`: someone else moved it on.
pub async fn advance_version(
    conn: &mut AnyConnection,
    id: i64,
    base: i64,
    version: i64,
    counters: &Counters,
) -> Result<bool, StorageError> {
    let done =
        sqlx::query("UPDATE learners SET network_version = $3, counters = $4 WHERE id = $1 AND network_version = $2")
            .bind(id)
            .bind(base)
            .bind(version)
            .bind(to_json(counters))
            .execute(conn)
            .await?;
    Ok(done.rows_affected() == 1)
}
