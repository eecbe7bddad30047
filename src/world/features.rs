//! Object features (colour, texture, …) as open data rather than an enum: a learner declares
//! its own vocabulary, and the catalog may use values the code has never heard of.

use std::collections::BTreeMap;
use std::fmt;

use serde::{Deserialize, Serialize};

/// The features of one object: attribute name → value, e.g. `color → GREEN`.
///
/// Kept sorted so that two equal feature sets compare, hash and print the same way.
#[derive(Debug, Clone, Default, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Features(BTreeMap<String, String>);

impl Features {
    /// Features from `(attribute, value)` pairs.
    pub fn new<A: Into<String>, V: Into<String>>(pairs: impl IntoIterator<Item = (A, V)>) -> Self {
        Self(pairs.into_iter().map(|(a, v)| (a.into(), v.into())).collect())
    }

    /// Whether the object has no feature at all.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// The value of one attribute, if the object has it.
    pub fn get(&self, attribute: &str) -> Option<&str> {
        self.0.get(attribute).map(String::as_str)
    }

    /// Sets one attribute, replacing an earlier value.
    pub fn set(&mut self, attribute: impl Into<String>, value: impl Into<String>) {
        self.0.insert(attribute.into(), value.into());
    }

    /// All `(attribute, value)` pairs, sorted by attribute.
    pub fn iter(&self) -> impl Iterator<Item = (&str, &str)> {
        self.0.iter().map(|(a, v)| (a.as_str(), v.as_str()))
    }

    /// Whether the two feature sets agree on every attribute except those in `ignored`.
    pub fn equal_except(&self, other: &Features, ignored: &[&str]) -> bool {
        let keys = self.0.keys().chain(other.0.keys());
        keys.filter(|k| !ignored.contains(&k.as_str())).all(|k| self.0.get(k) == other.0.get(k))
    }
}

impl fmt::Display for Features {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut first = true;
        for (_, value) in self.iter() {
            if !first {
                f.write_str("/")?;
            }
            f.write_str(value)?;
            first = false;
        }
        Ok(())
    }
}

/// A pattern over features: every listed attribute must have the listed value.
///
/// `{"color": "GREEN"}` matches every green object whatever its texture.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct FeatureMatch(BTreeMap<String, String>);

impl FeatureMatch {
    /// A pattern from `(attribute, value)` pairs.
    pub fn new<A: Into<String>, V: Into<String>>(pairs: impl IntoIterator<Item = (A, V)>) -> Self {
        Self(pairs.into_iter().map(|(a, v)| (a.into(), v.into())).collect())
    }

    /// Whether `features` has every value the pattern asks for.
    pub fn matches(&self, features: &Features) -> bool {
        self.0.iter().all(|(a, v)| features.get(a) == Some(v.as_str()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equal_except_ignores_only_the_named_attributes() {
        let paper = Features::new([("color", "GREEN"), ("texture", "PAPER")]);
        let cotton = Features::new([("color", "GREEN"), ("texture", "COTTON")]);
        assert!(!paper.equal_except(&cotton, &[]));
        assert!(paper.equal_except(&cotton, &["texture"]));
        assert!(!paper.equal_except(&cotton, &["color"]));
    }

    #[test]
    fn a_pattern_matches_on_its_attributes_only() {
        let green = FeatureMatch::new([("color", "GREEN")]);
        assert!(green.matches(&Features::new([("color", "GREEN"), ("texture", "GLASS")])));
        assert!(!green.matches(&Features::new([("color", "RED"), ("texture", "GLASS")])));
        assert!(!green.matches(&Features::new([("texture", "GLASS")])));
    }

    #[test]
    fn display_joins_values_in_attribute_order() {
        let f = Features::new([("texture", "PAPER"), ("color", "GREEN")]);
        assert_eq!(f.to_string(), "GREEN/PAPER");
    }
}
