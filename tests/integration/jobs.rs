//! Jobs on a real database (SQLite, or PostgreSQL where the suite runs on it): a job that cannot succeed is retried after a backoff and then
//! marked failed with its error, which the API shows; a job whose worker died (its lease ran
//! out) is taken over without that counting as a failed attempt; a practice episode its
//! dead worker left without a reward is finished by the worker that takes the job over.

use std::time::Duration;

use crate::common::service::{create_catalog_task, create_learner, fresh_database, simulate, spawn, wait_for};
use imitate::learning::LearningConfig;
use imitate::storage::domains::DomainRow;
use imitate::storage::jobs::{self, JobKind, JobStatus};
use imitate::storage::{Database, learners};
use imitate::world::AgentSpec;
use serde_json::json;

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_failing_job_is_retried_then_marked_failed_with_its_error() {
    let server = spawn(1).await;
    let c = &server.client;
    let learner = create_learner(c, json!({})).await;
    // A second connection to the same file, as a second service process would have.
    let db = Database::open(&server.db).await.expect("opens");
    let mut tx = db.write().await.expect("tx");
    let job =
        jobs::enqueue(&mut tx, learner, JobKind::Derivation, None, &json!({ "episode_id": 4242, "reward": 1.0 }), 2)
            .await
            .expect("queued");
    tx.commit().await.expect("commit");
    let failed =
        wait_for(c, &format!("/v1/jobs/{}", job.id), Duration::from_secs(30), |j| j["status"] == "failed").await;
    assert_eq!(failed["attempts"], 2, "{failed}");
    assert!(failed["error"].as_str().is_some_and(|e| e.contains("episode 4242 is gone")), "{failed}");
    let progress = c.get_ok(&format!("/v1/learners/{learner}/progress")).await;
    assert_eq!(progress["jobs"]["failed"], 1);
}

/// A fresh database file with one learner.
async fn database_with_learner() -> (tempfile::TempDir, Database, i64) {
    let dir = tempfile::tempdir().expect("temp dir");
    let db = Database::open(&fresh_database(dir.path())).await.expect("opens");
    let mut tx = db.write().await.expect("tx");
    let learner =
        learners::insert(&mut tx, &DomainRow::household(), "l", &AgentSpec::imitator(), &LearningConfig::default(), 1)
            .await
            .expect("learner");
    tx.commit().await.expect("commit");
    (dir, db, learner.id)
}

/// A worker claims the next job and dies at once: its lease is already over when it commits.
async fn claim_and_die(db: &Database, worker: &str) -> Option<jobs::JobRow> {
    let mut tx = db.write().await.expect("tx");
    let job = jobs::claim(&mut tx, worker, -1).await.expect("claim");
    tx.commit().await.expect("commit");
    job
}

/// A live worker claims the next job.
async fn claim_live(db: &Database, worker: &str) -> Option<jobs::JobRow> {
    let mut tx = db.write().await.expect("tx");
    let job = jobs::claim(&mut tx, worker, 60_000).await.expect("claim");
    tx.commit().await.expect("commit");
    job
}

async fn fail_now(db: &Database, id: i64, worker: &str, error: &str) {
    let mut tx = db.write().await.expect("tx");
    assert!(jobs::fail(&mut tx, id, worker, error, 0).await.expect("fail"), "{worker} holds the lease");
    tx.commit().await.expect("commit");
}

async fn job(db: &Database, id: i64) -> jobs::JobRow {
    let mut conn = db.pool().acquire().await.expect("connection");
    jobs::get(&mut conn, id).await.expect("read").expect("the job")
}

#[tokio::test]
async fn a_job_abandoned_more_often_than_its_attempts_allow_is_still_taken_over_and_finished() {
    let (_dir, db, learner) = database_with_learner().await;
    let mut tx = db.write().await.expect("tx");
    let queued = jobs::enqueue(&mut tx, learner, JobKind::Practice, None, &json!({}), 3).await.expect("queued");
    tx.commit().await.expect("commit");
    // Five workers in a row are killed while running it (kill -9: no hand-back, the lease
    // just runs out), more than its 3 attempts.
    for n in 1..=5 {
        let taken = claim_and_die(&db, &format!("killed-{n}")).await;
        let taken = taken.unwrap_or_else(|| panic!("not claimable after {} abandonments", n - 1));
        assert_eq!((taken.id, taken.status), (queued.id, JobStatus::Running));
    }
    let stored = job(&db, queued.id).await;
    assert_eq!(stored.status, JobStatus::Running, "{stored:?}");
    let live = claim_live(&db, "live").await.expect("taken over once more");
    assert_eq!(live.id, queued.id);
    assert_eq!((live.attempts, live.takeovers), (1, 5), "abandonments are counted apart from attempts: {live:?}");
    let mut tx = db.write().await.expect("tx");
    assert!(jobs::succeed(&mut tx, queued.id, "live", &json!({ "done": true })).await.expect("succeed"));
    tx.commit().await.expect("commit");
    assert_eq!(job(&db, queued.id).await.status, JobStatus::Succeeded);
}

#[tokio::test]
async fn a_job_that_really_fails_still_fails_after_its_attempts_whatever_the_takeovers() {
    let (_dir, db, learner) = database_with_learner().await;
    let mut tx = db.write().await.expect("tx");
    let queued = jobs::enqueue(&mut tx, learner, JobKind::Derivation, None, &json!({}), 3).await.expect("queued");
    tx.commit().await.expect("commit");
    claim_and_die(&db, "killed-1").await.expect("claimed");
    claim_live(&db, "a").await.expect("taken over");
    fail_now(&db, queued.id, "a", "boom 1").await;
    claim_and_die(&db, "killed-2").await.expect("retried");
    claim_live(&db, "b").await.expect("taken over");
    fail_now(&db, queued.id, "b", "boom 2").await;
    assert_eq!(job(&db, queued.id).await.status, JobStatus::Queued, "one attempt left");
    claim_live(&db, "c").await.expect("the last attempt");
    fail_now(&db, queued.id, "c", "boom 3").await;
    let failed = job(&db, queued.id).await;
    assert_eq!(
        (failed.status, failed.attempts, failed.takeovers, failed.error.as_deref()),
        (JobStatus::Failed, 3, 2, Some("boom 3"))
    );
    assert!(claim_live(&db, "d").await.is_none(), "a failed job is not claimed");
}

#[tokio::test]
async fn a_job_that_keeps_killing_its_workers_fails_after_its_takeovers() {
    let (_dir, db, learner) = database_with_learner().await;
    let mut tx = db.write().await.expect("tx");
    let queued = jobs::enqueue(&mut tx, learner, JobKind::Retraining, None, &json!({}), 3).await.expect("queued");
    tx.commit().await.expect("commit");
    let limit = queued.max_takeovers;
    assert!(limit > queued.max_attempts, "takeovers have the higher limit: {queued:?}");
    // The first claim and `limit` takeovers, every one abandoned.
    for n in 0..=limit {
        claim_and_die(&db, &format!("killed-{n}")).await.unwrap_or_else(|| panic!("claim {n} of {limit}"));
    }
    assert!(claim_live(&db, "live").await.is_none(), "given up");
    let failed = job(&db, queued.id).await;
    assert_eq!((failed.status, failed.attempts, failed.takeovers), (JobStatus::Failed, 1, limit), "{failed:?}");
    let error = failed.error.unwrap_or_default();
    assert!(error.contains(&format!("{} workers", limit + 1)) && error.contains("lease"), "{error}");
}

/// What a practice job's worker does to run its chain job `id` itself.
async fn claim_chain_job(db: &Database, id: i64, worker: &str) -> Option<jobs::JobRow> {
    let mut tx = db.write().await.expect("tx");
    let job = jobs::claim_queued(&mut tx, id, worker, 60_000).await.expect("claim");
    tx.commit().await.expect("commit");
    job
}

/// A practice job resumed after a crash in the middle of its chain finds the chain job
/// running under a dead worker's lease: it must take it over itself, since with one worker
/// nobody else will (it waited for ever before).
#[tokio::test]
async fn a_practice_job_takes_over_its_chain_job_from_a_dead_worker() {
    let (_dir, db, learner) = database_with_learner().await;
    let mut tx = db.write().await.expect("tx");
    let chain = jobs::enqueue(&mut tx, learner, JobKind::Derivation, None, &json!({}), 3).await.expect("queued");
    tx.commit().await.expect("commit");
    claim_live(&db, "alive").await.expect("claimed");
    assert!(claim_chain_job(&db, chain.id, "practice").await.is_none(), "a live lease is respected");
    let mut tx = db.write().await.expect("tx");
    assert!(jobs::release(&mut tx, chain.id, "alive").await.expect("release"));
    tx.commit().await.expect("commit");
    claim_and_die(&db, "killed").await.expect("claimed, then its worker died");
    let taken = claim_chain_job(&db, chain.id, "practice").await.expect("taken over");
    assert_eq!((taken.status, taken.attempts, taken.takeovers), (JobStatus::Running, 1, 1), "{taken:?}");
    assert_eq!(taken.lease_owner.as_deref(), Some("practice"));
    assert!(claim_chain_job(&db, chain.id, "other").await.is_none(), "claimed once");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_practice_episode_left_without_its_reward_is_finished_by_the_takeover() {
    let server = spawn(1).await;
    let c = &server.client;
    let learner = create_learner(c, json!({})).await;
    let task = create_catalog_task(c, "simple-05").await;
    // The episode a practice job planned just before its worker was killed.
    let orphan = c
        .post_ok(&format!("/v1/learners/{learner}/episodes"), &json!({ "task_id": task, "mode": "exploit" }), 201)
        .await;
    let orphan_id = orphan["id"].as_i64().expect("id");
    let db = Database::open(&server.db).await.expect("opens");
    let mut tx = db.write().await.expect("tx");
    let payload = json!({ "task_ids": [task], "episodes": 2, "seed": 1 });
    let practice = jobs::enqueue(&mut tx, learner, JobKind::Practice, None, &payload, 3).await.expect("queued");
    // In the same transaction, so the server's worker never sees it queued: the job is the
    // dead worker's, its lease over, and the episode is the job's.
    sqlx::query(
        "UPDATE jobs SET status = 'running', attempts = 1, lease_owner = 'worker-dead', lease_until = 0,
             started_at = 0 WHERE id = $1",
    )
    .bind(practice.id)
    .execute(&mut *tx)
    .await
    .expect("abandoned");
    sqlx::query("UPDATE episodes SET job_id = $1 WHERE id = $2")
        .bind(practice.id)
        .bind(orphan_id)
        .execute(&mut *tx)
        .await
        .expect("the job's episode");
    tx.commit().await.expect("commit");

    let path = format!("/v1/jobs/{}", practice.id);
    let done = wait_for(c, &path, Duration::from_secs(60), |j| j["status"] == "succeeded").await;
    let finished = c.get_ok(&format!("/v1/episodes/{orphan_id}")).await;
    assert_eq!(finished["reward"], json!(simulate("simple-05", &orphan)), "{finished}");
    for episode in crate::common::service::all_episodes(c, learner).await {
        assert!(episode["reward"].is_number(), "every episode of the learner has its reward: {episode}");
    }
    assert_eq!((done["attempts"].as_i64(), done["takeovers"].as_i64()), (Some(1), Some(1)), "{done}");
}

/// The counts every request reads instead of scanning the history (episodes of the learner
/// and of each task, rewards, each policy's best reward) agree with the history they count,
/// after a practice job and a trainer wrote it side by side.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_counts_kept_per_request_agree_with_the_history() {
    let server = spawn(1).await;
    let c = &server.client;
    let learner = create_learner(c, json!({})).await;
    let metal = create_catalog_task(c, "trash-metal").await;
    let job = c
        .post_ok(
            &format!("/v1/learners/{learner}/practice"),
            &json!({ "episodes": 40, "catalog_ids": ["trash-metal", "simple-05"] }),
            202,
        )
        .await;
    for _ in 0..30 {
        let e = c.post_ok(&format!("/v1/learners/{learner}/episodes"), &json!({ "task_id": metal }), 201).await;
        let reward = simulate("trash-metal", &e);
        c.post_ok(&format!("/v1/episodes/{}/reward", e["id"]), &json!({ "reward": reward }), 200).await;
    }
    // One left without its reward.
    c.post_ok(&format!("/v1/learners/{learner}/episodes"), &json!({ "task_id": metal }), 201).await;
    wait_for(c, &format!("/v1/jobs/{}", job["id"]), Duration::from_secs(120), |j| j["status"] == "succeeded").await;

    let db = Database::open(&server.db).await.expect("opens");
    let mut conn = db.pool().acquire().await.expect("connection");
    let counted: (i64, i64) = sqlx::query_as("SELECT COUNT(*), COUNT(reward) FROM episodes WHERE learner_id = $1")
        .bind(learner)
        .fetch_one(&mut *conn)
        .await
        .expect("count");
    assert_eq!(counted, (71, 70));
    let shown = c.get_ok(&format!("/v1/learners/{learner}/progress")).await;
    assert_eq!((shown["episodes"].as_i64(), shown["practical_experiences"].as_i64()), (Some(71), Some(70)));
    let kept: Vec<(i64, i64, i64)> = sqlx::query_as(
        "SELECT task_id, episodes, last_episode_id FROM task_episodes WHERE learner_id = $1 ORDER BY task_id",
    )
    .bind(learner)
    .fetch_all(&mut *conn)
    .await
    .expect("read");
    let from_history: Vec<(i64, i64, i64)> = sqlx::query_as(
        "SELECT task_id, COUNT(*), MAX(id) FROM episodes WHERE learner_id = $1 GROUP BY task_id ORDER BY task_id",
    )
    .bind(learner)
    .fetch_all(&mut *conn)
    .await
    .expect("read");
    assert_eq!(kept, from_history);
    let best_kept: Vec<(i64, String, f64)> = sqlx::query_as(
        "SELECT task_id, actions, reward FROM policy_rewards WHERE learner_id = $1 ORDER BY task_id, reward, actions",
    )
    .bind(learner)
    .fetch_all(&mut *conn)
    .await
    .expect("read");
    let best_from_history: Vec<(i64, String, f64)> = sqlx::query_as(
        "SELECT task_id, actions, MAX(reward) AS best FROM episodes WHERE learner_id = $1 AND reward IS NOT NULL
         GROUP BY task_id, actions ORDER BY task_id, best, actions",
    )
    .bind(learner)
    .fetch_all(&mut *conn)
    .await
    .expect("read");
    assert_eq!(best_kept, best_from_history);
    assert!(best_kept.len() >= 2, "several policies were rewarded: {best_kept:?}");
}
