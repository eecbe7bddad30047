//! What a trainer needs from a network: a flat parameter vector, batched prediction and the
//! mean squared error with its analytic gradient ([`Differentiable`]); and [`Model`], the
//! network kinds a distance network can hold.

use std::fmt;

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use super::dataset::{Dataset, SparseRows, mean_squared_error};
use super::matched::Matched;
use super::mlp::Mlp;
use super::rbf::Rbf;

/// Why a model was refused or could not be used on some inputs.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ModelError {
    /// A parameter vector of the wrong length.
    #[error("expected {expected} parameters, got {found}")]
    ParameterCount {
        /// The model's parameter count.
        expected: usize,
        /// The length given.
        found: usize,
    },
    /// Inputs of the wrong width.
    #[error("the network takes {expected} inputs, the examples have {found}")]
    InputWidth {
        /// The model's input width.
        expected: usize,
        /// The width given.
        found: usize,
    },
    /// A size that must be positive is zero.
    #[error("a network needs at least one {0}")]
    ZeroSize(&'static str),
    /// Stored weights whose shapes disagree.
    #[error("inconsistent network shape: {0}")]
    Shape(String),
    /// Stored weights that are NaN or infinite.
    #[error("the network has a NaN or infinite weight")]
    NonFinite,
}

/// A model with parameters `w` whose mean squared error E(w) on a [`Dataset`] has an analytic
/// gradient: what scaled conjugate gradient and gradient descent need.
///
/// E(w) = (1/n) Σᵢ (y(xᵢ; w) − tᵢ)², over the n examples of the data set.
pub trait Differentiable {
    /// The width of one input row.
    fn n_inputs(&self) -> usize;

    /// The number of parameters.
    fn n_parameters(&self) -> usize;

    /// All parameters as one flat vector (each model documents its order).
    fn parameters(&self) -> DVector<f64>;

    /// Replaces all parameters; the vector must have [`Differentiable::n_parameters`] entries.
    fn set_parameters(&mut self, parameters: &DVector<f64>) -> Result<(), ModelError>;

    /// The outputs for many inputs at once, one row per input.
    ///
    /// A row's output must not depend on the other rows of the batch, bit for bit: the
    /// planner asks for one state pair's distance in different successor sets and relies on
    /// getting the same value each time.
    ///
    /// # Panics
    ///
    /// If `inputs` does not have [`Differentiable::n_inputs`] columns; callers check with
    /// [`Differentiable::check_inputs`] once per data set rather than once per call.
    fn predict(&self, inputs: &DMatrix<f64>) -> DVector<f64>;

    /// The mean squared error E(w) and its gradient ∂E/∂w.
    ///
    /// # Panics
    ///
    /// As [`Differentiable::predict`], on a data set of the wrong width.
    fn loss_and_gradient(&self, data: &Dataset) -> (f64, DVector<f64>);

    /// The mean squared error alone, which a trial step needs without the gradient.
    ///
    /// # Panics
    ///
    /// As [`Differentiable::predict`], on a data set of the wrong width.
    fn loss(&self, data: &Dataset) -> f64 {
        mean_squared_error(&self.predict(data.inputs()), data.targets())
    }

    /// Whether inputs `n_inputs` wide fit the model.
    fn check_inputs(&self, n_inputs: usize) -> Result<(), ModelError> {
        if n_inputs == self.n_inputs() {
            Ok(())
        } else {
            Err(ModelError::InputWidth { expected: self.n_inputs(), found: n_inputs })
        }
    }
}

/// The kinds of network (§4.6.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ModelKind {
    /// Multilayer perceptron, one sigmoid hidden layer (§4.6.2.1).
    Mlp,
    /// Radial-basis-function network (§4.6.2.2).
    Rbf,
    /// The matched network: learned pair costs under the cheapest matching
    /// ([`crate::network::matched`]).
    Matched,
}

impl fmt::Display for ModelKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            ModelKind::Mlp => "mlp",
            ModelKind::Rbf => "rbf",
            ModelKind::Matched => "matched",
        })
    }
}

/// A network of either kind, as a distance network holds it and as it is stored.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum Model {
    /// A multilayer perceptron.
    Mlp(Mlp),
    /// A radial-basis-function network.
    Rbf(Rbf),
    /// A matched network.
    Matched(Matched),
}

impl Model {
    /// Which kind of network this is.
    pub fn kind(&self) -> ModelKind {
        match self {
            Model::Mlp(_) => ModelKind::Mlp,
            Model::Rbf(_) => ModelKind::Rbf,
            Model::Matched(_) => ModelKind::Matched,
        }
    }

    /// Hidden units (MLP) or centres (RBF).
    pub fn n_hidden(&self) -> usize {
        match self {
            Model::Mlp(mlp) => mlp.n_hidden(),
            Model::Rbf(rbf) => rbf.n_centres(),
            Model::Matched(matched) => matched.n_hidden(),
        }
    }

    fn as_differentiable(&self) -> &dyn Differentiable {
        match self {
            Model::Mlp(mlp) => mlp,
            Model::Rbf(rbf) => rbf,
            Model::Matched(matched) => matched,
        }
    }

    fn as_differentiable_mut(&mut self) -> &mut dyn Differentiable {
        match self {
            Model::Mlp(mlp) => mlp,
            Model::Rbf(rbf) => rbf,
            Model::Matched(matched) => matched,
        }
    }
}

impl Differentiable for Model {
    fn n_inputs(&self) -> usize {
        self.as_differentiable().n_inputs()
    }

    fn n_parameters(&self) -> usize {
        self.as_differentiable().n_parameters()
    }

    fn parameters(&self) -> DVector<f64> {
        self.as_differentiable().parameters()
    }

    fn set_parameters(&mut self, parameters: &DVector<f64>) -> Result<(), ModelError> {
        self.as_differentiable_mut().set_parameters(parameters)
    }

    fn predict(&self, inputs: &DMatrix<f64>) -> DVector<f64> {
        self.as_differentiable().predict(inputs)
    }

    fn loss_and_gradient(&self, data: &Dataset) -> (f64, DVector<f64>) {
        self.as_differentiable().loss_and_gradient(data)
    }

    fn loss(&self, data: &Dataset) -> f64 {
        self.as_differentiable().loss(data)
    }
}

impl From<Mlp> for Model {
    fn from(mlp: Mlp) -> Self {
        Model::Mlp(mlp)
    }
}

impl From<Matched> for Model {
    fn from(matched: Matched) -> Self {
        Model::Matched(matched)
    }
}

impl From<Rbf> for Model {
    fn from(rbf: Rbf) -> Self {
        Model::Rbf(rbf)
    }
}

/// The logistic sigmoid g(x) = 1 / (1 + e^−x) of Eq. 4.8, without overflow for large |x|.
///
/// Both halves need e^−|x| (e^−x for x ≥ 0, e^x below), so it is computed once and only the
/// numerator depends on the sign: the compiler can then select instead of branching, which
/// matters because training feeds it pre-activations of either sign in no predictable order.
/// The result is the same bit for bit as the two-branch form 1 / (1 + e^−x) and
/// e^x / (1 + e^x) that saved networks were trained with.
pub(crate) fn sigmoid(x: f64) -> f64 {
    let e = (-x.abs()).exp();
    let numerator = if x >= 0.0 { 1.0 } else { e };
    numerator / (1.0 + e)
}

/// softplus(x) = ln(1 + e^x): the output activation that keeps distances ≥ 0 for A*.
///
/// Its derivative is [`sigmoid`]. Written so that large |x| neither overflows nor loses the
/// small tail.
pub(crate) fn softplus(x: f64) -> f64 {
    x.max(0.0) + (-x.abs()).exp().ln_1p()
}

/// `weightsᵀ · inputsᵀ`: entry (j, i) is Σₖ inputs[i, k] · weights[k, j], the prediction
/// path's matrix product.
///
/// Every entry is summed in ascending k on its own, so a row's result is the same bit for
/// bit whatever batch it comes in; a general matrix product may sum in another order for
/// another batch size (nalgebra switches kernels for small matrices). Zero inputs are
/// skipped, which leaves every sum unchanged (weights are finite) and makes one-hot
/// state-pair encodings, mostly zeros, several times cheaper. Training uses plain matrix
/// products, where speed on large batches matters and a last-bit difference does not.
pub(crate) fn per_row_products(weights: &DMatrix<f64>, inputs: &DMatrix<f64>) -> DMatrix<f64> {
    let (n_rows, n_inputs) = inputs.shape();
    let n_outputs = weights.ncols();
    let mut products = DMatrix::zeros(n_outputs, n_rows);
    // Column-major storage: inputs[(i, k)] at i + k·n_rows, weights[(k, j)] at k + j·n_inputs.
    let (input_values, weight_values) = (inputs.as_slice(), weights.as_slice());
    let product_values = products.as_mut_slice();
    for k in 0..n_inputs {
        for (i, &input) in input_values[k * n_rows..(k + 1) * n_rows].iter().enumerate() {
            if input == 0.0 {
                continue;
            }
            let row_products = &mut product_values[i * n_outputs..(i + 1) * n_outputs];
            for (j, product) in row_products.iter_mut().enumerate() {
                *product += input * weight_values[k + j * n_inputs];
            }
        }
    }
    products
}

/// [`per_row_products`] for inputs given as their non-zero entries, with the weights stored
/// the other way round: `weights_by_input` is `n_outputs × n_inputs`, column k the weights
/// out of input k, so that each non-zero input adds one contiguous column.
///
/// Entry (j, i) is computed with the same operations in the same order as there (from 0,
/// adding input · weight over the non-zero inputs in ascending k), so the result is the same
/// bit for bit as `per_row_products(&weights_by_input.transpose(), dense inputs)`, and
/// training on sparse inputs sees exactly the hidden values that prediction computes.
///
/// The MLP's sparse gradient uses it too, with the deltas for weights and the inputs taken
/// column by column.
///
/// # Panics
///
/// If an input column is not below `weights_by_input.ncols()`.
pub(crate) fn sparse_per_row_products(weights_by_input: &DMatrix<f64>, inputs: &SparseRows) -> DMatrix<f64> {
    // One-hot inputs are all ones, and 1 · w is w exactly: dropping the multiplication there
    // saves a third of the inner loop's work and changes no bit.
    if inputs.all_ones() {
        sparse_products::<true>(weights_by_input, inputs)
    } else {
        sparse_products::<false>(weights_by_input, inputs)
    }
}

/// [`sparse_per_row_products`], with `ONES` telling whether every input is 1.
fn sparse_products<const ONES: bool>(weights_by_input: &DMatrix<f64>, inputs: &SparseRows) -> DMatrix<f64> {
    let n_outputs = weights_by_input.nrows();
    let mut products = DMatrix::zeros(n_outputs, inputs.n_rows());
    if n_outputs == 0 {
        return products;
    }
    let weights = weights_by_input.as_slice();
    for (row_products, (cols, vals)) in products.as_mut_slice().chunks_exact_mut(n_outputs).zip(inputs.rows()) {
        // Outputs in blocks small enough for their sums to stay in registers while the row's
        // inputs go by, rather than each input reading and writing every sum in memory.
        let mut start = 0;
        let mut wide = row_products.chunks_exact_mut(16);
        for block in &mut wide {
            sum_block::<16, ONES>(block, start, n_outputs, weights, cols, vals);
            start += block.len();
        }
        let mut medium = wide.into_remainder().chunks_exact_mut(8);
        for block in &mut medium {
            sum_block::<8, ONES>(block, start, n_outputs, weights, cols, vals);
            start += block.len();
        }
        let mut narrow = medium.into_remainder().chunks_exact_mut(4);
        for block in &mut narrow {
            sum_block::<4, ONES>(block, start, n_outputs, weights, cols, vals);
            start += block.len();
        }
        for block in narrow.into_remainder().chunks_exact_mut(1) {
            sum_block::<1, ONES>(block, start, n_outputs, weights, cols, vals);
            start += 1;
        }
    }
    products
}

/// One block of [`sparse_per_row_products`], `WIDTH` long (a constant, so that the sums can
/// live in registers): `block[j] = Σ input · weight(col, start + j)`, from 0 in input order.
#[inline(always)]
fn sum_block<const WIDTH: usize, const ONES: bool>(
    block: &mut [f64],
    start: usize,
    n_outputs: usize,
    weights: &[f64],
    cols: &[usize],
    vals: &[f64],
) {
    let mut sums = [0.0; WIDTH];
    for (&col, &input) in cols.iter().zip(vals) {
        let offset = col * n_outputs + start;
        for (sum, &weight) in sums.iter_mut().zip(&weights[offset..offset + WIDTH]) {
            *sum += if ONES { weight } else { input * weight };
        }
    }
    block.copy_from_slice(&sums);
}

/// Checks a stored parameter vector's length.
pub(crate) fn check_parameter_count(expected: usize, parameters: &DVector<f64>) -> Result<(), ModelError> {
    if parameters.len() == expected {
        Ok(())
    } else {
        Err(ModelError::ParameterCount { expected, found: parameters.len() })
    }
}

/// Test helpers shared by the models' gradient checks.
#[cfg(test)]
pub(crate) mod testing {
    use super::*;

    /// The largest relative error between the analytic gradient and central differences,
    /// measured on the whole vector: ‖g − g_fd‖ / max(‖g‖, ‖g_fd‖).
    pub(crate) fn gradient_relative_error<M: Differentiable>(model: &mut M, data: &Dataset) -> f64 {
        let step = 1e-6;
        let start = model.parameters();
        let (_, analytic) = model.loss_and_gradient(data);
        let mut numeric = DVector::zeros(start.len());
        for i in 0..start.len() {
            let mut shifted = start.clone();
            shifted[i] = start[i] + step;
            model.set_parameters(&shifted).expect("same length");
            let up = model.loss(data);
            shifted[i] = start[i] - step;
            model.set_parameters(&shifted).expect("same length");
            let down = model.loss(data);
            numeric[i] = (up - down) / (2.0 * step);
        }
        model.set_parameters(&start).expect("same length");
        (&analytic - &numeric).norm() / analytic.norm().max(numeric.norm())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn sparse_products_are_the_dense_products_bit_for_bit() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        // Mostly zeros, and the non-zero values not all 1 so that the multiplication counts.
        let inputs =
            DMatrix::from_fn(50, 30, |_, _| if rng.random_bool(0.1) { rng.random_range(-2.0..2.0) } else { 0.0 });
        let data = Dataset::new(inputs, DVector::zeros(50)).expect("finite examples");
        let weights = DMatrix::from_fn(30, 7, |_, _| rng.random_range(-1.0..1.0));
        let dense = per_row_products(&weights, data.inputs());
        let sparse =
            sparse_per_row_products(&weights.transpose(), data.sparse_inputs().expect("a tenth non-zero").by_row());
        let bits = |m: &DMatrix<f64>| m.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&sparse), bits(&dense));
    }

    #[test]
    fn sigmoid_is_the_two_branch_form_bit_for_bit() {
        let two_branch = |x: f64| {
            if x >= 0.0 {
                1.0 / (1.0 + (-x).exp())
            } else {
                let e = x.exp();
                e / (1.0 + e)
            }
        };
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let extremes = [0.0, -0.0, 1e-300, -1e-300, 36.0, -36.0, 745.0, -745.0, 800.0, -800.0, f64::MAX, f64::MIN];
        let random = (0..100_000).map(|_| rng.random_range(-40.0..40.0));
        for x in extremes.into_iter().chain([f64::INFINITY, f64::NEG_INFINITY]).chain(random) {
            assert_eq!(sigmoid(x).to_bits(), two_branch(x).to_bits(), "sigmoid({x:e})");
        }
    }

    #[test]
    fn activations_are_stable_at_the_extremes() {
        assert!((sigmoid(0.0) - 0.5).abs() < 1e-15);
        assert!(sigmoid(-800.0) >= 0.0 && sigmoid(-800.0) < 1e-300);
        assert!((sigmoid(800.0) - 1.0).abs() < 1e-15);
        assert!((softplus(0.0) - 2f64.ln()).abs() < 1e-15);
        assert!((softplus(800.0) - 800.0).abs() < 1e-12);
        assert!(softplus(-800.0) >= 0.0 && softplus(-800.0).is_finite());
        assert!((softplus(-30.0) - (-30f64).exp()).abs() < 1e-20);
    }
}
