//! The generalisation group (`eval-generalise`) as a user meets it: listed by `imitate
//! tasks`, reported by `imitate evaluate`, and scored over a directory of networks with
//! `imitate evaluate --networks DIR`.

use crate::common::{fails_with, imitate, json};

use std::collections::BTreeMap;
use std::path::Path;

use serde_json::Value;

/// The four kinds, as the scenarios' ids name them.
const KINDS: [&str; 4] = ["lookalike", "context", "one-attribute", "relation"];

/// The scenarios on which Hand-coded's rules fall short of the best reward, and why
/// (docs/experiments.md, *Generalisation across contexts*):
///
/// * the toy with a decoy of the toy's colour beside it: Hand-coded charges an object that
///   matches nothing a mismatch on every state pair, and the toy's imitation (grab, move,
///   drop for a push) takes more steps than the demonstration has states, so the cheapest
///   plan walks to the toy and stops;
/// * the futon known by its relation to the sofa, where the sofa and its futon took the
///   other futon's (or sofa's) features: Hand-coded prefers exact feature matches to any
///   relation, so it pairs each demonstrated futon with the imitator's object that looks
///   like it and moves the wrong one.
const HAND_CODED_CANNOT: [&str; 5] = [
    "generalise-one-attribute-toy-orange",
    "generalise-relation-futon-swapped",
    "generalise-relation-futon-new-fabric",
    "generalise-relation-futon-leather",
    "generalise-relation-two-sofas",
];

fn kind_of(id: &str) -> &'static str {
    let rest = id.strip_prefix("generalise-").expect("a generalisation id");
    KINDS.into_iter().find(|k| rest.starts_with(&format!("{k}-"))).expect("a kind")
}

#[test]
fn the_group_is_listed_with_several_scenarios_of_each_kind() {
    let rows = json(&["tasks", "--set", "eval-generalise", "--json"]);
    let rows = rows.as_array().expect("an array");
    assert_eq!(rows.len(), 18);
    let mut per_kind: BTreeMap<&str, usize> = BTreeMap::new();
    for row in rows {
        assert_eq!(row["set"], "eval-generalise");
        *per_kind.entry(kind_of(row["id"].as_str().expect("an id"))).or_default() += 1;
    }
    for kind in KINDS {
        assert!(per_kind.get(kind).copied().unwrap_or(0) >= 3, "{kind}: {per_kind:?}");
    }
    let table = imitate(&["tasks"]);
    assert!(table.status.success());
    assert!(String::from_utf8_lossy(&table.stdout).contains("generalise-relation-futon-swapped"));
}

/// Each generalisation scenario's reward by id, from `evaluate --json`.
fn rewards(report: &Value) -> BTreeMap<String, (f64, f64)> {
    report["groups"]["generalise"]["instances"]
        .as_array()
        .expect("instances")
        .iter()
        .map(|i| {
            let id = i["id"].as_str().expect("an id").to_owned();
            (id, (i["reward"].as_f64().expect("a reward"), i["best"].as_f64().expect("a best")))
        })
        .collect()
}

#[test]
fn hand_coded_earns_the_best_on_every_scenario_but_those_its_rules_cannot_do() {
    let report = json(&["evaluate", "--distance", "hand-coded", "--json"]);
    let group = &report["groups"]["generalise"];
    assert_eq!(group["n"], 18);
    assert_eq!(group["n_ambiguous"], 0);
    let rewards = rewards(&report);
    assert_eq!(rewards.len(), 18);
    for (id, (reward, best)) in &rewards {
        assert!(*best > 0.0, "{id}: something can be earned");
        if HAND_CODED_CANNOT.contains(&id.as_str()) {
            assert!(*reward < 0.95 * best, "{id}: {reward} of {best}; update HAND_CODED_CANNOT and the docs");
        } else {
            assert!((reward - best).abs() < 1e-9, "{id}: {reward} of {best}");
        }
    }
    let table = imitate(&["evaluate", "--distance", "hand-coded"]);
    assert!(table.status.success());
    assert!(String::from_utf8_lossy(&table.stdout).lines().any(|l| l.starts_with("generalise ")));
}

#[test]
fn the_groups_results_do_not_depend_on_the_imitators_names_or_order() {
    let one = json(&["evaluate", "--distance", "hand-coded", "--names-seed", "1", "--json"]);
    let two = json(&["evaluate", "--distance", "hand-coded", "--names-seed", "2", "--json"]);
    let given = json(&["evaluate", "--distance", "hand-coded", "--names", "given", "--json"]);
    assert_eq!(rewards(&one), rewards(&two));
    assert_eq!(rewards(&one), rewards(&given));
    // The names did change: the policies are written in each presentation's own names.
    let actions = |r: &Value| r["groups"]["generalise"]["instances"][0]["actions"].clone();
    assert_ne!(actions(&one), actions(&two));
}

/// A protocol small enough for a debug build, as in `experiment.rs`: two runs of case 1.
const SMALL: &str = r#"{
  "runs": 2,
  "phase1": {"stability_window": 40, "max_steps": 120},
  "phase2": {"stability_window": 40, "max_steps": 120}
}"#;

fn path(p: &Path) -> &str {
    p.to_str().expect("utf-8")
}

#[test]
fn every_network_of_a_directory_is_scored_on_the_group() {
    let dir = tempfile::tempdir().expect("temp dir");
    let config = dir.path().join("small.json");
    std::fs::write(&config, SMALL).expect("write");
    let out = dir.path().join("out");
    let run = imitate(&["experiment", "--config", path(&config), "--cases", "1", "--seed", "3", "--out", path(&out)]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));

    // An experiment's output directory, whose networks are under networks/.
    let scored = json(&["evaluate", "--networks", path(&out), "--json"]);
    assert_eq!(scored["group"], "generalise");
    assert_eq!(scored["networks"], serde_json::json!(["case-1-run-0.json", "case-1-run-1.json"]));
    let scenarios = scored["scenarios"].as_array().expect("scenarios");
    assert_eq!(scenarios.len(), 18);
    let (mut pairs, mut reached) = (0, 0);
    let mut per_kind: BTreeMap<String, (u64, u64)> = BTreeMap::new();
    for s in scenarios {
        let values: Vec<f64> =
            s["networks"].as_array().expect("per network").iter().filter_map(Value::as_f64).collect();
        assert_eq!(values.len(), 2, "{s}");
        let here = values.iter().filter(|v| **v + 1e-9 >= 0.95).count() as u64;
        assert_eq!(s["reached"].as_u64(), Some(here), "{s}");
        let kind = s["kind"].as_str().expect("a kind");
        assert_eq!(kind, kind_of(s["id"].as_str().expect("an id")));
        let entry = per_kind.entry(kind.to_owned()).or_default();
        *entry = (entry.0 + here, entry.1 + 2);
        pairs += 2;
        reached += here;
        let hand = s["hand_coded"].as_f64().expect("hand-coded");
        assert_eq!(hand + 1e-9 >= 0.95, !HAND_CODED_CANNOT.contains(&s["id"].as_str().expect("an id")), "{s}");
    }
    assert_eq!(scored["pairs"]["pairs"].as_u64(), Some(pairs));
    assert_eq!(scored["pairs"]["reached"].as_u64(), Some(reached));
    assert_eq!(scored["hand_coded"]["reached"].as_u64(), Some(13));
    for (kind, (r, p)) in &per_kind {
        assert_eq!(scored["kinds"][kind]["reached"].as_u64(), Some(*r), "{kind}");
        assert_eq!(scored["kinds"][kind]["pairs"].as_u64(), Some(*p), "{kind}");
    }

    // Each network's figures are those `evaluate --network FILE` reports for the group.
    for (n, file) in ["case-1-run-0.json", "case-1-run-1.json"].into_iter().enumerate() {
        let single = json(&["evaluate", "--network", path(&out.join("networks").join(file)), "--json"]);
        for (s, instance) in scenarios.iter().zip(single["groups"]["generalise"]["instances"].as_array().expect("i")) {
            assert_eq!(s["id"], instance["id"]);
            assert_eq!(s["networks"][n], instance["normalized"], "{file}: {}", s["id"]);
        }
    }

    // A plain directory of network files, with something else beside them, and another
    // naming of the imitator's objects: the same figures.
    let plain = dir.path().join("plain");
    std::fs::create_dir(&plain).expect("mkdir");
    for file in ["case-1-run-0.json", "case-1-run-1.json"] {
        std::fs::copy(out.join("networks").join(file), plain.join(file)).expect("copy");
    }
    std::fs::write(plain.join("notes.txt"), "not a network").expect("write");
    let again = json(&["evaluate", "--networks", path(&plain), "--names-seed", "2", "--json"]);
    assert_eq!(again["networks"], scored["networks"]);
    assert_eq!(again["scenarios"], scored["scenarios"]);
    assert_eq!(again["pairs"], scored["pairs"]);

    let table = imitate(&["evaluate", "--networks", path(&plain)]);
    assert!(table.status.success(), "{}", String::from_utf8_lossy(&table.stderr));
    let text = String::from_utf8_lossy(&table.stdout);
    for line in ["generalise-lookalike-red-paper", "relation ", "all ", "hand-coded "] {
        assert!(text.contains(line), "{line} missing from\n{text}");
    }

    // Another group on request.
    let decided = json(&["evaluate", "--networks", path(&plain), "--group", "decided", "--json"]);
    assert_eq!(decided["scenarios"].as_array().map(Vec::len), Some(7));
    assert!(decided.get("kinds").is_none());
}

#[test]
fn a_directory_without_networks_and_a_missing_choice_are_clear_errors() {
    let dir = tempfile::tempdir().expect("temp dir");
    fails_with(&["evaluate", "--networks", path(dir.path())], "holds no network files");
    fails_with(&["evaluate", "--networks", path(&dir.path().join("absent"))], "cannot read");
    fails_with(
        &["evaluate", "--distance", "hand-coded", "--group", "decided"],
        "--group chooses the group that --networks",
    );
    for args in [
        &["evaluate"][..],
        &["evaluate", "--distance", "hand-coded", "--networks", path(dir.path())],
        &["plan", "--task", "simple-00"],
    ] {
        let out = imitate(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    }
}

#[test]
fn no_training_scenario_of_the_default_protocol_is_a_generalisation_scenario() {
    use imitate::learning::experiment::{ExperimentConfig, case_tasks};
    use imitate::task::TaskSet;
    use imitate::task::catalog::Catalog;
    let catalog = Catalog::builtin();
    let held: Vec<_> = catalog.generalise_group();
    assert_eq!(held.len(), 18);
    for case in &ExperimentConfig::report().cases {
        let tasks = case_tasks(catalog, case).expect("the report's cases build");
        // Phase 1 trains on the simple set, phase 2 on the families' scenarios.
        let training: Vec<_> =
            catalog.set(TaskSet::Simple).into_iter().chain(tasks.training.iter().flatten()).collect();
        for task in training.iter().chain(tasks.new_group.iter().collect::<Vec<_>>().iter()) {
            assert_ne!(task.set, TaskSet::EvalGeneralise, "case {}: {}", case.id, task.id);
            for scenario in &held {
                let same = task.demonstration == scenario.demonstration && task.environment == scenario.environment;
                assert!(!same, "case {}: {} is {}", case.id, task.id, scenario.id);
            }
        }
    }
}
