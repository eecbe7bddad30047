//! `imitate`: a robot learns a task from a demonstration given by someone with a different
//! body (Kou & Huber, UT Arlington CSE-2006-3).
//!
//! The imitator plans with A* over state pairs (internal state, observed state), minimising
//! action cost plus a *distance function*, and learns that distance from rewards. See
//! `ARCHITECTURE.md` for a map of the modules and which way their dependencies point.

pub mod distance;
pub mod domain;
pub mod evaluate;
pub mod learning;
pub mod network;
pub mod planner;
pub mod server;
pub mod service;
pub mod storage;
pub mod task;
pub mod world;
