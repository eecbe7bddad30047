//! The *hand-coded* baseline of §5.4: a distance written by someone who knows the training
//! tasks, stated only in terms of features and relations.
//!
//! Objects are compared by name (the observed object with the internal object of the same
//! name). An object counts as *recognised* when its features are equal on both sides, or
//! equal once a [`FeatureWildcard`] lets an attribute be ignored, or when the two sides
//! show the same feature pattern (the report's "as long as the objects in the internal
//! state have the same color and texture": the futon and the sofa match each other on both
//! sides, whatever the fabric). Then, per object:
//!
//! * recognised, same relation: 0;
//! * recognised, HELD where the demonstrator had it NEXT while a [`CarryRule`] applies: a
//!   small cost, and the relations of the other objects are not counted while it is carried;
//!   this is how the report lets the imitator replace PUSH by grab, move and drop;
//! * recognised, different relation; present on one side only; or not recognised: the
//!   mismatch cost.
//!
//! The default rules are the report's: with a trash bin (BLACK/PLASTIC) around, a GREEN
//! object's texture is ignored; with a toy corner (BROWN/WOOD) around, a PLASTIC object's
//! colour is ignored and it may be carried where the demonstrator pushed it.

use serde::{Deserialize, Serialize};

use super::DistanceFunction;
use crate::world::{FeatureMatch, Observation, ObservedObject, Relation};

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
/// objects' relations are not counted."
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CarryRule {
    /// The place the object is being brought to.
    pub place: FeatureMatch,
    /// The objects that may be carried instead of pushed.
    pub subject: FeatureMatch,
    /// The distance charged for carrying instead of being next to it.
    pub cost: f64,
}

/// The rules of a hand-coded distance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HandCodedRules {
    /// The distance of one object that does not match (relation, presence or features).
    pub mismatch: f64,
    /// When feature differences may be ignored.
    pub wildcards: Vec<FeatureWildcard>,
    /// When carrying may stand in for pushing.
    pub carry: Vec<CarryRule>,
    /// Whether objects whose feature pattern matches across the sides are recognised.
    pub feature_patterns: bool,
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
            carry: vec![CarryRule { place: corner, subject: plastic, cost: 1.0 }],
            feature_patterns: true,
        }
    }
}

/// The hand-coded distance.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct HandCodedDistance {
    rules: HandCodedRules,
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

    fn around(pattern: &FeatureMatch, observed: &Observation, internal: &Observation) -> bool {
        observed.objects().iter().chain(internal.objects()).any(|o| pattern.matches(&o.features))
    }

    fn recognised(
        &self,
        o: &ObservedObject,
        i: &ObservedObject,
        observed: &Observation,
        internal: &Observation,
    ) -> bool {
        if o.features == i.features {
            return true;
        }
        let wildcard = self.rules.wildcards.iter().any(|w| {
            w.subject.matches(&o.features)
                && w.subject.matches(&i.features)
                && Self::around(&w.when_present, observed, internal)
                && o.features.equal_except(&i.features, &w.ignore.iter().map(String::as_str).collect::<Vec<_>>())
        });
        if wildcard {
            return true;
        }
        self.rules.feature_patterns
            && observed.objects().iter().any(|other_o| {
                other_o.name != o.name
                    && other_o.features == o.features
                    && internal.get(&other_o.name).is_some_and(|other_i| other_i.features == i.features)
            })
    }

    /// The carry rule that lets `i` be held where `o` was NEXT, if one applies.
    fn carrying(&self, o: &ObservedObject, i: &ObservedObject, observed: &Observation) -> Option<&CarryRule> {
        if o.relation != Relation::Next || i.relation != Relation::Held {
            return None;
        }
        self.rules.carry.iter().find(|rule| {
            rule.subject.matches(&o.features)
                && observed.objects().iter().any(|p| p.relation == Relation::Away && rule.place.matches(&p.features))
        })
    }
}

impl DistanceFunction for HandCodedDistance {
    fn name(&self) -> &str {
        "hand-coded"
    }

    fn distance(&self, observed: &Observation, internal: &Observation) -> f64 {
        let rule_carried = observed.objects().iter().find_map(|o| {
            let i = internal.get(&o.name)?;
            self.carrying(o, i, observed).filter(|_| self.recognised(o, i, observed, internal)).map(|r| (o, r))
        });
        let mut total = 0.0;
        for o in observed.objects() {
            let Some(i) = internal.get(&o.name) else {
                total += self.rules.mismatch;
                continue;
            };
            if !self.recognised(o, i, observed, internal) {
                total += self.rules.mismatch;
            } else if o.relation == i.relation {
            } else if let Some((carried, rule)) = rule_carried {
                // Carrying stands for the whole push: the demonstrator walks with the object,
                // so where the other objects are relative to the agent is not counted.
                if carried.name == o.name {
                    total += rule.cost;
                }
            } else {
                total += self.rules.mismatch;
            }
        }
        let only_internal = internal.objects().iter().filter(|i| observed.get(&i.name).is_none()).count();
        total + self.rules.mismatch * only_internal as f64
    }
}

#[cfg(test)]
#[expect(clippy::float_cmp, reason = "the values compared are sums of small integers, exact in f64")]
mod tests {
    use super::*;
    use crate::task::catalog::Catalog;

    #[test]
    fn a_state_is_at_distance_zero_from_itself() {
        let d = HandCodedDistance::new();
        for task in Catalog::builtin().tasks() {
            for state in task.demonstration.states() {
                assert_eq!(d.distance(state, state), 0.0, "{}: {state}", task.id);
            }
        }
    }

    #[test]
    fn green_trash_of_another_texture_is_recognised_only_near_a_bin() {
        let d = HandCodedDistance::new();
        let catalog = Catalog::builtin();
        let paper = catalog.get("trash-paper").expect("in catalog");
        let cotton = catalog.get("eval-trash-cotton").expect("in catalog");
        let observed = &paper.demonstration.states()[1];
        let internal = Observation::of(&cotton.environment, cotton.environment.start());
        // NEXT ObjA observed against all AWAY: ObjA's relation differs.
        assert_eq!(d.distance(observed, &internal), 20.0);

        let no_bin = HandCodedDistance::with_rules(HandCodedRules { wildcards: vec![], ..HandCodedRules::default() });
        // Not recognised: the same mismatch whatever ObjA's relation, so the policy ignores it.
        assert_eq!(no_bin.distance(observed, &internal), 20.0);
        assert_eq!(no_bin.distance(&paper.demonstration.states()[0], &internal), 20.0);
        assert_eq!(d.distance(&paper.demonstration.states()[0], &internal), 0.0);
    }
}
