//! Domains over HTTP: a client stores the kitchen's domain file, poses kitchen tasks naming
//! it, and a practice job teaches a kitchen learner to put the cup in the cupboard, where
//! the demonstrator slid the mug and the imitator must pick, carry and place. Refusals name
//! their fault and store nothing. The database holds household rows first, so no id of the
//! kitchen's coincides with one its test would assume. A blocks world read from PDDL goes the
//! same way: imported on the command line, stored, practised.

use std::time::Duration;

use crate::common::service::{Client, create_catalog_task, create_learner, spawn, wait_for};
use serde_json::{Value, json};

const KITCHEN: &str = include_str!("../../domains/kitchen.json");

fn kitchen_task(file: &str) -> Value {
    let path = format!("{}/domains/kitchen-tasks/{file}", env!("CARGO_MANIFEST_DIR"));
    serde_json::from_str(&std::fs::read_to_string(&path).expect("a kitchen task")).expect("JSON")
}

fn kitchen() -> Value {
    serde_json::from_str(KITCHEN).expect("the kitchen's domain file")
}

/// Runs a practice job of `learner` to its end, which must be success.
async fn practise(c: &Client, learner: i64, body: Value) {
    let job = c.post_ok(&format!("/v1/learners/{learner}/practice"), &body, 202).await;
    let job = wait_for(c, &format!("/v1/jobs/{}", job["id"]), Duration::from_secs(900), |j| {
        j["status"] == "succeeded" || j["status"] == "failed"
    })
    .await;
    assert_eq!(job["status"], "succeeded", "{job}");
}

async fn refused(c: &Client, path: &str, body: &Value, fault: &str) {
    let (status, answer) = c.post(path, body).await;
    assert_eq!(status, 422, "POST {path}: {answer}");
    let message = answer["error"]["message"].as_str().unwrap_or_default();
    assert!(message.contains(fault), "POST {path}: {message:?} does not say {fault:?}");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_practice_job_teaches_a_kitchen_learner_to_put_the_cup_in_the_cupboard() {
    let server = spawn(2).await;
    let c = &server.client;
    // Rows of the household first: the kitchen's are not the database's first.
    create_learner(c, json!({})).await;
    create_catalog_task(c, "trash-metal").await;

    let stored = c.post_ok("/v1/domains", &kitchen(), 201).await;
    let domain = stored["id"].as_i64().expect("a domain id");
    assert!(domain > 0, "row ids start at 1; 0 is the household");
    assert_eq!(stored["name"], "kitchen");
    assert_eq!(stored["observed_links"], json!(["in", "on"]));
    assert_eq!(stored["imitator"]["actions"], json!({"move": 6.0, "pick": 4.0, "place-in": 5.0, "place-on": 5.0}));
    // The same file again, spaced otherwise, finds the stored row.
    let again = c.post_ok("/v1/domains", &serde_json::from_str::<Value>(KITCHEN).expect("JSON"), 200).await;
    assert_eq!(again["id"], domain);
    // The file as checked (defaults written out) is the same domain: posting it finds the row.
    let served = c.get_ok(&format!("/v1/domains/{domain}")).await;
    assert_eq!(served["file"]["actions"].as_array().map(Vec::len), Some(6));
    assert_eq!(c.post_ok("/v1/domains", &served["file"], 200).await["id"], domain);
    assert_eq!(c.get_ok("/v1/domains/0").await["name"], "household");

    // Two single steps and the whole carry; one task carries its domain inline (the
    // stored row is found), the others name it.
    let mut tasks = Vec::new();
    for (file, named) in [
        ("place-held-cup-in-cabinet.json", json!(domain)),
        ("pick-cup.json", kitchen()),
        ("cup-in-cupboard.json", json!(domain)),
    ] {
        let task = c.post_ok("/v1/tasks", &json!({ "task": kitchen_task(file), "domain": named }), 201).await;
        assert_eq!(task["domain_id"], domain, "{file}");
        assert_eq!(task["domain_name"], "kitchen");
        tasks.push(task["id"].as_i64().expect("a task id"));
    }
    assert_eq!(c.get_ok("/v1/domains").await.as_array().map(Vec::len), Some(1), "stored once");

    let learner = c.post_ok("/v1/learners", &json!({ "name": "kitchen", "seed": 1, "domain": domain }), 201).await;
    assert_eq!(learner["domain_id"], domain);
    assert_eq!(learner["agent"]["actions"], stored["imitator"]["actions"], "the domain's imitator by default");
    assert_eq!(learner["config"]["links"], json!(["in", "on"]), "the network compares what the domain shows");
    let id = learner["id"].as_i64().expect("a learner id");
    let episodes = format!("/v1/learners/{id}/episodes");

    let before = c.post_ok(&episodes, &json!({ "task_id": tasks[2], "mode": "exploit" }), 201).await;
    assert_eq!(before["policy"], json!([]), "the untrained network sees no better state than the start");

    practise(c, id, json!({ "task_ids": tasks, "episodes": 200, "seed": 1 })).await;

    let learner = c.get_ok(&format!("/v1/learners/{id}")).await;
    assert!(learner["network_version"].as_i64().is_some_and(|v| v >= 1), "{learner}");
    let expected = [
        json!([{ "place-in": "Cabinet" }]),
        json!([{ "pick": "Cup" }]),
        json!([{ "pick": "Cup" }, { "move": "Cabinet" }, { "place-in": "Cabinet" }]),
    ];
    for (task, policy) in tasks.iter().zip(&expected) {
        let after = c.post_ok(&episodes, &json!({ "task_id": task, "mode": "exploit" }), 201).await;
        assert_eq!(&after["policy"], policy, "task {task}");
        // The stored episode reads back in its domain.
        assert_eq!(&c.get_ok(&format!("/v1/episodes/{}", after["id"])).await["policy"], policy);
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_practice_job_teaches_the_blocks_world_read_from_pddl_even_what_hand_coded_misses() {
    let server = spawn(2).await;
    let c = &server.client;
    create_learner(c, json!({})).await;
    // What a user does: `imitate domain import` the PDDL description, POST what it prints.
    let description = concat!(env!("CARGO_MANIFEST_DIR"), "/domains/pddl/blocks.json");
    let file = crate::common::json(&["domain", "import", description]);
    let stored = c.post_ok("/v1/domains", &file, 201).await;
    let domain = stored["id"].as_i64().expect("a domain id");
    assert_eq!(stored["imitator"]["actions"], json!({"pick-up": 1.0, "put-down": 1.0, "stack": 1.0, "unstack": 1.0}));
    let mut tasks = Vec::new();
    for name in ["stack-red-on-blue", "move-red-from-yellow-onto-blue", "take-red-off-blue"] {
        let path = format!("{}/domains/pddl/blocks-tasks/{name}.json", env!("CARGO_MANIFEST_DIR"));
        let task: Value = serde_json::from_str(&std::fs::read_to_string(&path).expect("a task")).expect("JSON");
        let task = c.post_ok("/v1/tasks", &json!({ "task": task, "domain": domain }), 201).await;
        tasks.push(task["id"].as_i64().expect("a task id"));
    }
    let learner = c.post_ok("/v1/learners", &json!({ "name": "arm", "seed": 1, "domain": domain }), 201).await;
    let id = learner["id"].as_i64().expect("a learner id");
    practise(c, id, json!({ "task_ids": tasks, "episodes": 300, "seed": 1 })).await;
    // The person shifted each block in one motion; the robot lifts it first. The third is
    // the one the hand-coded distance misses (docs/domains.md): learned, it puts the block down.
    let expected = [
        json!([{ "pick-up": "Red" }, { "stack": ["Red", "Blue"] }]),
        json!([{ "unstack": ["Red", "Yellow"] }, { "stack": ["Red", "Blue"] }]),
        json!([{ "unstack": ["Red", "Blue"] }, { "put-down": "Red" }]),
    ];
    for (task, policy) in tasks.iter().zip(&expected) {
        let after = c
            .post_ok(&format!("/v1/learners/{id}/episodes"), &json!({ "task_id": task, "mode": "exploit" }), 201)
            .await;
        assert_eq!(&after["policy"], policy, "task {task}");
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn bad_domains_and_tasks_out_of_their_learners_domain_are_refused_and_nothing_is_stored() {
    let server = spawn(0).await;
    let c = &server.client;
    let mut broken = kitchen();
    broken["actions"][1]["require"][1] = json!({ "relation": ["?item", "INSIDE"] });
    refused(c, "/v1/domains", &broken, "relation value \"INSIDE\" is not declared").await;
    refused(c, "/v1/domains", &json!({ "domain": "nothing" }), "not a domain file").await;
    let mut copy = kitchen();
    copy["domain"] = json!("household");
    refused(c, "/v1/domains", &copy, "is the built-in domain 0").await;
    refused(c, "/v1/domains", &json!({ "domain": kitchen() }), "not wrapped in {\"domain\"").await;
    // What `imitate domain check` refuses beside the file's own consistency: a relation to
    // the agent no observation can show, hand-coded rules the distance cannot read.
    let mut inside = kitchen();
    inside["agent_relation"]["values"] = json!(["NEXT", "AWAY", "HELD", "INSIDE"]);
    refused(c, "/v1/domains", &inside, "relation value INSIDE cannot be observed yet").await;
    let mut rules = kitchen();
    rules["hand_coded"] = json!({ "carry": [{ "subject": {}, "place": {} }] });
    refused(c, "/v1/domains", &rules, "missing field `cost`").await;
    // A relation rule that binds five variables by kind alone: every one of them ranges
    // over every object and constant, for every object, in every state a search expands.
    let mut slow = kitchen();
    slow["agent_relation"]["rules"][0]["when"] = json!([
        { "kind": ["?a", "item"] }, { "kind": ["?b", "item"] }, { "kind": ["?c", "item"] },
        { "kind": ["?d", "item"] }, { "kind": ["?e", "item"] }, { "fact": ["held", "?object"] }
    ]);
    refused(c, "/v1/domains", &slow, "variable bindings; this server allows at most 100000").await;
    // A task whose inline domain is broken stores neither; nor one whose domain is fine
    // and whose task is not, nor a learner refused for its configuration.
    refused(c, "/v1/tasks", &json!({ "task": kitchen_task("pick-cup.json"), "domain": broken }), "INSIDE").await;
    let mut orphan = kitchen_task("pick-cup.json");
    orphan["reward"]["correspondence"]["Mug"] = json!("Nothing");
    refused(c, "/v1/tasks", &json!({ "task": orphan, "domain": kitchen() }), "Nothing").await;
    refused(c, "/v1/learners", &json!({ "domain": kitchen(), "config": { "hidden_units": 0 } }), "hidden_units").await;
    // A task no imitator of its domain can do, said when it is posted: the cabinet stands
    // nowhere, so no action reaches it.
    let mut nowhere = kitchen_task("cup-in-cupboard.json");
    nowhere["environment"]["start"]["facts"]
        .as_array_mut()
        .expect("facts")
        .retain(|f| f != &json!(["at", "Cabinet", "Cabinet"]));
    refused(c, "/v1/tasks", &json!({ "task": nowhere, "domain": kitchen() }), "check its start").await;
    assert_eq!(c.get_ok("/v1/domains").await, json!([]));
    assert_eq!(c.get_ok("/v1/tasks").await, json!([]));

    // A kitchen task read as the household's; a domain that is not stored.
    refused(c, "/v1/tasks", &json!({ "task": kitchen_task("pick-cup.json") }), "a task of another domain? name it")
        .await;
    refused(c, "/v1/tasks", &json!({ "task": kitchen_task("pick-cup.json"), "domain": 99 }), "no domain 99").await;
    refused(c, "/v1/learners", &json!({ "domain": "kitchen" }), "name domains by id").await;

    let domain = c.post_ok("/v1/domains", &kitchen(), 201).await["id"].clone();
    let task = c.post_ok("/v1/tasks", &json!({ "task": kitchen_task("pick-cup.json"), "domain": domain }), 201).await;
    let household = create_learner(c, json!({})).await;
    refused(
        c,
        &format!("/v1/learners/{household}/episodes"),
        &json!({ "task_id": task["id"] }),
        "learns in domain 0 (household)",
    )
    .await;
    refused(
        c,
        &format!("/v1/learners/{household}/practice"),
        &json!({ "task_ids": [task["id"]], "episodes": 10 }),
        "domain 0",
    )
    .await;
    refused(c, "/v1/tasks", &json!({ "catalog_id": "trash-metal", "domain": domain }), "is the household's").await;
    // A learner of the kitchen: the household's actions and relations are not its own.
    refused(c, "/v1/learners", &json!({ "domain": domain, "agent": { "actions": { "push": 8 } } }), "push").await;
    refused(
        c,
        "/v1/learners",
        &json!({ "domain": domain, "config": { "links": ["beside"] } }),
        "beside is not a relation that domain kitchen shows",
    )
    .await;
    let kitchen_learner = c.post_ok("/v1/learners", &json!({ "domain": domain }), 201).await["id"].clone();
    refused(
        c,
        &format!("/v1/learners/{kitchen_learner}/practice"),
        &json!({ "catalog_ids": ["trash-metal"], "episodes": 10 }),
        "the catalog's tasks are the household's",
    )
    .await;
    refused(c, &format!("/v1/learners/{kitchen_learner}/practice"), &json!({ "episodes": 10 }), "name its tasks").await;
    // Objects described by attributes the learner does not compare: nothing tells them apart.
    let mut shapes = kitchen_task("pick-cup.json");
    for side in ["environment", "demonstration"] {
        let objects = if side == "environment" {
            &mut shapes["environment"]["objects"]
        } else {
            &mut shapes["demonstration"]["scripted"]["environment"]["objects"]
        };
        for (i, object) in objects.as_array_mut().expect("objects").iter_mut().enumerate() {
            object["features"] = json!({ "shape": format!("S{i}") });
        }
    }
    let shapes = c.post_ok("/v1/tasks", &json!({ "task": shapes, "domain": domain }), 201).await;
    refused(
        c,
        &format!("/v1/learners/{kitchen_learner}/episodes"),
        &json!({ "task_id": shapes["id"] }),
        "objects carry shape, and learner",
    )
    .await;
    assert_eq!(c.get_ok("/v1/jobs").await, json!([]));
}
