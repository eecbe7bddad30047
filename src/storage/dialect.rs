//! Where SQLite and PostgreSQL differ, in one place: how a connection is set up, how a write
//! transaction begins and what it locks, and the row lock of the job claim. Every other
//! query of the storage layer is the same text on both.

use std::path::Path;

use sqlx::{AnyConnection, Executor};

use super::StorageError;

/// A database backend.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Backend {
    /// An embedded SQLite file: one process, one writer at a time.
    Sqlite,
    /// A PostgreSQL server: any number of processes.
    Postgres,
}

impl Backend {
    /// The backend an address names: `postgres://` and `postgresql://` URLs are
    /// PostgreSQL, everything else a SQLite file.
    pub fn of_address(address: &str) -> Self {
        if address.starts_with("postgres://") || address.starts_with("postgresql://") {
            Backend::Postgres
        } else {
            Backend::Sqlite
        }
    }

    /// The backend of an open connection.
    pub fn of(conn: &AnyConnection) -> Self {
        if conn.backend_name().eq_ignore_ascii_case("postgresql") { Backend::Postgres } else { Backend::Sqlite }
    }

    /// Its name, for logs and `/health`.
    pub fn name(self) -> &'static str {
        match self {
            Backend::Sqlite => "sqlite",
            Backend::Postgres => "postgres",
        }
    }
}

/// What a PostgreSQL write transaction has to itself ([`super::Database::write_for`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Lock {
    /// One learner: its episodes' rewards, its job queue, its network line.
    Learner(i64),
    /// The tasks made from catalog instances (found or inserted once).
    Catalog,
    /// The stored domains (each file found or inserted once, whichever process stores it).
    Domains,
}

impl Lock {
    /// The advisory lock key: learners have positive ids, so the catalog and the domains
    /// take negative keys no learner can have.
    fn key(self) -> i64 {
        match self {
            Lock::Learner(id) => id,
            Lock::Catalog => -1,
            Lock::Domains => -2,
        }
    }
}

/// The `sqlite:` URL of a database address (a path or a URL), for the `Any` driver, which
/// takes URLs only: absolute, so that the URL parser cannot read a relative path's first
/// component as a host, with `?`, `#`, `%` and spaces percent-encoded, and `mode=rwc`
/// (create if missing; added to a `sqlite:` URL that does not say its mode).
pub(crate) fn sqlite_url(address: &str) -> Result<String, StorageError> {
    if address.starts_with("sqlite:") {
        // Created if missing, as a plain path is, unless the URL says otherwise.
        return Ok(if address.contains("mode=") {
            address.to_owned()
        } else if address.contains('?') {
            format!("{address}&mode=rwc")
        } else {
            format!("{address}?mode=rwc")
        });
    }
    let path = std::path::absolute(Path::new(address))
        .map_err(|e| StorageError::Address(format!("cannot resolve the database path {address:?}: {e}")))?;
    let text =
        path.to_str().ok_or_else(|| StorageError::Address(format!("the database path {address:?} is not UTF-8")))?;
    let mut encoded = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '%' => encoded.push_str("%25"),
            '?' => encoded.push_str("%3F"),
            '#' => encoded.push_str("%23"),
            ' ' => encoded.push_str("%20"),
            c => encoded.push(c),
        }
    }
    Ok(format!("sqlite://{encoded}?mode=rwc"))
}

/// The SQLite URI (`file:`) of a [`sqlite_url`], for the committer's own connection
/// (rusqlite's): the same file and query (`mode`, `cache`, `immutable` and `vfs` are SQLite's
/// own), the path as sqlx reads it (`sqlite://x.db` is relative, like `sqlite:x.db`; its
/// percent-encoding is SQLite's too).
pub(crate) fn sqlite_uri(url: &str) -> String {
    let rest = url.strip_prefix("sqlite:").unwrap_or(url);
    match rest.strip_prefix("//") {
        // `sqlite:///abs`: `file:///abs`, an empty authority.
        Some(path) if path.starts_with('/') => format!("file:{rest}"),
        Some(path) => format!("file:{path}"),
        None => format!("file:{rest}"),
    }
}

/// Sets up a new connection. SQLite: WAL, `synchronous = FULL` (see the module
/// documentation of `storage`), a 10 s busy timeout and foreign keys, which sqlx's `Any`
/// driver cannot be told through its URL. PostgreSQL: nothing beyond its defaults (READ
/// COMMITTED, synchronous commit on).
pub(crate) async fn configure(conn: &mut AnyConnection, backend: Backend) -> Result<(), sqlx::Error> {
    if backend == Backend::Sqlite {
        conn.execute(SQLITE_SETUP).await?;
    }
    Ok(())
}

/// What every SQLite connection is set to, the pool's and the committer's (`group`).
pub(crate) const SQLITE_SETUP: &str =
    "PRAGMA journal_mode = WAL; PRAGMA synchronous = FULL; PRAGMA busy_timeout = 10000; PRAGMA foreign_keys = ON;";

/// How a write transaction begins.
pub(crate) fn begin_statement(backend: Backend) -> &'static str {
    match backend {
        Backend::Sqlite => "BEGIN IMMEDIATE",
        Backend::Postgres => "BEGIN",
    }
}

/// Takes `lock` for the rest of the transaction. SQLite's `BEGIN IMMEDIATE` already holds
/// the database's one write lock.
pub(crate) async fn lock(conn: &mut AnyConnection, backend: Backend, lock: Lock) -> Result<(), StorageError> {
    if backend == Backend::Postgres {
        sqlx::query("SELECT pg_advisory_xact_lock($1)").bind(lock.key()).execute(conn).await?;
    }
    Ok(())
}

/// Takes `lock` if no other transaction holds it; false if one does. For the job claim,
/// which already holds a row lock and must never wait while holding it.
pub(crate) async fn try_lock(conn: &mut AnyConnection, lock: Lock) -> Result<bool, StorageError> {
    if Backend::of(conn) == Backend::Sqlite {
        return Ok(true);
    }
    let taken: bool =
        sqlx::query_scalar("SELECT pg_try_advisory_xact_lock($1)").bind(lock.key()).fetch_one(conn).await?;
    Ok(taken)
}

/// The database's clock, in milliseconds since the epoch: what leases, retry times and a
/// job's timestamps are written and compared in. On PostgreSQL the server's clock
/// (`clock_timestamp()`, the time of the statement: `now()`, the transaction's start, lags
/// by whatever the transaction waited for a lock), shared by every process on the database,
/// so that a host whose clock runs ahead can neither take over a live lease early nor keep
/// its own past the others' view; on SQLite, whose processes share one host, that host's.
pub(crate) async fn clock_ms(conn: &mut AnyConnection) -> Result<i64, StorageError> {
    match Backend::of(conn) {
        Backend::Sqlite => Ok(super::now_ms()),
        Backend::Postgres => {
            Ok(sqlx::query_scalar("SELECT CAST(EXTRACT(EPOCH FROM clock_timestamp()) * 1000 AS BIGINT)")
                .fetch_one(conn)
                .await?)
        }
    }
}

/// What the job claim's candidate query ends with: on PostgreSQL the candidate row is
/// locked, and rows other claims hold are skipped, so that two processes never take the
/// same job and neither waits for the other.
pub(crate) fn claim_row_lock(conn: &AnyConnection) -> &'static str {
    match Backend::of(conn) {
        Backend::Sqlite => "",
        Backend::Postgres => " FOR UPDATE OF j SKIP LOCKED",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_path_becomes_an_absolute_url_that_creates_the_file() {
        let url = sqlite_url("/data/a b/what?#%.db").expect("a URL");
        assert_eq!(url, "sqlite:///data/a%20b/what%3F%23%25.db?mode=rwc");
        let relative = sqlite_url("imitate.db").expect("a URL");
        assert!(relative.starts_with("sqlite:///") && relative.ends_with("/imitate.db?mode=rwc"), "{relative}");
    }

    #[test]
    fn the_committers_uri_names_the_file_the_url_names() {
        assert_eq!(sqlite_uri("sqlite:///data/a%20b/x.db?mode=rwc"), "file:///data/a%20b/x.db?mode=rwc");
        assert_eq!(sqlite_uri("sqlite://x.db?mode=ro"), "file:x.db?mode=ro");
        assert_eq!(sqlite_uri("sqlite:x.db?mode=rwc"), "file:x.db?mode=rwc");
    }

    #[test]
    fn a_sqlite_url_keeps_its_mode_or_gets_create_if_missing() {
        assert_eq!(sqlite_url("sqlite:x.db").expect("URL"), "sqlite:x.db?mode=rwc");
        assert_eq!(sqlite_url("sqlite://x.db?cache=shared").expect("URL"), "sqlite://x.db?cache=shared&mode=rwc");
        assert_eq!(sqlite_url("sqlite://x.db?mode=ro").expect("URL"), "sqlite://x.db?mode=ro");
    }

    #[test]
    fn postgres_urls_name_postgres_and_everything_else_sqlite() {
        assert_eq!(Backend::of_address("postgres://u@h/db"), Backend::Postgres);
        assert_eq!(Backend::of_address("postgresql://u@h/db"), Backend::Postgres);
        assert_eq!(Backend::of_address("imitate.db"), Backend::Sqlite);
        assert_eq!(Backend::of_address("sqlite:imitate.db"), Backend::Sqlite);
    }
}
