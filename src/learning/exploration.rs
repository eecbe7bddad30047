//! Exploration over policy space (§4.3.1, §4.4): each state pair's distance is a normal
//! distribution around the network's distance, sampled once per pair and search.

use std::collections::HashMap;

use rand::{Rng, RngExt};

use crate::planner::PairDistance;
use crate::world::WorldState;

/// A state-pair distance drawn from N(mean, σ) around another state-pair distance, each
/// pair drawn once (the first time A* asks for it) and clipped at 0 so that A* stays valid.
///
/// A* asks for pairs in a deterministic order, so a seeded generator gives a reproducible
/// exploratory policy.
pub struct SampledDistance<'a, P, R> {
    mean: &'a mut P,
    sigma: f64,
    rng: &'a mut R,
    samples: HashMap<(WorldState, usize), f64>,
}

impl<'a, P: PairDistance<WorldState>, R: Rng> SampledDistance<'a, P, R> {
    /// Samples around `mean` with standard deviation `sigma` (≥ 0).
    pub fn new(mean: &'a mut P, sigma: f64, rng: &'a mut R) -> Self {
        Self { mean, sigma: sigma.max(0.0), rng, samples: HashMap::new() }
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
        states
            .iter()
            .zip(means)
            .map(|(state, mean)| {
                let key = ((*state).clone(), observed_idx);
                if let Some(&value) = self.samples.get(&key) {
                    return value;
                }
                let value = (mean + self.sigma * standard_normal(self.rng)).max(0.0);
                self.samples.insert(key, value);
                value
            })
            .collect()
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

    fn state(agent: u8) -> WorldState {
        WorldState { agent: crate::world::Place(agent), positions: vec![] }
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
