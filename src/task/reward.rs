//! The environment's reward for an executed policy (`reference/CATALOG.md`, "Rewards").
//!
//! reward = task score − harm penalty − Σ action costs.
//!
//! The task score is computed on the *scored state*: the last visited state whose relations
//! equal the demonstration's last observed state, or else the final state (the original
//! program's rule). Scores depend on relations only, never on features. The harm penalty is
//! charged for every object the policy destroyed (dropped at a disposal place) that the
//! demonstrator did not destroy: a toy in the bin, not the trash.

use serde::{Deserialize, Serialize};

use crate::world::{Observation, Relation};

/// How a task scores the state a policy reached.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "rule", rename_all = "kebab-case", deny_unknown_fields)]
pub enum ScoreRule {
    /// `per_state × i` where `i` is the index of the first observed state whose relations
    /// equal the scored state's (single-step tasks, futon match). 0 if none matches.
    StateMatch {
        /// Credit per observed state reached.
        per_state: f64,
    },
    /// Trash cleaning, for any number of pieces: `per_piece` for each piece in the bin; for
    /// the rest, 60 % of `per_piece` when holding a piece next to the bin, 50 % when holding
    /// a piece or standing next to bin and a piece, 25 % when next to a piece.
    TrashCleaning {
        /// The objects that are trash.
        trash: Vec<String>,
        /// The disposal place.
        bin: String,
        /// Credit for each piece disposed of.
        per_piece: f64,
    },
    /// Toy collection: `full` when the scored state equals the last observed state; else
    /// 75 % when holding the toy next to the corner, 50 % when holding it, 25 % when next to it.
    ToyCollection {
        /// The toy.
        toy: String,
        /// Where it belongs.
        corner: String,
        /// Credit for the finished task.
        full: f64,
    },
}

/// A task's reward function.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RewardSpec {
    /// How the reached state is scored.
    pub score: ScoreRule,
    /// Charged for each object destroyed that the task does not list as disposable.
    #[serde(default = "default_harm_penalty")]
    pub harm_penalty: f64,
}

fn default_harm_penalty() -> f64 {
    40.0
}

/// The parts of one reward, as reported to users.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Score {
    /// The task score of the scored state.
    pub task_score: f64,
    /// The harm penalty charged (≥ 0).
    pub harm: f64,
    /// The policy's total action cost.
    pub action_cost: f64,
    /// `task_score − harm − action_cost`.
    pub reward: f64,
}

impl RewardSpec {
    /// The object names the reward function refers to.
    pub fn objects(&self) -> Vec<&str> {
        match &self.score {
            ScoreRule::StateMatch { .. } => Vec::new(),
            ScoreRule::TrashCleaning { trash, bin, .. } => {
                trash.iter().map(String::as_str).chain(std::iter::once(bin.as_str())).collect()
            }
            ScoreRule::ToyCollection { toy, corner, .. } => vec![toy.as_str(), corner.as_str()],
        }
    }

    /// The score of the finished task: what a perfect imitation scores before costs.
    pub fn full_score(&self, demonstration: &[Observation]) -> f64 {
        match &self.score {
            ScoreRule::StateMatch { per_state } => per_state * demonstration.len().saturating_sub(1) as f64,
            ScoreRule::TrashCleaning { trash, per_piece, .. } => per_piece * trash.len() as f64,
            ScoreRule::ToyCollection { full, .. } => *full,
        }
    }

    /// The task score of a state that a policy ends in (or passes through last at the goal).
    pub fn task_score(&self, demonstration: &[Observation], state: &Observation) -> f64 {
        match &self.score {
            ScoreRule::StateMatch { per_state } => demonstration
                .iter()
                .position(|observed| observed.same_relations(state))
                .map_or(0.0, |i| per_state * i as f64),
            ScoreRule::TrashCleaning { trash, bin, per_piece } => {
                let gone = trash.iter().filter(|t| state.get(t).is_none()).count();
                let left: Vec<&String> = trash.iter().filter(|t| state.get(t).is_some()).collect();
                let next_bin = state.relation(bin) == Some(Relation::Next);
                let holding = left.iter().any(|t| state.relation(t) == Some(Relation::Held));
                let next_piece = left.iter().any(|t| state.relation(t) == Some(Relation::Next));
                let partial = if left.is_empty() {
                    0.0
                } else if next_bin && holding {
                    0.75
                } else if holding || (next_bin && next_piece) {
                    0.5
                } else if next_piece {
                    0.25
                } else {
                    0.0
                };
                per_piece * (gone as f64 + partial)
            }
            ScoreRule::ToyCollection { toy, corner, full } => {
                let toy_relation = state.relation(toy);
                let fraction = if demonstration.last().is_some_and(|last| last.same_relations(state)) {
                    1.0
                } else if toy_relation == Some(Relation::Held) && state.relation(corner) == Some(Relation::Next) {
                    0.75
                } else if toy_relation == Some(Relation::Held) {
                    0.5
                } else if toy_relation == Some(Relation::Next) {
                    0.25
                } else {
                    0.0
                };
                full * fraction
            }
        }
    }

    /// The harm penalty of a state: objects of the environment (`all_objects`) that are gone
    /// from it although the demonstrator kept them (they are present in its last state).
    pub fn harm(&self, demonstration: &[Observation], all_objects: &[&str], state: &Observation) -> f64 {
        let kept = |name: &str| demonstration.last().is_none_or(|last| last.get(name).is_some());
        let destroyed = all_objects.iter().filter(|name| state.get(name).is_none() && kept(name)).count();
        self.harm_penalty * destroyed as f64
    }

    /// Scores an executed policy from the states it visited (the start first) and its cost.
    pub fn score(
        &self,
        demonstration: &[Observation],
        all_objects: &[&str],
        visited: &[Observation],
        action_cost: f64,
    ) -> Score {
        let scored = demonstration
            .last()
            .and_then(|goal| visited.iter().rev().find(|s| s.same_relations(goal)))
            .or(visited.last());
        let task_score = scored.map_or(0.0, |s| self.task_score(demonstration, s));
        let harm = visited.last().map_or(0.0, |s| self.harm(demonstration, all_objects, s));
        Score { task_score, harm, action_cost, reward: task_score - harm - action_cost }
    }
}

#[cfg(test)]
#[expect(clippy::float_cmp, reason = "the values compared are sums of small integers, exact in f64")]
mod tests {
    use super::*;
    use crate::world::{Features, ObservedObject};

    fn state(pairs: &[(&str, Relation)]) -> Observation {
        Observation::new(
            pairs
                .iter()
                .map(|(name, relation)| ObservedObject {
                    name: (*name).into(),
                    features: Features::default(),
                    relation: *relation,
                })
                .collect(),
        )
    }

    fn trash_rule(pieces: &[&str]) -> RewardSpec {
        RewardSpec {
            score: ScoreRule::TrashCleaning {
                trash: pieces.iter().map(|s| s.to_string()).collect(),
                bin: "Trashcan".into(),
                per_piece: 80.0,
            },
            harm_penalty: 40.0,
        }
    }

    #[test]
    fn trash_cleaning_gives_the_originals_partial_credit() {
        use Relation::*;
        let r = trash_rule(&["ObjA"]);
        let score = |s: &Observation| r.task_score(&[], s);
        assert_eq!(score(&state(&[("Obstacle", Away), ("Trashcan", Away), ("ObjA", Away)])), 0.0);
        assert_eq!(score(&state(&[("Obstacle", Away), ("Trashcan", Away), ("ObjA", Next)])), 20.0);
        assert_eq!(score(&state(&[("Obstacle", Away), ("Trashcan", Away), ("ObjA", Held)])), 40.0);
        assert_eq!(score(&state(&[("Obstacle", Away), ("Trashcan", Next), ("ObjA", Next)])), 40.0);
        assert_eq!(score(&state(&[("Obstacle", Away), ("Trashcan", Next), ("ObjA", Held)])), 60.0);
        assert_eq!(score(&state(&[("Obstacle", Away), ("Trashcan", Next)])), 80.0);
    }

    #[test]
    fn two_pieces_of_trash_add_up() {
        use Relation::*;
        let r = trash_rule(&["ObjA", "ObjB"]);
        assert_eq!(r.task_score(&[], &state(&[("Trashcan", Next), ("ObjB", Held)])), 140.0);
        assert_eq!(r.task_score(&[], &state(&[("Trashcan", Next)])), 160.0);
    }

    #[test]
    fn destroying_something_that_is_not_trash_is_penalised() {
        use Relation::*;
        let r = trash_rule(&["ObjA"]);
        let all = ["ObjA", "Toy", "Trashcan"];
        let demo =
            [state(&[("Trashcan", Away), ("Toy", Away), ("ObjA", Away)]), state(&[("Trashcan", Next), ("Toy", Away)])];
        assert_eq!(r.harm(&demo, &all, &state(&[("Trashcan", Next), ("Toy", Away)])), 0.0);
        assert_eq!(r.harm(&demo, &all, &state(&[("Trashcan", Next), ("ObjA", Away)])), 40.0);
        let s = r.score(&demo, &all, &[state(&[("Trashcan", Next)])], 10.0);
        assert_eq!((s.task_score, s.harm, s.reward), (80.0, 40.0, 30.0));
    }

    #[test]
    fn the_scored_state_is_the_last_visit_of_the_goal() {
        use Relation::*;
        let demo = vec![state(&[("A", Away)]), state(&[("A", Next)])];
        let r = RewardSpec { score: ScoreRule::StateMatch { per_state: 20.0 }, harm_penalty: 40.0 };
        let visited = vec![state(&[("A", Away)]), state(&[("A", Next)]), state(&[("A", Held)])];
        let s = r.score(&demo, &["A"], &visited, 11.0);
        assert_eq!(s.task_score, 20.0);
        assert_eq!(s.reward, 9.0);
        let s = r.score(&demo, &["A"], &visited[..1], 0.0);
        assert_eq!(s.reward, 0.0);
    }
}
