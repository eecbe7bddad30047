//! A learner's progress, as dashboards poll it.

use serde::Serialize;

use super::{Service, ServiceError};
use crate::learning::Counters;
use crate::storage::episodes::{self, RewardPoint, TaskProgress};
use crate::storage::jobs::{self, JobStatus};
use crate::storage::networks::{self, NetworkVersionRow, ProgressEvent};

/// How many rewarded episodes the reward history shows at most.
pub const HISTORY_LIMIT: i64 = 2_000;

/// Everything a dashboard shows of one learner.
#[derive(Debug, Clone, Serialize)]
pub struct Progress {
    /// The learner.
    pub learner_id: i64,
    /// The current network version.
    pub network_version: i64,
    /// σ of the next exploratory episode.
    pub sigma: f64,
    /// Exploratory episodes so far (σ decays with them).
    pub explorations: i64,
    /// Episodes handed out.
    pub episodes: i64,
    /// p: practical experiences, the episodes whose reward was posted.
    pub practical_experiences: i64,
    /// Table 4.1's counters: improvements, verified, failed, d (max derivations), u (max
    /// updates) and all SCG epochs.
    pub counters: Counters,
    /// Distance targets accepted so far.
    pub targets: i64,
    /// The latest rewarded episodes, oldest first (at most [`HISTORY_LIMIT`]).
    pub reward_history: Vec<RewardPoint>,
    /// Per task: R̄ₖ, its version, and the best (learned) reward.
    pub tasks: Vec<TaskView>,
    /// The line of network versions.
    pub versions: Vec<NetworkVersionRow>,
    /// The latest derivation and retraining events (at most 200).
    pub events: Vec<ProgressEvent>,
    /// The learner's jobs by status.
    pub jobs: JobCounts,
}

/// One task's progress.
#[derive(Debug, Clone, Serialize)]
pub struct TaskView {
    /// Episodes, R̄ₖ and its version.
    #[serde(flatten)]
    pub progress: TaskProgress,
    /// The task's name.
    pub name: String,
    /// The best reward learned (the policy verification insists on).
    pub best_reward: Option<f64>,
    /// The most the task allows this learner to earn (the exhaustive search's): what the
    /// dashboard divides rewards by. Null for a task too large to search, and, after a
    /// restart, until the server plans an episode of the task again.
    pub best_possible: Option<f64>,
}

/// Jobs by status.
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct JobCounts {
    /// Waiting.
    pub queued: i64,
    /// Running now.
    pub running: i64,
    /// Done.
    pub succeeded: i64,
    /// Given up.
    pub failed: i64,
}

impl JobCounts {
    /// From (status, count) pairs.
    pub fn from_counts(counts: &[(JobStatus, i64)]) -> Self {
        let mut c = Self::default();
        for &(status, n) in counts {
            match status {
                JobStatus::Queued => c.queued = n,
                JobStatus::Running => c.running = n,
                JobStatus::Succeeded => c.succeeded = n,
                JobStatus::Failed => c.failed = n,
            }
        }
        c
    }
}

impl Service {
    /// A learner's progress.
    pub async fn progress(&self, learner_id: i64) -> Result<Progress, ServiceError> {
        let learner = self.learner(learner_id).await?;
        let mut conn = self.db().pool().acquire().await?;
        let (n_episodes, rewarded) = (learner.counters.steps as i64, learner.counters.practical_experiences as i64);
        let learned = networks::learned(&mut conn, learner_id).await?;
        let mut tasks = Vec::new();
        for p in episodes::task_progress(&mut conn, learner_id).await? {
            let name = crate::storage::tasks::get(&mut conn, p.task_id).await?.map(|t| t.name).unwrap_or_default();
            let best_reward = learned.iter().find(|l| l.task_id == p.task_id).map(|l| l.reward);
            // Known once this process planned an episode of the task; a poll never searches
            // (after a restart the dashboard falls back to the best learned until then).
            let best_possible = self.cached_best_reward(learner.id, p.task_id).flatten();
            tasks.push(TaskView { progress: p, name, best_reward, best_possible });
        }
        let sigma = learner.config.exploration(learner.explorations as u64).sigma;
        let counters = learner.counters;
        Ok(Progress {
            learner_id,
            network_version: learner.network_version,
            sigma,
            explorations: learner.explorations,
            episodes: n_episodes,
            practical_experiences: rewarded,
            counters,
            targets: networks::count_targets(&mut conn, learner_id).await?,
            reward_history: episodes::reward_history(&mut conn, learner_id, HISTORY_LIMIT).await?,
            tasks,
            versions: networks::list_versions(&mut conn, learner_id).await?,
            events: networks::events(&mut conn, learner_id, 200).await?,
            jobs: JobCounts::from_counts(&jobs::counts(&mut conn, Some(learner_id)).await?),
        })
    }
}
