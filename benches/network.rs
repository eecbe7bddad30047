//! The distance network at the size the household tasks need: forward passes per second
//! (one state pair, and a successor set of 64 as A* asks for it) and SCG epochs per second on
//! 5,000 examples, for an MLP (297 inputs: the assigned comparison bins of two attributes, 20 hidden
//! units) and an RBF network with 20 centres; the MLP also on 1,000 examples, the size of an
//! early curriculum step. The examples are real pair encodings of random three-object scenes
//! (a dozen or so ones in 297), the sparsity that MLP training exploits, and the targets are
//! the hand-coded distance of each pair.
//!
//! `cargo bench --bench network`. Criterion's "thrpt" line is state pairs per second for the
//! forward passes and epochs per second for training; medians are in
//! `target/criterion/<group>/<bench>/new/estimates.json`.

use std::hint::black_box;

use criterion::{BatchSize, Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::DVector;
use rand::{Rng, RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use imitate::distance::{DistanceFunction, HandCodedDistance};
use imitate::network::{
    Dataset, DistanceNetwork, Mlp, Model, NoObserver, PairEncoder, Rbf, RbfConfig, Scg, ScgConfig, StopConditions,
    train,
};
use imitate::world::{Features, Relation, Scene, SceneObject};

const N_EXAMPLES: usize = 5_000;
const N_EXAMPLES_SMALL: usize = 1_000;
const N_HIDDEN: usize = 20;
const BATCH: usize = 64;
const EPOCHS_PER_ITERATION: u64 = 10;

/// A random scene of up to three objects, with now and then a colour nobody declared.
fn random_scene(rng: &mut impl Rng) -> Scene {
    const COLORS: [&str; 8] = ["RED", "BLUE", "GREEN", "YELLOW", "BLACK", "BROWN", "WHITE", "PURPLE"];
    const TEXTURES: [&str; 5] = ["METAL", "PAPER", "COTTON", "WOOD", "GLASS"];
    let held = rng.random_range(0..4);
    let mut objects = Vec::new();
    for i in 0..3 {
        if rng.random_bool(0.1) {
            continue;
        }
        let relation = if i == held {
            Relation::Held
        } else if rng.random_bool(0.5) {
            Relation::Next
        } else {
            Relation::Away
        };
        let features = Features::new([
            ("color", COLORS[rng.random_range(0..COLORS.len())]),
            ("texture", TEXTURES[rng.random_range(0..TEXTURES.len())]),
        ]);
        objects.push(SceneObject { features, relation, initial: Some(Relation::Away) });
    }
    Scene::new(objects)
}

/// `n_examples` encoded random state pairs, each with its hand-coded distance as target.
fn training_data(encoder: &PairEncoder, n_examples: usize, rng: &mut impl Rng) -> Dataset {
    let observed = random_scene(rng);
    let internals: Vec<Scene> = (0..n_examples).map(|_| random_scene(rng)).collect();
    let refs: Vec<&Scene> = internals.iter().collect();
    let inputs = encoder.encode_batch(&observed, &refs);
    let hand_coded = HandCodedDistance::new();
    let targets = DVector::from_iterator(n_examples, refs.iter().map(|i| hand_coded.distance(&observed, i)));
    Dataset::new(inputs, targets).expect("finite examples")
}

fn networks(c: &mut Criterion) {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let encoder = PairEncoder::default();
    assert_eq!(encoder.width(), 297);
    let data = training_data(&encoder, N_EXAMPLES, &mut rng);
    let mlp = Mlp::new(encoder.width(), N_HIDDEN, &mut rng).expect("valid sizes");
    let rbf_config = RbfConfig { n_centres: N_HIDDEN, ..RbfConfig::default() };
    let rbf = Rbf::from_inputs(data.inputs(), &rbf_config, &mut rng).expect("valid sizes");
    let (mlp_name, rbf_name) =
        (format!("mlp {}-{N_HIDDEN}", encoder.width()), format!("rbf {}-{N_HIDDEN}", encoder.width()));
    let models: [(&str, Model); 2] = [(&mlp_name, mlp.into()), (&rbf_name, rbf.into())];

    let observed = random_scene(&mut rng);
    let successors: Vec<Scene> = (0..BATCH).map(|_| random_scene(&mut rng)).collect();
    let successor_refs: Vec<&Scene> = successors.iter().collect();
    // From a generator of its own, so that the data and weights above stay what they were
    // before this data set was added and older measurements remain comparable.
    let small_data = training_data(&encoder, N_EXAMPLES_SMALL, &mut ChaCha8Rng::seed_from_u64(2));

    let mut forward = c.benchmark_group("forward");
    for (name, model) in &models {
        let network = DistanceNetwork::new(encoder.clone(), model.clone()).expect("widths agree");
        forward.throughput(Throughput::Elements(1));
        forward.bench_function(format!("{name}/1 pair"), |b| {
            b.iter(|| network.distance(black_box(&observed), black_box(&successors[0])))
        });
        forward.throughput(Throughput::Elements(BATCH as u64));
        forward.bench_function(format!("{name}/{BATCH} pairs"), |b| {
            b.iter(|| network.distances(black_box(&observed), black_box(&successor_refs)))
        });
    }
    forward.finish();

    let mut scg = c.benchmark_group("scg");
    scg.sample_size(10);
    scg.throughput(Throughput::Elements(EPOCHS_PER_ITERATION));
    // Neither the goal nor the gradient can stop it early: every iteration is exactly 10 epochs.
    let stop = StopConditions { max_epochs: EPOCHS_PER_ITERATION, max_time: None, goal: 0.0, min_gradient: 0.0 };
    let runs = [(&models[0], &small_data), (&models[0], &data), (&models[1], &data)];
    for ((name, model), data) in runs {
        scg.bench_function(format!("{name}/{} examples/{EPOCHS_PER_ITERATION} epochs", data.n_examples()), |b| {
            b.iter_batched_ref(
                || model.clone(),
                |model| {
                    let report = train(model, data, &mut Scg::new(ScgConfig::default()), &stop, &mut NoObserver)
                        .expect("training runs");
                    assert_eq!(report.epochs, EPOCHS_PER_ITERATION);
                    report
                },
                BatchSize::LargeInput,
            )
        });
    }
    scg.finish();
}

criterion_group!(benches, networks);
criterion_main!(benches);
