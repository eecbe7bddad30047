//! Persistence: learners, tasks, episodes, network versions, training targets, jobs and the
//! progress history, in SQLite through sqlx.
//!
//! The database is opened in WAL mode (readers never wait for the writer), with a busy
//! timeout, foreign keys on and `synchronous = FULL`: the service promises that a reward it
//! has answered is never lost, and under WAL, `NORMAL` can lose the last commits on power
//! loss (not on a process crash). FULL costs one fsync per commit; the README's load
//! figures (`cargo bench --bench service_load`) are measured with it.
//!
//! Every transaction that reads and then writes starts with `BEGIN IMMEDIATE`
//! ([`Database::write`]): a deferred transaction that read first cannot upgrade to a writer
//! when another connection committed in between, and SQLite answers "database is locked"
//! however long the busy timeout. Plain reads use the pool directly.
//!
//! The queries are written in the SQL that SQLite and PostgreSQL share (`$n` parameters,
//! `ON CONFLICT` upserts, `RETURNING`). A PostgreSQL backend would add its own migration,
//! row locks in place of `BEGIN IMMEDIATE` (the job claim relies on SQLite's single writer),
//! casts on the optional filters, and functions generic over the connection type; the
//! schema and the queries themselves stay.

pub mod episodes;
pub mod jobs;
pub mod learners;
pub mod networks;
pub mod tasks;

use std::str::FromStr;
use std::time::{Duration, SystemTime, UNIX_EPOCH};

use sqlx::sqlite::{SqliteConnectOptions, SqliteJournalMode, SqlitePoolOptions, SqliteSynchronous};
use sqlx::{Sqlite, SqlitePool, Transaction};

/// A write transaction, begun with `BEGIN IMMEDIATE`.
pub type WriteTx = Transaction<'static, Sqlite>;

/// Why a storage operation failed.
#[derive(Debug, thiserror::Error)]
pub enum StorageError {
    /// The database refused or failed.
    #[error("database error: {0}")]
    Database(#[from] sqlx::Error),
    /// The migrations could not be applied.
    #[error("cannot migrate the database: {0}")]
    Migrate(#[from] sqlx::migrate::MigrateError),
    /// A stored JSON document does not parse (the database was edited by hand, or by a newer
    /// version of the service).
    #[error("stored {what} is malformed: {source}")]
    Corrupt {
        /// What was being read.
        what: &'static str,
        /// Why.
        source: serde_json::Error,
    },
    /// A stored network was trained on a state-pair encoding this release does not build
    /// (version 1 tied objects across the two sides by name).
    #[error("stored network was trained on state-pair encoding version {found}; this release reads version {expected}")]
    OtherEncoding {
        /// The network's encoding version.
        found: u64,
        /// The version this release encodes.
        expected: u32,
    },
}

/// The service's database.
#[derive(Debug, Clone)]
pub struct Database {
    pool: SqlitePool,
}

impl Database {
    /// Opens (creating if missing) the database at `url` and applies the migrations.
    ///
    /// `url` is a `sqlite:` URL or a plain file path.
    pub async fn open(url: &str) -> Result<Self, StorageError> {
        let options = if url.starts_with("sqlite:") {
            SqliteConnectOptions::from_str(url)?
        } else {
            SqliteConnectOptions::new().filename(url)
        };
        let options = options
            .create_if_missing(true)
            .journal_mode(SqliteJournalMode::Wal)
            .synchronous(SqliteSynchronous::Full)
            .busy_timeout(Duration::from_secs(10))
            .foreign_keys(true);
        let pool = SqlitePoolOptions::new()
            .max_connections(8)
            .acquire_timeout(Duration::from_secs(30))
            .connect_with(options)
            .await?;
        sqlx::migrate!("./migrations").run(&pool).await?;
        Ok(Self { pool })
    }

    /// The pool, for reads.
    pub fn pool(&self) -> &SqlitePool {
        &self.pool
    }

    /// Begins a read-then-write transaction with `BEGIN IMMEDIATE`.
    pub async fn write(&self) -> Result<WriteTx, StorageError> {
        Ok(self.pool.begin_with("BEGIN IMMEDIATE").await?)
    }

    /// Closes every connection.
    pub async fn close(&self) {
        self.pool.close().await;
    }
}

/// Milliseconds since the Unix epoch: the one time format of the schema.
pub fn now_ms() -> i64 {
    SystemTime::now().duration_since(UNIX_EPOCH).map(|d| d.as_millis() as i64).unwrap_or(0)
}

/// Serialises a value for a TEXT column.
pub(crate) fn to_json<T: serde::Serialize>(value: &T) -> String {
    // Serialising our own plain data types cannot fail (no maps with non-string keys).
    serde_json::to_string(value).unwrap_or_else(|_| "null".to_owned())
}

/// Parses a TEXT column.
pub(crate) fn from_json<T: serde::de::DeserializeOwned>(what: &'static str, text: &str) -> Result<T, StorageError> {
    serde_json::from_str(text).map_err(|source| StorageError::Corrupt { what, source })
}
