//! A kill -9 soak on PostgreSQL: three `imitate serve` processes (`--workers 1
//! --lease-secs 2`) on one database, one learner with a deliberately heavy network (so that
//! a retraining lasts seconds), a practice job on it (10,000 episodes, the most the service
//! takes, of trash-metal and simple-05), and concurrent trainers creating episodes on one
//! process and posting their rewards to another. Each cycle waits until a
//! job of the learner runs (a retraining if one does, else the practice job), kills the
//! process that holds it with SIGKILL, starts a replacement on the same database and waits
//! until the job is taken over (its lease is 2 s), then a few seconds more. At the end the
//! servers are stopped with SIGTERM and the database itself is checked: every
//! acknowledged reward stored and unchanged, nothing done twice (one derivation per
//! rewarded episode, one retraining per derivation, one network version and one event per
//! retraining), no job failed, the network versions a line, and the counts the service
//! keeps equal to what the history says.
//!
//! Needs a PostgreSQL server: `IMITATE_BENCH_POSTGRES` (`scripts/postgres start DIR` prints
//! such a URL); or, with `IMITATE_SOAK_SQLITE=1` instead, the three processes share one
//! SQLite file in a temp dir (the lock sampling then finds nothing to sample). Knobs: `IMITATE_SOAK_CYCLES` (default 30), `IMITATE_SOAK_TRAINERS` (6),
//! `IMITATE_SOAK_PAUSE_SECS` (seconds from the killed job's takeover to the next cycle, 6:
//! time for a retraining of about 4 s to finish), `IMITATE_SOAK_HIDDEN` (hidden units, 300),
//! `IMITATE_SOAK_UPDATES` (max updates, 2000), `IMITATE_SOAK_LOG` (a file to write every
//! server's log to).
//!
//! `cargo bench --bench kill_soak` (a plain binary; it prints its figures, and exits 1 if an
//! invariant was violated).

#[path = "../tests/common/mod.rs"]
#[allow(unused_imports, missing_docs)]
mod common;

use std::collections::{BTreeMap, HashMap, HashSet};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, RwLock};
use std::time::{Duration, Instant};

use common::service::{
    Client, ServerProcess, TOKEN, create_catalog_task, create_learner, new_postgres_database, simulate,
};
use imitate::storage::Database;
use serde_json::{Value, json};

fn env_number(name: &str, default: u64) -> u64 {
    std::env::var(name).ok().and_then(|v| v.parse().ok()).unwrap_or(default)
}

/// What a request came back with.
enum Answer {
    /// An HTTP answer: status and JSON body (null if none).
    Http(u16, Value),
    /// No answer: the connection failed or timed out.
    Unreachable { timeout: bool, error: String },
}

/// GET (`body` none) or POST with the token, never panicking on a dead server.
async fn send(c: &Client, path: &str, body: Option<&Value>) -> Answer {
    let url = format!("{}{path}", c.base);
    let request = match body {
        Some(body) => c.http().post(url).bearer_auth(TOKEN).json(body),
        None => c.http().get(url),
    };
    match request.timeout(Duration::from_secs(120)).send().await {
        Ok(response) => {
            let status = response.status().as_u16();
            Answer::Http(status, response.json().await.unwrap_or(Value::Null))
        }
        Err(error) => {
            let timeout = error.is_timeout();
            let mut text = error.to_string();
            let mut source = std::error::Error::source(&error);
            while let Some(s) = source {
                text.push_str(&format!(": {s}"));
                source = s.source();
            }
            Answer::Unreachable { timeout, error: text }
        }
    }
}

/// Counters shared by the trainers and the killer.
#[derive(Default)]
struct Stats {
    episodes_created: AtomicUsize,
    rewards_acknowledged: AtomicUsize,
    /// Connection errors to a server that had been (or was being) killed: expected.
    unreachable_killed: AtomicUsize,
    /// Connection errors to a server that was alive: not expected.
    unreachable_live: AtomicUsize,
    timeouts: AtomicUsize,
    server_errors: AtomicUsize,
    other_status: AtomicUsize,
    /// The first unexpected answers, for the report.
    samples: Mutex<Vec<String>>,
}

impl Stats {
    fn sample(&self, what: String) {
        let mut samples = self.samples.lock().expect("samples");
        if samples.len() < 20 {
            samples.push(what);
        }
    }

    /// Counts a failed request to `base`.
    fn unreachable(&self, killed: &Mutex<HashSet<String>>, base: &str, path: &str, timeout: bool, error: &str) {
        if timeout {
            self.timeouts.fetch_add(1, Ordering::Relaxed);
            self.sample(format!("timeout {base}{path}: {error}"));
        } else if killed.lock().expect("killed").contains(base) {
            self.unreachable_killed.fetch_add(1, Ordering::Relaxed);
        } else {
            self.unreachable_live.fetch_add(1, Ordering::Relaxed);
            self.sample(format!("connection error to a live server {base}{path}: {error}"));
        }
    }

    /// Counts an unexpected HTTP answer.
    fn unexpected(&self, base: &str, path: &str, status: u16, body: &Value) {
        if status >= 500 {
            self.server_errors.fetch_add(1, Ordering::Relaxed);
        } else {
            self.other_status.fetch_add(1, Ordering::Relaxed);
        }
        self.sample(format!("{status} from {base}{path}: {body}"));
    }
}

/// What trainers and the killer share.
struct Shared {
    /// Clients of the live servers.
    clients: RwLock<Vec<Client>>,
    /// Bases of servers killed (marked just before the kill).
    killed: Mutex<HashSet<String>>,
    /// Every acknowledged (200) reward: episode id → reward.
    acknowledged: Mutex<HashMap<i64, f64>>,
    stats: Stats,
    stop: AtomicBool,
}

impl Shared {
    fn live(&self) -> Vec<Client> {
        self.clients.read().expect("clients").clone()
    }
}

/// One trainer: episodes on server k, rewards on another, until told to stop.
async fn trainer(shared: Arc<Shared>, n: usize, learner: i64, task: i64) {
    let create_path = format!("/v1/learners/{learner}/episodes");
    let mut round = n;
    while !shared.stop.load(Ordering::Relaxed) {
        round += 1;
        let clients = shared.live();
        let k = round % clients.len();
        let episode = match send(&clients[k], &create_path, Some(&json!({ "task_id": task }))).await {
            Answer::Http(201, episode) => episode,
            Answer::Http(status, body) => {
                shared.stats.unexpected(&clients[k].base, &create_path, status, &body);
                tokio::time::sleep(Duration::from_millis(100)).await;
                continue;
            }
            Answer::Unreachable { timeout, error } => {
                shared.stats.unreachable(&shared.killed, &clients[k].base, &create_path, timeout, &error);
                tokio::time::sleep(Duration::from_millis(50)).await;
                continue;
            }
        };
        shared.stats.episodes_created.fetch_add(1, Ordering::Relaxed);
        let Some(id) = episode["id"].as_i64() else {
            shared.stats.sample(format!("an episode without an id: {episode}"));
            continue;
        };
        let reward = simulate("trash-metal", &episode);
        let reward_path = format!("/v1/episodes/{id}/reward");
        // Another server than the one that planned it; after a connection error, the next.
        for attempt in 0..30 {
            let clients = shared.live();
            let c = &clients[(k + 1 + attempt) % clients.len()];
            match send(c, &reward_path, Some(&json!({ "reward": reward }))).await {
                Answer::Http(200, _) => {
                    shared.stats.rewards_acknowledged.fetch_add(1, Ordering::Relaxed);
                    let mut acknowledged = shared.acknowledged.lock().expect("acknowledged");
                    if let Some(earlier) = acknowledged.insert(id, reward)
                        && earlier.to_bits() != reward.to_bits()
                    {
                        shared.stats.sample(format!("episode {id} acknowledged with {earlier} and {reward}"));
                    }
                    break;
                }
                Answer::Http(status, body) => {
                    shared.stats.unexpected(&c.base, &reward_path, status, &body);
                    if status < 500 {
                        break;
                    }
                }
                Answer::Unreachable { timeout, error } => {
                    shared.stats.unreachable(&shared.killed, &c.base, &reward_path, timeout, &error);
                }
            }
            tokio::time::sleep(Duration::from_millis(50)).await;
        }
    }
}

/// The practice job's request: the most episodes the service takes.
fn practice_request() -> Value {
    json!({ "episodes": 10_000, "catalog_ids": ["trash-metal", "simple-05"] })
}

/// Starts a new practice job on the learner if none is queued or running; its id. Asks the
/// first live server that answers.
async fn restart_practice(shared: &Shared, learner: i64) -> Option<i64> {
    'servers: for c in shared.live() {
        let mut practising = false;
        for status in ["queued", "running"] {
            let path = format!("/v1/jobs?learner_id={learner}&status={status}");
            match send(&c, &path, None).await {
                Answer::Http(200, Value::Array(jobs)) => practising |= jobs.iter().any(|j| j["kind"] == "practice"),
                Answer::Http(status, body) => {
                    shared.stats.unexpected(&c.base, &path, status, &body);
                    continue 'servers;
                }
                Answer::Unreachable { timeout, error } => {
                    shared.stats.unreachable(&shared.killed, &c.base, &path, timeout, &error);
                    continue 'servers;
                }
            }
        }
        if practising {
            return None;
        }
        let path = format!("/v1/learners/{learner}/practice");
        match send(&c, &path, Some(&practice_request())).await {
            Answer::Http(202, job) => return job["id"].as_i64(),
            Answer::Http(status, body) => shared.stats.unexpected(&c.base, &path, status, &body),
            Answer::Unreachable { timeout, error } => {
                shared.stats.unreachable(&shared.killed, &c.base, &path, timeout, &error)
            }
        }
    }
    None
}

/// The running jobs of the learner, asked of any live server.
async fn running_jobs(shared: &Shared, learner: i64) -> Vec<Value> {
    let path = format!("/v1/jobs?learner_id={learner}&status=running");
    for c in shared.live() {
        match send(&c, &path, None).await {
            Answer::Http(200, Value::Array(jobs)) => return jobs,
            Answer::Http(status, body) => shared.stats.unexpected(&c.base, &path, status, &body),
            Answer::Unreachable { timeout, error } => {
                shared.stats.unreachable(&shared.killed, &c.base, &path, timeout, &error)
            }
        }
    }
    Vec::new()
}

/// A running job held by one of `servers`: (index of the server, job), a retraining if
/// one is within `prefer`, else the practice job, else any; none within `limit`.
async fn victim(
    shared: &Shared,
    servers: &[ServerProcess],
    learner: i64,
    prefer: Duration,
    limit: Duration,
) -> Option<(usize, Value)> {
    let started = Instant::now();
    while started.elapsed() < limit {
        let jobs = running_jobs(shared, learner).await;
        let held: Vec<(usize, &Value)> = jobs
            .iter()
            .filter_map(|job| {
                let owner = job["lease_owner"].as_str()?;
                let k = servers.iter().position(|s| owner.contains(&format!("-{}-", s.pid())))?;
                Some((k, job))
            })
            .collect();
        let pick = |kind: &str| held.iter().find(|(_, j)| j["kind"] == kind).map(|(k, j)| (*k, (*j).clone()));
        if let Some(found) = pick("retraining") {
            return Some(found);
        }
        if started.elapsed() >= prefer {
            if let Some(found) = pick("practice") {
                return Some(found);
            }
            if let Some((k, j)) = held.first() {
                return Some((*k, (*j).clone()));
            }
        }
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
    None
}

/// Waits until the killed `job` is no longer the dead `owner`'s: taken over (or given up,
/// or otherwise ended); how long after `killed_at`, and what became of it.
async fn taken_over(
    shared: &Shared,
    job: &Value,
    owner: &str,
    killed_at: Instant,
    limit: Duration,
) -> (Option<Duration>, String) {
    let path = format!("/v1/jobs/{}", job["id"]);
    while killed_at.elapsed() < limit {
        for c in shared.live() {
            match send(&c, &path, None).await {
                Answer::Http(200, now) => {
                    if now["status"] != "running" || now["lease_owner"].as_str() != Some(owner) {
                        let delay = killed_at.elapsed();
                        let what = if now["status"] == "running" {
                            format!("taken over after {delay:.1?} (takeovers {})", now["takeovers"])
                        } else {
                            format!(
                                "{} after {delay:.1?} (takeovers {}, error {})",
                                now["status"], now["takeovers"], now["error"]
                            )
                        };
                        return (Some(delay), what);
                    }
                    break;
                }
                Answer::Http(status, body) => shared.stats.unexpected(&c.base, &path, status, &body),
                Answer::Unreachable { timeout, error } => {
                    shared.stats.unreachable(&shared.killed, &c.base, &path, timeout, &error)
                }
            }
        }
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
    (None, format!("NOT taken over within {limit:?}"))
}

/// Samples PostgreSQL's lock table every 20 ms until the trainers stop: (samples, samples in
/// which some transaction held the learner's advisory lock, most transactions seen waiting
/// for it at once).
async fn sample_learner_lock(shared: Arc<Shared>, db: String, learner: i64) -> (u64, u64, i64) {
    let Ok(db) = Database::open_with(&db, 1).await else { return (0, 0, 0) };
    let (mut samples, mut held, mut most_waiting) = (0, 0, 0);
    while !shared.stop.load(Ordering::Relaxed) {
        let row: Result<(i64, i64), _> = sqlx::query_as(
            "SELECT COUNT(*) FILTER (WHERE granted), COUNT(*) FILTER (WHERE NOT granted) FROM pg_locks
             WHERE locktype = 'advisory' AND CAST(objid AS BIGINT) = $1",
        )
        .bind(learner)
        .fetch_one(db.pool())
        .await;
        if let Ok((granted, waiting)) = row {
            samples += 1;
            held += u64::from(granted > 0);
            most_waiting = most_waiting.max(waiting);
        }
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
    db.close().await;
    (samples, held, most_waiting)
}

/// Log lines at WARN or ERROR, or of a panic.
fn notable(line: &str) -> bool {
    line.contains(" WARN ") || line.contains(" ERROR ") || line.contains("panicked")
}

/// Starts a server on `db` off the runtime's threads.
async fn start_server(dir: &std::path::Path, db: &str) -> ServerProcess {
    let (dir, db) = (dir.to_owned(), db.to_owned());
    tokio::task::spawn_blocking(move || ServerProcess::start(&dir, &db, &["--workers", "1", "--lease-secs", "2"]))
        .await
        .expect("a server starts")
}

/// `query` with each `JSON_FIELD(column, key)` written in the backend's SQL: PostgreSQL's
/// `column::jsonb->>'key'`, SQLite's `json_extract(column, '$.key')`.
fn json_fields(query: &str, backend: imitate::storage::Backend) -> String {
    let mut out = String::new();
    let mut rest = query;
    while let Some(at) = rest.find("JSON_FIELD(") {
        out.push_str(&rest[..at]);
        let inner = &rest[at + "JSON_FIELD(".len()..];
        let end = inner.find(')').expect("JSON_FIELD(column, key)");
        let (column, key) = inner[..end].split_once(',').expect("JSON_FIELD(column, key)");
        let (column, key) = (column.trim(), key.trim());
        out.push_str(&match backend {
            imitate::storage::Backend::Postgres => format!("{column}::jsonb->>'{key}'"),
            imitate::storage::Backend::Sqlite => format!("json_extract({column}, '$.{key}')"),
        });
        rest = &inner[end + 1..];
    }
    out.push_str(rest);
    out
}

/// The database checks; returns the number of violated invariants, having printed each.
async fn check_database(db_url: &str, learner: i64, acknowledged: &HashMap<i64, f64>) -> Violations {
    let db = Database::open(db_url).await.expect("the database opens");
    let pool = db.pool();
    let mut v = Violations::default();

    // Every acknowledged reward, stored once and unchanged.
    let rows: Vec<(i64, Option<f64>)> = sqlx::query_as("SELECT id, reward FROM episodes WHERE learner_id = $1")
        .bind(learner)
        .fetch_all(pool)
        .await
        .expect("episodes");
    let stored: HashMap<i64, Option<f64>> = rows.iter().copied().collect();
    let mut lost = Vec::new();
    for (id, reward) in acknowledged {
        match stored.get(id) {
            Some(Some(r)) if r.to_bits() == reward.to_bits() => {}
            other => lost.push(format!("episode {id}: acknowledged {reward}, stored {other:?}")),
        }
    }
    lost.sort();
    v.lost_or_changed = lost.len();
    for line in lost.iter().take(20) {
        println!("VIOLATION lost or changed reward: {line}");
    }
    // What a crash or a takeover could really write twice (episode ids are a primary key, so
    // no episode row can be): a reward accepted twice queues a second derivation of its
    // episode; a derivation finished by two workers queues two retrainings; a retraining
    // finished twice writes two network versions and two progress events.
    for (what, query) in [
        (
            "derivation jobs of one episode",
            "SELECT COUNT(*) FROM (SELECT JSON_FIELD(payload, episode_id) FROM jobs WHERE kind = 'derivation'
             GROUP BY 1 HAVING COUNT(*) > 1) d",
        ),
        (
            "retraining jobs of one derivation job",
            "SELECT COUNT(*) FROM (SELECT JSON_FIELD(payload, derivation_job_id) FROM jobs WHERE kind = 'retraining'
             GROUP BY 1 HAVING COUNT(*) > 1) d",
        ),
        (
            "network versions written by one retraining job",
            "SELECT COUNT(*) FROM (SELECT job_id FROM network_versions WHERE job_id IS NOT NULL
             GROUP BY job_id HAVING COUNT(*) > 1) d",
        ),
        (
            "retraining events of one job",
            "SELECT COUNT(*) FROM (SELECT JSON_FIELD(data, job_id) FROM progress_events WHERE kind = 'retraining'
             GROUP BY 1 HAVING COUNT(*) > 1) d",
        ),
    ] {
        let query = json_fields(query, db.backend());
        let (n,): (i64,) = sqlx::query_as(&query).fetch_one(pool).await.expect("duplicates");
        if n > 0 {
            println!("VIOLATION duplicates: {n} {what}");
        }
        v.duplicates += n;
    }
    let (trainer_episodes, unrewarded): (i64, i64) = sqlx::query_as(
        "SELECT COUNT(*) FILTER (WHERE job_id IS NULL), COUNT(*) FILTER (WHERE reward IS NULL)
         FROM episodes WHERE learner_id = $1",
    )
    .bind(learner)
    .fetch_one(pool)
    .await
    .expect("episode counts");
    v.episodes = (rows.len(), trainer_episodes, unrewarded);

    // Jobs.
    let (jobs, takeovers): (i64, i64) =
        sqlx::query_as("SELECT COUNT(*), CAST(COALESCE(SUM(takeovers), 0) AS BIGINT) FROM jobs")
            .fetch_one(pool)
            .await
            .expect("jobs");
    v.jobs = jobs;
    v.takeovers = takeovers;
    let by_kind: Vec<(String, String, i64, i64)> = sqlx::query_as(
        "SELECT kind, status, COUNT(*), CAST(MAX(takeovers) AS BIGINT) FROM jobs
         GROUP BY kind, status ORDER BY kind, status",
    )
    .fetch_all(pool)
    .await
    .expect("jobs by kind");
    for (kind, status, n, most) in &by_kind {
        println!("jobs {kind} {status}: {n} (most takeovers of one: {most})");
    }
    let failed: Vec<(i64, String, i64, i64, Option<String>)> =
        sqlx::query_as("SELECT id, kind, attempts, takeovers, error FROM jobs WHERE status = 'failed' ORDER BY id")
            .fetch_all(pool)
            .await
            .expect("failed jobs");
    for (id, kind, attempts, takeovers, error) in &failed {
        println!("VIOLATION failed job {id} ({kind}, attempts {attempts}, takeovers {takeovers}): {error:?}");
    }
    v.failed = failed.len();
    v.failed_by_takeovers =
        failed.iter().filter(|f| f.4.as_deref().is_some_and(|e| e.contains("lost their lease"))).count();
    let still_running: Vec<(i64, String, Option<String>, Option<i64>)> =
        sqlx::query_as("SELECT id, kind, lease_owner, lease_until FROM jobs WHERE status = 'running' ORDER BY id")
            .fetch_all(pool)
            .await
            .expect("running jobs");
    for (id, kind, owner, until) in &still_running {
        println!("note: job {id} ({kind}) still running after shutdown, lease {owner:?} until {until:?}");
    }
    let durations: Vec<(i64,)> = sqlx::query_as(
        "SELECT finished_at - started_at FROM jobs
         WHERE kind = 'retraining' AND status = 'succeeded' AND takeovers = 0 ORDER BY 1",
    )
    .fetch_all(pool)
    .await
    .expect("durations");
    if let (Some(first), Some(last)) = (durations.first(), durations.last()) {
        let median = durations[durations.len() / 2].0;
        println!(
            "retraining duration (succeeded, never taken over; {} jobs): min {} ms, median {median} ms, max {} ms",
            durations.len(),
            first.0,
            last.0
        );
    }

    // Network versions form a line.
    let versions: Vec<(i64, Option<i64>)> =
        sqlx::query_as("SELECT version, parent_version FROM network_versions WHERE learner_id = $1 ORDER BY version")
            .bind(learner)
            .fetch_all(pool)
            .await
            .expect("versions");
    v.versions = versions.len();
    v.line_ok = versions
        .iter()
        .enumerate()
        .all(|(i, &(version, parent))| version == i as i64 && parent == if i == 0 { None } else { Some(i as i64 - 1) });
    if !v.line_ok {
        println!("VIOLATION network versions are no line: {versions:?}");
    }

    // Constraints.
    let mut constraint = |name: &str, n: i64| {
        if n != 0 {
            println!("VIOLATION {name}: {n}");
        }
        v.constraints += n;
    };
    let count = |sql: &'static str| async move {
        let (n,): (i64,) = sqlx::query_as(sql).fetch_one(pool).await.expect(sql);
        n
    };
    constraint(
        "running jobs without a lease",
        count("SELECT COUNT(*) FROM jobs WHERE status = 'running' AND (lease_owner IS NULL OR lease_until IS NULL)")
            .await,
    );
    constraint(
        "jobs with a lease that are not running",
        count(
            "SELECT COUNT(*) FROM jobs
             WHERE status <> 'running' AND (lease_owner IS NOT NULL OR lease_until IS NOT NULL)",
        )
        .await,
    );
    constraint(
        "episodes whose reward and rewarded_at disagree on NULL",
        count("SELECT COUNT(*) FROM episodes WHERE (reward IS NULL) <> (rewarded_at IS NULL)").await,
    );
    constraint(
        "learners whose episode counts differ from their episodes",
        count(
            "SELECT COUNT(*) FROM learners l LEFT JOIN
                 (SELECT learner_id, COUNT(*) AS n, COUNT(reward) AS r FROM episodes GROUP BY learner_id) e
                 ON e.learner_id = l.id
             WHERE l.episodes_handed_out <> COALESCE(e.n, 0) OR l.episodes_rewarded <> COALESCE(e.r, 0)",
        )
        .await,
    );
    constraint(
        "task_episodes rows that differ from the episodes",
        count(
            "SELECT COUNT(*) FROM
                 (SELECT learner_id, task_id, COUNT(*) AS n, MAX(id) AS last FROM episodes
                  GROUP BY learner_id, task_id) e
                 FULL OUTER JOIN task_episodes t ON t.learner_id = e.learner_id AND t.task_id = e.task_id
             WHERE e.n IS DISTINCT FROM t.episodes OR e.last IS DISTINCT FROM t.last_episode_id",
        )
        .await,
    );
    constraint(
        "policy_rewards rows that differ from the best reward of their episodes",
        count(
            "SELECT COUNT(*) FROM
                 (SELECT learner_id, task_id, actions, MAX(reward) AS best FROM episodes WHERE reward IS NOT NULL
                  GROUP BY learner_id, task_id, actions) e
                 FULL OUTER JOIN policy_rewards p
                 ON p.learner_id = e.learner_id AND p.task_id = e.task_id AND p.actions = e.actions
             WHERE e.best IS DISTINCT FROM p.reward",
        )
        .await,
    );
    let learner_row: (i64, i64, i64) =
        sqlx::query_as("SELECT network_version, episodes_handed_out, episodes_rewarded FROM learners WHERE id = $1")
            .bind(learner)
            .fetch_one(pool)
            .await
            .expect("learner");
    println!(
        "learner {learner}: network version {}, episodes handed out {}, rewarded {}",
        learner_row.0, learner_row.1, learner_row.2
    );
    let practice: Vec<(i64, String, i64, i64, Option<String>)> = sqlx::query_as(
        "SELECT id, status, attempts, takeovers, progress FROM jobs WHERE kind = 'practice' ORDER BY id",
    )
    .fetch_all(pool)
    .await
    .expect("practice");
    for (id, status, attempts, takeovers, progress) in &practice {
        println!("practice job {id}: {status}, attempts {attempts}, takeovers {takeovers}, progress {progress:?}");
    }
    db.close().await;
    v
}

/// What the database check found.
#[derive(Default)]
struct Violations {
    lost_or_changed: usize,
    duplicates: i64,
    /// (episodes of the learner, of them created by trainers, without a reward).
    episodes: (usize, i64, i64),
    jobs: i64,
    takeovers: i64,
    failed: usize,
    /// Of them, given up after `max_takeovers` takeovers (without progress).
    failed_by_takeovers: usize,
    versions: usize,
    line_ok: bool,
    constraints: i64,
}

fn main() {
    let sqlite = std::env::var("IMITATE_SOAK_SQLITE").is_ok_and(|v| v == "1");
    let postgres = std::env::var("IMITATE_BENCH_POSTGRES").ok().filter(|u| !u.is_empty());
    // An empty server URL: the SQLite file.
    let Some(server) = (if sqlite { Some(String::new()) } else { postgres }) else {
        eprintln!(
            "kill_soak needs a PostgreSQL server: set IMITATE_BENCH_POSTGRES to the URL of a database on it, as a user \
             who may CREATE DATABASE.\n`scripts/postgres start DIR` (DIR must not exist) starts a throwaway one and \
             prints such a URL; `scripts/postgres stop DIR` stops it.\n  e.g. url=$(scripts/postgres start \
             /tmp/soak-pg/cluster) && IMITATE_BENCH_POSTGRES=$url cargo bench --bench kill_soak; \
             scripts/postgres stop /tmp/soak-pg/cluster"
        );
        std::process::exit(2);
    };
    let cycles = env_number("IMITATE_SOAK_CYCLES", 30) as usize;
    let trainers = env_number("IMITATE_SOAK_TRAINERS", 6) as usize;
    let pause = Duration::from_secs(env_number("IMITATE_SOAK_PAUSE_SECS", 6));
    let hidden = env_number("IMITATE_SOAK_HIDDEN", 300);
    let updates = env_number("IMITATE_SOAK_UPDATES", 2000);
    let runtime = tokio::runtime::Builder::new_multi_thread().worker_threads(2).enable_all().build().expect("runtime");
    let violated = runtime.block_on(soak(&server, cycles, trainers, pause, hidden, updates));
    if violated > 0 {
        println!("{violated} invariant(s) violated");
        std::process::exit(1);
    }
}

async fn soak(server: &str, cycles: usize, trainers: usize, pause: Duration, hidden: u64, updates: u64) -> usize {
    let started = Instant::now();
    let dir = tempfile::tempdir().expect("temp dir");
    // An empty server: a SQLite file of the temp dir.
    let (db, backend) = if server.is_empty() {
        (dir.path().join("soak.db").display().to_string(), "SQLite file")
    } else {
        (new_postgres_database(server, "imitate_bench_kill_soak"), "PostgreSQL database")
    };
    let heavy = json!({ "hidden_units": hidden, "max_updates": updates, "check_every": updates, "training_goal": 0.0 });
    println!("kill_soak: 3 x `imitate serve --workers 1 --lease-secs 2` on one {backend}");
    println!("config: {heavy}; {trainers} trainers; {cycles} cycles; {} s after each takeover", pause.as_secs());

    let mut servers = Vec::new();
    for _ in 0..3 {
        servers.push(start_server(dir.path(), &db).await);
    }
    let shared = Arc::new(Shared {
        clients: RwLock::new(servers.iter().map(ServerProcess::client).collect()),
        killed: Mutex::new(HashSet::new()),
        acknowledged: Mutex::new(HashMap::new()),
        stats: Stats::default(),
        stop: AtomicBool::new(false),
    });
    let first = shared.live();
    let learner = create_learner(&first[0], heavy).await;
    let task = create_catalog_task(&first[1], "trash-metal").await;
    let practice = first[2].post_ok(&format!("/v1/learners/{learner}/practice"), &practice_request(), 202).await;
    println!("learner {learner}, task {task}, practice job {}", practice["id"]);

    let mut tasks = Vec::new();
    for n in 0..trainers {
        tasks.push(tokio::spawn(trainer(Arc::clone(&shared), n, learner, task)));
    }

    let mut logs: Vec<String> = Vec::new();
    let mut kills = 0;
    let mut killed_kinds: BTreeMap<String, usize> = BTreeMap::new();
    let (mut delays, mut not_taken_over, mut practice_restarts) = (Vec::new(), 0, 0);
    let sampler = tokio::spawn(sample_learner_lock(Arc::clone(&shared), db.clone(), learner));
    for cycle in 1..=cycles {
        let (prefer, limit) = (Duration::from_secs(5), Duration::from_secs(30));
        let mut found = victim(&shared, &servers, learner, prefer, limit).await;
        if found.is_none() {
            // The trainers' rewards alone stop queueing derivations once the learner knows
            // trash-metal; the practice job keeps the learning jobs coming, until it ends.
            if let Some(id) = restart_practice(&shared, learner).await {
                println!("cycle {cycle}: no job ran for 30 s and no practice job is left: started practice job {id}");
                practice_restarts += 1;
            }
            found = victim(&shared, &servers, learner, prefer, Duration::from_secs(60)).await;
        }
        let Some((k, job)) = found else {
            println!("cycle {cycle}: no running job held by a live server within 90 s; no kill");
            continue;
        };
        let mut victim_server = servers.remove(k);
        let base = victim_server.base.clone();
        let pid = victim_server.pid();
        shared.killed.lock().expect("killed").insert(base.clone());
        shared.clients.write().expect("clients").retain(|c| c.base != base);
        let (_, empty) = std::sync::mpsc::channel();
        let log = std::mem::replace(&mut victim_server.log, empty);
        victim_server.kill_9();
        let killed_at = Instant::now();
        kills += 1;
        let kind = job["kind"].as_str().unwrap_or("?").to_owned();
        *killed_kinds.entry(kind.clone()).or_default() += 1;
        while let Ok(line) = log.recv_timeout(Duration::from_secs(2)) {
            logs.push(format!("[pid {pid}] {line}"));
        }
        let replacement = start_server(dir.path(), &db).await;
        shared.clients.write().expect("clients").push(replacement.client());
        servers.push(replacement);
        let owner = job["lease_owner"].as_str().unwrap_or_default();
        let (delay, outcome) = taken_over(&shared, &job, owner, killed_at, Duration::from_secs(60)).await;
        match delay {
            Some(delay) => delays.push(delay),
            None => not_taken_over += 1,
        }
        println!(
            "cycle {cycle}: killed pid {pid} holding {kind} job {} (takeovers before: {}); replacement pid {}; \
             {outcome} ({:.1?})",
            job["id"],
            job["takeovers"],
            servers.last().map(ServerProcess::pid).unwrap_or_default(),
            started.elapsed()
        );
        tokio::time::sleep(pause).await;
    }

    shared.stop.store(true, Ordering::Relaxed);
    for t in tasks {
        if let Err(error) = t.await {
            println!("a trainer panicked: {error}");
        }
    }
    let (samples, held, most_waiting) = sampler.await.unwrap_or_default();
    let mut bad_exits = 0;
    let stopping: Vec<_> = servers
        .into_iter()
        .map(|s| {
            let pid = s.pid();
            tokio::task::spawn_blocking(move || (pid, s.terminate_logged(Duration::from_secs(60))))
        })
        .collect();
    for s in stopping {
        match s.await {
            Ok((pid, (status, lines))) => {
                if !status.success() {
                    println!("VIOLATION server pid {pid} exited with {status} after SIGTERM");
                    bad_exits += 1;
                }
                logs.extend(lines.into_iter().map(|l| format!("[pid {pid}] {l}")));
            }
            Err(error) => {
                println!("VIOLATION a server did not stop on SIGTERM: {error}");
                bad_exits += 1;
            }
        }
    }

    let acknowledged = shared.acknowledged.lock().expect("acknowledged").clone();
    let v = check_database(&db, learner, &acknowledged).await;
    let s = &shared.stats;
    if let Ok(path) = std::env::var("IMITATE_SOAK_LOG") {
        match std::fs::write(&path, logs.join("\n") + "\n") {
            Ok(()) => println!("server logs: {path}"),
            Err(error) => println!("cannot write the server logs to {path}: {error}"),
        }
    }
    let notable_lines: Vec<&String> = logs.iter().filter(|l| notable(l)).collect();
    for line in notable_lines.iter().take(30) {
        println!("log: {line}");
    }
    for sample in s.samples.lock().expect("samples").iter() {
        println!("unexpected answer: {sample}");
    }
    let server_errors = s.server_errors.load(Ordering::Relaxed);
    println!("cycles: {cycles}");
    println!(
        "kills done: {kills} ({})",
        killed_kinds.iter().map(|(k, n)| format!("{k} {n}")).collect::<Vec<_>>().join(", ")
    );
    println!("episodes created (201): {}", s.episodes_created.load(Ordering::Relaxed));
    println!(
        "acknowledged rewards: {} (200 answers {})",
        acknowledged.len(),
        s.rewards_acknowledged.load(Ordering::Relaxed)
    );
    println!("lost or changed rewards: {}", v.lost_or_changed);
    println!(
        "duplicates (derivations per episode, retrainings per derivation, versions and events per retraining): {}",
        v.duplicates
    );
    println!("episodes stored: {} (by trainers {}, without reward {})", v.episodes.0, v.episodes.1, v.episodes.2);
    println!(
        "failed jobs: {} ({} given up after takeovers, {} other)",
        v.failed,
        v.failed_by_takeovers,
        v.failed - v.failed_by_takeovers
    );
    println!("practice jobs started after one ended: {practice_restarts}");
    delays.sort();
    println!(
        "takeover delay after a kill: median {:.1?}, max {:.1?} ({} measured, {not_taken_over} not within 60 s)",
        delays.get(delays.len() / 2).copied().unwrap_or_default(),
        delays.last().copied().unwrap_or_default(),
        delays.len()
    );
    println!(
        "learner's advisory lock held in {:.0}% of {samples} samples (every 20 ms), \
         most waiters at once {most_waiting}",
        100.0 * held as f64 / samples.max(1) as f64
    );
    println!("takeovers: {}", v.takeovers);
    println!("jobs: {}", v.jobs);
    println!("versions: {}", v.versions);
    println!("line ok: {}", v.line_ok);
    println!("constraint violations: {}", v.constraints);
    println!(
        "connection errors: {} to killed servers, {} to live servers, {} timeouts",
        s.unreachable_killed.load(Ordering::Relaxed),
        s.unreachable_live.load(Ordering::Relaxed),
        s.timeouts.load(Ordering::Relaxed)
    );
    println!("5xx: {server_errors}");
    println!("other unexpected statuses: {}", s.other_status.load(Ordering::Relaxed));
    println!("server log lines at WARN/ERROR/panic: {} of {}", notable_lines.len(), logs.len());
    println!("wall time: {:.1?}", started.elapsed());

    let mut violated = 0;
    for (bad, what) in [
        (kills < cycles, "fewer kills than cycles"),
        (v.lost_or_changed > 0, "acknowledged rewards lost or changed"),
        (v.duplicates > 0, "work done twice (duplicate derivations, retrainings, versions or events)"),
        (v.failed > 0, "failed jobs"),
        (!v.line_ok, "network versions not a line"),
        (v.constraints > 0, "constraint violations"),
        (server_errors > 0, "5xx answers"),
        (bad_exits > 0, "servers that did not exit cleanly on SIGTERM"),
    ] {
        if bad {
            println!("VIOLATED: {what}");
            violated += 1;
        }
    }
    violated
}
