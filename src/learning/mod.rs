//! Learning to imitate (Algorithm 2.1, Fig. 4.2): explore, execute, derive, retrain, verify.
//!
//! * [`exploration`]: distances sampled around the network's (§4.4) and σ's decay (Eq. 4.6).
//! * [`derivation`]: the least distance changes that make A* choose a better policy (§4.5).
//! * [`learner`]: one imitator's training step, improvement and verification (Fig. 4.2).
//! * [`comparison`]: what a rewarded episode means for learning, for the learner and the
//!   service alike.
//! * [`config`]: the hyper-parameters.
//! * [`curriculum`], [`experiment`], [`curve`], [`report`]: the report's protocol, its
//!   learning curves and its tables.

pub mod comparison;
pub mod config;
pub mod curriculum;
pub mod curve;
pub mod derivation;
pub mod experiment;
pub mod exploration;
pub mod learner;
pub mod report;

pub use config::{ConfigError, LearningConfig};
pub use learner::{
    Begun, Counters, FailedAttempt, Improvement, ImprovementRun, KnownReward, LearnedPolicy, Learner, LearnerMemory,
    LearningError, RewardSource, Stage, StepOutcome, StoredTarget,
};
