//! The built-in task catalog: the report's instances (§5.2–5.4), kept as data in
//! `catalog/catalog.json` and expanded here into [`Task`]s.
//!
//! The file names a few *worlds* (object sets), and each instance names a world, the
//! demonstrator's start and script, the score rule, and the imitator's feature changes.
//! An instance with `variants` expands into one task per variant; a variant may move to
//! another set (the evaluation instances of Tables 5.1 and 5.2 are variants of the
//! training demonstrations). An instance with an `imitator` world of its own (other names,
//! order or objects than the demonstrator's) says in `correspondence` which of its objects
//! plays which demonstrated one, for the reward alone.

use std::collections::BTreeMap;
use std::sync::{Arc, OnceLock};

use serde::Deserialize;

use super::reward::{RewardSpec, ScoreRule};
use super::spec::{DemonstrationSpec, ScriptedDemonstration, TaskSpec};
use super::{Task, TaskError, TaskKind, TaskSet};
use crate::domain::Domain;
use crate::world::{EnvironmentSpec, Features, NamedAction, ObjectSpec, StartSpec};

const CATALOG_JSON: &str = include_str!("catalog/catalog.json");

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CatalogFile {
    /// The name of the domain its tasks are of (absent: the household).
    #[serde(default)]
    domain: Option<String>,
    worlds: BTreeMap<String, Vec<ObjectSpec>>,
    instances: Vec<InstanceEntry>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct InstanceEntry {
    id: String,
    set: TaskSet,
    kind: TaskKind,
    world: String,
    start: StartSpec,
    script: Vec<NamedAction>,
    #[serde(default)]
    score: Option<ScoreRule>,
    #[serde(default)]
    features: BTreeMap<String, Features>,
    #[serde(default)]
    variants: Vec<VariantEntry>,
    /// The imitator's own world, where it is not the demonstrator's with feature changes:
    /// other names, another order, other objects.
    #[serde(default)]
    imitator: Option<EnvironmentSpec>,
    /// Which imitator object plays which demonstrated one, for scoring (with `imitator`).
    #[serde(default)]
    correspondence: Option<BTreeMap<String, String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct VariantEntry {
    id: String,
    #[serde(default)]
    set: Option<TaskSet>,
    #[serde(default)]
    case: Option<u8>,
    features: BTreeMap<String, Features>,
}

/// Why the catalog could not be built (a defect in the shipped data, caught by tests).
#[derive(Debug, thiserror::Error)]
pub enum CatalogError {
    /// The catalog file is not valid JSON of the expected shape.
    #[error("the catalog file is malformed: {0}")]
    Parse(#[from] serde_json::Error),
    /// An instance names a world the file does not define.
    #[error("instance {instance} uses world {world:?}, which the catalog does not define")]
    UnknownWorld {
        /// The instance id.
        instance: String,
        /// The world name.
        world: String,
    },
    /// An instance is not a valid task.
    #[error(transparent)]
    Task(#[from] TaskError),
    /// The file's tasks are of another domain than the one it is read in.
    #[error("the catalog's tasks are of domain {file:?}, not of {domain:?}")]
    OtherDomain {
        /// The domain the file names.
        file: String,
        /// The domain it was read in.
        domain: String,
    },
    /// Two instances share an id.
    #[error("two catalog instances are named {0}")]
    DuplicateId(String),
    /// A variant changes the features of an object the imitator's world does not have.
    #[error("instance {instance} changes the features of {object:?}, which its imitator's world does not have")]
    UnknownObject {
        /// The instance id.
        instance: String,
        /// The object's name.
        object: String,
    },
}

/// The task catalog.
#[derive(Debug, Clone)]
pub struct Catalog {
    tasks: Vec<Task>,
    domain: Arc<Domain>,
}

impl Catalog {
    /// The built-in catalog, parsed once.
    pub fn builtin() -> &'static Catalog {
        static CATALOG: OnceLock<Catalog> = OnceLock::new();
        CATALOG.get_or_init(|| match Catalog::parse(CATALOG_JSON) {
            Ok(catalog) => catalog,
            // The file is compiled in and every test parses it: failing here is a build defect.
            Err(e) => panic!("the built-in task catalog is invalid: {e}"),
        })
    }

    /// The built-in catalog read in `domain`: a household domain file of the user's own
    /// (`--domain domains/household.json`) with the report's tasks.
    pub fn builtin_in(domain: &Arc<Domain>) -> Result<Self, CatalogError> {
        Self::parse_in(CATALOG_JSON, domain)
    }

    /// Parses a catalog file of household tasks.
    pub fn parse(json: &str) -> Result<Self, CatalogError> {
        Self::parse_in(json, Domain::household())
    }

    /// Parses a catalog file of tasks of `domain` (docs/domains.md): its worlds' objects
    /// have the domain's kinds, and starts outside the household are written as facts.
    pub fn parse_in(json: &str, domain: &Arc<Domain>) -> Result<Self, CatalogError> {
        let file: CatalogFile = serde_json::from_str(json)?;
        let named = file.domain.as_deref().unwrap_or(Domain::household().name.as_str());
        if named != domain.name {
            return Err(CatalogError::OtherDomain { file: named.to_owned(), domain: domain.name.clone() });
        }
        let mut tasks: Vec<Task> = Vec::new();
        for entry in file.instances {
            let objects = file
                .worlds
                .get(&entry.world)
                .ok_or_else(|| CatalogError::UnknownWorld { instance: entry.id.clone(), world: entry.world.clone() })?;
            let score = entry.score.clone().unwrap_or(ScoreRule::StateMatch { per_state: 20.0 });
            let variants = if entry.variants.is_empty() {
                vec![VariantEntry { id: entry.id.clone(), set: None, case: None, features: entry.features.clone() }]
            } else {
                entry.variants
            };
            for variant in variants {
                let demonstrator_env = EnvironmentSpec { objects: objects.clone(), start: entry.start.clone() };
                let mut imitator = entry
                    .imitator
                    .clone()
                    .unwrap_or_else(|| EnvironmentSpec { objects: objects.clone(), start: entry.start.clone() });
                for (name, changes) in &variant.features {
                    let object = imitator.objects.iter_mut().find(|o| &o.name == name).ok_or_else(|| {
                        CatalogError::UnknownObject { instance: variant.id.clone(), object: name.clone() }
                    })?;
                    for (attribute, value) in changes.iter() {
                        object.features.set(attribute, value);
                    }
                }
                let spec = TaskSpec {
                    id: variant.id,
                    set: variant.set.unwrap_or(entry.set),
                    kind: entry.kind,
                    case: variant.case,
                    demonstration: DemonstrationSpec::Scripted(ScriptedDemonstration {
                        environment: demonstrator_env,
                        actions: entry.script.clone(),
                    }),
                    environment: imitator,
                    reward: RewardSpec {
                        correspondence: entry.correspondence.clone(),
                        ..RewardSpec::new(score.clone())
                    },
                };
                let task = spec.build_in(domain)?;
                if tasks.iter().any(|t| t.id == task.id) {
                    return Err(CatalogError::DuplicateId(task.id));
                }
                tasks.push(task);
            }
        }
        Ok(Self { tasks, domain: domain.clone() })
    }

    /// The domain the tasks are of.
    pub fn domain(&self) -> &Arc<Domain> {
        &self.domain
    }

    /// Every task, in catalog order.
    pub fn tasks(&self) -> &[Task] {
        &self.tasks
    }

    /// The task with this id.
    pub fn get(&self, id: &str) -> Option<&Task> {
        self.tasks.iter().find(|t| t.id == id)
    }

    /// The tasks of one set, in catalog order.
    pub fn set(&self, set: TaskSet) -> Vec<&Task> {
        self.tasks.iter().filter(|t| t.set == set).collect()
    }

    /// Scenarios of ours in which only features can tell what plays what: names swapped
    /// between objects, every object renamed, distractors that share an attribute with the
    /// part they are not, values outside the report's vocabulary. No training uses them.
    pub fn decided_group(&self) -> Vec<&Task> {
        self.set(TaskSet::EvalDecided)
    }

    /// Scenarios of ours that ask whether what identifies a part in one family carries to
    /// other demonstrations of it ([`GeneraliseKind`] says the four kinds). No training
    /// uses them: the experiment trains on the simple set and on the complex families its
    /// configuration varies, and evaluates this group only through `imitate evaluate`.
    pub fn generalise_group(&self) -> Vec<&Task> {
        self.set(TaskSet::EvalGeneralise)
    }

    /// The report's seven evaluation instances for one case of Tables 5.1/5.2: the three new
    /// simple instances, trash cleaning and toy collection with that case's held-out
    /// features, and the two new tasks. Case 1 is `TESTING.txt` of the original.
    pub fn new_group(&self, case: u8) -> Vec<&Task> {
        self.tasks
            .iter()
            .filter(|t| match t.set {
                TaskSet::EvalSimple | TaskSet::EvalNew => true,
                TaskSet::EvalComplex => t.case == Some(case),
                _ => false,
            })
            .collect()
    }
}

/// The four kinds of scenario of the generalisation group (`eval-generalise`), each named
/// in its scenarios' ids (`generalise-<kind>-…`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum GeneraliseKind {
    /// A look-alike beside the trash in the report's own world: a RED object of the trash's
    /// texture, in the demonstration as in the imitator's world.
    Lookalike,
    /// What identifies the trash, carried to another demonstration of it: a single action,
    /// the imitator's trash of a texture never seen, a carriable object with the obstacle's
    /// features beside it.
    Context,
    /// Look-alikes on one attribute: the part agrees with the demonstrated one on the
    /// attribute that identifies it (the trash's colour, the toy's texture), a decoy on the
    /// other one.
    OneAttribute,
    /// A part known only by its relation to another object of its side: the futon that
    /// matches the sofa, where the sofa and its futon took the other object's features.
    Relation,
}

impl GeneraliseKind {
    /// Every kind, in the order the issue lists them.
    pub const ALL: [GeneraliseKind; 4] =
        [GeneraliseKind::Lookalike, GeneraliseKind::Context, GeneraliseKind::OneAttribute, GeneraliseKind::Relation];

    /// The kind's name, as in its scenarios' ids.
    pub const fn name(self) -> &'static str {
        match self {
            GeneraliseKind::Lookalike => "lookalike",
            GeneraliseKind::Context => "context",
            GeneraliseKind::OneAttribute => "one-attribute",
            GeneraliseKind::Relation => "relation",
        }
    }

    /// The kind of a generalisation scenario, from its id; `None` for any other task.
    pub fn of(id: &str) -> Option<GeneraliseKind> {
        let rest = id.strip_prefix("generalise-")?;
        GeneraliseKind::ALL.into_iter().find(|kind| rest.strip_prefix(kind.name()).is_some_and(|r| r.starts_with('-')))
    }
}

impl std::fmt::Display for GeneraliseKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_catalog_has_the_reports_instance_counts() {
        let catalog = Catalog::builtin();
        assert_eq!(catalog.set(TaskSet::Simple).len(), 27);
        assert_eq!(catalog.set(TaskSet::Complex).len(), 14);
        assert_eq!(catalog.set(TaskSet::EvalSimple).len(), 3);
        assert_eq!(catalog.set(TaskSet::EvalComplex).len(), 6);
        assert_eq!(catalog.set(TaskSet::EvalNew).len(), 2);
        assert_eq!(catalog.decided_group().len(), 7);
        assert_eq!(catalog.generalise_group().len(), 18);
        for case in 1..=3 {
            assert_eq!(catalog.new_group(case).len(), 7, "case {case}");
        }
    }

    #[test]
    fn every_generalisation_scenario_has_a_kind_and_every_kind_has_several() {
        let catalog = Catalog::builtin();
        for task in catalog.generalise_group() {
            assert!(GeneraliseKind::of(&task.id).is_some(), "{} names no kind", task.id);
        }
        for kind in GeneraliseKind::ALL {
            let n = catalog.generalise_group().iter().filter(|t| GeneraliseKind::of(&t.id) == Some(kind)).count();
            assert!(n >= 3, "{kind}: {n} scenarios");
        }
        // Only that set's ids name a kind.
        assert!(
            catalog
                .tasks()
                .iter()
                .filter(|t| t.set != TaskSet::EvalGeneralise)
                .all(|t| GeneraliseKind::of(&t.id).is_none())
        );
        assert_eq!(GeneraliseKind::of("generalise-one-attribute-toy-orange"), Some(GeneraliseKind::OneAttribute));
        assert_eq!(GeneraliseKind::of("generalise-lookalikes"), None);
    }

    #[test]
    fn a_variant_of_an_unknown_object_is_refused() {
        let json = r#"{"worlds": {"w": [{"name": "A", "features": {"color": "RED"}, "mobility": "fixed"}]},
            "instances": [{"id": "x", "set": "simple", "kind": "move", "world": "w", "start": {}, "script": [],
                           "variants": [{"id": "x-blue", "features": {"B": {"color": "BLUE"}}}]}]}"#;
        assert!(matches!(Catalog::parse(json), Err(CatalogError::UnknownObject { .. })));
    }

    #[test]
    fn a_catalog_with_an_unknown_world_is_refused() {
        let json = r#"{"worlds": {}, "instances": [{"id": "x", "set": "simple", "kind": "move", "world": "moon", "start": {}, "script": []}]}"#;
        assert!(matches!(Catalog::parse(json), Err(CatalogError::UnknownWorld { .. })));
    }
}
