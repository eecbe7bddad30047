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
//! **Invariant:** roles (which object is the trash) live only in reward functions. The
//! demonstration and the imitator's environment each name their own objects; which
//! imitator object plays which demonstrated part is known to the reward function alone
//! ([`RewardSpec::correspondence`]), never to the planner or the learner.

pub mod best;
pub mod catalog;
pub mod demonstrator;
mod execute;
pub mod reward;
mod spec;

pub use execute::{ExecuteError, Execution};
pub use reward::{PartsError, RewardSpec, Score, ScoreRule, Scorer};
pub use spec::{DemonstrationSpec, ObservedObjectSpec, ObservedStateSpec, ScriptedDemonstration, TaskSpec};

use std::collections::BTreeMap;
use std::fmt;
use std::sync::Arc;

use rand::seq::SliceRandom;
use rand::{Rng, RngExt};
use serde::{Deserialize, Serialize};

use crate::world::{Environment, EnvironmentError, EnvironmentSpec, Features, Observation, Scene, StartSpec};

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
    /// Scenarios of ours that only features decide (misleading names, distractors, values
    /// outside the vocabulary).
    EvalDecided,
    /// Scenarios of ours that ask whether what identifies a part in one family carries to
    /// other demonstrations of it: a look-alike beside the trash, a single action in another
    /// context with a value never seen, look-alikes on one attribute, and a part known only
    /// by its relation to another object of its side. Evaluation only: no training uses them.
    EvalGeneralise,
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
            TaskSet::EvalDecided => "eval-decided",
            TaskSet::EvalGeneralise => "eval-generalise",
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
    /// An observed demonstration in a domain whose observers see relations between objects:
    /// its states give only each object's relation to the agent, so no imitator state with
    /// a link between parts could ever match one.
    #[error(
        "task {task}: domain {domain} shows relations between objects ({links}), and no state of the observed demonstration gives one: write each state as {{\"relations\": {{…}}, \"links\": [[\"in\", \"Mug\", \"Cupboard\"], …]}} with the links that hold in it, or the demonstration as a script of the domain's demonstrator actions"
    )]
    ObservedWithoutLinks {
        /// The task id.
        task: String,
        /// The domain.
        domain: String,
        /// Its observed relations between objects, comma-separated.
        links: String,
    },
    /// An observed state gives a link the domain does not show, or between objects the
    /// state does not have.
    #[error("task {task}: observed state {state}: link {link}: {problem}")]
    BadLink {
        /// The task id.
        task: String,
        /// The state's index.
        state: usize,
        /// The link as written.
        link: String,
        /// What is wrong with it.
        problem: String,
    },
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
    /// A demonstration state names an object the demonstration does not list.
    #[error("task {task}: observed state {state} refers to {object:?}, which is not an object of the demonstration")]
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
    /// The demonstration shows more objects than the imitator's world has, so some
    /// demonstrated object could play no part there.
    #[error(
        "task {task}: the demonstration has {demonstrated} objects but the imitator's environment only {imitator}; every demonstrated object needs an imitator object that plays its part"
    )]
    TooManyDemonstrated {
        /// The task id.
        task: String,
        /// Objects in the demonstration.
        demonstrated: usize,
        /// Objects in the imitator's environment.
        imitator: usize,
    },
    /// Two consecutive observed states are equal: the demonstration shows a step that changed
    /// nothing observable. Accepted, such a task is never finished: planning refuses every
    /// episode of it (as an agent that lacks actions, which is not the reason), so it is
    /// refused here, where the reason can be told.
    #[error(
        "task {task}: observed states {first} and {second} of the demonstration are the same; consecutive observed states must differ (a step that changes nothing cannot be imitated): remove the repeated state, or the demonstrator action that changes nothing"
    )]
    RepeatedState {
        /// The task id.
        task: String,
        /// The first of the two states (0-based).
        first: usize,
        /// The state that repeats it.
        second: usize,
    },
    /// An object has no feature at all: nothing could tell it from another.
    #[error(
        "task {task}: {which} object {object:?} has no features; objects are matched by their features (e.g. {{\"color\": \"GREEN\"}})"
    )]
    NoFeatures {
        /// The task id.
        task: String,
        /// `demonstration` or `imitator`.
        which: &'static str,
        /// The object's name.
        object: String,
    },
    /// The reward function cannot tell which imitator object plays a demonstrated part.
    #[error("task {task}: {source}")]
    Parts {
        /// The task id.
        task: String,
        /// Why.
        source: PartsError,
    },
}

/// A demonstration: the observed states, in order. The demonstrator's actions are not part
/// of it.
///
/// The states are shared, never changed once built: a task is cloned wherever it is kept (a
/// learner's learned policies, and again in the set an improvement may go back to; each run's
/// catalog and scenarios), and its demonstration was the larger part of those copies.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(from = "Vec<Observation>", into = "Vec<Observation>")]
pub struct Demonstration {
    states: Arc<[Observation]>,
}

impl From<Vec<Observation>> for Demonstration {
    fn from(states: Vec<Observation>) -> Self {
        Self::new(states)
    }
}

impl From<Demonstration> for Vec<Observation> {
    fn from(demonstration: Demonstration) -> Self {
        demonstration.states.to_vec()
    }
}

impl Demonstration {
    /// A demonstration from its observed states (validated by [`Task::new`]).
    pub fn new(states: Vec<Observation>) -> Self {
        Self { states: states.into() }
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

    /// The observed states as a distance function sees them.
    pub fn scenes(&self) -> Vec<Scene> {
        let Some(first) = self.states.first() else { return Vec::new() };
        // An object may show first in a later state: the side's objects are all it shows.
        let objects = self.objects().len();
        self.states.iter().map(|s| s.scene(first).with_side_len(objects)).collect()
    }

    /// Every object the demonstration shows, by its name there, with its features (as first
    /// seen), in name order.
    pub fn objects(&self) -> BTreeMap<&str, &Features> {
        let mut objects = BTreeMap::new();
        for state in self.states.iter() {
            for object in state.objects() {
                objects.entry(object.name.as_str()).or_insert(&object.features);
            }
        }
        objects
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

/// A task as stored, before its environment is built in its domain.
#[derive(Deserialize)]
struct StoredTask {
    id: String,
    set: TaskSet,
    kind: TaskKind,
    #[serde(default)]
    case: Option<u8>,
    demonstration: Demonstration,
    environment: EnvironmentSpec,
    reward: RewardSpec,
}

impl Task {
    /// A task read back from its JSON form (what serialising a [`Task`] writes) in `domain`:
    /// the form does not name its domain, and reading it with serde alone builds the
    /// environment in the household. As with serde, only the environment is built again:
    /// the task was validated when it was stored.
    pub fn from_json_in(json: &str, domain: &std::sync::Arc<crate::domain::Domain>) -> Result<Task, String> {
        let StoredTask { id, set, kind, case, demonstration, environment, reward } =
            serde_json::from_str(json).map_err(|e| e.to_string())?;
        let environment = Environment::in_domain(domain.clone(), environment).map_err(|e| e.to_string())?;
        Ok(Task { id, set, kind, case, demonstration, environment, reward })
    }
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
    /// A validated task: the demonstration has at least two states, no two consecutive ones
    /// equal, holds at most one object at a time and shows no more objects than the imitator's world has; every object has
    /// features; the reward names only the imitator's objects and knows which of them plays
    /// each demonstrated part (explicitly, or by equal names).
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
            let held = state.objects().iter().filter(|o| o.relation == crate::world::Relation::Held).count();
            if held > 1 {
                return Err(TaskError::TwoHeld { task: id, state: state_idx });
            }
        }
        if let Some(first) = demonstration.states().windows(2).position(|pair| pair[0] == pair[1]) {
            return Err(TaskError::RepeatedState { task: id, first, second: first + 1 });
        }
        let demonstrated = demonstration.objects();
        if demonstrated.len() > environment.objects().len() {
            return Err(TaskError::TooManyDemonstrated {
                task: id,
                demonstrated: demonstrated.len(),
                imitator: environment.objects().len(),
            });
        }
        let featureless = demonstrated
            .iter()
            .find(|(_, f)| f.is_empty())
            .map(|(name, _)| ("demonstration", (*name).to_owned()))
            .or_else(|| {
                environment.objects().iter().find(|o| o.features.is_empty()).map(|o| ("imitator", o.name.clone()))
            });
        if let Some((which, object)) = featureless {
            return Err(TaskError::NoFeatures { task: id, which, object });
        }
        for object in reward.objects() {
            if environment.index_of(object).is_none() {
                return Err(TaskError::RewardObject { task: id, object: object.to_owned() });
            }
        }
        let names: Vec<&str> = demonstrated.keys().copied().collect();
        if let Err(source) = reward.parts(&names, &environment.names()) {
            return Err(TaskError::Parts { task: id, source });
        }
        Ok(Self { id, set, kind, case, demonstration, environment, reward })
    }

    /// What the imitator sees of its start.
    pub fn start_observation(&self) -> Observation {
        Observation::of(&self.environment, self.environment.start())
    }

    /// An internal state as a distance function sees it. (Callers that turn many states
    /// into scenes keep [`Task::start_observation`] and call [`Observation::scene`].)
    pub fn internal_scene(&self, state: &crate::world::WorldState) -> Scene {
        Observation::of(&self.environment, state).scene(&self.start_observation())
    }

    /// The reward function bound to this task: what scores an executed policy.
    pub fn scorer(&self) -> Scorer<'_> {
        let demonstrated: Vec<&str> = self.demonstration.objects().keys().copied().collect();
        let imitator = self.environment.names();
        // `Task::new` checked the parts; a stored task that predates a check scores with the
        // parts it has.
        let parts = self.reward.parts(&demonstrated, &imitator).unwrap_or_else(|e| {
            tracing::warn!(task = %self.id, error = %e, "scoring with the objects of equal names only");
            reward::equal_name_parts(&demonstrated, &imitator)
        });
        Scorer::new(&self.reward, self.demonstration.states(), parts, &imitator)
    }

    /// The same task with the imitator's objects under fresh names and in a shuffled order,
    /// both drawn from `rng`: only features and relations can then tell what plays what.
    /// The reward function follows the renaming (it is the environment's, which knows).
    pub fn with_fresh_names(&self, rng: &mut impl Rng) -> Result<Task, TaskError> {
        let spec = EnvironmentSpec::from(self.environment.clone());
        let mut rename: BTreeMap<String, String> = BTreeMap::new();
        for object in &spec.objects {
            let fresh = loop {
                let candidate = fresh_name(rng);
                if !rename.values().any(|v| *v == candidate) {
                    break candidate;
                }
            };
            rename.insert(object.name.clone(), fresh);
        }
        let name = |n: &String| rename.get(n).cloned().unwrap_or_else(|| n.clone());
        let mut objects = spec.objects.clone();
        for object in &mut objects {
            object.name = name(&object.name);
        }
        objects.shuffle(rng);
        let start = StartSpec {
            agent_next_to: spec.start.agent_next_to.as_ref().map(name),
            holding: spec.start.holding.as_ref().map(name),
            beside: spec.start.beside.iter().map(|(a, b)| (name(a), name(b))).collect(),
            facts: spec
                .start
                .facts
                .iter()
                .map(|f| f.iter().enumerate().map(|(i, a)| if i == 0 { a.clone() } else { name(a) }).collect())
                .collect(),
        };
        let domain = self.environment.world().shared_domain().clone();
        let environment = Environment::in_domain(domain, EnvironmentSpec { objects, start })
            .map_err(|source| TaskError::Environment { task: self.id.clone(), which: "imitator", source })?;
        let demonstrated: Vec<&str> = self.demonstration.objects().keys().copied().collect();
        let parts = self
            .reward
            .parts(&demonstrated, &self.environment.names())
            .map_err(|source| TaskError::Parts { task: self.id.clone(), source })?;
        let reward = self.reward.renamed(&rename, &parts);
        Task::new(self.id.clone(), self.set, self.kind, self.case, self.demonstration.clone(), environment, reward)
    }

    /// The number of objects in the imitator's environment.
    pub fn n_objects(&self) -> usize {
        self.environment.objects().len()
    }
}

/// A name that says nothing: two letters and two digits, e.g. `KX37`.
fn fresh_name(rng: &mut impl Rng) -> String {
    const LETTERS: &[u8] = b"ABCDEFGHJKLMNPQRSTUVWXYZ";
    let first = LETTERS[rng.random_range(0..LETTERS.len())] as char;
    let second = LETTERS[rng.random_range(0..LETTERS.len())] as char;
    format!("{first}{second}{:02}", rng.random_range(0..100u32))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::{ObservedObject, Relation};

    #[test]
    fn the_scenes_of_a_demonstration_count_an_object_it_shows_first_later() {
        let object = |name: &str, color: &str| ObservedObject {
            name: name.into(),
            features: Features::new([("color", color), ("texture", "PAPER")]),
            relation: Relation::Away,
        };
        let demonstration = Demonstration::new(vec![
            Observation::new(vec![object("bin", "BLACK")]),
            Observation::new(vec![object("bin", "BLACK"), object("trash", "GREEN")]),
        ]);
        let lens: Vec<_> = demonstration.scenes().iter().map(Scene::side_len).collect();
        assert_eq!(lens, vec![Some(2), Some(2)]);
    }
}
