//! The state-pair encoding: how an (observed state, internal state) pair becomes the input
//! vector of a distance network.
//!
//! The network sees what a distance function may see: two [`Scene`]s, each a set of objects
//! with a relation to the agent and features, no names and no order (DESIGN.md,
//! *Correspondence*). Which observed object an internal object stands for is not given; the
//! input describes how the objects of the two sides *compare*, so that the network can learn
//! which comparisons identify a part (the trash is the object whose colour equals the
//! demonstrated trash's, whatever its texture), and so that what it learns does not depend
//! on the feature values themselves: a texture never seen in training, or a value nobody
//! declared, compares exactly as a known one does.
//!
//! # Layout (encoding version [`ENCODING_VERSION`])
//!
//! For two objects `a`, `b`, their *agreement* is the set of compared attributes (the
//! vocabulary's, in declared order, at most [`MAX_ATTRIBUTES`]) on which both have a value
//! and the values are equal, written as a bit mask `p` (bit `t` for attribute `t`); with `k`
//! attributes there are `P = 2^k − 1` non-empty agreements. Relations are indexed NEXT 0,
//! AWAY 1, HELD 2. The input counts, in *bins*:
//!
//! 1. **across the pair**: for every observed object `o` and internal object `i` that
//!    agree on something, the bin of (relation of `o`, relation of `i`, agreement, whether
//!    they *started alike*: both have an initial relation, the same; see
//!    [`crate::world::Scene`]): `18·P` bins, bin `2·((3·r_o + r_i)·P + p − 1) + s`;
//! 2. **left without a partner**: per side (observed 0, internal 1) and relation, the objects
//!    that agree on nothing with any object of the other side (the trash that has been
//!    disposed of on one side only): 6 bins after the first block, `18·P + 3·side + r`;
//! 3. **within each side**: for every two objects of one side that agree on something, the
//!    bin of (side, their two relations unordered, agreement): the futon and the sofa whose
//!    colour and texture are equal, both NEXT to the agent. Unordered relation pairs are
//!    indexed NN 0, NA 1, NH 2, AA 3, AH 4, HH 5; bin `18·P + 6 + (6·side + pair)·P + p − 1`.
//!
//! Each bin is written as a thermometer of [`PairEncoder::cap`] entries (entry `t` is 1 when
//! the count exceeds `t`), so the input is `cap · (30·P + 6)` wide and every entry is 0 or 1:
//! with the report's two attributes and a cap of 3, `3 · 96 = 288`. A count above the cap
//! reads as the cap, which is how any number of objects fits the same input.
//!
//! ## The assigned input ([`InputKind::Assigned`])
//!
//! Instead of every agreeing pair, the assigned input counts the pairs of one *assignment*:
//! each observed object paired with at most one internal object, the assignment that agrees
//! best as a whole (most attributes agreed on, then pairs that started alike, then fewest
//! relations that differ; [`crate::distance::assignment`]). With `P` agreements and `S`
//! ways of telling starts apart (2: started alike or not; 4 with [`InputConfig::initial`]:
//! not alike, or alike in NEXT, AWAY or HELD), the bins are, in order:
//!
//! 1. **unsettled pairs** (relations differ): `6·P·S` bins, bin `(pair·P + p − 1)·S + start`,
//!    the six ordered relation pairs NA NH AN AH HN HA indexed 0 to 5;
//! 2. **settled pairs** (the same relation): `6·P`, bin `6·P·S + 2·(r·P + p − 1) + alike`.
//!    [`SettledPairs`] picks which are counted: all, all but those that agree fully and
//!    started alike (`partial`), or only those that did not start alike (`unalike`);
//! 3. **left over**: per side and relation, the objects without a partner: 6 bins;
//! 4. **within a side** ([`WithinPairs`]): twins (two objects alike in every attribute), 12
//!    bins by side and unordered relation pair; or every agreeing pair, `12·P` bins; or none;
//! 5. with [`InputConfig::unassigned`], every agreeing cross pair the assignment did not
//!    choose, `9·P` bins by (observed relation, internal relation, agreement);
//! 6. with [`InputConfig::split`], the pair bins of 1 and 2 drop the agreement (`P` → 1
//!    there) and each counted pair's agreement goes to `2·P` bins of its own, settled first.
//!
//! The options default to the layout of the first assigned input (all settled pairs, two
//! starts, twins, nothing else): `18·P + 18` bins, 216 entries with the report's vocabulary.
//! Measured on the report's protocol, `{"kind": "assigned", "settled": "unalike",
//! "initial": true}` does best (see [`crate::learning::LearningConfig`]): a world in which an
//! object stands where it started and where the demonstrator's stood then reads exactly as
//! one without that object, so a world that has disposed of one piece of trash, or never
//! had the obstacle, reads like the ones practised; and the distractor beside the toy, which
//! started next to the agent, is told from the corner, which started away.
//!
//! Any change to this layout must bump [`ENCODING_VERSION`]: saved networks record the
//! version they were trained with and refuse to load under another. Version 1 tied objects
//! across the two sides by name (object slots in name order, and a summary of each named
//! object's relation on both sides); it is no longer read.

use std::collections::BTreeSet;

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use crate::distance::assignment::{MAX_OBJECTS, PairScore, best_assignment};
use crate::world::{Relation, Scene, SceneObject};

/// The version of the layout described in this module, stored in every saved network.
pub const ENCODING_VERSION: u32 = 2;

/// The most attributes an encoder compares: the input grows as 2^attributes.
pub const MAX_ATTRIBUTES: usize = 4;

/// Relations per side: NEXT, AWAY, HELD.
const RELATIONS: usize = 3;

/// Unordered pairs of relations.
const RELATION_PAIRS: usize = 6;

fn relation_index(relation: Relation) -> usize {
    match relation {
        Relation::Next => 0,
        Relation::Away => 1,
        Relation::Held => 2,
    }
}

/// The index of an unordered pair of relations: NN 0, NA 1, NH 2, AA 3, AH 4, HH 5.
fn relation_pair(a: Relation, b: Relation) -> usize {
    let (x, y) = {
        let (a, b) = (relation_index(a), relation_index(b));
        (a.min(b), a.max(b))
    };
    match (x, y) {
        (0, y) => y,
        (1, y) => 2 + y,
        _ => 5,
    }
}

/// Why a vocabulary or an encoder was refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum EncodingError {
    /// An attribute was declared twice.
    #[error("attribute `{0}` is declared twice in the feature vocabulary")]
    DuplicateAttribute(String),
    /// A value was declared twice for one attribute.
    #[error("value `{value}` is declared twice for attribute `{attribute}`")]
    DuplicateValue {
        /// The attribute.
        attribute: String,
        /// The repeated value.
        value: String,
    },
    /// An attribute or value name is empty.
    #[error("the feature vocabulary contains an empty name")]
    EmptyName,
    /// No attribute to compare.
    #[error("the feature vocabulary declares no attribute; the network compares objects by their attributes")]
    NoAttributes,
    /// Too many attributes to compare.
    #[error("the feature vocabulary declares {0} attributes; the network compares at most {MAX_ATTRIBUTES}")]
    TooManyAttributes(usize),
    /// A thermometer cap of 0 would leave the input empty.
    #[error("the count cap must be at least 1")]
    ZeroCap,
}

/// One attribute of a feature vocabulary and its declared values, in order.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FeatureAttribute {
    /// The attribute name, e.g. `color`.
    pub name: String,
    /// Values the learner expects, e.g. `RED`, `BLUE`. The network compares values rather
    /// than recognising them, so any value works, declared or not; the list documents the
    /// learner's world and is checked for duplicates.
    #[serde(default)]
    pub values: Vec<String>,
}

impl FeatureAttribute {
    /// An attribute from its name and values.
    pub fn new<V: Into<String>>(name: impl Into<String>, values: impl IntoIterator<Item = V>) -> Self {
        Self { name: name.into(), values: values.into_iter().map(Into::into).collect() }
    }
}

/// The features a learner declares: ordered attributes, each with its expected values.
///
/// Declaration order fixes the encoding layout (attribute `t` is bit `t` of an agreement), so
/// two learners with the same vocabulary get the same input indices.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(try_from = "Vec<FeatureAttribute>", into = "Vec<FeatureAttribute>")]
pub struct FeatureVocabulary {
    attributes: Vec<FeatureAttribute>,
}

impl FeatureVocabulary {
    /// A vocabulary from its attributes; names must be non-empty and unique.
    pub fn new(attributes: Vec<FeatureAttribute>) -> Result<Self, EncodingError> {
        let mut attribute_names = BTreeSet::new();
        for attribute in &attributes {
            if attribute.name.is_empty() || attribute.values.iter().any(String::is_empty) {
                return Err(EncodingError::EmptyName);
            }
            if !attribute_names.insert(attribute.name.as_str()) {
                return Err(EncodingError::DuplicateAttribute(attribute.name.clone()));
            }
            let mut values = BTreeSet::new();
            for value in &attribute.values {
                if !values.insert(value.as_str()) {
                    return Err(EncodingError::DuplicateValue {
                        attribute: attribute.name.clone(),
                        value: value.clone(),
                    });
                }
            }
        }
        Ok(Self { attributes })
    }

    /// The report's vocabulary (§5.1): colour and texture, with its seven colours and ten
    /// textures.
    pub fn report() -> Self {
        Self {
            attributes: vec![
                FeatureAttribute::new("color", ["RED", "BLUE", "GREEN", "YELLOW", "BLACK", "BROWN", "WHITE"]),
                FeatureAttribute::new(
                    "texture",
                    ["METAL", "GLASS", "STONE", "PAPER", "PLASTIC", "WOOD", "COTTON", "LEATHER", "DENIM", "TROPIC"],
                ),
            ],
        }
    }

    /// The attributes in declaration order.
    pub fn attributes(&self) -> &[FeatureAttribute] {
        &self.attributes
    }
}

impl Default for FeatureVocabulary {
    fn default() -> Self {
        Self::report()
    }
}

impl TryFrom<Vec<FeatureAttribute>> for FeatureVocabulary {
    type Error = EncodingError;

    fn try_from(attributes: Vec<FeatureAttribute>) -> Result<Self, Self::Error> {
        Self::new(attributes)
    }
}

impl From<FeatureVocabulary> for Vec<FeatureAttribute> {
    fn from(vocabulary: FeatureVocabulary) -> Self {
        vocabulary.attributes
    }
}

/// The count cap of an encoder built by [`PairEncoder::new`].
pub const DEFAULT_CAP: usize = 3;

/// Which comparisons the input counts; see the module documentation.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum InputKind {
    /// Every agreeing pair across the sides and within each side, by the set of
    /// attributes they agree on.
    #[default]
    Pooled,
    /// Every agreeing pair across the sides and within each side, once per attribute they
    /// agree on.
    Factored,
    /// The pairs of the best assignment by agreement, settled and unsettled apart.
    Assigned,
}

/// Which settled pairs (an assigned pair in the same relation on both sides) the assigned
/// input counts.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SettledPairs {
    /// Every settled pair.
    #[default]
    All,
    /// Only those that do not agree on every attribute or did not start alike: a pair that
    /// matches fully, where it started and where it is, says nothing about the distance, and
    /// counting it makes a world without that object (the trash already in the bin, no
    /// obstacle) read unlike one with it.
    Partial,
    /// Only those that did not start alike: a pair where it started, whatever it agrees on.
    Unalike,
}

/// Which pairs of objects within one side the assigned input counts.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WithinPairs {
    /// Two objects alike in every attribute, by their relations.
    #[default]
    Twins,
    /// Every two objects that agree on something, by their relations and agreement.
    All,
    /// None.
    None,
}

fn is_default<T: Default + PartialEq>(value: &T) -> bool {
    *value == T::default()
}

/// The network input of a learner: what it compares and how far it counts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct InputConfig {
    /// Which comparisons the input counts.
    pub kind: InputKind,
    /// How far each bin's count is told apart.
    pub cap: usize,
    /// Assigned input: which settled pairs are counted.
    #[serde(skip_serializing_if = "is_default")]
    pub settled: SettledPairs,
    /// Assigned input: an unsettled pair that started alike is binned by the relation it
    /// started in (NEXT, AWAY, HELD), not only by having started alike.
    #[serde(skip_serializing_if = "is_default")]
    pub initial: bool,
    /// Assigned input: which pairs within a side are counted.
    #[serde(skip_serializing_if = "is_default")]
    pub within: WithinPairs,
    /// Assigned input: also count every agreeing cross pair the assignment did not choose,
    /// by the two relations and the agreement.
    #[serde(skip_serializing_if = "is_default")]
    pub unassigned: bool,
    /// Assigned input: bin assigned pairs by their relations (and start) alone, and count
    /// their agreements in a block of their own, so that what is learned of an unsettled
    /// pair carries over between agreements.
    #[serde(skip_serializing_if = "is_default")]
    pub split: bool,
}

impl Default for InputConfig {
    fn default() -> Self {
        Self {
            kind: InputKind::default(),
            cap: DEFAULT_CAP,
            settled: SettledPairs::default(),
            initial: false,
            within: WithinPairs::default(),
            unassigned: false,
            split: false,
        }
    }
}

/// Encodes state pairs into network inputs; see the module documentation for the layout.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(try_from = "PairEncoderFile", into = "PairEncoderFile")]
pub struct PairEncoder {
    attributes: Vec<String>,
    input: InputConfig,
}

/// The stored form of a [`PairEncoder`], validated on load.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct PairEncoderFile {
    attributes: Vec<String>,
    #[serde(default)]
    kind: InputKind,
    cap: usize,
    #[serde(default, skip_serializing_if = "is_default")]
    settled: SettledPairs,
    #[serde(default, skip_serializing_if = "is_default")]
    initial: bool,
    #[serde(default, skip_serializing_if = "is_default")]
    within: WithinPairs,
    #[serde(default, skip_serializing_if = "is_default")]
    unassigned: bool,
    #[serde(default, skip_serializing_if = "is_default")]
    split: bool,
}

impl TryFrom<PairEncoderFile> for PairEncoder {
    type Error = EncodingError;

    fn try_from(file: PairEncoderFile) -> Result<Self, Self::Error> {
        let input = InputConfig {
            kind: file.kind,
            cap: file.cap,
            settled: file.settled,
            initial: file.initial,
            within: file.within,
            unassigned: file.unassigned,
            split: file.split,
        };
        Self::with_attributes(file.attributes, input)
    }
}

impl From<PairEncoder> for PairEncoderFile {
    fn from(encoder: PairEncoder) -> Self {
        let input = encoder.input;
        Self {
            attributes: encoder.attributes,
            kind: input.kind,
            cap: input.cap,
            settled: input.settled,
            initial: input.initial,
            within: input.within,
            unassigned: input.unassigned,
            split: input.split,
        }
    }
}

impl Default for PairEncoder {
    /// The report's two attributes, colour and texture, and the default [`InputConfig`].
    fn default() -> Self {
        Self { attributes: vec!["color".into(), "texture".into()], input: InputConfig::default() }
    }
}

impl PairEncoder {
    /// An encoder comparing the vocabulary's attributes, with the default [`InputConfig`].
    pub fn new(vocabulary: &FeatureVocabulary) -> Result<Self, EncodingError> {
        Self::with_input(vocabulary, InputConfig::default())
    }

    /// An encoder comparing the vocabulary's attributes.
    pub fn with_input(vocabulary: &FeatureVocabulary, input: InputConfig) -> Result<Self, EncodingError> {
        Self::with_attributes(vocabulary.attributes().iter().map(|a| a.name.clone()).collect(), input)
    }

    /// An encoder comparing these attributes (1 to [`MAX_ATTRIBUTES`], distinct), each bin
    /// counted up to `input.cap`.
    pub fn with_attributes(attributes: Vec<String>, input: InputConfig) -> Result<Self, EncodingError> {
        if attributes.is_empty() {
            return Err(EncodingError::NoAttributes);
        }
        if attributes.len() > MAX_ATTRIBUTES {
            return Err(EncodingError::TooManyAttributes(attributes.len()));
        }
        let mut seen = BTreeSet::new();
        for attribute in &attributes {
            if attribute.is_empty() {
                return Err(EncodingError::EmptyName);
            }
            if !seen.insert(attribute.as_str()) {
                return Err(EncodingError::DuplicateAttribute(attribute.clone()));
            }
        }
        if input.cap == 0 {
            return Err(EncodingError::ZeroCap);
        }
        Ok(Self { attributes, input })
    }

    /// Which comparisons the input counts.
    pub fn kind(&self) -> InputKind {
        self.input.kind
    }

    /// The compared attributes, in order.
    pub fn attributes(&self) -> &[String] {
        &self.attributes
    }

    /// How far each bin's count is told apart: counts above it read as it.
    pub fn cap(&self) -> usize {
        self.input.cap
    }

    /// Non-empty agreements: `2^attributes − 1`.
    fn agreements(&self) -> usize {
        (1 << self.attributes.len()) - 1
    }

    fn unpartnered_base(&self) -> usize {
        2 * RELATIONS * RELATIONS * self.agreements()
    }

    fn within_base(&self) -> usize {
        self.unpartnered_base() + 2 * RELATIONS
    }

    /// How many bins the input counts.
    pub fn n_bins(&self) -> usize {
        match self.input.kind {
            InputKind::Pooled => self.within_base() + 2 * RELATION_PAIRS * self.agreements(),
            InputKind::Factored => 30 * self.attributes.len() + 2 * RELATIONS,
            InputKind::Assigned => self.agreement_base() + if self.input.split { 2 * self.agreements() } else { 0 },
        }
    }

    /// The input width: `cap` entries per bin.
    pub fn width(&self) -> usize {
        self.n_bins() * self.input.cap
    }

    /// Assigned input: how many ways an unsettled pair's start is told apart: started alike
    /// or not, or (with [`InputConfig::initial`]) started alike in NEXT, AWAY or HELD, or not.
    fn starts(&self) -> usize {
        if self.input.initial { 1 + RELATIONS } else { 2 }
    }

    /// Assigned input: the bin of an assigned pair whose relations differ; `start` is 0 when
    /// the two did not start alike, 1 when they did, or with [`InputConfig::initial`]
    /// 1 + the index of the relation they both started in.
    pub fn unsettled_bin(&self, observed: Relation, internal: Relation, p: usize, start: usize) -> usize {
        let (o, i) = (relation_index(observed), relation_index(internal));
        // The six ordered pairs of different relations: NA NH AN AH HN HA.
        let pair = 2 * o + if i > o { i - 1 } else { i };
        (pair * self.pair_patterns() + self.pattern_index(p)) * self.starts() + start
    }

    /// Assigned input: how many agreements the bins of assigned pairs tell apart: every one,
    /// or with [`InputConfig::split`] none (the agreement is counted in a block of its own).
    fn pair_patterns(&self) -> usize {
        if self.input.split { 1 } else { self.agreements() }
    }

    fn pattern_index(&self, p: usize) -> usize {
        if self.input.split { 0 } else { p - 1 }
    }

    /// Assigned input: the start index of an unsettled pair (see [`PairEncoder::unsettled_bin`]).
    fn start_index(&self, o: &SceneObject, i: &SceneObject) -> usize {
        match (o.initial, i.initial) {
            (Some(a), Some(b)) if a == b => {
                if self.input.initial {
                    1 + relation_index(a)
                } else {
                    1
                }
            }
            _ => 0,
        }
    }

    fn settled_base(&self) -> usize {
        6 * self.pair_patterns() * self.starts()
    }

    /// Assigned input: the bin of an assigned pair in the same relation.
    pub fn settled_bin(&self, relation: Relation, p: usize, started_alike: bool) -> usize {
        self.settled_base()
            + 2 * (relation_index(relation) * self.pair_patterns() + self.pattern_index(p))
            + usize::from(started_alike)
    }

    /// Assigned input: the bin of a side's objects in `relation` left without a partner.
    pub fn left_over_bin(&self, side: usize, relation: Relation) -> usize {
        self.settled_base() + 2 * RELATIONS * self.pair_patterns() + RELATIONS * side + relation_index(relation)
    }

    fn twins_base(&self) -> usize {
        self.settled_base() + 2 * RELATIONS * self.pair_patterns() + 2 * RELATIONS
    }

    fn unassigned_base(&self) -> usize {
        self.twins_base()
            + match self.input.within {
                WithinPairs::Twins => 2 * RELATION_PAIRS,
                WithinPairs::All => 2 * RELATION_PAIRS * self.agreements(),
                WithinPairs::None => 0,
            }
    }

    fn agreement_base(&self) -> usize {
        self.unassigned_base() + if self.input.unassigned { 9 * self.agreements() } else { 0 }
    }

    /// Assigned input with [`InputConfig::split`]: the bin of a counted assigned pair's
    /// agreement, settled pairs and unsettled ones apart.
    pub fn agreement_bin(&self, settled: bool, p: usize) -> usize {
        self.agreement_base() + usize::from(!settled) * self.agreements() + p - 1
    }

    /// Assigned input: the bin of two objects of one side alike in every attribute
    /// ([`WithinPairs::Twins`]).
    pub fn twins_bin(&self, side: usize, a: Relation, b: Relation) -> usize {
        self.twins_base() + RELATION_PAIRS * side + relation_pair(a, b)
    }

    /// Assigned input: the bin of two objects of one side that agree on `p` (≠ 0)
    /// ([`WithinPairs::All`]).
    pub fn assigned_within_bin(&self, side: usize, a: Relation, b: Relation, p: usize) -> usize {
        self.twins_base() + (RELATION_PAIRS * side + relation_pair(a, b)) * self.agreements() + p - 1
    }

    /// Assigned input: the bin of an agreeing cross pair the assignment did not choose
    /// ([`InputConfig::unassigned`]).
    pub fn unassigned_bin(&self, observed: Relation, internal: Relation, p: usize) -> usize {
        self.unassigned_base()
            + (RELATIONS * relation_index(observed) + relation_index(internal)) * self.agreements()
            + p
            - 1
    }

    /// The bin of an observed and an internal object that agree on `p` (≠ 0) and started
    /// alike or not.
    pub fn across_bin(&self, observed: Relation, internal: Relation, p: usize, started_alike: bool) -> usize {
        2 * ((RELATIONS * relation_index(observed) + relation_index(internal)) * self.agreements() + p - 1)
            + usize::from(started_alike)
    }

    /// The bin of a side's (0 observed, 1 internal) objects in `relation` without a partner.
    pub fn unpartnered_bin(&self, side: usize, relation: Relation) -> usize {
        self.unpartnered_base() + RELATIONS * side + relation_index(relation)
    }

    /// The bin of two objects of one side that agree on `p` (≠ 0).
    pub fn within_bin(&self, side: usize, a: Relation, b: Relation, p: usize) -> usize {
        self.within_base() + (RELATION_PAIRS * side + relation_pair(a, b)) * self.agreements() + p - 1
    }

    /// The attributes on which two objects agree, as a bit mask.
    pub fn agreement(&self, a: &SceneObject, b: &SceneObject) -> usize {
        self.attributes.iter().enumerate().fold(0, |mask, (t, attribute)| {
            match (a.features.get(attribute), b.features.get(attribute)) {
                (Some(x), Some(y)) if x == y => mask | (1 << t),
                _ => mask,
            }
        })
    }

    /// The count of every bin.
    pub fn counts(&self, observed: &Scene, internal: &Scene) -> Vec<usize> {
        match self.input.kind {
            InputKind::Pooled => self.pooled_counts(observed, internal),
            InputKind::Factored => self.factored_counts(observed, internal),
            InputKind::Assigned => self.assigned_counts(observed, internal),
        }
    }

    /// Factored input: the bin of an observed and an internal object that agree on
    /// attribute `t` and started alike or not.
    pub fn factored_across_bin(&self, observed: Relation, internal: Relation, t: usize, started_alike: bool) -> usize {
        let k = self.attributes.len();
        2 * ((RELATIONS * relation_index(observed) + relation_index(internal)) * k + t) + usize::from(started_alike)
    }

    /// Factored input: the bin of a side's objects in `relation` that agree on nothing with
    /// the other side.
    pub fn factored_unpartnered_bin(&self, side: usize, relation: Relation) -> usize {
        18 * self.attributes.len() + RELATIONS * side + relation_index(relation)
    }

    /// Factored input: the bin of two objects of one side that agree on attribute `t`.
    pub fn factored_within_bin(&self, side: usize, a: Relation, b: Relation, t: usize) -> usize {
        let k = self.attributes.len();
        18 * k + 2 * RELATIONS + (RELATION_PAIRS * side + relation_pair(a, b)) * k + t
    }

    fn factored_counts(&self, observed: &Scene, internal: &Scene) -> Vec<usize> {
        let mut counts = vec![0; self.n_bins()];
        let (os, is) = (observed.objects(), internal.objects());
        let bits = |p: usize| (0..self.attributes.len()).filter(move |t| p & (1 << t) != 0);
        let mut internal_partnered = vec![false; is.len()];
        for o in os {
            let mut partnered = false;
            for (j, i) in is.iter().enumerate() {
                let p = self.agreement(o, i);
                let started_alike = o.initial.is_some() && o.initial == i.initial;
                for t in bits(p) {
                    counts[self.factored_across_bin(o.relation, i.relation, t, started_alike)] += 1;
                }
                if p != 0 {
                    partnered = true;
                    internal_partnered[j] = true;
                }
            }
            if !partnered {
                counts[self.factored_unpartnered_bin(0, o.relation)] += 1;
            }
        }
        for (i, partnered) in is.iter().zip(&internal_partnered) {
            if !partnered {
                counts[self.factored_unpartnered_bin(1, i.relation)] += 1;
            }
        }
        for (side, objects) in [os, is].into_iter().enumerate() {
            for (x, a) in objects.iter().enumerate() {
                for b in &objects[x + 1..] {
                    for t in bits(self.agreement(a, b)) {
                        counts[self.factored_within_bin(side, a.relation, b.relation, t)] += 1;
                    }
                }
            }
        }
        counts
    }

    fn assigned_counts(&self, observed: &Scene, internal: &Scene) -> Vec<usize> {
        let mut counts = vec![0; self.n_bins()];
        let (os, is) = (observed.objects(), internal.objects());
        let k = self.attributes.len() as u32;
        let started_alike = |o: &SceneObject, i: &SceneObject| o.initial.is_some() && o.initial == i.initial;
        let pair = |a: usize, b: usize| {
            let p = self.agreement(&os[a], &is[b]);
            (p != 0).then(|| PairScore {
                rank: 2 * (k - p.count_ones()) + u32::from(!started_alike(&os[a], &is[b])),
                cost: f64::from(u8::from(os[a].relation != is[b].relation)),
                marked: false,
            })
        };
        let partners = if is.len() <= MAX_OBJECTS {
            best_assignment(os.len(), is.len(), pair, (2 * k + 2, 1.0), false).map(|(_, p)| p)
        } else {
            None
        }
        .unwrap_or_else(|| vec![None; os.len()]);
        let all = (1 << self.attributes.len()) - 1;
        let mut taken = vec![false; is.len()];
        for (o, partner) in os.iter().zip(&partners) {
            match partner {
                Some(j) => {
                    taken[*j] = true;
                    let i = &is[*j];
                    let p = self.agreement(o, i);
                    let alike = started_alike(o, i);
                    let settled = o.relation == i.relation;
                    if settled {
                        match self.input.settled {
                            SettledPairs::Partial if p == all && alike => continue,
                            SettledPairs::Unalike if alike => continue,
                            _ => {}
                        }
                        counts[self.settled_bin(o.relation, p, alike)] += 1;
                    } else {
                        counts[self.unsettled_bin(o.relation, i.relation, p, self.start_index(o, i))] += 1;
                    }
                    if self.input.split {
                        counts[self.agreement_bin(settled, p)] += 1;
                    }
                }
                None => counts[self.left_over_bin(0, o.relation)] += 1,
            }
        }
        for (i, taken) in is.iter().zip(&taken) {
            if !taken {
                counts[self.left_over_bin(1, i.relation)] += 1;
            }
        }
        for (side, objects) in [os, is].into_iter().enumerate() {
            for (x, a) in objects.iter().enumerate() {
                for b in &objects[x + 1..] {
                    let p = self.agreement(a, b);
                    match self.input.within {
                        WithinPairs::Twins if p == all => counts[self.twins_bin(side, a.relation, b.relation)] += 1,
                        WithinPairs::All if p != 0 => {
                            counts[self.assigned_within_bin(side, a.relation, b.relation, p)] += 1
                        }
                        _ => {}
                    }
                }
            }
        }
        if self.input.unassigned {
            for (x, o) in os.iter().enumerate() {
                for (j, i) in is.iter().enumerate() {
                    let p = self.agreement(o, i);
                    if p != 0 && partners[x] != Some(j) {
                        counts[self.unassigned_bin(o.relation, i.relation, p)] += 1;
                    }
                }
            }
        }
        counts
    }

    fn pooled_counts(&self, observed: &Scene, internal: &Scene) -> Vec<usize> {
        let mut counts = vec![0; self.n_bins()];
        let (os, is) = (observed.objects(), internal.objects());
        let mut internal_partnered = vec![false; is.len()];
        for o in os {
            let mut partnered = false;
            for (j, i) in is.iter().enumerate() {
                let p = self.agreement(o, i);
                if p != 0 {
                    let started_alike = o.initial.is_some() && o.initial == i.initial;
                    counts[self.across_bin(o.relation, i.relation, p, started_alike)] += 1;
                    partnered = true;
                    internal_partnered[j] = true;
                }
            }
            if !partnered {
                counts[self.unpartnered_bin(0, o.relation)] += 1;
            }
        }
        for (i, partnered) in is.iter().zip(&internal_partnered) {
            if !partnered {
                counts[self.unpartnered_bin(1, i.relation)] += 1;
            }
        }
        for (side, objects) in [os, is].into_iter().enumerate() {
            for (x, a) in objects.iter().enumerate() {
                for b in &objects[x + 1..] {
                    let p = self.agreement(a, b);
                    if p != 0 {
                        counts[self.within_bin(side, a.relation, b.relation, p)] += 1;
                    }
                }
            }
        }
        counts
    }

    fn write(&self, observed: &Scene, internal: &Scene, mut set_one: impl FnMut(usize)) {
        let cap = self.input.cap;
        for (bin, &count) in self.counts(observed, internal).iter().enumerate() {
            for t in 0..count.min(cap) {
                set_one(bin * cap + t);
            }
        }
    }

    /// Encodes one state pair.
    pub fn encode(&self, observed: &Scene, internal: &Scene) -> DVector<f64> {
        let mut input = DVector::zeros(self.width());
        self.write(observed, internal, |i| input[i] = 1.0);
        input
    }

    /// Encodes one observed state against many internal states: one row per internal state.
    pub fn encode_batch(&self, observed: &Scene, internals: &[&Scene]) -> DMatrix<f64> {
        let mut inputs = DMatrix::zeros(internals.len(), self.width());
        for (row, internal) in internals.iter().enumerate() {
            self.write(observed, internal, |i| inputs[(row, i)] = 1.0);
        }
        inputs
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::Features;
    use Relation::*;

    fn object(color: &str, texture: &str, relation: Relation) -> SceneObject {
        SceneObject { features: Features::new([("color", color), ("texture", texture)]), relation, initial: None }
    }

    fn ones(input: &DVector<f64>) -> Vec<usize> {
        input.iter().enumerate().filter(|(_, v)| **v > 0.5).map(|(i, _)| i).collect()
    }

    #[test]
    fn the_report_vocabulary_gives_96_bins_of_3() {
        let encoder = PairEncoder::new(&FeatureVocabulary::report()).expect("valid");
        assert_eq!(encoder.n_bins(), 96);
        assert_eq!(encoder.width(), 288);
        assert_eq!(encoder, PairEncoder::default());
    }

    #[test]
    fn bins_are_at_the_documented_indices() {
        let encoder = PairEncoder::default();
        // color is bit 0, texture bit 1; P = 3.
        assert_eq!(encoder.across_bin(Next, Next, 1, false), 0);
        assert_eq!(encoder.across_bin(Next, Next, 1, true), 1);
        assert_eq!(encoder.across_bin(Held, Held, 3, true), 53);
        assert_eq!(encoder.unpartnered_bin(0, Next), 54);
        assert_eq!(encoder.unpartnered_bin(1, Held), 59);
        assert_eq!(encoder.within_bin(0, Next, Next, 1), 60);
        assert_eq!(encoder.within_bin(1, Held, Held, 3), 95);
        assert_eq!(encoder.within_bin(0, Away, Next, 2), encoder.within_bin(0, Next, Away, 2));

        let observed = Scene::new(vec![object("GREEN", "PAPER", Held), object("BLACK", "PLASTIC", Next)]);
        let internal = Scene::new(vec![object("GREEN", "COTTON", Held), object("RED", "WOOD", Away)]);
        let counts = encoder.counts(&observed, &internal);
        let mut expected = vec![0; 96];
        expected[encoder.across_bin(Held, Held, 1, false)] = 1; // the two green objects
        expected[encoder.unpartnered_bin(0, Next)] = 1; // the bin, which nothing resembles
        expected[encoder.unpartnered_bin(1, Away)] = 1; // the red object
        assert_eq!(counts, expected);
        let input = encoder.encode(&observed, &internal);
        assert_eq!(
            ones(&input),
            [encoder.across_bin(Held, Held, 1, false) * 3, 54 * 3, encoder.unpartnered_bin(1, Away) * 3]
        );
    }

    #[test]
    fn the_green_object_held_reads_unlike_the_red_one_held() {
        let encoder = PairEncoder::default();
        let observed = Scene::new(vec![object("GREEN", "PAPER", Held), object("RED", "PAPER", Away)]);
        let holding_green = Scene::new(vec![object("GREEN", "METAL", Held), object("RED", "PAPER", Away)]);
        let holding_red = Scene::new(vec![object("GREEN", "METAL", Away), object("RED", "PAPER", Held)]);
        assert_ne!(encoder.encode(&observed, &holding_green), encoder.encode(&observed, &holding_red));
    }

    #[test]
    fn values_are_compared_not_recognised() {
        // A texture of the vocabulary and one nobody declared encode alike.
        let encoder = PairEncoder::default();
        let observed = Scene::new(vec![object("GREEN", "PAPER", Next), object("BLACK", "PLASTIC", Away)]);
        let metal = Scene::new(vec![object("GREEN", "METAL", Next), object("BLACK", "PLASTIC", Away)]);
        let unheard_of = Scene::new(vec![object("GREEN", "VELVET", Next), object("BLACK", "PLASTIC", Away)]);
        assert_eq!(encoder.encode(&observed, &metal), encoder.encode(&observed, &unheard_of));
        let recoloured = Scene::new(vec![object("PURPLE", "PAPER", Next), object("ORANGE", "PLASTIC", Away)]);
        let observed_recoloured = Scene::new(vec![object("PINK", "PAPER", Next), object("ORANGE", "PLASTIC", Away)]);
        let original = Scene::new(vec![object("GREEN", "METAL", Next), object("BLACK", "PLASTIC", Away)]);
        let observed_original = Scene::new(vec![object("GREEN", "PAPER", Next), object("BLACK", "PLASTIC", Away)]);
        assert_ne!(encoder.encode(&observed_recoloured, &recoloured), encoder.encode(&observed_original, &original));
    }

    #[test]
    fn twins_on_one_side_are_counted_within_it() {
        let encoder = PairEncoder::default();
        let futon_on_sofa = Scene::new(vec![
            object("WHITE", "LEATHER", Next),
            object("WHITE", "LEATHER", Next),
            object("BLACK", "LEATHER", Away),
        ]);
        let counts = encoder.counts(&futon_on_sofa, &futon_on_sofa);
        assert_eq!(counts[encoder.within_bin(0, Next, Next, 3)], 1);
        assert_eq!(counts[encoder.within_bin(1, Next, Next, 3)], 1);
        assert_eq!(counts[encoder.within_bin(0, Next, Away, 2)], 2);
    }

    #[test]
    fn any_number_of_objects_fits_and_counts_saturate_at_the_cap() {
        let encoder = PairEncoder::default();
        let many: Vec<SceneObject> = (0..8).map(|_| object("GREEN", "PAPER", Away)).collect();
        let scene = Scene::new(many);
        let input = encoder.encode(&scene, &scene);
        assert_eq!(input.len(), 288);
        let bin = encoder.across_bin(Away, Away, 3, false);
        assert_eq!(encoder.counts(&scene, &scene)[bin], 64);
        assert_eq!(&ones(&input)[..3], &[bin * 3, bin * 3 + 1, bin * 3 + 2]);
        let empty = Scene::new(vec![]);
        assert!(ones(&encoder.encode(&empty, &empty)).is_empty());
    }

    #[test]
    fn objects_that_look_alike_are_told_apart_by_where_they_started() {
        // The white futon (started away) and the white sofa (started next to the agent).
        let with_initial =
            |relation, initial| SceneObject { initial: Some(initial), ..object("WHITE", "COTTON", relation) };
        let encoder = PairEncoder::default();
        let observed = Scene::new(vec![with_initial(Next, Away), with_initial(Away, Next)]);
        let at_futon = Scene::new(vec![with_initial(Next, Away), with_initial(Away, Next)]);
        let at_sofa = Scene::new(vec![with_initial(Away, Away), with_initial(Next, Next)]);
        assert_ne!(encoder.encode(&observed, &at_futon), encoder.encode(&observed, &at_sofa));
        let counts = encoder.counts(&observed, &at_futon);
        assert_eq!(counts[encoder.across_bin(Next, Next, 3, true)], 1);
        assert_eq!(counts[encoder.across_bin(Next, Away, 3, false)], 1);
    }

    #[test]
    fn batch_rows_equal_single_encodings() {
        let encoder = PairEncoder::default();
        let observed = Scene::new(vec![object("GREEN", "PAPER", Held), object("BLACK", "PLASTIC", Next)]);
        let a = Scene::new(vec![object("GREEN", "PAPER", Next), object("BLACK", "PLASTIC", Away)]);
        let b = Scene::new(vec![object("BLACK", "PLASTIC", Next)]);
        let batch = encoder.encode_batch(&observed, &[&a, &b]);
        assert_eq!(batch.row(0).transpose(), encoder.encode(&observed, &a));
        assert_eq!(batch.row(1).transpose(), encoder.encode(&observed, &b));
    }

    #[test]
    fn vocabulary_and_encoder_are_validated() {
        let twice = FeatureVocabulary::new(vec![FeatureAttribute::new("color", ["RED", "RED"])]);
        assert!(matches!(twice, Err(EncodingError::DuplicateValue { .. })));
        let input = InputConfig::default();
        assert_eq!(PairEncoder::with_attributes(vec![], input), Err(EncodingError::NoAttributes));
        let five: Vec<String> = ["a", "b", "c", "d", "e"].iter().map(|s| (*s).to_owned()).collect();
        assert_eq!(PairEncoder::with_attributes(five, input), Err(EncodingError::TooManyAttributes(5)));
        let zero = InputConfig { cap: 0, ..input };
        assert_eq!(PairEncoder::with_attributes(vec!["color".into()], zero), Err(EncodingError::ZeroCap));
        let values_optional: FeatureVocabulary =
            serde_json::from_str(r#"[{"name": "color"}, {"name": "shape", "values": ["ROUND"]}]"#).expect("valid");
        assert_eq!(PairEncoder::new(&values_optional).expect("valid").width(), 3 * (30 * 3 + 6));
    }

    fn assigned(input: InputConfig) -> PairEncoder {
        PairEncoder::with_attributes(
            vec!["color".into(), "texture".into()],
            InputConfig { kind: InputKind::Assigned, ..input },
        )
        .expect("valid")
    }

    fn started(relation: Relation, initial: Relation, color: &str, texture: &str) -> SceneObject {
        SceneObject { initial: Some(initial), ..object(color, texture, relation) }
    }

    #[test]
    fn assigned_bins_are_at_the_documented_indices() {
        // P = 3: unsettled 6·3·2 = 36 bins, settled 18, left over 6, twins 12.
        let encoder = assigned(InputConfig::default());
        assert_eq!(encoder.n_bins(), 72);
        assert_eq!(encoder.unsettled_bin(Next, Away, 1, 0), 0);
        assert_eq!(encoder.unsettled_bin(Held, Away, 3, 1), 35);
        assert_eq!(encoder.settled_bin(Next, 1, false), 36);
        assert_eq!(encoder.settled_bin(Held, 3, true), 53);
        assert_eq!(encoder.left_over_bin(0, Next), 54);
        assert_eq!(encoder.left_over_bin(1, Held), 59);
        assert_eq!(encoder.twins_bin(0, Next, Next), 60);
        assert_eq!(encoder.twins_bin(1, Held, Held), 71);

        // With every option: unsettled 6·3·4 = 72, settled 18, left over 6, within 36,
        // unassigned 27.
        let input = InputConfig {
            settled: SettledPairs::Partial,
            initial: true,
            within: WithinPairs::All,
            unassigned: true,
            ..InputConfig::default()
        };
        let encoder = assigned(input);
        assert_eq!(encoder.n_bins(), 159);
        assert_eq!(encoder.unsettled_bin(Next, Away, 1, 0), 0);
        assert_eq!(encoder.unsettled_bin(Next, Away, 1, 3), 3);
        assert_eq!(encoder.unsettled_bin(Held, Away, 3, 3), 71);
        assert_eq!(encoder.settled_bin(Next, 1, false), 72);
        assert_eq!(encoder.left_over_bin(1, Held), 95);
        assert_eq!(encoder.assigned_within_bin(0, Next, Next, 1), 96);
        assert_eq!(encoder.assigned_within_bin(1, Held, Held, 3), 131);
        assert_eq!(encoder.unassigned_bin(Next, Next, 1), 132);
        assert_eq!(encoder.unassigned_bin(Held, Held, 3), 158);
        assert_eq!(encoder.width(), 3 * 159);
    }

    #[test]
    fn fully_matching_settled_pairs_can_be_left_uncounted() {
        // The trash world with its obstacle, and one without it: with partial settled
        // pairs the obstacle, matched where it started and where it is, is not counted.
        let obstacle = started(Away, Away, "RED", "WOOD");
        let observed = |with_obstacle: bool| {
            let mut objects = vec![started(Held, Next, "GREEN", "PAPER"), started(Away, Away, "BLACK", "PLASTIC")];
            objects.extend(with_obstacle.then(|| obstacle.clone()));
            Scene::new(objects)
        };
        let internal = |with_obstacle: bool| {
            let mut objects = vec![started(Next, Next, "GREEN", "METAL"), started(Away, Away, "BLACK", "PLASTIC")];
            objects.extend(with_obstacle.then(|| obstacle.clone()));
            Scene::new(objects)
        };
        let all = assigned(InputConfig::default());
        assert_ne!(all.encode(&observed(true), &internal(true)), all.encode(&observed(false), &internal(false)));
        let partial = assigned(InputConfig { settled: SettledPairs::Partial, ..InputConfig::default() });
        let counts = partial.counts(&observed(true), &internal(true));
        assert_eq!(counts, partial.counts(&observed(false), &internal(false)));
        let mut expected = vec![0; partial.n_bins()];
        expected[partial.unsettled_bin(Held, Next, 1, 1)] = 1; // the trash, by colour
        assert_eq!(counts, expected);
        // A settled pair that agrees on one attribute only is still counted.
        let held = Scene::new(vec![started(Held, Next, "GREEN", "METAL")]);
        let counts = partial.counts(&Scene::new(vec![started(Held, Next, "GREEN", "PAPER")]), &held);
        assert_eq!(counts[partial.settled_bin(Held, 1, true)], 1);
    }

    #[test]
    fn unsettled_pairs_can_tell_where_they_started() {
        // simple-14: the toy pushed into the corner with the distractor beside it. Matching
        // the first observed state with the toy carried to the corner, and the last with the
        // toy just grabbed, swap the distractor's and the corner's unsettled pairs.
        let toy = |relation| started(relation, Next, "BLUE", "PLASTIC");
        let distractor = |relation| started(relation, Next, "GREEN", "PLASTIC");
        let corner = |relation| started(relation, Away, "BROWN", "WOOD");
        let first = Scene::new(vec![toy(Next), distractor(Next), corner(Away)]);
        let last = Scene::new(vec![toy(Next), distractor(Away), corner(Next)]);
        let carried = Scene::new(vec![toy(Held), distractor(Away), corner(Next)]);
        let grabbed = Scene::new(vec![toy(Held), distractor(Next), corner(Away)]);
        let alike = assigned(InputConfig::default());
        assert_eq!(alike.encode(&first, &carried), alike.encode(&last, &grabbed));
        let encoder = assigned(InputConfig { initial: true, ..InputConfig::default() });
        assert_ne!(encoder.encode(&first, &carried), encoder.encode(&last, &grabbed));
        let counts = encoder.counts(&first, &carried);
        let (next, away) = (1 + relation_index(Next), 1 + relation_index(Away));
        assert_eq!(counts[encoder.unsettled_bin(Next, Held, 3, next)], 1); // the toy
        assert_eq!(counts[encoder.unsettled_bin(Next, Away, 3, next)], 1); // the distractor
        assert_eq!(counts[encoder.unsettled_bin(Away, Next, 3, away)], 1); // the corner
        assert_eq!(counts.iter().sum::<usize>(), 3);
    }

    #[test]
    fn the_unalike_initial_input_counts_what_differs_from_where_things_started() {
        // {"kind": "assigned", "settled": "unalike", "initial": true}: P = 3, S = 4, so 72
        // unsettled bins, 18 settled, 6 left over, 12 twins; 108 bins, 324 entries.
        let input = InputConfig { settled: SettledPairs::Unalike, initial: true, ..InputConfig::default() };
        let encoder = assigned(input);
        assert_eq!(encoder.n_bins(), 108);
        assert_eq!(encoder.width(), 324);
        assert_eq!(encoder.unsettled_bin(Next, Away, 1, 0), 0);
        assert_eq!(encoder.unsettled_bin(Next, Held, 3, 1 + relation_index(Next)), 4 * (3 + 2) + 1);
        assert_eq!(encoder.unsettled_bin(Held, Away, 3, 3), 71);
        assert_eq!(encoder.settled_bin(Next, 1, false), 72);
        assert_eq!(encoder.settled_bin(Held, 3, true), 89);
        assert_eq!(encoder.left_over_bin(0, Next), 90);
        assert_eq!(encoder.left_over_bin(1, Held), 95);
        assert_eq!(encoder.twins_bin(0, Next, Next), 96);
        assert_eq!(encoder.twins_bin(1, Held, Held), 107);

        // The trash held on both sides, of another texture: settled where it started, so
        // not counted; the obstacle likewise; the bin reached by the demonstrator only is.
        let observed = Scene::new(vec![
            started(Held, Away, "GREEN", "PAPER"),
            started(Next, Away, "BLACK", "PLASTIC"),
            started(Away, Away, "RED", "WOOD"),
        ]);
        let internal = Scene::new(vec![
            started(Held, Away, "GREEN", "METAL"),
            started(Away, Away, "BLACK", "PLASTIC"),
            started(Away, Away, "RED", "WOOD"),
        ]);
        let counts = encoder.counts(&observed, &internal);
        let mut expected = vec![0; 108];
        expected[encoder.unsettled_bin(Next, Away, 3, 1 + relation_index(Away))] = 1;
        assert_eq!(counts, expected);
        // Without the obstacle on either side, the pair reads the same.
        let without = |scene: &Scene| {
            Scene::new(scene.objects().iter().filter(|o| o.features.get("texture") != Some("WOOD")).cloned().collect())
        };
        assert_eq!(encoder.counts(&without(&observed), &without(&internal)), expected);
        // Two white objects whose places differ between the sides (the demonstrator next to
        // the futon, the imitator next to the sofa): each is paired with the one that started
        // where it did, so both pairs are unsettled, though relations alone would match.
        let white = |relation, initial| started(relation, initial, "WHITE", "COTTON");
        let observed = Scene::new(vec![white(Next, Away), white(Away, Next)]);
        let at_sofa = Scene::new(vec![white(Next, Next), white(Away, Away)]);
        let counts = encoder.counts(&observed, &at_sofa);
        assert_eq!(counts[encoder.unsettled_bin(Next, Away, 3, 1 + relation_index(Away))], 1);
        assert_eq!(counts[encoder.unsettled_bin(Away, Next, 3, 1 + relation_index(Next))], 1);
        assert_eq!(counts[encoder.twins_bin(0, Next, Away)], 1);
        assert_eq!(counts[encoder.twins_bin(1, Next, Away)], 1);
        assert_eq!(counts.iter().sum::<usize>(), 4);
    }

    #[test]
    fn pairs_the_assignment_leaves_can_be_counted() {
        // The trash and the bin share PLASTIC: the assignment pairs the trash with the trash
        // and the bin with the bin; the two spurious cross pairs are counted apart.
        let input = InputConfig { unassigned: true, within: WithinPairs::All, ..InputConfig::default() };
        let encoder = assigned(input);
        let observed = Scene::new(vec![object("GREEN", "PAPER", Held), object("BLACK", "PLASTIC", Next)]);
        let internal = Scene::new(vec![object("GREEN", "PLASTIC", Held), object("BLACK", "PLASTIC", Next)]);
        let counts = encoder.counts(&observed, &internal);
        let mut expected = vec![0; encoder.n_bins()];
        expected[encoder.settled_bin(Held, 1, false)] = 1;
        expected[encoder.settled_bin(Next, 3, false)] = 1;
        expected[encoder.unassigned_bin(Next, Held, 2)] = 1; // the bin and the plastic trash
        expected[encoder.assigned_within_bin(1, Held, Next, 2)] = 1;
        assert_eq!(counts, expected);
    }

    #[test]
    fn encoder_round_trips_through_json() {
        let input = InputConfig { cap: 2, ..InputConfig::default() };
        let encoder = PairEncoder::with_attributes(vec!["texture".into(), "color".into()], input).expect("valid");
        let json = serde_json::to_string(&encoder).expect("serialise");
        assert_eq!(json, r#"{"attributes":["texture","color"],"kind":"pooled","cap":2}"#);
        assert_eq!(serde_json::from_str::<PairEncoder>(&json).expect("parse"), encoder);
        assert!(serde_json::from_str::<PairEncoder>(r#"{"attributes":[],"cap":2}"#).is_err());
        let options = InputConfig {
            kind: InputKind::Assigned,
            cap: 2,
            settled: SettledPairs::Partial,
            initial: true,
            within: WithinPairs::None,
            unassigned: false,
            split: false,
        };
        let encoder = PairEncoder::with_attributes(vec!["color".into()], options).expect("valid");
        let json = serde_json::to_string(&encoder).expect("serialise");
        assert_eq!(
            json,
            r#"{"attributes":["color"],"kind":"assigned","cap":2,"settled":"partial","initial":true,"within":"none"}"#
        );
        assert_eq!(serde_json::from_str::<PairEncoder>(&json).expect("parse"), encoder);
    }
}
