//! The integration tests that need no process of their own to kill or load: the binary as
//! a user runs it, the server in-process on a random loopback port over a fresh SQLite
//! file, the document and the catalog checked against what they describe. One test binary
//! instead of one per file: each links the whole crate, which was most of a cold run.
//! `connections`, `load` and `service_process` stay binaries of their own: they time
//! connections, load the machine or kill servers, and must not share it with these.

#[path = "../common/mod.rs"]
mod common;

mod api;
mod cli;
mod domains;
mod experiment;
mod generalise;
mod healthcheck;
mod jobs;
mod learner;
mod migrations;
mod net_cli;
mod observability;
mod openapi;
mod pddl;
mod planning;
mod reference;
mod schema;
mod service_domains;
mod service_learning;
