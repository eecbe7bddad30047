//! Distance functions D(observed, internal) ≥ 0: how unlike an internal state is to the
//! observed state it is matched with (§3.2, §4.6).
//!
//! The planner only knows the [`DistanceFunction`] trait. This module holds the two baselines
//! of §5.4: [`RandomDistance`] (knows nothing) and [`HandCodedDistance`] (knows the training
//! tasks). The learned network (`crate::network`) implements the same trait.

pub(crate) mod assignment;
mod hand_coded;
mod random;

pub use hand_coded::{CarryRule, FeatureWildcard, HandCodedDistance, HandCodedRules};
pub use random::RandomDistance;

use crate::world::Scene;

/// A distance between an observed state and an internal state.
///
/// Contract: every value is finite and ≥ 0 (A* relies on it), and the same pair always gets
/// the same value. Implementations see [`Scene`]s only: each side's objects with their
/// features and relations, never a name, the order a world lists its objects in, or an
/// object's role in a task. Which observed object an internal one stands for is theirs to
/// work out from features and relations (DESIGN.md, *Correspondence*).
pub trait DistanceFunction: Send + Sync {
    /// A short name for reports: `hand-coded`, `random`, `network`.
    fn name(&self) -> &str;

    /// D(observed, internal).
    fn distance(&self, observed: &Scene, internal: &Scene) -> f64;

    /// D(observed, s) for many internal states at once.
    ///
    /// A* asks for a whole successor set in one call, which lets a network evaluate it as
    /// one batched forward pass. The default calls [`DistanceFunction::distance`] in turn.
    fn distances(&self, observed: &Scene, internals: &[&Scene]) -> Vec<f64> {
        internals.iter().map(|internal| self.distance(observed, internal)).collect()
    }
}

impl<D: DistanceFunction + ?Sized> DistanceFunction for &D {
    fn name(&self) -> &str {
        (**self).name()
    }

    fn distance(&self, observed: &Scene, internal: &Scene) -> f64 {
        (**self).distance(observed, internal)
    }

    fn distances(&self, observed: &Scene, internals: &[&Scene]) -> Vec<f64> {
        (**self).distances(observed, internals)
    }
}

impl<D: DistanceFunction + ?Sized> DistanceFunction for Box<D> {
    fn name(&self) -> &str {
        (**self).name()
    }

    fn distance(&self, observed: &Scene, internal: &Scene) -> f64 {
        (**self).distance(observed, internal)
    }

    fn distances(&self, observed: &Scene, internals: &[&Scene]) -> Vec<f64> {
        (**self).distances(observed, internals)
    }
}
