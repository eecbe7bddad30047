//! Training: Møller's scaled conjugate gradient (1993; §4.6.3.3, Algorithm 4.2), plain
//! gradient descent as the baseline it is measured against (Algorithm 4.1), and the executor
//! that drives either of them.
//!
//! The parts are kept apart as in argmin: the *problem* is a [`Differentiable`] model with its
//! [`Dataset`]; a [`Solver`] only takes steps; [`train`], the executor, owns the four stop
//! conditions of §4.6.3.3 ([`StopConditions`]) and calls an [`Observer`] once per epoch, so a
//! job can record progress without the solver knowing about it.
//!
//! # Example
//!
//! ```
//! use imitate::network::{Dataset, Differentiable, Mlp, NoObserver, Scg, ScgConfig, StopConditions, train};
//! use nalgebra::{DMatrix, DVector};
//! use rand::SeedableRng;
//!
//! let inputs = DMatrix::from_fn(50, 2, |i, j| ((i * (j + 1)) % 7) as f64 / 7.0);
//! let targets = DVector::from_fn(50, |i, _| 1.0 + inputs[(i, 0)] - 0.5 * inputs[(i, 1)]);
//! let data = Dataset::new(inputs, targets)?;
//! let mut mlp = Mlp::new(2, 4, &mut rand_chacha::ChaCha8Rng::seed_from_u64(1))?;
//! let before = mlp.loss(&data);
//! let stop = StopConditions { max_epochs: 200, ..StopConditions::default() };
//! let report = train(&mut mlp, &data, &mut Scg::new(ScgConfig::default()), &stop, &mut NoObserver)?;
//! assert!(report.final_error < 0.01 * before);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use std::fmt;
use std::time::{Duration, Instant};

use nalgebra::DVector;
use serde::{Deserialize, Serialize};

use super::dataset::Dataset;
use super::model::{Differentiable, ModelError};

/// Upper bound on SCG's scale parameter λ.
///
/// Near a minimum every trial step can look like a failure, and each failure raises λ; without
/// a bound λ overflows and the step size becomes 0/0. Netlab's SCG bounds it the same way.
const MAX_LAMBDA: f64 = 1e100;

/// Why training failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TrainingError {
    /// A stop condition or solver setting is out of range.
    #[error("invalid training setting: {0}")]
    InvalidSetting(String),
    /// The model does not fit the data.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The error or its gradient became NaN or infinite.
    #[error("the training error or its gradient is not finite at epoch {epoch}")]
    NonFinite {
        /// The epoch at which it happened.
        epoch: u64,
    },
}

/// The four stop conditions of §4.6.3.3; training stops at the first that holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StopConditions {
    /// Stop after this many epochs (solver steps).
    pub max_epochs: u64,
    /// Stop once this much wall time has passed; `None` for no limit.
    pub max_time: Option<Duration>,
    /// Stop once the mean squared error is at most this.
    pub goal: f64,
    /// Stop once the gradient's Euclidean norm is at most this.
    pub min_gradient: f64,
}

impl Default for StopConditions {
    /// 500 epochs (the report's bound u on network updates, Table 4.1), no time limit, goal 0,
    /// minimum gradient 10⁻⁶.
    fn default() -> Self {
        Self { max_epochs: 500, max_time: None, goal: 0.0, min_gradient: 1e-6 }
    }
}

impl StopConditions {
    /// Checks that the goal and minimum gradient are finite and non-negative.
    pub fn validate(&self) -> Result<(), TrainingError> {
        if !(self.goal.is_finite() && self.goal >= 0.0) {
            return Err(TrainingError::InvalidSetting(format!(
                "the error goal must be finite and ≥ 0, got {}",
                self.goal
            )));
        }
        if !(self.min_gradient.is_finite() && self.min_gradient >= 0.0) {
            return Err(TrainingError::InvalidSetting(format!(
                "the minimum gradient must be finite and ≥ 0, got {}",
                self.min_gradient
            )));
        }
        Ok(())
    }

    /// The first condition that holds, checked in a fixed order: goal, minimum gradient,
    /// maximum epochs, maximum time. Time goes last because it is the only one a rerun with
    /// the same seed may not reproduce.
    pub fn reason_to_stop(&self, epoch: u64, evaluation: &Evaluation, elapsed: Duration) -> Option<StopReason> {
        if evaluation.error <= self.goal {
            Some(StopReason::Goal)
        } else if evaluation.gradient_norm <= self.min_gradient {
            Some(StopReason::MinGradient)
        } else if epoch >= self.max_epochs {
            Some(StopReason::MaxEpochs)
        } else if self.max_time.is_some_and(|max_time| elapsed >= max_time) {
            Some(StopReason::MaxTime)
        } else {
            None
        }
    }
}

/// Which stop condition ended training.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StopReason {
    /// The maximum number of epochs was reached.
    MaxEpochs,
    /// The maximum wall time was exceeded.
    MaxTime,
    /// The error reached the goal.
    Goal,
    /// The gradient fell to the minimum.
    MinGradient,
}

impl fmt::Display for StopReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            StopReason::MaxEpochs => "maximum epochs reached",
            StopReason::MaxTime => "maximum time exceeded",
            StopReason::Goal => "error goal met",
            StopReason::MinGradient => "gradient below minimum",
        })
    }
}

/// The error and gradient norm at a solver's current parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Evaluation {
    /// Mean squared error.
    pub error: f64,
    /// Euclidean norm of the error's gradient.
    pub gradient_norm: f64,
}

/// What an observer sees once per epoch, before the stop conditions are checked.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// Epochs done so far (0 before the first step).
    pub epoch: u64,
    /// Current mean squared error.
    pub error: f64,
    /// Current gradient norm.
    pub gradient_norm: f64,
    /// Wall time since training started.
    pub elapsed: Duration,
}

/// Watches training, e.g. to log or record progress.
pub trait Observer {
    /// Called once per epoch.
    fn observe(&mut self, progress: &Progress);
}

impl<F: FnMut(&Progress)> Observer for F {
    fn observe(&mut self, progress: &Progress) {
        self(progress)
    }
}

/// An observer that ignores everything.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoObserver;

impl Observer for NoObserver {
    fn observe(&mut self, _progress: &Progress) {}
}

/// An optimiser that takes one step (an epoch) at a time; [`train`] decides when to stop.
///
/// Contract: after `init` and after every `step` the model holds the solver's current
/// parameters, and the returned [`Evaluation`] is for them.
pub trait Solver {
    /// Starts from the model's current parameters.
    fn init<M: Differentiable + ?Sized>(&mut self, model: &mut M, data: &Dataset) -> Result<Evaluation, TrainingError>;

    /// Takes one step.
    fn step<M: Differentiable + ?Sized>(&mut self, model: &mut M, data: &Dataset) -> Result<Evaluation, TrainingError>;
}

/// What training did.
#[derive(Debug, Clone, PartialEq)]
pub struct TrainingReport {
    /// The condition that stopped it.
    pub stop_reason: StopReason,
    /// Epochs taken.
    pub epochs: u64,
    /// Mean squared error before the first epoch.
    pub initial_error: f64,
    /// Mean squared error at the end.
    pub final_error: f64,
    /// Gradient norm at the end.
    pub gradient_norm: f64,
    /// Wall time.
    pub elapsed: Duration,
}

/// The executor: runs `solver` on `model` and `data` until a stop condition holds.
///
/// The model ends with the solver's final parameters. Epoch 0 is the starting point, so
/// `max_epochs = 0` evaluates the model and stops.
pub fn train<M, S>(
    model: &mut M,
    data: &Dataset,
    solver: &mut S,
    stop: &StopConditions,
    observer: &mut dyn Observer,
) -> Result<TrainingReport, TrainingError>
where
    M: Differentiable + ?Sized,
    S: Solver + ?Sized,
{
    stop.validate()?;
    model.check_inputs(data.n_inputs())?;
    let started = Instant::now();
    let mut epoch = 0;
    let mut evaluation = solver.init(model, data)?;
    let initial_error = evaluation.error;
    let stop_reason = loop {
        if !(evaluation.error.is_finite() && evaluation.gradient_norm.is_finite()) {
            return Err(TrainingError::NonFinite { epoch });
        }
        let elapsed = started.elapsed();
        observer.observe(&Progress {
            epoch,
            error: evaluation.error,
            gradient_norm: evaluation.gradient_norm,
            elapsed,
        });
        if let Some(reason) = stop.reason_to_stop(epoch, &evaluation, elapsed) {
            break reason;
        }
        epoch += 1;
        evaluation = solver.step(model, data).map_err(|error| match error {
            TrainingError::NonFinite { .. } => TrainingError::NonFinite { epoch },
            other => other,
        })?;
    };
    tracing::debug!(epochs = epoch, error = evaluation.error, reason = %stop_reason, "training stopped");
    Ok(TrainingReport {
        stop_reason,
        epochs: epoch,
        initial_error,
        final_error: evaluation.error,
        gradient_norm: evaluation.gradient_norm,
        elapsed: started.elapsed(),
    })
}

/// Settings of scaled conjugate gradient.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScgConfig {
    /// σ: the step for the finite-difference estimate of the Hessian times the search
    /// direction (Eq. 4.22); the paper asks for 0 < σ ≤ 10⁻⁴.
    pub sigma: f64,
    /// λ₁: the initial scale parameter; the paper asks for 0 < λ₁ ≤ 10⁻⁶.
    pub lambda: f64,
    /// Restart with the steepest descent direction after this many successful steps;
    /// `None` for the parameter count N, as in the paper.
    pub restart_every: Option<usize>,
}

impl Default for ScgConfig {
    /// σ = 5·10⁻⁵ and λ₁ = 5·10⁻⁷, the defaults of the report's original program (MATLAB's
    /// `trainscg`), restarting every N steps.
    fn default() -> Self {
        Self { sigma: 5e-5, lambda: 5e-7, restart_every: None }
    }
}

impl ScgConfig {
    /// Checks that σ and λ are positive and finite and that restarts are not every 0 steps.
    pub fn validate(&self) -> Result<(), TrainingError> {
        for (name, value) in [("sigma", self.sigma), ("lambda", self.lambda)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(TrainingError::InvalidSetting(format!("SCG {name} must be positive, got {value}")));
            }
        }
        if self.restart_every == Some(0) {
            return Err(TrainingError::InvalidSetting("SCG cannot restart every 0 steps".to_owned()));
        }
        Ok(())
    }
}

/// Møller's scaled conjugate gradient, step by step as in Algorithm 4.2.
///
/// Two guards go beyond the paper, both inactive on well-behaved problems: λ is bounded by
/// 10¹⁰⁰, and when the search direction stops being a descent direction (pᵀr ≤ 0,
/// possible with the Polak–Ribière-type β) SCG restarts from the steepest descent direction,
/// as Netlab's implementation does. A trial step whose error is not finite counts as a failed
/// step with comparison parameter Δ = −1, so λ grows and the next step is shorter.
#[derive(Debug, Clone)]
pub struct Scg {
    config: ScgConfig,
    state: Option<ScgState>,
}

/// The iterates of Algorithm 4.2, named as in the paper.
#[derive(Debug, Clone)]
struct ScgState {
    /// w_k.
    weights: DVector<f64>,
    /// E(w_k).
    error: f64,
    /// r_k = −E′(w_k), the steepest descent direction.
    r: DVector<f64>,
    /// p_k, the search direction.
    p: DVector<f64>,
    /// |p_k|².
    p_norm_squared: f64,
    /// λ_k.
    lambda: f64,
    /// λ̄_k: the part of λ already included in δ_k.
    lambda_bar: f64,
    /// δ_k = p_kᵀ s_k (+ scaling).
    delta: f64,
    /// Whether the last step reduced the error, so second-order information is stale.
    success: bool,
    /// Successful steps since the last restart.
    successes_since_restart: usize,
    restart_every: usize,
}

impl Scg {
    /// A solver with these settings.
    pub fn new(config: ScgConfig) -> Self {
        Self { config, state: None }
    }

    /// The settings.
    pub fn config(&self) -> &ScgConfig {
        &self.config
    }
}

impl ScgState {
    fn evaluation(&self) -> Evaluation {
        Evaluation { error: self.error, gradient_norm: self.r.norm() }
    }

    fn restart(&mut self) {
        self.p.copy_from(&self.r);
        self.p_norm_squared = self.p.norm_squared();
        self.successes_since_restart = 0;
        // A new direction needs new second-order information, with no scaling in it yet.
        self.success = true;
        self.lambda_bar = 0.0;
    }
}

impl Solver for Scg {
    fn init<M: Differentiable + ?Sized>(&mut self, model: &mut M, data: &Dataset) -> Result<Evaluation, TrainingError> {
        self.config.validate()?;
        model.check_inputs(data.n_inputs())?;
        let weights = model.parameters();
        let (error, gradient) = model.loss_and_gradient(data);
        let r = -gradient;
        let state = ScgState {
            p: r.clone(),
            p_norm_squared: r.norm_squared(),
            r,
            weights,
            error,
            lambda: self.config.lambda,
            lambda_bar: 0.0,
            delta: 0.0,
            success: true,
            successes_since_restart: 0,
            restart_every: self.config.restart_every.unwrap_or(model.n_parameters()).max(1),
        };
        let evaluation = state.evaluation();
        self.state = Some(state);
        Ok(evaluation)
    }

    fn step<M: Differentiable + ?Sized>(&mut self, model: &mut M, data: &Dataset) -> Result<Evaluation, TrainingError> {
        let Some(s) = self.state.as_mut() else {
            return self.init(model, data);
        };
        if s.r.norm_squared() == 0.0 {
            // Step 9: r = 0 is a stationary point; there is nowhere to go.
            return Ok(s.evaluation());
        }
        if !(s.p.dot(&s.r) > 0.0 && s.p_norm_squared.is_finite()) {
            s.restart();
        }

        // Step 2: second-order information, s_k ≈ (E′(w + σ_k p) − E′(w)) / σ_k.
        if s.success {
            let sigma = self.config.sigma / s.p_norm_squared.sqrt();
            model.set_parameters(&(&s.weights + sigma * &s.p))?;
            let (_, trial_gradient) = model.loss_and_gradient(data);
            // E′(w) = −r, so E′(w + σp) − E′(w) = trial_gradient + r.
            s.delta = s.p.dot(&(trial_gradient + &s.r)) / sigma;
            if !s.delta.is_finite() {
                model.set_parameters(&s.weights)?;
                // The executor knows the epoch and fills it in.
                return Err(TrainingError::NonFinite { epoch: 0 });
            }
        }
        // Step 3: scale δ.
        s.delta += (s.lambda - s.lambda_bar) * s.p_norm_squared;
        // Step 4: make the Hessian estimate positive definite.
        if s.delta <= 0.0 {
            s.lambda_bar = 2.0 * (s.lambda - s.delta / s.p_norm_squared);
            s.delta = -s.delta + s.lambda * s.p_norm_squared;
            s.lambda = s.lambda_bar;
        }
        // Step 5: step size.
        let mu = s.p.dot(&s.r);
        let alpha = mu / s.delta;
        // Step 6: comparison parameter Δ, the actual over the predicted reduction.
        let candidate = &s.weights + alpha * &s.p;
        model.set_parameters(&candidate)?;
        // The gradient costs little on top of the error, and step 7 needs it whenever the
        // step succeeds, which is the usual case.
        let (candidate_error, candidate_gradient) = model.loss_and_gradient(data);
        let comparison = if candidate_error.is_finite() && candidate_gradient.iter().all(|g| g.is_finite()) {
            2.0 * s.delta * (s.error - candidate_error) / (mu * mu)
        } else {
            -1.0
        };
        let old_p_norm_squared = s.p_norm_squared;
        // Step 7: accept the step if the error went down.
        if comparison >= 0.0 {
            let r_next = -candidate_gradient;
            s.weights = candidate;
            s.error = candidate_error;
            s.lambda_bar = 0.0;
            s.success = true;
            s.successes_since_restart += 1;
            if s.successes_since_restart >= s.restart_every {
                s.r = r_next;
                s.restart();
            } else {
                let beta = (r_next.norm_squared() - r_next.dot(&s.r)) / mu;
                s.p = &r_next + beta * &s.p;
                s.p_norm_squared = s.p.norm_squared();
                s.r = r_next;
            }
            if comparison >= 0.75 {
                s.lambda *= 0.25;
            }
        } else {
            s.lambda_bar = s.lambda;
            s.success = false;
        }
        // Step 8: raise the scale when the quadratic model predicted badly.
        if comparison < 0.25 {
            s.lambda = (s.lambda + s.delta * (1.0 - comparison) / old_p_norm_squared).min(MAX_LAMBDA);
        }
        model.set_parameters(&s.weights)?;
        Ok(s.evaluation())
    }
}

/// Plain batch gradient descent with a fixed learning rate η (Algorithm 4.1, Eq. 4.13): the
/// baseline SCG is measured against.
#[derive(Debug, Clone)]
pub struct GradientDescent {
    learning_rate: f64,
    weights: DVector<f64>,
    gradient: DVector<f64>,
}

impl GradientDescent {
    /// A solver with learning rate η.
    pub fn new(learning_rate: f64) -> Self {
        Self { learning_rate, weights: DVector::zeros(0), gradient: DVector::zeros(0) }
    }
}

impl Solver for GradientDescent {
    fn init<M: Differentiable + ?Sized>(&mut self, model: &mut M, data: &Dataset) -> Result<Evaluation, TrainingError> {
        if !(self.learning_rate.is_finite() && self.learning_rate > 0.0) {
            return Err(TrainingError::InvalidSetting(format!(
                "the learning rate must be positive, got {}",
                self.learning_rate
            )));
        }
        model.check_inputs(data.n_inputs())?;
        self.weights = model.parameters();
        let (error, gradient) = model.loss_and_gradient(data);
        self.gradient = gradient;
        Ok(Evaluation { error, gradient_norm: self.gradient.norm() })
    }

    fn step<M: Differentiable + ?Sized>(&mut self, model: &mut M, data: &Dataset) -> Result<Evaluation, TrainingError> {
        if self.weights.len() != model.n_parameters() {
            return self.init(model, data);
        }
        self.weights.axpy(-self.learning_rate, &self.gradient, 1.0);
        model.set_parameters(&self.weights)?;
        let (error, gradient) = model.loss_and_gradient(data);
        self.gradient = gradient;
        Ok(Evaluation { error, gradient_norm: self.gradient.norm() })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::network::mlp::Mlp;
    use crate::network::rbf::{Rbf, RbfConfig};
    use nalgebra::DMatrix;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// y = Xw: its error is a quadratic, on which conjugate gradient is exact.
    #[derive(Debug, Clone)]
    struct Linear {
        weights: DVector<f64>,
    }

    impl Differentiable for Linear {
        fn n_inputs(&self) -> usize {
            self.weights.len()
        }
        fn n_parameters(&self) -> usize {
            self.weights.len()
        }
        fn parameters(&self) -> DVector<f64> {
            self.weights.clone()
        }
        fn set_parameters(&mut self, parameters: &DVector<f64>) -> Result<(), ModelError> {
            self.weights.copy_from(parameters);
            Ok(())
        }
        fn predict(&self, inputs: &DMatrix<f64>) -> DVector<f64> {
            inputs * &self.weights
        }
        fn loss_and_gradient(&self, data: &Dataset) -> (f64, DVector<f64>) {
            let residual = self.predict(data.inputs()) - data.targets();
            let n = data.n_examples() as f64;
            (residual.norm_squared() / n, data.inputs().tr_mul(&residual) * (2.0 / n))
        }
    }

    fn uniform_inputs(n_examples: usize, n_inputs: usize, rng: &mut ChaCha8Rng) -> DMatrix<f64> {
        DMatrix::from_fn(n_examples, n_inputs, |_, _| rng.random_range(-1.0..1.0))
    }

    /// A smooth positive target of four inputs.
    fn smooth_data(n_examples: usize, seed: u64) -> Dataset {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let inputs = uniform_inputs(n_examples, 4, &mut rng);
        let targets = DVector::from_fn(n_examples, |i, _| {
            let x = inputs.row(i);
            1.5 + 0.5 * (2.0 * x[0]).sin() + 0.5 * x[1] * x[2] - 0.3 * x[3]
        });
        Dataset::new(inputs, targets).expect("finite examples")
    }

    fn noisy_data(seed: u64) -> Dataset {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let inputs = uniform_inputs(60, 3, &mut rng);
        let targets = DVector::from_fn(60, |_, _| rng.random_range(0.0..2.0));
        Dataset::new(inputs, targets).expect("finite examples")
    }

    fn mlp(n_inputs: usize, n_hidden: usize, seed: u64) -> Mlp {
        Mlp::new(n_inputs, n_hidden, &mut ChaCha8Rng::seed_from_u64(seed)).expect("valid sizes")
    }

    fn scg_train<M: Differentiable>(model: &mut M, data: &Dataset, stop: &StopConditions) -> TrainingReport {
        train(model, data, &mut Scg::new(ScgConfig::default()), stop, &mut NoObserver).expect("training runs")
    }

    #[test]
    fn scg_solves_a_quadratic_in_about_n_steps() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let inputs = uniform_inputs(30, 6, &mut rng);
        let true_weights = DVector::from_fn(6, |i, _| i as f64 - 2.5);
        let targets = &inputs * &true_weights;
        let data = Dataset::new(inputs, targets).expect("finite examples");
        let mut linear = Linear { weights: DVector::zeros(6) };
        let stop = StopConditions { max_epochs: 100, min_gradient: 1e-9, ..StopConditions::default() };
        let report = scg_train(&mut linear, &data, &stop);
        assert_eq!(report.stop_reason, StopReason::MinGradient, "{report:?}");
        assert!(report.epochs <= 3 * 6, "took {} epochs", report.epochs);
        assert!((&linear.weights - &true_weights).norm() < 1e-6);
    }

    #[test]
    fn scg_beats_gradient_descent_at_equal_epochs() {
        let data = smooth_data(200, 1);
        let epochs = 100;
        let stop = StopConditions { max_epochs: epochs, goal: 0.0, min_gradient: 0.0, max_time: None };
        let mut scg_model = mlp(4, 6, 2);
        let scg = scg_train(&mut scg_model, &data, &stop);
        assert_eq!(scg.epochs, epochs);
        // Gradient descent at its best learning rate of a wide grid, from the same start.
        let best_gd = [0.01, 0.03, 0.1, 0.3, 1.0, 3.0, 10.0]
            .into_iter()
            .map(|learning_rate| {
                let mut model = mlp(4, 6, 2);
                train(&mut model, &data, &mut GradientDescent::new(learning_rate), &stop, &mut NoObserver)
                    .map_or(f64::INFINITY, |report| report.final_error)
            })
            .fold(f64::INFINITY, f64::min);
        assert!(scg.final_error < 0.5 * best_gd, "SCG {} vs best gradient descent {best_gd}", scg.final_error);
    }

    #[test]
    fn mlp_fits_a_representable_function_on_held_out_data() {
        // The target is itself an MLP with 4 hidden units; the student has 8.
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        let mut teacher = mlp(5, 4, 5);
        let teacher_weights = DVector::from_fn(teacher.n_parameters(), |_, _| rng.random_range(-2.0..2.0));
        teacher.set_parameters(&teacher_weights).expect("right length");
        let inputs = uniform_inputs(600, 5, &mut rng);
        let targets = teacher.predict(&inputs);
        let all = Dataset::new(inputs, targets).expect("finite examples");
        let training = all.select(&(0..400).collect::<Vec<_>>()).expect("valid indices");
        let held_out = all.select(&(400..600).collect::<Vec<_>>()).expect("valid indices");

        let mut student = mlp(5, 8, 6);
        let stop = StopConditions { max_epochs: 1000, ..StopConditions::default() };
        let report = scg_train(&mut student, &training, &stop);
        let held_out_error = student.loss(&held_out);
        let variance = held_out.target_variance();
        assert!(
            held_out_error < 0.01 * variance,
            "held-out MSE {held_out_error} vs target variance {variance} ({report:?})"
        );
    }

    #[test]
    fn stops_at_max_epochs() {
        let data = noisy_data(1);
        let stop = StopConditions { max_epochs: 7, goal: 0.0, min_gradient: 0.0, max_time: None };
        let mut seen = Vec::new();
        let report =
            train(&mut mlp(3, 4, 1), &data, &mut Scg::new(ScgConfig::default()), &stop, &mut |progress: &Progress| {
                seen.push(progress.epoch)
            })
            .expect("training runs");
        assert_eq!(report.stop_reason, StopReason::MaxEpochs);
        assert_eq!(report.epochs, 7);
        assert_eq!(seen, (0..=7).collect::<Vec<_>>());
        assert!(report.final_error < report.initial_error);
    }

    #[test]
    fn stops_at_the_goal() {
        let data = smooth_data(100, 2);
        let mut model = mlp(4, 6, 3);
        let goal = 0.1 * model.loss(&data);
        let stop = StopConditions { max_epochs: 10_000, goal, min_gradient: 0.0, max_time: None };
        let report = scg_train(&mut model, &data, &stop);
        assert_eq!(report.stop_reason, StopReason::Goal);
        assert!(report.final_error <= goal && report.epochs < 10_000);
        assert!((model.loss(&data) - report.final_error).abs() < 1e-12);
    }

    #[test]
    fn stops_at_the_minimum_gradient() {
        let data = smooth_data(100, 3);
        let config = RbfConfig { n_centres: 8, ..RbfConfig::default() };
        let mut rbf = Rbf::from_inputs(data.inputs(), &config, &mut ChaCha8Rng::seed_from_u64(1)).expect("valid");
        let stop = StopConditions { max_epochs: 10_000, goal: 0.0, min_gradient: 1e-6, max_time: None };
        let report = scg_train(&mut rbf, &data, &stop);
        assert_eq!(report.stop_reason, StopReason::MinGradient, "{report:?}");
        assert!(report.gradient_norm <= 1e-6);
    }

    #[test]
    fn stops_at_the_maximum_time() {
        let data = noisy_data(2);
        let max_time = Duration::from_millis(30);
        let stop = StopConditions { max_epochs: u64::MAX, goal: 0.0, min_gradient: 0.0, max_time: Some(max_time) };
        let report = scg_train(&mut mlp(3, 10, 2), &data, &stop);
        assert_eq!(report.stop_reason, StopReason::MaxTime);
        assert!(report.elapsed >= max_time && report.epochs > 0);
    }

    #[test]
    fn training_is_deterministic() {
        let data = smooth_data(80, 4);
        let stop = StopConditions { max_epochs: 50, ..StopConditions::default() };
        let mut first = mlp(4, 5, 7);
        let mut second = mlp(4, 5, 7);
        scg_train(&mut first, &data, &stop);
        scg_train(&mut second, &data, &stop);
        let bits = |m: &Mlp| m.parameters().iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&first), bits(&second));
    }

    #[test]
    fn invalid_settings_and_widths_are_refused() {
        let data = noisy_data(3);
        let bad_goal = StopConditions { goal: f64::NAN, ..StopConditions::default() };
        let mut model = mlp(3, 2, 0);
        let mut scg = Scg::new(ScgConfig::default());
        assert!(matches!(
            train(&mut model, &data, &mut scg, &bad_goal, &mut NoObserver),
            Err(TrainingError::InvalidSetting(_))
        ));
        let mut bad_sigma = Scg::new(ScgConfig { sigma: 0.0, ..ScgConfig::default() });
        assert!(matches!(
            train(&mut model, &data, &mut bad_sigma, &StopConditions::default(), &mut NoObserver),
            Err(TrainingError::InvalidSetting(_))
        ));
        let mut too_wide = mlp(4, 2, 0);
        assert_eq!(
            train(&mut too_wide, &data, &mut scg, &StopConditions::default(), &mut NoObserver),
            Err(TrainingError::Model(ModelError::InputWidth { expected: 4, found: 3 }))
        );
    }
}
