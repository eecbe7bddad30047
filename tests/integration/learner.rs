//! The learner, through its public API, in two situations the experiments ran into.
//!
//! * A conflict the report's rule cannot get past: in the toy world, the first better
//!   toy-collection policy (walk to the toy and pick it up) lowers the distance of holding
//!   the toy where the demonstration shows it in the corner, and that makes simple-12 (push
//!   the toy into the corner) pick the toy up and stop, which earns less than doing nothing.
//!   A trade lets the toy task improve at simple-12's expense.
//! * A network whose units have all saturated has no gradient: without fresh weights every
//!   later retraining stops before its first epoch and the learner never improves again.
//! * Pushing the toy into the corner: the demonstrator pushes, the imitator must grab, move
//!   and drop. Per-pair exploration noise almost never proposes that sequence; weighing each
//!   observed state's distances by its own factor does. Where a second object stands beside
//!   the toy (simple-14) the previous release's input could not tell two pairs of the push
//!   apart; today's can.

use imitate::learning::{Learner, LearningConfig};
use imitate::task::Task;
use imitate::task::catalog::Catalog;
use imitate::world::AgentSpec;

fn tasks() -> Vec<Task> {
    let catalog = Catalog::builtin();
    ["simple-09", "simple-10", "simple-11", "simple-12", "simple-13", "simple-14", "toy-blue"]
        .iter()
        .map(|id| catalog.get(id).expect("catalog task").clone())
        .collect()
}

/// Takes the tasks in turn for `steps` steps, exploring as the report does.
fn practise(trade: bool, steps: usize) -> Learner {
    let config = LearningConfig { trade, observed_weight_spread: 0.0, ..LearningConfig::default() };
    let mut learner = Learner::new(AgentSpec::imitator(), config, 3).expect("valid configuration");
    let tasks = tasks();
    for step in 0..steps {
        learner.step(&tasks[step % tasks.len()]).expect("step");
    }
    learner
}

/// What the network's greedy policy earns on each learned task, with the recorded best.
fn yielded_and_recorded(learner: &mut Learner) -> Vec<(String, f64, f64)> {
    let learned: Vec<(Task, f64)> = learner.learned().map(|l| (l.task.clone(), l.reward)).collect();
    learned
        .into_iter()
        .map(|(task, best)| {
            let plan = learner.policy(&task).expect("plan");
            let reward = learner.reward_of(&task, &plan.actions).expect("execute");
            (task.id, reward, best)
        })
        .collect()
}

#[test]
fn a_trade_lets_a_task_improve_at_the_expense_of_one_that_earned_nothing() {
    let mut without = practise(false, 1400);
    let mut with = practise(true, 1400);
    assert_eq!(without.counters().trades, 0);
    assert!(with.counters().trades >= 1, "{:?}", with.counters());
    let best = |learner: &Learner, id: &str| learner.learned().find(|l| l.task.id == id).map(|l| l.reward);
    let toy_without = best(&without, "toy-blue").expect("practised");
    let toy_with = best(&with, "toy-blue").expect("practised");
    assert!(toy_with > toy_without, "toy-blue: {toy_with} with trades, {toy_without} without");
    // Either way the recorded bests are what the network does: a trade lowers the best of
    // the task it costs to what that task now earns, rather than leaving a stale record.
    for learner in [&mut without, &mut with] {
        for (id, yielded, recorded) in yielded_and_recorded(learner) {
            assert!(yielded + 1e-9 >= recorded, "{id}: the network earns {yielded}, the record says {recorded}");
        }
    }
}

#[test]
fn a_saturated_network_is_retrained_from_fresh_weights() {
    use imitate::distance::HandCodedDistance;
    use imitate::learning::derivation::policy_path;
    use imitate::learning::{Begun, Counters, LearnerMemory, RewardSource};
    use imitate::network::{Differentiable, DistanceNetwork, Mlp};
    use imitate::planner::{Imitation, PlannerConfig};
    use rand::SeedableRng;

    let config = LearningConfig::default();
    let encoder = config.encoder().expect("valid");
    // Output weights 0 and a far negative output bias: softplus is flat there, so every
    // gradient is 0 and SCG stops before its first epoch.
    let mut mlp = Mlp::new(encoder.width(), config.hidden_units, &mut rand_chacha::ChaCha8Rng::seed_from_u64(1))
        .expect("valid sizes");
    let mut parameters = mlp.parameters();
    let n = parameters.len();
    let hidden = config.hidden_units;
    parameters.rows_mut(n - 1 - hidden, hidden).fill(0.0);
    parameters[n - 1] = -1000.0;
    mlp.set_parameters(&parameters).expect("same length");
    let saturated = DistanceNetwork::new(encoder, mlp.into()).expect("matching widths");
    let memory = LearnerMemory {
        version: 0,
        network: saturated,
        targets: vec![],
        learned: vec![],
        rewards: vec![],
        failed_attempts: vec![],
        counters: Counters::default(),
    };
    let agent = AgentSpec::imitator();
    let mut learner =
        Learner::restore(agent.clone(), config, 5, memory, RewardSource::Simulator).expect("valid configuration");

    // Learn simple-02 (grab the paper) from the hand-coded policy.
    let task = Catalog::builtin().get("simple-02").expect("catalog task").clone();
    let plan = Imitation::new(&task, &agent)
        .expect("capable")
        .plan(&HandCodedDistance::new(), &PlannerConfig::default())
        .expect("plan");
    let reward = task.execute(&agent, &plan.actions).expect("execute").score.reward;
    let Begun::Started(mut improvement) =
        learner.begin_improvement(&task, reward, policy_path(&plan.search), true).expect("derive")
    else {
        panic!("the saturated network yields nothing useful, so there is something to learn");
    };
    let verified = learner.complete(&mut improvement).expect("retrain");
    assert!(learner.counters().restarts >= 1, "{:?}", learner.counters());
    assert!(verified, "{:?}", improvement.run());
    assert!(improvement.retrained(), "{:?}", improvement.run());
    learner.conclude(improvement, verified);
}

#[test]
fn weighing_the_observed_states_finds_and_keeps_the_push_that_per_pair_noise_misses() {
    let push = Catalog::builtin().get("simple-12").expect("catalog task").clone();
    let tasks: Vec<Task> = Catalog::builtin().tasks().iter().filter(|t| t.id.starts_with("simple-")).cloned().collect();
    let push_reward = |spread: f64| {
        let config = LearningConfig { observed_weight_spread: spread, ..LearningConfig::default() };
        let mut learner = Learner::new(AgentSpec::imitator(), config, 5).expect("valid configuration");
        // 50 rounds of the 27 simple tasks, learner seed 5. (The previous release's input
        // measured it over seeds 1–8: the weights found the push and kept it in all 8,
        // per-pair noise alone in none.)
        for step in 0..50 * tasks.len() {
            learner.step(&tasks[step % tasks.len()]).expect("step");
        }
        let plan = learner.policy(&push).expect("plan");
        let yielded = learner.reward_of(&push, &plan.actions).expect("execute");
        (yielded, plan.actions.len())
    };
    // Grab the toy, move to the corner, drop it: 20 for the toy in the corner, 16 in actions.
    let (with_weights, actions) = push_reward(LearningConfig::default().observed_weight_spread);
    assert_eq!((with_weights, actions), (4.0, 3), "the network's policy for simple-12 is the push");
    let (without, _) = push_reward(0.0);
    assert!(without < 4.0, "per-pair noise alone found the push ({without}); the weights are not what found it");
}

#[test]
fn the_input_tells_simple_14s_carried_toy_from_its_grabbed_toy() {
    use imitate::planner::{Imitation, StatePairSpace};
    use imitate::world::{NamedAction, WorldState};
    let task = Catalog::builtin().get("simple-14").expect("catalog task").clone();
    let agent = AgentSpec::imitator();
    let imitation = Imitation::new(&task, &agent).expect("imitable");
    let (space, env) = (imitation.space(), &task.environment);
    let after = |state: &WorldState, action: &str| {
        let action: NamedAction = serde_json::from_str(action).expect("an action");
        let action = action.resolve(env).expect("an object of the world");
        let mut next = Vec::new();
        space.successors(state, &mut next);
        next.into_iter().find(|(a, _, _)| *a == action).expect("available here").1
    };
    let grabbed = after(&space.start(), r#"{"grab": "Toy"}"#);
    let carried = after(&grabbed, r#"{"move": "ToyCorner"}"#);
    let observed = task.demonstration.scenes();
    let encoder = LearningConfig::default().encoder().expect("valid");
    let encode = |j: usize, state: &WorldState| encoder.encode(&observed[j], &task.internal_scene(state));
    // Carried to the corner but matched to the first observed state, and just grabbed but
    // matched to the last: the previous release's input (relation pairs of the objects
    // named alike) encoded the two alike, so A* on any distance found grab alone 11 cheaper
    // than grab, move and drop. Comparing every object with every other tells them apart.
    assert_ne!(encode(0, &carried), encode(1, &grabbed));
}

/// A better policy whose learning fails is tried again on the next network version, then
/// only after twice as many versions each time: the counters show it as a known failure.
#[test]
fn a_policy_that_keeps_failing_waits_longer_each_time() {
    use imitate::learning::{FailedAttempt, LearnerMemory, RewardSource};
    let catalog = Catalog::builtin();
    let task = catalog.get("simple-01").expect("catalog task").clone();
    let fresh = Learner::new(AgentSpec::imitator(), LearningConfig::default(), 1).expect("valid configuration");
    let explored = {
        let mut probe = Learner::new(AgentSpec::imitator(), LearningConfig::default(), 1).expect("valid");
        let plan = probe.policy(&task).expect("plan");
        (plan.actions.clone(), imitate::learning::derivation::policy_path(&plan.search))
    };
    let memory = |version: u64, failed_at: &[u64]| LearnerMemory {
        version,
        network: fresh.network().clone(),
        targets: vec![],
        learned: vec![],
        rewards: vec![],
        failed_attempts: failed_at
            .iter()
            .map(|&v| FailedAttempt { task_id: task.id.clone(), actions: explored.0.clone(), version: v })
            .collect(),
        counters: Default::default(),
    };
    let begins = |version: u64, failed_at: &[u64]| {
        let mut learner = Learner::restore(
            AgentSpec::imitator(),
            LearningConfig::default(),
            1,
            memory(version, failed_at),
            RewardSource::Simulator,
        )
        .expect("restore");
        let begun = learner.begin_improvement(&task, 1_000.0, explored.1.clone(), true).expect("begin");
        !matches!(begun, imitate::learning::Begun::KnownFailure)
    };
    // Once at version 4: not again at 4, again at 5.
    assert!(!begins(4, &[4]));
    assert!(begins(5, &[4]));
    // Three times, last at 6: not before 6 + 4.
    assert!(!begins(9, &[2, 4, 6]));
    assert!(begins(10, &[2, 4, 6]));
}
