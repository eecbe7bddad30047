//! Domains as data, from the command line: the shipped domain files check, a broken one is
//! refused with its fault named, and a task of the kitchen domain (not the household) plans
//! with the kitchen's own actions.

use crate::common::{fails_with, imitate, json};

use serde_json::Value;

const KITCHEN: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/domains/kitchen.json");
const CUP_TASK: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/domains/kitchen-tasks/cup-in-cupboard.json");

#[test]
fn the_shipped_domains_check_and_a_broken_one_is_refused_by_name() {
    for file in [concat!(env!("CARGO_MANIFEST_DIR"), "/domains/household.json"), KITCHEN] {
        let out = imitate(&["domain", "check", file]);
        assert!(out.status.success(), "{file}: {}", String::from_utf8_lossy(&out.stderr));
        assert!(String::from_utf8_lossy(&out.stdout).contains("is valid"));
    }
    let dir = tempfile::tempdir().expect("a temp dir");
    let mut broken: Value = serde_json::from_str(&std::fs::read_to_string(KITCHEN).expect("read")).expect("json");
    broken["actions"][1]["require"][1] = serde_json::json!({"relation": ["?item", "INSIDE"]});
    let path = dir.path().join("broken.json");
    std::fs::write(&path, broken.to_string()).expect("write");
    let path = path.to_str().expect("a UTF-8 path");
    fails_with(&["domain", "check", path], "action pick: relation value \"INSIDE\" is not declared");
    // The hand-coded distance's rules are checked too, not first at planning.
    let mut misspelt: Value = serde_json::from_str(&std::fs::read_to_string(KITCHEN).expect("read")).expect("json");
    misspelt["hand_coded"] = serde_json::json!({"cary": []});
    let path = dir.path().join("misspelt.json");
    std::fs::write(&path, misspelt.to_string()).expect("write");
    fails_with(&["domain", "check", path.to_str().expect("UTF-8")], "hand_coded: unknown field `cary`");
}

#[test]
fn a_kitchen_task_is_imitated_with_pick_move_place_where_the_demonstrator_slid() {
    // The kitchen's hand-coded rules (in its domain file) let the cup be carried where the
    // demonstrator slid the mug; the imitator's world is renamed and listed in another order.
    let plan = json(&["plan", "--domain", KITCHEN, "--task-file", CUP_TASK, "--distance", "hand-coded", "--json"]);
    let actions: Vec<&str> = plan["actions"].as_array().expect("actions").iter().filter_map(Value::as_str).collect();
    assert_eq!(actions, ["pick(Cup)", "move(Cabinet)", "place-in(Cabinet)"]);
    // The exhaustive search over the imitator's actions agrees: 20 for the demonstration's
    // end, less pick 4 + move 6 + place-in 5.
    assert_eq!(plan["best"], 5.0);
    assert_eq!(plan["score"]["reward"], 5.0);
    // Every kitchen task: the hand-coded distance earns the best reward.
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/domains/kitchen-tasks");
    let mut tasks: Vec<_> =
        std::fs::read_dir(dir).expect("the kitchen's tasks").map(|e| e.expect("an entry").path()).collect();
    tasks.sort();
    assert!(tasks.len() >= 3);
    for task in &tasks {
        let task = task.to_str().expect("UTF-8");
        let plan = json(&["plan", "--domain", KITCHEN, "--task-file", task, "--distance", "hand-coded", "--json"]);
        assert_eq!(plan["score"]["reward"], plan["best"], "{task}: {}", plan["actions"]);
    }
    // A random distance plans with the kitchen's imitator actions only.
    let random = json(&["plan", "--domain", KITCHEN, "--task-file", CUP_TASK, "--distance", "random", "--json"]);
    let imitator = ["move", "pick", "place-in", "place-on"];
    for action in random["actions"].as_array().expect("actions").iter().filter_map(Value::as_str) {
        let name = action.split('(').next().unwrap_or(action);
        assert!(imitator.contains(&name), "{action} is not an imitator action of the kitchen");
    }
}

#[test]
fn a_kitchen_task_is_refused_where_its_world_does_not_fit() {
    // Without --domain the task is read as the household's, whose kinds it does not use.
    fails_with(
        &["plan", "--task-file", CUP_TASK, "--distance", "hand-coded"],
        "object Rack: \"surface\" is not a kind of domain household (its kinds: fixed, carriable, disposal); a task of another domain? give --domain FILE",
    );
    fails_with(
        &["plan", "--task", "kitchen-mug-in", "--distance", "hand-coded"],
        "another domain's: give --domain FILE",
    );
    // The household's way of writing a start does not carry to another domain, and an
    // agent with the household's push is not a kitchen agent.
    let dir = tempfile::tempdir().expect("a temp dir");
    let mut task: Value = serde_json::from_str(&std::fs::read_to_string(CUP_TASK).expect("read")).expect("json");
    task["environment"]["start"] = serde_json::json!({"agent_next_to": "Bench"});
    let path = dir.path().join("task.json");
    std::fs::write(&path, task.to_string()).expect("write");
    fails_with(
        &["plan", "--domain", KITCHEN, "--task-file", path.to_str().expect("UTF-8"), "--distance", "random"],
        "agent_next_to, holding and beside are the household's; in domain kitchen write the start as facts",
    );
    // A demonstration that cannot be run says which condition fails: without the agent at
    // the counter, the mug is not next to it.
    let mut task: Value = serde_json::from_str(&std::fs::read_to_string(CUP_TASK).expect("read")).expect("json");
    let facts = task["demonstration"]["scripted"]["environment"]["start"]["facts"].as_array_mut().expect("facts");
    facts.retain(|f| f[0] != "agent-at");
    facts.push(serde_json::json!(["agent-at", "floor"]));
    let path = dir.path().join("away.json");
    std::fs::write(&path, task.to_string()).expect("write");
    fails_with(
        &["plan", "--domain", KITCHEN, "--task-file", path.to_str().expect("UTF-8"), "--distance", "random"],
        r#"slide-into(Mug, Cupboard)) cannot be taken in the state reached so far: its condition {"relation":["?item","NEXT"]} does not hold"#,
    );
    let agent = dir.path().join("agent.json");
    std::fs::write(&agent, r#"{"actions": {"move": 6, "push": 8}}"#).expect("write");
    fails_with(
        &[
            "plan",
            "--domain",
            KITCHEN,
            "--task-file",
            CUP_TASK,
            "--distance",
            "random",
            "--agent",
            agent.to_str().expect("UTF-8"),
        ],
        "push is not an action of domain kitchen",
    );
}

/// The third domain, written by a newcomer from docs/domains.md alone (a workshop where the
/// demonstrator kicks a ball through a gate): it checks and its task is imitated.
#[test]
fn a_domain_written_from_the_documentation_alone_plans_to_its_best() {
    let workshop = concat!(env!("CARGO_MANIFEST_DIR"), "/domains/workshop.json");
    let task = concat!(env!("CARGO_MANIFEST_DIR"), "/domains/workshop-tasks/kick-through-gate.json");
    let plan = json(&["plan", "--domain", workshop, "--task-file", task, "--distance", "hand-coded", "--json"]);
    let actions: Vec<&str> = plan["actions"].as_array().expect("actions").iter().filter_map(Value::as_str).collect();
    assert_eq!(actions, ["pick-up(Sphere)", "walk(Hoop)", "drop"]);
    assert_eq!(plan["score"]["reward"], plan["best"]);
}

#[test]
fn evaluate_scores_a_directory_of_kitchen_tasks_under_fresh_names() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/domains/kitchen-tasks");
    let hand = json(&["evaluate", "--domain", KITCHEN, "--tasks", dir, "--distance", "hand-coded", "--json"]);
    assert_eq!(hand["domain"], "kitchen");
    assert_eq!(hand["tasks"]["n"], 5);
    assert_eq!(hand["tasks"]["normalized_mean"], 1.0, "{}", hand["tasks"]);
    let random = json(&["evaluate", "--domain", KITCHEN, "--tasks", dir, "--distance", "random", "--json"]);
    assert!(random["tasks"]["normalized_mean"].as_f64().expect("a mean") < 0.5);
    fails_with(&["evaluate", "--tasks", dir, "--distance", "hand-coded"], "is not a kind of domain household");
}

#[test]
fn on_the_shelf_above_the_cupboard_only_in_or_on_tells_the_two_apart() {
    // The shelf stands at the cupboard's spot: placing the mug in or on leaves the same
    // relations to the agent, and only the link the demonstration shows is rewarded.
    for (task, last) in
        [("kitchen-stacked-mug-in", "place-in(Cupboard)"), ("kitchen-stacked-plate-on", "place-on(Shelf)")]
    {
        let plan = json(&["plan", "--domain", KITCHEN, "--task", task, "--distance", "hand-coded", "--json"]);
        let actions: Vec<&str> =
            plan["actions"].as_array().expect("actions").iter().filter_map(Value::as_str).collect();
        assert_eq!(actions.last(), Some(&last), "{task}: {actions:?}");
        assert_eq!(plan["score"]["reward"], plan["best"], "{task}");
    }
    fails_with(&["plan", "--domain", KITCHEN, "--task", "trash-paper", "--distance", "hand-coded"], "unknown task");
}

#[test]
fn the_kitchen_protocol_runs_from_its_domain_file_and_hand_coded_earns_the_best_on_every_group() {
    let dir = tempfile::tempdir().expect("a temp dir");
    let out_dir = dir.path().to_str().expect("UTF-8");
    let args =
        ["experiment", "--domain", KITCHEN, "--quick", "--runs", "1", "--threads", "1", "--json", "--out", out_dir];
    let report = json(&args);
    let all = &report["all"]["scores"];
    for group in ["simple", "complex", "new"] {
        assert_eq!(all["hand-coded"][group][0], 1.0, "{group}: {}", all["hand-coded"]);
        assert!(all["random"][group][0].as_f64().expect("a mean") < 0.5, "{group}");
    }
    // The kitchen has no feature-decided scenario and no simple-14: nothing is made up for them.
    assert!(all["hand-coded"].get("decided").is_none(), "{}", all["hand-coded"]);
    assert!(report.get("simple_14_learned").is_none());
    let instances = report["runs"][0]["instances"]["hand-coded"].as_object().expect("instances");
    assert!(instances.keys().all(|id| id.starts_with("kitchen-") || id.starts_with("eval-")), "{instances:?}");
    assert!(instances.len() >= 17, "{}", instances.len());
    // The network compares the kitchen's relations between objects.
    let networks: Vec<_> = std::fs::read_dir(dir.path().join("networks")).expect("networks").collect();
    assert_eq!(networks.len(), 1);
    let network: Value =
        serde_json::from_str(&std::fs::read_to_string(networks[0].as_ref().expect("an entry").path()).expect("read"))
            .expect("a network");
    assert_eq!(network["encoder"]["links"], serde_json::json!(["in", "on"]), "{}", network["encoder"]);
    // Printed, the table shows the missing group as such.
    let text = imitate(&["experiment", "--domain", KITCHEN, "--quick", "--runs", "1", "--threads", "1"]);
    let text = String::from_utf8_lossy(&text.stdout);
    assert!(text.contains("–") && !text.contains("simple-14"), "{text}");
}

#[test]
fn a_start_that_leaves_out_a_place_is_blamed_on_the_world_not_on_the_agent() {
    // The cabinet stands nowhere: no action reaches it, whatever the agent can do.
    let mut task: Value = serde_json::from_str(&std::fs::read_to_string(CUP_TASK).expect("read")).expect("json");
    let facts = task["environment"]["start"]["facts"].as_array_mut().expect("facts");
    facts.retain(|f| f != &serde_json::json!(["at", "Cabinet", "Cabinet"]));
    let dir = tempfile::tempdir().expect("a temp dir");
    let path = dir.path().join("nowhere.json");
    std::fs::write(&path, task.to_string()).expect("write");
    let path = path.to_str().expect("UTF-8");
    fails_with(&["plan", "--domain", KITCHEN, "--task-file", path, "--distance", "hand-coded"], "check its start");
    // An agent that lacks place-in is told so.
    let agent = dir.path().join("agent.json");
    std::fs::write(&agent, r#"{"actions": {"move": 6, "pick": 4, "place-on": 5}}"#).expect("write");
    let agent = agent.to_str().expect("UTF-8");
    fails_with(
        &["plan", "--domain", KITCHEN, "--task-file", CUP_TASK, "--distance", "hand-coded", "--agent", agent],
        "it lacks actions the task needs",
    );
}

#[test]
fn evaluate_scores_the_groups_of_a_domains_catalog() {
    let report = json(&["evaluate", "--domain", KITCHEN, "--distance", "hand-coded", "--json"]);
    let groups = report["groups"].as_object().expect("groups");
    assert_eq!(groups.keys().map(String::as_str).collect::<Vec<_>>(), ["complex", "new", "simple"]);
    for (name, group) in groups {
        assert_eq!(group["normalized_mean"], 1.0, "{name}: {group}");
        assert!(group["n"].as_u64().expect("n") >= 4, "{name}");
    }
    let random = json(&["evaluate", "--domain", KITCHEN, "--distance", "random", "--json"]);
    assert!(random["groups"]["simple"]["normalized_mean"].as_f64().expect("a mean") < 0.5);
}

#[test]
fn without_rules_of_its_own_the_hand_coded_distance_earns_the_best_on_every_kitchen_group() {
    // The kitchen's file names looks in its rules (the cupboard's BROWN/WOOD); the rules of
    // a domain that gives none name no look of any domain, and do as well.
    let mut kitchen: Value = serde_json::from_str(&std::fs::read_to_string(KITCHEN).expect("read")).expect("json");
    kitchen.as_object_mut().expect("an object").remove("hand_coded");
    let dir = tempfile::tempdir().expect("a temp dir");
    let path = dir.path().join("kitchen.json");
    std::fs::write(&path, kitchen.to_string()).expect("write");
    let catalog = concat!(env!("CARGO_MANIFEST_DIR"), "/domains/kitchen-catalog.json");
    let path = path.to_str().expect("UTF-8");
    let report = json(&["evaluate", "--domain", path, "--catalog", catalog, "--distance", "hand-coded", "--json"]);
    let groups = report["groups"].as_object().expect("groups");
    assert_eq!(groups.len(), 3);
    for (name, group) in groups {
        assert_eq!(group["normalized_mean"], 1.0, "{name}: {group}");
    }
    let tasks = concat!(env!("CARGO_MANIFEST_DIR"), "/domains/kitchen-tasks");
    let report = json(&["evaluate", "--domain", path, "--tasks", tasks, "--distance", "hand-coded", "--json"]);
    assert_eq!(report["tasks"]["normalized_mean"], 1.0, "{report}");
}

#[test]
fn the_household_file_given_as_a_domain_runs_the_reports_catalog() {
    // No household-catalog.json beside it: the report's tasks, read in that file.
    let household = concat!(env!("CARGO_MANIFEST_DIR"), "/domains/household.json");
    let plan = json(&["plan", "--domain", household, "--task", "toy-blue", "--distance", "hand-coded", "--json"]);
    assert_eq!(plan["score"]["reward"], plan["best"]);
    let listed = imitate(&["tasks", "--domain", household, "--json"]);
    let tasks: Value = serde_json::from_slice(&listed.stdout).expect("json");
    assert_eq!(tasks.as_array().map(Vec::len), json(&["tasks", "--json"]).as_array().map(Vec::len));
}

#[test]
fn an_observed_demonstration_gives_its_links_where_the_domain_shows_relations_between_objects() {
    let dir = tempfile::tempdir().expect("a temp dir");
    let observed = |states: Value| {
        let mut task: Value = serde_json::from_str(&std::fs::read_to_string(CUP_TASK).expect("read")).expect("json");
        let objects: Vec<Value> = task["demonstration"]["scripted"]["environment"]["objects"]
            .as_array()
            .expect("objects")
            .iter()
            .map(|o| serde_json::json!({"name": o["name"], "features": o["features"]}))
            .collect();
        task["demonstration"] = serde_json::json!({"observed": {"objects": objects, "states": states}});
        let path = dir.path().join(format!("observed-{}.json", states.to_string().len()));
        std::fs::write(&path, task.to_string()).expect("write");
        path.to_str().expect("UTF-8").to_owned()
    };
    // Without links no imitator state could match it: refused, saying how to write one.
    let bare = observed(serde_json::json!([
        {"Mug": "NEXT", "Counter": "NEXT", "Cupboard": "AWAY", "Shelf": "AWAY"},
        {"Mug": "NEXT", "Counter": "AWAY", "Cupboard": "NEXT", "Shelf": "AWAY"}
    ]));
    fails_with(
        &["plan", "--domain", KITCHEN, "--task-file", &bare, "--distance", "hand-coded"],
        "domain kitchen shows relations between objects (in, on), and no state of the observed demonstration gives one",
    );
    // With them, the slide as an observer saw it is imitated as the script is.
    let linked = observed(serde_json::json!([
        {"relations": {"Mug": "NEXT", "Counter": "NEXT", "Cupboard": "AWAY", "Shelf": "AWAY"},
         "links": [["on", "Mug", "Counter"]]},
        {"relations": {"Mug": "NEXT", "Counter": "AWAY", "Cupboard": "NEXT", "Shelf": "AWAY"},
         "links": [["in", "Mug", "Cupboard"]]}
    ]));
    let plan = json(&["plan", "--domain", KITCHEN, "--task-file", &linked, "--distance", "hand-coded", "--json"]);
    let actions: Vec<&str> = plan["actions"].as_array().expect("actions").iter().filter_map(Value::as_str).collect();
    assert_eq!(actions, ["pick(Cup)", "move(Cabinet)", "place-in(Cabinet)"]);
    assert_eq!(plan["score"]["reward"], plan["best"]);
}

#[test]
fn an_experiment_refuses_a_catalog_task_the_imitator_cannot_finish_before_it_learns() {
    let catalog_path = concat!(env!("CARGO_MANIFEST_DIR"), "/domains/kitchen-catalog.json");
    let mut catalog: Value = serde_json::from_str(&std::fs::read_to_string(catalog_path).expect("read")).expect("json");
    let objects = catalog["worlds"]["mug"].clone();
    let instances = catalog["instances"].as_array_mut().expect("instances");
    // The demonstrator's world is whole; the imitator's cupboard stands nowhere.
    let mut impossible = instances[0].clone();
    impossible["id"] = "kitchen-cupboard-nowhere".into();
    impossible["set"] = "eval-new".into();
    let mut start = impossible["start"].clone();
    start["facts"].as_array_mut().expect("facts").retain(|f| f != &serde_json::json!(["at", "Cupboard", "Cupboard"]));
    impossible["imitator"] = serde_json::json!({"objects": objects, "start": start});
    instances.push(impossible);
    let dir = tempfile::tempdir().expect("a temp dir");
    let path = dir.path().join("catalog.json");
    std::fs::write(&path, catalog.to_string()).expect("write");
    let path = path.to_str().expect("UTF-8");
    let args = ["experiment", "--domain", KITCHEN, "--catalog", path, "--quick", "--threads", "1"];
    fails_with(&args, "cannot do task kitchen-cupboard-nowhere");
    // No phase was started. (Before the check, each run's first evaluation refused the task
    // before its first phase too, so this holds either way; what the check adds is one
    // refusal before the pool starts, not one per run.)
    let out = imitate(&args);
    assert!(
        !String::from_utf8_lossy(&out.stderr).contains("phase started"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
