//! A domain as written in a domain file (`domains/*.json`): plain serde types, checked by
//! [`Domain::new`](super::Domain::new) into the form the interpreter runs.
//!
//! The format is documented for users in `docs/domains.md`; the field comments here say
//! what each field is for, the documentation says how to write one.

use serde::{Deserialize, Serialize};

/// A whole domain file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DomainFile {
    /// The domain's name, e.g. `household`.
    pub domain: String,
    /// What the domain is, for people.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub description: String,
    /// The kinds an object can be of (the household's `fixed`, `carriable`, `disposal`).
    pub kinds: Vec<KindFile>,
    /// Things every world of the domain has without listing them (the household's open
    /// floor), usually of a kind that is not observed.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub constants: Vec<ConstantFile>,
    /// The facts a state is made of: name and number of arguments.
    pub predicates: Vec<PredicateFile>,
    /// How an observer sees each present object's relation to the agent.
    pub agent_relation: AgentRelationFile,
    /// Every action of the domain, in the order successors are generated.
    pub actions: Vec<ActionFile>,
    /// The names of the actions the imitator may have.
    pub imitator: Vec<String>,
    /// The names of the actions the demonstrator may have.
    pub demonstrator: Vec<String>,
    /// The rules of the hand-coded baseline distance for this domain (what someone who
    /// knows its tasks would write: `crate::distance::HandCodedRules`). Opaque here: the
    /// distance reads it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hand_coded: Option<serde_json::Value>,
}

/// One object kind.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KindFile {
    /// The kind's name, as task files write it in an object's `mobility`.
    pub name: String,
    /// Whether objects of this kind appear in observations (default: yes). A kind that is
    /// not observed is for constants such as the floor.
    #[serde(default = "yes", skip_serializing_if = "is_yes")]
    pub observed: bool,
}

fn yes() -> bool {
    true
}

fn is_yes(b: &bool) -> bool {
    *b
}

/// One constant.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConstantFile {
    /// Its name, usable as an argument in conditions and effects.
    pub name: String,
    /// Its kind.
    pub kind: String,
}

/// One predicate.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PredicateFile {
    /// Its name.
    pub name: String,
    /// How many arguments its facts have (0, 1 or 2).
    pub arity: usize,
    /// What a fact of it means, for people.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub doc: String,
    /// Whether an observer sees its facts between observed objects (a cup IN a cupboard);
    /// default: no, a fact of the world's mechanics (the household's spots). Observed facts
    /// are part of what a distance may see; the household observes none.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub observed: bool,
}

/// The relation of each present, observed object to the agent: a closed set of values, and
/// rules that say which value a state gives an object.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AgentRelationFile {
    /// The values, e.g. `NEXT`, `AWAY`, `HELD`.
    pub values: Vec<String>,
    /// Tried in order for each object (bound to `?object`); the first whose conditions hold
    /// gives the value. The last rule has no condition, so every object gets a value.
    pub rules: Vec<RuleFile>,
}

/// One rule of the agent relation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RuleFile {
    /// The value the rule gives.
    pub value: String,
    /// The conditions, on `?object` and on variables they bind.
    #[serde(default)]
    pub when: Vec<ConditionFile>,
}

/// One action schema.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActionFile {
    /// The action's name (`move`).
    pub name: String,
    /// Its arguments as users see them (`move(Trash)`): objects of the listed kinds.
    #[serde(default)]
    pub parameters: Vec<ParameterFile>,
    /// The cost of one action of this schema, unless an agent file says otherwise.
    pub cost: f64,
    /// What must hold for the action to apply. A fact condition may bind a variable that is
    /// not a parameter (where the object stands, say); each way of binding them is one
    /// grounding of the action, as in PDDL.
    #[serde(default)]
    pub require: Vec<ConditionFile>,
    /// What the action changes, every effect read in the state before the action.
    pub effects: Vec<EffectFile>,
}

/// One parameter of an action.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParameterFile {
    /// Its variable, `?` and a name.
    pub name: String,
    /// The kinds of object it accepts; empty: every observed kind.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub kinds: Vec<String>,
}

/// A condition. Arguments are variables (`?x`) or constants of the domain.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum ConditionFile {
    /// `{"fact": ["at", "?o", "?p"]}`: the fact holds; unbound variables are bound.
    Fact(Vec<String>),
    /// `{"relation": ["?o", "NEXT"]}`: the object's relation to the agent has this value.
    Relation([String; 2]),
    /// `{"kind": ["?d", "disposal"]}`: the thing is of this kind; an unbound variable is bound.
    Kind([String; 2]),
    /// `{"distinct": ["?a", "?b"]}`: two bound variables stand for different things.
    Distinct([String; 2]),
    /// `{"not": …}`: the inner condition cannot be made to hold (variables it would bind
    /// stay inside it).
    Not(Box<ConditionFile>),
}

/// An effect.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum EffectFile {
    /// `{"add": ["held", "?o"]}`: the fact holds after the action.
    Add(Vec<String>),
    /// `{"delete": ["at", "?o", "?p"]}`: the fact no longer holds.
    Delete(Vec<String>),
    /// `{"remove": "?o"}`: the object leaves the world (disposed of): it is no longer seen,
    /// a parameter or bound by a kind condition. No fact is deleted with it: delete what
    /// ends with it in the same effects; a fact that names it as a place stays true.
    Remove(String),
    /// A conditional effect.
    When(WhenFile),
}

/// `{"when": {"if": […], "then": […], "else": […]}}`: `then` if the conditions can be made to
/// hold in the state before the action, `else` otherwise.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WhenFile {
    /// The conditions; variables they bind are not visible to the effects.
    #[serde(rename = "if")]
    pub conditions: Vec<ConditionFile>,
    /// Effects when they hold.
    #[serde(default)]
    pub then: Vec<EffectFile>,
    /// Effects when they do not.
    #[serde(default, rename = "else")]
    pub otherwise: Vec<EffectFile>,
}
