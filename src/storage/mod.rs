//! Persistence: learners, tasks, episodes, network versions, training targets, jobs and the
//! progress history, in SQLite (the embedded default) or PostgreSQL, through sqlx.
//!
//! Both backends run the same queries through sqlx's `Any` driver: they are written in the
//! SQL the two share (`$n` parameters, `ON CONFLICT` upserts, `RETURNING`, millisecond
//! BIGINT timestamps, JSON in TEXT). What differs lives in [`dialect`]: how a write
//! transaction begins and what it locks, and how a worker claims a job. Each backend has its
//! own migrations folder (`migrations/sqlite`, `migrations/postgres`).
//!
//! SQLite is opened in WAL mode (readers never wait for the writer), with a busy timeout,
//! foreign keys on and `synchronous = FULL`: the service promises that a reward it has
//! answered is never lost, and under WAL, `NORMAL` can lose the last commits on power loss
//! (not on a process crash). FULL costs one fsync per commit; the README's load figures
//! (`cargo bench --bench service_load`) are measured with it. Every transaction that reads
//! and then writes starts with `BEGIN IMMEDIATE` ([`Database::write`]): a deferred
//! transaction that read first cannot upgrade to a writer when another connection committed
//! in between. SQLite's one writer serialises them all.
//!
//! PostgreSQL has no single writer, and several server processes may share one database.
//! A read-then-write step therefore names what it must have to itself
//! ([`Database::write_for`] with a [`Lock`], or [`Database::lock`] within a transaction):
//! the learner (a reward that merges into the queued derivations, a job's final write, a
//! chain claim) or the catalog (find-or-insert of a catalog task). The lock is a transaction-level advisory lock, released at commit or
//! rollback, also when the process dies; the job claim takes its row with `FOR UPDATE SKIP
//! LOCKED`. On SQLite the lock is the write transaction itself.

mod columns;
pub mod dialect;
pub mod domains;
pub mod episodes;
pub mod group;
pub mod jobs;
pub mod learners;
pub mod networks;
pub mod tasks;
pub mod writer;

use std::time::{Duration, SystemTime, UNIX_EPOCH};

use std::sync::Arc;

use sqlx::any::{AnyPoolOptions, install_default_drivers};
use sqlx::{Any, AnyConnection, AnyPool, Transaction};

pub use dialect::{Backend, Lock};
pub use group::{BoxFuture, GroupStats};
pub use writer::Writer;

/// A write transaction: begun with `BEGIN IMMEDIATE` on SQLite (after its turn among the
/// process's writers: see [`group`]), with its lock taken on PostgreSQL. It reads and writes
/// as the connection it dereferences to; [`WriteTx::commit`] ends it, and dropping it rolls
/// it back.
pub struct WriteTx {
    tx: Transaction<'static, Any>,
    /// SQLite: this process's write turn, given up when the transaction ends.
    _turn: Option<tokio::sync::OwnedMutexGuard<()>>,
}

impl std::fmt::Debug for WriteTx {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("WriteTx").finish_non_exhaustive()
    }
}

impl std::ops::Deref for WriteTx {
    type Target = AnyConnection;

    fn deref(&self) -> &AnyConnection {
        &self.tx
    }
}

impl std::ops::DerefMut for WriteTx {
    fn deref_mut(&mut self) -> &mut AnyConnection {
        &mut self.tx
    }
}

impl WriteTx {
    /// Commits.
    pub async fn commit(self) -> Result<(), sqlx::Error> {
        self.tx.commit().await
    }

    /// Rolls back.
    pub async fn rollback(self) -> Result<(), sqlx::Error> {
        self.tx.rollback().await
    }
}

/// Why a storage operation failed.
#[derive(Debug, thiserror::Error)]
pub enum StorageError {
    /// The database refused or failed.
    #[error("database error: {0}")]
    Database(#[from] sqlx::Error),
    /// The migrations could not be applied.
    #[error("cannot migrate the database: {0}")]
    Migrate(#[from] sqlx::migrate::MigrateError),
    /// The database address names no backend this release speaks.
    #[error("{0}")]
    Address(String),
    /// A stored JSON document does not parse (the database was edited by hand, or by a newer
    /// version of the service).
    #[error("stored {what} is malformed: {source}")]
    Corrupt {
        /// What was being read.
        what: &'static str,
        /// Why.
        source: serde_json::Error,
    },
    /// A stored domain file no longer checks (edited by hand, or stored by a release whose
    /// checks were weaker).
    #[error("stored domain is invalid: {0}")]
    BadDomain(String),
    /// A stored row does not read in its domain: its objects are not of the domain's kinds,
    /// its agent names actions the domain lacks.
    #[error("stored {what} does not read in its domain: {message}")]
    OutOfDomain {
        /// What was being read.
        what: &'static str,
        /// Why.
        message: String,
    },
    /// SQLite refused or failed, on the committer's own connection (see [`group`]).
    #[error("database error: {0}")]
    Sqlite(#[from] rusqlite::Error),
    /// The group commit that held this write failed, or the write was abandoned (see
    /// [`group`]): nothing of it was written.
    #[error("the write's group commit failed: {0}")]
    GroupCommit(String),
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

impl StorageError {
    /// Whether PostgreSQL aborted the transaction to break a deadlock (40P01) or because it
    /// could not be serialised with another (40001): nothing of it was written, and running
    /// it again from its beginning may well succeed.
    pub fn is_conflict(&self) -> bool {
        match self {
            StorageError::Database(error) => is_conflict(error),
            _ => false,
        }
    }
}

/// [`StorageError::is_conflict`] of a driver error.
pub fn is_conflict(error: &sqlx::Error) -> bool {
    matches!(error, sqlx::Error::Database(e) if matches!(e.code().as_deref(), Some("40P01" | "40001")))
}

/// An error that may be a transaction conflict ([`StorageError::is_conflict`]).
pub trait Conflict {
    /// Whether it is one.
    fn is_conflict(&self) -> bool;
}

impl Conflict for StorageError {
    fn is_conflict(&self) -> bool {
        StorageError::is_conflict(self)
    }
}

impl Conflict for sqlx::Error {
    fn is_conflict(&self) -> bool {
        is_conflict(self)
    }
}

/// How many times [`retry_conflicts`] runs a transaction in all.
pub const CONFLICT_ATTEMPTS: u32 = 4;

/// Runs `attempt`, a whole transaction from its begin to its commit, again while PostgreSQL
/// aborts it as a deadlock's victim or for a serialization failure, at most
/// [`CONFLICT_ATTEMPTS`] times in all, after 10, 20, 40 ms: the transaction it lost to has
/// then usually committed. A deadlock aborts one side only, so the pause lets the other
/// finish rather than meet the retry in the same embrace. Any other error, or the last
/// conflict, is returned as it is. (SQLite reports neither: its one writer cannot deadlock.)
pub async fn retry_conflicts<T, E, F, Fut>(mut attempt: F) -> Result<T, E>
where
    E: Conflict + std::fmt::Display,
    F: FnMut() -> Fut,
    Fut: std::future::Future<Output = Result<T, E>>,
{
    let mut tries = 1;
    loop {
        match attempt().await {
            Err(error) if error.is_conflict() && tries < CONFLICT_ATTEMPTS => {
                tracing::warn!(%error, attempt = tries, "transaction aborted by a conflict; running it again");
                tokio::time::sleep(Duration::from_millis(10 << (tries - 1))).await;
                tries += 1;
            }
            other => return other,
        }
    }
}

/// The service's database.
#[derive(Debug, Clone)]
pub struct Database {
    pool: AnyPool,
    backend: Backend,
    /// SQLite: the turn every writer of this process waits for, and the committer that
    /// groups the writes of [`Database::transact`].
    sqlite: Option<SqliteWriters>,
}

#[derive(Debug, Clone)]
struct SqliteWriters {
    turn: group::Turn,
    committer: group::Committer,
    stats: Arc<GroupStats>,
}

impl Database {
    /// Opens the database at `address` and applies its backend's migrations: a
    /// `postgres://` (or `postgresql://`) URL, or else a SQLite file (a plain path or a
    /// `sqlite:` URL), created if missing.
    pub async fn open(address: &str) -> Result<Self, StorageError> {
        Self::open_with(address, 8).await
    }

    /// [`Database::open`] with at most `max_connections` connections (PostgreSQL counts
    /// them per server: several processes share its `max_connections`).
    pub async fn open_with(address: &str, max_connections: u32) -> Result<Self, StorageError> {
        install_default_drivers();
        let backend = Backend::of_address(address);
        let url = match backend {
            Backend::Sqlite => dialect::sqlite_url(address)?,
            Backend::Postgres => address.to_owned(),
        };
        let pool = AnyPoolOptions::new()
            .max_connections(max_connections)
            .acquire_timeout(Duration::from_secs(30))
            .after_connect(move |conn, _| Box::pin(async move { dialect::configure(conn, backend).await }))
            .connect(&url)
            .await?;
        match backend {
            Backend::Sqlite => sqlx::migrate!("./migrations/sqlite").run(&pool).await?,
            Backend::Postgres => sqlx::migrate!("./migrations/postgres").run(&pool).await?,
        }
        let sqlite = match backend {
            Backend::Sqlite => {
                let turn = group::Turn::default();
                let stats = Arc::new(GroupStats::default());
                let committer =
                    group::Committer::start(dialect::sqlite_uri(&url), Arc::clone(&turn), Arc::clone(&stats))?;
                Some(SqliteWriters { turn, committer, stats })
            }
            Backend::Postgres => None,
        };
        Ok(Self { pool, backend, sqlite })
    }

    /// Which backend this is.
    pub fn backend(&self) -> Backend {
        self.backend
    }

    /// The pool, for reads.
    pub fn pool(&self) -> &AnyPool {
        &self.pool
    }

    /// Begins a transaction that reads and then writes, where nothing it reads can be
    /// changed by another writer in a way that matters (each of its writes checks what it
    /// relies on, as a lease or a version does): `BEGIN IMMEDIATE` on SQLite, `BEGIN` on
    /// PostgreSQL.
    pub async fn write(&self) -> Result<WriteTx, StorageError> {
        let turn = match &self.sqlite {
            Some(w) => Some(Arc::clone(&w.turn).lock_owned().await),
            None => None,
        };
        let tx = self.pool.begin_with(dialect::begin_statement(self.backend)).await?;
        Ok(WriteTx { tx, _turn: turn })
    }

    /// Runs `work`, a request's whole write, in a write transaction, and returns its result
    /// once that transaction has committed. On SQLite the writes of concurrent callers share
    /// one transaction and one commit ([`group`]): `work` runs inside a savepoint of its
    /// own, so that its error rolls back its writes only. On PostgreSQL, whose concurrent
    /// commits already share their WAL flushes, it is a transaction of its own, run again
    /// (`work` is called anew) when a deadlock or a serialization failure aborted it
    /// ([`retry_conflicts`]). `work` takes what it locks itself ([`Database::lock`]); it
    /// must not begin, commit or roll back.
    pub async fn transact<T, E, F>(&self, work: F) -> Result<T, E>
    where
        T: Send + 'static,
        E: From<StorageError> + Conflict + std::fmt::Display + Send + 'static,
        F: for<'c> Fn(Writer<'c>) -> BoxFuture<'c, Result<T, E>> + Send + Sync + 'static,
    {
        match &self.sqlite {
            Some(w) => w.committer.submit(work).await,
            None => {
                let work = &work;
                retry_conflicts(|| async move {
                    let mut tx = self.write().await?;
                    let value = work(Writer::Sqlx { conn: &mut tx, backend: self.backend }).await?;
                    tx.commit().await.map_err(StorageError::from)?;
                    Ok(value)
                })
                .await
            }
        }
    }

    /// SQLite: how many groups the committer has committed, how many writes they held, and
    /// the seconds it spent running their statements and committing them.
    pub fn group_stats(&self) -> Option<(u64, u64, f64, f64)> {
        use std::sync::atomic::Ordering::Relaxed;
        self.sqlite.as_ref().map(|w| {
            let s = &w.stats;
            let secs = |ns: &std::sync::atomic::AtomicU64| ns.load(Relaxed) as f64 / 1e9;
            (s.groups.load(Relaxed), s.jobs.load(Relaxed), secs(&s.running_ns), secs(&s.commit_ns))
        })
    }

    /// Begins a write transaction that has `lock` to itself until it ends, across every
    /// process on this database.
    pub async fn write_for(&self, lock: Lock) -> Result<WriteTx, StorageError> {
        let mut tx = self.write().await?;
        dialect::lock(&mut tx, self.backend, lock).await?;
        Ok(tx)
    }

    /// Takes `lock` for the rest of transaction `tx`, as [`Database::write_for`] does at its
    /// start: for a step that turns out to need it only after what the transaction read.
    pub async fn lock(&self, tx: &mut AnyConnection, lock: Lock) -> Result<(), StorageError> {
        dialect::lock(tx, self.backend, lock).await
    }

    /// The database's clock, in ms since the epoch: what leases and job times are in (on
    /// PostgreSQL the server's, shared by every process; see `dialect::clock_ms`).
    pub async fn clock_ms(&self) -> Result<i64, StorageError> {
        let mut conn = self.pool.acquire().await?;
        dialect::clock_ms(&mut conn).await
    }

    /// Commits the writes already submitted, then closes every connection (SQLite: the
    /// committer's too, and its thread ends). Every clone shares the closing: a write after
    /// it is refused.
    pub async fn close(&self) {
        if let Some(w) = &self.sqlite {
            w.committer.close().await;
        }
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

/// A fresh database for a unit test: a SQLite file in `dir`, or, where
/// `IMITATE_TEST_POSTGRES` names a PostgreSQL server (as in `scripts/test`), a new database
/// on it.
#[cfg(test)]
pub(crate) async fn test_database(dir: &std::path::Path) -> Database {
    use sqlx::Connection;
    static NEXT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let address = match std::env::var("IMITATE_TEST_POSTGRES").ok().filter(|url| !url.is_empty()) {
        None => dir.join("test.db").display().to_string(),
        Some(server) => {
            install_default_drivers();
            let n = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            let name = format!("imitate_unit_{}_{n}", std::process::id());
            let mut admin = sqlx::AnyConnection::connect(&server).await.expect("the PostgreSQL server answers");
            sqlx::raw_sql(&format!("CREATE DATABASE {name}")).execute(&mut admin).await.expect("CREATE DATABASE");
            admin.close().await.expect("closed");
            let (base, _) = server.rsplit_once('/').expect("the URL names a database");
            format!("{base}/{name}")
        }
    };
    Database::open(&address).await.expect("opens")
}

#[cfg(test)]
mod tests {
    use std::sync::atomic::{AtomicU32, Ordering};

    use super::*;
    use crate::learning::LearningConfig;
    use crate::storage::domains::DomainRow;
    use crate::world::AgentSpec;

    /// Two transactions that update two learners' rows in opposite orders deadlock; the one
    /// PostgreSQL aborts is run again, and both commit: each row is updated twice.
    #[tokio::test(flavor = "multi_thread", worker_threads = 2)]
    #[ignore = "needs PostgreSQL: scripts/test runs it on a throwaway cluster (IMITATE_TEST_POSTGRES)"]
    async fn a_deadlock_victim_is_run_again_and_both_transactions_commit() {
        assert!(
            std::env::var("IMITATE_TEST_POSTGRES").is_ok_and(|url| !url.is_empty()),
            "IMITATE_TEST_POSTGRES must name a PostgreSQL server"
        );
        let dir = tempfile::tempdir().expect("temp dir");
        let db = test_database(dir.path()).await;
        assert_eq!(db.backend(), Backend::Postgres);
        let mut ids = Vec::new();
        let mut tx = db.write().await.expect("tx");
        for name in ["a", "b"] {
            let learner = learners::insert(
                &mut tx,
                &DomainRow::household(),
                name,
                &AgentSpec::imitator(),
                &LearningConfig::default(),
                1,
            )
            .await
            .expect("learner");
            ids.push(learner.id);
        }
        tx.commit().await.expect("commit");
        let attempts = AtomicU32::new(0);
        let run = |first: i64, second: i64| {
            let (db, attempts) = (db.clone(), &attempts);
            retry_conflicts(move || {
                let db = db.clone();
                async move {
                    attempts.fetch_add(1, Ordering::SeqCst);
                    let mut tx = db.write().await?;
                    for (i, id) in [first, second].into_iter().enumerate() {
                        if i == 1 {
                            // Both hold their first row by now: the second update closes the circle.
                            tokio::time::sleep(Duration::from_millis(300)).await;
                        }
                        sqlx::query("UPDATE learners SET explorations = explorations + 1 WHERE id = $1")
                            .bind(id)
                            .execute(&mut *tx)
                            .await?;
                    }
                    tx.commit().await?;
                    Ok::<_, StorageError>(())
                }
            })
        };
        let (a, b) = tokio::join!(run(ids[0], ids[1]), run(ids[1], ids[0]));
        a.expect("the first commits");
        b.expect("the second commits");
        assert_eq!(attempts.load(Ordering::SeqCst), 3, "one of the two ran again");
        let mut conn = db.pool().acquire().await.expect("connection");
        let counts: Vec<i64> = sqlx::query_scalar("SELECT explorations FROM learners ORDER BY id")
            .fetch_all(&mut *conn)
            .await
            .expect("read");
        assert_eq!(counts, [2, 2]);
    }
}
