//! The learner: one imitator learning its distance network from practice (Algorithm 2.1,
//! Fig. 4.2).
//!
//! One [`Learner::step`] on a task:
//!
//! 1. plan greedily with the network: the current policy, whose reward is the expected
//!    reward R̄ₖ (executed once per policy and task: the simulator is deterministic, so an
//!    action sequence already executed in an environment is never executed again);
//! 2. plan with distances sampled around the network's (σ decays by γ, Eq. 4.6) and execute
//!    that policy if it is new: one practical experience;
//! 3. if it earned more than R̄ₖ: it becomes the task's best policy, and an [`Improvement`]
//!    learns it: derive targets from it (§4.5), retrain on all targets so far for at most u
//!    SCG epochs, and verify that A* with the retrained network yields the best policy of
//!    every task learned so far; derive again from the tasks that fail, at most d rounds. If
//!    the rounds run out, the network and targets go back to what they were, so an
//!    improvement is never bought by forgetting, and the same policy is not tried again on
//!    the same network version (it would fail the same way).
//!
//! The service runs the same improvement, with rewards posted by trainers rather than
//! computed by the simulator, across two jobs: [`Learner::restore`] rebuilds a learner from
//! what storage keeps ([`LearnerMemory`]); the derivation job begins the improvement
//! ([`Learner::begin_improvement`]) and runs its first stage ([`Learner::advance`]); the
//! retraining job resumes it ([`Learner::resume_improvement`]) and runs it to its verdict
//! ([`Learner::complete`]). Both end with [`Learner::conclude`], as the experiment's
//! [`Learner::step`] does: one state machine, driven in one go or in two jobs. With
//! [`RewardSource::Known`] verification never executes a policy: a changed policy passes
//! only if a reward posted for it earns as much.

use std::collections::{BTreeMap, HashMap, HashSet};

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::comparison::{Comparison, Verdict};
use super::config::{ConfigError, LearningConfig};
use super::derivation::{DerivationConfig, PathPair, derive, policy_path};
use crate::network::{
    Dataset, DatasetError, DistanceNetwork, NetworkError, NoObserver, ScgConfig, StopConditions, StopReason,
    TrainingError,
};
use crate::planner::household::ObservedDistance;
use crate::planner::{Imitation, ImitationError, PairDistance, Plan, Stop};
use crate::task::{ExecuteError, Task};
use crate::world::{Action, AgentSpec, Observation, WorldState};

/// Why learning stopped with an error.
#[derive(Debug, thiserror::Error)]
pub enum LearningError {
    /// The configuration is invalid.
    #[error("invalid learning configuration: {0}")]
    Config(#[from] ConfigError),
    /// Planning failed.
    #[error(transparent)]
    Imitation(#[from] ImitationError),
    /// A planned policy could not be executed (a planner defect).
    #[error("task {task}: {source}")]
    Execute {
        /// The task id.
        task: String,
        /// Why.
        source: ExecuteError,
    },
    /// Training failed.
    #[error(transparent)]
    Training(#[from] TrainingError),
    /// The network could not be built.
    #[error(transparent)]
    Network(#[from] NetworkError),
    /// The training set is malformed (a defect).
    #[error(transparent)]
    Dataset(#[from] DatasetError),
}

/// The best policy found so far for one task: what verification insists the network yields.
#[derive(Debug, Clone)]
pub struct LearnedPolicy {
    /// The task.
    pub task: Task,
    /// The reward the policy earned.
    pub reward: f64,
    /// Its actions.
    pub actions: Vec<Action>,
    /// The state pairs it passes through, the start first.
    pub path: Vec<PathPair>,
}

/// Where the rewards of policies come from during verification.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RewardSource {
    /// The built-in simulator executes any policy (experiments).
    Simulator,
    /// Only rewards already known count (the service: trainers post them).
    Known,
}

/// One distance target as storage keeps it: the active indices of its one-hot input.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StoredTarget {
    /// The indices of the input that are 1; every other is 0.
    pub active: Vec<u32>,
    /// The distance the network should give the pair.
    pub value: f64,
}

/// A policy already executed on a task, and what it earned.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KnownReward {
    /// The task id.
    pub task_id: String,
    /// The policy's actions.
    pub actions: Vec<Action>,
    /// Its reward.
    pub reward: f64,
}

/// An improvement that failed verification at a network version: not tried again there,
/// and after repeated failures not for a number of versions that doubles each time.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct FailedAttempt {
    /// The task id.
    pub task_id: String,
    /// The better policy's actions.
    pub actions: Vec<Action>,
    /// The network version at which learning it failed.
    pub version: u64,
}

/// Everything a learner knows, as storage keeps it between jobs.
#[derive(Debug, Clone)]
pub struct LearnerMemory {
    /// The network version number.
    pub version: u64,
    /// The network of that version.
    pub network: DistanceNetwork,
    /// Every accepted distance target.
    pub targets: Vec<StoredTarget>,
    /// The best policy of each learned task.
    pub learned: Vec<LearnedPolicy>,
    /// Rewards already known.
    pub rewards: Vec<KnownReward>,
    /// Improvements that failed.
    pub failed_attempts: Vec<FailedAttempt>,
    /// The counters so far.
    pub counters: Counters,
}

/// The state of an improvement between derivation rounds, carried from the derivation job
/// to the retraining job.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ImprovementRun {
    /// Derivation rounds so far.
    pub rounds: u64,
    /// SCG epochs so far.
    pub updates: u64,
    /// The fewest failing tasks seen after a round.
    pub fewest_failing: u64,
    /// Rounds since that number last fell.
    pub rounds_without_progress: u64,
    /// The task whose better policy is being learned.
    #[serde(default)]
    pub task_id: String,
    /// How much more its new policy earns than its previous best (0 when it had none):
    /// what a trade may give up on other tasks (see [`LearningConfig::trade`]).
    #[serde(default)]
    pub gain: f64,
}

impl ImprovementRun {
    /// The start of learning a better policy for `task_id` that earns `gain` more.
    pub fn new(task_id: &str, gain: f64) -> Self {
        Self {
            rounds: 0,
            updates: 0,
            fewest_failing: u64::MAX,
            rounds_without_progress: 0,
            task_id: task_id.to_owned(),
            gain,
        }
    }
}

/// How an improvement begins: there is nothing to learn, or learning it already failed on
/// this network version, or it has begun.
#[derive(Debug)]
pub enum Begun {
    /// The policy earns no more than the task's best: nothing to learn.
    NotBetter,
    /// Learning this policy already failed at this network version, or failed repeatedly
    /// and is not tried again yet.
    KnownFailure,
    /// The policy passes through the state pairs of the network's own policy, seen alike
    /// (the same scenes matched to the same observed states: the futon instead of the sofa
    /// that looks and started alike), so no distance can make A* prefer it: nothing to learn.
    Indistinguishable,
    /// The policy is now the task's best, to be learned.
    Started(Box<Improvement>),
}

/// Which stage of an improvement comes next.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// Verify the network, and derive targets for the tasks it fails.
    Derive,
    /// Fit the network to every target.
    Retrain,
}

/// What the learner had before an improvement began: what it goes back to if the improvement
/// fails, so that an improvement is never bought by forgetting.
#[derive(Debug, Clone)]
struct Before {
    network: DistanceNetwork,
    targets: TargetSet,
    version: u64,
    /// Every task's best: verification may raise some, and trades lower some, for a network
    /// that a failed improvement does not keep.
    learned: BTreeMap<String, LearnedPolicy>,
    lowered: BTreeMap<String, f64>,
}

/// One improvement between two of its stages (Fig. 4.2): derive, retrain, derive again…
/// until verification passes or gives up. The experiment's learner drives it in one go; the
/// service's derivation job drives its first stage and hands the [`ImprovementRun`] and the
/// targets to a retraining job, which resumes it ([`Learner::resume_improvement`]). Both call
/// [`Learner::advance`] until it gives a verdict, and [`Learner::conclude`] with it.
#[derive(Debug)]
pub struct Improvement {
    run: ImprovementRun,
    next: Stage,
    retrained: bool,
    actions: Vec<Action>,
    before: Before,
}

impl Improvement {
    /// The state carried between stages (and jobs).
    pub fn run(&self) -> &ImprovementRun {
        &self.run
    }

    /// Whether a retraining stage ran since the improvement began or resumed (its
    /// verdict then concerns a new network, even where SCG needed no epoch).
    pub fn retrained(&self) -> bool {
        self.retrained
    }
}

/// The learner's counters, in the terms of Table 4.1.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Counters {
    /// p: practical experiences (policies executed).
    pub practical_experiences: u64,
    /// Training steps taken.
    pub steps: u64,
    /// Better policies found.
    pub improvements: u64,
    /// Improvements whose verification succeeded (the network yields every best policy).
    pub verified: u64,
    /// Improvements given up after d derivation rounds (or sooner, without progress).
    pub failed: u64,
    /// Better policies found again under the network version at which learning them had
    /// failed: not tried again, and not counted as improvements.
    pub known_failures: u64,
    /// Improvements accepted by a trade: tasks that had earned nothing now earn less, by
    /// less than the improvement gained ([`LearningConfig::trade`]).
    #[serde(default)]
    pub trades: u64,
    /// Retrainings that found the network saturated (no gradient at all, error above the
    /// goal) and started again from fresh weights.
    #[serde(default)]
    pub restarts: u64,
    /// The most derivation rounds one improvement needed.
    pub max_derivations: u64,
    /// The most SCG epochs one improvement needed.
    pub max_updates: u64,
    /// All SCG epochs.
    pub total_updates: u64,
}

/// What one training step did.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StepOutcome {
    /// The task practised.
    pub task: String,
    /// R̄ₖ: the reward of the current policy.
    pub expected_reward: f64,
    /// The reward of the exploratory policy (equal to R̄ₖ when it is the same policy).
    pub explored_reward: f64,
    /// Whether a better policy was found and learning it was tried.
    pub improved: bool,
    /// Whether the better policy found is one whose learning already failed on this network
    /// version (or failed repeatedly, not long ago): found, but not tried again.
    pub known_failure: bool,
    /// Whether the better policy found passes through state pairs seen alike with the
    /// network's own policy ([`Begun::Indistinguishable`]): found, but nothing to learn.
    pub indistinguishable: bool,
    /// Whether, having found one, the retrained network yields it (and every earlier one).
    pub verified: bool,
    /// σ used for exploration.
    pub sigma: f64,
}

/// A learned task whose best policy the network no longer yields.
#[derive(Debug)]
struct LostPolicy {
    task_id: String,
    /// What the network's policy earns instead, if known.
    reward: Option<f64>,
}

/// The network's distance of each state pair seen so far, for one task.
type PairCache = HashMap<(WorldState, usize), f64>;

/// The share of the derivation margin ε by which a learned policy must win for verification
/// to count it: A* with this much added to every pair of the policy must still choose it.
///
/// Without it a tie counted: A* picked the learned policy among equal costs by its order of
/// generation, and under another naming or listing of the same world the tie went the other
/// way (DESIGN.md, *Correspondence*: "a tie is not knowledge").
pub const VERIFICATION_SHARE: f64 = 0.25;

/// The least verification margin, so that a configuration with ε = 0 still refuses ties.
const LEAST_VERIFICATION_MARGIN: f64 = 1e-3;

/// State-pair distances with a penalty on the pairs of one policy: if A* still chooses that
/// policy, it is cheaper than every other by at least the penalty on each pair it does not
/// share with it.
struct Contested<'a, P> {
    inner: P,
    pairs: &'a HashSet<(WorldState, usize)>,
    penalty: f64,
}

impl<P: PairDistance<WorldState>> PairDistance<WorldState> for Contested<'_, P> {
    fn distances(&mut self, observed_idx: usize, states: &[&WorldState]) -> Vec<f64> {
        let mut values = self.inner.distances(observed_idx, states);
        for (value, state) in values.iter_mut().zip(states) {
            if self.pairs.contains(&((*state).clone(), observed_idx)) {
                *value += self.penalty;
            }
        }
        values
    }
}

/// The distance targets gathered so far, one per distinct network input, each input kept as
/// its active indices (inputs are 0 or 1): the dense rows were the larger part of a
/// learner's memory, twice over while an improvement keeps the set it would go back to.
#[derive(Debug, Clone, Default)]
struct TargetSet {
    index: HashMap<Vec<u32>, usize>,
    keys: Vec<Vec<u32>>,
    /// The inputs' width.
    width: usize,
    targets: Vec<f64>,
    /// Rows added or changed since the set was restored: what a job hands on or stores.
    dirty: HashSet<usize>,
}

impl TargetSet {
    /// The row key of an input: inputs are one-hot blocks, so the active indices identify a
    /// row exactly.
    fn key(input: &[f64]) -> Vec<u32> {
        input.iter().enumerate().filter(|(_, v)| **v != 0.0).map(|(i, _)| i as u32).collect()
    }

    /// Sets a target; `overwrite: false` only adds it when the input has none yet.
    #[expect(clippy::float_cmp, reason = "inputs are exactly 0 or 1, which is what the keys keep")]
    fn set(&mut self, input: &[f64], target: f64, overwrite: bool) {
        debug_assert!(input.iter().all(|v| *v == 0.0 || *v == 1.0), "network inputs are 0 or 1");
        self.width = input.len();
        let key = Self::key(input);
        match self.index.get(&key) {
            Some(&i) if overwrite => {
                self.targets[i] = target;
                self.dirty.insert(i);
            }
            Some(_) => {}
            None => {
                let i = self.keys.len();
                self.index.insert(key.clone(), i);
                self.keys.push(key);
                self.targets.push(target);
                self.dirty.insert(i);
            }
        }
    }

    /// Sets a stored target, overwriting.
    fn set_stored(&mut self, width: usize, target: &StoredTarget) {
        let mut input = vec![0.0; width];
        for &i in &target.active {
            if let Some(v) = input.get_mut(i as usize) {
                *v = 1.0;
            }
        }
        self.set(&input, target.value, true);
    }

    /// The rows added or changed since the last [`TargetSet::clean`], in row order.
    fn dirty_targets(&self) -> Vec<StoredTarget> {
        let mut rows: Vec<usize> = self.dirty.iter().copied().collect();
        rows.sort_unstable();
        rows.into_iter().map(|i| StoredTarget { active: self.keys[i].clone(), value: self.targets[i] }).collect()
    }

    fn clean(&mut self) {
        self.dirty.clear();
    }

    fn len(&self) -> usize {
        self.keys.len()
    }

    fn dataset(&self) -> Result<Dataset, DatasetError> {
        Dataset::from_active(self.width, &self.keys, &self.targets)
    }
}

/// The network's distances of `task`'s pairs computed so far at network `version` (none if
/// they were computed at another): greedy, margin-checked, sampled and derivation searches of
/// one version all ask for largely the same pairs.
fn take_cache(means: &mut HashMap<String, (u64, PairCache)>, task: &Task, version: u64) -> PairCache {
    match means.remove(&task.id) {
        Some((cached, cache)) if cached == version => cache,
        _ => HashMap::new(),
    }
}

/// Whether two policies pass through state pairs that every distance sees alike: the same
/// scenes of the task's imitator, matched to the same observed states, in the same order.
fn seen_alike(task: &Task, a: &[PathPair], b: &[PathPair]) -> bool {
    a.len() == b.len()
        && a.iter().zip(b).all(|(x, y)| {
            x.observed_idx == y.observed_idx
                && (x.state == y.state || task.internal_scene(&x.state) == task.internal_scene(&y.state))
        })
}

/// The task as an imitation, checked once per task (the check is an exhaustive search).
fn checked_imitation<'a>(
    best_rewards: &mut HashMap<String, Option<f64>>,
    task: &'a Task,
    agent: &'a AgentSpec,
) -> Result<Imitation<'a>, LearningError> {
    if let Some(&best) = best_rewards.get(&task.id) {
        return Ok(Imitation::checked(task, agent, best));
    }
    let imitation = Imitation::new(task, agent)?;
    best_rewards.insert(task.id.clone(), imitation.best_reward());
    Ok(imitation)
}

/// One imitator learning its distance.
pub struct Learner {
    agent: AgentSpec,
    config: LearningConfig,
    network: DistanceNetwork,
    version: u64,
    rng: ChaCha8Rng,
    targets: TargetSet,
    learned: BTreeMap<String, LearnedPolicy>,
    rewards: HashMap<(String, Vec<Action>), f64>,
    greedy: HashMap<String, (u64, Plan)>,
    /// Per task, the last margin check of [`Learner::rival`]: the network version, the
    /// learned policy checked and what stood against it.
    rivals: HashMap<String, (u64, Vec<Action>, Option<Plan>)>,
    /// Per task, the network's distances of the pairs seen so far, valid for one version:
    /// exploration asks for the same pairs step after step while the network is unchanged,
    /// and the greedy, margin and derivation searches for most of them again.
    means: HashMap<String, (u64, PairCache)>,
    /// The task whose policy the last check of [`Learner::yields_every_policy`] found lost:
    /// checked first next time, since a retraining chunk rarely wins it back, which saves
    /// the searches of every task before it.
    last_lost: Option<String>,
    /// The best reward of each task practised so far: the capability check of
    /// [`Imitation::new`] is an exhaustive search, done once per task, not once per step.
    best_rewards: HashMap<String, Option<f64>>,
    /// Improvements that failed verification, per (task, policy): how many times, and the
    /// network version of the last time.
    failed_attempts: HashMap<(String, Vec<Action>), (u32, u64)>,
    /// Tasks whose best a trade lowered, with the best they had before the first such trade:
    /// what storage must replace rather than keep (it otherwise keeps the higher reward).
    lowered: BTreeMap<String, f64>,
    counters: Counters,
    reward_source: RewardSource,
}

impl Learner {
    /// A learner with an untrained network (weights from `seed`).
    pub fn new(agent: AgentSpec, config: LearningConfig, seed: u64) -> Result<Self, LearningError> {
        config.validate()?;
        let encoder = config.encoder().map_err(ConfigError::from)?;
        let network = DistanceNetwork::untrained(encoder, config.hidden_units, seed)?;
        Ok(Self {
            agent,
            config,
            network,
            version: 0,
            // The network's weights took `seed`; exploration gets a generator of its own.
            rng: ChaCha8Rng::seed_from_u64(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15).wrapping_add(1)),
            targets: TargetSet::default(),
            learned: BTreeMap::new(),
            rewards: HashMap::new(),
            greedy: HashMap::new(),
            rivals: HashMap::new(),
            means: HashMap::new(),
            last_lost: None,
            best_rewards: HashMap::new(),
            failed_attempts: HashMap::new(),
            lowered: BTreeMap::new(),
            counters: Counters::default(),
            reward_source: RewardSource::Simulator,
        })
    }

    /// A learner rebuilt from what storage keeps; `seed` is the learner's own.
    pub fn restore(
        agent: AgentSpec,
        config: LearningConfig,
        seed: u64,
        memory: LearnerMemory,
        reward_source: RewardSource,
    ) -> Result<Self, LearningError> {
        let mut learner = Self::new(agent, config, seed)?;
        let width = memory.network.encoder().width();
        learner.network = memory.network;
        learner.version = memory.version;
        for target in &memory.targets {
            learner.targets.set_stored(width, target);
        }
        learner.targets.clean();
        learner.learned = memory.learned.into_iter().map(|l| (l.task.id.clone(), l)).collect();
        learner.rewards = memory.rewards.into_iter().map(|r| ((r.task_id, r.actions), r.reward)).collect();
        for failed in memory.failed_attempts {
            learner.record_failure(failed.task_id, failed.actions, failed.version);
        }
        learner.counters = memory.counters;
        learner.reward_source = reward_source;
        Ok(learner)
    }

    /// The best policy of each learned task.
    pub fn learned(&self) -> impl Iterator<Item = &LearnedPolicy> {
        self.learned.values()
    }

    /// If a trade lowered this task's best since [`Learner::new`] or [`Learner::restore`], the
    /// reward of its best before: its new best (in [`Learner::learned`]) replaces that one,
    /// although it earns less.
    pub fn lowered_from(&self, task_id: &str) -> Option<f64> {
        self.lowered.get(task_id).copied()
    }

    /// The targets added or changed since [`Learner::restore`].
    pub fn new_targets(&self) -> Vec<StoredTarget> {
        self.targets.dirty_targets()
    }

    /// Begins learning a better policy: `path`, the pairs of a policy that earned `reward` on
    /// `task`, becomes the task's best, unless it earns no more than the task's best already
    /// or learning it failed on this network version. `count` says whether this is a better
    /// policy found (counted as an improvement, or as a known failure) or one found before,
    /// begun again on a newer network version.
    pub fn begin_improvement(
        &mut self,
        task: &Task,
        reward: f64,
        path: Vec<PathPair>,
        count: bool,
    ) -> Result<Begun, LearningError> {
        let actions = super::derivation::path_actions(&path);
        if !self.beats_best(&task.id, reward) {
            return Ok(Begun::NotBetter);
        }
        if self.retry_from(&task.id, &actions).is_some_and(|version| self.version < version) {
            if count {
                self.counters.known_failures += 1;
            }
            return Ok(Begun::KnownFailure);
        }
        let greedy = self.policy(task)?;
        if seen_alike(task, &policy_path(&greedy.search), &path) {
            tracing::debug!(task = %task.id, reward, "a better policy that no distance tells from the network's own");
            return Ok(Begun::Indistinguishable);
        }
        let run = self.improvement_run(&task.id, reward);
        let before = self.before();
        self.adopt_candidate(task, reward, path);
        if count {
            self.counters.improvements += 1;
        }
        Ok(Begun::Started(Box::new(Improvement { run, next: Stage::Derive, retrained: false, actions, before })))
    }

    /// Resumes an improvement that a derivation job began on this network version, with the
    /// targets it derived: the next stage is retraining. `None` if the task's best already
    /// earns as much (an exploit reward may have raised it since).
    pub fn resume_improvement(
        &mut self,
        task: &Task,
        reward: f64,
        path: Vec<PathPair>,
        run: ImprovementRun,
        targets: &[StoredTarget],
    ) -> Option<Box<Improvement>> {
        if run.task_id != task.id {
            tracing::warn!(task = %task.id, run = %run.task_id, "an improvement handed on for another task");
            return None;
        }
        let actions = super::derivation::path_actions(&path);
        let before = self.before();
        if !self.adopt_candidate(task, reward, path) {
            return None;
        }
        let width = self.network.encoder().width();
        for target in targets {
            self.targets.set_stored(width, target);
        }
        Some(Box::new(Improvement { run, next: Stage::Retrain, retrained: false, actions, before }))
    }

    fn before(&self) -> Before {
        Before {
            network: self.network.clone(),
            targets: self.targets.clone(),
            version: self.version,
            learned: self.learned.clone(),
            lowered: self.lowered.clone(),
        }
    }

    /// Runs the improvement's next stage: a verdict (whether the network yields every
    /// learned policy) once verification passes or gives up, `None` while it goes on.
    pub fn advance(&mut self, improvement: &mut Improvement) -> Result<Option<bool>, LearningError> {
        match improvement.next {
            Stage::Derive => {
                let verdict = self.derivation_round(&mut improvement.run)?;
                improvement.next = Stage::Retrain;
                Ok(verdict)
            }
            Stage::Retrain => {
                self.retraining_round(&mut improvement.run)?;
                improvement.next = Stage::Derive;
                improvement.retrained = true;
                Ok(None)
            }
        }
    }

    /// Runs the improvement's stages until the verdict.
    pub fn complete(&mut self, improvement: &mut Improvement) -> Result<bool, LearningError> {
        loop {
            if let Some(verified) = self.advance(improvement)? {
                return Ok(verified);
            }
        }
    }

    /// Ends an improvement with its verdict: counts it; on failure, the network, targets and
    /// every task's best go back to what they were, and the same policy is not tried again on
    /// this network version (it would fail the same way).
    pub fn conclude(&mut self, improvement: Box<Improvement>, verified: bool) {
        self.finish_improvement(&improvement.run, verified);
        if verified {
            return;
        }
        let Improvement { run, actions, before, .. } = *improvement;
        self.network = before.network;
        self.targets = before.targets;
        self.version = before.version;
        self.learned = before.learned;
        self.lowered = before.lowered;
        // The restored network's cached policies are those of its own version again.
        self.greedy.retain(|_, (version, _)| *version <= self.version);
        self.rivals.retain(|_, (version, _, _)| *version <= self.version);
        self.record_failure(run.task_id, actions, self.version);
    }

    fn record_failure(&mut self, task_id: String, actions: Vec<Action>, version: u64) {
        let (times, last) = self.failed_attempts.entry((task_id, actions)).or_insert((0, version));
        if *times == 0 || version != *last {
            *times += 1;
            *last = (*last).max(version);
        }
    }

    /// The first network version at which learning a policy that failed before is tried
    /// again: the next version after one failure, and twice as many versions later after
    /// each further one. A policy that keeps failing (the do-nothing that would beat moving
    /// to the wrong one of two look-alikes, against every task that needs the move) was
    /// otherwise retrained after every improvement: a third of a run's epochs on case 2.
    fn retry_from(&self, task_id: &str, actions: &[Action]) -> Option<u64> {
        let &(times, last) = self.failed_attempts.get(&(task_id.to_owned(), actions.to_vec()))?;
        Some(last.saturating_add(1u64 << (times.saturating_sub(1)).min(32)))
    }

    /// Whether `reward` beats the task's best learned policy (or it has none).
    fn beats_best(&self, task_id: &str, reward: f64) -> bool {
        self.learned.get(task_id).is_none_or(|best| reward > best.reward + 1e-9)
    }

    /// Makes a better policy the task's best without deriving anything. False, and nothing
    /// changed, if the task's best already earns as much.
    fn adopt_candidate(&mut self, task: &Task, reward: f64, path: Vec<PathPair>) -> bool {
        if !self.beats_best(&task.id, reward) {
            return false;
        }
        let actions = super::derivation::path_actions(&path);
        self.rewards.insert((task.id.clone(), actions.clone()), reward);
        self.learned.insert(task.id.clone(), LearnedPolicy { task: task.clone(), reward, actions, path });
        true
    }

    /// The reward a changed policy earns, for verification: executed by the simulator, or
    /// only if already known.
    fn verification_reward(&mut self, task: &Task, actions: &[Action]) -> Result<Option<f64>, LearningError> {
        match self.reward_source {
            RewardSource::Simulator => self.reward_of(task, actions).map(Some),
            RewardSource::Known => Ok(self.rewards.get(&(task.id.clone(), actions.to_vec())).copied()),
        }
    }

    /// The network as it is now.
    pub fn network(&self) -> &DistanceNetwork {
        &self.network
    }

    /// How many times the network has been retrained.
    pub fn version(&self) -> u64 {
        self.version
    }

    /// The counters.
    pub fn counters(&self) -> Counters {
        self.counters
    }

    /// How many distance targets the learner has gathered.
    pub fn n_targets(&self) -> usize {
        self.targets.len()
    }

    /// The current (greedy) policy for a task, planned once per network version.
    pub fn policy(&mut self, task: &Task) -> Result<Plan, LearningError> {
        if let Some((version, plan)) = self.greedy.get(&task.id) {
            if *version == self.version {
                return Ok(plan.clone());
            }
        }
        let imitation = checked_imitation(&mut self.best_rewards, task, &self.agent)?;
        let mut pairs =
            ObservedDistance::with_cache(task, &self.network, take_cache(&mut self.means, task, self.version));
        let plan = imitation.plan_with(&mut pairs, &self.config.planner());
        self.means.insert(task.id.clone(), (self.version, pairs.into_cache()));
        let plan = plan?;
        self.greedy.insert(task.id.clone(), (self.version, plan.clone()));
        Ok(plan)
    }

    /// What stands against a task's learned policy `actions` under the current network:
    /// `None` when A* chooses it by the verification margin, otherwise the policy A* chooses
    /// instead (the greedy one, or, where the learned policy only ties or wins narrowly, the
    /// one chosen once the margin is added to the learned policy's pairs).
    fn rival(&mut self, task: &Task, actions: &[Action]) -> Result<Option<Plan>, LearningError> {
        let plan = self.policy(task)?;
        if plan.actions != actions {
            // A policy seen alike with the learned one is yielded as far as any distance can
            // yield it: the tie is the task's (see `Begun::Indistinguishable`).
            let alike = self
                .learned
                .get(&task.id)
                .is_some_and(|l| l.actions == actions && seen_alike(task, &l.path, &policy_path(&plan.search)));
            return Ok((!alike).then_some(plan));
        }
        if let Some((version, checked, rival)) = self.rivals.get(&task.id)
            && *version == self.version
            && checked == actions
        {
            return Ok(rival.clone());
        }
        let pairs: HashSet<(WorldState, usize)> =
            policy_path(&plan.search).into_iter().skip(1).map(|p| (p.state, p.observed_idx)).collect();
        let penalty = (VERIFICATION_SHARE * self.config.margin).max(LEAST_VERIFICATION_MARGIN);
        let imitation = checked_imitation(&mut self.best_rewards, task, &self.agent)?;
        let inner = ObservedDistance::with_cache(task, &self.network, take_cache(&mut self.means, task, self.version));
        let mut contested = Contested { inner, pairs: &pairs, penalty };
        let searched = imitation.plan_with(&mut contested, &self.config.planner());
        self.means.insert(task.id.clone(), (self.version, contested.inner.into_cache()));
        let contested = searched?;
        // A rival that passes through state pairs every distance sees alike (the same scenes,
        // matched to the same observed states: the futon instead of the sofa that looks and
        // started alike) cannot be beaten by any margin: no distance tells the two apart, so
        // the tie is the task's, not the network's, and insisting would fail every later
        // verification.
        let rival = (contested.actions != actions
            && !seen_alike(task, &policy_path(&contested.search), &policy_path(&plan.search)))
        .then_some(contested);
        self.rivals.insert(task.id.clone(), (self.version, actions.to_vec(), rival.clone()));
        Ok(rival)
    }

    /// The reward of executing `actions` on `task`: a practical experience the first time,
    /// remembered after that (the simulator is deterministic).
    pub fn reward_of(&mut self, task: &Task, actions: &[Action]) -> Result<f64, LearningError> {
        let key = (task.id.clone(), actions.to_vec());
        if let Some(&reward) = self.rewards.get(&key) {
            return Ok(reward);
        }
        let execution = task
            .execute(&self.agent, actions)
            .map_err(|source| LearningError::Execute { task: task.id.clone(), source })?;
        self.counters.practical_experiences += 1;
        self.rewards.insert(key, execution.score.reward);
        Ok(execution.score.reward)
    }

    /// One training step on a task: exploit, explore, and improve if exploring paid off.
    pub fn step(&mut self, task: &Task) -> Result<StepOutcome, LearningError> {
        let exploration = self.config.exploration(self.counters.steps);
        let sigma = exploration.sigma;
        self.counters.steps += 1;
        let current = self.policy(task)?;
        let expected_reward = self.reward_of(task, &current.actions)?;
        // The greedy policy may beat the recorded best by generalising from other tasks.
        let best = |learner: &Self| learner.learned.get(&task.id).map(|l| l.reward);
        let greedy = Comparison {
            exploratory: false,
            reward: expected_reward,
            expected: Some(expected_reward),
            best: best(self),
            current_version: true,
        };
        if greedy.verdict() == Verdict::NewBest {
            self.remember(task, expected_reward, &current);
        }

        let imitation = checked_imitation(&mut self.best_rewards, task, &self.agent)?;
        let mut mean =
            ObservedDistance::with_cache(task, &self.network, take_cache(&mut self.means, task, self.version));
        let explored = exploration.search(&imitation, &mut mean, &mut self.rng, &self.config.planner(), &Stop::never());
        self.means.insert(task.id.clone(), (self.version, mean.into_cache()));
        let explored = explored?;
        let explored_reward = if explored.actions == current.actions {
            expected_reward
        } else {
            self.reward_of(task, &explored.actions)?
        };
        let mut outcome = StepOutcome {
            task: task.id.clone(),
            expected_reward,
            explored_reward,
            improved: false,
            known_failure: false,
            indistinguishable: false,
            verified: false,
            sigma,
        };
        let explored_comparison = Comparison {
            exploratory: true,
            reward: explored_reward,
            expected: Some(expected_reward),
            best: best(self),
            current_version: true,
        };
        if explored_comparison.verdict() == Verdict::Improvement {
            match self.begin_improvement(task, explored_reward, policy_path(&explored.search), true)? {
                Begun::NotBetter => {}
                Begun::KnownFailure => outcome.known_failure = true,
                Begun::Indistinguishable => outcome.indistinguishable = true,
                Begun::Started(mut improvement) => {
                    outcome.improved = true;
                    outcome.verified = self.complete(&mut improvement)?;
                    self.conclude(improvement, outcome.verified);
                    tracing::debug!(
                        task = %task.id,
                        expected_reward,
                        explored_reward,
                        verified = outcome.verified,
                        "better policy found"
                    );
                }
            }
        }
        Ok(outcome)
    }

    /// The start of learning a policy that earns `reward` for a task, before it is recorded
    /// as the task's best: the gain is over the best recorded until now (0 without one).
    fn improvement_run(&self, task_id: &str, reward: f64) -> ImprovementRun {
        ImprovementRun::new(task_id, self.learned.get(task_id).map_or(0.0, |best| reward - best.reward))
    }

    fn remember(&mut self, task: &Task, reward: f64, plan: &Plan) {
        let learned = LearnedPolicy {
            reward,
            actions: plan.actions.clone(),
            path: policy_path(&plan.search),
            task: task.clone(),
        };
        self.learned.insert(task.id.clone(), learned);
    }

    /// The learned tasks on which the network's policy now earns less than their best.
    ///
    /// A task whose policy changed is not failing when the new policy earns at least as much
    /// (it then becomes the task's best): insisting on the old action sequence would make
    /// tasks that share state pairs fight over them. Finding that out may execute the new
    /// policy, which counts as a practical experience.
    fn failing(&mut self) -> Result<Vec<LostPolicy>, LearningError> {
        let learned: Vec<(String, Task, Vec<Action>, f64)> =
            self.learned.iter().map(|(id, l)| (id.clone(), l.task.clone(), l.actions.clone(), l.reward)).collect();
        let mut failing = Vec::new();
        for (id, task, actions, reward) in learned {
            let Some(plan) = self.rival(&task, &actions)? else { continue };
            let Some(new_reward) = self.verification_reward(&task, &plan.actions)? else {
                failing.push(LostPolicy { task_id: id, reward: None });
                continue;
            };
            if new_reward + 1e-9 >= reward {
                if new_reward > reward + 1e-9 {
                    self.remember(&task, new_reward, &plan);
                }
                continue;
            }
            tracing::trace!(task = %id, ?actions, reward, now = ?plan.actions, new_reward, "policy lost");
            failing.push(LostPolicy { task_id: id, reward: Some(new_reward) });
        }
        Ok(failing)
    }

    /// Whether the network's policy for every learned task is its best policy, or one known
    /// (already executed) to earn as much. Unlike [`Learner::failing`], it executes nothing.
    fn yields_every_policy(&mut self) -> Result<bool, LearningError> {
        let mut ids: Vec<String> = self.learned.keys().cloned().collect();
        // The verdict is the same in any order; only how soon a lost policy is found changes.
        if let Some(lost) = self.last_lost.as_ref().and_then(|id| ids.iter().position(|t| t == id)) {
            ids[..=lost].rotate_right(1);
        }
        for id in ids {
            let (task, actions, reward) = {
                let learned = &self.learned[&id];
                (learned.task.clone(), learned.actions.clone(), learned.reward)
            };
            let Some(plan) = self.rival(&task, &actions)? else { continue };
            match self.rewards.get(&(task.id.clone(), plan.actions.clone())) {
                Some(&known) if known + 1e-9 >= reward => {}
                _ => {
                    self.last_lost = Some(task.id);
                    return Ok(false);
                }
            }
        }
        Ok(true)
    }

    /// One verification and derivation round: `Some(verified)` when the improvement is over
    /// (every learned policy yielded, or the rounds ran out, or no progress), `None` when new
    /// targets were derived for the failing tasks.
    fn derivation_round(&mut self, run: &mut ImprovementRun) -> Result<Option<bool>, LearningError> {
        let failing = self.failing()?;
        if failing.is_empty() {
            return Ok(Some(true));
        }
        let n_failing = failing.len() as u64;
        if n_failing < run.fewest_failing {
            run.fewest_failing = n_failing;
            run.rounds_without_progress = 0;
        } else {
            run.rounds_without_progress += 1;
        }
        if run.rounds_without_progress > 0 && self.config.trade && self.trade(run, &failing)? {
            return Ok(Some(true));
        }
        if run.rounds >= self.config.max_derivations as u64
            || run.rounds_without_progress >= self.config.patience as u64
        {
            return Ok(Some(false));
        }
        run.rounds += 1;
        let failing: Vec<String> = failing.into_iter().map(|lost| lost.task_id).collect();
        tracing::trace!(round = run.rounds, ?failing, "verification failed");
        let derivation_config = DerivationConfig {
            margin: self.config.margin,
            max_rounds: self.config.max_derivations,
            planner: self.config.planner(),
        };
        for id in failing {
            let learned = self.learned[&id].clone();
            let current = self.policy(&learned.task)?;
            // Where the network yields the learned policy but not by the margin, the policy
            // that stood against it is only in the search that had the margin added.
            let rival = match self.rivals.get(&id) {
                Some((version, checked, Some(rival))) if *version == self.version && *checked == current.actions => {
                    Some(rival.clone())
                }
                _ => None,
            };
            let mut trees = vec![&current.search];
            trees.extend(rival.as_ref().map(|r| &r.search));
            let imitation = checked_imitation(&mut self.best_rewards, &learned.task, &self.agent)?;
            let cache = take_cache(&mut self.means, &learned.task, self.version);
            let mut pairs = ObservedDistance::with_cache(&learned.task, &self.network, cache);
            let derivation = derive(&imitation.space(), &mut pairs, &trees, &learned.path, &derivation_config);
            self.means.insert(id.clone(), (self.version, pairs.into_cache()));
            let derivation = derivation.map_err(|source| ImitationError::Plan { task: id.clone(), source })?;
            let demo = learned.task.demonstration.scenes();
            let start = learned.task.start_observation();
            // Two pairs the derivation wants apart that the input encodes alike: the network
            // cannot learn both, the later target replaces the earlier. Said, since it means
            // the input drops a fact that decides (issue 18); how the learner goes on is unchanged.
            let mut wanted: HashMap<Vec<u32>, (f64, usize)> = HashMap::new();
            let mut alike: Vec<(usize, usize)> = Vec::new();
            let scene = |k: usize| {
                let pair = &derivation.targets[k].pair;
                (pair.1, Observation::of(&learned.task.environment, &pair.0).scene(&start))
            };
            for (k, target) in derivation.targets.iter().enumerate() {
                let (observed, internal) = scene(k);
                let input = self.network.input(&demo[observed], &internal);
                if target.changed {
                    let earlier = wanted.insert(TargetSet::key(input.as_slice()), (target.value, k));
                    if let Some((_, j)) = earlier.filter(|(v, _)| (v - target.value).abs() > self.config.margin) {
                        alike.push((j, k));
                    }
                }
                self.targets.set(input.as_slice(), target.value, target.changed);
            }
            if let Some(&(j, k)) = alike.first() {
                let describe = |k: usize| {
                    let (observed, internal) = scene(k);
                    format!("{:.1} for [{}] ~ [{}]", derivation.targets[k].value, demo[observed], internal)
                };
                tracing::debug!(
                    task = %id,
                    pairs = alike.len(),
                    first = %describe(j),
                    then = %describe(k),
                    "the derivation asks for different distances of state pairs the network input encodes alike"
                );
            }
        }
        Ok(None)
    }

    /// Retrains on every target, in chunks of `check_every` epochs, stopping as soon as the
    /// network yields every learned policy: most retrainings need far fewer than u epochs to
    /// restore the orderings, and checking (one greedy search per learned task) costs little
    /// next to an epoch.
    fn retraining_round(&mut self, run: &mut ImprovementRun) -> Result<(), LearningError> {
        let data = self.targets.dataset()?;
        let mut round_epochs = 0;
        while round_epochs < self.config.max_updates {
            let stop = StopConditions {
                max_epochs: self.config.check_every.min(self.config.max_updates - round_epochs),
                max_time: None,
                goal: self.config.training_goal,
                min_gradient: 1e-6,
            };
            let mut report = self.network.train(&data, &ScgConfig::default(), &stop, &mut NoObserver)?;
            if report.epochs == 0 && report.stop_reason == StopReason::MinGradient && report.final_error > stop.goal {
                // Every unit has saturated: no gradient is left to follow, and every later
                // retraining would stop at once too. All targets are kept, so fresh weights
                // (seeded from the learner's generator) lose nothing that verification
                // would not catch.
                tracing::debug!(error = report.final_error, "saturated network: fresh weights");
                let encoder = self.network.encoder().clone();
                self.network = DistanceNetwork::untrained(encoder, self.config.hidden_units, self.rng.random())?;
                self.counters.restarts += 1;
                report = self.network.train(&data, &ScgConfig::default(), &stop, &mut NoObserver)?;
            }
            round_epochs += report.epochs;
            self.version += 1;
            tracing::debug!(
                round = run.rounds,
                examples = data.n_examples(),
                epochs = report.epochs,
                error = report.final_error,
                "retrained"
            );
            if report.stop_reason != StopReason::MaxEpochs || report.epochs == 0 || self.yields_every_policy()? {
                break;
            }
        }
        run.updates += round_epochs;
        Ok(())
    }

    /// Accepts the network as it is when the improved task gets its new policy, every task
    /// whose policy it lost had earned nothing with it (a best of at most 0), and together
    /// they lose less reward than the improvement gains: their bests become what the network
    /// now does. False, and nothing changed, otherwise.
    ///
    /// Only tasks that earned nothing may pay: on the full protocol, letting any task pay
    /// cost the simple group 0.930 → 0.919 (learned single actions traded away for complex
    /// tasks' gains), for no gain elsewhere.
    fn trade(&mut self, run: &ImprovementRun, failing: &[LostPolicy]) -> Result<bool, LearningError> {
        let mut loss = 0.0;
        let mut paying = Vec::with_capacity(failing.len());
        for lost in failing {
            let Some(reward) = lost.reward else { return Ok(false) };
            let learned = &self.learned[&lost.task_id];
            if lost.task_id == run.task_id || learned.reward > 1e-9 {
                return Ok(false);
            }
            loss += learned.reward - reward;
            paying.push((learned.task.clone(), learned.reward, reward));
        }
        if loss + 1e-9 >= run.gain {
            return Ok(false);
        }
        for (task, best, reward) in paying {
            self.lowered.entry(task.id.clone()).or_insert(best);
            let plan = self.policy(&task)?;
            self.remember(&task, reward, &plan);
        }
        self.counters.trades += 1;
        tracing::debug!(task = %run.task_id, gain = run.gain, loss, lost = failing.len(), "traded");
        Ok(true)
    }

    fn finish_improvement(&mut self, run: &ImprovementRun, verified: bool) {
        self.counters.max_derivations = self.counters.max_derivations.max(run.rounds);
        self.counters.max_updates = self.counters.max_updates.max(run.updates);
        self.counters.total_updates += run.updates;
        tracing::debug!(
            verified,
            rounds = run.rounds,
            updates = run.updates,
            targets = self.targets.len(),
            "improvement"
        );
        if verified {
            self.counters.verified += 1;
        } else {
            self.counters.failed += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::task::catalog::Catalog;
    use crate::world::simulator;

    /// simple-15's Futon1 and Sofa1 look alike and start alike; Futon2 does not. Going to
    /// either of the first two is the same to every distance, so a policy that goes to one
    /// is not something the network can learn to prefer over the policy that goes to the
    /// other ([`Begun::Indistinguishable`]); nor is a policy that stops earlier.
    #[test]
    fn policies_through_look_alikes_are_seen_alike_and_others_are_not() {
        let catalog = Catalog::builtin();
        let task = catalog.get("simple-15").expect("catalog task");
        let env = &task.environment;
        let pair = |state: &WorldState, observed_idx: usize, action: Option<Action>| -> PathPair {
            let pair = serde_json::json!({ "state": state, "observed_idx": observed_idx, "action": action,
                                           "action_cost_milli": 6000 });
            serde_json::from_value(pair).expect("a path pair")
        };
        let path_to = |name: &str| {
            let target = env.index_of(name).expect("an object of the task");
            let action = crate::world::household::action(&crate::world::reference::Action::Move(target)).expect("move");
            let state = simulator::step(env, env.start(), &action).expect("a move that applies");
            vec![pair(env.start(), 0, None), pair(&state, 1, Some(action))]
        };
        assert!(seen_alike(task, &path_to("Futon1"), &path_to("Sofa1")));
        assert!(!seen_alike(task, &path_to("Futon1"), &path_to("Futon2")));
        assert!(!seen_alike(task, &path_to("Futon1"), &path_to("Futon1")[..1]));
        let mut later = path_to("Sofa1");
        later[1].observed_idx = 0;
        assert!(!seen_alike(task, &path_to("Futon1"), &later));
    }
}
