//! Planning with A*: time per search and nodes expanded per second, on two complex
//! instances of the catalog and on trash cleaning with 3 to 8 objects (an obstacle, a bin and
//! 1 to 6 pieces of GREEN trash of different textures, all cleaned in the demonstration),
//! with the hand-coded distance. Beyond three objects the exhaustive best-reward search
//! gives up (more than 100,000 reachable states from 6 objects on) and A* plans anyway.
//!
//! The `successors` group measures successor generation alone: the household as it was
//! written in Rust beside the simulator of `domains/household.json`, on the same states.
//!
//! `cargo bench --bench planner`. Criterion's "thrpt" line is expanded nodes per second; the
//! benchmark names carry the nodes expanded and the reward earned.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::collections::HashSet;
use std::hint::black_box;

use imitate::distance::{HandCodedDistance, RandomDistance};
use imitate::planner::{Imitation, PlannerConfig};
use imitate::task::Task;
use imitate::task::catalog::Catalog;
use imitate::world::reference::{self, PlaceState};
use imitate::world::{AgentSpec, WorldState, household, simulator};

#[path = "common/worlds.rs"]
mod worlds;
use worlds::trash_task;

fn plan_many_objects(c: &mut Criterion) {
    let agent = AgentSpec::imitator();
    let config = PlannerConfig::default();
    let distance = HandCodedDistance::new();
    let mut group = c.benchmark_group("objects");
    group.sample_size(10);
    for pieces in 1..=6 {
        let task = trash_task(pieces);
        let imitation = Imitation::new(&task, &agent).expect("capable or too large to check");
        let plan = imitation.plan(&distance, &config).expect("plans");
        let reward = task.execute(&agent, &plan.actions).expect("executes").score.reward;
        let expanded = plan.search.expanded;
        group.throughput(Throughput::Elements(expanded as u64));
        group.bench_function(format!("{} objects ({expanded} nodes, reward {reward})", pieces + 2), |b| {
            b.iter(|| imitation.plan(black_box(&distance), &config).expect("plans"))
        });
    }
    group.finish();
}

fn plan_complex(c: &mut Criterion) {
    let catalog = Catalog::builtin();
    let agent = AgentSpec::imitator();
    let config = PlannerConfig::default();
    let mut group = c.benchmark_group("plan");
    for id in ["futon-cotton", "new-double-trash"] {
        let task = catalog.get(id).expect("in catalog");
        let imitation = Imitation::new(task, &agent).expect("capable");
        for (name, distance) in [
            ("hand-coded", Box::new(HandCodedDistance::new()) as Box<dyn imitate::distance::DistanceFunction>),
            ("random", Box::new(RandomDistance::new(1))),
        ] {
            let expanded = imitation.plan(distance.as_ref(), &config).expect("plans").search.expanded;
            group.throughput(Throughput::Elements(expanded as u64));
            group.bench_function(format!("{id}/{name} ({expanded} nodes)"), |b| {
                b.iter(|| imitation.plan(black_box(distance.as_ref()), &config).expect("plans"))
            });
        }
    }
    group.finish();
}

/// Every state `agent` can reach in `task`'s world under the reference simulator, up to
/// `limit`.
fn reachable(task: &Task, agent: &AgentSpec, limit: usize) -> Vec<PlaceState> {
    let env = &task.environment;
    let start = reference::start(env.objects(), env.start_spec()).expect("a valid start");
    let mut states = vec![start.clone()];
    let mut seen: HashSet<PlaceState> = HashSet::from([start]);
    let mut i = 0;
    while i < states.len() && states.len() < limit {
        for (_, next, _) in reference::successors(env.objects(), agent, &states[i]) {
            if seen.insert(next.clone()) {
                states.push(next);
            }
        }
        i += 1;
    }
    states
}

/// Successor generation: the household as it was written in Rust (`world::reference`) beside
/// the simulator the planner runs, which interprets `domains/household.json`, over every
/// reachable state of a world (issue 19: planning on the domain file must be no slower). The
/// names carry the states and successors per pass.
fn successors_household(c: &mut Criterion) {
    let mut group = c.benchmark_group("successors");
    let agent = AgentSpec::demonstrator();
    for task in [trash_task(4), Catalog::builtin().get("new-double-trash").expect("in catalog").clone()] {
        let env = &task.environment;
        let objects = env.objects();
        let places = reachable(&task, &agent, 20_000);
        let states: Vec<WorldState> =
            places.iter().map(|s| env.start().with_facts(household::facts(env.world(), s).expect("a state"))).collect();
        let count: usize = places.iter().map(|s| reference::successors(objects, &agent, s).len()).sum();
        let label = format!("{} ({} states, {count} successors)", task.id, places.len());
        group.throughput(Throughput::Elements(places.len() as u64));
        group.bench_function(format!("reference/{label}"), |b| {
            b.iter(|| places.iter().map(|s| reference::successors(objects, &agent, black_box(s)).len()).sum::<usize>())
        });
        group.bench_function(format!("household.json/{label}"), |b| {
            b.iter(|| states.iter().map(|s| simulator::successors(env, &agent, black_box(s)).len()).sum::<usize>())
        });
    }
    group.finish();
}

criterion_group!(benches, plan_complex, plan_many_objects, successors_household);
criterion_main!(benches);
