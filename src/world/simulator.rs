//! The household simulator: which actions apply in a state and what they do (§5.1.2).
//!
//! * `move(t)`: `t` is present, not held and AWAY; the agent goes to `t`'s place, so every
//!   object there becomes NEXT and everything else AWAY.
//! * `grab(o)`: `o` is carriable and NEXT, and the gripper is empty; `o` becomes HELD.
//! * `drop`: the gripper holds `o`; `o` is put at the agent's place, or removed from the world
//!   if a disposal object (the trash bin) is there.
//! * `push(o, t)`: `o` is carriable and NEXT, `t` is AWAY, the gripper is empty; `o` and the
//!   agent both go to `t`'s place.

use super::action::{Action, ActionKind, AgentSpec};
use super::environment::{Environment, Mobility, Position, WorldState};

/// Whether `action` can be taken in `state`.
pub fn applicable(env: &Environment, state: &WorldState, action: &Action) -> bool {
    let at_agent = |i: usize| matches!(state.positions.get(i), Some(Position::At(p)) if *p == state.agent);
    let away = |i: usize| matches!(state.positions.get(i), Some(Position::At(p)) if *p != state.agent);
    let carriable = |i: usize| env.objects().get(i).is_some_and(|o| o.mobility == Mobility::Carriable);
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
pub fn step(env: &Environment, state: &WorldState, action: &Action) -> Option<WorldState> {
    if !applicable(env, state, action) {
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
            let disposal_here = env
                .objects()
                .iter()
                .zip(&state.positions)
                .any(|(o, p)| o.mobility == Mobility::Disposal && *p == Position::At(state.agent));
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

/// Every action the agent can take in `state`, each with its successor state and cost, in a
/// fixed order (by kind, then by object index), so that searches over them are deterministic.
pub fn successors(env: &Environment, agent: &AgentSpec, state: &WorldState) -> Vec<(Action, WorldState, f64)> {
    let n = env.objects().len();
    let mut out = Vec::new();
    for kind in agent.kinds() {
        let Some(cost) = agent.cost(kind) else { continue };
        let candidates: Vec<Action> = match kind {
            ActionKind::Move => (0..n).map(Action::Move).collect(),
            ActionKind::Grab => (0..n).map(Action::Grab).collect(),
            ActionKind::Drop => vec![Action::Drop],
            ActionKind::Push => {
                (0..n).flat_map(|object| (0..n).map(move |target| Action::Push { object, target })).collect()
            }
        };
        for action in candidates {
            if let Some(next) = step(env, state, &action) {
                out.push((action, next, cost));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::environment::{EnvironmentSpec, ObjectSpec, StartSpec};
    use crate::world::{Features, Observation, Relation};

    fn trash_env() -> Environment {
        let object = |name: &str, mobility| ObjectSpec { name: name.into(), features: Features::default(), mobility };
        Environment::new(EnvironmentSpec {
            objects: vec![
                object("ObjA", Mobility::Carriable),
                object("Obstacle", Mobility::Fixed),
                object("Trashcan", Mobility::Disposal),
            ],
            start: StartSpec::default(),
        })
        .expect("valid")
    }

    fn run(env: &Environment, actions: &[Action]) -> WorldState {
        actions.iter().fold(env.start().clone(), |s, a| step(env, &s, a).expect("applicable"))
    }

    #[test]
    fn dropping_at_the_bin_removes_the_object() {
        let env = trash_env();
        let end = run(&env, &[Action::Move(0), Action::Grab(0), Action::Move(2), Action::Drop]);
        let seen = Observation::of(&env, &end);
        assert!(seen.get("ObjA").is_none());
        assert_eq!(seen.relation("Trashcan"), Some(Relation::Next));
        assert_eq!(seen.relation("Obstacle"), Some(Relation::Away));
    }

    #[test]
    fn fixed_objects_cannot_be_grabbed_and_moves_need_an_away_target() {
        let env = trash_env();
        let s = run(&env, &[Action::Move(1)]);
        assert!(!applicable(&env, &s, &Action::Grab(1)));
        assert!(!applicable(&env, &s, &Action::Move(1)));
        assert!(!applicable(&env, &s, &Action::Drop));
    }

    #[test]
    fn push_takes_object_and_agent_to_the_target() {
        let env = trash_env();
        let s = run(&env, &[Action::Move(0), Action::Push { object: 0, target: 1 }]);
        let seen = Observation::of(&env, &s);
        assert_eq!(seen.relation("ObjA"), Some(Relation::Next));
        assert_eq!(seen.relation("Obstacle"), Some(Relation::Next));
    }

    #[test]
    fn an_imitator_without_push_never_gets_push_successors() {
        let env = trash_env();
        let s = run(&env, &[Action::Move(0)]);
        let kinds: Vec<_> = successors(&env, &AgentSpec::imitator(), &s).iter().map(|(a, _, _)| a.kind()).collect();
        assert!(!kinds.contains(&ActionKind::Push));
        let kinds: Vec<_> = successors(&env, &AgentSpec::demonstrator(), &s).iter().map(|(a, _, _)| a.kind()).collect();
        assert!(kinds.contains(&ActionKind::Push));
    }
}
