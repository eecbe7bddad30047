//! Load on the real `imitate serve` binary: 50 concurrent trainers plan episodes and post
//! rewards while both workers retrain heavy networks. Prints the request rate, request
//! latency percentiles and `/healthz` latency while every worker is busy, then reads the
//! stored episodes back: each one handed out stored once, each accepted reward as posted
//! (exit 1 otherwise).
//!
//! `cargo bench --bench service_load` (a plain binary: criterion's repetition makes no sense
//! for a server under load). Rounds per trainer: `IMITATE_LOAD_ROUNDS` (default 40). On
//! SQLite, and then on PostgreSQL where `IMITATE_BENCH_POSTGRES` names a server
//! (`scripts/postgres start DIR` prints such a URL).

#[path = "../tests/common/mod.rs"]
#[allow(unused_imports, missing_docs)]
mod common;

use common::load::{self, quantile};
use common::service::{ServerProcess, create_catalog_task, create_learner, new_postgres_database};
use serde_json::json;

/// Runs the load on one backend; returns what reading the stored episodes back found wrong.
async fn run_on(backend: &str, dir: &std::path::Path, db: &str, rounds: usize) -> Vec<String> {
    let server = ServerProcess::start(dir, db, &["--workers", "2"]);
    let c = server.client();
    let learner = create_learner(&c, json!({ "hidden_units": 200, "check_every": 500, "training_goal": 0.0 })).await;
    let mut tasks = Vec::new();
    for id in ["trash-metal", "toy-blue", "simple-05", "simple-12"] {
        tasks.push((id.to_owned(), create_catalog_task(&c, id).await));
    }
    load::occupy_workers(&c, 2).await;
    let report = load::run(&c, learner, &tasks, 50, rounds, 2).await;
    println!("backend                      {backend}");
    println!("clients                      50 x {rounds} episodes");
    println!("requests                     {}", report.requests);
    println!("5xx / other errors           {} / {}", report.server_errors, report.other_errors.len());
    println!("accepted rewards             {}", report.accepted.len());
    println!("wall time                    {:.2?}", report.elapsed);
    println!("request rate                 {:.0} /s", report.requests as f64 / report.elapsed.as_secs_f64());
    for q in [0.5, 0.9, 0.99] {
        println!("request latency p{:<2}          {:.1?}", (q * 100.0) as u32, quantile(&report.latencies, q));
    }
    println!("healthz samples, all busy    {}", report.healthz_busy.len());
    for q in [0.5, 0.99] {
        println!("healthz p{:<2}, all busy        {:.2?}", (q * 100.0) as u32, quantile(&report.healthz_busy, q));
    }
    println!("healthz samples, otherwise   {}", report.healthz_other.len());
    // What the README says of every run: each episode and accepted reward stored once.
    let wrong = load::stored_discrepancies(&c, learner, &report).await;
    println!("episodes handed out          {}", report.created);
    println!("stored, read back: wrong     {}", wrong.len());
    for line in &wrong {
        println!("VIOLATION {line}");
    }
    server.terminate(std::time::Duration::from_secs(30));
    wrong
}

fn main() {
    let rounds: usize = std::env::var("IMITATE_LOAD_ROUNDS").ok().and_then(|v| v.parse().ok()).unwrap_or(40);
    let postgres = std::env::var("IMITATE_BENCH_POSTGRES").ok().filter(|u| !u.is_empty());
    let runtime = tokio::runtime::Builder::new_multi_thread().worker_threads(2).enable_all().build().expect("runtime");
    let wrong = runtime.block_on(async {
        let dir = tempfile::tempdir().expect("temp dir");
        let mut wrong =
            run_on("sqlite", dir.path(), &dir.path().join("imitate.db").display().to_string(), rounds).await;
        if let Some(server) = &postgres {
            println!();
            wrong.extend(
                run_on("postgres", dir.path(), &new_postgres_database(server, "imitate_bench_load"), rounds).await,
            );
        }
        wrong
    });
    if !wrong.is_empty() {
        std::process::exit(1);
    }
}
