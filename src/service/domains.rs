//! Domains a client stores (`POST /v1/domains`) and names in its tasks and learners.
//!
//! A task or learner names its domain by id, or carries the domain file inline, which is
//! stored with it (once: the same file again finds the stored row). Nothing names a domain
//! by its `domain` name across requests: two labs may both call theirs "kitchen". The
//! household is built in as domain 0 and is what a request that names none gets.
//!
//! A domain is checked as `imitate domain check` checks it, and beside that against this
//! server's limits: with [`Limits::max_objects`](super::Limits) objects, one state's
//! successors and relations must take a bounded number of variable bindings to list, and a
//! state a bounded number of bits, or a single request could keep a worker busy for hours.

use std::sync::Arc;

use crate::distance::HandCodedRules;
use crate::domain::{Domain, DomainFile};
use crate::storage::domains::{self, DomainRow, HOUSEHOLD_ID};
use crate::storage::{Lock, WriteTx};

use super::{Service, ServiceError};

/// The most variable bindings listing one state's imitator successors and relations may
/// take (the kitchen, with 8 objects: under 3,000; each expansion of a search does it once).
const MAX_BINDINGS_PER_STATE: u128 = 100_000;
/// The most bindings applying one demonstrator action may take (a script applies a few).
const MAX_BINDINGS_PER_APPLICATION: u128 = 10_000_000;
/// The most facts a state may have room for (the kitchen, with 8 objects: 261).
const MAX_STATE_BITS: u128 = 65_536;

/// The domain a request names: one stored already (or the household), or a checked file
/// that is stored with what the request creates, so that a refused request stores nothing.
pub(crate) enum NamedDomain {
    /// A stored domain, or the household.
    Stored(DomainRow),
    /// A checked file, not stored yet.
    New(Arc<Domain>),
}

impl NamedDomain {
    /// The domain.
    pub(crate) fn domain(&self) -> &Arc<Domain> {
        match self {
            NamedDomain::Stored(row) => &row.domain,
            NamedDomain::New(domain) => domain,
        }
    }

    /// Whether it is the built-in household.
    pub(crate) fn is_household(&self) -> bool {
        matches!(self, NamedDomain::Stored(row) if row.id == HOUSEHOLD_ID)
    }

    /// The stored row, storing a new file in `tx` (the caller's write, which commits it
    /// with what it creates); `true` when the file was not stored before.
    pub(crate) async fn store(self, service: &Service, tx: &mut WriteTx) -> Result<(DomainRow, bool), ServiceError> {
        match self {
            NamedDomain::Stored(row) => Ok((row, false)),
            NamedDomain::New(domain) => {
                service.db().lock(tx, Lock::Domains).await?;
                let (row, created) = domains::find_or_insert(tx, &domain).await?;
                if created {
                    tracing::info!(domain = row.id, name = %row.name, "domain stored");
                }
                Ok((row, created))
            }
        }
    }
}

impl Service {
    /// Checks a domain file and stores it; `true` when it was not stored before. The
    /// household's own file (the same, as checked) finds domain 0.
    pub async fn create_domain(&self, file: serde_json::Value) -> Result<(DomainRow, bool), ServiceError> {
        let named = self.checked_domain(file)?;
        if let NamedDomain::Stored(row) = named {
            return Ok((row, false));
        }
        let mut tx = self.db().write().await?;
        let stored = named.store(self, &mut tx).await?;
        tx.commit().await?;
        Ok(stored)
    }

    /// A domain file checked for this server; the household's own file is domain 0.
    fn checked_domain(&self, file: serde_json::Value) -> Result<NamedDomain, ServiceError> {
        let invalid = |message: String| ServiceError::Invalid(format!("domain refused: {message}"));
        // A natural first guess wraps the file: `{"domain": {…}}`.
        let wrapped = file.as_object().is_some_and(|o| o.len() == 1 && o.get("domain").is_some_and(|d| d.is_object()));
        let file: DomainFile = serde_json::from_value(file).map_err(|e| {
            let hint =
                if wrapped { " (the body is the domain file itself, not wrapped in {\"domain\": …})" } else { "" };
            ServiceError::Invalid(format!("not a domain file: {e}{hint}"))
        })?;
        let domain = Domain::new(file).map_err(|e| invalid(e.to_string()))?;
        if domain == **Domain::household() {
            return Ok(NamedDomain::Stored(DomainRow::household()));
        }
        if domain.is_household() {
            return Err(ServiceError::Invalid(format!(
                "domain {:?} is the built-in domain {HOUSEHOLD_ID}, whose catalog and protocol are written for its \
                 own file: give another name to a domain of yours",
                domain.name
            )));
        }
        HandCodedRules::of_domain(&domain).map_err(invalid)?;
        crate::world::check_observable(&domain).map_err(invalid)?;
        let objects = self.limits().max_objects;
        let bindings = domain.bindings_per_state(&domain.imitator, objects);
        if bindings > MAX_BINDINGS_PER_STATE {
            return Err(invalid(format!(
                "with {objects} objects (this server's most), listing one state's imitator actions and relations could \
                 take {bindings} variable bindings; this server allows at most {MAX_BINDINGS_PER_STATE}: bind fewer \
                 variables by kind or fact alone (each ranges over every object and constant)"
            )));
        }
        if let Some((name, n)) = domain
            .demonstrator
            .iter()
            .map(|&id| (&domain.actions[id].name, domain.bindings_per_application(id, objects)))
            .find(|(_, n)| *n > MAX_BINDINGS_PER_APPLICATION)
        {
            return Err(invalid(format!(
                "demonstrator action {name}: applying it could take {n} variable bindings; this server allows at most \
                 {MAX_BINDINGS_PER_APPLICATION}"
            )));
        }
        let bits = domain.state_bits(objects);
        if bits > MAX_STATE_BITS {
            return Err(invalid(format!(
                "with {objects} objects and {} constants its states have room for {bits} facts; this server allows at \
                 most {MAX_STATE_BITS}",
                domain.constants.len()
            )));
        }
        Ok(NamedDomain::New(Arc::new(domain)))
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
    /// domain file, checked here and stored with what the request creates.
    pub(crate) async fn named_domain(&self, named: Option<serde_json::Value>) -> Result<NamedDomain, ServiceError> {
        match named {
            None | Some(serde_json::Value::Null) => Ok(NamedDomain::Stored(DomainRow::household())),
            Some(serde_json::Value::Number(n)) => {
                let id = n.as_i64().ok_or_else(|| ServiceError::Invalid(format!("domain {n} is not an id")))?;
                match self.domain(id).await {
                    Err(ServiceError::NotFound(m)) => Err(ServiceError::Invalid(format!(
                        "{m} (GET /v1/domains lists the stored ones; 0 is the household)"
                    ))),
                    other => other.map(NamedDomain::Stored),
                }
            }
            Some(file @ serde_json::Value::Object(_)) => self.checked_domain(file),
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
