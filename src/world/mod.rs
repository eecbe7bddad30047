//! The household world of the report's chapter 5: objects with features, where things are,
//! the actions that change it, and the relational observation that demonstrations contain.
//!
//! The world is split the way the report splits it:
//!
//! * [`Environment`] says which objects exist, what they look like and how they may be
//!   handled, and grounds its domain (`domains/household.json`, [`crate::domain`]) over
//!   them; [`WorldState`] holds the domain's facts (the *physical* state).
//! * [`Action`] and [`AgentSpec`] say what an agent can do and what each action costs; the
//!   [`simulator`] applies actions to physical states as the domain says. [`household`]
//!   maps the household's types to its domain file's words; [`reference`] is the Rust form
//!   of the household the file replaced, kept to test and benchmark it against.
//! * [`Observation`] is what anyone looking at a state sees: every present object NEXT to or
//!   AWAY from the agent (or held), with its features, under its side's own name.
//! * [`Scene`] is an observation without names or order: what a distance function sees.
//!   Distance functions never see the physical state, an object's name or its role.
//!
//! **Invariant:** nothing here knows about tasks, rewards, planning or storage.

mod action;
mod environment;
mod features;
pub mod household;
mod observation;
pub mod reference;
pub(crate) mod scene;
pub mod simulator;

pub use action::{Action, AgentSpec, AgentSpecError, AgentSpecFile, MAX_PARAMETERS, NamedAction};
pub use environment::{
    Environment, EnvironmentError, EnvironmentSpec, ObjectSpec, StartSpec, WorldState, check_observable,
};
pub use features::{FeatureMatch, Features};
pub use observation::{Link, Observation, ObservedObject, Relation};
pub use scene::{Scene, SceneLink, SceneObject};
