//! What a distance function sees of a state: a set of objects, each with its relation to the
//! agent and its features, and nothing else (DESIGN.md, *Correspondence*).
//!
//! An [`Observation`] names its objects, because the side that owns them needs names: the
//! imitator's actions and the environment's reward rules refer to its own objects by name.
//! Those names are labels local to one side; the demonstration's `Trash` and the imitator's
//! `Can7` share nothing but, perhaps, a colour. A [`Scene`] is an observation with the names
//! taken away and the objects put in a canonical order (by features, then relation), so a
//! distance function that only ever receives scenes cannot compare names across the two
//! sides, nor learn anything from the order a world happens to list its objects in.
//!
//! What a side may use of its own names is identity through time, and a scene keeps one
//! piece of it: each object's *initial* relation, its relation in the side's first state (the
//! demonstration's first observed state; the imitator's start). Two objects that look alike,
//! such as the report's white futon and the white sofa it belongs on, are then still told
//! apart by where they started, on each side; planning begins by matching those two states.
//!
//! Where the domain lets an observer see relations between objects (a cup IN a cupboard), a
//! scene keeps them as [`SceneLink`]s between places in its canonical order. The order is
//! then refined by each object's links (what it stands in, to what kind of object), and
//! objects still alike in everything are put in the order that lists the links first in
//! sorted order, so two states that differ only in names or listing give equal scenes.

use std::fmt;

use serde::Serialize;

use super::features::Features;
use super::observation::{Observation, Relation};

/// One present object as a distance function sees it.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub struct SceneObject {
    /// What the object looks like.
    pub features: Features,
    /// NEXT, AWAY or HELD.
    pub relation: Relation,
    /// Its relation in its side's first state, when known (see the module documentation).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub initial: Option<Relation>,
}

/// A relation seen between two objects of a scene, by their places in its canonical order.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub struct SceneLink {
    /// The domain's predicate.
    pub predicate: String,
    /// The place of its first object.
    pub from: usize,
    /// The place of its second object.
    pub to: usize,
    /// Whether it held in its side's first state (by the side's own names, like an
    /// object's initial relation): the plate still on the counter it started on, or moved.
    pub initial: bool,
}

/// A state as a set of objects with their relations and features: no names, no order.
///
/// Two observations that differ only in their objects' names, or in the order their worlds
/// list the objects, give equal scenes.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Scene {
    objects: Vec<SceneObject>,
    links: Vec<SceneLink>,
    /// How many objects its side has in all, when known (see [`Scene::side_len`]).
    side_len: Option<usize>,
}

impl Serialize for Scene {
    /// The list of objects, as before links existed; with links, `{"objects", "links"}`.
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        if self.links.is_empty() {
            return self.objects.serialize(serializer);
        }
        let mut state = serializer.serialize_struct("Scene", 2)?;
        state.serialize_field("objects", &self.objects)?;
        state.serialize_field("links", &self.links)?;
        state.end()
    }
}

/// The most orders of look-alike objects tried to put linked scenes in canonical order; past
/// it (the product of the factorials of the tied classes that stand in links: seven linked
/// objects alike in features, relations and links, or two classes of five) the refined order
/// is kept as it comes, and the scene may then depend on how the world lists them.
const MAX_ORDERS: usize = 5_040;

impl Scene {
    /// A scene from its objects, in any order.
    pub fn new(mut objects: Vec<SceneObject>) -> Self {
        objects.sort();
        Self { objects, links: Vec::new(), side_len: None }
    }

    /// A scene from its objects, in any order, and links between them by their places in
    /// `objects` (predicate, first, second, whether it held in the side's first state).
    pub fn with_links(objects: Vec<SceneObject>, links: Vec<RawLink>) -> Self {
        if links.is_empty() {
            return Self::new(objects);
        }
        let order = canonical_order(&objects, &links);
        let mut place = vec![0; objects.len()];
        for (p, &i) in order.iter().enumerate() {
            place[i] = p;
        }
        let mut links: Vec<SceneLink> = links
            .into_iter()
            .map(|(predicate, from, to, initial)| SceneLink { predicate, from: place[from], to: place[to], initial })
            .collect();
        links.sort();
        links.dedup();
        let mut objects: Vec<Option<SceneObject>> = objects.into_iter().map(Some).collect();
        let objects = order.iter().filter_map(|&i| objects[i].take()).collect();
        Self { objects, links, side_len: None }
    }

    /// The objects, in canonical order (by features, then relation).
    pub fn objects(&self) -> &[SceneObject] {
        &self.objects
    }

    /// The links between objects, sorted.
    pub fn links(&self) -> &[SceneLink] {
        &self.links
    }

    /// How many objects are present.
    pub fn len(&self) -> usize {
        self.objects.len()
    }

    /// Whether no object is present.
    pub fn is_empty(&self) -> bool {
        self.objects.is_empty()
    }

    /// The held object, if the gripper is not empty.
    pub fn held(&self) -> Option<&SceneObject> {
        self.objects.iter().find(|o| o.relation == Relation::Held)
    }

    /// How many objects its side has in all, when known: every object any of the side's
    /// states shows (the imitator's start holds all of its objects; a demonstration may show
    /// an object first in a later state). A side may hold objects the other side has no
    /// counterpart for (a decoy beside the imitator's trash), which the two sides' counts
    /// tell from objects whose counterparts have since been disposed of.
    pub fn side_len(&self) -> Option<usize> {
        self.side_len
    }

    /// The scene, told that its side has `len` objects in all.
    pub fn with_side_len(mut self, len: usize) -> Self {
        self.side_len = Some(len);
        self
    }
}

/// The canonical order of linked objects: by what each object is (its [`SceneObject`]
/// order), refined by its links to objects of each class until the classes are stable, and
/// within a class still tied, the order whose links sort first.
fn canonical_order(objects: &[SceneObject], links: &[RawLink]) -> Vec<usize> {
    let n = objects.len();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| objects[a].cmp(&objects[b]));
    let mut class = vec![0usize; n];
    for w in 1..n {
        class[order[w]] = class[order[w - 1]] + usize::from(objects[order[w]] != objects[order[w - 1]]);
    }
    loop {
        let signature = |i: usize| {
            let mut s: Vec<(&str, bool, bool, usize)> = links
                .iter()
                .filter_map(|(p, a, b, initial)| match (*a == i, *b == i) {
                    (true, _) => Some((p.as_str(), *initial, true, class[*b])),
                    (_, true) => Some((p.as_str(), *initial, false, class[*a])),
                    _ => None,
                })
                .collect();
            s.sort();
            (class[i], s)
        };
        let signatures: Vec<_> = (0..n).map(signature).collect();
        order.sort_by(|&a, &b| signatures[a].cmp(&signatures[b]));
        let mut refined = vec![0usize; n];
        for w in 1..n {
            refined[order[w]] = refined[order[w - 1]] + usize::from(signatures[order[w]] != signatures[order[w - 1]]);
        }
        let stable = refined.iter().max() == class.iter().max();
        class = refined;
        if stable {
            break;
        }
    }
    // Classes still tied: try their orders, keep the one whose links sort first. A class
    // none of whose objects stands in a link cannot change the links' places (its objects
    // are alike in everything a scene keeps), so it is left as it is.
    let linked: Vec<bool> = (0..n).map(|i| links.iter().any(|(_, a, b, _)| *a == i || *b == i)).collect();
    let mut ties: Vec<std::ops::Range<usize>> = Vec::new();
    let mut start = 0;
    for w in 1..=n {
        if w == n || class[order[w]] != class[order[start]] {
            if w - start > 1 && linked[order[start]] {
                ties.push(start..w);
            }
            start = w;
        }
    }
    let factorial = |k: usize| (1..=k).try_fold(1usize, |acc, f| acc.checked_mul(f).filter(|&t| t <= MAX_ORDERS));
    let orders: usize = ties
        .iter()
        .map(|r| factorial(r.len()))
        .try_fold(1usize, |acc, k| k.and_then(|k| acc.checked_mul(k)).filter(|&t| t <= MAX_ORDERS))
        .unwrap_or(0);
    if ties.is_empty() || orders == 0 {
        return order;
    }
    let mapped = |order: &[usize]| {
        let mut place = vec![0; n];
        for (p, &i) in order.iter().enumerate() {
            place[i] = p;
        }
        let mut l: Vec<(&str, usize, usize, bool)> =
            links.iter().map(|(p, a, b, initial)| (p.as_str(), place[*a], place[*b], *initial)).collect();
        l.sort();
        l
    };
    let mut candidate = order.clone();
    for range in &ties {
        candidate[range.clone()].sort();
    }
    let mut best = (mapped(&candidate), candidate.clone());
    for _ in 1..orders {
        // The next order: the first tied class that has a next permutation steps, the ones
        // before it start over (an odometer over the classes' permutations).
        for range in &ties {
            if next_permutation(&mut candidate[range.clone()]) {
                break;
            }
        }
        let links = mapped(&candidate);
        if links < best.0 {
            best = (links, candidate.clone());
        }
    }
    best.1
}

/// Steps `items` to its next permutation in lexicographic order; from the last one, back to
/// the first, returning false.
pub(crate) fn next_permutation(items: &mut [usize]) -> bool {
    let Some(i) = items.windows(2).rposition(|w| w[0] < w[1]) else {
        items.reverse();
        return false;
    };
    let j = items.iter().rposition(|&x| x > items[i]).unwrap_or(i);
    items.swap(i, j);
    items[i + 1..].reverse();
    true
}

impl Scene {
    /// The scene of a state of one side, each object with its relation in `first`, the
    /// side's first state (by the side's own names: the only use of names a scene makes),
    /// and as many objects in all as `first` holds (see [`Scene::side_len`]).
    pub fn of(observation: &Observation, first: &Observation) -> Self {
        let objects = observation
            .objects()
            .iter()
            .map(|o| SceneObject {
                features: o.features.clone(),
                relation: o.relation,
                initial: first.relation(&o.name),
            })
            .collect();
        let mut scene = Scene::with_links(objects, link_places(observation, Some(first)));
        scene.side_len = Some(first.objects().len());
        scene
    }
}

/// A link by the places of its objects in a list: predicate, first, second, whether it
/// held in the side's first state.
pub type RawLink = (String, usize, usize, bool);

/// The links of an observation by the places of their objects in its list, each marked
/// with whether it held in `first`.
fn link_places(observation: &Observation, first: Option<&Observation>) -> Vec<RawLink> {
    let place = |name: &str| observation.objects().iter().position(|o| o.name == name);
    observation
        .links()
        .iter()
        .filter_map(|l| {
            let initial = first.is_some_and(|f| f.linked(&l.predicate, &l.from, &l.to));
            Some((l.predicate.clone(), place(&l.from)?, place(&l.to)?, initial))
        })
        .collect()
}

impl From<&Observation> for Scene {
    /// The scene of an observation on its own, without initial relations.
    fn from(observation: &Observation) -> Self {
        let objects = observation
            .objects()
            .iter()
            .map(|o| SceneObject { features: o.features.clone(), relation: o.relation, initial: None })
            .collect();
        Scene::with_links(objects, link_places(observation, None))
    }
}

impl fmt::Display for Scene {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut gripper = "EMPTY".to_owned();
        let mut parts = Vec::new();
        for object in &self.objects {
            match object.relation {
                Relation::Held => gripper = object.features.to_string(),
                relation => parts.push(format!("{relation} {}", object.features)),
            }
        }
        parts.push(format!("gripper {gripper}"));
        for link in &self.links {
            let (from, to) = (&self.objects[link.from].features, &self.objects[link.to].features);
            parts.push(format!("{from} {} {to}", link.predicate.to_uppercase()));
        }
        f.write_str(&parts.join(", "))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::ObservedObject;
    use crate::world::observation::Link;

    fn object(name: &str, color: &str, relation: Relation) -> ObservedObject {
        ObservedObject { name: name.into(), features: Features::new([("color", color)]), relation }
    }

    #[test]
    fn names_and_order_do_not_reach_the_scene() {
        let a =
            Observation::new(vec![object("Trash", "GREEN", Relation::Held), object("Bin", "BLACK", Relation::Next)]);
        let b = Observation::new(vec![object("Can7", "BLACK", Relation::Next), object("A", "GREEN", Relation::Held)]);
        assert_ne!(a, b);
        assert_eq!(Scene::from(&a), Scene::from(&b));
        assert_eq!(Scene::from(&a).to_string(), "NEXT BLACK, gripper GREEN");
    }

    #[test]
    fn features_and_relations_do() {
        let a = Observation::new(vec![object("X", "GREEN", Relation::Held), object("Y", "RED", Relation::Away)]);
        let swapped = Observation::new(vec![object("X", "RED", Relation::Held), object("Y", "GREEN", Relation::Away)]);
        assert_ne!(Scene::from(&a), Scene::from(&swapped));
    }

    fn linked(objects: Vec<ObservedObject>, links: &[(&str, &str, &str)]) -> Observation {
        let links = links.iter().map(|(p, a, b)| Link { predicate: (*p).into(), from: (*a).into(), to: (*b).into() });
        Observation::with_links(objects, links.collect())
    }

    #[test]
    fn links_between_look_alikes_give_one_scene_whatever_the_names_and_order() {
        // Two red cups, two brown cupboards, each cup in one: renaming and relisting the
        // objects permutes the links' places, never the scene.
        let cup = |n: &str| object(n, "RED", Relation::Away);
        let cupboard = |n: &str| object(n, "BROWN", Relation::Away);
        let a = linked(vec![cup("A"), cup("B"), cupboard("X"), cupboard("Y")], &[("in", "A", "X"), ("in", "B", "Y")]);
        let b = linked(vec![cupboard("P"), cup("Q"), cupboard("R"), cup("S")], &[("in", "Q", "R"), ("in", "S", "P")]);
        assert_eq!(Scene::from(&a), Scene::from(&b));
        assert_eq!(Scene::from(&a).links().len(), 2);
        // Both cups in one cupboard is another scene.
        let c = linked(vec![cup("A"), cup("B"), cupboard("X"), cupboard("Y")], &[("in", "A", "X"), ("in", "B", "X")]);
        assert_ne!(Scene::from(&a), Scene::from(&c));
        // And so is a link of another predicate.
        let d = linked(vec![cup("A"), cup("B"), cupboard("X"), cupboard("Y")], &[("in", "A", "X"), ("on", "B", "Y")]);
        assert_ne!(Scene::from(&a), Scene::from(&d));
        assert_eq!(
            Scene::from(&d).to_string(),
            "AWAY BROWN, AWAY BROWN, AWAY RED, AWAY RED, gripper EMPTY, RED IN BROWN, RED ON BROWN"
        );
    }

    #[test]
    fn every_listing_of_a_linked_world_gives_the_same_scene() {
        // Three look-alike items on three look-alike shelves and one in a box, every order.
        let names = ["I1", "I2", "I3", "I4", "S1", "S2", "S3", "B"];
        let make = |order: &[usize]| {
            let objects = order
                .iter()
                .map(|&k| {
                    let colour = if k < 4 {
                        "RED"
                    } else if k < 7 {
                        "WHITE"
                    } else {
                        "BROWN"
                    };
                    object(names[k], colour, Relation::Away)
                })
                .collect();
            linked(objects, &[("on", "I1", "S1"), ("on", "I2", "S1"), ("on", "I3", "S2"), ("in", "I4", "B")])
        };
        let reference = Scene::from(&make(&[0, 1, 2, 3, 4, 5, 6, 7]));
        let mut order: Vec<usize> = (0..8).collect();
        for step in 0..200 {
            // A seeded walk through orders (a fixed sequence of swaps).
            order.swap(step % 8, (step * 5 + 3) % 8);
            assert_eq!(Scene::from(&make(&order)), reference, "order {order:?}");
        }
    }

    #[test]
    fn look_alikes_without_links_do_not_count_against_the_orders_tried() {
        // Four red mugs, each in one of four brown cupboards, beside four white plates that
        // stand in no link: 4!·4! orders are tried (the plates' 4! would have made 13,824,
        // past the limit, and the listing would have decided).
        let names: Vec<String> = (0..12).map(|k| format!("O{k}")).collect();
        let make = |order: &[usize]| {
            let objects =
                order.iter().map(|&k| object(&names[k], ["RED", "BROWN", "WHITE"][k / 4], Relation::Away)).collect();
            let links: Vec<(String, String, String)> =
                (0..4).map(|k| ("in".to_owned(), names[k].clone(), names[4 + k].clone())).collect();
            let links: Vec<(&str, &str, &str)> =
                links.iter().map(|(p, a, b)| (p.as_str(), a.as_str(), b.as_str())).collect();
            linked(objects, &links)
        };
        let reference = Scene::from(&make(&(0..12).collect::<Vec<_>>()));
        let mut order: Vec<usize> = (0..12).collect();
        for step in 0..60 {
            order.swap(step % 12, (step * 7 + 5) % 12);
            assert_eq!(Scene::from(&make(&order)), reference, "order {order:?}");
        }
    }

    #[test]
    fn the_household_form_is_kept_without_links() {
        let a = Observation::new(vec![object("Trash", "GREEN", Relation::Held)]);
        let json = serde_json::to_string(&a).expect("serialises");
        assert!(json.starts_with('['), "{json}");
        assert_eq!(serde_json::from_str::<Observation>(&json).expect("parses"), a);
        let b = linked(
            vec![object("Cup", "RED", Relation::Next), object("Box", "BROWN", Relation::Next)],
            &[("in", "Cup", "Box")],
        );
        let json = serde_json::to_string(&b).expect("serialises");
        assert!(json.contains(r#""links":[["in","Cup","Box"]]"#), "{json}");
        assert_eq!(serde_json::from_str::<Observation>(&json).expect("parses"), b);
        assert_eq!(serde_json::to_string(&Scene::from(&a)).expect("serialises").chars().next(), Some('['));
    }

    #[test]
    fn initial_relations_come_from_the_sides_first_state() {
        let first =
            Observation::new(vec![object("Sofa", "WHITE", Relation::Next), object("Futon", "WHITE", Relation::Away)]);
        let later =
            Observation::new(vec![object("Sofa", "WHITE", Relation::Away), object("Futon", "WHITE", Relation::Next)]);
        // Alike on their own, the two states are told apart by where each object started.
        assert_eq!(Scene::from(&first), Scene::from(&later));
        assert_ne!(Scene::of(&first, &first), Scene::of(&later, &first));
        let next = Scene::of(&later, &first).objects().iter().find(|o| o.relation == Relation::Next).cloned();
        assert_eq!(next.and_then(|o| o.initial), Some(Relation::Away));
    }
}
