//! The `jobs` table: the queue of off-line work and its leases.
//!
//! A worker claims a job by taking its lease (`lease_owner`, `lease_until`) and renews the
//! lease while it works. Every later write of the job checks that the worker still owns an
//! unexpired lease, so a stale worker whose lease ran out (whether or not the job was taken
//! over yet) cannot overwrite anyone's work. A job whose lease ran out (its worker died) is
//! taken over by the next claim; takeovers are counted apart from attempts, which count the
//! job's own failures, and have their own, higher limit ([`MAX_TAKEOVERS`]) on those in a
//! row without progress. Derivation and
//! retraining jobs of one learner run one at a time, so its network versions form a line;
//! practice jobs only plan episodes and post rewards, so they run beside them.

use serde::Serialize;
use sqlx::{AnyConnection, Row};

use super::columns::Columns;
use super::{Backend, Lock, StorageError, dialect, from_json, to_json};

/// What a job does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum JobKind {
    /// Derive distance targets from a better policy (§4.5).
    Derivation,
    /// Retrain the network on the targets and verify (Fig. 4.2).
    Retraining,
    /// Run episodes of catalog tasks against the built-in simulator.
    Practice,
}

impl JobKind {
    /// The stored spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            JobKind::Derivation => "derivation",
            JobKind::Retraining => "retraining",
            JobKind::Practice => "practice",
        }
    }

    fn parse(text: &str) -> Result<Self, StorageError> {
        serde_json::from_value(serde_json::Value::String(text.to_owned()))
            .map_err(|source| StorageError::Corrupt { what: "job kind", source })
    }
}

/// Where a job is in its life.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum JobStatus {
    /// Waiting for a worker (or for its retry time).
    Queued,
    /// A worker holds its lease.
    Running,
    /// Done, with a result.
    Succeeded,
    /// Given up, with an error.
    Failed,
}

impl JobStatus {
    /// The stored spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            JobStatus::Queued => "queued",
            JobStatus::Running => "running",
            JobStatus::Succeeded => "succeeded",
            JobStatus::Failed => "failed",
        }
    }

    /// Every status.
    pub const ALL: [JobStatus; 4] = [JobStatus::Queued, JobStatus::Running, JobStatus::Succeeded, JobStatus::Failed];

    fn parse(text: &str) -> Result<Self, StorageError> {
        serde_json::from_value(serde_json::Value::String(text.to_owned()))
            .map_err(|source| StorageError::Corrupt { what: "job status", source })
    }
}

/// One stored job.
#[derive(Debug, Clone, Serialize)]
pub struct JobRow {
    /// Its id.
    pub id: i64,
    /// The learner it works for.
    pub learner_id: i64,
    /// What it does.
    pub kind: JobKind,
    /// What it is about (`task:ID` for derivations).
    pub subject: Option<String>,
    /// Where it is.
    pub status: JobStatus,
    /// Its input.
    pub payload: serde_json::Value,
    /// Its output, once succeeded.
    pub result: Option<serde_json::Value>,
    /// The last error.
    pub error: Option<String>,
    /// How far it got, while running.
    pub progress: Option<serde_json::Value>,
    /// Attempts so far: the running one and those that failed. A takeover after the lease
    /// of a dead worker ran out continues the attempt it interrupted and does not count.
    pub attempts: i64,
    /// Attempts allowed.
    pub max_attempts: i64,
    /// How often the job was taken over from a worker whose lease ran out.
    pub takeovers: i64,
    /// Takeovers in a row without progress allowed: after this many, the next worker
    /// whose lease runs out on it fails the job.
    pub max_takeovers: i64,
    /// Takeovers since the job last wrote progress.
    #[serde(skip)]
    pub stalled_takeovers: i64,
    /// Not to be claimed before (ms since the epoch): the retry backoff.
    pub run_after: i64,
    /// The worker holding the lease.
    pub lease_owner: Option<String>,
    /// When the lease ends.
    pub lease_until: Option<i64>,
    /// When it was queued.
    pub created_at: i64,
    /// When it first started.
    pub started_at: Option<i64>,
    /// When it succeeded or failed.
    pub finished_at: Option<i64>,
}

pub(crate) fn row(r: &impl Columns) -> Result<JobRow, StorageError> {
    Ok(JobRow {
        id: r.int("id")?,
        learner_id: r.int("learner_id")?,
        kind: JobKind::parse(r.text("kind")?)?,
        subject: r.opt_text("subject")?.map(str::to_owned),
        status: JobStatus::parse(r.text("status")?)?,
        payload: from_json("job payload", r.text("payload")?)?,
        result: r.opt_text("result")?.map(|t| from_json("job result", t)).transpose()?,
        error: r.opt_text("error")?.map(str::to_owned),
        progress: r.opt_text("progress")?.map(|t| from_json("job progress", t)).transpose()?,
        attempts: r.int("attempts")?,
        max_attempts: r.int("max_attempts")?,
        takeovers: r.int("takeovers")?,
        max_takeovers: r.int("max_takeovers")?,
        stalled_takeovers: r.int("stalled_takeovers")?,
        run_after: r.int("run_after")?,
        lease_owner: r.opt_text("lease_owner")?.map(str::to_owned),
        lease_until: r.opt_int("lease_until")?,
        created_at: r.int("created_at")?,
        started_at: r.opt_int("started_at")?,
        finished_at: r.opt_int("finished_at")?,
    })
}

/// Whether another derivation or retraining job of job `j`'s learner holds a live lease
/// (at time `$1`): one such job runs per learner at a time, so that its versions form a line.
const LEARNING_JOB_RUNS: &str = "SELECT 1 FROM jobs o WHERE o.learner_id = j.learner_id AND o.id <> j.id
    AND o.kind <> 'practice' AND o.status = 'running' AND o.lease_until >= $1";

/// How many takeovers in a row without progress a job allows: more than its attempts (3 for
/// every job the service queues), since a takeover means its worker died, not that it
/// failed. Workers that die on the same job this often before it moves on are more likely
/// its victims than bystanders; a job that writes progress in between (a long practice) is
/// never given up for its workers' deaths alone.
pub const MAX_TAKEOVERS: i64 = 10;

/// [`enqueue`]'s statement.
pub(crate) const ENQUEUE: &str =
    "INSERT INTO jobs (learner_id, kind, subject, status, payload, attempts, max_attempts, takeovers,
                       max_takeovers, run_after, created_at)
     VALUES ($1, $2, $3, 'queued', $4, 0, $5, 0, $6, $7, $7) RETURNING *";
/// [`find_queued`]'s statement.
pub(crate) const FIND_QUEUED: &str =
    "SELECT * FROM jobs WHERE learner_id = $1 AND kind = $2 AND status = 'queued' AND subject = $3 ORDER BY id LIMIT 1";
/// [`replace_queued_payload`]'s statement.
pub(crate) const REPLACE_QUEUED_PAYLOAD: &str =
    "UPDATE jobs SET payload = $2 WHERE id = $1 AND status = 'queued' RETURNING *";

/// Queues a job; `subject` names what it is about (e.g. `task:12`), `max_attempts` how often
/// it may fail; it may be taken over [`MAX_TAKEOVERS`] times.
pub async fn enqueue(
    conn: &mut AnyConnection,
    learner_id: i64,
    kind: JobKind,
    subject: Option<&str>,
    payload: &serde_json::Value,
    max_attempts: i64,
) -> Result<JobRow, StorageError> {
    let now = dialect::clock_ms(&mut *conn).await?;
    let r = sqlx::query(ENQUEUE)
        .bind(learner_id)
        .bind(kind.as_str())
        .bind(subject)
        .bind(to_json(payload))
        .bind(max_attempts)
        .bind(MAX_TAKEOVERS)
        .bind(now)
        .fetch_one(conn)
        .await?;
    row(&r)
}

/// The queued job of this kind and subject, if any (the oldest).
pub async fn find_queued(
    conn: &mut AnyConnection,
    learner_id: i64,
    kind: JobKind,
    subject: &str,
) -> Result<Option<JobRow>, StorageError> {
    let r = sqlx::query(FIND_QUEUED).bind(learner_id).bind(kind.as_str()).bind(subject).fetch_optional(conn).await?;
    r.as_ref().map(row).transpose()
}

/// Replaces a queued job's payload (a better episode for the same derivation).
pub async fn replace_queued_payload(
    conn: &mut AnyConnection,
    id: i64,
    payload: &serde_json::Value,
) -> Result<Option<JobRow>, StorageError> {
    let r = sqlx::query(REPLACE_QUEUED_PAYLOAD).bind(id).bind(to_json(payload)).fetch_optional(conn).await?;
    r.as_ref().map(row).transpose()
}

/// One job.
pub async fn get(conn: &mut AnyConnection, id: i64) -> Result<Option<JobRow>, StorageError> {
    let r = sqlx::query("SELECT * FROM jobs WHERE id = $1").bind(id).fetch_optional(conn).await?;
    r.as_ref().map(row).transpose()
}

/// A page of jobs, by id, optionally of one learner and one status.
pub async fn list(
    conn: &mut AnyConnection,
    learner_id: Option<i64>,
    status: Option<JobStatus>,
    after: i64,
    limit: i64,
) -> Result<Vec<JobRow>, StorageError> {
    let rows = sqlx::query(
        "SELECT * FROM jobs WHERE ($1 IS NULL OR learner_id = $1) AND ($2 IS NULL OR status = $2) AND id > $3
         ORDER BY id LIMIT $4",
    )
    .bind(learner_id)
    .bind(status.map(JobStatus::as_str))
    .bind(after)
    .bind(limit)
    .fetch_all(conn)
    .await?;
    rows.iter().map(row).collect()
}

/// Claims the next job that may run now, taking its lease for `lease_ms`: a queued job
/// whose retry time has come (a new attempt), or a running one whose lease expired (a
/// takeover: its worker died, which is no failure of the job's, so its attempts stay as
/// they are). A job taken over `max_takeovers` times already is marked failed instead.
/// Run it inside a [`super::Database::write`] transaction.
pub async fn claim(conn: &mut AnyConnection, worker: &str, lease_ms: i64) -> Result<Option<JobRow>, StorageError> {
    let row_lock = dialect::claim_row_lock(conn);
    let candidates = |kinds: &str| {
        format!(
            "SELECT * FROM jobs j
             WHERE ((j.status = 'queued' AND j.run_after <= $1) OR (j.status = 'running' AND j.lease_until < $1))
               AND {kinds}
             ORDER BY CASE WHEN j.kind = 'retraining' THEN 0 ELSE 1 END, j.id
             LIMIT 1{row_lock}"
        )
    };
    let any_job = candidates(&format!("(j.kind = 'practice' OR NOT EXISTS ({LEARNING_JOB_RUNS}))"));
    let practice_only = candidates("j.kind = 'practice'");
    let mut query = &any_job;
    loop {
        let now = dialect::clock_ms(&mut *conn).await?;
        let candidate = sqlx::query(query).bind(now).fetch_optional(&mut *conn).await?;
        let Some(candidate) = candidate.as_ref().map(row).transpose()? else {
            return Ok(None);
        };
        // Where several processes claim at once (PostgreSQL), two may each see no learning
        // job of a learner running and take two of its jobs: whoever claims a derivation or
        // retraining holds the learner's lock and looks again under it. One that finds the
        // lock taken (a reward post or a job's final write holds it a moment) leaves the
        // job for a later claim and looks for a practice job instead, which needs no lock.
        if candidate.kind != JobKind::Practice && Backend::of(conn) == Backend::Postgres {
            let exclusive = dialect::try_lock(conn, Lock::Learner(candidate.learner_id)).await?
                && sqlx::query_scalar::<_, i64>(&format!(
                    "SELECT COUNT(*) FROM jobs j WHERE j.id = $2 AND EXISTS ({LEARNING_JOB_RUNS})"
                ))
                .bind(now)
                .bind(candidate.id)
                .fetch_one(&mut *conn)
                .await?
                    == 0;
            if !exclusive {
                // Practice candidates never come back here: no loop.
                query = &practice_only;
                continue;
            }
        }
        let taken_over = candidate.status == JobStatus::Running;
        let given_up = if taken_over {
            (candidate.stalled_takeovers >= candidate.max_takeovers).then(|| {
                let mut error = format!(
                    "gave up: {} workers in a row lost their lease on it before it made progress (crashed, killed, \
                     or cut off from the database); the job may be what brings them down",
                    candidate.stalled_takeovers + 1
                );
                if let Some(last) = &candidate.error {
                    error.push_str(&format!("; its last error: {last}"));
                }
                error
            })
        } else {
            // `fail` marks a job failed at its last attempt, so a queued job never gets here
            // unless its limit was lowered by hand.
            (candidate.attempts >= candidate.max_attempts).then(|| {
                let error = candidate.error.as_deref().unwrap_or("no error recorded");
                format!("gave up after {} attempts: {error}", candidate.attempts)
            })
        };
        if let Some(error) = given_up {
            tracing::warn!(job = candidate.id, %error, "job failed");
            sqlx::query(
                "UPDATE jobs SET status = 'failed', error = $2, lease_owner = NULL, lease_until = NULL,
                     finished_at = $3 WHERE id = $1",
            )
            .bind(candidate.id)
            .bind(error)
            .bind(now)
            .execute(&mut *conn)
            .await?;
            continue;
        }
        if taken_over {
            tracing::warn!(
                job = candidate.id,
                owner = ?candidate.lease_owner,
                takeovers = candidate.takeovers + 1,
                "lease expired: taking the job over (not counted as a failed attempt)"
            );
        }
        // A takeover continues the attempt its dead worker had begun: it counts as a
        // takeover, not as an attempt.
        let r = sqlx::query(
            "UPDATE jobs SET status = 'running', lease_owner = $2, lease_until = $3,
                 attempts = attempts + CASE WHEN $5 THEN 0 ELSE 1 END,
                 takeovers = takeovers + CASE WHEN $5 THEN 1 ELSE 0 END,
                 stalled_takeovers = stalled_takeovers + CASE WHEN $5 THEN 1 ELSE 0 END,
                 started_at = COALESCE(started_at, $4) WHERE id = $1 RETURNING *",
        )
        .bind(candidate.id)
        .bind(worker)
        .bind(now + lease_ms)
        .bind(now)
        .bind(taken_over)
        .fetch_one(&mut *conn)
        .await?;
        return row(&r).map(Some);
    }
}

/// Claims job `id` itself, if it may run now and no other derivation or retraining job of
/// its learner holds a live lease: what a practice job does to run the chain its own reward
/// set off, in order. A queued job whose retry time has come is a new attempt; a running
/// one whose lease expired (its worker died, or it was this worker's, lost in a stall) is a
/// takeover, counted as [`claim`] counts it, within [`MAX_TAKEOVERS`]. `None` if it may not
/// be claimed now. Run it inside a [`super::Database::write_for`] transaction that holds the
/// learner's lock.
pub async fn claim_queued(
    conn: &mut AnyConnection,
    id: i64,
    worker: &str,
    lease_ms: i64,
) -> Result<Option<JobRow>, StorageError> {
    let now = dialect::clock_ms(&mut *conn).await?;
    let claimed = sqlx::query(
        "UPDATE jobs SET status = 'running', lease_owner = $2, lease_until = $3,
             attempts = attempts + CASE WHEN status = 'running' THEN 0 ELSE 1 END,
             takeovers = takeovers + CASE WHEN status = 'running' THEN 1 ELSE 0 END,
             stalled_takeovers = stalled_takeovers + CASE WHEN status = 'running' THEN 1 ELSE 0 END,
             started_at = COALESCE(started_at, $4)
         WHERE id = $1
           AND ((status = 'queued' AND run_after <= $4 AND attempts < max_attempts)
                OR (status = 'running' AND lease_until < $4 AND stalled_takeovers < max_takeovers))
           AND NOT EXISTS (
               SELECT 1 FROM jobs o WHERE o.learner_id = jobs.learner_id AND o.id <> jobs.id
                   AND o.kind <> 'practice' AND o.status = 'running' AND o.lease_until >= $4)
         RETURNING *",
    )
    .bind(id)
    .bind(worker)
    .bind(now + lease_ms)
    .bind(now)
    .fetch_optional(conn)
    .await?;
    claimed.as_ref().map(row).transpose()
}

/// Extends the lease; false if the worker no longer owns it.
pub async fn renew(conn: &mut AnyConnection, id: i64, worker: &str, lease_ms: i64) -> Result<bool, StorageError> {
    let now = dialect::clock_ms(&mut *conn).await?;
    let done = sqlx::query(
        "UPDATE jobs SET lease_until = $3 WHERE id = $1 AND lease_owner = $2 AND status = 'running' AND lease_until >= $4",
    )
    .bind(id)
    .bind(worker)
    .bind(now + lease_ms)
    .bind(now)
    .execute(conn)
    .await?;
    Ok(done.rows_affected() == 1)
}

/// Records how far a job got, which also ends a run of takeovers without progress; false if
/// the worker no longer owns it.
pub async fn set_progress(
    conn: &mut AnyConnection,
    id: i64,
    worker: &str,
    progress: &serde_json::Value,
) -> Result<bool, StorageError> {
    let now = dialect::clock_ms(&mut *conn).await?;
    let done = sqlx::query(
        "UPDATE jobs SET progress = $3, stalled_takeovers = 0
         WHERE id = $1 AND lease_owner = $2 AND status = 'running' AND lease_until >= $4",
    )
    .bind(id)
    .bind(worker)
    .bind(to_json(progress))
    .bind(now)
    .execute(conn)
    .await?;
    Ok(done.rows_affected() == 1)
}

/// Marks a job succeeded; false if the worker no longer owns it (then roll back whatever
/// else the transaction wrote).
pub async fn succeed(
    conn: &mut AnyConnection,
    id: i64,
    worker: &str,
    result: &serde_json::Value,
) -> Result<bool, StorageError> {
    let now = dialect::clock_ms(&mut *conn).await?;
    let done = sqlx::query(
        "UPDATE jobs SET status = 'succeeded', result = $3, error = NULL, lease_owner = NULL, lease_until = NULL,
             finished_at = $4 WHERE id = $1 AND lease_owner = $2 AND status = 'running' AND lease_until >= $4",
    )
    .bind(id)
    .bind(worker)
    .bind(to_json(result))
    .bind(now)
    .execute(conn)
    .await?;
    Ok(done.rows_affected() == 1)
}

/// Records a failed attempt: queued again after `backoff_ms` while attempts remain, failed
/// otherwise. False if the worker no longer owns the lease.
pub async fn fail(
    conn: &mut AnyConnection,
    id: i64,
    worker: &str,
    error: &str,
    backoff_ms: i64,
) -> Result<bool, StorageError> {
    let now = dialect::clock_ms(&mut *conn).await?;
    let done = sqlx::query(
        "UPDATE jobs SET
             status = CASE WHEN attempts < max_attempts THEN 'queued' ELSE 'failed' END,
             run_after = $4 + $5,
             finished_at = CASE WHEN attempts < max_attempts THEN NULL ELSE $4 END,
             error = $3, lease_owner = NULL, lease_until = NULL
         WHERE id = $1 AND lease_owner = $2 AND status = 'running' AND lease_until >= $4",
    )
    .bind(id)
    .bind(worker)
    .bind(error)
    .bind(now)
    .bind(backoff_ms)
    .execute(conn)
    .await?;
    Ok(done.rows_affected() == 1)
}

/// Hands back every job `worker` holds (shutdown): a practice job and the chain job it runs
/// under the same name. Returns their ids.
pub async fn release_all_of(conn: &mut AnyConnection, worker: &str) -> Result<Vec<i64>, StorageError> {
    let now = dialect::clock_ms(&mut *conn).await?;
    let rows = sqlx::query(
        "UPDATE jobs SET status = 'queued', attempts = attempts - 1, lease_owner = NULL, lease_until = NULL
         WHERE lease_owner = $1 AND status = 'running' AND lease_until >= $2 RETURNING id",
    )
    .bind(worker)
    .bind(now)
    .fetch_all(conn)
    .await?;
    rows.iter().map(|r| Ok(r.try_get("id")?)).collect()
}

/// Hands a job back to the queue unfinished (shutdown): the attempt does not count.
pub async fn release(conn: &mut AnyConnection, id: i64, worker: &str) -> Result<bool, StorageError> {
    let now = dialect::clock_ms(&mut *conn).await?;
    let done = sqlx::query(
        "UPDATE jobs SET status = 'queued', attempts = attempts - 1, lease_owner = NULL, lease_until = NULL
         WHERE id = $1 AND lease_owner = $2 AND status = 'running' AND lease_until >= $3",
    )
    .bind(id)
    .bind(worker)
    .bind(now)
    .execute(conn)
    .await?;
    Ok(done.rows_affected() == 1)
}

/// How many jobs there are in each status, of one learner or of all.
pub async fn counts(conn: &mut AnyConnection, learner_id: Option<i64>) -> Result<Vec<(JobStatus, i64)>, StorageError> {
    let rows = sqlx::query(
        "SELECT status, COUNT(*) AS n FROM jobs WHERE ($1 IS NULL OR learner_id = $1) GROUP BY status ORDER BY status",
    )
    .bind(learner_id)
    .fetch_all(conn)
    .await?;
    rows.iter().map(|r| Ok((JobStatus::parse(r.try_get("status")?)?, r.try_get("n")?))).collect()
}

#[cfg(test)]
mod tests {
    use serde_json::json;

    use super::*;
    use crate::learning::LearningConfig;
    use crate::storage::domains::DomainRow;
    use crate::storage::{Database, learners};
    use crate::world::AgentSpec;

    async fn db_with_learner() -> (tempfile::TempDir, Database, i64) {
        let dir = tempfile::tempdir().expect("temp dir");
        let db = crate::storage::test_database(dir.path()).await;
        let mut tx = db.write().await.expect("tx");
        let learner = learners::insert(
            &mut tx,
            &DomainRow::household(),
            "l",
            &AgentSpec::imitator(),
            &LearningConfig::default(),
            1,
        )
        .await
        .expect("learner");
        tx.commit().await.expect("commit");
        (dir, db, learner.id)
    }

    #[tokio::test]
    async fn a_stale_worker_cannot_overwrite_a_job_taken_over() {
        let (_dir, db, learner) = db_with_learner().await;
        let mut conn = db.write().await.expect("tx");
        let job = enqueue(&mut conn, learner, JobKind::Derivation, None, &json!({}), 3).await.expect("queued");
        // Worker A's lease ends at once: A is as good as dead.
        let a = claim(&mut conn, "A", -1).await.expect("claim").expect("a job");
        assert_eq!((a.id, a.attempts), (job.id, 1));
        let b = claim(&mut conn, "B", 60_000).await.expect("claim").expect("taken over");
        assert_eq!((b.id, b.attempts, b.takeovers, b.lease_owner.as_deref()), (job.id, 1, 1, Some("B")));
        assert!(!renew(&mut conn, job.id, "A", 60_000).await.expect("renew"), "A lost its lease");
        assert!(!succeed(&mut conn, job.id, "A", &json!({ "by": "A" })).await.expect("write"), "A is refused");
        assert!(!fail(&mut conn, job.id, "A", "late", 0).await.expect("write"), "A is refused");
        assert!(succeed(&mut conn, job.id, "B", &json!({ "by": "B" })).await.expect("write"));
        let done = get(&mut conn, job.id).await.expect("read").expect("there");
        assert_eq!((done.status, done.result), (JobStatus::Succeeded, Some(json!({ "by": "B" }))));
        conn.commit().await.expect("commit");
    }

    #[tokio::test]
    async fn one_learning_job_per_learner_runs_at_a_time_and_retraining_goes_first() {
        let (_dir, db, learner) = db_with_learner().await;
        let mut conn = db.write().await.expect("tx");
        let d1 = enqueue(&mut conn, learner, JobKind::Derivation, None, &json!({}), 3).await.expect("queued");
        let practice = enqueue(&mut conn, learner, JobKind::Practice, None, &json!({}), 3).await.expect("queued");
        let r = enqueue(&mut conn, learner, JobKind::Retraining, None, &json!({}), 3).await.expect("queued");
        let first = claim(&mut conn, "A", 60_000).await.expect("claim").expect("a job");
        assert_eq!(first.id, r.id, "retraining before derivation");
        let second = claim(&mut conn, "B", 60_000).await.expect("claim").expect("a job");
        assert_eq!(second.id, practice.id, "the derivation waits; practice runs beside the retraining");
        assert!(claim(&mut conn, "C", 60_000).await.expect("claim").is_none(), "nothing else may run");
        assert!(succeed(&mut conn, r.id, "A", &json!({})).await.expect("write"));
        let third = claim(&mut conn, "C", 60_000).await.expect("claim").expect("a job");
        assert_eq!(third.id, d1.id);
        conn.commit().await.expect("commit");
    }

    #[tokio::test]
    async fn a_job_that_progresses_between_its_workers_deaths_is_never_given_up() {
        let (_dir, db, learner) = db_with_learner().await;
        let mut conn = db.write().await.expect("tx");
        let job = enqueue(&mut conn, learner, JobKind::Practice, None, &json!({}), 3).await.expect("queued");
        // Three times its limit of workers die on it, each after a progress write.
        for n in 0..3 * MAX_TAKEOVERS {
            let worker = format!("w{n}");
            let taken = claim(&mut conn, &worker, 60_000).await.expect("claim").expect("taken (over)");
            assert_eq!((taken.id, taken.takeovers), (job.id, n));
            assert!(set_progress(&mut conn, job.id, &worker, &json!({ "done": n })).await.expect("write"));
            sqlx::query("UPDATE jobs SET lease_until = 0").execute(&mut *conn).await.expect("the worker dies");
        }
        // Then as many die before it moves on, and the next claim gives it up.
        for n in 0..MAX_TAKEOVERS {
            let taken = claim(&mut conn, "w", 60_000).await.expect("claim").expect("taken over");
            assert_eq!(taken.stalled_takeovers, n + 1);
            sqlx::query("UPDATE jobs SET lease_until = 0").execute(&mut *conn).await.expect("the worker dies");
        }
        assert!(claim(&mut conn, "w", 60_000).await.expect("claim").is_none());
        let failed = get(&mut conn, job.id).await.expect("read").expect("there");
        assert_eq!(failed.status, JobStatus::Failed);
        assert!(failed.error.as_deref().is_some_and(|e| e.contains("in a row")), "{:?}", failed.error);
        conn.commit().await.expect("commit");
    }

    /// PostgreSQL only (on SQLite a second writer waits for the first): while another
    /// transaction holds a learner's lock, a claim leaves that learner's derivation for later
    /// and takes its practice job, instead of claiming nothing.
    #[tokio::test]
    #[ignore = "needs PostgreSQL: scripts/test runs it on a throwaway cluster (IMITATE_TEST_POSTGRES)"]
    async fn a_claim_that_finds_the_learner_locked_takes_a_practice_job_instead() {
        let (_dir, db, learner) = db_with_learner().await;
        // Run where it means nothing, it says so rather than pass.
        assert_eq!(db.backend(), crate::storage::Backend::Postgres, "IMITATE_TEST_POSTGRES must name a server");
        let mut tx = db.write().await.expect("tx");
        let derivation = enqueue(&mut tx, learner, JobKind::Derivation, None, &json!({}), 3).await.expect("queued");
        let practice = enqueue(&mut tx, learner, JobKind::Practice, None, &json!({}), 3).await.expect("queued");
        tx.commit().await.expect("commit");
        let holder = db.write_for(Lock::Learner(learner)).await.expect("the learner's lock");
        let mut tx = db.write().await.expect("tx");
        let claimed = claim(&mut tx, "A", 60_000).await.expect("claim").expect("a job");
        tx.commit().await.expect("commit");
        assert_eq!(claimed.id, practice.id);
        holder.rollback().await.expect("released");
        let mut tx = db.write().await.expect("tx");
        let claimed = claim(&mut tx, "B", 60_000).await.expect("claim").expect("a job");
        tx.commit().await.expect("commit");
        assert_eq!(claimed.id, derivation.id, "once the lock is free");
    }

    #[tokio::test]
    async fn failures_back_off_and_end_failed_with_the_error() {
        let (_dir, db, learner) = db_with_learner().await;
        let mut conn = db.write().await.expect("tx");
        let job = enqueue(&mut conn, learner, JobKind::Derivation, None, &json!({}), 2).await.expect("queued");
        claim(&mut conn, "A", 60_000).await.expect("claim").expect("a job");
        assert!(fail(&mut conn, job.id, "A", "boom", 60_000).await.expect("write"));
        let retry = get(&mut conn, job.id).await.expect("read").expect("there");
        assert_eq!(retry.status, JobStatus::Queued);
        assert!(retry.run_after > crate::storage::now_ms() + 50_000, "backoff");
        assert!(claim(&mut conn, "A", 60_000).await.expect("claim").is_none(), "not before its retry time");
        sqlx::query("UPDATE jobs SET run_after = 0").execute(&mut *conn).await.expect("time passes");
        claim(&mut conn, "A", 60_000).await.expect("claim").expect("retried");
        assert!(fail(&mut conn, job.id, "A", "boom again", 0).await.expect("write"));
        let failed = get(&mut conn, job.id).await.expect("read").expect("there");
        assert_eq!(
            (failed.status, failed.error.as_deref(), failed.attempts),
            (JobStatus::Failed, Some("boom again"), 2)
        );
        conn.commit().await.expect("commit");
    }
}
