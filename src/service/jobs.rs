//! The jobs a worker runs: derivation (§4.5), retraining with verification (Fig. 4.2), and
//! practice against the built-in simulator.
//!
//! Each handler reads what it needs, does the numeric work on a blocking thread, and then
//! writes its results and the job's completion in one transaction that first checks the
//! worker still owns the job's lease; if it does not, the transaction is rolled back and the
//! job's new owner's work stands.

use std::collections::HashMap;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use serde::{Deserialize, Serialize};
use serde_json::{Value, json};

use super::episodes::{CreateEpisode, PostReward, RequestedMode};
use super::{Service, ServiceError, worker};
use crate::learning::derivation::PathPair;
use crate::learning::{
    Begun, FailedAttempt, ImprovementRun, KnownReward, LearnedPolicy, Learner, LearnerMemory, RewardSource,
    StoredTarget,
};
use crate::storage::jobs::{self, JobKind, JobRow, JobStatus};
use crate::storage::learners::LearnerRow;
use crate::storage::tasks::TaskRow;
use crate::storage::{Lock, WriteTx, episodes, learners, networks, tasks};

/// Why a job did not finish.
#[derive(Debug, thiserror::Error)]
pub enum JobError {
    /// It failed; it is retried with backoff while attempts remain.
    #[error("{0}")]
    Failed(String),
    /// Its worker lost the lease: someone else owns the job now.
    #[error("the worker lost the job's lease")]
    LostLease,
    /// The server is shutting down: the job goes back to the queue.
    #[error("interrupted by shutdown")]
    Interrupted,
}

impl From<ServiceError> for JobError {
    fn from(error: ServiceError) -> Self {
        JobError::Failed(error.to_string())
    }
}

impl From<crate::storage::StorageError> for JobError {
    fn from(error: crate::storage::StorageError) -> Self {
        JobError::Failed(error.to_string())
    }
}

impl From<sqlx::Error> for JobError {
    fn from(error: sqlx::Error) -> Self {
        JobError::Failed(error.to_string())
    }
}

impl From<tokio::task::JoinError> for JobError {
    fn from(error: tokio::task::JoinError) -> Self {
        JobError::Failed(format!("background work failed: {error}"))
    }
}

impl From<crate::learning::LearningError> for JobError {
    fn from(error: crate::learning::LearningError) -> Self {
        JobError::Failed(error.to_string())
    }
}

/// A request to start a practice job.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StartPractice {
    /// How many episodes to run.
    pub episodes: u64,
    /// The tasks to practise (stored task ids); with `catalog_ids`, both are used.
    #[serde(default)]
    pub task_ids: Vec<i64>,
    /// Catalog instances to practise; a stored task is made for each one not yet stored.
    #[serde(default)]
    pub catalog_ids: Vec<String>,
    /// The seed of the task choice; 1 if absent.
    #[serde(default)]
    pub seed: Option<u64>,
}

/// A derivation job's input: the exploratory episode that beat the expected reward. Queued
/// derivations of one task coalesce into the one with the best reward.
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
pub(crate) struct DerivationPayload {
    /// The episode to derive from.
    pub episode_id: i64,
    /// Its reward.
    pub reward: f64,
}

/// A derivation job's result.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(tag = "outcome", rename_all = "snake_case")]
enum DerivationResult {
    /// The policy earns no more than the task's best.
    NotBetter,
    /// Learning it already failed at this network version.
    KnownFailure,
    /// No distance tells it from the network's own policy (see `Begun::Indistinguishable`).
    Indistinguishable,
    /// No targets make A* choose it.
    GaveUp,
    /// The network already yields it: stored as the task's best.
    AlreadyYielded,
    /// Targets derived and handed to a retraining job.
    Derived {
        /// How many.
        targets: usize,
        /// The retraining job.
        retraining_job_id: i64,
    },
}

/// A retraining job's result.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(tag = "outcome", rename_all = "snake_case")]
enum RetrainingResult {
    /// Nothing to learn, or the network already yields the policy: no new version.
    NothingToLearn {
        /// Whether the job ran on a newer version than its derivation.
        rebased: bool,
    },
    /// Retrained and verified: a new version.
    Verified {
        /// The version written.
        network_version: i64,
        /// Derivation rounds.
        derivation_rounds: u64,
        /// SCG updates.
        epochs: u64,
        /// Targets accepted.
        new_targets: usize,
        /// Whether the job ran on a newer version than its derivation.
        rebased: bool,
    },
    /// Verification failed: remembered as a failed attempt at the base version.
    NotVerified {
        /// Derivation rounds.
        derivation_rounds: u64,
        /// SCG updates.
        epochs: u64,
        /// Whether the job ran on a newer version than its derivation.
        rebased: bool,
    },
}

/// How far a practice job got: written after every episode, read on resume.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
struct PracticeProgress {
    /// Episodes done.
    done: u64,
    /// Episodes asked for.
    total: u64,
    /// The sum of their rewards.
    total_reward: f64,
    /// The latest one.
    last_episode_id: Option<i64>,
    /// The derivation the latest reward queued, run before the next episode.
    chain_job_id: Option<i64>,
}

/// A practice job's result.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct PracticeResult {
    episodes: u64,
    mean_reward: f64,
}

/// A job's typed document as the JSON stored in its row.
fn document<T: Serialize>(value: &T) -> Result<Value, JobError> {
    serde_json::to_value(value).map_err(|e| JobError::Failed(format!("cannot write a job document: {e}")))
}

/// A job's stored JSON as its typed document.
fn parse<T: serde::de::DeserializeOwned>(what: &str, value: &Value) -> Result<T, JobError> {
    T::deserialize(value).map_err(|e| JobError::Failed(format!("malformed {what}: {e}")))
}

/// A practice job's input.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct PracticePayload {
    task_ids: Vec<i64>,
    episodes: u64,
    seed: u64,
}

/// A retraining job's input: what its derivation job handed on.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct RetrainingPayload {
    episode_id: i64,
    derivation_job_id: i64,
    base_version: i64,
    run: ImprovementRun,
    targets: Vec<StoredTarget>,
}

/// What a derivation job found.
enum Derivation {
    /// The policy earns no more than the task's best.
    NotBetter,
    /// Learning it already failed at this network version.
    KnownFailure,
    /// No distance tells it from the network's own policy.
    Indistinguishable,
    /// The network already yields it (and every learned policy).
    AlreadyYielded,
    /// Verification gave up before any retraining.
    GaveUp,
    /// Targets were derived; a retraining job resumes the improvement.
    Derived { run: ImprovementRun, targets: Vec<StoredTarget> },
}

/// What a retraining job's improvement came to.
#[derive(Debug, Clone, Copy)]
struct Retrained {
    verified: bool,
    retrained: bool,
    rounds: u64,
    updates: u64,
}

/// What a worker hands a job.
pub(crate) struct JobContext {
    pub service: Service,
    pub job: JobRow,
    pub worker: String,
    pub stopping: Arc<AtomicBool>,
    /// How long a lease lasts without renewal.
    pub lease: Duration,
}

impl JobContext {
    /// The lease in milliseconds, as storage takes it.
    fn lease_ms(&self) -> i64 {
        self.lease.as_millis() as i64
    }

    /// Marks the job succeeded inside `tx` and commits, or rolls back if the lease is lost.
    async fn succeed(&self, mut tx: WriteTx, result: &Value) -> Result<(), JobError> {
        if !jobs::succeed(&mut tx, self.job.id, &self.worker, result).await? {
            tx.rollback().await?;
            return Err(JobError::LostLease);
        }
        tx.commit().await?;
        Ok(())
    }
}

/// Runs one claimed job to its end.
pub(crate) async fn run(ctx: &JobContext) -> Result<(), JobError> {
    match ctx.job.kind {
        JobKind::Derivation => derivation(ctx).await,
        JobKind::Retraining => retraining(ctx).await,
        JobKind::Practice => practice(ctx).await,
    }
}

/// What a learning job needs: the learner, its memory, the episode's task and policy, and
/// the keys learning knows the learner's tasks by.
struct Loaded {
    learner: LearnerRow,
    memory: LearnerMemory,
    task: TaskRow,
    reward: f64,
    path: Vec<PathPair>,
    keys: TaskKeys,
}

/// The key learning knows each of a learner's tasks by: the place of the task in the order
/// the learner first practised it, zero-padded so that its byte order is that order (the
/// learner visits its learned tasks in key order when it verifies and derives). Never the
/// row id: that depends on what else the database holds, and as text "10" sorts before "6",
/// so the same practice learned differently on a database where other tasks came first.
struct TaskKeys {
    by_row: HashMap<i64, String>,
    by_key: HashMap<String, i64>,
}

impl TaskKeys {
    fn new(ordinals: HashMap<i64, i64>) -> Result<Self, JobError> {
        let mut by_row = HashMap::with_capacity(ordinals.len());
        let mut by_key = HashMap::with_capacity(ordinals.len());
        for (task_id, ordinal) in ordinals {
            // Ten digits hold every u32, so every key has the same width.
            let ordinal = u32::try_from(ordinal).map_err(|_| {
                JobError::Failed(format!("task {task_id} has a stored ordinal out of range: {ordinal}"))
            })?;
            let key = format!("{ordinal:010}");
            by_key.insert(key.clone(), task_id);
            by_row.insert(task_id, key);
        }
        Ok(Self { by_row, by_key })
    }

    /// The key of task `task_id`; every task with an episode of the learner has one.
    fn key(&self, task_id: i64) -> Result<&str, JobError> {
        self.by_row
            .get(&task_id)
            .map(String::as_str)
            .ok_or_else(|| JobError::Failed(format!("task {task_id} has no episode of this learner")))
    }

    /// The task as the learner sees it: under its key.
    fn task(&self, row: &TaskRow) -> Result<crate::task::Task, JobError> {
        let mut task = row.task.clone();
        task.id = self.key(row.id)?.to_owned();
        Ok(task)
    }

    /// The row id of the task with key `key`.
    fn row(&self, key: &str) -> Result<i64, JobError> {
        self.by_key.get(key).copied().ok_or_else(|| JobError::Failed(format!("learning names an unknown task {key}")))
    }
}

async fn load(service: &Service, learner_id: i64, episode_id: i64) -> Result<Loaded, JobError> {
    let learner = service.learner(learner_id).await?;
    let mut conn = service.db().pool().acquire().await?;
    let episode = episodes::get(&mut conn, episode_id)
        .await?
        .ok_or_else(|| JobError::Failed(format!("episode {episode_id} is gone")))?;
    let reward = episode.reward.ok_or_else(|| JobError::Failed(format!("episode {episode_id} has no reward")))?;
    let task = tasks::get(&mut conn, episode.planned.task_id)
        .await?
        .ok_or_else(|| JobError::Failed(format!("task {} is gone", episode.planned.task_id)))?;
    let version = learner.network_version;
    let network = networks::network(&mut conn, learner.id, version)
        .await?
        .ok_or_else(|| JobError::Failed(format!("network version {version} is gone")))?;
    let keys = TaskKeys::new(episodes::task_ordinals(&mut conn, learner.id).await?)?;
    let mut task_rows: HashMap<i64, TaskRow> = HashMap::new();
    let mut learned = Vec::new();
    for l in networks::learned(&mut conn, learner.id).await? {
        if let std::collections::hash_map::Entry::Vacant(e) = task_rows.entry(l.task_id) {
            if let Some(t) = tasks::get(&mut conn, l.task_id).await? {
                e.insert(t);
            }
        }
        if let Some(t) = task_rows.get(&l.task_id) {
            learned.push(LearnedPolicy { task: keys.task(t)?, reward: l.reward, actions: l.actions, path: l.path });
        }
    }
    let rewards = episodes::known_rewards(&mut conn, learner.id)
        .await?
        .into_iter()
        .map(|r| Ok(KnownReward { task_id: keys.key(r.task_id)?.to_owned(), actions: r.actions, reward: r.reward }))
        .collect::<Result<_, JobError>>()?;
    let failed_attempts = networks::failed_attempts(&mut conn, learner.id)
        .await?
        .into_iter()
        .map(|f| Ok(FailedAttempt { task_id: keys.key(f.task_id)?.to_owned(), actions: f.actions, version: f.version }))
        .collect::<Result<_, JobError>>()?;
    let memory = LearnerMemory {
        version: version as u64,
        network,
        targets: networks::targets(&mut conn, learner.id).await?,
        learned,
        rewards,
        failed_attempts,
        counters: learner.counters,
    };
    Ok(Loaded { learner, memory, task, reward, path: episode.planned.path, keys })
}

/// What rebuilding the learner needs besides its memory: agent, configuration, seed.
type LearnerParts = (crate::world::AgentSpec, crate::learning::LearningConfig, u64);

fn learner_parts(loaded: &Loaded) -> LearnerParts {
    let l = &loaded.learner;
    (l.agent.clone(), l.config.clone(), l.seed)
}

/// Rebuilds the learner; CPU work (it builds a network), so call it on a blocking thread.
fn restore((agent, config, seed): LearnerParts, memory: LearnerMemory) -> Result<Learner, JobError> {
    Ok(Learner::restore(agent, config, seed, memory, RewardSource::Known)?)
}

/// Writes the learned policies a job's learner holds: only those that earn more win, except
/// where a trade lowered a task's best, which replaces the best it lowered.
async fn write_learned(
    tx: &mut WriteTx,
    learner: &Learner,
    keys: &TaskKeys,
    learner_id: i64,
    version: i64,
) -> Result<(), JobError> {
    for l in learner.learned() {
        let task_id = keys.row(&l.task.id)?;
        let row = networks::LearnedRow {
            task_id,
            reward: l.reward,
            actions: l.actions.clone(),
            path: l.path.clone(),
            network_version: version,
        };
        let lowered_from = learner.lowered_from(&l.task.id);
        if !networks::upsert_learned(tx, learner_id, &row, lowered_from).await? && lowered_from.is_some() {
            tracing::warn!(task = task_id, "a traded best changed meanwhile; kept the stored one");
        }
    }
    Ok(())
}

async fn derivation(ctx: &JobContext) -> Result<(), JobError> {
    let DerivationPayload { episode_id, .. } = parse("derivation payload", &ctx.job.payload)?;
    let loaded = load(&ctx.service, ctx.job.learner_id, episode_id).await?;
    let (memory, parts) = (loaded.memory.clone(), learner_parts(&loaded));
    let (task, reward, path) = (loaded.keys.task(&loaded.task)?, loaded.reward, loaded.path.clone());
    let (outcome, learner) = tokio::task::spawn_blocking(move || {
        let mut learner = restore(parts, memory)?;
        // The improvement's first stage; a retraining job resumes it where it needs more.
        let outcome = match learner.begin_improvement(&task, reward, path, true)? {
            Begun::NotBetter => Derivation::NotBetter,
            Begun::KnownFailure => Derivation::KnownFailure,
            Begun::Indistinguishable => Derivation::Indistinguishable,
            Begun::Started(mut improvement) => match learner.advance(&mut improvement)? {
                Some(verified) => {
                    learner.conclude(improvement, verified);
                    if verified { Derivation::AlreadyYielded } else { Derivation::GaveUp }
                }
                None => Derivation::Derived { run: improvement.run().clone(), targets: learner.new_targets() },
            },
        };
        Ok::<_, JobError>((outcome, learner))
    })
    .await??;
    let version = loaded.learner.network_version;
    let mut tx = ctx.service.db().write_for(Lock::Learner(loaded.learner.id)).await?;
    let result = match outcome {
        Derivation::NotBetter => DerivationResult::NotBetter,
        Derivation::KnownFailure => DerivationResult::KnownFailure,
        Derivation::Indistinguishable => DerivationResult::Indistinguishable,
        Derivation::GaveUp => DerivationResult::GaveUp,
        Derivation::AlreadyYielded => {
            write_learned(&mut tx, &learner, &loaded.keys, loaded.learner.id, version).await?;
            DerivationResult::AlreadyYielded
        }
        Derivation::Derived { run, targets } => {
            let payload =
                RetrainingPayload { episode_id, derivation_job_id: ctx.job.id, base_version: version, run, targets };
            let targets = payload.targets.len();
            let retraining = jobs::enqueue(
                &mut tx,
                loaded.learner.id,
                JobKind::Retraining,
                ctx.job.subject.as_deref(),
                &document(&payload)?,
                3,
            )
            .await?;
            DerivationResult::Derived { targets, retraining_job_id: retraining.id }
        }
    };
    let result = document(&result)?;
    learners::set_counters(&mut tx, loaded.learner.id, &learner.counters()).await?;
    let event = json!({ "job_id": ctx.job.id, "episode_id": episode_id, "task_id": loaded.task.id,
                        "reward": reward, "result": result });
    networks::insert_event(&mut tx, loaded.learner.id, "derivation", &event).await?;
    ctx.succeed(tx, &result).await?;
    ctx.service.notify_job();
    tracing::info!(job = ctx.job.id, learner = loaded.learner.id, %result, "derivation done");
    Ok(())
}

async fn retraining(ctx: &JobContext) -> Result<(), JobError> {
    let mut payload: RetrainingPayload = serde_json::from_value(ctx.job.payload.clone())
        .map_err(|e| JobError::Failed(format!("malformed retraining payload: {e}")))?;
    let loaded = load(&ctx.service, ctx.job.learner_id, payload.episode_id).await?;
    let base_version = loaded.learner.network_version;
    let (memory, parts) = (loaded.memory.clone(), learner_parts(&loaded));
    let (task, reward, path) = (loaded.keys.task(&loaded.task)?, loaded.reward, loaded.path.clone());
    if payload.run.task_id == loaded.task.id.to_string() {
        // Queued by a release that keyed tasks by row id: the same task, under today's key.
        payload.run.task_id = task.id.clone();
    }
    let rebase = base_version != payload.base_version;
    let work = tokio::task::spawn_blocking(move || {
        let mut learner = restore(parts, memory)?;
        let improvement = if rebase {
            // Another improvement landed since the derivation: begin again on the new version.
            match learner.begin_improvement(&task, reward, path, false)? {
                Begun::Started(improvement) => Some(improvement),
                Begun::NotBetter | Begun::KnownFailure | Begun::Indistinguishable => None,
            }
        } else {
            learner.resume_improvement(&task, reward, path, payload.run.clone(), &payload.targets)
        };
        let outcome = match improvement {
            Some(mut improvement) => {
                let verified = learner.complete(&mut improvement)?;
                let outcome = Retrained {
                    verified,
                    retrained: improvement.retrained(),
                    rounds: improvement.run().rounds,
                    updates: improvement.run().updates,
                };
                learner.conclude(improvement, verified);
                Some(outcome)
            }
            None => None,
        };
        Ok::<_, JobError>((outcome, learner))
    });
    let (outcome, learner) = work.await??;
    let id = loaded.learner.id;
    let mut tx = ctx.service.db().write_for(Lock::Learner(id)).await?;
    let result = match outcome {
        // Nothing to learn, or the network already yields it: no new version.
        None | Some(Retrained { verified: true, retrained: false, .. }) => {
            write_learned(&mut tx, &learner, &loaded.keys, id, base_version).await?;
            RetrainingResult::NothingToLearn { rebased: rebase }
        }
        Some(o) if o.verified => {
            let version = base_version + 1;
            let new_targets = learner.new_targets();
            let stats = json!({
                "kind": "retraining", "episode_id": payload.episode_id, "task_id": loaded.task.id,
                "reward": reward, "derivation_rounds": o.rounds, "epochs": o.updates,
                "new_targets": new_targets.len(), "rebased": rebase,
            });
            networks::insert_version(
                &mut tx,
                id,
                version,
                Some(base_version),
                Some(ctx.job.id),
                learner.network(),
                &stats,
            )
            .await?;
            networks::upsert_targets(&mut tx, id, version, &new_targets).await?;
            write_learned(&mut tx, &learner, &loaded.keys, id, version).await?;
            RetrainingResult::Verified {
                network_version: version,
                derivation_rounds: o.rounds,
                epochs: o.updates,
                new_targets: new_targets.len(),
                rebased: rebase,
            }
        }
        Some(o) => {
            let actions = crate::learning::derivation::path_actions(&loaded.path);
            networks::insert_failed_attempt(&mut tx, id, loaded.task.id, &actions, base_version).await?;
            RetrainingResult::NotVerified { derivation_rounds: o.rounds, epochs: o.updates, rebased: rebase }
        }
    };
    let version = match result {
        RetrainingResult::Verified { network_version, .. } => network_version,
        _ => base_version,
    };
    let result = document(&result)?;
    if !learners::advance_version(&mut tx, id, base_version, version, &learner.counters()).await? {
        // Another job moved the learner on while this one computed (only possible if a lease
        // ran out): nothing of this job's is written; the retry rebases on the new version.
        tx.rollback().await?;
        return Err(JobError::Failed(format!("learner {id} is no longer at version {base_version}")));
    }
    let event = json!({ "job_id": ctx.job.id, "episode_id": payload.episode_id, "task_id": loaded.task.id,
                        "result": result });
    networks::insert_event(&mut tx, id, "retraining", &event).await?;
    ctx.succeed(tx, &result).await?;
    tracing::info!(job = ctx.job.id, learner = id, %result, "retraining done");
    Ok(())
}

/// splitmix64: the task of practice episode `i`, independent of where a resumed job starts.
fn mix(seed: u64, i: u64) -> u64 {
    let mut z = seed.wrapping_add(i.wrapping_add(1).wrapping_mul(0x9e37_79b9_7f4a_7c15));
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

async fn practice(ctx: &JobContext) -> Result<(), JobError> {
    let payload: PracticePayload = serde_json::from_value(ctx.job.payload.clone())
        .map_err(|e| JobError::Failed(format!("malformed practice payload: {e}")))?;
    if payload.task_ids.is_empty() {
        return Err(JobError::Failed("a practice job needs at least one task".to_owned()));
    }
    let service = &ctx.service;
    let learner = service.learner(ctx.job.learner_id).await?;
    let resumed: PracticeProgress =
        ctx.job.progress.as_ref().map(|p| parse("practice progress", p)).transpose()?.unwrap_or_default();
    let start = resumed.done;
    let mut total_reward = resumed.total_reward;
    if let Some(chain) = resumed.chain_job_id {
        // Interrupted while its last reward's derivation ran: that comes first.
        follow_chain(ctx, chain).await?;
    }
    for i in start..payload.episodes {
        if ctx.stopping.load(Ordering::Relaxed) {
            return Err(JobError::Interrupted);
        }
        let task_id = payload.task_ids[(mix(payload.seed, i) % payload.task_ids.len() as u64) as usize];
        let request = CreateEpisode { task_id, mode: RequestedMode::Auto };
        let (episode, task) = service.create_episode(learner.id, request, Some(ctx.job.id)).await?;
        let t = task.learning_task();
        let actions = episode
            .policy
            .iter()
            .map(|a| a.resolve(&t.environment))
            .collect::<Result<Vec<_>, _>>()
            .map_err(JobError::Failed)?;
        let agent = learner.agent.clone();
        let execution = tokio::task::spawn_blocking(move || t.execute(&agent, &actions))
            .await?
            .map_err(|e| JobError::Failed(format!("the simulator refused episode {}: {e}", episode.id)))?;
        let reward = execution.score.reward;
        let outcome = service.post_reward(episode.id, PostReward { reward }).await?;
        let chain = outcome.job.map(|job| job.id);
        total_reward += reward;
        let progress = document(&PracticeProgress {
            done: i + 1,
            total: payload.episodes,
            total_reward,
            last_episode_id: Some(episode.id),
            chain_job_id: chain,
        })?;
        // The progress write checks the lease (the worker renews it): a worker that lost it
        // plans no further episode. (A crash between an episode's reward and this write runs
        // that episode again on resume: practice episodes are at least once; each reward is
        // still accepted exactly once.)
        let mut tx = service.db().write().await?;
        if !jobs::set_progress(&mut tx, ctx.job.id, &ctx.worker, &progress).await? {
            tx.rollback().await?;
            return Err(JobError::LostLease);
        }
        tx.commit().await?;
        if let Some(chain) = chain {
            follow_chain(ctx, chain).await?;
            // A long chain must not hide a lost lease until after the next episode.
            let mut tx = service.db().write().await?;
            let still_ours = jobs::renew(&mut tx, ctx.job.id, &ctx.worker, ctx.lease_ms()).await?;
            tx.commit().await?;
            if !still_ours {
                return Err(JobError::LostLease);
            }
        }
    }
    let tx = service.db().write().await?;
    let mean = if payload.episodes > 0 { total_reward / payload.episodes as f64 } else { 0.0 };
    let result = document(&PracticeResult { episodes: payload.episodes, mean_reward: mean })?;
    ctx.succeed(tx, &result).await
}

/// How often a practice job looks again at a chain job another worker runs.
const CHAIN_POLL: Duration = Duration::from_millis(50);

/// Runs the derivation that a practice episode's reward queued (job `first`), and the
/// retraining it queues in turn, before the practice plans its next episode. This is what
/// makes practice reproducible: every episode is planned on the network that all earlier
/// episodes led to, whatever else the server is doing, instead of on whichever version the
/// pool had finished by then. The practice job's worker claims each job of the chain itself
/// where it is still queued, or where its lease expired (a takeover: so one worker is enough,
/// also after a crash in the middle of a chain), or waits while another worker (or a chain a
/// trainer set off for the same learner) holds it. A chain job that fails is recorded
/// as any job's failure and retried by the pool; the practice goes on without waiting.
async fn follow_chain(ctx: &JobContext, first: i64) -> Result<(), JobError> {
    let service = &ctx.service;
    let mut next = Some(first);
    while let Some(id) = next {
        if ctx.stopping.load(Ordering::Relaxed) {
            return Err(JobError::Interrupted);
        }
        let claimed = {
            let mut tx = service.db().write_for(Lock::Learner(ctx.job.learner_id)).await?;
            let claimed = jobs::claim_queued(&mut tx, id, &ctx.worker, ctx.lease_ms()).await?;
            tx.commit().await?;
            claimed
        };
        if let Some(job) = claimed {
            tracing::info!(worker = %ctx.worker, job = id, kind = job.kind.as_str(), practice = ctx.job.id,
                           "chain job started by its practice job");
            let attempts = job.attempts;
            let chained = JobContext {
                service: service.clone(),
                job,
                worker: ctx.worker.clone(),
                stopping: Arc::clone(&ctx.stopping),
                lease: ctx.lease,
            };
            let work = async {
                match chained.job.kind {
                    JobKind::Derivation => derivation(&chained).await,
                    JobKind::Retraining => retraining(&chained).await,
                    JobKind::Practice => Err(JobError::Failed("a practice job is no chain job".to_owned())),
                }
            };
            let kind = chained.job.kind;
            worker::run_leased(service, &ctx.worker, ctx.lease, (id, kind), attempts, work).await;
            continue;
        }
        let job = service.job(id).await?;
        // Retry times are in the database's clock, as the claim compares them.
        let now = service.db().clock_ms().await?;
        match job.status {
            JobStatus::Succeeded => next = job.result.as_ref().and_then(|r| r["retraining_job_id"].as_i64()),
            JobStatus::Failed => {
                tracing::warn!(job = id, practice = ctx.job.id, "a chain job failed; practice goes on");
                next = None;
            }
            JobStatus::Queued if job.attempts > 0 && job.run_after > now => {
                // It failed once and waits for its retry: the pool takes it from here.
                tracing::warn!(job = id, practice = ctx.job.id, "a chain job waits for a retry; practice goes on");
                next = None;
            }
            JobStatus::Queued | JobStatus::Running => tokio::time::sleep(CHAIN_POLL).await,
        }
    }
    Ok(())
}

impl Service {
    /// Queues a practice job: `episodes` episodes of the given tasks, run against the
    /// built-in simulator by a worker.
    pub async fn start_practice(&self, learner_id: i64, request: StartPractice) -> Result<JobRow, ServiceError> {
        let learner = self.learner(learner_id).await?;
        let max = self.limits().max_practice_episodes;
        if request.episodes == 0 || request.episodes > max {
            return Err(ServiceError::Invalid(format!("episodes must be between 1 and {max}")));
        }
        if request.task_ids.len() + request.catalog_ids.len() > 1000 {
            return Err(ServiceError::Invalid("at most 1000 tasks in one practice job".to_owned()));
        }
        let mut task_ids = Vec::new();
        for &id in &request.task_ids {
            let task = match self.task(id).await {
                Err(ServiceError::NotFound(m)) => return Err(ServiceError::Invalid(m)),
                other => other?,
            };
            super::episodes::check_fits(&learner, &task)?;
            task_ids.push(task.id);
        }
        if learner.domain_id != crate::storage::domains::HOUSEHOLD_ID {
            if !request.catalog_ids.is_empty() {
                return Err(ServiceError::Invalid(format!(
                    "catalog_ids: the catalog's tasks are the household's, and learner {learner_id} learns in domain \
                     {} ({}): name its tasks in task_ids",
                    learner.domain_id, learner.domain.name
                )));
            }
            if task_ids.is_empty() {
                return Err(ServiceError::Invalid(format!(
                    "task_ids: learner {learner_id} learns in domain {} ({}), which has no built-in tasks to \
                     practise by default: name its tasks",
                    learner.domain_id, learner.domain.name
                )));
            }
        }
        let catalog_ids: Vec<String> = if request.catalog_ids.is_empty() && request.task_ids.is_empty() {
            // The report's first phase: the simple correspondence instances.
            self.catalog().tasks().iter().filter(|t| t.id.starts_with("simple-")).map(|t| t.id.clone()).collect()
        } else {
            request.catalog_ids
        };
        let mut tx = self.db().write_for(Lock::Catalog).await?;
        for id in &catalog_ids {
            let task =
                self.catalog().get(id).ok_or_else(|| ServiceError::Invalid(format!("no catalog task {id:?}")))?;
            let existing = tasks::find_catalog(&mut tx, id).await?;
            let row = match existing {
                Some(row) => row,
                None => tasks::insert(&mut tx, task, Some(id), crate::storage::domains::HOUSEHOLD_ID).await?,
            };
            task_ids.push(row.id);
        }
        let payload = PracticePayload { task_ids, episodes: request.episodes, seed: request.seed.unwrap_or(1) };
        let payload = serde_json::to_value(&payload).map_err(|e| ServiceError::Background(e.to_string()))?;
        let job = jobs::enqueue(&mut tx, learner_id, JobKind::Practice, None, &payload, 3).await?;
        tx.commit().await?;
        self.notify_job();
        Ok(job)
    }

    /// One job.
    pub async fn job(&self, id: i64) -> Result<JobRow, ServiceError> {
        let mut conn = self.db().pool().acquire().await?;
        jobs::get(&mut conn, id).await?.ok_or_else(|| ServiceError::NotFound(format!("no job {id}")))
    }

    /// A page of jobs.
    pub async fn jobs(
        &self,
        learner_id: Option<i64>,
        status: Option<JobStatus>,
        after: i64,
        limit: i64,
    ) -> Result<Vec<JobRow>, ServiceError> {
        let mut conn = self.db().pool().acquire().await?;
        Ok(jobs::list(&mut conn, learner_id, status, after, limit).await?)
    }
}
