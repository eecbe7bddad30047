//! `imitate serve`: the HTTP service, until Ctrl-C or SIGTERM.

use std::net::SocketAddr;

use clap::Args;

use imitate::server::{Application, ServerConfig};

use super::CliError;

#[derive(Debug, Args)]
pub struct ServeArgs {
    /// Address to listen on (also `IMITATE_BIND`).
    #[arg(long, env = "IMITATE_BIND", default_value = "127.0.0.1:8080")]
    bind: SocketAddr,
}

pub fn run(args: ServeArgs) -> Result<(), CliError> {
    let runtime = tokio::runtime::Builder::new_multi_thread().enable_all().build()?;
    runtime.block_on(async {
        let app = Application::build(ServerConfig { bind: args.bind }).await?;
        tracing::info!(addr = %app.local_addr()?, "listening");
        app.run_until(shutdown_signal()).await?;
        tracing::info!("stopped");
        Ok(())
    })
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
