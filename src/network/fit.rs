//! The library side of `imitate net fit` and `imitate net predict`: fit a network to examples
//! and measure a stored network on examples, returning plain results for the caller to print.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::dataset::{Dataset, mean_squared_error};
use super::distance_net::{NetworkError, SavedNetwork, TrainingStats};
use super::jsonl::JsonlError;
use super::mlp::Mlp;
use super::model::{Differentiable, Model, ModelError, ModelKind};
use super::rbf::{Rbf, RbfConfig};
use super::scg::{Progress, Scg, ScgConfig, StopConditions, TrainingError, TrainingReport, train};

/// Why fitting or predicting failed.
#[derive(Debug, thiserror::Error)]
pub enum FitError {
    /// The examples could not be read.
    #[error(transparent)]
    Examples(#[from] JsonlError),
    /// The network could not be built.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// Training failed.
    #[error(transparent)]
    Training(#[from] TrainingError),
    /// The network file could not be read.
    #[error(transparent)]
    Network(#[from] NetworkError),
}

/// How to fit a network.
#[derive(Debug, Clone, PartialEq)]
pub struct FitConfig {
    /// MLP or RBF.
    pub model: ModelKind,
    /// Hidden units (MLP) or centres (RBF).
    pub n_hidden: usize,
    /// Seeds the MLP's initial weights or the RBF's k-means.
    pub seed: u64,
    /// When training stops.
    pub stop: StopConditions,
    /// Scaled conjugate gradient's settings.
    pub scg: ScgConfig,
    /// For an RBF, how many nearest centres set a centre's width.
    pub rbf_neighbours: usize,
}

impl Default for FitConfig {
    /// An MLP with 20 hidden units, seed 0, the default stop conditions and SCG settings.
    fn default() -> Self {
        Self {
            model: ModelKind::Mlp,
            n_hidden: 20,
            seed: 0,
            stop: StopConditions::default(),
            scg: ScgConfig::default(),
            rbf_neighbours: RbfConfig::default().neighbours,
        }
    }
}

/// A fitted network and what training did.
#[derive(Debug, Clone, PartialEq)]
pub struct FitOutcome {
    /// The network, ready to save; it has no state-pair encoder.
    pub network: SavedNetwork,
    /// What training did, wall time included.
    pub report: TrainingReport,
}

/// A stored network measured on examples.
#[derive(Debug, Clone, PartialEq)]
pub struct PredictOutcome {
    /// The mean squared error.
    pub mse: f64,
    /// One prediction per example, in order.
    pub predictions: Vec<f64>,
    /// The examples' targets, in the same order.
    pub targets: Vec<f64>,
}

/// Fits a network of the configured kind to examples with scaled conjugate gradient.
///
/// The same data, configuration and seed give the same network, bit for bit, unless the time
/// limit is what stops training.
pub fn fit(data: &Dataset, config: &FitConfig) -> Result<FitOutcome, FitError> {
    let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
    let mut model: Model = match config.model {
        ModelKind::Mlp => Mlp::new(data.n_inputs(), config.n_hidden, &mut rng)?.into(),
        ModelKind::Rbf => {
            let rbf_config =
                RbfConfig { n_centres: config.n_hidden, neighbours: config.rbf_neighbours, ..RbfConfig::default() };
            Rbf::from_inputs(data.inputs(), &rbf_config, &mut rng)?.into()
        }
        // Its inputs are state-pair descriptions, not raw vectors: learners build it.
        ModelKind::Matched => {
            return Err(ModelError::Shape("the matched network is fitted to state pairs by a learner".into()).into());
        }
    };
    tracing::debug!(
        model = %config.model,
        n_inputs = data.n_inputs(),
        n_hidden = model.n_hidden(),
        n_parameters = model.n_parameters(),
        n_examples = data.n_examples(),
        "fitting a network"
    );
    let mut log_progress = |progress: &Progress| {
        tracing::trace!(epoch = progress.epoch, error = progress.error, gradient = progress.gradient_norm, "epoch");
    };
    let report = train(&mut model, data, &mut Scg::new(config.scg.clone()), &config.stop, &mut log_progress)?;
    tracing::debug!(
        epochs = report.epochs,
        error = report.final_error,
        reason = %report.stop_reason,
        seconds = report.elapsed.as_secs_f64(),
        "fitted"
    );
    let stats = TrainingStats::new(&report, data.n_examples());
    let network = SavedNetwork::new(None, model, Some(stats))?;
    Ok(FitOutcome { network, report })
}

/// The predictions and mean squared error of a network on examples.
pub fn predict(network: &SavedNetwork, data: &Dataset) -> Result<PredictOutcome, FitError> {
    network.model().check_inputs(data.n_inputs())?;
    let predictions = network.model().predict(data.inputs());
    let mse = mean_squared_error(&predictions, data.targets());
    Ok(PredictOutcome {
        mse,
        predictions: predictions.iter().copied().collect(),
        targets: data.targets().iter().copied().collect(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::network::jsonl::read_examples_file;
    use nalgebra::{DMatrix, DVector};
    use std::io::Write;

    fn data(n_examples: usize) -> Dataset {
        let inputs = DMatrix::from_fn(n_examples, 3, |i, j| ((i * 7 + j * 3) % 11) as f64 / 11.0);
        let targets = DVector::from_fn(n_examples, |i, _| 0.5 + inputs[(i, 0)] * inputs[(i, 1)] + inputs[(i, 2)]);
        Dataset::new(inputs, targets).expect("finite examples")
    }

    fn config(model: ModelKind, seed: u64) -> FitConfig {
        FitConfig {
            model,
            n_hidden: 5,
            seed,
            stop: StopConditions { max_epochs: 40, ..StopConditions::default() },
            ..FitConfig::default()
        }
    }

    #[test]
    fn the_same_seed_gives_the_same_file_byte_for_byte() {
        let data = data(60);
        for kind in [ModelKind::Mlp, ModelKind::Rbf] {
            let first = fit(&data, &config(kind, 3)).expect("fits");
            let second = fit(&data, &config(kind, 3)).expect("fits");
            assert_eq!(first.network.to_json(), second.network.to_json(), "{kind}");
            assert_eq!(first.network.model().kind(), kind);
            let other = fit(&data, &config(kind, 4)).expect("fits");
            assert_ne!(first.network.to_json(), other.network.to_json(), "{kind}");
        }
    }

    #[test]
    fn predicting_on_the_training_data_gives_the_training_error() {
        let data = data(50);
        for kind in [ModelKind::Mlp, ModelKind::Rbf] {
            let outcome = fit(&data, &config(kind, 1)).expect("fits");
            assert!(outcome.report.final_error < outcome.report.initial_error);
            let stats = outcome.network.stats().expect("trained");
            assert_eq!((stats.epochs, stats.n_examples), (outcome.report.epochs, 50));
            let measured = predict(&outcome.network, &data).expect("same width");
            assert_eq!(measured.predictions.len(), 50);
            assert!((measured.mse - outcome.report.final_error).abs() < 1e-12);
        }
    }

    #[test]
    fn files_round_trip_and_widths_are_checked() {
        let dir = tempfile::tempdir().expect("temporary directory");
        let examples = dir.path().join("examples.jsonl");
        let mut file = std::fs::File::create(&examples).expect("writable");
        for i in 0..20 {
            writeln!(file, "{{\"input\": [{}, {}], \"target\": {}}}", i % 4, i % 3, 1.0 + (i % 5) as f64)
                .expect("writable");
        }
        drop(file);
        let training = read_examples_file(&examples, None).expect("valid examples");
        let outcome = fit(&training, &config(ModelKind::Mlp, 0)).expect("fits");
        let net = dir.path().join("net.json");
        outcome.network.save(&net).expect("writable");
        let loaded = SavedNetwork::load(&net).expect("valid file");
        assert_eq!(loaded, outcome.network);
        let measured = predict(&loaded, &training).expect("same width");
        assert!((measured.mse - outcome.report.final_error).abs() < 1e-12);

        let narrow = Dataset::from_rows(&[vec![1.0]], &[1.0]).expect("valid examples");
        let error = predict(&loaded, &narrow).expect_err("wrong width");
        assert_eq!(error.to_string(), "the network takes 2 inputs, the examples have 1");
    }
}
