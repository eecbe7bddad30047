//! Evaluation of a distance function on the report's groups of instances (§5.4, Fig. 5.5–5.8).
//!
//! Each instance is planned with the distance, the policy is executed in the simulator, and
//! its reward is compared with the best reward any action sequence earns there
//! ([`crate::task::best`]). The report plots `reward / best` per instance; we report both
//! that ratio and the raw reward.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use crate::distance::DistanceFunction;
use crate::planner::{Imitation, ImitationError, PlannerConfig};
use crate::task::Task;
use crate::task::catalog::Catalog;
use crate::task::{ExecuteError, TaskError, TaskSet};
use crate::world::AgentSpec;

/// The three evaluation groups of the report's figures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Group {
    /// The 27 simple instances.
    Simple,
    /// The 14 complex instances.
    Complex,
    /// The 7 evaluation instances of one case.
    New,
    /// Our scenarios that only features decide ([`Catalog::decided_group`]).
    Decided,
    /// Our scenarios of generalisation across contexts ([`Catalog::generalise_group`]).
    /// Not in [`Group::ALL`]: the experiment's runs do not evaluate it; `imitate evaluate`
    /// does (see [`generalisation_group`]).
    Generalise,
}

impl Group {
    /// Every group: the report's figures' three, then ours.
    pub const ALL: [Group; 4] = [Group::Simple, Group::Complex, Group::New, Group::Decided];

    /// The group's name.
    pub const fn name(self) -> &'static str {
        match self {
            Group::Simple => "simple",
            Group::Complex => "complex",
            Group::New => "new",
            Group::Decided => "decided",
            Group::Generalise => "generalise",
        }
    }

    /// The group's instances for one case of Tables 5.1/5.2.
    pub fn tasks(self, catalog: &Catalog, case: u8) -> Vec<&Task> {
        match self {
            Group::Simple => catalog.set(TaskSet::Simple),
            Group::Complex => catalog.set(TaskSet::Complex),
            Group::New => catalog.new_group(case),
            Group::Decided => catalog.decided_group(),
            Group::Generalise => catalog.generalise_group(),
        }
    }
}

/// How the imitator's objects are named in the tasks an evaluation or experiment presents.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Names {
    /// Every training scenario and evaluation instance gets fresh names and a shuffled object
    /// order, drawn from a seed, so that only features and relations can tell which object
    /// plays which part (DESIGN.md, *Correspondence*).
    #[default]
    Fresh,
    /// The catalog's names and order, the demonstrator's own: only to compare.
    Given,
}

impl Names {
    /// The task as presented under this naming.
    pub fn present(self, task: &Task, rng: &mut ChaCha8Rng) -> Result<Task, TaskError> {
        match self {
            Names::Fresh => task.with_fresh_names(rng),
            Names::Given => Ok(task.clone()),
        }
    }
}

/// Salt that gives the naming of evaluation instances a stream of its own.
const EVALUATION_NAMES: u64 = 0x6e61_6d65_6576_616c;

/// The evaluation instances: the report's three groups (with `new_group` as the new one),
/// presented as `names` says from a generator seeded by `seed`, and our feature-decided
/// scenarios, which are written with misleading names and evaluated as written.
pub fn evaluation_groups(
    catalog: &Catalog,
    new_group: &[Task],
    names: Names,
    seed: u64,
) -> Result<Vec<(Group, Vec<Task>)>, TaskError> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ EVALUATION_NAMES);
    let mut present = |tasks: Vec<&Task>| -> Result<Vec<Task>, TaskError> {
        tasks.into_iter().map(|t| names.present(t, &mut rng)).collect()
    };
    Ok(vec![
        (Group::Simple, present(Group::Simple.tasks(catalog, 1))?),
        (Group::Complex, present(Group::Complex.tasks(catalog, 1))?),
        (Group::New, present(new_group.iter().collect())?),
        (Group::Decided, catalog.decided_group().into_iter().cloned().collect()),
    ])
}

/// Salt that gives the naming of the generalisation scenarios a stream of their own, so
/// that adding them changes no other group's names.
const GENERALISATION_NAMES: u64 = 0x6e61_6d65_6765_6e65;

/// The generalisation scenarios ([`Group::Generalise`]), presented as `names` says from a
/// generator of their own seeded by `seed`: under fresh names and a shuffled order by
/// default, so that what decides is what the demonstration shows, not how a world is written.
pub fn generalisation_group(catalog: &Catalog, names: Names, seed: u64) -> Result<Vec<Task>, TaskError> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ GENERALISATION_NAMES);
    catalog.generalise_group().into_iter().map(|t| names.present(t, &mut rng)).collect()
}

/// How one instance went.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct InstanceResult {
    /// The task id.
    pub id: String,
    /// The reward the policy earned.
    pub reward: f64,
    /// The best reward achievable.
    pub best: f64,
    /// `reward / best`, clipped to the report's axis [−0.2, 1.2].
    pub normalized: f64,
    /// The policy, as actions.
    pub actions: Vec<String>,
    /// Whether no distance can tell the instance's best policy from a worse one
    /// ([`ambiguous`]): such an instance is reported apart and left out of the group's means.
    pub ambiguous: bool,
}

/// Mean and spread of one group, over its unambiguous instances.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GroupSummary {
    /// How many unambiguous instances the means are over.
    pub n: usize,
    /// How many instances are ambiguous and left out of the means.
    pub n_ambiguous: usize,
    /// Mean reward.
    pub mean: f64,
    /// Standard deviation of the reward (population).
    pub std: f64,
    /// Mean of the best reward achievable on each instance.
    pub best: f64,
    /// Mean of `reward / best` (the report's axis).
    pub normalized_mean: f64,
    /// Standard deviation of `reward / best`.
    pub normalized_std: f64,
    /// Each instance.
    pub instances: Vec<InstanceResult>,
}

/// Why an evaluation could not be done.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EvaluateError {
    /// Planning failed on an instance.
    #[error(transparent)]
    Imitation(#[from] ImitationError),
    /// The task is too large for the exhaustive search of its best reward, so a reward
    /// cannot be put on the report's 0..1 axis.
    #[error("task {0}: its best reward is unknown (too many reachable states), so it cannot be evaluated against it")]
    BestUnknown(String),
    /// A planned policy could not be executed (a planner defect).
    #[error("task {task}: {source}")]
    Execute {
        /// The task id.
        task: String,
        /// Why.
        source: ExecuteError,
    },
}

/// Mean and population standard deviation.
pub fn mean_std(values: &[f64]) -> (f64, f64) {
    if values.is_empty() {
        return (0.0, 0.0);
    }
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n;
    (mean, var.sqrt())
}

/// Plans, executes and scores one instance.
pub fn evaluate_task(
    task: &Task,
    agent: &AgentSpec,
    distance: &dyn DistanceFunction,
    config: &PlannerConfig,
) -> Result<InstanceResult, EvaluateError> {
    let imitation = Imitation::new(task, agent)?;
    let best = imitation.best_reward().ok_or_else(|| EvaluateError::BestUnknown(task.id.clone()))?;
    let plan = imitation.plan(distance, config)?;
    let execution = task
        .execute(agent, &plan.actions)
        .map_err(|source| EvaluateError::Execute { task: task.id.clone(), source })?;
    let reward = execution.score.reward;
    Ok(InstanceResult {
        id: task.id.clone(),
        reward,
        best,
        normalized: normalize(reward, best),
        actions: plan.actions.iter().map(|a| a.named(&task.environment).to_string()).collect(),
        ambiguous: ambiguous(task, agent),
    })
}

/// Whether the imitator's world has two objects that no distance can tell apart (alike in
/// every feature and in the relation they start in, so every state pair that shows one
/// could show the other) while the reward does: exchanging them in a best policy gives a
/// policy that still executes but earns less.
///
/// Such an instance is a coin flip for any distance function, learned or hand-coded: which
/// of the two A* takes is settled by a tie, not by anything the demonstration shows
/// (DESIGN.md, *Correspondence*; the report's simple-15, -16 and -20, where the futon and
/// the sofa look and start alike). Objects that look alike but play the same part (two
/// pieces of trash) or that only one action can move (the futon, not the sofa, can be
/// grabbed) do not make an instance ambiguous.
pub fn ambiguous(task: &Task, agent: &AgentSpec) -> bool {
    let env = &task.environment;
    let start = task.start_observation();
    let objects = env.objects();
    let look = |i: usize| {
        let name = &objects[i].name;
        (start.relation(name), &objects[i].features)
    };
    let twins: Vec<(usize, usize)> = (0..objects.len())
        .flat_map(|a| (a + 1..objects.len()).map(move |b| (a, b)))
        .filter(|&(a, b)| look(a).0.is_some() && look(a) == look(b))
        .collect();
    if twins.is_empty() {
        return false;
    }
    let Ok(best) = crate::task::best::best_reward(task, agent) else { return false };
    let Ok(actions) = best.actions.iter().map(|a| a.resolve(env)).collect::<Result<Vec<_>, _>>() else {
        return false;
    };
    twins.into_iter().any(|(a, b)| {
        let swapped: Vec<_> = actions.iter().map(|action| action.swap_objects(a, b)).collect();
        task.execute(agent, &swapped).is_ok_and(|e| e.score.reward + 1e-9 < best.reward)
    })
}

/// `reward / best` on the report's axis, clipped to [−0.2, 1.2]; 0 when nothing can be earned.
pub fn normalize(reward: f64, best: f64) -> f64 {
    if best <= 0.0 { 0.0 } else { (reward / best).clamp(-0.2, 1.2) }
}

/// Evaluates a distance on a list of instances.
pub fn evaluate_tasks(
    tasks: &[&Task],
    agent: &AgentSpec,
    distance: &dyn DistanceFunction,
    config: &PlannerConfig,
) -> Result<GroupSummary, EvaluateError> {
    let instances: Vec<InstanceResult> =
        tasks.iter().map(|t| evaluate_task(t, agent, distance, config)).collect::<Result<_, _>>()?;
    let counted: Vec<&InstanceResult> = instances.iter().filter(|i| !i.ambiguous).collect();
    let rewards: Vec<f64> = counted.iter().map(|i| i.reward).collect();
    let normalized: Vec<f64> = counted.iter().map(|i| i.normalized).collect();
    let (mean, std) = mean_std(&rewards);
    let (normalized_mean, normalized_std) = mean_std(&normalized);
    let best = mean_std(&counted.iter().map(|i| i.best).collect::<Vec<_>>()).0;
    let n_ambiguous = instances.len() - counted.len();
    Ok(GroupSummary { n: counted.len(), n_ambiguous, mean, std, best, normalized_mean, normalized_std, instances })
}

#[cfg(test)]
#[expect(clippy::float_cmp, reason = "the values compared are sums of small integers, exact in f64")]
mod tests {
    use super::*;
    use crate::distance::{HandCodedDistance, RandomDistance};

    #[test]
    fn the_hand_coded_distance_reaches_the_best_reward_on_every_group() {
        let catalog = Catalog::builtin();
        let agent = AgentSpec::imitator();
        for case in 1..=3 {
            for group in Group::ALL {
                let summary = evaluate_tasks(
                    &group.tasks(catalog, case),
                    &agent,
                    &HandCodedDistance::new(),
                    &PlannerConfig::default(),
                )
                .expect("plans");
                for instance in summary.instances.iter().filter(|i| !i.ambiguous) {
                    assert_eq!(instance.reward, instance.best, "case {case} {}: {:?}", instance.id, instance.actions);
                }
                let ambiguous: Vec<&str> =
                    summary.instances.iter().filter(|i| i.ambiguous).map(|i| i.id.as_str()).collect();
                let expected: &[&str] = if group == Group::Simple { &AMBIGUOUS } else { &[] };
                assert_eq!(ambiguous, expected, "case {case} {}", group.name());
            }
        }
    }

    /// The three single-step instances whose demonstration cannot say which of two objects
    /// it shows: the demonstrator walks to a WHITE/COTTON object while the other one (the
    /// futon and the sofa, which look alike) stands away, and both started away.
    const AMBIGUOUS: [&str; 3] = ["simple-15", "simple-16", "simple-20"];

    #[test]
    fn the_hand_coded_distance_needs_no_names_nor_order() {
        use rand::SeedableRng;
        let catalog = Catalog::builtin();
        let agent = AgentSpec::imitator();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        for _ in 0..10 {
            // The generalisation scenarios include some that Hand-coded's rules cannot do
            // (tests/integration/generalise.rs says which and why).
            for task in catalog.tasks().iter().filter(|t| t.set != TaskSet::EvalGeneralise) {
                let renamed = task.with_fresh_names(&mut rng).expect("renamed");
                let result = evaluate_task(&renamed, &agent, &HandCodedDistance::new(), &PlannerConfig::default())
                    .expect("plans");
                assert_eq!(result.ambiguous, AMBIGUOUS.contains(&task.id.as_str()), "{}", task.id);
                if !result.ambiguous {
                    assert_eq!(
                        result.reward, result.best,
                        "{}: {:?} in {:?}",
                        task.id, result.actions, renamed.environment
                    );
                }
            }
        }
    }

    #[test]
    fn where_two_objects_look_and_started_alike_the_demonstration_cannot_say_which_it_shows() {
        use crate::world::{Action, simulator};
        let catalog = Catalog::builtin();
        for id in AMBIGUOUS {
            let task = catalog.get(id).expect("catalog task");
            let env = &task.environment;
            let [futon, sofa] = ["Futon1", "Sofa1"].map(|n| env.index_of(n).expect("an object"));
            let start = env.start();
            let move_to = |t| crate::world::household::action(&crate::world::reference::Action::Move(t)).expect("move");
            let to = |target| simulator::step(env, start, &move_to(target)).expect("applicable");
            let (at_futon, at_sofa) = (to(futon), to(sofa));
            // Every distance sees the same pair either way; only the reward tells them apart.
            assert_eq!(task.internal_scene(&at_futon), task.internal_scene(&at_sofa), "{id}");
            let agent = AgentSpec::imitator();
            let reward = |actions: &[Action]| task.execute(&agent, actions).expect("executes").score.reward;
            assert!(reward(&[move_to(futon)]) > reward(&[move_to(sofa)]), "{id}");
        }
    }

    #[test]
    fn the_random_distance_scores_clearly_lower() {
        let catalog = Catalog::builtin();
        let agent = AgentSpec::imitator();
        for group in Group::ALL {
            let tasks = group.tasks(catalog, 1);
            let random =
                evaluate_tasks(&tasks, &agent, &RandomDistance::new(1), &PlannerConfig::default()).expect("plans");
            assert!(random.normalized_mean < 0.8, "{}: {}", group.name(), random.normalized_mean);
        }
    }
}
