//! Starting the real service for tests: in-process on a random loopback port, or as the
//! `imitate serve` binary (for restart and crash tests), always on a fresh database: a
//! SQLite file in a temp dir, or, where `IMITATE_TEST_POSTGRES` names a PostgreSQL server
//! (`scripts/test` starts a throwaway one and runs the suite again), a new database on it.

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use imitate::server::{Application, ServerConfig};
use imitate::service::worker::WorkerConfig;
use serde_json::{Value, json};

/// The token every test server uses.
pub const TOKEN: &str = "test-token-0123456789";

/// A client of a running server.
#[derive(Clone)]
pub struct Client {
    /// `http://127.0.0.1:PORT`.
    pub base: String,
    http: reqwest::Client,
    token: Option<String>,
}

impl Client {
    /// A client of `base`, sending `token` on writes.
    pub fn new(base: String, token: Option<&str>) -> Self {
        let http = reqwest::Client::builder().no_proxy().build().expect("an HTTP client");
        Self { base, http, token: token.map(str::to_owned) }
    }

    /// GET, expecting JSON; returns (status, body).
    pub async fn get(&self, path: &str) -> (u16, Value) {
        let response = self.http.get(format!("{}{path}", self.base)).send().await.expect("GET is answered");
        let status = response.status().as_u16();
        (status, response.json().await.unwrap_or(Value::Null))
    }

    /// POST of a JSON body with the token; returns (status, body).
    pub async fn post(&self, path: &str, body: &Value) -> (u16, Value) {
        let mut request = self.http.post(format!("{}{path}", self.base)).json(body);
        if let Some(token) = &self.token {
            request = request.bearer_auth(token);
        }
        let response = request.send().await.expect("POST is answered");
        let status = response.status().as_u16();
        (status, response.json().await.unwrap_or(Value::Null))
    }

    /// POST that must answer `expected`; returns the body.
    pub async fn post_ok(&self, path: &str, body: &Value, expected: u16) -> Value {
        let (status, value) = self.post(path, body).await;
        assert_eq!(status, expected, "POST {path} {body}: {value}");
        value
    }

    /// GET that must answer 200; returns the body.
    pub async fn get_ok(&self, path: &str) -> Value {
        let (status, value) = self.get(path).await;
        assert_eq!(status, 200, "GET {path}: {value}");
        value
    }

    /// The raw HTTP client.
    pub fn http(&self) -> &reqwest::Client {
        &self.http
    }
}

/// The PostgreSQL server the tests run on instead of SQLite, if any: a URL of a database
/// on it (any one, to connect to) as a user who may create databases.
pub fn postgres_server() -> Option<String> {
    std::env::var("IMITATE_TEST_POSTGRES").ok().filter(|url| !url.is_empty())
}

/// A fresh, empty database for one test: `dir/imitate.db`, or a new database on the
/// PostgreSQL server of [`postgres_server`].
pub fn fresh_database(dir: &Path) -> String {
    let Some(server) = postgres_server() else { return dir.join("imitate.db").display().to_string() };
    static NEXT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    new_postgres_database(&server, &format!("imitate_test_{}_{n}", std::process::id()))
}

/// Creates database `name` on the PostgreSQL server of `server` (a URL of any database on
/// it), dropping one of that name first, and returns its URL.
pub fn new_postgres_database(server: &str, name: &str) -> String {
    let created = Command::new("psql")
        .args(["-X", "-q", "-v", "ON_ERROR_STOP=1", "-d", server])
        .args(["-c", &format!("DROP DATABASE IF EXISTS {name}"), "-c", &format!("CREATE DATABASE {name}")])
        .env("PGOPTIONS", "-c client_min_messages=warning")
        .status()
        .expect("psql runs");
    assert!(created.success(), "CREATE DATABASE {name} on {server}");
    let (base, _) = server.rsplit_once('/').expect("the URL names a database");
    format!("{base}/{name}")
}

/// A server running inside the test process.
pub struct TestServer {
    /// A client with the token.
    pub client: Client,
    /// The temp dir holding the SQLite database, or nothing (PostgreSQL).
    pub dir: tempfile::TempDir,
    /// The database address the server runs on.
    pub db: String,
}

/// Starts the service in-process on 127.0.0.1:0 over a fresh database, with a token.
pub async fn spawn(workers: usize) -> TestServer {
    spawn_with(workers, |_| {}).await
}

/// Like [`spawn`], with the configuration changed by `adjust` first (a server without a
/// token, short connection timeouts, …).
pub async fn spawn_with(workers: usize, adjust: impl FnOnce(&mut ServerConfig)) -> TestServer {
    let dir = tempfile::tempdir().expect("a temp dir");
    let mut config = ServerConfig {
        bind: "127.0.0.1:0".parse().expect("address"),
        db: fresh_database(dir.path()),
        token: Some(TOKEN.to_owned()),
        workers: WorkerConfig { workers, lease: Duration::from_secs(10), ..WorkerConfig::default() },
        ..ServerConfig::default()
    };
    adjust(&mut config);
    let token = config.token.clone();
    let db = config.db.clone();
    let app = Application::build(config).await.expect("the server starts");
    let addr = app.local_addr().expect("bound");
    tokio::spawn(app.run_until(std::future::pending()));
    TestServer { client: Client::new(format!("http://{addr}"), token.as_deref()), dir, db }
}

impl TestServer {
    /// `127.0.0.1:PORT`.
    pub fn addr(&self) -> String {
        self.client.base.trim_start_matches("http://").to_owned()
    }
}

/// The `imitate serve` binary, running.
pub struct ServerProcess {
    child: Child,
    /// `http://127.0.0.1:PORT`.
    pub base: String,
    /// Lines it logged (stderr), collected in the background.
    pub log: mpsc::Receiver<String>,
    /// What it logged up to and including the line with the address it listens on.
    pub startup_log: Vec<String>,
}

impl ServerProcess {
    /// Starts the binary on 127.0.0.1:0 over `db`, with the token in `dir/token`, and waits
    /// until it logs the address it listens on.
    pub fn start(dir: &Path, db: impl AsRef<std::ffi::OsStr>, extra: &[&str]) -> Self {
        let token_file: PathBuf = dir.join("token");
        std::fs::write(&token_file, format!("{TOKEN}\n")).expect("token file");
        Self::start_with_token_file(&token_file, db, extra)
    }

    /// Starts the binary as [`ServerProcess::start`] does, with the token in `token_file` as
    /// it is.
    pub fn start_with_token_file(token_file: &Path, db: impl AsRef<std::ffi::OsStr>, extra: &[&str]) -> Self {
        Self::start_with_env(token_file, db, extra, &[])
    }

    /// Starts the binary as [`ServerProcess::start_with_token_file`] does, with these
    /// environment variables besides (`IMITATE_LOG_FORMAT`, …).
    pub fn start_with_env(
        token_file: &Path,
        db: impl AsRef<std::ffi::OsStr>,
        extra: &[&str],
        env: &[(&str, &str)],
    ) -> Self {
        let mut child = Command::new(env!("CARGO_BIN_EXE_imitate"))
            .args(["serve", "--bind", "127.0.0.1:0", "--db"])
            .arg(db)
            .arg("--token-file")
            .arg(token_file)
            .args(extra)
            .env("RUST_LOG", "warn,imitate=info")
            .envs(env.iter().copied())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .expect("the binary starts");
        let (tx, rx) = mpsc::channel();
        if let Some(stderr) = child.stderr.take() {
            std::thread::spawn(move || {
                for line in BufReader::new(stderr).lines().map_while(Result::ok) {
                    if tx.send(line).is_err() {
                        break;
                    }
                }
            });
        }
        let deadline = Instant::now() + Duration::from_secs(30);
        let mut startup_log = Vec::new();
        loop {
            match rx.recv_timeout(deadline.saturating_duration_since(Instant::now())) {
                Ok(line) => {
                    startup_log.push(line.clone());
                    // `addr=127.0.0.1:PORT` in text, `"addr":"127.0.0.1:PORT"` in JSON.
                    let text = line.split("addr=").nth(1).and_then(|rest| rest.split_whitespace().next());
                    let json = line.split("\"addr\":\"").nth(1).and_then(|rest| rest.split('"').next());
                    if let Some(addr) = text.or(json).filter(|_| line.contains("listening")) {
                        let base = format!("http://{addr}");
                        return Self { child, base, log: rx, startup_log };
                    }
                }
                Err(error) => {
                    let _ = child.kill();
                    let _ = child.wait();
                    panic!("the server did not log the address it listens on: {error}; it logged {startup_log:#?}");
                }
            }
        }
    }

    /// A client with the token.
    pub fn client(&self) -> Client {
        Client::new(self.base.clone(), Some(TOKEN))
    }

    /// Its process id.
    pub fn pid(&self) -> u32 {
        self.child.id()
    }

    /// Kills it with SIGKILL: no shutdown at all.
    pub fn kill_9(mut self) {
        self.child.kill().expect("kill -9");
        self.child.wait().expect("reaped");
    }

    /// Sends SIGTERM and waits (at most `limit`) for it to exit; returns its exit status.
    pub fn terminate(self, limit: Duration) -> std::process::ExitStatus {
        self.terminate_logged(limit).0
    }

    /// Sends SIGTERM and waits (at most `limit`) for it to exit; returns its exit status and
    /// every line it logged after start-up.
    pub fn terminate_logged(mut self, limit: Duration) -> (std::process::ExitStatus, Vec<String>) {
        let pid = self.child.id().to_string();
        let sent = Command::new("kill").args(["-TERM", &pid]).status().expect("kill runs");
        assert!(sent.success(), "SIGTERM sent");
        let deadline = Instant::now() + limit;
        loop {
            if let Some(status) = self.child.try_wait().expect("waitable") {
                // The process is gone, so its stderr ends soon: collect what is left.
                let mut lines = Vec::new();
                while let Ok(line) = self.log.recv_timeout(Duration::from_secs(5)) {
                    lines.push(line);
                }
                return (status, lines);
            }
            assert!(Instant::now() < deadline, "the server did not exit within {limit:?} of SIGTERM");
            std::thread::sleep(Duration::from_millis(50));
        }
    }
}

impl Drop for ServerProcess {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Creates a learner with `config` overrides; returns its id.
pub async fn create_learner(client: &Client, config: Value) -> i64 {
    let body = client.post_ok("/v1/learners", &json!({ "name": "test", "seed": 7, "config": config }), 201).await;
    body["id"].as_i64().expect("a learner id")
}

/// Creates a task from the catalog; returns its id.
pub async fn create_catalog_task(client: &Client, catalog_id: &str) -> i64 {
    let body = client.post_ok("/v1/tasks", &json!({ "catalog_id": catalog_id }), 201).await;
    body["id"].as_i64().expect("a task id")
}

/// The reward the built-in simulator gives an episode's policy.
pub fn simulate(catalog_id: &str, episode: &Value) -> f64 {
    let task = imitate::task::catalog::Catalog::builtin().get(catalog_id).expect("a catalog task");
    let named: Vec<imitate::world::NamedAction> =
        serde_json::from_value(episode["policy"].clone()).expect("the policy is a list of actions");
    let actions: Vec<_> =
        named.iter().map(|a| a.resolve(&task.environment).expect("the action names objects of the task")).collect();
    let agent = imitate::world::AgentSpec::imitator();
    task.execute(&agent, &actions).expect("the policy executes").score.reward
}

/// Polls `path` until `done` holds of its body, at most `limit`.
pub async fn wait_for(client: &Client, path: &str, limit: Duration, done: impl Fn(&Value) -> bool) -> Value {
    let deadline = Instant::now() + limit;
    loop {
        let (status, body) = client.get(path).await;
        if status == 200 && done(&body) {
            return body;
        }
        assert!(Instant::now() < deadline, "GET {path} did not reach the state within {limit:?}: {body}");
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
}

/// Every episode of a learner, paging through the list.
pub async fn all_episodes(client: &Client, learner: i64) -> Vec<Value> {
    let mut episodes = Vec::new();
    let mut after = 0;
    loop {
        let page = client.get_ok(&format!("/v1/learners/{learner}/episodes?after={after}&limit=1000")).await;
        let page = page.as_array().expect("a list").clone();
        let Some(last) = page.last() else { break };
        after = last["id"].as_i64().expect("id");
        episodes.extend(page);
    }
    episodes
}
