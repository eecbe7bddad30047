//! PDDL domains from the command line: the kitchen written in PDDL (`domains/pddl/`) is the
//! kitchen of `domains/kitchen.json` in everything a user sees, and what PDDL can say that
//! imitate does not read is refused with the construct and the file named.

use std::path::Path;

use serde_json::Value;

use crate::common::{fails_with, imitate, json};

const KITCHEN: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/domains/kitchen.json");
const KITCHEN_PDDL: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/domains/pddl/kitchen.json");
const KITCHEN_TASKS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/domains/kitchen-tasks");
const KITCHEN_CATALOG: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/domains/kitchen-catalog.json");
const KITCHEN_PROTOCOL: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/domains/kitchen-protocol.json");

fn stdout(args: &[&str]) -> String {
    let out = imitate(args);
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).into_owned()
}

#[test]
fn the_kitchen_written_in_pddl_plans_evaluates_and_learns_as_its_domain_file_does() {
    for distance in ["hand-coded", "random"] {
        let json_table = stdout(&["evaluate", "--domain", KITCHEN, "--tasks", KITCHEN_TASKS, "--distance", distance]);
        let pddl_table =
            stdout(&["evaluate", "--domain", KITCHEN_PDDL, "--tasks", KITCHEN_TASKS, "--distance", distance]);
        assert_eq!(pddl_table, json_table, "{distance}");
    }
    let task = format!("{KITCHEN_TASKS}/red-cup-in-cupboard.json");
    let plan = |domain: &str| {
        let mut plan = json(&["plan", "--domain", domain, "--task-file", &task, "--distance", "hand-coded", "--json"]);
        assert_eq!(plan["score"]["reward"], plan["best"], "{plan}");
        plan.as_object_mut().expect("an object").remove("domain");
        plan
    };
    assert_eq!(plan(KITCHEN_PDDL), plan(KITCHEN));
    // Learning too: one run of the kitchen's quick protocol gives the same scores, run for
    // run, instance for instance.
    let experiment = |domain: &str| {
        let mut report = json(&[
            "experiment",
            "--domain",
            domain,
            "--catalog",
            KITCHEN_CATALOG,
            "--config",
            KITCHEN_PROTOCOL,
            "--quick",
            "--runs",
            "1",
            "--threads",
            "1",
            "--json",
        ]);
        let report = report.as_object_mut().expect("an object");
        report.retain(|key, _| key == "all" || key == "runs");
        for run in report["runs"].as_array_mut().expect("runs") {
            run.as_object_mut().expect("a run").remove("seconds");
        }
        Value::Object(report.clone())
    };
    let from_pddl = experiment(KITCHEN_PDDL);
    assert!(from_pddl["runs"][0]["instances"]["hand-coded"].as_object().is_some_and(|i| i.len() >= 17), "{from_pddl}");
    assert!(from_pddl == experiment(KITCHEN), "the PDDL kitchen learns otherwise: {from_pddl}");
}

#[test]
fn domain_import_prints_the_domain_file_the_service_takes() {
    let file = json(&["domain", "import", KITCHEN_PDDL]);
    assert_eq!(file["domain"], "kitchen");
    assert_eq!(file["imitator"], serde_json::json!(["move", "pick", "place-in", "place-on"]));
    let demonstrator = file["demonstrator"].as_array().expect("a list");
    assert_eq!(demonstrator.len(), 6, "{demonstrator:?}");
    let pick = file["actions"].as_array().expect("actions").iter().find(|a| a["name"] == "pick").expect("pick");
    assert_eq!(pick["parameters"], serde_json::json!([{"name": "?item", "kinds": ["item"]}]));
    assert_eq!(pick["cost"], 4.0);
    // The printed file is an ordinary domain file: it checks, and plans as the kitchen does.
    let dir = tempfile::tempdir().expect("a temp dir");
    let path = dir.path().join("kitchen.json");
    std::fs::write(&path, file.to_string()).expect("write");
    let path = path.to_str().expect("UTF-8");
    assert!(stdout(&["domain", "check", path]).contains("domain kitchen is valid"));
    let table = stdout(&["evaluate", "--domain", path, "--tasks", KITCHEN_TASKS, "--distance", "hand-coded"]);
    let kitchen = stdout(&["evaluate", "--domain", KITCHEN, "--tasks", KITCHEN_TASKS, "--distance", "hand-coded"]);
    assert_eq!(table, kitchen);
    fails_with(&["domain", "import", KITCHEN], "not a PDDL domain description");
}

/// A copy of the PDDL kitchen in a temp dir, with `change` applied to the imitator's file.
fn kitchen_copy(dir: &Path, change: impl Fn(String) -> String) -> String {
    let source = Path::new(KITCHEN_PDDL).parent().expect("a folder");
    for name in ["kitchen.json", "kitchen-demonstrator.pddl"] {
        std::fs::copy(source.join(name), dir.join(name)).expect("copy");
    }
    let imitator = std::fs::read_to_string(source.join("kitchen-imitator.pddl")).expect("read");
    let changed = change(imitator.clone());
    assert_ne!(changed, imitator, "the change applies");
    std::fs::write(dir.join("kitchen-imitator.pddl"), changed).expect("write");
    dir.join("kitchen.json").to_str().expect("UTF-8").to_owned()
}

/// A change to a PDDL file's text.
type Change = fn(String) -> String;

#[test]
fn what_imitate_does_not_read_is_refused_with_the_file_and_the_construct_named() {
    let cases: [(&str, Change, &str); 6] = [
        (
            "a parse error",
            |s| s.replacen(":precondition (and (at ?target", ":precondtion (and (at ?target", 1),
            "kitchen-imitator.pddl: not a PDDL domain: the parser stops at line 16, at `(:action move`",
        ),
        (
            "a parenthesis missing",
            |s| s.replace("(agent-at ?here) (not", "(agent-at ?here (not"),
            "kitchen-imitator.pddl: line 16: a ) is missing in the form opened here: line 21 opens a section inside it",
        ),
        (
            "a requirement",
            |s| s.replace(":action-costs)", ":action-costs :conditional-effects)"),
            "kitchen-imitator.pddl: :requirements: :conditional-effects is not supported",
        ),
        (
            "a disjunction",
            |s| {
                s.replacen("(agent-at ?spot) (held ?item))", "(agent-at ?spot) (or (held ?item) (held ?container)))", 1)
            },
            "action place-in: or (:disjunctive-preconditions) is not supported (write one action per alternative)",
        ),
        (
            "an argument that can be the floor",
            |s| s.replace(":parameters (?target - thing ?spot ?here)", ":parameters (?target ?spot ?here)"),
            "action move: argument ?target can stand for a thing of kind floor, which is never observed",
        ),
        (
            "a two-sided action written differently",
            |s| s.replace("(increase (total-cost) 6)", "(increase (total-cost) 3)"),
            "action move is written differently in",
        ),
    ];
    for (what, change, message) in cases {
        let dir = tempfile::tempdir().expect("a temp dir");
        let path = kitchen_copy(dir.path(), change);
        fails_with(&["domain", "check", &path], message);
        // Nothing plans on it either.
        let task = format!("{KITCHEN_TASKS}/cup-in-cupboard.json");
        let out = imitate(&["plan", "--domain", &path, "--task-file", &task, "--distance", "hand-coded"]);
        assert_eq!(out.status.code(), Some(1), "{what}");
        assert!(String::from_utf8_lossy(&out.stderr).contains(message), "{what}");
    }
}

#[test]
fn the_blocks_world_read_from_pddl_stacks_with_the_robots_operators_where_the_person_shifted() {
    let blocks = concat!(env!("CARGO_MANIFEST_DIR"), "/domains/pddl/blocks.json");
    let tasks = concat!(env!("CARGO_MANIFEST_DIR"), "/domains/pddl/blocks-tasks");
    assert!(stdout(&["domain", "check", blocks]).contains("handempty/0"));
    let plan = |task: &str| {
        let task = format!("{tasks}/{task}.json");
        json(&["plan", "--domain", blocks, "--task-file", &task, "--distance", "hand-coded", "--json"])
    };
    // The person shifted a block in one motion; the robot lifts and stacks it, and its
    // world lists a green block more, in another order.
    let stack = plan("stack-red-on-blue");
    let actions: Vec<&str> = stack["actions"].as_array().expect("actions").iter().filter_map(Value::as_str).collect();
    assert_eq!(actions, ["pick-up(Red)", "stack(Red, Blue)"]);
    assert_eq!(stack["score"]["reward"], stack["best"]);
    let over = plan("move-red-from-yellow-onto-blue");
    let actions: Vec<&str> = over["actions"].as_array().expect("actions").iter().filter_map(Value::as_str).collect();
    assert_eq!(actions, ["unstack(Red, Yellow)", "stack(Red, Blue)"]);
    // Taking a block off onto the table the robot can do (the exhaustive search's best: 20
    // for the end, less unstack and put-down), though what the observer sees of it, a link
    // gone, is not yet told apart from a block still in the hand (docs/domains.md).
    assert_eq!(plan("take-red-off-blue")["best"], 18.0);
}
