//! Concurrency, bounded: 50 trainers create episodes and post rewards at once against the
//! real binary while its workers derive and retrain. Every accepted reward is stored
//! exactly once and no request gets a 5xx. The latency figures are printed, not asserted:
//! `cargo bench --bench service_load` measures them on a longer run.

mod common;

use common::load::{self, quantile};
use common::service::{ServerProcess, all_episodes, create_catalog_task, create_learner};
use serde_json::json;

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn fifty_concurrent_trainers_lose_no_reward() {
    let dir = tempfile::tempdir().expect("temp dir");
    let server = ServerProcess::start(dir.path(), dir.path().join("imitate.db"), &["--workers", "2"]);
    let c = server.client();
    let learner = create_learner(&c, json!({ "hidden_units": 200, "check_every": 500, "training_goal": 0.0 })).await;
    let mut tasks = Vec::new();
    for id in ["trash-metal", "toy-blue", "simple-05", "simple-12"] {
        tasks.push((id.to_owned(), create_catalog_task(&c, id).await));
    }
    load::occupy_workers(&c, 2).await;
    let report = load::run(&c, learner, &tasks, 50, 6, 2).await;
    assert_eq!(report.server_errors, 0, "no 5xx: {:?}", report.other_errors);
    assert!(report.other_errors.is_empty(), "every request succeeded: {:?}", report.other_errors);

    let stored: std::collections::BTreeMap<i64, f64> = all_episodes(&c, learner)
        .await
        .iter()
        .filter_map(|e| Some((e["id"].as_i64()?, e["reward"].as_f64()?)))
        .collect();
    assert_eq!(stored, report.accepted, "every accepted reward is stored, once, as posted");
    let progress = c.get_ok(&format!("/v1/learners/{learner}/progress")).await;
    assert_eq!(progress["practical_experiences"].as_u64(), Some(report.accepted.len() as u64));
    eprintln!(
        "{} requests in {:.2?} ({:.0}/s); request p50 {:.1?} p99 {:.1?}; healthz while all workers busy: {} samples, p50 {:.1?} p99 {:.1?}; otherwise {} samples, p99 {:.1?}",
        report.requests,
        report.elapsed,
        report.requests as f64 / report.elapsed.as_secs_f64(),
        quantile(&report.latencies, 0.5),
        quantile(&report.latencies, 0.99),
        report.healthz_busy.len(),
        quantile(&report.healthz_busy, 0.5),
        quantile(&report.healthz_busy, 0.99),
        report.healthz_other.len(),
        quantile(&report.healthz_other, 0.99),
    );
}
