//! `imitate serve`: the HTTP service, until Ctrl-C or SIGTERM.

use std::net::SocketAddr;
use std::path::{Path, PathBuf};
use std::time::Duration;

use clap::Args;

use imitate::server::{Application, PoolConfig, ServerConfig, WorkerProcess};
use imitate::service::Limits;
use imitate::service::worker::WorkerConfig;

use super::CliError;

#[derive(Debug, Args)]
pub struct ServeArgs {
    /// Address to listen on; beyond loopback only with a token.
    #[arg(long, env = "IMITATE_BIND", default_value = "127.0.0.1:8080")]
    bind: SocketAddr,
    /// The database: a SQLite file (a path or a `sqlite:` URL; created if missing), or a
    /// `postgres://user:password@host/db` URL that several processes may share.
    #[arg(long, env = "IMITATE_DB", default_value = "imitate.db")]
    db: String,
    /// Workers running derivation, retraining and practice jobs [default: the number of
    /// cores]; 0 serves requests only, leaving the jobs to other processes on the same
    /// PostgreSQL database (`imitate work`, or other servers); at most 1024.
    #[arg(long, env = "IMITATE_WORKERS",
          value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(0..=MAX_WORKERS as u64))]
    workers: Option<usize>,
    /// A file holding, on one line, the bearer token every write must carry; it should be
    /// readable by its owner only.
    #[arg(long, env = "IMITATE_TOKEN_FILE")]
    token_file: Option<PathBuf>,
    /// Seconds a job stays a worker's without renewal; a dead worker's job is taken up again
    /// after this long.
    #[arg(long, env = "IMITATE_LEASE_SECS", default_value_t = 30.0)]
    lease_secs: f64,
    /// Seconds shutdown waits for running jobs before handing them back.
    #[arg(long, env = "IMITATE_GRACE_SECS", default_value_t = 20.0)]
    grace_secs: f64,
    #[command(flatten)]
    pool: PoolArgs,
    /// Seconds a client has to send a whole request head, from its first byte.
    #[arg(long, env = "IMITATE_HEADER_READ_TIMEOUT_SECS", default_value_t = 10.0)]
    header_read_timeout_secs: f64,
    /// Seconds a connection with no request in flight is kept open for the next one.
    #[arg(long, env = "IMITATE_IDLE_TIMEOUT_SECS", default_value_t = 75.0)]
    idle_timeout_secs: f64,
    /// Seconds a request may take, reading its body included (then 408).
    #[arg(long, env = "IMITATE_REQUEST_TIMEOUT_SECS", default_value_t = 60.0)]
    request_timeout_secs: f64,
    /// Seconds an episode request may plan before its search gives up (422
    /// `search_gave_up`); below the request time limit.
    #[arg(long, env = "IMITATE_PLANNING_SECS", default_value_t = imitate::service::PLANNING_TIME_LIMIT.as_secs_f64())]
    planning_secs: f64,
}

/// The planning time limit: at least a tenth of a second (the search checks its clock every
/// few milliseconds), and below the request time limit, or the client would get a 408
/// instead of the reason.
fn planning_time_limit(value: f64, request: Duration) -> Result<Duration, CliError> {
    let request = request.as_secs_f64();
    if value.is_finite() && value >= 0.1 && value < request {
        Ok(Duration::from_secs_f64(value))
    } else {
        Err(format!("--planning-secs must be a number of seconds from 0.1 to below the request time limit of {request} s, not {value}").into())
    }
}

/// The database connection pool, for `serve` and `work`.
#[derive(Debug, Args)]
struct PoolArgs {
    /// The most database connections this process holds at once (on PostgreSQL, every
    /// process takes its share of the server's max_connections).
    #[arg(long, env = "IMITATE_DB_POOL_SIZE", default_value_t = imitate::server::DEFAULT_POOL_SIZE,
          value_parser = clap::builder::RangedU64ValueParser::<u32>::new().range(1..=1024))]
    db_pool_size: u32,
}

impl PoolArgs {
    fn config(&self) -> PoolConfig {
        PoolConfig { max_connections: self.db_pool_size }
    }
}

fn seconds(name: &str, value: f64) -> Result<Duration, CliError> {
    // Below a second, lease renewal (a third of the lease) would hammer the database.
    if value.is_finite() && (1.0..1e6).contains(&value) {
        Ok(Duration::from_secs_f64(value))
    } else {
        Err(format!("--{name} must be a number of seconds from 1 to 1e6, not {value}").into())
    }
}

/// Why a token file is refused.
#[derive(Debug, thiserror::Error)]
pub enum TokenFileError {
    /// It cannot be read.
    #[error("cannot read the token file {path}: {source}")]
    Read {
        /// The file.
        path: String,
        /// Why.
        source: std::io::Error,
    },
    /// It holds no token.
    #[error("the token file {path} is empty: write the token on one line")]
    Empty {
        /// The file.
        path: String,
    },
    /// It holds more than one line of text: which is the token?
    #[error(
        "the token file {path} has more than one line with text (lines {first} and {second}): write the token alone on one line"
    )]
    SeveralLines {
        /// The file.
        path: String,
        /// The first line with text (from 1).
        first: usize,
        /// The next one.
        second: usize,
    },
    /// The token has a character an `Authorization` header cannot carry as it is.
    #[error(
        "the token in {path} has a space or a character other than visible ASCII; `Authorization: Bearer <token>` cannot carry it"
    )]
    BadCharacter {
        /// The file.
        path: String,
    },
}

/// Reads the token: the one line of the file with text on it, without surrounding white
/// space (blank lines and a final line end are fine). Warns when the file can be read by
/// its group or by others.
fn read_token_file(path: &Path) -> Result<String, TokenFileError> {
    let shown = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| TokenFileError::Read { path: shown.clone(), source })?;
    warn_if_shared(path);
    let mut lines = text.lines().enumerate().filter(|(_, line)| !line.trim().is_empty());
    let Some((first, token)) = lines.next() else { return Err(TokenFileError::Empty { path: shown }) };
    if let Some((second, _)) = lines.next() {
        return Err(TokenFileError::SeveralLines { path: shown, first: first + 1, second: second + 1 });
    }
    let token = token.trim();
    if !token.chars().all(|c| c.is_ascii_graphic()) {
        return Err(TokenFileError::BadCharacter { path: shown });
    }
    Ok(token.to_owned())
}

#[cfg(unix)]
fn warn_if_shared(path: &Path) {
    use std::os::unix::fs::PermissionsExt;
    if let Ok(metadata) = std::fs::metadata(path) {
        let mode = metadata.permissions().mode() & 0o777;
        if mode & 0o044 != 0 {
            tracing::warn!(
                "the token file {} is readable by its group or by others (mode {mode:o}): `chmod 600 {}`",
                path.display(),
                path.display()
            );
        }
    }
}

#[cfg(not(unix))]
fn warn_if_shared(_path: &Path) {}

/// The most workers one process runs: far beyond what pays on any machine (each runs one
/// job on its own thread), low enough that a typo cannot start a million tasks.
const MAX_WORKERS: usize = 1024;

fn worker_config(workers: Option<usize>, lease_secs: f64, grace_secs: f64) -> Result<WorkerConfig, CliError> {
    let mut config = WorkerConfig::default();
    if let Some(n) = workers {
        config.workers = n;
    }
    config.lease = seconds("lease-secs", lease_secs)?;
    config.grace = seconds("grace-secs", grace_secs)?;
    Ok(config)
}

pub fn run(args: ServeArgs) -> Result<(), CliError> {
    let token = args.token_file.as_deref().map(read_token_file).transpose()?;
    let workers = worker_config(args.workers, args.lease_secs, args.grace_secs)?;
    let request_timeout = seconds("request-timeout-secs", args.request_timeout_secs)?;
    let limits =
        Limits { planning_time_limit: planning_time_limit(args.planning_secs, request_timeout)?, ..Limits::default() };
    let config = ServerConfig {
        bind: args.bind,
        db: args.db,
        token,
        workers,
        pool: args.pool.config(),
        header_read_timeout: seconds("header-read-timeout-secs", args.header_read_timeout_secs)?,
        idle_timeout: seconds("idle-timeout-secs", args.idle_timeout_secs)?,
        request_timeout,
        limits,
        ..ServerConfig::default()
    };
    let runtime = tokio::runtime::Builder::new_multi_thread().enable_all().build()?;
    let served = runtime.block_on(async {
        let app = Application::build(config.clone()).await?;
        tracing::info!(
            addr = %app.local_addr()?,
            db = %imitate::server::redacted(&config.db),
            workers = config.workers.workers,
            pool = config.pool.max_connections,
            auth = config.token.is_some(),
            "listening"
        );
        app.run_until(shutdown_signal()).await?;
        Ok::<_, CliError>(())
    });
    // A retraining handed back at shutdown may still be computing on a blocking thread; its
    // result would be discarded anyway (the job is no longer its worker's), so do not wait.
    runtime.shutdown_timeout(Duration::from_secs(1));
    tracing::info!("stopped");
    served
}

#[derive(Debug, Args)]
pub struct WorkArgs {
    /// The database whose jobs to run: the `postgres://` URL the servers use (a SQLite file
    /// works too, beside a server with `--workers 0` on the same machine).
    #[arg(long, env = "IMITATE_DB")]
    db: String,
    /// Workers, 1 to 1024 [default: the number of cores].
    #[arg(long, env = "IMITATE_WORKERS",
          value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=MAX_WORKERS as u64))]
    workers: Option<usize>,
    /// Seconds a job stays a worker's without renewal.
    #[arg(long, env = "IMITATE_LEASE_SECS", default_value_t = 30.0)]
    lease_secs: f64,
    /// Seconds shutdown waits for running jobs before handing them back.
    #[arg(long, env = "IMITATE_GRACE_SECS", default_value_t = 20.0)]
    grace_secs: f64,
    #[command(flatten)]
    pool: PoolArgs,
    /// Also serve this process's metrics (`GET /metrics`: job durations, busy workers) on
    /// this address; port 0 picks one.
    #[arg(long, env = "IMITATE_METRICS_BIND")]
    metrics_bind: Option<SocketAddr>,
}

/// `imitate work`: workers without a listener, until Ctrl-C or SIGTERM.
pub fn run_work(args: WorkArgs) -> Result<(), CliError> {
    let workers = worker_config(args.workers, args.lease_secs, args.grace_secs)?;
    let runtime = tokio::runtime::Builder::new_multi_thread().enable_all().build()?;
    let worked = runtime.block_on(async {
        let pool = args.pool.config();
        let mut process = WorkerProcess::start(&args.db, workers.clone(), Limits::default(), pool).await?;
        if let Some(bind) = args.metrics_bind {
            process = process.serve_metrics(bind).await?;
        }
        if let Some(addr) = process.metrics_addr() {
            tracing::info!(%addr, "serving metrics");
        }
        tracing::info!(
            db = %imitate::server::redacted(&args.db),
            workers = workers.workers,
            pool = pool.max_connections,
            "working"
        );
        process.run_until(shutdown_signal()).await;
        Ok::<_, CliError>(())
    });
    runtime.shutdown_timeout(Duration::from_secs(1));
    tracing::info!("stopped");
    worked
}

async fn shutdown_signal() {
    let ctrl_c = async {
        if let Err(error) = tokio::signal::ctrl_c().await {
            tracing::warn!(%error, "cannot listen for Ctrl-C");
            std::future::pending::<()>().await;
        }
    };
    #[cfg(unix)]
    let terminate = async {
        match tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate()) {
            Ok(mut signal) => {
                signal.recv().await;
            }
            Err(error) => {
                tracing::warn!(%error, "cannot listen for SIGTERM");
                std::future::pending::<()>().await;
            }
        }
    };
    #[cfg(not(unix))]
    let terminate = std::future::pending::<()>();
    tokio::select! {
        () = ctrl_c => {},
        () = terminate => {},
    }
}
