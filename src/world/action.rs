//! Actions, and the agents that declare which actions they have and what each costs.

use std::collections::BTreeMap;
use std::fmt;

use serde::{Deserialize, Serialize};

use super::environment::Environment;

/// The kinds of action of the household world (§5.1.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ActionKind {
    /// Go to an object.
    Move,
    /// Pick up an object that is next to the agent.
    Grab,
    /// Put down what the gripper holds.
    Drop,
    /// Push an object that is next to the agent to another object, going along with it.
    Push,
}

impl ActionKind {
    /// Every kind, in a fixed order.
    pub const ALL: [ActionKind; 4] = [ActionKind::Move, ActionKind::Grab, ActionKind::Drop, ActionKind::Push];

    /// The kind's name as it appears in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            ActionKind::Move => "move",
            ActionKind::Grab => "grab",
            ActionKind::Drop => "drop",
            ActionKind::Push => "push",
        }
    }
}

impl fmt::Display for ActionKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// One action, with objects named by their index in the environment.
///
/// Its serde form (`{"Move": 0}`, `"Drop"`) is for storage, where the environment is known;
/// users read and write [`NamedAction`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum Action {
    /// `move(target)`.
    Move(usize),
    /// `grab(object)`.
    Grab(usize),
    /// `drop`.
    Drop,
    /// `push(object, target)`.
    Push {
        /// The object pushed.
        object: usize,
        /// Where it is pushed to.
        target: usize,
    },
}

impl Action {
    /// The action's kind.
    pub fn kind(&self) -> ActionKind {
        match self {
            Action::Move(_) => ActionKind::Move,
            Action::Grab(_) => ActionKind::Grab,
            Action::Drop => ActionKind::Drop,
            Action::Push { .. } => ActionKind::Push,
        }
    }

    /// The same action with objects `a` and `b` exchanged.
    pub fn swap_objects(self, a: usize, b: usize) -> Self {
        let swap = |i: usize| {
            if i == a {
                b
            } else if i == b {
                a
            } else {
                i
            }
        };
        match self {
            Action::Move(t) => Action::Move(swap(t)),
            Action::Grab(o) => Action::Grab(swap(o)),
            Action::Drop => Action::Drop,
            Action::Push { object, target } => Action::Push { object: swap(object), target: swap(target) },
        }
    }

    /// The action with object names instead of indices.
    pub fn named(&self, env: &Environment) -> NamedAction {
        let name = |i: usize| env.objects()[i].name.clone();
        match *self {
            Action::Move(t) => NamedAction::Move(name(t)),
            Action::Grab(o) => NamedAction::Grab(name(o)),
            Action::Drop => NamedAction::Drop,
            Action::Push { object, target } => NamedAction::Push(name(object), name(target)),
        }
    }
}

/// An action as written in files and shown to users: objects by name.
///
/// In JSON: `{"move": "ObjA"}`, `{"grab": "ObjA"}`, `"drop"`, `{"push": ["Toy", "ToyCorner"]}`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum NamedAction {
    /// `move(target)`.
    Move(String),
    /// `grab(object)`.
    Grab(String),
    /// `drop`.
    Drop,
    /// `push(object, target)`.
    Push(String, String),
}

impl NamedAction {
    /// The action with names resolved against an environment; `Err` names the unknown object.
    pub fn resolve(&self, env: &Environment) -> Result<Action, String> {
        let index = |name: &String| env.index_of(name).ok_or_else(|| name.clone());
        Ok(match self {
            NamedAction::Move(t) => Action::Move(index(t)?),
            NamedAction::Grab(o) => Action::Grab(index(o)?),
            NamedAction::Drop => Action::Drop,
            NamedAction::Push(o, t) => Action::Push { object: index(o)?, target: index(t)? },
        })
    }
}

impl fmt::Display for NamedAction {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            NamedAction::Move(t) => write!(f, "move({t})"),
            NamedAction::Grab(o) => write!(f, "grab({o})"),
            NamedAction::Drop => f.write_str("drop"),
            NamedAction::Push(o, t) => write!(f, "push({o}, {t})"),
        }
    }
}

/// Why an agent description is not valid.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AgentSpecError {
    /// A cost is negative, NaN or infinite.
    #[error("the cost of {kind} must be a finite number ≥ 0, not {cost}")]
    BadCost {
        /// The action kind.
        kind: ActionKind,
        /// The cost given.
        cost: f64,
    },
    /// The agent has no actions at all.
    #[error("the agent has no actions")]
    NoActions,
}

/// What an agent can do: its action kinds and what each costs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "AgentSpecFile", into = "AgentSpecFile")]
pub struct AgentSpec {
    costs: BTreeMap<ActionKind, f64>,
}

/// The JSON form of [`AgentSpec`]: `{"actions": {"move": 6, "grab": 5, "drop": 5}}`.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AgentSpecFile {
    /// Each action kind the agent has, with its cost.
    pub actions: BTreeMap<ActionKind, f64>,
}

impl AgentSpec {
    /// An agent with these actions and costs; costs must be finite and ≥ 0 (A* needs that).
    pub fn new(costs: BTreeMap<ActionKind, f64>) -> Result<Self, AgentSpecError> {
        if costs.is_empty() {
            return Err(AgentSpecError::NoActions);
        }
        for (&kind, &cost) in &costs {
            if !cost.is_finite() || cost < 0.0 {
                return Err(AgentSpecError::BadCost { kind, cost });
            }
        }
        Ok(Self { costs })
    }

    /// The report's imitator: MOVE 6, GRAB 5, DROP 5, and no PUSH.
    pub fn imitator() -> Self {
        Self { costs: [(ActionKind::Move, 6.0), (ActionKind::Grab, 5.0), (ActionKind::Drop, 5.0)].into() }
    }

    /// The report's demonstrator: the imitator's actions plus PUSH.
    pub fn demonstrator() -> Self {
        let mut agent = Self::imitator();
        agent.costs.insert(ActionKind::Push, 8.0);
        agent
    }

    /// Whether the agent has this kind of action.
    pub fn has(&self, kind: ActionKind) -> bool {
        self.costs.contains_key(&kind)
    }

    /// The cost of one action of this kind, if the agent has it.
    pub fn cost(&self, kind: ActionKind) -> Option<f64> {
        self.costs.get(&kind).copied()
    }

    /// The agent's action kinds, in a fixed order.
    pub fn kinds(&self) -> impl Iterator<Item = ActionKind> + '_ {
        self.costs.keys().copied()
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
        AgentSpecFile { actions: agent.costs }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn negative_and_nan_costs_are_refused() {
        let bad = AgentSpec::new([(ActionKind::Move, -1.0)].into());
        assert!(matches!(bad, Err(AgentSpecError::BadCost { kind: ActionKind::Move, .. })));
        let nan: Result<AgentSpec, _> = serde_json::from_str(r#"{"actions": {"grab": 1e999}}"#);
        assert!(nan.is_err());
        assert_eq!(AgentSpec::new(BTreeMap::new()), Err(AgentSpecError::NoActions));
    }

    #[test]
    fn agents_parse_from_json() {
        let agent: AgentSpec =
            serde_json::from_str(r#"{"actions": {"move": 6, "grab": 5, "drop": 5}}"#).expect("parse");
        assert_eq!(agent, AgentSpec::imitator());
        assert!(!agent.has(ActionKind::Push));
    }

    #[test]
    fn named_actions_use_the_reports_spelling() {
        let push: NamedAction = serde_json::from_str(r#"{"push": ["Toy", "ToyCorner"]}"#).expect("parse");
        assert_eq!(push.to_string(), "push(Toy, ToyCorner)");
        let drop: NamedAction = serde_json::from_str(r#""drop""#).expect("parse");
        assert_eq!(drop, NamedAction::Drop);
    }
}
