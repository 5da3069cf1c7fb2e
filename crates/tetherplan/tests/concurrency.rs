//! Planning from several threads at once gives the same results as planning serially: for
//! seeded RRTConnect motions (each query's samplers and simplifier are seeded from the
//! query, see the `ompl` module documentation) and for a whole dual-arm task.
//!
//! Plans with the OMPL bridge: built with the `ompl` feature (the default).
#![cfg(feature = "ompl")]

mod support;

use tetherplan::motion::ompl::{plan, MotionQuery, PlannerSettings};
use tetherplan::regrasp::{self, RegraspSettings};

const LOWER: [f64; 2] = [0.0, 0.0];
const UPPER: [f64; 2] = [1.0, 1.0];

/// A wall at x in [0.45, 0.55] with a narrow gap at y in [0.46, 0.54].
fn passage(q: &[f64]) -> bool {
    !(0.45..=0.55).contains(&q[0]) || (0.46..=0.54).contains(&q[1])
}

/// Seeded queries across the wall: (start, goal, seed).
fn queries() -> Vec<([f64; 2], [f64; 2], u64)> {
    (0..8u32)
        .map(|i| {
            let t = f64::from(i) / 8.0;
            (
                [0.1, 0.1 + 0.8 * t],
                [0.9, 0.9 - 0.7 * t],
                100 + u64::from(i),
            )
        })
        .collect()
}

/// Plans query `i` of [`queries`]; with a generous time limit, so that a loaded machine
/// does not cut a search short.
fn plan_query(i: usize) -> Vec<Vec<f64>> {
    let (start, goal, seed) = queries()[i];
    let goals = vec![goal.to_vec()];
    let query = MotionQuery {
        lower: &LOWER,
        upper: &UPPER,
        start: &start,
        goals: &goals,
    };
    let settings = PlannerSettings {
        seed,
        time_limit_s: 30.0,
        ..PlannerSettings::default()
    };
    plan(&query, &passage, &settings).unwrap_or_else(|e| panic!("query {i}: {e}"))
}

#[test]
fn concurrent_motion_plans_equal_serial_ones() {
    let n = queries().len();
    let serial: Vec<Vec<Vec<f64>>> = (0..n).map(plan_query).collect();
    // The paths differ from each other, so that equal results are not a coincidence.
    assert!(serial.windows(2).all(|w| w[0] != w[1]));
    for threads in [2, 4] {
        let parallel: Vec<Vec<Vec<Vec<f64>>>> = std::thread::scope(|scope| {
            let workers: Vec<_> = (0..threads)
                .map(|t| {
                    // Each thread plans every query, starting at a different one.
                    scope.spawn(move || {
                        let mut paths = vec![Vec::new(); n];
                        for k in 0..n {
                            let i = (k + t * 3) % n;
                            paths[i] = plan_query(i);
                        }
                        paths
                    })
                })
                .collect();
            workers
                .into_iter()
                .map(|w| w.join().expect("planning thread"))
                .collect()
        });
        for (t, paths) in parallel.iter().enumerate() {
            assert_eq!(paths, &serial, "thread {t} of {threads}");
        }
    }
}

#[test]
fn concurrent_task_plans_equal_the_serial_one() {
    let mut scene = support::paper();
    // The scene's iteration limit stays the deterministic give-up; the time limit is made
    // generous so that two threads on a loaded machine do not hit it.
    scene.settings.planner.time_limit_s = 30.0;
    let plan_task = || {
        let plan = regrasp::plan(
            &scene.world,
            &scene.task,
            &scene.settings,
            &RegraspSettings::default(),
        )
        .expect("the paper task plans");
        assert!(plan.certified(), "{:?}", plan.failure());
        let waypoints: Vec<Vec<Vec<f64>>> =
            plan.segments.iter().map(|s| s.waypoints.clone()).collect();
        (waypoints, plan.repairs)
    };
    let serial = plan_task();
    assert!(!serial.0.is_empty());
    let parallel: Vec<_> = std::thread::scope(|scope| {
        let workers: Vec<_> = (0..2).map(|_| scope.spawn(plan_task)).collect();
        workers
            .into_iter()
            .map(|w| w.join().expect("planning thread"))
            .collect()
    });
    for (t, result) in parallel.iter().enumerate() {
        assert_eq!(result, &serial, "thread {t}");
    }
}
