//! Executing a policy in the simulator and receiving the environment's reward: one
//! *practical experience* (an episode).

use serde::Serialize;

use super::Task;
use super::reward::Score;
use crate::world::{Action, AgentSpec, Observation, simulator};

/// What executing a policy did.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Execution {
    /// The states the imitator passed through, the start first.
    pub visited: Vec<Observation>,
    /// The environment's reward and its parts.
    pub score: Score,
}

/// Why a policy could not be executed.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ExecuteError {
    /// The agent does not have an action of the policy.
    #[error("action {step} ({action}) is not an action of the agent")]
    NotAnAction {
        /// The action's index.
        step: usize,
        /// The action.
        action: String,
    },
    /// An action cannot be taken where the policy has got to.
    #[error("action {step} ({action}) cannot be taken in the state reached so far")]
    NotApplicable {
        /// The action's index.
        step: usize,
        /// The action.
        action: String,
    },
}

impl Task {
    /// Executes `actions` from the imitator's start and scores the result.
    pub fn execute(&self, agent: &AgentSpec, actions: &[Action]) -> Result<Execution, ExecuteError> {
        let env = &self.environment;
        let mut state = env.start().clone();
        let mut visited = vec![Observation::of(env, &state)];
        let mut cost = 0.0;
        for (step, action) in actions.iter().enumerate() {
            let shown = || action.named(env).to_string();
            let action_cost = agent
                .cost(action.name(env.world().domain()))
                .ok_or_else(|| ExecuteError::NotAnAction { step, action: shown() })?;
            state = simulator::step(env, &state, action)
                .ok_or_else(|| ExecuteError::NotApplicable { step, action: shown() })?;
            cost += action_cost;
            visited.push(Observation::of(env, &state));
        }
        let score = self.scorer().score(&visited, cost);
        Ok(Execution { visited, score })
    }
}
