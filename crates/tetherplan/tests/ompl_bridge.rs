//! Tests of the OMPL bridge: planning, planner table, parameters, errors, seeds.
//!
//! The time limits of the tests that must find a plan are multiplied by
//! `TETHERPLAN_TEST_TIME_SCALE` (default 1), which `scripts/memcheck.sh` sets for its runs
//! under valgrind.
//!
//! Plans with the OMPL bridge: built with the `ompl` feature (the default).
#![cfg(feature = "ompl")]

mod time_scale;

use tetherplan::motion::ompl::{
    plan, planner_names, planner_parameters, MotionQuery, PlannerSettings, StateValidity,
};
use tetherplan::Error;
use time_scale::time_scale;

const LOWER: [f64; 2] = [0.0, 0.0];
const UPPER: [f64; 2] = [1.0, 1.0];

/// Unit square with a wall at x in [0.45, 0.55], open only for y in [0.48, 0.52], the wall
/// grown by `margin` on every side.
///
/// OMPL checks a segment at discrete states at most `resolution · extent` apart (0.005 · √2
/// by default), so a segment may clip a corner by up to half of that. Planning against the
/// wall grown by more than half a step guarantees that the exact wall (`margin` 0), used to
/// re-check the path densely, is never touched: the way callers plan with a margin and
/// certify with an independent dense check.
struct NarrowPassage {
    margin: f64,
}

impl StateValidity for NarrowPassage {
    fn is_valid(&self, q: &[f64]) -> bool {
        let m = self.margin;
        let in_wall = (0.45 - m..=0.55 + m).contains(&q[0]);
        let in_gap = (0.48 + m..=0.52 - m).contains(&q[1]);
        !in_wall || in_gap
    }
}

/// The wall used for planning.
const PLANNING_WALL: NarrowPassage = NarrowPassage { margin: 0.004 };
/// The exact wall, for dense re-checks.
const EXACT_WALL: NarrowPassage = NarrowPassage { margin: 0.0 };

fn free(_: &[f64]) -> bool {
    true
}

/// The default settings of `planner`, with the time limit stretched by the time scale.
fn settings(planner: &str) -> PlannerSettings {
    PlannerSettings {
        planner: planner.to_string(),
        time_limit_s: PlannerSettings::default().time_limit_s * time_scale(),
        ..PlannerSettings::default()
    }
}

fn query<'a>(start: &'a [f64], goals: &'a [Vec<f64>]) -> MotionQuery<'a> {
    MotionQuery {
        lower: &LOWER,
        upper: &UPPER,
        start,
        goals,
    }
}

/// Asserts that `path` starts at `start`, ends at one of `goals`, and that every state and
/// every straight segment (re-checked at steps of 1e-4) is valid; returns the goal index.
fn assert_valid_path(
    path: &[Vec<f64>],
    start: &[f64],
    goals: &[Vec<f64>],
    checker: &dyn StateValidity,
) -> usize {
    assert!(path.len() >= 2, "path too short: {path:?}");
    assert_eq!(path[0], start);
    let last = path.last().map(Vec::as_slice).unwrap_or_default();
    let goal = goals.iter().position(|g| g.as_slice() == last);
    let goal = goal.unwrap_or_else(|| panic!("path ends at {last:?}, not at a goal"));
    for pair in path.windows(2) {
        let (a, b) = (&pair[0], &pair[1]);
        assert_eq!(a.len(), 2);
        let length = a
            .iter()
            .zip(b)
            .map(|(x, y)| (x - y).powi(2))
            .sum::<f64>()
            .sqrt();
        let steps = (length / 1e-4).ceil().max(1.0) as usize;
        for k in 0..=steps {
            let t = k as f64 / steps as f64;
            let q: Vec<f64> = a.iter().zip(b).map(|(x, y)| x + t * (y - x)).collect();
            assert!(
                checker.is_valid(&q),
                "invalid state {q:?} on segment {a:?} -> {b:?}"
            );
        }
    }
    goal
}

fn crosses_gap(path: &[Vec<f64>]) -> bool {
    path.iter().any(|q| q[0] > 0.55) && path.iter().any(|q| q[0] < 0.45)
}

#[test]
fn rrtconnect_solves_narrow_passage() {
    let start = [0.1, 0.1];
    let goals = vec![vec![0.9, 0.9]];
    let path = plan(
        &query(&start, &goals),
        &PLANNING_WALL,
        &settings("RRTConnect"),
    )
    .expect("plan");
    assert_eq!(assert_valid_path(&path, &start, &goals, &EXACT_WALL), 0);
    assert!(crosses_gap(&path));
}

#[test]
fn prm_solves_narrow_passage() {
    let start = [0.1, 0.8];
    let goals = vec![vec![0.9, 0.2]];
    // PRM stops at its first solution, so a generous limit costs nothing when it finds one.
    // (Under valgrind its solution-check thread starved without --fair-sched=yes, which
    // scripts/memcheck.sh now passes.)
    let settings = PlannerSettings {
        time_limit_s: 10.0 * time_scale(),
        ..settings("PRM")
    };
    let path = plan(&query(&start, &goals), &PLANNING_WALL, &settings).expect("plan");
    assert_valid_path(&path, &start, &goals, &EXACT_WALL);
    assert!(crosses_gap(&path));
}

#[test]
fn unsimplified_path_is_valid_too() {
    let start = [0.2, 0.3];
    let goals = vec![vec![0.8, 0.6]];
    let settings = PlannerSettings {
        simplify: false,
        ..settings("RRTConnect")
    };
    let path = plan(&query(&start, &goals), &PLANNING_WALL, &settings).expect("plan");
    assert_valid_path(&path, &start, &goals, &EXACT_WALL);
}

/// Valid except in a square ring (outer box (0.05, 0.35)², inner box (0.1, 0.3)²) grown by
/// `margin`: the inside of the ring is unreachable from outside.
fn enclosure(margin: f64) -> impl Fn(&[f64]) -> bool + Send + Sync {
    move |q: &[f64]| {
        let within = |lo: f64, hi: f64| q.iter().all(|v| *v > lo && *v < hi);
        !within(0.05 - margin, 0.35 + margin) || within(0.1 + margin, 0.3 - margin)
    }
}

#[test]
fn goal_set_is_reachable_through_any_member() {
    // The first goal lies inside the ring (unreachable), the second outside.
    let start = [0.9, 0.9];
    let goals = vec![vec![0.2, 0.2], vec![0.6, 0.1]];
    let settings = PlannerSettings {
        time_limit_s: 0.5 * time_scale(),
        ..settings("RRTConnect")
    };
    let path = plan(&query(&start, &goals), &enclosure(0.004), &settings).expect("plan");
    assert_eq!(assert_valid_path(&path, &start, &goals, &enclosure(0.0)), 1);
}

/// Every planner solves an easy problem. Under valgrind (`TETHERPLAN_TEST_TIME_SCALE` above 1)
/// threads run one at a time, and a planner that checks for a solution in a thread of its own
/// (SPARStwo) may end its roadmap before that thread looks: there a planner may answer
/// `NoPlan`, and only another error, or an invalid path, fails.
#[test]
fn every_planner_in_the_table_solves_an_easy_problem() {
    let names = planner_names();
    assert!(
        names.len() >= 30,
        "only {} planners: {names:?}",
        names.len()
    );
    let start = [0.1, 0.2];
    let goals = vec![vec![0.8, 0.9], vec![0.9, 0.1]];
    let mut failures = Vec::new();
    for name in &names {
        let settings = PlannerSettings {
            time_limit_s: 2.0 * time_scale(),
            ..settings(name)
        };
        match plan(&query(&start, &goals), &free, &settings) {
            Ok(path) => {
                assert_valid_path(&path, &start, &goals, &free);
            }
            Err(Error::NoPlan { why, .. }) if time_scale() > 1.0 => {
                eprintln!("{name} found no plan under the time scale: {why}")
            }
            Err(err) => failures.push(format!("{name}: {err}")),
        }
    }
    assert!(failures.is_empty(), "planners that failed: {failures:#?}");
}

#[test]
fn unknown_planner_lists_all_names() {
    let start = [0.1, 0.1];
    let goals = vec![vec![0.9, 0.9]];
    let err = plan(&query(&start, &goals), &free, &settings("NoSuchPlanner")).unwrap_err();
    match &err {
        Error::UnknownPlanner { name, valid } => {
            assert_eq!(name, "NoSuchPlanner");
            assert_eq!(valid, &planner_names());
        }
        other => panic!("expected UnknownPlanner, got {other:?}"),
    }
    let text = err.to_string();
    for name in ["RRTConnect", "PRM", "BITstar", "KPIECE1"] {
        assert!(text.contains(name), "{text}");
    }
    assert!(matches!(
        planner_parameters("NoSuchPlanner"),
        Err(Error::UnknownPlanner { .. })
    ));
}

#[test]
fn planner_parameters_come_from_ompl() {
    let rrtc = planner_parameters("RRTConnect").expect("params");
    assert!(rrtc.contains(&"range".to_string()), "{rrtc:?}");
    let prm = planner_parameters("PRM").expect("params");
    assert!(
        prm.contains(&"max_nearest_neighbors".to_string()),
        "{prm:?}"
    );
}

#[test]
fn unknown_parameter_lists_the_planners_parameters() {
    let start = [0.1, 0.1];
    let goals = vec![vec![0.9, 0.9]];
    let settings = PlannerSettings {
        params: vec![
            ("range".into(), "0.1".into()),
            ("no_such_key".into(), "3".into()),
        ],
        ..settings("RRTConnect")
    };
    match plan(&query(&start, &goals), &free, &settings) {
        Err(Error::PlannerParameter {
            planner,
            key,
            value,
            valid,
        }) => {
            assert_eq!(planner, "RRTConnect");
            assert_eq!(key, "no_such_key");
            assert_eq!(value, "3");
            assert_eq!(valid, planner_parameters("RRTConnect").expect("params"));
        }
        other => panic!("expected PlannerParameter, got {other:?}"),
    }
    let bad_value = PlannerSettings {
        params: vec![("range".into(), "far".into())],
        ..settings
    };
    assert!(matches!(
        plan(&query(&start, &goals), &free, &bad_value),
        Err(Error::PlannerParameter { key, .. }) if key == "range"
    ));
}

#[test]
fn valid_parameter_is_applied() {
    // With range 0.1 an unsimplified RRTConnect path has no step longer than 0.1.
    let start = [0.05, 0.05];
    let goals = vec![vec![0.95, 0.95]];
    let settings = PlannerSettings {
        params: vec![("range".into(), "0.1".into())],
        simplify: false,
        ..settings("RRTConnect")
    };
    let path = plan(&query(&start, &goals), &free, &settings).expect("plan");
    assert!(path.len() >= 13, "{} states", path.len());
    for pair in path.windows(2) {
        let d = ((pair[0][0] - pair[1][0]).powi(2) + (pair[0][1] - pair[1][1]).powi(2)).sqrt();
        assert!(d <= 0.1 + 1e-9, "step {d}");
    }
}

#[test]
fn checker_panic_is_reported_and_process_survives() {
    let start = [0.1, 0.1];
    let goals = vec![vec![0.9, 0.9]];
    let panicking = |q: &[f64]| {
        if q[0] > 0.3 {
            panic!("checker exploded at x = {}", q[0]);
        }
        true
    };
    for planner in ["RRTConnect", "PRM", "pRRT"] {
        let settings = PlannerSettings {
            time_limit_s: 5.0,
            ..settings(planner)
        };
        let started = std::time::Instant::now();
        match plan(&query(&start, &goals), &panicking, &settings) {
            Err(Error::CheckerPanic(message)) => {
                assert!(message.contains("checker exploded"), "{message}")
            }
            other => panic!("{planner}: expected CheckerPanic, got {other:?}"),
        }
        assert!(
            started.elapsed().as_secs_f64() < 4.0,
            "{planner} did not stop on the panic"
        );
    }
    // The process and the bridge still work.
    assert!(plan(&query(&start, &goals), &free, &PlannerSettings::default()).is_ok());
}

#[test]
fn cpp_exception_becomes_ompl_error() {
    let start = [0.1, 0.1];
    let goals = vec![vec![0.9, 0.9]];
    for resolution in [0.0, 1.5] {
        let settings = PlannerSettings {
            resolution,
            ..PlannerSettings::default()
        };
        match plan(&query(&start, &goals), &free, &settings) {
            Err(Error::Ompl(message)) => assert!(message.contains("fraction"), "{message}"),
            other => panic!("expected Ompl error, got {other:?}"),
        }
    }
}

#[test]
fn bad_queries_are_rejected_naming_the_problem() {
    let ok_goals = vec![vec![0.9, 0.9]];
    let short_goal = vec![vec![0.5]];
    let outside_goal = vec![vec![0.5, 0.5], vec![-0.5, 0.5]];
    let cases: Vec<(MotionQuery, &str)> = vec![
        (
            MotionQuery {
                lower: &[],
                upper: &[],
                start: &[],
                goals: &ok_goals,
            },
            "no joints",
        ),
        (
            MotionQuery {
                lower: &LOWER,
                upper: &[1.0],
                start: &[0.1, 0.1],
                goals: &ok_goals,
            },
            "`upper`",
        ),
        (
            MotionQuery {
                lower: &LOWER,
                upper: &UPPER,
                start: &[0.1],
                goals: &ok_goals,
            },
            "`start`",
        ),
        (
            MotionQuery {
                lower: &LOWER,
                upper: &UPPER,
                start: &[0.1, 0.1],
                goals: &[],
            },
            "goal set is empty",
        ),
        (
            MotionQuery {
                lower: &LOWER,
                upper: &UPPER,
                start: &[0.1, 0.1],
                goals: &short_goal,
            },
            "`goals[0]`",
        ),
        (
            MotionQuery {
                lower: &LOWER,
                upper: &UPPER,
                start: &[f64::NAN, 0.1],
                goals: &ok_goals,
            },
            "`start[0]`",
        ),
        (
            MotionQuery {
                lower: &[0.0, 1.0],
                upper: &UPPER,
                start: &[0.1, 1.0],
                goals: &ok_goals,
            },
            "joint 1",
        ),
        (
            MotionQuery {
                lower: &LOWER,
                upper: &UPPER,
                start: &[0.1, 1.5],
                goals: &ok_goals,
            },
            "`start[1]`",
        ),
        (
            MotionQuery {
                lower: &LOWER,
                upper: &UPPER,
                start: &[0.1, 0.1],
                goals: &outside_goal,
            },
            "`goals[1][0]`",
        ),
    ];
    for (q, expected) in cases {
        match plan(&q, &free, &PlannerSettings::default()) {
            Err(Error::Query(message)) => {
                assert!(message.contains(expected), "{message} lacks {expected}")
            }
            other => panic!("expected Query error with {expected}, got {other:?}"),
        }
    }
    let start = [0.1, 0.1];
    for time_limit_s in [0.0, f64::INFINITY] {
        let settings = PlannerSettings {
            time_limit_s,
            ..PlannerSettings::default()
        };
        match plan(&query(&start, &ok_goals), &free, &settings) {
            Err(Error::Query(message)) => assert!(message.contains("time_limit_s"), "{message}"),
            other => panic!("expected Query error, got {other:?}"),
        }
    }
}

#[test]
fn unreachable_goal_is_no_plan() {
    let start = [0.1, 0.1];
    let goals = vec![vec![0.9, 0.9]];
    let wall = |q: &[f64]| !(0.45..=0.55).contains(&q[0]);
    let settings = PlannerSettings {
        time_limit_s: 0.2,
        ..PlannerSettings::default()
    };
    match plan(&query(&start, &goals), &wall, &settings) {
        Err(Error::NoPlan { why: message, .. }) => assert!(message.contains("after"), "{message}"),
        other => panic!("expected NoPlan, got {other:?}"),
    }
}

#[test]
fn same_seed_gives_same_rrtconnect_path_after_other_queries() {
    let start = [0.1, 0.1];
    let goals = vec![vec![0.9, 0.9]];
    let first = plan(
        &query(&start, &goals),
        &PLANNING_WALL,
        &PlannerSettings {
            seed: 7,
            ..settings("RRTConnect")
        },
    );
    let first = first.expect("plan");
    let other_start = [0.2, 0.8];
    let other = PlannerSettings {
        seed: 99,
        ..settings("RRTConnect")
    };
    plan(&query(&other_start, &goals), &PLANNING_WALL, &other).expect("plan");
    let again = plan(
        &query(&start, &goals),
        &PLANNING_WALL,
        &PlannerSettings {
            seed: 7,
            ..settings("RRTConnect")
        },
    );
    assert_eq!(first, again.expect("plan"));
    let unsimplified = PlannerSettings {
        seed: 7,
        simplify: false,
        ..settings("RRTConnect")
    };
    let raw_a = plan(&query(&start, &goals), &PLANNING_WALL, &unsimplified).expect("plan");
    let raw_b = plan(&query(&start, &goals), &PLANNING_WALL, &unsimplified).expect("plan");
    assert_eq!(raw_a, raw_b);
    let seed8 = PlannerSettings {
        seed: 8,
        simplify: false,
        ..settings("RRTConnect")
    };
    let raw_c = plan(&query(&start, &goals), &PLANNING_WALL, &seed8).expect("plan");
    assert_ne!(
        raw_a, raw_c,
        "a different seed should give a different raw path"
    );
}

#[test]
fn optimizing_planners_respect_the_time_limit() {
    let start = [0.1, 0.2];
    let goals = vec![vec![0.8, 0.9], vec![0.9, 0.1]];
    for name in [
        "RRTstar",
        "SORRTstar",
        "InformedRRTstar",
        "BITstar",
        "PRMstar",
        "CForest",
    ] {
        let settings = PlannerSettings {
            time_limit_s: 0.5,
            stop_at_first_solution: false,
            ..settings(name)
        };
        let t0 = std::time::Instant::now();
        let path = plan(&query(&start, &goals), &PLANNING_WALL, &settings).expect("plan");
        let elapsed = t0.elapsed().as_secs_f64();
        assert!((0.45..1.5).contains(&elapsed), "{name} took {elapsed} s");
        assert_valid_path(&path, &start, &goals, &EXACT_WALL);
    }
}

#[test]
fn invalid_start_is_no_plan_naming_the_start() {
    let start = [0.5, 0.1]; // inside the wall
    let goals = vec![vec![0.9, 0.9]];
    match plan(
        &query(&start, &goals),
        &PLANNING_WALL,
        &PlannerSettings::default(),
    ) {
        Err(Error::NoPlan { why: message, .. }) => {
            assert!(message.to_lowercase().contains("start"), "{message}")
        }
        other => panic!("expected NoPlan, got {other:?}"),
    }
}

/// A `tracing` writer that keeps everything in memory.
#[derive(Clone, Default)]
struct Captured(std::sync::Arc<std::sync::Mutex<Vec<u8>>>);

impl std::io::Write for Captured {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.0
            .lock()
            .map_err(|_| std::io::Error::other("poisoned"))?
            .extend_from_slice(buf);
        Ok(buf.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

#[test]
fn ompl_log_goes_to_tracing() {
    tetherplan::motion::ompl::forward_logs_to_tracing();
    let captured = Captured::default();
    let writer = captured.clone();
    let subscriber = tracing_subscriber::fmt()
        .with_max_level(tracing::Level::DEBUG)
        .with_ansi(false)
        .with_writer(move || writer.clone())
        .finish();
    let start = [0.1, 0.1];
    let goals = vec![vec![0.9, 0.9]];
    tracing::subscriber::with_default(subscriber, || {
        plan(&query(&start, &goals), &free, &PlannerSettings::default()).expect("plan");
    });
    let text = String::from_utf8_lossy(&captured.0.lock().expect("lock")).to_string();
    let line = text
        .lines()
        .find(|l| l.contains("RRTConnect"))
        .unwrap_or_else(|| panic!("no OMPL line in {text:?}"));
    assert!(line.contains("ompl:"), "{line}");
    assert!(line.contains("INFO") || line.contains("DEBUG"), "{line}");
    assert!(line.contains(".cpp"), "file field missing: {line}");
}

/// An iteration limit ends a hopeless search on its own, long before the time limit.
#[test]
fn an_iteration_limit_ends_the_search_whatever_the_time() {
    // A wall across the whole square: the goal cannot be reached.
    let walled_in = |q: &[f64]| !(q[0] > 0.8 && q[0] < 0.9);
    let goals = vec![vec![0.95, 0.5]];
    let query = MotionQuery {
        lower: &LOWER,
        upper: &UPPER,
        start: &[0.1, 0.5],
        goals: &goals,
    };
    let settings = PlannerSettings {
        time_limit_s: 30.0,
        max_iterations: 2_000,
        ..PlannerSettings::default()
    };
    let started = std::time::Instant::now();
    let first = plan(&query, &walled_in, &settings);
    assert!(matches!(first, Err(Error::NoPlan { .. })), "{first:?}");
    assert!(
        started.elapsed().as_secs_f64() < 10.0,
        "took {:?}",
        started.elapsed()
    );
}

/// A 6-D joint space of ±2π per joint, checked at 0.5° as the tasks check it (the resolution
/// the certifier's joint step asks for), from one corner region to the other.
fn fine_joint_space_settings(planner: &str, params: &[(&str, &str)]) -> PlannerSettings {
    let extent = (6.0 * (4.0 * std::f64::consts::PI).powi(2)).sqrt();
    PlannerSettings {
        params: params
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect(),
        resolution: 0.5_f64.to_radians() / extent,
        time_limit_s: 5.0 * time_scale(),
        max_iterations: 20_000,
        ..settings(planner)
    }
}

fn assert_solves_fine_joint_space(planner: &str, params: &[(&str, &str)]) {
    let lower = [-2.0 * std::f64::consts::PI; 6];
    let upper = [2.0 * std::f64::consts::PI; 6];
    let start = [-2.0; 6];
    let goals = vec![vec![2.0; 6]];
    let query = MotionQuery {
        lower: &lower,
        upper: &upper,
        start: &start,
        goals: &goals,
    };
    let path = plan(&query, &free, &fine_joint_space_settings(planner, params))
        .unwrap_or_else(|err| panic!("{planner} {params:?}: {err}"));
    assert_eq!(path.first().map(Vec::as_slice), Some(start.as_slice()));
    assert_eq!(path.last(), goals.first());
}

#[test]
fn bitrrt_joins_its_trees_at_a_fine_resolution() {
    // OMPL's BiTRRT joins its trees only within 10 checked segments (5° here): never in 6-D.
    assert_solves_fine_joint_space("BiTRRT", &[]);
    assert_solves_fine_joint_space("BiTRRT", &[("range", "0.5")]);
    assert_solves_fine_joint_space("BiTRRT", &[("connection_range", "2.0")]);
}

#[test]
fn lazyprm_connects_its_roadmap_whatever_the_parameter_order() {
    // OMPL's LazyPRM bounds its roadmap edges at the range of the moment a parameter is set:
    // 0 for `range = 0`, or for `max_nearest_neighbors` before `range`.
    assert_solves_fine_joint_space("LazyPRM", &[]);
    assert_solves_fine_joint_space("LazyPRM", &[("range", "0")]);
    assert_solves_fine_joint_space("LazyPRM", &[("max_nearest_neighbors", "8")]);
    assert_solves_fine_joint_space("LazyPRM", &[("max_nearest_neighbors", "8"), ("range", "3")]);
}

#[test]
fn lazyprm_reaches_a_goal_set_through_any_member() {
    // OMPL's LazyPRM takes one goal of a goal set per query: here the first is unreachable.
    let start = [0.9, 0.9];
    let goals = vec![vec![0.2, 0.2], vec![0.6, 0.1]];
    let settings = PlannerSettings {
        time_limit_s: 2.0 * time_scale(),
        ..settings("LazyPRM")
    };
    let path = plan(&query(&start, &goals), &enclosure(0.004), &settings).expect("plan");
    assert_eq!(assert_valid_path(&path, &start, &goals, &enclosure(0.0)), 1);
}
