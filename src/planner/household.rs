//! The planner bound to the household world: imitate a task's demonstration with an agent's
//! own actions, guided by a [`DistanceFunction`].

use std::collections::HashMap;

use serde::Serialize;

use super::astar::{
    self, PairDistance, PlanError, PlannerConfig, Search, StatePairSpace, Stop, StopReason, ZeroHeuristic,
};
use crate::distance::DistanceFunction;
use crate::task::Task;
use crate::task::best::{BestError, best_reward_until};

use crate::world::{Action, AgentSpec, Environment, NamedAction, Observation, Scene, WorldState, simulator};

/// Why a task cannot be imitated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ImitationError {
    /// Even at any cost the agent cannot finish the task: it lacks actions the task needs,
    /// or (when it has every imitator action of the domain) the imitator's world cannot
    /// reach what the demonstration shows.
    #[error(
        "the agent (actions: {actions}) cannot do task {task}: the best task score it can reach is {best_score} of {full_score}; {why}"
    )]
    Incapable {
        /// The task id.
        task: String,
        /// The agent's actions, comma-separated.
        actions: String,
        /// The best task score reachable.
        best_score: f64,
        /// The score of the finished task.
        full_score: f64,
        /// What is missing, as far as the check can tell.
        why: String,
    },
    /// The agent names an action the task's domain does not have.
    #[error("task {task}: the agent's action {action} is not an action of domain {domain}")]
    UnknownAction {
        /// The task id.
        task: String,
        /// The action named.
        action: String,
        /// The task's domain.
        domain: String,
    },
    /// The capability check's exhaustive search gave up: its [`Stop`] fired.
    #[error("task {task}: the check of what the agent can reach gave up after {states} states: {reason}")]
    CheckGaveUp {
        /// The task id.
        task: String,
        /// Why.
        reason: StopReason,
        /// How many states it had reached.
        states: usize,
    },
    /// The search failed.
    #[error("task {task}: {source}")]
    Plan {
        /// The task id.
        task: String,
        /// Why.
        source: PlanError,
    },
}

/// The household world as a space of internal states for A*.
///
/// Successors come in a canonical order: by the scene each leads to (what a distance sees
/// of it), then by cost. A* breaks ties among equal costs by generation order, so an order
/// that followed the environment's list would let the list decide between look-alikes; in
/// this order only states that every distance sees alike keep their list order among
/// themselves (DESIGN.md, *Correspondence*: "A*'s order among equal costs must not depend on
/// list order").
#[derive(Debug, Clone)]
pub struct HouseholdSpace<'a> {
    env: &'a Environment,
    agent: &'a AgentSpec,
    n_observed: usize,
    start: Observation,
}

impl StatePairSpace for HouseholdSpace<'_> {
    type State = WorldState;
    type Action = Action;

    fn start(&self) -> WorldState {
        self.env.start().clone()
    }

    fn n_observed(&self) -> usize {
        self.n_observed
    }

    fn successors(&self, state: &WorldState, out: &mut Vec<(Action, WorldState, f64)>) {
        let mut keyed: Vec<(Scene, (Action, WorldState, f64))> = simulator::successors(self.env, self.agent, state)
            .into_iter()
            .map(|successor| (Observation::of(self.env, &successor.1).scene(&self.start), successor))
            .collect();
        // A stable sort: successors that look alike keep the environment's order.
        keyed.sort_by(|(a, x), (b, y)| a.cmp(b).then(x.2.total_cmp(&y.2)));
        out.extend(keyed.into_iter().map(|(_, successor)| successor));
    }
}

/// State-pair distances of a task under a [`DistanceFunction`], each pair computed once per
/// search.
///
/// The distance function sees each side as a [`Scene`]: the demonstration's observed states
/// and the imitator's internal states without names or object order.
pub struct ObservedDistance<'a, D: ?Sized> {
    env: &'a Environment,
    start: Observation,
    demonstration: Vec<Scene>,
    distance: &'a D,
    scenes: HashMap<WorldState, Scene>,
    cache: HashMap<(WorldState, usize), f64>,
}

impl<'a, D: DistanceFunction + ?Sized> ObservedDistance<'a, D> {
    /// Distances of `task`'s state pairs under `distance`.
    pub fn new(task: &'a Task, distance: &'a D) -> Self {
        Self::with_cache(task, distance, HashMap::new())
    }

    /// Like [`ObservedDistance::new`], starting from distances computed earlier for the same
    /// task and distance function (see [`ObservedDistance::into_cache`]).
    pub fn with_cache(task: &'a Task, distance: &'a D, cache: HashMap<(WorldState, usize), f64>) -> Self {
        Self {
            env: &task.environment,
            start: task.start_observation(),
            demonstration: task.demonstration.scenes(),
            distance,
            scenes: HashMap::new(),
            cache,
        }
    }

    /// The distances computed so far, to be reused while the distance function is unchanged.
    pub fn into_cache(self) -> HashMap<(WorldState, usize), f64> {
        self.cache
    }
}

impl<D: DistanceFunction + ?Sized> PairDistance<WorldState> for ObservedDistance<'_, D> {
    fn distances(&mut self, observed_idx: usize, states: &[&WorldState]) -> Vec<f64> {
        let missing: Vec<&WorldState> =
            states.iter().copied().filter(|s| !self.cache.contains_key(&((*s).clone(), observed_idx))).collect();
        if !missing.is_empty() {
            for state in &missing {
                if !self.scenes.contains_key(*state) {
                    self.scenes.insert((*state).clone(), Observation::of(self.env, state).scene(&self.start));
                }
            }
            let internals: Vec<&Scene> = missing.iter().map(|s| &self.scenes[*s]).collect();
            let values = self.distance.distances(&self.demonstration[observed_idx], &internals);
            for (state, value) in missing.iter().zip(values) {
                self.cache.insert(((*state).clone(), observed_idx), value);
            }
        }
        states.iter().map(|s| self.cache[&((*s).clone(), observed_idx)]).collect()
    }
}

/// One step of a policy: the action taken (none for a step to the next observed state
/// without acting) and the state pair it leads to.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PolicyStep {
    /// The action, if any.
    pub action: Option<NamedAction>,
    /// The internal state reached, as observed.
    pub internal: Observation,
    /// The observed state it is matched to.
    pub observed_idx: usize,
    /// The action's cost.
    pub action_cost: f64,
    /// The pair's distance.
    pub distance: f64,
}

/// A policy and the search that found it.
#[derive(Debug, Clone)]
pub struct Plan {
    /// The actions to execute, in order (no-action steps left out).
    pub actions: Vec<Action>,
    /// Every step of the policy, no-action steps included; the start pair is left out.
    pub steps: Vec<PolicyStep>,
    /// The policy's total cost: action costs plus distances (Eq. 4.2).
    pub total_cost: f64,
    /// The recorded search tree.
    pub search: Search<WorldState, Action>,
}

/// A task that an agent can imitate: the capability check is done once, planning many times.
#[derive(Debug, Clone, Copy)]
pub struct Imitation<'a> {
    task: &'a Task,
    agent: &'a AgentSpec,
    best_reward: Option<f64>,
}

impl<'a> Imitation<'a> {
    /// Checks that the agent can finish the task at all (an exhaustive search over its
    /// actions must reach the task's full score). Where the reachable state graph is too
    /// large for that search ([`crate::task::best::MAX_STATES`]), the best reward is unknown
    /// and the check is skipped: A* still plans, since it explores only what the
    /// demonstration leads it to.
    pub fn new(task: &'a Task, agent: &'a AgentSpec) -> Result<Self, ImitationError> {
        Self::new_until(task, agent, &Stop::never())
    }

    /// [`Imitation::new`], whose exhaustive search gives up when `stop` fires
    /// ([`ImitationError::CheckGaveUp`]): a request whose client left need not wait for it.
    pub fn new_until(task: &'a Task, agent: &'a AgentSpec, stop: &Stop) -> Result<Self, ImitationError> {
        let domain = task.environment.world().domain();
        if let Some((action, _)) = agent.actions().find(|(name, _)| domain.action(name).is_none()) {
            // The simulator would quietly leave the action out.
            return Err(ImitationError::UnknownAction {
                task: task.id.clone(),
                action: action.to_owned(),
                domain: domain.name.clone(),
            });
        }
        let best = match best_reward_until(task, agent, stop) {
            Ok(best) => best,
            Err(BestError::TooLarge { .. }) => {
                tracing::info!(task = %task.id, "too many reachable states to find the best reward; planning without it");
                return Ok(Self { task, agent, best_reward: None });
            }
            Err(BestError::Stopped { reason, states, .. }) => {
                return Err(ImitationError::CheckGaveUp { task: task.id.clone(), reason, states });
            }
        };
        let full_score = task.reward.full_score(task.demonstration.states());
        if best.best_task_score + 1e-9 < full_score {
            let actions: Vec<&str> = agent.actions().map(|(name, _)| name).collect();
            let every_action = AgentSpec::imitator_in(domain).actions().all(|(name, _)| agent.has(name));
            let why = if every_action {
                // No action is missing: what the world allows is (a start without a fact
                // that places an object, an object of a kind no action takes).
                concat!(
                    "the agent has every imitator action of its domain, so the imitator's world cannot reach the ",
                    "demonstration's relations: check its start (every fact that holds is listed, an object's place ",
                    "at its own spot too) and its objects' kinds"
                )
            } else {
                "it lacks actions the task needs"
            };
            return Err(ImitationError::Incapable {
                task: task.id.clone(),
                actions: actions.join(", "),
                best_score: best.best_task_score,
                full_score,
                why: why.to_owned(),
            });
        }
        Ok(Self { task, agent, best_reward: Some(best.reward) })
    }

    /// An imitation whose check [`Imitation::new`] already passed for this task and agent,
    /// with the best reward it found (if it could): callers that plan the same task again
    /// and again (the learner) keep that instead of repeating the exhaustive search.
    pub fn checked(task: &'a Task, agent: &'a AgentSpec, best_reward: Option<f64>) -> Self {
        Self { task, agent, best_reward }
    }

    /// The best reward any action sequence of the agent earns on the task
    /// ([`crate::task::best`]), found by the check; `None` where the task was too large
    /// for it.
    pub fn best_reward(&self) -> Option<f64> {
        self.best_reward
    }

    /// The task.
    pub fn task(&self) -> &'a Task {
        self.task
    }

    /// The agent.
    pub fn agent(&self) -> &'a AgentSpec {
        self.agent
    }

    /// The A* search space of this imitation.
    pub fn space(&self) -> HouseholdSpace<'a> {
        HouseholdSpace {
            env: &self.task.environment,
            agent: self.agent,
            n_observed: self.task.demonstration.len(),
            start: self.task.start_observation(),
        }
    }

    /// Plans with `distance`.
    pub fn plan<D: DistanceFunction + ?Sized>(
        &self,
        distance: &D,
        config: &PlannerConfig,
    ) -> Result<Plan, ImitationError> {
        let mut pairs = ObservedDistance::new(self.task, distance);
        self.plan_with(&mut pairs, config)
    }

    /// [`Imitation::plan`] that gives up when `stop` fires ([`astar::search_until`]).
    pub fn plan_until<D: DistanceFunction + ?Sized>(
        &self,
        distance: &D,
        config: &PlannerConfig,
        stop: &Stop,
    ) -> Result<Plan, ImitationError> {
        let mut pairs = ObservedDistance::new(self.task, distance);
        self.plan_with_until(&mut pairs, config, stop)
    }

    /// Plans with any state-pair distance (exploration samples its own).
    pub fn plan_with<P: PairDistance<WorldState>>(
        &self,
        pairs: &mut P,
        config: &PlannerConfig,
    ) -> Result<Plan, ImitationError> {
        self.plan_with_until(pairs, config, &Stop::never())
    }

    /// [`Imitation::plan_with`] that gives up when `stop` fires ([`astar::search_until`]).
    pub fn plan_with_until<P: PairDistance<WorldState>>(
        &self,
        pairs: &mut P,
        config: &PlannerConfig,
        stop: &Stop,
    ) -> Result<Plan, ImitationError> {
        let search = astar::search_until(&self.space(), pairs, &ZeroHeuristic, config, stop)
            .map_err(|source| ImitationError::Plan { task: self.task.id.clone(), source })?;
        let env = &self.task.environment;
        let path = search.policy();
        let mut actions = Vec::new();
        let mut steps = Vec::new();
        for &id in &path[1..] {
            let node = &search.nodes[id];
            if let Some(action) = node.action {
                actions.push(action);
            }
            steps.push(PolicyStep {
                action: node.action.map(|a| a.named(env)),
                internal: Observation::of(env, &node.state),
                observed_idx: node.observed_idx,
                action_cost: node.action_cost,
                distance: node.distance,
            });
        }
        Ok(Plan { actions, steps, total_cost: search.goal_cost(), search })
    }
}

#[cfg(test)]
mod tests {
    use std::collections::HashMap;

    use super::*;
    use crate::distance::{HandCodedDistance, RandomDistance};
    use crate::task::catalog::Catalog;
    use crate::world::reference::{self, PlaceState};
    use crate::world::{ObservedObject, Relation};

    /// The household's state-pair space as it was before the household became a domain
    /// file: the reference simulator's states and successors, ordered the same way.
    struct ReferenceSpace<'a> {
        env: &'a Environment,
        agent: &'a AgentSpec,
        n_observed: usize,
        start: Observation,
    }

    fn observation(env: &Environment, state: &PlaceState) -> Observation {
        let objects = env.objects().iter().zip(reference::relations(state));
        let seen = objects.filter_map(|(o, r): (_, Option<Relation>)| {
            Some(ObservedObject { name: o.name.clone(), features: o.features.clone(), relation: r? })
        });
        Observation::new(seen.collect())
    }

    impl StatePairSpace for ReferenceSpace<'_> {
        type State = PlaceState;
        type Action = reference::Action;

        fn start(&self) -> PlaceState {
            reference::start(self.env.objects(), self.env.start_spec()).expect("a valid start")
        }

        fn n_observed(&self) -> usize {
            self.n_observed
        }

        fn successors(&self, state: &PlaceState, out: &mut Vec<(reference::Action, PlaceState, f64)>) {
            let mut keyed: Vec<(Scene, (reference::Action, PlaceState, f64))> =
                reference::successors(self.env.objects(), self.agent, state)
                    .into_iter()
                    .map(|s| (observation(self.env, &s.1).scene(&self.start), s))
                    .collect();
            keyed.sort_by(|(a, x), (b, y)| a.cmp(b).then(x.2.total_cmp(&y.2)));
            out.extend(keyed.into_iter().map(|(_, s)| s));
        }
    }

    struct ReferenceDistance<'a, D: ?Sized> {
        task: &'a Task,
        start: Observation,
        demonstration: Vec<Scene>,
        distance: &'a D,
        cache: HashMap<(PlaceState, usize), f64>,
    }

    impl<D: DistanceFunction + ?Sized> PairDistance<PlaceState> for ReferenceDistance<'_, D> {
        fn distances(&mut self, j: usize, states: &[&PlaceState]) -> Vec<f64> {
            states
                .iter()
                .map(|s| {
                    let key = ((*s).clone(), j);
                    if let Some(&d) = self.cache.get(&key) {
                        return d;
                    }
                    let scene = observation(&self.task.environment, s).scene(&self.start);
                    let d = self.distance.distances(&self.demonstration[j], &[&scene])[0];
                    self.cache.insert(key, d);
                    d
                })
                .collect()
        }
    }

    #[test]
    fn an_agent_of_another_domain_is_refused_not_planned_without_its_actions() {
        let kitchen = crate::domain::Domain::parse(include_str!("../../domains/kitchen.json")).expect("valid");
        let cook = AgentSpec::in_domain(&kitchen, [("move", 6.0), ("pick", 4.0)]).expect("a kitchen agent");
        let task = Catalog::builtin().get("toy-blue").expect("catalog task");
        let error = Imitation::new(task, &cook).map(|_| ()).expect_err("refused");
        assert_eq!(error.to_string(), "task toy-blue: the agent's action pick is not an action of domain household");
    }

    /// A* over the domain file's household and over the reference household, on every
    /// catalog task with both distances: the same expansions, nodes, costs and policies.
    #[test]
    fn planning_on_the_household_file_searches_exactly_as_on_the_reference_household() {
        let agent = AgentSpec::imitator();
        let config = PlannerConfig::default();
        let distances: [(&str, Box<dyn DistanceFunction>); 2] =
            [("hand-coded", Box::new(HandCodedDistance::new())), ("random", Box::new(RandomDistance::new(1)))];
        let mut planned = 0;
        for task in Catalog::builtin().tasks() {
            let Ok(imitation) = Imitation::new(task, &agent) else { continue };
            for (name, distance) in &distances {
                let plan = imitation.plan(distance.as_ref(), &config).expect("plans");
                let space = ReferenceSpace {
                    env: &task.environment,
                    agent: &agent,
                    n_observed: task.demonstration.len(),
                    start: task.start_observation(),
                };
                let mut pairs = ReferenceDistance {
                    task,
                    start: task.start_observation(),
                    demonstration: task.demonstration.scenes(),
                    distance: distance.as_ref(),
                    cache: HashMap::new(),
                };
                let reference = astar::search(&space, &mut pairs, &ZeroHeuristic, &config).expect("plans");
                let id = &task.id;
                assert_eq!(plan.search.expanded, reference.expanded, "{id} {name}: expansions");
                assert_eq!(plan.search.nodes.len(), reference.nodes.len(), "{id} {name}: nodes");
                assert_eq!(plan.total_cost.to_bits(), reference.goal_cost().to_bits(), "{id} {name}: cost");
                let actions: Vec<Action> = reference
                    .policy()
                    .iter()
                    .filter_map(|&n| reference.nodes[n].action)
                    .map(|a| crate::world::household::action(&a).expect("a household action"))
                    .collect();
                assert_eq!(plan.actions, actions, "{id} {name}: policy");
                for (a, b) in plan.search.nodes.iter().zip(&reference.nodes) {
                    assert_eq!(a.state.places().as_ref(), Some(&b.state), "{id} {name}: the same node order");
                }
                planned += 1;
            }
        }
        assert!(planned > 100, "{planned} plans compared");
    }
}
