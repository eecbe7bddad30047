//! The state-pair encoding: how an (observed state, internal state) pair becomes the input
//! vector of a distance network.
//!
//! The network sees what a distance function may see: two [`Scene`]s, each a set of objects
//! with a relation to the agent, features and the relation it started in, no names and no
//! order (DESIGN.md, *Correspondence*). Which observed object an internal object stands for
//! is not given; the input describes how the objects of the two sides *compare*, so that the
//! network can learn which comparisons identify a part (the trash is the object whose
//! colour equals the demonstrated trash's, whatever its texture), and so that what it
//! learns does not depend on the feature values themselves: a texture never seen in
//! training, or a value nobody declared, compares exactly as a known one does.
//!
//! # Layout (encoding version [`ENCODING_VERSION`])
//!
//! For two objects `a`, `b`, their *agreement* is the set of compared attributes (the
//! vocabulary's, in declared order, at most [`MAX_ATTRIBUTES`]) on which both have a value
//! and the values are equal, written as a bit mask `p` (bit `t` for attribute `t`); with `k`
//! attributes there are `P = 2^k − 1` non-empty agreements. Two objects *started alike* when
//! both have an initial relation and it is the same. Relations are indexed NEXT 0, AWAY 1,
//! HELD 2. The input counts objects and pairs in *bins*, and writes each bin as a
//! thermometer of [`PairEncoder::cap`] entries (entry `t` is 1 when the count exceeds `t`),
//! so every entry is 0 or 1 and a count above the cap reads as the cap: that is how any
//! number of objects fits the same input.
//!
//! ## The assigned input ([`InputKind::Assigned`], the default)
//!
//! The input describes an *assignment* of the observed objects to the internal ones: each
//! object paired with at most one of the other side, an assignment that agrees best as a
//! whole (most attributes agreed on, then most pairs that started alike, then most pairs
//! whose objects stand alike among their own sides: on which attributes some other object
//! of the side shares the value; the search of `distance::assignment`). No rule says which attribute matters: the network learns that
//! from which pairs it is shown. Where several assignments agree equally well but in
//! different ways (the trash agrees with the demonstrated trash on colour, the decoy beside
//! it on texture), each is a *reading* of the state pair, an input of its own
//! ([`PairEncoder::readings`]), and the network judges the pair under the reading it finds
//! nearest: taking the first would settle the tie by the order scenes sort their objects in,
//! that is by how values are spelt. Assignments that agree in the same way, pair by pair, are
//! one reading, of which those whose pairs differ in fewest relations count (of two pieces of
//! trash alike in everything, the held one stands for the held one). In order, the bins are:
//!
//! 1. **unsettled pairs**, whose relations differ: by (ordered relation pair, agreement,
//!    start), `24·P` bins, bin `(pair·P + p − 1)·4 + start`, the six ordered relation pairs
//!    NA NH AN AH HN HA indexed 0 to 5, and `start` 0 when the two did not start alike, or
//!    1 + the relation both started in (which tells the distractor beside the toy, which
//!    started next to the agent, from the corner, which started away);
//! 2. **settled pairs that did not start alike**, in the same relation on both sides: by
//!    (relation, agreement), `3·P` bins from `24·P`, bin `24·P + r·P + p − 1`. A settled
//!    pair that started alike is in the same relation on both sides, having started in the
//!    same one, and is not counted at all, whatever it agrees on: a world that has disposed
//!    of one piece of trash, or never had the obstacle, then reads like the worlds practised
//!    (the price: which attribute such a pair agrees on is not seen either);
//! 3. **left over**: per side (observed 0, internal 1) and relation, the objects without a
//!    partner: 6 bins from `27·P`, bin `27·P + 3·side + r`. Where a side has more objects in
//!    all than the other (the imitator's world has a decoy the demonstration has no
//!    counterpart for), that many of its objects left over and still in the relation they
//!    started in are not counted, nor counted as twins when all of them are (away from the
//!    agent first, then next to it, then held): a world with an extra object left alone reads like the
//!    worlds practised, where an object is left over only when its counterpart has been
//!    disposed of and it has not; one walked to or carried counts. The limit of a count:
//!    once the imitator has disposed of the decoy, the trash it left alone reads as the
//!    surplus (scenes do not keep what their disposed objects looked like). Left-over
//!    objects that have moved are taken to be the surplus first, and still count: the decoy
//!    walked to leaves no excuse for the trash left alone. The links of a surplus object
//!    still count (the household shows none);
//! 4. **twins within a side**: two objects of one side alike in every attribute (the futon
//!    on the sofa of its fabric), by side and unordered relation pair (NN 0, NA 1, NH 2, AA 3,
//!    AH 4, HH 5): 12 bins from `27·P + 6`, bin `27·P + 6 + 6·side + pair`.
//!
//! 5. **links**, in domains that show relations between objects (a cup IN a cupboard), for
//!    each relation the encoder compares ([`PairEncoder::links`], the domain's observed
//!    predicates, in order): the links kept (seen between partners on both sides), missing
//!    (an observed link the partners of its objects do not stand in, or an object of it left
//!    over) and extra (an internal link no observed link keeps), each told apart by whether
//!    the link held in its side's first state (a kept one: on both sides), as pairs are by
//!    where they started: 6 bins per relation from `27·P + 18`, bin
//!    `27·P + 18 + 6·link + 2·fate + initial`. Without that flag the plate put on the shelf,
//!    matched to the demonstration's plate still on the counter, read exactly like the
//!    plate left on the counter matched to the one slid onto the shelf (the places swap
//!    their relations, and values are never recognised), and no network could want the
//!    first low and the second high. The household shows no link, so its input has no
//!    such bin.
//!
//! That is `27·P + 18 + 6·L` bins; with the report's two attributes, no links and a cap of 3,
//! `3 · 99 = 297` entries.
//!
//! ## The pooled input ([`InputKind::Pooled`], the alternative)
//!
//! Every agreeing pair rather than one assignment: for every observed object `o` and
//! internal object `i` that agree on something, the bin of (relation of `o`, relation of
//! `i`, agreement, started alike): `18·P` bins, bin `2·((3·r_o + r_i)·P + p − 1) + s`; then
//! per side and relation the objects that agree on nothing with the other side: 6 bins from
//! `18·P`; then for every two objects of one side that agree on something, the bin of (side,
//! unordered relation pair, agreement): `12·P` bins from `18·P + 6`. `30·P + 6` bins, 288
//! entries with the report's vocabulary. It lets look-alikes speak for each other: a bin
//! that shares the trash's texture counts as a candidate trash (see
//! [`crate::learning::LearningConfig`] for what that costs).
//!
//! Any change to this layout must bump [`ENCODING_VERSION`]: saved networks record the
//! version they were trained with and refuse to load under another. Version 1 tied objects
//! across the two sides by name (object slots in name order, and a summary of each named
//! object's relation on both sides); it is no longer read.

use std::collections::{BTreeMap, BTreeSet};

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use super::matched::{MAX_MATCHED_OBJECTS, MatchedLayout};
use crate::distance::assignment::{
    LinkMatch, MAX_OBJECTS, MAX_TIED, PairScore, keep_most_links, least_rank_assignments,
};
use crate::world::{Relation, Scene, SceneObject};

/// The version of the layout described in this module, stored in every saved network.
pub const ENCODING_VERSION: u32 = 2;

/// The most attributes an encoder compares: the input grows as 2^attributes.
pub const MAX_ATTRIBUTES: usize = 4;

/// The most relations between objects an encoder compares.
pub const MAX_LINKS: usize = 8;

/// Bins per compared relation between objects: kept, missing, extra, each as it held in
/// the side's first state or not.
const LINK_MATCHES: usize = 6;

/// Relations per side: NEXT, AWAY, HELD.
use super::matched::RELATIONS;

/// Unordered pairs of relations.
const RELATION_PAIRS: usize = 6;

/// In the assigned input's pairing, what a pair that did not start alike adds to its rank:
/// more than every pair's standing bit together (whether its objects stand alike among
/// their sides), so that starts decide before standing.
const START_RANK: u32 = MAX_OBJECTS as u32 + 1;

/// One attribute not agreed on, in the same ranks: more than every pair's start and
/// standing together, so that agreements decide first.
const AGREEMENT_RANK: u32 = (START_RANK + 1) * (MAX_OBJECTS as u32 + 1);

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
    /// Relations between objects are compared only by the assigned input.
    #[error("relations between objects (links) are compared only by the assigned input")]
    LinksNeedAssigned,
    /// Too many relations between objects.
    #[error("{0} relations between objects to compare; the network compares at most {MAX_LINKS}")]
    TooManyLinks(usize),
    /// A relation between objects named twice.
    #[error("relation `{0}` is compared twice")]
    DuplicateLink(String),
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
    /// The pairs of the best assignment by agreement: unsettled pairs, settled pairs that
    /// did not start alike, objects left over, twins within a side.
    #[default]
    Assigned,
    /// Every agreeing pair across the sides and within each side.
    Pooled,
    /// Every object's description and every cross-side pair's agreements, for the matched
    /// network that learns the correspondence ([`crate::network::matched`]).
    Matched,
}

/// The network input of a learner: what it compares and how far it counts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct InputConfig {
    /// Which comparisons the input counts.
    pub kind: InputKind,
    /// How far each bin's count is told apart.
    pub cap: usize,
}

impl Default for InputConfig {
    fn default() -> Self {
        Self { kind: InputKind::default(), cap: DEFAULT_CAP }
    }
}

/// Encodes state pairs into network inputs; see the module documentation for the layout.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(try_from = "PairEncoderFile", into = "PairEncoderFile")]
pub struct PairEncoder {
    attributes: Vec<String>,
    input: InputConfig,
    /// The relations between objects compared (the domain's observed predicates).
    links: Vec<String>,
}

/// The stored form of a [`PairEncoder`], validated on load.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct PairEncoderFile {
    attributes: Vec<String>,
    kind: InputKind,
    cap: usize,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    links: Vec<String>,
}

impl TryFrom<PairEncoderFile> for PairEncoder {
    type Error = EncodingError;

    fn try_from(file: PairEncoderFile) -> Result<Self, Self::Error> {
        Self::with_attributes(file.attributes, InputConfig { kind: file.kind, cap: file.cap })?.with_links(file.links)
    }
}

impl From<PairEncoder> for PairEncoderFile {
    fn from(encoder: PairEncoder) -> Self {
        Self { attributes: encoder.attributes, kind: encoder.input.kind, cap: encoder.input.cap, links: encoder.links }
    }
}

impl Default for PairEncoder {
    /// The report's two attributes, colour and texture, and the default [`InputConfig`].
    fn default() -> Self {
        Self { attributes: vec!["color".into(), "texture".into()], input: InputConfig::default(), links: Vec::new() }
    }
}

/// Ways a pair's start is told apart in an unsettled bin: not alike, alike in NEXT, AWAY, HELD.
const STARTS: usize = 1 + RELATIONS;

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
        Ok(Self { attributes, input, links: Vec::new() })
    }

    /// The same encoder comparing also these relations between objects (a domain's observed
    /// predicates, distinct, at most [`MAX_LINKS`]), which only the assigned input counts.
    pub fn with_links(mut self, links: Vec<String>) -> Result<Self, EncodingError> {
        if links.is_empty() {
            return Ok(self);
        }
        if self.input.kind != InputKind::Assigned {
            return Err(EncodingError::LinksNeedAssigned);
        }
        if links.len() > MAX_LINKS {
            return Err(EncodingError::TooManyLinks(links.len()));
        }
        let mut seen = BTreeSet::new();
        for link in &links {
            if link.is_empty() {
                return Err(EncodingError::EmptyName);
            }
            if !seen.insert(link.as_str()) {
                return Err(EncodingError::DuplicateLink(link.clone()));
            }
        }
        self.links = links;
        Ok(self)
    }

    /// The relations between objects compared, in order.
    pub fn links(&self) -> &[String] {
        &self.links
    }

    /// The compared attributes, in order.
    pub fn attributes(&self) -> &[String] {
        &self.attributes
    }

    /// Which comparisons the input counts.
    pub fn kind(&self) -> InputKind {
        self.input.kind
    }

    /// How far each bin's count is told apart: counts above it read as it.
    pub fn cap(&self) -> usize {
        self.input.cap
    }

    /// Non-empty agreements: `2^attributes − 1`.
    fn agreements(&self) -> usize {
        (1 << self.attributes.len()) - 1
    }

    /// How many bins the input counts (the matched input has no bins: each of its entries
    /// is one).
    pub fn n_bins(&self) -> usize {
        let p = self.agreements();
        match self.input.kind {
            InputKind::Assigned => 27 * p + 18 + LINK_MATCHES * self.links.len(),
            InputKind::Pooled => 30 * p + 6,
            InputKind::Matched => self.matched_layout().width(),
        }
    }

    /// The input width: `cap` entries per bin; the matched input's own width.
    pub fn width(&self) -> usize {
        match self.input.kind {
            InputKind::Matched => self.n_bins(),
            _ => self.n_bins() * self.input.cap,
        }
    }

    /// The layout of the matched input, for the attributes this encoder compares.
    pub fn matched_layout(&self) -> MatchedLayout {
        MatchedLayout::new(self.attributes.len())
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

    /// Assigned input: the bin of an assigned pair whose relations differ, with the relation
    /// both started in, if they started alike.
    pub fn unsettled_bin(&self, observed: Relation, internal: Relation, p: usize, started: Option<Relation>) -> usize {
        let (o, i) = (relation_index(observed), relation_index(internal));
        // The six ordered pairs of different relations: NA NH AN AH HN HA.
        let pair = 2 * o + if i > o { i - 1 } else { i };
        (pair * self.agreements() + p - 1) * STARTS + started.map_or(0, |r| 1 + relation_index(r))
    }

    /// Assigned input: the bin of an assigned pair in the same relation that did not start
    /// alike.
    pub fn settled_bin(&self, relation: Relation, p: usize) -> usize {
        24 * self.agreements() + relation_index(relation) * self.agreements() + p - 1
    }

    /// Assigned input: the bin of a side's objects in `relation` left without a partner.
    pub fn left_over_bin(&self, side: usize, relation: Relation) -> usize {
        27 * self.agreements() + RELATIONS * side + relation_index(relation)
    }

    /// Assigned input: the bin of two objects of one side alike in every attribute.
    pub fn twins_bin(&self, side: usize, a: Relation, b: Relation) -> usize {
        27 * self.agreements() + 2 * RELATIONS + RELATION_PAIRS * side + relation_pair(a, b)
    }

    /// Assigned input: the bin of the links of relation `link` (its index among the
    /// compared ones) that fare as `fate` under the assignment.
    fn link_bin(&self, link: usize, fate: LinkMatch, initial: bool) -> usize {
        let fate = match fate {
            LinkMatch::Kept => 0,
            LinkMatch::Missing => 1,
            LinkMatch::Extra => 2,
        };
        27 * self.agreements() + 18 + LINK_MATCHES * link + 2 * fate + usize::from(initial)
    }

    /// Pooled input: the bin of an observed and an internal object that agree on `p` (≠ 0)
    /// and started alike or not.
    pub fn across_bin(&self, observed: Relation, internal: Relation, p: usize, started_alike: bool) -> usize {
        2 * ((RELATIONS * relation_index(observed) + relation_index(internal)) * self.agreements() + p - 1)
            + usize::from(started_alike)
    }

    /// Pooled input: the bin of a side's (0 observed, 1 internal) objects in `relation` that
    /// agree on nothing with the other side.
    pub fn unpartnered_bin(&self, side: usize, relation: Relation) -> usize {
        18 * self.agreements() + RELATIONS * side + relation_index(relation)
    }

    /// Pooled input: the bin of two objects of one side that agree on `p` (≠ 0).
    pub fn within_bin(&self, side: usize, a: Relation, b: Relation, p: usize) -> usize {
        18 * self.agreements() + 2 * RELATIONS + (RELATION_PAIRS * side + relation_pair(a, b)) * self.agreements() + p
            - 1
    }

    /// The count of every bin, under the first of the state pair's [`readings`](Self::readings).
    pub fn counts(&self, observed: &Scene, internal: &Scene) -> Vec<usize> {
        self.readings(observed, internal).swap_remove(0)
    }

    /// The counts of every bin under each reading of the state pair, at least one, in order
    /// of the counts (so in an order that follows what the pairs show, never how values are
    /// spelt or objects listed). Only the assigned input can have several: one per way of
    /// pairing the objects that the ranks cannot choose between (see the module
    /// documentation); [`crate::network::DistanceNetwork`] reads a pair as the reading it
    /// finds nearest.
    pub fn readings(&self, observed: &Scene, internal: &Scene) -> Vec<Vec<usize>> {
        match self.input.kind {
            InputKind::Assigned => self.assigned_readings(observed, internal),
            InputKind::Pooled => vec![self.pooled_counts(observed, internal)],
            InputKind::Matched => {
                let mut counts = vec![0; self.n_bins()];
                self.write_matched(observed, internal, |i| counts[i] = 1);
                vec![counts]
            }
        }
    }

    /// The matched input: each object's description in its slot (the scene's canonical
    /// order), then the agreements of every (observed, internal) pair of slots.
    fn write_matched(&self, observed: &Scene, internal: &Scene, mut set_one: impl FnMut(usize)) {
        let layout = self.matched_layout();
        let all = self.agreements();
        let sides = [observed.objects(), internal.objects()].map(|o| &o[..o.len().min(MAX_MATCHED_OBJECTS)]);
        for (side, objects) in sides.iter().enumerate() {
            for (slot, object) in objects.iter().enumerate() {
                let base = layout.object(side, slot);
                set_one(base + relation_index(object.relation));
                if let Some(initial) = object.initial {
                    set_one(base + RELATIONS + relation_index(initial));
                }
                let mut shared = 0;
                let mut twin = false;
                for (other_slot, other) in objects.iter().enumerate() {
                    if other_slot != slot {
                        let p = self.agreement(object, other);
                        shared |= p;
                        twin |= p == all;
                    }
                }
                if twin {
                    set_one(base + 2 * RELATIONS);
                }
                for t in (0..self.attributes.len()).filter(|t| shared & (1 << t) != 0) {
                    set_one(base + 2 * RELATIONS + 1 + t);
                }
            }
        }
        for (o, a) in sides[0].iter().enumerate() {
            for (i, b) in sides[1].iter().enumerate() {
                let p = self.agreement(a, b);
                for t in (0..self.attributes.len()).filter(|t| p & (1 << t) != 0) {
                    set_one(layout.agreement(o, i, t));
                }
            }
        }
    }

    fn assigned_readings(&self, observed: &Scene, internal: &Scene) -> Vec<Vec<usize>> {
        let (os, is) = (observed.objects(), internal.objects());
        // Beyond the exact search's size (the service allows 8 objects, the search 16),
        // every object reads as left over (but for a side's surplus, as always).
        if is.len() > MAX_OBJECTS {
            return vec![self.counts_under(observed, internal, &vec![None; os.len()])];
        }
        let k = self.attributes.len() as u32;
        let (observed_shares, internal_shares) = (self.shares(os), self.shares(is));
        let pair = |a: usize, b: usize| {
            let p = self.agreement(&os[a], &is[b]);
            (p != 0).then(|| PairScore {
                rank: AGREEMENT_RANK * (k - p.count_ones())
                    + START_RANK * u32::from(started_alike(&os[a], &is[b]).is_none())
                    + u32::from(observed_shares[a] != internal_shares[b]),
                cost: 0.0,
                marked: false,
            })
        };
        let (candidates, _) =
            least_rank_assignments(os.len(), is.len(), pair, AGREEMENT_RANK * (k + 1), |a, b| is[a] == is[b], MAX_TIED);
        // Assignments that pair every observed object with partners it agrees with in the
        // same way are one reading of the state pair; of each, the one whose pairs differ in
        // fewest relations (two pieces of trash: the held one stands for the held one).
        // Readings that differ in what the pairs agree on are what the ranks could not
        // choose between (the trash agrees on colour, the decoy beside it on texture): each
        // is an input of its own, so that which attribute identifies a part is left for the
        // network to learn and no reading is chosen by the order the objects sort in.
        let mut readings: BTreeMap<Vec<PairReading>, (usize, Vec<Partners>)> = BTreeMap::new();
        for partners in candidates {
            let reading = partners
                .iter()
                .enumerate()
                .map(|(a, p)| p.map(|b| (self.agreement(&os[a], &is[b]), started_alike(&os[a], &is[b]))))
                .collect();
            let differ = partners
                .iter()
                .enumerate()
                .filter(|(a, p)| p.is_some_and(|b| os[*a].relation != is[b].relation))
                .count();
            let entry = readings.entry(reading).or_insert((differ, Vec::new()));
            if differ < entry.0 {
                *entry = (differ, Vec::new());
            }
            if differ == entry.0 {
                entry.1.push(partners);
            }
        }
        let counts: BTreeSet<Vec<usize>> = readings
            .into_values()
            .flat_map(|(_, kept)| kept)
            .map(|partners| self.counts_under(observed, internal, &partners))
            .collect();
        counts.into_iter().collect()
    }

    /// For each object of one side, the attributes on which some other object of that side
    /// has the same value, as a bit mask: how the object stands among its own side's
    /// objects (the demonstrated trash shares its colour with nothing; a red decoy of its
    /// texture shares its colour with the red obstacle), compared across the sides as
    /// values are, never recognised.
    fn shares(&self, objects: &[SceneObject]) -> Vec<usize> {
        (0..objects.len())
            .map(|x| {
                objects
                    .iter()
                    .enumerate()
                    .filter(|(y, _)| *y != x)
                    .fold(0, |mask, (_, other)| mask | self.agreement(&objects[x], other))
            })
            .collect()
    }

    /// Which objects left over are not counted: the objects a side holds beyond what the
    /// other side has in all ([`Scene::side_len`]), where they still stand as they started.
    /// The decoy left beside the imitator's trash then reads as a world without it, the way a
    /// settled pair that started alike is not counted, and unlike a partner whose
    /// counterpart has been disposed of (which, in every practised world, is what a
    /// left-over object is). Which objects are the surplus a count cannot say, so the
    /// objects left over that have moved are taken to be surplus first (and still count):
    /// the decoy walked to after the demonstration disposed of its trash leaves no surplus
    /// for the imitator's trash left alone, which then counts, rather than reading as
    /// disposed of. Of the objects left over and unmoved, those away from the agent are
    /// taken first, then those next to it, then a held one (among those in one relation,
    /// which is taken changes no count).
    ///
    /// Also says, per side, whether every unmoved left-over object of the side was taken
    /// (there was no choice to make): those are then left out of the twins too, so that a
    /// crate alike in everything to the obstacle it stands beside, which the demonstration
    /// does not have, does not read as a futon on its sofa.
    fn surplus(&self, observed: &Scene, internal: &Scene, left_over: &[Vec<bool>; 2]) -> ([Vec<bool>; 2], [bool; 2]) {
        let mut surplus = [vec![false; observed.len()], vec![false; internal.len()]];
        let mut every_unmoved = [false; 2];
        let (Some(observed_all), Some(internal_all)) = (observed.side_len(), internal.side_len()) else {
            return (surplus, every_unmoved);
        };
        let beyond = [observed_all.saturating_sub(internal_all), internal_all.saturating_sub(observed_all)];
        for (side, objects) in [observed.objects(), internal.objects()].into_iter().enumerate() {
            let unmoved: Vec<bool> =
                objects.iter().zip(&left_over[side]).map(|(o, left)| *left && o.initial == Some(o.relation)).collect();
            let moved = left_over[side].iter().zip(&unmoved).filter(|(left, unmoved)| **left && !**unmoved).count();
            let mut remaining = beyond[side].saturating_sub(moved);
            every_unmoved[side] = remaining >= unmoved.iter().filter(|u| **u).count();
            for relation in [Relation::Away, Relation::Next, Relation::Held] {
                for (x, object) in objects.iter().enumerate() {
                    if remaining > 0 && unmoved[x] && object.relation == relation {
                        surplus[side][x] = true;
                        remaining -= 1;
                    }
                }
            }
        }
        (surplus, every_unmoved)
    }

    /// The bins of one assignment (each observed object's partner, if any).
    fn counts_under(&self, observed: &Scene, internal: &Scene, partners: &[Option<usize>]) -> Vec<usize> {
        let mut counts = vec![0; self.n_bins()];
        let (os, is) = (observed.objects(), internal.objects());
        let mut left_over = [vec![true; os.len()], vec![true; is.len()]];
        for (x, &partner) in partners.iter().enumerate() {
            if let Some(j) = partner {
                left_over[0][x] = false;
                left_over[1][j] = false;
            }
        }
        let (surplus, every_unmoved) = self.surplus(observed, internal, &left_over);
        for (side, objects) in [os, is].into_iter().enumerate() {
            for (x, object) in objects.iter().enumerate() {
                if left_over[side][x] && !surplus[side][x] {
                    counts[self.left_over_bin(side, object.relation)] += 1;
                }
            }
        }
        for (o, partner) in os.iter().zip(partners) {
            let Some(j) = *partner else { continue };
            let i = &is[j];
            let p = self.agreement(o, i);
            let started = started_alike(o, i);
            if o.relation != i.relation {
                counts[self.unsettled_bin(o.relation, i.relation, p, started)] += 1;
            } else if started.is_none() {
                counts[self.settled_bin(o.relation, p)] += 1;
            }
        }
        if !self.links.is_empty() {
            let mut partners = partners.to_vec();
            for (predicate, fate, initial) in keep_most_links(observed, internal, &mut partners) {
                // A relation the encoder does not compare is not seen.
                if let Some(link) = self.links.iter().position(|l| l == predicate) {
                    counts[self.link_bin(link, fate, initial)] += 1;
                }
            }
        }
        let all = self.agreements();
        for (side, objects) in [os, is].into_iter().enumerate() {
            let twin_candidate = |x: &usize| !(every_unmoved[side] && surplus[side][*x]);
            for (x, a) in objects.iter().enumerate().filter(|(x, _)| twin_candidate(x)) {
                for (_, b) in objects.iter().enumerate().skip(x + 1).filter(|(y, _)| twin_candidate(y)) {
                    if self.agreement(a, b) == all {
                        counts[self.twins_bin(side, a.relation, b.relation)] += 1;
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
                    counts[self.across_bin(o.relation, i.relation, p, started_alike(o, i).is_some())] += 1;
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

    fn write(&self, observed: &Scene, internal: &Scene, set_one: impl FnMut(usize)) {
        if self.input.kind == InputKind::Matched {
            return self.write_matched(observed, internal, set_one);
        }
        self.write_counts(&self.counts(observed, internal), set_one);
    }

    /// Writes one reading's counts as thermometers (the matched input's counts are its
    /// entries).
    fn write_counts(&self, counts: &[usize], mut set_one: impl FnMut(usize)) {
        if self.input.kind == InputKind::Matched {
            return counts.iter().enumerate().filter(|(_, c)| **c > 0).for_each(|(i, _)| set_one(i));
        }
        let cap = self.input.cap;
        for (bin, &count) in counts.iter().enumerate() {
            for t in 0..count.min(cap) {
                set_one(bin * cap + t);
            }
        }
    }

    /// Encodes each reading of many state pairs of one observed state: the rows, and for
    /// each row the index of its internal state in `internals`.
    pub fn encode_readings(&self, observed: &Scene, internals: &[&Scene]) -> (DMatrix<f64>, Vec<usize>) {
        let mut owners = Vec::with_capacity(internals.len());
        let mut readings = Vec::with_capacity(internals.len());
        for (k, internal) in internals.iter().enumerate() {
            for counts in self.readings(observed, internal) {
                owners.push(k);
                readings.push(counts);
            }
        }
        let mut inputs = DMatrix::zeros(readings.len(), self.width());
        for (row, counts) in readings.iter().enumerate() {
            self.write_counts(counts, |i| inputs[(row, i)] = 1.0);
        }
        (inputs, owners)
    }

    /// Encodes one state pair (its first reading).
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

/// How an observed object is paired in a reading: its partner's agreement with it and the
/// relation both started in, or no partner.
type PairReading = Option<(usize, Option<Relation>)>;

/// Each observed object's partner, if any.
type Partners = Vec<Option<usize>>;

/// The relation two objects both started in, if they started alike.
fn started_alike(a: &SceneObject, b: &SceneObject) -> Option<Relation> {
    a.initial.filter(|_| a.initial == b.initial)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::Features;
    use Relation::*;

    fn object(color: &str, texture: &str, relation: Relation) -> SceneObject {
        SceneObject { features: Features::new([("color", color), ("texture", texture)]), relation, initial: None }
    }

    fn started(relation: Relation, initial: Relation, color: &str, texture: &str) -> SceneObject {
        SceneObject { initial: Some(initial), ..object(color, texture, relation) }
    }

    fn pooled() -> PairEncoder {
        PairEncoder::with_attributes(
            vec!["color".into(), "texture".into()],
            InputConfig { kind: InputKind::Pooled, cap: DEFAULT_CAP },
        )
        .expect("valid")
    }

    fn ones(input: &DVector<f64>) -> Vec<usize> {
        input.iter().enumerate().filter(|(_, v)| **v > 0.5).map(|(i, _)| i).collect()
    }

    #[test]
    fn links_are_counted_kept_missing_or_extra_under_the_assignment() {
        let encoder = PairEncoder::default().with_links(vec!["in".into(), "on".into()]).expect("valid");
        assert_eq!(encoder.width(), PairEncoder::default().width() + 2 * 6 * DEFAULT_CAP);
        let cup = object("RED", "CERAMIC", Next);
        let cupboard = object("BROWN", "WOOD", Next);
        let shelf = object("WHITE", "METAL", Next);
        let scene = |links: &[(&str, usize, usize, bool)]| {
            let links = links.iter().map(|(p, a, b, i)| ((*p).to_owned(), *a, *b, *i)).collect();
            Scene::with_links(vec![cup.clone(), cupboard.clone(), shelf.clone()], links)
        };
        let counts = |observed: &Scene, internal: &Scene| {
            let c = encoder.counts(observed, internal);
            let base = 27 * encoder.agreements() + 18;
            c[base..].to_vec()
        };
        let inside = scene(&[("in", 0, 1, false)]);
        let upon = scene(&[("on", 0, 2, false)]);
        // Per relation (in, then on): kept, missing, extra, each moved since the start or not.
        assert_eq!(counts(&inside, &inside), vec![1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]);
        assert_eq!(counts(&inside, &upon), vec![0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 1, 0]);
        assert_eq!(counts(&upon, &scene(&[])), vec![0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0]);
        let still = scene(&[("on", 0, 2, true)]);
        assert_eq!(counts(&still, &still), vec![0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0]);
        // Without links compared, the same scenes encode as before links existed.
        assert_eq!(PairEncoder::default().encode(&inside, &upon), PairEncoder::default().encode(&inside, &inside));
        assert_ne!(encoder.encode(&inside, &upon), encoder.encode(&inside, &inside));
        let pooled = pooled().with_links(vec!["in".into()]);
        assert_eq!(pooled, Err(EncodingError::LinksNeedAssigned));
        let stored = serde_json::to_string(&encoder).expect("serialises");
        assert_eq!(serde_json::from_str::<PairEncoder>(&stored).expect("loads"), encoder);
        assert!(!serde_json::to_string(&PairEncoder::default()).expect("serialises").contains("links"));
    }

    #[test]
    fn a_plate_moved_and_a_plate_left_are_told_apart_by_where_their_links_started() {
        // The plate started on the counter on both sides. Demonstrated on the shelf, internal
        // still on the counter; or demonstrated still on the counter, internal on the shelf:
        // the shelf and the counter swap relations, and only whether each link held at the
        // start tells the far-from-done pair from the one the imitator has moved ahead in.
        let encoder = PairEncoder::default().with_links(vec!["on".into()]).expect("valid");
        let plate = started(Next, Away, "WHITE", "PORCELAIN");
        let (counter_near, counter_far) = (started(Next, Away, "GREY", "STONE"), started(Away, Away, "GREY", "STONE"));
        let (shelf_near, shelf_far) = (started(Next, Away, "WHITE", "METAL"), started(Away, Away, "WHITE", "METAL"));
        let on_shelf = |moved: bool| {
            Scene::with_links(
                vec![plate.clone(), counter_far.clone(), shelf_near.clone()],
                vec![("on".into(), 0, 2, !moved)],
            )
        };
        let on_counter = Scene::with_links(
            vec![plate.clone(), counter_near.clone(), shelf_far.clone()],
            vec![("on".into(), 0, 1, true)],
        );
        assert_ne!(encoder.encode(&on_shelf(true), &on_counter), encoder.encode(&on_counter, &on_shelf(true)));
    }

    #[test]
    fn the_report_vocabulary_gives_99_assigned_bins_or_96_pooled_ones_of_3() {
        let encoder = PairEncoder::new(&FeatureVocabulary::report()).expect("valid");
        assert_eq!(encoder, PairEncoder::default());
        assert_eq!((encoder.kind(), encoder.n_bins(), encoder.width()), (InputKind::Assigned, 99, 297));
        assert_eq!((pooled().n_bins(), pooled().width()), (96, 288));
    }

    #[test]
    fn assigned_bins_are_at_the_documented_indices() {
        let encoder = PairEncoder::default();
        // color is bit 0, texture bit 1; P = 3; starts: not alike, alike in NEXT, AWAY, HELD.
        assert_eq!(encoder.unsettled_bin(Next, Away, 1, None), 0);
        assert_eq!(encoder.unsettled_bin(Next, Away, 1, Some(Away)), 2);
        assert_eq!(encoder.unsettled_bin(Held, Away, 3, Some(Held)), 71);
        assert_eq!(encoder.settled_bin(Next, 1), 72);
        assert_eq!(encoder.settled_bin(Held, 3), 80);
        assert_eq!(encoder.left_over_bin(0, Next), 81);
        assert_eq!(encoder.left_over_bin(1, Held), 86);
        assert_eq!(encoder.twins_bin(0, Next, Next), 87);
        assert_eq!(encoder.twins_bin(1, Held, Held), 98);

        // The demonstrator holds the green trash next to the bin; the imitator holds a green
        // object of another texture away from the bin, and a red object is left over.
        let observed = Scene::new(vec![started(Held, Away, "GREEN", "PAPER"), started(Next, Away, "BLACK", "PLASTIC")]);
        let internal = Scene::new(vec![
            started(Held, Away, "GREEN", "COTTON"),
            started(Away, Away, "BLACK", "PLASTIC"),
            started(Away, Away, "RED", "WOOD"),
        ]);
        let counts = encoder.counts(&observed, &internal);
        let mut expected = vec![0; 99];
        // The held pair is settled and started alike: it says nothing.
        expected[encoder.unsettled_bin(Next, Away, 3, Some(Away))] = 1; // the bin, not reached yet
        expected[encoder.left_over_bin(1, Away)] = 1; // the red object
        assert_eq!(counts, expected);
        let input = encoder.encode(&observed, &internal);
        assert_eq!(ones(&input), [encoder.unsettled_bin(Next, Away, 3, Some(Away)) * 3, 85 * 3]);
    }

    #[test]
    fn a_world_without_an_object_that_stays_where_it_started_reads_the_same() {
        let encoder = PairEncoder::default();
        let observed = Scene::new(vec![started(Held, Away, "GREEN", "PAPER"), started(Next, Away, "BLACK", "PLASTIC")]);
        let internal = Scene::new(vec![started(Held, Away, "GREEN", "METAL"), started(Away, Away, "BLACK", "PLASTIC")]);
        let obstacle = started(Away, Away, "RED", "WOOD");
        let mut observed_with = observed.objects().to_vec();
        observed_with.push(obstacle.clone());
        let mut internal_with = internal.objects().to_vec();
        internal_with.push(obstacle);
        assert_eq!(
            encoder.encode(&observed, &internal),
            encoder.encode(&Scene::new(observed_with), &Scene::new(internal_with))
        );
    }

    #[test]
    fn the_relation_a_pair_started_in_tells_simple_14s_pairs_apart() {
        // The distractor started next to the agent, the corner away; in one pair the
        // distractor went away and the corner came next, in the other the reverse.
        let encoder = PairEncoder::default();
        let distractor = |now| started(now, Next, "GREEN", "PLASTIC");
        let corner = |now| started(now, Away, "BROWN", "WOOD");
        let toy = |now| started(now, Next, "BLUE", "PLASTIC");
        let first = Scene::new(vec![toy(Next), distractor(Next), corner(Away)]);
        let carried = Scene::new(vec![toy(Held), distractor(Away), corner(Next)]);
        let last = Scene::new(vec![toy(Next), distractor(Away), corner(Next)]);
        let grabbed = Scene::new(vec![toy(Held), distractor(Next), corner(Away)]);
        assert_ne!(encoder.encode(&first, &carried), encoder.encode(&last, &grabbed));
    }

    #[test]
    fn an_object_that_stands_among_its_side_as_the_demonstrated_one_does_is_its_partner() {
        // decided-trash-distractor: the green velvet can agrees with the demonstrated trash on
        // colour, the red paper decoy on texture, so by agreement alone the two tie; the
        // decoy shares its colour with the red obstacle, the demonstrated trash shares
        // nothing with its side, nor does the can. Walking to the decoy leaves the trash
        // unreached (an unsettled pair).
        let encoder = PairEncoder::default();
        let observed = Scene::new(vec![
            started(Next, Away, "GREEN", "PAPER"),
            started(Away, Away, "RED", "WOOD"),
            started(Away, Away, "BLACK", "PLASTIC"),
        ]);
        let world = |decoy, can| {
            Scene::new(vec![
                started(decoy, Away, "RED", "PAPER"),
                started(can, Away, "GREEN", "VELVET"),
                started(Away, Away, "RED", "WOOD"),
                started(Away, Away, "BLACK", "PLASTIC"),
            ])
        };
        let at_decoy = encoder.readings(&observed, &world(Next, Away));
        let at_can = encoder.readings(&observed, &world(Away, Next));
        assert_eq!(at_decoy.len(), 1, "one reading: the ranks choose the can");
        assert_eq!(
            at_can,
            vec![{
                let mut counts = vec![0; encoder.n_bins()];
                counts[encoder.left_over_bin(1, Away)] = 1;
                counts
            }]
        );
        assert_eq!(at_decoy[0][encoder.unsettled_bin(Next, Away, 0b01, Some(Away))], 1);
        assert_eq!(at_decoy[0][encoder.left_over_bin(1, Next)], 1);
    }

    #[test]
    fn an_object_the_demonstration_has_no_counterpart_for_counts_only_once_moved() {
        let encoder = PairEncoder::default();
        let trash = |now| started(now, Away, "GREEN", "PAPER");
        let obstacle = started(Away, Away, "RED", "WOOD");
        let bin = started(Away, Away, "BLACK", "PLASTIC");
        let observed = |objects: Vec<SceneObject>| Scene::new(objects).with_side_len(3);
        let world = |decoy, can: Option<Relation>| {
            let mut objects = vec![started(decoy, Away, "RED", "PAPER"), obstacle.clone(), bin.clone()];
            objects.extend(can.map(|now| started(now, Away, "GREEN", "VELVET")));
            Scene::new(objects).with_side_len(4)
        };
        let nothing = vec![0; encoder.n_bins()];
        let left_over = |relation| {
            let mut counts = nothing.clone();
            counts[encoder.left_over_bin(1, relation)] = 1;
            counts
        };
        let walked_to_trash = observed(vec![trash(Next), obstacle.clone(), bin.clone()]);
        // The decoy left where it started reads as a world without it ...
        assert_eq!(encoder.readings(&walked_to_trash, &world(Away, Some(Next))), vec![nothing.clone()]);
        // ... and counts once walked to.
        let at_decoy = encoder.readings(&walked_to_trash, &world(Next, Some(Away)));
        assert_eq!(at_decoy.len(), 1);
        assert_eq!(at_decoy[0][encoder.left_over_bin(1, Next)], 1);
        assert_eq!(at_decoy[0][encoder.unsettled_bin(Next, Away, 0b01, Some(Away))], 1);
        // The demonstrated trash disposed of: the can not yet disposed of still counts, and
        // the imitator's can disposed of, the decoy left alone, reads as done.
        let disposed = observed(vec![obstacle.clone(), bin.clone()]);
        assert_eq!(encoder.readings(&disposed, &world(Away, Some(Away))), vec![left_over(Away)]);
        assert_eq!(encoder.readings(&disposed, &world(Away, None)), vec![nothing.clone()]);
        // The decoy walked to is taken as the surplus: the can left alone still counts, and
        // disposing of it is still a step.
        let mut walked_to_decoy = left_over(Next);
        walked_to_decoy[encoder.left_over_bin(1, Away)] = 1;
        assert_eq!(encoder.readings(&disposed, &world(Next, Some(Away))), vec![walked_to_decoy]);
        assert_eq!(encoder.readings(&disposed, &world(Next, None)), vec![left_over(Next)]);
        // A crate alike in everything to the obstacle, left alone, is no twin of it.
        let with_crate =
            Scene::new(vec![trash(Next), obstacle.clone(), started(Away, Away, "RED", "WOOD"), bin.clone()])
                .with_side_len(4);
        assert_eq!(encoder.readings(&walked_to_trash, &with_crate), vec![nothing.clone()]);
        // Carried, the decoy counts too.
        let carrying_decoy = encoder.readings(&walked_to_trash, &world(Held, Some(Away)));
        assert_eq!(carrying_decoy.len(), 1);
        assert_eq!(carrying_decoy[0][encoder.left_over_bin(1, Held)], 1);
        // The demonstration's own surplus left where it started reads as a world without it.
        let demonstrated_decoy =
            Scene::new(vec![trash(Next), started(Away, Away, "RED", "PAPER"), obstacle.clone(), bin.clone()])
                .with_side_len(4);
        let without = Scene::new(vec![trash(Next), obstacle.clone(), bin.clone()]).with_side_len(3);
        assert_eq!(encoder.readings(&demonstrated_decoy, &without), vec![nothing.clone()]);
        // Without the sides' counts, every object left over counts, as before.
        let unknown = Scene::new(vec![trash(Next), obstacle.clone(), bin.clone()]);
        assert_eq!(
            encoder.readings(&unknown, &Scene::new(world(Away, Some(Next)).objects().to_vec())),
            vec![left_over(Away)]
        );
    }

    #[test]
    fn the_green_object_held_reads_unlike_the_red_one_held() {
        for encoder in [PairEncoder::default(), pooled()] {
            let observed = Scene::new(vec![object("GREEN", "PAPER", Held), object("RED", "PAPER", Away)]);
            let holding_green = Scene::new(vec![object("GREEN", "METAL", Held), object("RED", "PAPER", Away)]);
            let holding_red = Scene::new(vec![object("GREEN", "METAL", Away), object("RED", "PAPER", Held)]);
            assert_ne!(encoder.encode(&observed, &holding_green), encoder.encode(&observed, &holding_red));
        }
    }

    #[test]
    fn values_are_compared_not_recognised() {
        // A texture of the vocabulary and one nobody declared encode alike.
        for encoder in [PairEncoder::default(), pooled()] {
            let observed = Scene::new(vec![object("GREEN", "PAPER", Next), object("BLACK", "PLASTIC", Away)]);
            let metal = Scene::new(vec![object("GREEN", "METAL", Next), object("BLACK", "PLASTIC", Away)]);
            let unheard_of = Scene::new(vec![object("GREEN", "VELVET", Next), object("BLACK", "PLASTIC", Away)]);
            assert_eq!(encoder.encode(&observed, &metal), encoder.encode(&observed, &unheard_of));
        }
    }

    /// A random scene: 1 to 4 objects, values drawn from three of each attribute.
    fn random_scene(rng: &mut impl rand::Rng) -> Scene {
        use rand::RngExt;
        let relations = [Next, Away, Held];
        let objects = (0..rng.random_range(1..=4))
            .map(|_| {
                let color = ["C0", "C1", "C2"][rng.random_range(0..3)];
                let texture = ["T0", "T1", "T2"][rng.random_range(0..3)];
                let initial = rng.random_bool(0.7).then(|| relations[rng.random_range(0..3)]);
                SceneObject { initial, ..object(color, texture, relations[rng.random_range(0..3)]) }
            })
            .collect();
        Scene::new(objects)
    }

    /// The scene with every value spelt anew: `spell` maps each old value to its new one.
    fn respelt(scene: &Scene, spell: &BTreeMap<String, String>) -> Scene {
        Scene::new(
            scene
                .objects()
                .iter()
                .map(|o| {
                    let value = |a: &str| spell[o.features.get(a).expect("set")].clone();
                    SceneObject {
                        features: Features::new([("color", value("color")), ("texture", value("texture"))]),
                        ..o.clone()
                    }
                })
                .collect(),
        )
    }

    #[test]
    fn the_input_does_not_depend_on_how_values_are_spelt() {
        use rand::{SeedableRng, seq::SliceRandom};
        // Scenes sort their objects by value, so an assignment tie settled by sort order
        // would follow the spelling: the trash agreeing on colour and the decoy on texture
        // would read one way as RED, another as ZRED.
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let encoder = PairEncoder::default();
        for _ in 0..2_000 {
            let (observed, internal) = (random_scene(&mut rng), random_scene(&mut rng));
            let mut spellings: Vec<String> = (0..6).map(|v| format!("V{v}")).collect();
            spellings.shuffle(&mut rng);
            let spell: BTreeMap<String, String> =
                ["C0", "C1", "C2", "T0", "T1", "T2"].iter().map(|v| v.to_string()).zip(spellings).collect();
            assert_eq!(
                encoder.readings(&observed, &internal),
                encoder.readings(&respelt(&observed, &spell), &respelt(&internal, &spell)),
                "{observed:?} against {internal:?}, spelt {spell:?}"
            );
        }
    }

    #[test]
    fn a_tie_between_look_alikes_is_read_both_ways() {
        // The demonstrator holds the green paper trash; the imitator's trash is green metal,
        // and a red paper decoy stands beside it: each agrees on one attribute.
        let encoder = PairEncoder::default();
        let observed = Scene::new(vec![object("GREEN", "PAPER", Held)]);
        let holding_decoy = Scene::new(vec![object("GREEN", "METAL", Next), object("RED", "PAPER", Held)]);
        let readings = encoder.readings(&observed, &holding_decoy);
        assert_eq!(readings.len(), 2);
        let (colour, texture) = (0b01, 0b10);
        let decoy = readings
            .iter()
            .find(|c| c[encoder.settled_bin(Held, texture)] == 1)
            .expect("the decoy, held like the trash");
        assert_eq!(decoy[encoder.left_over_bin(1, Next)], 1);
        let trash = readings
            .iter()
            .find(|c| c[encoder.unsettled_bin(Held, Next, colour, None)] == 1)
            .expect("the trash, not held");
        assert_eq!(trash[encoder.left_over_bin(1, Held)], 1);
        // Two pieces of trash alike in everything are one reading: the held one stands for the held one.
        let two = Scene::new(vec![object("GREEN", "METAL", Next), object("GREEN", "METAL", Held)]);
        assert_eq!(encoder.readings(&observed, &two).len(), 1);
    }

    #[test]
    fn pooled_bins_are_at_the_documented_indices() {
        let encoder = pooled();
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
        let mut expected = vec![0; 96];
        expected[encoder.across_bin(Held, Held, 1, false)] = 1; // the two green objects
        expected[encoder.unpartnered_bin(0, Next)] = 1; // the bin, which nothing resembles
        expected[encoder.unpartnered_bin(1, Away)] = 1; // the red object
        assert_eq!(encoder.counts(&observed, &internal), expected);
    }

    #[test]
    fn twins_on_one_side_are_counted_within_it() {
        let futon_on_sofa = Scene::new(vec![
            object("WHITE", "LEATHER", Next),
            object("WHITE", "LEATHER", Next),
            object("BLACK", "LEATHER", Away),
        ]);
        let encoder = PairEncoder::default();
        let counts = encoder.counts(&futon_on_sofa, &futon_on_sofa);
        assert_eq!((counts[encoder.twins_bin(0, Next, Next)], counts[encoder.twins_bin(1, Next, Next)]), (1, 1));
        let encoder = pooled();
        let counts = encoder.counts(&futon_on_sofa, &futon_on_sofa);
        assert_eq!(counts[encoder.within_bin(0, Next, Next, 3)], 1);
        assert_eq!(counts[encoder.within_bin(0, Next, Away, 2)], 2);
    }

    #[test]
    fn any_number_of_objects_fits_and_counts_saturate_at_the_cap() {
        let encoder = pooled();
        let many: Vec<SceneObject> = (0..8).map(|_| object("GREEN", "PAPER", Away)).collect();
        let scene = Scene::new(many);
        let input = encoder.encode(&scene, &scene);
        assert_eq!(input.len(), 288);
        let bin = encoder.across_bin(Away, Away, 3, false);
        assert_eq!(encoder.counts(&scene, &scene)[bin], 64);
        assert_eq!(&ones(&input)[..3], &[bin * 3, bin * 3 + 1, bin * 3 + 2]);
        let assigned = PairEncoder::default();
        let left: Vec<SceneObject> = (0..8).map(|i| object(&format!("C{i}"), "PAPER", Away)).collect();
        let counts = assigned.counts(&Scene::new(vec![]), &Scene::new(left));
        assert_eq!(counts[assigned.left_over_bin(1, Away)], 8);
        let empty = Scene::new(vec![]);
        assert!(ones(&assigned.encode(&empty, &empty)).is_empty());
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
        assert_eq!(PairEncoder::new(&values_optional).expect("valid").width(), 3 * (27 * 3 + 18));
    }

    #[test]
    fn encoder_round_trips_through_json() {
        let input = InputConfig { kind: InputKind::Pooled, cap: 2 };
        let encoder = PairEncoder::with_attributes(vec!["texture".into(), "color".into()], input).expect("valid");
        let json = serde_json::to_string(&encoder).expect("serialise");
        assert_eq!(json, r#"{"attributes":["texture","color"],"kind":"pooled","cap":2}"#);
        assert_eq!(serde_json::from_str::<PairEncoder>(&json).expect("parse"), encoder);
        assert!(serde_json::from_str::<PairEncoder>(r#"{"attributes":[],"kind":"assigned","cap":2}"#).is_err());
        assert!(serde_json::from_str::<PairEncoder>(r#"{"attributes":["color"],"kind":"factored","cap":2}"#).is_err());
    }
}
