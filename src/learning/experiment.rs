//! The experiment protocol of §5.4: for each case of Tables 5.1/5.2, independent runs of the
//! two-phase curriculum, each evaluated with Random, the network after the first phase (1st)
//! and after the second (2nd), and Hand-coded, on the simple, complex and new groups.
//!
//! Runs are independent (each has its own seed, derived from the experiment's seed, the case
//! and the run index) and run on a pool of threads; results are put back in run order, so
//! they do not depend on the number of threads.

use std::collections::{BTreeMap, BTreeSet};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::config::{ConfigError, LearningConfig};
use super::curriculum::{PhaseConfig, PhaseOutcome, run_phase};
use super::curve::{CurveError, CurveProbe, CurveRecorder, LearningCurve};
use super::learner::{Counters, Learner, LearningError};
use crate::distance::{DistanceFunction, HandCodedDistance, RandomDistance};
use crate::evaluate::{EvaluateError, Group, Names, evaluate_tasks, evaluation_groups, mean_std};
use crate::network::DistanceNetwork;
use crate::task::catalog::Catalog;
use crate::task::{Task, TaskSet};
use crate::world::{AgentSpec, Environment, EnvironmentSpec, Features, ObjectSpec};

/// An object added to every scenario of a family: a copy of one of the base task's objects
/// (as the scenario has it) that differs in some attributes, so that it shares the others
/// with the part it is not (a red object of the trash's texture).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Distractor {
    /// The object copied.
    pub like: String,
    /// The attributes in which it differs, with its values.
    pub differs: Features,
    /// Its kind (how it may be handled); by default the kind of the object copied.
    #[serde(default)]
    pub mobility: Option<String>,
}

/// One varied feature of a complex task family: which values are trained on and which are
/// held out for testing (a row of Table 5.1 or 5.2). The attributes that do not vary are
/// those that identify the family's parts.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Variation {
    /// The catalog task whose demonstration and environment the family varies.
    pub base: String,
    /// A short family name for the generated ids (`trash` → `trash-metal`).
    pub family: String,
    /// The objects whose feature changes (together).
    pub objects: Vec<String>,
    /// The attribute that changes.
    pub attribute: String,
    /// The values practised in the second phase.
    pub train: Vec<String>,
    /// The values held out for the `new` group.
    pub test: Vec<String>,
    /// Objects added to every scenario, trained and held out.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub distractors: Vec<Distractor>,
}

/// One case: its variations.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseConfig {
    /// The case number, as in `--cases 1,2,3`.
    pub id: u8,
    /// The varied features.
    pub variations: Vec<Variation>,
}

/// The whole protocol.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ExperimentConfig {
    /// How the imitator's objects are named.
    pub names: Names,
    /// The cases.
    pub cases: Vec<CaseConfig>,
    /// Runs per case.
    pub runs: usize,
    /// The learner's hyper-parameters.
    pub learning: LearningConfig,
    /// When the first phase (simple tasks) ends.
    pub phase1: PhaseConfig,
    /// When the second phase (complex tasks) ends; its stability decides a run's stability.
    pub phase2: PhaseConfig,
}

fn variation(base: &str, family: &str, objects: &[&str], attribute: &str, train: &[&str], test: &[&str]) -> Variation {
    let strings = |v: &[&str]| v.iter().map(|s| (*s).to_owned()).collect();
    Variation {
        base: base.into(),
        family: family.into(),
        objects: strings(objects),
        attribute: attribute.into(),
        train: strings(train),
        test: strings(test),
        distractors: Vec::new(),
    }
}

impl ExperimentConfig {
    /// The report's three cases (Tables 5.1 and 5.2), 20 runs each.
    pub fn report() -> Self {
        let futon = variation(
            "futon-cotton",
            "futon",
            &["Futon1", "Sofa1"],
            "texture",
            &["COTTON", "LEATHER", "DENIM", "TROPIC"],
            &[],
        );
        let case = |id, trash_train: &[&str], trash_test, toy_train: &[&str], toy_test| CaseConfig {
            id,
            variations: vec![
                variation("trash-paper", "trash", &["ObjA"], "texture", trash_train, &[trash_test]),
                variation("toy-blue", "toy", &["Toy"], "color", toy_train, &[toy_test]),
                futon.clone(),
            ],
        };
        Self {
            names: Names::Fresh,
            cases: vec![
                case(
                    1,
                    &["METAL", "GLASS", "STONE", "PAPER", "WOOD"],
                    "COTTON",
                    &["RED", "BLUE", "YELLOW", "WHITE"],
                    "BROWN",
                ),
                case(2, &["METAL", "GLASS", "STONE", "PAPER"], "WOOD", &["BROWN", "BLUE", "YELLOW", "WHITE"], "RED"),
                case(3, &["METAL", "WOOD", "STONE", "PAPER"], "GLASS", &["RED", "BLUE", "BROWN", "WHITE"], "YELLOW"),
            ],
            runs: 20,
            learning: LearningConfig::default(),
            phase1: PhaseConfig { stability_window: 2_000, max_steps: 20_000 },
            phase2: PhaseConfig { stability_window: 6_000, max_steps: 60_000 },
        }
    }

    /// The reduced protocol of `--quick`: both phases and every group, in seconds.
    pub fn quick() -> Self {
        Self {
            runs: 2,
            phase1: PhaseConfig { stability_window: 300, max_steps: 2_000 },
            phase2: PhaseConfig { stability_window: 300, max_steps: 2_000 },
            ..Self::report()
        }
    }

    /// Keeps only the named cases; an unknown one is an error.
    pub fn select_cases(&mut self, ids: &[u8]) -> Result<(), ExperimentError> {
        for id in ids {
            if !self.cases.iter().any(|c| c.id == *id) {
                return Err(ExperimentError::UnknownCase(*id));
            }
        }
        self.cases.retain(|c| ids.contains(&c.id));
        Ok(())
    }

    /// Checks the protocol and builds every task it uses.
    pub fn validate(&self, catalog: &Catalog) -> Result<(), ExperimentError> {
        self.learning.validate()?;
        if self.runs == 0 {
            return Err(ExperimentError::NoRuns);
        }
        if self.cases.is_empty() {
            return Err(ExperimentError::NoCases);
        }
        for (name, phase) in [("phase1", &self.phase1), ("phase2", &self.phase2)] {
            if phase.stability_window == 0 || phase.max_steps == 0 {
                return Err(ExperimentError::Phase(name));
            }
        }
        for case in &self.cases {
            case_tasks(catalog, case)?;
        }
        Ok(())
    }
}

impl Default for ExperimentConfig {
    fn default() -> Self {
        Self::report()
    }
}

/// Why an experiment cannot run.
#[derive(Debug, thiserror::Error)]
pub enum ExperimentError {
    /// A case was asked for that the configuration does not define.
    #[error("unknown case {0}; the configuration defines its cases (the report's are 1, 2 and 3)")]
    UnknownCase(u8),
    /// Zero runs.
    #[error("an experiment needs at least one run per case")]
    NoRuns,
    /// No cases.
    #[error("an experiment needs at least one case")]
    NoCases,
    /// A phase that could never end or never start.
    #[error("{0}: the stability window and the step limit must be ≥ 1")]
    Phase(&'static str),
    /// A variation names a base task that is not in the catalog.
    #[error("case {case}: no catalog task {base:?} to vary")]
    UnknownBase {
        /// The case.
        case: u8,
        /// The base task id.
        base: String,
    },
    /// A variation bases a training family on a generalisation scenario, which no training
    /// may see (`eval-generalise` measures what carries to contexts never practised).
    #[error("case {case}: {base} is a generalisation scenario, held out of every training")]
    HeldOutBase {
        /// The case.
        case: u8,
        /// The base task id.
        base: String,
    },
    /// A variation names an object its base task does not have.
    #[error("case {case}: task {base} has no object {object:?}")]
    UnknownObject {
        /// The case.
        case: u8,
        /// The base task id.
        base: String,
        /// The object.
        object: String,
    },
    /// A variation trains on nothing.
    #[error("case {case}: family {family} has no training values")]
    NoTraining {
        /// The case.
        case: u8,
        /// The family.
        family: String,
    },
    /// The domain's hand-coded rules cannot be read.
    #[error("{0}")]
    HandCoded(String),
    /// Invalid hyper-parameters.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// Learning failed.
    #[error(transparent)]
    Learning(#[from] LearningError),
    /// Evaluation failed.
    #[error(transparent)]
    Evaluate(#[from] EvaluateError),
    /// A task could not be presented under fresh names (a defect in the catalog or a family).
    #[error(transparent)]
    Task(#[from] crate::task::TaskError),
    /// A learning curve could not be measured.
    #[error(transparent)]
    Curve(#[from] CurveError),
}

/// The tasks of one case: the second phase's training families and the `new` group.
#[derive(Debug, Clone)]
pub struct CaseTasks {
    /// Per family, its training scenarios.
    pub training: Vec<Vec<Task>>,
    /// The seven evaluation instances: new simple ones, the held-out scenarios, new tasks.
    pub new_group: Vec<Task>,
}

fn vary(
    catalog: &Catalog,
    case: u8,
    v: &Variation,
    value: &str,
    id: String,
    set: TaskSet,
) -> Result<Task, ExperimentError> {
    let base = catalog.get(&v.base).ok_or_else(|| ExperimentError::UnknownBase { case, base: v.base.clone() })?;
    if base.set == TaskSet::EvalGeneralise {
        return Err(ExperimentError::HeldOutBase { case, base: v.base.clone() });
    }
    let changes: BTreeMap<String, Features> =
        v.objects.iter().map(|o| (o.clone(), Features::new([(v.attribute.clone(), value.to_owned())]))).collect();
    let environment = base.environment.with_features(&changes).map_err(|_| ExperimentError::UnknownObject {
        case,
        base: v.base.clone(),
        object: v.objects.iter().find(|o| base.environment.index_of(o).is_none()).cloned().unwrap_or_default(),
    })?;
    let domain = environment.world().shared_domain().clone();
    let mut spec = EnvironmentSpec::from(environment);
    for (n, distractor) in v.distractors.iter().enumerate() {
        let unknown = || ExperimentError::UnknownObject { case, base: v.base.clone(), object: distractor.like.clone() };
        let like = spec.objects.iter().find(|o| o.name == distractor.like).ok_or_else(unknown)?;
        let mut features = like.features.clone();
        for (attribute, value) in distractor.differs.iter() {
            features.set(attribute, value);
        }
        let mobility = distractor.mobility.clone().unwrap_or_else(|| like.mobility.clone());
        spec.objects.push(ObjectSpec { name: format!("Distractor{}", n + 1), features, mobility });
    }
    let task = Task { id, set, case: Some(case), ..base.clone() };
    Ok(Task::new(
        task.id,
        task.set,
        task.kind,
        task.case,
        task.demonstration,
        Environment::in_domain(domain, spec).map_err(|source| crate::task::TaskError::Environment {
            task: v.family.clone(),
            which: "imitator",
            source,
        })?,
        task.reward,
    )?)
}

/// Builds the tasks of one case from the catalog.
pub fn case_tasks(catalog: &Catalog, case: &CaseConfig) -> Result<CaseTasks, ExperimentError> {
    let mut training = Vec::new();
    let mut held_out = Vec::new();
    for v in &case.variations {
        if v.train.is_empty() {
            return Err(ExperimentError::NoTraining { case: case.id, family: v.family.clone() });
        }
        let family: Vec<Task> = v
            .train
            .iter()
            .map(|value| {
                let id = format!("{}-{}", v.family, value.to_lowercase());
                vary(catalog, case.id, v, value, id, TaskSet::Complex)
            })
            .collect::<Result<_, _>>()?;
        training.push(family);
        for value in &v.test {
            let id = format!("eval-{}-{}", v.family, value.to_lowercase());
            held_out.push(vary(catalog, case.id, v, value, id, TaskSet::EvalComplex)?);
        }
    }
    let mut new_group: Vec<Task> = catalog.set(TaskSet::EvalSimple).into_iter().cloned().collect();
    new_group.extend(held_out);
    new_group.extend(catalog.set(TaskSet::EvalNew).into_iter().cloned());
    Ok(CaseTasks { training, new_group })
}

/// Mean reward/best per group for one distance function.
pub type GroupScores = BTreeMap<String, f64>;

/// Everything one run produced.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunResult {
    /// The case.
    pub case: u8,
    /// The run's index within the case.
    pub run: usize,
    /// The run's seed.
    pub seed: u64,
    /// Per distance (`random`, `1st`, `2nd`, `hand-coded`), mean reward/best per group, on
    /// the run's evaluation instances.
    pub scores: BTreeMap<String, GroupScores>,
    /// Per distance, each unambiguous instance's reward/best.
    pub instances: BTreeMap<String, BTreeMap<String, f64>>,
    /// The run's evaluation instances left out as ambiguous.
    pub ambiguous: Vec<String>,
    /// The first phase.
    pub phase1: PhaseOutcome,
    /// The second phase.
    pub phase2: PhaseOutcome,
    /// Whether the second phase ended by the stability criterion.
    pub stable: bool,
    /// The learner's counters at the end.
    pub counters: Counters,
    /// Distance targets gathered.
    pub n_targets: usize,
    /// Wall time of the run in seconds (not reproducible, unlike everything else).
    pub seconds: f64,
    /// The network after the second phase (written by `--out`, not part of the JSON report).
    #[serde(skip)]
    pub network: Option<DistanceNetwork>,
    /// The learning curve, where it was asked for.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub curve: Option<LearningCurve>,
}

/// What the protocol reports while it runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Progress {
    /// A run entered a phase.
    Phase {
        /// The case.
        case: u8,
        /// The run.
        run: usize,
        /// 1 or 2.
        phase: u8,
    },
    /// A run finished.
    RunDone {
        /// Runs finished so far.
        done: usize,
        /// Runs in all.
        total: usize,
    },
}

fn run_seed(seed: u64, case: u8, run: usize) -> u64 {
    let mut z = seed ^ (u64::from(case) << 56) ^ (run as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// Group means and each instance's reward/best for one distance function.
fn group_scores(
    groups: &[(Group, Vec<Task>)],
    distance: &dyn DistanceFunction,
    agent: &AgentSpec,
    config: &LearningConfig,
) -> Result<Scored, ExperimentError> {
    let mut scores = GroupScores::new();
    let mut instances = BTreeMap::new();
    let mut ambiguous = Vec::new();
    for (group, tasks) in groups {
        if tasks.is_empty() {
            // A catalog without such instances (another domain's has no feature-decided
            // group): no score, printed as "–", rather than a mean of nothing.
            continue;
        }
        let refs: Vec<&Task> = tasks.iter().collect();
        let summary = evaluate_tasks(&refs, agent, distance, &config.planner())?;
        scores.insert(group.name().to_owned(), summary.normalized_mean);
        // Ambiguous instances are a coin flip for every distance: reported apart, never
        // counted as learned or failed.
        for instance in summary.instances {
            if instance.ambiguous {
                ambiguous.push(instance.id);
            } else {
                instances.insert(instance.id, instance.normalized);
            }
        }
    }
    Ok((scores, instances, ambiguous))
}

/// One distance's group means, its unambiguous instances' reward/best, and the ambiguous
/// instances' ids.
type Scored = (GroupScores, BTreeMap<String, f64>, Vec<String>);

/// Salt that gives a run's naming of training scenarios a stream of its own.
const TRAINING_NAMES: u64 = 0x6e61_6d65_7472_6169;

/// One run of the curriculum.
pub fn run_once(
    catalog: &Catalog,
    config: &ExperimentConfig,
    case: &CaseConfig,
    run: usize,
    seed: u64,
    curves: bool,
    progress: &(dyn Fn(Progress) + Sync),
) -> Result<RunResult, ExperimentError> {
    let started = Instant::now();
    let tasks = case_tasks(catalog, case)?;
    let domain = catalog.domain();
    let agent = AgentSpec::imitator_in(domain);
    let hand_coded = HandCodedDistance::for_domain(domain).map_err(ExperimentError::HandCoded)?;
    let mut learner = Learner::new(agent.clone(), config.learning.clone(), seed)?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed.rotate_left(17) ^ 0x00c0_ffee);
    let mut naming = ChaCha8Rng::seed_from_u64(seed ^ TRAINING_NAMES);
    let groups = evaluation_groups(catalog, &tasks.new_group, config.names, seed)?;
    let mut scores = BTreeMap::new();
    let mut instances = BTreeMap::new();
    let mut ambiguous = Vec::new();
    let mut record = |name: &str, (groups, each, left_out): Scored| {
        scores.insert(name.to_owned(), groups);
        instances.insert(name.to_owned(), each);
        // Ambiguity is the instance's, whatever the distance: every evaluation finds the same.
        ambiguous = left_out;
    };
    record("random", group_scores(&groups, &RandomDistance::new(seed), &agent, &config.learning)?);
    record("hand-coded", group_scores(&groups, &hand_coded, &agent, &config.learning)?);

    let simple: Vec<Vec<Task>> = catalog
        .set(TaskSet::Simple)
        .into_iter()
        .map(|t| config.names.present(t, &mut naming).map(|t| vec![t]))
        .collect::<Result<_, _>>()?;
    let training: Vec<Vec<Task>> = tasks
        .training
        .iter()
        .map(|family| family.iter().map(|t| config.names.present(t, &mut naming)).collect())
        .collect::<Result<_, _>>()?;
    let probe =
        if curves { Some(CurveProbe::new(&simple, &training, &agent, config.learning.planner())?) } else { None };
    let mut recorder = CurveRecorder::new(probe);
    recorder.observe(&learner, 1);

    progress(Progress::Phase { case: case.id, run, phase: 1 });
    let phase1 = run_phase(&mut learner, &simple, &config.phase1, &mut rng, |_, l| recorder.observe(l, 1))?;
    record("1st", group_scores(&groups, learner.network(), &agent, &config.learning)?);

    progress(Progress::Phase { case: case.id, run, phase: 2 });
    recorder.begin_phase2(&learner);
    let phase2 = run_phase(&mut learner, &training, &config.phase2, &mut rng, |_, l| recorder.observe(l, 2))?;
    let curve = recorder.finish(&learner)?;
    record("2nd", group_scores(&groups, learner.network(), &agent, &config.learning)?);
    Ok(RunResult {
        case: case.id,
        run,
        seed,
        scores,
        instances,
        ambiguous,
        phase1,
        phase2,
        stable: phase2.stable,
        counters: learner.counters(),
        n_targets: learner.n_targets(),
        seconds: started.elapsed().as_secs_f64(),
        network: Some(learner.network().clone()),
        curve,
    })
}

/// Mean ± standard deviation of reward/best per distance and group, over some runs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Aggregate {
    /// How many runs.
    pub n_runs: usize,
    /// distance → group → (mean, std).
    pub scores: BTreeMap<String, BTreeMap<String, (f64, f64)>>,
    /// Table 4.1: mean practical experiences per run.
    pub mean_practical_experiences: f64,
    /// Table 4.1: the most derivation rounds of one improvement, over the runs.
    pub max_derivations: u64,
    /// Table 4.1: the most SCG epochs of one improvement, over the runs.
    pub max_updates: u64,
}

/// The protocol's result.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ExperimentReport {
    /// The experiment's seed.
    pub seed: u64,
    /// Every run, in case and run order.
    pub runs: Vec<RunResult>,
    /// Over all runs.
    pub all: Aggregate,
    /// Over the stable runs.
    pub stable: Aggregate,
    /// Per case, over all runs and over the stable runs.
    pub per_case: BTreeMap<u8, (Aggregate, Aggregate)>,
    /// Our feature-decided scenarios: in how many (scenario, run) pairs the 2nd-step network
    /// earned at least 0.95 of what Hand-coded earned, of how many.
    pub decided_pairs: (usize, usize),
    /// In how many runs the 2nd-step network earned the best reward on simple-14 (push the
    /// toy into the corner with a second object beside it); absent (and not printed) for a
    /// catalog without simple-14, such as another domain's.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub simple_14_learned: Option<usize>,
    /// In how many runs the 2nd-step network earned at least 0.95 of Hand-coded's mean
    /// reward/best in each of the report's groups (simple, complex, new), ambiguous
    /// instances left out.
    pub runs_near_hand_coded: usize,
    /// The instances left out of every score as ambiguous ([`crate::evaluate::ambiguous`]),
    /// in any run.
    pub ambiguous: Vec<String>,
    /// Wall time in seconds.
    pub seconds: f64,
    /// Threads used.
    pub threads: usize,
}

/// Of the runs' instances of one group, how many the 2nd-step network played to at least
/// `fraction` of Hand-coded's reward/best, and how many there were.
pub fn pairs_near_hand_coded(runs: &[RunResult], group: &[&Task], fraction: f64) -> (usize, usize) {
    let mut met = 0;
    let mut all = 0;
    for run in runs {
        let (Some(learned), Some(hand)) = (run.instances.get("2nd"), run.instances.get("hand-coded")) else { continue };
        for task in group {
            if let (Some(l), Some(h)) = (learned.get(&task.id), hand.get(&task.id)) {
                all += 1;
                met += usize::from(*l + 1e-9 >= fraction * h);
            }
        }
    }
    (met, all)
}

/// Whether a run's 2nd-step network earned at least `fraction` of Hand-coded's mean
/// reward/best in each of the report's three groups.
fn near_hand_coded(run: &RunResult, fraction: f64) -> bool {
    let (Some(learned), Some(hand)) = (run.scores.get("2nd"), run.scores.get("hand-coded")) else { return false };
    [Group::Simple, Group::Complex, Group::New].iter().all(|group| {
        match (learned.get(group.name()), hand.get(group.name())) {
            (Some(l), Some(h)) => *l + 1e-9 >= fraction * h,
            _ => false,
        }
    })
}

/// Aggregates runs.
pub fn aggregate(runs: &[&RunResult]) -> Aggregate {
    let mut scores: BTreeMap<String, BTreeMap<String, (f64, f64)>> = BTreeMap::new();
    let distances = ["random", "1st", "2nd", "hand-coded"];
    for distance in distances {
        let mut per_group = BTreeMap::new();
        for group in Group::ALL {
            let values: Vec<f64> =
                runs.iter().filter_map(|r| r.scores.get(distance).and_then(|g| g.get(group.name())).copied()).collect();
            if !values.is_empty() || runs.is_empty() {
                per_group.insert(group.name().to_owned(), mean_std(&values));
            }
        }
        scores.insert(distance.to_owned(), per_group);
    }
    let experiences: Vec<f64> = runs.iter().map(|r| r.counters.practical_experiences as f64).collect();
    Aggregate {
        n_runs: runs.len(),
        scores,
        mean_practical_experiences: mean_std(&experiences).0,
        max_derivations: runs.iter().map(|r| r.counters.max_derivations).max().unwrap_or(0),
        max_updates: runs.iter().map(|r| r.counters.max_updates).max().unwrap_or(0),
    }
}

/// Every task a run practises or is scored on is one the domain's imitator can finish:
/// said before any learning starts (an impossible task of another domain's catalog would
/// otherwise fail a run minutes in).
fn check_capable(catalog: &Catalog, config: &ExperimentConfig) -> Result<(), ExperimentError> {
    let agent = AgentSpec::imitator_in(catalog.domain());
    let check = |task: &Task| {
        crate::planner::Imitation::new(task, &agent).map(|_| ()).map_err(|e| ExperimentError::Learning(e.into()))
    };
    for task in catalog.tasks().iter().filter(|t| t.set != TaskSet::EvalGeneralise) {
        check(task)?;
    }
    for case in &config.cases {
        let tasks = case_tasks(catalog, case)?;
        for task in tasks.training.iter().flatten().chain(&tasks.new_group) {
            check(task)?;
        }
    }
    Ok(())
}

/// Runs the whole protocol on `threads` threads.
pub fn run_experiment(
    catalog: &Catalog,
    config: &ExperimentConfig,
    seed: u64,
    threads: usize,
    curves: bool,
    progress: &(dyn Fn(Progress) + Sync),
) -> Result<ExperimentReport, ExperimentError> {
    config.validate(catalog)?;
    check_capable(catalog, config)?;
    let started = Instant::now();
    let jobs: Vec<(&CaseConfig, usize)> =
        config.cases.iter().flat_map(|case| (0..config.runs).map(move |run| (case, run))).collect();
    let results: Mutex<Vec<Option<Result<RunResult, ExperimentError>>>> =
        Mutex::new((0..jobs.len()).map(|_| None).collect());
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let threads = threads.clamp(1, jobs.len().max(1));
    std::thread::scope(|scope| {
        for _ in 0..threads {
            scope.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::SeqCst);
                    let Some(&(case, run)) = jobs.get(i) else { break };
                    let result = run_once(catalog, config, case, run, run_seed(seed, case.id, run), curves, progress);
                    let failed = result.is_err();
                    if let Ok(mut slots) = results.lock() {
                        slots[i] = Some(result);
                    }
                    let finished = done.fetch_add(1, Ordering::SeqCst) + 1;
                    progress(Progress::RunDone { done: finished, total: jobs.len() });
                    if failed {
                        // Stop handing out work: the experiment fails as a whole.
                        next.store(jobs.len(), Ordering::SeqCst);
                    }
                }
            });
        }
    });
    let slots = results.into_inner().unwrap_or_else(std::sync::PoisonError::into_inner);
    let mut runs = Vec::with_capacity(jobs.len());
    for slot in slots.into_iter().flatten() {
        runs.push(slot?);
    }

    let all_refs: Vec<&RunResult> = runs.iter().collect();
    let stable_refs: Vec<&RunResult> = runs.iter().filter(|r| r.stable).collect();
    let decided_pairs = pairs_near_hand_coded(&runs, &catalog.decided_group(), 0.95);
    let simple_14_learned = catalog.get("simple-14").is_some().then(|| {
        runs.iter()
            .filter(|r| r.instances.get("2nd").and_then(|i| i.get("simple-14")).is_some_and(|v| *v > 1.0 - 1e-9))
            .count()
    });
    let runs_near_hand_coded = runs.iter().filter(|r| near_hand_coded(r, 0.95)).count();
    let ambiguous: Vec<String> =
        runs.iter().flat_map(|r| r.ambiguous.iter().cloned()).collect::<BTreeSet<_>>().into_iter().collect();
    let per_case = config
        .cases
        .iter()
        .map(|case| {
            let of_case: Vec<&RunResult> = runs.iter().filter(|r| r.case == case.id).collect();
            let stable: Vec<&RunResult> = of_case.iter().copied().filter(|r| r.stable).collect();
            (case.id, (aggregate(&of_case), aggregate(&stable)))
        })
        .collect();
    Ok(ExperimentReport {
        seed,
        all: aggregate(&all_refs),
        stable: aggregate(&stable_refs),
        per_case,
        runs,
        decided_pairs,
        simple_14_learned,
        runs_near_hand_coded,
        ambiguous,
        seconds: started.elapsed().as_secs_f64(),
        threads,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_cases_hold_out_the_catalogs_evaluation_instances() {
        let catalog = Catalog::builtin();
        let config = ExperimentConfig::report();
        for case in &config.cases {
            let tasks = case_tasks(catalog, case).expect("builds");
            let mut ours: Vec<(String, Vec<crate::world::ObjectSpec>)> =
                tasks.new_group.iter().map(|t| (t.id.clone(), t.environment.objects().to_vec())).collect();
            let mut catalogs: Vec<(String, Vec<crate::world::ObjectSpec>)> =
                catalog.new_group(case.id).iter().map(|t| (t.id.clone(), t.environment.objects().to_vec())).collect();
            ours.sort_by(|a, b| a.0.cmp(&b.0));
            catalogs.sort_by(|a, b| a.0.cmp(&b.0));
            assert_eq!(ours, catalogs, "case {}", case.id);
            let trained: usize = tasks.training.iter().map(Vec::len).sum();
            assert!(trained >= 12, "case {}: {trained}", case.id);
        }
    }

    #[test]
    fn a_family_may_add_a_distractor_that_shares_the_varied_attribute() {
        let catalog = Catalog::builtin();
        let mut case = ExperimentConfig::report().cases[0].clone();
        case.variations[0].distractors =
            vec![Distractor { like: "ObjA".into(), differs: Features::new([("color", "RED")]), mobility: None }];
        let tasks = case_tasks(catalog, &case).expect("builds");
        let metal = tasks.training[0].iter().find(|t| t.id == "trash-metal").expect("a scenario");
        let distractor = metal.environment.objects().iter().find(|o| o.name == "Distractor1").expect("added");
        assert_eq!(distractor.features, Features::new([("color", "RED"), ("texture", "METAL")]));
        assert_eq!(distractor.mobility, "carriable");
        // Binning it is harm: it plays no demonstrated part.
        let agent = AgentSpec::imitator();
        let d = metal.environment.index_of("Distractor1").expect("an object");
        let bin = metal.environment.index_of("Trashcan").expect("an object");
        use crate::world::reference::Action as R;
        let act = |a: R| crate::world::household::action(&a).expect("a household action");
        let binned = [act(R::Move(d)), act(R::Grab(d)), act(R::Move(bin)), act(R::Drop)];
        assert!(metal.execute(&agent, &binned).expect("executes").score.harm > 0.0);
    }

    #[test]
    fn invalid_protocols_are_refused() {
        let catalog = Catalog::builtin();
        let mut config = ExperimentConfig::quick();
        assert!(matches!(config.select_cases(&[4]), Err(ExperimentError::UnknownCase(4))));
        let none = ExperimentConfig { runs: 0, ..ExperimentConfig::quick() };
        assert!(matches!(none.validate(catalog), Err(ExperimentError::NoRuns)));
        let mut bad = ExperimentConfig::quick();
        bad.learning.gamma = 1.5;
        assert!(matches!(bad.validate(catalog), Err(ExperimentError::Config(_))));
        let mut unknown = ExperimentConfig::quick();
        unknown.cases[0].variations[0].objects = vec!["Lamp".into()];
        assert!(matches!(unknown.validate(catalog), Err(ExperimentError::UnknownObject { .. })));
        let held_out = *catalog.set(TaskSet::EvalGeneralise).first().expect("a generalisation scenario");
        let mut generalise = ExperimentConfig::quick();
        generalise.cases[0].variations[0].base = held_out.id.clone();
        generalise.cases[0].variations[0].objects = vec![];
        assert!(matches!(generalise.validate(catalog), Err(ExperimentError::HeldOutBase { .. })));
    }
}
