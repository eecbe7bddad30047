//! The `domains` table: domain files clients stored, which tasks and learners name by id.
//!
//! A stored domain is never changed: a task's states and actions are stored against the
//! grounding of its domain (`crate::world`), so changing the file under them would change
//! what they mean. The household is built in and has no row; a task or learner of it stores
//! `domain_id` NULL, shown as domain [`HOUSEHOLD_ID`].
//!
//! Rows that name a domain are read with its file beside them (a join), and the file is
//! checked into a [`Domain`] once per process and text ([`resolve`]): a learner is read on
//! every episode request.

use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock, PoisonError};

use serde::Serialize;
use sqlx::any::AnyRow;
use sqlx::{AnyConnection, Row};

use super::{StorageError, now_ms};
use crate::domain::Domain;

/// The id the API gives the built-in household, which has no row (row ids start at 1).
pub const HOUSEHOLD_ID: i64 = 0;

/// One stored domain.
#[derive(Debug, Clone, Serialize)]
pub struct DomainRow {
    /// Its id.
    pub id: i64,
    /// The domain's own name.
    pub name: String,
    /// The domain, checked.
    #[serde(skip)]
    pub domain: Arc<Domain>,
    /// When it was stored (ms since the epoch).
    pub created_at: i64,
}

impl DomainRow {
    /// The built-in household, as a row.
    pub fn household() -> Self {
        Self {
            id: HOUSEHOLD_ID,
            name: Domain::household().name.clone(),
            domain: Domain::household().clone(),
            created_at: 0,
        }
    }
}

/// Domains checked from stored text: the same text always checks into the same domain, so
/// the memo is keyed by text (ids repeat across databases one process may open).
const CHECKED: usize = 64;

/// The domain a stored file checks into, from the memo when this process saw the text.
pub fn resolve(text: &str) -> Result<Arc<Domain>, StorageError> {
    static MEMO: OnceLock<Mutex<HashMap<String, Arc<Domain>>>> = OnceLock::new();
    let memo = MEMO.get_or_init(Default::default);
    if let Some(domain) = memo.lock().unwrap_or_else(PoisonError::into_inner).get(text) {
        return Ok(Arc::clone(domain));
    }
    let domain = Arc::new(Domain::parse(text).map_err(|e| StorageError::BadDomain(e.to_string()))?);
    let mut memo = memo.lock().unwrap_or_else(PoisonError::into_inner);
    if memo.len() >= CHECKED {
        memo.clear();
    }
    memo.insert(text.to_owned(), Arc::clone(&domain));
    Ok(domain)
}

/// The domain of a row that has a `domain_spec` column (NULL: the household's).
pub(crate) fn of_row(row: &impl super::columns::Columns) -> Result<Arc<Domain>, StorageError> {
    match row.opt_text("domain_spec")? {
        None => Ok(Domain::household().clone()),
        Some(text) => resolve(text),
    }
}

/// The text a domain is stored as: its file, re-written, so that two clients who send the
/// same domain differently spaced store one row.
pub fn stored_text(domain: &Domain) -> String {
    super::to_json(&domain.file)
}

fn row(row: &AnyRow) -> Result<DomainRow, StorageError> {
    Ok(DomainRow {
        id: row.try_get("id")?,
        name: row.try_get("name")?,
        domain: resolve(row.try_get("spec")?)?,
        created_at: row.try_get("created_at")?,
    })
}

/// The stored domain written exactly as `domain`, or a new row for it; `true` when the row
/// is new. Two processes storing the same new domain at once may store it twice, under two
/// ids: both serve, and each task names its own.
pub async fn find_or_insert(conn: &mut AnyConnection, domain: &Domain) -> Result<(DomainRow, bool), StorageError> {
    let text = stored_text(domain);
    let existing = sqlx::query("SELECT * FROM domains WHERE name = $1 AND spec = $2 ORDER BY id LIMIT 1")
        .bind(&domain.name)
        .bind(&text)
        .fetch_optional(&mut *conn)
        .await?;
    if let Some(r) = existing {
        return Ok((row(&r)?, false));
    }
    let r = sqlx::query("INSERT INTO domains (name, spec, created_at) VALUES ($1, $2, $3) RETURNING *")
        .bind(&domain.name)
        .bind(&text)
        .bind(now_ms())
        .fetch_one(conn)
        .await?;
    Ok((row(&r)?, true))
}

/// One domain; the household for [`HOUSEHOLD_ID`].
pub async fn get(conn: &mut AnyConnection, id: i64) -> Result<Option<DomainRow>, StorageError> {
    if id == HOUSEHOLD_ID {
        return Ok(Some(DomainRow::household()));
    }
    let r = sqlx::query("SELECT * FROM domains WHERE id = $1").bind(id).fetch_optional(conn).await?;
    r.as_ref().map(row).transpose()
}

/// A page of stored domains, by id (the household, which has no row, is not listed).
pub async fn list(conn: &mut AnyConnection, after: i64, limit: i64) -> Result<Vec<DomainRow>, StorageError> {
    let rows = sqlx::query("SELECT * FROM domains WHERE id > $1 ORDER BY id LIMIT $2")
        .bind(after)
        .bind(limit)
        .fetch_all(conn)
        .await?;
    rows.iter().map(row).collect()
}
