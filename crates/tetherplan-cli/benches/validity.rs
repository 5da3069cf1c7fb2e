//! Cost of one state validity check of the paper scene (dual-arm UR3, left arm moving): the
//! transit checker (tool resting, whole cable) and the transfer checker (tool held, θ and
//! the cable after the grasp), on random configurations and on valid ones only; and, when
//! `scripts/fetch-robots.sh` has fetched it, of the real UR3 with its STL collision meshes
//! (a convex hull, or a concave mesh's 22 to 420 convex pieces, per link), with a transit
//! checker of its own. Each valid-states bench is
//! also run through `check_batch` on batches of [`BATCH`] states (the SIMD sphere screen):
//! its time is per batch, its throughput per state.

mod support;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;
use tetherplan::motion::checker::ArmChecker;
use tetherplan::motion::planner::StateValidity;

/// States per batch of the batched benches.
const BATCH: usize = 64;

/// Configurations drawn uniformly within the joint limits, seeded: an endless stream.
fn random_states<'a>(
    lower: &'a [f64],
    upper: &'a [f64],
    seed: u64,
) -> impl Iterator<Item = Vec<f64>> + 'a {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    std::iter::repeat_with(move || {
        lower
            .iter()
            .zip(upper)
            .map(|(&l, &u)| rng.random_range(l..u))
            .collect()
    })
}

/// 256 valid configurations of `checker`: random ones within the limits, kept if valid
/// (at most 200 000 tried).
fn valid_states(checker: &ArmChecker, lower: &[f64], upper: &[f64]) -> Vec<Vec<f64>> {
    random_states(lower, upper, 7)
        .take(200_000)
        .filter(|q| checker.check(q))
        .take(256)
        .collect()
}

fn bench_checker(c: &mut Criterion, name: &str, checker: &ArmChecker, states: &[Vec<f64>]) {
    assert!(!states.is_empty(), "{name}: no states to check");
    let mut i = 0;
    c.bench_function(name, |b| {
        b.iter(|| {
            i = (i + 1) % states.len();
            black_box(checker.check(black_box(&states[i])))
        })
    });
}

/// `states` checked by `check_batch`, [`BATCH`] at a time, cycling through them.
fn bench_batches(c: &mut Criterion, name: &str, checker: &ArmChecker, states: &[Vec<f64>]) {
    assert!(!states.is_empty(), "{name}: no states to check");
    let flat: Vec<f64> = states
        .iter()
        .cycle()
        .take(BATCH * states.len())
        .flatten()
        .copied()
        .collect();
    let dof = states[0].len();
    let batches = states.len();
    let mut valid = vec![false; BATCH];
    let mut i = 0;
    let mut group = c.benchmark_group(name);
    group.throughput(Throughput::Elements(BATCH as u64));
    group.bench_function(format!("batches of {BATCH}"), |b| {
        b.iter(|| {
            i = (i + 1) % batches;
            let values = &flat[i * BATCH * dof..(i + 1) * BATCH * dof];
            checker.check_batch(black_box(values), &mut valid);
            black_box(&valid);
        })
    });
    group.finish();
}

fn bench_validity(c: &mut Criterion) {
    let scene = support::paper_scene();
    let (world, task) = (&scene.world, &scene.task);
    let group = world.arm(&task.arm).expect("the task arm is a group");
    let motions = support::paper_motions(&scene);
    let (grasp, transit, transfer) = (&motions.grasp, &motions.transit, &motions.transfer);
    let (lower, upper) = (group.chain().lower(), group.chain().upper());
    let mixed: Vec<Vec<f64>> = random_states(lower, upper, 3).take(256).collect();
    for (label, checker) in [
        ("transit", &transit.checker),
        ("transfer", &transfer.checker),
    ] {
        let valid = valid_states(checker, lower, upper);
        let valid_mixed = mixed.iter().filter(|q| checker.check(q)).count();
        println!(
            "{label} checker (grasp `{}`): {valid_mixed} of {} random states valid; {} valid states",
            grasp,
            mixed.len(),
            valid.len()
        );
        bench_checker(c, &format!("{label} check, random states"), checker, &mixed);
        bench_checker(c, &format!("{label} check, valid states"), checker, &valid);
        bench_batches(
            c,
            &format!("{label} check_batch, valid states"),
            checker,
            &valid,
        );
    }
    let dir = tempfile::tempdir().expect("a temporary folder");
    let Some(mesh) = support::mesh_ur3_scene(dir.path()) else {
        return;
    };
    let checker = support::mesh_ur3_checker(&mesh);
    let group = mesh.world.arm("arm").expect("the arm group");
    // The same joint ranges as the bundled arm's, so that the states are alike.
    let (lower, upper) = (group.chain().lower(), group.chain().upper());
    let mixed: Vec<Vec<f64>> = random_states(lower, upper, 3).take(256).collect();
    let valid = valid_states(&checker, lower, upper);
    println!(
        "mesh UR3 transit checker: {} of {} random states valid; {} valid states",
        mixed.iter().filter(|q| checker.check(q)).count(),
        mixed.len(),
        valid.len()
    );
    bench_checker(c, "mesh UR3 transit check, random states", &checker, &mixed);
    bench_checker(c, "mesh UR3 transit check, valid states", &checker, &valid);
    bench_batches(
        c,
        "mesh UR3 transit check_batch, valid states",
        &checker,
        &valid,
    );
}

criterion_group!(benches, bench_validity);
criterion_main!(benches);
