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
    /// What the network's input counts of those comparisons.
    ///
    /// Name-free protocol (fresh names and order everywhere), full protocol (60 runs);
    /// 2nd-step simple / complex / new, feature-decided (scenario, run) pairs at 0.95 of
    /// Hand-coded, simple-14 learned, runs within 0.05 of Hand-coded in all three groups,
    /// practical experiences a run, CPU seconds (2-core machine shared with other work):
    ///
    /// | input | seed | simple | complex | new | decided | simple-14 | runs | exp. | CPU |
    /// | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |
    /// | pooled | 1 | 0.92 | 0.86 | 0.70 | 262/420 | 40 | – | – | – |
    /// | factored | 1 | 0.90 | 0.89 | 0.68 | 257/420 | 17 | – | – | – |
    /// | assigned | 1 | 0.88 | 0.96 | 0.84 | 286/420 | 0 | – | – | – |
    /// | assigned, unalike, initial | 1 | 0.93 | 0.97 | 0.96 | 349/420 | 58 | 42 | 359 | 458 s |
    /// | assigned, unalike, initial | 2 | 0.93 | 0.99 | 0.97 | 365/420 | 59 | 45 | 364 | 480 s |
    /// | … and u = 150 | 1 | 0.93 | 0.97 | 0.95 | 343/420 | 59 | 34 | 366 | 215 s |
    /// | … and u = 150 | 2 | 0.93 | 0.94 | 0.96 | 340/420 | 58 | 29 | 356 | 221 s |
    /// | … and u = 100 | 1 | 0.93 | 0.95 | 0.96 | 349/420 | 59 | 38 | 375 | 184 s |
    /// | … and u = 100 | 2 | 0.93 | 0.95 | 0.95 | 332/420 | 58 | 30 | 355 | 179 s |
    ///
    /// Hand-coded: 0.94 / 1.00 / 1.00. `{"kind": "assigned", "settled": "unalike", "initial":
    /// true}` is the best input measured: settled pairs that started alike are not counted
    /// (a world without the obstacle, or with one piece of trash disposed of, then reads like
    /// the ones practised: new-double-trash fails in 5 of 120 runs, against 14 of 18 with the
    /// first assigned input), and
    /// unsettled pairs carry the relation they started in (simple-14's two pairs differ).
    /// What it still fails: decided-trash-distractor (a red object sharing the trash's
    /// texture, 85 of 120 runs: colour-only and texture-only agreements are both correct
    /// somewhere in practice, the trash's and the toy's, so nothing practised tells the two
    /// candidates apart, and the assignment ties), and in 5–10 runs of 60 each the toy's,
    /// futon's or two-sofas' variants whose objects agree with the demonstration's on one
    /// attribute only (they are learned apart from the variant that agrees fully). Counting
    /// pairs within a side by every agreement, or cross pairs the assignment left, brings back
    /// trash-plastic (the trash shares the bin's texture); no within-side pairs at all
    /// (not even twins) lost every group (simple 0.77 on 18 runs); fewer hidden units (12)
    /// lost the new group, more (30) changed nothing. A smaller u (the most epochs of one
    /// retraining) is the one large saving: failed improvements spend most epochs (five
    /// rounds of u each), and u = 100 cuts the epochs from ~35,000 to ~8,000 a run for a
    /// few more failing runs; a smaller patience (3) saved nothing.
    pub input: InputConfig,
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
    /// instead of 30; and choices the report does not make: the network's input is the
    /// summary block alone (no per-slot blocks), counting only the objects whose relation
    /// differs between the two sides and no features; exploration weighs each observed
    /// state's distances (λ₀ 4); and trades are on.
    ///
    /// Exploration and summary, on the full protocol (60 runs; 2nd-step simple / complex /
    /// new, practical experiences a run; seed 1, and seed 2 where given):
    ///
    /// | λ₀ | summary counts | simple | complex | new | experiences |
    /// | --- | --- | --- | --- | --- | --- |
    /// | 0 (the report's exploration) | every pair, differences | 0.93 | 0.92 | 0.91 | 431 |
    /// | 2 | every pair, differences | 0.95 | 0.97 | 0.91 | 427 |
    /// | 3 | every pair, differences | 0.96 / 0.96 | 0.99 / 0.98 | 0.92 / 0.93 | 428 / 433 |
    /// | 4 | every pair, differences | 0.96 / 0.96 | 0.99 / 0.99 | 0.91 / 0.92 | 429 / 428 |
    /// | 2 | changed pairs, differences | 0.96 / 0.96 | 1.00 / 1.00 | 0.95 / 0.97 | 405 / 404 |
    /// | 3 | changed pairs, differences | 0.96 / 0.96 | 1.00 / 1.00 | 0.94 / 0.95 | 408 / 412 |
    /// | 4 | changed pairs, differences | 0.96 / 0.96 | 1.00 / 1.00 | 0.96 / 0.96 | 406 / 410 |
    /// | 2 | changed pairs | 0.96 / 0.96 | 1.00 / 1.00 | 0.97 / 0.96 | 408 / 402 |
    /// | 3 | changed pairs | 0.96 / 0.96 | 1.00 / 1.00 | 0.97 / 0.98 | 409 / 409 |
    /// | 4 (the default) | changed pairs | 0.96 / 0.96 | 1.00 / 1.00 | 0.98 / 0.99 | 409 / 407 |
    ///
    /// The weights are what finds the imitator's grab–move–drop for the demonstrator's push
    /// (simple-12 and the toy tasks); counting only changed pairs makes a world that has
    /// disposed of one piece of trash read like one that never had it (the two-pieces task);
    /// dropping the difference counts stops a sofa of another texture from reading like trash
    /// of another texture (eval-move-stone, 6–11 failing runs of 60 with them, none without).
    /// Around the default, 40 hidden units gave 0.96 / 1.00 / 0.96, ε 6 0.96 / 1.00 / 0.96
    /// and ε 12 0.96 / 1.00 / 0.98 (seed 1). The per-slot blocks added to this summary learn
    /// simple-14 in 39 of 60 runs (simple 0.97) but lose the new group (0.68) as before.
    ///
    /// What the default input cannot learn: a task where a feature decides what to do (take
    /// the red block, not the blue one), since it sees no feature; `summary_differences` or
    /// `per_slot` bring features back at the cost measured above. And simple-14 (push the toy
    /// with ObjA beside it) can never be learned from it: carrying the toy to the corner while
    /// matched to the first observed state (toy held, ObjA left, corner reached) encodes
    /// exactly like grabbing the toy and matching the last one at once (toy held, ObjA still
    /// beside, corner not reached) — the same three changed pairs, ObjA's and the corner's
    /// swapped. Whatever the network, grab-move-drop then costs 11 more than grab alone.
    /// Only an input that tells ObjA from the corner (per-slot blocks, features) separates
    /// the two.
    ///
    /// Input and trades, before the two rows above existed (λ₀ 0, the summary with every
    /// pair and the differences), on the full protocol (60 runs, seed 1):
    ///
    /// | input | trades | simple | complex | new | experiences |
    /// | --- | --- | --- | --- | --- | --- |
    /// | per-slot blocks (before) | off | 0.93 | 0.86 | 0.57 | 437 |
    /// | per-slot + summary | off | 0.93 | 0.89 | 0.64 | 443 |
    /// | per-slot + summary | on | 0.93 | 0.93 | 0.66 | 442 |
    /// | summary alone | on | 0.92 | 0.89 | 0.85 | 434 |
    /// | summary alone, ε 8 (the default) | on | 0.93 | 0.92 | 0.91 | 431 |
    ///
    /// The per-slot blocks let the network tell objects apart by slot and feature value,
    /// which the complex group's toy task uses, but an object in another slot or with a
    /// value held out of training (the `new` group) then looks like nothing it was trained
    /// on. The summary alone generalises; its cost is one failing toy task (the toy is
    /// picked up but not carried: complex 0.89 against 0.93) and simple-12 (0 → −5, the
    /// trade that lets the toy task improve). Trades also end stalled verifications early:
    /// the protocol ran in 86 s instead of 438 s (ε 4 in these rows but the last).
    ///
    /// A 10-unit network fitted to a few hundred targets keeps a mean squared error of about
    /// 0.1–0.3, errors of the order of 0.6, so the orderings a 0.6 margin protects do not
    /// survive retraining. With the per-slot input, margins of 2, 4, 6 and 10 all learned
    /// and 4 did best on `imitate experiment --quick`. With the summary input the full
    /// protocol (seed 1) prefers wider margins: ε 2, 4, 6, 7, 8 and 10 gave 0.88, 0.89,
    /// 0.94, 0.92, 0.92 and 0.91 on the complex group and 0.79, 0.85, 0.90, 0.89, 0.91 and
    /// 0.91 on the new one, with 407, 434, 447, 435, 431 and 410 practical experiences;
    /// seed 2 gave 0.92 / 0.90 (ε 6) and 0.92 / 0.92 (ε 8). Eight keeps both groups above 0.9
    /// with room under the report's 450 experiences. A summary collides more pairs than
    /// per-slot blocks do, and a wider margin keeps the orderings of the pairs that differ
    /// apart when retraining moves the shared ones.
    ///
    /// σ₀: on the full protocol (60 runs, seed 1), practical experiences a run were 437 with
    /// σ₀ 15, 506 with 20 and 597 with 30, for the same 2nd-step scores within noise (simple
    /// 0.93 each; complex 0.86, 0.87, 0.89; new 0.57, 0.55, 0.54) and 60 of 60 stable runs
    /// each. Wider draws mostly try far-off policies that earn nothing, and each try costs
    /// an experience. On the quick protocol σ₀ 10 cut experiences further (225 against 272
    /// for 15) but lost on the complex and new groups. With the summary input and trades, at
    /// ε 4 (full protocol, seed 1), σ₀ 10, 15 and 20 gave 353, 434 and 494 experiences for
    /// 0.87, 0.89 and 0.91 on the complex group (0.84, 0.85, 0.86 on new; 0.92 on simple
    /// each): 15 is the widest that stays under the report's 450.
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
        PairEncoder::with_input(&self.vocabulary, self.input)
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
