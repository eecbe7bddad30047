//! The file form of a task, as users write it and as the catalog is expanded into.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::{Demonstration, RewardSpec, Task, TaskError, TaskKind, TaskSet, demonstrator};
use std::sync::Arc;

use crate::domain::Domain;
use crate::world::{Environment, EnvironmentSpec, Features, Link, NamedAction, Observation, ObservedObject, Relation};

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
        /// Each observed state: present object → `NEXT`, `AWAY` or `HELD`; in a domain whose
        /// observers see relations between objects, with the links that hold.
        states: Vec<ObservedStateSpec>,
    },
    /// A scripted demonstrator run.
    Scripted(ScriptedDemonstration),
}

/// One observed state as written: each present object's relation to the agent, and, in a
/// domain that shows relations between objects, the links that hold (`{"relations": {"Mug":
/// "NEXT", …}, "links": [["on", "Mug", "Counter"]]}`); without links, the relations alone
/// (`{"Mug": "NEXT", …}`, the household's form).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum ObservedStateSpec {
    /// Relations and links.
    Linked {
        /// Present object → `NEXT`, `AWAY` or `HELD`.
        relations: BTreeMap<String, Relation>,
        /// Each link: an observed predicate of the domain and its two objects, by name.
        #[serde(default)]
        links: Vec<Link>,
    },
    /// Relations only.
    Relations(BTreeMap<String, Relation>),
}

impl ObservedStateSpec {
    fn relations(&self) -> &BTreeMap<String, Relation> {
        match self {
            ObservedStateSpec::Linked { relations, .. } | ObservedStateSpec::Relations(relations) => relations,
        }
    }

    fn links(&self) -> &[Link] {
        match self {
            ObservedStateSpec::Linked { links, .. } => links,
            ObservedStateSpec::Relations(_) => &[],
        }
    }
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
                let shown: Vec<&str> = domain.observed_links().collect();
                if !shown.is_empty() && states.iter().all(|s| s.links().is_empty()) {
                    // No state can be matched then: every item of such a domain stands in
                    // or on something unless it is held.
                    return Err(TaskError::ObservedWithoutLinks {
                        task: id,
                        domain: domain.name.clone(),
                        links: shown.join(", "),
                    });
                }
                observed_states(&id, &objects, &states, &shown)?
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
    states: &[ObservedStateSpec],
    shown: &[&str],
) -> Result<Vec<Observation>, TaskError> {
    states
        .iter()
        .enumerate()
        .map(|(state_idx, state)| {
            let observed = state
                .relations()
                .iter()
                .map(|(name, relation)| {
                    let object = objects.iter().find(|o| &o.name == name).ok_or_else(|| TaskError::UnknownObject {
                        task: task.to_owned(),
                        state: state_idx,
                        object: name.clone(),
                    })?;
                    Ok(ObservedObject { name: name.clone(), features: object.features.clone(), relation: *relation })
                })
                .collect::<Result<Vec<_>, _>>()?;
            for link in state.links() {
                let bad = |problem: String| TaskError::BadLink {
                    task: task.to_owned(),
                    state: state_idx,
                    link: format!("[{:?}, {:?}, {:?}]", link.predicate, link.from, link.to),
                    problem,
                };
                if !shown.contains(&link.predicate.as_str()) {
                    return Err(bad(if shown.is_empty() {
                        "the domain shows no relation between objects".to_owned()
                    } else {
                        format!("{} is not a relation the domain shows (it shows {})", link.predicate, shown.join(", "))
                    }));
                }
                if let Some(absent) = [&link.from, &link.to].into_iter().find(|n| !state.relations().contains_key(*n)) {
                    return Err(bad(format!("{absent:?} is not present in this state")));
                }
                if link.from == link.to {
                    return Err(bad("an object stands in no relation to itself".to_owned()));
                }
            }
            Ok(Observation::with_links(observed, state.links().to_vec()))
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

    /// The kitchen's cup-in-cupboard task, its demonstration observed instead of scripted.
    fn observed_kitchen(states: serde_json::Value) -> Result<crate::task::Task, TaskError> {
        let mut task: serde_json::Value =
            serde_json::from_str(include_str!("../../domains/kitchen-tasks/cup-in-cupboard.json"))
                .expect("the kitchen task");
        // An observed object is its name and features: what an observer sees, not its kind.
        let objects: Vec<serde_json::Value> = task["demonstration"]["scripted"]["environment"]["objects"]
            .as_array()
            .expect("objects")
            .iter()
            .map(|o| serde_json::json!({"name": o["name"], "features": o["features"]}))
            .collect();
        task["demonstration"] = serde_json::json!({"observed": {"objects": objects, "states": states}});
        let spec: TaskSpec = serde_json::from_value(task).expect("a task file");
        let kitchen = std::sync::Arc::new(
            crate::domain::Domain::parse(include_str!("../../domains/kitchen.json")).expect("the kitchen"),
        );
        spec.build_in(&kitchen)
    }

    #[test]
    fn an_observed_demonstration_with_links_is_the_one_the_demonstrator_would_give() {
        let kitchen = std::sync::Arc::new(
            crate::domain::Domain::parse(include_str!("../../domains/kitchen.json")).expect("the kitchen"),
        );
        let scripted: TaskSpec = serde_json::from_str(include_str!("../../domains/kitchen-tasks/cup-in-cupboard.json"))
            .expect("the kitchen task");
        let scripted = scripted.build_in(&kitchen).expect("valid");
        let observed = observed_kitchen(serde_json::json!([
            {"relations": {"Mug": "NEXT", "Counter": "NEXT", "Cupboard": "AWAY", "Shelf": "AWAY"},
             "links": [["on", "Mug", "Counter"]]},
            {"relations": {"Mug": "NEXT", "Counter": "AWAY", "Cupboard": "NEXT", "Shelf": "AWAY"},
             "links": [["in", "Mug", "Cupboard"]]}
        ]))
        .expect("valid");
        assert_eq!(observed.demonstration, scripted.demonstration);
        // Without any link, no imitator state could match it: refused, saying how to write one.
        let refused = observed_kitchen(serde_json::json!([
            {"Mug": "NEXT", "Counter": "NEXT", "Cupboard": "AWAY", "Shelf": "AWAY"},
            {"Mug": "NEXT", "Counter": "AWAY", "Cupboard": "NEXT", "Shelf": "AWAY"}
        ]))
        .expect_err("refused");
        assert!(refused.to_string().contains("\"links\": [[\"in\""), "{refused}");
        // A link the kitchen does not show, or to an object absent from the state.
        for (link, fault) in [
            (
                serde_json::json!(["beside", "Mug", "Counter"]),
                "beside is not a relation the domain shows (it shows in, on)",
            ),
            (serde_json::json!(["on", "Mug", "Table"]), "\"Table\" is not present in this state"),
            (serde_json::json!(["on", "Mug", "Mug"]), "an object stands in no relation to itself"),
        ] {
            let refused = observed_kitchen(serde_json::json!([
                {"relations": {"Mug": "NEXT", "Counter": "NEXT", "Cupboard": "AWAY", "Shelf": "AWAY"}, "links": [link]},
                {"relations": {"Mug": "NEXT", "Counter": "AWAY", "Cupboard": "NEXT", "Shelf": "AWAY"},
                 "links": [["in", "Mug", "Cupboard"]]}
            ]))
            .expect_err("refused");
            assert!(refused.to_string().contains(fault), "{refused}");
            assert!(refused.to_string().contains("observed state 0"), "{refused}");
        }
    }

    #[test]
    fn a_demonstration_that_repeats_a_state_is_refused_and_says_which() {
        let refused = cup(r#"[{"Cup": "AWAY"}, {"Cup": "NEXT"}, {"Cup": "NEXT"}]"#).build();
        assert_eq!(refused.err(), Some(TaskError::RepeatedState { task: "cup".to_owned(), first: 1, second: 2 }));
        // A state may come back later: only a step that changes nothing is refused.
        assert!(cup(r#"[{"Cup": "AWAY"}, {"Cup": "NEXT"}, {"Cup": "AWAY"}]"#).build().is_ok());
    }
}
