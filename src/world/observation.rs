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

/// A relation between two present objects that an observer sees (a cup IN a cupboard): a
/// fact of one of the domain's observed predicates, by the names of the side it belongs to.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(from = "(String, String, String)", into = "(String, String, String)")]
pub struct Link {
    /// The domain's predicate.
    pub predicate: String,
    /// Its first object.
    pub from: String,
    /// Its second object.
    pub to: String,
}

impl From<(String, String, String)> for Link {
    fn from((predicate, from, to): (String, String, String)) -> Self {
        Self { predicate, from, to }
    }
}

impl From<Link> for (String, String, String) {
    fn from(link: Link) -> Self {
        (link.predicate, link.from, link.to)
    }
}

/// A relational, agent-centred state: every present object with its relation to the agent,
/// and the relations between present objects that the domain lets an observer see.
///
/// An object that has been disposed of is absent. At most one object is HELD; the gripper
/// is EMPTY when none is. Written as the list of its objects when it has no links (the
/// household's form, which every stored demonstration has), else as `{"objects": [...],
/// "links": [["in", "Mug", "Cupboard"], ...]}`.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(from = "ObservationForm", into = "ObservationForm")]
pub struct Observation {
    objects: Vec<ObservedObject>,
    links: Vec<Link>,
}

/// The two written forms of an observation.
#[derive(Serialize, Deserialize)]
#[serde(untagged)]
enum ObservationForm {
    Objects(Vec<ObservedObject>),
    Linked {
        objects: Vec<ObservedObject>,
        #[serde(default)]
        links: Vec<Link>,
    },
}

impl From<ObservationForm> for Observation {
    fn from(form: ObservationForm) -> Self {
        match form {
            ObservationForm::Objects(objects) => Observation::new(objects),
            ObservationForm::Linked { objects, links } => Observation::with_links(objects, links),
        }
    }
}

impl From<Observation> for ObservationForm {
    fn from(observation: Observation) -> Self {
        if observation.links.is_empty() {
            ObservationForm::Objects(observation.objects)
        } else {
            ObservationForm::Linked { objects: observation.objects, links: observation.links }
        }
    }
}

impl Observation {
    /// An observation from its objects; they are kept sorted by name.
    pub fn new(objects: Vec<ObservedObject>) -> Self {
        Self::with_links(objects, Vec::new())
    }

    /// An observation from its objects and the links between them (links naming an absent
    /// object are dropped: a removed object stands in no relation).
    pub fn with_links(mut objects: Vec<ObservedObject>, mut links: Vec<Link>) -> Self {
        objects.sort_by(|a, b| a.name.cmp(&b.name));
        let present = |name: &str| objects.binary_search_by(|o| o.name.as_str().cmp(name)).is_ok();
        links.retain(|l| present(&l.from) && present(&l.to));
        links.sort();
        links.dedup();
        Self { objects, links }
    }

    /// What an observer sees of a physical state of an environment.
    pub fn of(env: &Environment, state: &WorldState) -> Self {
        let world = env.world();
        let domain = world.domain();
        let objects = env
            .objects()
            .iter()
            .zip(world.relations(state.facts()))
            .filter_map(|(object, value)| {
                let relation = household::relation(domain, value?)?;
                Some(ObservedObject { name: object.name.clone(), features: object.features.clone(), relation })
            })
            .collect();
        let names = env.objects();
        let links = world
            .observed_links(state.facts())
            .into_iter()
            .map(|(predicate, from, to)| Link {
                predicate: domain.predicates[predicate].name.clone(),
                from: names[from].name.clone(),
                to: names[to].name.clone(),
            })
            .collect();
        Self::with_links(objects, links)
    }

    /// The links between present objects, sorted.
    pub fn links(&self) -> &[Link] {
        &self.links
    }

    /// Whether `predicate(from, to)` is seen.
    pub fn linked(&self, predicate: &str, from: &str, to: &str) -> bool {
        self.links.iter().any(|l| l.predicate == predicate && l.from == from && l.to == to)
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
        parts.extend(self.links.iter().map(|l| format!("{} {} {}", l.from, l.predicate.to_uppercase(), l.to)));
        f.write_str(&parts.join(", "))
    }
}
