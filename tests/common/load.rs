//! A bounded load on a running server: `clients` concurrent trainers each plan episodes,
//! run them on the built-in simulator and post the rewards (some twice), while a prober
//! times `GET /healthz` and watches how many workers are busy. Used by the load test
//! (which asserts correctness) and the load benchmark (which prints the figures).

use std::collections::BTreeMap;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use serde_json::json;

use super::service::{Client, simulate};

/// What a load run saw.
#[derive(Debug, Default)]
pub struct LoadReport {
    /// Requests sent by the trainers.
    pub requests: usize,
    /// Responses with a 5xx status.
    pub server_errors: usize,
    /// Responses with another unexpected status.
    pub other_errors: Vec<String>,
    /// Episodes the server handed out (201).
    pub created: usize,
    /// Rewards the server accepted (first posts), by episode.
    pub accepted: BTreeMap<i64, f64>,
    /// Wall time of the trainers' phase.
    pub elapsed: Duration,
    /// Latencies of every request the trainers made.
    pub latencies: Vec<Duration>,
    /// `/healthz` latencies while every worker was busy.
    pub healthz_busy: Vec<Duration>,
    /// `/healthz` latencies at other times.
    pub healthz_other: Vec<Duration>,
}

/// The `q` quantile (0..=1) of `samples`.
pub fn quantile(samples: &[Duration], q: f64) -> Duration {
    if samples.is_empty() {
        return Duration::ZERO;
    }
    let mut sorted = samples.to_vec();
    sorted.sort();
    sorted[((sorted.len() - 1) as f64 * q).round() as usize]
}

/// Runs `clients` trainers for `rounds` episodes each on `tasks` (catalog id, task id).
pub async fn run(
    client: &Client,
    learner: i64,
    tasks: &[(String, i64)],
    clients: usize,
    rounds: usize,
    workers: usize,
) -> LoadReport {
    let stop = Arc::new(AtomicBool::new(false));
    let prober = {
        let (client, stop) = (client.clone(), Arc::clone(&stop));
        tokio::spawn(async move {
            let (mut busy, mut other) = (Vec::new(), Vec::new());
            while !stop.load(Ordering::Relaxed) {
                let all_busy = workers_busy(&client).await >= workers;
                let started = Instant::now();
                let (status, _) = client.get("/healthz").await;
                let took = started.elapsed();
                if status == 200 {
                    if all_busy { busy.push(took) } else { other.push(took) }
                }
                tokio::time::sleep(Duration::from_millis(20)).await;
            }
            (busy, other)
        })
    };
    let started = Instant::now();
    let mut trainers = Vec::new();
    for n in 0..clients {
        let client = client.clone();
        let tasks = tasks.to_vec();
        trainers.push(tokio::spawn(async move { trainer(&client, learner, &tasks, n, rounds).await }));
    }
    let mut report = LoadReport::default();
    for t in trainers {
        let part = t.await.expect("a trainer finished");
        report.requests += part.requests;
        report.created += part.created;
        report.server_errors += part.server_errors;
        report.other_errors.extend(part.other_errors);
        report.latencies.extend(part.latencies);
        for (episode, reward) in part.accepted {
            assert!(report.accepted.insert(episode, reward).is_none(), "episode {episode} was handed out twice");
        }
    }
    report.elapsed = started.elapsed();
    stop.store(true, Ordering::Relaxed);
    let (busy, other) = prober.await.expect("the prober finished");
    report.healthz_busy = busy;
    report.healthz_other = other;
    report
}

/// What reading the learner's stored episodes back finds wrong with what the trainers were
/// answered: every episode handed out is stored once, and every accepted reward is stored
/// as it was posted, and no other. One line per discrepancy (at most 20, then a count).
pub async fn stored_discrepancies(client: &Client, learner: i64, report: &LoadReport) -> Vec<String> {
    let episodes = super::service::all_episodes(client, learner).await;
    let mut wrong = Vec::new();
    let mut ids = std::collections::BTreeSet::new();
    let mut stored = BTreeMap::new();
    for e in &episodes {
        let Some(id) = e["id"].as_i64() else {
            wrong.push(format!("an episode without an id: {e}"));
            continue;
        };
        if !ids.insert(id) {
            wrong.push(format!("episode {id} is listed twice"));
        }
        if let Some(reward) = e["reward"].as_f64() {
            stored.insert(id, reward);
        }
    }
    // The learner's own episodes besides the trainers': those `occupy_workers` made are
    // other learners', so every stored episode is one of the trainers'.
    if episodes.len() != report.created {
        wrong.push(format!("{} episodes stored, {} handed out", episodes.len(), report.created));
    }
    for (id, reward) in &report.accepted {
        match stored.get(id) {
            Some(r) if r.to_bits() == reward.to_bits() => {}
            other => wrong.push(format!("episode {id}: accepted {reward}, stored {other:?}")),
        }
    }
    for (id, reward) in &stored {
        if !report.accepted.contains_key(id) {
            wrong.push(format!("episode {id}: stored reward {reward} that no post was answered for"));
        }
    }
    if wrong.len() > 20 {
        let more = wrong.len() - 20;
        wrong.truncate(20);
        wrong.push(format!("… and {more} more"));
    }
    wrong
}

async fn workers_busy(client: &Client) -> usize {
    let Ok(response) = client.http().get(format!("{}/metrics", client.base)).send().await else { return 0 };
    let text = response.text().await.unwrap_or_default();
    text.lines()
        // `imitate_workers_busy{process="…"} N`: the process's own gauge.
        .find(|l| l.starts_with("imitate_workers_busy{") || l.starts_with("imitate_workers_busy "))
        .and_then(|l| l.rsplit(' ').next())
        .and_then(|v| v.trim().parse::<f64>().ok())
        .map_or(0, |v| v as usize)
}

async fn trainer(client: &Client, learner: i64, tasks: &[(String, i64)], n: usize, rounds: usize) -> LoadReport {
    let mut report = LoadReport::default();
    let note = |status: u16, what: &str, report: &mut LoadReport| {
        report.requests += 1;
        if status >= 500 {
            report.server_errors += 1;
        }
        if !(200..300).contains(&status) {
            report.other_errors.push(format!("{what}: {status}"));
        }
    };
    for round in 0..rounds {
        let (catalog_id, task) = &tasks[(n + round) % tasks.len()];
        let t = Instant::now();
        let (status, episode) =
            client.post(&format!("/v1/learners/{learner}/episodes"), &json!({ "task_id": task })).await;
        report.latencies.push(t.elapsed());
        note(status, "create episode", &mut report);
        if status != 201 {
            continue;
        }
        report.created += 1;
        let id = episode["id"].as_i64().expect("an episode id");
        let reward = simulate(catalog_id, &episode);
        // Every third episode's reward is posted twice, as a client retrying would.
        for attempt in 0..if round % 3 == 0 { 2 } else { 1 } {
            let t = Instant::now();
            let (status, body) = client.post(&format!("/v1/episodes/{id}/reward"), &json!({ "reward": reward })).await;
            report.latencies.push(t.elapsed());
            note(status, "post reward", &mut report);
            if status == 200 && attempt == 0 {
                assert_eq!(body["duplicate"], false, "a first post is not a duplicate");
                report.accepted.insert(id, reward);
            } else if status == 200 {
                assert_eq!(body["duplicate"], true, "a repeated post is answered as a duplicate");
            }
        }
    }
    report
}

/// Keeps `n` workers busy with retraining: makes `n` learners with a deliberately heavy
/// network and an unreachable training goal, and drives each until its retraining job runs.
pub async fn occupy_workers(client: &Client, n: usize) {
    let heavy = json!({ "hidden_units": 1000, "max_updates": 5000, "check_every": 5000, "training_goal": 0.0 });
    let task = super::service::create_catalog_task(client, "trash-metal").await;
    for _ in 0..n {
        let learner = super::service::create_learner(client, heavy.clone()).await;
        let deadline = Instant::now() + Duration::from_secs(120);
        loop {
            assert!(Instant::now() < deadline, "no retraining job started");
            let e = client.post_ok(&format!("/v1/learners/{learner}/episodes"), &json!({ "task_id": task }), 201).await;
            let reward = simulate("trash-metal", &e);
            let posted =
                client.post_ok(&format!("/v1/episodes/{}/reward", e["id"]), &json!({ "reward": reward }), 200).await;
            if posted["job"]["kind"] == "derivation" {
                break;
            }
        }
    }
    let deadline = Instant::now() + Duration::from_secs(60);
    while workers_busy(client).await < n {
        assert!(Instant::now() < deadline, "the workers did not all start retraining");
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
}
