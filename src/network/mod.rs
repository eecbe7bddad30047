//! The learned distance function (§4.6): the state pair (observed state, internal state)
//! encoded as a vector, a network that maps it to a distance ≥ 0, and the trainer that fits
//! the network to distance targets.
//!
//! * [`encoding`]: [`PairEncoder`] and the learner's [`FeatureVocabulary`]; the input layout
//!   and its [`ENCODING_VERSION`].
//! * [`Differentiable`]: what a trainer needs from a network. [`Mlp`] (§4.6.2.1) and [`Rbf`]
//!   (§4.6.2.2) implement it; [`Model`] holds either.
//! * [`scg`]: Møller's scaled conjugate gradient (Algorithm 4.2), a gradient descent
//!   baseline, and the executor [`train`] that owns the stop conditions of §4.6.3.3.
//! * [`DistanceNetwork`]: an encoder and a model behind the planner's
//!   [`DistanceFunction`](crate::distance::DistanceFunction) trait; [`SavedNetwork`] is the
//!   stored JSON form.
//! * [`jsonl`] and [`fit`]: examples as JSON Lines and the functions behind `imitate net`.
//!
//! **Invariant:** the numeric core (everything but [`jsonl`], [`fit`] and the networks' file
//! helpers) does no I/O, and all randomness comes from a seeded generator passed in.

mod dataset;
mod distance_net;
pub mod encoding;
pub mod fit;
pub mod jsonl;
pub mod matched;
mod mlp;
mod model;
mod rbf;
pub mod scg;

pub use dataset::{Dataset, DatasetError};
pub use distance_net::{DistanceNetwork, NetworkError, SavedNetwork, TrainingStats};
pub use encoding::{
    ENCODING_VERSION, EncodingError, FeatureAttribute, FeatureVocabulary, InputConfig, InputKind, PairEncoder,
};
pub use fit::{FitConfig, FitError, FitOutcome, PredictOutcome};
pub use jsonl::{JsonlError, read_examples, read_examples_file};
pub use matched::Matched;
pub use mlp::Mlp;
pub use model::{Differentiable, Model, ModelError, ModelKind};
pub use rbf::{Rbf, RbfConfig};
pub use scg::{
    Evaluation, GradientDescent, NoObserver, Observer, Progress, Scg, ScgConfig, Solver, StopConditions, StopReason,
    TrainingError, TrainingReport, train,
};
