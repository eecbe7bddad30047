//! The JSON shapes of the API's resources.

use serde::Serialize;

use crate::storage::episodes::{EpisodeMode, EpisodeRow};
use crate::storage::tasks::TaskRow;
use crate::world::NamedAction;

/// A learner: its stored row is its view (id, name, agent, config, seed, network version,
/// counters, explorations, creation time).
pub use crate::storage::learners::LearnerRow as Learner;

/// A job: its stored row is its view (kind, status, payload, result, error, progress,
/// attempts, takeovers, lease, times).
pub use crate::storage::jobs::JobRow as Job;

/// A network version without its weights: its stored row is its view.
pub use crate::storage::networks::NetworkVersionRow as NetworkVersion;

/// What `/metrics` reports from storage.
#[derive(Debug, Clone, Copy)]
pub struct StoredTotals {
    /// Learners stored.
    pub learners: i64,
    /// Episodes handed out.
    pub episodes: i64,
    /// Episodes whose reward was accepted.
    pub rewarded: i64,
    /// Jobs by status.
    pub jobs: crate::service::progress::JobCounts,
}

/// A task.
#[derive(Debug, Clone, Serialize)]
pub struct Task {
    /// Its id.
    pub id: i64,
    /// The task's own name.
    pub name: String,
    /// The catalog instance it came from.
    pub catalog_id: Option<String>,
    /// Its domain's id (0: the built-in household).
    pub domain_id: i64,
    /// Its domain's name, for people.
    pub domain_name: String,
    /// Observed states in the demonstration.
    pub demonstration_length: usize,
    /// Objects in the environment.
    pub n_objects: usize,
    /// The task: demonstration, environment and reward rule.
    pub task: crate::task::Task,
    /// When it was created (ms since the epoch).
    pub created_at: i64,
}

impl From<TaskRow> for Task {
    fn from(r: TaskRow) -> Self {
        Self {
            id: r.id,
            name: r.name,
            catalog_id: r.catalog_id,
            domain_id: r.domain_id,
            domain_name: r.task.environment.world().domain().name.clone(),
            demonstration_length: r.task.demonstration.len(),
            n_objects: r.task.n_objects(),
            task: r.task,
            created_at: r.created_at,
        }
    }
}

/// A domain: its id, what its file declares at a glance, and the file itself.
#[derive(Debug, Clone, Serialize)]
pub struct Domain {
    /// Its id (0: the built-in household).
    pub id: i64,
    /// The domain's own name.
    pub name: String,
    /// What it is, for people.
    pub description: String,
    /// The actions an imitator of it may have, with their default costs.
    pub imitator: crate::world::AgentSpec,
    /// The demonstrator's actions, with their default costs.
    pub demonstrator: crate::world::AgentSpec,
    /// The relations between objects its observers see (and a learner compares).
    pub observed_links: Vec<String>,
    /// When it was stored (ms since the epoch; 0 for the household).
    pub created_at: i64,
    /// The domain file, as checked.
    pub file: crate::domain::DomainFile,
}

impl From<crate::storage::domains::DomainRow> for Domain {
    fn from(r: crate::storage::domains::DomainRow) -> Self {
        let d = &r.domain;
        Self {
            id: r.id,
            name: r.name.clone(),
            description: d.file.description.clone(),
            imitator: crate::world::AgentSpec::imitator_in(d),
            demonstrator: crate::world::AgentSpec::demonstrator_in(d),
            observed_links: d.observed_links().map(str::to_owned).collect(),
            created_at: r.created_at,
            file: d.file.clone(),
        }
    }
}

/// An episode: a policy handed out, and its reward once posted.
#[derive(Debug, Clone, Serialize)]
pub struct Episode {
    /// Its id.
    pub id: i64,
    /// The learner.
    pub learner_id: i64,
    /// The task.
    pub task_id: i64,
    /// `exploit` (greedy) or `explore` (sampled distances).
    pub mode: EpisodeMode,
    /// `awaiting_reward` or `rewarded`.
    pub status: &'static str,
    /// The network version planned with.
    pub network_version: i64,
    /// σ of exploration (0 for exploit).
    pub sigma: f64,
    /// The seed of the sampled distances: with the network version, σ and the learner's
    /// `observed_weight_spread`, it reproduces the search.
    pub search_seed: u64,
    /// The policy to execute, in order.
    pub policy: Vec<NamedAction>,
    /// The greedy policy at the time (equal to `policy` for exploit).
    pub greedy_policy: Vec<NamedAction>,
    /// The policy's cost: action costs plus distances (Eq. 4.2).
    pub total_cost: f64,
    /// Nodes A* expanded.
    pub nodes_expanded: u64,
    /// The reward, once posted.
    pub reward: Option<f64>,
    /// When it was planned (ms since the epoch).
    pub created_at: i64,
    /// When its reward was posted.
    pub rewarded_at: Option<i64>,
    /// The practice job that ran it, if any.
    pub practice_job_id: Option<i64>,
}

impl Episode {
    /// The view of a stored episode; `task` names its actions.
    pub fn new(row: &EpisodeRow, task: &crate::task::Task) -> Self {
        let env = &task.environment;
        let p = &row.planned;
        Self {
            id: row.id,
            learner_id: p.learner_id,
            task_id: p.task_id,
            mode: p.mode,
            status: if row.reward.is_some() { "rewarded" } else { "awaiting_reward" },
            network_version: p.network_version,
            sigma: p.sigma,
            search_seed: p.search_seed,
            policy: p.actions.iter().map(|a| a.named(env)).collect(),
            greedy_policy: p.greedy_actions.iter().map(|a| a.named(env)).collect(),
            total_cost: p.total_cost,
            nodes_expanded: p.nodes_expanded,
            reward: row.reward,
            created_at: row.created_at,
            rewarded_at: row.rewarded_at,
            practice_job_id: p.job_id,
        }
    }
}
