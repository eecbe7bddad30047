//! What the integration tests that run the `imitate` binary share.

#![allow(dead_code, reason = "each test binary uses a different part of this module")]

use std::process::{Command, Output};

use serde_json::Value;

/// Runs the real binary with these arguments.
pub fn imitate(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_imitate")).args(args).output().expect("the binary runs")
}

/// Runs the binary, which must succeed, and parses its stdout as JSON.
pub fn json(args: &[&str]) -> Value {
    let out = imitate(args);
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("JSON on stdout")
}

/// Runs the binary, which must exit with status 1 and name `message` on stderr, without a
/// panic.
pub fn fails_with(args: &[&str], message: &str) {
    let out = imitate(args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{args:?}: {stderr}");
    assert!(stderr.contains(message), "{args:?}: expected {message:?} in {stderr:?}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}

pub mod load;
pub mod raw;
pub mod service;
