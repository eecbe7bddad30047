//! How planning scales with the world (issue 19): one A* search per task of 3 to 12 objects
//! in the household (trash cleaning: a bin, an obstacle and 1 to 10 pieces of GREEN trash,
//! every one cleaned in the demonstration) and in the kitchen (a cupboard, a shelf, a
//! counter and 1 to 9 mugs on the counter, every one slid into the cupboard), with the
//! hand-coded distance (informed) and a random one (what an untrained network is like).
//! Prints, per search, the nodes expanded and generated (kept), the time, and the reward of the
//! plan executed, and beside it the capability check that comes before a task's first plan
//! (its reachable states and time); a search that passes its time limit or node budget says
//! so, and the larger worlds of its series are not tried.
//!
//! `cargo bench --bench planning_scale` (`IMITATE_SCALE_SECS`: the time limit of one search,
//! 20 s by default). A command that prints its figures, not a criterion benchmark: one
//! search of a 10-object world takes seconds.

use std::sync::Arc;
use std::time::{Duration, Instant};

use imitate::distance::{DistanceFunction, HandCodedDistance, RandomDistance};
use imitate::domain::Domain;
use imitate::planner::{Imitation, PlannerConfig, Stop};
use imitate::task::best::{MAX_STATES, best_reward};
use imitate::task::{Task, TaskSpec};
use imitate::world::AgentSpec;
use serde_json::{Value, json};

#[path = "common/worlds.rs"]
mod worlds;
use worlds::trash_task as household;

const COLORS: [&str; 9] = ["RED", "BLUE", "GREEN", "YELLOW", "BLACK", "WHITE", "ORANGE", "PINK", "PURPLE"];

/// The kitchen with `mugs` mugs on the counter, each slid into the cupboard.
fn kitchen(domain: &Arc<Domain>, mugs: usize) -> Task {
    let mut objects = vec![
        json!({"name": "Cupboard", "features": {"color": "BROWN", "texture": "WOOD"}, "kind": "container"}),
        json!({"name": "Shelf", "features": {"color": "WHITE", "texture": "METAL"}, "kind": "surface"}),
        json!({"name": "Counter", "features": {"color": "GREY", "texture": "STONE"}, "kind": "surface"}),
    ];
    let mut facts: Vec<Value> = ["Cupboard", "Shelf", "Counter"].iter().map(|o| json!(["at", o, o])).collect();
    facts.push(json!(["agent-at", "Counter"]));
    let mut script = Vec::new();
    for (i, color) in COLORS.iter().take(mugs).enumerate() {
        let name = format!("Mug{i}");
        objects.push(json!({"name": name, "features": {"color": color, "texture": "CERAMIC"}, "kind": "item"}));
        facts.extend([json!(["at", name, "Counter"]), json!(["on", name, "Counter"])]);
        if i > 0 {
            script.push(json!({"move": "Counter"}));
        }
        script.push(json!({"slide-into": [name, "Cupboard"]}));
    }
    let world = json!({"objects": objects, "start": {"facts": facts}});
    let spec = json!({
        "id": format!("kitchen-{}-objects", mugs + 3),
        "demonstration": {"scripted": {"environment": world, "actions": script}},
        "environment": world,
        "reward": {"score": {"rule": "state-match", "per_state": 20}},
    });
    let spec: TaskSpec = serde_json::from_value(spec).expect("a task file");
    spec.build_in(domain).expect("a valid task")
}

/// The capability check that comes before a task's first plan (the service's, at
/// `POST /v1/tasks` and at a learner's first episode of the task): an exhaustive search of
/// what the agent can reach, bounded by `task::best::MAX_STATES`; its states and time.
fn check(task: &Task, agent: &AgentSpec) -> String {
    let started = Instant::now();
    let found = best_reward(task, agent);
    let secs = started.elapsed().as_secs_f64();
    match found {
        Ok(best) => format!("{} states, {secs:.3} s", best.reachable_states),
        Err(_) => format!("> {MAX_STATES} states, {secs:.3} s"),
    }
}

/// One search, printed as a row; whether it planned within its limits.
fn row(
    domain: &str,
    task: &Task,
    agent: &AgentSpec,
    distance: &dyn DistanceFunction,
    name: &str,
    limit: Duration,
) -> bool {
    let imitation = Imitation::checked(task, agent, None);
    let check = check(task, agent);
    let started = Instant::now();
    let planned =
        imitation.plan_until(distance, &PlannerConfig::default(), &Stop::never().with_deadline(started + limit));
    let elapsed = started.elapsed();
    match planned {
        Ok(plan) => {
            let reward = task.execute(agent, &plan.actions).map(|e| e.score.reward).unwrap_or(f64::NAN);
            println!(
                "{domain:<9} {:>7} {name:<10} {:>9} {:>10} {:>10.3} s {:>8.1} {:>8}  {check}",
                task.n_objects(),
                plan.search.expanded,
                plan.search.nodes.len(),
                elapsed.as_secs_f64(),
                reward,
                plan.actions.len()
            );
            true
        }
        Err(e) => {
            println!(
                "{domain:<9} {:>7} {name:<10} gave up after {:.3} s: {e}; capability check {check}",
                task.n_objects(),
                elapsed.as_secs_f64()
            );
            false
        }
    }
}

fn main() {
    // `cargo bench` passes `--bench`; nothing else is taken.
    let secs: f64 = std::env::var("IMITATE_SCALE_SECS").ok().and_then(|s| s.parse().ok()).unwrap_or(20.0);
    let limit = Duration::from_secs_f64(secs);
    let kitchen_domain =
        Arc::new(Domain::parse(include_str!("../domains/kitchen.json")).expect("the kitchen domain file"));
    let hand_kitchen = HandCodedDistance::for_domain(&kitchen_domain).expect("the kitchen's hand-coded rules");
    let hand = HandCodedDistance::new();
    let random = RandomDistance::new(1);
    println!("one A* search per world, time limit {secs} s, default node budget");
    println!("domain    objects distance    expanded      nodes       time   reward  actions  capability check");
    let household_agent = AgentSpec::imitator();
    let kitchen_agent = AgentSpec::imitator_in(&kitchen_domain);
    for (name, distance) in [("hand-coded", &hand as &dyn DistanceFunction), ("random", &random)] {
        for pieces in 1..=10 {
            if !row("household", &household(pieces), &household_agent, distance, name, limit) {
                break;
            }
        }
    }
    for (name, distance) in [("hand-coded", &hand_kitchen as &dyn DistanceFunction), ("random", &random)] {
        for mugs in 1..=9 {
            if !row("kitchen", &kitchen(&kitchen_domain, mugs), &kitchen_agent, distance, name, limit) {
                break;
            }
        }
    }
}
