//! The household world as it was written in Rust before it became `domains/household.json`:
//! kept as the reference that the domain file is tested against, state by state, and
//! benchmarked beside (`benches/planner.rs`). Nothing plans or learns with it.
//!
//! * `move(t)`: `t` is present, not held and AWAY; the agent goes to `t`'s place, so every
//!   object there becomes NEXT and everything else AWAY.
//! * `grab(o)`: `o` is carriable and NEXT, and the gripper is empty; `o` becomes HELD.
//! * `drop`: the gripper holds `o`; `o` is put at the agent's place, or removed from the world
//!   if a disposal object (the trash bin) is there.
//! * `push(o, t)`: `o` is carriable and NEXT, `t` is AWAY, the gripper is empty; `o` and the
//!   agent both go to `t`'s place.

use serde::{Deserialize, Serialize};

use super::action::AgentSpec;
use super::environment::{EnvironmentError, ObjectSpec, StartSpec};
use super::observation::Relation;

/// The household's actions as they were written in Rust, objects by index.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Action {
    /// `move(target)`.
    Move(usize),
    /// `grab(object)`.
    Grab(usize),
    /// `drop`.
    Drop,
    /// `push(object, target)`.
    Push {
        /// The object pushed.
        object: usize,
        /// Where it is pushed to.
        target: usize,
    },
}

impl Action {
    /// The action's name and objects, as the household domain file writes them.
    pub fn parts(&self) -> (&'static str, Vec<usize>) {
        match *self {
            Action::Move(t) => ("move", vec![t]),
            Action::Grab(o) => ("grab", vec![o]),
            Action::Drop => ("drop", vec![]),
            Action::Push { object, target } => ("push", vec![object, target]),
        }
    }
}

/// A spot in the world where the agent and objects can be.
///
/// Every object `i` of an environment has its own spot `Place(i)`; `Place(n)` is the open
/// floor where an agent that is next to nothing stands. Two things are NEXT to each other
/// exactly when they are at the same place.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub struct Place(pub u8);

/// Where one object is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Position {
    /// Standing at a place.
    At(Place),
    /// In the agent's gripper.
    Held,
    /// Removed from the world (dropped at a disposal place).
    Gone,
}

/// The physical state: where the agent and every object are. Its JSON form is how stored
/// policy paths (episodes, networks) have always written a state, and still do.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub struct PlaceState {
    /// Where the agent stands.
    pub agent: Place,
    /// Where each object is, in the environment's object order.
    pub positions: Vec<Position>,
}

impl PlaceState {
    /// The index of the held object, if any.
    pub fn held(&self) -> Option<usize> {
        self.positions.iter().position(|p| *p == Position::Held)
    }
}

/// The start a written environment describes, checked: `beside` chains resolve to the last
/// object's place, the agent stands at the place of what it starts next to (the floor when
/// nothing), and what it holds is held.
pub fn start(objects: &[ObjectSpec], start: &StartSpec) -> Result<PlaceState, EnvironmentError> {
    let index_of = |name: &str| {
        objects.iter().position(|o| o.name == name).ok_or_else(|| EnvironmentError::UnknownObject(name.to_owned()))
    };
    let carriable = |i: usize| {
        if objects[i].mobility == "carriable" {
            Ok(i)
        } else {
            Err(EnvironmentError::NotCarriable(objects[i].name.clone()))
        }
    };
    let floor = Place(objects.len() as u8);
    let mut positions: Vec<Position> = (0..objects.len()).map(|i| Position::At(Place(i as u8))).collect();
    for (object, beside) in &start.beside {
        let i = carriable(index_of(object)?)?;
        let j = index_of(beside)?;
        positions[i] = Position::At(Place(j as u8));
    }
    // Beside chains resolve to the final object's place, so "A beside B beside C" is one spot.
    for _ in 0..objects.len() {
        for i in 0..positions.len() {
            if let Position::At(Place(p)) = positions[i] {
                if p as usize != i {
                    positions[i] = positions[p as usize];
                }
            }
        }
    }
    let agent = match &start.agent_next_to {
        None => floor,
        Some(name) => match positions[index_of(name)?] {
            Position::At(place) => place,
            _ => return Err(EnvironmentError::NotCarriable(name.clone())),
        },
    };
    if let Some(name) = &start.holding {
        let i = carriable(index_of(name)?)?;
        positions[i] = Position::Held;
    }
    Ok(PlaceState { agent, positions })
}

/// Each object's relation to the agent, `None` once it is gone.
pub fn relations(state: &PlaceState) -> Vec<Option<Relation>> {
    state
        .positions
        .iter()
        .map(|position| match position {
            Position::Gone => None,
            Position::Held => Some(Relation::Held),
            Position::At(place) if *place == state.agent => Some(Relation::Next),
            Position::At(_) => Some(Relation::Away),
        })
        .collect()
}

/// Whether `action` can be taken in `state`.
pub fn applicable(objects: &[ObjectSpec], state: &PlaceState, action: &Action) -> bool {
    let at_agent = |i: usize| matches!(state.positions.get(i), Some(Position::At(p)) if *p == state.agent);
    let away = |i: usize| matches!(state.positions.get(i), Some(Position::At(p)) if *p != state.agent);
    let carriable = |i: usize| objects.get(i).is_some_and(|o| o.mobility == "carriable");
    let hands_free = state.held().is_none();
    match *action {
        Action::Move(target) => away(target),
        Action::Grab(object) => hands_free && carriable(object) && at_agent(object),
        Action::Drop => !hands_free,
        Action::Push { object, target } => {
            hands_free && object != target && carriable(object) && at_agent(object) && away(target)
        }
    }
}

/// The state after taking `action` in `state`, or `None` if the action does not apply.
pub fn step(objects: &[ObjectSpec], state: &PlaceState, action: &Action) -> Option<PlaceState> {
    if !applicable(objects, state, action) {
        return None;
    }
    let mut next = state.clone();
    let place_of = |i: usize| match state.positions[i] {
        Position::At(p) => p,
        // `applicable` only lets actions target objects that stand somewhere.
        _ => state.agent,
    };
    match *action {
        Action::Move(target) => next.agent = place_of(target),
        Action::Grab(object) => next.positions[object] = Position::Held,
        Action::Drop => {
            let held = state.held()?;
            let disposal_here = objects
                .iter()
                .zip(&state.positions)
                .any(|(o, p)| o.mobility == "disposal" && *p == Position::At(state.agent));
            next.positions[held] = if disposal_here { Position::Gone } else { Position::At(state.agent) };
        }
        Action::Push { object, target } => {
            let place = place_of(target);
            next.positions[object] = Position::At(place);
            next.agent = place;
        }
    }
    Some(next)
}

/// Every action the agent can take in `state`, each with its successor state and cost, by
/// kind, then by object index.
pub fn successors(objects: &[ObjectSpec], agent: &AgentSpec, state: &PlaceState) -> Vec<(Action, PlaceState, f64)> {
    let n = objects.len();
    let mut out = Vec::new();
    for (name, cost) in agent.actions() {
        let candidates: Vec<Action> = match name {
            "move" => (0..n).map(Action::Move).collect(),
            "grab" => (0..n).map(Action::Grab).collect(),
            "drop" => vec![Action::Drop],
            "push" => (0..n).flat_map(|object| (0..n).map(move |target| Action::Push { object, target })).collect(),
            _ => Vec::new(),
        };
        for action in candidates {
            if let Some(next) = step(objects, state, &action) {
                out.push((action, next, cost));
            }
        }
    }
    out
}
