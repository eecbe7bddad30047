//! The learned distance function: a [`PairEncoder`] and a network behind the planner's
//! [`DistanceFunction`] trait, and the JSON file a network is stored and exported in.
//!
//! A* asks for the distances of a whole successor set at once; [`DistanceNetwork`] encodes the
//! set into one input matrix and answers with one batched forward pass.
//!
//! # File format
//!
//! ```json
//! {
//!   "encoding_version": 2,
//!   "encoder": { "attributes": ["color", "texture"], "kind": "assigned", "cap": 3 },
//!   "model": { "kind": "mlp", "n_inputs": 297, "n_hidden": 20, "input_weights": [[…]], "…": "…" },
//!   "stats": { "n_examples": 5000, "epochs": 500, "initial_error": 0.9, "final_error": 0.01, "stop_reason": "max_epochs" }
//! }
//! ```
//!
//! `encoder` is `null` for a network fitted to raw input vectors (`imitate net fit`), which
//! can predict but is not a distance function. `stats` is `null` for an untrained network.
//! Wall time is left out of the stats so that the same seed and data give the same file,
//! byte for byte. Loading checks `encoding_version` first and refuses any other version.

use std::path::{Path, PathBuf};

use nalgebra::DMatrix;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::dataset::Dataset;
use super::encoding::{ENCODING_VERSION, InputKind, PairEncoder};
use super::matched::Matched;
use super::mlp::Mlp;
use super::model::{Differentiable, Model, ModelError};
use super::scg::{Observer, Scg, ScgConfig, StopConditions, StopReason, TrainingError, TrainingReport, train};
use crate::distance::DistanceFunction;
use crate::world::Scene;

/// Stands in for a distance that came out NaN or infinite, which finite weights cannot
/// produce: large enough to steer A* away, small enough that sums of a few stay finite.
const NON_FINITE_DISTANCE: f64 = 1e150;

/// Why a network could not be built, loaded or saved.
#[derive(Debug, thiserror::Error)]
pub enum NetworkError {
    /// Reading or writing a network file failed.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The file is not a valid network.
    #[error("invalid network file: {0}")]
    Json(#[from] serde_json::Error),
    /// The file does not say which encoding version it expects.
    #[error("the network file has no encoding_version")]
    MissingEncodingVersion,
    /// The file was written for another encoding version.
    #[error(
        "the network was trained on state-pair encoding version {found}, and this program encodes version {expected}{}",
        if *found == 1 { " (version 1 matched objects across the two sides by name; such a network cannot be used here: train a new one)" } else { "" }
    )]
    EncodingVersion {
        /// The version in the file.
        found: u64,
        /// [`ENCODING_VERSION`].
        expected: u32,
    },
    /// A distance function needs an encoder, and the network has none.
    #[error("the network was fitted to raw input vectors and has no state-pair encoder")]
    NoEncoder,
    /// The encoder and the model disagree on the input width.
    #[error("the encoder produces {encoder} inputs but the network takes {model}")]
    Width {
        /// The encoder's width.
        encoder: usize,
        /// The model's input width.
        model: usize,
    },
    /// The model could not be built.
    #[error(transparent)]
    Model(#[from] ModelError),
}

/// What training left behind, stored with the network.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrainingStats {
    /// Training examples.
    pub n_examples: usize,
    /// Epochs taken.
    pub epochs: u64,
    /// Mean squared error before training.
    pub initial_error: f64,
    /// Mean squared error after training.
    pub final_error: f64,
    /// Why training stopped.
    pub stop_reason: StopReason,
}

impl TrainingStats {
    /// The stats of one training run on `n_examples` examples.
    pub fn new(report: &TrainingReport, n_examples: usize) -> Self {
        Self {
            n_examples,
            epochs: report.epochs,
            initial_error: report.initial_error,
            final_error: report.final_error,
            stop_reason: report.stop_reason,
        }
    }
}

/// A network as stored: the model, its encoder if it has one, and its training stats.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "SavedNetworkFile")]
pub struct SavedNetwork {
    encoding_version: u32,
    encoder: Option<PairEncoder>,
    model: Model,
    stats: Option<TrainingStats>,
}

/// The unchecked form of a [`SavedNetwork`].
#[derive(Deserialize)]
struct SavedNetworkFile {
    encoding_version: u64,
    encoder: Option<PairEncoder>,
    model: Model,
    stats: Option<TrainingStats>,
}

impl TryFrom<SavedNetworkFile> for SavedNetwork {
    type Error = NetworkError;

    fn try_from(file: SavedNetworkFile) -> Result<Self, Self::Error> {
        if file.encoding_version != u64::from(ENCODING_VERSION) {
            return Err(NetworkError::EncodingVersion { found: file.encoding_version, expected: ENCODING_VERSION });
        }
        Self::new(file.encoder, file.model, file.stats)
    }
}

impl SavedNetwork {
    /// A network to store, checking that the encoder (if any) fits the model.
    pub fn new(encoder: Option<PairEncoder>, model: Model, stats: Option<TrainingStats>) -> Result<Self, NetworkError> {
        if let Some(encoder) = &encoder
            && encoder.width() != model.n_inputs()
        {
            return Err(NetworkError::Width { encoder: encoder.width(), model: model.n_inputs() });
        }
        Ok(Self { encoding_version: ENCODING_VERSION, encoder, model, stats })
    }

    /// The state-pair encoder, if the network has one.
    pub fn encoder(&self) -> Option<&PairEncoder> {
        self.encoder.as_ref()
    }

    /// The network.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The training stats, if the network was trained.
    pub fn stats(&self) -> Option<&TrainingStats> {
        self.stats.as_ref()
    }

    /// The stored JSON.
    pub fn to_json(&self) -> String {
        // Serialising plain structs, maps of strings and finite floats cannot fail.
        serde_json::to_string_pretty(self).expect("a network serialises to JSON")
    }

    /// A network from its JSON, refusing another encoding version before anything else.
    pub fn from_json(json: &str) -> Result<Self, NetworkError> {
        let value: serde_json::Value = serde_json::from_str(json)?;
        match value.get("encoding_version").map(serde_json::Value::as_u64) {
            None => return Err(NetworkError::MissingEncodingVersion),
            Some(Some(found)) if found != u64::from(ENCODING_VERSION) => {
                return Err(NetworkError::EncodingVersion { found, expected: ENCODING_VERSION });
            }
            Some(_) => {}
        }
        Ok(serde_json::from_value(value)?)
    }

    /// Writes the JSON to a file.
    pub fn save(&self, path: &Path) -> Result<(), NetworkError> {
        std::fs::write(path, self.to_json()).map_err(|source| NetworkError::Io { path: path.to_owned(), source })
    }

    /// Reads a network file.
    pub fn load(path: &Path) -> Result<Self, NetworkError> {
        let json =
            std::fs::read_to_string(path).map_err(|source| NetworkError::Io { path: path.to_owned(), source })?;
        Self::from_json(&json)
    }
}

/// The learned distance D(observed, internal): an encoder and a network whose input width
/// matches it.
///
/// Distances are the network's softplus output, so they are ≥ 0; with finite weights (which
/// construction, loading and training guarantee) they are finite. The encoding has no object
/// slots, so a state pair of any size is encoded.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "SavedNetwork", into = "SavedNetwork")]
pub struct DistanceNetwork {
    encoder: PairEncoder,
    model: Model,
    stats: Option<TrainingStats>,
}

impl DistanceNetwork {
    /// A distance network from an encoder and a model of the encoder's width.
    pub fn new(encoder: PairEncoder, model: Model) -> Result<Self, NetworkError> {
        if encoder.width() != model.n_inputs() {
            return Err(NetworkError::Width { encoder: encoder.width(), model: model.n_inputs() });
        }
        Ok(Self { encoder, model, stats: None })
    }

    /// An untrained MLP distance with `n_hidden` hidden units and weights from `seed`.
    pub fn mlp(encoder: PairEncoder, n_hidden: usize, seed: u64) -> Result<Self, NetworkError> {
        let mlp = Mlp::new(encoder.width(), n_hidden, &mut ChaCha8Rng::seed_from_u64(seed))?;
        Self::new(encoder, mlp.into())
    }

    /// The untrained network a learner starts from for its encoder's input: the matched
    /// network for the matched input, an MLP otherwise; `n_hidden` hidden units (per cost,
    /// for the matched network) and weights from `seed`.
    pub fn untrained(encoder: PairEncoder, n_hidden: usize, seed: u64) -> Result<Self, NetworkError> {
        if encoder.kind() != InputKind::Matched {
            return Self::mlp(encoder, n_hidden, seed);
        }
        let matched = Matched::new(encoder.attributes().len(), n_hidden, &mut ChaCha8Rng::seed_from_u64(seed))?;
        Self::new(encoder, matched.into())
    }

    /// The state-pair encoder.
    pub fn encoder(&self) -> &PairEncoder {
        &self.encoder
    }

    /// The network.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The stats of the last training, if any.
    pub fn stats(&self) -> Option<&TrainingStats> {
        self.stats.as_ref()
    }

    /// Retrains the network on encoded state pairs with scaled conjugate gradient, starting
    /// from its current weights, and records the stats.
    ///
    /// `data` rows come from [`PairEncoder::encode_batch`] with this network's encoder.
    pub fn train(
        &mut self,
        data: &Dataset,
        scg: &ScgConfig,
        stop: &StopConditions,
        observer: &mut dyn Observer,
    ) -> Result<TrainingReport, TrainingError> {
        let report = train(&mut self.model, data, &mut Scg::new(scg.clone()), stop, observer)?;
        self.stats = Some(TrainingStats::new(&report, data.n_examples()));
        Ok(report)
    }

    /// The stored JSON.
    pub fn to_json(&self) -> String {
        SavedNetwork::from(self.clone()).to_json()
    }

    /// A distance network from its JSON.
    pub fn from_json(json: &str) -> Result<Self, NetworkError> {
        SavedNetwork::from_json(json)?.try_into()
    }

    /// Writes the JSON to a file.
    pub fn save(&self, path: &Path) -> Result<(), NetworkError> {
        SavedNetwork::from(self.clone()).save(path)
    }

    /// Reads a network file; it must have an encoder.
    pub fn load(path: &Path) -> Result<Self, NetworkError> {
        SavedNetwork::load(path)?.try_into()
    }
}

impl TryFrom<SavedNetwork> for DistanceNetwork {
    type Error = NetworkError;

    fn try_from(saved: SavedNetwork) -> Result<Self, Self::Error> {
        let encoder = saved.encoder.ok_or(NetworkError::NoEncoder)?;
        let mut network = Self::new(encoder, saved.model)?;
        network.stats = saved.stats;
        Ok(network)
    }
}

impl From<DistanceNetwork> for SavedNetwork {
    fn from(network: DistanceNetwork) -> Self {
        Self {
            encoding_version: ENCODING_VERSION,
            encoder: Some(network.encoder),
            model: network.model,
            stats: network.stats,
        }
    }
}

impl DistanceFunction for DistanceNetwork {
    fn name(&self) -> &str {
        "network"
    }

    fn distance(&self, observed: &Scene, internal: &Scene) -> f64 {
        self.distances(observed, &[internal]).first().copied().unwrap_or(NON_FINITE_DISTANCE)
    }

    fn distances(&self, observed: &Scene, internals: &[&Scene]) -> Vec<f64> {
        if internals.is_empty() {
            return Vec::new();
        }
        let (_, nearest) = self.nearest_readings(observed, internals);
        nearest.into_iter().map(|(_, distance)| distance).collect()
    }
}

impl DistanceNetwork {
    /// The input a pair is judged under: of its [readings](PairEncoder::readings), the one
    /// of least distance (the first of them on a tie). A target derived for the pair is a
    /// target for this input.
    pub fn input(&self, observed: &Scene, internal: &Scene) -> nalgebra::DVector<f64> {
        let (inputs, nearest) = self.nearest_readings(observed, &[internal]);
        inputs.row(nearest[0].0).transpose()
    }

    /// Every reading of each pair as a row, and for each internal state the row of its
    /// nearest reading (the first on a tie) with that distance. A pair read several ways is
    /// as near as its nearest reading: the pairing that the network finds most alike is the
    /// one it is judged under, so targets derived for the pair teach that reading, and a
    /// wrong pairing that looks near is what they raise.
    fn nearest_readings(&self, observed: &Scene, internals: &[&Scene]) -> (DMatrix<f64>, Vec<(usize, f64)>) {
        let (inputs, owners) = self.encoder.encode_readings(observed, internals);
        let mut nearest = vec![(0, f64::INFINITY); internals.len()];
        for (row, (&owner, &distance)) in owners.iter().zip(self.model.predict(&inputs).iter()).enumerate() {
            let distance = if distance.is_finite() {
                distance
            } else {
                tracing::warn!(distance, "the network produced a non-finite distance");
                NON_FINITE_DISTANCE
            };
            if distance < nearest[owner].1 {
                nearest[owner] = (row, distance);
            }
        }
        (inputs, nearest)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::network::rbf::{Rbf, RbfConfig};
    use crate::network::scg::NoObserver;
    use crate::world::{Features, Relation, SceneObject};
    use nalgebra::DMatrix;

    fn scene(objects: &[(&str, Relation)]) -> Scene {
        Scene::new(
            objects
                .iter()
                .map(|(color, relation)| SceneObject {
                    features: Features::new([("color", *color), ("texture", "PAPER")]),
                    relation: *relation,
                    initial: None,
                })
                .collect(),
        )
    }

    fn successors() -> (Scene, Vec<Scene>) {
        let observed = scene(&[("BLACK", Relation::Next), ("GREEN", Relation::Held)]);
        let internals = vec![
            scene(&[("BLACK", Relation::Next), ("GREEN", Relation::Held)]),
            scene(&[("BLACK", Relation::Away), ("GREEN", Relation::Next)]),
            scene(&[("BLACK", Relation::Next)]),
            scene(&[]),
        ];
        (observed, internals)
    }

    #[test]
    fn batched_distances_equal_single_distances_and_are_non_negative() {
        let network = DistanceNetwork::mlp(PairEncoder::default(), 10, 1).expect("valid network");
        let (observed, internals) = successors();
        let refs: Vec<&Scene> = internals.iter().collect();
        let batch = network.distances(&observed, &refs);
        assert_eq!(batch.len(), internals.len());
        for (internal, batched) in internals.iter().zip(&batch) {
            let single = network.distance(&observed, internal);
            assert!(single >= 0.0 && single.is_finite());
            assert_eq!(single.to_bits(), batched.to_bits());
        }
        assert!(network.distances(&observed, &[]).is_empty());
        assert_eq!(network.name(), "network");
    }

    #[test]
    fn a_pair_read_two_ways_is_as_near_as_its_nearer_reading() {
        let object = |color: &str, texture: &str, relation| SceneObject {
            features: Features::new([("color", color), ("texture", texture)]),
            relation,
            initial: None,
        };
        // The green metal trash agrees with the demonstrated green paper on colour, the red
        // paper decoy on texture: two readings.
        let observed = Scene::new(vec![object("GREEN", "PAPER", Relation::Held)]);
        let internal =
            Scene::new(vec![object("GREEN", "METAL", Relation::Next), object("RED", "PAPER", Relation::Held)]);
        for seed in 0..4 {
            let network = DistanceNetwork::mlp(PairEncoder::default(), 6, seed).expect("valid network");
            let (rows, owners) = network.encoder().encode_readings(&observed, &[&internal]);
            assert_eq!(owners, [0, 0]);
            let each = network.model.predict(&rows);
            let nearest = each.iter().copied().fold(f64::INFINITY, f64::min);
            assert_eq!(network.distance(&observed, &internal).to_bits(), nearest.to_bits());
            let row = (0..2).find(|&r| each[r].to_bits() == nearest.to_bits()).expect("a nearest row");
            assert_eq!(network.input(&observed, &internal), rows.row(row).transpose());
        }
    }

    #[test]
    fn a_trained_network_learns_to_tell_matching_pairs_apart() {
        let mut network = DistanceNetwork::mlp(PairEncoder::default(), 8, 2).expect("valid network");
        let (observed, internals) = successors();
        let refs: Vec<&Scene> = internals.iter().collect();
        let inputs = network.encoder().encode_batch(&observed, &refs);
        let targets = nalgebra::DVector::from_column_slice(&[0.0, 5.0, 10.0, 20.0]);
        let data = Dataset::new(inputs, targets.clone()).expect("finite examples");
        let stop = StopConditions { max_epochs: 300, ..StopConditions::default() };
        network.train(&data, &ScgConfig::default(), &stop, &mut NoObserver).expect("training runs");
        let distances = network.distances(&observed, &refs);
        for (distance, target) in distances.iter().zip(targets.iter()) {
            assert!((distance - target).abs() < 0.5, "{distances:?}");
        }
        assert_eq!(network.stats().map(|s| s.n_examples), Some(4));
    }

    #[test]
    fn eight_objects_are_encoded_like_two() {
        let network = DistanceNetwork::mlp(PairEncoder::default(), 4, 3).expect("valid network");
        let colors = ["BLACK", "GREEN", "RED", "BLUE", "WHITE", "BROWN", "YELLOW", "PINK"];
        let many: Vec<(&str, Relation)> = colors.iter().map(|c| (*c, Relation::Away)).collect();
        let distance = network.distance(&scene(&many), &scene(&many[..7]));
        assert!(distance.is_finite() && distance >= 0.0);
    }

    #[test]
    fn a_version_1_network_is_refused_with_a_reason() {
        let json = DistanceNetwork::mlp(PairEncoder::default(), 3, 5).expect("valid network").to_json();
        let mut value: serde_json::Value = serde_json::from_str(&json).expect("valid JSON");
        value["encoding_version"] = serde_json::json!(1);
        let error = DistanceNetwork::from_json(&value.to_string()).expect_err("version 1");
        let message = error.to_string();
        assert!(message.contains("version 1") && message.contains("by name"), "{message}");
    }

    #[test]
    fn json_round_trip_keeps_every_bit() {
        let network = DistanceNetwork::mlp(PairEncoder::default(), 6, 4).expect("valid network");
        let json = network.to_json();
        let back = DistanceNetwork::from_json(&json).expect("valid file");
        assert_eq!(back, network);
        assert_eq!(back.to_json(), json);
        let bits = |n: &DistanceNetwork| n.model().parameters().iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&back), bits(&network));
        // The derived serde impls go through the same checks.
        let via_serde: DistanceNetwork = serde_json::from_str(&json).expect("valid file");
        assert_eq!(via_serde, network);
    }

    #[test]
    fn another_encoding_version_is_refused() {
        let json = DistanceNetwork::mlp(PairEncoder::default(), 3, 5).expect("valid network").to_json();
        let mut value: serde_json::Value = serde_json::from_str(&json).expect("valid JSON");
        value["encoding_version"] = serde_json::json!(ENCODING_VERSION + 1);
        // Another version may lay out everything else differently too; the version is checked first.
        value["encoder"] = serde_json::json!("something new");
        let error = DistanceNetwork::from_json(&value.to_string()).expect_err("wrong version");
        assert!(
            matches!(error, NetworkError::EncodingVersion { found, expected } if found == u64::from(ENCODING_VERSION) + 1 && expected == ENCODING_VERSION),
            "{error}"
        );
        assert!(error.to_string().contains("encoding version 3"), "{error}");
        let mut missing: serde_json::Value = serde_json::from_str(&json).expect("valid JSON");
        missing.as_object_mut().expect("an object").remove("encoding_version");
        assert!(matches!(DistanceNetwork::from_json(&missing.to_string()), Err(NetworkError::MissingEncodingVersion)));
    }

    #[test]
    fn widths_must_agree_and_raw_networks_are_not_distance_functions() {
        let inputs = DMatrix::from_fn(5, 3, |i, j| (i + j) as f64);
        let rbf = Rbf::from_inputs(
            &inputs,
            &RbfConfig { n_centres: 2, ..RbfConfig::default() },
            &mut ChaCha8Rng::seed_from_u64(0),
        )
        .expect("valid");
        assert!(matches!(
            DistanceNetwork::new(PairEncoder::default(), rbf.clone().into()),
            Err(NetworkError::Width { encoder: 297, model: 3 })
        ));
        let raw = SavedNetwork::new(None, rbf.into(), None).expect("no encoder to disagree with");
        let json = raw.to_json();
        assert_eq!(SavedNetwork::from_json(&json).expect("valid file"), raw);
        assert!(matches!(DistanceNetwork::from_json(&json), Err(NetworkError::NoEncoder)));
    }

    #[test]
    fn networks_are_send_and_sync_distance_functions() {
        fn boxed(network: DistanceNetwork) -> Box<dyn DistanceFunction> {
            Box::new(network)
        }
        let network = boxed(DistanceNetwork::mlp(PairEncoder::default(), 2, 6).expect("valid network"));
        let (observed, internals) = successors();
        assert!(network.distance(&observed, &internals[1]) >= 0.0);
    }
}
