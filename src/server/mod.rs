//! The HTTP service: start-up, shared state, authentication and routes.
//!
//! [`Application::build`] opens the database (applying migrations), starts the worker pool
//! and binds its own listener (port 0 allowed, so tests start the real server on a random
//! loopback port); [`Application::run_until`] serves until its shutdown future completes,
//! then finishes requests in flight and stops the pool gracefully.

mod body;
mod connection;
mod dashboard;
mod error;
mod extract;
mod host;
mod routes;
mod strict;
mod telemetry;

pub use error::ApiError;
pub use routes::{ROUTES, Route};
pub use telemetry::{process_name, recorder};

use std::net::SocketAddr;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use axum::Router;
use axum::extract::{DefaultBodyLimit, Request, State};
use axum::middleware::{self, Next};
use axum::response::{IntoResponse, Response};
use tokio::net::TcpListener;
use tower_http::request_id::{MakeRequestUuid, PropagateRequestIdLayer, SetRequestIdLayer};
use tower_http::trace::TraceLayer;

use crate::service::worker::{WorkerConfig, WorkerPool};
use crate::service::{Limits, Service};
use crate::storage::{Database, StorageError};

/// What every request handler shares.
#[derive(Clone)]
pub struct AppState {
    inner: Arc<Inner>,
}

struct Inner {
    service: Service,
    token: Option<String>,
    started: Instant,
    busy: Arc<Mutex<Vec<(String, i64)>>>,
}

impl AppState {
    /// State over a service; `token`, if any, guards every write.
    pub fn new(service: Service, token: Option<String>) -> Self {
        Self::with_busy(service, token, Arc::new(Mutex::new(Vec::new())))
    }

    fn with_busy(service: Service, token: Option<String>, busy: Arc<Mutex<Vec<(String, i64)>>>) -> Self {
        Self { inner: Arc::new(Inner { service, token, started: Instant::now(), busy }) }
    }

    fn service(&self) -> &Service {
        &self.inner.service
    }

    fn token(&self) -> Option<&str> {
        self.inner.token.as_deref()
    }

    fn started(&self) -> Instant {
        self.inner.started
    }

    fn busy_workers(&self) -> usize {
        self.inner.busy.lock().map(|b| b.len()).unwrap_or(0)
    }
}

/// How to start the service.
#[derive(Debug, Clone)]
pub struct ServerConfig {
    /// Where to listen.
    pub bind: SocketAddr,
    /// The database: a `postgres://` URL, or a SQLite file (a path or a `sqlite:` URL).
    pub db: String,
    /// The bearer token that guards writes; required to listen beyond loopback.
    pub token: Option<String>,
    /// The worker pool (no workers: the process only serves requests).
    pub workers: WorkerConfig,
    /// The largest request body accepted, in bytes.
    pub body_limit: usize,
    /// Limits on what clients may ask for.
    pub limits: Limits,
    /// How long a client has to send a whole request head, from its first byte; then the
    /// connection is closed.
    pub header_read_timeout: Duration,
    /// How long a connection with no request in flight (a new one, or a keep-alive one after
    /// its last response) is kept open for the next request.
    pub idle_timeout: Duration,
    /// The longest a request may take, reading its body included (then 408).
    pub request_timeout: Duration,
    /// The database connection pool.
    pub pool: PoolConfig,
}

/// The database connection pool of a process.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PoolConfig {
    /// The most connections the process holds at once (PostgreSQL counts them per server:
    /// every process on a database takes its share of the server's `max_connections`).
    pub max_connections: u32,
}

impl Default for PoolConfig {
    fn default() -> Self {
        Self { max_connections: DEFAULT_POOL_SIZE }
    }
}

/// The default [`PoolConfig::max_connections`], as [`Database::open`] has it.
pub const DEFAULT_POOL_SIZE: u32 = 8;

impl Default for ServerConfig {
    fn default() -> Self {
        Self {
            bind: SocketAddr::from(([127, 0, 0, 1], 8080)),
            db: "imitate.db".to_owned(),
            token: None,
            workers: WorkerConfig::default(),
            body_limit: 1 << 20,
            limits: Limits::default(),
            header_read_timeout: HEADER_READ_TIMEOUT,
            idle_timeout: IDLE_TIMEOUT,
            request_timeout: REQUEST_TIMEOUT,
            pool: PoolConfig::default(),
        }
    }
}

/// Why the service could not start.
#[derive(Debug, thiserror::Error)]
pub enum StartError {
    /// A non-loopback address was asked for without a token.
    #[error("refusing to listen on {0} without a write token: give --token-file (or IMITATE_TOKEN_FILE)")]
    NotLoopback(SocketAddr),
    /// The token is empty.
    #[error("the write token is empty")]
    EmptyToken,
    /// The database could not be opened.
    #[error("cannot open the database {db}: {source}")]
    Database {
        /// The URL or path.
        db: String,
        /// Why.
        source: StorageError,
    },
    /// The listener could not be bound.
    #[error("cannot listen on {addr}: {source}")]
    Bind {
        /// The address.
        addr: SocketAddr,
        /// Why.
        source: std::io::Error,
    },
}

/// The router with every route and layer, with the default request time limit.
pub fn app(state: AppState, body_limit: usize) -> Router {
    app_with(state, body_limit, REQUEST_TIMEOUT)
}

/// The router with every route and layer. From the outside in: a sane request id (kept or
/// made, and returned), the access log, request metrics, `Connection: close` when the body
/// was left unread, the `Host` check, the declared-length check, the time limit, the body
/// limit.
fn app_with(state: AppState, body_limit: usize, request_timeout: Duration) -> Router {
    let access_log = TraceLayer::new_for_http()
        .make_span_with(telemetry::request_span)
        .on_request(())
        .on_response(telemetry::log_response)
        .on_body_chunk(())
        .on_eos(())
        // A 5xx is logged by the access line with its status, and its cause by ApiError.
        .on_failure(());
    routes::router()
        .layer(DefaultBodyLimit::max(body_limit))
        .layer(middleware::from_fn_with_state(request_timeout, time_limit))
        .layer(middleware::from_fn_with_state(body_limit, body::refuse_declared_oversize))
        .layer(middleware::from_fn_with_state(state.clone(), host::loopback_names_only))
        .layer(middleware::from_fn(body::close_unless_read))
        .layer(middleware::from_fn(telemetry::record_request))
        .layer(access_log)
        .layer(PropagateRequestIdLayer::new(telemetry::REQUEST_ID))
        .layer(SetRequestIdLayer::new(telemetry::REQUEST_ID, MakeRequestUuid))
        .layer(middleware::from_fn(telemetry::sane_request_id))
        .with_state(state)
}

/// A bound, not yet serving, service with its worker pool running.
pub struct Application {
    listener: TcpListener,
    state: AppState,
    pool: WorkerPool,
    db: Database,
    body_limit: usize,
    request_timeout: Duration,
    timeouts: connection::Timeouts,
}

impl Application {
    /// Opens the database, starts the workers and binds the listener.
    pub async fn build(config: ServerConfig) -> Result<Self, StartError> {
        if config.token.as_deref().is_some_and(|t| t.trim().is_empty()) {
            return Err(StartError::EmptyToken);
        }
        if !config.bind.ip().is_loopback() && config.token.is_none() {
            return Err(StartError::NotLoopback(config.bind));
        }
        // Installed before anything records: the workers time their jobs from the start.
        let _ = telemetry::recorder();
        let db = Database::open_with(&config.db, config.pool.max_connections)
            .await
            .map_err(|source| StartError::Database { db: redacted(&config.db), source })?;
        let listener =
            TcpListener::bind(config.bind).await.map_err(|source| StartError::Bind { addr: config.bind, source })?;
        let service = Service::new(db.clone(), config.limits);
        let pool = WorkerPool::start(service.clone(), config.workers.clone());
        let state = AppState::with_busy(service, config.token.clone(), pool.busy_gauge());
        let timeouts = connection::Timeouts { header_read: config.header_read_timeout, idle: config.idle_timeout };
        Ok(Self {
            listener,
            state,
            pool,
            db,
            body_limit: config.body_limit,
            request_timeout: config.request_timeout,
            timeouts,
        })
    }

    /// The address actually bound (the port is chosen by the OS when 0 was asked for).
    pub fn local_addr(&self) -> std::io::Result<SocketAddr> {
        self.listener.local_addr()
    }

    /// Serves until `shutdown` completes. Then, at once, the worker pool stops (running jobs
    /// finish within the grace period or are handed back), connections without a request in
    /// flight are closed, and the requests in flight finish; connections still open after
    /// [`DRAIN_LIMIT`] are dropped. Then the database is closed.
    ///
    /// A request head must arrive within [`ServerConfig::header_read_timeout`] of its first
    /// byte, and a connection with no request in flight is closed after
    /// [`ServerConfig::idle_timeout`].
    pub async fn run_until(self, shutdown: impl Future<Output = ()> + Send + 'static) -> std::io::Result<()> {
        let router = app_with(self.state, self.body_limit, self.request_timeout);
        let (signal, stopped) = tokio::sync::watch::channel(false);
        let pool = self.pool;
        let mut pool_signal = stopped.clone();
        let pool_task = tokio::spawn(async move {
            // Also when the sender is gone: the server stopped without a signal.
            let _ = pool_signal.wait_for(|s| *s).await;
            pool.shutdown().await;
        });
        let graceful = async move {
            shutdown.await;
            tracing::info!("shutting down: no new connections, stopping workers");
            let _ = signal.send(true);
        };
        let serve = connection::serve(self.listener, router, self.timeouts, graceful);
        let mut drain_signal = stopped;
        let drain_limit = async move {
            if drain_signal.wait_for(|s| *s).await.is_ok() {
                tokio::time::sleep(DRAIN_LIMIT).await;
            } else {
                std::future::pending::<()>().await;
            }
        };
        let served = tokio::select! {
            served = serve => served,
            () = drain_limit => {
                tracing::warn!(limit_s = DRAIN_LIMIT.as_secs(), "connections still open after the drain limit: dropping them");
                Ok(())
            }
        };
        if let Err(error) = pool_task.await {
            tracing::error!(%error, "the worker pool did not stop cleanly");
        }
        // Give the pool's last transactions a moment to release their connections.
        tokio::time::sleep(Duration::from_millis(10)).await;
        self.db.close().await;
        served
    }
}

/// Workers without the API's listener: `imitate work`, which runs jobs of a shared
/// (PostgreSQL) database on a machine that serves no requests; optionally with a listener
/// for its own metrics ([`WorkerProcess::serve_metrics`]), since its job durations are
/// recorded in it and in no server.
pub struct WorkerProcess {
    pool: WorkerPool,
    db: Database,
    metrics: Option<TcpListener>,
}

impl WorkerProcess {
    /// Opens the database (applying its migrations, as a server does) and starts the workers.
    pub async fn start(db: &str, workers: WorkerConfig, limits: Limits, pool: PoolConfig) -> Result<Self, StartError> {
        let _ = telemetry::recorder();
        let database = Database::open_with(db, pool.max_connections)
            .await
            .map_err(|source| StartError::Database { db: redacted(db), source })?;
        let pool = WorkerPool::start(Service::new(database.clone(), limits), workers);
        Ok(Self { pool, db: database, metrics: None })
    }

    /// Also serves `GET /metrics` on `bind` (port 0 allowed): this process's own series
    /// (job durations, busy workers), the database-wide gauges being the servers' to
    /// report. Read-only, so no token is needed beyond loopback.
    pub async fn serve_metrics(mut self, bind: SocketAddr) -> Result<Self, StartError> {
        let listener = TcpListener::bind(bind).await.map_err(|source| StartError::Bind { addr: bind, source })?;
        self.metrics = Some(listener);
        Ok(self)
    }

    /// The address the metrics listener is bound to, if there is one.
    pub fn metrics_addr(&self) -> Option<SocketAddr> {
        self.metrics.as_ref().and_then(|listener| listener.local_addr().ok())
    }

    /// Runs jobs until `shutdown` completes, then stops as a server's pool does (running
    /// jobs finish within the grace period or are handed back) and closes the database.
    pub async fn run_until(self, shutdown: impl Future<Output = ()>) {
        let (stop, stopped) = tokio::sync::oneshot::channel::<()>();
        if let Some(listener) = self.metrics {
            let busy = self.pool.busy_gauge();
            let router = Router::new().route("/metrics", axum::routing::get(move || worker_metrics(Arc::clone(&busy))));
            tokio::spawn(async move {
                let served = axum::serve(listener, router).with_graceful_shutdown(async {
                    let _ = stopped.await;
                });
                if let Err(error) = served.await {
                    tracing::error!(%error, "the metrics listener failed");
                }
            });
        }
        shutdown.await;
        tracing::info!("shutting down: stopping workers");
        self.pool.shutdown().await;
        let _ = stop.send(());
        self.db.close().await;
    }
}

/// `GET /metrics` of `imitate work`: the recorder's series and the busy workers, each with
/// this process's `process` label.
async fn worker_metrics(busy: Arc<Mutex<Vec<(String, i64)>>>) -> Response {
    let mut out = telemetry::recorder().map(|r| r.render()).unwrap_or_default();
    let n = busy.lock().map(|b| b.len()).unwrap_or(0);
    out.push_str(&format!(
        "# HELP imitate_workers_busy Workers of this process running a job now.\n\
         # TYPE imitate_workers_busy gauge\nimitate_workers_busy{{process=\"{}\"}} {n}\n",
        telemetry::process_name()
    ));
    let mut response = out.into_response();
    response.headers_mut().insert(
        axum::http::header::CONTENT_TYPE,
        axum::http::HeaderValue::from_static("text/plain; version=0.0.4; charset=utf-8"),
    );
    response
}

/// A database address fit for logs: a URL's password replaced by `***`.
pub fn redacted(address: &str) -> String {
    let Some((scheme, rest)) = address.split_once("://") else { return address.to_owned() };
    let (authority, path) = rest.split_once('/').map_or((rest, None), |(a, p)| (a, Some(p)));
    let Some((credentials, host)) = authority.rsplit_once('@') else { return address.to_owned() };
    let user = credentials.split_once(':').map_or(credentials, |(user, _)| user);
    let shown = if credentials.contains(':') { format!("{user}:***") } else { user.to_owned() };
    match path {
        Some(path) => format!("{scheme}://{shown}@{host}/{path}"),
        None => format!("{scheme}://{shown}@{host}"),
    }
}

/// How long shutdown waits for open connections (a slow client cannot hold the server up).
pub const DRAIN_LIMIT: Duration = Duration::from_secs(10);

/// The default [`ServerConfig::header_read_timeout`]: a request head is a few hundred bytes,
/// which any client on any network sends within a second; ten leave room for a stalled
/// network and none for a client that sends a byte a second.
pub const HEADER_READ_TIMEOUT: Duration = Duration::from_secs(10);

/// The default [`ServerConfig::idle_timeout`]: far longer than the dashboard's 2 s poll or a
/// trainer's pause between an episode and its reward, and longer than the 60 s idle timeout
/// of the proxies and load balancers commonly put in front, so that they, not the server,
/// close an idle connection first and never send a request on one the server just closed.
pub const IDLE_TIMEOUT: Duration = Duration::from_secs(75);

/// The default [`ServerConfig::request_timeout`]: the longest a request may take, reading its
/// body included: a client that sends its body a byte at a time gets a 408 instead of
/// holding a connection and a task for ever.
pub const REQUEST_TIMEOUT: Duration = Duration::from_secs(60);

async fn time_limit(State(limit): State<Duration>, request: Request, next: Next) -> Response {
    match tokio::time::timeout(limit, next.run(request)).await {
        Ok(response) => response,
        Err(_) => ApiError::BadRequest {
            code: "timeout",
            message: format!("the request took longer than {} s", limit.as_secs_f64()),
            status: axum::http::StatusCode::REQUEST_TIMEOUT,
        }
        .into_response(),
    }
}

#[cfg(test)]
mod tests {
    use super::redacted;

    #[test]
    fn a_database_password_never_reaches_the_logs() {
        assert_eq!(
            redacted("postgres://imitate:s3cr:et@db.lab:5432/imitate"),
            "postgres://imitate:***@db.lab:5432/imitate"
        );
        assert_eq!(redacted("postgres://imitate@127.0.0.1:5432/x"), "postgres://imitate@127.0.0.1:5432/x");
        assert_eq!(redacted("postgresql://u:p@host"), "postgresql://u:***@host");
        assert_eq!(redacted("/data/imitate.db"), "/data/imitate.db");
    }
}
