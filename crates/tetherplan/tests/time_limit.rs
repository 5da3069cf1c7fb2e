//! The time limit holds with a slow checker, and a plan stops when its token is cancelled.
//!
//! The overruns allowed are multiplied by `TETHERPLAN_TEST_TIME_SCALE` (default 1), which
//! `scripts/memcheck.sh` sets for its runs under valgrind.
//!
//! Plans with the OMPL bridge: built with the `ompl` feature (the default).
#![cfg(feature = "ompl")]

mod support;

mod time_scale;

use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use tetherplan::motion::ompl::{plan, MotionQuery, PlannerSettings, StateValidity};
use tetherplan::motion::CancelToken;
use tetherplan::regrasp::{self, RegraspSettings};
use tetherplan::Error;
use time_scale::time_scale;

const LOWER: [f64; 2] = [0.0, 0.0];
const UPPER: [f64; 2] = [1.0, 1.0];

/// A wall at x in [0.45, 0.55] (with a gap at y in [0.48, 0.52] when `gap`), each check
/// taking `delay`.
struct SlowWall {
    delay: Duration,
    gap: bool,
    calls: AtomicUsize,
}

impl SlowWall {
    fn new(delay_ms: u64, gap: bool) -> Self {
        SlowWall {
            delay: Duration::from_millis(delay_ms),
            gap,
            calls: AtomicUsize::new(0),
        }
    }
}

/// The wall itself, without the delay.
fn wall_free(q: &[f64], gap: bool) -> bool {
    !(0.45..=0.55).contains(&q[0]) || (gap && (0.48..=0.52).contains(&q[1]))
}

impl StateValidity for SlowWall {
    fn is_valid(&self, q: &[f64]) -> bool {
        self.calls.fetch_add(1, Ordering::Relaxed);
        std::thread::sleep(self.delay);
        wall_free(q, self.gap)
    }
}

/// The promise: the limit plus 10 % or plus 50 ms, whichever is larger.
fn bound(limit_s: f64) -> f64 {
    limit_s + (0.1 * limit_s).max(0.05) * time_scale()
}

const START: [f64; 2] = [0.1, 0.5];

fn goals() -> Vec<Vec<f64>> {
    vec![vec![0.9, 0.5]]
}

fn settings(planner: &str, time_limit_s: f64, stop_at_first_solution: bool) -> PlannerSettings {
    PlannerSettings {
        planner: planner.to_string(),
        time_limit_s,
        stop_at_first_solution,
        ..PlannerSettings::default()
    }
}

/// Plans around `checker`; returns the result and the seconds `plan` took.
fn timed(
    checker: &SlowWall,
    settings: &PlannerSettings,
) -> (tetherplan::Result<Vec<Vec<f64>>>, f64) {
    let goals = goals();
    let query = MotionQuery {
        lower: &LOWER,
        upper: &UPPER,
        start: &START,
        goals: &goals,
    };
    let t0 = Instant::now();
    let result = plan(&query, checker, settings);
    (result, t0.elapsed().as_secs_f64())
}

/// With no way through the wall, every planner searches until the limit and stops within
/// the promised bound, even when one check takes 5 or 20 ms (one OMPL iteration checks
/// dozens of states: without the bridge's deadline in the checker it would overrun by
/// seconds).
#[test]
fn a_hopeless_search_stops_at_the_limit_with_a_slow_checker() {
    let limit = 0.4;
    for (planner, first) in [
        ("RRTConnect", true),
        ("PRM", true),
        ("RRTstar", false),
        ("RRTstar", true),
    ] {
        for delay_ms in [5, 20] {
            let checker = SlowWall::new(delay_ms, false);
            let (result, elapsed) = timed(&checker, &settings(planner, limit, first));
            let what = format!("{planner} (stop at first: {first}), {delay_ms} ms per check");
            assert!(
                matches!(result, Err(Error::NoPlan { .. })),
                "{what}: {result:?}"
            );
            assert!(
                (limit..=bound(limit)).contains(&elapsed),
                "{what}: took {elapsed:.3} s for a {limit} s limit"
            );
            assert!(checker.calls.load(Ordering::Relaxed) > 1, "{what}");
        }
    }
}

/// A solvable query with a slow checker: solving and simplifying together stay within the
/// bound, and whatever path comes back is valid (checks cut off by the deadline count as
/// invalid, never as valid).
#[test]
fn solving_and_simplifying_share_the_limit() {
    let limit = 1.0;
    for planner in ["RRTConnect", "PRM", "RRTstar"] {
        let checker = SlowWall::new(1, true);
        let (result, elapsed) = timed(&checker, &settings(planner, limit, true));
        assert!(
            elapsed <= bound(limit),
            "{planner}: took {elapsed:.3} s for a {limit} s limit"
        );
        match result {
            Ok(path) => {
                assert_eq!(path.first(), Some(&START.to_vec()));
                assert_eq!(path.last(), goals().last());
                for pair in path.windows(2) {
                    for k in 0..=1000 {
                        let t = f64::from(k) / 1000.0;
                        let q: Vec<f64> = pair[0]
                            .iter()
                            .zip(&pair[1])
                            .map(|(a, b)| a + t * (b - a))
                            .collect();
                        // OMPL's resolution lets a segment clip the wall by half a step.
                        let inside = (0.455..=0.545).contains(&q[0]);
                        let in_gap = (0.475..=0.525).contains(&q[1]);
                        assert!(!inside || in_gap, "{planner}: {q:?} in the wall");
                    }
                }
            }
            Err(Error::NoPlan { .. }) => {}
            Err(other) => panic!("{planner}: {other}"),
        }
    }
}

/// A long, hopeless plan cancelled from another thread stops quickly with `Cancelled`.
#[test]
fn a_plan_cancelled_from_another_thread_stops_quickly() {
    for planner in ["RRTConnect", "PRM", "RRTstar"] {
        let token = CancelToken::new();
        let settings = PlannerSettings {
            cancel: Some(token.clone()),
            ..settings(planner, 60.0, false)
        };
        let checker = SlowWall::new(2, false);
        let (result, stopped_after) = std::thread::scope(|scope| {
            let worker = scope.spawn(|| {
                let (result, _) = timed(&checker, &settings);
                (result, Instant::now())
            });
            std::thread::sleep(Duration::from_millis(300));
            let cancelled_at = Instant::now();
            token.cancel();
            let (result, returned_at) = worker.join().expect("planning thread");
            (result, returned_at.duration_since(cancelled_at))
        });
        assert!(
            matches!(result, Err(Error::Cancelled)),
            "{planner}: {result:?}"
        );
        assert!(
            stopped_after < Duration::from_millis(100).mul_f64(time_scale()),
            "{planner}: returned {stopped_after:?} after the cancel"
        );
        assert!(checker.calls.load(Ordering::Relaxed) > 1, "{planner}");
    }
}

/// A token cancelled before the plan starts: no check is made at all.
#[test]
fn an_already_cancelled_token_plans_nothing() {
    let token = CancelToken::new();
    token.cancel();
    let checker = SlowWall::new(0, true);
    let settings = PlannerSettings {
        cancel: Some(token),
        ..PlannerSettings::default()
    };
    let (result, _) = timed(&checker, &settings);
    assert!(matches!(result, Err(Error::Cancelled)), "{result:?}");
    assert_eq!(checker.calls.load(Ordering::Relaxed), 0);
}

/// A whole task stops with `Cancelled` (not "no plan") when its planner's token is cancelled.
#[test]
fn a_cancelled_task_says_it_was_cancelled() {
    let mut scene = support::paper();
    let token = CancelToken::new();
    token.cancel();
    scene.settings.planner.cancel = Some(token);
    let result = regrasp::plan(
        &scene.world,
        &scene.task,
        &scene.settings,
        &RegraspSettings::default(),
    );
    assert!(matches!(result, Err(Error::Cancelled)), "{result:?}");
}
