//! Planner sessions: OMPL's set-up kept across queries gives the paths of a fresh set-up
//! (`plan`), whatever the session planned before; every planner of the table plans query
//! after query in one session; a panic in `check_batch` is caught, and the time limit and
//! the cancel token hold with batched checks.
//!
//! Plans with the OMPL bridge: built with the `ompl` feature (the default).
#![cfg(feature = "ompl")]

mod time_scale;

use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use tetherplan::motion::ompl::{
    plan, plan_reusing, planner_names, MotionQuery, PlannerSession, PlannerSettings, StateValidity,
};
use tetherplan::motion::CancelToken;
use tetherplan::Error;
use time_scale::time_scale;

const LOWER: [f64; 2] = [0.0, 0.0];
const UPPER: [f64; 2] = [1.0, 1.0];

/// The unit square with a wall at x in [0.45, 0.55], open for y in [0.46, 0.54], the wall
/// grown by `margin` on every side.
fn wall(q: &[f64], margin: f64) -> bool {
    let m = margin;
    !(0.45 - m..=0.55 + m).contains(&q[0]) || (0.46 + m..=0.54 - m).contains(&q[1])
}

/// The wall planned against: grown by more than half of OMPL's step between checked states
/// (0.005 · √2), so that a planned path never touches the exact wall.
fn passage(q: &[f64]) -> bool {
    wall(q, 0.004)
}

/// The exact wall, for dense re-checks.
fn exact(q: &[f64]) -> bool {
    wall(q, 0.0)
}

fn free(_: &[f64]) -> bool {
    true
}

fn query<'a>(start: &'a [f64], goals: &'a [Vec<f64>]) -> MotionQuery<'a> {
    MotionQuery {
        lower: &LOWER,
        upper: &UPPER,
        start,
        goals,
    }
}

fn settings(planner: &str, seed: u64) -> PlannerSettings {
    PlannerSettings {
        planner: planner.to_string(),
        seed,
        time_limit_s: 5.0 * time_scale(),
        ..PlannerSettings::default()
    }
}

/// Asserts that `path` goes from `start` to one of `goals` through valid straight segments
/// (re-checked at steps of 1e-3).
fn assert_valid_path(
    path: &[Vec<f64>],
    start: &[f64],
    goals: &[Vec<f64>],
    checker: &dyn StateValidity,
    what: &str,
) {
    assert!(path.len() >= 2, "{what}: {path:?}");
    assert_eq!(path[0], start, "{what}: the path's start");
    let last = path.last().expect("a state");
    assert!(goals.contains(last), "{what}: ends at {last:?}");
    for pair in path.windows(2) {
        let (a, b) = (&pair[0], &pair[1]);
        let length = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt();
        let steps = (length / 1e-3).ceil().max(1.0) as usize;
        for k in 0..=steps {
            let t = k as f64 / steps as f64;
            let q = [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
            assert!(
                checker.is_valid(&q),
                "{what}: invalid {q:?} on {a:?} -> {b:?}"
            );
        }
    }
}

const START: [f64; 2] = [0.1, 0.1];
const OTHER_START: [f64; 2] = [0.2, 0.85];

fn goals() -> Vec<Vec<f64>> {
    vec![vec![0.9, 0.9], vec![0.85, 0.2]]
}

fn other_goals() -> Vec<Vec<f64>> {
    vec![vec![0.8, 0.6]]
}

/// The planners whose path a seed decides, whatever the process planned before (samplers,
/// planner generator and simplifier all seeded from the query's seed): a session's path is
/// a fresh set-up's, after other queries (other start, goals, seed) in the session. LazyPRM
/// keeps its sampler from query to query: the session reseeds it.
#[test]
fn a_session_plans_the_paths_of_a_fresh_set_up() {
    for planner in ["RRTConnect", "RRT", "EST", "RRTstar", "LazyPRM"] {
        let mut session = PlannerSession::new();
        for seed in [1, 2, 3, 17] {
            for simplify in [false, true] {
                let settings = PlannerSettings {
                    simplify,
                    ..settings(planner, seed)
                };
                let what = format!("{planner}, seed {seed}, simplify {simplify}");
                let fresh = plan(&query(&START, &goals()), &passage, &settings).expect(&what);
                // Another query in between, with another seed.
                let other = PlannerSettings {
                    seed: seed + 100,
                    ..settings.clone()
                };
                let between = session
                    .plan(&query(&OTHER_START, &other_goals()), &passage, &other)
                    .expect(&what);
                assert_valid_path(&between, &OTHER_START, &other_goals(), &exact, &what);
                let reused = session
                    .plan(&query(&START, &goals()), &passage, &settings)
                    .expect(&what);
                assert!(session.fits(&query(&START, &goals()), &settings));
                assert_eq!(fresh, reused, "{what}");
                assert_valid_path(&reused, &START, &goals(), &exact, &what);
                // And fresh again: a fresh set-up does not depend on what ran before.
                let again = plan(&query(&START, &goals()), &passage, &settings).expect(&what);
                assert_eq!(fresh, again, "{what}");
            }
        }
    }
}

/// Different seeds give different raw paths (so the equalities above are not trivial).
#[test]
fn another_seed_gives_another_path_in_a_session() {
    let mut session = PlannerSession::new();
    let raw = |seed| PlannerSettings {
        simplify: false,
        ..settings("RRTConnect", seed)
    };
    let a = session.plan(&query(&START, &goals()), &passage, &raw(1));
    let b = session.plan(&query(&START, &goals()), &passage, &raw(2));
    assert_ne!(a.expect("seed 1"), b.expect("seed 2"));
}

/// The planners whose path a seed does not decide (PRM's roadmap grows on wall-clock time
/// in two threads; KPIECE1 draws from a generator of its grid that a planner cannot reseed):
/// in a session each query still gets a valid path from its own start to its own goals,
/// whatever the session planned before.
#[test]
fn unseeded_planners_plan_query_after_query_in_a_session() {
    for planner in ["PRM", "KPIECE1", "BITstar"] {
        let mut session = PlannerSession::new();
        for round in 0..3 {
            let what = format!("{planner}, round {round}");
            let s = settings(planner, round + 1);
            let path = session
                .plan(&query(&START, &goals()), &passage, &s)
                .expect(&what);
            assert_valid_path(&path, &START, &goals(), &exact, &what);
            let path = session
                .plan(&query(&OTHER_START, &other_goals()), &passage, &s)
                .expect(&what);
            assert_valid_path(&path, &OTHER_START, &other_goals(), &exact, &what);
        }
    }
}

/// Every planner of the table plans two different queries one after the other in one
/// session: the second path starts at the second start and ends at the second goal (the
/// first query's states do not leak into it). As in `tests/ompl_bridge.rs`, under valgrind
/// (time scale above 1) a planner may answer `NoPlan`.
#[test]
fn every_planner_plans_query_after_query_in_a_session() {
    let mut failures = Vec::new();
    for name in planner_names() {
        let mut session = PlannerSession::new();
        let s = PlannerSettings {
            time_limit_s: 1.0 * time_scale(),
            ..settings(&name, 5)
        };
        for (start, goals) in [
            (START, goals()),
            (OTHER_START, other_goals()),
            (START, goals()),
        ] {
            match session.plan(&query(&start, &goals), &free, &s) {
                Ok(path) => assert_valid_path(&path, &start, &goals, &free, &name),
                Err(Error::NoPlan { why, .. }) if time_scale() > 1.0 => {
                    eprintln!("{name} found no plan under the time scale: {why}")
                }
                Err(err) => failures.push(format!("{name}: {err}")),
            }
        }
    }
    assert!(failures.is_empty(), "planners that failed: {failures:#?}");
}

/// A session set up for other settings sets OMPL up again: the paths are a fresh set-up's.
#[test]
fn a_session_follows_changed_settings() {
    let mut session = PlannerSession::new();
    let coarse = settings("RRTConnect", 3);
    let fine = PlannerSettings {
        resolution: 0.001,
        simplify: false,
        ..coarse.clone()
    };
    let prm = settings("PRM", 3);
    let goals = goals();
    let q = query(&START, &goals);
    session.plan(&q, &passage, &coarse).expect("coarse");
    assert!(session.fits(&q, &coarse));
    assert!(!session.fits(&q, &fine));
    assert_eq!(
        session.plan(&q, &passage, &fine).expect("fine"),
        plan(&q, &passage, &fine).expect("fine, fresh")
    );
    let path = session.plan(&q, &passage, &prm).expect("PRM");
    assert_valid_path(&path, &START, &goals, &exact, "PRM after RRTConnect");
    assert_eq!(
        session.plan(&q, &passage, &coarse).expect("coarse again"),
        plan(&q, &passage, &coarse).expect("coarse, fresh")
    );
    // A refused parameter is refused by a session too, and the next query still plans.
    let refused = PlannerSettings {
        params: vec![("range".into(), "not a number".into())],
        ..coarse.clone()
    };
    assert!(matches!(
        session.plan(&q, &passage, &refused),
        Err(Error::PlannerParameter { .. })
    ));
    assert_eq!(
        session
            .plan(&q, &passage, &coarse)
            .expect("after the refusal"),
        plan(&q, &passage, &coarse).expect("coarse, fresh")
    );
}

/// `plan_reusing` (this thread's sessions) gives `plan`'s paths, several arms' worth of
/// bounds interleaved.
#[test]
fn plan_reusing_gives_plans_paths() {
    let wide_upper = [2.0, 1.0];
    let wide_goals = vec![vec![1.8, 0.9]];
    let wide = MotionQuery {
        lower: &LOWER,
        upper: &wide_upper,
        start: &START,
        goals: &wide_goals,
    };
    let goals = goals();
    let narrow = query(&START, &goals);
    for seed in 1..=4 {
        let s = settings("RRTConnect", seed);
        let fresh = plan(&narrow, &passage, &s).expect("fresh");
        let fresh_wide = plan(&wide, &passage, &s).expect("fresh, wide");
        for _ in 0..2 {
            assert_eq!(plan_reusing(&narrow, &passage, &s).expect("reused"), fresh);
            assert_eq!(
                plan_reusing(&wide, &passage, &s).expect("reused, wide"),
                fresh_wide
            );
        }
    }
}

/// Passes `is_valid`, panics in `check_batch`: the panic is caught as in `is_valid`.
struct PanicsInBatches;

impl StateValidity for PanicsInBatches {
    fn is_valid(&self, _: &[f64]) -> bool {
        true
    }

    fn check_batch(&self, _: &[f64], _: &mut [bool]) {
        panic!("batch exploded");
    }
}

#[test]
fn a_panic_in_check_batch_is_reported_and_the_session_plans_on() {
    let mut session = PlannerSession::new();
    for planner in ["RRTConnect", "PRM", "KPIECE1"] {
        let s = settings(planner, 1);
        let started = Instant::now();
        match session.plan(&query(&START, &goals()), &PanicsInBatches, &s) {
            Err(Error::CheckerPanic(message)) => {
                assert!(message.contains("batch exploded"), "{planner}: {message}")
            }
            other => panic!("{planner}: expected CheckerPanic, got {other:?}"),
        }
        assert!(
            started.elapsed() < Duration::from_secs(4),
            "{planner} did not stop on the panic"
        );
        let path = session
            .plan(&query(&START, &goals()), &passage, &s)
            .expect("the session plans on");
        assert_valid_path(&path, &START, &goals(), &exact, planner);
    }
}

/// A wall without a gap, each state taking `delay` to check, alone or in a batch: no plan
/// exists.
struct SlowBatches {
    delay: Duration,
    batches: AtomicUsize,
}

fn outside_the_wall(q: &[f64]) -> bool {
    !(0.45..=0.55).contains(&q[0])
}

impl StateValidity for SlowBatches {
    fn is_valid(&self, q: &[f64]) -> bool {
        std::thread::sleep(self.delay);
        outside_the_wall(q)
    }

    fn check_batch(&self, states: &[f64], valid: &mut [bool]) {
        self.batches.fetch_add(1, Ordering::Relaxed);
        std::thread::sleep(self.delay * valid.len() as u32);
        for (q, v) in states.chunks_exact(2).zip(valid.iter_mut()) {
            *v = outside_the_wall(q);
        }
    }
}

#[test]
fn the_time_limit_and_the_cancel_token_hold_with_batches() {
    for planner in ["RRTConnect", "KPIECE1"] {
        let mut session = PlannerSession::new();
        // Fast batches: batched to the end, the limit holds.
        let checker = SlowBatches {
            delay: Duration::from_micros(100),
            batches: AtomicUsize::new(0),
        };
        let limit = 0.3;
        let s = PlannerSettings {
            time_limit_s: limit,
            ..settings(planner, 1)
        };
        let started = Instant::now();
        let result = session.plan(&query(&START, &goals()), &checker, &s);
        let elapsed = started.elapsed().as_secs_f64();
        assert!(
            matches!(result, Err(Error::NoPlan { .. })),
            "{planner}: {result:?}"
        );
        let bound = limit + 0.05 * time_scale();
        assert!(
            (limit..=bound).contains(&elapsed),
            "{planner}: {elapsed:.3} s for a {limit} s limit"
        );
        assert!(checker.batches.load(Ordering::Relaxed) > 10, "{planner}");

        // Slow states (20 ms each): one at a time after the first batch, the limit holds.
        let slow = SlowBatches {
            delay: Duration::from_millis(20),
            batches: AtomicUsize::new(0),
        };
        let started = Instant::now();
        let result = session.plan(&query(&START, &goals()), &slow, &s);
        let elapsed = started.elapsed().as_secs_f64();
        assert!(
            matches!(result, Err(Error::NoPlan { .. })),
            "{planner}: {result:?}"
        );
        assert!(
            (limit..=bound).contains(&elapsed),
            "{planner}, slow states: {elapsed:.3} s for a {limit} s limit"
        );

        // Cancelled from another thread.
        let token = CancelToken::new();
        let cancellable = PlannerSettings {
            time_limit_s: 60.0,
            cancel: Some(token.clone()),
            ..s.clone()
        };
        let (result, after_cancel) = std::thread::scope(|scope| {
            let worker = scope.spawn(|| {
                let result = session.plan(&query(&START, &goals()), &checker, &cancellable);
                (result, Instant::now())
            });
            std::thread::sleep(Duration::from_millis(200));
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
            after_cancel < Duration::from_millis(100).mul_f64(time_scale()),
            "{planner}: returned {after_cancel:?} after the cancel"
        );
    }
}
