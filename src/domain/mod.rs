//! Domains as data: the kinds of object a world has, the facts its states are made of, how
//! an observer sees each object's relation to the agent, and the actions of the imitator and
//! of the demonstrator, with what each requires and changes (issue 19).
//!
//! * [`file`] is the written form, `domains/*.json` (documented in `docs/domains.md`).
//! * [`check`] turns a file into a [`Domain`], refusing what can be seen to be wrong
//!   without a world: undeclared names, wrong arities, unbound variables, an action that
//!   requires a fact and its absence or adds and deletes one, bad costs.
//! * [`ground`] interprets a domain over one world's objects: states, successors, relations.
//! * [`pddl`] reads PDDL domain files (STRIPS with typing and action costs) into a domain
//!   file, with a description of what PDDL does not say (what an observer sees).
//!
//! The household world of the report is the first domain file, `domains/household.json`;
//! `crate::world` grounds it over each environment and maps its actions and relations to
//! the household's own types.
//!
//! **Invariant:** nothing here knows about tasks, rewards, planning or storage, nor a word of
//! any domain's vocabulary.

pub mod check;
pub mod file;
pub mod ground;
pub mod pddl;

#[cfg(test)]
mod fuzz;

use std::sync::{Arc, OnceLock};

pub use check::{ActionId, Domain, DomainError, KindId, MAX_PARAMETERS};
pub use file::DomainFile;
pub use ground::{FactState, GroundAction, GroundError, GroundWorld, LAYOUT};

/// The household domain file, compiled in.
pub const HOUSEHOLD_JSON: &str = include_str!("../../domains/household.json");

impl Domain {
    /// The report's household world, `domains/household.json`, checked once.
    pub fn household() -> &'static Arc<Domain> {
        static HOUSEHOLD: OnceLock<Arc<Domain>> = OnceLock::new();
        HOUSEHOLD.get_or_init(|| match Domain::parse(HOUSEHOLD_JSON) {
            Ok(domain) => Arc::new(domain),
            // The file is compiled in and a test checks it: failing here is a build defect.
            Err(e) => panic!("domains/household.json is invalid: {e}"),
        })
    }
}
