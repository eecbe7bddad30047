//! The `episodes` table: the policies handed out and the rewards posted for them.

use serde::Serialize;
use sqlx::{AnyConnection, Row};

use super::columns::Columns;
use super::{StorageError, from_json, now_ms, to_json};
use crate::learning::derivation::PathPair;
use crate::world::Action;

/// How an episode's policy was planned.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EpisodeMode {
    /// Greedy: A* on the network's distances.
    Exploit,
    /// A* on distances sampled around the network's.
    Explore,
}

impl EpisodeMode {
    /// The stored spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            EpisodeMode::Exploit => "exploit",
            EpisodeMode::Explore => "explore",
        }
    }

    fn parse(text: &str) -> Result<Self, StorageError> {
        serde_json::from_value(serde_json::Value::String(text.to_owned()))
            .map_err(|source| StorageError::Corrupt { what: "episode mode", source })
    }
}

/// A planned episode, before it is stored.
#[derive(Debug, Clone)]
pub struct NewEpisode {
    /// The learner.
    pub learner_id: i64,
    /// The task.
    pub task_id: i64,
    /// How it was planned.
    pub mode: EpisodeMode,
    /// The network version planned with.
    pub network_version: i64,
    /// σ of the sampled distances (0 for exploit).
    pub sigma: f64,
    /// The seed of the sampled distances.
    pub search_seed: u64,
    /// Which of the learner's explorations this is (the n its seed was derived from), for an
    /// exploratory episode: at most one episode of a learner has each n ([`insert`]).
    pub exploration: Option<i64>,
    /// The policy.
    pub actions: Vec<Action>,
    /// Its state pairs.
    pub path: Vec<PathPair>,
    /// The greedy policy at the time.
    pub greedy_actions: Vec<Action>,
    /// The policy's cost (Eq. 4.2).
    pub total_cost: f64,
    /// Nodes A* expanded.
    pub nodes_expanded: u64,
    /// The practice job that runs it, if any.
    pub job_id: Option<i64>,
}

/// One stored episode.
#[derive(Debug, Clone)]
pub struct EpisodeRow {
    /// Its id.
    pub id: i64,
    /// What was planned.
    pub planned: NewEpisode,
    /// The reward, once posted.
    pub reward: Option<f64>,
    /// When the reward was posted.
    pub rewarded_at: Option<i64>,
    /// When it was planned.
    pub created_at: i64,
}

pub(crate) fn row(row: &impl Columns) -> Result<EpisodeRow, StorageError> {
    Ok(EpisodeRow {
        id: row.int("id")?,
        planned: NewEpisode {
            learner_id: row.int("learner_id")?,
            task_id: row.int("task_id")?,
            mode: EpisodeMode::parse(row.text("mode")?)?,
            network_version: row.int("network_version")?,
            sigma: row.float("sigma")?,
            search_seed: row.int("search_seed")? as u64,
            exploration: row.opt_int("exploration")?,
            actions: from_json("episode actions", row.text("actions")?)?,
            path: from_json("episode path", row.text("path")?)?,
            greedy_actions: from_json("episode greedy actions", row.text("greedy_actions")?)?,
            total_cost: row.float("total_cost")?,
            nodes_expanded: row.int("nodes_expanded")? as u64,
            job_id: row.opt_int("job_id")?,
        },
        reward: row.opt_float("reward")?,
        rewarded_at: row.opt_int("rewarded_at")?,
        created_at: row.int("created_at")?,
    })
}

/// Stores a planned episode, with the learner's counts: one more episode handed out and,
/// for an exploratory one, its exploration counted (the count becomes one more than the
/// largest n taken). `None` (and nothing written) if the learner already has an episode of
/// that exploration n: another request took it while this one planned, and this one must
/// plan again with another n.
pub async fn insert(conn: &mut AnyConnection, e: &NewEpisode) -> Result<Option<EpisodeRow>, StorageError> {
    insert_prepared(conn, &PreparedEpisode::new(e.clone())).await
}

/// A planned episode with its JSON documents serialised, ready for [`insert_prepared`]: so
/// that a write that may wait its turn (SQLite's committer) does no more than write.
#[derive(Debug, Clone)]
pub struct PreparedEpisode {
    pub(crate) episode: NewEpisode,
    pub(crate) actions: String,
    pub(crate) path: String,
    pub(crate) greedy_actions: String,
}

impl PreparedEpisode {
    /// Serialises the episode's policy, path and greedy policy.
    pub fn new(episode: NewEpisode) -> Self {
        let (actions, path, greedy_actions) =
            (to_json(&episode.actions), to_json(&episode.path), to_json(&episode.greedy_actions));
        Self { episode, actions, path, greedy_actions }
    }
}

/// The statements of [`insert_prepared`], shared with the SQLite committer's
/// (`storage::writer`): the episode, unless its exploration n is taken.
pub(crate) const INSERT: &str =
    "INSERT INTO episodes (learner_id, task_id, mode, network_version, sigma, search_seed, actions, path,
                           greedy_actions, total_cost, nodes_expanded, job_id, created_at, exploration)
     VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $11, $12, $13, $14)
     ON CONFLICT (learner_id, exploration) DO NOTHING RETURNING id";
/// The learner's counts: one more handed out, the exploration count past `$2` (-1 for none).
pub(crate) const COUNT_HANDED_OUT: &str = "UPDATE learners SET episodes_handed_out = episodes_handed_out + 1,
         explorations = CASE WHEN $2 >= explorations THEN $2 + 1 ELSE explorations END
     WHERE id = $1";
/// The task's count of the learner's episodes. Ids are handed out before commit, so on
/// PostgreSQL two inserts may reach this row in either order: keep the larger.
pub(crate) const COUNT_OF_TASK: &str = "UPDATE task_episodes SET episodes = episodes + 1,
         last_episode_id = CASE WHEN $3 > last_episode_id THEN $3 ELSE last_episode_id END
     WHERE learner_id = $1 AND task_id = $2";
/// When [`COUNT_OF_TASK`] found no row: the learner's first episode of this task, which takes
/// the next ordinal, the key learning knows it by (see `task_ordinals`). Counting is safe on
/// PostgreSQL too: the learner's row, updated before, stays locked until the transaction
/// ends, so a concurrent first episode of another task waits and then counts this row.
pub(crate) const FIRST_OF_TASK: &str =
    "INSERT INTO task_episodes (learner_id, task_id, episodes, last_episode_id, ordinal)
     VALUES ($1, $2, 1, $3, (SELECT COUNT(*) FROM task_episodes WHERE learner_id = $1))";

/// [`insert`] of a prepared episode.
pub async fn insert_prepared(
    conn: &mut AnyConnection,
    prepared: &PreparedEpisode,
) -> Result<Option<EpisodeRow>, StorageError> {
    let e = &prepared.episode;
    let created_at = now_ms();
    let r = sqlx::query(INSERT)
        .bind(e.learner_id)
        .bind(e.task_id)
        .bind(e.mode.as_str())
        .bind(e.network_version)
        .bind(e.sigma)
        .bind(e.search_seed as i64)
        .bind(&prepared.actions)
        .bind(&prepared.path)
        .bind(&prepared.greedy_actions)
        .bind(e.total_cost)
        .bind(e.nodes_expanded as i64)
        .bind(e.job_id)
        .bind(created_at)
        .bind(e.exploration)
        .fetch_optional(&mut *conn)
        .await?;
    let Some(r) = r else { return Ok(None) };
    // Built from what was written rather than read back: its JSON need not be parsed again.
    let episode = EpisodeRow { id: r.try_get("id")?, planned: e.clone(), reward: None, rewarded_at: None, created_at };
    sqlx::query(COUNT_HANDED_OUT)
        .bind(e.learner_id)
        // No exploration: -1, below every count.
        .bind(e.exploration.unwrap_or(-1))
        .execute(&mut *conn)
        .await?;
    let counted =
        sqlx::query(COUNT_OF_TASK).bind(e.learner_id).bind(e.task_id).bind(episode.id).execute(&mut *conn).await?;
    if counted.rows_affected() == 0 {
        sqlx::query(FIRST_OF_TASK).bind(e.learner_id).bind(e.task_id).bind(episode.id).execute(&mut *conn).await?;
    }
    Ok(Some(episode))
}

/// [`get`]'s statement.
pub(crate) const GET: &str = "SELECT * FROM episodes WHERE id = $1";

/// One episode.
pub async fn get(conn: &mut AnyConnection, id: i64) -> Result<Option<EpisodeRow>, StorageError> {
    let r = sqlx::query(GET).bind(id).fetch_optional(conn).await?;
    r.as_ref().map(row).transpose()
}

/// A page of a learner's episodes, by id.
pub async fn list(
    conn: &mut AnyConnection,
    learner_id: i64,
    after: i64,
    limit: i64,
) -> Result<Vec<EpisodeRow>, StorageError> {
    let rows = sqlx::query("SELECT * FROM episodes WHERE learner_id = $1 AND id > $2 ORDER BY id LIMIT $3")
        .bind(learner_id)
        .bind(after)
        .bind(limit)
        .fetch_all(conn)
        .await?;
    rows.iter().map(row).collect()
}

/// The episodes a (practice) job planned that have no reward, oldest first, at most `limit`:
/// those its worker did not live to reward.
pub async fn unrewarded_of_job(
    conn: &mut AnyConnection,
    job_id: i64,
    limit: i64,
) -> Result<Vec<EpisodeRow>, StorageError> {
    let rows = sqlx::query("SELECT * FROM episodes WHERE job_id = $1 AND reward IS NULL ORDER BY id LIMIT $2")
        .bind(job_id)
        .bind(limit)
        .fetch_all(conn)
        .await?;
    rows.iter().map(row).collect()
}

/// [`set_reward`]'s statements: the episode's reward, if it has none yet ...
pub(crate) const SET_REWARD: &str =
    "UPDATE episodes SET reward = $2, rewarded_at = $3 WHERE id = $1 AND reward IS NULL";
/// ... and then its policy's best reward.
pub(crate) const KEEP_POLICY_REWARD: &str = "INSERT INTO policy_rewards (learner_id, task_id, actions, reward)
     SELECT learner_id, task_id, actions, reward FROM episodes WHERE id = $1
     ON CONFLICT (learner_id, task_id, actions) DO UPDATE SET
         reward = CASE WHEN excluded.reward > policy_rewards.reward THEN excluded.reward ELSE policy_rewards.reward END";
/// [`count_reward`]'s statement.
pub(crate) const COUNT_REWARD: &str = "UPDATE learners SET episodes_rewarded = episodes_rewarded + 1 WHERE id = $1";

/// Records the reward of an episode that has none yet; false if it already had one. The
/// policy's best reward moves with it; the learner's count of rewards is [`count_reward`]'s,
/// in the same transaction (apart, so that a caller can write the learner's row last: on
/// PostgreSQL it stays locked until the transaction ends).
pub async fn set_reward(conn: &mut AnyConnection, id: i64, reward: f64) -> Result<bool, StorageError> {
    let done = sqlx::query(SET_REWARD).bind(id).bind(reward).bind(now_ms()).execute(&mut *conn).await?;
    if done.rows_affected() == 0 {
        return Ok(false);
    }
    sqlx::query(KEEP_POLICY_REWARD).bind(id).execute(&mut *conn).await?;
    Ok(true)
}

/// Counts one more rewarded episode of the learner (with [`set_reward`]).
pub async fn count_reward(conn: &mut AnyConnection, learner_id: i64) -> Result<(), StorageError> {
    sqlx::query(COUNT_REWARD).bind(learner_id).execute(&mut *conn).await?;
    Ok(())
}

/// The best known reward of one policy on one task, if it was ever rewarded.
pub async fn known_reward(
    conn: &mut AnyConnection,
    learner_id: i64,
    task_id: i64,
    actions: &[Action],
) -> Result<Option<f64>, StorageError> {
    let reward: Option<f64> =
        sqlx::query_scalar("SELECT reward FROM policy_rewards WHERE learner_id = $1 AND task_id = $2 AND actions = $3")
            .bind(learner_id)
            .bind(task_id)
            .bind(to_json(&actions))
            .fetch_optional(conn)
            .await?;
    Ok(reward)
}

/// [`reward_context`]'s statement.
pub(crate) const REWARD_CONTEXT: &str =
    "SELECT (SELECT reward FROM policy_rewards WHERE learner_id = $1 AND task_id = $2 AND actions = $3) AS expected,
            (SELECT reward FROM learned_policies WHERE learner_id = $1 AND task_id = $2) AS best,
            (SELECT network_version FROM learners WHERE id = $1) AS version";

/// What a reward post compares its reward with, in one query: the greedy policy's known
/// reward (R̄ₖ), the task's learned best, and the learner's current network version.
pub async fn reward_context(
    conn: &mut AnyConnection,
    learner_id: i64,
    task_id: i64,
    greedy_actions: &[Action],
) -> Result<(Option<f64>, Option<f64>, Option<i64>), StorageError> {
    let r = sqlx::query(REWARD_CONTEXT)
        .bind(learner_id)
        .bind(task_id)
        .bind(to_json(&greedy_actions))
        .fetch_one(conn)
        .await?;
    Ok((r.try_get("expected")?, r.try_get("best")?, r.try_get("version")?))
}

/// The best reward posted for one policy of a task.
#[derive(Debug, Clone, PartialEq)]
pub struct PolicyReward {
    /// The task (its row id: the service gives learning its learner's key for it).
    pub task_id: i64,
    /// The policy's actions.
    pub actions: Vec<Action>,
    /// Its best reward.
    pub reward: f64,
}

/// Every rewarded policy of a learner (the best reward of each), for verification: as many
/// as it has distinct rewarded policies, however many episodes they had.
pub async fn known_rewards(conn: &mut AnyConnection, learner_id: i64) -> Result<Vec<PolicyReward>, StorageError> {
    let rows = sqlx::query("SELECT task_id, actions, reward FROM policy_rewards WHERE learner_id = $1")
        .bind(learner_id)
        .fetch_all(conn)
        .await?;
    // By task and actions as bytes (SQLite's key order), whatever the database's collation:
    // verification must see the same list on both backends.
    let mut keyed = rows
        .iter()
        .map(|r| {
            let actions: String = r.try_get("actions")?;
            Ok((r.try_get::<i64, _>("task_id")?, actions, r.try_get::<f64, _>("reward")?))
        })
        .collect::<Result<Vec<_>, StorageError>>()?;
    keyed.sort_unstable_by(|a, b| (a.0, a.1.as_bytes()).cmp(&(b.0, b.1.as_bytes())));
    keyed
        .into_iter()
        .map(|(task_id, actions, reward)| {
            Ok(PolicyReward { task_id, actions: from_json("episode actions", &actions)?, reward })
        })
        .collect()
}

/// The place of each task in the order the learner first practised them, by task row id:
/// 0 for its first task. Learning keys tasks by it (not by row ids, which depend on what
/// else the database holds), so the same practice learns the same on any database.
pub async fn task_ordinals(
    conn: &mut AnyConnection,
    learner_id: i64,
) -> Result<std::collections::HashMap<i64, i64>, StorageError> {
    let rows = sqlx::query("SELECT task_id, ordinal FROM task_episodes WHERE learner_id = $1")
        .bind(learner_id)
        .fetch_all(conn)
        .await?;
    rows.iter().map(|r| Ok((r.try_get("task_id")?, r.try_get("ordinal")?))).collect()
}

/// One rewarded episode in a learner's reward history.
#[derive(Debug, Clone, Serialize)]
pub struct RewardPoint {
    /// The episode.
    pub episode_id: i64,
    /// Its task.
    pub task_id: i64,
    /// How it was planned.
    pub mode: EpisodeMode,
    /// The network version planned with.
    pub network_version: i64,
    /// σ of exploration (0 for exploit).
    pub sigma: f64,
    /// Its reward.
    pub reward: f64,
    /// When the reward was posted (ms since the epoch).
    pub at: i64,
}

/// The latest `limit` rewarded episodes of a learner, oldest first.
pub async fn reward_history(
    conn: &mut AnyConnection,
    learner_id: i64,
    limit: i64,
) -> Result<Vec<RewardPoint>, StorageError> {
    let rows = sqlx::query(
        "SELECT id, task_id, mode, network_version, sigma, reward, rewarded_at FROM (
             SELECT * FROM episodes WHERE learner_id = $1 AND reward IS NOT NULL ORDER BY id DESC LIMIT $2
         ) latest ORDER BY id",
    )
    .bind(learner_id)
    .bind(limit)
    .fetch_all(conn)
    .await?;
    rows.iter()
        .map(|r| {
            Ok(RewardPoint {
                episode_id: r.try_get("id")?,
                task_id: r.try_get("task_id")?,
                mode: EpisodeMode::parse(r.try_get("mode")?)?,
                network_version: r.try_get("network_version")?,
                sigma: r.try_get("sigma")?,
                reward: r.try_get("reward")?,
                at: r.try_get("rewarded_at")?,
            })
        })
        .collect()
}

/// Per task: R̄ₖ, the known reward of its current greedy policy (the greedy policy recorded
/// with its latest episode), and how many of the learner's episodes it had.
#[derive(Debug, Clone, Serialize)]
pub struct TaskProgress {
    /// The task.
    pub task_id: i64,
    /// Episodes of it handed out.
    pub episodes: i64,
    /// R̄ₖ, if that greedy policy has been rewarded (in any episode).
    pub expected_reward: Option<f64>,
    /// The network version of that greedy policy.
    pub expected_reward_version: Option<i64>,
}

/// [`TaskProgress`] of every task a learner has had episodes of: one row per task.
pub async fn task_progress(conn: &mut AnyConnection, learner_id: i64) -> Result<Vec<TaskProgress>, StorageError> {
    let rows = sqlx::query(
        "SELECT t.task_id, t.episodes AS n, last.network_version AS version, p.reward AS expected
         FROM task_episodes t
         JOIN episodes last ON last.id = t.last_episode_id
         LEFT JOIN policy_rewards p ON p.learner_id = t.learner_id AND p.task_id = t.task_id
             AND p.actions = last.greedy_actions
         WHERE t.learner_id = $1
         ORDER BY t.task_id",
    )
    .bind(learner_id)
    .fetch_all(conn)
    .await?;
    rows.iter()
        .map(|r| {
            Ok(TaskProgress {
                task_id: r.try_get("task_id")?,
                episodes: r.try_get("n")?,
                expected_reward: r.try_get("expected")?,
                expected_reward_version: r.try_get("version")?,
            })
        })
        .collect()
}

/// How many episodes and rewards the whole service holds: (episodes, rewarded), from the
/// learners' counts.
pub async fn totals(conn: &mut AnyConnection) -> Result<(i64, i64), StorageError> {
    let r = sqlx::query(
        "SELECT CAST(COALESCE(SUM(episodes_handed_out), 0) AS BIGINT) AS n,
                CAST(COALESCE(SUM(episodes_rewarded), 0) AS BIGINT) AS rewarded FROM learners",
    )
    .fetch_one(conn)
    .await?;
    Ok((r.try_get("n")?, r.try_get("rewarded")?))
}
