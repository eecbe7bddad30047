//! The radial-basis-function network of §4.6.2.2, the configurable alternative to the MLP.
//!
//! Training has the report's two phases. Unsupervised: k-means (seeded k-means++ start, then
//! Lloyd iterations) places the centres µⱼ on the examples' inputs, and each width σⱼ is the
//! mean distance from µⱼ to its nearest other centres. Supervised: the linear output layer is
//! fitted by the same trainer as the MLP; only the output weights and bias are parameters.
//!
//! y(x) = softplus(Σⱼ wⱼ · exp(−|x − µⱼ|² / 2σⱼ²) + b), softplus keeping distances ≥ 0.

use nalgebra::{DMatrix, DVector};
use rand::{Rng, RngExt};
use serde::{Deserialize, Serialize};

use super::dataset::Dataset;
use super::model::{Differentiable, ModelError, check_parameter_count, per_row_products, sigmoid, softplus};

/// The smallest width a unit gets, so that a Gaussian never collapses to a point.
const MIN_WIDTH: f64 = 1e-6;

/// How to place the centres and widths of an RBF network.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct RbfConfig {
    /// The number of centres (hidden units) wanted; fewer are used when the examples have
    /// fewer distinct inputs.
    pub n_centres: usize,
    /// A centre's width is its mean distance to this many nearest other centres.
    pub neighbours: usize,
    /// Upper bound on Lloyd iterations; k-means stops earlier once no assignment changes.
    pub max_iterations: usize,
}

impl Default for RbfConfig {
    fn default() -> Self {
        Self { n_centres: 20, neighbours: 2, max_iterations: 100 }
    }
}

/// A Gaussian RBF network with a softplus output.
///
/// Parameter order (for [`Differentiable::parameters`]): the output weights, one per centre,
/// then the output bias. Centres and widths are fixed by [`Rbf::from_inputs`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RbfFile", into = "RbfFile")]
pub struct Rbf {
    /// `n_inputs × n_centres`: column j is centre µⱼ, so that the cross terms x·µⱼ of a batch
    /// are one product `inputs · centres`.
    centres: DMatrix<f64>,
    /// |µⱼ|², kept to expand |x − µ|² = |x|² − 2 x·µ + |µ|².
    centre_norms: DVector<f64>,
    widths: DVector<f64>,
    output_weights: DVector<f64>,
    output_bias: f64,
}

/// The stored form of an [`Rbf`].
#[derive(Debug, Clone, Serialize, Deserialize)]
struct RbfFile {
    n_inputs: usize,
    n_centres: usize,
    /// One row per centre, `n_inputs` long.
    centres: Vec<Vec<f64>>,
    widths: Vec<f64>,
    output_weights: Vec<f64>,
    output_bias: f64,
}

impl Rbf {
    /// Places centres and widths on the rows of `inputs` (the unsupervised phase); the output
    /// layer starts at zero.
    pub fn from_inputs<R: Rng + ?Sized>(
        inputs: &DMatrix<f64>,
        config: &RbfConfig,
        rng: &mut R,
    ) -> Result<Self, ModelError> {
        if inputs.ncols() == 0 {
            return Err(ModelError::ZeroSize("input"));
        }
        if inputs.nrows() == 0 {
            return Err(ModelError::ZeroSize("example"));
        }
        if config.n_centres == 0 {
            return Err(ModelError::ZeroSize("centre"));
        }
        let centres = k_means(inputs, config.n_centres, config.max_iterations, rng);
        let widths = nearest_neighbour_widths(inputs, &centres, config.neighbours);
        Ok(Self::with_centres(centres, widths, DVector::zeros(0), 0.0))
    }

    fn with_centres(
        centres: DMatrix<f64>,
        widths: DVector<f64>,
        output_weights: DVector<f64>,
        output_bias: f64,
    ) -> Self {
        let output_weights = if output_weights.is_empty() { DVector::zeros(centres.ncols()) } else { output_weights };
        let centre_norms = DVector::from_iterator(centres.ncols(), centres.column_iter().map(|c| c.norm_squared()));
        Self { centres, centre_norms, widths, output_weights, output_bias }
    }

    /// The number of centres.
    pub fn n_centres(&self) -> usize {
        self.centres.ncols()
    }

    /// The centres, one per column.
    pub fn centres(&self) -> &DMatrix<f64> {
        &self.centres
    }

    /// The widths σⱼ, one per centre.
    pub fn widths(&self) -> &DVector<f64> {
        &self.widths
    }

    /// Gaussian activations for training: one row per input, one column per centre.
    fn activations(&self, inputs: &DMatrix<f64>) -> DMatrix<f64> {
        let mut activations = inputs * &self.centres;
        let input_norms: Vec<f64> = inputs.row_iter().map(|row| row.norm_squared()).collect();
        for (j, mut column) in activations.column_iter_mut().enumerate() {
            for (cross, input_norm) in column.iter_mut().zip(&input_norms) {
                *cross = self.gaussian(j, *input_norm, *cross);
            }
        }
        activations
    }

    /// exp(−|x − µⱼ|² / 2σⱼ²) from |x|² and x·µⱼ.
    fn gaussian(&self, centre: usize, input_norm: f64, cross: f64) -> f64 {
        // Rounding can push the expanded square slightly below zero.
        let squared_distance = (input_norm - 2.0 * cross + self.centre_norms[centre]).max(0.0);
        let width = self.widths[centre];
        (-squared_distance / (2.0 * width * width)).exp()
    }

    fn output_net(&self, activations: &DMatrix<f64>) -> DVector<f64> {
        let mut net = activations * &self.output_weights;
        net.add_scalar_mut(self.output_bias);
        net
    }
}

impl Differentiable for Rbf {
    fn n_inputs(&self) -> usize {
        self.centres.nrows()
    }

    fn n_parameters(&self) -> usize {
        self.n_centres() + 1
    }

    fn parameters(&self) -> DVector<f64> {
        let values = self.output_weights.iter().chain(std::iter::once(&self.output_bias));
        DVector::from_iterator(self.n_parameters(), values.copied())
    }

    fn set_parameters(&mut self, parameters: &DVector<f64>) -> Result<(), ModelError> {
        check_parameter_count(self.n_parameters(), parameters)?;
        self.output_weights.copy_from(&parameters.rows(0, self.n_centres()));
        self.output_bias = parameters[self.n_centres()];
        Ok(())
    }

    fn predict(&self, inputs: &DMatrix<f64>) -> DVector<f64> {
        // One column per input, every entry its own dot product (see `per_row_products`).
        let mut activations = per_row_products(&self.centres, inputs);
        for (mut column, input) in activations.column_iter_mut().zip(inputs.row_iter()) {
            let input_norm = input.norm_squared();
            for (j, cross) in column.iter_mut().enumerate() {
                *cross = self.gaussian(j, input_norm, *cross);
            }
        }
        let mut output = activations.tr_mul(&self.output_weights);
        output.apply(|v| *v = softplus(*v + self.output_bias));
        output
    }

    fn loss_and_gradient(&self, data: &Dataset) -> (f64, DVector<f64>) {
        let n_examples = data.n_examples() as f64;
        let activations = self.activations(data.inputs());
        let net = self.output_net(&activations);
        let mut loss = 0.0;
        let delta = DVector::from_fn(net.len(), |i, _| {
            let residual = softplus(net[i]) - data.targets()[i];
            loss += residual * residual;
            2.0 * residual / n_examples * sigmoid(net[i])
        });
        loss /= n_examples;
        let weight_gradient = activations.tr_mul(&delta);
        let gradient = weight_gradient.iter().copied().chain(std::iter::once(delta.sum()));
        (loss, DVector::from_iterator(self.n_parameters(), gradient))
    }
}

/// k-means on the rows of `inputs`: a seeded k-means++ start, then Lloyd iterations.
///
/// Returns the centres as columns. When the inputs have fewer than `k` distinct rows, k-means++
/// runs out of points with a positive distance and fewer centres come back; one-hot state-pair
/// encodings repeat often, so this is an expected case, not an error.
fn k_means<R: Rng + ?Sized>(inputs: &DMatrix<f64>, k: usize, max_iterations: usize, rng: &mut R) -> DMatrix<f64> {
    // Points as columns, so each is contiguous in memory.
    let points = inputs.transpose();
    let n_points = points.ncols();
    let squared_distance =
        |a: usize, centre: &[f64]| -> f64 { points.column(a).iter().zip(centre).map(|(x, c)| (x - c) * (x - c)).sum() };

    let first = rng.random_range(0..n_points);
    let mut centres: Vec<Vec<f64>> = vec![points.column(first).iter().copied().collect()];
    let mut nearest: Vec<f64> = (0..n_points).map(|p| squared_distance(p, &centres[0])).collect();
    while centres.len() < k {
        let total: f64 = nearest.iter().sum();
        if total <= 0.0 {
            break;
        }
        // Sample a point with probability proportional to its squared distance (k-means++).
        let mut threshold = rng.random::<f64>() * total;
        let mut chosen = None;
        for (p, d) in nearest.iter().enumerate() {
            if *d > 0.0 {
                chosen = Some(p);
                if threshold < *d {
                    break;
                }
                threshold -= d;
            }
        }
        let Some(chosen) = chosen else { break };
        let centre: Vec<f64> = points.column(chosen).iter().copied().collect();
        for (p, d) in nearest.iter_mut().enumerate() {
            *d = d.min(squared_distance(p, &centre));
        }
        centres.push(centre);
    }

    let n_centres = centres.len();
    let n_inputs = points.nrows();
    let mut assignment = vec![usize::MAX; n_points];
    for _ in 0..max_iterations {
        let mut changed = false;
        for (p, assigned) in assignment.iter_mut().enumerate() {
            // Ties go to the lowest index, which keeps the result a function of the seed.
            let (best, _) = centres
                .iter()
                .map(|c| squared_distance(p, c))
                .enumerate()
                .fold((0, f64::INFINITY), |best, (j, d)| if d < best.1 { (j, d) } else { best });
            if *assigned != best {
                *assigned = best;
                changed = true;
            }
        }
        if !changed {
            break;
        }
        let mut sums = vec![vec![0.0; n_inputs]; n_centres];
        let mut counts = vec![0usize; n_centres];
        for (p, &j) in assignment.iter().enumerate() {
            counts[j] += 1;
            for (sum, x) in sums[j].iter_mut().zip(points.column(p).iter()) {
                *sum += x;
            }
        }
        for ((centre, sum), count) in centres.iter_mut().zip(sums).zip(counts) {
            // An empty cluster keeps its centre rather than vanishing.
            if count > 0 {
                *centre = sum.into_iter().map(|s| s / count as f64).collect();
            }
        }
    }
    DMatrix::from_fn(n_inputs, n_centres, |i, j| centres[j][i])
}

/// Each centre's width: the mean distance to its `neighbours` nearest other centres.
///
/// A lone centre takes the root-mean-square distance of the inputs to it instead, and no
/// width falls below [`MIN_WIDTH`].
fn nearest_neighbour_widths(inputs: &DMatrix<f64>, centres: &DMatrix<f64>, neighbours: usize) -> DVector<f64> {
    let n_centres = centres.ncols();
    if n_centres == 1 {
        let centre = centres.column(0);
        let mean_square =
            inputs.row_iter().map(|row| (row.transpose() - centre).norm_squared()).sum::<f64>() / inputs.nrows() as f64;
        let width = mean_square.sqrt();
        return DVector::from_element(1, if width > MIN_WIDTH { width } else { 1.0 });
    }
    let neighbours = neighbours.clamp(1, n_centres - 1);
    DVector::from_fn(n_centres, |j, _| {
        let mut distances: Vec<f64> = (0..n_centres)
            .filter(|&other| other != j)
            .map(|other| (centres.column(j) - centres.column(other)).norm())
            .collect();
        distances.sort_by(f64::total_cmp);
        let mean = distances[..neighbours].iter().sum::<f64>() / neighbours as f64;
        mean.max(MIN_WIDTH)
    })
}

impl TryFrom<RbfFile> for Rbf {
    type Error = ModelError;

    fn try_from(file: RbfFile) -> Result<Self, Self::Error> {
        if file.n_inputs == 0 {
            return Err(ModelError::ZeroSize("input"));
        }
        if file.n_centres == 0 {
            return Err(ModelError::ZeroSize("centre"));
        }
        let sizes_agree = file.centres.len() == file.n_centres
            && file.centres.iter().all(|centre| centre.len() == file.n_inputs)
            && file.widths.len() == file.n_centres
            && file.output_weights.len() == file.n_centres;
        if !sizes_agree {
            return Err(ModelError::Shape(format!(
                "an RBF network with {} inputs and {} centres needs {} centres of {} and {} widths and output weights",
                file.n_inputs, file.n_centres, file.n_centres, file.n_inputs, file.n_centres
            )));
        }
        let all_finite =
            file.centres.iter().flatten().chain(&file.widths).chain(&file.output_weights).all(|v| v.is_finite())
                && file.output_bias.is_finite();
        if !all_finite {
            return Err(ModelError::NonFinite);
        }
        if file.widths.iter().any(|w| *w <= 0.0) {
            return Err(ModelError::Shape("RBF widths must be positive".to_owned()));
        }
        let centres = DMatrix::from_fn(file.n_inputs, file.n_centres, |input, centre| file.centres[centre][input]);
        Ok(Self::with_centres(
            centres,
            DVector::from_vec(file.widths),
            DVector::from_vec(file.output_weights),
            file.output_bias,
        ))
    }
}

impl From<Rbf> for RbfFile {
    fn from(rbf: Rbf) -> Self {
        Self {
            n_inputs: rbf.n_inputs(),
            n_centres: rbf.n_centres(),
            centres: rbf.centres.column_iter().map(|centre| centre.iter().copied().collect()).collect(),
            widths: rbf.widths.as_slice().to_vec(),
            output_weights: rbf.output_weights.as_slice().to_vec(),
            output_bias: rbf.output_bias,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::network::model::testing::gradient_relative_error;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    /// Points scattered around three well-separated cluster centres.
    fn clustered(n_per_cluster: usize, seed: u64) -> DMatrix<f64> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let means = [[0.0, 0.0], [10.0, 0.0], [0.0, 10.0]];
        let rows: Vec<[f64; 2]> = (0..3 * n_per_cluster)
            .map(|i| {
                let mean = means[i % 3];
                [mean[0] + rng.random_range(-1.0..1.0), mean[1] + rng.random_range(-1.0..1.0)]
            })
            .collect();
        DMatrix::from_fn(rows.len(), 2, |r, c| rows[r][c])
    }

    #[test]
    fn gradient_matches_central_differences() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let inputs = DMatrix::from_fn(40, 5, |_, _| rng.random_range(-1.0..1.0));
        let targets = DVector::from_fn(40, |_, _| rng.random_range(0.0..3.0));
        let data = Dataset::new(inputs, targets).expect("finite examples");
        let config = RbfConfig { n_centres: 6, ..RbfConfig::default() };
        for seed in 0..5 {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let mut rbf = Rbf::from_inputs(data.inputs(), &config, &mut rng).expect("valid sizes");
            let weights = DVector::from_fn(rbf.n_parameters(), |_, _| rng.random_range(-2.0..2.0));
            rbf.set_parameters(&weights).expect("right length");
            let error = gradient_relative_error(&mut rbf, &data);
            assert!(error < 1e-5, "relative gradient error {error:e} with seed {seed}");
        }
    }

    #[test]
    fn k_means_is_deterministic_per_seed_and_finds_the_clusters() {
        let inputs = clustered(30, 2);
        let config = RbfConfig { n_centres: 3, ..RbfConfig::default() };
        let first = Rbf::from_inputs(&inputs, &config, &mut ChaCha8Rng::seed_from_u64(7)).expect("valid");
        let second = Rbf::from_inputs(&inputs, &config, &mut ChaCha8Rng::seed_from_u64(7)).expect("valid");
        let bits = |m: &DMatrix<f64>| m.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(first.centres()), bits(second.centres()));
        assert_eq!(first.widths(), second.widths());
        // Every true cluster mean has a centre within 1 of it.
        for mean in [[0.0, 0.0], [10.0, 0.0], [0.0, 10.0]] {
            let closest = first
                .centres()
                .column_iter()
                .map(|c| ((c[0] - mean[0]).powi(2) + (c[1] - mean[1]).powi(2)).sqrt())
                .fold(f64::INFINITY, f64::min);
            assert!(closest < 1.0, "no centre near {mean:?}: closest {closest}");
        }
        // Centres are about 10 apart, so nearest-neighbour widths are too.
        assert!(first.widths().iter().all(|w| (8.0..13.0).contains(w)), "{:?}", first.widths());
    }

    #[test]
    fn repeated_inputs_give_fewer_centres_not_an_error() {
        let inputs = DMatrix::from_row_slice(6, 2, &[0.0, 1.0, 0.0, 1.0, 1.0, 0.0, 1.0, 0.0, 0.0, 1.0, 1.0, 0.0]);
        let config = RbfConfig { n_centres: 5, ..RbfConfig::default() };
        let rbf = Rbf::from_inputs(&inputs, &config, &mut ChaCha8Rng::seed_from_u64(0)).expect("valid");
        assert_eq!(rbf.n_centres(), 2);
        assert!(rbf.widths().iter().all(|w| (w - 2f64.sqrt()).abs() < 1e-12));
        let single = DMatrix::from_element(3, 2, 0.5);
        let lone = Rbf::from_inputs(&single, &config, &mut ChaCha8Rng::seed_from_u64(0)).expect("valid");
        assert_eq!(lone.n_centres(), 1);
        assert!(lone.widths()[0] > 0.0);
    }

    #[test]
    fn a_row_gets_the_same_output_in_any_batch() {
        let inputs = clustered(20, 4);
        let mut rbf = Rbf::from_inputs(
            &inputs,
            &RbfConfig { n_centres: 5, ..RbfConfig::default() },
            &mut ChaCha8Rng::seed_from_u64(2),
        )
        .expect("valid");
        rbf.set_parameters(&DVector::from_fn(6, |i, _| 0.3 * i as f64 - 0.5)).expect("right length");
        let batch = rbf.predict(&inputs);
        for row in 0..inputs.nrows() {
            let single = rbf.predict(&inputs.rows(row, 1).into_owned());
            assert_eq!(single[0].to_bits(), batch[row].to_bits(), "row {row}");
        }
        let data = Dataset::new(inputs, batch.clone()).expect("finite examples");
        let (loss, _) = rbf.loss_and_gradient(&data);
        assert!(loss < 1e-20, "the training path agrees with prediction: {loss}");
    }

    #[test]
    fn json_round_trip_is_exact() {
        let inputs = clustered(5, 3);
        let mut rbf = Rbf::from_inputs(
            &inputs,
            &RbfConfig { n_centres: 4, ..RbfConfig::default() },
            &mut ChaCha8Rng::seed_from_u64(1),
        )
        .expect("valid");
        rbf.set_parameters(&DVector::from_fn(5, |i, _| 0.1 * i as f64 - 0.2)).expect("right length");
        let json = serde_json::to_string(&rbf).expect("serialisable");
        let back: Rbf = serde_json::from_str(&json).expect("valid");
        let bits = |v: &DVector<f64>| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&back.predict(&inputs)), bits(&rbf.predict(&inputs)));
        assert_eq!(back, rbf);
    }
}
