//! The worker pool with a job that cannot succeed: it is retried after a backoff and then
//! marked failed with its error, which the API shows.

mod common;

use std::time::Duration;

use common::service::{create_learner, spawn, wait_for};
use imitate::storage::Database;
use imitate::storage::jobs::{self, JobKind};
use serde_json::json;

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_failing_job_is_retried_then_marked_failed_with_its_error() {
    let server = spawn(1).await;
    let c = &server.client;
    let learner = create_learner(c, json!({})).await;
    // A second connection to the same file, as a second service process would have.
    let db = Database::open(&server.dir.path().join("imitate.db").display().to_string()).await.expect("opens");
    let mut tx = db.write().await.expect("tx");
    let job = jobs::enqueue(&mut tx, learner, JobKind::Derivation, None, &json!({ "episode_id": 4242 }), 2)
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
