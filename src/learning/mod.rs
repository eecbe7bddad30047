//! Learning to imitate (Algorithm 2.1, Fig. 4.2): explore, execute, derive, retrain, verify.
//!
//! * [`exploration`]: distances sampled around the network's (§4.4) and σ's decay (Eq. 4.6).
//! * [`derivation`]: the least distance changes that make A* choose a better policy (§4.5).

pub mod derivation;
pub mod exploration;
