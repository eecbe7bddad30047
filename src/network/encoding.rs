//! The state-pair encoding: how an (observed state, internal state) pair becomes the input
//! vector of a distance network.
//!
//! The network sees what a distance function may see (§5.1.1): each object's relation to the
//! agent and its features, on both sides of the pair. Objects are tied across the two sides
//! by name only; nothing in the encoding names an object's role in a task.
//!
//! # Layout (encoding version [`ENCODING_VERSION`])
//!
//! * **Object slots.** The union of the object names present in the observed and in the
//!   internal observation, sorted by name, gives one slot per name. Slots are filled in that
//!   order and the remaining slots up to [`PairEncoder::max_objects`] stay all zeros.
//! * **Per slot**: the *observed* side's block, then the *internal* side's block, each
//!   [`PairEncoder::object_width`] wide:
//!   * relation one-hot `[NEXT, AWAY, HELD, ABSENT]`, where ABSENT means the object is present
//!     on the other side only (it has been disposed of on this side);
//!   * then, per vocabulary attribute in declared order, a one-hot over the attribute's
//!     declared values followed by its `other` bucket, which takes every undeclared value.
//!
//!   An ABSENT side carries no features (its feature blocks are zeros): the features of the
//!   object on the other side belong to that side's world, and copying them over would hide
//!   the very differences the distance has to learn. An object without an attribute at all
//!   also has zeros in that attribute's block, which keeps "no value" apart from "a value
//!   nobody declared". Attributes outside the vocabulary are ignored.
//! * **Index formula**, with `B = object_width() = 4 + Σ_a (values_a + 1)`: slot `s` starts at
//!   `2·B·s`; its observed block at `2·B·s`, its internal block at `2·B·s + B`; the whole
//!   vector is `2·B·max_objects` wide.
//!
//! With the report's vocabulary ([`FeatureVocabulary::report`]) `B = 4 + 8 + 11 = 23`:
//!
//! | offset in a side block | meaning |
//! | --- | --- |
//! | 0, 1, 2, 3 | NEXT, AWAY, HELD, ABSENT |
//! | 4 … 10 | color RED, BLUE, GREEN, YELLOW, BLACK, BROWN, WHITE |
//! | 11 | color other |
//! | 12 … 21 | texture METAL, GLASS, STONE, PAPER, PLASTIC, WOOD, COTTON, LEATHER, DENIM, TROPIC |
//! | 22 | texture other |
//!
//! and with three slots the input is 138 wide: slot 0 observed 0–22, slot 0 internal 23–45,
//! slot 1 observed 46–68, slot 1 internal 69–91, slot 2 observed 92–114, slot 2 internal
//! 115–137. For example, index 23 + 6 = 29 is "the first object (by name) is GREEN in the
//! internal state".
//!
//! # More objects than slots
//!
//! [`PairEncoder::encode`] refuses a pair with more names than slots
//! ([`EncodingError::TooManyObjects`]). [`PairEncoder::encode_truncating`] instead keeps the
//! first `max_objects` names in name order and drops the rest; the distance network uses it so
//! that A* never fails on an unexpectedly large world, and it logs a warning when it drops
//! objects.
//!
//! # Comparison blocks
//!
//! An encoder whose [`Layout`] has `comparisons` appends to every slot, after the
//! internal block, `1 + attributes` entries: 1 when the object is present on both sides with
//! the same relation, then per attribute 1 when both sides have the same value. Slot width is
//! then `2·B + 1 + attributes` (49 with the report's vocabulary, 147 for three slots). Saved
//! encoders without the flag have the layout above, unchanged.
//!
//! # Summary block
//!
//! An encoder whose [`Layout`] has `summary` appends one block after the last slot that
//! does not depend on which slot an object fills:
//!
//! * for each pair (observed relation, internal relation) of `[NEXT, AWAY, HELD, ABSENT]`,
//!   observed first, `max_objects` entries counting the objects with that pair as a
//!   thermometer (the first `c` entries are 1 for `c` objects): 16 · `max_objects` entries;
//! * then per attribute, `max_objects` entries counting, as a thermometer, the objects
//!   present on both sides whose value of that attribute differs (or is missing on one
//!   side only).
//!
//! With the report's vocabulary and three slots it is 16 · 3 + 2 · 3 = 54 wide. Every entry
//! stays 0 or 1, so a pair is still identified by the indices that are 1.
//!
//! Two options narrow the summary ([`Layout`]):
//!
//! * without `summary_matched`, the pairs with the same relation on both sides (NEXT/NEXT,
//!   AWAY/AWAY, HELD/HELD; ABSENT/ABSENT cannot occur) are left out and the 12 others keep
//!   their order. An object in the same relation on both sides is matched: counting it only
//!   says how many such objects the world has, so a world that has disposed of one (two
//!   pieces of trash, the first one gone) looked like nothing seen in training;
//! * without `summary_differences`, the attribute blocks are left out and the summary sees
//!   no feature (nor does the input, without per-slot blocks). A difference count cannot say *which* object differs: a sofa of another
//!   texture in the room read like the trash of another texture in hand.
//!
//! Both off, with three slots, the block is 12 · 3 = 36 wide.
//!
//! Any change to this layout must bump [`ENCODING_VERSION`]: saved networks record the version
//! they were trained with and refuse to load under another. An option added to the layout
//! (comparisons, the summary and its options) keeps the version: a file records its options,
//! and files without one load as they were written. A binary older than an option ignores
//! it in a file, and the network's input width then refuses the file.

use std::cmp::Ordering;
use std::collections::BTreeSet;

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use crate::world::{Observation, ObservedObject, Relation};

/// The version of the layout described in this module, stored in every saved network.
pub const ENCODING_VERSION: u32 = 1;

/// Width of the relation one-hot `[NEXT, AWAY, HELD, ABSENT]` at the start of a side block.
pub const RELATION_WIDTH: usize = 4;

/// Offset of the ABSENT flag inside a side block.
pub const ABSENT_OFFSET: usize = 3;

/// Offset of a relation's flag inside a side block.
pub fn relation_offset(relation: Relation) -> usize {
    match relation {
        Relation::Next => 0,
        Relation::Away => 1,
        Relation::Held => 2,
    }
}

/// A side's relation as an index into `[NEXT, AWAY, HELD, ABSENT]`.
fn side_relation(object: Option<&ObservedObject>) -> usize {
    object.map_or(ABSENT_OFFSET, |o| relation_offset(o.relation))
}

/// Why a vocabulary, an encoder or a state pair was refused.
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
    /// Comparison blocks follow slot blocks: without the one there is no place for the other.
    #[error("comparison blocks need the per-slot blocks")]
    ComparisonsWithoutSlots,
    /// Without per-slot blocks and without the summary the input would be empty.
    #[error("an encoder without per-slot blocks needs the summary block")]
    Empty,
    /// The encoder has no object slot.
    #[error("an encoder needs at least one object slot")]
    NoSlots,
    /// A state pair has more distinct object names than the encoder has slots.
    #[error("the state pair has {objects} objects but the encoder has {max_objects} slots")]
    TooManyObjects {
        /// Distinct object names in the pair.
        objects: usize,
        /// Slots of the encoder.
        max_objects: usize,
    },
}

/// One attribute of a feature vocabulary and its declared values, in order.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FeatureAttribute {
    /// The attribute name, e.g. `color`.
    pub name: String,
    /// The declared values, e.g. `RED`, `BLUE`; anything else falls into `other`.
    pub values: Vec<String>,
}

impl FeatureAttribute {
    /// An attribute from its name and values.
    pub fn new<V: Into<String>>(name: impl Into<String>, values: impl IntoIterator<Item = V>) -> Self {
        Self { name: name.into(), values: values.into_iter().map(Into::into).collect() }
    }

    /// Width of this attribute's one-hot block: its values plus the `other` bucket.
    pub fn width(&self) -> usize {
        self.values.len() + 1
    }

    /// Offset inside the attribute's block for a value; undeclared values get `other`.
    pub fn value_offset(&self, value: &str) -> usize {
        self.values.iter().position(|v| v == value).unwrap_or(self.values.len())
    }
}

/// The features a learner declares: ordered attributes, each with ordered values.
///
/// Declaration order fixes the encoding layout, so two learners with the same vocabulary get
/// the same input indices.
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

    /// The report's vocabulary (§5.1): seven colours and ten textures.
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

    /// Width of all feature blocks of one side of one slot.
    pub fn width(&self) -> usize {
        self.attributes.iter().map(FeatureAttribute::width).sum()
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

/// Which blocks an encoder's input has; see the module documentation.
///
/// The default is the original layout: the per-slot blocks alone. A saved encoder stores
/// only the options that differ from it, and a file written before an option existed loads
/// with the layout it was trained on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default)]
pub struct Layout {
    /// A comparison block after each slot (needs `per_slot`).
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub comparisons: bool,
    /// The summary block after the slots.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub summary: bool,
    /// The per-slot blocks: each object's relation and features, on each side.
    #[serde(skip_serializing_if = "is_yes")]
    pub per_slot: bool,
    /// Whether the summary also counts the objects in the same relation on both sides.
    /// Without the summary it means nothing and is stored as `true`.
    #[serde(skip_serializing_if = "is_yes")]
    pub summary_matched: bool,
    /// Whether the summary ends with the attribute difference counts. Without the summary
    /// it means nothing and is stored as `true`.
    #[serde(skip_serializing_if = "is_yes")]
    pub summary_differences: bool,
}

impl Default for Layout {
    fn default() -> Self {
        Self { per_slot: true, comparisons: false, summary: false, summary_matched: true, summary_differences: true }
    }
}

/// Encodes state pairs into network inputs; see the module documentation for the layout.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(try_from = "PairEncoderFile")]
pub struct PairEncoder {
    vocabulary: FeatureVocabulary,
    max_objects: usize,
    #[serde(flatten)]
    layout: Layout,
}

fn is_yes(value: &bool) -> bool {
    *value
}

/// The stored form of a [`PairEncoder`], validated on load.
#[derive(Deserialize)]
struct PairEncoderFile {
    vocabulary: FeatureVocabulary,
    max_objects: usize,
    #[serde(flatten)]
    layout: Layout,
}

impl TryFrom<PairEncoderFile> for PairEncoder {
    type Error = EncodingError;

    fn try_from(file: PairEncoderFile) -> Result<Self, Self::Error> {
        Self::with_layout(file.vocabulary, file.max_objects, file.layout)
    }
}

impl Default for PairEncoder {
    /// The report's vocabulary, three object slots and the default [`Layout`].
    fn default() -> Self {
        Self { vocabulary: FeatureVocabulary::report(), max_objects: 3, layout: Layout::default() }
    }
}

/// One object slot of a state pair: the object on each side, if present there.
struct Slot<'a> {
    observed: Option<&'a ObservedObject>,
    internal: Option<&'a ObservedObject>,
}

impl PairEncoder {
    /// An encoder with this vocabulary and number of object slots (at least one), in the
    /// default [`Layout`].
    pub fn new(vocabulary: FeatureVocabulary, max_objects: usize) -> Result<Self, EncodingError> {
        Self::with_layout(vocabulary, max_objects, Layout::default())
    }

    /// An encoder with this vocabulary, number of object slots and layout, checked as a
    /// whole: at least one slot, some block to encode into, comparisons only with slots.
    pub fn with_layout(
        vocabulary: FeatureVocabulary,
        max_objects: usize,
        layout: Layout,
    ) -> Result<Self, EncodingError> {
        if max_objects == 0 {
            return Err(EncodingError::NoSlots);
        }
        if !layout.per_slot && !layout.summary {
            return Err(EncodingError::Empty);
        }
        if !layout.per_slot && layout.comparisons {
            return Err(EncodingError::ComparisonsWithoutSlots);
        }
        let layout = Layout {
            summary_matched: layout.summary_matched || !layout.summary,
            summary_differences: layout.summary_differences || !layout.summary,
            ..layout
        };
        Ok(Self { vocabulary, max_objects, layout })
    }

    /// The blocks this encoder's input has.
    pub fn layout(&self) -> Layout {
        self.layout
    }

    /// Whether each slot ends with a comparison block: whether the object's relation, and
    /// each attribute's value, are the same on both sides.
    ///
    /// The one-hot blocks alone leave a network nothing to go on for a feature value it never
    /// saw in training; "same relation" and "same colour" are relations between the two
    /// sides that do not depend on the values, so what is learned about them carries over.
    pub fn comparisons(&self) -> bool {
        self.layout.comparisons
    }

    /// Whether the input has a block per object slot.
    pub fn per_slot(&self) -> bool {
        self.layout.per_slot
    }

    /// Whether the input ends with the summary block: how many objects have each pair of
    /// relations, and how many differ in each attribute.
    ///
    /// Slots are filled in name order, so the same object plays a different slot in another
    /// world (the toy is the second object in its world, the futon the first in its), and
    /// what a network learns about "held here, dropped there" in one slot does not carry over
    /// to another. The summary counts the same thing whatever the slot.
    pub fn summary(&self) -> bool {
        self.layout.summary
    }

    /// The relation pairs the summary counts, in order: observed relation first, the pairs
    /// with the same relation on both sides left out without `summary_matched`.
    fn summary_pairs(&self) -> usize {
        if self.layout.summary_matched {
            RELATION_WIDTH * RELATION_WIDTH
        } else {
            RELATION_WIDTH * (RELATION_WIDTH - 1)
        }
    }

    /// The summary block index of a relation pair, `None` for a pair it does not count.
    fn summary_pair_index(&self, observed: usize, internal: usize) -> Option<usize> {
        let index = observed * RELATION_WIDTH + internal;
        match (self.layout.summary_matched, observed.cmp(&internal)) {
            (true, _) => Some(index),
            (false, Ordering::Equal) => None,
            // The same-relation pairs before this one in the 4 × 4 order: one per earlier row,
            // and this row's own when it comes first.
            (false, Ordering::Less) => Some(index - observed - 1),
            (false, Ordering::Greater) => Some(index - observed),
        }
    }

    /// Width of the summary block: (relation pairs + attributes) · `max_objects`, or 0
    /// without it; see the module documentation.
    pub fn summary_width(&self) -> usize {
        if !self.layout.summary {
            return 0;
        }
        let differences = if self.layout.summary_differences { self.vocabulary.attributes().len() } else { 0 };
        (self.summary_pairs() + differences) * self.max_objects
    }

    /// Width of a slot's comparison block: 1 + attributes, or 0 without comparisons.
    pub fn comparison_width(&self) -> usize {
        if self.layout.comparisons { 1 + self.vocabulary.attributes().len() } else { 0 }
    }

    /// The feature vocabulary.
    pub fn vocabulary(&self) -> &FeatureVocabulary {
        &self.vocabulary
    }

    /// The number of object slots.
    pub fn max_objects(&self) -> usize {
        self.max_objects
    }

    /// Width of one side of one slot: relation one-hot plus feature blocks (`B`).
    pub fn object_width(&self) -> usize {
        RELATION_WIDTH + self.vocabulary.width()
    }

    /// Width of one slot: observed block then internal block.
    pub fn slot_width(&self) -> usize {
        if self.layout.per_slot { 2 * self.object_width() + self.comparison_width() } else { 0 }
    }

    /// Width of the whole input vector.
    pub fn width(&self) -> usize {
        self.max_objects * self.slot_width() + self.summary_width()
    }

    /// Index of the first entry of a slot's observed block.
    pub fn observed_offset(&self, slot: usize) -> usize {
        slot * self.slot_width()
    }

    /// Index of the first entry of a slot's internal block.
    pub fn internal_offset(&self, slot: usize) -> usize {
        slot * self.slot_width() + self.object_width()
    }

    /// Offset inside a side block of an attribute's one-hot block, if the attribute is declared.
    pub fn attribute_offset(&self, attribute: &str) -> Option<usize> {
        let mut offset = RELATION_WIDTH;
        for declared in self.vocabulary.attributes() {
            if declared.name == attribute {
                return Some(offset);
            }
            offset += declared.width();
        }
        None
    }

    /// Encodes one state pair; refuses a pair with more objects than slots.
    pub fn encode(&self, observed: &Observation, internal: &Observation) -> Result<DVector<f64>, EncodingError> {
        let slots = self.checked_slots(observed, internal)?;
        let mut input = DVector::zeros(self.width());
        self.write_slots(&slots, |index| input[index] = 1.0);
        Ok(input)
    }

    /// Encodes one state pair, keeping the first `max_objects` names in name order.
    ///
    /// Returns the input and how many objects were dropped.
    pub fn encode_truncating(&self, observed: &Observation, internal: &Observation) -> (DVector<f64>, usize) {
        let (slots, dropped) = self.truncated_slots(observed, internal);
        let mut input = DVector::zeros(self.width());
        self.write_slots(&slots, |index| input[index] = 1.0);
        (input, dropped)
    }

    /// Encodes the pairs (observed, internal) for many internal states: one row per pair.
    pub fn encode_batch(
        &self,
        observed: &Observation,
        internals: &[&Observation],
    ) -> Result<DMatrix<f64>, EncodingError> {
        let mut inputs = DMatrix::zeros(internals.len(), self.width());
        for (row, internal) in internals.iter().enumerate() {
            let slots = self.checked_slots(observed, internal)?;
            self.write_slots(&slots, |index| inputs[(row, index)] = 1.0);
        }
        Ok(inputs)
    }

    /// Like [`PairEncoder::encode_batch`], dropping objects beyond the slots as
    /// [`PairEncoder::encode_truncating`] does; also returns the largest number dropped in a row.
    pub fn encode_batch_truncating(&self, observed: &Observation, internals: &[&Observation]) -> (DMatrix<f64>, usize) {
        let mut inputs = DMatrix::zeros(internals.len(), self.width());
        let mut most_dropped = 0;
        for (row, internal) in internals.iter().enumerate() {
            let (slots, dropped) = self.truncated_slots(observed, internal);
            most_dropped = most_dropped.max(dropped);
            self.write_slots(&slots, |index| inputs[(row, index)] = 1.0);
        }
        (inputs, most_dropped)
    }

    /// The pair's first `max_objects` slots and how many objects did not fit.
    fn truncated_slots<'a>(&self, observed: &'a Observation, internal: &'a Observation) -> (Vec<Slot<'a>>, usize) {
        let mut slots = slots(observed, internal);
        let dropped = slots.len().saturating_sub(self.max_objects);
        slots.truncate(self.max_objects);
        (slots, dropped)
    }

    /// The pair's slots, refusing a pair with more objects than slots.
    fn checked_slots<'a>(
        &self,
        observed: &'a Observation,
        internal: &'a Observation,
    ) -> Result<Vec<Slot<'a>>, EncodingError> {
        match self.truncated_slots(observed, internal) {
            (slots, 0) => Ok(slots),
            (_, dropped) => Err(EncodingError::TooManyObjects {
                objects: self.max_objects + dropped,
                max_objects: self.max_objects,
            }),
        }
    }

    /// Calls `set_one` with the index of every entry that is 1; all others stay 0.
    fn write_slots(&self, slots: &[Slot<'_>], mut set_one: impl FnMut(usize)) {
        let per_slot = if self.layout.per_slot { slots } else { &[] };
        for (slot_idx, slot) in per_slot.iter().enumerate() {
            self.write_side(self.observed_offset(slot_idx), slot.observed, &mut set_one);
            self.write_side(self.internal_offset(slot_idx), slot.internal, &mut set_one);
            if let (true, Some(o), Some(i)) = (self.layout.comparisons, slot.observed, slot.internal) {
                let offset = self.internal_offset(slot_idx) + self.object_width();
                if o.relation == i.relation {
                    set_one(offset);
                }
                for (k, attribute) in self.vocabulary.attributes().iter().enumerate() {
                    let value = o.features.get(&attribute.name);
                    if value.is_some() && value == i.features.get(&attribute.name) {
                        set_one(offset + 1 + k);
                    }
                }
            }
        }
        if self.layout.summary {
            self.write_summary(slots, &mut set_one);
        }
    }

    /// The summary block: thermometer counts of relation pairs and attribute differences.
    fn write_summary(&self, slots: &[Slot<'_>], set_one: &mut impl FnMut(usize)) {
        let start = self.max_objects * self.slot_width();
        let attributes = if self.layout.summary_differences { self.vocabulary.attributes() } else { &[] };
        // On the stack: this runs for every state pair A* asks about.
        let mut all_pairs = [0usize; RELATION_WIDTH * RELATION_WIDTH];
        let pairs = &mut all_pairs[..self.summary_pairs()];
        let mut differences = vec![0usize; attributes.len()];
        for slot in slots {
            if let Some(index) = self.summary_pair_index(side_relation(slot.observed), side_relation(slot.internal)) {
                pairs[index] += 1;
            }
            if let (Some(o), Some(i)) = (slot.observed, slot.internal) {
                for (k, attribute) in attributes.iter().enumerate() {
                    if o.features.get(&attribute.name) != i.features.get(&attribute.name) {
                        differences[k] += 1;
                    }
                }
            }
        }
        for (block, count) in pairs.iter().chain(&differences).enumerate() {
            for entry in 0..(*count).min(self.max_objects) {
                set_one(start + block * self.max_objects + entry);
            }
        }
    }

    fn write_side(&self, offset: usize, object: Option<&ObservedObject>, set_one: &mut impl FnMut(usize)) {
        set_one(offset + side_relation(object));
        let Some(object) = object else { return };
        let mut attribute_offset = offset + RELATION_WIDTH;
        for attribute in self.vocabulary.attributes() {
            if let Some(value) = object.features.get(&attribute.name) {
                set_one(attribute_offset + attribute.value_offset(value));
            }
            attribute_offset += attribute.width();
        }
    }
}

/// The union of object names on both sides, sorted by name, with each side's object.
fn slots<'a>(observed: &'a Observation, internal: &'a Observation) -> Vec<Slot<'a>> {
    // Both observations keep their objects sorted by name, so one merge walk gives the union.
    let (observed, internal) = (observed.objects(), internal.objects());
    let mut slots = Vec::with_capacity(observed.len().max(internal.len()));
    let (mut observed_idx, mut internal_idx) = (0, 0);
    loop {
        let slot = match (observed.get(observed_idx), internal.get(internal_idx)) {
            (None, None) => break,
            (Some(o), None) => Slot { observed: Some(o), internal: None },
            (None, Some(i)) => Slot { observed: None, internal: Some(i) },
            (Some(o), Some(i)) => match o.name.cmp(&i.name) {
                Ordering::Less => Slot { observed: Some(o), internal: None },
                Ordering::Greater => Slot { observed: None, internal: Some(i) },
                Ordering::Equal => Slot { observed: Some(o), internal: Some(i) },
            },
        };
        if slot.observed.is_some() {
            observed_idx += 1;
        }
        if slot.internal.is_some() {
            internal_idx += 1;
        }
        slots.push(slot);
    }
    slots
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::Features;

    fn object(name: &str, color: &str, texture: &str, relation: Relation) -> ObservedObject {
        ObservedObject {
            name: name.to_owned(),
            features: Features::new([("color", color), ("texture", texture)]),
            relation,
        }
    }

    /// The report's vocabulary and three slots in `layout`.
    fn encoder_with(layout: Layout) -> PairEncoder {
        PairEncoder::with_layout(FeatureVocabulary::report(), 3, layout).expect("a valid layout")
    }

    /// The indices set to 1, after checking that every entry is exactly 0 or 1.
    fn ones(input: &DVector<f64>) -> Vec<usize> {
        assert!(input.iter().all(|v| v.to_bits() == 0f64.to_bits() || v.to_bits() == 1f64.to_bits()));
        input.iter().enumerate().filter(|(_, v)| v.to_bits() == 1f64.to_bits()).map(|(i, _)| i).collect()
    }

    #[test]
    fn default_encoder_is_138_wide() {
        let encoder = PairEncoder::default();
        assert_eq!(encoder.object_width(), 23);
        assert_eq!(encoder.slot_width(), 46);
        assert_eq!(encoder.width(), 138);
        assert_eq!(encoder.attribute_offset("color"), Some(4));
        assert_eq!(encoder.attribute_offset("texture"), Some(12));
        assert_eq!(encoder.attribute_offset("size"), None);
    }

    #[test]
    fn layout_puts_relations_and_features_at_the_documented_indices() {
        let encoder = PairEncoder::default();
        let observed = Observation::new(vec![
            object("b_trash", "GREEN", "PAPER", Relation::Held),
            object("a_bin", "BLACK", "METAL", Relation::Next),
        ]);
        let internal = Observation::new(vec![
            object("a_bin", "BLACK", "METAL", Relation::Away),
            object("b_trash", "RED", "COTTON", Relation::Next),
        ]);
        let input = encoder.encode(&observed, &internal).expect("two objects fit three slots");
        assert_eq!(
            ones(&input),
            vec![
                // slot 0 = a_bin, observed: NEXT, BLACK (4 + 4), METAL (12 + 0)
                0, 8, 12, //
                // slot 0 internal (offset 23): AWAY, BLACK, METAL
                24, 31, 35, //
                // slot 1 = b_trash, observed (offset 46): HELD, GREEN (4 + 2), PAPER (12 + 3)
                48, 52, 61, //
                // slot 1 internal (offset 69): NEXT, RED (4 + 0), COTTON (12 + 6)
                69, 73, 87,
            ]
        );
        // slot 2 is padding
        assert!(ones(&input).iter().all(|&index| index < 92));
    }

    #[test]
    fn undeclared_values_fall_into_the_other_bucket() {
        let encoder = PairEncoder::default();
        let observed = Observation::new(vec![object("x", "PURPLE", "VELVET", Relation::Away)]);
        let input = encoder.encode(&observed, &observed).expect("one object fits");
        // AWAY, color other (4 + 7), texture other (12 + 10), on both sides
        assert_eq!(ones(&input), vec![1, 11, 22, 24, 34, 45]);
    }

    #[test]
    fn missing_attributes_leave_their_block_empty_and_unknown_attributes_are_ignored() {
        let encoder = PairEncoder::default();
        let thing = ObservedObject {
            name: "x".to_owned(),
            features: Features::new([("color", "RED"), ("size", "BIG")]),
            relation: Relation::Next,
        };
        let observed = Observation::new(vec![thing]);
        let input = encoder.encode(&observed, &observed).expect("one object fits");
        assert_eq!(ones(&input), vec![0, 4, 23, 27]);
    }

    #[test]
    fn an_object_on_one_side_only_is_absent_on_the_other() {
        let encoder = PairEncoder::default();
        let observed = Observation::new(vec![object("trash", "GREEN", "PAPER", Relation::Next)]);
        let internal = Observation::new(vec![]);
        let input = encoder.encode(&observed, &internal).expect("one object fits");
        // observed NEXT GREEN PAPER; internal ABSENT with no features
        assert_eq!(ones(&input), vec![0, 6, 15, 23 + ABSENT_OFFSET]);
        let swapped = encoder.encode(&internal, &observed).expect("one object fits");
        assert_eq!(ones(&swapped), vec![ABSENT_OFFSET, 23, 29, 38]);
    }

    #[test]
    fn slots_follow_the_union_of_names_in_name_order() {
        let encoder = PairEncoder::default();
        let observed = Observation::new(vec![object("c", "RED", "WOOD", Relation::Away)]);
        let internal = Observation::new(vec![object("a", "RED", "WOOD", Relation::Away)]);
        let input = encoder.encode(&observed, &internal).expect("two objects fit");
        // slot 0 = a: observed ABSENT, internal AWAY; slot 1 = c: observed AWAY, internal ABSENT
        let set = ones(&input);
        for index in [ABSENT_OFFSET, 23 + 1, 46 + 1, 69 + ABSENT_OFFSET] {
            assert!(set.contains(&index), "{index} not set in {set:?}");
        }
    }

    #[test]
    fn comparison_blocks_mark_equal_relations_and_values() {
        use crate::world::Features;
        let encoder = encoder_with(Layout { comparisons: true, ..Layout::default() });
        assert_eq!(encoder.slot_width(), 49);
        assert_eq!(encoder.width(), 147);
        let object = |relation, texture: &str| ObservedObject {
            name: "ObjA".into(),
            features: Features::new([("color", "GREEN"), ("texture", texture)]),
            relation,
        };
        let observed = Observation::new(vec![object(Relation::Next, "PAPER")]);
        let internal = Observation::new(vec![object(Relation::Next, "COTTON")]);
        let input = encoder.encode(&observed, &internal).expect("fits");
        let block = 2 * encoder.object_width();
        assert_eq!(&input.as_slice()[block..block + 3], &[1.0, 1.0, 0.0], "same relation, same colour, other texture");
        let away = Observation::new(vec![object(Relation::Away, "PAPER")]);
        let input = encoder.encode(&observed, &away).expect("fits");
        assert_eq!(&input.as_slice()[block..block + 3], &[0.0, 1.0, 1.0]);
        let round_trip: PairEncoder =
            serde_json::from_str(&serde_json::to_string(&encoder).expect("json")).expect("parse");
        assert_eq!(round_trip, encoder);
        let plain: PairEncoder =
            serde_json::from_str(&serde_json::to_string(&PairEncoder::default()).expect("json")).expect("parse");
        assert!(!plain.comparisons());
    }

    #[test]
    fn the_summary_counts_relation_pairs_and_differences_whatever_the_slot() {
        let encoder = encoder_with(Layout { summary: true, ..Layout::default() });
        assert_eq!(encoder.summary_width(), 54);
        assert_eq!(encoder.width(), 138 + 54);
        let start = 138;
        // (observed, internal) relation pair → its thermometer block of three entries.
        let pair = |o: usize, i: usize| start + (o * 4 + i) * 3;
        let (next, held, absent) = (0, 2, 3);
        let summary = |observed: Vec<ObservedObject>, internal: Vec<ObservedObject>| {
            let input = encoder.encode(&Observation::new(observed), &Observation::new(internal)).expect("fits");
            ones(&input).into_iter().filter(|i| *i >= start).collect::<Vec<_>>()
        };
        // The demonstrator dropped the object; the imitator still holds it.
        let dropped = summary(
            vec![object("A", "GREEN", "PAPER", Relation::Next), object("B", "RED", "WOOD", Relation::Next)],
            vec![object("A", "GREEN", "PAPER", Relation::Held), object("B", "RED", "WOOD", Relation::Next)],
        );
        assert_eq!(dropped, vec![pair(next, next), pair(next, held)]);
        // The same situation with the held object in the second slot sets the same entries.
        let second_slot = summary(
            vec![object("A", "RED", "WOOD", Relation::Next), object("B", "GREEN", "PAPER", Relation::Next)],
            vec![object("A", "RED", "WOOD", Relation::Next), object("B", "GREEN", "PAPER", Relation::Held)],
        );
        assert_eq!(second_slot, dropped);
        // Two objects with the same pair fill two entries; a colour that differs on both
        // objects fills two entries of the colour block; a gone object counts as ABSENT.
        let counted = summary(
            vec![
                object("A", "GREEN", "PAPER", Relation::Next),
                object("B", "RED", "WOOD", Relation::Next),
                object("C", "RED", "WOOD", Relation::Away),
            ],
            vec![object("A", "BLUE", "PAPER", Relation::Next), object("B", "BLUE", "WOOD", Relation::Next)],
        );
        let colour = start + 16 * 3;
        assert_eq!(counted, vec![pair(next, next), pair(next, next) + 1, pair(1, absent), colour, colour + 1]);
        let round_trip: PairEncoder =
            serde_json::from_str(&serde_json::to_string(&encoder).expect("json")).expect("parse");
        assert_eq!(round_trip, encoder);
        assert!(!PairEncoder::default().summary());

        // Without the per-slot blocks the input is the summary alone, with the same entries.
        let alone = encoder_with(Layout { per_slot: false, summary: true, ..Layout::default() });
        assert_eq!(alone.width(), 54);
        let observed = Observation::new(vec![object("A", "GREEN", "PAPER", Relation::Next)]);
        let internal = Observation::new(vec![object("A", "GREEN", "PAPER", Relation::Held)]);
        let full = ones(&encoder.encode(&observed, &internal).expect("fits"));
        let only = ones(&alone.encode(&observed, &internal).expect("fits"));
        assert_eq!(only, full.iter().filter(|i| **i >= start).map(|i| i - start).collect::<Vec<_>>());
        let round_trip: PairEncoder =
            serde_json::from_str(&serde_json::to_string(&alone).expect("json")).expect("parse");
        assert_eq!(round_trip, alone);
        let report = || FeatureVocabulary::report();
        let no_blocks = Layout { per_slot: false, ..Layout::default() };
        assert_eq!(PairEncoder::with_layout(report(), 3, no_blocks), Err(EncodingError::Empty));
        let comparisons_alone = Layout { per_slot: false, comparisons: true, summary: true, ..Layout::default() };
        assert_eq!(
            PairEncoder::with_layout(report(), 3, comparisons_alone),
            Err(EncodingError::ComparisonsWithoutSlots)
        );
        let file = r#"{"vocabulary": [], "max_objects": 3, "summary": true, "per_slot": false, "comparisons": true}"#;
        assert!(serde_json::from_str::<PairEncoder>(file).is_err(), "a stored encoder is checked the same way");
    }

    #[test]
    fn without_matched_pairs_the_summary_counts_only_objects_whose_relation_changed() {
        let encoder =
            encoder_with(Layout { per_slot: false, summary: true, summary_matched: false, ..Layout::default() });
        assert_eq!(encoder.width(), 12 * 3 + 2 * 3);
        let blocks: Vec<usize> = (0..4)
            .flat_map(|o| (0..4).map(move |i| (o, i)))
            .filter_map(|(o, i)| encoder.summary_pair_index(o, i))
            .collect();
        assert_eq!(blocks, (0..12).collect::<Vec<_>>(), "the 12 mismatched pairs in the 4 × 4 order");
        // 12 mismatched pairs, observed relation first, the same-relation pairs left out:
        // NEXT→AWAY is the first, AWAY→NEXT the fourth, NEXT→HELD the second.
        let (next_away, next_held, away_next, colour) = (0, 3, 3 * 3, 12 * 3);
        let summary = |observed: Vec<ObservedObject>, internal: Vec<ObservedObject>| {
            ones(&encoder.encode(&Observation::new(observed), &Observation::new(internal)).expect("fits"))
        };
        let moved = summary(
            vec![object("A", "GREEN", "PAPER", Relation::Next), object("B", "RED", "WOOD", Relation::Away)],
            vec![object("A", "GREEN", "PAPER", Relation::Away), object("B", "RED", "WOOD", Relation::Next)],
        );
        assert_eq!(moved, vec![next_away, away_next]);
        // A third object away on both sides is matched and changes nothing: two pieces of
        // trash with the first one disposed of read like the one-piece world.
        let with_background = summary(
            vec![
                object("A", "GREEN", "PAPER", Relation::Next),
                object("B", "RED", "WOOD", Relation::Away),
                object("C", "RED", "WOOD", Relation::Away),
            ],
            vec![
                object("A", "GREEN", "PAPER", Relation::Away),
                object("B", "RED", "WOOD", Relation::Next),
                object("C", "RED", "WOOD", Relation::Away),
            ],
        );
        assert_eq!(with_background, moved);
        // A matched object still counts in the differences when its features differ.
        let held = summary(
            vec![object("A", "GREEN", "PAPER", Relation::Next), object("B", "RED", "WOOD", Relation::Away)],
            vec![object("A", "GREEN", "PAPER", Relation::Held), object("B", "BLUE", "WOOD", Relation::Away)],
        );
        assert_eq!(held, vec![next_held, colour]);
        // Without the differences the input sees no feature at all.
        let blind = encoder_with(Layout {
            per_slot: false,
            comparisons: false,
            summary: true,
            summary_matched: false,
            summary_differences: false,
        });
        assert_eq!(blind.width(), 12 * 3);
        let observed = Observation::new(vec![object("A", "GREEN", "PAPER", Relation::Next)]);
        let internal = Observation::new(vec![object("A", "BLUE", "WOOD", Relation::Next)]);
        assert!(ones(&blind.encode(&observed, &internal).expect("fits")).is_empty(), "an exact match in relations");

        // Both options round-trip, and a file from before they existed counts every pair.
        for encoder in [&encoder, &blind] {
            let round_trip: PairEncoder =
                serde_json::from_str(&serde_json::to_string(encoder).expect("json")).expect("parse");
            assert_eq!(&round_trip, encoder);
        }
        let old: PairEncoder = serde_json::from_str(
            r#"{"vocabulary": [{"name": "color", "values": ["RED"]}], "max_objects": 3, "summary": true, "per_slot": false}"#,
        )
        .expect("parse");
        assert_eq!(old.layout(), Layout { per_slot: false, summary: true, ..Layout::default() });
        assert_eq!(old.summary_width(), (16 + 1) * 3);
        // Without the summary its options mean nothing and are stored as their defaults.
        let plain = encoder_with(Layout { summary_matched: false, summary_differences: false, ..Layout::default() });
        assert_eq!(plain, PairEncoder::default());
    }

    #[test]
    fn width_follows_the_vocabulary_and_slot_count() {
        let vocabulary = FeatureVocabulary::new(vec![FeatureAttribute::new("shape", ["ROUND"])]).expect("valid");
        let encoder = PairEncoder::new(vocabulary, 5).expect("valid");
        assert_eq!(encoder.object_width(), 4 + 2);
        assert_eq!(encoder.width(), 5 * 2 * 6);
        let objects: Vec<_> = (0..5)
            .map(|i| ObservedObject {
                name: format!("o{i}"),
                features: Features::new([("shape", "ROUND")]),
                relation: Relation::Away,
            })
            .collect();
        let observation = Observation::new(objects);
        let input = encoder.encode(&observation, &observation).expect("five objects fit five slots");
        let set = ones(&input);
        assert_eq!(set.len(), 5 * 2 * 2);
        assert!(set.contains(&(encoder.internal_offset(4) + 1)));
        assert!(set.contains(&(encoder.internal_offset(4) + RELATION_WIDTH)));
    }

    #[test]
    fn too_many_objects_is_an_error_or_truncated_by_name() {
        let encoder = PairEncoder::new(FeatureVocabulary::report(), 1).expect("valid");
        let observed = Observation::new(vec![
            object("b", "RED", "WOOD", Relation::Next),
            object("a", "BLUE", "WOOD", Relation::Away),
        ]);
        assert_eq!(
            encoder.encode(&observed, &observed),
            Err(EncodingError::TooManyObjects { objects: 2, max_objects: 1 })
        );
        let (input, dropped) = encoder.encode_truncating(&observed, &observed);
        assert_eq!(dropped, 1);
        // "a" (AWAY, BLUE) is kept, "b" dropped
        assert_eq!(ones(&input), vec![1, 5, 17, 24, 28, 40]);
        let (batch, most_dropped) = encoder.encode_batch_truncating(&observed, &[&observed]);
        assert_eq!(most_dropped, 1);
        assert_eq!(batch.row(0).transpose(), input);
    }

    #[test]
    fn batch_rows_equal_single_encodings() {
        let encoder = PairEncoder::default();
        let observed = Observation::new(vec![object("a", "RED", "WOOD", Relation::Next)]);
        let first = Observation::new(vec![object("a", "RED", "WOOD", Relation::Held)]);
        let second = Observation::new(vec![object("b", "WHITE", "GLASS", Relation::Away)]);
        let batch = encoder.encode_batch(&observed, &[&first, &second]).expect("fits");
        assert_eq!(batch.nrows(), 2);
        for (row, internal) in [&first, &second].into_iter().enumerate() {
            let single = encoder.encode(&observed, internal).expect("fits");
            assert_eq!(batch.row(row).transpose(), single);
        }
    }

    #[test]
    fn vocabulary_and_encoder_are_validated() {
        let twice = vec![FeatureAttribute::new("color", ["RED"]), FeatureAttribute::new("color", ["BLUE"])];
        assert_eq!(FeatureVocabulary::new(twice), Err(EncodingError::DuplicateAttribute("color".to_owned())));
        let value_twice = vec![FeatureAttribute::new("color", ["RED", "RED"])];
        assert!(matches!(FeatureVocabulary::new(value_twice), Err(EncodingError::DuplicateValue { .. })));
        assert_eq!(PairEncoder::new(FeatureVocabulary::report(), 0), Err(EncodingError::NoSlots));
        let json = r#"{"vocabulary": [{"name": "color", "values": ["RED"]}], "max_objects": 0}"#;
        assert!(serde_json::from_str::<PairEncoder>(json).is_err());
    }

    #[test]
    fn encoder_round_trips_through_json() {
        let encoder = PairEncoder::default();
        let json = serde_json::to_string(&encoder).expect("serialisable");
        let back: PairEncoder = serde_json::from_str(&json).expect("valid");
        assert_eq!(back, encoder);
    }
}
