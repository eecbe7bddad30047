//! The household's own types in the terms of its domain file: the built-in relations as the
//! domain's relation values, and the reference simulator's states and actions as facts and
//! domain actions. This is where the words of `domains/household.json` meet the Rust type
//! that still carries them (`Relation`), until it becomes the domain's.

use crate::domain::{ActionId, Domain, FactState, GroundError, GroundWorld};

use super::action::{Action, AgentSpec};
use super::environment::ObjectSpec;
use super::observation::Relation;
use super::reference::{self, Place, PlaceState, Position};

/// The household domain grounded over an environment's objects.
pub fn ground(objects: &[ObjectSpec]) -> Result<GroundWorld, GroundError> {
    let kinds: Vec<&str> = objects.iter().map(|o| o.mobility.as_str()).collect();
    GroundWorld::new(Domain::household().clone(), &kinds)
}

/// A reference state as facts: `at(o, spot)` for every object standing somewhere (the floor
/// for the spot past the last object), `held(o)`, `agent-at(spot)`; a gone object is absent.
pub fn facts(world: &GroundWorld, state: &PlaceState) -> Result<FactState, GroundError> {
    let n = world.n_objects();
    let floor = world.constant("floor").unwrap_or(n);
    let spot = |p: u8| if (p as usize) < n { p as usize } else { floor };
    let mut facts = vec![("agent-at", vec![spot(state.agent.0)])];
    for (object, position) in state.positions.iter().enumerate() {
        match position {
            Position::At(place) => facts.push(("at", vec![object, spot(place.0)])),
            Position::Held => facts.push(("held", vec![object])),
            Position::Gone => {}
        }
    }
    let mut out = world.state(&facts)?;
    for (object, position) in state.positions.iter().enumerate() {
        if *position == Position::Gone {
            out = world.without(&out, object);
        }
    }
    Ok(out)
}

/// A place state as facts of the household over as many objects as it places (their kinds
/// do not change how facts are laid out).
pub fn facts_of(state: &PlaceState) -> Result<FactState, GroundError> {
    let world = GroundWorld::new(Domain::household().clone(), &vec!["fixed"; state.positions.len()])?;
    facts(&world, state)
}

/// Facts of the household over `n` objects in the place form: the inverse of [`facts`].
pub fn places(state: &FactState, n: usize) -> PlaceState {
    let Ok(world) = GroundWorld::new(Domain::household().clone(), &vec!["fixed"; n]) else {
        return PlaceState { agent: Place(n as u8), positions: Vec::new() };
    };
    let domain = world.domain();
    let predicate = |name: &str| domain.predicates.iter().position(|p| p.name == name);
    let (at, agent_at, held) = (predicate("at"), predicate("agent-at"), predicate("held"));
    let spots = n + domain.constants.len();
    let place = |spot: usize| Place(spot.min(n) as u8);
    let agent =
        (0..spots).find(|&p| agent_at.is_some_and(|a| world.holds(state, a, &[p]))).map_or(Place(n as u8), place);
    let positions = (0..n)
        .map(|o| {
            if !world.present(state, o) {
                Position::Gone
            } else if held.is_some_and(|h| world.holds(state, h, &[o])) {
                Position::Held
            } else {
                let spot = (0..spots).find(|&p| at.is_some_and(|a| world.holds(state, a, &[o, p])));
                spot.map_or(Position::Gone, |p| Position::At(place(p)))
            }
        })
        .collect();
    PlaceState { agent, positions }
}

/// A reference action as an action of the household domain.
pub fn action(action: &reference::Action) -> Option<Action> {
    let (name, objects) = action.parts();
    Action::new(Domain::household().action(name)?, &objects)
}

/// An agent's actions as domain actions with the agent's costs, in the domain's order.
pub fn actions(domain: &Domain, agent: &AgentSpec) -> Vec<(ActionId, f64)> {
    let mut out: Vec<(ActionId, f64)> =
        agent.actions().filter_map(|(name, cost)| Some((domain.action(name)?, cost))).collect();
    out.sort_by_key(|(id, _)| *id);
    out
}

/// A relation value of `domain`'s agent relation as the built-in relation of that name:
/// any domain whose agent relation says NEXT, AWAY and HELD is seen the household's way.
pub fn relation(domain: &Domain, value: u8) -> Option<Relation> {
    match domain.relation_values.get(value as usize)?.as_str() {
        "NEXT" => Some(Relation::Next),
        "AWAY" => Some(Relation::Away),
        "HELD" => Some(Relation::Held),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use std::collections::{BTreeSet, VecDeque};

    use super::*;
    use crate::task::catalog::Catalog;
    use crate::world::{Environment, Observation, reference, simulator};

    /// How many states of each world are compared: every catalog world is smaller, and the
    /// test stays quick on any larger one.
    const STATES_PER_WORLD: usize = 5_000;

    /// Compares the reference simulator and the simulator of `domains/household.json` on
    /// every state the reference reaches in `env` by `agent`: the same successors in the same
    /// order, at the same costs, each object seen in the same relation. Returns how many
    /// states were compared.
    fn compare(env: &Environment, agent: &AgentSpec) -> usize {
        let objects = env.objects();
        let start = reference::start(objects, env.start_spec()).expect("a valid start");
        assert_eq!(facts(env.world(), &start).expect("facts"), env.start().facts().clone());
        let mut seen = BTreeSet::from([start.clone()]);
        let mut queue = VecDeque::from([start]);
        let mut compared = 0;
        while let Some(place_state) = queue.pop_front() {
            if compared == STATES_PER_WORLD {
                break;
            }
            compared += 1;
            let state = env.start().with_facts(facts(env.world(), &place_state).expect("a household state"));
            assert_eq!(state.places(), Some(place_state.clone()));
            let observation = Observation::of(env, &state);
            let seen_domain: Vec<Option<Relation>> = objects.iter().map(|o| observation.relation(&o.name)).collect();
            assert_eq!(seen_domain, reference::relations(&place_state), "relations of {place_state:?}");

            let reference = reference::successors(objects, agent, &place_state);
            let expected: Vec<(Action, FactState, f64)> = reference
                .iter()
                .map(|(a, next, cost)| {
                    (action(a).expect("a household action"), facts(env.world(), next).expect("a state"), *cost)
                })
                .collect();
            let domain: Vec<(Action, FactState, f64)> = simulator::successors(env, agent, &state)
                .into_iter()
                .map(|(a, next, cost)| (a, next.facts().clone(), cost))
                .collect();
            assert_eq!(domain, expected, "successors of {place_state:?}");
            for (taken, next, _) in reference {
                let taken = action(&taken).expect("a household action");
                assert!(simulator::applicable(env, &state, &taken));
                let stepped = simulator::step(env, &state, &taken).map(|s| s.facts().clone());
                assert_eq!(stepped, Some(facts(env.world(), &next).expect("a state")), "step {taken:?}");
                if seen.insert(next.clone()) {
                    queue.push_back(next);
                }
            }
        }
        compared
    }

    #[test]
    fn the_household_file_is_the_built_in_simulator_on_every_catalog_world() {
        let mut worlds: Vec<&Environment> = Vec::new();
        for task in Catalog::builtin().tasks() {
            if !worlds.contains(&&task.environment) {
                worlds.push(&task.environment);
            }
        }
        let mut compared = 0;
        for env in &worlds {
            compared += compare(env, &AgentSpec::imitator());
            compared += compare(env, &AgentSpec::demonstrator());
        }
        // A guard against a comparison that silently compares nothing.
        assert!(worlds.len() > 20 && compared > 1_000, "{} worlds, {compared} states", worlds.len());
    }

    #[test]
    fn a_world_that_starts_on_the_floor_holding_something_compares_too() {
        // No catalog start puts anything on the open floor: start there, holding a carriable,
        // beside two bins and two look-alikes, so drops to the floor and into either bin occur.
        let env: Environment = serde_json::from_value(serde_json::json!({
            "objects": [
                {"name": "A", "features": {"color": "GREEN"}, "mobility": "carriable"},
                {"name": "B", "features": {"color": "GREEN"}, "mobility": "carriable"},
                {"name": "Bin1", "features": {"color": "BLACK"}, "mobility": "disposal"},
                {"name": "Bin2", "features": {"color": "BLACK"}, "mobility": "disposal"},
                {"name": "Shelf", "features": {"color": "BROWN"}, "mobility": "fixed"}
            ],
            "start": {"holding": "A", "beside": {"B": "Shelf"}}
        }))
        .expect("a valid environment");
        assert!(compare(&env, &AgentSpec::demonstrator()) > 100);
        assert!(compare(&env, &AgentSpec::imitator()) > 50);
    }
}
