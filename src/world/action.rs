//! Actions, and the agents that declare which actions they have and what each costs.
//!
//! An action is one of its domain's action schemas with the objects its parameters stand
//! for: nothing here knows which schemas a domain has. The household's (`move`, `grab`,
//! `drop`, `push`) come from `domains/household.json`; until a task names its own domain,
//! names are resolved against the household (see [`crate::world::household`]).

use std::collections::BTreeMap;
use std::fmt;

use serde::de::{self, Deserializer, MapAccess, Visitor};
use serde::ser::{SerializeMap, Serializer};
use serde::{Deserialize, Serialize};

use crate::domain::{ActionId, Domain};

use super::environment::Environment;

pub use crate::domain::MAX_PARAMETERS;

/// One action: a schema of the environment's domain and its objects, by index in the
/// environment.
///
/// Ordered by schema (the domain file's order), then by objects. A household action is
/// stored in its long-standing form (`{"Move": 0}`, `"Drop"`, `{"Push": {"object": 0,
/// "target": 1}}`), which names the schema by the household's names; an action of another
/// domain as `{"schema": 2, "objects": [0, 3]}`, the schema by its index in the domain file
/// (a stored domain never changes). Users read and write [`NamedAction`].
#[derive(Debug, Clone, Copy)]
pub struct Action {
    schema: u16,
    len: u8,
    args: [u16; MAX_PARAMETERS],
    /// Whether the action is of a domain other than the household, which decides its stored
    /// form only: within one environment every action has the same.
    foreign: bool,
}

impl Action {
    fn key(&self) -> (u16, &[u16]) {
        (self.schema, &self.args[..self.len as usize])
    }
}

impl PartialEq for Action {
    fn eq(&self, other: &Self) -> bool {
        self.key() == other.key()
    }
}

impl Eq for Action {}

impl PartialOrd for Action {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Action {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.key().cmp(&other.key())
    }
}

impl std::hash::Hash for Action {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        self.key().hash(state);
    }
}

impl Action {
    /// The action of schema `schema` on `objects`; `None` past [`MAX_PARAMETERS`] objects
    /// or an index too large to keep.
    pub fn new(schema: ActionId, objects: &[usize]) -> Option<Self> {
        if objects.len() > MAX_PARAMETERS {
            return None;
        }
        let mut args = [0u16; MAX_PARAMETERS];
        for (slot, &object) in args.iter_mut().zip(objects) {
            *slot = u16::try_from(object).ok()?;
        }
        Some(Self { schema: u16::try_from(schema).ok()?, len: objects.len() as u8, args, foreign: false })
    }

    /// The same action marked as one of a domain other than the household (`foreign`) or
    /// not, which decides how it is stored.
    pub fn of_household(self, household: bool) -> Self {
        Self { foreign: !household, ..self }
    }

    /// The schema, by its index in the domain.
    pub fn schema(&self) -> ActionId {
        self.schema as ActionId
    }

    /// The objects its parameters stand for, by index in the environment.
    pub fn objects(&self) -> impl Iterator<Item = usize> + '_ {
        self.args[..self.len as usize].iter().map(|&a| a as usize)
    }

    /// The same action with objects `a` and `b` exchanged.
    pub fn swap_objects(self, a: usize, b: usize) -> Self {
        let mut swapped = self;
        for arg in &mut swapped.args[..self.len as usize] {
            let i = *arg as usize;
            if i == a {
                *arg = b as u16;
            } else if i == b {
                *arg = a as u16;
            }
        }
        swapped
    }

    /// The action's schema name in `domain`.
    pub fn name<'d>(&self, domain: &'d Domain) -> &'d str {
        domain.actions.get(self.schema()).map_or("?", |a| a.name.as_str())
    }

    /// The action with object names instead of indices.
    pub fn named(&self, env: &Environment) -> NamedAction {
        let objects = env.objects();
        NamedAction {
            name: self.name(env.world().domain()).to_owned(),
            objects: self
                .objects()
                .map(|i| objects.get(i).map_or_else(|| "?".to_owned(), |o| o.name.clone()))
                .collect(),
        }
    }
}

impl Serialize for Action {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let domain = Domain::household();
        let objects: Vec<usize> = self.objects().collect();
        if self.foreign {
            let mut map = serializer.serialize_map(Some(2))?;
            map.serialize_entry("schema", &self.schema)?;
            map.serialize_entry("objects", &objects)?;
            return map.end();
        }
        match (self.name(domain), objects.as_slice()) {
            ("move", [t]) => serializer.serialize_newtype_variant("Action", 0, "Move", t),
            ("grab", [o]) => serializer.serialize_newtype_variant("Action", 1, "Grab", o),
            ("drop", []) => serializer.serialize_unit_variant("Action", 2, "Drop"),
            ("push", [object, target]) => {
                let mut map = serializer.serialize_map(Some(1))?;
                map.serialize_entry("Push", &StoredPush { object: *object, target: *target })?;
                map.end()
            }
            (name, _) => {
                let mut map = serializer.serialize_map(Some(1))?;
                map.serialize_entry(name, &objects)?;
                map.end()
            }
        }
    }
}

#[derive(Serialize, Deserialize)]
struct StoredPush {
    object: usize,
    target: usize,
}

impl<'de> Deserialize<'de> for Action {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct StoredAction;

        impl<'de> Visitor<'de> for StoredAction {
            type Value = Action;

            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(
                    r#"an action: "Drop", {"Move": 0}, {"Push": {"object": 0, "target": 1}} or {"name": [objects]}"#,
                )
            }

            fn visit_str<E: de::Error>(self, name: &str) -> Result<Action, E> {
                let name = if name == "Drop" { "drop" } else { name };
                stored(name, &[]).map_err(E::custom)
            }

            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Action, A::Error> {
                let Some(name) = map.next_key::<String>()? else {
                    return Err(de::Error::custom("an action needs its name"));
                };
                if name == "schema" || name == "objects" {
                    return foreign(&name, map);
                }
                let objects: Vec<usize> = match name.as_str() {
                    "Move" | "Grab" => vec![map.next_value::<usize>()?],
                    "Push" => {
                        let push: StoredPush = map.next_value()?;
                        vec![push.object, push.target]
                    }
                    _ => map.next_value()?,
                };
                if map.next_key::<String>()?.is_some() {
                    return Err(de::Error::custom("an action is one name"));
                }
                stored(&name.to_lowercase(), &objects).map_err(de::Error::custom)
            }
        }

        deserializer.deserialize_any(StoredAction)
    }
}

/// The rest of a stored action of another domain, after its first key (`schema` or
/// `objects`: whatever re-wrote the document may have sorted its keys).
fn foreign<'de, A: MapAccess<'de>>(first: &str, mut map: A) -> Result<Action, A::Error> {
    let (mut schema, mut objects): (Option<usize>, Option<Vec<usize>>) = (None, None);
    let mut key = Some(first.to_owned());
    while let Some(k) = key {
        match k.as_str() {
            "schema" if schema.is_none() => schema = Some(map.next_value()?),
            "objects" if objects.is_none() => objects = Some(map.next_value()?),
            _ => return Err(de::Error::custom("a stored action has a schema and objects, once each")),
        }
        key = map.next_key::<String>()?;
    }
    let (Some(schema), Some(objects)) = (schema, objects) else {
        return Err(de::Error::custom("a stored action has a schema and objects"));
    };
    Action::new(schema, &objects)
        .map(|action| action.of_household(false))
        .ok_or_else(|| de::Error::custom("a stored action has too many objects or an index too large"))
}

/// A stored action of the household domain.
fn stored(name: &str, objects: &[usize]) -> Result<Action, String> {
    let domain = Domain::household();
    let schema = domain.action(name).ok_or_else(|| format!("{name} is not an action of domain {}", domain.name))?;
    let arity = domain.actions[schema].parameters.len();
    if objects.len() != arity {
        return Err(format!("{name} takes {arity} object(s), not {}", objects.len()));
    }
    Action::new(schema, objects).ok_or_else(|| format!("{name}: an object index out of range"))
}

/// An action as written in files and shown to users: its name and objects by name.
///
/// In JSON: `"drop"` without objects, `{"move": "ObjA"}` with one, `{"push": ["Toy",
/// "ToyCorner"]}` with more.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NamedAction {
    /// The action's name in its domain.
    pub name: String,
    /// The objects, by name on their side.
    pub objects: Vec<String>,
}

impl NamedAction {
    /// An action by name, with its objects.
    pub fn new(name: impl Into<String>, objects: impl IntoIterator<Item = impl Into<String>>) -> Self {
        Self { name: name.into(), objects: objects.into_iter().map(Into::into).collect() }
    }

    /// The action with names resolved against an environment; `Err` says what does not
    /// resolve (an unknown action, the wrong number of objects, an unknown object).
    pub fn resolve(&self, env: &Environment) -> Result<Action, String> {
        let domain = env.world().domain();
        let schema = domain.action(&self.name).ok_or_else(|| format!("is not an action of domain {}", domain.name))?;
        let arity = domain.actions[schema].parameters.len();
        if self.objects.len() != arity {
            return Err(format!("takes {arity} object(s), not {}", self.objects.len()));
        }
        let objects = self
            .objects
            .iter()
            .map(|name| {
                env.index_of(name).ok_or_else(|| format!("refers to {name:?}, which is not in the environment"))
            })
            .collect::<Result<Vec<_>, _>>()?;
        Action::new(schema, &objects)
            .map(|action| action.of_household(env.start().is_household()))
            .ok_or_else(|| "has too many objects".to_owned())
    }
}

impl fmt::Display for NamedAction {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.name)?;
        if !self.objects.is_empty() {
            write!(f, "({})", self.objects.join(", "))?;
        }
        Ok(())
    }
}

impl Serialize for NamedAction {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        match self.objects.as_slice() {
            [] => serializer.serialize_str(&self.name),
            [one] => {
                let mut map = serializer.serialize_map(Some(1))?;
                map.serialize_entry(&self.name, one)?;
                map.end()
            }
            many => {
                let mut map = serializer.serialize_map(Some(1))?;
                map.serialize_entry(&self.name, many)?;
                map.end()
            }
        }
    }
}

/// The objects of a written action: one name, or a list.
#[derive(Deserialize)]
#[serde(untagged)]
enum WrittenObjects {
    One(String),
    Many(Vec<String>),
}

impl<'de> Deserialize<'de> for NamedAction {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct Written;

        impl<'de> Visitor<'de> for Written {
            type Value = NamedAction;

            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(r#"an action: "drop", {"move": "ObjA"} or {"push": ["Toy", "ToyCorner"]}"#)
            }

            fn visit_str<E: de::Error>(self, name: &str) -> Result<NamedAction, E> {
                Ok(NamedAction { name: name.to_owned(), objects: Vec::new() })
            }

            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<NamedAction, A::Error> {
                let Some(name) = map.next_key::<String>()? else {
                    return Err(de::Error::custom("an action needs its name"));
                };
                let objects = match map.next_value::<WrittenObjects>()? {
                    WrittenObjects::One(object) => vec![object],
                    WrittenObjects::Many(objects) => objects,
                };
                if map.next_key::<String>()?.is_some() {
                    return Err(de::Error::custom("an action is one name with its objects"));
                }
                Ok(NamedAction { name, objects })
            }
        }

        deserializer.deserialize_any(Written)
    }
}

/// Why an agent description is not valid.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AgentSpecError {
    /// A cost is negative, NaN or infinite.
    #[error("the cost of {action} must be a finite number ≥ 0, not {cost}")]
    BadCost {
        /// The action.
        action: String,
        /// The cost given.
        cost: f64,
    },
    /// The agent has no actions at all.
    #[error("the agent has no actions")]
    NoActions,
    /// An action the domain does not have.
    #[error("{action} is not an action of domain {domain} (its actions: {known})")]
    UnknownAction {
        /// The action named.
        action: String,
        /// The domain.
        domain: String,
        /// The domain's actions, comma-separated.
        known: String,
    },
}

/// What an agent can do: its actions and what each costs, in its domain's order.
#[derive(Debug, Clone, PartialEq)]
pub struct AgentSpec {
    costs: Vec<(String, f64)>,
}

/// The JSON form of [`AgentSpec`]: `{"actions": {"move": 6, "grab": 5, "drop": 5}}`.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AgentSpecFile {
    /// Each action the agent has, with its cost.
    pub actions: BTreeMap<String, f64>,
}

impl AgentSpec {
    /// An agent with these actions of the household domain and costs; costs must be
    /// finite and ≥ 0 (A* needs that).
    pub fn new<N: Into<String>>(costs: impl IntoIterator<Item = (N, f64)>) -> Result<Self, AgentSpecError> {
        Self::in_domain(Domain::household(), costs)
    }

    /// An agent with these actions of `domain`.
    pub fn in_domain<N: Into<String>>(
        domain: &Domain,
        costs: impl IntoIterator<Item = (N, f64)>,
    ) -> Result<Self, AgentSpecError> {
        let mut out: Vec<(usize, String, f64)> = Vec::new();
        for (name, cost) in costs {
            let name = name.into();
            let Some(id) = domain.action(&name) else {
                let known: Vec<&str> = domain.actions.iter().map(|a| a.name.as_str()).collect();
                return Err(AgentSpecError::UnknownAction {
                    action: name,
                    domain: domain.name.clone(),
                    known: known.join(", "),
                });
            };
            if !cost.is_finite() || cost < 0.0 {
                return Err(AgentSpecError::BadCost { action: name, cost });
            }
            out.retain(|(i, _, _)| *i != id);
            out.push((id, name, cost));
        }
        if out.is_empty() {
            return Err(AgentSpecError::NoActions);
        }
        out.sort_by_key(|(id, _, _)| *id);
        Ok(Self { costs: out.into_iter().map(|(_, name, cost)| (name, cost)).collect() })
    }

    /// The side's actions of `domain` at the domain's costs.
    fn side(domain: &Domain, ids: &[ActionId]) -> Self {
        Self { costs: ids.iter().map(|&id| (domain.actions[id].name.clone(), domain.actions[id].cost)).collect() }
    }

    /// `domain`'s imitator: its imitator actions at the domain's costs.
    pub fn imitator_in(domain: &Domain) -> Self {
        Self::side(domain, &domain.imitator)
    }

    /// `domain`'s demonstrator: its demonstrator actions at the domain's costs.
    pub fn demonstrator_in(domain: &Domain) -> Self {
        Self::side(domain, &domain.demonstrator)
    }

    /// The report's imitator: the household's imitator actions (MOVE 6, GRAB 5, DROP 5).
    pub fn imitator() -> Self {
        let domain = Domain::household();
        Self::side(domain, &domain.imitator)
    }

    /// The report's demonstrator: the imitator's actions plus PUSH 8.
    pub fn demonstrator() -> Self {
        let domain = Domain::household();
        Self::side(domain, &domain.demonstrator)
    }

    /// Whether the agent has the action of this name.
    pub fn has(&self, action: &str) -> bool {
        self.costs.iter().any(|(n, _)| n == action)
    }

    /// The cost of one action of this name, if the agent has it.
    pub fn cost(&self, action: &str) -> Option<f64> {
        self.costs.iter().find(|(n, _)| n == action).map(|(_, c)| *c)
    }

    /// The agent's actions with their costs, in the domain's order.
    pub fn actions(&self) -> impl Iterator<Item = (&str, f64)> + '_ {
        self.costs.iter().map(|(n, c)| (n.as_str(), *c))
    }
}

impl Serialize for AgentSpec {
    /// `{"actions": {…}}` with the actions in the domain's order.
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        struct Costs<'a>(&'a [(String, f64)]);
        impl Serialize for Costs<'_> {
            fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
                let mut map = serializer.serialize_map(Some(self.0.len()))?;
                for (name, cost) in self.0 {
                    map.serialize_entry(name, cost)?;
                }
                map.end()
            }
        }
        let mut map = serializer.serialize_map(Some(1))?;
        map.serialize_entry("actions", &Costs(&self.costs))?;
        map.end()
    }
}

impl<'de> Deserialize<'de> for AgentSpec {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let file = AgentSpecFile::deserialize(deserializer)?;
        Self::try_from(file).map_err(de::Error::custom)
    }
}

impl TryFrom<AgentSpecFile> for AgentSpec {
    type Error = AgentSpecError;

    fn try_from(file: AgentSpecFile) -> Result<Self, Self::Error> {
        Self::new(file.actions)
    }
}

impl From<AgentSpec> for AgentSpecFile {
    fn from(agent: AgentSpec) -> Self {
        AgentSpecFile { actions: agent.costs.into_iter().collect() }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn negative_and_nan_costs_and_unknown_actions_are_refused() {
        let bad = AgentSpec::new([("move", -1.0)]);
        assert!(matches!(bad, Err(AgentSpecError::BadCost { ref action, .. }) if action == "move"));
        let nan: Result<AgentSpec, _> = serde_json::from_str(r#"{"actions": {"grab": 1e999}}"#);
        assert!(nan.is_err());
        assert_eq!(AgentSpec::new(Vec::<(String, f64)>::new()), Err(AgentSpecError::NoActions));
        let fly: Result<AgentSpec, _> = serde_json::from_str(r#"{"actions": {"fly": 1}}"#);
        let message = fly.expect_err("refused").to_string();
        assert!(message.contains("fly is not an action of domain household"), "{message}");
    }

    #[test]
    fn agents_parse_from_json_and_keep_the_domains_order() {
        let agent: AgentSpec =
            serde_json::from_str(r#"{"actions": {"drop": 5, "grab": 5, "move": 6}}"#).expect("parse");
        assert_eq!(agent, AgentSpec::imitator());
        assert!(!agent.has("push"));
        assert_eq!(serde_json::to_string(&agent).expect("json"), r#"{"actions":{"move":6.0,"grab":5.0,"drop":5.0}}"#);
        let demonstrator = AgentSpec::demonstrator();
        let names: Vec<&str> = demonstrator.actions().map(|(n, _)| n).collect();
        assert_eq!(names, ["move", "grab", "drop", "push"]);
    }

    #[test]
    fn named_actions_use_the_reports_spelling() {
        let push: NamedAction = serde_json::from_str(r#"{"push": ["Toy", "ToyCorner"]}"#).expect("parse");
        assert_eq!(push.to_string(), "push(Toy, ToyCorner)");
        let drop: NamedAction = serde_json::from_str(r#""drop""#).expect("parse");
        assert_eq!(drop, NamedAction::new("drop", Vec::<String>::new()));
        let grab: NamedAction = serde_json::from_str(r#"{"grab": "Toy"}"#).expect("parse");
        assert_eq!(serde_json::to_string(&grab).expect("json"), r#"{"grab":"Toy"}"#);
        assert_eq!(serde_json::to_string(&push).expect("json"), r#"{"push":["Toy","ToyCorner"]}"#);
    }

    #[test]
    fn stored_actions_keep_their_long_standing_form() {
        for (json, objects) in [
            (r#"{"Move":2}"#, vec![2]),
            (r#"{"Grab":0}"#, vec![0]),
            (r#""Drop""#, vec![]),
            (r#"{"Push":{"object":0,"target":1}}"#, vec![0, 1]),
        ] {
            let action: Action = serde_json::from_str(json).expect("a stored action");
            assert_eq!(action.objects().collect::<Vec<_>>(), objects);
            assert_eq!(serde_json::to_string(&action).expect("json"), json);
        }
        assert!(serde_json::from_str::<Action>(r#"{"Fly":1}"#).is_err());
        assert!(serde_json::from_str::<Action>(r#"{"Move":{"object":1}}"#).is_err());
    }
}
