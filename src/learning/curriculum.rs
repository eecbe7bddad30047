//! The two-phase curriculum of §5.2: a phase practises a list of task families until no
//! better policy has been found for a number of steps (the report's stability criterion,
//! taken literally: finding again a better policy whose learning failed counts as finding
//! one) or until a step limit.

use rand::{Rng, RngExt};
use serde::{Deserialize, Serialize};

use super::learner::{Learner, LearningError, StepOutcome};
use crate::task::Task;

/// When a phase ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhaseConfig {
    /// The phase is *stable*, and ends, after this many steps without a better policy found,
    /// whether learning it is tried or was tried and failed before (the report: 6,000).
    pub stability_window: u64,
    /// The phase ends, unstable, after this many steps at most.
    pub max_steps: u64,
}

/// How a phase went.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct PhaseOutcome {
    /// Steps taken.
    pub steps: u64,
    /// Whether it ended by the stability criterion.
    pub stable: bool,
    /// Better policies found and tried.
    pub improvements: u64,
    /// Better policies found again whose learning had failed on the same network version.
    pub known_failures: u64,
    /// The longest stretch of steps without a better policy.
    pub longest_stretch: u64,
}

/// Runs one phase. Each step takes the next family in turn and, within it, a scenario drawn
/// at random (§5.2.2: "different scenarios are chosen randomly during each training step").
/// `on_step` sees every step's outcome and the learner after it.
pub fn run_phase<R: Rng>(
    learner: &mut Learner,
    families: &[Vec<Task>],
    config: &PhaseConfig,
    rng: &mut R,
    mut on_step: impl FnMut(&StepOutcome, &Learner),
) -> Result<PhaseOutcome, LearningError> {
    let mut outcome = PhaseOutcome { steps: 0, stable: false, improvements: 0, known_failures: 0, longest_stretch: 0 };
    let families: Vec<&Vec<Task>> = families.iter().filter(|f| !f.is_empty()).collect();
    if families.is_empty() {
        outcome.stable = true;
        return Ok(outcome);
    }
    let mut stretch = 0u64;
    while outcome.steps < config.max_steps {
        let family = families[(outcome.steps % families.len() as u64) as usize];
        let task = &family[rng.random_range(0..family.len())];
        let step = learner.step(task)?;
        on_step(&step, learner);
        outcome.steps += 1;
        outcome.improvements += u64::from(step.improved);
        outcome.known_failures += u64::from(step.known_failure);
        if step.improved || step.known_failure {
            stretch = 0;
        } else {
            stretch += 1;
            outcome.longest_stretch = outcome.longest_stretch.max(stretch);
            if stretch >= config.stability_window {
                outcome.stable = true;
                break;
            }
        }
    }
    Ok(outcome)
}
