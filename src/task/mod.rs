//! Tasks: a demonstration (a sequence of observed states), the imitator's starting
//! environment, and the environment's reward function (§5.2–5.4).
//!
//! * [`demonstrator`] turns a scripted demonstration (the demonstrator's actions, PUSH
//!   included) into the observed states the imitator gets; the actions themselves are never
//!   shown to the imitator.
//! * [`reward`] scores an executed policy the way the original experiments did: a task score
//!   with partial credit for sub-goals and a penalty for harm, minus the policy's action costs.
//! * [`catalog`] holds the report's task instances as data.
//! * [`best`] finds the best reward any action sequence of an agent can earn on a task.
//!
//! **Invariant:** roles (which object is the trash) live only in reward functions; the
//! demonstration and environment describe objects by name, features and relations.

pub mod best;
pub mod catalog;
pub mod demonstrator;
mod execute;
pub mod reward;
mod spec;

pub use execute::{ExecuteError, Execution};
pub use reward::{RewardSpec, Score, ScoreRule};
pub use spec::{DemonstrationSpec, ObservedObjectSpec, ScriptedDemonstration, TaskSpec};

use std::fmt;

use serde::{Deserialize, Serialize};

use crate::world::{Environment, EnvironmentError, Observation};

/// The catalog set an instance belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TaskSet {
    /// The 27 single-action instances of the correspondence phase (§5.2.1).
    Simple,
    /// The 14 trash-cleaning, toy-collection and futon-match instances (§5.2.2).
    Complex,
    /// New simple instances for evaluation: yellow stone, sofa, obstacle (§5.4.1).
    EvalSimple,
    /// Trash cleaning and toy collection under the held-out features of cases 1–3.
    EvalComplex,
    /// New tasks: two sofas with one futon; two pieces of trash.
    EvalNew,
    /// A task that a user supplied.
    Custom,
}

impl TaskSet {
    /// The set's name as in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            TaskSet::Simple => "simple",
            TaskSet::Complex => "complex",
            TaskSet::EvalSimple => "eval-simple",
            TaskSet::EvalComplex => "eval-complex",
            TaskSet::EvalNew => "eval-new",
            TaskSet::Custom => "custom",
        }
    }
}

impl fmt::Display for TaskSet {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// What kind of task an instance is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TaskKind {
    /// Go to an object.
    Move,
    /// Pick an object up.
    Grab,
    /// Put the held object down.
    Drop,
    /// The demonstrator pushes an object somewhere.
    Push,
    /// Put the trash into the bin (§5.3.1).
    TrashCleaning,
    /// Bring the toy to the toy corner; demonstrated with PUSH (§5.3.2).
    ToyCollection,
    /// Put the futon on the sofa it matches (§5.3.3).
    FutonMatch,
    /// New task: two sofas, one futon that matches one of them.
    TwoSofaFutonMatch,
    /// New task: two pieces of trash.
    DoubleTrashCleaning,
    /// A task that a user supplied.
    Custom,
}

impl TaskKind {
    /// The kind's name as in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            TaskKind::Move => "move",
            TaskKind::Grab => "grab",
            TaskKind::Drop => "drop",
            TaskKind::Push => "push",
            TaskKind::TrashCleaning => "trash-cleaning",
            TaskKind::ToyCollection => "toy-collection",
            TaskKind::FutonMatch => "futon-match",
            TaskKind::TwoSofaFutonMatch => "two-sofa-futon-match",
            TaskKind::DoubleTrashCleaning => "double-trash-cleaning",
            TaskKind::Custom => "custom",
        }
    }
}

impl fmt::Display for TaskKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Why a task is not valid.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TaskError {
    /// The task has an empty id.
    #[error("a task needs a non-empty id")]
    EmptyId,
    /// An environment is invalid.
    #[error("task {task}: {which} environment: {source}")]
    Environment {
        /// The task id.
        task: String,
        /// `demonstrator` or `imitator`.
        which: &'static str,
        /// What is wrong with it.
        source: EnvironmentError,
    },
    /// The demonstration has fewer than two observed states.
    #[error("task {task}: a demonstration needs at least two observed states, this one has {len}")]
    TooShort {
        /// The task id.
        task: String,
        /// How many states it has.
        len: usize,
    },
    /// A demonstration state names an object the imitator's environment lacks.
    #[error("task {task}: observed state {state} refers to {object:?}, which is not an object of the task")]
    UnknownObject {
        /// The task id.
        task: String,
        /// The observed state's index (0-based).
        state: usize,
        /// The unknown name.
        object: String,
    },
    /// A demonstration state holds more than one object.
    #[error("task {task}: observed state {state} holds more than one object")]
    TwoHeld {
        /// The task id.
        task: String,
        /// The observed state's index (0-based).
        state: usize,
    },
    /// A scripted demonstrator action cannot be taken.
    #[error("task {task}: demonstrator action {step} ({action}) {problem}")]
    Script {
        /// The task id.
        task: String,
        /// The action's index (0-based).
        step: usize,
        /// The action as written.
        action: String,
        /// Why it cannot be taken.
        problem: String,
    },
    /// The reward function names an object the imitator's environment lacks.
    #[error("task {task}: the reward refers to {object:?}, which is not an object of the imitator's environment")]
    RewardObject {
        /// The task id.
        task: String,
        /// The unknown name.
        object: String,
    },
}

/// A demonstration: the observed states, in order. The demonstrator's actions are not part
/// of it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Demonstration {
    states: Vec<Observation>,
}

impl Demonstration {
    /// A demonstration from its observed states (validated by [`Task::new`]).
    pub fn new(states: Vec<Observation>) -> Self {
        Self { states }
    }

    /// The observed states.
    pub fn states(&self) -> &[Observation] {
        &self.states
    }

    /// The number of observed states.
    pub fn len(&self) -> usize {
        self.states.len()
    }

    /// Whether there are no observed states (never true for a valid task).
    pub fn is_empty(&self) -> bool {
        self.states.is_empty()
    }

    /// The last observed state: what the task should end like.
    pub fn last(&self) -> Option<&Observation> {
        self.states.last()
    }
}

/// One task instance: demonstration, the imitator's environment, the reward function.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Task {
    /// The instance's id, e.g. `trash-cotton`.
    pub id: String,
    /// The catalog set.
    pub set: TaskSet,
    /// The kind of task.
    pub kind: TaskKind,
    /// For evaluation instances of Tables 5.1 and 5.2: the case (1–3) they test.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub case: Option<u8>,
    /// What the imitator is shown.
    pub demonstration: Demonstration,
    /// Where the imitator starts.
    pub environment: Environment,
    /// How the environment rewards an executed policy.
    pub reward: RewardSpec,
}

/// One line of a catalog listing: what `imitate tasks --json` and `GET /v1/catalog` show.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TaskSummary<'a> {
    /// The task id.
    pub id: &'a str,
    /// The catalog set.
    pub set: TaskSet,
    /// The kind of task.
    pub kind: TaskKind,
    /// For evaluation instances: the case they test.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub case: Option<u8>,
    /// The imitator's objects.
    pub objects: &'a [crate::world::ObjectSpec],
    /// How many observed states the demonstration has.
    pub demonstration_length: usize,
}

impl<'a> From<&'a Task> for TaskSummary<'a> {
    fn from(t: &'a Task) -> Self {
        Self {
            id: &t.id,
            set: t.set,
            kind: t.kind,
            case: t.case,
            objects: t.environment.objects(),
            demonstration_length: t.demonstration.len(),
        }
    }
}

impl Task {
    /// A validated task: the demonstration has at least two states, refers only to objects
    /// of the imitator's environment, and the reward names only objects that exist.
    pub fn new(
        id: String,
        set: TaskSet,
        kind: TaskKind,
        case: Option<u8>,
        demonstration: Demonstration,
        environment: Environment,
        reward: RewardSpec,
    ) -> Result<Self, TaskError> {
        if id.trim().is_empty() {
            return Err(TaskError::EmptyId);
        }
        if demonstration.len() < 2 {
            return Err(TaskError::TooShort { task: id, len: demonstration.len() });
        }
        for (state_idx, state) in demonstration.states().iter().enumerate() {
            for object in state.objects() {
                if environment.index_of(&object.name).is_none() {
                    return Err(TaskError::UnknownObject { task: id, state: state_idx, object: object.name.clone() });
                }
            }
            let held = state.objects().iter().filter(|o| o.relation == crate::world::Relation::Held).count();
            if held > 1 {
                return Err(TaskError::TwoHeld { task: id, state: state_idx });
            }
        }
        for object in reward.objects() {
            if environment.index_of(object).is_none() {
                return Err(TaskError::RewardObject { task: id, object: object.to_owned() });
            }
        }
        Ok(Self { id, set, kind, case, demonstration, environment, reward })
    }

    /// The number of objects in the imitator's environment.
    pub fn n_objects(&self) -> usize {
        self.environment.objects().len()
    }
}
