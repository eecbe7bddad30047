//! Planning one complex instance with A*: time per search and nodes expanded per second.
//!
//! `cargo bench --bench planner`. Criterion's "thrpt" line is expanded nodes per second.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;

use imitate::distance::{HandCodedDistance, RandomDistance};
use imitate::planner::{Imitation, PlannerConfig};
use imitate::task::catalog::Catalog;
use imitate::world::AgentSpec;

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

criterion_group!(benches, plan_complex);
criterion_main!(benches);
