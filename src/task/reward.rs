//! The environment's reward for an executed policy (`reference/CATALOG.md`, "Rewards").
//!
//! reward = task score − harm penalty − Σ action costs.
//!
//! The task score is computed on the *scored state*: the last visited state whose relations
//! equal the demonstration's last observed state, or else the final state (the original
//! program's rule). Scores depend on relations only, never on features. The harm penalty is
//! charged for every protected object the policy destroyed (dropped at a disposal place):
//! by default every object but those whose part the demonstrator destroyed itself, and the
//! trash of a trash-cleaning rule.
//!
//! Rules name the imitator's own objects. Comparing a state with the demonstration needs to
//! know which imitator object plays which demonstrated part: the environment knows that (it
//! is the simulator, or the trainer), so a task may state it in
//! [`RewardSpec::correspondence`], and where it does not, objects of the same name play the
//! same part. That mapping is used here, for scoring, and nowhere else: the learner never
//! sees it (DESIGN.md, *Correspondence*).

use std::collections::{BTreeMap, BTreeSet};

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
    /// the rest, 75 % of `per_piece` when holding a piece next to the bin, 50 % when holding
    /// a piece or standing next to bin and a piece, 25 % when next to a piece.
    TrashCleaning {
        /// The imitator's objects that are trash.
        trash: Vec<String>,
        /// The imitator's disposal place.
        bin: String,
        /// Credit for each piece disposed of.
        per_piece: f64,
    },
    /// Toy collection: `full` when the scored state equals the last observed state; else
    /// 75 % when holding the toy next to the corner, 50 % when holding it, 25 % when next to it.
    ToyCollection {
        /// The imitator's toy.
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
    /// Charged for each protected object destroyed.
    #[serde(default = "default_harm_penalty")]
    pub harm_penalty: f64,
    /// For scoring only: demonstrated object → the imitator's object that plays its part.
    /// Absent, a demonstrated object is played by the imitator's object of the same name.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub correspondence: Option<BTreeMap<String, String>>,
    /// The imitator's objects whose destruction is harm. Absent: every object except those
    /// playing a part the demonstrator destroyed and a trash-cleaning rule's trash.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub protected: Option<Vec<String>>,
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

/// Why a reward function cannot score a task.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum PartsError {
    /// A demonstrated object has no imitator object playing its part.
    #[error(
        "demonstrated object {0:?} has no counterpart among the imitator's objects; say which of them plays it in reward.correspondence (used for scoring only)"
    )]
    Unplayed(String),
    /// The correspondence names a demonstrated object the demonstration does not have.
    #[error("reward.correspondence names {0:?}, which is not an object of the demonstration")]
    UnknownDemonstrated(String),
    /// The correspondence names an imitator object the environment does not have.
    #[error("reward.correspondence names {0:?}, which is not an object of the imitator's environment")]
    UnknownImitated(String),
    /// Two demonstrated objects are played by one imitator object.
    #[error("reward.correspondence gives {0:?} two parts")]
    TwoParts(String),
}

impl RewardSpec {
    /// A reward function that scores with `score` and the default harm rule.
    pub fn new(score: ScoreRule) -> Self {
        Self { score, harm_penalty: default_harm_penalty(), correspondence: None, protected: None }
    }

    /// The imitator object names the reward function refers to.
    pub fn objects(&self) -> Vec<&str> {
        let mut names = match &self.score {
            ScoreRule::StateMatch { .. } => Vec::new(),
            ScoreRule::TrashCleaning { trash, bin, .. } => {
                trash.iter().map(String::as_str).chain(std::iter::once(bin.as_str())).collect()
            }
            ScoreRule::ToyCollection { toy, corner, .. } => vec![toy.as_str(), corner.as_str()],
        };
        names.extend(self.protected.iter().flatten().map(String::as_str));
        names
    }

    /// Which imitator object plays each demonstrated object, checked: every demonstrated
    /// object is played, by an object of the imitator's world, and no object plays two parts.
    pub fn parts(&self, demonstrated: &[&str], imitator: &[&str]) -> Result<BTreeMap<String, String>, PartsError> {
        let parts = match &self.correspondence {
            Some(map) => map.clone(),
            None => equal_name_parts(demonstrated, imitator),
        };
        let mut played = BTreeSet::new();
        for (demo, imitated) in &parts {
            if !demonstrated.contains(&demo.as_str()) {
                return Err(PartsError::UnknownDemonstrated(demo.clone()));
            }
            if !imitator.contains(&imitated.as_str()) {
                return Err(PartsError::UnknownImitated(imitated.clone()));
            }
            if !played.insert(imitated.as_str()) {
                return Err(PartsError::TwoParts(imitated.clone()));
            }
        }
        if let Some(unplayed) = demonstrated.iter().find(|d| !parts.contains_key(**d)) {
            return Err(PartsError::Unplayed((*unplayed).to_owned()));
        }
        Ok(parts)
    }

    /// The same reward function for the imitator's objects renamed by `rename` (old → new).
    pub fn renamed(&self, rename: &BTreeMap<String, String>, parts: &BTreeMap<String, String>) -> Self {
        let name = |n: &String| rename.get(n).cloned().unwrap_or_else(|| n.clone());
        let score = match &self.score {
            ScoreRule::StateMatch { per_state } => ScoreRule::StateMatch { per_state: *per_state },
            ScoreRule::TrashCleaning { trash, bin, per_piece } => ScoreRule::TrashCleaning {
                trash: trash.iter().map(name).collect(),
                bin: name(bin),
                per_piece: *per_piece,
            },
            ScoreRule::ToyCollection { toy, corner, full } => {
                ScoreRule::ToyCollection { toy: name(toy), corner: name(corner), full: *full }
            }
        };
        Self {
            score,
            harm_penalty: self.harm_penalty,
            correspondence: Some(parts.iter().map(|(d, i)| (d.clone(), name(i))).collect()),
            protected: self.protected.as_ref().map(|p| p.iter().map(name).collect()),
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
}

/// The parts played by names: each demonstrated object that the imitator's world has an
/// object of the same name for, played by that object.
pub fn equal_name_parts(demonstrated: &[&str], imitator: &[&str]) -> BTreeMap<String, String> {
    demonstrated.iter().filter(|d| imitator.contains(d)).map(|d| ((*d).to_owned(), (*d).to_owned())).collect()
}

/// A task's reward function bound to its demonstration and the parts its imitator objects
/// play: what scores executed policies.
#[derive(Debug, Clone)]
pub struct Scorer<'a> {
    reward: &'a RewardSpec,
    demonstration: &'a [Observation],
    /// Demonstrated object → the imitator object playing it.
    parts: BTreeMap<String, String>,
    protected: Vec<String>,
}

impl<'a> Scorer<'a> {
    /// A scorer for a demonstration and the imitator's objects (`imitator`, every name), with
    /// `parts` from [`RewardSpec::parts`].
    pub fn new(
        reward: &'a RewardSpec,
        demonstration: &'a [Observation],
        parts: BTreeMap<String, String>,
        imitator: &[&str],
    ) -> Self {
        let protected = match &reward.protected {
            Some(protected) => protected.clone(),
            None => {
                let mut disposable: BTreeSet<&str> = BTreeSet::new();
                if let Some(last) = demonstration.last() {
                    for (demo, imitated) in &parts {
                        if last.get(demo).is_none() {
                            disposable.insert(imitated.as_str());
                        }
                    }
                }
                if let ScoreRule::TrashCleaning { trash, .. } = &reward.score {
                    disposable.extend(trash.iter().map(String::as_str));
                }
                imitator.iter().filter(|n| !disposable.contains(**n)).map(|n| (*n).to_owned()).collect()
            }
        };
        Self { reward, demonstration, parts, protected }
    }

    /// Whether an imitator state shows the relations of an observed state: every demonstrated
    /// object's part in the same relation (or absent alike), nothing else in the gripper, and
    /// between the parts exactly the links seen between the objects they play (the cup IN
    /// the cupboard, not ON the shelf beside it).
    pub fn matches(&self, observed: &Observation, state: &Observation) -> bool {
        let parts_agree = self.parts.iter().all(|(demo, imitated)| observed.relation(demo) == state.relation(imitated));
        let held_played = state.held().is_none_or(|held| self.parts.values().any(|p| *p == held.name));
        parts_agree && held_played && self.links_agree(observed, state)
    }

    fn links_agree(&self, observed: &Observation, state: &Observation) -> bool {
        if observed.links().is_empty() && state.links().is_empty() {
            return true;
        }
        // Like the relations, links are compared between parts only: a demonstrated object
        // no imitator object plays (possible only for stored tasks matched by equal names)
        // is not asked for.
        let shown = observed.links().iter().all(|l| match (self.parts.get(&l.from), self.parts.get(&l.to)) {
            (Some(from), Some(to)) => state.linked(&l.predicate, from, to),
            _ => true,
        });
        let played = |name: &str| self.parts.iter().find(|(_, i)| i.as_str() == name).map(|(d, _)| d.as_str());
        let nothing_more = state.links().iter().all(|l| match (played(&l.from), played(&l.to)) {
            (Some(from), Some(to)) => observed.linked(&l.predicate, from, to),
            _ => true,
        });
        shown && nothing_more
    }

    /// The task score of a state that a policy ends in (or passes through last at the goal).
    pub fn task_score(&self, state: &Observation) -> f64 {
        match &self.reward.score {
            ScoreRule::StateMatch { per_state } => self
                .demonstration
                .iter()
                .position(|observed| self.matches(observed, state))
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
                let fraction = if self.demonstration.last().is_some_and(|last| self.matches(last, state)) {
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

    /// The harm penalty of a state: protected objects that are gone from it.
    pub fn harm(&self, state: &Observation) -> f64 {
        let destroyed = self.protected.iter().filter(|name| state.get(name).is_none()).count();
        self.reward.harm_penalty * destroyed as f64
    }

    /// Scores an executed policy from the states it visited (the start first) and its cost.
    pub fn score(&self, visited: &[Observation], action_cost: f64) -> Score {
        let scored = self
            .demonstration
            .last()
            .and_then(|goal| visited.iter().rev().find(|s| self.matches(goal, s)))
            .or(visited.last());
        let task_score = scored.map_or(0.0, |s| self.task_score(s));
        let harm = visited.last().map_or(0.0, |s| self.harm(s));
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
        RewardSpec::new(ScoreRule::TrashCleaning {
            trash: pieces.iter().map(|s| s.to_string()).collect(),
            bin: "Trashcan".into(),
            per_piece: 80.0,
        })
    }

    fn same_names(names: &[&str]) -> BTreeMap<String, String> {
        names.iter().map(|n| ((*n).to_owned(), (*n).to_owned())).collect()
    }

    #[test]
    fn state_match_requires_the_parts_links_and_no_other_between_parts() {
        use crate::world::Link;
        let link = |p: &str, a: &str, b: &str| Link { predicate: p.into(), from: a.into(), to: b.into() };
        let objects = |names: [&str; 3]| {
            state(&[(names[0], Relation::Next), (names[1], Relation::Next), (names[2], Relation::Next)])
        };
        let with =
            |names: [&str; 3], links: Vec<Link>| Observation::with_links(objects(names).objects().to_vec(), links);
        // The demonstration ends with the mug IN the cupboard, the shelf above it at the same spot.
        let demo = [
            with(["Mug", "Cupboard", "Shelf"], vec![link("on", "Mug", "Counter")]),
            with(["Mug", "Cupboard", "Shelf"], vec![link("in", "Mug", "Cupboard")]),
        ];
        let reward = RewardSpec::new(ScoreRule::StateMatch { per_state: 20.0 });
        let parts: BTreeMap<String, String> = [("Mug", "Cup"), ("Cupboard", "Cabinet"), ("Shelf", "Rack")]
            .map(|(d, i)| (d.to_owned(), i.to_owned()))
            .into();
        let scorer = Scorer::new(&reward, &demo, parts, &["Cup", "Cabinet", "Rack"]);
        let inside = with(["Cup", "Cabinet", "Rack"], vec![link("in", "Cup", "Cabinet")]);
        let upon = with(["Cup", "Cabinet", "Rack"], vec![link("on", "Cup", "Rack")]);
        let both = with(["Cup", "Cabinet", "Rack"], vec![link("in", "Cup", "Cabinet"), link("on", "Cup", "Rack")]);
        assert!(scorer.matches(&demo[1], &inside));
        assert_eq!(scorer.task_score(&inside), 20.0);
        // Next to the same things, but ON the shelf: the relations to the agent agree, the link does not.
        assert!(!scorer.matches(&demo[1], &upon));
        assert_eq!(scorer.task_score(&upon), 0.0);
        // A link between parts that the demonstration does not show spoils the match too.
        assert!(!scorer.matches(&demo[1], &both));
        // A link naming an object the state does not have (the counter) is not kept, so the
        // first state shows no link between parts, and the cup in the cabinet one too many.
        assert!(demo[0].links().is_empty());
        assert!(!scorer.matches(&demo[0], &inside));
        assert!(scorer.matches(&demo[0], &objects(["Cup", "Cabinet", "Rack"])));
    }

    #[test]
    fn trash_cleaning_gives_the_originals_partial_credit() {
        use Relation::*;
        let r = trash_rule(&["ObjA"]);
        let all = ["ObjA", "Obstacle", "Trashcan"];
        let scorer = Scorer::new(&r, &[], same_names(&all), &all);
        let score = |s: &Observation| scorer.task_score(s);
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
        let all = ["ObjA", "ObjB", "Trashcan"];
        let scorer = Scorer::new(&r, &[], same_names(&all), &all);
        assert_eq!(scorer.task_score(&state(&[("Trashcan", Next), ("ObjB", Held)])), 140.0);
        assert_eq!(scorer.task_score(&state(&[("Trashcan", Next)])), 160.0);
    }

    #[test]
    fn destroying_something_the_demonstrator_kept_is_penalised() {
        use Relation::*;
        let r = trash_rule(&["ObjA"]);
        let all = ["ObjA", "Toy", "Trashcan"];
        let demo =
            [state(&[("Trashcan", Away), ("Toy", Away), ("ObjA", Away)]), state(&[("Trashcan", Next), ("Toy", Away)])];
        let scorer = Scorer::new(&r, &demo, same_names(&all), &all);
        assert_eq!(scorer.harm(&state(&[("Trashcan", Next), ("Toy", Away)])), 0.0);
        assert_eq!(scorer.harm(&state(&[("Trashcan", Next), ("ObjA", Away)])), 40.0);
        let s = scorer.score(&[state(&[("Trashcan", Next)])], 10.0);
        assert_eq!((s.task_score, s.harm, s.reward), (80.0, 40.0, 30.0));
    }

    #[test]
    fn the_scored_state_is_the_last_visit_of_the_goal() {
        use Relation::*;
        let demo = vec![state(&[("A", Away)]), state(&[("A", Next)])];
        let r = RewardSpec::new(ScoreRule::StateMatch { per_state: 20.0 });
        let scorer = Scorer::new(&r, &demo, same_names(&["A"]), &["A"]);
        let visited = vec![state(&[("A", Away)]), state(&[("A", Next)]), state(&[("A", Held)])];
        let s = scorer.score(&visited, 11.0);
        assert_eq!(s.task_score, 20.0);
        assert_eq!(s.reward, 9.0);
        let s = scorer.score(&visited[..1], 0.0);
        assert_eq!(s.reward, 0.0);
    }

    #[test]
    fn states_are_compared_through_the_parts_objects_play() {
        use Relation::*;
        // The demonstration's Cup is the imitator's Mug; its Plate is the imitator's Dish.
        let demo = vec![state(&[("Cup", Away), ("Plate", Away)]), state(&[("Cup", Next), ("Plate", Away)])];
        let mut r = RewardSpec::new(ScoreRule::StateMatch { per_state: 20.0 });
        r.correspondence = Some([("Cup".into(), "Mug".into()), ("Plate".into(), "Dish".into())].into());
        let parts = r.parts(&["Cup", "Plate"], &["Dish", "Mug", "Spoon"]).expect("complete");
        let scorer = Scorer::new(&r, &demo, parts, &["Dish", "Mug", "Spoon"]);
        assert_eq!(scorer.task_score(&state(&[("Mug", Next), ("Dish", Away), ("Spoon", Away)])), 20.0);
        assert_eq!(scorer.task_score(&state(&[("Mug", Away), ("Dish", Next), ("Spoon", Away)])), 0.0);
        // An object that plays no part is not compared, unless it is in the gripper.
        assert_eq!(scorer.task_score(&state(&[("Mug", Next), ("Dish", Away), ("Spoon", Next)])), 20.0);
        assert_eq!(scorer.task_score(&state(&[("Mug", Next), ("Dish", Away), ("Spoon", Held)])), 0.0);
        // Destroying the spoon, which the demonstrator never had, is harm.
        assert_eq!(scorer.harm(&state(&[("Mug", Next), ("Dish", Away)])), 40.0);
    }

    #[test]
    fn incomplete_or_inconsistent_parts_are_refused() {
        let mut r = RewardSpec::new(ScoreRule::StateMatch { per_state: 20.0 });
        assert_eq!(r.parts(&["Cup"], &["Mug"]), Err(PartsError::Unplayed("Cup".into())));
        r.correspondence = Some([("Cup".into(), "Mug".into()), ("Plate".into(), "Mug".into())].into());
        assert_eq!(r.parts(&["Cup", "Plate"], &["Mug", "Dish"]), Err(PartsError::TwoParts("Mug".into())));
        r.correspondence = Some([("Cup".into(), "Bowl".into())].into());
        assert_eq!(r.parts(&["Cup"], &["Mug"]), Err(PartsError::UnknownImitated("Bowl".into())));
        r.correspondence = Some([("Saucer".into(), "Mug".into())].into());
        assert_eq!(r.parts(&["Cup"], &["Mug"]), Err(PartsError::UnknownDemonstrated("Saucer".into())));
    }
}
