//! The command line as a user runs it: the real binary, its output and its exit code.

use crate::common::{fails_with, imitate, json};

use serde_json::Value;

#[test]
fn tasks_lists_every_set_with_the_documented_fields() {
    let all = json(&["tasks", "--json"]);
    let rows = all.as_array().expect("an array");
    assert_eq!(rows.len(), 77);
    let count = |set: &str| rows.iter().filter(|r| r["set"] == set).count();
    assert_eq!(
        (
            count("simple"),
            count("complex"),
            count("eval-simple"),
            count("eval-complex"),
            count("eval-new"),
            count("eval-decided"),
            count("eval-generalise")
        ),
        (27, 14, 3, 6, 2, 7, 18)
    );
    let toy = rows.iter().find(|r| r["id"] == "toy-blue").expect("listed");
    assert_eq!(toy["kind"], "toy-collection");
    assert_eq!(toy["demonstration_length"], 3);
    assert_eq!(toy["objects"].as_array().map(Vec::len), Some(3));
    let simple = json(&["tasks", "--set", "simple", "--json"]);
    assert_eq!(simple.as_array().map(Vec::len), Some(27));
}

#[test]
fn toy_collection_demonstrated_with_push_is_imitated_with_grab_move_drop() {
    let plan = json(&["plan", "--task", "toy-blue", "--distance", "hand-coded", "--json"]);
    let actions: Vec<&str> = plan["actions"].as_array().expect("actions").iter().filter_map(Value::as_str).collect();
    assert_eq!(actions, ["move(Toy)", "grab(Toy)", "move(ToyCorner)", "drop"]);
    assert_eq!(plan["score"]["task_score"], 80.0, "full task credit");
    assert_eq!(plan["score"]["reward"], 58.0);
    assert!(plan["nodes_expanded"].as_u64().expect("a count") > 0);
}

#[test]
fn the_hand_coded_distance_earns_the_best_reward_whatever_the_names() {
    let given = json(&["evaluate", "--distance", "hand-coded", "--names", "given", "--json"]);
    let random = json(&["evaluate", "--distance", "random", "--seed", "1", "--json"]);
    for group in ["simple", "complex", "new", "decided"] {
        let g = &given["groups"][group];
        let (mean, best) = (g["mean"].as_f64().expect("mean"), g["best"].as_f64().expect("best"));
        assert!(mean >= best - 1e-9, "{group}: {mean} < {best}");
        let r = random["groups"][group]["mean"].as_f64().expect("mean");
        assert!(r < 0.5 * best, "{group}: random {r} is not clearly below best {best}");
    }
    // The three instances no distance can decide are counted apart, not in the means.
    assert_eq!(given["groups"]["simple"]["n"], 24);
    assert_eq!(given["groups"]["simple"]["n_ambiguous"], 3);
    assert_eq!(given["groups"]["complex"]["n"], 14);
    assert_eq!(given["groups"]["new"]["n"], 7);
    assert_eq!(given["groups"]["decided"]["n"], 7);
    // Under fresh names too, every instance but the three whose demonstration cannot say
    // which of two look-alike objects it shows earns its best; those three are marked
    // ambiguous, whichever way A*'s tie falls.
    for seed in ["1", "2", "3"] {
        let fresh = json(&["evaluate", "--distance", "hand-coded", "--names-seed", seed, "--json"]);
        // The generalisation group holds scenarios Hand-coded cannot do (tests/integration/generalise.rs).
        let groups = fresh["groups"].as_object().expect("groups");
        for group in groups.iter().filter(|(name, _)| *name != "generalise").map(|(_, group)| group) {
            for instance in group["instances"].as_array().expect("instances") {
                let id = instance["id"].as_str().expect("an id");
                let ambiguous = ["simple-15", "simple-16", "simple-20"].contains(&id);
                assert_eq!(instance["ambiguous"], ambiguous, "names seed {seed}, {id}");
                let (reward, best) = (instance["reward"].as_f64(), instance["best"].as_f64());
                if !ambiguous {
                    assert_eq!(reward, best, "names seed {seed}, {id}: {instance}");
                }
            }
        }
    }
}

#[test]
fn the_same_seed_prints_the_same_evaluation() {
    let a = imitate(&["evaluate", "--distance", "random", "--seed", "7"]);
    let b = imitate(&["evaluate", "--distance", "random", "--seed", "7"]);
    assert!(a.status.success());
    assert_eq!(a.stdout, b.stdout);
    let c = imitate(&["evaluate", "--distance", "random", "--seed", "8"]);
    assert_ne!(a.stdout, c.stdout);
}

#[test]
fn an_unknown_task_is_a_clear_error() {
    fails_with(&["plan", "--task", "no-such-task", "--distance", "hand-coded"], "unknown task \"no-such-task\"");
}

#[test]
fn a_demonstration_with_an_unknown_object_is_a_clear_error() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("task.json");
    let task = r#"{"id": "cup",
        "demonstration": {"observed": {"objects": [{"name": "Cup", "features": {"color": "RED"}}],
                                       "states": [{"Cup": "AWAY"}, {"Cup": "NEXT", "Lamp": "AWAY"}]}},
        "environment": {"objects": [{"name": "Cup", "features": {"color": "RED"}, "mobility": "carriable"}]},
        "reward": {"score": {"rule": "state-match", "per_state": 20}}}"#;
    std::fs::write(&path, task).expect("write");
    let path = path.to_str().expect("utf-8 path");
    fails_with(&["plan", "--task-file", path, "--distance", "hand-coded"], "refers to \"Lamp\"");
    std::fs::write(dir.path().join("task.json"), task.replace(r#", "Lamp": "AWAY""#, "")).expect("write");
    let plan = json(&["plan", "--task-file", path, "--distance", "hand-coded", "--json"]);
    assert_eq!(plan["actions"][0], "move(Cup)");
}

#[test]
fn an_agent_without_the_needed_actions_is_a_clear_error() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("agent.json");
    std::fs::write(&path, r#"{"actions": {"move": 6, "drop": 5}}"#).expect("write");
    let path = path.to_str().expect("utf-8 path");
    fails_with(
        &["plan", "--task", "trash-paper", "--distance", "hand-coded", "--agent", path],
        "lacks actions the task needs",
    );
    std::fs::write(path, r#"{"actions": {"move": -6}}"#).expect("write");
    fails_with(&["plan", "--task", "trash-paper", "--distance", "hand-coded", "--agent", path], "finite number ≥ 0");
}

#[test]
fn a_search_past_its_node_budget_is_a_clear_error() {
    fails_with(
        &["plan", "--task", "new-double-trash", "--distance", "random", "--node-budget", "3"],
        "budget of 3 nodes",
    );
}

#[test]
fn a_task_too_large_for_the_best_reward_search_is_still_planned() {
    // Six pieces of GREEN trash, an obstacle and a bin: more than 100,000 reachable states.
    let textures = ["PAPER", "METAL", "GLASS", "STONE", "WOOD", "COTTON"];
    let mut objects = vec![
        serde_json::json!({"name": "Bin", "features": {"color": "BLACK", "texture": "PLASTIC"}, "mobility": "disposal"}),
        serde_json::json!({"name": "Rock", "features": {"color": "RED", "texture": "WOOD"}, "mobility": "fixed"}),
    ];
    let mut actions = Vec::new();
    let mut trash = Vec::new();
    for (i, texture) in textures.iter().enumerate() {
        let name = format!("T{i}");
        objects.push(
            serde_json::json!({"name": name, "features": {"color": "GREEN", "texture": texture}, "mobility": "carriable"}),
        );
        actions.extend([
            serde_json::json!({"move": name}),
            serde_json::json!({"grab": name}),
            serde_json::json!({"move": "Bin"}),
            serde_json::json!("drop"),
        ]);
        trash.push(name);
    }
    let task = serde_json::json!({
        "id": "six-pieces",
        "demonstration": {"scripted": {"environment": {"objects": objects}, "actions": actions}},
        "environment": {"objects": objects},
        "reward": {"score": {"rule": "trash-cleaning", "trash": trash, "bin": "Bin", "per_piece": 80}},
    });
    let dir = tempfile::tempdir().expect("temp dir");
    let file = dir.path().join("six.json");
    std::fs::write(&file, task.to_string()).expect("written");
    let path = file.to_str().expect("utf-8");
    let plan = json(&["plan", "--task-file", path, "--distance", "hand-coded", "--json"]);
    assert_eq!(plan["best"], Value::Null, "{plan}");
    assert_eq!(plan["actions"].as_array().map(Vec::len), Some(24), "{plan}");
    assert_eq!(plan["score"]["task_score"], 480.0, "every piece in the bin");
    let text = imitate(&["plan", "--task-file", path, "--distance", "hand-coded"]);
    assert!(text.status.success());
    assert!(String::from_utf8_lossy(&text.stdout).contains("best unknown"));
}

#[test]
fn zero_threads_is_a_usage_error() {
    let out = imitate(&["experiment", "--quick", "--threads", "0"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("--threads"), "{stderr}");
    assert!(out.stdout.is_empty(), "no experiment ran");
}

#[test]
fn worker_counts_out_of_range_are_usage_errors() {
    for args in [
        &["serve", "--workers", "1025"][..],
        &["work", "--db", "unused.db", "--workers", "0"][..],
        &["work", "--db", "unused.db", "--workers", "5000"][..],
    ] {
        let out = imitate(args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains("--workers"), "{stderr}");
    }
}

#[test]
fn pool_size_timeouts_and_log_format_are_checked_before_anything_starts() {
    for (args, named) in [
        (&["serve", "--db-pool-size", "0"][..], "--db-pool-size"),
        (&["work", "--db", "x.db", "--db-pool-size", "2000"][..], "--db-pool-size"),
        (&["serve", "--log-format", "xml"][..], "--log-format"),
    ] {
        let out = imitate(args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(named), "{args:?}: {stderr}");
    }
    let dir = tempfile::tempdir().expect("temp dir");
    let db = dir.path().join("x.db").display().to_string();
    fails_with(
        &["serve", "--db", &db, "--bind", "127.0.0.1:0", "--request-timeout-secs", "0.5"],
        "--request-timeout-secs",
    );
    fails_with(&["serve", "--db", &db, "--bind", "127.0.0.1:0", "--idle-timeout-secs", "nan"], "--idle-timeout-secs");
}
