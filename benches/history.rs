//! Per-request cost against history, and throughput without background jobs, on the real
//! `imitate serve` binary: on SQLite, and on PostgreSQL where `IMITATE_BENCH_POSTGRES`
//! names a server (`scripts/postgres start DIR` prints such a URL).
//!
//! 1. One client on a new learner: p50 of creating an exploit episode and of posting its
//!    reward (`HISTORY_SAMPLES` pairs, default 300, after 30 not counted).
//! 2. The learner's history grown to `IMITATE_HISTORY_EPISODES` (default 100,000) stored,
//!    rewarded episodes, written by SQL beside the server (as many as the API would write,
//!    with the counts it keeps), then the same measurement again.
//! 3. Throughput: 50 trainers for `IMITATE_THROUGHPUT_SECS` (default 10) each, creating
//!    episodes (mode auto, as a trainer would) and posting their rewards, against servers with
//!    `--workers 0` (no background job): one server on SQLite; 1, 2 and 3 servers on one
//!    PostgreSQL database, the trainers spread over them; all on one learner, then each on
//!    its own. Beside them, the databases' own sequential commit rate, which bounds a
//!    writer that commits once per request; on SQLite the committer's groups (how many
//!    writes each, how much of its time their statements and their commits took), on
//!    PostgreSQL the share of time some transaction held a learner's lock (sampled from
//!    `pg_locks`). `IMITATE_BENCH_PG_POOL` sets the PostgreSQL servers' `--db-pool-size`.
//!
//! `cargo bench --bench history` (a plain binary; it prints its figures).

#[path = "../tests/common/mod.rs"]
#[allow(unused_imports, missing_docs)]
mod common;

use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use common::load::quantile;
use common::service::{Client, ServerProcess, create_catalog_task, create_learner, new_postgres_database, simulate};
use imitate::storage::Database;
use serde_json::json;

fn env_number(name: &str, default: u64) -> u64 {
    std::env::var(name).ok().and_then(|v| v.parse().ok()).unwrap_or(default)
}

/// p50 of (create exploit episode, post its reward) over `samples` sequential pairs.
async fn latencies(c: &Client, learner: i64, task: i64, samples: usize) -> (Duration, Duration) {
    let (mut create, mut reward) = (Vec::new(), Vec::new());
    for _ in 0..samples {
        let started = Instant::now();
        let e = c
            .post_ok(&format!("/v1/learners/{learner}/episodes"), &json!({ "task_id": task, "mode": "exploit" }), 201)
            .await;
        create.push(started.elapsed());
        let r = simulate("trash-metal", &e);
        let started = Instant::now();
        c.post_ok(&format!("/v1/episodes/{}/reward", e["id"]), &json!({ "reward": r }), 200).await;
        reward.push(started.elapsed());
    }
    (quantile(&create, 0.5), quantile(&reward, 0.5))
}

/// Grows the learner's history to `total` episodes: copies of its latest rewarded episode,
/// with the counts the service keeps moved as the API would move them.
async fn grow_history(db: &str, learner: i64, task: i64, total: u64) {
    let db = Database::open(db).await.expect("opens");
    let mut tx = db.write().await.expect("tx");
    let (have,): (i64,) = sqlx::query_as("SELECT episodes_handed_out FROM learners WHERE id = $1")
        .bind(learner)
        .fetch_one(&mut *tx)
        .await
        .expect("count");
    let add = total.saturating_sub(have as u64) as i64;
    sqlx::query(
        "WITH RECURSIVE n(i) AS (SELECT 1 UNION ALL SELECT i + 1 FROM n WHERE i < $2)
         INSERT INTO episodes (learner_id, task_id, mode, network_version, sigma, search_seed, actions, path,
                               greedy_actions, total_cost, nodes_expanded, reward, rewarded_at, job_id, created_at)
         SELECT e.learner_id, e.task_id, e.mode, e.network_version, e.sigma, e.search_seed, e.actions, e.path,
                e.greedy_actions, e.total_cost, e.nodes_expanded, e.reward, e.rewarded_at, e.job_id, e.created_at
         FROM n, (SELECT * FROM episodes WHERE learner_id = $1 AND reward IS NOT NULL ORDER BY id DESC LIMIT 1) e",
    )
    .bind(learner)
    .bind(add)
    .execute(&mut *tx)
    .await
    .expect("history");
    sqlx::query(
        "UPDATE learners SET episodes_handed_out = episodes_handed_out + $2, episodes_rewarded = episodes_rewarded + $2
         WHERE id = $1",
    )
    .bind(learner)
    .bind(add)
    .execute(&mut *tx)
    .await
    .expect("counts");
    sqlx::query(
        "UPDATE task_episodes SET episodes = episodes + $3,
             last_episode_id = (SELECT MAX(id) FROM episodes WHERE learner_id = $1 AND task_id = $2)
         WHERE learner_id = $1 AND task_id = $2",
    )
    .bind(learner)
    .bind(task)
    .bind(add)
    .execute(&mut *tx)
    .await
    .expect("task counts");
    tx.commit().await.expect("commit");
    db.close().await;
}

/// Commits a second of the database itself, for the ceiling they set: one-row inserts, one
/// transaction each, one after another, on a connection opened as the service opens its
/// own (SQLite: WAL, `synchronous = FULL`, the same disk).
async fn raw_commits(db: &str, n: usize) -> f64 {
    let db = Database::open(db).await.expect("opens");
    let mut conn = db.pool().acquire().await.expect("connection");
    sqlx::raw_sql("CREATE TABLE IF NOT EXISTS raw_commits (id BIGINT PRIMARY KEY, at BIGINT NOT NULL)")
        .execute(&mut *conn)
        .await
        .expect("table");
    let started = Instant::now();
    for i in 0..n as i64 {
        let mut tx = db.write().await.expect("tx");
        sqlx::query("INSERT INTO raw_commits (id, at) VALUES ($1, $2)")
            .bind(i)
            .bind(i)
            .execute(&mut *tx)
            .await
            .expect("insert");
        tx.commit().await.expect("commit");
    }
    let rate = n as f64 / started.elapsed().as_secs_f64();
    drop(conn);
    db.close().await;
    rate
}

/// 50 trainers for `secs` seconds over `clients` (trainer n uses client n mod len), each on
/// `learners[n mod len]`: pairs completed per second, and 5xx answers.
async fn throughput(clients: &[Client], learners: &[i64], task: i64, secs: u64) -> (f64, usize) {
    let pairs = Arc::new(AtomicUsize::new(0));
    let errors = Arc::new(AtomicUsize::new(0));
    let deadline = Instant::now() + Duration::from_secs(secs);
    let started = Instant::now();
    let mut trainers = Vec::new();
    for n in 0..50 {
        let c = clients[n % clients.len()].clone();
        let learner = learners[n % learners.len()];
        let (pairs, errors) = (Arc::clone(&pairs), Arc::clone(&errors));
        trainers.push(tokio::spawn(async move {
            while Instant::now() < deadline {
                let (status, e) =
                    c.post(&format!("/v1/learners/{learner}/episodes"), &json!({ "task_id": task })).await;
                if status != 201 {
                    if status >= 500 {
                        errors.fetch_add(1, Ordering::Relaxed);
                    }
                    continue;
                }
                let r = simulate("trash-metal", &e);
                let (status, _) = c.post(&format!("/v1/episodes/{}/reward", e["id"]), &json!({ "reward": r })).await;
                if status == 200 {
                    pairs.fetch_add(1, Ordering::Relaxed);
                } else if status >= 500 {
                    errors.fetch_add(1, Ordering::Relaxed);
                }
            }
        }));
    }
    for t in trainers {
        t.await.expect("trainer");
    }
    (pairs.load(Ordering::Relaxed) as f64 / started.elapsed().as_secs_f64(), errors.load(Ordering::Relaxed))
}

/// The share of `secs` seconds during which some transaction holds a learner's advisory
/// lock (PostgreSQL), sampled from `pg_locks` on a connection of its own, one sample every
/// 5 ms.
async fn lock_share(db: &str, secs: u64) -> f64 {
    use sqlx::Connection;
    sqlx::any::install_default_drivers();
    let mut conn = sqlx::AnyConnection::connect(db).await.expect("a sampling connection");
    let deadline = Instant::now() + Duration::from_secs(secs);
    let (mut held, mut samples) = (0_u64, 0_u64);
    while Instant::now() < deadline {
        let n: i64 = sqlx::query_scalar(
            "SELECT COUNT(*) FROM pg_locks WHERE locktype = 'advisory' AND granted AND database =
                 (SELECT oid FROM pg_database WHERE datname = current_database())",
        )
        .fetch_one(&mut conn)
        .await
        .expect("pg_locks");
        samples += 1;
        if n > 0 {
            held += 1;
        }
        tokio::time::sleep(Duration::from_millis(5)).await;
    }
    held as f64 / samples.max(1) as f64
}

/// The SQLite committer's counters on a server's `/metrics`: (groups, writes, seconds
/// running statements, seconds committing).
async fn group_commits(c: &Client) -> (f64, f64, f64, f64) {
    let response = c.http().get(format!("{}/metrics", c.base)).send().await.expect("metrics");
    let text = response.text().await.expect("metrics text");
    let value = |name: &str| {
        text.lines()
            .find(|l| l.starts_with(&format!("{name}{{")))
            .and_then(|l| l.rsplit(' ').next())
            .and_then(|v| v.parse::<f64>().ok())
            .unwrap_or(0.0)
    };
    (
        value("imitate_sqlite_group_commits_total"),
        value("imitate_sqlite_group_commit_writes_total"),
        phase(&text, "statements"),
        phase(&text, "commit"),
    )
}

fn phase(text: &str, phase: &str) -> f64 {
    text.lines()
        .find(|l| {
            l.starts_with("imitate_sqlite_group_commit_seconds_total{") && l.contains(&format!("phase=\"{phase}\""))
        })
        .and_then(|l| l.rsplit(' ').next())
        .and_then(|v| v.parse::<f64>().ok())
        .unwrap_or(0.0)
}

/// `n` new learners and the trash-metal task.
async fn learners_and_task(c: &Client, n: usize) -> (Vec<i64>, i64) {
    let mut learners = Vec::new();
    for _ in 0..n {
        learners.push(create_learner(c, json!({})).await);
    }
    (learners, create_catalog_task(c, "trash-metal").await)
}

/// Returns the p50 of an exploit pair (create plus reward) on a new learner.
async fn history_figures(backend: &str, dir: &std::path::Path, db: &str, samples: usize, total: u64) -> Duration {
    let server = ServerProcess::start(dir, db, &["--workers", "0"]);
    let c = server.client();
    let learner = create_learner(&c, json!({})).await;
    let task = create_catalog_task(&c, "trash-metal").await;
    // Warm-up (connections, statement caches, the network cache), not counted.
    latencies(&c, learner, task, 30).await;
    let (create_new, reward_new) = latencies(&c, learner, task, samples).await;
    let started = Instant::now();
    grow_history(db, learner, task, total).await;
    let grown = started.elapsed();
    let (create_old, reward_old) = latencies(&c, learner, task, samples).await;
    let ratio = |a: Duration, b: Duration| a.as_secs_f64() / b.as_secs_f64();
    println!("{backend}: {samples} sequential exploit pairs, p50 (history grown to {total} in {grown:.1?})");
    println!(
        "  create exploit episode   new {create_new:>10.3?}   at {total} {create_old:>10.3?}   ratio {:.2}",
        ratio(create_old, create_new)
    );
    println!(
        "  post reward              new {reward_new:>10.3?}   at {total} {reward_old:>10.3?}   ratio {:.2}",
        ratio(reward_old, reward_new)
    );
    server.terminate(Duration::from_secs(30));
    create_new + reward_new
}

fn main() {
    let samples = env_number("HISTORY_SAMPLES", 300) as usize;
    let total = env_number("IMITATE_HISTORY_EPISODES", 100_000);
    let secs = env_number("IMITATE_THROUGHPUT_SECS", 10);
    let postgres = std::env::var("IMITATE_BENCH_POSTGRES").ok().filter(|u| !u.is_empty());
    let runtime = tokio::runtime::Builder::new_multi_thread().worker_threads(2).enable_all().build().expect("runtime");
    runtime.block_on(async {
        let dir = tempfile::tempdir().expect("temp dir");
        let sqlite = dir.path().join("history.db").display().to_string();
        let sqlite_pair = history_figures("sqlite", dir.path(), &sqlite, samples, total).await;
        let postgres_pair = match &postgres {
            Some(server) => {
                let db = new_postgres_database(server, "imitate_bench_history");
                Some(history_figures("postgres", dir.path(), &db, samples, total).await)
            }
            None => None,
        };

        println!("throughput: 50 trainers for {secs} s, episode (mode auto) + reward pairs, --workers 0");
        let raw = raw_commits(&dir.path().join("raw.db").display().to_string(), 2000).await;
        println!("  sqlite raw commits       {raw:>8.0} /s   (one-row transactions, one after another)");
        let pair_ratio = |pair: Duration, raw: f64| pair.as_secs_f64() / (2.0 / raw);
        println!(
            "  sqlite exploit pair p50 (new learner) {sqlite_pair:.3?} = {:.2} x two sequential commits ({:.3} ms)",
            pair_ratio(sqlite_pair, raw),
            2000.0 / raw
        );
        if let Some(server) = &postgres {
            let raw = raw_commits(&new_postgres_database(server, "imitate_bench_raw"), 2000).await;
            println!("  postgres raw commits     {raw:>8.0} /s   (one-row transactions, one after another)");
            if let Some(pair) = postgres_pair {
                println!(
                    "  postgres exploit pair p50 (new learner) {pair:.3?} = {:.2} x two sequential commits ({:.3} ms)",
                    pair_ratio(pair, raw),
                    2000.0 / raw
                );
            }
        }
        // IMITATE_BENCH_PG_POOL: the PostgreSQL servers' --db-pool-size (their default, 8,
        // without it): how many of a process's transactions can share one WAL flush.
        let pool = std::env::var("IMITATE_BENCH_PG_POOL").ok().filter(|p| !p.is_empty());
        let mut postgres_args = vec!["--workers", "0"];
        if let Some(pool) = &pool {
            postgres_args.extend(["--db-pool-size", pool.as_str()]);
            println!("  (PostgreSQL servers with --db-pool-size {pool})");
        }
        for shared in [true, false] {
            let who = if shared { "one learner shared by all" } else { "a learner per trainer" };
            let db = dir.path().join(format!("throughput-{shared}.db")).display().to_string();
            let server = ServerProcess::start(dir.path(), &db, &["--workers", "0"]);
            let c = server.client();
            let (learners, task) = learners_and_task(&c, if shared { 1 } else { 50 }).await;
            let before = group_commits(&c).await;
            let (rate, errors) = throughput(std::slice::from_ref(&c), &learners, task, secs).await;
            let after = group_commits(&c).await;
            let (groups, writes) = (after.0 - before.0, after.1 - before.1);
            let (running, committing) = (after.2 - before.2, after.3 - before.3);
            println!(
                "  sqlite, 1 process        {rate:>8.0} pairs/s   5xx {errors}   ({who}; {groups:.0} group commits, \
                 {:.1} writes each; committer busy {:.0} % of the time: statements {:.0} %, commits {:.0} %)",
                writes / groups.max(1.0),
                (running + committing) / secs as f64 * 100.0,
                running / secs as f64 * 100.0,
                committing / secs as f64 * 100.0
            );
            server.terminate(Duration::from_secs(30));
            if let Some(server) = &postgres {
                for processes in 1..=3 {
                    let name = format!("imitate_bench_throughput_{processes}_{shared}");
                    let db = new_postgres_database(server, &name);
                    let servers: Vec<ServerProcess> =
                        (0..processes).map(|_| ServerProcess::start(dir.path(), &db, &postgres_args)).collect();
                    let clients: Vec<Client> = servers.iter().map(ServerProcess::client).collect();
                    let (learners, task) = learners_and_task(&clients[0], if shared { 1 } else { 50 }).await;
                    let sampler = tokio::spawn({
                        let db = db.clone();
                        async move { lock_share(&db, secs).await }
                    });
                    let (rate, errors) = throughput(&clients, &learners, task, secs).await;
                    let share = sampler.await.expect("sampler");
                    let plural = if processes == 1 { " " } else { "es" };
                    println!(
                        "  postgres, {processes} process{plural}   {rate:>8.0} pairs/s   5xx {errors}   ({who}; a learner's lock held {:.0} % of the time)",
                        share * 100.0
                    );
                    for s in servers {
                        s.terminate(Duration::from_secs(30));
                    }
                }
            }
        }
    });
}
