//! The simulator: which actions apply in a state and what they do, as the environment's
//! domain says (`domains/household.json` for the household world of §5.1.2; its rules are
//! summarised in [`super::reference`], the Rust form it replaced and is tested against).

use crate::domain::GroundAction;

use super::action::{Action, AgentSpec};
use super::environment::{Environment, WorldState};
use super::household;

/// Whether `action` can be taken in `state`.
pub fn applicable(env: &Environment, state: &WorldState, action: &Action) -> bool {
    step(env, state, action).is_some()
}

/// The state after taking `action` in `state`, or `None` if the action does not apply.
pub fn step(env: &Environment, state: &WorldState, action: &Action) -> Option<WorldState> {
    let ground = GroundAction { action: action.schema(), args: action.objects().collect() };
    env.world().apply(state.facts(), &ground).map(|next| state.with_facts(next))
}

/// Why `action` cannot be taken in `state` (a parameter of the wrong kind, or the first
/// precondition that fails); `None` when it can.
pub fn why_not(env: &Environment, state: &WorldState, action: &Action) -> Option<String> {
    let ground = GroundAction { action: action.schema(), args: action.objects().collect() };
    env.world().why_not(state.facts(), &ground)
}

/// Every action the agent can take in `state`, each with its successor state and cost, in a
/// fixed order (the domain's actions in its file's order, then by object index), so that
/// searches over them are deterministic.
pub fn successors(env: &Environment, agent: &AgentSpec, state: &WorldState) -> Vec<(Action, WorldState, f64)> {
    let mut out = Vec::new();
    env.world().successors(&household::actions(env.world().domain(), agent), state.facts(), &mut out);
    let household = state.is_household();
    out.into_iter()
        .filter_map(|(action, next, cost)| {
            Some((Action::new(action.action, &action.args)?.of_household(household), state.with_facts(next), cost))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::environment::{EnvironmentSpec, ObjectSpec, StartSpec};
    use crate::world::reference::Action as R;
    use crate::world::{Features, Observation, Relation};

    fn trash_env() -> Environment {
        let object = |name: &str, mobility: &str| ObjectSpec {
            name: name.into(),
            features: Features::default(),
            mobility: mobility.into(),
        };
        Environment::new(EnvironmentSpec {
            objects: vec![object("ObjA", "carriable"), object("Obstacle", "fixed"), object("Trashcan", "disposal")],
            start: StartSpec::default(),
        })
        .expect("valid")
    }

    fn act(action: R) -> Action {
        household::action(&action).expect("a household action")
    }

    fn run(env: &Environment, actions: &[R]) -> WorldState {
        actions.iter().fold(env.start().clone(), |s, a| step(env, &s, &act(*a)).expect("applicable"))
    }

    #[test]
    fn dropping_at_the_bin_removes_the_object() {
        let env = trash_env();
        let end = run(&env, &[R::Move(0), R::Grab(0), R::Move(2), R::Drop]);
        let seen = Observation::of(&env, &end);
        assert!(seen.get("ObjA").is_none());
        assert_eq!(seen.relation("Trashcan"), Some(Relation::Next));
        assert_eq!(seen.relation("Obstacle"), Some(Relation::Away));
    }

    #[test]
    fn fixed_objects_cannot_be_grabbed_and_moves_need_an_away_target() {
        let env = trash_env();
        let s = run(&env, &[R::Move(1)]);
        assert!(!applicable(&env, &s, &act(R::Grab(1))));
        assert!(!applicable(&env, &s, &act(R::Move(1))));
        assert!(!applicable(&env, &s, &act(R::Drop)));
    }

    #[test]
    fn push_takes_object_and_agent_to_the_target() {
        let env = trash_env();
        let s = run(&env, &[R::Move(0), R::Push { object: 0, target: 1 }]);
        let seen = Observation::of(&env, &s);
        assert_eq!(seen.relation("ObjA"), Some(Relation::Next));
        assert_eq!(seen.relation("Obstacle"), Some(Relation::Next));
    }

    #[test]
    fn an_imitator_without_push_never_gets_push_successors() {
        let env = trash_env();
        let s = run(&env, &[R::Move(0)]);
        let domain = env.world().domain();
        let names = |agent: &AgentSpec| -> Vec<String> {
            successors(&env, agent, &s).iter().map(|(a, _, _)| a.name(domain).to_owned()).collect()
        };
        assert!(!names(&AgentSpec::imitator()).contains(&"push".to_owned()));
        assert!(names(&AgentSpec::demonstrator()).contains(&"push".to_owned()));
    }
}
