//! Our catalog against the original experiments' data files in `../shared/reference/`: the
//! same demonstrations (objects, features, every observed state) and the same imitator
//! environments. The files are read in place, never copied into the project.
//!
//! Set `IMITATE_REFERENCE_DIR` to point elsewhere. Without the files the test says so and
//! passes, except under CI (`CI` set), where a missing directory is a failure.

use std::collections::BTreeSet;
use std::path::PathBuf;

use imitate::task::Task;
use imitate::task::catalog::Catalog;
use imitate::world::{Features, Observation, Relation};

fn reference_dir() -> Option<PathBuf> {
    let dir = std::env::var_os("IMITATE_REFERENCE_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/reference"));
    if dir.join("CATALOG.md").exists() {
        return Some(dir);
    }
    assert!(std::env::var_os("CI").is_none(), "reference data not found at {}", dir.display());
    eprintln!("skipped: reference data not found at {}", dir.display());
    None
}

/// One demonstration of the original's file format.
struct RefDemo {
    num: i64,
    objects: BTreeSet<(String, String, String)>,
    states: Vec<BTreeSet<(String, String)>>,
}

struct Tokens(std::vec::IntoIter<String>);

impl Tokens {
    fn read(dir: &std::path::Path, file: &str) -> Self {
        let text = std::fs::read_to_string(dir.join(file)).expect("reference file readable");
        Self(text.split_whitespace().map(str::to_owned).collect::<Vec<_>>().into_iter())
    }

    fn word(&mut self) -> String {
        self.0.next().expect("file ends too early")
    }

    fn number(&mut self) -> i64 {
        self.word().parse().expect("a number")
    }

    fn objects(&mut self, n: i64) -> BTreeSet<(String, String, String)> {
        (0..n).map(|_| (self.word(), self.word(), self.word())).collect()
    }

    fn state(&mut self) -> BTreeSet<(String, String)> {
        let k = self.number();
        (0..k)
            .map(|_| {
                let (rel, a, b) = (self.word(), self.word(), self.word());
                match (rel.as_str(), a.as_str()) {
                    ("ON", "Gripper") => ("ON Gripper".to_owned(), b),
                    (_, "Demo") => (rel, b),
                    other => panic!("unexpected relation {other:?}"),
                }
            })
            .collect()
    }
}

fn read_demos(dir: &std::path::Path, file: &str) -> Vec<RefDemo> {
    let mut t = Tokens::read(dir, file);
    let n = t.number();
    (0..n)
        .map(|_| {
            assert_eq!(t.word(), "*");
            let (num, n_objects, n_states) = (t.number(), t.number(), t.number());
            let objects = t.objects(n_objects);
            let states = (0..n_states).map(|_| t.state()).collect();
            RefDemo { num, objects, states }
        })
        .collect()
}

fn relations(observation: &Observation) -> BTreeSet<(String, String)> {
    let mut set: BTreeSet<(String, String)> = observation
        .objects()
        .iter()
        .map(|o| match o.relation {
            Relation::Next => ("NEXT".to_owned(), o.name.clone()),
            Relation::Away => ("AWAY".to_owned(), o.name.clone()),
            Relation::Held => ("ON Gripper".to_owned(), o.name.clone()),
        })
        .collect();
    if observation.held().is_none() {
        set.insert(("ON Gripper".to_owned(), "NULL".to_owned()));
    }
    set
}

/// (name, colour, texture) of each object, as the original's files list them.
fn triples<'a>(objects: impl Iterator<Item = (&'a str, &'a Features)>) -> BTreeSet<(String, String, String)> {
    objects
        .map(|(name, features)| {
            let f = |a| features.get(a).unwrap_or("?").to_owned();
            (name.to_owned(), f("color"), f("texture"))
        })
        .collect()
}

fn demo_objects(task: &Task) -> BTreeSet<(String, String, String)> {
    triples(task.demonstration.states()[0].objects().iter().map(|o| (o.name.as_str(), &o.features)))
}

fn env_objects(task: &Task) -> BTreeSet<(String, String, String)> {
    triples(task.environment.objects().iter().map(|o| (o.name.as_str(), &o.features)))
}

fn assert_same_demo(reference: &RefDemo, task: &Task) {
    assert_eq!(reference.objects, demo_objects(task), "{}: demonstration objects", task.id);
    let ours: Vec<_> = task.demonstration.states().iter().map(relations).collect();
    assert_eq!(reference.states, ours, "{}: observed states", task.id);
}

fn task(id: &str) -> &'static Task {
    Catalog::builtin().get(id).unwrap_or_else(|| panic!("{id} is in the catalog"))
}

#[test]
fn simple_demonstrations_match_the_original() {
    let Some(dir) = reference_dir() else { return };
    let demos = read_demos(&dir, "1-ActionObservedModel.txt");
    assert_eq!(demos.len(), 27);
    for (i, demo) in demos.iter().enumerate() {
        assert_eq!(demo.num, -1);
        let t = task(&format!("simple-{i:02}"));
        assert_same_demo(demo, t);
        assert_eq!(demo.objects, env_objects(t), "{}: the imitator's environment is the demonstrator's", t.id);
    }
}

#[test]
fn complex_demonstrations_and_their_variations_match_the_original() {
    let Some(dir) = reference_dir() else { return };
    let demos = read_demos(&dir, "observedModel.txt");
    let families = [(0, "trash", "ObjA", "texture"), (1, "toy", "Toy", "color"), (2, "futon", "Futon1", "texture")];
    let mut t = Tokens::read(&dir, "imitationEnv.txt");
    assert_eq!(t.number(), 3);
    for (num, family, varied, attribute) in families {
        let demo = demos.iter().find(|d| d.num == num).expect("demo in file");
        let (file_num, k) = (t.number(), t.number());
        assert_eq!(file_num, num);
        let values: BTreeSet<String> = (0..k).map(|_| t.word()).collect();
        let members: Vec<&Task> =
            Catalog::builtin().tasks().iter().filter(|x| x.id.starts_with(&format!("{family}-"))).collect();
        let ours: BTreeSet<String> = members
            .iter()
            .map(|x| {
                assert_same_demo(demo, x);
                let object = x.environment.objects().iter().find(|o| o.name == varied).expect("object");
                object.features.get(attribute).expect("attribute").to_owned()
            })
            .collect();
        assert_eq!(values, ours, "{family}: the imitator's environments");
    }
}

#[test]
fn evaluation_demonstrations_and_environments_match_the_original() {
    let Some(dir) = reference_dir() else { return };
    let demos = read_demos(&dir, "TESTING.txt");
    let ids = [
        "eval-move-stone",
        "eval-grab-stone",
        "eval-drop-obstacle",
        "eval-trash-cotton",
        "eval-toy-brown",
        "new-two-sofas",
        "new-double-trash",
    ];
    let mut t = Tokens::read(&dir, "TESTING_IMIT.txt");
    assert_eq!(t.number(), 7);
    for (demo, id) in demos.iter().zip(ids) {
        let ours = task(id);
        assert_same_demo(demo, ours);
        let k = t.number();
        assert_eq!(t.objects(k), env_objects(ours), "{id}: the imitator's environment");
    }
    assert_eq!(Catalog::builtin().new_group(1).iter().map(|x| x.id.as_str()).collect::<BTreeSet<_>>(), ids.into());
}

#[test]
fn the_three_cases_hold_out_the_features_of_tables_5_1_and_5_2() {
    let Some(dir) = reference_dir() else { return };
    // TESTING_IMIT_0/1/2 hold the imitator environments of cases 1, 2 and 3.
    for case in 1..=3u8 {
        let mut t = Tokens::read(&dir, &format!("TESTING_IMIT_{}.txt", case - 1));
        let n = t.number();
        let envs: Vec<BTreeSet<(String, String, String)>> = (0..n)
            .map(|_| {
                let k = t.number();
                t.objects(k)
            })
            .collect();
        let group = Catalog::builtin().new_group(case);
        for kind in ["trash-cleaning", "toy-collection"] {
            let ours = group.iter().find(|x| x.kind.name() == kind).expect("in group");
            assert!(envs.contains(&env_objects(ours)), "case {case} {}: {:?}", ours.id, env_objects(ours));
        }
    }
}
