//! Which objects exist, how they may be handled, and where everything is.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use std::sync::Arc;

use crate::domain::{Domain, FactState, GroundError, GroundWorld};

use super::features::Features;
use super::{household, reference};

/// One object of an environment.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(try_from = "ObjectSpecFile")]
pub struct ObjectSpec {
    /// The object's name: a label local to its environment, which the agent's actions and
    /// the reward rules use. It says nothing about the object's role, and nothing ties it
    /// to a name of another environment.
    pub name: String,
    /// What the object looks like.
    pub features: Features,
    /// The object's kind in its domain, which says how it may be handled (the household's
    /// `fixed`: a place such as a sofa; `carriable`: trash, a toy, a futon; `disposal`: a bin
    /// that removes what is dropped at it). Written `mobility`, as task files always have;
    /// `kind` is read too.
    pub mobility: String,
}

/// An object as a task file writes it: its kind as `kind` or as `mobility`, so that an
/// object without either is refused with both names, not with serde's "missing field".
#[derive(Deserialize)]
struct ObjectSpecFile {
    name: String,
    features: Features,
    #[serde(default)]
    mobility: Option<String>,
    #[serde(default)]
    kind: Option<String>,
}

impl TryFrom<ObjectSpecFile> for ObjectSpec {
    type Error = String;

    fn try_from(file: ObjectSpecFile) -> Result<Self, String> {
        let mobility = match (file.kind, file.mobility) {
            (Some(kind), None) | (None, Some(kind)) => kind,
            (Some(kind), Some(mobility)) if kind == mobility => kind,
            (Some(_), Some(_)) => {
                return Err(format!("object {}: kind and mobility differ; write one of them", file.name));
            }
            (None, None) => {
                return Err(format!(
                    "object {}: it has no kind (\"kind\": one of its domain's kinds; the household's task files write \"mobility\")",
                    file.name
                ));
            }
        };
        Ok(Self { name: file.name, features: file.features, mobility })
    }
}

/// The physical state: which objects are present and which facts of the environment's
/// domain hold (for the household: where the agent and every object are).
///
/// Opaque outside the world: what anyone sees of it is its [`Observation`](super::Observation).
/// It is stored (in policy paths) and ordered (derivation sorts its targets by state) in the
/// household's place form, [`reference::PlaceState`], as before the household became a
/// domain file: stored paths keep loading, and every figure stays what it was.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct WorldState {
    facts: FactState,
    objects: u16,
    /// Whether the state is one of the household's, whose place form it can take.
    household: bool,
}

impl WorldState {
    pub(super) fn new(facts: FactState, objects: usize, household: bool) -> Self {
        Self { facts, objects: objects as u16, household }
    }

    /// The state's facts, as the environment's grounded domain reads them.
    pub fn facts(&self) -> &FactState {
        &self.facts
    }

    /// The same state with other facts of the same world.
    pub fn with_facts(&self, facts: FactState) -> Self {
        Self { facts, ..*self }
    }

    /// Whether the state is one of the household's (see [`WorldState::places`]).
    pub fn is_household(&self) -> bool {
        self.household
    }

    /// The household's place form of this state; `None` for a state of another domain.
    pub fn places(&self) -> Option<reference::PlaceState> {
        self.household.then(|| household::places(&self.facts, self.objects as usize))
    }
}

impl PartialOrd for WorldState {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for WorldState {
    /// A household state by its place form (the order derivation has always sorted its
    /// targets in, so every figure stays what it was), any other by its facts.
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        let places = match (self.places(), other.places()) {
            (Some(a), Some(b)) => a.cmp(&b),
            _ => std::cmp::Ordering::Equal,
        };
        places
            .then_with(|| self.household.cmp(&other.household))
            .then_with(|| self.objects.cmp(&other.objects))
            .then_with(|| self.facts.cmp(&other.facts))
    }
}

/// A state of a domain other than the household, as stored: the facts that hold by bit
/// index in its grounded world (fixed by the domain and the environment's objects, which
/// never change once stored, and by the grounding's layout, which it names), how many
/// words of bits it keeps, and how many objects.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct StoredFacts {
    /// The grounding's bit layout ([`crate::domain::LAYOUT`]) the bits are in.
    layout: u32,
    facts: Vec<u32>,
    words: usize,
    objects: u16,
}

impl Serialize for WorldState {
    /// A household state in its place form, as stored paths have always been written;
    /// another domain's state as its facts ([`StoredFacts`]).
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        match self.places() {
            Some(places) => places.serialize(serializer),
            None => {
                let (facts, words) = self.facts.bits();
                StoredFacts { layout: crate::domain::LAYOUT, facts, words, objects: self.objects }.serialize(serializer)
            }
        }
    }
}

impl<'de> Deserialize<'de> for WorldState {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Stored {
            Facts(StoredFacts),
            Places(reference::PlaceState),
        }
        match Stored::deserialize(deserializer)? {
            Stored::Places(places) => {
                let objects = places.positions.len();
                let facts = household::facts_of(&places).map_err(serde::de::Error::custom)?;
                Ok(Self::new(facts, objects, true))
            }
            Stored::Facts(stored) => {
                if stored.layout != crate::domain::LAYOUT {
                    return Err(serde::de::Error::custom(format!(
                        "a stored state's facts are in bit layout {}; this release reads layout {}",
                        stored.layout,
                        crate::domain::LAYOUT
                    )));
                }
                let facts = FactState::from_bits(&stored.facts, stored.words)
                    .ok_or_else(|| serde::de::Error::custom("a stored state's fact lies past its words"))?;
                Ok(Self { facts, objects: stored.objects, household: false })
            }
        }
    }
}

/// How an environment's start is written down: relations, not coordinates.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StartSpec {
    /// The object the agent starts next to; absent: next to nothing.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub agent_next_to: Option<String>,
    /// The object the agent starts holding.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub holding: Option<String>,
    /// Carriable objects that start at another object's place: object → the one it is beside.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub beside: BTreeMap<String, String>,
    /// In a domain other than the household, the facts that hold at the start, each a
    /// predicate and its arguments (objects or constants by name): `["on", "Cup", "Table"]`.
    /// The three fields above are the household's way of writing its start.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub facts: Vec<Vec<String>>,
}

impl StartSpec {
    /// Whether the start uses the household's own fields.
    fn household(&self) -> bool {
        self.agent_next_to.is_some() || self.holding.is_some() || !self.beside.is_empty()
    }
}

/// An environment as written in task files: its objects and its start.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnvironmentSpec {
    /// The objects, in an order that carries no meaning.
    pub objects: Vec<ObjectSpec>,
    /// Where things are at the start.
    #[serde(default)]
    pub start: StartSpec,
}

/// Why an environment is not valid.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EnvironmentError {
    /// The environment has no objects.
    #[error("the environment has no objects")]
    Empty,
    /// More objects than places can be numbered.
    #[error("the environment has {0} objects; at most 250 are supported")]
    TooManyObjects(usize),
    /// Two objects share a name.
    #[error("two objects are named {0:?}")]
    DuplicateName(String),
    /// The start names an object that is not in the environment.
    #[error("the start refers to {0:?}, which is not an object of the environment")]
    UnknownObject(String),
    /// The start asks to hold or carry something that cannot be carried.
    #[error("{0:?} is not carriable, so it cannot be held or placed beside another object")]
    NotCarriable(String),
    /// An object name is empty.
    #[error("an object has an empty name")]
    EmptyName,
    /// A start written the household's way in another domain, or with facts in the household.
    #[error("{0}")]
    StartForm(String),
    /// A start fact that does not fit the domain or the objects: the fact and what is wrong.
    #[error("start fact {0}")]
    BadFact(String),
    /// An object's kind is not one of the domain's: which object, and the kinds there are.
    #[error("object {0}")]
    UnknownKind(String),
    /// The objects cannot be grounded in the environment's domain.
    #[error("{0}")]
    Domain(#[from] GroundError),
}

/// A validated environment: its objects, its domain grounded over them, and its start state.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(try_from = "EnvironmentSpec", into = "EnvironmentSpec")]
pub struct Environment {
    objects: Vec<ObjectSpec>,
    start_spec: StartSpec,
    world: GroundWorld,
    start: WorldState,
}

impl PartialEq for Environment {
    /// Environments are equal when they are written the same in the same domain: the rest
    /// follows from that.
    fn eq(&self, other: &Self) -> bool {
        self.objects == other.objects
            && self.start_spec == other.start_spec
            && (Arc::ptr_eq(self.world.shared_domain(), other.world.shared_domain())
                || self.world.domain() == other.world.domain())
    }
}

impl Eq for Environment {}

impl Environment {
    /// Validates a written environment of the household and computes its start state.
    pub fn new(spec: EnvironmentSpec) -> Result<Self, EnvironmentError> {
        Self::in_domain(Domain::household().clone(), spec)
    }

    /// Validates a written environment of `domain` and computes its start state.
    pub fn in_domain(domain: Arc<Domain>, spec: EnvironmentSpec) -> Result<Self, EnvironmentError> {
        let EnvironmentSpec { objects, start: start_spec } = spec;
        if objects.is_empty() {
            return Err(EnvironmentError::Empty);
        }
        if objects.len() > 250 {
            return Err(EnvironmentError::TooManyObjects(objects.len()));
        }
        for (i, object) in objects.iter().enumerate() {
            if object.name.trim().is_empty() {
                return Err(EnvironmentError::EmptyName);
            }
            if objects[..i].iter().any(|o| o.name == object.name) {
                return Err(EnvironmentError::DuplicateName(object.name.clone()));
            }
        }
        if let Some(object) =
            objects.iter().find(|o| domain.kind(&o.mobility).is_none_or(|k| !domain.kinds[k as usize].observed))
        {
            let known: Vec<&str> = domain.kinds.iter().filter(|k| k.observed).map(|k| k.name.as_str()).collect();
            return Err(EnvironmentError::UnknownKind(format!(
                "{}: {:?} is not a kind of domain {} (its kinds: {})",
                object.name,
                object.mobility,
                domain.name,
                known.join(", ")
            )));
        }
        let kinds: Vec<&str> = objects.iter().map(|o| o.mobility.as_str()).collect();
        let world = GroundWorld::new(domain.clone(), &kinds)?;
        let is_household = Arc::ptr_eq(&domain, Domain::household()) || *domain == **Domain::household();
        check_observable(&domain).map_err(EnvironmentError::StartForm)?;
        let facts = if is_household {
            if !start_spec.facts.is_empty() {
                return Err(EnvironmentError::StartForm(
                    "the household's start is written with agent_next_to, holding and beside, not facts".into(),
                ));
            }
            household::facts(&world, &reference::start(&objects, &start_spec)?)?
        } else {
            if start_spec.household() {
                return Err(EnvironmentError::StartForm(format!(
                    "agent_next_to, holding and beside are the household's; in domain {} write the start as facts",
                    domain.name
                )));
            }
            start_facts(&world, &objects, &start_spec.facts)?
        };
        let start = WorldState::new(facts, objects.len(), is_household);
        Ok(Self { objects, start_spec, world, start })
    }

    /// The environment's domain, grounded over its objects.
    pub fn world(&self) -> &GroundWorld {
        &self.world
    }

    /// The start as written.
    pub fn start_spec(&self) -> &StartSpec {
        &self.start_spec
    }

    /// The objects, in the environment's order.
    pub fn objects(&self) -> &[ObjectSpec] {
        &self.objects
    }

    /// The objects' names, in the environment's order.
    pub fn names(&self) -> Vec<&str> {
        self.objects.iter().map(|o| o.name.as_str()).collect()
    }

    /// The index of the object with this name.
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.objects.iter().position(|o| o.name == name)
    }

    /// The state the world starts in.
    pub fn start(&self) -> &WorldState {
        &self.start
    }

    /// The same environment with some objects' features changed (a scenario variation).
    pub fn with_features(&self, changes: &BTreeMap<String, Features>) -> Result<Self, EnvironmentError> {
        let mut objects = self.objects.clone();
        for (name, features) in changes {
            let object = objects
                .iter_mut()
                .find(|o| &o.name == name)
                .ok_or_else(|| EnvironmentError::UnknownObject(name.clone()))?;
            for (attribute, value) in features.iter() {
                object.features.set(attribute, value);
            }
        }
        Self::in_domain(self.world.shared_domain().clone(), EnvironmentSpec { objects, start: self.start_spec.clone() })
    }
}

/// Whether what `domain` says of an object's relation to the agent can be observed: an
/// observation shows NEXT, AWAY and HELD only, so far, and an object in another relation
/// would vanish from what every distance sees. Every world of such a domain is refused; a
/// domain file is checked for it before it is stored.
pub fn check_observable(domain: &Domain) -> Result<(), String> {
    match domain.relation_values.iter().find(|v| !matches!(v.as_str(), "NEXT" | "AWAY" | "HELD")) {
        Some(value) => Err(format!(
            "domain {}: relation value {value} cannot be observed yet (only NEXT, AWAY and HELD)",
            domain.name
        )),
        None => Ok(()),
    }
}

/// The start state of a world of any domain from its facts, written with names.
fn start_facts(
    world: &GroundWorld,
    objects: &[ObjectSpec],
    facts: &[Vec<String>],
) -> Result<FactState, EnvironmentError> {
    let domain = world.domain();
    let mut resolved = Vec::new();
    for fact in facts {
        let bad = |reason: String| EnvironmentError::BadFact(format!("{fact:?}: {reason}"));
        let Some((name, args)) = fact.split_first() else { return Err(bad("a fact needs a predicate".into())) };
        let Some(predicate) = domain.predicates.iter().find(|p| &p.name == name) else {
            return Err(bad(format!("{name} is not a predicate of domain {}", domain.name)));
        };
        if args.len() != predicate.arity {
            return Err(bad(format!("{name} takes {} argument(s)", predicate.arity)));
        }
        let indices = args
            .iter()
            .map(|a| {
                objects
                    .iter()
                    .position(|o| &o.name == a)
                    .or_else(|| world.constant(a))
                    .ok_or_else(|| bad(format!("{a:?} is neither an object nor a constant")))
            })
            .collect::<Result<Vec<_>, _>>()?;
        resolved.push((predicate.name.as_str(), indices));
    }
    Ok(world.state(&resolved)?)
}

impl TryFrom<EnvironmentSpec> for Environment {
    type Error = EnvironmentError;

    fn try_from(spec: EnvironmentSpec) -> Result<Self, Self::Error> {
        Self::new(spec)
    }
}

impl From<Environment> for EnvironmentSpec {
    fn from(env: Environment) -> Self {
        EnvironmentSpec { objects: env.objects, start: env.start_spec }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_object_gives_its_kind_as_kind_or_mobility_and_one_without_is_told_both_names() {
        let read = |json: serde_json::Value| serde_json::from_value::<ObjectSpec>(json).map_err(|e| e.to_string());
        let features = serde_json::json!({"color": "RED"});
        for key in ["kind", "mobility"] {
            let object = read(serde_json::json!({"name": "Cup", "features": features, key: "item"})).expect("read");
            assert_eq!(object.mobility, "item");
            // Written back the household's way, as stored tasks always were.
            assert_eq!(serde_json::to_value(&object).expect("json")["mobility"], "item");
        }
        let error = read(serde_json::json!({"name": "Cup", "features": features})).expect_err("no kind");
        assert!(error.contains("object Cup: it has no kind") && error.contains("mobility"), "{error}");
        let both = serde_json::json!({"name": "Cup", "features": features, "kind": "item", "mobility": "fixed"});
        assert!(read(both).expect_err("two kinds").contains("kind and mobility differ"));
    }

    pub(crate) fn futon_spec() -> EnvironmentSpec {
        let object = |name: &str, color: &str, texture: &str, mobility: &str| ObjectSpec {
            name: name.into(),
            features: Features::new([("color", color), ("texture", texture)]),
            mobility: mobility.into(),
        };
        EnvironmentSpec {
            objects: vec![
                object("Futon1", "WHITE", "COTTON", "carriable"),
                object("Futon2", "BLACK", "LEATHER", "carriable"),
                object("Sofa1", "WHITE", "COTTON", "fixed"),
            ],
            start: StartSpec {
                agent_next_to: Some("Sofa1".into()),
                holding: None,
                beside: [("Futon2".to_string(), "Sofa1".to_string())].into(),
                facts: Vec::new(),
            },
        }
    }

    #[test]
    fn beside_puts_an_object_at_the_other_ones_place() {
        use reference::{Place, Position};
        let spec = futon_spec();
        let start = reference::start(&spec.objects, &spec.start).expect("valid");
        assert_eq!(start.agent, Place(2));
        assert_eq!(start.positions, vec![Position::At(Place(0)), Position::At(Place(2)), Position::At(Place(2))]);
        let env = Environment::new(spec).expect("valid");
        let seen = super::super::Observation::of(&env, env.start());
        let relations: Vec<_> = ["Futon1", "Futon2", "Sofa1"].iter().map(|n| seen.relation(n)).collect();
        use super::super::Relation::{Away, Next};
        assert_eq!(relations, [Some(Away), Some(Next), Some(Next)]);
    }

    #[test]
    fn invalid_starts_are_refused_with_the_name() {
        let mut spec = futon_spec();
        spec.start.holding = Some("Sofa1".into());
        assert_eq!(Environment::new(spec), Err(EnvironmentError::NotCarriable("Sofa1".into())));
        let mut spec = futon_spec();
        spec.start.agent_next_to = Some("Lamp".into());
        assert_eq!(Environment::new(spec), Err(EnvironmentError::UnknownObject("Lamp".into())));
        let mut spec = futon_spec();
        spec.objects[1].name = "Futon1".into();
        assert_eq!(Environment::new(spec), Err(EnvironmentError::DuplicateName("Futon1".into())));
        let mut spec = futon_spec();
        spec.objects[2].mobility = "floor".into();
        let error = Environment::new(spec).expect_err("refused");
        assert_eq!(
            error.to_string(),
            "object Sofa1: \"floor\" is not a kind of domain household (its kinds: fixed, carriable, disposal)"
        );
    }

    #[test]
    fn states_of_another_domain_order_as_they_compare() {
        let kitchen = Arc::new(Domain::parse(include_str!("../../domains/kitchen.json")).expect("valid"));
        let spec = |fact: &str| -> EnvironmentSpec {
            serde_json::from_value(serde_json::json!({
                "objects": [{"name": "Cup", "features": {"color": "RED"}, "kind": "item"},
                            {"name": "Box", "features": {"color": "BROWN"}, "kind": "container"}],
                "start": {"facts": [["at", "Cup", "Box"], [fact, "Cup", "Box"], ["at", "Box", "Box"], ["agent-at", "floor"]]}
            }))
            .expect("an environment")
        };
        // Ordered by facts, not by the household's place form (which cannot tell IN from ON),
        // and stored as facts, which read back as the same state.
        let inside = Environment::in_domain(kitchen.clone(), spec("in")).expect("valid");
        let on = Environment::in_domain(kitchen, spec("on")).expect("valid");
        assert_eq!(inside.start().places(), None);
        assert_ne!(inside.start(), on.start());
        assert_ne!(inside.start().cmp(on.start()), std::cmp::Ordering::Equal);
        assert_eq!(inside.start().cmp(inside.start()), std::cmp::Ordering::Equal);
        let stored = serde_json::to_string(inside.start()).expect("stored");
        assert_eq!(&serde_json::from_str::<WorldState>(&stored).expect("read back"), inside.start());
        assert_ne!(
            &serde_json::from_str::<WorldState>(&serde_json::to_string(on.start()).expect("stored"))
                .expect("read back"),
            inside.start()
        );
        // A household state keeps its long-standing place form.
        let household = Environment::new(futon_spec()).expect("valid");
        let stored = serde_json::to_string(household.start()).expect("stored");
        assert!(stored.contains("positions"), "{stored}");
        assert_eq!(&serde_json::from_str::<WorldState>(&stored).expect("read back"), household.start());
    }

    #[test]
    fn environments_round_trip_through_json() {
        let env = Environment::new(futon_spec()).expect("valid");
        let json = serde_json::to_string(&env).expect("serialise");
        let back: Environment = serde_json::from_str(&json).expect("parse");
        assert_eq!(back, env);
    }
}
