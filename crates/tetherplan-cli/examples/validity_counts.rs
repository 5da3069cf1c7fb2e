//! The validity bench's checks, for callgrind, whose instruction counts the machine's load does
//! not move (the bench's times moved 2–3× between rounds on the shared machine): 256 valid
//! states (random within the joint limits, seed 7) of the mesh UR3's transit checker, or with
//! `paper` of the paper scene's transit and transfer checkers, each state checked 4 times one
//! at a time (`ArmChecker::check`) in `run_single` and once in batches of 64 (`check_batch`)
//! in `run_batches`, after a first batch that builds the sphere screen; with `random`, 256
//! random states (most of them in collision) instead of valid ones. Count only those two:
//!
//! ```text
//! cargo build --release -p tetherplan-cli --example validity_counts
//! valgrind --tool=callgrind --collect-atstart=no --toggle-collect='validity_counts::run_*' \
//!     target/release/examples/validity_counts [paper] [random]
//! callgrind_annotate --inclusive=yes --tree=calling callgrind.out.<pid> | grep 'run_.*(1x)'
//! ```

#[path = "../benches/support/mod.rs"]
mod support;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;
use tetherplan::motion::checker::ArmChecker;
use tetherplan::motion::planner::StateValidity;

/// States per batch, as in the bench.
const BATCH: usize = 64;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let random = args.iter().any(|a| a == "random");
    if args.iter().any(|a| a == "paper") {
        let scene = support::paper_scene();
        let motions = support::paper_motions(&scene);
        let group = scene
            .world
            .arm(&scene.task.arm)
            .expect("the task arm is a group");
        for checker in [&motions.transit.checker, &motions.transfer.checker] {
            count(
                checker,
                group.chain().lower(),
                group.chain().upper(),
                random,
            );
        }
        return;
    }
    let dir = tempfile::tempdir().expect("a temporary folder");
    let Some(scene) = support::mesh_ur3_scene(dir.path()) else {
        return;
    };
    let checker = support::mesh_ur3_checker(&scene);
    let group = scene.world.arm("arm").expect("the arm group");
    count(
        &checker,
        group.chain().lower(),
        group.chain().upper(),
        random,
    );
}

/// 256 valid states of `checker` (any states if `random`) checked one at a time and in
/// batches.
fn count(checker: &ArmChecker, lower: &[f64], upper: &[f64], random: bool) {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let states: Vec<Vec<f64>> = std::iter::repeat_with(|| {
        lower
            .iter()
            .zip(upper)
            .map(|(&l, &u)| rng.random_range(l..u))
            .collect::<Vec<f64>>()
    })
    .take(200_000)
    .filter(|q| random || checker.check(q))
    .take(256)
    .collect();
    let flat: Vec<f64> = states.iter().flatten().copied().collect();
    // The first batch builds the screen: not counted.
    let dof = lower.len();
    checker.check_batch(&flat[..dof.min(flat.len())], &mut [false]);
    run_single(checker, &states);
    run_batches(checker, &flat, states.len());
    let kind = if random { "random" } else { "valid" };
    println!("{} {kind} states checked", states.len());
}

/// Each of `states` checked 4 times, one at a time.
#[inline(never)]
fn run_single(checker: &ArmChecker, states: &[Vec<f64>]) {
    for _ in 0..4 {
        for q in states {
            black_box(checker.check(black_box(q)));
        }
    }
}

/// The `count` states of `flat` checked in batches of [`BATCH`].
#[inline(never)]
fn run_batches(checker: &ArmChecker, flat: &[f64], count: usize) {
    let dof = flat.len() / count.max(1);
    let mut valid = vec![false; BATCH];
    for chunk in flat.chunks(BATCH * dof) {
        let n = chunk.len() / dof;
        checker.check_batch(black_box(chunk), &mut valid[..n]);
        black_box(&valid);
    }
}
