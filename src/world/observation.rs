//! The relational observation of a state (§5.1.1): what a demonstration contains and what a
//! distance function sees.

use std::fmt;

use serde::{Deserialize, Serialize};

use super::environment::{Environment, WorldState};
use super::features::Features;
use super::household;
use super::scene::Scene;

/// How one present object relates to the agent.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "UPPERCASE")]
pub enum Relation {
    /// At the agent's place.
    Next,
    /// Elsewhere.
    Away,
    /// In the agent's gripper (`ON Gripper X`).
    Held,
}

impl fmt::Display for Relation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Relation::Next => "NEXT",
            Relation::Away => "AWAY",
            Relation::Held => "HELD",
        })
    }
}

/// One present object as seen: its name, features and relation.
///
/// The name is a label local to the side it belongs to (the demonstration's objects, or the
/// imitator's): it ties an object to the actions and reward rules of that side, never to an
/// object of the other side (DESIGN.md, *Correspondence*).
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub struct ObservedObject {
    /// The object's name on its own side.
    pub name: String,
    /// What the object looks like.
    pub features: Features,
    /// NEXT, AWAY or HELD.
    pub relation: Relation,
}

/// A relational, agent-centred state: every present object with its relation to the agent.
///
/// An object that has been disposed of is absent. At most one object is HELD; the gripper
/// is EMPTY when none is.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Observation {
    objects: Vec<ObservedObject>,
}

impl Observation {
    /// An observation from its objects; they are kept sorted by name.
    pub fn new(mut objects: Vec<ObservedObject>) -> Self {
        objects.sort_by(|a, b| a.name.cmp(&b.name));
        Self { objects }
    }

    /// What an observer sees of a physical state of an environment.
    pub fn of(env: &Environment, state: &WorldState) -> Self {
        let domain = env.world().domain();
        let objects = env
            .objects()
            .iter()
            .zip(env.world().relations(state.facts()))
            .filter_map(|(object, value)| {
                let relation = household::relation(domain, value?)?;
                Some(ObservedObject { name: object.name.clone(), features: object.features.clone(), relation })
            })
            .collect();
        Self::new(objects)
    }

    /// The present objects, sorted by name.
    pub fn objects(&self) -> &[ObservedObject] {
        &self.objects
    }

    /// The present object with this name.
    pub fn get(&self, name: &str) -> Option<&ObservedObject> {
        self.objects.binary_search_by(|o| o.name.as_str().cmp(name)).ok().map(|i| &self.objects[i])
    }

    /// The held object, if the gripper is not empty.
    pub fn held(&self) -> Option<&ObservedObject> {
        self.objects.iter().find(|o| o.relation == Relation::Held)
    }

    /// What a distance function sees of this observation, a state of a side whose first
    /// state is `first`: no names, no order, each object's initial relation.
    pub fn scene(&self, first: &Observation) -> Scene {
        Scene::of(self, first)
    }

    /// The relation of the named object, or `None` when it is absent.
    pub fn relation(&self, name: &str) -> Option<Relation> {
        self.get(name).map(|o| o.relation)
    }
}

impl fmt::Display for Observation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut gripper = "EMPTY".to_owned();
        let mut parts = Vec::new();
        for object in &self.objects {
            match object.relation {
                Relation::Held => gripper = object.name.clone(),
                relation => parts.push(format!("{relation} {}", object.name)),
            }
        }
        parts.push(format!("gripper {gripper}"));
        f.write_str(&parts.join(", "))
    }
}
