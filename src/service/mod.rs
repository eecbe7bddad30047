//! The learning service's operations, between the HTTP API and storage: learners, tasks,
//! episodes and rewards, and the jobs a reward sets off.
//!
//! * [`Service`]: what the API calls; every operation is a few storage transactions around
//!   numeric work from [`crate::learning`], which runs on blocking threads, never on the
//!   async runtime's.
//! * [`domains`]: the domains a client stores and names in tasks and learners.
//! * [`episodes`]: planning an episode and accepting its reward.
//! * [`jobs`]: the derivation, retraining and practice jobs.
//! * [`worker`]: the pool of workers that claim jobs and keep their leases.
//! * [`ranges`]: the range of every numeric setting a client gives.
//! * [`views`]: the JSON shapes the API returns.

mod cache;
pub mod domains;
pub mod episodes;
pub mod jobs;
pub mod progress;
pub mod ranges;
pub mod views;
pub mod worker;

use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

use serde::Deserialize;

use cache::BoundedCache;

use crate::domain::Domain;
use crate::learning::{LearningConfig, LearningError};
use crate::network::DistanceNetwork;
use crate::planner::{Imitation, ImitationError, PlanError, Stop, StopReason};
use crate::storage::{Database, StorageError, Writer, learners, networks, tasks};
use crate::task::catalog::Catalog;
use crate::task::{Task, TaskSpec};
use crate::world::{AgentSpec, AgentSpecFile};

/// Why an operation failed, in terms the API maps to a status code.
#[derive(Debug, thiserror::Error)]
pub enum ServiceError {
    /// No such resource.
    #[error("{0}")]
    NotFound(String),
    /// The request is well-formed but its content is refused.
    #[error("{0}")]
    Invalid(String),
    /// The request contradicts what is stored (a second, different reward).
    #[error("{0}")]
    Conflict(String),
    /// The learner cannot imitate the task.
    #[error("{0}")]
    Planning(String),
    /// The search gave up: its node budget ran out, or its time limit passed, or it was
    /// cancelled. Not the request's fault, and not a failure of the server either: the
    /// task is too hard for the learner's current network within these limits.
    #[error("{0}")]
    SearchGaveUp(String),
    /// Storage failed.
    #[error(transparent)]
    Storage(#[from] StorageError),
    /// Learning failed in a way that is a defect, not the client's doing.
    #[error("learning failed: {0}")]
    Learning(LearningError),
    /// A blocking task panicked or was cancelled.
    #[error("background work failed: {0}")]
    Background(String),
}

impl From<LearningError> for ServiceError {
    fn from(error: LearningError) -> Self {
        match error {
            LearningError::Imitation(e) => ServiceError::from(e),
            LearningError::Config(e) => ServiceError::Invalid(e.to_string()),
            other => ServiceError::Learning(other),
        }
    }
}

impl crate::storage::Conflict for ServiceError {
    fn is_conflict(&self) -> bool {
        matches!(self, ServiceError::Storage(e) if e.is_conflict())
    }
}

impl From<sqlx::Error> for ServiceError {
    fn from(error: sqlx::Error) -> Self {
        ServiceError::Storage(StorageError::from(error))
    }
}

impl From<ImitationError> for ServiceError {
    fn from(error: ImitationError) -> Self {
        match &error {
            ImitationError::Plan {
                source: PlanError::NodeBudgetExceeded { .. } | PlanError::GaveUp { .. }, ..
            }
            | ImitationError::CheckGaveUp { .. } => ServiceError::SearchGaveUp(error.to_string()),
            _ => ServiceError::Planning(error.to_string()),
        }
    }
}

impl From<tokio::task::JoinError> for ServiceError {
    fn from(error: tokio::task::JoinError) -> Self {
        ServiceError::Background(error.to_string())
    }
}

/// Limits on what a client may ask for, so that no request can take the server down.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// The most observed states of a demonstration.
    pub max_demonstration: usize,
    /// The most objects of a task.
    pub max_objects: usize,
    /// The largest node budget a learner may set for its searches.
    pub max_node_budget: usize,
    /// The most hidden units of a learner's network.
    pub max_hidden_units: usize,
    /// The most SCG epochs of one retraining (u).
    pub max_updates: u64,
    /// The most derivation rounds (d).
    pub max_derivations: usize,
    /// The most episodes of one practice job.
    pub max_practice_episodes: u64,
    /// The widest network input (object slots × feature vocabulary) a learner may have.
    pub max_input_width: usize,
    /// The most weights a learner's network may have: each version is stored whole.
    pub max_network_weights: u64,
    /// The longest an episode request may plan, from the moment it reaches the service
    /// (the capability check and both searches, greedy and exploratory, together); then
    /// the search gives up. Below the server's request time limit
    /// ([`crate::server::REQUEST_TIMEOUT`]), so that the client hears why rather than a 408,
    /// and no search outlives its request. Practice jobs are not bound by it: their
    /// outcome must not depend on how busy the machine is.
    pub planning_time_limit: Duration,
}

impl Default for Limits {
    fn default() -> Self {
        Self {
            max_demonstration: 64,
            max_objects: 8,
            max_node_budget: 200_000,
            max_hidden_units: 1_000,
            max_updates: 5_000,
            max_derivations: 100,
            max_practice_episodes: 10_000,
            max_input_width: 4_096,
            max_network_weights: 1_000_000,
            planning_time_limit: PLANNING_TIME_LIMIT,
        }
    }
}

/// The default [`Limits::planning_time_limit`]: half the request time limit, leaving the
/// other half for reading the request, storage and a server under load; the report's tasks
/// plan in well under a second.
pub const PLANNING_TIME_LIMIT: Duration = Duration::from_secs(30);

/// What episode searches have done in this process, for `/metrics`.
#[derive(Debug, Default)]
pub(crate) struct SearchCounters {
    running: AtomicU64,
    /// Gave up by reason: cancelled, time limit, node budget.
    gave_up: [AtomicU64; 3],
}

/// A snapshot of [`SearchCounters`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SearchStats {
    /// Episode searches running now.
    pub running: u64,
    /// Searches stopped because their request went away (the client disconnected).
    pub cancelled: u64,
    /// Searches stopped by [`Limits::planning_time_limit`].
    pub time_limit: u64,
    /// Searches that expanded their whole node budget.
    pub node_budget: u64,
}

/// Counts an episode search as running while it lives.
pub(crate) struct RunningSearch<'a>(&'a SearchCounters);

impl SearchCounters {
    pub(crate) fn start(&self) -> RunningSearch<'_> {
        self.running.fetch_add(1, Ordering::Relaxed);
        RunningSearch(self)
    }

    /// Counts how a search that gave up ended.
    pub(crate) fn record(&self, error: &ImitationError) {
        let slot = match error {
            ImitationError::Plan { source: PlanError::GaveUp { reason: StopReason::Cancelled, .. }, .. }
            | ImitationError::CheckGaveUp { reason: StopReason::Cancelled, .. } => 0,
            ImitationError::Plan { source: PlanError::GaveUp { reason: StopReason::TimeLimit, .. }, .. }
            | ImitationError::CheckGaveUp { reason: StopReason::TimeLimit, .. } => 1,
            ImitationError::Plan { source: PlanError::NodeBudgetExceeded { .. }, .. } => 2,
            ImitationError::Plan { .. } | ImitationError::Incapable { .. } | ImitationError::UnknownAction { .. } => {
                return;
            }
        };
        self.gave_up[slot].fetch_add(1, Ordering::Relaxed);
    }

    fn stats(&self) -> SearchStats {
        let gave_up = |i: usize| self.gave_up[i].load(Ordering::Relaxed);
        SearchStats {
            running: self.running.load(Ordering::Relaxed),
            cancelled: gave_up(0),
            time_limit: gave_up(1),
            node_budget: gave_up(2),
        }
    }
}

impl Drop for RunningSearch<'_> {
    fn drop(&mut self) {
        self.0.running.fetch_sub(1, Ordering::Relaxed);
    }
}

/// A request to create a learner.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CreateLearner {
    /// A name for people.
    #[serde(default)]
    pub name: Option<String>,
    /// Its domain: a stored domain's id; the household (domain 0) if absent.
    #[serde(default)]
    pub domain: Option<serde_json::Value>,
    /// Its actions (of its domain) and their costs; the domain's imitator at the domain's
    /// costs if absent (the household's: MOVE 6, GRAB 5, DROP 5).
    #[serde(default)]
    pub agent: Option<AgentSpecFile>,
    /// Its hyper-parameters and feature vocabulary; omitted fields take the defaults.
    #[serde(default)]
    pub config: Option<LearningConfig>,
    /// The seed of the initial weights and of every exploratory search; 1 if absent.
    #[serde(default)]
    pub seed: Option<u64>,
}

/// A request to create a task: a catalog instance, or the client's own.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CreateTask {
    /// The id of a built-in catalog instance.
    #[serde(default)]
    pub catalog_id: Option<String>,
    /// A task of the client's: demonstration, environment, and the simulator's reward rule.
    #[serde(default)]
    pub task: Option<TaskSpec>,
    /// The domain of the client's task: a stored domain's id, or a domain file (stored
    /// if new); the household (domain 0) if absent.
    #[serde(default)]
    pub domain: Option<serde_json::Value>,
}

/// The service: storage plus the caches that spare repeated work.
#[derive(Clone)]
pub struct Service {
    inner: Arc<Inner>,
}

/// Learners whose latest network a process keeps (each is one network, up to a few MB).
const NETWORK_CACHE: usize = 256;
/// (learner, task) pairs whose exhaustive best reward a process keeps.
const BEST_REWARD_CACHE: usize = 65_536;
/// Stored tasks a process keeps parsed.
const TASK_CACHE: usize = 4096;
/// Greedy policies, each of a (learner, task, network version), a process keeps.
const GREEDY_CACHE: usize = 1024;

struct Inner {
    db: Database,
    catalog: &'static Catalog,
    limits: Limits,
    /// The latest network of each learner that was asked for: (version, network).
    networks: BoundedCache<i64, (i64, Arc<DistanceNetwork>)>,
    /// The best reward of (learner, task): the capability check is an exhaustive search.
    best_rewards: BoundedCache<(i64, i64), Option<f64>>,
    /// Stored tasks, which never change once stored.
    tasks: BoundedCache<i64, Arc<tasks::TaskRow>>,
    /// The greedy policy of (learner, task, network version): A* on one network's distances
    /// is deterministic, and every episode of a task plans it (an exploratory one to
    /// store it beside its own, and to choose its mode), so it is searched once per version.
    /// The policy only, not the search tree behind it (up to the node budget's nodes).
    greedy_plans: BoundedCache<(i64, i64, i64), Arc<episodes::Policy>>,
    /// Wakes idle workers when a job is queued.
    job_queued: tokio::sync::Notify,
    /// Episode searches running and given up.
    searches: SearchCounters,
    /// The next exploration n this process hands out per learner.
    explorations: Explorations,
}

/// The exploration counts a process hands out, so that its concurrent exploratory episodes
/// of one learner plan with different n (each is stored only if its n is still free:
/// `storage::episodes::insert`). Bounded: a learner forgotten starts again from its stored
/// count.
#[derive(Debug, Default)]
pub(crate) struct Explorations(std::sync::Mutex<std::collections::HashMap<i64, i64>>);

/// Learners whose next exploration n a process keeps.
const EXPLORATIONS: usize = 65_536;

impl Explorations {
    /// The n for the next exploratory episode of `learner`, whose stored count is `stored`:
    /// the larger of that and the n after the last one this process handed out.
    pub(crate) fn reserve(&self, learner: i64, stored: i64) -> i64 {
        let mut next = self.0.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        if next.len() >= EXPLORATIONS && !next.contains_key(&learner) {
            next.clear();
        }
        let slot = next.entry(learner).or_insert(stored);
        let n = (*slot).max(stored);
        *slot = n + 1;
        n
    }
}

impl Service {
    /// A service over an open database.
    pub fn new(db: Database, limits: Limits) -> Self {
        Self {
            inner: Arc::new(Inner {
                db,
                catalog: Catalog::builtin(),
                limits,
                networks: BoundedCache::new(NETWORK_CACHE),
                best_rewards: BoundedCache::new(BEST_REWARD_CACHE),
                tasks: BoundedCache::new(TASK_CACHE),
                greedy_plans: BoundedCache::new(GREEDY_CACHE),
                job_queued: tokio::sync::Notify::new(),
                searches: SearchCounters::default(),
                explorations: Explorations::default(),
            }),
        }
    }

    /// The database.
    pub fn db(&self) -> &Database {
        &self.inner.db
    }

    /// The built-in catalog.
    pub fn catalog(&self) -> &'static Catalog {
        self.inner.catalog
    }

    /// The limits.
    pub fn limits(&self) -> &Limits {
        &self.inner.limits
    }

    /// Episode searches of this process: running now, and how many gave up, by reason.
    pub fn search_stats(&self) -> SearchStats {
        self.inner.searches.stats()
    }

    pub(crate) fn searches(&self) -> &SearchCounters {
        &self.inner.searches
    }

    pub(crate) fn explorations(&self) -> &Explorations {
        &self.inner.explorations
    }

    /// Tells idle workers that a job is waiting.
    pub(crate) fn notify_job(&self) {
        self.inner.job_queued.notify_waiters();
    }

    /// Waits until a job is queued (or a spurious wake-up).
    pub(crate) async fn job_queued(&self) {
        self.inner.job_queued.notified().await;
    }

    /// Creates a learner with an untrained network (version 0).
    pub async fn create_learner(&self, request: CreateLearner) -> Result<views::Learner, ServiceError> {
        let named = self.named_domain(request.domain).await?;
        let domain = named.domain().clone();
        let mut config = request.config.unwrap_or_default();
        if config.links.is_empty() {
            // What the domain shows between objects is what the network must compare.
            config.links = domain.observed_links().map(str::to_owned).collect();
        }
        self.check_config(&config, &domain)?;
        let agent = match request.agent {
            None => AgentSpec::imitator_in(&domain),
            Some(file) => {
                AgentSpec::in_domain(&domain, file.actions).map_err(|e| ServiceError::Invalid(format!("agent: {e}")))?
            }
        };
        ranges::check_agent(&agent).map_err(|e| ServiceError::Invalid(e.to_string()))?;
        let seed = request.seed.unwrap_or(1);
        let name = request.name.unwrap_or_else(|| "learner".to_owned());
        if name.chars().count() > 200 {
            return Err(ServiceError::Invalid("a learner's name has at most 200 characters".to_owned()));
        }
        let encoder = config.encoder().map_err(|e| ServiceError::Invalid(e.to_string()))?;
        let hidden = config.hidden_units;
        let network = tokio::task::spawn_blocking(move || DistanceNetwork::untrained(encoder, hidden, seed))
            .await?
            .map_err(|e| ServiceError::Invalid(e.to_string()))?;
        let mut tx = self.db().write().await?;
        let (domain, _) = named.store(self, &mut tx).await?;
        let row = learners::insert(&mut tx, &domain, &name, &agent, &config, seed).await?;
        let stats = serde_json::json!({ "kind": "initial", "hidden_units": hidden, "seed": seed });
        networks::insert_version(&mut tx, row.id, 0, None, None, &network, &stats).await?;
        tx.commit().await?;
        tracing::info!(learner = row.id, domain = row.domain_id, "learner created");
        Ok(row)
    }

    fn check_config(&self, config: &LearningConfig, domain: &Domain) -> Result<(), ServiceError> {
        config.validate().map_err(|e| ServiceError::Invalid(format!("invalid learning configuration: {e}")))?;
        let shown: Vec<&str> = domain.observed_links().collect();
        if let Some(link) = config.links.iter().find(|l| !shown.contains(&l.as_str())) {
            return Err(ServiceError::Invalid(format!(
                "config.links: {link} is not a relation that domain {} shows between objects (it shows {})",
                domain.name,
                if shown.is_empty() { "none".to_owned() } else { shown.join(", ") }
            )));
        }
        let limits = self.limits();
        ranges::check_learning_config(config, limits).map_err(|e| ServiceError::Invalid(e.to_string()))?;
        let check = |name: &str, value: u64, max: u64| {
            if value > max {
                Err(ServiceError::Invalid(format!("config.{name} is {value}; this server allows at most {max}")))
            } else {
                Ok(())
            }
        };
        // The vocabulary sets the network's input width: bound it, or one request could ask
        // for a network that does not fit in memory.
        let width = config.encoder().map_err(|e| ServiceError::Invalid(e.to_string()))?.width();
        check("vocabulary (network input width)", width as u64, limits.max_input_width as u64)?;
        let weights = (width as u64 + 2) * config.hidden_units as u64;
        check("network weights (input width × hidden_units)", weights, limits.max_network_weights)?;
        Ok(())
    }

    /// One learner, as the API shows it: p (rewarded episodes) and the training steps
    /// (episodes handed out) are the counts storage keeps as episodes and rewards are written.
    pub async fn learner(&self, id: i64) -> Result<learners::LearnerRow, ServiceError> {
        let mut conn = self.db().pool().acquire().await?;
        learners::get(&mut conn, id).await?.ok_or_else(|| ServiceError::NotFound(format!("no learner {id}")))
    }

    /// A page of learners.
    pub async fn learners(&self, after: i64, limit: i64) -> Result<Vec<views::Learner>, ServiceError> {
        let mut conn = self.db().pool().acquire().await?;
        Ok(learners::list(&mut conn, after, limit).await?)
    }

    /// Creates a task from the catalog or from the client's spec.
    pub async fn create_task(&self, request: CreateTask) -> Result<views::Task, ServiceError> {
        let named = self.named_domain(request.domain).await?;
        let (task, catalog_id) = match (request.catalog_id, request.task) {
            (Some(id), None) if !named.is_household() => {
                return Err(ServiceError::Invalid(format!(
                    "catalog task {id:?} is the household's, not of domain {}: leave out `domain`",
                    named.domain().name
                )));
            }
            (Some(id), None) => {
                let task = self
                    .catalog()
                    .get(&id)
                    .ok_or_else(|| ServiceError::NotFound(format!("no catalog task {id:?}")))?
                    .clone();
                (task, Some(id))
            }
            (None, Some(spec)) => {
                let domain = named.domain().clone();
                let service = self.clone();
                let (_cancel_on_drop, stop) = episodes::CancelOnDrop::stop();
                let stop = stop.with_deadline(Instant::now() + self.limits().planning_time_limit);
                // A scripted demonstration runs the domain's actions and rules: off the runtime.
                (tokio::task::spawn_blocking(move || service.build_task(spec, &domain, &stop)).await??, None)
            }
            _ => return Err(ServiceError::Invalid("give exactly one of `catalog_id` and `task`".to_owned())),
        };
        let mut tx = self.db().write().await?;
        let (domain, _) = named.store(self, &mut tx).await?;
        let row = tasks::insert(&mut tx, &task, catalog_id.as_deref(), domain.id).await?;
        tx.commit().await?;
        Ok(views::Task::from(row))
    }

    fn build_task(&self, spec: TaskSpec, domain: &Arc<Domain>, stop: &Stop) -> Result<Task, ServiceError> {
        let limits = self.limits();
        if spec.id.chars().count() > 200 {
            return Err(ServiceError::Invalid("a task's id has at most 200 characters".to_owned()));
        }
        // Checked as written, before the demonstrator runs its script: a body of 1 MiB can
        // describe thousands of objects and actions.
        let (objects, states) = spec.written_size();
        if states > limits.max_demonstration {
            return Err(ServiceError::Invalid(format!(
                "the demonstration has {states} observed states; this server allows at most {}",
                limits.max_demonstration
            )));
        }
        if objects > limits.max_objects {
            return Err(ServiceError::Invalid(format!(
                "the task has {objects} objects; this server allows at most {}",
                limits.max_objects
            )));
        }
        let task =
            spec.build_in(domain).map_err(|e| match &e {
                // Kinds the household does not know: most likely a task of another domain.
                crate::task::TaskError::Environment {
                    source: crate::world::EnvironmentError::UnknownKind(_), ..
                } if domain.is_household() => ServiceError::Invalid(format!(
                    "{e}; a task of another domain? name it: \"domain\": its id (POST /v1/domains stores one)"
                )),
                _ => ServiceError::Invalid(e.to_string()),
            })?;
        ranges::check_task_reward(&task).map_err(|e| ServiceError::Invalid(e.to_string()))?;
        // Said when the task is posted, not when a learner first plans it: if the domain's
        // imitator with every action it has cannot reach what the demonstration shows, no
        // learner's agent can (an agent has a subset of those actions).
        // The check stops when the client leaves or at the planning time limit (a stored task
        // would meet the same search at its first episode, under the same limit).
        let imitator = AgentSpec::imitator_in(domain);
        match Imitation::new_until(&task, &imitator, stop) {
            Err(e @ ImitationError::Incapable { .. }) => Err(ServiceError::Invalid(e.to_string())),
            Err(e @ ImitationError::CheckGaveUp { .. }) => Err(e.into()),
            _ => Ok(task),
        }
    }

    /// One task.
    pub async fn task(&self, id: i64) -> Result<tasks::TaskRow, ServiceError> {
        if let Some(task) = self.inner.tasks.get(&id) {
            return Ok((*task).clone());
        }
        let mut conn = self.db().pool().acquire().await?;
        self.task_on(&mut conn, id).await?.ok_or_else(|| ServiceError::NotFound(format!("no task {id}")))
    }

    /// A stored task, from the cache or read on `conn` (inside a transaction that holds a
    /// connection already: taking a second one from the pool could wait for ever when every
    /// connection is held by a transaction waiting for the writer).
    pub(crate) async fn task_on(
        &self,
        conn: &mut sqlx::AnyConnection,
        id: i64,
    ) -> Result<Option<tasks::TaskRow>, ServiceError> {
        let mut writer = Writer::Sqlx { conn, backend: self.db().backend() };
        Ok(self.shared_task_on(&mut writer, id).await?.map(|task| (*task).clone()))
    }

    /// [`Service::task_on`] without copying the task out of the cache, on a write's
    /// connection.
    pub(crate) async fn shared_task_on(
        &self,
        writer: &mut Writer<'_>,
        id: i64,
    ) -> Result<Option<Arc<tasks::TaskRow>>, ServiceError> {
        if let Some(task) = self.inner.tasks.get(&id) {
            return Ok(Some(task));
        }
        let Some(task) = writer.task(id).await? else { return Ok(None) };
        let task = Arc::new(task);
        self.inner.tasks.insert(id, Arc::clone(&task));
        Ok(Some(task))
    }

    /// A page of tasks.
    pub async fn tasks(&self, after: i64, limit: i64) -> Result<Vec<views::Task>, ServiceError> {
        let mut conn = self.db().pool().acquire().await?;
        Ok(tasks::list(&mut conn, after, limit).await?.into_iter().map(views::Task::from).collect())
    }

    /// A learner's network versions, oldest first.
    pub async fn network_versions(&self, learner_id: i64) -> Result<Vec<views::NetworkVersion>, ServiceError> {
        self.learner(learner_id).await?;
        let mut conn = self.db().pool().acquire().await?;
        Ok(networks::list_versions(&mut conn, learner_id).await?)
    }

    /// One network version of a learner, without its weights.
    pub async fn network_version(&self, learner_id: i64, version: i64) -> Result<views::NetworkVersion, ServiceError> {
        self.learner(learner_id).await?;
        let mut conn = self.db().pool().acquire().await?;
        networks::get_version(&mut conn, learner_id, version)
            .await?
            .ok_or_else(|| ServiceError::NotFound(format!("learner {learner_id} has no network version {version}")))
    }

    /// A network version's file (`imitate net` reads it), as stored.
    pub async fn network_file(&self, learner_id: i64, version: i64) -> Result<String, ServiceError> {
        self.learner(learner_id).await?;
        let mut conn = self.db().pool().acquire().await?;
        networks::weights_json(&mut conn, learner_id, version)
            .await?
            .ok_or_else(|| ServiceError::NotFound(format!("learner {learner_id} has no network version {version}")))
    }

    /// What the service holds, for `/metrics`: from counts kept as rows are written, so a
    /// scrape costs the same however long the history.
    pub async fn stored_totals(&self) -> Result<views::StoredTotals, ServiceError> {
        let mut conn = self.db().pool().acquire().await?;
        let learners = learners::count(&mut conn).await?;
        let (episodes, rewarded) = crate::storage::episodes::totals(&mut conn).await?;
        let jobs = progress::JobCounts::from_counts(&crate::storage::jobs::counts(&mut conn, None).await?);
        Ok(views::StoredTotals { learners, episodes, rewarded, jobs })
    }

    /// The network of a learner's version, from the cache when it is the latest asked for.
    pub(crate) async fn network(&self, learner_id: i64, version: i64) -> Result<Arc<DistanceNetwork>, ServiceError> {
        if let Some((v, network)) = self.inner.networks.get(&learner_id) {
            if v == version {
                return Ok(network);
            }
        }
        let mut conn = self.db().pool().acquire().await?;
        let network = match networks::network(&mut conn, learner_id, version).await {
            Err(StorageError::OtherEncoding { found, expected }) => {
                return Err(ServiceError::Conflict(format!(
                    "learner {learner_id}'s network (version {version}) was trained on state-pair encoding version \
                     {found}; this release reads version {expected} only (version 1 tied objects across the two \
                     sides by name): create a new learner"
                )));
            }
            other => other?,
        }
        .ok_or_else(|| ServiceError::NotFound(format!("learner {learner_id} has no network version {version}")))?;
        let network = Arc::new(network);
        self.inner.networks.insert_unless(learner_id, (version, Arc::clone(&network)), |(v, _)| *v > version);
        Ok(network)
    }

    pub(crate) fn cached_best_reward(&self, learner_id: i64, task_id: i64) -> Option<Option<f64>> {
        self.inner.best_rewards.get(&(learner_id, task_id))
    }

    pub(crate) fn cache_best_reward(&self, learner_id: i64, task_id: i64, best: Option<f64>) {
        self.inner.best_rewards.insert((learner_id, task_id), best);
    }

    /// The greedy plan of a learner's task under a network version, if this process has
    /// searched it.
    pub(crate) fn cached_greedy(&self, key: (i64, i64, i64)) -> Option<Arc<episodes::Policy>> {
        self.inner.greedy_plans.get(&key)
    }

    pub(crate) fn cache_greedy(&self, key: (i64, i64, i64), plan: Arc<episodes::Policy>) {
        self.inner.greedy_plans.insert(key, plan);
    }
}
