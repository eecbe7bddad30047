//! The migrations on a real SQLite file: a learner stored before a learning option existed
//! keeps the behaviour it was created with, rather than picking up today's default, and a
//! learner stored with options since retired still reads.

use imitate::learning::LearningConfig;
use imitate::storage::domains::DomainRow;
use imitate::storage::{Database, learners};
use imitate::world::AgentSpec;

const FIELDS_MIGRATION: &str = include_str!("../../migrations/sqlite/0002_learning_config_fields.sql");
const RETIRED_MIGRATION: &str = include_str!("../../migrations/sqlite/0003_name_free_input.sql");

#[tokio::test]
async fn a_configuration_stored_before_an_option_existed_keeps_the_earlier_behaviour() {
    let dir = tempfile::tempdir().expect("temp dir");
    let db = Database::open(dir.path().join("imitate.db").to_str().expect("utf-8 path")).await.expect("open");
    let mut tx = db.write().await.expect("begin");
    let current = learners::insert(
        &mut tx,
        &DomainRow::household(),
        "new",
        &AgentSpec::imitator(),
        &LearningConfig::default(),
        1,
    )
    .await
    .expect("insert");
    let old = learners::insert(
        &mut tx,
        &DomainRow::household(),
        "old",
        &AgentSpec::imitator(),
        &LearningConfig::default(),
        2,
    )
    .await
    .expect("insert");
    // The row as the first release wrote it: every option it knew, none added since.
    let mut stored = serde_json::to_value(LearningConfig::default()).expect("json");
    let stored_fields = stored.as_object_mut().expect("an object");
    for added in ["trade", "observed_weight_spread"] {
        stored_fields.remove(added).expect("a field of today's configuration");
    }
    stored_fields.insert("margin".into(), 4.0.into());
    stored_fields.insert("max_objects".into(), 3.into());
    sqlx::query("UPDATE learners SET config = $1 WHERE id = $2")
        .bind(stored.to_string())
        .bind(old.id)
        .execute(&mut *tx)
        .await
        .expect("update");
    tx.commit().await.expect("commit");

    // The migrations are what a database at version 1 runs when the server starts; running
    // them once more here applies them to the row written above.
    sqlx::raw_sql(FIELDS_MIGRATION).execute(db.pool()).await.expect("migration");
    sqlx::raw_sql(RETIRED_MIGRATION).execute(db.pool()).await.expect("migration");

    let mut conn = db.pool().acquire().await.expect("connection");
    let old = learners::get(&mut conn, old.id).await.expect("read").expect("stored");
    // 0002 wrote the retired layout options (per-slot blocks, no summary) and 0003 removed
    // them again with max_objects; the options still in use keep the earlier behaviour.
    let earlier =
        LearningConfig { trade: false, observed_weight_spread: 0.0, margin: 4.0, ..LearningConfig::default() };
    assert_eq!(old.config, earlier);
    let current_after = learners::get(&mut conn, current.id).await.expect("read").expect("stored");
    assert_eq!(current_after.config, LearningConfig::default(), "a full configuration is left as it is");
}

#[tokio::test]
async fn a_network_of_the_name_tied_encoding_is_refused_with_its_version() {
    use imitate::network::DistanceNetwork;
    use imitate::storage::{StorageError, networks};
    let dir = tempfile::tempdir().expect("temp dir");
    let db = Database::open(dir.path().join("imitate.db").to_str().expect("utf-8 path")).await.expect("open");
    let mut tx = db.write().await.expect("begin");
    let config = LearningConfig::default();
    let learner = learners::insert(&mut tx, &DomainRow::household(), "old", &AgentSpec::imitator(), &config, 1)
        .await
        .expect("insert");
    let network = DistanceNetwork::mlp(config.encoder().expect("valid"), 4, 1).expect("a network");
    networks::insert_version(&mut tx, learner.id, 0, None, None, &network, &serde_json::json!({}))
        .await
        .expect("insert");
    // What a network stored by the previous release says of itself.
    sqlx::query(
        "UPDATE network_versions SET weights = json_set(weights, '$.encoding_version', 1) WHERE learner_id = $1",
    )
    .bind(learner.id)
    .execute(&mut *tx)
    .await
    .expect("update");
    tx.commit().await.expect("commit");
    let mut conn = db.pool().acquire().await.expect("connection");
    let read = networks::network(&mut conn, learner.id, 0).await;
    assert!(matches!(read, Err(StorageError::OtherEncoding { found: 1, expected: 2 })), "{read:?}");
}

/// A database written before the counts a request reads were kept (migration 0005): the
/// migration fills them from the stored episodes, and the API then shows the same counts,
/// expected rewards and progress as it counted from the history before.
#[tokio::test]
async fn the_history_counts_are_filled_from_the_episodes_stored_before_them() {
    use sqlx::Connection;
    let dir = tempfile::tempdir().expect("temp dir");
    let earlier = dir.path().join("migrations");
    std::fs::create_dir(&earlier).expect("dir");
    for name in
        ["0001_initial.sql", "0002_learning_config_fields.sql", "0003_name_free_input.sql", "0004_job_takeovers.sql"]
    {
        std::fs::copy(format!("{}/migrations/sqlite/{name}", env!("CARGO_MANIFEST_DIR")), earlier.join(name))
            .expect("copy");
    }
    let path = dir.path().join("imitate.db");
    let url = format!("sqlite://{}?mode=rwc", path.display());
    let mut conn = sqlx::SqliteConnection::connect(&url).await.expect("connects");
    sqlx::migrate::Migrator::new(earlier.as_path()).await.expect("migrations").run(&mut conn).await.expect("0001-0004");
    let config = serde_json::to_string(&LearningConfig::default()).expect("json");
    let agent = serde_json::to_string(&AgentSpec::imitator()).expect("json");
    let counters = serde_json::to_string(&imitate::learning::Counters::default()).expect("json");
    sqlx::raw_sql(&format!(
        "INSERT INTO learners VALUES (1, 'l', '{agent}', '{config}', 1, 0, '{counters}', 0, 0);
         INSERT INTO tasks VALUES (1, 'a', NULL, '{{}}', 0), (2, 'b', NULL, '{{}}', 0);
         INSERT INTO episodes (id, learner_id, task_id, mode, network_version, sigma, search_seed, actions, path,
                               greedy_actions, total_cost, nodes_expanded, reward, created_at) VALUES
           (1, 1, 1, 'exploit', 0, 0, 0, '[{{\"Move\":0}}]', '[]', '[{{\"Move\":0}}]', 1, 1, 5.0, 0),
           (2, 1, 1, 'explore', 0, 1, 0, '[\"Drop\"]', '[]', '[{{\"Move\":0}}]', 1, 1, 9.0, 0),
           (3, 1, 1, 'exploit', 0, 0, 0, '[{{\"Move\":0}}]', '[]', '[{{\"Move\":0}}]', 1, 1, 7.0, 0),
           (4, 1, 2, 'exploit', 0, 0, 0, '[{{\"Grab\":1}}]', '[]', '[{{\"Grab\":1}}]', 1, 1, NULL, 0);"
    ))
    .execute(&mut conn)
    .await
    .expect("a history");
    conn.close().await.expect("closed");

    let db = Database::open(path.to_str().expect("utf-8 path")).await.expect("0005 applies");
    let mut conn = db.pool().acquire().await.expect("connection");
    let learner = learners::get(&mut conn, 1).await.expect("read").expect("stored");
    assert_eq!((learner.counters.steps, learner.counters.practical_experiences), (4, 3));
    // The policies' rewards: the best of each, by task.
    let known = imitate::storage::episodes::known_rewards(&mut conn, 1).await.expect("read");
    let known: Vec<(i64, f64)> = known.iter().map(|k| (k.task_id, k.reward)).collect();
    assert_eq!(known, [(1, 9.0), (1, 7.0)]);
    let progress = imitate::storage::episodes::task_progress(&mut conn, 1).await.expect("read");
    let progress: Vec<(i64, i64, Option<f64>)> =
        progress.iter().map(|p| (p.task_id, p.episodes, p.expected_reward)).collect();
    assert_eq!(progress, [(1, 3, Some(7.0)), (2, 1, None)], "R̄ of the latest greedy policy, per task");
}

/// A database written before tasks had ordinals (migration 0007) and before SQLite's jobs
/// table had PostgreSQL's constraints (0008): each learner's tasks are numbered in the order
/// of their first episodes, whatever their ids, and the jobs are kept as they were.
#[tokio::test]
async fn task_ordinals_follow_each_learners_first_episodes_and_jobs_survive_the_rebuild() {
    use sqlx::Connection;
    let dir = tempfile::tempdir().expect("temp dir");
    let earlier = dir.path().join("migrations");
    std::fs::create_dir(&earlier).expect("dir");
    for name in
        ["0001_initial.sql", "0002_learning_config_fields.sql", "0003_name_free_input.sql", "0004_job_takeovers.sql"]
    {
        std::fs::copy(format!("{}/migrations/sqlite/{name}", env!("CARGO_MANIFEST_DIR")), earlier.join(name))
            .expect("copy");
    }
    let path = dir.path().join("imitate.db");
    let url = format!("sqlite://{}?mode=rwc", path.display());
    let mut conn = sqlx::SqliteConnection::connect(&url).await.expect("connects");
    sqlx::migrate::Migrator::new(earlier.as_path()).await.expect("migrations").run(&mut conn).await.expect("0001-0004");
    let config = serde_json::to_string(&LearningConfig::default()).expect("json");
    let agent = serde_json::to_string(&AgentSpec::imitator()).expect("json");
    let counters = serde_json::to_string(&imitate::learning::Counters::default()).expect("json");
    // Learner 1 practised task 3 first, then 1, then 2; learner 2 only task 2.
    let episode = |id: i64, learner: i64, task: i64| {
        format!("({id}, {learner}, {task}, 'exploit', 0, 0, 0, '[]', '[]', '[]', 1, 1, NULL, 0)")
    };
    let episodes =
        [episode(1, 1, 3), episode(2, 2, 2), episode(3, 1, 1), episode(4, 1, 3), episode(5, 1, 2)].join(", ");
    sqlx::raw_sql(&format!(
        "INSERT INTO learners VALUES (1, 'l', '{agent}', '{config}', 1, 0, '{counters}', 0, 0),
                                     (2, 'm', '{agent}', '{config}', 1, 0, '{counters}', 0, 0);
         INSERT INTO tasks VALUES (1, 'a', NULL, '{{}}', 0), (2, 'b', NULL, '{{}}', 0), (3, 'c', NULL, '{{}}', 0);
         INSERT INTO episodes (id, learner_id, task_id, mode, network_version, sigma, search_seed, actions, path,
                               greedy_actions, total_cost, nodes_expanded, reward, created_at) VALUES {episodes};
         INSERT INTO jobs (id, learner_id, kind, subject, status, payload, attempts, max_attempts, run_after,
                           lease_owner, lease_until, created_at, takeovers) VALUES
           (7, 1, 'practice', NULL, 'running', '{{}}', 1, 3, 0, 'w', 99, 0, 2),
           (9, 2, 'derivation', 'task:2', 'queued', '{{}}', 0, 3, 0, NULL, NULL, 0, 0);"
    ))
    .execute(&mut conn)
    .await
    .expect("a history");
    conn.close().await.expect("closed");

    let db = Database::open(path.to_str().expect("utf-8 path")).await.expect("0005-0008 apply");
    let mut conn = db.pool().acquire().await.expect("connection");
    let ordinals = |m: std::collections::HashMap<i64, i64>| {
        let mut v: Vec<(i64, i64)> = m.into_iter().collect();
        v.sort();
        v
    };
    let first = imitate::storage::episodes::task_ordinals(&mut conn, 1).await.expect("read");
    assert_eq!(ordinals(first), [(1, 1), (2, 2), (3, 0)], "task id → place in learner 1's first practice");
    let second = imitate::storage::episodes::task_ordinals(&mut conn, 2).await.expect("read");
    assert_eq!(ordinals(second), [(2, 0)]);
    let jobs: Vec<(i64, String, Option<String>, i64)> =
        sqlx::query_as("SELECT id, status, lease_owner, takeovers FROM jobs ORDER BY id")
            .fetch_all(&mut *conn)
            .await
            .expect("jobs");
    assert_eq!(jobs, [(7, "running".into(), Some("w".into()), 2), (9, "queued".into(), None, 0)]);
    // The constraints are there now: a running job without a lease is refused.
    let refused = sqlx::query("UPDATE jobs SET lease_owner = NULL WHERE id = 7").execute(&mut *conn).await;
    assert!(refused.is_err(), "a running job must keep its lease: {refused:?}");
    // And the next first episode of a task takes the next place.
    let mut tx = db.write().await.expect("tx");
    let new = imitate::storage::episodes::NewEpisode {
        learner_id: 2,
        task_id: 3,
        mode: imitate::storage::episodes::EpisodeMode::Exploit,
        network_version: 0,
        sigma: 0.0,
        search_seed: 0,
        exploration: None,
        actions: Vec::new(),
        path: Vec::new(),
        greedy_actions: Vec::new(),
        total_cost: 0.0,
        nodes_expanded: 0,
        job_id: None,
    };
    imitate::storage::episodes::insert(&mut tx, &new).await.expect("inserted");
    imitate::storage::episodes::insert(&mut tx, &new).await.expect("inserted");
    tx.commit().await.expect("commit");
    let second = imitate::storage::episodes::task_ordinals(&mut conn, 2).await.expect("read");
    assert_eq!(ordinals(second), [(2, 0), (3, 1)], "a second episode of task 3 keeps its place");
}
