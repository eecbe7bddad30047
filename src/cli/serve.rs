//! `imitate serve`: the HTTP service, until Ctrl-C or SIGTERM.

use std::net::SocketAddr;
use std::path::PathBuf;
use std::time::Duration;

use clap::Args;

use imitate::server::{Application, ServerConfig};
use imitate::service::worker::WorkerConfig;

use super::CliError;

#[derive(Debug, Args)]
pub struct ServeArgs {
    /// Address to listen on; beyond loopback only with a token.
    #[arg(long, env = "IMITATE_BIND", default_value = "127.0.0.1:8080")]
    bind: SocketAddr,
    /// The database: a file path or a `sqlite:` URL; created if missing.
    #[arg(long, env = "IMITATE_DB", default_value = "imitate.db")]
    db: String,
    /// Workers running derivation, retraining and practice jobs [default: the number of cores].
    #[arg(long, env = "IMITATE_WORKERS")]
    workers: Option<usize>,
    /// A file whose content (trimmed) is the bearer token every write must carry.
    #[arg(long, env = "IMITATE_TOKEN_FILE")]
    token_file: Option<PathBuf>,
    /// Seconds a job stays a worker's without renewal; a dead worker's job is taken up again
    /// after this long.
    #[arg(long, env = "IMITATE_LEASE_SECS", default_value_t = 30.0)]
    lease_secs: f64,
    /// Seconds shutdown waits for running jobs before handing them back.
    #[arg(long, env = "IMITATE_GRACE_SECS", default_value_t = 20.0)]
    grace_secs: f64,
}

fn seconds(name: &str, value: f64) -> Result<Duration, CliError> {
    // Below a second, lease renewal (a third of the lease) would hammer the database.
    if value.is_finite() && (1.0..1e6).contains(&value) {
        Ok(Duration::from_secs_f64(value))
    } else {
        Err(format!("--{name} must be a number of seconds from 1 to 1e6, not {value}").into())
    }
}

pub fn run(args: ServeArgs) -> Result<(), CliError> {
    let token = match &args.token_file {
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .map_err(|e| format!("cannot read the token file {}: {e}", path.display()))?;
            Some(text.trim().to_owned())
        }
        None => None,
    };
    let mut workers = WorkerConfig::default();
    if let Some(n) = args.workers {
        if n == 0 {
            return Err("--workers must be at least 1".into());
        }
        workers.workers = n;
    }
    workers.lease = seconds("lease-secs", args.lease_secs)?;
    workers.grace = seconds("grace-secs", args.grace_secs)?;
    let config = ServerConfig { bind: args.bind, db: args.db, token, workers, ..ServerConfig::default() };
    let runtime = tokio::runtime::Builder::new_multi_thread().enable_all().build()?;
    let served = runtime.block_on(async {
        let app = Application::build(config.clone()).await?;
        tracing::info!(
            addr = %app.local_addr()?,
            db = %config.db,
            workers = config.workers.workers,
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
