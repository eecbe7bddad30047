//! The scripted demonstrator: it runs its own actions (PUSH included) in its own environment
//! and records only what an observer sees, one observed state per action.

use crate::world::{AgentSpec, Environment, NamedAction, Observation, simulator};

/// The observed states of a demonstrator run: the start, then one state after each action.
///
/// An action that names an unknown object or cannot be taken is an error
/// `(action index, action as written, problem)`.
pub fn demonstrate(env: &Environment, actions: &[NamedAction]) -> Result<Vec<Observation>, (usize, String, String)> {
    let demonstrator = AgentSpec::demonstrator_in(env.world().domain());
    let mut state = env.start().clone();
    let mut observed = vec![Observation::of(env, &state)];
    for (step, named) in actions.iter().enumerate() {
        let action = named.resolve(env).map_err(|problem| (step, named.to_string(), problem))?;
        if !demonstrator.has(&named.name) {
            return Err((step, named.to_string(), "is not an action of the demonstrator".into()));
        }
        state = simulator::step(env, &state, &action).ok_or_else(|| {
            let why = simulator::why_not(env, &state, &action).map_or_else(String::new, |why| format!(": {why}"));
            (step, named.to_string(), format!("cannot be taken in the state reached so far{why}"))
        })?;
        observed.push(Observation::of(env, &state));
    }
    Ok(observed)
}
