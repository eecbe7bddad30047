//! The built-in household simulator's states in the household domain's terms.
//!
//! The planner still runs [`crate::world::simulator`]; until it runs on domains, this is how
//! tests and benchmarks show that `domains/household.json` says the same thing: the same
//! successors, in the same order, at the same costs, seen the same way.

use super::check::{ActionId, Domain};
use super::ground::{FactState, GroundAction, GroundError, GroundWorld};
use crate::world::{Action, AgentSpec, Environment, Mobility, Position, Relation, WorldState};

/// The household domain grounded over an environment's objects.
pub fn ground(env: &Environment) -> Result<GroundWorld<'static>, GroundError> {
    let kinds: Vec<&str> = env.objects().iter().map(|o| kind(o.mobility)).collect();
    GroundWorld::new(Domain::household(), &kinds)
}

/// The domain's kind for a built-in mobility.
pub fn kind(mobility: Mobility) -> &'static str {
    match mobility {
        Mobility::Fixed => "fixed",
        Mobility::Carriable => "carriable",
        Mobility::Disposal => "disposal",
    }
}

/// A built-in state as facts: `at(o, spot)` for every object standing somewhere (the floor
/// for the spot past the last object), `held(o)`, `agent-at(spot)`; a gone object is absent.
pub fn state(world: &GroundWorld<'_>, state: &WorldState) -> Result<FactState, GroundError> {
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
    let mut facts_state = world.state(&facts)?;
    for (object, position) in state.positions.iter().enumerate() {
        if *position == Position::Gone {
            facts_state = world.without(&facts_state, object);
        }
    }
    Ok(facts_state)
}

/// A built-in action as a grounded action of the household domain.
pub fn action(action: &Action) -> Option<GroundAction> {
    let domain = Domain::household();
    let (name, args) = match *action {
        Action::Move(t) => ("move", vec![t]),
        Action::Grab(o) => ("grab", vec![o]),
        Action::Drop => ("drop", vec![]),
        Action::Push { object, target } => ("push", vec![object, target]),
    };
    Some(GroundAction { action: domain.action(name)?, args })
}

/// An agent's actions as domain actions with the agent's costs, in the domain's order.
pub fn actions(agent: &AgentSpec) -> Vec<(ActionId, f64)> {
    let domain = Domain::household();
    let mut out: Vec<(ActionId, f64)> =
        agent.kinds().filter_map(|kind| Some((domain.action(kind.name())?, agent.cost(kind)?))).collect();
    out.sort_by_key(|(id, _)| *id);
    out
}

/// A domain relation value as a built-in relation.
pub fn relation(value: u8) -> Option<Relation> {
    match Domain::household().relation_values.get(value as usize)?.as_str() {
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
    use crate::world::{Observation, simulator};

    /// How many states of each world are compared: every catalog world is smaller, and the
    /// test stays quick on any larger one.
    const STATES_PER_WORLD: usize = 5_000;

    /// Compares the built-in simulator and `domains/household.json` on every state reachable
    /// in `env` by `agent`: the same successors in the same order, at the same costs, each
    /// object seen in the same relation. Returns how many states were compared.
    fn compare(env: &Environment, agent: &AgentSpec) -> usize {
        let world = ground(env).expect("every built-in mobility is a household kind");
        let actions = actions(agent);
        let mut seen = BTreeSet::from([env.start().clone()]);
        let mut queue = VecDeque::from([env.start().clone()]);
        let mut compared = 0;
        let mut out = Vec::new();
        while let Some(built_in) = queue.pop_front() {
            if compared == STATES_PER_WORLD {
                break;
            }
            compared += 1;
            let facts = state(&world, &built_in).expect("a household state");
            let seen_built_in: Vec<Option<Relation>> = {
                let observation = Observation::of(env, &built_in);
                env.objects().iter().map(|o| observation.relation(&o.name)).collect()
            };
            let seen_domain: Vec<Option<Relation>> =
                world.relations(&facts).into_iter().map(|v| v.and_then(relation)).collect();
            assert_eq!(seen_domain, seen_built_in, "relations of {built_in:?}");

            let expected: Vec<(GroundAction, FactState, f64)> = simulator::successors(env, agent, &built_in)
                .into_iter()
                .map(|(a, next, cost)| {
                    (action(&a).expect("a household action"), state(&world, &next).expect("a state"), cost)
                })
                .collect();
            out.clear();
            world.successors(&actions, &facts, &mut out);
            assert_eq!(out, expected, "successors of {built_in:?}");
            for (_, next, _) in simulator::successors(env, agent, &built_in) {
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
