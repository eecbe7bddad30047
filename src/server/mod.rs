//! The HTTP service: start-up, shared state and routes.
//!
//! For now the service answers health checks and serves the task catalog read-only; the
//! learning resources (learners, episodes, rewards, jobs) come with the persistence layer.
//! [`Application::build`] binds its own listener (port 0 allowed) so tests can start the
//! real server on a random loopback port; [`app`] builds the router for in-process tests.

mod error;
mod routes;

pub use error::ApiError;

use std::net::SocketAddr;
use std::sync::Arc;

use axum::Router;
use tokio::net::TcpListener;

use crate::task::catalog::Catalog;

/// What every request handler shares.
#[derive(Clone)]
pub struct AppState {
    inner: Arc<Inner>,
}

struct Inner {
    catalog: &'static Catalog,
}

impl AppState {
    /// State over the built-in catalog.
    pub fn new() -> Self {
        Self { inner: Arc::new(Inner { catalog: Catalog::builtin() }) }
    }

    fn catalog(&self) -> &'static Catalog {
        self.inner.catalog
    }
}

impl Default for AppState {
    fn default() -> Self {
        Self::new()
    }
}

/// How to start the service.
#[derive(Debug, Clone)]
pub struct ServerConfig {
    /// Where to listen.
    pub bind: SocketAddr,
}

impl Default for ServerConfig {
    fn default() -> Self {
        Self { bind: SocketAddr::from(([127, 0, 0, 1], 8080)) }
    }
}

/// Why the service could not start.
#[derive(Debug, thiserror::Error)]
pub enum StartError {
    /// A non-loopback address was asked for; there is no authentication yet.
    #[error("refusing to listen on {0}: only loopback addresses are allowed until write tokens exist")]
    NotLoopback(SocketAddr),
    /// The listener could not be bound.
    #[error("cannot listen on {addr}: {source}")]
    Bind {
        /// The address.
        addr: SocketAddr,
        /// Why.
        source: std::io::Error,
    },
}

/// The router with every route.
pub fn app(state: AppState) -> Router {
    routes::router().with_state(state)
}

/// A bound, not yet running, service.
pub struct Application {
    listener: TcpListener,
    state: AppState,
}

impl Application {
    /// Binds the listener.
    pub async fn build(config: ServerConfig) -> Result<Self, StartError> {
        if !config.bind.ip().is_loopback() {
            return Err(StartError::NotLoopback(config.bind));
        }
        let listener =
            TcpListener::bind(config.bind).await.map_err(|source| StartError::Bind { addr: config.bind, source })?;
        Ok(Self { listener, state: AppState::new() })
    }

    /// The address actually bound (the port is chosen by the OS when 0 was asked for).
    pub fn local_addr(&self) -> std::io::Result<SocketAddr> {
        self.listener.local_addr()
    }

    /// Serves until `shutdown` completes, then finishes the requests in flight.
    pub async fn run_until(self, shutdown: impl Future<Output = ()> + Send + 'static) -> std::io::Result<()> {
        axum::serve(self.listener, app(self.state)).with_graceful_shutdown(shutdown).await
    }
}
