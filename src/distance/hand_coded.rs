//! The *hand-coded* baseline of §5.4: a distance written by someone who knows the training
//! tasks, stated only in terms of features and relations.
//!
//! Nothing ties an observed object to an internal one but what they look like: the distance
//! first decides which internal object each observed object stands for, then compares
//! relations. Two objects *match exactly* when their features are equal, and *partially*
//! when a [`FeatureWildcard`] lets an attribute be ignored, or when each has a twin on its
//! own side (another object with the same features: the report's "as long as the objects in
//! the internal state have the same color and texture", which pairs the futon and the sofa
//! that match each other on both sides, whatever the fabric). The correspondence is the
//! assignment (each object used at most once, some left over where the sides differ in
//! number) that matches best as a whole: exact matches before partial ones before none,
//! then, among objects that look alike, pairs that started alike (the same relation in each
//! side's first state: the futon that lay away from the agent, not the sofa next to it),
//! and among equally good assignments the one that costs least below. Matching all objects
//! at once is what finds the toy in DESIGN.md's worked case: the distractor and the corner
//! match exactly, so the toy is the remaining PLASTIC object, whatever colour it has now.
//! Then, per object:
//!
//! * matched, same relation: 0;
//! * matched, HELD where the demonstrator had it NEXT while a [`CarryRule`] applies: a
//!   small cost, and the relations of the other objects are not counted while it is carried;
//!   this is how the report lets the imitator replace PUSH by grab, move and drop;
//! * matched, different relation; left over on one side; or paired without any match: the
//!   mismatch cost.
//!
//! And per link between objects (in domains that show them: a cup IN a cupboard), under the
//! assignment chosen: the mismatch cost for each link that the partners of its objects do
//! not stand in on the other side; while an object is carried, links are not counted either.
//!
//! The default rules are the report's: with a trash bin (BLACK/PLASTIC) around, a GREEN
//! object's texture is ignored; with a toy corner (BROWN/WOOD) around, a PLASTIC object's
//! colour is ignored and it may be carried where the demonstrator pushed it.

use serde::{Deserialize, Serialize};

use super::DistanceFunction;
use super::assignment::{
    MATCH_LEVEL as LEVEL, MAX_TIED, PairScore, Value, assignment_value, best_assignment, keep_most_links,
    least_rank_assignments, link_matches, unkept,
};
use crate::domain::Domain;
use crate::world::{FeatureMatch, Relation, Scene, SceneObject};

/// "When an object like `when_present` is around, objects like `subject` match whatever
/// their `ignore` attributes are."
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FeatureWildcard {
    /// An object with these features must be present (observed or internal side).
    pub when_present: FeatureMatch,
    /// The objects the rule applies to (matched on both sides).
    pub subject: FeatureMatch,
    /// The attributes to ignore when comparing them.
    pub ignore: Vec<String>,
}

/// "An object like `subject` that the demonstrator is NEXT to, while a place like `place` is
/// still AWAY from the demonstrator, may be HELD by the imitator instead; meanwhile the other
/// objects' relations are not counted." Without a place, the object may be held until the
/// demonstrator's stands in a link it did not start in (put on or in something new): where
/// the imitator must lift what the demonstrator shifts in one motion (the blocks world).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CarryRule {
    /// The place the object is being brought to; absent: until the object is placed anew.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub place: Option<FeatureMatch>,
    /// The objects that may be carried instead of pushed.
    pub subject: FeatureMatch,
    /// The distance charged for carrying instead of being next to it.
    pub cost: f64,
}

/// The rules of a hand-coded distance. In a domain file (`"hand_coded"`), a field left out
/// takes the value of a distance without rules: mismatch 20, no wildcard, no carry rule,
/// twins matched, no match by shared attributes. A domain file without `"hand_coded"` gets
/// [`HandCodedRules::rule_free`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HandCodedRules {
    /// The distance of one object that does not match (relation, presence or features).
    #[serde(default = "default_mismatch")]
    pub mismatch: f64,
    /// When feature differences may be ignored.
    #[serde(default)]
    pub wildcards: Vec<FeatureWildcard>,
    /// When carrying may stand in for pushing.
    #[serde(default)]
    pub carry: Vec<CarryRule>,
    /// Whether objects that have a twin on their side (the same features) match partially
    /// objects with a twin on the other side.
    #[serde(default = "yes")]
    pub feature_patterns: bool,
    /// Whether objects that agree on some attribute, though on fewer than all, match
    /// partially (below a wildcard's or twins' match): the cup whose colour changed is still
    /// the CERAMIC one. On in the rules of a domain that gives none.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub shared_attributes: bool,
}

fn default_mismatch() -> f64 {
    20.0
}

fn yes() -> bool {
    true
}

impl HandCodedRules {
    /// The rules a domain file gives its hand-coded distance; none where it gives none.
    pub fn of_domain(domain: &Domain) -> Result<Self, String> {
        match &domain.file.hand_coded {
            Some(rules) => {
                serde_json::from_value(rules.clone()).map_err(|e| format!("domain {}: hand_coded: {e}", domain.name))
            }
            None => Ok(Self::rule_free()),
        }
    }

    /// The rules of a domain whose file gives none, naming no look of any domain: objects
    /// that agree on some attribute match partially, and any object may be held where the
    /// demonstrator's was NEXT until that one is placed anew (the carry of a demonstrator
    /// who shifts in one motion what the imitator lifts first).
    pub fn rule_free() -> Self {
        Self {
            mismatch: default_mismatch(),
            wildcards: Vec::new(),
            carry: vec![CarryRule { place: None, subject: FeatureMatch::default(), cost: 1.0 }],
            feature_patterns: true,
            shared_attributes: true,
        }
    }
}

impl Default for HandCodedRules {
    fn default() -> Self {
        let bin = FeatureMatch::new([("color", "BLACK"), ("texture", "PLASTIC")]);
        let corner = FeatureMatch::new([("color", "BROWN"), ("texture", "WOOD")]);
        let plastic = FeatureMatch::new([("texture", "PLASTIC")]);
        Self {
            mismatch: 20.0,
            wildcards: vec![
                FeatureWildcard {
                    when_present: bin,
                    subject: FeatureMatch::new([("color", "GREEN")]),
                    ignore: vec!["texture".into()],
                },
                FeatureWildcard {
                    when_present: corner.clone(),
                    subject: plastic.clone(),
                    ignore: vec!["color".into()],
                },
            ],
            carry: vec![CarryRule { place: Some(corner), subject: plastic, cost: 1.0 }],
            feature_patterns: true,
            shared_attributes: false,
        }
    }
}

/// The hand-coded distance.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct HandCodedDistance {
    rules: HandCodedRules,
}

/// How well an observed object's features and an internal one's match, best first.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Match {
    Exact,
    Partial,
    /// Some attributes agree ([`HandCodedRules::shared_attributes`]).
    Shared,
    None,
}

/// How well a pair matches as a whole, lower being better: features first, then (among
/// objects that look alike) whether they started alike. An object left without a partner
/// ranks between a partial match and none, so that two objects that do not match at all are
/// paired (one mismatch) rather than both left over (two).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Quality {
    features: Match,
    rank: u32,
}

const LEFT_OVER_RANK: u32 = 2 * LEVEL;

impl Quality {
    fn of(features: Match, o: &SceneObject, i: &SceneObject) -> Self {
        let started_apart = matches!((o.initial, i.initial), (Some(a), Some(b)) if a != b);
        let level = match features {
            Match::Exact => 0,
            Match::Partial => LEVEL,
            // Below a partial match, above leaving both objects without a partner.
            Match::Shared => LEVEL + LEVEL / 2,
            Match::None => 3 * LEVEL,
        };
        Self { features, rank: level + u32::from(started_apart) }
    }
}

/// Scenes with more internal objects than this are matched greedily: the exact assignment
/// is a search over subsets of them. The service allows 8.
const MAX_EXACT_OBJECTS: usize = 12;

const _: () = assert!(MAX_EXACT_OBJECTS <= super::assignment::MAX_OBJECTS);

/// Whether the carry rule is being applied to an assignment.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Mode {
    Relations,
    Carrying,
}

impl HandCodedDistance {
    /// A hand-coded distance with the report's rules.
    pub fn new() -> Self {
        Self::default()
    }

    /// A hand-coded distance with other rules.
    pub fn with_rules(rules: HandCodedRules) -> Self {
        Self { rules }
    }

    /// The hand-coded distance of a domain, with the rules its file gives.
    pub fn for_domain(domain: &Domain) -> Result<Self, String> {
        HandCodedRules::of_domain(domain).map(Self::with_rules)
    }

    fn around(pattern: &FeatureMatch, observed: &Scene, internal: &Scene) -> bool {
        observed.objects().iter().chain(internal.objects()).any(|o| pattern.matches(&o.features))
    }

    fn has_twin(object: &SceneObject, scene: &Scene) -> bool {
        scene.objects().iter().filter(|other| other.features == object.features).count() > 1
    }

    fn quality(&self, o: &SceneObject, i: &SceneObject, observed: &Scene, internal: &Scene) -> Quality {
        Quality::of(self.features_match(o, i, observed, internal), o, i)
    }

    fn features_match(&self, o: &SceneObject, i: &SceneObject, observed: &Scene, internal: &Scene) -> Match {
        if o.features == i.features {
            return Match::Exact;
        }
        let wildcard = self.rules.wildcards.iter().any(|w| {
            w.subject.matches(&o.features)
                && w.subject.matches(&i.features)
                && Self::around(&w.when_present, observed, internal)
                && o.features.equal_except(&i.features, &w.ignore.iter().map(String::as_str).collect::<Vec<_>>())
        });
        let twins = self.rules.feature_patterns && Self::has_twin(o, observed) && Self::has_twin(i, internal);
        if wildcard || twins {
            Match::Partial
        } else if self.rules.shared_attributes && o.features.iter().any(|(a, v)| i.features.get(a) == Some(v)) {
            Match::Shared
        } else {
            Match::None
        }
    }

    /// The carry rule that lets `i` be held where `o` was NEXT, if one applies.
    fn carrying(&self, k: usize, i: &SceneObject, observed: &Scene) -> Option<&CarryRule> {
        let o = &observed.objects()[k];
        if o.relation != Relation::Next || i.relation != Relation::Held {
            return None;
        }
        let placed_anew = || observed.links().iter().any(|l| l.from == k && !l.initial);
        self.rules.carry.iter().find(|rule| {
            rule.subject.matches(&o.features)
                && match &rule.place {
                    Some(place) => {
                        observed.objects().iter().any(|p| p.relation == Relation::Away && place.matches(&p.features))
                    }
                    None => !placed_anew(),
                }
        })
    }

    /// The cost of pairing observed object `k` with `i`, and whether the pair is carried.
    fn pair_cost(&self, mode: Mode, quality: Quality, k: usize, i: &SceneObject, observed: &Scene) -> (f64, bool) {
        let o = &observed.objects()[k];
        if quality.features == Match::None {
            return (self.rules.mismatch, false);
        }
        match mode {
            Mode::Relations if o.relation == i.relation => (0.0, false),
            Mode::Relations => (self.rules.mismatch, false),
            // Carrying stands for the whole push: the demonstrator walks with the object,
            // so where the other objects are relative to the agent is not counted.
            Mode::Carrying => self.carrying(k, i, observed).map_or((0.0, false), |rule| (rule.cost, true)),
        }
    }

    /// The best assignment's cost in one mode (`None` in carrying mode when no pair of
    /// the best assignments can be carried).
    fn best_assignment(
        &self,
        mode: Mode,
        quality: &[Vec<Quality>],
        observed: &Scene,
        internal: &Scene,
    ) -> Option<Value> {
        let (os, is) = (observed.objects(), internal.objects());
        let pair = |k: usize, j: usize| {
            let (cost, marked) = self.pair_cost(mode, quality[k][j], k, &is[j], observed);
            Some(PairScore { rank: quality[k][j].rank, cost, marked })
        };
        let left_over = (LEFT_OVER_RANK, self.rules.mismatch);
        let (mut value, mut partner, tied) =
            best_assignment(os.len(), is.len(), pair, left_over, mode == Mode::Carrying)?;
        if mode == Mode::Relations {
            let links = |partner: &mut [Option<usize>]| {
                self.rules.mismatch * unkept(&keep_most_links(observed, internal, partner)) as f64
            };
            let mut disagree = links(&mut partner);
            if disagree > 0.0 && tied {
                // Other assignments as good by every pair score may keep more links (the
                // blue ceramic cup IN the cupboard or the red porcelain dish beside it, for
                // the red ceramic mug IN it): the search kept the one whose objects sort
                // first, by how their values are spelt. Among them, the links decide.
                let (tied, _) =
                    least_rank_assignments(os.len(), is.len(), pair, LEFT_OVER_RANK, |a, b| is[a] == is[b], MAX_TIED);
                for mut other in tied {
                    if assignment_value(&other, is.len(), pair, left_over) == value {
                        disagree = disagree.min(links(&mut other));
                    }
                }
            }
            value.cost += disagree;
        }
        Some(value)
    }

    /// For scenes too large for the exact search: each observed object in turn takes the
    /// best-matching internal object still free.
    fn greedy_assignment(&self, quality: &[Vec<Quality>], observed: &Scene, internal: &Scene) -> f64 {
        let mut taken = vec![false; internal.len()];
        let mut partners = vec![None; observed.len()];
        let mut cost = 0.0;
        for k in 0..observed.len() {
            let partner = (0..internal.len()).filter(|&j| !taken[j]).min_by_key(|&j| quality[k][j].rank);
            match partner {
                Some(j) => {
                    taken[j] = true;
                    partners[k] = Some(j);
                    cost += self.pair_cost(Mode::Relations, quality[k][j], k, &internal.objects()[j], observed).0;
                }
                None => cost += self.rules.mismatch,
            }
        }
        let links = unkept(&link_matches(observed, internal, &partners));
        cost + self.rules.mismatch * (taken.iter().filter(|t| !**t).count() + links) as f64
    }
}

impl DistanceFunction for HandCodedDistance {
    fn name(&self) -> &str {
        "hand-coded"
    }

    fn distance(&self, observed: &Scene, internal: &Scene) -> f64 {
        let quality: Vec<Vec<Quality>> = observed
            .objects()
            .iter()
            .map(|o| internal.objects().iter().map(|i| self.quality(o, i, observed, internal)).collect())
            .collect();
        if internal.len() > MAX_EXACT_OBJECTS {
            return self.greedy_assignment(&quality, observed, internal);
        }
        let relations = self.best_assignment(Mode::Relations, &quality, observed, internal);
        let carrying = self.best_assignment(Mode::Carrying, &quality, observed, internal);
        match (relations, carrying) {
            (Some(r), Some(c)) if c.rank < r.rank || (c.rank == r.rank && c.cost < r.cost) => c.cost,
            (Some(r), _) => r.cost,
            (None, Some(c)) => c.cost,
            (None, None) => 0.0,
        }
    }
}

#[cfg(test)]
mod domain_tests {
    use super::*;

    #[test]
    fn the_household_file_carries_the_reports_rules_and_a_domain_without_rules_the_rule_free_ones() {
        assert_eq!(HandCodedRules::of_domain(Domain::household()), Ok(HandCodedRules::default()));
        let mut file = Domain::household().file.clone();
        file.hand_coded = None;
        let bare = HandCodedRules::of_domain(&Domain::new(file.clone()).expect("valid")).expect("rules");
        assert!(bare.wildcards.is_empty() && bare.shared_attributes);
        // Its one carry rule names no look and no place.
        assert_eq!(bare.carry, [CarryRule { place: None, subject: FeatureMatch::default(), cost: 1.0 }]);
        file.hand_coded = Some(serde_json::json!({"carry": [{"place": {}, "subject": {}}]}));
        let error = HandCodedRules::of_domain(&Domain::new(file).expect("valid")).expect_err("no cost");
        assert!(error.contains("hand_coded") && error.contains("cost"), "{error}");
    }
}

#[cfg(test)]
#[expect(clippy::float_cmp, reason = "the values compared are sums of small integers, exact in f64")]
mod tests {
    use super::*;
    use crate::task::catalog::Catalog;
    use crate::world::Features;

    fn object(color: &str, texture: &str, relation: Relation) -> SceneObject {
        SceneObject { features: Features::new([("color", color), ("texture", texture)]), relation, initial: None }
    }

    #[test]
    fn among_look_alikes_the_assignment_keeps_the_links_whatever_the_listing() {
        // Demonstrated: red cup IN the brown cupboard, red cup ON the white shelf. Internal:
        // one red cup IN the cupboard, the other free. Which red cup plays which is not told
        // by any pair score; the links tell it: one link is not kept (the cup ON the shelf),
        // not three, in either listing.
        let d = HandCodedDistance::with_rules(HandCodedRules {
            wildcards: Vec::new(),
            carry: Vec::new(),
            ..HandCodedRules::default()
        });
        let cup = || object("RED", "CERAMIC", Relation::Away);
        let cupboard = || object("BROWN", "WOOD", Relation::Away);
        let shelf = || object("WHITE", "METAL", Relation::Away);
        let link = |p: &str, a: usize, b: usize| (p.to_owned(), a, b, false);
        let observed =
            Scene::with_links(vec![cup(), cup(), cupboard(), shelf()], vec![link("in", 0, 2), link("on", 1, 3)]);
        let listings = [
            Scene::with_links(vec![cup(), cup(), cupboard(), shelf()], vec![link("in", 0, 2)]),
            Scene::with_links(vec![cup(), cup(), cupboard(), shelf()], vec![link("in", 1, 2)]),
            Scene::with_links(vec![shelf(), cupboard(), cup(), cup()], vec![link("in", 3, 1)]),
        ];
        for internal in &listings {
            assert_eq!(d.distance(&observed, internal), 20.0, "{internal}");
        }
    }

    #[test]
    fn a_tie_between_partial_matches_is_settled_by_the_links_not_by_spelling() {
        // Demonstrated: the red ceramic mug IN the cupboard. Internal: a blue ceramic cup IN
        // the cupboard and a red porcelain dish beside it. Rule-free, each shares one
        // attribute with the mug; only the link says the cup is the one IN the cupboard,
        // however the cup's colour is spelt (BLUE sorts before RED, ZBLUE after).
        let d = HandCodedDistance::with_rules(HandCodedRules::rule_free());
        let link = |p: &str, a: usize, b: usize| (p.to_owned(), a, b, false);
        let observed = Scene::with_links(
            vec![object("RED", "CERAMIC", Relation::Away), object("BROWN", "WOOD", Relation::Away)],
            vec![link("in", 0, 1)],
        );
        for blue in ["BLUE", "ZBLUE"] {
            let internal = Scene::with_links(
                vec![
                    object(blue, "CERAMIC", Relation::Away),
                    object("RED", "PORCELAIN", Relation::Away),
                    object("BROWN", "WOOD", Relation::Away),
                ],
                vec![link("in", 0, 2)],
            );
            // The dish left over, and nothing else.
            assert_eq!(d.distance(&observed, &internal), d.rules.mismatch, "{blue}: {internal}");
        }
    }

    #[test]
    fn a_state_is_at_distance_zero_from_itself() {
        let d = HandCodedDistance::new();
        for task in Catalog::builtin().tasks() {
            for state in task.demonstration.scenes() {
                assert_eq!(d.distance(&state, &state), 0.0, "{}: {state}", task.id);
            }
        }
    }

    #[test]
    fn green_trash_of_another_texture_is_recognised_only_near_a_bin() {
        let d = HandCodedDistance::new();
        let catalog = Catalog::builtin();
        let paper = catalog.get("trash-paper").expect("in catalog");
        let cotton = catalog.get("eval-trash-cotton").expect("in catalog");
        let demo = paper.demonstration.scenes();
        let internal = cotton.internal_scene(cotton.environment.start());
        // NEXT trash observed against all AWAY: the trash's relation differs.
        assert_eq!(d.distance(&demo[1], &internal), 20.0);

        let no_bin = HandCodedDistance::with_rules(HandCodedRules { wildcards: vec![], ..HandCodedRules::default() });
        // Not recognised: the same mismatch whatever its relation, so the policy ignores it.
        assert_eq!(no_bin.distance(&demo[1], &internal), 20.0);
        assert_eq!(no_bin.distance(&demo[0], &internal), 20.0);
        assert_eq!(d.distance(&demo[0], &internal), 0.0);
    }

    #[test]
    fn the_toy_is_the_plastic_object_left_once_the_others_match_exactly() {
        use Relation::*;
        // DESIGN.md's worked case: the demonstrator is next to the BLUE toy; the imitator's
        // toy is BROWN, like the corner, and a GREEN/PLASTIC distractor is on both sides.
        let observed = Scene::new(vec![
            object("BLUE", "PLASTIC", Next),
            object("GREEN", "PLASTIC", Away),
            object("BROWN", "WOOD", Away),
        ]);
        let next_to_toy = Scene::new(vec![
            object("BROWN", "PLASTIC", Next),
            object("GREEN", "PLASTIC", Away),
            object("BROWN", "WOOD", Away),
        ]);
        let next_to_distractor = Scene::new(vec![
            object("BROWN", "PLASTIC", Away),
            object("GREEN", "PLASTIC", Next),
            object("BROWN", "WOOD", Away),
        ]);
        let d = HandCodedDistance::new();
        assert_eq!(d.distance(&observed, &next_to_toy), 0.0);
        // Pairing the toy with the distractor would make this 0 too; the whole assignment
        // keeps the distractor with the distractor.
        assert_eq!(d.distance(&observed, &next_to_distractor), 40.0);
    }

    #[test]
    fn the_green_object_is_the_trash_whichever_the_world_lists_first() {
        use Relation::*;
        let observed = Scene::new(vec![
            object("GREEN", "PAPER", Held),
            object("RED", "PAPER", Away),
            object("BLACK", "PLASTIC", Next),
        ]);
        let holding_green = Scene::new(vec![
            object("RED", "PAPER", Away),
            object("BLACK", "PLASTIC", Next),
            object("GREEN", "COTTON", Held),
        ]);
        let holding_red = Scene::new(vec![
            object("RED", "PAPER", Held),
            object("GREEN", "COTTON", Away),
            object("BLACK", "PLASTIC", Next),
        ]);
        let d = HandCodedDistance::new();
        assert_eq!(d.distance(&observed, &holding_green), 0.0);
        assert_eq!(d.distance(&observed, &holding_red), 40.0);
    }

    #[test]
    fn left_over_objects_cost_a_mismatch_each() {
        use Relation::*;
        let observed = Scene::new(vec![object("GREEN", "PAPER", Held), object("BLACK", "PLASTIC", Next)]);
        let gone = Scene::new(vec![object("BLACK", "PLASTIC", Next)]);
        let extra = Scene::new(vec![
            object("GREEN", "PAPER", Held),
            object("BLACK", "PLASTIC", Next),
            object("WHITE", "COTTON", Away),
        ]);
        let d = HandCodedDistance::new();
        assert_eq!(d.distance(&observed, &gone), 20.0);
        assert_eq!(d.distance(&observed, &extra), 20.0);
    }
}
