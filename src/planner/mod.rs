//! Planning: A* over state pairs (§3.2, §4.1).
//!
//! [`astar`] is the search itself, generic over any space of internal states and any
//! distance over state pairs, so that the report's worked example of §4.1 can be its unit
//! test. [`household`] binds it to the household world: a task, an agent, and a
//! [`DistanceFunction`](crate::distance::DistanceFunction).

pub mod astar;
pub mod household;

pub use astar::{
    NodeId, PairDistance, PlanError, PlannerConfig, STOP_CHECK_INTERVAL, Search, SearchNode, StatePairSpace, Stop,
    StopReason, ZeroHeuristic,
};
pub use household::{Imitation, ImitationError, Plan, PolicyStep};
