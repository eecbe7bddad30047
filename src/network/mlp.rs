//! The multilayer perceptron of §4.6.2.1: one hidden layer of sigmoid units and a linear
//! output made non-negative with softplus, so that A* gets distances ≥ 0.
//!
//! y(x) = softplus(Σⱼ wⱼ · g(Σᵢ wᵢⱼ xᵢ + H_b,j) + O_b), with g the sigmoid (Eqs. 4.8–4.11).
//!
//! Inputs are the rows of a matrix, so a whole successor set is one matrix product. Training
//! on sparse inputs (one-hot state-pair encodings) uses the data set's sparse view instead:
//! a hidden pre-activation is then the sum of a few weight columns, and the input-weight
//! gradient collects only over the non-zero inputs.

use nalgebra::{DMatrix, DVector};
use rand::{Rng, RngExt};
use serde::{Deserialize, Serialize};

use super::dataset::{Dataset, SparseInputs, SparseRows, mean_squared_error};
use super::model::{
    Differentiable, ModelError, check_parameter_count, per_row_products, sigmoid, softplus, sparse_per_row_products,
};

/// A one-hidden-layer perceptron with a softplus output.
///
/// Parameter order (for [`Differentiable::parameters`]): the input weights hidden unit by
/// hidden unit (`n_inputs` weights into unit 0, then into unit 1, …), the hidden biases, the
/// output weights, the output bias: `n_hidden · (n_inputs + 2) + 1` in all.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "MlpFile", into = "MlpFile")]
pub struct Mlp {
    /// `n_inputs × n_hidden`: column j holds the weights into hidden unit j, so that the
    /// hidden pre-activations of a batch are one product `inputs · input_weights`.
    input_weights: DMatrix<f64>,
    hidden_biases: DVector<f64>,
    output_weights: DVector<f64>,
    output_bias: f64,
}

/// The stored form of an [`Mlp`]: explicit sizes and one weight list per hidden unit.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct MlpFile {
    n_inputs: usize,
    n_hidden: usize,
    /// One row per hidden unit, `n_inputs` long.
    input_weights: Vec<Vec<f64>>,
    hidden_biases: Vec<f64>,
    output_weights: Vec<f64>,
    output_bias: f64,
}

impl Mlp {
    /// A perceptron with random weights drawn from `rng`.
    ///
    /// Input weights and hidden biases are uniform in ±1/√n_inputs and output weights in
    /// ±1/√n_hidden, so hidden units start in the sigmoid's sensitive range whatever the
    /// input width; the report found plain random weights as good as Nguyen–Widrow
    /// (§4.6.4). The output bias starts at 0.
    pub fn new<R: Rng + ?Sized>(n_inputs: usize, n_hidden: usize, rng: &mut R) -> Result<Self, ModelError> {
        if n_inputs == 0 {
            return Err(ModelError::ZeroSize("input"));
        }
        if n_hidden == 0 {
            return Err(ModelError::ZeroSize("hidden unit"));
        }
        let input_scale = 1.0 / (n_inputs as f64).sqrt();
        let output_scale = 1.0 / (n_hidden as f64).sqrt();
        let input_weights = DMatrix::from_fn(n_inputs, n_hidden, |_, _| rng.random_range(-input_scale..input_scale));
        let hidden_biases = DVector::from_fn(n_hidden, |_, _| rng.random_range(-input_scale..input_scale));
        let output_weights = DVector::from_fn(n_hidden, |_, _| rng.random_range(-output_scale..output_scale));
        Ok(Self { input_weights, hidden_biases, output_weights, output_bias: 0.0 })
    }

    /// The number of hidden units.
    pub fn n_hidden(&self) -> usize {
        self.hidden_biases.len()
    }

    /// Hidden activations g(H_x) for dense training: one row per input, one column per hidden
    /// unit.
    fn hidden(&self, inputs: &DMatrix<f64>) -> DMatrix<f64> {
        let mut hidden = inputs * &self.input_weights;
        for (mut column, bias) in hidden.column_iter_mut().zip(self.hidden_biases.iter()) {
            column.apply(|v| *v = sigmoid(*v + bias));
        }
        hidden
    }

    /// Output pre-activations z for a batch of hidden activations, one row per input.
    fn output_net(&self, hidden: &DMatrix<f64>) -> DVector<f64> {
        let mut net = hidden * &self.output_weights;
        net.add_scalar_mut(self.output_bias);
        net
    }

    /// Applies the hidden biases and the sigmoid to pre-activations with one column per
    /// input, as prediction lays them out.
    fn activate_columns(&self, hidden: &mut DMatrix<f64>) {
        for mut unit_outputs in hidden.column_iter_mut() {
            for (v, bias) in unit_outputs.iter_mut().zip(self.hidden_biases.iter()) {
                *v = sigmoid(*v + bias);
            }
        }
    }

    /// Output pre-activations z for hidden activations with one column per input.
    fn column_output_net(&self, hidden: &DMatrix<f64>) -> DVector<f64> {
        let mut net = hidden.tr_mul(&self.output_weights);
        net.add_scalar_mut(self.output_bias);
        net
    }

    /// Hidden activations of sparse inputs, one column per input: the same bits as
    /// [`Differentiable::predict`] computes for the dense rows.
    fn sparse_hidden(&self, inputs: &SparseRows) -> DMatrix<f64> {
        let mut hidden = sparse_per_row_products(&self.input_weights.transpose(), inputs);
        self.activate_columns(&mut hidden);
        hidden
    }

    /// Panics unless the data set has as many inputs as the network, which the sparse path
    /// would otherwise not notice.
    fn assert_fits(&self, data: &Dataset) {
        assert_eq!(data.n_inputs(), self.n_inputs(), "the network takes {} inputs", self.n_inputs());
    }

    /// E(w) and ∂E/∂w through dense matrix products: fast on dense inputs, and the reference
    /// the sparse path is tested against.
    fn dense_loss_and_gradient(&self, data: &Dataset) -> (f64, DVector<f64>) {
        let n_examples = data.n_examples() as f64;
        let hidden = self.hidden(data.inputs());
        let net = self.output_net(&hidden);
        // δᵢ = ∂E/∂zᵢ = 2 (yᵢ − tᵢ) / n · softplus′(zᵢ), and softplus′ is the sigmoid.
        let mut loss = 0.0;
        let output_delta = DVector::from_fn(net.len(), |i, _| {
            let residual = softplus(net[i]) - data.targets()[i];
            loss += residual * residual;
            2.0 * residual / n_examples * sigmoid(net[i])
        });
        loss /= n_examples;

        let output_weight_gradient = hidden.tr_mul(&output_delta);
        let output_bias_gradient = output_delta.sum();
        // Back through the output weights and the sigmoid: g′ = g (1 − g).
        let mut hidden_delta = &output_delta * self.output_weights.transpose();
        hidden_delta.zip_apply(&hidden, |delta, activation| *delta *= activation * (1.0 - activation));
        let input_weight_gradient = data.inputs_transposed() * &hidden_delta;
        let hidden_bias_gradient = hidden_delta.row_sum();

        let gradient = self.pack_gradient(
            input_weight_gradient.as_slice(),
            hidden_bias_gradient.as_slice(),
            output_weight_gradient.as_slice(),
            output_bias_gradient,
        );
        (loss, gradient)
    }

    /// A gradient in parameter order: input weights, hidden biases, output weights, output bias.
    ///
    /// Slices copied one after the other: a chain of iterators collected element by element
    /// cost a tenth of all training time.
    fn pack_gradient(
        &self,
        input_weights: &[f64],
        hidden_biases: &[f64],
        output_weights: &[f64],
        output_bias: f64,
    ) -> DVector<f64> {
        let mut all = Vec::with_capacity(self.n_parameters());
        all.extend_from_slice(input_weights);
        all.extend_from_slice(hidden_biases);
        all.extend_from_slice(output_weights);
        all.push(output_bias);
        assert_eq!(all.len(), self.n_parameters(), "a gradient of every parameter");
        DVector::from_vec(all)
    }

    /// E(w) and ∂E/∂w visiting only the non-zero inputs.
    ///
    /// The forward pass is prediction's, bit for bit, so the loss equals [`Differentiable::loss`]
    /// exactly. The input-weight gradient ∂E/∂w_kj = Σᵢ x_ik δ_ij is then a sum over the
    /// examples in which input k is on, which is the forward pass's sparse product again with
    /// the deltas in place of the weights and the inputs taken column by column; that keeps
    /// the sums in registers instead of adding each example into memory.
    fn sparse_loss_and_gradient(&self, data: &Dataset, inputs: &SparseInputs) -> (f64, DVector<f64>) {
        let n_hidden = self.n_hidden();
        let n_examples = data.n_examples() as f64;
        let hidden = self.sparse_hidden(inputs.by_row());
        let net = self.column_output_net(&hidden);
        let predictions = net.map(softplus);
        let loss = mean_squared_error(&predictions, data.targets());

        let mut hidden_bias_gradient = vec![0.0; n_hidden];
        let mut output_weight_gradient = vec![0.0; n_hidden];
        let mut output_bias_gradient = 0.0;
        // One column per example, as `hidden`.
        let mut hidden_delta = DMatrix::<f64>::zeros(n_hidden, data.n_examples());
        let examples =
            hidden.as_slice().chunks_exact(n_hidden).zip(hidden_delta.as_mut_slice().chunks_exact_mut(n_hidden));
        let outputs = predictions.iter().zip(net.iter()).zip(data.targets().iter());
        for ((activations, deltas), ((prediction, net), target)) in examples.zip(outputs) {
            // The same expressions as the dense path, so the two differ only in summation order.
            let residual = prediction - target;
            let output_delta = 2.0 * residual / n_examples * sigmoid(*net);
            output_bias_gradient += output_delta;
            let units = deltas
                .iter_mut()
                .zip(activations)
                .zip(self.output_weights.as_slice())
                .zip(output_weight_gradient.iter_mut().zip(hidden_bias_gradient.iter_mut()));
            for (((delta, &activation), &output_weight), (output_weight_gradient, hidden_bias_gradient)) in units {
                *output_weight_gradient += output_delta * activation;
                *delta = output_delta * output_weight * (activation * (1.0 - activation));
                *hidden_bias_gradient += *delta;
            }
        }
        // n_hidden × n_inputs, column k the gradient of the weights out of input k; transposed
        // it is in the parameter order, the weights into hidden unit 0 first.
        let input_weight_gradient = sparse_per_row_products(&hidden_delta, inputs.by_column()).transpose();

        let gradient = self.pack_gradient(
            input_weight_gradient.as_slice(),
            &hidden_bias_gradient,
            &output_weight_gradient,
            output_bias_gradient,
        );
        (loss, gradient)
    }
}

impl Differentiable for Mlp {
    fn n_inputs(&self) -> usize {
        self.input_weights.nrows()
    }

    fn n_parameters(&self) -> usize {
        self.n_hidden() * (self.n_inputs() + 2) + 1
    }

    fn parameters(&self) -> DVector<f64> {
        let values = self
            .input_weights
            .iter()
            .chain(self.hidden_biases.iter())
            .chain(self.output_weights.iter())
            .chain(std::iter::once(&self.output_bias));
        DVector::from_iterator(self.n_parameters(), values.copied())
    }

    fn set_parameters(&mut self, parameters: &DVector<f64>) -> Result<(), ModelError> {
        check_parameter_count(self.n_parameters(), parameters)?;
        let (n_weights, n_hidden) = (self.input_weights.len(), self.n_hidden());
        self.input_weights.as_mut_slice().copy_from_slice(&parameters.as_slice()[..n_weights]);
        self.hidden_biases.copy_from(&parameters.rows(n_weights, n_hidden));
        self.output_weights.copy_from(&parameters.rows(n_weights + n_hidden, n_hidden));
        self.output_bias = parameters[parameters.len() - 1];
        Ok(())
    }

    fn predict(&self, inputs: &DMatrix<f64>) -> DVector<f64> {
        // One column per input, every entry its own dot product (see `per_row_products`).
        let mut hidden = per_row_products(&self.input_weights, inputs);
        self.activate_columns(&mut hidden);
        let mut output = self.column_output_net(&hidden);
        output.apply(|v| *v = softplus(*v));
        output
    }

    fn loss_and_gradient(&self, data: &Dataset) -> (f64, DVector<f64>) {
        match data.sparse_inputs() {
            Some(inputs) => {
                self.assert_fits(data);
                self.sparse_loss_and_gradient(data, inputs)
            }
            None => self.dense_loss_and_gradient(data),
        }
    }

    fn loss(&self, data: &Dataset) -> f64 {
        let predictions = match data.sparse_inputs() {
            Some(inputs) => {
                self.assert_fits(data);
                self.column_output_net(&self.sparse_hidden(inputs.by_row())).map(softplus)
            }
            None => self.predict(data.inputs()),
        };
        mean_squared_error(&predictions, data.targets())
    }
}

impl TryFrom<MlpFile> for Mlp {
    type Error = ModelError;

    fn try_from(file: MlpFile) -> Result<Self, Self::Error> {
        if file.n_inputs == 0 {
            return Err(ModelError::ZeroSize("input"));
        }
        if file.n_hidden == 0 {
            return Err(ModelError::ZeroSize("hidden unit"));
        }
        let sizes_agree = file.input_weights.len() == file.n_hidden
            && file.input_weights.iter().all(|unit| unit.len() == file.n_inputs)
            && file.hidden_biases.len() == file.n_hidden
            && file.output_weights.len() == file.n_hidden;
        if !sizes_agree {
            return Err(ModelError::Shape(format!(
                "an MLP with {} inputs and {} hidden units needs {} weight rows of {} and {} biases and output weights",
                file.n_inputs, file.n_hidden, file.n_hidden, file.n_inputs, file.n_hidden
            )));
        }
        let all_finite = file
            .input_weights
            .iter()
            .flatten()
            .chain(&file.hidden_biases)
            .chain(&file.output_weights)
            .all(|v| v.is_finite())
            && file.output_bias.is_finite();
        if !all_finite {
            return Err(ModelError::NonFinite);
        }
        Ok(Self {
            input_weights: DMatrix::from_fn(file.n_inputs, file.n_hidden, |input, unit| {
                file.input_weights[unit][input]
            }),
            hidden_biases: DVector::from_vec(file.hidden_biases),
            output_weights: DVector::from_vec(file.output_weights),
            output_bias: file.output_bias,
        })
    }
}

impl From<Mlp> for MlpFile {
    fn from(mlp: Mlp) -> Self {
        Self {
            n_inputs: mlp.n_inputs(),
            n_hidden: mlp.n_hidden(),
            input_weights: mlp.input_weights.column_iter().map(|unit| unit.iter().copied().collect()).collect(),
            hidden_biases: mlp.hidden_biases.as_slice().to_vec(),
            output_weights: mlp.output_weights.as_slice().to_vec(),
            output_bias: mlp.output_bias,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::network::model::testing::gradient_relative_error;
    use crate::network::scg::{NoObserver, Scg, ScgConfig, StopConditions, train};
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn random_data(n_examples: usize, n_inputs: usize, seed: u64) -> Dataset {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let inputs = DMatrix::from_fn(n_examples, n_inputs, |_, _| rng.random_range(-1.0..1.0));
        let targets = DVector::from_fn(n_examples, |_, _| rng.random_range(0.0..3.0));
        Dataset::new(inputs, targets).expect("finite random examples")
    }

    /// Rows with `n_ones` ones at distinct random columns, like state-pair encodings, and a
    /// target that depends on where they are.
    fn one_hot_data(n_examples: usize, n_inputs: usize, n_ones: usize, seed: u64) -> Dataset {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut inputs = DMatrix::zeros(n_examples, n_inputs);
        for row in 0..n_examples {
            let mut placed = 0;
            while placed < n_ones {
                let col = rng.random_range(0..n_inputs);
                if inputs[(row, col)] == 0.0 {
                    inputs[(row, col)] = 1.0;
                    placed += 1;
                }
            }
        }
        let targets = DVector::from_fn(n_examples, |row, _| {
            inputs.row(row).iter().take(n_inputs / 3).sum::<f64>() + rng.random_range(0.0..0.5)
        });
        Dataset::new(inputs, targets).expect("finite examples")
    }

    /// Mostly zeros, the rest not 1, so that the sparse path's multiplications count.
    fn sparse_valued_data(n_examples: usize, n_inputs: usize, seed: u64) -> Dataset {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let inputs = DMatrix::from_fn(n_examples, n_inputs, |_, _| {
            if rng.random_bool(0.1) { rng.random_range(-2.0..2.0) } else { 0.0 }
        });
        let targets = DVector::from_fn(n_examples, |_, _| rng.random_range(0.0..3.0));
        Dataset::new(inputs, targets).expect("finite examples")
    }

    fn relative_difference(a: &DVector<f64>, b: &DVector<f64>) -> f64 {
        (a - b).norm() / a.norm().max(b.norm())
    }

    #[test]
    fn sparse_and_dense_paths_give_the_same_loss_and_gradient() {
        for (data, n_hidden) in [(one_hot_data(500, 138, 13, 1), 20), (sparse_valued_data(200, 40, 2), 6)] {
            let sparse = data.sparse_inputs().expect("sparse inputs get a sparse view");
            for seed in 0..4 {
                let mut rng = ChaCha8Rng::seed_from_u64(seed);
                let mut mlp = Mlp::new(data.n_inputs(), n_hidden, &mut rng).expect("valid sizes");
                if seed >= 2 {
                    // Far from the initial scale, with saturated units.
                    let weights = DVector::from_fn(mlp.n_parameters(), |_, _| rng.random_range(-3.0..3.0));
                    mlp.set_parameters(&weights).expect("right length");
                }
                let (dense_loss, dense_gradient) = mlp.dense_loss_and_gradient(&data);
                let (sparse_loss, sparse_gradient) = mlp.sparse_loss_and_gradient(&data, sparse);
                assert!((sparse_loss - dense_loss).abs() <= 1e-12 * dense_loss, "{sparse_loss} vs {dense_loss}");
                let difference = relative_difference(&sparse_gradient, &dense_gradient);
                assert!(difference <= 1e-12, "relative gradient difference {difference:e} with seed {seed}");
                // Entry by entry too, relative to the largest entry: no parameter is off.
                let scale = dense_gradient.amax();
                for (i, (s, d)) in sparse_gradient.iter().zip(dense_gradient.iter()).enumerate() {
                    assert!((s - d).abs() <= 1e-12 * scale, "parameter {i}: {s} vs {d}");
                }
                // The trait method takes the sparse path on these data.
                let (loss, gradient) = mlp.loss_and_gradient(&data);
                assert_eq!(loss.to_bits(), sparse_loss.to_bits());
                assert_eq!(gradient, sparse_gradient);
            }
        }
    }

    #[test]
    fn sparse_loss_is_the_error_of_the_predictions_bit_for_bit() {
        let data = one_hot_data(300, 138, 14, 3);
        let mlp = Mlp::new(138, 20, &mut ChaCha8Rng::seed_from_u64(4)).expect("valid sizes");
        let predicted = mean_squared_error(&mlp.predict(data.inputs()), data.targets());
        assert_eq!(mlp.loss(&data).to_bits(), predicted.to_bits());
        assert_eq!(mlp.loss_and_gradient(&data).0.to_bits(), predicted.to_bits());
    }

    /// An MLP with random weights well away from the initial scale, so that gradient checks
    /// cover saturated and non-saturated units alike.
    fn mlp_with_large_random_weights(n_inputs: usize, n_hidden: usize, seed: u64) -> Mlp {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut mlp = Mlp::new(n_inputs, n_hidden, &mut rng).expect("valid sizes");
        let weights = DVector::from_fn(mlp.n_parameters(), |_, _| rng.random_range(-2.0..2.0));
        mlp.set_parameters(&weights).expect("right length");
        mlp
    }

    #[test]
    fn gradient_matches_central_differences_on_sparse_inputs() {
        for (seed, data) in [one_hot_data(40, 30, 4, 5), sparse_valued_data(40, 30, 6)].into_iter().enumerate() {
            assert!(data.sparse_inputs().is_some());
            let mut mlp = mlp_with_large_random_weights(30, 5, seed as u64);
            let error = gradient_relative_error(&mut mlp, &data);
            assert!(error < 1e-5, "relative gradient error {error:e} on data set {seed}");
        }
    }

    #[test]
    fn training_on_sparse_inputs_is_deterministic() {
        let data = one_hot_data(200, 138, 13, 7);
        let stop = StopConditions { max_epochs: 30, goal: 0.0, min_gradient: 0.0, max_time: None };
        let trained = || {
            let mut mlp = Mlp::new(138, 20, &mut ChaCha8Rng::seed_from_u64(8)).expect("valid sizes");
            let report =
                train(&mut mlp, &data, &mut Scg::new(ScgConfig::default()), &stop, &mut NoObserver).expect("trains");
            assert!(report.final_error < report.initial_error);
            mlp.parameters().iter().map(|v| v.to_bits()).collect::<Vec<_>>()
        };
        assert_eq!(trained(), trained());
    }

    #[test]
    fn gradient_matches_central_differences() {
        let data = random_data(40, 6, 1);
        for seed in 0..5 {
            let mut mlp = mlp_with_large_random_weights(6, 4, seed);
            let error = gradient_relative_error(&mut mlp, &data);
            assert!(error < 1e-5, "relative gradient error {error:e} with seed {seed}");
        }
    }

    #[test]
    fn loss_agrees_with_loss_and_gradient_and_outputs_are_non_negative() {
        let data = random_data(25, 3, 2);
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mlp = Mlp::new(3, 5, &mut rng).expect("valid sizes");
        let (loss, _) = mlp.loss_and_gradient(&data);
        assert!((loss - mlp.loss(&data)).abs() < 1e-12);
        assert!(mlp.predict(data.inputs()).iter().all(|y| *y >= 0.0 && y.is_finite()));
    }

    #[test]
    fn batched_forward_pass_equals_one_row_at_a_time() {
        let data = random_data(70, 4, 4);
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mlp = Mlp::new(4, 3, &mut rng).expect("valid sizes");
        let batch = mlp.predict(data.inputs());
        for row in 0..data.n_examples() {
            let single = mlp.predict(&data.inputs().rows(row, 1).into_owned());
            assert_eq!(single[0].to_bits(), batch[row].to_bits(), "row {row}");
        }
        // The training path computes the same outputs, up to rounding.
        let (loss, _) = mlp.loss_and_gradient(&data);
        assert!((loss - mlp.loss(&data)).abs() < 1e-12);
    }

    #[test]
    fn parameters_round_trip_in_the_documented_order() {
        let mut rng = ChaCha8Rng::seed_from_u64(6);
        let mut mlp = Mlp::new(3, 2, &mut rng).expect("valid sizes");
        assert_eq!(mlp.n_parameters(), 2 * (3 + 2) + 1);
        let ordered = DVector::from_fn(mlp.n_parameters(), |i, _| i as f64);
        mlp.set_parameters(&ordered).expect("right length");
        assert_eq!(mlp.parameters(), ordered);
        // weights into hidden unit 1 are parameters 3, 4, 5; its bias is parameter 7
        assert_eq!(mlp.input_weights.column(1).as_slice(), &[3.0, 4.0, 5.0]);
        assert!((mlp.hidden_biases[1] - 7.0).abs() < 1e-15);
        assert!((mlp.output_bias - 10.0).abs() < 1e-15);
        assert_eq!(mlp.set_parameters(&DVector::zeros(3)), Err(ModelError::ParameterCount { expected: 11, found: 3 }));
    }

    #[test]
    fn same_seed_same_weights() {
        let first = Mlp::new(7, 5, &mut ChaCha8Rng::seed_from_u64(9)).expect("valid sizes");
        let second = Mlp::new(7, 5, &mut ChaCha8Rng::seed_from_u64(9)).expect("valid sizes");
        let other = Mlp::new(7, 5, &mut ChaCha8Rng::seed_from_u64(10)).expect("valid sizes");
        let bits = |mlp: &Mlp| mlp.parameters().iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&first), bits(&second));
        assert_ne!(bits(&first), bits(&other));
    }

    #[test]
    fn json_round_trip_is_exact_and_shapes_are_checked() {
        let mlp = Mlp::new(4, 3, &mut ChaCha8Rng::seed_from_u64(11)).expect("valid sizes");
        let json = serde_json::to_string(&mlp).expect("serialisable");
        let back: Mlp = serde_json::from_str(&json).expect("valid");
        let bits = |mlp: &Mlp| mlp.parameters().iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&back), bits(&mlp));
        let mut value: serde_json::Value = serde_json::from_str(&json).expect("valid JSON");
        value["n_hidden"] = serde_json::json!(2);
        let error = serde_json::from_value::<Mlp>(value).expect_err("shape mismatch");
        assert!(error.to_string().contains("inconsistent network shape"), "{error}");
    }

    #[test]
    fn zero_sizes_are_refused() {
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        assert_eq!(Mlp::new(3, 0, &mut rng), Err(ModelError::ZeroSize("hidden unit")));
        assert_eq!(Mlp::new(0, 3, &mut rng), Err(ModelError::ZeroSize("input")));
    }
}
