//! The range of every numeric setting a client gives the service: a learner's configuration,
//! its action costs and the numbers of a task's reward rule. A value outside its range, or
//! not finite, is refused (422) before anything is stored; `openapi/openapi.json` gives the
//! same bounds as `minimum`/`maximum` (a test compares them with [`learning_settings`]).
//!
//! The bounds keep a learner usable, not just its numbers finite: σ₀, the margin or λ₀ of
//! 1e308 stay finite as settings but make every sampled distance or target infinite, so
//! every exploratory episode would fail. Each upper bound is far beyond what the report's
//! tasks use (rewards of tens, action costs 5–8, σ₀ 15, ε 8, λ₀ 4) and small enough that
//! sums along a search stay finite: a distance scaled by e^λ₀ ≤ e^10 ≈ 22,000, at most
//! 200,000 nodes of costs ≤ 1,000.
//!
//! The integer settings that size the work of a request (`hidden_units`, `max_updates`,
//! `max_derivations`, `node_budget`) are bounded by the server's [`Limits`]; `check_every`
//! and `patience` are bounded by the limits they count towards, and the network input's
//! count cap (`input.cap`) by the service's eight objects.

use std::fmt;

use super::Limits;
use crate::learning::LearningConfig;
use crate::task::{ScoreRule, Task};
use crate::world::AgentSpec;

/// An interval of allowed values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// The lower bound.
    pub min: f64,
    /// Whether the lower bound itself is refused.
    pub min_exclusive: bool,
    /// The upper bound.
    pub max: f64,
    /// Whether the upper bound itself is refused.
    pub max_exclusive: bool,
}

impl Range {
    /// [min, max].
    pub const fn closed(min: f64, max: f64) -> Self {
        Self { min, min_exclusive: false, max, max_exclusive: false }
    }

    /// (min, max].
    pub const fn above(min: f64, max: f64) -> Self {
        Self { min, min_exclusive: true, max, max_exclusive: false }
    }

    /// (min, max).
    pub const fn open(min: f64, max: f64) -> Self {
        Self { min, min_exclusive: true, max, max_exclusive: true }
    }

    /// Whether `value` is finite and within the range.
    pub fn contains(&self, value: f64) -> bool {
        let above = if self.min_exclusive { value > self.min } else { value >= self.min };
        let below = if self.max_exclusive { value < self.max } else { value <= self.max };
        value.is_finite() && above && below
    }
}

impl fmt::Display for Range {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let open = if self.min_exclusive { '(' } else { '[' };
        let close = if self.max_exclusive { ')' } else { ']' };
        write!(f, "a finite number in {open}{}, {}{close}", Shown(self.min), Shown(self.max))
    }
}

/// The cost of one action: the report's imitator pays 5 and 6, its demonstrator 8 for a push.
pub const ACTION_COST: Range = Range::closed(0.0, 1_000.0);

/// A reward rule's credit (`per_state`, `per_piece`, `full`): the catalog's are 20 and 80.
pub const SCORE_CREDIT: Range = Range::closed(-1_000_000.0, 1_000_000.0);

/// A reward rule's harm penalty per object destroyed (40 by default).
pub const HARM_PENALTY: Range = Range::closed(0.0, 1_000_000.0);

/// A numeric setting, its range, and the value given.
#[derive(Debug, Clone, PartialEq)]
pub struct Setting {
    /// The field's name.
    pub name: &'static str,
    /// Its range.
    pub range: Range,
    /// The value given.
    pub value: f64,
}

/// A setting outside its range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{name} must be {range}, not {}", Shown(*value))]
pub struct RangeError {
    /// Which setting (`config.margin`, `agent.actions.move`, …).
    pub name: String,
    /// Its range.
    pub range: Range,
    /// The value given.
    pub value: f64,
}

/// Every numeric setting of a learner's configuration with its range on a server with these
/// limits.
pub fn learning_settings(config: &LearningConfig, limits: &Limits) -> Vec<Setting> {
    let count = |name, max: f64, value: f64| Setting { name, range: Range::closed(1.0, max), value };
    vec![
        Setting { name: "sigma0", range: Range::above(0.0, 1_000.0), value: config.sigma0 },
        Setting { name: "gamma", range: Range::open(0.0, 1.0), value: config.gamma },
        count("sigma_every", 1_000_000.0, config.sigma_every as f64),
        Setting {
            name: "observed_weight_spread",
            range: Range::closed(0.0, 10.0),
            value: config.observed_weight_spread,
        },
        Setting { name: "margin", range: Range::closed(0.0, 1_000.0), value: config.margin },
        count("hidden_units", limits.max_hidden_units as f64, config.hidden_units as f64),
        count("max_updates", limits.max_updates as f64, config.max_updates as f64),
        count("check_every", limits.max_updates as f64, config.check_every as f64),
        count("max_derivations", limits.max_derivations as f64, config.max_derivations as f64),
        count("patience", limits.max_derivations as f64, config.patience as f64),
        Setting { name: "training_goal", range: Range::closed(0.0, 1_000.0), value: config.training_goal },
        count("input.cap", 8.0, config.input.cap as f64),
        count("node_budget", limits.max_node_budget as f64, config.node_budget as f64),
    ]
}

/// Checks every numeric setting of a learner's configuration.
pub fn check_learning_config(config: &LearningConfig, limits: &Limits) -> Result<(), RangeError> {
    learning_settings(config, limits)
        .into_iter()
        .try_for_each(|s| check(format!("config.{}", s.name), s.range, s.value))
}

/// Checks an agent's action costs.
pub fn check_agent(agent: &AgentSpec) -> Result<(), RangeError> {
    agent.actions().try_for_each(|(name, cost)| check(format!("agent.actions.{name}"), ACTION_COST, cost))
}

/// Checks the numbers of a task's reward rule.
pub fn check_task_reward(task: &Task) -> Result<(), RangeError> {
    let reward = &task.reward;
    let (name, credit) = match &reward.score {
        ScoreRule::StateMatch { per_state } => ("per_state", *per_state),
        ScoreRule::TrashCleaning { per_piece, .. } => ("per_piece", *per_piece),
        ScoreRule::ToyCollection { full, .. } => ("full", *full),
    };
    check(format!("task.reward.score.{name}"), SCORE_CREDIT, credit)?;
    check("task.reward.harm_penalty".to_owned(), HARM_PENALTY, reward.harm_penalty)
}

/// A number as people write it: `5000`, `10.5`, `1e308` (Display would spell out 309 digits).
struct Shown(f64);

impl fmt::Display for Shown {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.0.fract() == 0.0 && self.0.abs() < 1e15 {
            write!(f, "{:.0}", self.0)
        } else {
            write!(f, "{:?}", self.0)
        }
    }
}

fn check(name: String, range: Range, value: f64) -> Result<(), RangeError> {
    if range.contains(value) { Ok(()) } else { Err(RangeError { name, range, value }) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_defaults_are_within_their_ranges_and_the_bounds_are_as_documented() {
        let limits = Limits::default();
        assert_eq!(check_learning_config(&LearningConfig::default(), &limits), Ok(()));
        assert_eq!(check_agent(&AgentSpec::imitator()), Ok(()));
        assert_eq!(check_agent(&AgentSpec::demonstrator()), Ok(()));
        for task in crate::task::catalog::Catalog::builtin().tasks() {
            assert_eq!(check_task_reward(task), Ok(()), "{}", task.id);
        }
        let gamma = Range::open(0.0, 1.0);
        assert!(!gamma.contains(0.0) && gamma.contains(0.5) && !gamma.contains(1.0));
        assert!(ACTION_COST.contains(0.0) && ACTION_COST.contains(1_000.0) && !ACTION_COST.contains(1_000.1));
        assert!(!ACTION_COST.contains(f64::NAN) && !SCORE_CREDIT.contains(f64::INFINITY));
        assert_eq!(gamma.to_string(), "a finite number in (0, 1)");
        let error = RangeError { name: "x".to_owned(), range: ACTION_COST, value: 1000.5 };
        assert_eq!(error.to_string(), "x must be a finite number in [0, 1000], not 1000.5");
        let error = RangeError { name: "y".to_owned(), range: SCORE_CREDIT, value: 1e7 };
        assert_eq!(error.to_string(), "y must be a finite number in [-1000000, 1000000], not 10000000");
    }

    #[test]
    fn an_absurd_value_is_refused_with_its_name() {
        let limits = Limits::default();
        let huge = LearningConfig { margin: 1e308, ..LearningConfig::default() };
        let error = check_learning_config(&huge, &limits).expect_err("refused");
        assert_eq!(error.name, "config.margin");
        assert_eq!(error.to_string(), "config.margin must be a finite number in [0, 1000], not 1e308");
        let slow = LearningConfig { patience: 101, ..LearningConfig::default() };
        assert_eq!(check_learning_config(&slow, &limits).map_err(|e| e.name), Err("config.patience".to_owned()));
    }
}
