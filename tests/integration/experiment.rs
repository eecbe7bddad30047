//! `imitate experiment` as a user runs it, on a small protocol that still runs both phases
//! and every evaluation group.

use crate::common::imitate;

use std::path::Path;
use std::process::Output;

/// A protocol small enough for a debug build: one case, one run, short phases.
const SMALL: &str = r#"{
  "runs": 1,
  "phase1": {"stability_window": 40, "max_steps": 120},
  "phase2": {"stability_window": 40, "max_steps": 120}
}"#;

fn write(dir: &Path, name: &str, text: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, text).expect("write");
    path.to_str().expect("utf-8").to_owned()
}

/// Everything but the wall-time line, which no seed can make reproducible.
fn table(out: &Output) -> String {
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).lines().filter(|l| !l.starts_with("wall time")).collect::<Vec<_>>().join("\n")
}

#[test]
fn the_same_seed_prints_the_same_table_on_one_thread_and_on_two() {
    let dir = tempfile::tempdir().expect("temp dir");
    let config = write(dir.path(), "small.json", &SMALL.replace("\"runs\": 1", "\"runs\": 2"));
    let args = |threads: &'static str| {
        ["experiment", "--config", &config, "--cases", "1", "--seed", "5", "--threads", threads]
    };
    let one = table(&imitate(&args("1")));
    let two = table(&imitate(&args("2")));
    assert_eq!(one, two);
    for row in ["Random", "1st", "2nd", "Hand-coded", "stable runs:", "Table 4.1:"] {
        assert!(one.contains(row), "{row} missing from\n{one}");
    }
}

#[test]
fn out_writes_the_report_the_charts_and_the_networks() {
    let dir = tempfile::tempdir().expect("temp dir");
    let config = write(dir.path(), "small.json", SMALL);
    let out = dir.path().join("out");
    let out_str = out.to_str().expect("utf-8");
    let result = imitate(&["experiment", "--config", &config, "--cases", "2", "--out", out_str]);
    assert!(result.status.success(), "{}", String::from_utf8_lossy(&result.stderr));
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).expect("report.json")).expect("JSON");
    assert_eq!(report["runs"].as_array().map(Vec::len), Some(1));
    assert!(report["runs"][0]["phase2"]["steps"].as_u64().expect("steps") > 0, "the second phase ran");
    for group in ["simple", "complex", "new"] {
        assert!(report["all"]["scores"]["2nd"][group][0].is_number(), "{group}");
    }
    let markdown = std::fs::read_to_string(out.join("report.md")).expect("report.md");
    assert!(markdown.contains("| Hand-coded |"));
    for chart in ["overall.svg", "overall-stable.svg", "case-2.svg", "case-2-stable.svg"] {
        let svg = std::fs::read_to_string(out.join(chart)).expect(chart);
        assert!(svg.starts_with("<svg") && svg.contains("reward / best"), "{chart}");
    }
    // The learning curve: measured from the first experience to the last, the phase boundary
    // among the points, and averaged onto one axis in the CSV beside the SVG.
    let run = &report["runs"][0];
    let curve = &run["curve"];
    let points = curve["points"].as_array().expect("curve points");
    let experiences: Vec<u64> = points.iter().map(|p| p["experiences"].as_u64().expect("experiences")).collect();
    assert_eq!(experiences.first(), Some(&0));
    assert_eq!(experiences.last(), run["counters"]["practical_experiences"].as_u64().as_ref());
    assert!(experiences.windows(2).all(|w| w[0] <= w[1]), "{experiences:?}");
    let boundary = curve["phase2_from"].as_u64().expect("phase2_from");
    assert!(experiences.contains(&boundary), "the boundary {boundary} is measured: {experiences:?}");
    for p in points {
        for set in ["simple", "complex"] {
            assert!(p[set].as_f64().is_some_and(|v| (-0.2..=1.2).contains(&v)), "{p}");
        }
    }
    let csv = std::fs::read_to_string(out.join("case-2-curve.csv")).expect("case-2-curve.csv");
    let mut rows = csv.lines();
    assert_eq!(rows.next(), Some("experiences,simple_mean,simple_sd,complex_mean,complex_sd,runs_practising"));
    let rows: Vec<&str> = rows.collect();
    assert_eq!(rows.len(), 101, "an even axis of 100 steps");
    assert!(rows[0].starts_with("0,"));
    assert!(rows[100].starts_with(&format!("{},", experiences.last().expect("a point"))));
    let svg = std::fs::read_to_string(out.join("case-2-curve.svg")).expect("case-2-curve.svg");
    for label in ["practical experiences", "phase 2 begins", "simple instances", "complex families"] {
        assert!(svg.contains(label), "{label} missing from the curve");
    }
    let network = out.join("networks/case-2-run-0.json");
    let evaluated = imitate(&["evaluate", "--network", network.to_str().expect("utf-8"), "--json"]);
    assert!(evaluated.status.success(), "{}", String::from_utf8_lossy(&evaluated.stderr));
    let evaluated: serde_json::Value = serde_json::from_slice(&evaluated.stdout).expect("JSON");
    assert_eq!(evaluated["distance"], "network");
}

#[test]
fn held_out_values_never_seen_in_training_still_run() {
    let dir = tempfile::tempdir().expect("temp dir");
    let config = r#"{
      "runs": 1,
      "phase1": {"stability_window": 20, "max_steps": 60},
      "phase2": {"stability_window": 20, "max_steps": 60},
      "cases": [{"id": 7, "variations": [
        {"base": "trash-paper", "family": "trash", "objects": ["ObjA"], "attribute": "texture",
         "train": ["METAL"], "test": ["VELVET"]}
      ]}]
    }"#;
    let config = write(dir.path(), "purple.json", config);
    let out = imitate(&["experiment", "--config", &config, "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert!(report["runs"][0]["instances"]["2nd"]["eval-trash-velvet"].is_number());
}

#[test]
fn invalid_protocols_are_refused_with_a_clear_message() {
    let dir = tempfile::tempdir().expect("temp dir");
    let fails = |args: &[&str], message: &str| {
        let out = imitate(args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {stderr}");
        assert!(stderr.contains(message), "{args:?}: expected {message:?} in {stderr}");
    };
    fails(&["experiment", "--quick", "--cases", "4"], "unknown case 4");
    fails(&["experiment", "--quick", "--runs", "0"], "at least one run");
    let sigma = write(dir.path(), "sigma.json", r#"{"learning": {"sigma0": 0}}"#);
    fails(&["experiment", "--config", &sigma], "sigma0 must be");
    let gamma = write(dir.path(), "gamma.json", r#"{"learning": {"gamma": 1.2}}"#);
    fails(&["experiment", "--config", &gamma], "gamma must be in (0, 1)");
    let typo = write(dir.path(), "typo.json", r#"{"learnin": {}}"#);
    fails(&["experiment", "--config", &typo], "not a valid experiment configuration");
}
