//! The service learns: episodes planned over HTTP, executed on the built-in simulator by the
//! test (as a trainer would), rewards posted back, until a derivation and a retraining job
//! have run and a new network version's greedy policy earns more than the first one did.

mod common;

use std::time::Duration;

use common::service::{create_catalog_task, create_learner, simulate, spawn, wait_for};
use serde_json::json;

const TASK: &str = "trash-metal";

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn rewards_lead_to_a_better_network_version() {
    let server = spawn(2).await;
    let c = &server.client;
    let learner = create_learner(c, json!({})).await;
    let task = create_catalog_task(c, TASK).await;
    let episodes = format!("/v1/learners/{learner}/episodes");

    let first = c.post_ok(&episodes, &json!({ "task_id": task, "mode": "exploit" }), 201).await;
    let first_reward = simulate(TASK, &first);
    c.post_ok(&format!("/v1/episodes/{}/reward", first["id"]), &json!({ "reward": first_reward }), 200).await;

    let mut derivations = 0;
    for _ in 0..200 {
        let episode = c.post_ok(&episodes, &json!({ "task_id": task }), 201).await;
        let reward = simulate(TASK, &episode);
        let outcome =
            c.post_ok(&format!("/v1/episodes/{}/reward", episode["id"]), &json!({ "reward": reward }), 200).await;
        if outcome["job"]["kind"] == "derivation" {
            derivations += 1;
            assert!(reward > first_reward, "a derivation is queued only for a better policy");
            break;
        }
    }
    assert!(derivations > 0, "exploration found no better policy in 200 episodes");

    let progress = wait_for(c, &format!("/v1/learners/{learner}/progress"), Duration::from_secs(120), |p| {
        p["network_version"].as_i64().is_some_and(|v| v >= 1)
    })
    .await;
    let jobs = c.get_ok(&format!("/v1/jobs?learner_id={learner}")).await;
    let kinds: Vec<(&str, &str)> = jobs
        .as_array()
        .expect("a list")
        .iter()
        .map(|j| (j["kind"].as_str().unwrap_or(""), j["status"].as_str().unwrap_or("")))
        .collect();
    assert!(kinds.contains(&("derivation", "succeeded")), "{kinds:?}");
    assert!(kinds.contains(&("retraining", "succeeded")), "{kinds:?}");
    let version = &progress["versions"][1];
    assert_eq!(version["parent_version"], 0);
    assert_eq!(version["stats"]["kind"], "retraining");

    let after = c.post_ok(&episodes, &json!({ "task_id": task, "mode": "exploit" }), 201).await;
    assert!(after["network_version"].as_i64().is_some_and(|v| v >= 1));
    let after_reward = simulate(TASK, &after);
    assert!(
        after_reward > first_reward,
        "the retrained network's greedy policy earns {after_reward}, the first earned {first_reward}"
    );
    eprintln!(
        "{TASK}: greedy reward {first_reward} at version 0, {after_reward} at version {}",
        after["network_version"]
    );
    let exported =
        c.http().get(format!("{}/v1/learners/{learner}/networks/1/export", c.base)).send().await.expect("answered");
    assert_eq!(exported.status(), 200);
    let net =
        imitate::network::DistanceNetwork::from_json(&exported.text().await.expect("text")).expect("a network file");
    assert!(net.encoder().width() > 0);
}

/// Practice in the toy world with trades: simple-12 (push the toy into the corner) earned
/// nothing, and a toy-collection step up costs it. The best the service stores for each task
/// must be what the network's greedy policy now earns, lowered ones included.
///
/// The learner explores as the report does and counts every relation pair and difference:
/// with the default observed weights and summary the practice usually finds the push
/// itself, and then no trade is needed (a run of this test saw none).
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_traded_best_is_stored_as_what_the_network_now_earns() {
    let server = spawn(2).await;
    let c = &server.client;
    let before_weights = json!({ "observed_weight_spread": 0.0, "summary_matched": true, "summary_differences": true });
    let learner = create_learner(c, before_weights).await;
    let ids = ["trash-metal", "toy-blue", "simple-05", "simple-12"];
    let mut tasks = Vec::new();
    for id in ids {
        tasks.push((id, create_catalog_task(c, id).await));
    }
    let job = c
        .post_ok(&format!("/v1/learners/{learner}/practice"), &json!({ "episodes": 300, "catalog_ids": ids }), 202)
        .await;
    let job_path = format!("/v1/jobs/{}", job["id"]);
    wait_for(c, &job_path, Duration::from_secs(240), |j| j["status"] == "succeeded").await;
    let progress = wait_for(c, &format!("/v1/learners/{learner}/progress"), Duration::from_secs(240), |p| {
        p["jobs"]["queued"] == 0 && p["jobs"]["running"] == 0
    })
    .await;
    assert!(progress["counters"]["trades"].as_u64().is_some_and(|t| t >= 1), "{}", progress["counters"]);
    for (id, task) in tasks {
        let best = progress["tasks"]
            .as_array()
            .expect("a list")
            .iter()
            .find(|t| t["task_id"] == task)
            .and_then(|t| t["best_reward"].as_f64());
        let Some(best) = best else { continue };
        let greedy = c
            .post_ok(&format!("/v1/learners/{learner}/episodes"), &json!({ "task_id": task, "mode": "exploit" }), 201)
            .await;
        let earned = simulate(id, &greedy);
        assert!(earned + 1e-9 >= best, "{id}: the greedy policy earns {earned}, the stored best is {best}");
    }
}
