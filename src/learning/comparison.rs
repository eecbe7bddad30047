//! What an episode's reward means for learning (Fig. 4.2, "better than R̄ₖ"), decided in one
//! place for the experiment's learner ([`crate::learning::Learner::step`]) and the service's
//! reward post: both explore and compare, and must do so by the same rule. The exploring half
//! is one function too ([`crate::learning::exploration::Exploration::search`]); the service
//! only splits the step across two requests, the episode's and its reward's.
//!
//! * A greedy episode whose reward beats the task's best becomes the task's best policy: the
//!   network already yields it, so nothing needs learning. Only if it was planned by the
//!   network as it is now; a reward for an older version's policy says nothing of today's.
//! * An exploratory episode whose reward beats both the greedy policy's reward R̄ₖ and the
//!   task's best starts an improvement. Something must be known to beat: without either
//!   reward, a sampled policy cannot be told better than anything.

/// Rewards closer than this are equal: a JSON round trip may change the last bits.
pub const REWARD_TOLERANCE: f64 = 1e-9;

/// What a rewarded episode is for learning.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// Nothing changes.
    Nothing,
    /// The greedy policy is the task's new best, recorded without derivation.
    NewBest,
    /// The exploratory policy is better than R̄ₖ and the best: learn it.
    Improvement,
}

/// An episode's reward, and what it is compared with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Comparison {
    /// Whether the policy was sampled (exploration) rather than greedy.
    pub exploratory: bool,
    /// The episode's reward.
    pub reward: f64,
    /// R̄ₖ: the reward of the greedy policy of the episode's network version, if known.
    pub expected: Option<f64>,
    /// The task's best learned reward, if any.
    pub best: Option<f64>,
    /// Whether the episode was planned by the current network version.
    pub current_version: bool,
}

impl Comparison {
    /// The verdict.
    pub fn verdict(&self) -> Verdict {
        let beats = |known: Option<f64>| known.is_none_or(|k| self.reward > k + REWARD_TOLERANCE);
        if !self.exploratory {
            return if self.current_version && beats(self.best) { Verdict::NewBest } else { Verdict::Nothing };
        }
        let known = self.expected.is_some() || self.best.is_some();
        if known && beats(self.expected) && beats(self.best) { Verdict::Improvement } else { Verdict::Nothing }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn episode(exploratory: bool, reward: f64, expected: Option<f64>, best: Option<f64>) -> Comparison {
        Comparison { exploratory, reward, expected, best, current_version: true }
    }

    #[test]
    fn a_greedy_reward_above_the_best_is_the_new_best_only_for_the_current_network() {
        assert_eq!(episode(false, 5.0, None, None).verdict(), Verdict::NewBest);
        assert_eq!(episode(false, 5.0, Some(5.0), Some(4.0)).verdict(), Verdict::NewBest);
        assert_eq!(episode(false, 4.0, None, Some(4.0)).verdict(), Verdict::Nothing);
        let old = Comparison { current_version: false, ..episode(false, 5.0, None, Some(4.0)) };
        assert_eq!(old.verdict(), Verdict::Nothing);
    }

    #[test]
    fn an_exploratory_reward_must_beat_both_what_the_network_does_and_the_best() {
        assert_eq!(episode(true, 5.0, Some(4.0), Some(4.5)).verdict(), Verdict::Improvement);
        assert_eq!(episode(true, 5.0, Some(4.0), None).verdict(), Verdict::Improvement);
        assert_eq!(episode(true, 5.0, None, Some(4.0)).verdict(), Verdict::Improvement);
        assert_eq!(episode(true, 5.0, Some(5.0), Some(4.0)).verdict(), Verdict::Nothing);
        assert_eq!(episode(true, 5.0, Some(4.0), Some(6.0)).verdict(), Verdict::Nothing);
        assert_eq!(episode(true, 5.0 + 1e-12, Some(5.0), None).verdict(), Verdict::Nothing);
        // Nothing known to beat.
        assert_eq!(episode(true, 5.0, None, None).verdict(), Verdict::Nothing);
    }
}
