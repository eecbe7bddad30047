//! Exploration over policy space (§4.3.1, §4.4): each state pair's distance is a normal
//! distribution around the network's distance, sampled once per pair and search.
//!
//! Besides the report's per-pair noise, a search may weigh the distances matched to each
//! observed state by its own factor ([`ObservedWeights`]). Independent noise per pair almost
//! never finds a policy that needs several actions where the demonstrator took one (the
//! imitator cannot push: it grabs, moves and drops): that policy passes through state pairs
//! the network rightly finds far, and doing nothing is cheaper unless many pairs at once are
//! drawn the right way. One weight per observed state moves all of its pairs together: a
//! heavy last state and a light earlier one make A* pay actions for a close final match.

use std::collections::HashMap;

use rand::{Rng, RngExt};

use crate::planner::{Imitation, ImitationError, PairDistance, Plan, PlannerConfig, Stop};
use crate::world::WorldState;

/// A state-pair distance drawn from N(mean, σ) around another state-pair distance, each
/// pair drawn once (the first time A* asks for it) and clipped at 0 so that A* stays valid.
///
/// A* asks for pairs in a deterministic order, so a seeded generator gives a reproducible
/// exploratory policy.
pub struct SampledDistance<'a, P, R> {
    mean: &'a mut P,
    sigma: f64,
    weights: ObservedWeights,
    rng: &'a mut R,
    samples: HashMap<(WorldState, usize), f64>,
}

impl<'a, P: PairDistance<WorldState>, R: Rng> SampledDistance<'a, P, R> {
    /// Samples around `mean` with standard deviation `sigma` (≥ 0).
    pub fn new(mean: &'a mut P, sigma: f64, rng: &'a mut R) -> Self {
        Self { mean, sigma: sigma.max(0.0), weights: ObservedWeights::none(), rng, samples: HashMap::new() }
    }

    /// The same sampler with the mean of the pairs matched to observed state `j` scaled by
    /// `weights`' factor for `j` before the noise is added.
    pub fn with_weights(mut self, weights: ObservedWeights) -> Self {
        self.weights = weights;
        self
    }
}

/// One factor per observed state, drawn once per exploratory search: the pairs matched to
/// observed state `j` have mean `w_j · D(obs_j, s)`.
///
/// `w_j = e^(λ·u_j)` with `u_j` uniform in [−1, 1), so the factors spread over
/// `[e^−λ, e^λ]` and their logarithms are centred on 0 (no state is favoured on average).
/// λ = 0 gives the report's exploration: every factor is 1.
#[derive(Debug, Clone, PartialEq)]
pub struct ObservedWeights(Vec<f64>);

impl ObservedWeights {
    /// No weighting: every factor is 1.
    pub fn none() -> Self {
        Self(Vec::new())
    }

    /// Draws one factor for each of `n_observed` observed states. Draws nothing from `rng`
    /// when `spread` is 0, so that searches of the report's exploration stay as they were.
    pub fn draw<R: Rng + ?Sized>(spread: f64, n_observed: usize, rng: &mut R) -> Self {
        if spread <= 0.0 {
            return Self::none();
        }
        Self((0..n_observed).map(|_| (spread * (2.0 * rng.random::<f64>() - 1.0)).exp()).collect())
    }

    /// The factor of observed state `j` (1 where none was drawn).
    pub fn get(&self, j: usize) -> f64 {
        self.0.get(j).copied().unwrap_or(1.0)
    }
}

/// One draw from N(0, 1) by the Box–Muller transform (`rand_distr` would be a crate for
/// one function).
pub fn standard_normal<R: Rng + ?Sized>(rng: &mut R) -> f64 {
    // 1 − u lies in (0, 1], so the logarithm is finite.
    let u1: f64 = 1.0 - rng.random::<f64>();
    let u2: f64 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

impl<P: PairDistance<WorldState>, R: Rng> PairDistance<WorldState> for SampledDistance<'_, P, R> {
    fn distances(&mut self, observed_idx: usize, states: &[&WorldState]) -> Vec<f64> {
        let means = self.mean.distances(observed_idx, states);
        let weight = self.weights.get(observed_idx);
        states
            .iter()
            .zip(means)
            .map(|(state, mean)| {
                let key = ((*state).clone(), observed_idx);
                if let Some(&value) = self.samples.get(&key) {
                    return value;
                }
                let value = (weight * mean + self.sigma * standard_normal(self.rng)).max(0.0);
                self.samples.insert(key, value);
                value
            })
            .collect()
    }
}

/// The exploration of one search: σ and the spread λ of the observed weights at this point
/// of the schedule.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Exploration {
    /// σₜ.
    pub sigma: f64,
    /// Whether the search draws its own σ uniformly from [0, σₜ].
    pub spread_sigma: bool,
    /// λₜ, the spread of [`ObservedWeights`].
    pub weight_spread: f64,
}

impl Exploration {
    /// Draws what one search samples with before A* starts: its own σ, then one weight per
    /// observed state, in that order from `rng`.
    pub fn draw<R: Rng + ?Sized>(&self, n_observed: usize, rng: &mut R) -> (f64, ObservedWeights) {
        let sigma = if self.spread_sigma { self.sigma * rng.random::<f64>() } else { self.sigma };
        (sigma, ObservedWeights::draw(self.weight_spread, n_observed, rng))
    }

    /// One exploratory search, the sampled plan of a step (§4.3.1): draws this search's σ and
    /// observed weights from `rng`, then plans with distances sampled around `mean`, each pair
    /// drawn from the same generator the first time A* asks for it. The experiment's
    /// [`crate::learning::Learner::step`] and the service's exploratory episode both plan
    /// this way, so that one seed explores alike in both.
    pub fn search<P, R>(
        &self,
        imitation: &Imitation<'_>,
        mean: &mut P,
        rng: &mut R,
        planner: &PlannerConfig,
        stop: &Stop,
    ) -> Result<Plan, ImitationError>
    where
        P: PairDistance<WorldState>,
        R: Rng,
    {
        let (sigma, weights) = self.draw(imitation.task().demonstration.len(), rng);
        let mut sampled = SampledDistance::new(mean, sigma, rng).with_weights(weights);
        imitation.plan_with_until(&mut sampled, planner, stop)
    }
}

/// The exploration schedule: σ decays by γ every `every` training steps (Eq. 4.6).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SigmaSchedule {
    /// σ₀.
    pub initial: f64,
    /// γ, in (0, 1).
    pub gamma: f64,
    /// How many steps pass between two decays.
    pub every: u64,
}

impl SigmaSchedule {
    /// σ after `steps` training steps.
    pub fn sigma(&self, steps: u64) -> f64 {
        self.initial * self.gamma.powf((steps / self.every.max(1)) as f64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    struct Constant(f64);

    impl PairDistance<WorldState> for Constant {
        fn distances(&mut self, _j: usize, states: &[&WorldState]) -> Vec<f64> {
            vec![self.0; states.len()]
        }
    }

    /// A distinct state for each `i`: which of 8 objects are gone, in `i`'s bits.
    fn state(i: u8) -> WorldState {
        let positions: Vec<serde_json::Value> = (0..8)
            .map(|b| if i >> b & 1 == 1 { serde_json::json!("gone") } else { serde_json::json!({"at": b}) })
            .collect();
        serde_json::from_value(serde_json::json!({"agent": 8, "positions": positions})).expect("a household state")
    }

    #[test]
    fn each_pair_is_sampled_once_and_never_below_zero() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut mean = Constant(1.0);
        let mut sampled = SampledDistance::new(&mut mean, 5.0, &mut rng);
        let (a, b) = (state(0), state(1));
        let first = sampled.distances(0, &[&a, &b]);
        let again = sampled.distances(0, &[&b, &a]);
        assert_eq!(first[0].to_bits(), again[1].to_bits());
        assert_eq!(first[1].to_bits(), again[0].to_bits());
        let many: Vec<f64> = (0..200u8).flat_map(|i| sampled.distances(1, &[&state(i)])).collect();
        assert!(many.iter().all(|v| *v >= 0.0));
        assert!(many.iter().any(|v| (*v - 1.0).abs() > 1.0), "σ = 5 spreads the samples");
    }

    #[test]
    fn observed_weights_scale_each_observed_states_pairs_and_spread_zero_draws_nothing() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let weights = ObservedWeights::draw(3.0, 4, &mut rng);
        let factors: Vec<f64> = (0..4).map(|j| weights.get(j)).collect();
        assert!(factors.iter().all(|w| (-3.0..=3.0).contains(&w.ln())), "{factors:?}");
        assert!(factors.windows(2).any(|w| (w[0] - w[1]).abs() > 1e-6), "one draw per observed state");
        assert_eq!(weights.get(9).to_bits(), 1.0f64.to_bits(), "past the demonstration nothing is scaled");

        // σ = 0 leaves only the weighting: the pairs of state j have mean w_j · 2.
        let mut mean = Constant(2.0);
        let mut sampled = SampledDistance::new(&mut mean, 0.0, &mut rng).with_weights(weights.clone());
        for (j, w) in factors.iter().enumerate() {
            assert!((sampled.distances(j, &[&state(0)])[0] - 2.0 * w).abs() < 1e-12);
        }

        // The report's exploration (λ = 0) takes nothing from the generator, so a seed
        // explores exactly as it did before weights existed.
        let (mut a, mut b) = (ChaCha8Rng::seed_from_u64(8), ChaCha8Rng::seed_from_u64(8));
        assert_eq!(ObservedWeights::draw(0.0, 4, &mut a), ObservedWeights::none());
        assert_eq!(a.random::<u64>(), b.random::<u64>());
    }

    #[test]
    fn the_normal_draws_have_the_right_moments() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let draws: Vec<f64> = (0..20_000).map(|_| standard_normal(&mut rng)).collect();
        let mean = draws.iter().sum::<f64>() / draws.len() as f64;
        let var = draws.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / draws.len() as f64;
        assert!(mean.abs() < 0.03, "{mean}");
        assert!((var - 1.0).abs() < 0.05, "{var}");
    }

    #[test]
    fn sigma_decays_by_gamma_every_period() {
        let schedule = SigmaSchedule { initial: 30.0, gamma: 0.5, every: 100 };
        assert!((schedule.sigma(99) - 30.0).abs() < 1e-12);
        assert!((schedule.sigma(100) - 15.0).abs() < 1e-12);
        assert!((schedule.sigma(250) - 7.5).abs() < 1e-12);
    }
}
