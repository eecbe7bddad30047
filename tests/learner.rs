//! The learner on the conflict the report's rule cannot get past: in the toy world, the
//! first better toy-collection policy (walk to the toy and pick it up) lowers the distance
//! of holding the toy where the demonstration shows it in the corner, and that makes
//! simple-12 (push the toy into the corner) pick the toy up and stop, which earns less than
//! doing nothing. A trade lets the toy task improve at simple-12's expense.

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

/// Alternates the two tasks for `steps` steps.
fn practise(trade: bool, steps: usize) -> Learner {
    let config = LearningConfig { trade, ..LearningConfig::default() };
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
