//! The file form of a task, as users write it and as the catalog is expanded into.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::{Demonstration, RewardSpec, Task, TaskError, TaskKind, TaskSet, demonstrator};
use std::sync::Arc;

use crate::domain::Domain;
use crate::world::{Environment, EnvironmentSpec, Features, NamedAction, Observation, ObservedObject, Relation};

/// A task as written in a file: `imitate plan --task-file FILE.json` reads one.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaskSpec {
    /// The task id.
    pub id: String,
    /// The catalog set; `custom` for a user's task.
    #[serde(default = "custom_set")]
    pub set: TaskSet,
    /// The kind of task; `custom` for a user's task.
    #[serde(default = "custom_kind")]
    pub kind: TaskKind,
    /// For evaluation instances: the case of Tables 5.1/5.2 they test.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub case: Option<u8>,
    /// The demonstration, observed or scripted.
    pub demonstration: DemonstrationSpec,
    /// The imitator's environment.
    pub environment: EnvironmentSpec,
    /// The reward function.
    pub reward: RewardSpec,
}

fn custom_set() -> TaskSet {
    TaskSet::Custom
}

fn custom_kind() -> TaskKind {
    TaskKind::Custom
}

/// A demonstration as written: the observed states themselves, or the demonstrator's
/// environment and actions, which the scripted demonstrator turns into observed states.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
pub enum DemonstrationSpec {
    /// Observed states as a client saw them.
    Observed {
        /// The demonstration's objects and what they look like.
        objects: Vec<ObservedObjectSpec>,
        /// Each observed state: present object → `NEXT`, `AWAY` or `HELD`.
        states: Vec<BTreeMap<String, Relation>>,
    },
    /// A scripted demonstrator run.
    Scripted(ScriptedDemonstration),
}

/// An object of an observed demonstration.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObservedObjectSpec {
    /// The object's name.
    pub name: String,
    /// What it looks like.
    pub features: Features,
}

/// A scripted demonstration: where the demonstrator starts and what it does.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScriptedDemonstration {
    /// The demonstrator's environment.
    pub environment: EnvironmentSpec,
    /// The demonstrator's actions (PUSH allowed).
    pub actions: Vec<NamedAction>,
}

impl TaskSpec {
    /// How big the task is as written, before anything is built: the most objects either
    /// side lists, and how many observed states the demonstration has (or will have: one
    /// per scripted action, and the start). A server checks these against its limits first.
    pub fn written_size(&self) -> (usize, usize) {
        let (demonstrated, states) = match &self.demonstration {
            DemonstrationSpec::Observed { objects, states } => (objects.len(), states.len()),
            DemonstrationSpec::Scripted(script) => (script.environment.objects.len(), script.actions.len() + 1),
        };
        (demonstrated.max(self.environment.objects.len()), states)
    }

    /// Validates the task and produces its demonstration.
    pub fn build(self) -> Result<Task, TaskError> {
        self.build_in(Domain::household())
    }

    /// Validates the task in `domain`: both environments are worlds of it, and a scripted
    /// demonstration uses the domain's demonstrator actions.
    pub fn build_in(self, domain: &Arc<Domain>) -> Result<Task, TaskError> {
        let id = self.id;
        let environment = Environment::in_domain(domain.clone(), self.environment)
            .map_err(|source| TaskError::Environment { task: id.clone(), which: "imitator", source })?;
        let states = match self.demonstration {
            DemonstrationSpec::Observed { objects, states } => {
                let links: Vec<&str> = domain.observed_links().collect();
                if !links.is_empty() {
                    return Err(TaskError::ObservedWithoutLinks {
                        task: id,
                        domain: domain.name.clone(),
                        links: links.join(", "),
                    });
                }
                observed_states(&id, &objects, &states)?
            }
            DemonstrationSpec::Scripted(script) => {
                let demo_env = Environment::in_domain(domain.clone(), script.environment)
                    .map_err(|source| TaskError::Environment { task: id.clone(), which: "demonstrator", source })?;
                demonstrator::demonstrate(&demo_env, &script.actions)
                    .map_err(|(step, action, problem)| TaskError::Script { task: id.clone(), step, action, problem })?
            }
        };
        Task::new(id, self.set, self.kind, self.case, Demonstration::new(states), environment, self.reward)
    }
}

fn observed_states(
    task: &str,
    objects: &[ObservedObjectSpec],
    states: &[BTreeMap<String, Relation>],
) -> Result<Vec<Observation>, TaskError> {
    states
        .iter()
        .enumerate()
        .map(|(state_idx, relations)| {
            relations
                .iter()
                .map(|(name, relation)| {
                    let object = objects.iter().find(|o| &o.name == name).ok_or_else(|| TaskError::UnknownObject {
                        task: task.to_owned(),
                        state: state_idx,
                        object: name.clone(),
                    })?;
                    Ok(ObservedObject { name: name.clone(), features: object.features.clone(), relation: *relation })
                })
                .collect::<Result<Vec<_>, _>>()
                .map(Observation::new)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::TaskSpec;
    use crate::task::TaskError;

    fn cup(states: &str) -> TaskSpec {
        let text = format!(
            r#"{{"id": "cup",
                "demonstration": {{"observed": {{"objects": [{{"name": "Cup", "features": {{"color": "RED"}}}}],
                                                "states": {states}}}}},
                "environment": {{"objects": [{{"name": "Cup", "features": {{"color": "RED"}}, "mobility": "carriable"}}]}},
                "reward": {{"score": {{"rule": "state-match", "per_state": 20}}}}}}"#
        );
        serde_json::from_str(&text).expect("a task file")
    }

    #[test]
    fn a_demonstration_that_repeats_a_state_is_refused_and_says_which() {
        let refused = cup(r#"[{"Cup": "AWAY"}, {"Cup": "NEXT"}, {"Cup": "NEXT"}]"#).build();
        assert_eq!(refused.err(), Some(TaskError::RepeatedState { task: "cup".to_owned(), first: 1, second: 2 }));
        // A state may come back later: only a step that changes nothing is refused.
        assert!(cup(r#"[{"Cup": "AWAY"}, {"Cup": "NEXT"}, {"Cup": "AWAY"}]"#).build().is_ok());
    }
}
