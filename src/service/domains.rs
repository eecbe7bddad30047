//! Domains a client stores (`POST /v1/domains`) and names in its tasks and learners.
//!
//! A task or learner names its domain by id, or a task carries the domain file inline,
//! which is stored (once: the same file again finds the stored row). Nothing names a
//! domain by its `domain` name across requests: two labs may both call theirs "kitchen".
//! The household is built in as domain 0 and is what a request that names none gets.

use std::sync::Arc;

use crate::domain::{Domain, DomainFile};
use crate::storage::domains::{self, DomainRow, HOUSEHOLD_ID};

use super::{Service, ServiceError};

/// How large a domain may be on this server, so that no request can store one whose
/// grounding does not fit in memory: its actions and predicates, and each action's
/// preconditions and effects (counted as written).
const MAX_DOMAIN_ITEMS: usize = 256;

impl Service {
    /// Checks a domain file and stores it; `true` when it was not stored before. The
    /// household's own file (the same, as checked) finds domain 0.
    pub async fn create_domain(&self, file: serde_json::Value) -> Result<(DomainRow, bool), ServiceError> {
        let domain = Self::check_domain(file)?;
        if *domain == **Domain::household() {
            return Ok((DomainRow::household(), false));
        }
        if domain.is_household() {
            return Err(ServiceError::Invalid(format!(
                "domain {:?} is the built-in domain {HOUSEHOLD_ID}, whose catalog and protocol are written for its \
                 own file: give another name to a domain of yours",
                domain.name
            )));
        }
        let mut tx = self.db().write().await?;
        let (row, created) = domains::find_or_insert(&mut tx, &domain).await?;
        tx.commit().await?;
        if created {
            tracing::info!(domain = row.id, name = %row.name, "domain stored");
        }
        Ok((row, created))
    }

    fn check_domain(file: serde_json::Value) -> Result<Arc<Domain>, ServiceError> {
        let file: DomainFile =
            serde_json::from_value(file).map_err(|e| ServiceError::Invalid(format!("not a domain file: {e}")))?;
        let items = file.actions.len()
            + file.predicates.len()
            + file.kinds.len()
            + file.constants.len()
            + file.actions.iter().map(|a| a.require.len() + a.effects.len()).sum::<usize>();
        if items > MAX_DOMAIN_ITEMS {
            return Err(ServiceError::Invalid(format!(
                "the domain has {items} kinds, constants, predicates, actions, preconditions and effects; this \
                 server allows at most {MAX_DOMAIN_ITEMS}"
            )));
        }
        Domain::new(file).map(Arc::new).map_err(|e| ServiceError::Invalid(format!("domain refused: {e}")))
    }

    /// One domain; domain 0 is the household.
    pub async fn domain(&self, id: i64) -> Result<DomainRow, ServiceError> {
        let mut conn = self.db().pool().acquire().await?;
        domains::get(&mut conn, id).await?.ok_or_else(|| ServiceError::NotFound(format!("no domain {id}")))
    }

    /// A page of stored domains (the built-in household, domain 0, has no row and is not
    /// listed: `GET /v1/domains/0` shows it).
    pub async fn domains(&self, after: i64, limit: i64) -> Result<Vec<DomainRow>, ServiceError> {
        let mut conn = self.db().pool().acquire().await?;
        Ok(domains::list(&mut conn, after, limit).await?)
    }

    /// The domain a request names: absent, the household; a number, a stored domain (422
    /// when there is none, since the request names it as its content); an object, a
    /// domain file, stored if new.
    pub(crate) async fn named_domain(&self, named: Option<serde_json::Value>) -> Result<DomainRow, ServiceError> {
        match named {
            None | Some(serde_json::Value::Null) => Ok(DomainRow::household()),
            Some(serde_json::Value::Number(n)) => {
                let id = n.as_i64().ok_or_else(|| ServiceError::Invalid(format!("domain {n} is not an id")))?;
                match self.domain(id).await {
                    Err(ServiceError::NotFound(m)) => Err(ServiceError::Invalid(m)),
                    other => other,
                }
            }
            Some(file @ serde_json::Value::Object(_)) => Ok(self.create_domain(file).await?.0),
            Some(other) => Err(ServiceError::Invalid(format!(
                "domain is a stored domain's id or a domain file, not {}",
                match other {
                    serde_json::Value::String(_) => "a string (name domains by id: GET /v1/domains lists them)",
                    _ => "that",
                }
            ))),
        }
    }
}
