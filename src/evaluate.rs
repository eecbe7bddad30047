//! Evaluation of a distance function on the report's groups of instances (§5.4, Fig. 5.5–5.8).
//!
//! Each instance is planned with the distance, the policy is executed in the simulator, and
//! its reward is compared with the best reward any action sequence earns there
//! ([`crate::task::best`]). The report plots `reward / best` per instance; we report both
//! that ratio and the raw reward.

use serde::Serialize;

use crate::distance::DistanceFunction;
use crate::planner::{Imitation, ImitationError, PlannerConfig};
use crate::task::Task;
use crate::task::catalog::Catalog;
use crate::task::{ExecuteError, TaskSet};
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
}

impl Group {
    /// Every group, in the figures' order.
    pub const ALL: [Group; 3] = [Group::Simple, Group::Complex, Group::New];

    /// The group's name.
    pub fn name(self) -> &'static str {
        match self {
            Group::Simple => "simple",
            Group::Complex => "complex",
            Group::New => "new",
        }
    }

    /// The group's instances for one case of Tables 5.1/5.2.
    pub fn tasks(self, catalog: &Catalog, case: u8) -> Vec<&Task> {
        match self {
            Group::Simple => catalog.set(TaskSet::Simple),
            Group::Complex => catalog.set(TaskSet::Complex),
            Group::New => catalog.new_group(case),
        }
    }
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
}

/// Mean and spread of one group.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GroupSummary {
    /// How many instances.
    pub n: usize,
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
    let plan = imitation.plan(distance, config)?;
    let execution = task
        .execute(agent, &plan.actions)
        .map_err(|source| EvaluateError::Execute { task: task.id.clone(), source })?;
    let best = imitation.best_reward();
    let reward = execution.score.reward;
    Ok(InstanceResult {
        id: task.id.clone(),
        reward,
        best,
        normalized: normalize(reward, best),
        actions: plan.actions.iter().map(|a| a.named(&task.environment).to_string()).collect(),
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
    let rewards: Vec<f64> = instances.iter().map(|i| i.reward).collect();
    let normalized: Vec<f64> = instances.iter().map(|i| i.normalized).collect();
    let (mean, std) = mean_std(&rewards);
    let (normalized_mean, normalized_std) = mean_std(&normalized);
    let best = mean_std(&instances.iter().map(|i| i.best).collect::<Vec<_>>()).0;
    Ok(GroupSummary { n: instances.len(), mean, std, best, normalized_mean, normalized_std, instances })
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
                for instance in &summary.instances {
                    assert_eq!(instance.reward, instance.best, "case {case} {}: {:?}", instance.id, instance.actions);
                }
            }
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
