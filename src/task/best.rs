//! The best reward any action sequence of an agent can earn on a task.
//!
//! The report's 0..1 axis divides each reward by this. The search is exhaustive and exact:
//! a reward depends only on the state a policy ends in and on what the policy cost (the
//! scored state is the final one or an earlier visit of the goal, and going on from the goal
//! only adds cost), so Dijkstra's algorithm over the whole reachable state graph, keeping the
//! cheapest way to every state, covers every action sequence of every length. It is bounded
//! by [`MAX_STATES`] reachable states (the report's tasks have under 100), and it stops when
//! its [`Stop`] fires: the service runs it for requests whose clients may leave.

use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap};

use serde::Serialize;

use super::Task;
use crate::planner::{STOP_CHECK_INTERVAL, Stop, StopReason};
use crate::world::{Action, AgentSpec, NamedAction, Observation, WorldState, simulator};

/// The most reachable states the search visits before giving up.
pub const MAX_STATES: usize = 100_000;

/// The best an agent can do on a task.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BestReward {
    /// The best reward (task score − harm − action cost).
    pub reward: f64,
    /// One cheapest action sequence that earns it.
    pub actions: Vec<NamedAction>,
    /// The best task score reachable at any cost; below the task's full score when the agent
    /// lacks actions the task needs.
    pub best_task_score: f64,
    /// How many states are reachable.
    pub reachable_states: usize,
}

/// Why the best reward could not be found.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BestError {
    /// The reachable state graph is larger than [`MAX_STATES`].
    #[error("task {task}: more than {MAX_STATES} reachable states; the exhaustive search gives up")]
    TooLarge {
        /// The task id.
        task: String,
    },
    /// The search's [`Stop`] fired before it was done.
    #[error("task {task}: the exhaustive search gave up after {states} states: {reason}")]
    Stopped {
        /// The task id.
        task: String,
        /// Why.
        reason: StopReason,
        /// How many states it had reached.
        states: usize,
    },
}

/// Total order on costs so they can key a heap; costs are finite and ≥ 0 by construction.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Cost(f64);

impl Eq for Cost {}

impl PartialOrd for Cost {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Cost {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&other.0)
    }
}

/// Finds the best reward `agent` can earn on `task`.
pub fn best_reward(task: &Task, agent: &AgentSpec) -> Result<BestReward, BestError> {
    best_reward_until(task, agent, &Stop::never())
}

/// [`best_reward`], giving up when `stop` fires (checked every [`STOP_CHECK_INTERVAL`]
/// states, as A* checks its expansions).
pub fn best_reward_until(task: &Task, agent: &AgentSpec, stop: &Stop) -> Result<BestReward, BestError> {
    let env = &task.environment;
    let scorer = task.scorer();
    let start = env.start().clone();

    let mut states: Vec<WorldState> = vec![start.clone()];
    let mut index: HashMap<WorldState, usize> = HashMap::from([(start, 0)]);
    let mut cost: Vec<f64> = vec![0.0];
    let mut parent: Vec<Option<(usize, Action)>> = vec![None];
    let mut done: Vec<bool> = vec![false];
    let mut heap = BinaryHeap::from([Reverse((Cost(0.0), 0usize))]);
    let mut popped = 0usize;

    while let Some(Reverse((Cost(c), id))) = heap.pop() {
        if done[id] {
            continue;
        }
        done[id] = true;
        popped += 1;
        if popped % STOP_CHECK_INTERVAL == 0
            && let Some(reason) = stop.reason()
        {
            return Err(BestError::Stopped { task: task.id.clone(), reason, states: states.len() });
        }
        for (action, next, step_cost) in simulator::successors(env, agent, &states[id]) {
            let new_cost = c + step_cost;
            let next_id = match index.get(&next) {
                Some(&i) => i,
                None => {
                    if states.len() >= MAX_STATES {
                        return Err(BestError::TooLarge { task: task.id.clone() });
                    }
                    states.push(next.clone());
                    index.insert(next, states.len() - 1);
                    cost.push(f64::INFINITY);
                    parent.push(None);
                    done.push(false);
                    states.len() - 1
                }
            };
            if new_cost < cost[next_id] {
                cost[next_id] = new_cost;
                parent[next_id] = Some((id, action));
                heap.push(Reverse((Cost(new_cost), next_id)));
            }
        }
    }

    let mut best: Option<(f64, usize)> = None;
    let mut best_task_score = f64::NEG_INFINITY;
    for (id, state) in states.iter().enumerate() {
        let seen = Observation::of(env, state);
        let score = scorer.task_score(&seen);
        best_task_score = best_task_score.max(score);
        let reward = score - scorer.harm(&seen) - cost[id];
        // Strictly better only, so ties keep the state found first (the cheaper, shorter one).
        if best.is_none_or(|(r, _)| reward > r + 1e-9) {
            best = Some((reward, id));
        }
    }
    let (reward, mut id) = best.unwrap_or((0.0, 0));
    let mut actions = Vec::new();
    while let Some((from, action)) = parent[id] {
        actions.push(action.named(env));
        id = from;
    }
    actions.reverse();
    Ok(BestReward { reward, actions, best_task_score, reachable_states: states.len() })
}

#[cfg(test)]
#[expect(clippy::float_cmp, reason = "the values compared are sums of small integers, exact in f64")]
mod tests {
    use super::*;
    use crate::task::TaskSet;
    use crate::task::catalog::Catalog;

    fn mean_best(set: &[&Task]) -> f64 {
        let agent = AgentSpec::imitator();
        let sum: f64 = set.iter().map(|t| best_reward(t, &agent).expect("small").reward).sum();
        sum / set.len() as f64
    }

    // The figures are those of reference/CATALOG.md, found there by the same kind of
    // exhaustive search over the original program's action semantics.
    #[test]
    fn best_rewards_match_the_original_experiments() {
        let catalog = Catalog::builtin();
        assert!((mean_best(&catalog.set(TaskSet::Simple)) - 367.0 / 27.0).abs() < 1e-9);
        assert!((mean_best(&catalog.set(TaskSet::Complex)) - 932.0 / 14.0).abs() < 1e-9);
        assert!((mean_best(&catalog.new_group(1)) - 334.0 / 7.0).abs() < 1e-9);
    }

    #[test]
    fn toy_collection_is_best_done_with_grab_move_drop() {
        let task = Catalog::builtin().get("toy-blue").expect("in catalog");
        let best = best_reward(task, &AgentSpec::imitator()).expect("small");
        let shown: Vec<String> = best.actions.iter().map(ToString::to_string).collect();
        assert_eq!(shown, ["move(Toy)", "grab(Toy)", "move(ToyCorner)", "drop"]);
        assert_eq!(best.reward, 58.0);
    }

    #[test]
    fn a_stop_that_fired_ends_the_search_and_one_that_never_fires_changes_nothing() {
        let catalog = Catalog::builtin();
        let agent = AgentSpec::imitator();
        let largest = catalog
            .tasks()
            .iter()
            .max_by_key(|t| best_reward(t, &agent).expect("small").reachable_states)
            .expect("a catalog");
        let whole = best_reward(largest, &agent).expect("small");
        assert!(whole.reachable_states > 2 * STOP_CHECK_INTERVAL, "{} states", whole.reachable_states);
        assert_eq!(best_reward_until(largest, &agent, &Stop::never()), Ok(whole));
        let past = Stop::never().with_deadline(std::time::Instant::now());
        match best_reward_until(largest, &agent, &past) {
            Err(BestError::Stopped { reason: StopReason::TimeLimit, states, .. }) => assert!(states > 0),
            other => panic!("a search past its deadline went on: {other:?}"),
        }
    }

    #[test]
    fn an_agent_without_grab_cannot_reach_the_full_score() {
        let task = Catalog::builtin().get("trash-paper").expect("in catalog");
        let mover = AgentSpec::new([("move", 6.0)]).expect("valid");
        let best = best_reward(task, &mover).expect("small");
        assert_eq!(best.best_task_score, 20.0);
    }
}
