//! An episode's planning over real HTTP: bounded by the server's planning time limit,
//! stopped when its client disconnects, and a search that gives up told apart from
//! malformed input (`search_gave_up` against `invalid`); a task's capability check at
//! `POST /v1/tasks` is bounded by the same limit.

use std::time::{Duration, Instant};

use serde_json::{Value, json};

use crate::common::service::{Client, create_learner, spawn, spawn_with};

/// Six pieces of trash, a bin and an obstacle (8 objects, 25 observed states): too large for
/// the exhaustive best-reward check, and an untrained network's search over it runs for tens
/// of seconds before its 200,000-node budget runs out.
fn six_pieces() -> Value {
    let textures = ["PAPER", "METAL", "GLASS", "STONE", "WOOD", "COTTON"];
    let mut objects = vec![
        json!({"name": "Bin", "features": {"color": "BLACK", "texture": "PLASTIC"}, "mobility": "disposal"}),
        json!({"name": "Rock", "features": {"color": "RED", "texture": "WOOD"}, "mobility": "fixed"}),
    ];
    let mut actions = Vec::new();
    let mut trash = Vec::new();
    for (i, texture) in textures.iter().enumerate() {
        let name = format!("T{i}");
        objects
            .push(json!({"name": name, "features": {"color": "GREEN", "texture": texture}, "mobility": "carriable"}));
        actions.extend([json!({"move": name}), json!({"grab": name}), json!({"move": "Bin"}), json!("drop")]);
        trash.push(name);
    }
    json!({
        "id": "six-pieces",
        "demonstration": {"scripted": {"environment": {"objects": objects}, "actions": actions}},
        "environment": {"objects": objects},
        "reward": {"score": {"rule": "trash-cleaning", "trash": trash, "bin": "Bin", "per_piece": 80}},
    })
}

/// A learner with the largest node budget the server allows, and the six-piece task. Seed 2:
/// its first exploratory search (the one `mode: explore` plans for a new learner, after the
/// greedy one) was measured to run past 8 s, where seed 7's ended in 4 s.
async fn hard_episode(client: &Client) -> (i64, i64) {
    let body = json!({ "name": "hard", "seed": 2, "config": { "node_budget": 200_000 } });
    let learner = client.post_ok("/v1/learners", &body, 201).await["id"].as_i64().expect("a learner id");
    let task = client.post_ok("/v1/tasks", &json!({ "task": six_pieces() }), 201).await;
    (learner, task["id"].as_i64().expect("a task id"))
}

/// A sample of `/metrics`, by its name and labels as written (`name{label="value"}`) less
/// the `process` label every series of this process carries: a count, which the exposition
/// writes as a whole number.
async fn metric(client: &Client, series: &str) -> u64 {
    let response = client.http().get(format!("{}/metrics", client.base)).send().await.expect("answered");
    let text = response.text().await.expect("text");
    let without_process = |line: &str| -> String {
        let Some(start) = line.find("process=\"") else { return line.to_owned() };
        let end = line[start + 9..].find('"').map_or(line.len(), |i| start + 9 + i + 1);
        let rest = line[end..].strip_prefix(',').unwrap_or(&line[end..]);
        format!("{}{rest}", &line[..start]).replace("{}", "")
    };
    text.lines()
        .map(without_process)
        .find_map(|line| line.strip_prefix(series).and_then(|rest| rest.strip_prefix(' ')).map(str::to_owned))
        .and_then(|value| value.parse().ok())
        .unwrap_or_else(|| panic!("no sample {series} in {text}"))
}

const RUNNING: &str = "imitate_episode_searches_running";
const CANCELLED: &str = "imitate_episode_searches_given_up_total{reason=\"cancelled\"}";
const TIME_LIMIT: &str = "imitate_episode_searches_given_up_total{reason=\"time_limit\"}";
const NODE_BUDGET: &str = "imitate_episode_searches_given_up_total{reason=\"node_budget\"}";

#[tokio::test]
async fn a_search_past_the_planning_time_limit_gives_up_with_its_own_code_and_stores_nothing() {
    // Two seconds: the capability checks at the task's post and the episode's first plan
    // (0.12 s each for six pieces, measured on a busy 2-core machine) run under it too.
    let server = spawn_with(0, |config| config.limits.planning_time_limit = Duration::from_secs(2)).await;
    let c = &server.client;
    let (learner, task) = hard_episode(c).await;
    let started = Instant::now();
    let (status, body) =
        c.post(&format!("/v1/learners/{learner}/episodes"), &json!({ "task_id": task, "mode": "explore" })).await;
    let took = started.elapsed();
    assert_eq!((status, body["error"]["code"].as_str()), (422, Some("search_gave_up")), "{body}");
    let message = body["error"]["message"].as_str().unwrap_or_default();
    assert!(message.contains("time limit"), "{message}");
    // The capability check and two seconds of search, against tens of seconds to the node
    // budget.
    assert!(took < Duration::from_secs(15), "the request took {took:?}");
    assert_eq!(metric(c, TIME_LIMIT).await, 1);
    assert_eq!(metric(c, NODE_BUDGET).await, 0);
    assert_eq!(metric(c, RUNNING).await, 0);
    let episodes = c.get_ok(&format!("/v1/learners/{learner}/episodes")).await;
    assert_eq!(episodes.as_array().map(Vec::len), Some(0), "{episodes}");
}

#[tokio::test]
async fn a_task_whose_capability_check_passes_the_time_limit_is_refused_with_its_own_code_and_not_stored() {
    // No time at all: the check (an exhaustive search of what the imitator can reach, which
    // for six pieces runs to its bound of 100,000 states) gives up at its first look.
    let server = spawn_with(0, |config| config.limits.planning_time_limit = Duration::ZERO).await;
    let c = &server.client;
    let (status, body) = c.post("/v1/tasks", &json!({ "task": six_pieces() })).await;
    assert_eq!((status, body["error"]["code"].as_str()), (422, Some("search_gave_up")), "{body}");
    let message = body["error"]["message"].as_str().unwrap_or_default();
    assert!(message.contains("the check of what the agent can reach gave up"), "{message}");
    assert!(message.contains("time limit"), "{message}");
    let tasks = c.get_ok("/v1/tasks").await;
    assert_eq!(tasks.as_array().map(Vec::len), Some(0), "nothing stored: {tasks}");
}

#[tokio::test]
async fn a_spent_node_budget_is_search_gave_up_and_malformed_input_stays_invalid() {
    let server = spawn(0).await;
    let c = &server.client;
    // 25 observed states: any policy takes at least 24 expansions, one per observed state.
    let learner = create_learner(c, json!({ "node_budget": 3 })).await;
    let task = c.post_ok("/v1/tasks", &json!({ "task": six_pieces() }), 201).await["id"].as_i64().expect("a task id");
    let path = format!("/v1/learners/{learner}/episodes");
    let (status, body) = c.post(&path, &json!({ "task_id": task })).await;
    assert_eq!((status, body["error"]["code"].as_str()), (422, Some("search_gave_up")), "{body}");
    assert!(body["error"]["message"].as_str().unwrap_or_default().contains("budget of 3 nodes"), "{body}");
    assert_eq!(metric(c, NODE_BUDGET).await, 1);
    // Input the server refuses keeps `invalid`: a task that does not exist.
    let (status, body) = c.post(&path, &json!({ "task_id": task + 1000 })).await;
    assert_eq!((status, body["error"]["code"].as_str()), (422, Some("invalid")), "{body}");
    let episodes = c.get_ok(&path).await;
    assert_eq!(episodes.as_array().map(Vec::len), Some(0), "{episodes}");
}

#[tokio::test]
async fn a_client_that_disconnects_stops_its_search() {
    // The default planning time limit (30 s): only the disconnect can stop the search early.
    let server = spawn(0).await;
    let c = server.client.clone();
    let (learner, task) = hard_episode(&c).await;
    let request = {
        let c = c.clone();
        tokio::spawn(async move {
            c.post(&format!("/v1/learners/{learner}/episodes"), &json!({ "task_id": task, "mode": "explore" })).await
        })
    };
    // Past the capability check, the search is running.
    let deadline = Instant::now() + Duration::from_secs(60);
    while metric(&c, RUNNING).await < 1 {
        assert!(!request.is_finished(), "the request ended before its search ran: {:?}", request.await);
        assert!(Instant::now() < deadline, "the search never started");
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
    // Into the exploratory search, which runs for seconds more (the greedy one before it
    // ends within a second): still running, and still unanswered.
    tokio::time::sleep(Duration::from_millis(1500)).await;
    assert_eq!(metric(&c, RUNNING).await, 1);
    assert!(!request.is_finished(), "the request ended too soon: {:?}", request.await);
    // The client gives up: its connection closes with the aborted task.
    request.abort();
    let left = Instant::now();
    while metric(&c, RUNNING).await > 0 {
        assert!(
            left.elapsed() < Duration::from_secs(5),
            "the search still runs {:?} after its client left",
            left.elapsed()
        );
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
    eprintln!("the search stopped {:?} after its client disconnected", left.elapsed());
    assert_eq!(metric(&c, CANCELLED).await, 1);
    assert_eq!(metric(&c, TIME_LIMIT).await, 0);
    let episodes = c.get_ok(&format!("/v1/learners/{learner}/episodes")).await;
    assert_eq!(episodes.as_array().map(Vec::len), Some(0), "nothing stored: {episodes}");
}
