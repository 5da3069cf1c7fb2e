//! The bridge's batched motion validator against OMPL's `DiscreteMotionValidator`: on random
//! motions of a narrow passage and of the paper scene's arm, both give the same verdict, the
//! same last valid fraction and the same counts; on valid motions both check the same states
//! (the batched one through `check_batch`, in batches, the end state first); on invalid ones
//! the batched one checks a superset of OMPL's states, in batches that stop at the first
//! batch with an invalid state.
//!
//! Checks motions with the OMPL bridge: built with the `ompl` feature (the default).
#![cfg(feature = "ompl")]

mod support;

use std::sync::Mutex;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use tetherplan::motion::checker::{ArmChecker, CableRule, Carry, MotionSpec};
use tetherplan::motion::free::planner_settings;
use tetherplan::motion::ompl::{
    check_motion, MotionQuery, MotionValidator, MotionVerdict, StateValidity,
};

/// Records the states a validator checks: one at a time (`is_valid`) or in batches
/// (`check_batch`, with each batch's size), deciding them with `inner`.
struct Recorder<'a> {
    inner: &'a dyn StateValidity,
    singles: Mutex<Vec<Vec<f64>>>,
    batches: Mutex<Vec<Vec<Vec<f64>>>>,
}

impl<'a> Recorder<'a> {
    fn new(inner: &'a dyn StateValidity) -> Self {
        Recorder {
            inner,
            singles: Mutex::new(Vec::new()),
            batches: Mutex::new(Vec::new()),
        }
    }

    fn singles(&self) -> Vec<Vec<f64>> {
        self.singles.lock().expect("lock").clone()
    }

    fn batches(&self) -> Vec<Vec<Vec<f64>>> {
        self.batches.lock().expect("lock").clone()
    }
}

impl StateValidity for Recorder<'_> {
    fn is_valid(&self, q: &[f64]) -> bool {
        self.singles.lock().expect("lock").push(q.to_vec());
        self.inner.is_valid(q)
    }

    fn check_batch(&self, states: &[f64], valid: &mut [bool]) {
        let dof = states.len() / valid.len();
        let batch: Vec<Vec<f64>> = states.chunks_exact(dof).map(<[f64]>::to_vec).collect();
        for (q, v) in batch.iter().zip(valid.iter_mut()) {
            *v = self.inner.is_valid(q);
        }
        self.batches.lock().expect("lock").push(batch);
    }
}

/// The states as sorted bit patterns, for comparing sets of states exactly.
fn as_set(states: &[Vec<f64>]) -> Vec<Vec<u64>> {
    let mut set: Vec<Vec<u64>> = states
        .iter()
        .map(|q| q.iter().map(|v| v.to_bits()).collect())
        .collect();
    set.sort();
    set
}

/// What one check of a motion gave: its verdict, the states checked one by one and in
/// batches.
struct Checked {
    verdict: MotionVerdict,
    singles: Vec<Vec<f64>>,
    batches: Vec<Vec<Vec<f64>>>,
}

fn checked(
    query: &MotionQuery,
    resolution: f64,
    validator: MotionValidator,
    in_order: bool,
    checker: &dyn StateValidity,
) -> Checked {
    let recorder = Recorder::new(checker);
    let verdict = check_motion(query, resolution, validator, in_order, &recorder).expect("check");
    Checked {
        verdict,
        singles: recorder.singles(),
        batches: recorder.batches(),
    }
}

/// Compares both validators on the motion `from` → `to`, both ways of checking; returns
/// whether the motion is valid.
fn compare(
    lower: &[f64],
    upper: &[f64],
    from: &[f64],
    to: &[f64],
    resolution: f64,
    checker: &dyn StateValidity,
) -> bool {
    let goals = vec![to.to_vec()];
    let query = MotionQuery {
        lower,
        upper,
        start: from,
        goals: &goals,
    };
    let mut valid = None;
    for in_order in [false, true] {
        let discrete = checked(
            &query,
            resolution,
            MotionValidator::Discrete,
            in_order,
            checker,
        );
        let batched = checked(
            &query,
            resolution,
            MotionValidator::Batched,
            in_order,
            checker,
        );
        let what = format!("{from:?} -> {to:?}, in order: {in_order}");
        assert_eq!(discrete.verdict, batched.verdict, "{what}");
        let verdict = batched.verdict;
        assert_eq!(
            (verdict.valid_count, verdict.invalid_count),
            if verdict.valid { (1, 0) } else { (0, 1) },
            "{what}"
        );
        assert!(
            discrete.batches.is_empty(),
            "OMPL's validator checks states one by one"
        );
        assert!(
            batched.singles.is_empty(),
            "the batched validator checks batches only: {what}"
        );
        assert!(!batched.batches.is_empty(), "{what}");
        assert!(
            batched.batches.iter().all(|b| (1..=4).contains(&b.len())),
            "{what}"
        );
        let batched_states: Vec<Vec<f64>> = batched.batches.iter().flatten().cloned().collect();
        let (ompl, ours) = (as_set(&discrete.singles), as_set(&batched_states));
        assert_eq!(
            ours.len(),
            batched_states.len(),
            "a state checked twice: {what}"
        );
        if verdict.valid {
            assert_eq!(ompl, ours, "valid motion, not the same states: {what}");
        } else {
            assert!(
                ompl.iter().all(|q| ours.binary_search(q).is_ok()),
                "invalid motion, a state of OMPL's not checked: {what}"
            );
            // Every batch but the last is valid, the last has an invalid state.
            let (last, before) = batched.batches.split_last().expect("a batch");
            assert!(
                before.iter().flatten().all(|q| checker.is_valid(q)),
                "{what}"
            );
            assert!(last.iter().any(|q| !checker.is_valid(q)), "{what}");
        }
        if !in_order {
            // Coarse to fine, as OMPL: the end state first.
            assert_eq!(batched.batches[0][0], to, "{what}");
            assert_eq!(discrete.singles[0], to, "{what}");
        }
        if let Some(v) = valid {
            assert_eq!(v, verdict.valid, "both ways of checking agree: {what}");
        }
        valid = Some(verdict.valid);
    }
    valid.unwrap_or(false)
}

/// The unit square with a wall at x in [0.45, 0.55], open for y in [0.48, 0.52] (the narrow
/// passage of `tests/ompl_bridge.rs`).
fn narrow_passage(q: &[f64]) -> bool {
    let in_wall = (0.45..=0.55).contains(&q[0]);
    let in_gap = (0.48..=0.52).contains(&q[1]);
    !in_wall || in_gap
}

#[test]
fn narrow_passage_edges_get_ompls_verdicts() {
    let (lower, upper) = ([0.0, 0.0], [1.0, 1.0]);
    let mut rng = ChaCha8Rng::seed_from_u64(20);
    let mut counts = [0usize; 2];
    for i in 0..400 {
        let valid_point = |rng: &mut ChaCha8Rng| loop {
            let q = [rng.random_range(0.0..1.0), rng.random_range(0.0..1.0)];
            if narrow_passage(&q) {
                break q;
            }
        };
        let from = valid_point(&mut rng);
        // Some end states close (few or no interior states), some across the square.
        let to = if i % 4 == 0 {
            let step = 0.004;
            [
                (from[0] + rng.random_range(-step..step)).clamp(0.0, 1.0),
                (from[1] + rng.random_range(-step..step)).clamp(0.0, 1.0),
            ]
        } else {
            valid_point(&mut rng)
        };
        let resolution = [0.005, 0.001, 0.02][i % 3];
        let valid = compare(&lower, &upper, &from, &to, resolution, &narrow_passage);
        counts[usize::from(valid)] += 1;
    }
    assert!(
        counts[0] > 40 && counts[1] > 40,
        "invalid, valid: {counts:?}"
    );
    // The motion to itself: no interior state, the end state only.
    compare(
        &lower,
        &upper,
        &[0.3, 0.3],
        &[0.3, 0.3],
        0.005,
        &narrow_passage,
    );
}

#[test]
fn paper_scene_edges_get_ompls_verdicts() {
    let scene = support::paper();
    let (world, task) = (&scene.world, &scene.task);
    let group = world.arm(&task.arm).expect("the task arm");
    let spec = MotionSpec {
        carry: Carry::Resting(task.start),
        cable: CableRule::Whole,
        check_theta: false,
    };
    let home = world.home_configuration();
    let checker = ArmChecker::new(world, group, &home, spec).expect("checker");
    let (lower, upper) = (group.chain().lower(), group.chain().upper());
    let resolution = planner_settings(
        &scene.settings.planner,
        lower,
        upper,
        scene.settings.certify.max_joint_step,
    )
    .resolution;
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let random = |rng: &mut ChaCha8Rng| -> Vec<f64> {
        lower
            .iter()
            .zip(upper)
            .map(|(l, u)| rng.random_range(*l..*u))
            .collect()
    };
    let mut counts = [0usize; 2];
    let mut pairs = 0;
    while pairs < 60 {
        let from = random(&mut rng);
        if !checker.is_valid(&from) {
            continue;
        }
        // An edge of up to RRTConnect's range (a fifth of the space's extent), in a random
        // direction.
        let far = random(&mut rng);
        let t = rng.random_range(0.02..0.2);
        let to: Vec<f64> = from
            .iter()
            .zip(&far)
            .map(|(a, b)| a + t * (b - a))
            .collect();
        let valid = compare(lower, upper, &from, &to, resolution, &checker);
        counts[usize::from(valid)] += 1;
        pairs += 1;
    }
    assert!(
        counts[0] >= 5 && counts[1] >= 5,
        "invalid, valid: {counts:?}"
    );
}
