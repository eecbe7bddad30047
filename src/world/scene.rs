//! What a distance function sees of a state: a set of objects, each with its relation to the
//! agent and its features, and nothing else (DESIGN.md, *Correspondence*).
//!
//! An [`Observation`] names its objects, because the side that owns them needs names: the
//! imitator's actions and the environment's reward rules refer to its own objects by name.
//! Those names are labels local to one side; the demonstration's `Trash` and the imitator's
//! `Can7` share nothing but, perhaps, a colour. A [`Scene`] is an observation with the names
//! taken away and the objects put in a canonical order (by features, then relation), so a
//! distance function that only ever receives scenes cannot compare names across the two
//! sides, nor learn anything from the order a world happens to list its objects in.
//!
//! What a side may use of its own names is identity through time, and a scene keeps one
//! piece of it: each object's *initial* relation, its relation in the side's first state (the
//! demonstration's first observed state; the imitator's start). Two objects that look alike,
//! such as the report's white futon and the white sofa it belongs on, are then still told
//! apart by where they started, on each side; planning begins by matching those two states.

use std::fmt;

use serde::Serialize;

use super::features::Features;
use super::observation::{Observation, Relation};

/// One present object as a distance function sees it.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub struct SceneObject {
    /// What the object looks like.
    pub features: Features,
    /// NEXT, AWAY or HELD.
    pub relation: Relation,
    /// Its relation in its side's first state, when known (see the module documentation).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub initial: Option<Relation>,
}

/// A state as a set of objects with their relations and features: no names, no order.
///
/// Two observations that differ only in their objects' names, or in the order their worlds
/// list the objects, give equal scenes.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(transparent)]
pub struct Scene {
    objects: Vec<SceneObject>,
}

impl Scene {
    /// A scene from its objects, in any order.
    pub fn new(mut objects: Vec<SceneObject>) -> Self {
        objects.sort();
        Self { objects }
    }

    /// The objects, in canonical order (by features, then relation).
    pub fn objects(&self) -> &[SceneObject] {
        &self.objects
    }

    /// How many objects are present.
    pub fn len(&self) -> usize {
        self.objects.len()
    }

    /// Whether no object is present.
    pub fn is_empty(&self) -> bool {
        self.objects.is_empty()
    }

    /// The held object, if the gripper is not empty.
    pub fn held(&self) -> Option<&SceneObject> {
        self.objects.iter().find(|o| o.relation == Relation::Held)
    }
}

impl Scene {
    /// The scene of a state of one side, each object with its relation in `first`, the
    /// side's first state (by the side's own names: the only use of names a scene makes).
    pub fn of(observation: &Observation, first: &Observation) -> Self {
        Scene::new(
            observation
                .objects()
                .iter()
                .map(|o| SceneObject {
                    features: o.features.clone(),
                    relation: o.relation,
                    initial: first.relation(&o.name),
                })
                .collect(),
        )
    }
}

impl From<&Observation> for Scene {
    /// The scene of an observation on its own, without initial relations.
    fn from(observation: &Observation) -> Self {
        Scene::new(
            observation
                .objects()
                .iter()
                .map(|o| SceneObject { features: o.features.clone(), relation: o.relation, initial: None })
                .collect(),
        )
    }
}

impl fmt::Display for Scene {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut gripper = "EMPTY".to_owned();
        let mut parts = Vec::new();
        for object in &self.objects {
            match object.relation {
                Relation::Held => gripper = object.features.to_string(),
                relation => parts.push(format!("{relation} {}", object.features)),
            }
        }
        parts.push(format!("gripper {gripper}"));
        f.write_str(&parts.join(", "))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::ObservedObject;

    fn object(name: &str, color: &str, relation: Relation) -> ObservedObject {
        ObservedObject { name: name.into(), features: Features::new([("color", color)]), relation }
    }

    #[test]
    fn names_and_order_do_not_reach_the_scene() {
        let a =
            Observation::new(vec![object("Trash", "GREEN", Relation::Held), object("Bin", "BLACK", Relation::Next)]);
        let b = Observation::new(vec![object("Can7", "BLACK", Relation::Next), object("A", "GREEN", Relation::Held)]);
        assert_ne!(a, b);
        assert_eq!(Scene::from(&a), Scene::from(&b));
        assert_eq!(Scene::from(&a).to_string(), "NEXT BLACK, gripper GREEN");
    }

    #[test]
    fn features_and_relations_do() {
        let a = Observation::new(vec![object("X", "GREEN", Relation::Held), object("Y", "RED", Relation::Away)]);
        let swapped = Observation::new(vec![object("X", "RED", Relation::Held), object("Y", "GREEN", Relation::Away)]);
        assert_ne!(Scene::from(&a), Scene::from(&swapped));
    }

    #[test]
    fn initial_relations_come_from_the_sides_first_state() {
        let first =
            Observation::new(vec![object("Sofa", "WHITE", Relation::Next), object("Futon", "WHITE", Relation::Away)]);
        let later =
            Observation::new(vec![object("Sofa", "WHITE", Relation::Away), object("Futon", "WHITE", Relation::Next)]);
        // Alike on their own, the two states are told apart by where each object started.
        assert_eq!(Scene::from(&first), Scene::from(&later));
        assert_ne!(Scene::of(&first, &first), Scene::of(&later, &first));
        let next = Scene::of(&later, &first).objects().iter().find(|o| o.relation == Relation::Next).cloned();
        assert_eq!(next.and_then(|o| o.initial), Some(Relation::Away));
    }
}
