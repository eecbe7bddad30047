//! The HTTP API over real HTTP on a random loopback port, against a fresh SQLite file:
//! resources, errors, authentication and the once-only reward.

use crate::common::service::{Client, TOKEN, create_catalog_task, create_learner, simulate, spawn};
use imitate::server::{Application, ServerConfig};
use serde_json::{Value, json};

#[tokio::test]
async fn healthz_and_the_catalog_answer() {
    let server = spawn(1).await;
    let c = &server.client;
    assert_eq!(c.get_ok("/healthz").await["status"], "ok");
    let list = c.get_ok("/v1/catalog").await;
    // The report's 52 instances, our 7 feature-decided scenarios and 18 of generalisation.
    assert_eq!(list.as_array().map(Vec::len), Some(77));
    let toy = c.get_ok("/v1/catalog/toy-blue").await;
    assert_eq!(toy["kind"], "toy-collection");
    let (status, body) = c.get("/v1/catalog/nope").await;
    assert_eq!((status, body["error"]["code"].as_str()), (404, Some("not_found")));
    let (status, body) = c.get("/v2/whatever").await;
    assert_eq!((status, body["error"]["code"].as_str()), (404, Some("no_route")));
}

#[tokio::test]
async fn learners_and_tasks_are_created_listed_and_fetched() {
    let server = spawn(1).await;
    let c = &server.client;
    let learner = c.post_ok("/v1/learners", &json!({ "name": "robot", "config": { "hidden_units": 12 } }), 201).await;
    assert_eq!(learner["network_version"], 0);
    assert_eq!(learner["config"]["hidden_units"], 12);
    assert_eq!(learner["agent"]["actions"]["move"], 6.0, "the report's imitator by default");
    let id = learner["id"].as_i64().expect("id");
    assert_eq!(c.get_ok(&format!("/v1/learners/{id}")).await["name"], "robot");
    assert_eq!(c.get_ok("/v1/learners").await.as_array().map(Vec::len), Some(1));
    let versions = c.get_ok(&format!("/v1/learners/{id}/networks")).await;
    assert_eq!(versions[0]["version"], 0);

    let task = create_catalog_task(c, "eval-trash-cotton").await;
    let fetched = c.get_ok(&format!("/v1/tasks/{task}")).await;
    assert_eq!(fetched["catalog_id"], "eval-trash-cotton");
    assert_eq!(fetched["name"], "eval-trash-cotton");

    // A client's own task, in the task-file format of `imitate plan --task-file`.
    let mut spec: Value = serde_json::from_str(CUP_TASK).expect("json");
    let own = c.post_ok("/v1/tasks", &json!({ "task": spec }), 201).await;
    assert_eq!((own["name"].as_str(), own["demonstration_length"].as_i64()), (Some("cup"), Some(2)));
    let episode = c
        .post_ok(&format!("/v1/learners/{id}/episodes"), &json!({ "task_id": own["id"], "mode": "exploit" }), 201)
        .await;
    assert!(episode["policy"].is_array(), "{episode}");
    // A demonstration naming an object the environment lacks is refused, with its name.
    spec["demonstration"]["observed"]["states"][1]["Lamp"] = json!("AWAY");
    let (status, body) = c.post("/v1/tasks", &json!({ "task": spec })).await;
    assert_eq!(status, 422, "{body}");
    assert!(body["error"]["message"].as_str().is_some_and(|m| m.contains("Lamp")), "{body}");
    assert_eq!(c.get_ok("/v1/tasks").await.as_array().map(Vec::len), Some(2));
    // A demonstration longer than the server allows (64 observed states).
    let states: Vec<Value> = (0..65).map(|i| json!({ "Cup": if i % 2 == 0 { "AWAY" } else { "NEXT" } })).collect();
    spec["demonstration"]["observed"]["states"] = json!(states);
    let (status, body) = c.post("/v1/tasks", &json!({ "task": spec })).await;
    assert_eq!(status, 422, "{body}");
    assert!(body["error"]["message"].as_str().is_some_and(|m| m.contains("at most 64")), "{body}");
}

const CUP_TASK: &str = r#"{"id": "cup",
    "demonstration": {"observed": {"objects": [{"name": "Cup", "features": {"color": "RED"}}],
                                   "states": [{"Cup": "AWAY"}, {"Cup": "NEXT"}]}},
    "environment": {"objects": [{"name": "Cup", "features": {"color": "RED"}, "mobility": "carriable"}]},
    "reward": {"score": {"rule": "state-match", "per_state": 20}}}"#;

#[tokio::test]
async fn bad_input_gets_a_json_4xx() {
    let server = spawn(1).await;
    let c = &server.client;
    let raw = c.http();
    let malformed = raw
        .post(format!("{}/v1/learners", c.base))
        .bearer_auth(TOKEN)
        .header("content-type", "application/json")
        .body("{ not json")
        .send()
        .await
        .expect("answered");
    assert_eq!(malformed.status(), 400);
    let body: Value = malformed.json().await.expect("json");
    assert_eq!(body["error"]["code"], "bad_json");

    let cases = [
        ("/v1/learners", json!({ "agent": { "actions": { "move": -1 } } }), 422),
        ("/v1/learners", json!({ "config": { "sigma0": 0 } }), 422),
        ("/v1/learners", json!({ "config": { "gamma": 1.5 } }), 422),
        ("/v1/learners", json!({ "config": { "node_budget": 10_000_000 } }), 422),
        ("/v1/learners", json!({ "colour": "red" }), 422),
        ("/v1/tasks", json!({ "catalog_id": "nope" }), 404),
        ("/v1/tasks", json!({}), 422),
        ("/v1/learners/999/episodes", json!({ "task_id": 1 }), 404),
        ("/v1/episodes/999/reward", json!({ "reward": 1.0 }), 404),
        ("/v1/episodes/1/reward", json!({ "reward": "NaN" }), 422),
        ("/v1/learners/1/practice", json!({ "episodes": 0 }), 404),
        // Arrays are not read as structs by position, at any depth.
        ("/v1/learners", json!([null, null]), 422),
        ("/v1/learners", json!({ "config": [0.5, 0.5] }), 422),
        ("/v1/tasks", json!(["simple-00"]), 422),
        // Valid JSON of the wrong shape is a 422, not a syntax error.
        ("/v1/learners", json!({ "agent": { "actions": { "fly": 1 } } }), 422),
    ];
    for (path, body, expected) in cases {
        let (status, answer) = c.post(path, &body).await;
        assert_eq!(status, expected, "POST {path} {body}: {answer}");
        assert!(answer["error"]["code"].is_string() && answer["error"]["message"].is_string(), "{answer}");
    }
    let (status, body) = c.get("/v1/learners/abc").await;
    assert_eq!((status, body["error"]["code"].as_str()), (400, Some("bad_path")));
    let (status, _) = c.get("/v1/jobs?limit=0").await;
    assert_eq!(status, 400);

    // An input option retired with encoding version 1 is refused by name.
    let (status, body) = c.post("/v1/learners", &json!({ "config": { "per_slot": true } })).await;
    assert_eq!(status, 422, "{body}");
    assert!(body["error"]["message"].as_str().is_some_and(|m| m.contains("per_slot")), "{body}");
    // A task with more objects than the server allows.
    let objects: Vec<serde_json::Value> = (0..9)
        .map(|i| json!({ "name": format!("O{i}"), "features": { "color": format!("C{i}") }, "mobility": "fixed" }))
        .collect();
    let task = json!({
        "id": "crowded",
        "demonstration": { "observed": { "objects": [{ "name": "O0", "features": { "color": "C0" } }],
                                          "states": [{ "O0": "AWAY" }, { "O0": "NEXT" }] } },
        "environment": { "objects": objects },
        "reward": { "score": { "rule": "state-match", "per_state": 20 } },
    });
    let (status, body) = c.post("/v1/tasks", &json!({ "task": task })).await;
    assert_eq!(status, 422, "{body}");
    assert!(body["error"]["message"].as_str().is_some_and(|m| m.contains("at most 8")), "{body}");

    // A body beyond the limit.
    let huge = format!("{{\"name\": \"{}\"}}", "x".repeat(2 << 20));
    let response = raw
        .post(format!("{}/v1/learners", c.base))
        .bearer_auth(TOKEN)
        .header("content-type", "application/json")
        .body(huge)
        .send()
        .await
        .expect("answered");
    assert_eq!(response.status(), 413);
}

#[tokio::test]
async fn writes_need_the_token_and_reads_do_not() {
    let server = spawn(1).await;
    let anonymous = Client::new(server.client.base.clone(), None);
    let wrong = Client::new(server.client.base.clone(), Some("wrong"));
    for client in [&anonymous, &wrong] {
        let (status, body) = client.post("/v1/learners", &json!({})).await;
        assert_eq!((status, body["error"]["code"].as_str()), (401, Some("unauthorized")));
    }
    // The token is checked before anything else about the request.
    let (status, _) = anonymous.post("/v1/learners/abc/episodes", &json!({})).await;
    assert_eq!(status, 401);
    let learner = create_learner(&server.client, json!({})).await;
    assert_eq!(anonymous.get_ok(&format!("/v1/learners/{learner}/progress")).await["network_version"], 0);
}

#[tokio::test]
async fn a_reward_is_accepted_once() {
    let server = spawn(1).await;
    let c = &server.client;
    let learner = create_learner(c, json!({})).await;
    let task = create_catalog_task(c, "simple-00").await;
    let episode = c.post_ok(&format!("/v1/learners/{learner}/episodes"), &json!({ "task_id": task }), 201).await;
    assert_eq!(episode["mode"], "exploit", "auto exploits while the greedy policy's reward is unknown");
    assert_eq!(episode["status"], "awaiting_reward");
    let id = episode["id"].as_i64().expect("id");
    let reward = simulate("simple-00", &episode);
    let first = c.post_ok(&format!("/v1/episodes/{id}/reward"), &json!({ "reward": reward }), 200).await;
    assert_eq!(first["duplicate"], false);
    assert_eq!(first["episode"]["reward"], reward);
    let again = c.post_ok(&format!("/v1/episodes/{id}/reward"), &json!({ "reward": reward }), 200).await;
    assert_eq!(again["duplicate"], true);
    let (status, body) = c.post(&format!("/v1/episodes/{id}/reward"), &json!({ "reward": reward + 1.0 })).await;
    assert_eq!((status, body["error"]["code"].as_str()), (409, Some("conflict")));
    assert_eq!(c.get_ok(&format!("/v1/episodes/{id}")).await["reward"], reward);

    // Once the greedy policy's reward is known, auto explores.
    let next = c.post_ok(&format!("/v1/learners/{learner}/episodes"), &json!({ "task_id": task }), 201).await;
    assert_eq!(next["mode"], "explore");
    assert!(next["sigma"].as_f64().is_some_and(|s| s > 0.0));
    let progress = c.get_ok(&format!("/v1/learners/{learner}/progress")).await;
    assert_eq!(progress["practical_experiences"], 1);
    assert_eq!(progress["episodes"], 2);
    let shown = c.get_ok(&format!("/v1/learners/{learner}")).await;
    assert_eq!(
        (shown["counters"]["practical_experiences"].as_u64(), shown["counters"]["steps"].as_u64()),
        (Some(1), Some(2))
    );
}

#[tokio::test]
async fn metrics_are_prometheus_text() {
    let server = spawn(1).await;
    // One request answered before the scrape, so the request counter has a 2xx series
    // whether this test runs alone in its process (nextest) or after others (cargo test).
    server.client.get_ok("/v1/learners").await;
    let response = server.client.http().get(format!("{}/metrics", server.client.base)).send().await.expect("answered");
    assert_eq!(response.status(), 200);
    let text = response.text().await.expect("text");
    assert!(text.contains("# TYPE imitate_jobs gauge"), "{text}");
    assert!(text.contains("imitate_jobs{status=\"queued\"} 0"), "{text}");
    // Per-process series carry a `process` label besides their own (see the observability tests).
    assert!(
        text.lines().any(|l| l.starts_with("imitate_http_requests_total{") && l.contains("status=\"2xx\"")),
        "{text}"
    );
}

#[tokio::test]
async fn a_non_loopback_address_needs_a_token() {
    let dir = tempfile::tempdir().expect("temp dir");
    let config = ServerConfig {
        bind: "0.0.0.0:0".parse().expect("address"),
        db: dir.path().join("x.db").display().to_string(),
        ..ServerConfig::default()
    };
    let error = Application::build(config).await.err().expect("refused");
    assert!(error.to_string().contains("without a write token"), "{error}");
}

/// POSTs `body` as it is (not re-serialised), with the token; returns (status, body).
async fn post_raw(c: &Client, path: &str, body: &str) -> (u16, Value) {
    let response = c
        .http()
        .post(format!("{}{path}", c.base))
        .bearer_auth(TOKEN)
        .header("content-type", "application/json")
        .body(body.to_owned())
        .send()
        .await
        .expect("answered");
    let status = response.status().as_u16();
    (status, response.json().await.unwrap_or(Value::Null))
}

#[tokio::test]
async fn a_key_given_twice_is_refused_at_any_depth() {
    let server = spawn(1).await;
    let c = &server.client;
    let learner = create_learner(c, json!({})).await;
    let task = create_catalog_task(c, "simple-00").await;
    let episode = c.post_ok(&format!("/v1/learners/{learner}/episodes"), &json!({ "task_id": task }), 201).await;
    let id = episode["id"].as_i64().expect("id");

    let (status, body) = post_raw(c, &format!("/v1/episodes/{id}/reward"), r#"{"reward": 1, "reward": 50}"#).await;
    assert_eq!((status, body["error"]["code"].as_str()), (400, Some("duplicate_key")), "{body}");
    assert!(body["error"]["message"].as_str().is_some_and(|m| m.contains("reward")), "{body}");
    assert_eq!(c.get_ok(&format!("/v1/episodes/{id}")).await["reward"], Value::Null, "nothing was stored");

    for duplicated in [
        r#"{"name": "a", "config": {"margin": 4, "margin": 5}}"#,
        r#"{"agent": {"actions": {"move": 1, "grab": 5, "move": 2}}}"#,
        r#"{"name": "a", "name": "a"}"#,
    ] {
        let (status, body) = post_raw(c, "/v1/learners", duplicated).await;
        assert_eq!((status, body["error"]["code"].as_str()), (400, Some("duplicate_key")), "{duplicated}: {body}");
    }
    // The same key in different objects is no repetition.
    let (status, body) = post_raw(c, "/v1/tasks", &format!(r#"{{"task": {CUP_TASK}}}"#)).await;
    assert_eq!(status, 201, "{body}");
    assert_eq!(c.get_ok("/v1/learners").await.as_array().map(Vec::len), Some(1), "no learner was created");
}

#[tokio::test]
async fn numeric_settings_outside_their_documented_ranges_are_refused() {
    let server = spawn(1).await;
    let c = &server.client;
    let refused = [
        (json!({ "config": { "sigma0": 1e308 } }), "sigma0"),
        (json!({ "config": { "sigma0": 1000.5 } }), "sigma0"),
        (json!({ "config": { "margin": 1e308 } }), "margin"),
        (json!({ "config": { "observed_weight_spread": 1e308 } }), "observed_weight_spread"),
        (json!({ "config": { "observed_weight_spread": 10.5 } }), "observed_weight_spread"),
        (json!({ "config": { "training_goal": 1e308 } }), "training_goal"),
        (json!({ "config": { "sigma_every": 10_000_000_000u64 } }), "sigma_every"),
        (json!({ "config": { "check_every": 1_000_000 } }), "check_every"),
        (json!({ "config": { "patience": 1_000_000 } }), "patience"),
        (json!({ "agent": { "actions": { "move": 1e308, "grab": 5, "drop": 5 } } }), "move"),
        (json!({ "agent": { "actions": { "move": 6, "grab": 1000.5, "drop": 5 } } }), "grab"),
    ];
    for (body, name) in &refused {
        let (status, answer) = c.post("/v1/learners", body).await;
        assert_eq!(status, 422, "{body}: {answer}");
        let message = answer["error"]["message"].as_str().unwrap_or_default();
        assert!(message.contains(name) && message.contains("finite number in"), "{body}: {answer}");
    }
    assert_eq!(c.get_ok("/v1/learners").await.as_array().map(Vec::len), Some(0), "nothing was stored");

    let mut cup: Value = serde_json::from_str(CUP_TASK).expect("json");
    for (field, value) in [("per_state", 1e308), ("harm_penalty", 1e308), ("harm_penalty", -1.0)] {
        let mut task = cup.clone();
        match field {
            "per_state" => task["reward"]["score"]["per_state"] = json!(value),
            _ => task["reward"]["harm_penalty"] = json!(value),
        }
        let (status, answer) = c.post("/v1/tasks", &json!({ "task": task })).await;
        assert_eq!(status, 422, "{field} = {value}: {answer}");
        assert!(answer["error"]["message"].as_str().is_some_and(|m| m.contains(field)), "{answer}");
    }

    // At the upper bounds a learner is still usable: its exploratory episodes are planned.
    let at_bounds = json!({
        "agent": { "actions": { "move": 1000, "grab": 1000, "drop": 0 } },
        "config": { "sigma0": 1000, "margin": 1000, "observed_weight_spread": 10, "training_goal": 1000,
                    "sigma_every": 1_000_000, "check_every": 5000, "patience": 100 },
    });
    let learner = c.post_ok("/v1/learners", &at_bounds, 201).await["id"].as_i64().expect("id");
    cup["reward"]["score"]["per_state"] = json!(1_000_000);
    cup["reward"]["harm_penalty"] = json!(1_000_000);
    let task = c.post_ok("/v1/tasks", &json!({ "task": cup }), 201).await["id"].as_i64().expect("id");
    let episodes = format!("/v1/learners/{learner}/episodes");
    let greedy = c.post_ok(&episodes, &json!({ "task_id": task, "mode": "exploit" }), 201).await;
    c.post_ok(&format!("/v1/episodes/{}/reward", greedy["id"]), &json!({ "reward": 0 }), 200).await;
    for _ in 0..5 {
        let explored = c.post_ok(&episodes, &json!({ "task_id": task, "mode": "explore" }), 201).await;
        assert!(explored["sigma"].as_f64().is_some_and(f64::is_finite), "{explored}");
    }
}

/// Twenty posts of one reward at once, for a greedy and for an exploratory episode: every one
/// is answered 200, one accepted it, the others are duplicates (on PostgreSQL too, where a
/// post may lose the race between its read and its write and is then answered as a post
/// after the winner).
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn concurrent_posts_of_one_reward_accept_it_once_and_answer_the_rest_as_duplicates() {
    let server = spawn(0).await;
    let c = &server.client;
    let learner = create_learner(c, json!({})).await;
    let task = create_catalog_task(c, "trash-metal").await;
    for mode in ["exploit", "explore"] {
        let e = c
            .post_ok(&format!("/v1/learners/{learner}/episodes"), &json!({ "task_id": task, "mode": mode }), 201)
            .await;
        let path = format!("/v1/episodes/{}/reward", e["id"]);
        let posts: Vec<_> = (0..20)
            .map(|_| {
                let (c, path) = (c.clone(), path.clone());
                tokio::spawn(async move { c.post(&path, &json!({ "reward": 29.0 })).await })
            })
            .collect();
        let mut accepted = 0;
        for post in posts {
            let (status, body) = post.await.expect("a post");
            assert_eq!(status, 200, "{mode}: {body}");
            if body["duplicate"] == json!(false) {
                accepted += 1;
            }
        }
        assert_eq!(accepted, 1, "{mode}: accepted once");
    }
}

/// Forty trainers at once on ten learners, five episodes each, every one planned and its
/// reward posted, and among them writes that fail (a second, different reward: 409; a reward
/// for an episode that does not exist: 404), which on SQLite share their group commits with
/// the others. Each episode and each accepted reward is in the database, read on a
/// connection of the test's own, the moment its answer arrives: a write is answered only
/// after its commit. The failing writes fail alone: every other answer is a success, and the
/// database holds exactly the rewards accepted.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn concurrent_writes_are_answered_after_their_commit_and_a_failing_one_fails_alone() {
    let server = spawn(0).await;
    let c = &server.client;
    let db = imitate::storage::Database::open(&server.db).await.expect("the test's own connections");
    let mut learners = Vec::new();
    for _ in 0..10 {
        learners.push(create_learner(c, json!({})).await);
    }
    let task = create_catalog_task(c, "trash-metal").await;
    let trainers: Vec<_> = (0..40)
        .map(|n| {
            let (c, db, learner) = (c.clone(), db.clone(), learners[n % learners.len()]);
            tokio::spawn(async move {
                let mut accepted = Vec::new();
                for round in 0..5 {
                    let (status, e) =
                        c.post(&format!("/v1/learners/{learner}/episodes"), &json!({ "task_id": task })).await;
                    assert_eq!(status, 201, "{e}");
                    let id = e["id"].as_i64().expect("an id");
                    let stored: i64 = sqlx::query_scalar("SELECT COUNT(*) FROM episodes WHERE id = $1")
                        .bind(id)
                        .fetch_one(db.pool())
                        .await
                        .expect("read");
                    assert_eq!(stored, 1, "episode {id} is stored when answered");
                    let reward = simulate("trash-metal", &e);
                    let path = format!("/v1/episodes/{id}/reward");
                    let (status, body) = c.post(&path, &json!({ "reward": reward })).await;
                    assert_eq!(status, 200, "{body}");
                    let stored: Option<f64> = sqlx::query_scalar("SELECT reward FROM episodes WHERE id = $1")
                        .bind(id)
                        .fetch_one(db.pool())
                        .await
                        .expect("read");
                    assert_eq!(stored, Some(reward), "episode {id}'s reward is stored when answered");
                    accepted.push((id, reward));
                    if (n + round) % 3 == 0 {
                        let (status, body) = c.post(&path, &json!({ "reward": reward + 1.0 })).await;
                        assert_eq!(status, 409, "a second, different reward: {body}");
                        let (status, body) = c.post("/v1/episodes/987654321/reward", &json!({ "reward": 1.0 })).await;
                        assert_eq!(status, 404, "no such episode: {body}");
                    }
                }
                accepted
            })
        })
        .collect();
    let mut accepted = Vec::new();
    for trainer in trainers {
        accepted.extend(trainer.await.expect("a trainer"));
    }
    accepted.sort_by_key(|(id, _)| *id);
    let stored: Vec<(i64, f64)> =
        sqlx::query_as("SELECT id, reward FROM episodes WHERE reward IS NOT NULL ORDER BY id")
            .fetch_all(db.pool())
            .await
            .expect("read");
    assert_eq!(stored, accepted, "the database holds the accepted rewards, as posted, and no other");
    let (episodes, rewarded): (i64, i64) = sqlx::query_as(
        "SELECT CAST(SUM(episodes_handed_out) AS BIGINT), CAST(SUM(episodes_rewarded) AS BIGINT) FROM learners",
    )
    .fetch_one(db.pool())
    .await
    .expect("counts");
    assert_eq!((episodes, rewarded), (200, 200), "the kept counts moved with each write");
    // Concurrent exploratory episodes of one learner each took an exploration n of their
    // own, counted with their episode.
    let explored: Vec<(i64, i64, i64, i64, i64)> = sqlx::query_as(
        "SELECT e.learner_id, COUNT(*), COUNT(DISTINCT e.exploration), MAX(e.exploration), MAX(l.explorations)
         FROM episodes e JOIN learners l ON l.id = e.learner_id WHERE e.mode = 'explore' GROUP BY e.learner_id",
    )
    .fetch_all(db.pool())
    .await
    .expect("explorations");
    assert!(!explored.is_empty(), "auto mode explores once the greedy reward is known");
    for (learner, n, distinct, max, count) in explored {
        assert_eq!((distinct, count), (n, max + 1), "learner {learner}: one n per exploratory episode, counted");
    }
}
