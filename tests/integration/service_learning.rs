//! The service learns: episodes planned over HTTP, executed on the built-in simulator by the
//! test (as a trainer would), rewards posted back, until a derivation and a retraining job
//! have run and a new network version's greedy policy earns more than the first one did.

use std::time::Duration;

use crate::common::service::{create_catalog_task, create_learner, simulate, spawn, wait_for};
use serde_json::json;

const TASK: &str = "trash-metal";

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn rewards_lead_to_a_better_network_version() {
    let server = spawn(2).await;
    let c = &server.client;
    let learner = create_learner(c, json!({})).await;
    let task = create_catalog_task(c, TASK).await;
    let episodes = format!("/v1/learners/{learner}/episodes");

    let first = c.post_ok(&episodes, &json!({ "task_id": task, "mode": "exploit" }), 201).await;
    let first_reward = simulate(TASK, &first);
    c.post_ok(&format!("/v1/episodes/{}/reward", first["id"]), &json!({ "reward": first_reward }), 200).await;

    let mut derivations = 0;
    for _ in 0..200 {
        let episode = c.post_ok(&episodes, &json!({ "task_id": task }), 201).await;
        let reward = simulate(TASK, &episode);
        let outcome =
            c.post_ok(&format!("/v1/episodes/{}/reward", episode["id"]), &json!({ "reward": reward }), 200).await;
        if outcome["job"]["kind"] == "derivation" {
            derivations += 1;
            assert!(reward > first_reward, "a derivation is queued only for a better policy");
            break;
        }
    }
    assert!(derivations > 0, "exploration found no better policy in 200 episodes");

    let progress = wait_for(c, &format!("/v1/learners/{learner}/progress"), Duration::from_secs(120), |p| {
        p["network_version"].as_i64().is_some_and(|v| v >= 1)
    })
    .await;
    let jobs = c.get_ok(&format!("/v1/jobs?learner_id={learner}")).await;
    let kinds: Vec<(&str, &str)> = jobs
        .as_array()
        .expect("a list")
        .iter()
        .map(|j| (j["kind"].as_str().unwrap_or(""), j["status"].as_str().unwrap_or("")))
        .collect();
    assert!(kinds.contains(&("derivation", "succeeded")), "{kinds:?}");
    assert!(kinds.contains(&("retraining", "succeeded")), "{kinds:?}");
    let version = &progress["versions"][1];
    assert_eq!(version["parent_version"], 0);
    assert_eq!(version["stats"]["kind"], "retraining");

    let after = c.post_ok(&episodes, &json!({ "task_id": task, "mode": "exploit" }), 201).await;
    assert!(after["network_version"].as_i64().is_some_and(|v| v >= 1));
    let after_reward = simulate(TASK, &after);
    assert!(
        after_reward > first_reward,
        "the retrained network's greedy policy earns {after_reward}, the first earned {first_reward}"
    );
    eprintln!(
        "{TASK}: greedy reward {first_reward} at version 0, {after_reward} at version {}",
        after["network_version"]
    );
    let exported =
        c.http().get(format!("{}/v1/learners/{learner}/networks/1/export", c.base)).send().await.expect("answered");
    assert_eq!(exported.status(), 200);
    let net =
        imitate::network::DistanceNetwork::from_json(&exported.text().await.expect("text")).expect("a network file");
    assert!(net.encoder().width() > 0);
}

/// Practice in the toy world with trades: simple-12 (push the toy into the corner) earned
/// nothing, and a toy-collection step up costs it. The best the service stores for each task
/// must be what the network's greedy policy now earns, lowered ones included.
///
/// The learner explores as the report does (no observed weights) and sees the pooled input,
/// with which this practice trades.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_traded_best_is_stored_as_what_the_network_now_earns() {
    let server = spawn(2).await;
    let c = &server.client;
    // With the default input this practice made no trade in a run of scripts/test; with the
    // pooled one (look-alike pairs count too) it traded in each of three runs.
    let trading = json!({ "observed_weight_spread": 0.0, "input": { "kind": "pooled" } });
    let learner = create_learner(c, trading).await;
    let ids = ["trash-metal", "toy-blue", "simple-05", "simple-12"];
    let mut tasks = Vec::new();
    for id in ids {
        tasks.push((id, create_catalog_task(c, id).await));
    }
    let job = c
        .post_ok(&format!("/v1/learners/{learner}/practice"), &json!({ "episodes": 300, "catalog_ids": ids }), 202)
        .await;
    let job_path = format!("/v1/jobs/{}", job["id"]);
    wait_for(c, &job_path, Duration::from_secs(240), |j| j["status"] == "succeeded").await;
    let progress = wait_for(c, &format!("/v1/learners/{learner}/progress"), Duration::from_secs(240), |p| {
        p["jobs"]["queued"] == 0 && p["jobs"]["running"] == 0
    })
    .await;
    assert!(progress["counters"]["trades"].as_u64().is_some_and(|t| t >= 1), "{}", progress["counters"]);
    for (id, task) in tasks {
        let best = progress["tasks"]
            .as_array()
            .expect("a list")
            .iter()
            .find(|t| t["task_id"] == task)
            .and_then(|t| t["best_reward"].as_f64());
        let Some(best) = best else { continue };
        let greedy = c
            .post_ok(&format!("/v1/learners/{learner}/episodes"), &json!({ "task_id": task, "mode": "exploit" }), 201)
            .await;
        let earned = simulate(id, &greedy);
        assert!(earned + 1e-9 >= best, "{id}: the greedy policy earns {earned}, the stored best is {best}");
    }
}

/// A trash-cleaning task whose imitator names its objects its own way: the GREEN object is
/// `green`, the others `red` and `bin` (and the demonstration calls them Trash, Obstacle
/// and Trashcan). Only the reward, the environment's, knows which plays which part.
fn renamed_trash_task(id: &str, green: &str, red: &str, bin: &str, texture: &str) -> serde_json::Value {
    let object = |name: &str, color: &str, texture: &str, mobility: &str| json!({ "name": name, "features": { "color": color, "texture": texture }, "mobility": mobility });
    json!({
        "id": id,
        "demonstration": { "scripted": {
            "environment": { "objects": [
                object("Trash", "GREEN", "PAPER", "carriable"),
                object("Obstacle", "RED", "WOOD", "fixed"),
                object("Trashcan", "BLACK", "PLASTIC", "disposal"),
            ] },
            "actions": [{ "move": "Trash" }, { "grab": "Trash" }, { "move": "Trashcan" }, "drop"],
        } },
        "environment": { "objects": [
            object(red, "RED", "WOOD", "fixed"),
            object(bin, "BLACK", "PLASTIC", "disposal"),
            object(green, "GREEN", texture, "carriable"),
        ] },
        "reward": {
            "score": { "rule": "trash-cleaning", "trash": [green], "bin": bin, "per_piece": 80 },
            "correspondence": { "Trash": green, "Obstacle": red, "Trashcan": bin },
        },
    })
}

/// The reward the simulator gives an episode of a stored task.
async fn simulate_stored(c: &crate::common::service::Client, task_id: i64, episode: &serde_json::Value) -> f64 {
    let stored = c.get_ok(&format!("/v1/tasks/{task_id}")).await;
    let task: imitate::task::Task = serde_json::from_value(stored["task"].clone()).expect("a stored task");
    let named: Vec<imitate::world::NamedAction> = serde_json::from_value(episode["policy"].clone()).expect("a policy");
    let actions: Vec<_> = named.iter().map(|a| a.resolve(&task.environment).expect("the task's objects")).collect();
    task.execute(&imitate::world::AgentSpec::imitator(), &actions).expect("executes").score.reward
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn practice_teaches_a_learner_to_bin_the_green_object_whatever_it_is_called() {
    let server = spawn(2).await;
    let c = &server.client;
    let learner = create_learner(c, json!({})).await;
    // Two worlds to practise in, named unlike the demonstration and unlike each other; in the
    // second, the green object carries the name the demonstration gives its obstacle.
    let mut practised = Vec::new();
    for spec in [
        renamed_trash_task("cans", "Can7", "Crate", "Bin", "METAL"),
        renamed_trash_task("misleading", "Obstacle", "Trash", "Trashcan", "GLASS"),
    ] {
        let task = c.post_ok("/v1/tasks", &json!({ "task": spec }), 201).await;
        practised.push(task["id"].as_i64().expect("a task id"));
    }
    let job = c
        .post_ok(
            &format!("/v1/learners/{learner}/practice"),
            &json!({ "episodes": 200, "task_ids": practised, "seed": 3 }),
            202,
        )
        .await;
    wait_for(c, &format!("/v1/jobs/{}", job["id"]), Duration::from_secs(240), |j| j["status"] == "succeeded").await;
    let progress = wait_for(c, &format!("/v1/learners/{learner}/progress"), Duration::from_secs(240), |p| {
        p["jobs"]["queued"] == 0 && p["jobs"]["running"] == 0
    })
    .await;
    assert!(
        progress["network_version"].as_i64().is_some_and(|v| v >= 1),
        "the learner learned: {}",
        progress["counters"]
    );
    // A third world, named yet otherwise and with a texture never practised.
    let unseen =
        c.post_ok("/v1/tasks", &json!({ "task": renamed_trash_task("unseen", "X1", "X2", "X3", "VELVET") }), 201).await;
    let unseen = unseen["id"].as_i64().expect("a task id");
    for (task, green, bin) in
        [(practised[0], "Can7", "Bin"), (practised[1], "Obstacle", "Trashcan"), (unseen, "X1", "X3")]
    {
        let greedy = c
            .post_ok(&format!("/v1/learners/{learner}/episodes"), &json!({ "task_id": task, "mode": "exploit" }), 201)
            .await;
        assert_eq!(
            greedy["policy"],
            json!([{ "move": green }, { "grab": green }, { "move": bin }, "drop"]),
            "task {task}: the greedy policy bins the green object"
        );
        let reward = simulate_stored(c, task, &greedy).await;
        assert!((reward - 58.0).abs() < 1e-9, "task {task}: {reward}");
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_task_that_cannot_establish_correspondence_is_refused_and_nothing_is_stored() {
    let server = spawn(1).await;
    let c = &server.client;
    let before = c.get_ok("/v1/tasks").await.as_array().map_or(0, Vec::len);
    let good = renamed_trash_task("good", "Can7", "Crate", "Bin", "METAL");
    let mut more_demonstrated = good.clone();
    more_demonstrated["environment"]["objects"].as_array_mut().expect("a list").pop();
    more_demonstrated["reward"] = json!({ "score": { "rule": "state-match", "per_state": 20 } });
    let mut featureless = good.clone();
    featureless["environment"]["objects"][0]["features"] = json!({});
    let mut number = good.clone();
    number["environment"]["objects"][0]["features"]["color"] = json!(3);
    let mut unplayed = good.clone();
    unplayed["reward"].as_object_mut().expect("an object").remove("correspondence");
    for (what, spec, status, says) in [
        ("more demonstrated objects than the imitator has", more_demonstrated, 422, "the demonstration has 3 objects"),
        ("an object without features", featureless, 422, "has no features"),
        ("a feature value that is not a string", number, 422, "invalid type"),
        ("no way to score which object plays which part", unplayed, 422, "reward.correspondence"),
    ] {
        let (got, body) = c.post("/v1/tasks", &json!({ "task": spec })).await;
        assert_eq!(got, status, "{what}: {body}");
        let message = body["error"]["message"].as_str().unwrap_or_default();
        assert!(message.contains(says), "{what}: {message}");
    }
    let after = c.get_ok("/v1/tasks").await.as_array().map_or(0, Vec::len);
    assert_eq!(after, before, "nothing is stored");
    c.post_ok("/v1/tasks", &json!({ "task": good }), 201).await;
}

/// Everything a practice job led to that a reader compares: its counters, its network
/// version and every network file up to it.
async fn practised(c: &crate::common::service::Client, learner: i64) -> (serde_json::Value, i64, Vec<String>) {
    let progress = c.get_ok(&format!("/v1/learners/{learner}/progress")).await;
    let version = progress["network_version"].as_i64().expect("a version");
    let mut files = Vec::new();
    for v in 0..=version {
        let url = format!("{}/v1/learners/{learner}/networks/{v}/export", c.base);
        let exported = c.http().get(url).send().await.expect("answered");
        assert_eq!(exported.status(), 200, "version {v}");
        files.push(exported.text().await.expect("text"));
    }
    (progress["counters"].clone(), version, files)
}

/// A practice job with a seed ends the same on two fresh servers, one of which is busy with
/// other learners' practice and a trainer's episodes meanwhile: its derivations and
/// retrainings run in order, before its next episode, so every episode is planned on the
/// same network version on both.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn practice_with_a_seed_ends_the_same_on_a_quiet_and_a_busy_server() {
    let ids = ["trash-metal", "toy-blue", "simple-05"];
    let (quiet, busy) = (spawn(2).await, spawn(2).await);
    let mut measured = Vec::new();
    for server in [&quiet, &busy] {
        let c = &server.client;
        let learner = create_learner(c, json!({})).await;
        let mut tasks = Vec::new();
        for id in ids {
            tasks.push(create_catalog_task(c, id).await);
        }
        measured.push((learner, tasks));
    }
    // The busy server's other work: two learners practising the simple instances, and a
    // trainer exploring with a third, all started before the measured practice.
    let c = &busy.client;
    let mut others = Vec::new();
    for seed in [11, 12] {
        let learner = create_learner(c, json!({})).await;
        let job = c
            .post_ok(&format!("/v1/learners/{learner}/practice"), &json!({ "episodes": 400, "seed": seed }), 202)
            .await;
        others.push(job["id"].as_i64().expect("a job id"));
    }
    let trainer = {
        let c = c.clone();
        let learner = create_learner(&c, json!({})).await;
        let task = create_catalog_task(&c, "trash-metal").await;
        tokio::spawn(async move {
            for _ in 0..150 {
                let episode =
                    c.post_ok(&format!("/v1/learners/{learner}/episodes"), &json!({ "task_id": task }), 201).await;
                let reward = simulate("trash-metal", &episode);
                c.post_ok(&format!("/v1/episodes/{}/reward", episode["id"]), &json!({ "reward": reward }), 200).await;
            }
        })
    };
    let mut outcomes = Vec::new();
    for (server, (learner, tasks)) in [&quiet, &busy].into_iter().zip(&measured) {
        let c = &server.client;
        let practice = json!({ "episodes": 250, "task_ids": tasks, "seed": 5 });
        let job = c.post_ok(&format!("/v1/learners/{learner}/practice"), &practice, 202).await;
        outcomes.push((c, *learner, job["id"].as_i64().expect("a job id")));
    }
    let mut ends = Vec::new();
    for (c, learner, job) in outcomes {
        wait_for(c, &format!("/v1/jobs/{job}"), Duration::from_secs(300), |j| j["status"] == "succeeded").await;
        wait_for(c, &format!("/v1/learners/{learner}/progress"), Duration::from_secs(300), |p| {
            p["jobs"]["queued"] == 0 && p["jobs"]["running"] == 0
        })
        .await;
        ends.push(practised(c, learner).await);
    }
    // The load was real: the other work ran beside the measured practice.
    trainer.await.expect("the trainer's episodes");
    for job in others {
        let other = c.get_ok(&format!("/v1/jobs/{job}")).await;
        assert!(other["progress"]["done"].as_u64().is_some_and(|d| d > 0), "{other}");
    }
    let (quiet_end, busy_end) = (&ends[0], &ends[1]);
    assert!(quiet_end.1 >= 1, "the practice improved the network: {}", quiet_end.0);
    assert_eq!(quiet_end.0, busy_end.0, "the same counters");
    assert_eq!(quiet_end.1, busy_end.1, "the same network version");
    for (v, (a, b)) in quiet_end.2.iter().zip(&busy_end.2).enumerate() {
        assert!(a == b, "network version {v} differs between the two servers");
    }
}

/// The same practice (learner seed, practice seed, catalog tasks and their order) ends the
/// same on a fresh server and on one where five other catalog tasks were stored first, so
/// that its tasks get other row ids (6 and up, where "10" sorts before "6" as text): learning
/// must key tasks by what the learner did with them, never by the database's ids.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_same_practice_ends_the_same_whatever_row_ids_its_tasks_get() {
    let ids = ["trash-metal", "toy-blue", "simple-05", "simple-12", "simple-07", "simple-20"];
    let (fresh, shifted) = (spawn(1).await, spawn(1).await);
    for other in ["simple-00", "simple-01", "simple-02", "simple-03", "simple-04"] {
        create_catalog_task(&shifted.client, other).await;
    }
    let mut ends = Vec::new();
    let mut task_ids = Vec::new();
    for server in [&fresh, &shifted] {
        let c = &server.client;
        let learner = create_learner(c, json!({})).await;
        let practice = json!({ "episodes": 250, "catalog_ids": ids, "seed": 3 });
        let job = c.post_ok(&format!("/v1/learners/{learner}/practice"), &practice, 202).await;
        task_ids.push(job["payload"]["task_ids"].clone());
        let job_path = format!("/v1/jobs/{}", job["id"]);
        wait_for(c, &job_path, Duration::from_secs(400), |j| j["status"] == "succeeded").await;
        wait_for(c, &format!("/v1/learners/{learner}/progress"), Duration::from_secs(300), |p| {
            p["jobs"]["queued"] == 0 && p["jobs"]["running"] == 0
        })
        .await;
        ends.push(practised(c, learner).await);
    }
    // The shift was real: the tasks' ids differ, and some sort otherwise as text.
    assert_eq!(task_ids[0], json!([1, 2, 3, 4, 5, 6]), "{task_ids:?}");
    assert_eq!(task_ids[1], json!([6, 7, 8, 9, 10, 11]), "{task_ids:?}");
    let (a, b) = (&ends[0], &ends[1]);
    // Enough happened to depend on an order: several improvements, some verified.
    assert!(a.0["improvements"].as_u64().is_some_and(|n| n >= 3), "{}", a.0);
    assert!(a.1 >= 2, "the practice retrained the network at least twice: {}", a.0);
    assert_eq!(a.0, b.0, "the same counters");
    assert_eq!(a.1, b.1, "the same network version");
    for (v, (x, y)) in a.2.iter().zip(&b.2).enumerate() {
        assert!(x == y, "network version {v} differs between the two servers");
    }
}
