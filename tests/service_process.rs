//! The `imitate serve` binary over a database that outlives it (a SQLite file, or a
//! PostgreSQL database where the suite runs on one): a clean stop and restart keeps
//! everything and runs what was queued; a kill -9 during a retraining job loses no accepted
//! reward, and the job runs again to completion after the restart. On PostgreSQL, three
//! servers share one database, and one of them is killed during a retraining.

mod common;

use std::collections::BTreeMap;
use std::time::{Duration, Instant};

use common::service::{
    Client, ServerProcess, all_episodes, create_catalog_task, create_learner, fresh_database, postgres_server,
    simulate, wait_for,
};
use serde_json::{Value, json};

/// Everything the API lists about a learner, for before/after comparisons.
async fn snapshot(c: &Client, learner: i64) -> Value {
    let episodes = all_episodes(c, learner).await;
    json!({
        "learner": c.get_ok(&format!("/v1/learners/{learner}")).await,
        "tasks": c.get_ok("/v1/tasks").await,
        "episodes": episodes,
        "networks": c.get_ok(&format!("/v1/learners/{learner}/networks")).await,
    })
}

/// The accepted rewards, by episode id.
fn rewards(snapshot: &Value) -> BTreeMap<i64, f64> {
    snapshot["episodes"]
        .as_array()
        .expect("episodes")
        .iter()
        .filter_map(|e| Some((e["id"].as_i64()?, e["reward"].as_f64()?)))
        .collect()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_clean_restart_keeps_everything_and_runs_queued_jobs() {
    let dir = tempfile::tempdir().expect("temp dir");
    let db = fresh_database(dir.path());
    let server = ServerProcess::start(dir.path(), &db, &["--workers", "1", "--grace-secs", "1"]);
    let c = server.client();
    let learner = create_learner(&c, json!({})).await;
    let task = create_catalog_task(&c, "trash-metal").await;
    for _ in 0..10 {
        let e = c.post_ok(&format!("/v1/learners/{learner}/episodes"), &json!({ "task_id": task }), 201).await;
        let reward = simulate("trash-metal", &e);
        c.post_ok(&format!("/v1/episodes/{}/reward", e["id"]), &json!({ "reward": reward }), 200).await;
    }
    // A long practice job: SIGTERM interrupts it between two episodes and hands it back.
    let job = c.post_ok(&format!("/v1/learners/{learner}/practice"), &json!({ "episodes": 400 }), 202).await;
    let job_path = format!("/v1/jobs/{}", job["id"]);
    wait_for(&c, &job_path, Duration::from_secs(60), |j| j["progress"]["done"].as_u64().is_some_and(|d| d >= 5)).await;
    let status = server.terminate(Duration::from_secs(30));
    assert!(status.success(), "SIGTERM is a clean exit: {status:?}");

    // While nothing runs, read the file the way the restarted server will.
    let restarted = ServerProcess::start(dir.path(), &db, &["--workers", "1"]);
    let c = restarted.client();
    let before_job = c.get_ok(&job_path).await;
    assert_ne!(before_job["status"], "failed", "{before_job}");
    let done_at_stop = before_job["progress"]["done"].as_u64().unwrap_or(0);
    assert!((5..400).contains(&done_at_stop), "{before_job}");
    let finished = wait_for(&c, &job_path, Duration::from_secs(240), |j| j["status"] == "succeeded").await;
    assert_eq!(finished["result"]["episodes"], 400);
    let practised = snapshot(&c, learner).await;
    let practice_episodes = practised["episodes"]
        .as_array()
        .expect("episodes")
        .iter()
        .filter(|e| e["practice_job_id"] == job["id"])
        .count();
    assert!(practice_episodes >= 400, "every practice episode ran ({practice_episodes})");

    // A second clean restart once the derivations it set off are done: everything listed
    // is the same.
    wait_for(&c, &format!("/v1/learners/{learner}/progress"), Duration::from_secs(240), |p| {
        p["jobs"]["queued"] == 0 && p["jobs"]["running"] == 0
    })
    .await;
    let before = snapshot(&c, learner).await;
    restarted.terminate(Duration::from_secs(30));
    let again = ServerProcess::start(dir.path(), &db, &["--workers", "1"]);
    let after = snapshot(&again.client(), learner).await;
    for key in ["learner", "tasks", "episodes", "networks"] {
        // Not assert_eq!: a failure would print thousands of lines.
        assert!(before[key] == after[key], "{key} changed across a restart");
    }
    let versions = before["networks"].as_array().expect("versions");
    assert!(versions.len() > 1, "practice trained new versions");
    for (i, v) in versions.iter().enumerate().skip(1) {
        // One derivation or retraining at a time per learner: each version retrains the last.
        assert_eq!((v["version"].as_u64(), v["parent_version"].as_u64()), (Some(i as u64), Some(i as u64 - 1)));
    }
}

/// Makes a learner with a deliberately heavy network and an unreachable training goal (one
/// retraining runs for seconds: 5.3 s in a release build, as the kill soak measured it with
/// the same network; 1,000 hidden units and 5,000 updates, as
/// before, ran for 150 s on the 297-input encoding and, two tests at once on two cores, past
/// the 300 s the tests wait) and posts simulator rewards until its retraining job runs.
/// Returns the job and the rewards accepted on the way.
async fn drive_until_retraining_runs(c: &Client) -> (i64, Value, BTreeMap<i64, f64>) {
    let heavy = json!({ "hidden_units": 300, "max_updates": 2000, "check_every": 2000, "training_goal": 0.0 });
    let learner = create_learner(c, heavy).await;
    let task = create_catalog_task(c, "trash-metal").await;
    let mut accepted = BTreeMap::new();
    let deadline = Instant::now() + Duration::from_secs(120);
    loop {
        assert!(Instant::now() < deadline, "no retraining job started");
        let e = c.post_ok(&format!("/v1/learners/{learner}/episodes"), &json!({ "task_id": task }), 201).await;
        let reward = simulate("trash-metal", &e);
        c.post_ok(&format!("/v1/episodes/{}/reward", e["id"]), &json!({ "reward": reward }), 200).await;
        accepted.insert(e["id"].as_i64().expect("id"), reward);
        let running = c.get_ok(&format!("/v1/jobs?learner_id={learner}&status=running")).await;
        if let Some(job) = running.as_array().and_then(|r| r.iter().find(|j| j["kind"] == "retraining")) {
            return (learner, job.clone(), accepted);
        }
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_kill_during_retraining_loses_no_reward_and_the_job_runs_again() {
    let dir = tempfile::tempdir().expect("temp dir");
    let db = fresh_database(dir.path());
    let lease = ["--workers", "1", "--lease-secs", "2"];
    let server = ServerProcess::start(dir.path(), &db, &lease);
    let (learner, retraining, accepted) = drive_until_retraining_runs(&server.client()).await;
    server.kill_9();

    let restarted = ServerProcess::start(dir.path(), &db, &lease);
    let c = restarted.client();
    let job_path = format!("/v1/jobs/{}", retraining["id"]);
    let finished = wait_for(&c, &job_path, Duration::from_secs(300), |j| j["status"] == "succeeded").await;
    // The crash is a takeover, not a failed attempt.
    assert!(finished["takeovers"].as_i64().is_some_and(|t| t >= 1), "the job ran again after the crash: {finished}");
    assert_eq!(finished["attempts"], 1, "{finished}");
    let stored = rewards(&snapshot(&c, learner).await);
    for (episode, reward) in &accepted {
        assert_eq!(stored.get(episode), Some(reward), "the accepted reward of episode {episode} is kept");
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn sigterm_during_retraining_hands_the_job_back_and_exits() {
    let dir = tempfile::tempdir().expect("temp dir");
    let db = fresh_database(dir.path());
    let server = ServerProcess::start(dir.path(), &db, &["--workers", "1", "--grace-secs", "1"]);
    let (_, retraining, _) = drive_until_retraining_runs(&server.client()).await;
    let status = server.terminate(Duration::from_secs(15));
    assert!(status.success(), "a clean exit: {status:?}");

    let restarted = ServerProcess::start(dir.path(), &db, &["--workers", "1"]);
    let c = restarted.client();
    let job_path = format!("/v1/jobs/{}", retraining["id"]);
    let job = c.get_ok(&job_path).await;
    assert!(job["status"] == "queued" || job["status"] == "running", "handed back, not lost: {job}");
    let finished = wait_for(&c, &job_path, Duration::from_secs(300), |j| j["status"] == "succeeded").await;
    assert_eq!(finished["attempts"], 1, "a handed-back attempt does not count: {finished}");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_slow_client_cannot_hold_shutdown_up() {
    use std::io::Write;
    let dir = tempfile::tempdir().expect("temp dir");
    let server = ServerProcess::start(dir.path(), fresh_database(dir.path()), &["--workers", "1"]);
    let addr = server.base.trim_start_matches("http://").to_owned();
    // Headers, then 1 of the 100 promised body bytes, and silence.
    let mut slow = std::net::TcpStream::connect(&addr).expect("connects");
    let head = format!(
        "POST /v1/learners HTTP/1.1\r\nHost: {addr}\r\nAuthorization: Bearer {}\r\n\
         Content-Type: application/json\r\nContent-Length: 100\r\n\r\n{{",
        common::service::TOKEN
    );
    slow.write_all(head.as_bytes()).expect("writes");
    slow.flush().expect("flush");
    tokio::time::sleep(Duration::from_millis(300)).await;
    let started = Instant::now();
    let status = server.terminate(Duration::from_secs(30));
    assert!(status.success(), "{status:?}");
    // The drain limit (10 s) ends the wait, not the client.
    eprintln!("exited {:.1?} after SIGTERM with a stalled request open", started.elapsed());
    drop(slow);
}

/// A clean stop after writes logs no error: the database closes after the workers and the
/// SQLite committer stop (an earlier close logged "a group of writes could not begin" at
/// every shutdown).
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_clean_stop_after_writes_logs_no_error() {
    let dir = tempfile::tempdir().expect("temp dir");
    let server = ServerProcess::start(dir.path(), fresh_database(dir.path()), &["--workers", "1"]);
    let c = server.client();
    let learner = create_learner(&c, json!({})).await;
    let task = create_catalog_task(&c, "trash-metal").await;
    let e = c.post_ok(&format!("/v1/learners/{learner}/episodes"), &json!({ "task_id": task }), 201).await;
    c.post_ok(&format!("/v1/episodes/{}/reward", e["id"]), &json!({ "reward": simulate("trash-metal", &e) }), 200)
        .await;
    let (status, log) = server.terminate_logged(Duration::from_secs(60));
    assert!(status.success(), "{status:?}");
    let errors: Vec<&String> = log.iter().filter(|l| l.contains(" ERROR ")).collect();
    assert!(errors.is_empty(), "a clean stop logged errors: {errors:?}");
    assert!(log.iter().any(|l| l.contains("stopped")), "the log ends with the stop: {log:?}");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn idle_and_silent_connections_do_not_hold_shutdown_up() {
    use common::raw::Connection;
    let dir = tempfile::tempdir().expect("temp dir");
    let server = ServerProcess::start(dir.path(), fresh_database(dir.path()), &["--workers", "1"]);
    let addr = server.base.trim_start_matches("http://").to_owned();
    // A keep-alive connection after one request, one that never sent a byte, and one in the
    // middle of a request head: none has a request the server owes an answer.
    let mut idle = Connection::open(&addr);
    let answer = idle.request(&format!("GET /healthz HTTP/1.1\r\nHost: {addr}"), "").expect("answered");
    assert_eq!(answer.status, 200);
    let mut silent = Connection::open(&addr);
    let mut partial = Connection::open(&addr);
    assert!(partial.send(format!("GET /healthz HTTP/1.1\r\nHost: {addr}\r\n").as_bytes()));
    tokio::time::sleep(Duration::from_millis(300)).await;
    let (status, log) = server.terminate_logged(Duration::from_secs(60));
    assert!(status.success(), "{status:?}");
    let held: Vec<&String> = log.iter().filter(|l| l.contains("drain limit")).collect();
    assert!(held.is_empty(), "shutdown waited for connections with no request in flight: {held:?}");
    for (name, c) in [("idle", &mut idle), ("silent", &mut silent), ("partial", &mut partial)] {
        assert!(c.closed_within(Duration::from_secs(5)), "the {name} connection outlived the server");
    }
}

/// Starts `imitate serve` with this token file; returns its exit status and stderr if it
/// exits within 30 s, or None (after killing it) if it started serving.
fn serve_with_token_file(dir: &std::path::Path, token_file: &std::path::Path) -> Option<(i32, String)> {
    use std::io::Read;
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_imitate"))
        .args(["serve", "--bind", "127.0.0.1:0", "--workers", "1", "--db"])
        .arg(dir.join("imitate.db"))
        .arg("--token-file")
        .arg(token_file)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("the binary starts");
    let deadline = Instant::now() + Duration::from_secs(30);
    while Instant::now() < deadline {
        if let Some(status) = child.try_wait().expect("waitable") {
            let mut stderr = String::new();
            child.stderr.take().expect("piped").read_to_string(&mut stderr).expect("stderr");
            return Some((status.code().unwrap_or(-1), stderr));
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let _ = child.kill();
    let _ = child.wait();
    None
}

#[test]
fn a_token_file_with_several_tokens_or_none_is_refused_at_start_up() {
    let dir = tempfile::tempdir().expect("temp dir");
    let token_file = dir.path().join("token");
    let cases = [
        ("first-token\nsecond-token\n", "more than one line"),
        ("first-token\r\n\r\nsecond-token", "more than one line"),
        ("", "empty"),
        ("\n  \n\t\n", "empty"),
        ("two words\n", "space"),
    ];
    for (content, message) in cases {
        std::fs::write(&token_file, content).expect("token file");
        let outcome = serve_with_token_file(dir.path(), &token_file);
        let (code, stderr) = outcome.unwrap_or_else(|| panic!("started serving with the token file {content:?}"));
        assert_eq!(code, 1, "{content:?}: {stderr}");
        assert!(stderr.contains("error:") && stderr.contains(message), "{content:?}: expected {message:?} in {stderr}");
        assert!(stderr.contains(&token_file.display().to_string()), "the error names the file: {stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_token_file_that_others_may_read_is_warned_about() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tempfile::tempdir().expect("temp dir");
    let token_file = dir.path().join("token");
    // One token line, with blank lines and a Windows line end around it, is fine.
    std::fs::write(&token_file, format!("\n{}\r\n\n", common::service::TOKEN)).expect("token file");
    let db = fresh_database(dir.path());
    for (mode, warned) in [(0o644, true), (0o640, true), (0o600, false), (0o400, false)] {
        std::fs::set_permissions(&token_file, std::fs::Permissions::from_mode(mode)).expect("chmod");
        let server = ServerProcess::start_with_token_file(&token_file, &db, &["--workers", "1"]);
        let warning = server.startup_log.iter().find(|l| l.contains("WARN") && l.contains("token file"));
        assert_eq!(warning.is_some(), warned, "mode {mode:o}: {:#?}", server.startup_log);
        if let Some(warning) = warning {
            assert!(warning.contains(&format!("{mode:o}")) && warning.contains("chmod 600"), "{warning}");
        }
        // The token on its line is the one writes need.
        server.client().post_ok("/v1/learners", &json!({}), 201).await;
        let status = server.terminate(Duration::from_secs(30));
        assert!(status.success());
    }
}

/// Three servers with a worker each on one PostgreSQL database; trainers spread over them
/// (each episode planned by one server, its reward posted to the next); the server whose
/// worker runs a retraining is killed with SIGKILL. Every acknowledged reward is stored
/// once, the job is taken over by another server's worker and succeeds, no job fails, and
/// the learner's versions still form a line.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
#[ignore = "needs PostgreSQL: scripts/test runs it on a throwaway cluster (IMITATE_TEST_POSTGRES)"]
async fn three_servers_on_one_postgres_database_survive_a_kill_9_during_retraining() {
    assert!(postgres_server().is_some(), "IMITATE_TEST_POSTGRES must name a PostgreSQL server");
    let dir = tempfile::tempdir().expect("temp dir");
    let db = fresh_database(dir.path());
    let lease = ["--workers", "1", "--lease-secs", "2"];
    let mut servers: Vec<Option<ServerProcess>> =
        (0..3).map(|_| Some(ServerProcess::start(dir.path(), &db, &lease))).collect();
    let clients: Vec<Client> = servers.iter().flatten().map(ServerProcess::client).collect();
    let heavy = json!({ "hidden_units": 300, "max_updates": 2000, "check_every": 2000, "training_goal": 0.0 });
    let learner = create_learner(&clients[0], heavy).await;
    let task = create_catalog_task(&clients[1], "trash-metal").await;

    let mut accepted = BTreeMap::new();
    let mut planned = 0;
    let mut round = async |alive: &[usize], accepted: &mut BTreeMap<i64, f64>| {
        for (i, &k) in alive.iter().enumerate() {
            let next = alive[(i + 1) % alive.len()];
            let e =
                clients[k].post_ok(&format!("/v1/learners/{learner}/episodes"), &json!({ "task_id": task }), 201).await;
            let reward = simulate("trash-metal", &e);
            clients[next].post_ok(&format!("/v1/episodes/{}/reward", e["id"]), &json!({ "reward": reward }), 200).await;
            accepted.insert(e["id"].as_i64().expect("id"), reward);
            planned += 1;
        }
    };
    let deadline = Instant::now() + Duration::from_secs(120);
    let retraining = loop {
        assert!(Instant::now() < deadline, "no retraining job started");
        round(&[0, 1, 2], &mut accepted).await;
        let running = clients[2].get_ok(&format!("/v1/jobs?learner_id={learner}&status=running")).await;
        if let Some(job) = running.as_array().and_then(|r| r.iter().find(|j| j["kind"] == "retraining")) {
            break job.clone();
        }
    };
    // Worker names carry their process id: `worker-HOST-PID-START-N`.
    let owner = retraining["lease_owner"].as_str().expect("a running job has a lease owner").to_owned();
    let victim = (0..3)
        .find(|&k| servers[k].as_ref().is_some_and(|s| owner.contains(&format!("-{}-", s.pid()))))
        .expect("the retraining runs on one of the three servers");
    servers[victim].take().expect("alive").kill_9();
    let alive: Vec<usize> = (0..3).filter(|&k| k != victim).collect();
    // Training goes on over the two others while the job waits for its lease to run out.
    for _ in 0..5 {
        round(&alive, &mut accepted).await;
    }

    let c = &clients[alive[0]];
    let job_path = format!("/v1/jobs/{}", retraining["id"]);
    let finished = wait_for(c, &job_path, Duration::from_secs(300), |j| j["status"] == "succeeded").await;
    assert!(finished["takeovers"].as_i64().is_some_and(|t| t >= 1), "taken over after the kill: {finished}");
    assert_eq!(finished["attempts"], 1, "the kill is no failed attempt: {finished}");
    // Success clears the lease; the worker that finished the job is named in a survivor's log.
    assert!(finished["lease_owner"].is_null(), "a succeeded job holds no lease: {finished}");
    // (The worker logs it just after its commit: wait a moment for the line.)
    let succeeded = format!("job={}", retraining["id"]);
    let mut finisher: Vec<String> = Vec::new();
    let deadline = Instant::now() + Duration::from_secs(10);
    while finisher.is_empty() && Instant::now() < deadline {
        finisher.extend(
            alive
                .iter()
                .flat_map(|&k| servers[k].as_ref().map(|s| s.log.try_iter().collect::<Vec<_>>()).unwrap_or_default())
                .filter(|l| l.contains("job succeeded") && l.split_whitespace().any(|w| w == succeeded)),
        );
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
    assert_eq!(finisher.len(), 1, "one survivor's worker finished the retraining: {finisher:#?}");
    assert!(!finisher[0].contains(&owner), "finished by another worker than the killed one ({owner}): {finisher:#?}");

    // Every acknowledged reward, once, seen by both survivors alike.
    let seen: Vec<BTreeMap<i64, f64>> = {
        let mut seen = Vec::new();
        for &k in &alive {
            seen.push(rewards(&snapshot(&clients[k], learner).await));
        }
        seen
    };
    assert_eq!(seen[0], seen[1], "both servers read the same rewards");
    assert_eq!(all_episodes(c, learner).await.len(), planned, "every episode stored once");
    for (episode, reward) in &accepted {
        assert_eq!(seen[0].get(episode), Some(reward), "the acknowledged reward of episode {episode} is kept");
    }
    let failed = c.get_ok(&format!("/v1/jobs?learner_id={learner}&status=failed")).await;
    assert_eq!(failed, json!([]), "no job failed");
    let networks = c.get_ok(&format!("/v1/learners/{learner}/networks")).await;
    let versions = networks.as_array().expect("versions");
    for (i, v) in versions.iter().enumerate() {
        assert_eq!(v["version"], json!(i), "versions 0, 1, 2, … without gaps: {networks}");
        if i > 0 {
            assert_eq!(v["parent_version"], json!(i - 1), "each version retrained from the one before: {networks}");
        }
    }
    assert!(versions.len() >= 2, "the retraining wrote a version: {networks}");
    for server in servers.into_iter().flatten() {
        server.terminate(Duration::from_secs(30));
    }
}

/// `serve --workers 0` serves and runs no job; `imitate work` on the same database runs
/// them without the API's listener (its own metrics on `--metrics-bind` show the job's
/// duration), and stops on SIGTERM.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_server_without_workers_leaves_its_jobs_to_imitate_work() {
    use std::io::{BufRead, BufReader};
    use std::process::{Command, Stdio};
    let dir = tempfile::tempdir().expect("temp dir");
    let db = fresh_database(dir.path());
    let server = ServerProcess::start(dir.path(), &db, &["--workers", "0"]);
    let c = server.client();
    let learner = create_learner(&c, json!({})).await;
    let job = c
        .post_ok(
            &format!("/v1/learners/{learner}/practice"),
            &json!({ "episodes": 5, "catalog_ids": ["trash-metal"] }),
            202,
        )
        .await;
    let job_path = format!("/v1/jobs/{}", job["id"]);
    tokio::time::sleep(Duration::from_secs(1)).await;
    assert_eq!(c.get_ok(&job_path).await["status"], "queued", "nobody runs it yet");

    let mut worker = Command::new(env!("CARGO_BIN_EXE_imitate"))
        .args(["work", "--workers", "1", "--metrics-bind", "127.0.0.1:0", "--db"])
        .arg(&db)
        .env("RUST_LOG", "warn,imitate=info")
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("imitate work starts");
    let stderr = worker.stderr.take().expect("stderr");
    let (line_tx, line_rx) = std::sync::mpsc::channel();
    let lines = std::thread::spawn(move || {
        let mut all = Vec::new();
        for line in BufReader::new(stderr).lines().map_while(Result::ok) {
            let _ = line_tx.send(line.clone());
            all.push(line);
        }
        all
    });
    let metrics_addr = loop {
        let line = line_rx.recv_timeout(Duration::from_secs(30)).expect("imitate work logs its metrics address");
        if let Some(rest) = line.split("addr=").nth(1).filter(|_| line.contains("serving metrics")) {
            break rest.split_whitespace().next().unwrap_or_default().to_owned();
        }
    };
    let done = wait_for(&c, &job_path, Duration::from_secs(60), |j| j["status"] == "succeeded").await;
    assert!(done["lease_owner"].is_null(), "{done}");
    // The job ran in `imitate work`, so its duration is in that process's metrics.
    let metrics = c.http().get(format!("http://{metrics_addr}/metrics")).send().await.expect("answered");
    let text = metrics.text().await.expect("text");
    let practice = text.lines().find(|l| {
        l.starts_with("imitate_job_duration_seconds_count{")
            && l.contains("kind=\"practice\"")
            && l.contains("outcome=\"succeeded\"")
    });
    assert_eq!(practice.and_then(|l| l.rsplit(' ').next()), Some("1"), "{text}");
    assert!(text.lines().any(|l| l.starts_with("imitate_workers_busy{process=")), "{text}");
    let pid = worker.id().to_string();
    assert!(Command::new("kill").args(["-TERM", &pid]).status().expect("kill runs").success());
    let status = worker.wait().expect("exits");
    let log = lines.join().expect("log");
    assert!(status.success(), "imitate work exits 0 on SIGTERM: {log:#?}");
    assert!(log.iter().any(|l| l.contains("working")), "{log:#?}");
    assert!(log.iter().any(|l| l.contains("job started")), "the worker ran the job: {log:#?}");
    server.terminate(Duration::from_secs(30));
}

/// The same seeded practice on a SQLite server and on a PostgreSQL server plans the same
/// episodes and ends with the same jobs and network files: rows whose order feeds learning
/// are read in one order on both (byte order, whatever the database's collation).
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
#[ignore = "needs PostgreSQL: scripts/test runs it on a throwaway cluster (IMITATE_TEST_POSTGRES)"]
async fn a_seeded_practice_ends_the_same_on_sqlite_and_on_postgres() {
    let server = postgres_server().expect("IMITATE_TEST_POSTGRES must name a PostgreSQL server");
    let dir = tempfile::tempdir().expect("temp dir");
    let postgres = common::service::new_postgres_database(&server, &format!("imitate_same_{}", std::process::id()));
    let mut ends = Vec::new();
    for db in [dir.path().join("imitate.db").display().to_string(), postgres] {
        let server = ServerProcess::start(dir.path(), &db, &["--workers", "2"]);
        let c = server.client();
        let learner = create_learner(&c, json!({ "observed_weight_spread": 0.0, "input": { "kind": "pooled" } })).await;
        let ids = ["trash-metal", "toy-blue", "simple-05", "simple-12"];
        let job = c
            .post_ok(&format!("/v1/learners/{learner}/practice"), &json!({ "episodes": 150, "catalog_ids": ids }), 202)
            .await;
        let job_path = format!("/v1/jobs/{}", job["id"]);
        wait_for(&c, &job_path, Duration::from_secs(240), |j| j["status"] == "succeeded").await;
        let episodes: Vec<Value> = all_episodes(&c, learner)
            .await
            .iter()
            .map(|e| json!([e["task_id"], e["mode"], e["network_version"], e["sigma"], e["policy"], e["reward"]]))
            .collect();
        let jobs: Vec<Value> = c
            .get_ok(&format!("/v1/jobs?learner_id={learner}&limit=1000"))
            .await
            .as_array()
            .expect("jobs")
            .iter()
            .map(|j| json!([j["kind"], j["status"], j["payload"], j["result"]]))
            .collect();
        let versions = c.get_ok(&format!("/v1/learners/{learner}/networks")).await;
        let mut files = Vec::new();
        for v in versions.as_array().expect("versions") {
            let path = format!("{}/v1/learners/{learner}/networks/{}/export", c.base, v["version"]);
            files.push(c.http().get(path).send().await.expect("export").text().await.expect("a file"));
        }
        server.terminate(Duration::from_secs(30));
        ends.push((episodes, jobs, files));
    }
    let (sqlite, postgres) = (&ends[0], &ends[1]);
    assert_eq!(sqlite.0.len(), 150);
    assert_eq!(sqlite.0, postgres.0, "the same episodes");
    assert_eq!(sqlite.1, postgres.1, "the same jobs");
    assert!(sqlite.2.len() >= 2, "the practice improved the network");
    assert!(sqlite.2 == postgres.2, "the same network files");
}

/// A throwaway PostgreSQL cluster of `scripts/postgres`, stopped and deleted when dropped.
struct Cluster {
    dir: std::path::PathBuf,
    url: String,
}

impl Cluster {
    /// Starts one in a new directory under `parent`; `--ssl` makes it speak TLS only.
    fn start(parent: &std::path::Path, extra: &[&str]) -> Self {
        let dir = parent.join("cluster");
        let script = concat!(env!("CARGO_MANIFEST_DIR"), "/scripts/postgres");
        let out = std::process::Command::new(script).arg("start").arg(&dir).args(extra).output().expect("runs");
        assert!(out.status.success(), "scripts/postgres start: {}", String::from_utf8_lossy(&out.stderr));
        let url = String::from_utf8(out.stdout).expect("a URL").trim().to_owned();
        Self { dir, url }
    }
}

impl Drop for Cluster {
    fn drop(&mut self) {
        let script = concat!(env!("CARGO_MANIFEST_DIR"), "/scripts/postgres");
        let _ = std::process::Command::new(script).arg("stop").arg(&self.dir).status();
    }
}

/// Runs `imitate serve` over `db`, expecting it to refuse to start within a minute (a server
/// that starts is killed then, and the test fails); returns what it logged.
fn refused(dir: &std::path::Path, db: &str) -> String {
    use std::io::Read;
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_imitate"))
        .args(["serve", "--bind", "127.0.0.1:0", "--workers", "0", "--db", db])
        .env("RUST_LOG", "warn")
        .current_dir(dir)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("the binary runs");
    let deadline = Instant::now() + Duration::from_secs(60);
    let status = loop {
        if let Some(status) = child.try_wait().expect("waitable") {
            break Some(status);
        }
        if Instant::now() > deadline {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(100));
    };
    let mut log = String::new();
    child.stderr.take().expect("stderr").read_to_string(&mut log).expect("its log");
    assert!(status.is_some_and(|s| !s.success()), "serve --db {db} started ({status:?}): {log}");
    log
}

/// TLS to PostgreSQL: against a cluster that speaks TLS only (a throwaway CA and a server
/// certificate, `scripts/postgres start --ssl`), `sslmode=require` serves, and so does
/// `verify-full` with the CA, by IP and by name; `verify-full` with another CA is refused,
/// and so is plain text. Against a plain-text-only server (`IMITATE_TEST_POSTGRES`),
/// `require` is refused rather than served in clear.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
#[ignore = "needs PostgreSQL: scripts/test runs it on a throwaway cluster (IMITATE_TEST_POSTGRES)"]
async fn postgres_over_tls_serves_with_sslmode_require_and_verify_full_and_refuses_plain_text() {
    let plain = postgres_server().expect("IMITATE_TEST_POSTGRES must name a PostgreSQL server");
    let dir = tempfile::tempdir().expect("temp dir");
    let tls = Cluster::start(dir.path(), &["--ssl"]);
    let ca = tls.dir.join("ca.crt").display().to_string();
    // psql (libpq) creates it over TLS; the URL it returns has no parameters.
    let base = common::service::new_postgres_database(&format!("{}?sslmode=require", tls.url), "imitate_tls");
    let by_name = base.replacen("127.0.0.1", "localhost", 1);
    for db in [
        format!("{base}?sslmode=require"),
        format!("{base}?sslmode=verify-full&sslrootcert={ca}"),
        format!("{by_name}?sslmode=verify-full&sslrootcert={ca}"),
    ] {
        let server = ServerProcess::start(dir.path(), &db, &["--workers", "0"]);
        let c = server.client();
        let learner = create_learner(&c, json!({})).await;
        assert_eq!(c.get_ok(&format!("/v1/learners/{learner}")).await["id"], learner, "{db}");
        server.terminate(Duration::from_secs(30));
    }
    // The cluster refuses plain text, so the servers above spoke TLS.
    let log = refused(dir.path(), &format!("{base}?sslmode=disable"));
    assert!(log.contains("no encryption"), "{log}");
    // Another CA's certificate does not verify the server's.
    let other = dir.path().join("other-ca.crt");
    let made = std::process::Command::new("openssl")
        .args(["req", "-x509", "-newkey", "rsa:2048", "-nodes", "-days", "1", "-subj", "/CN=other-ca"])
        .args(["-addext", "basicConstraints=critical,CA:TRUE", "-keyout"])
        .arg(dir.path().join("other-ca.key"))
        .arg("-out")
        .arg(&other)
        .output()
        .expect("openssl runs");
    assert!(made.status.success(), "{}", String::from_utf8_lossy(&made.stderr));
    let log = refused(dir.path(), &format!("{base}?sslmode=verify-full&sslrootcert={}", other.display()));
    assert!(log.to_lowercase().contains("certificate"), "{log}");
    // A server that speaks plain text only is not used in clear when TLS is required.
    let plain_db = common::service::new_postgres_database(&plain, &format!("imitate_plain_{}", std::process::id()));
    let log = refused(dir.path(), &format!("{plain_db}?sslmode=require"));
    assert!(log.to_lowercase().contains("tls") || log.to_lowercase().contains("ssl"), "{log}");
}
