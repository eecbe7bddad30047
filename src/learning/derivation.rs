//! Derivation (§4.5, Eq. 4.7): from a better policy, the least changes to the distances of
//! the state pairs involved that make A* choose that policy by a margin ε.
//!
//! The changes are computed exactly on a table of distances, before any network is involved
//! (DESIGN.md, "Derivation and retraining"):
//!
//! ```text
//! table ← current distances of every state pair of the given trees
//! repeat (≤ d rounds):
//!     π* ← A* on the table, with ε added to every pair of π_new    (margin-augmented)
//!     if π* takes π_new's actions: stop, converged
//!     gap ← cost(π_new) − cost(π*)                                   (both augmented)
//!     raise the pairs of π* not on π_new, lower those of π_new not on π* (never below 0),
//!     sharing the gap between them
//! ```
//!
//! Adding ε to π_new's pairs in the check asks that every other policy cost at least ε more
//! per pair of π_new it leaves out: the max-margin condition of maximum margin planning.
//! Pairs the table never changes keep their current value as target, which anchors the
//! network where it is already right.

use std::collections::{HashMap, HashSet};

use serde::{Deserialize, Serialize};

use crate::planner::astar::{self, PairDistance, PlannerConfig, Search, ZeroHeuristic};
use crate::planner::household::HouseholdSpace;
use crate::world::{Action, WorldState};

/// A state pair: internal state and observed index.
pub type Pair = (WorldState, usize);

/// One step of a policy path: the pair reached and the action cost paid to reach it.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct PathPair {
    /// The internal state.
    pub state: WorldState,
    /// The observed index.
    pub observed_idx: usize,
    /// The action taken from the previous pair, if any.
    pub action: Option<Action>,
    /// The action cost from the previous pair, in thousandths (exact, hashable).
    action_cost_milli: i64,
}

impl PathPair {
    /// The action cost from the previous pair.
    pub fn action_cost(&self) -> f64 {
        self.action_cost_milli as f64 / 1000.0
    }

    fn pair(&self) -> Pair {
        (self.state.clone(), self.observed_idx)
    }
}

/// The actions of a policy path: what is executed, whatever observed states the pairs are
/// matched to.
pub fn path_actions(path: &[PathPair]) -> Vec<Action> {
    path.iter().filter_map(|p| p.action).collect()
}

/// The policy of a search as the pairs it passes through, the start first.
pub fn policy_path(search: &Search<WorldState, Action>) -> Vec<PathPair> {
    search
        .policy()
        .iter()
        .map(|&id| {
            let node = &search.nodes[id];
            PathPair {
                state: node.state.clone(),
                observed_idx: node.observed_idx,
                action: node.action,
                action_cost_milli: (node.action_cost * 1000.0).round() as i64,
            }
        })
        .collect()
}

/// Limits of one derivation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DerivationConfig {
    /// ε: by how much the better policy must be cheaper than every other.
    pub margin: f64,
    /// d: the most rounds of table changes.
    pub max_rounds: usize,
    /// The planner's limits for the table searches.
    pub planner: PlannerConfig,
}

impl Default for DerivationConfig {
    /// The original program's margin 0.6 and 100 rounds.
    fn default() -> Self {
        Self { margin: 0.6, max_rounds: 100, planner: PlannerConfig::default() }
    }
}

/// A derived distance target for one state pair.
#[derive(Debug, Clone, PartialEq)]
pub struct Target {
    /// The pair.
    pub pair: Pair,
    /// The distance the network should give it.
    pub value: f64,
    /// Whether derivation changed it (otherwise it anchors the current value).
    pub changed: bool,
}

/// What a derivation produced.
#[derive(Debug, Clone, PartialEq)]
pub struct Derivation {
    /// A target for every pair of the table.
    pub targets: Vec<Target>,
    /// How many table rounds it took.
    pub rounds: usize,
    /// Whether A* on the table yields the better policy by the margin.
    pub converged: bool,
}

/// The distance table searched during derivation: pairs first seen are looked up in the
/// current distance and remembered.
struct Table<'a, P> {
    current: &'a mut P,
    original: HashMap<Pair, f64>,
    values: HashMap<Pair, f64>,
    bonus_pairs: HashSet<Pair>,
    bonus: f64,
}

impl<P: PairDistance<WorldState>> Table<'_, P> {
    fn value(&mut self, pair: &Pair) -> f64 {
        if let Some(&v) = self.values.get(pair) {
            return v;
        }
        let v = self.current.distances(pair.1, &[&pair.0])[0];
        self.original.insert(pair.clone(), v);
        self.values.insert(pair.clone(), v);
        v
    }
}

impl<P: PairDistance<WorldState>> PairDistance<WorldState> for Table<'_, P> {
    fn distances(&mut self, observed_idx: usize, states: &[&WorldState]) -> Vec<f64> {
        let missing: Vec<&WorldState> =
            states.iter().copied().filter(|s| !self.values.contains_key(&((*s).clone(), observed_idx))).collect();
        if !missing.is_empty() {
            let fresh = self.current.distances(observed_idx, &missing);
            for (s, v) in missing.into_iter().zip(fresh) {
                self.original.insert((s.clone(), observed_idx), v);
                self.values.insert((s.clone(), observed_idx), v);
            }
        }
        states
            .iter()
            .map(|s| {
                let pair = ((*s).clone(), observed_idx);
                let bonus = if self.bonus_pairs.contains(&pair) { self.bonus } else { 0.0 };
                self.values[&pair] + bonus
            })
            .collect()
    }
}

/// Derives distance targets that make A* over `space` choose `better` (a policy path, start
/// first). `current` gives the distances before derivation; `trees` are the searches whose
/// pairs seed the table (the current policy's and the better policy's).
pub fn derive<P: PairDistance<WorldState>>(
    space: &HouseholdSpace<'_>,
    current: &mut P,
    trees: &[&Search<WorldState, Action>],
    better: &[PathPair],
    config: &DerivationConfig,
) -> Result<Derivation, astar::PlanError> {
    let better_pairs: Vec<Pair> = better.iter().skip(1).map(PathPair::pair).collect();
    let mut table = Table {
        current,
        original: HashMap::new(),
        values: HashMap::new(),
        bonus_pairs: better_pairs.iter().cloned().collect(),
        bonus: config.margin,
    };
    for tree in trees {
        for node in &tree.nodes {
            table.value(&(node.state.clone(), node.observed_idx));
        }
    }
    for pair in &better_pairs {
        table.value(pair);
    }
    let better_set: HashSet<Pair> = better_pairs.iter().cloned().collect();
    let better_action_cost: f64 = better.iter().skip(1).map(PathPair::action_cost).sum();
    let better_actions = path_actions(better);

    let mut rounds = 0;
    let mut converged = false;
    while rounds < config.max_rounds {
        let search = astar::search(space, &mut table, &ZeroHeuristic, &config.planner)?;
        let found = policy_path(&search);
        // The same actions matched to other observed states are the same policy: demanding one
        // matching would make tasks that share state pairs fight over them.
        if path_actions(&found) == better_actions {
            converged = true;
            break;
        }
        rounds += 1;
        let better_cost: f64 =
            better_action_cost + better_pairs.iter().map(|p| table.values[p] + config.margin).sum::<f64>();
        // Tolerance so that rounding never leaves the two policies exactly tied.
        let gap = (better_cost - search.goal_cost()).max(0.0) + 1e-6;
        let raise: Vec<Pair> = found.iter().skip(1).map(PathPair::pair).filter(|p| !better_set.contains(p)).collect();
        let found_set: HashSet<Pair> = found.iter().skip(1).map(PathPair::pair).collect();
        let lower: Vec<&Pair> = better_pairs.iter().filter(|p| !found_set.contains(*p)).collect();
        let share = gap / (raise.len() + lower.len()).max(1) as f64;
        let mut leftover = 0.0;
        for pair in lower {
            let value = table.values[pair];
            let step = share.min(value);
            leftover += share - step;
            table.values.insert(pair.clone(), value - step);
        }
        if raise.is_empty() {
            // Nothing left to raise: whatever could not be lowered stays undone, and the next
            // round (or the round limit) tells whether that was enough.
            continue;
        }
        let up = share + leftover / raise.len() as f64;
        for pair in raise {
            if let Some(v) = table.values.get_mut(&pair) {
                *v += up;
            }
        }
    }
    let mut targets: Vec<Target> = table
        .values
        .iter()
        .map(|(pair, &value)| {
            let original = table.original[pair];
            Target { pair: pair.clone(), value, changed: (value - original).abs() > 1e-12 }
        })
        .collect();
    // HashMap order is not deterministic; targets feed training, which must be.
    targets.sort_by(|a, b| (a.pair.1, &a.pair.0).cmp(&(b.pair.1, &b.pair.0)));
    Ok(Derivation { targets, rounds, converged })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::distance::{HandCodedDistance, RandomDistance};
    use crate::planner::household::ObservedDistance;
    use crate::planner::{Imitation, PlannerConfig};
    use crate::task::catalog::Catalog;
    use crate::world::AgentSpec;

    /// Plays the retrained network: the derived targets, and the old distance elsewhere.
    struct Lookup<'a> {
        targets: HashMap<Pair, f64>,
        fallback: ObservedDistance<'a, RandomDistance>,
    }

    impl PairDistance<WorldState> for Lookup<'_> {
        fn distances(&mut self, j: usize, states: &[&WorldState]) -> Vec<f64> {
            let fallback = self.fallback.distances(j, states);
            states.iter().zip(fallback).map(|(s, f)| *self.targets.get(&((*s).clone(), j)).unwrap_or(&f)).collect()
        }
    }

    #[test]
    fn a_derivation_makes_a_star_choose_the_better_policy() {
        let catalog = Catalog::builtin();
        let agent = AgentSpec::imitator();
        let hand = HandCodedDistance::new();
        let random = RandomDistance::new(5);
        for id in ["trash-paper", "toy-blue", "futon-cotton", "new-double-trash"] {
            let task = catalog.get(id).expect("in catalog");
            let imitation = Imitation::new(task, &agent).expect("capable");
            let current = imitation.plan(&random, &PlannerConfig::default()).expect("plans");
            let good = imitation.plan(&hand, &PlannerConfig::default()).expect("plans");
            let better = policy_path(&good.search);
            assert_ne!(policy_path(&current.search), better, "{id}: random already imitates");

            let mut random_pairs = ObservedDistance::new(task, &random);
            let trees = [&current.search, &good.search];
            let derivation =
                derive(&imitation.space(), &mut random_pairs, &trees, &better, &DerivationConfig::default())
                    .expect("derives");
            assert!(derivation.converged, "{id}: {} rounds", derivation.rounds);
            assert!(derivation.rounds >= 1);
            assert!(derivation.targets.iter().all(|t| t.value >= 0.0));
            assert!(derivation.targets.iter().any(|t| !t.changed), "{id}: some pairs anchor");

            let targets = derivation.targets.iter().map(|t| (t.pair.clone(), t.value)).collect();
            let mut lookup = Lookup { targets, fallback: ObservedDistance::new(task, &random) };
            let replanned = astar::search(&imitation.space(), &mut lookup, &ZeroHeuristic, &PlannerConfig::default())
                .expect("plans");
            assert_eq!(path_actions(&policy_path(&replanned)), path_actions(&better), "{id}");
        }
    }

    #[test]
    fn unchanged_pairs_keep_their_current_distance() {
        let task = Catalog::builtin().get("simple-00").expect("in catalog");
        let agent = AgentSpec::imitator();
        let imitation = Imitation::new(task, &agent).expect("capable");
        let hand = HandCodedDistance::new();
        let good = imitation.plan(&hand, &PlannerConfig::default()).expect("plans");
        let better = policy_path(&good.search);
        let mut pairs = ObservedDistance::new(task, &hand);
        let derivation = derive(&imitation.space(), &mut pairs, &[&good.search], &better, &DerivationConfig::default())
            .expect("derives");
        // Hand-coded already prefers the policy by more than the margin: nothing changes.
        assert!(derivation.converged);
        assert_eq!(derivation.rounds, 0);
        assert!(derivation.targets.iter().all(|t| !t.changed));
    }
}
