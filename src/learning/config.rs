//! The learning hyper-parameters, checked once before anything uses them.

use serde::{Deserialize, Serialize};

use super::exploration::{Exploration, SigmaSchedule};
use crate::network::{EncodingError, FeatureVocabulary, InputConfig, PairEncoder};
use crate::planner::PlannerConfig;

/// The hyper-parameters of one learner (Table 4.1 and §4.4–4.6 of the report).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LearningConfig {
    /// σ₀: the initial standard deviation of exploration.
    pub sigma0: f64,
    /// γ: σ is multiplied by γ every `sigma_every` steps (Eq. 4.6), 0 < γ < 1.
    pub gamma: f64,
    /// How many training steps pass between two decays of σ.
    pub sigma_every: u64,
    /// Whether each exploratory search draws its own σ uniformly from [0, σ] instead of
    /// using σ itself: small draws explore next to the current policy (one action more or
    /// less), large ones far from it. On by default: on cases 1 and 3 of the full protocol
    /// (6 runs each) it raised the `new` group from 0.50 to 0.57, cut practical experiences
    /// from 732 to 602 a run and halved the wall time.
    pub spread_sigma: bool,
    /// λ₀: each exploratory search also scales the distances matched to each observed state
    /// by its own factor e^(λu), u uniform in [−1, 1) (see
    /// [`crate::learning::exploration::ObservedWeights`]); λ decays with σ, λₜ = λ₀·σₜ/σ₀.
    /// 0 is the report's exploration.
    pub observed_weight_spread: f64,
    /// ε: the derivation margin.
    pub margin: f64,
    /// Hidden units of the distance network.
    pub hidden_units: usize,
    /// u: the most SCG epochs of one retraining.
    pub max_updates: u64,
    /// Retraining checks after every this many epochs whether the network already yields
    /// every learned policy, and stops early if so.
    pub check_every: u64,
    /// d: the most derivation rounds of one improvement.
    pub max_derivations: usize,
    /// An improvement is given up early after this many derivation rounds in a row that
    /// did not reduce the number of tasks whose best policy the network misses.
    pub patience: usize,
    /// The training error (MSE) at which retraining stops early.
    pub training_goal: f64,
    /// The features of objects: the network compares the objects of the two sides on each
    /// of these attributes (at most four), whatever their values.
    pub vocabulary: FeatureVocabulary,
    /// What the network's input counts of those comparisons (see
    /// [`crate::network::encoding`]).
    ///
    /// Name-free protocol (fresh names and order in every scenario and instance), full
    /// protocol (60 runs); 2nd-step simple / complex / new, feature-decided (scenario, run)
    /// pairs at 0.95 of Hand-coded, simple-14 learned, runs within 5 % of Hand-coded in all
    /// three groups, practical experiences a run, wall time on 2 threads (where another job
    /// shared the 2-core machine, in brackets):
    ///
    /// | input | seed | simple | complex | new | decided | simple-14 | runs | exp. | wall |
    /// | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |
    /// | pooled (every agreeing pair) | 1 | 0.92 | 0.86 | 0.70 | 262/420 | 40 | – | 367 | (377 s) |
    /// | one bin per attribute agreed on (retired) | 1 | 0.90 | 0.89 | 0.68 | 257/420 | 17 | – | 364 | (228 s) |
    /// | assigned, every settled pair (retired) | 1 | 0.88 | 0.96 | 0.84 | 286/420 | 0 | – | 354 | (388 s) |
    /// | assigned (the default) | 1 | 0.93 | 0.97 | 0.96 | 348/420 | 60 | 32 | 360 | 263 s |
    /// | assigned (the default) | 2 | 0.92 | 0.96 | 0.96 | 346/420 | 60 | 35 | 351 | 354 s |
    ///
    /// The default's rows are of 2026-12-17, on a machine slower than the one the other rows
    /// (and the same input, before the last review's fixes: 0.92 / 0.97 / 0.97, 187 s) were
    /// measured on. Hand-coded: 0.94 / 1.00 / 1.00 (seed 1), 0.93 / 1.00 / 1.00 (seed 2). The assigned
    /// input, as it is now, came out of screens of 18 runs (the commits that merged them
    /// carry the tables): settled pairs that started alike are not counted, so a world without
    /// the obstacle, or with one piece of trash disposed of, reads like the ones practised
    /// (new-double-trash failed in 14 of 18 runs while they were counted), and unsettled pairs
    /// carry the relation they started in, which tells simple-14's two pairs apart (learned
    /// in 0 of 60 runs without it). Counting every agreeing pair within a side, or the cross
    /// pairs the assignment left, brings back trash-plastic (the trash shares the bin's
    /// texture); no pairs within a side at all, not even twins, lost every group.
    ///
    /// What it failed: decided-trash-distractor (a red object of the trash's texture) in
    /// 40–44 runs of 60: agreeing on colour only (the trash) and on texture only (the toy) are
    /// both right somewhere in practice, so nothing practised tells the two candidates apart,
    /// and the assignment ties; and, in 7–12 runs of 60, the toy's, futon's or two-sofas'
    /// variants whose objects agree with the demonstration's on one attribute only. Since
    /// 2026-12-25 the decoy is told apart by how it stands among its side (it shares its
    /// colour with the obstacle) and, left alone, no longer reads as an object not yet
    /// disposed of: decided 409 and 398 of 420 pairs (seeds 1 and 2), the rest of the
    /// table unchanged (docs/experiments.md).
    pub input: InputConfig,
    /// The relations between objects that the network compares under its assignment (a
    /// domain's observed predicates: a cup IN a cupboard; see [`crate::network::encoding`]).
    /// Empty in the household, which shows none; `imitate experiment --domain` fills it from
    /// the domain when it is left empty.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub links: Vec<String>,
    /// Whether an improvement whose verification makes no progress may be accepted when the
    /// only policies it costs are ones that earned nothing (a best of at most 0), and they
    /// lose less reward, together, than it gains: those tasks' bests then become what the
    /// network does. Off, the report's rule: no learned policy is ever given up, which
    /// leaves a task stuck where its first step up (walk to the toy and pick it up) makes
    /// another task (push the toy into the corner) worse than doing nothing.
    ///
    /// A trade needs the reward of what the network now does on the tasks that pay: with
    /// [`crate::learning::RewardSource::Known`] (the service) only posted rewards count.
    pub trade: bool,
    /// The most nodes one search may expand.
    pub node_budget: usize,
}

impl Default for LearningConfig {
    /// The original program's constants (γ 0.995 every 100 rounds, u 500, d 100) except
    /// three: 20 hidden units instead of 10, a margin ε of 8 instead of 0.6, and σ₀ 15
    /// instead of 30; and choices the report does not make: the network's input compares
    /// objects through an assignment by their features ([`LearningConfig::input`]);
    /// exploration weighs each observed state's distances (λ₀ 4) and draws each search's σ
    /// from [0, σₜ]; and trades are on.
    ///
    /// u (measured on 2026-12-15, before the last review's fixes): with 100 instead of 500,
    /// the full protocol ran in 79 s instead of 187 s (seed 1) and 87 s instead of 208 s
    /// (seed 2): failed improvements spend most epochs, five rounds
    /// of u each. It costs quality that varies with the seed: 2nd step 0.93 / 0.97 / 0.96
    /// and 30 runs within 5 % of Hand-coded (seed 1, against 36), but 0.92 / 0.90 / 0.93 and
    /// 27 runs (seed 2, against 33), with 341 and 325 decided pairs at 0.95 of Hand-coded
    /// (against 347 and 348). The research screens found 50 and 150 no better, nor patience
    /// 3, nor 12 or 30 hidden units.
    ///
    /// The other choices were measured with the previous release's input (encoding version
    /// 1, which tied objects across the two sides by name: a summary of each named object's
    /// relation on both sides), on the full protocol with names given:
    ///
    /// * Observed weights (λ₀ 4 against the report's 0) took the complex group from 0.92 to
    ///   0.99: per-pair noise almost never proposes the imitator's grab–move–drop for the
    ///   demonstrator's push (0–6 of 2,000 searches on simple-14), one weight per observed
    ///   state does (48 with λ₀ 3, 174 with 4).
    /// * Trades took the complex group from 0.89 to 0.93 and the protocol from 438 s to 86 s
    ///   (stalled verifications end early).
    /// * σ₀ 15, 20 and 30 gave the same scores within noise for 437, 506 and 597 practical
    ///   experiences a run; spreading σ raised the new group from 0.50 to 0.57 and cut
    ///   experiences from 732 to 602 (6 runs of cases 1 and 3).
    /// * ε 2, 4, 6, 7, 8 and 10 gave 0.88, 0.89, 0.94, 0.92, 0.92 and 0.91 on the complex
    ///   group: a 10- or 20-unit network fitted to a few hundred targets keeps errors of the
    ///   order of 0.6, so the orderings a 0.6 margin protects do not survive retraining.
    fn default() -> Self {
        Self {
            sigma0: 15.0,
            gamma: 0.995,
            sigma_every: 100,
            spread_sigma: true,
            observed_weight_spread: 4.0,
            margin: 8.0,
            hidden_units: 20,
            max_updates: 500,
            check_every: 25,
            max_derivations: 100,
            patience: 5,
            training_goal: 1e-4,
            vocabulary: FeatureVocabulary::report(),
            input: InputConfig::default(),
            links: Vec::new(),
            trade: true,
            node_budget: PlannerConfig::default().node_budget,
        }
    }
}

/// Why a configuration is refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConfigError {
    /// A value is out of its range.
    #[error("{name} must be {range}, got {value}")]
    OutOfRange {
        /// The setting.
        name: &'static str,
        /// What it must be.
        range: &'static str,
        /// What it was.
        value: String,
    },
    /// The encoder cannot be built.
    #[error(transparent)]
    Encoding(#[from] EncodingError),
}

fn range(name: &'static str, range: &'static str, value: impl ToString, ok: bool) -> Result<(), ConfigError> {
    if ok { Ok(()) } else { Err(ConfigError::OutOfRange { name, range, value: value.to_string() }) }
}

impl LearningConfig {
    /// Checks every value.
    pub fn validate(&self) -> Result<(), ConfigError> {
        range("sigma0", "a finite number > 0", self.sigma0, self.sigma0.is_finite() && self.sigma0 > 0.0)?;
        range("gamma", "in (0, 1)", self.gamma, self.gamma > 0.0 && self.gamma < 1.0)?;
        range("sigma_every", "≥ 1", self.sigma_every, self.sigma_every >= 1)?;
        let spread = self.observed_weight_spread;
        range("observed_weight_spread", "a finite number ≥ 0", spread, spread.is_finite() && spread >= 0.0)?;
        range("margin", "a finite number ≥ 0", self.margin, self.margin.is_finite() && self.margin >= 0.0)?;
        range("hidden_units", "≥ 1", self.hidden_units, self.hidden_units >= 1)?;
        range("max_updates", "≥ 1", self.max_updates, self.max_updates >= 1)?;
        range("check_every", "≥ 1", self.check_every, self.check_every >= 1)?;
        range("max_derivations", "≥ 1", self.max_derivations, self.max_derivations >= 1)?;
        range("patience", "≥ 1", self.patience, self.patience >= 1)?;
        let goal = self.training_goal;
        range("training_goal", "a finite number ≥ 0", goal, goal.is_finite() && goal >= 0.0)?;
        range("node_budget", "≥ 1", self.node_budget, self.node_budget >= 1)?;
        self.encoder()?;
        Ok(())
    }

    /// The state-pair encoder the network uses.
    pub fn encoder(&self) -> Result<PairEncoder, EncodingError> {
        PairEncoder::with_input(&self.vocabulary, self.input)?.with_links(self.links.clone())
    }

    /// The exploration after `steps` exploratory searches: σ by Eq. 4.6, λ decaying with it.
    pub fn exploration(&self, steps: u64) -> Exploration {
        let sigma = SigmaSchedule { initial: self.sigma0, gamma: self.gamma, every: self.sigma_every }.sigma(steps);
        Exploration {
            sigma,
            spread_sigma: self.spread_sigma,
            weight_spread: self.observed_weight_spread * sigma / self.sigma0,
        }
    }

    /// The planner's limits.
    pub fn planner(&self) -> PlannerConfig {
        PlannerConfig { node_budget: self.node_budget }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn invalid_values_are_refused_with_their_name() {
        assert_eq!(LearningConfig::default().validate(), Ok(()));
        let bad = LearningConfig { sigma0: 0.0, ..LearningConfig::default() };
        assert!(matches!(bad.validate(), Err(ConfigError::OutOfRange { name: "sigma0", .. })));
        let bad = LearningConfig { gamma: 1.0, ..LearningConfig::default() };
        assert!(matches!(bad.validate(), Err(ConfigError::OutOfRange { name: "gamma", .. })));
        let bad = LearningConfig { observed_weight_spread: -1.0, ..LearningConfig::default() };
        assert!(matches!(bad.validate(), Err(ConfigError::OutOfRange { name: "observed_weight_spread", .. })));
        let bad: Result<LearningConfig, _> = serde_json::from_str(r#"{"sigma": 3}"#);
        assert!(bad.is_err(), "unknown fields are refused");
    }
}
