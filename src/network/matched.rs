//! The matched network: a distance that learns the correspondence itself.
//!
//! The distance of a state pair is the cost of the cheapest *matching* of the two sides'
//! objects, each observed object paired with at most one internal object, taken as a soft
//! minimum of temperature τ ([`TEMPERATURE`]) so that training sees every matching that
//! nearly ties:
//!
//! ```text
//! C(M)    = Σ_{(o,i) ∈ M} c(φ(o, i))  +  Σ_{x unmatched by M} u(ψ(x))
//! S(O, I) = −τ · ln Σ_M e^(−C(M)/τ)                   ∈ [min C − τ·ln(number of matchings), min C]
//! D(O, I) = ln(1 + e^S)                                 (≥ 0, and ≈ S once S is a few units)
//! ```
//!
//! `c` (how unlike it is that `o` and `i` play the same part, in the relations they are in)
//! and `u` (what an object without a partner costs) are small perceptrons with softplus
//! outputs, so every term is ≥ 0. The soft minimum S can still fall below 0 (many matchings
//! nearly tie, the more the more objects), and a distance cut at 0 there passed no gradient:
//! a fresh network whose every state pair fell below 0 never trained at all (the learner saw
//! 0 epochs and "saturated" again at every round). The smooth positive part keeps a gradient
//! everywhere and reaches 0 only as S falls, so a goal state's target 0 is still reachable.
//! Nothing fixes the pairing beforehand:
//! the matching is the one the learned costs make cheapest, so raising the cost of a wrong
//! pairing is how a wrong pairing is unlearned, and every object of every state, settled or
//! not, takes part. The minimum does not depend on the order either side lists its objects
//! in, and a cost is a function of what the two objects show, never of a name.
//!
//! What the costs see ([`MatchedLayout`] lays it out in the input vector):
//!
//! * of each object `x`: its relation now and where it started (one-hot over the relations),
//!   whether another object of its side is alike in every attribute (a *twin*), and per
//!   attribute whether another object of its side shares the value: the object's relations
//!   to the other objects of its side, which tell the toy beside a look-alike distractor
//!   from the trash that stands alone;
//! * of a pair: per attribute whether the two agree (values compared, never recognised), and
//!   whether they are in the same relation and started in the same one.
//!
//! The input vector is that description, object slot by object slot in the scene's
//! canonical order, and the agreement bits of every (observed slot, internal slot) pair, so
//! that a stored training target is still a set of active indices. At most
//! [`MAX_MATCHED_OBJECTS`] objects per side are described; objects beyond are left out.
//!
//! Training minimises the mean squared error of `D` against the targets; the gradient of a
//! term is its weight in the soft minimum (the probability that a matching drawn with weight
//! e^(−C/τ) uses it), computed by a forward and a backward pass over the same dynamic
//! programme as the sum, so SCG sees a smooth function.
//! A training set has few distinct pair descriptions, so each epoch evaluates each
//! perceptron once per distinct description, not once per pair of every example.

use std::collections::HashMap;
use std::sync::{Arc, Mutex};

use nalgebra::{DMatrix, DVector};
use rand::{Rng, RngExt};
use serde::{Deserialize, Serialize};

use super::dataset::{Dataset, mean_squared_error};
use super::model::{Differentiable, ModelError, check_parameter_count, sigmoid, softplus};

/// The most objects per side the input describes: the service's limit.
pub const MAX_MATCHED_OBJECTS: usize = 8;

/// Relations an object can be in (NEXT, AWAY, HELD): the width of a relation's one-hot.
pub(crate) const RELATIONS: usize = 3;

/// Where each part of a state pair's description sits in the input vector.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MatchedLayout {
    attributes: usize,
}

impl MatchedLayout {
    /// The layout for `attributes` compared attributes.
    pub fn new(attributes: usize) -> Self {
        Self { attributes }
    }

    /// Entries describing one object: relation now, relation at the start, twin, shares.
    pub fn object_width(&self) -> usize {
        2 * RELATIONS + 1 + self.attributes
    }

    /// The whole input width.
    pub fn width(&self) -> usize {
        2 * MAX_MATCHED_OBJECTS * self.object_width() + MAX_MATCHED_OBJECTS * MAX_MATCHED_OBJECTS * self.attributes
    }

    /// The first entry of an object's description: `side` 0 observed, 1 internal.
    pub fn object(&self, side: usize, slot: usize) -> usize {
        (side * MAX_MATCHED_OBJECTS + slot) * self.object_width()
    }

    /// The entry saying that observed slot `o` and internal slot `i` agree on attribute `t`.
    pub fn agreement(&self, o: usize, i: usize, t: usize) -> usize {
        2 * MAX_MATCHED_OBJECTS * self.object_width() + (o * MAX_MATCHED_OBJECTS + i) * self.attributes + t
    }

    /// Inputs of the pair cost `c`: both objects' descriptions, agreements, same relation
    /// now, same relation at the start.
    fn pair_inputs(&self) -> usize {
        2 * self.object_width() + self.attributes + 2
    }

    /// Inputs of the unmatched cost `u`: the object's description and its side.
    fn single_inputs(&self) -> usize {
        self.object_width() + 1
    }
}

/// One hidden layer of sigmoid units and a softplus output: a cost ≥ 0.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Cost {
    /// One row per hidden unit.
    input_weights: Vec<Vec<f64>>,
    hidden_biases: Vec<f64>,
    output_weights: Vec<f64>,
    output_bias: f64,
}

/// A cost's forward pass kept for its backward pass.
struct Forward {
    hidden: Vec<f64>,
    z: f64,
}

/// The active inputs of one cost term, as a bit set (a cost has at most 64 inputs).
type Active = u64;

fn bits(active: Active) -> impl Iterator<Item = usize> {
    let mut rest = active;
    std::iter::from_fn(move || {
        (rest != 0).then(|| {
            let bit = rest.trailing_zeros() as usize;
            rest &= rest - 1;
            bit
        })
    })
}

impl Cost {
    fn new<R: Rng + ?Sized>(n_inputs: usize, n_hidden: usize, rng: &mut R) -> Self {
        let input_scale = 1.0 / (n_inputs as f64).sqrt();
        let output_scale = 1.0 / (n_hidden as f64).sqrt();
        let input_weights = (0..n_hidden)
            .map(|_| (0..n_inputs).map(|_| rng.random_range(-input_scale..input_scale)).collect())
            .collect();
        let hidden_biases = (0..n_hidden).map(|_| rng.random_range(-input_scale..input_scale)).collect();
        let output_weights = (0..n_hidden).map(|_| rng.random_range(-output_scale..output_scale)).collect();
        Self { input_weights, hidden_biases, output_weights, output_bias: 0.0 }
    }

    fn n_inputs(&self) -> usize {
        self.input_weights.first().map_or(0, Vec::len)
    }

    fn n_parameters(&self) -> usize {
        self.hidden_biases.len() * (self.n_inputs() + 2) + 1
    }

    /// Inputs are 0/1: a hidden pre-activation sums the weights of the active inputs.
    fn forward(&self, active: Active) -> Forward {
        let hidden: Vec<f64> = self
            .input_weights
            .iter()
            .zip(&self.hidden_biases)
            .map(|(weights, bias)| sigmoid(bias + bits(active).map(|a| weights[a]).sum::<f64>()))
            .collect();
        let z = self.output_bias + hidden.iter().zip(&self.output_weights).map(|(h, w)| h * w).sum::<f64>();
        Forward { hidden, z }
    }

    fn cost(&self, active: Active) -> f64 {
        softplus(self.forward(active).z)
    }

    /// Adds `scale · ∂cost/∂w` to `gradient` (this cost's parameters, in [`Cost::write`]'s order).
    fn backward(&self, active: Active, forward: &Forward, scale: f64, gradient: &mut [f64]) {
        let n_inputs = self.n_inputs();
        let n_hidden = self.hidden_biases.len();
        let delta = scale * sigmoid(forward.z);
        let (inputs, rest) = gradient.split_at_mut(n_hidden * n_inputs);
        let (biases, rest) = rest.split_at_mut(n_hidden);
        let (outputs, bias) = rest.split_at_mut(n_hidden);
        bias[0] += delta;
        for j in 0..n_hidden {
            let h = forward.hidden[j];
            outputs[j] += delta * h;
            let back = delta * self.output_weights[j] * h * (1.0 - h);
            biases[j] += back;
            for a in bits(active) {
                inputs[j * n_inputs + a] += back;
            }
        }
    }

    fn write(&self, out: &mut Vec<f64>) {
        out.extend(self.input_weights.iter().flatten());
        out.extend(&self.hidden_biases);
        out.extend(&self.output_weights);
        out.push(self.output_bias);
    }

    fn read(&mut self, values: &[f64]) {
        let n_inputs = self.n_inputs();
        let n_hidden = self.hidden_biases.len();
        for (j, unit) in self.input_weights.iter_mut().enumerate() {
            unit.copy_from_slice(&values[j * n_inputs..(j + 1) * n_inputs]);
        }
        let rest = &values[n_hidden * n_inputs..];
        self.hidden_biases.copy_from_slice(&rest[..n_hidden]);
        self.output_weights.copy_from_slice(&rest[n_hidden..2 * n_hidden]);
        self.output_bias = rest[2 * n_hidden];
    }

    fn check(&self, n_inputs: usize, what: &str) -> Result<(), ModelError> {
        let n_hidden = self.hidden_biases.len();
        if n_hidden == 0 {
            return Err(ModelError::ZeroSize("hidden unit"));
        }
        if self.input_weights.len() != n_hidden
            || self.input_weights.iter().any(|unit| unit.len() != n_inputs)
            || self.output_weights.len() != n_hidden
        {
            return Err(ModelError::Shape(format!(
                "the {what} cost needs {n_hidden} weight rows of {n_inputs} and {n_hidden} output weights"
            )));
        }
        let finite = self
            .input_weights
            .iter()
            .flatten()
            .chain(&self.hidden_biases)
            .chain(&self.output_weights)
            .all(|v| v.is_finite())
            && self.output_bias.is_finite();
        if finite { Ok(()) } else { Err(ModelError::NonFinite) }
    }
}

/// One state pair read back from its input row: the active inputs of every cost term.
struct Problem {
    n_observed: usize,
    /// Row-major, `n_observed × n_internal`: the active inputs of `c` for the a-th present
    /// observed and the b-th present internal object.
    pairs: Vec<Active>,
    /// The active inputs of `u` for the present observed objects, then the internal ones.
    singles: Vec<Active>,
}

/// A state pair with its terms replaced by their indices among a data set's distinct ones.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
struct Interned {
    n_observed: usize,
    pairs: Vec<usize>,
    singles: Vec<usize>,
}

/// A data set as [`Matched::evaluate`] reads it: each distinct cost term once, each
/// distinct state pair once, and which state pair each row reads back to.
#[derive(Debug, Default)]
struct Prepared {
    pair_terms: Vec<Active>,
    single_terms: Vec<Active>,
    problems: Vec<Interned>,
    row_problem: Vec<usize>,
    /// Per state pair: how many rows read back to it, and the sum of their targets.
    counts: Vec<usize>,
    target_sums: Vec<f64>,
}

/// The index of `active` among `terms`, added at the end when new.
fn intern(active: Active, index: &mut HashMap<Active, usize>, terms: &mut Vec<Active>) -> usize {
    *index.entry(active).or_insert_with(|| {
        terms.push(active);
        terms.len() - 1
    })
}

/// The last data set a network read, by [`Dataset::id`]: what a state pair's description
/// is does not depend on the weights, so training reads its data set once, not every epoch.
/// Not part of the network: a clone starts empty and every two caches are equal.
#[derive(Debug, Default)]
struct PreparedCache(Mutex<Option<(u64, Arc<Prepared>)>>);

impl Clone for PreparedCache {
    fn clone(&self) -> Self {
        Self::default()
    }
}

impl PartialEq for PreparedCache {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

/// The matched network; see the module documentation.
///
/// Parameter order: the pair cost's input weights (hidden unit by hidden unit), hidden
/// biases, output weights and output bias, then the unmatched cost's, in the same order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "MatchedFile", into = "MatchedFile")]
pub struct Matched {
    attributes: usize,
    pair: Cost,
    single: Cost,
    prepared: PreparedCache,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct MatchedFile {
    attributes: usize,
    n_hidden: usize,
    pair: Cost,
    single: Cost,
}

impl TryFrom<MatchedFile> for Matched {
    type Error = ModelError;

    fn try_from(file: MatchedFile) -> Result<Self, Self::Error> {
        check_attributes(file.attributes)?;
        let layout = MatchedLayout::new(file.attributes);
        file.pair.check(layout.pair_inputs(), "pair")?;
        file.single.check(layout.single_inputs(), "unmatched")?;
        if file.pair.hidden_biases.len() != file.n_hidden || file.single.hidden_biases.len() != file.n_hidden {
            return Err(ModelError::Shape(format!("both costs need {} hidden units", file.n_hidden)));
        }
        Ok(Self {
            attributes: file.attributes,
            pair: file.pair,
            single: file.single,
            prepared: PreparedCache::default(),
        })
    }
}

impl From<Matched> for MatchedFile {
    fn from(m: Matched) -> Self {
        Self { attributes: m.attributes, n_hidden: m.n_hidden(), pair: m.pair, single: m.single }
    }
}

/// A pair cost's inputs must fit one [`Active`] bit set.
fn check_attributes(attributes: usize) -> Result<(), ModelError> {
    if attributes == 0 {
        return Err(ModelError::ZeroSize("attribute"));
    }
    if MatchedLayout::new(attributes).pair_inputs() > 64 {
        return Err(ModelError::Shape(format!("the matched network compares at most 12 attributes, not {attributes}")));
    }
    Ok(())
}

impl Matched {
    /// A matched network comparing `attributes` attributes, each cost with `n_hidden`
    /// hidden units, weights drawn from `rng`.
    pub fn new<R: Rng + ?Sized>(attributes: usize, n_hidden: usize, rng: &mut R) -> Result<Self, ModelError> {
        check_attributes(attributes)?;
        if n_hidden == 0 {
            return Err(ModelError::ZeroSize("hidden unit"));
        }
        let layout = MatchedLayout::new(attributes);
        let pair = Cost::new(layout.pair_inputs(), n_hidden, rng);
        let single = Cost::new(layout.single_inputs(), n_hidden, rng);
        Ok(Self { attributes, pair, single, prepared: PreparedCache::default() })
    }

    /// Hidden units of each cost.
    pub fn n_hidden(&self) -> usize {
        self.pair.hidden_biases.len()
    }

    fn layout(&self) -> MatchedLayout {
        MatchedLayout::new(self.attributes)
    }

    /// Reads a state pair back from its input row (entries are 0 or 1).
    fn problem(&self, on: impl Fn(usize) -> bool) -> Problem {
        let layout = self.layout();
        let ow = layout.object_width();
        // Each present object's description, and its slot.
        let describe = |side: usize| -> Vec<(usize, Active)> {
            (0..MAX_MATCHED_OBJECTS)
                .filter_map(|slot| {
                    let base = layout.object(side, slot);
                    let active = (0..ow).filter(|&e| on(base + e)).fold(0, |mask, e| mask | (1 << e));
                    (active & RELATION_BITS != 0).then_some((slot, active))
                })
                .collect()
        };
        let (observed, internal) = (describe(0), describe(1));
        let singles = observed.iter().map(|&(_, a)| a).chain(internal.iter().map(|&(_, a)| a | (1 << ow))).collect();
        let t0 = 2 * ow;
        let mut pairs = Vec::with_capacity(observed.len() * internal.len());
        for &(o, a) in &observed {
            for &(i, b) in &internal {
                let mut active = a | (b << ow);
                for t in (0..self.attributes).filter(|&t| on(layout.agreement(o, i, t))) {
                    active |= 1 << (t0 + t);
                }
                if a & b & RELATION_BITS != 0 {
                    active |= 1 << (t0 + self.attributes);
                }
                if a & b & (RELATION_BITS << RELATIONS) != 0 {
                    active |= 1 << (t0 + self.attributes + 1);
                }
                pairs.push(active);
            }
        }
        Problem { n_observed: observed.len(), pairs, singles }
    }

    fn row_problem(&self, inputs: &DMatrix<f64>, r: usize) -> Problem {
        self.problem(|c| inputs[(r, c)] > 0.5)
    }

    /// The soft minimum over matchings of their cost, and how much each term counts in it:
    /// for every (observed a, internal b) pair the probability that a matching drawn with
    /// weight e^(−cost/τ) pairs them (row-major), and for every object the probability that
    /// it is left unmatched (observed first).
    ///
    /// `pairs` is row-major `n_observed × n_internal`; `singles` the unmatched costs of the
    /// observed objects, then of the internal ones. The soft minimum lies between the
    /// cheapest matching's cost less τ·ln(number of matchings) and that cost; a distance is
    /// its smooth positive part ([`positive`]).
    #[cfg(test)]
    fn soft_cheapest(pairs: &[f64], singles: &[f64], n_observed: usize) -> (f64, Vec<f64>, Vec<f64>) {
        Self::soft_cheapest_scaled(pairs, singles, n_observed, &mut SoftMin::default())
            .unwrap_or_else(|| Self::soft_cheapest_in_logs(pairs, singles, n_observed))
    }

    /// [`Matched::soft_cheapest`] by [`SoftMin`], `None` where its sums underflow.
    #[cfg(test)]
    fn soft_cheapest_scaled(
        pairs: &[f64],
        singles: &[f64],
        n_observed: usize,
        soft: &mut SoftMin,
    ) -> Option<(f64, Vec<f64>, Vec<f64>)> {
        let n_internal = singles.len() - n_observed;
        let distance = soft.solve(
            n_observed,
            n_internal,
            |a, b| (-pairs[a * n_internal + b] / TEMPERATURE).exp(),
            |x| (singles[x] / TEMPERATURE).exp(),
            singles.iter().sum(),
        )?;
        let mut paired = vec![0.0; n_observed * n_internal];
        let mut unmatched = vec![0.0; singles.len()];
        soft.weights(|a, b, p| paired[a * n_internal + b] = p, |x, p| unmatched[x] = p);
        Some((distance, paired, unmatched))
    }

    /// [`Matched::soft_cheapest`] in logarithms, which nothing overflows or underflows.
    fn soft_cheapest_in_logs(pairs: &[f64], singles: &[f64], n_observed: usize) -> (f64, Vec<f64>, Vec<f64>) {
        let n_internal = singles.len() - n_observed;
        let states = 1usize << n_internal;
        // Pairing a with b saves their unmatched costs: in log space, each matching weighs
        // −Σ (c − u_a − u_b)/τ, and the empty one 0.
        let w = |a: usize, b: usize| -(pairs[a * n_internal + b] - singles[a] - singles[n_observed + b]) / TEMPERATURE;
        let mut forward = vec![f64::NEG_INFINITY; (n_observed + 1) * states];
        forward[0] = 0.0;
        for a in 0..n_observed {
            for mask in 0..states {
                let f = forward[a * states + mask];
                if f == f64::NEG_INFINITY {
                    continue;
                }
                let here = (a + 1) * states;
                forward[here + mask] = log_add(forward[here + mask], f);
                for b in (0..n_internal).filter(|b| mask & (1 << b) == 0) {
                    let to = here + (mask | (1 << b));
                    forward[to] = log_add(forward[to], f + w(a, b));
                }
            }
        }
        let last = n_observed * states;
        let log_z = forward[last..].iter().fold(f64::NEG_INFINITY, |acc, &v| log_add(acc, v));
        let distance = singles.iter().sum::<f64>() - TEMPERATURE * log_z;
        // Backward pass: the log weight of every way to finish from (a, mask).
        let mut backward = vec![f64::NEG_INFINITY; (n_observed + 1) * states];
        backward[last..].fill(0.0);
        let mut paired = vec![0.0; n_observed * n_internal];
        for a in (0..n_observed).rev() {
            for mask in 0..states {
                let next = (a + 1) * states;
                let mut total = backward[next + mask];
                for b in (0..n_internal).filter(|b| mask & (1 << b) == 0) {
                    let via = w(a, b) + backward[next + (mask | (1 << b))];
                    total = log_add(total, via);
                    let f = forward[a * states + mask];
                    if f != f64::NEG_INFINITY {
                        paired[a * n_internal + b] += (f + via - log_z).exp();
                    }
                }
                backward[a * states + mask] = total;
            }
        }
        let mut unmatched = vec![1.0; singles.len()];
        for a in 0..n_observed {
            for b in 0..n_internal {
                let p = paired[a * n_internal + b];
                unmatched[a] -= p;
                unmatched[n_observed + b] -= p;
            }
        }
        (distance, paired, unmatched)
    }

    /// One state pair's distance, as the planner asks for it: the soft minimum alone, with
    /// no term's weight (which only training needs).
    fn distance(&self, problem: &Problem) -> f64 {
        let pairs: Vec<f64> = problem.pairs.iter().map(|&a| self.pair.cost(a)).collect();
        let singles: Vec<f64> = problem.singles.iter().map(|&a| self.single.cost(a)).collect();
        let n_internal = singles.len() - problem.n_observed;
        let soft = SoftMin::default()
            .solve(
                problem.n_observed,
                n_internal,
                |a, b| (-pairs[a * n_internal + b] / TEMPERATURE).exp(),
                |x| (singles[x] / TEMPERATURE).exp(),
                singles.iter().sum(),
            )
            .unwrap_or_else(|| Self::soft_cheapest_in_logs(&pairs, &singles, problem.n_observed).0);
        positive(soft).0
    }

    /// A data set read back into its distinct cost terms and distinct state pairs, kept
    /// for the next evaluation of the same data set (training evaluates it every epoch).
    fn prepared(&self, data: &Dataset) -> Arc<Prepared> {
        let mut cache = self.prepared.0.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        if let Some((id, prepared)) = cache.as_ref()
            && *id == data.id()
        {
            return Arc::clone(prepared);
        }
        let prepared = Arc::new(self.prepare(data));
        *cache = Some((data.id(), Arc::clone(&prepared)));
        prepared
    }

    fn prepare(&self, data: &Dataset) -> Prepared {
        let mut pair_index: HashMap<Active, usize> = HashMap::new();
        let mut single_index: HashMap<Active, usize> = HashMap::new();
        let mut problem_index: HashMap<Interned, usize> = HashMap::new();
        let mut prepared = Prepared::default();
        let read: Vec<Problem> = match data.sparse_inputs() {
            Some(sparse) => {
                sparse.by_row().rows().map(|(columns, _)| self.problem(|c| columns.binary_search(&c).is_ok())).collect()
            }
            None => (0..data.n_examples()).map(|r| self.row_problem(data.inputs(), r)).collect(),
        };
        for problem in read {
            let pairs = problem.pairs.iter().map(|&a| intern(a, &mut pair_index, &mut prepared.pair_terms)).collect();
            let singles =
                problem.singles.iter().map(|&a| intern(a, &mut single_index, &mut prepared.single_terms)).collect();
            let interned = Interned { n_observed: problem.n_observed, pairs, singles };
            let k = *problem_index.entry(interned.clone()).or_insert_with(|| {
                prepared.problems.push(interned);
                prepared.problems.len() - 1
            });
            prepared.row_problem.push(k);
        }
        prepared.counts = vec![0; prepared.problems.len()];
        prepared.target_sums = vec![0.0; prepared.problems.len()];
        for (&k, target) in prepared.row_problem.iter().zip(data.targets().iter()) {
            prepared.counts[k] += 1;
            prepared.target_sums[k] += target;
        }
        tracing::debug!(
            rows = data.n_examples(),
            state_pairs = prepared.problems.len(),
            pair_terms = prepared.pair_terms.len(),
            single_terms = prepared.single_terms.len(),
            "matched network read a data set"
        );
        prepared
    }

    /// Predictions, and with `gradient` the gradient of the mean squared error.
    fn evaluate(&self, data: &Dataset, gradient: bool) -> (DVector<f64>, Option<DVector<f64>>) {
        let n = data.n_examples();
        let prepared = self.prepared(data);
        let Prepared { pair_terms, single_terms, problems, row_problem, .. } = &*prepared;
        let pair_forward: Vec<Forward> = pair_terms.iter().map(|&a| self.pair.forward(a)).collect();
        let single_forward: Vec<Forward> = single_terms.iter().map(|&a| self.single.forward(a)).collect();
        let pair_cost: Vec<f64> = pair_forward.iter().map(|f| softplus(f.z)).collect();
        let single_cost: Vec<f64> = single_forward.iter().map(|f| softplus(f.z)).collect();
        let mut pair_weight = vec![0.0; pair_terms.len()];
        let mut single_weight = vec![0.0; single_terms.len()];
        let pair_exp: Vec<f64> = pair_cost.iter().map(|c| (-c / TEMPERATURE).exp()).collect();
        let single_exp: Vec<f64> = single_cost.iter().map(|u| (u / TEMPERATURE).exp()).collect();
        let mut soft = SoftMin::default();
        let mut distances = Vec::with_capacity(problems.len());
        for (k, problem) in problems.iter().enumerate() {
            let n_internal = problem.singles.len() - problem.n_observed;
            let singles_total: f64 = problem.singles.iter().map(|&t| single_cost[t]).sum();
            let solved = soft.solve(
                problem.n_observed,
                n_internal,
                |a, b| pair_exp[problem.pairs[a * n_internal + b]],
                |x| single_exp[problem.singles[x]],
                singles_total,
            );
            // On underflow, the same sums in logarithms, allocating, as rarely as it happens.
            let (distance, in_logs) = match solved {
                Some(distance) => (distance, None),
                None => {
                    let costs: Vec<f64> = problem.pairs.iter().map(|&t| pair_cost[t]).collect();
                    let unmatched: Vec<f64> = problem.singles.iter().map(|&t| single_cost[t]).collect();
                    let (distance, paired, alone) = Self::soft_cheapest_in_logs(&costs, &unmatched, problem.n_observed);
                    (distance, Some((paired, alone)))
                }
            };
            let (value, slope) = positive(distance);
            distances.push(value);
            if !gradient {
                continue;
            }
            // Rows that read back to the same state pair share its terms' weights.
            let residual = 2.0 * slope * (prepared.counts[k] as f64 * value - prepared.target_sums[k]) / n as f64;
            let mut add_pair =
                |a: usize, b: usize, p: f64| pair_weight[problem.pairs[a * n_internal + b]] += residual * p;
            let mut add_alone = |x: usize, p: f64| single_weight[problem.singles[x]] += residual * p;
            match in_logs {
                None => soft.weights(&mut add_pair, &mut add_alone),
                Some((paired, alone)) => {
                    for (i, p) in paired.into_iter().enumerate() {
                        add_pair(i / n_internal, i % n_internal, p);
                    }
                    for (x, p) in alone.into_iter().enumerate() {
                        add_alone(x, p);
                    }
                }
            }
        }
        let predictions = DVector::from_iterator(n, row_problem.iter().map(|&k| distances[k]));
        if !gradient {
            return (predictions, None);
        }
        let np = self.pair.n_parameters();
        let mut g = vec![0.0; np + self.single.n_parameters()];
        let (gp, gs) = g.split_at_mut(np);
        for ((&active, forward), &w) in pair_terms.iter().zip(&pair_forward).zip(&pair_weight) {
            if w != 0.0 {
                self.pair.backward(active, forward, w, gp);
            }
        }
        for ((&active, forward), &w) in single_terms.iter().zip(&single_forward).zip(&single_weight) {
            if w != 0.0 {
                self.single.backward(active, forward, w, gs);
            }
        }
        (predictions, Some(DVector::from_vec(g)))
    }
}

/// The soft minimum over matchings in plain sums of products, with its buffers kept from
/// one state pair to the next (training solves hundreds of small ones per epoch).
///
/// The programme walks one side's objects (the *rows*) and keeps subsets of the other's (the
/// *columns*): exponential in the columns only, so the smaller side is the one kept. Each
/// row's factors e^(−(c − u_a − u_b)/τ) are divided by its largest (or by 1, staying
/// unmatched), so that no sum overflows; [`SoftMin::solve`] says `None` when the total
/// underflows all the same (below 1e-300), and [`Matched::soft_cheapest_in_logs`] answers.
#[derive(Debug, Default)]
struct SoftMin {
    n_observed: usize,
    n_internal: usize,
    /// Row-major `rows × columns`, scaled.
    factor: Vec<f64>,
    /// Staying unmatched, per row, scaled.
    alone: Vec<f64>,
    forward: Vec<f64>,
    backward: Vec<f64>,
    z: f64,
}

impl SoftMin {
    /// Whether the rows are the internal objects (there are more of them).
    fn transposed(&self) -> bool {
        self.n_internal > self.n_observed
    }

    /// (rows, columns) of the programme.
    fn shape(&self) -> (usize, usize) {
        if self.transposed() { (self.n_internal, self.n_observed) } else { (self.n_observed, self.n_internal) }
    }

    /// Solves one state pair: `pair_exp(a, b)` is e^(−c/τ) for observed a and internal b,
    /// `single_exp(x)` e^(u/τ) for the observed objects, then the internal ones;
    /// `singles_total` is Σu. The distance before its positive part, or `None` on underflow.
    fn solve(
        &mut self,
        n_observed: usize,
        n_internal: usize,
        pair_exp: impl Fn(usize, usize) -> f64,
        single_exp: impl Fn(usize) -> f64,
        singles_total: f64,
    ) -> Option<f64> {
        self.n_observed = n_observed;
        self.n_internal = n_internal;
        let (transposed, (rows, columns)) = (self.transposed(), self.shape());
        let states = 1usize << columns;
        self.factor.clear();
        self.alone.clear();
        let mut log_scale = 0.0;
        for r in 0..rows {
            let start = self.factor.len();
            let mut largest: f64 = 1.0;
            for c in 0..columns {
                let (a, b) = if transposed { (c, r) } else { (r, c) };
                let w = pair_exp(a, b) * single_exp(a) * single_exp(n_observed + b);
                largest = largest.max(w);
                self.factor.push(w);
            }
            if !largest.is_finite() {
                return None;
            }
            self.factor[start..].iter_mut().for_each(|f| *f /= largest);
            self.alone.push(1.0 / largest);
            log_scale += largest.ln();
        }
        self.forward.clear();
        self.forward.resize((rows + 1) * states, 0.0);
        self.forward[0] = 1.0;
        for r in 0..rows {
            let (done, rest) = self.forward.split_at_mut((r + 1) * states);
            let (from, here) = (&done[r * states..], &mut rest[..states]);
            let factor = &self.factor[r * columns..(r + 1) * columns];
            for (mask, &f) in from.iter().enumerate() {
                if f == 0.0 {
                    continue;
                }
                here[mask] += f * self.alone[r];
                for (c, &w) in factor.iter().enumerate() {
                    if mask & (1 << c) == 0 {
                        here[mask | (1 << c)] += f * w;
                    }
                }
            }
        }
        self.z = self.forward[rows * states..].iter().sum();
        if !(self.z.is_finite() && self.z > 1e-300) {
            return None;
        }
        Some(singles_total - TEMPERATURE * (self.z.ln() + log_scale))
    }

    /// After [`SoftMin::solve`]: calls `paired(a, b, p)` with the probability that observed a
    /// and internal b are paired, for every pair, then `alone(x, p)` with the probability
    /// that object x (observed first) is left unmatched.
    fn weights(&mut self, mut paired: impl FnMut(usize, usize, f64), mut alone: impl FnMut(usize, f64)) {
        let (transposed, (rows, columns)) = (self.transposed(), self.shape());
        let states = 1usize << columns;
        self.backward.clear();
        self.backward.resize((rows + 1) * states, 0.0);
        self.backward[rows * states..].fill(1.0);
        let mut row_alone = [1.0; MAX_MATCHED_OBJECTS];
        let mut column_alone = [1.0; MAX_MATCHED_OBJECTS];
        for r in (0..rows).rev() {
            let (head, next) = self.backward.split_at_mut((r + 1) * states);
            let here = &mut head[r * states..];
            let factor = &self.factor[r * columns..(r + 1) * columns];
            let mut p_row = [0.0; MAX_MATCHED_OBJECTS];
            for mask in 0..states {
                let mut total = next[mask] * self.alone[r];
                let f = self.forward[r * states + mask];
                for (c, &w) in factor.iter().enumerate() {
                    if mask & (1 << c) == 0 {
                        let via = w * next[mask | (1 << c)];
                        total += via;
                        p_row[c] += f * via;
                    }
                }
                here[mask] = total;
            }
            for (c, p) in p_row.iter().take(columns).enumerate() {
                let p = p / self.z;
                row_alone[r] -= p;
                column_alone[c] -= p;
                let (a, b) = if transposed { (c, r) } else { (r, c) };
                paired(a, b, p);
            }
        }
        let (observed, internal) = if transposed { (&column_alone, &row_alone) } else { (&row_alone, &column_alone) };
        for (x, p) in observed.iter().take(self.n_observed).enumerate() {
            alone(x, *p);
        }
        for (x, p) in internal.iter().take(self.n_internal).enumerate() {
            alone(self.n_observed + x, *p);
        }
    }
}

/// τ, the temperature of the soft minimum over matchings: how far apart (in distance units)
/// two matchings' costs must be before the cheaper one alone decides. A hard minimum passes
/// its gradient through one matching only, and training stalled where two tied (the look-
/// alike held and nothing held settled halfway between their targets); against the
/// derivation margin ε (8 by default) one unit still lets the cheapest matching decide.
pub const TEMPERATURE: f64 = 1.0;

/// The distance of a soft minimum `s`, ln(1 + e^s), and its slope, the logistic of `s`.
fn positive(s: f64) -> (f64, f64) {
    (softplus(s), sigmoid(s))
}

/// log(e^x + e^y), exact for −∞.
fn log_add(x: f64, y: f64) -> f64 {
    if x == f64::NEG_INFINITY {
        return y;
    }
    if y == f64::NEG_INFINITY {
        return x;
    }
    let (hi, lo) = if x > y { (x, y) } else { (y, x) };
    hi + (lo - hi).exp().ln_1p()
}

/// The bits of an object's description that say its relation now: one is set for every
/// present object.
const RELATION_BITS: Active = (1 << RELATIONS) - 1;

impl Differentiable for Matched {
    fn n_inputs(&self) -> usize {
        self.layout().width()
    }

    fn n_parameters(&self) -> usize {
        self.pair.n_parameters() + self.single.n_parameters()
    }

    fn parameters(&self) -> DVector<f64> {
        let mut out = Vec::with_capacity(self.n_parameters());
        self.pair.write(&mut out);
        self.single.write(&mut out);
        DVector::from_vec(out)
    }

    fn set_parameters(&mut self, parameters: &DVector<f64>) -> Result<(), ModelError> {
        check_parameter_count(self.n_parameters(), parameters)?;
        let np = self.pair.n_parameters();
        self.pair.read(&parameters.as_slice()[..np]);
        self.single.read(&parameters.as_slice()[np..]);
        Ok(())
    }

    fn predict(&self, inputs: &DMatrix<f64>) -> DVector<f64> {
        assert_eq!(inputs.ncols(), self.n_inputs(), "the network takes {} inputs", self.n_inputs());
        DVector::from_iterator(inputs.nrows(), (0..inputs.nrows()).map(|r| self.distance(&self.row_problem(inputs, r))))
    }

    fn loss_and_gradient(&self, data: &Dataset) -> (f64, DVector<f64>) {
        assert_eq!(data.n_inputs(), self.n_inputs(), "the network takes {} inputs", self.n_inputs());
        let (predictions, gradient) = self.evaluate(data, true);
        let gradient = gradient.unwrap_or_else(|| DVector::zeros(self.n_parameters()));
        (mean_squared_error(&predictions, data.targets()), gradient)
    }

    fn loss(&self, data: &Dataset) -> f64 {
        assert_eq!(data.n_inputs(), self.n_inputs(), "the network takes {} inputs", self.n_inputs());
        mean_squared_error(&self.evaluate(data, false).0, data.targets())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::network::encoding::{InputConfig, PairEncoder};
    use crate::network::model::testing::gradient_relative_error;
    use crate::network::scg::{NoObserver, Scg, ScgConfig, StopConditions, train};
    use crate::world::{Features, Relation, Scene, SceneObject};
    use Relation::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn encoder() -> PairEncoder {
        PairEncoder::with_attributes(
            vec!["color".into(), "texture".into()],
            InputConfig { kind: crate::network::InputKind::Matched, cap: 1 },
        )
        .expect("valid")
    }

    fn object(color: &str, texture: &str, relation: Relation, initial: Relation) -> SceneObject {
        SceneObject {
            features: Features::new([("color", color), ("texture", texture)]),
            relation,
            initial: Some(initial),
        }
    }

    fn network(seed: u64) -> Matched {
        Matched::new(2, 6, &mut ChaCha8Rng::seed_from_u64(seed)).expect("valid")
    }

    /// The trash world with a look-alike: the demonstrator holds the green paper trash; the
    /// imitator holds either the green metal trash or a red paper object.
    fn trash_pairs() -> (Scene, Scene, Scene) {
        let observed = Scene::new(vec![object("GREEN", "PAPER", Held, Away), object("BLACK", "METAL", Away, Away)]);
        let bin = object("BLACK", "METAL", Away, Away);
        let holding_trash =
            Scene::new(vec![object("GREEN", "METAL", Held, Away), object("RED", "PAPER", Away, Away), bin.clone()]);
        let holding_decoy =
            Scene::new(vec![object("GREEN", "METAL", Away, Away), object("RED", "PAPER", Held, Away), bin]);
        (observed, holding_trash, holding_decoy)
    }

    fn data(rows: &[(&Scene, &Scene, f64)]) -> Dataset {
        let encoder = encoder();
        let inputs: Vec<Vec<f64>> = rows.iter().map(|(o, i, _)| encoder.encode(o, i).as_slice().to_vec()).collect();
        let targets: Vec<f64> = rows.iter().map(|r| r.2).collect();
        Dataset::from_rows(&inputs, &targets).expect("finite")
    }

    #[test]
    fn the_input_width_follows_the_attributes() {
        assert_eq!(encoder().width(), MatchedLayout::new(2).width());
        assert_eq!(MatchedLayout::new(2).width(), 2 * 8 * 9 + 64 * 2);
        assert_eq!(network(0).n_inputs(), encoder().width());
    }

    #[test]
    fn the_distance_does_not_depend_on_how_a_side_lists_its_objects() {
        let (observed, holding_trash, _) = trash_pairs();
        let net = network(1);
        let encoder = encoder();
        let d = |o: &Scene, i: &Scene| {
            net.predict(&DMatrix::from_row_slice(1, encoder.width(), encoder.encode(o, i).as_slice()))[0]
        };
        let mut reversed: Vec<SceneObject> = holding_trash.objects().to_vec();
        reversed.reverse();
        // Scenes sort their objects; a matching does not care about slots either.
        assert_eq!(d(&observed, &holding_trash).to_bits(), d(&observed, &Scene::new(reversed)).to_bits());
        assert!(d(&observed, &holding_trash) > 0.0);
    }

    #[test]
    fn gradient_matches_central_differences() {
        let (observed, holding_trash, holding_decoy) = trash_pairs();
        let empty = Scene::new(vec![]);
        let data =
            data(&[(&observed, &holding_trash, 0.5), (&observed, &holding_decoy, 9.0), (&observed, &empty, 4.0)]);
        for seed in 0..4 {
            let mut net = network(seed);
            let error = gradient_relative_error(&mut net, &data);
            assert!(error < 1e-5, "relative gradient error {error:e} with seed {seed}");
        }
    }

    #[test]
    fn plain_sums_and_logarithms_give_the_same_soft_minimum() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for (n_observed, n_internal, spread) in [(1, 1, 5.0), (3, 4, 20.0), (5, 3, 40.0), (6, 6, 80.0), (0, 2, 1.0)] {
            let pairs: Vec<f64> = (0..n_observed * n_internal).map(|_| rng.random_range(0.0..spread)).collect();
            let singles: Vec<f64> = (0..n_observed + n_internal).map(|_| rng.random_range(0.0..spread)).collect();
            let (d, p, u) = Matched::soft_cheapest_scaled(&pairs, &singles, n_observed, &mut SoftMin::default())
                .expect("no underflow");
            let (dl, pl, ul) = Matched::soft_cheapest_in_logs(&pairs, &singles, n_observed);
            assert!((d - dl).abs() < 1e-9 * dl.abs().max(1.0), "{d} against {dl}");
            for (x, y) in p.iter().zip(&pl).chain(u.iter().zip(&ul)) {
                assert!((x - y).abs() < 1e-9, "{x} against {y}");
            }
        }
        // More internal objects than observed: the walk goes over the internal ones.
        for (n_observed, n_internal) in [(2, 7), (1, 8), (3, 5)] {
            let pairs: Vec<f64> = (0..n_observed * n_internal).map(|_| rng.random_range(0.0..30.0)).collect();
            let singles: Vec<f64> = (0..n_observed + n_internal).map(|_| rng.random_range(0.0..30.0)).collect();
            let (d, p, u) = Matched::soft_cheapest(&pairs, &singles, n_observed);
            let (dl, pl, ul) = Matched::soft_cheapest_in_logs(&pairs, &singles, n_observed);
            assert!((d - dl).abs() < 1e-9 * dl.abs().max(1.0), "{d} against {dl}");
            for (x, y) in p.iter().zip(&pl).chain(u.iter().zip(&ul)) {
                assert!((x - y).abs() < 1e-9, "{x} against {y}");
            }
        }
        // Eight observed objects that all pair best with the one internal object, and each
        // costs far more unmatched: every matching leaves seven of them alone, a factor of
        // e^-800 each after scaling, so the plain sum underflows and the logarithms answer.
        let pairs = vec![0.0; 8];
        let singles = vec![400.0; 9];
        assert!(Matched::soft_cheapest_scaled(&pairs, &singles, 8, &mut SoftMin::default()).is_none());
        let (d, p, u) = Matched::soft_cheapest(&pairs, &singles, 8);
        assert!((d - (9.0 * 400.0 - 800.0 - 8f64.ln())).abs() < 1e-6, "{d}");
        assert!(p.iter().all(|x| (x - 0.125).abs() < 1e-9) && u[8].abs() < 1e-9, "{p:?} {u:?}");
    }

    #[test]
    fn loss_is_the_error_of_the_predictions_bit_for_bit() {
        let (observed, holding_trash, holding_decoy) = trash_pairs();
        let data = data(&[(&observed, &holding_trash, 1.0), (&observed, &holding_decoy, 6.0)]);
        let net = network(3);
        let predictions = net.predict(data.inputs());
        assert_eq!(net.loss(&data).to_bits(), mean_squared_error(&predictions, data.targets()).to_bits());
        assert_eq!(net.loss(&data).to_bits(), net.loss_and_gradient(&data).0.to_bits());
    }

    #[test]
    fn training_gives_the_look_alikes_the_distances_the_targets_ask_for() {
        // Held out of training: the decoy beside the trash. Trained: holding the trash is
        // close, holding nothing is far; a second scene of the toy kind says that agreeing
        // on texture alone is no match here.
        let (observed, holding_trash, holding_decoy) = trash_pairs();
        let nothing_held = Scene::new(vec![
            object("GREEN", "METAL", Away, Away),
            object("RED", "PAPER", Away, Away),
            object("BLACK", "METAL", Away, Away),
        ]);
        let data = data(&[
            (&observed, &holding_trash, 0.0),
            (&observed, &holding_decoy, 10.0),
            (&observed, &nothing_held, 6.0),
        ]);
        let mut net = Model::from(network(4));
        let stop = StopConditions { max_epochs: 400, ..StopConditions::default() };
        train(&mut net, &data, &mut Scg::new(ScgConfig::default()), &stop, &mut NoObserver).expect("trains");
        let d = net.predict(data.inputs());
        assert!(d[0] < 1.0 && d[1] > 8.0 && (d[2] - 6.0).abs() < 1.0, "{d:?}");
    }

    #[test]
    fn a_fresh_network_trains_on_scenes_whose_soft_minimum_starts_below_zero() {
        // Six alike objects a side: so many matchings nearly tie that a fresh network's soft
        // minimum is below 0 for every pair. A distance cut at 0 passed no gradient there and
        // training stopped at once; the smooth positive part trains.
        let six = |relation: Relation| Scene::new((0..6).map(|_| object("RED", "WOOD", relation, Away)).collect());
        let (observed, away, next) = (six(Held), six(Away), six(Next));
        let data = data(&[(&observed, &away, 12.0), (&observed, &next, 6.0)]);
        let net = network(6);
        let soft = |m: &Matched, r: usize| {
            let problem = m.row_problem(data.inputs(), r);
            let pairs: Vec<f64> = problem.pairs.iter().map(|&a| m.pair.cost(a)).collect();
            let singles: Vec<f64> = problem.singles.iter().map(|&a| m.single.cost(a)).collect();
            Matched::soft_cheapest(&pairs, &singles, problem.n_observed).0
        };
        assert!(soft(&net, 0) < 0.0 && soft(&net, 1) < 0.0, "{} {}", soft(&net, 0), soft(&net, 1));
        let before = net.loss(&data);
        let mut model = Model::from(net);
        let stop = StopConditions { max_epochs: 200, ..StopConditions::default() };
        let report =
            train(&mut model, &data, &mut Scg::new(ScgConfig::default()), &stop, &mut NoObserver).expect("trains");
        assert!(report.epochs > 0 && report.final_error < before / 100.0, "{report:?} from {before}");
    }

    #[test]
    fn json_round_trip_keeps_every_bit_and_shapes_are_checked() {
        let net = network(5);
        let json = serde_json::to_string(&net).expect("serialise");
        let back: Matched = serde_json::from_str(&json).expect("parse");
        assert_eq!(back, net);
        let mut value: serde_json::Value = serde_json::from_str(&json).expect("JSON");
        value["n_hidden"] = serde_json::json!(7);
        assert!(serde_json::from_value::<Matched>(value).is_err());
    }

    use super::super::model::Model;
}
