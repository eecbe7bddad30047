//! A* over state pairs (internal state, observed index), as §3.2 and §4.1 describe it.
//!
//! # Contract
//!
//! * A node is a state pair `(s, j)`: internal state `s` matched to observed state `j`
//!   (0-based). The start is `(s₀, 0)` with `g = 0`: the start pair's distance is common to
//!   every policy and left out, as in the worked example of §4.1.
//! * Successors of `(s, j)` with `j < n − 1`: for every action `a` with `s' = T(s, a)`,
//!   `(s', j)` and `(s', j + 1)`, each costing `A(s → s') + D(obs, s')` with the observed
//!   state they are matched to; plus `(s, j + 1)`, costing `D(obs_{j+1}, s)` and no action.
//!   `g` is Eq. 4.2: the sum of action costs and distances along the path.
//! * The goal is the first popped node with `j = n − 1`. Because costs and distances are
//!   ≥ 0 and the heuristic is admissible, its `g` is the least total cost of any policy.
//! * A node generated again with a lower `g` replaces the old one: its parent, action and
//!   `g` change, and it is queued again (and expanded again, should a heuristic that is
//!   admissible but not consistent ever pop it too early).
//! * Ties on `f` break by generation order: the node queued first is popped first. Given a
//!   deterministic successor order, the search is deterministic; a space whose states can be
//!   put in a canonical order lists its successors in it, so that ties do not follow how a
//!   world happens to list its objects (the household space sorts by scene).
//! * Every generated node stays in the [`Search`] tree with its parent, `g` and distance:
//!   derivation (§4.5) works on that tree.
//! * At most [`PlannerConfig::node_budget`] nodes are expanded; past that the search ends
//!   with [`PlanError::NodeBudgetExceeded`], never a hang.
//! * [`search_until`] also ends, with [`PlanError::GaveUp`], when its [`Stop`] says so (the
//!   caller cancelled, or a deadline passed), checked every [`STOP_CHECK_INTERVAL`]
//!   expansions. Until then it does exactly what [`search`] does: the check changes no
//!   successor, order or tie, only where the search may end.
//!
//! # Example: the worked example of §4.1
//!
//! ```
//! use imitate::planner::{astar, PairDistance, PlannerConfig, StatePairSpace, ZeroHeuristic};
//!
//! // Internal states 1..=4 in a line; observed states SD1..SD4 are indices 0..=3.
//! struct Line;
//! impl StatePairSpace for Line {
//!     type State = u8;
//!     type Action = &'static str;
//!     fn start(&self) -> u8 { 1 }
//!     fn n_observed(&self) -> usize { 4 }
//!     fn successors(&self, s: &u8, out: &mut Vec<(&'static str, u8, f64)>) {
//!         match s { 1 => out.push(("a", 2, 7.0)), 2 => out.push(("b", 3, 5.0)), 3 => out.push(("c", 4, 4.0)), _ => {} }
//!     }
//! }
//! struct Table;
//! impl PairDistance<u8> for Table {
//!     fn distances(&mut self, j: usize, states: &[&u8]) -> Vec<f64> {
//!         states.iter().map(|s| match (**s, j) { (2, 1) => 0.0, (3, 2) => 2.0, (3, 3) => 5.0, (3, 1) => 78.0, (4, 3) => 3.0, _ => 50.0 }).collect()
//!     }
//! }
//! let search = astar::search(&Line, &mut Table, &ZeroHeuristic, &PlannerConfig::default()).unwrap();
//! assert_eq!(search.goal_cost(), 19.0);
//! ```

use std::cmp::Ordering;
use std::collections::{BinaryHeap, HashMap};
use std::hash::Hash;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering as AtomicOrdering};
use std::time::Instant;

use serde::Serialize;

/// A space of internal states the imitator can move through, and the demonstration length.
pub trait StatePairSpace {
    /// An internal state.
    type State: Clone + Eq + Hash;
    /// An action between internal states.
    type Action: Clone;

    /// The internal state the imitator starts in.
    fn start(&self) -> Self::State;

    /// The number of observed states `n` (≥ 1).
    fn n_observed(&self) -> usize;

    /// Appends `(action, next state, action cost ≥ 0)` for every action available in `state`,
    /// in a fixed order.
    fn successors(&self, state: &Self::State, out: &mut Vec<(Self::Action, Self::State, f64)>);
}

/// The distance of state pairs: `D(obs_j, s) ≥ 0` for many states `s` at once.
///
/// `&mut` so that an implementation can cache, or sample a distance once per pair and
/// search, as exploration does (§4.4).
pub trait PairDistance<S> {
    /// `D(obs_j, s)` for each of `states`, in order.
    fn distances(&mut self, observed_idx: usize, states: &[&S]) -> Vec<f64>;
}

/// An admissible estimate of the cost from a state pair to the goal.
pub trait Heuristic<S> {
    /// A lower bound of the remaining cost from `(state, observed_idx)`.
    fn estimate(&self, state: &S, observed_idx: usize) -> f64;
}

/// `h = 0`: always admissible, since distances and action costs are ≥ 0 (A* then searches
/// in Dijkstra order). Distances learned by a network give no useful lower bound, so this
/// is what the household planner uses.
#[derive(Debug, Clone, Copy, Default)]
pub struct ZeroHeuristic;

impl<S> Heuristic<S> for ZeroHeuristic {
    fn estimate(&self, _state: &S, _observed_idx: usize) -> f64 {
        0.0
    }
}

/// Limits of one search.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct PlannerConfig {
    /// The most nodes one search may expand.
    pub node_budget: usize,
}

impl Default for PlannerConfig {
    /// 100 000 expansions: the report's tasks need a few hundred.
    fn default() -> Self {
        Self { node_budget: 100_000 }
    }
}

/// How often (in expansions) [`search_until`] asks its [`Stop`] whether to go on. One
/// household expansion computes tens of scenes and distances (tens of µs at least), so
/// one atomic load and one clock read per 64 of them cost nothing measurable, while a
/// cancelled search stops within milliseconds.
pub const STOP_CHECK_INTERVAL: usize = 64;

/// When a search should give up before its budget runs out: when a shared flag is set
/// (the one who asked for the plan has gone) or a deadline has passed. Not part of
/// [`PlannerConfig`], which stays `Copy` and describes the search itself; a `Stop` describes
/// the circumstances of one call. The default never stops.
#[derive(Debug, Clone, Default)]
pub struct Stop {
    cancelled: Option<Arc<AtomicBool>>,
    deadline: Option<Instant>,
}

impl Stop {
    /// A stop that never fires: [`search`] uses it.
    pub fn never() -> Self {
        Self::default()
    }

    /// Stops once `flag` is set (by another thread, any time).
    pub fn when_set(flag: Arc<AtomicBool>) -> Self {
        Self { cancelled: Some(flag), deadline: None }
    }

    /// Also stops at `deadline`.
    #[must_use]
    pub fn with_deadline(self, deadline: Instant) -> Self {
        Self { deadline: Some(deadline), ..self }
    }

    /// The deadline, if any.
    pub fn deadline(&self) -> Option<Instant> {
        self.deadline
    }

    /// Why to stop now, if at all; cancellation first, as it is the cheaper check and the
    /// one nobody waits for an answer to.
    pub fn reason(&self) -> Option<StopReason> {
        if self.cancelled.as_ref().is_some_and(|flag| flag.load(AtomicOrdering::Relaxed)) {
            return Some(StopReason::Cancelled);
        }
        if self.deadline.is_some_and(|deadline| Instant::now() >= deadline) {
            return Some(StopReason::TimeLimit);
        }
        None
    }
}

/// Why a search gave up before its budget ran out.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum StopReason {
    /// Whoever asked for it no longer wants it.
    Cancelled,
    /// Its deadline passed.
    TimeLimit,
}

impl std::fmt::Display for StopReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            StopReason::Cancelled => "it was cancelled",
            StopReason::TimeLimit => "its time limit passed",
        })
    }
}

/// Why a search found no policy.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// The node budget ran out before a goal was popped.
    #[error("the search expanded its budget of {budget} nodes without reaching the last observed state")]
    NodeBudgetExceeded {
        /// The budget.
        budget: usize,
    },
    /// The [`Stop`] of [`search_until`] fired before a goal was popped.
    #[error("the search gave up after {expanded} expansions without reaching the last observed state: {reason}")]
    GaveUp {
        /// Why.
        reason: StopReason,
        /// How many expansions it made.
        expanded: usize,
    },
    /// The demonstration is empty.
    #[error("the demonstration has no observed states")]
    EmptyDemonstration,
    /// A distance or cost was negative or not a number, which A* cannot handle.
    #[error("a distance or action cost was {0}; A* needs finite values ≥ 0")]
    BadCost(f64),
}

/// The index of a node in a [`Search`] tree.
pub type NodeId = usize;

/// One generated node: a state pair and how the search reached it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SearchNode<S, A> {
    /// The internal state.
    pub state: S,
    /// The index of the observed state it is matched to.
    pub observed_idx: usize,
    /// The node it was reached from (none for the start).
    pub parent: Option<NodeId>,
    /// The action taken from the parent (none for the start and for a no-action step).
    pub action: Option<A>,
    /// The cost of that action (0 without one).
    pub action_cost: f64,
    /// `D(obs_j, s)` of this pair.
    pub distance: f64,
    /// The path cost from the start (Eq. 4.2).
    pub g: f64,
    /// Whether the node has been expanded.
    pub expanded: bool,
}

/// A finished search: the tree of every generated node and the goal reached.
#[derive(Debug, Clone, Serialize)]
pub struct Search<S, A> {
    /// Every generated node; the start is node 0.
    pub nodes: Vec<SearchNode<S, A>>,
    /// The goal node.
    pub goal: NodeId,
    /// How many expansions the search made.
    pub expanded: usize,
}

impl<S, A> Search<S, A> {
    /// The total cost of the policy found (the goal's `g`).
    pub fn goal_cost(&self) -> f64 {
        self.nodes[self.goal].g
    }

    /// The policy: node ids from the start to the goal.
    pub fn policy(&self) -> Vec<NodeId> {
        let mut path = vec![self.goal];
        while let Some(parent) = self.nodes[path[path.len() - 1]].parent {
            path.push(parent);
        }
        path.reverse();
        path
    }

    /// The children of a node in the final tree (the nodes whose best parent it is).
    pub fn children(&self, node: NodeId) -> impl Iterator<Item = NodeId> + '_ {
        self.nodes.iter().enumerate().filter(move |(_, n)| n.parent == Some(node)).map(|(i, _)| i)
    }
}

/// A successor about to be generated: `(action, state, observed index, action cost, distance)`.
struct Candidate<S, A> {
    action: Option<A>,
    state: S,
    observed_idx: usize,
    action_cost: f64,
    distance: f64,
}

/// A queued node: lower `f` first, then lower sequence number (FIFO among equal `f`).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Queued {
    f: f64,
    seq: u64,
    node: NodeId,
    g: f64,
}

impl Eq for Queued {}

impl Ord for Queued {
    fn cmp(&self, other: &Self) -> Ordering {
        // BinaryHeap is a max-heap: reverse both keys.
        other.f.total_cmp(&self.f).then_with(|| other.seq.cmp(&self.seq))
    }
}

impl PartialOrd for Queued {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

fn check(value: f64) -> Result<f64, PlanError> {
    if value.is_finite() && value >= 0.0 { Ok(value) } else { Err(PlanError::BadCost(value)) }
}

/// Runs A* over state pairs; see the module documentation for the contract.
pub fn search<P, D, H>(
    space: &P,
    distance: &mut D,
    heuristic: &H,
    config: &PlannerConfig,
) -> Result<Search<P::State, P::Action>, PlanError>
where
    P: StatePairSpace,
    D: PairDistance<P::State>,
    H: Heuristic<P::State>,
{
    search_until(space, distance, heuristic, config, &Stop::never())
}

/// [`search`] that also gives up ([`PlanError::GaveUp`]) when `stop` fires, checked before
/// the first expansion and every [`STOP_CHECK_INTERVAL`] expansions after.
pub fn search_until<P, D, H>(
    space: &P,
    distance: &mut D,
    heuristic: &H,
    config: &PlannerConfig,
    stop: &Stop,
) -> Result<Search<P::State, P::Action>, PlanError>
where
    P: StatePairSpace,
    D: PairDistance<P::State>,
    H: Heuristic<P::State>,
{
    let n = space.n_observed();
    if n == 0 {
        return Err(PlanError::EmptyDemonstration);
    }
    let last = n - 1;
    let start = space.start();
    let mut nodes = vec![SearchNode {
        state: start.clone(),
        observed_idx: 0,
        parent: None,
        action: None,
        action_cost: 0.0,
        distance: 0.0,
        g: 0.0,
        expanded: false,
    }];
    let mut index: HashMap<(P::State, usize), NodeId> = HashMap::from([((start.clone(), 0), 0)]);
    let mut open = BinaryHeap::new();
    let mut seq = 0u64;
    open.push(Queued { f: check(heuristic.estimate(&start, 0))?, seq, node: 0, g: 0.0 });
    let mut expanded = 0usize;
    let mut successors = Vec::new();

    while let Some(Queued { node, g, .. }) = open.pop() {
        // A stale entry: the node was improved (or expanded) after this entry was queued.
        if g > nodes[node].g || nodes[node].expanded {
            continue;
        }
        let j = nodes[node].observed_idx;
        if j == last {
            return Ok(Search { nodes, goal: node, expanded });
        }
        if expanded >= config.node_budget {
            return Err(PlanError::NodeBudgetExceeded { budget: config.node_budget });
        }
        if expanded % STOP_CHECK_INTERVAL == 0 {
            if let Some(reason) = stop.reason() {
                return Err(PlanError::GaveUp { reason, expanded });
            }
        }
        expanded += 1;
        nodes[node].expanded = true;
        let state = nodes[node].state.clone();

        successors.clear();
        space.successors(&state, &mut successors);
        let next_states: Vec<&P::State> = successors.iter().map(|(_, s, _)| s).collect();
        let same = distance.distances(j, &next_states);
        let mut later_states = next_states.clone();
        later_states.push(&state);
        let later = distance.distances(j + 1, &later_states);

        // Candidates in a fixed order: per action (s', j) then (s', j+1); last the no-action step.
        let mut candidates: Vec<Candidate<P::State, P::Action>> = Vec::with_capacity(2 * successors.len() + 1);
        for (k, (action, next, cost)) in successors.iter().enumerate() {
            let cost = check(*cost)?;
            candidates.push(Candidate {
                action: Some(action.clone()),
                state: next.clone(),
                observed_idx: j,
                action_cost: cost,
                distance: check(same[k])?,
            });
            candidates.push(Candidate {
                action: Some(action.clone()),
                state: next.clone(),
                observed_idx: j + 1,
                action_cost: cost,
                distance: check(later[k])?,
            });
        }
        candidates.push(Candidate {
            action: None,
            state: state.clone(),
            observed_idx: j + 1,
            action_cost: 0.0,
            distance: check(later[successors.len()])?,
        });

        for Candidate { action, state: next, observed_idx: next_j, action_cost, distance: pair_distance } in candidates
        {
            let new_g = g + action_cost + pair_distance;
            let key = (next, next_j);
            let target = match index.get(&key) {
                Some(&existing) => {
                    if new_g >= nodes[existing].g {
                        continue;
                    }
                    let n = &mut nodes[existing];
                    n.parent = Some(node);
                    n.action = action;
                    n.action_cost = action_cost;
                    n.g = new_g;
                    n.expanded = false;
                    existing
                }
                None => {
                    let id = nodes.len();
                    nodes.push(SearchNode {
                        state: key.0.clone(),
                        observed_idx: next_j,
                        parent: Some(node),
                        action,
                        action_cost,
                        distance: pair_distance,
                        g: new_g,
                        expanded: false,
                    });
                    index.insert(key, id);
                    id
                }
            };
            seq += 1;
            let h = check(heuristic.estimate(&nodes[target].state, next_j))?;
            open.push(Queued { f: new_g + h, seq, node: target, g: new_g });
        }
    }
    // Unreachable for a non-empty demonstration: the no-action steps always lead to j = n − 1.
    Err(PlanError::NodeBudgetExceeded { budget: config.node_budget })
}

#[cfg(test)]
#[expect(clippy::float_cmp, reason = "the values compared are sums of small integers, exact in f64")]
mod tests {
    use super::*;

    /// The graph of Figure 4.1, read from the report's text: internal states SI1..SI4, each
    /// reachable from the one before by one action (costs 7, 5 and 4), observed states
    /// SD1..SD4 (indices 0..3).
    struct Figure41;

    impl StatePairSpace for Figure41 {
        type State = u8;
        type Action = (u8, u8);

        fn start(&self) -> u8 {
            1
        }

        fn n_observed(&self) -> usize {
            4
        }

        fn successors(&self, s: &u8, out: &mut Vec<((u8, u8), u8, f64)>) {
            let cost = match s {
                1 => 7.0,
                2 => 5.0,
                3 => 4.0,
                _ => return,
            };
            out.push(((*s, s + 1), s + 1, cost));
        }
    }

    /// The distances of Figure 4.1: SI2|SD2 = 0, SI3|SD3 = 2, SI3|SD4 = 5, SI3|SD2 = 78,
    /// SI4|SD4 = 3; every other pair is far (80).
    struct Figure41Distances {
        calls: usize,
    }

    impl PairDistance<u8> for Figure41Distances {
        fn distances(&mut self, j: usize, states: &[&u8]) -> Vec<f64> {
            self.calls += 1;
            states
                .iter()
                .map(|s| match (**s, j + 1) {
                    (2, 2) => 0.0,
                    (3, 3) => 2.0,
                    (3, 4) => 5.0,
                    (3, 2) => 78.0,
                    (4, 4) => 3.0,
                    _ => 80.0,
                })
                .collect()
        }
    }

    #[test]
    fn the_worked_example_of_section_4_1_finds_pi1_with_cost_19() {
        let mut distances = Figure41Distances { calls: 0 };
        let search = search(&Figure41, &mut distances, &ZeroHeuristic, &PlannerConfig::default()).expect("found");
        let pairs: Vec<(u8, usize)> =
            search.policy().iter().map(|&id| (search.nodes[id].state, search.nodes[id].observed_idx + 1)).collect();
        // π1 = SI1|SD1 − SI2|SD2 − SI3|SD3 − SI3|SD4
        assert_eq!(pairs, vec![(1, 1), (2, 2), (3, 3), (3, 4)]);
        assert_eq!(search.goal_cost(), 19.0);
        // 7 + 0 + 5 + 2 + 0 + 5: the last step takes no action.
        let steps: Vec<(f64, f64)> = search
            .policy()
            .iter()
            .skip(1)
            .map(|&id| (search.nodes[id].action_cost, search.nodes[id].distance))
            .collect();
        assert_eq!(steps, vec![(7.0, 0.0), (5.0, 2.0), (0.0, 5.0)]);
        // The alternatives of the text were generated and lost: SI3|SD2 (90 + h) and SI4|SD4 (7+0+5+2+4+3 = 21).
        let g_of = |s: u8, j: usize| search.nodes.iter().find(|n| n.state == s && n.observed_idx == j - 1).map(|n| n.g);
        assert_eq!(g_of(3, 2), Some(90.0));
        assert_eq!(g_of(4, 4), Some(21.0));
    }

    #[test]
    fn a_lower_cost_duplicate_replaces_the_old_node() {
        // Two ways to state 3: directly (cost 20) or through 2 (1 + 1).
        struct Diamond;
        impl StatePairSpace for Diamond {
            type State = u8;
            type Action = u8;
            fn start(&self) -> u8 {
                1
            }
            fn n_observed(&self) -> usize {
                2
            }
            fn successors(&self, s: &u8, out: &mut Vec<(u8, u8, f64)>) {
                match s {
                    1 => {
                        out.push((3, 3, 20.0));
                        out.push((2, 2, 1.0));
                    }
                    2 => out.push((3, 3, 1.0)),
                    _ => {}
                }
            }
        }
        struct Far;
        impl PairDistance<u8> for Far {
            fn distances(&mut self, j: usize, states: &[&u8]) -> Vec<f64> {
                states.iter().map(|s| if j == 1 && **s != 3 { 100.0 } else { 0.0 }).collect()
            }
        }
        let search = search(&Diamond, &mut Far, &ZeroHeuristic, &PlannerConfig::default()).expect("found");
        assert_eq!(search.goal_cost(), 2.0);
        let goal = &search.nodes[search.goal];
        assert_eq!((goal.state, goal.parent.map(|p| search.nodes[p].state)), (3, Some(2)));
        // One node per state pair: the replaced one was updated, not duplicated.
        let count = search.nodes.iter().filter(|n| n.state == 3 && n.observed_idx == 1).count();
        assert_eq!(count, 1);
    }

    #[test]
    fn running_out_of_budget_is_an_error_not_a_hang() {
        /// An endless line of states, every pair far away: the goal is never cheap.
        struct Endless;
        impl StatePairSpace for Endless {
            type State = u64;
            type Action = ();
            fn start(&self) -> u64 {
                0
            }
            fn n_observed(&self) -> usize {
                2
            }
            fn successors(&self, s: &u64, out: &mut Vec<((), u64, f64)>) {
                out.push(((), s + 1, 0.0));
            }
        }
        struct Unreachable;
        impl PairDistance<u64> for Unreachable {
            fn distances(&mut self, j: usize, states: &[&u64]) -> Vec<f64> {
                states.iter().map(|_| if j == 1 { 1e9 } else { 0.0 }).collect()
            }
        }
        let config = PlannerConfig { node_budget: 50 };
        let result = search(&Endless, &mut Unreachable, &ZeroHeuristic, &config);
        assert_eq!(result.err(), Some(PlanError::NodeBudgetExceeded { budget: 50 }));
    }

    /// An endless line of states whose goal is never cheap, and a distance that sets a flag
    /// on its `at`-th call: a stand-in for a client that leaves while its search runs.
    struct Endless;
    impl StatePairSpace for Endless {
        type State = u64;
        type Action = ();
        fn start(&self) -> u64 {
            0
        }
        fn n_observed(&self) -> usize {
            2
        }
        fn successors(&self, s: &u64, out: &mut Vec<((), u64, f64)>) {
            out.push(((), s + 1, 0.0));
        }
    }
    struct CancelsAt {
        calls: usize,
        at: usize,
        flag: Arc<AtomicBool>,
    }
    impl PairDistance<u64> for CancelsAt {
        fn distances(&mut self, j: usize, states: &[&u64]) -> Vec<f64> {
            self.calls += 1;
            if self.calls == self.at {
                self.flag.store(true, AtomicOrdering::Relaxed);
            }
            states.iter().map(|_| if j == 1 { 1e9 } else { 0.0 }).collect()
        }
    }

    #[test]
    fn a_search_stops_soon_after_its_flag_is_set() {
        let flag = Arc::new(AtomicBool::new(false));
        // Two distance calls per expansion: the flag is set during expansion 500.
        let mut distances = CancelsAt { calls: 0, at: 1000, flag: Arc::clone(&flag) };
        let config = PlannerConfig { node_budget: 1_000_000 };
        let result = search_until(&Endless, &mut distances, &ZeroHeuristic, &config, &Stop::when_set(flag));
        let Err(PlanError::GaveUp { reason, expanded }) = result else { panic!("gave up, not {result:?}") };
        assert_eq!(reason, StopReason::Cancelled);
        assert!((500..500 + STOP_CHECK_INTERVAL).contains(&expanded), "stopped after {expanded} expansions");
        assert_eq!(distances.calls, 2 * expanded, "no expansion after the stop");
    }

    #[test]
    fn a_search_already_cancelled_or_past_its_deadline_expands_nothing() {
        let flag = Arc::new(AtomicBool::new(true));
        let mut distances = Figure41Distances { calls: 0 };
        let result =
            search_until(&Figure41, &mut distances, &ZeroHeuristic, &PlannerConfig::default(), &Stop::when_set(flag));
        assert_eq!(result.err(), Some(PlanError::GaveUp { reason: StopReason::Cancelled, expanded: 0 }));
        let past = Stop::never().with_deadline(Instant::now());
        let result = search_until(&Figure41, &mut distances, &ZeroHeuristic, &PlannerConfig::default(), &past);
        assert_eq!(result.err(), Some(PlanError::GaveUp { reason: StopReason::TimeLimit, expanded: 0 }));
        assert_eq!(distances.calls, 0);
    }

    #[test]
    fn a_deadline_ends_a_search_that_would_run_to_its_budget() {
        let never = Arc::new(AtomicBool::new(false));
        let mut distances = CancelsAt { calls: 0, at: 0, flag: Arc::clone(&never) };
        let config = PlannerConfig { node_budget: usize::MAX };
        let stop = Stop::when_set(never).with_deadline(Instant::now() + std::time::Duration::from_millis(50));
        let started = Instant::now();
        let result = search_until(&Endless, &mut distances, &ZeroHeuristic, &config, &stop);
        assert!(
            matches!(result, Err(PlanError::GaveUp { reason: StopReason::TimeLimit, expanded }) if expanded > 0),
            "{result:?}"
        );
        assert!(started.elapsed() < std::time::Duration::from_secs(5), "took {:?}", started.elapsed());
    }

    #[test]
    fn a_stop_that_does_not_fire_changes_nothing() {
        let stop = Stop::when_set(Arc::new(AtomicBool::new(false)))
            .with_deadline(Instant::now() + std::time::Duration::from_secs(3600));
        let plain = search(&Figure41, &mut Figure41Distances { calls: 0 }, &ZeroHeuristic, &PlannerConfig::default());
        let until = search_until(
            &Figure41,
            &mut Figure41Distances { calls: 0 },
            &ZeroHeuristic,
            &PlannerConfig::default(),
            &stop,
        );
        let (plain, until) = (plain.expect("found"), until.expect("found"));
        assert_eq!((plain.nodes, plain.goal, plain.expanded), (until.nodes, until.goal, until.expanded));
        // The budget is still the budget, not a stop.
        let mut distances = CancelsAt { calls: 0, at: 0, flag: Arc::new(AtomicBool::new(false)) };
        let result = search_until(&Endless, &mut distances, &ZeroHeuristic, &PlannerConfig { node_budget: 50 }, &stop);
        assert_eq!(result.err(), Some(PlanError::NodeBudgetExceeded { budget: 50 }));
    }

    #[test]
    fn negative_distances_are_refused() {
        struct Negative;
        impl PairDistance<u8> for Negative {
            fn distances(&mut self, _j: usize, states: &[&u8]) -> Vec<f64> {
                vec![-1.0; states.len()]
            }
        }
        let result = search(&Figure41, &mut Negative, &ZeroHeuristic, &PlannerConfig::default());
        assert_eq!(result.err(), Some(PlanError::BadCost(-1.0)));
    }
}
