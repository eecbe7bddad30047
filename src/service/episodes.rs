//! Episodes: planning a policy for a task (greedy or exploratory) and accepting the reward a
//! trainer posts for it, which may set off a derivation job.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::jobs::DerivationPayload;
use super::{Service, ServiceError, views};
use crate::learning::comparison::{Comparison, Verdict};
use crate::learning::derivation::policy_path;
use crate::planner::household::ObservedDistance;
use crate::planner::{Imitation, ImitationError, Plan, Stop};
use crate::storage::Writer;
use crate::storage::episodes::{self, EpisodeMode, NewEpisode, PreparedEpisode};
use crate::storage::jobs::{JobKind, JobRow};
use crate::storage::learners::LearnerRow;
use crate::storage::tasks::TaskRow;
use crate::storage::{Lock, networks, tasks};

/// How to plan an episode.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RequestedMode {
    /// The greedy policy of the current network.
    Exploit,
    /// A policy planned on distances sampled around the network's.
    Explore,
    /// Exploit while the greedy policy's reward is unknown, explore after: what a trainer
    /// who just wants the learner to improve asks for.
    #[default]
    Auto,
}

/// A request to plan an episode.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CreateEpisode {
    /// The task.
    pub task_id: i64,
    /// How to plan; `auto` if absent.
    #[serde(default)]
    pub mode: RequestedMode,
}

/// A reward for an episode.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PostReward {
    /// The reward the environment gave the executed policy.
    pub reward: f64,
}

/// What posting a reward did.
#[derive(Debug, Clone, Serialize)]
pub struct RewardOutcome {
    /// The episode, with its reward.
    pub episode: views::Episode,
    /// Whether this post repeated one already accepted.
    pub duplicate: bool,
    /// The expected reward R̄ₖ it was compared with (the greedy policy's known reward).
    pub expected_reward: Option<f64>,
    /// The derivation job it queued, if the episode did better.
    pub job: Option<JobRow>,
}

/// How many times an exploratory episode is planned again when the exploration n it planned
/// with was taken meanwhile, before the request is refused.
const EXPLORATION_CONFLICTS: u32 = 16;

/// How far past the stored exploration count a request that lost its n `conflicts` times
/// reserves: at random in 0 .. 4 × conflicts.
fn skip_after_conflict(conflicts: u32) -> i64 {
    use std::hash::{BuildHasher, Hasher};
    // Each RandomState has keys of its own: a random number without a generator to seed.
    let mut hasher = std::collections::hash_map::RandomState::new().build_hasher();
    hasher.write_u32(conflicts);
    (hasher.finish() % (4 * u64::from(conflicts.max(1)))) as i64
}

/// The seed of the `n`-th exploratory search of a learner.
/// Kept below 2^53 so that JSON readers with IEEE doubles (browsers) read it exactly.
fn search_seed(learner_seed: u64, n: i64) -> u64 {
    let z = learner_seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ (n as u64).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z.wrapping_add(1) & ((1 << 53) - 1)
}

/// Sets its flag when dropped: held by the future of a request that searches
/// ([`Service::create_episode`], and [`Service::create_task`]'s capability check), which
/// hyper drops when the client disconnects (and the server's time limit when it expires), so
/// the searches it started on blocking threads, which nothing else can interrupt, see the
/// flag and give up instead of running on for a response nobody reads.
pub(crate) struct CancelOnDrop(Arc<AtomicBool>);

impl CancelOnDrop {
    /// A guard and the stop that fires once it is dropped.
    pub(crate) fn stop() -> (Self, Stop) {
        let cancelled = Arc::new(AtomicBool::new(false));
        (Self(Arc::clone(&cancelled)), Stop::when_set(cancelled))
    }
}

impl Drop for CancelOnDrop {
    fn drop(&mut self) {
        // Also set after a normal return, when every search is over: harmless.
        self.0.store(true, Ordering::Relaxed);
    }
}

/// Refuses a task the learner cannot learn: one of another domain than the learner's (its
/// actions, states and network input are the domain's), or one whose objects carry none of
/// the attributes the learner's network compares (nothing would tell its parts apart).
pub(crate) fn check_fits(learner: &LearnerRow, task: &TaskRow) -> Result<(), ServiceError> {
    if learner.domain_id != task.domain_id {
        return Err(ServiceError::Invalid(format!(
            "task {} is of domain {} ({}), and learner {} learns in domain {} ({}): create the task in its \
             learner's domain, or a learner in the task's",
            task.id,
            task.domain_id,
            task.task.environment.world().domain().name,
            learner.id,
            learner.domain_id,
            learner.domain.name
        )));
    }
    let compared: Vec<&str> = learner.config.vocabulary.attributes().iter().map(|a| a.name.as_str()).collect();
    let carried: std::collections::BTreeSet<&str> =
        task.task.environment.objects().iter().flat_map(|o| o.features.iter().map(|(a, _)| a)).collect();
    if !carried.is_empty() && !carried.iter().any(|a| compared.contains(a)) {
        return Err(ServiceError::Invalid(format!(
            "task {}'s objects carry {}, and learner {} compares {} only: create a learner whose \
             config.vocabulary names the attributes its tasks' objects carry",
            task.id,
            carried.into_iter().collect::<Vec<_>>().join(", "),
            learner.id,
            compared.join(", ")
        )));
    }
    Ok(())
}

impl Service {
    /// Runs an episode's search on a blocking thread, counted for `/metrics` while it runs
    /// and by how it gave up, if it did.
    async fn plan_blocking(
        &self,
        search: impl FnOnce() -> Result<Plan, ImitationError> + Send + 'static,
    ) -> Result<Plan, ServiceError> {
        let service = self.clone();
        let plan = tokio::task::spawn_blocking(move || {
            let _running = service.searches().start();
            let result = search();
            // Counted before `_running` drops, so whoever sees no search running also sees
            // how the last one ended.
            if let Err(error) = &result {
                service.searches().record(error);
                tracing::info!(%error, "an episode's search gave up or failed");
            }
            result
        })
        .await??;
        Ok(plan)
    }

    /// The best reward of a task for a learner (unknown for a task too large to search
    /// exhaustively), checking once that it can finish the task. The check gives up when
    /// `stop` fires, as the episode's searches do, and is counted with them; only a finished
    /// one is kept.
    async fn checked_best(
        &self,
        learner: &LearnerRow,
        task: &TaskRow,
        stop: &Stop,
    ) -> Result<Option<f64>, ServiceError> {
        if let Some(best) = self.cached_best_reward(learner.id, task.id) {
            return Ok(best);
        }
        let (agent, t, stop, service) = (learner.agent.clone(), task.learning_task(), stop.clone(), self.clone());
        let best = tokio::task::spawn_blocking(move || {
            let checked = Imitation::new_until(&t, &agent, &stop).map(|i| i.best_reward());
            if let Err(error) = &checked {
                service.searches().record(error);
            }
            checked
        })
        .await??;
        self.cache_best_reward(learner.id, task.id, best);
        Ok(best)
    }

    /// Plans an episode of `task` for the learner and stores it, awaiting its reward.
    pub async fn create_episode(
        &self,
        learner_id: i64,
        request: CreateEpisode,
        practice_job: Option<i64>,
    ) -> Result<(views::Episode, TaskRow), ServiceError> {
        // Every search below gives up once this future is dropped; a request's also at its
        // time limit, counted from here (a practice job's outcome must not depend on how
        // busy the machine is, so it has none: its node budget bounds it, as before).
        let (_cancel_on_drop, stop) = CancelOnDrop::stop();
        let stop = match practice_job {
            None => stop.with_deadline(Instant::now() + self.limits().planning_time_limit),
            Some(_) => stop,
        };
        let learner = self.learner(learner_id).await?;
        let task = match self.task(request.task_id).await {
            Err(ServiceError::NotFound(m)) => return Err(ServiceError::Invalid(m)),
            other => other?,
        };
        check_fits(&learner, &task)?;
        let best = self.checked_best(&learner, &task, &stop).await?;
        let version = learner.network_version;
        let network = self.network(learner.id, version).await?;
        let (agent, planner, t) = (learner.agent.clone(), learner.config.planner(), task.learning_task());
        let greedy_key = (learner.id, task.id, version);
        let greedy: Arc<Policy> = match self.cached_greedy(greedy_key) {
            Some(policy) => policy,
            None => {
                let network = network.clone();
                let (agent, t, stop) = (agent.clone(), t.clone(), stop.clone());
                let plan = self
                    .plan_blocking(move || Imitation::checked(&t, &agent, best).plan_until(&*network, &planner, &stop))
                    .await?;
                let policy = Arc::new(Policy::of(plan));
                self.cache_greedy(greedy_key, Arc::clone(&policy));
                policy
            }
        };
        let mode = match request.mode {
            RequestedMode::Exploit => EpisodeMode::Exploit,
            RequestedMode::Explore => EpisodeMode::Explore,
            RequestedMode::Auto => {
                let mut conn = self.db().pool().acquire().await?;
                match episodes::known_reward(&mut conn, learner.id, task.id, &greedy.actions).await? {
                    Some(_) => EpisodeMode::Explore,
                    None => EpisodeMode::Exploit,
                }
            }
        };
        // An exploratory episode's n (its seed's) is the count read, or the next this process
        // hands out; it is stored with the episode only if no other episode took it
        // meanwhile (another process on PostgreSQL): then it is planned again with a later
        // n. One write per request: the count moves in the episode's own transaction.
        let mut stored_count = learner.explorations;
        let mut conflicts = 0;
        let row = loop {
            let (policy, sigma, seed, exploration) = match mode {
                EpisodeMode::Exploit => ((*greedy).clone(), 0.0, 0, None),
                EpisodeMode::Explore => {
                    let n = self.explorations().reserve(learner.id, stored_count);
                    let exploration = learner.config.exploration(n as u64);
                    let sigma = exploration.sigma;
                    let seed = search_seed(learner.seed, n);
                    let (agent, planner, t, network, stop) =
                        (agent.clone(), planner, t.clone(), network.clone(), stop.clone());
                    let plan = self
                        .plan_blocking(move || {
                            let mut rng = ChaCha8Rng::seed_from_u64(seed);
                            let mut mean = ObservedDistance::new(&t, &*network);
                            exploration.search(
                                &Imitation::checked(&t, &agent, best),
                                &mut mean,
                                &mut rng,
                                &planner,
                                &stop,
                            )
                        })
                        .await?;
                    (Policy::of(plan), sigma, seed, Some(n))
                }
            };
            let new = Arc::new(PreparedEpisode::new(NewEpisode {
                learner_id: learner.id,
                task_id: task.id,
                mode,
                network_version: version,
                sigma,
                search_seed: seed,
                exploration,
                path: policy.path,
                actions: policy.actions,
                greedy_actions: greedy.actions.clone(),
                total_cost: policy.total_cost,
                nodes_expanded: policy.expanded,
                job_id: practice_job,
            }));
            let stored = self
                .db()
                .transact(move |mut writer| {
                    let new = Arc::clone(&new);
                    Box::pin(async move { writer.insert_episode(&new).await })
                })
                .await?;
            match stored {
                Some(row) => break row,
                None if conflicts < EXPLORATION_CONFLICTS => {
                    conflicts += 1;
                    tracing::info!(learner = learner.id, ?exploration, "exploration taken meanwhile; planning again");
                    // Every process reserves from the stored count: skipped ahead by a random
                    // amount that grows with the conflicts, so that the processes planning for
                    // one learner at once stop meeting at the same n (a gap in the n taken is
                    // harmless: each still has a seed of its own).
                    stored_count = self.learner(learner.id).await?.explorations + skip_after_conflict(conflicts);
                }
                None => {
                    return Err(ServiceError::Conflict(format!(
                        "learner {}'s explorations were taken by other requests {conflicts} times in a row while \
                         this one planned; try again",
                        learner.id
                    )));
                }
            }
        };
        Ok((views::Episode::new(&row, &task.task), task))
    }

    /// One episode.
    pub async fn episode(&self, id: i64) -> Result<views::Episode, ServiceError> {
        let mut conn = self.db().pool().acquire().await?;
        let row =
            episodes::get(&mut conn, id).await?.ok_or_else(|| ServiceError::NotFound(format!("no episode {id}")))?;
        let task = tasks::get(&mut conn, row.planned.task_id)
            .await?
            .ok_or_else(|| ServiceError::NotFound(format!("episode {id}'s task is gone")))?;
        Ok(views::Episode::new(&row, &task.task))
    }

    /// A page of a learner's episodes.
    pub async fn episodes(&self, learner_id: i64, after: i64, limit: i64) -> Result<Vec<views::Episode>, ServiceError> {
        self.learner(learner_id).await?;
        let mut conn = self.db().pool().acquire().await?;
        let rows = episodes::list(&mut conn, learner_id, after, limit).await?;
        let mut out = Vec::with_capacity(rows.len());
        let mut task_cache: std::collections::HashMap<i64, TaskRow> = std::collections::HashMap::new();
        for row in rows {
            let id = row.planned.task_id;
            if let std::collections::hash_map::Entry::Vacant(e) = task_cache.entry(id) {
                if let Some(t) = tasks::get(&mut conn, id).await? {
                    e.insert(t);
                }
            }
            if let Some(t) = task_cache.get(&id) {
                out.push(views::Episode::new(&row, &t.task));
            }
        }
        Ok(out)
    }

    /// Finishes the episodes practice job `job_id` planned and did not reward: a worker
    /// killed between planning an episode and posting its reward leaves one behind. The
    /// built-in simulator executes each one's policy, as the job would have, and its reward
    /// is posted; a resumed job then plans its next episode as before. Returns how many were
    /// finished. Posting is idempotent, so a worker that does this while a stale one does the
    /// same does no harm.
    pub(crate) async fn finish_unrewarded_practice_episodes(&self, job_id: i64) -> Result<usize, ServiceError> {
        let orphans = {
            let mut conn = self.db().pool().acquire().await?;
            episodes::unrewarded_of_job(&mut conn, job_id, 100).await?
        };
        let mut finished = 0;
        for episode in orphans {
            let learner = self.learner(episode.planned.learner_id).await?;
            let task = self.task(episode.planned.task_id).await?.learning_task();
            let (agent, actions, id) = (learner.agent, episode.planned.actions, episode.id);
            let execution = tokio::task::spawn_blocking(move || task.execute(&agent, &actions))
                .await?
                .map_err(|e| ServiceError::Invalid(format!("the simulator refused episode {id}: {e}")))?;
            self.post_reward(id, PostReward { reward: execution.score.reward }).await?;
            tracing::info!(
                job = job_id,
                episode = id,
                reward = execution.score.reward,
                "finished an episode left without its reward"
            );
            finished += 1;
        }
        Ok(finished)
    }

    /// Accepts the reward of an episode, once: the same reward again is answered as before,
    /// a different one is a conflict. The reward is committed before this returns: on SQLite
    /// in the group commit of the rewards and episodes posted meanwhile, one transaction with
    /// one savepoint per request (`storage::group`). An exploratory episode that beat the
    /// expected reward (and the task's best) queues a derivation job; a greedy one that beat
    /// the task's best becomes its best policy. On PostgreSQL a post that a deadlock or a
    /// serialization failure aborted (nothing of it written) is posted again, a bounded
    /// number of times (`storage::retry_conflicts`).
    pub async fn post_reward(&self, episode_id: i64, request: PostReward) -> Result<RewardOutcome, ServiceError> {
        let reward = request.reward;
        if !reward.is_finite() || reward.abs() > 1e12 {
            return Err(ServiceError::Invalid(format!(
                "a reward must be a finite number of at most 1e12, not {reward}"
            )));
        }
        // Another post of this episode's reward may commit between this one's read and its
        // write (PostgreSQL: reads take no lock; never on SQLite, whose writes are one at a
        // time). Posted again, this one reads that reward and is answered as a post after it:
        // a duplicate, or a conflict. The reward it lost to is committed, so the second read
        // sees it; a third try is a defence only.
        for _ in 0..3 {
            let service = self.clone();
            let posted = self
                .db()
                .transact(move |mut writer| {
                    let service = service.clone();
                    Box::pin(async move { service.record_reward(&mut writer, episode_id, reward).await })
                })
                .await?;
            if let Some(outcome) = posted {
                if outcome.job.is_some() {
                    self.notify_job();
                }
                return Ok(outcome);
            }
        }
        Err(ServiceError::Conflict(format!(
            "episode {episode_id}'s reward was being posted by other requests; try again"
        )))
    }

    /// The writes of [`Service::post_reward`], on the connection of its transaction: `None`
    /// (nothing written) if another post of the episode's reward committed between this
    /// one's read and its write.
    async fn record_reward(
        &self,
        tx: &mut Writer<'_>,
        episode_id: i64,
        reward: f64,
    ) -> Result<Option<RewardOutcome>, ServiceError> {
        let row =
            tx.episode(episode_id).await?.ok_or_else(|| ServiceError::NotFound(format!("no episode {episode_id}")))?;
        let task = self
            .shared_task_on(tx, row.planned.task_id)
            .await?
            .ok_or_else(|| ServiceError::NotFound(format!("episode {episode_id}'s task is gone")))?;
        if let Some(accepted) = row.reward {
            // Equal up to the last bit a JSON round trip may change.
            if (accepted - reward).abs() <= 1e-9 * accepted.abs().max(1.0) {
                return Ok(Some(RewardOutcome {
                    episode: views::Episode::new(&row, &task.task),
                    duplicate: true,
                    expected_reward: None,
                    job: None,
                }));
            }
            return Err(ServiceError::Conflict(format!(
                "episode {episode_id} already has reward {accepted}; a reward is accepted once"
            )));
        }
        if !tx.set_reward(episode_id, reward).await? {
            return Ok(None);
        }
        let p = &row.planned;
        let (mut expected, mut best, current_version) =
            tx.reward_context(p.learner_id, p.task_id, &p.greedy_actions).await?;
        let mut job = None;
        let comparison = |expected: Option<f64>, best: Option<f64>| Comparison {
            exploratory: p.mode == EpisodeMode::Explore,
            reward,
            expected,
            best,
            current_version: current_version == Some(p.network_version),
        };
        // A reward that queues a derivation merges it into those queued: under the learner's
        // lock (PostgreSQL; SQLite's writes are one at a time), or two such rewards posted to
        // two processes at once would each find none queued and queue one. Taken only by a
        // reward that queues one (most exploratory rewards do not beat R̄ₖ), so that the
        // others never wait for it; and after this transaction's reads and its writes of the
        // episode and the policy's reward, rows no holder of the lock writes, but before the
        // learner's row (a job's final write takes the lock, then that row). What decided was
        // read without the lock: read again under it.
        if comparison(expected, best).verdict() == Verdict::Improvement {
            tx.lock(Lock::Learner(p.learner_id)).await?;
            (expected, best, _) = tx.reward_context(p.learner_id, p.task_id, &p.greedy_actions).await?;
        }
        match comparison(expected, best).verdict() {
            // Only a greedy policy of the current version: the network is known to yield it.
            Verdict::NewBest => {
                let learned = networks::LearnedRow {
                    task_id: p.task_id,
                    reward,
                    actions: p.actions.clone(),
                    path: p.path.clone(),
                    network_version: p.network_version,
                };
                tx.upsert_learned(p.learner_id, &learned).await?;
            }
            Verdict::Improvement => {
                // Derivations of one task that wait in the queue coalesce: only the best
                // episode is worth deriving from, and the queue stays as long as the tasks.
                let payload = DerivationPayload { episode_id, reward };
                let payload = serde_json::to_value(payload).map_err(|e| ServiceError::Background(e.to_string()))?;
                let subject = format!("task:{}", p.task_id);
                job = match tx.find_queued(p.learner_id, JobKind::Derivation, &subject).await? {
                    Some(queued)
                        if DerivationPayload::deserialize(&queued.payload).is_ok_and(|q| q.reward >= reward) =>
                    {
                        Some(queued)
                    }
                    Some(queued) => tx.replace_queued_payload(queued.id, &payload).await?,
                    None => None,
                };
                if job.is_none() {
                    let queued = tx.enqueue(p.learner_id, JobKind::Derivation, Some(&subject), &payload, 3);
                    job = Some(queued.await?);
                }
            }
            Verdict::Nothing => {}
        }
        tx.count_reward(p.learner_id).await?;
        let mut row = row;
        row.reward = Some(reward);
        row.rewarded_at = Some(crate::storage::now_ms());
        Ok(Some(RewardOutcome {
            episode: views::Episode::new(&row, &task.task),
            duplicate: false,
            expected_reward: expected,
            job,
        }))
    }
}

/// What an episode keeps of a plan: its policy, not the search tree behind it.
#[derive(Debug, Clone)]
pub(crate) struct Policy {
    actions: Vec<crate::world::Action>,
    path: Vec<crate::learning::derivation::PathPair>,
    total_cost: f64,
    expanded: u64,
}

impl Policy {
    fn of(plan: Plan) -> Self {
        Self {
            path: policy_path(&plan.search),
            actions: plan.actions,
            total_cost: plan.total_cost,
            expanded: plan.search.expanded as u64,
        }
    }
}
