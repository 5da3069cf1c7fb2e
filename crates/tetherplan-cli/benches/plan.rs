//! Planning time of the paper scene: one transit (home → pre-grasp set) and one transfer
//! (grasp → goal set) of the first usable grasp with RRTConnect and PRM, and the whole single-arm
//! task. Start and goal configurations are computed once, as `single_arm::plan` does. The
//! task's own motions (`FreeMotion::plan`) try the straight motion to a goal first.
//!
//! With the real UR3 of `scripts/fetch-robots.sh` (STL meshes), also its query from
//! q0 = (0, −1.57, 1.57, −1.57, −1.57, 0) to q1 = (1.5, −1, 1, −1, −1.5, 0.5) with RRTConnect,
//! no obstacles: the query `benches/peers/mplib_ur3.py` times in mplib.
//!
//! The per-query set-up cost: a trivial query (a goal 0.01 rad from the start, every state
//! valid) through a fresh OMPL set-up and through a planner session kept across queries.
//!
//! RRTConnect is deterministic for a given seed, so each iteration uses the next of
//! `SEEDS` seeds: the median is over different (reproducible) planning runs, not one run.

mod support;

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Duration;
use tetherplan::motion::checker::ArmChecker;
use tetherplan::motion::ompl::{self, MotionQuery, PlannerSettings};
use tetherplan::regrasp::{self, RegraspSettings};
use tetherplan::task::single_arm;

/// Number of distinct seeds cycled through.
const SEEDS: u64 = 32;

fn bench_motion(
    c: &mut Criterion,
    name: &str,
    query: &MotionQuery,
    checker: &ArmChecker,
    settings: &PlannerSettings,
) {
    let mut settings = settings.clone();
    // Outside the timed loop: how many states one plan checks, for each seed.
    let checks: Vec<usize> = (1..=SEEDS)
        .map(|seed| {
            let count = AtomicUsize::new(0);
            let counting = |q: &[f64]| {
                count.fetch_add(1, Ordering::Relaxed);
                checker.check(q)
            };
            settings.seed = seed;
            // The count matters, not the path.
            let _ = ompl::plan(query, &counting, &settings);
            count.into_inner()
        })
        .collect();
    let mut sorted = checks.clone();
    sorted.sort_unstable();
    println!(
        "{name}: states checked per plan over {SEEDS} seeds: median {}, min {}, max {}",
        sorted[sorted.len() / 2],
        sorted[0],
        sorted[sorted.len() - 1]
    );
    let mut seed = 0;
    let mut failures = 0;
    c.bench_function(name, |b| {
        b.iter(|| {
            seed = seed % SEEDS + 1;
            settings.seed = seed;
            let path = ompl::plan(black_box(query), checker, &settings);
            failures += usize::from(path.is_err());
            black_box(path)
        })
    });
    println!("{name}: {failures} failed plans");
}

/// The set-up cost of a query: a trivial query in the bounds of `query`, from its start to
/// a goal 0.01 rad away in every joint, every state valid, with the default planner
/// settings (RRTConnect), through a fresh set-up (`ompl::plan`) and through a planner
/// session kept across queries. The states it checks are counted (outside the timed loop),
/// so that their part of the time can be told apart.
fn bench_overhead(c: &mut Criterion, query: &MotionQuery) {
    let goals = vec![query.start.iter().map(|q| q + 0.01).collect::<Vec<f64>>()];
    let trivial = MotionQuery {
        goals: &goals,
        ..*query
    };
    let settings = PlannerSettings::default();
    let count = AtomicUsize::new(0);
    let counting = |_: &[f64]| {
        count.fetch_add(1, Ordering::Relaxed);
        true
    };
    let path = ompl::plan(&trivial, &counting, &settings).expect("the trivial query plans");
    println!(
        "trivial query: {} states checked, {} waypoints",
        count.into_inner(),
        path.len()
    );
    let free = |_: &[f64]| true;
    c.bench_function("trivial query, fresh set-up", |b| {
        b.iter(|| black_box(ompl::plan(black_box(&trivial), &free, &settings)))
    });
    let mut session = ompl::PlannerSession::new();
    c.bench_function("trivial query, reused session", |b| {
        b.iter(|| black_box(session.plan(black_box(&trivial), &free, &settings)))
    });
}

fn bench_plan(c: &mut Criterion) {
    let scene = support::paper_scene();
    let (world, task) = (&scene.world, &scene.task);
    let group = world.arm(&task.arm).expect("the task arm is a group");
    let motions = support::paper_motions(&scene);
    let (grasp, transit_motion, transfer_motion) =
        (&motions.grasp, &motions.transit, &motions.transfer);
    let (lower, upper) = (&group.chain().lower()[..], &group.chain().upper()[..]);
    let transit = MotionQuery {
        lower,
        upper,
        start: &transit_motion.start,
        goals: &transit_motion.goals,
    };
    let transfer = MotionQuery {
        lower,
        upper,
        start: &transfer_motion.start,
        goals: &transfer_motion.goals,
    };
    println!(
        "grasp `{}`: transit: {} goal configurations; transfer: {} goal configurations",
        grasp,
        transit.goals.len(),
        transfer.goals.len()
    );
    println!(
        "motion-check resolution {:.2e} of the joint space's extent",
        transit_motion.planner.resolution
    );
    let rrt = transit_motion.planner.clone();
    // PRM has no `range`; stop at its first solution, within a time limit.
    let prm = PlannerSettings {
        planner: "PRM".into(),
        params: Vec::new(),
        time_limit_s: 2.0,
        stop_at_first_solution: true,
        ..rrt.clone()
    };
    let (tc, fc) = (&transit_motion.checker, &transfer_motion.checker);
    // The task's own free motions: the straight motion to the nearest goal when it is
    // valid, OMPL otherwise.
    for (name, motion) in [
        ("transit motion, straight first", transit_motion),
        ("transfer motion, straight first", transfer_motion),
    ] {
        let planned = motion.plan().expect("the motion plans");
        println!("{name}: {} waypoints", planned.len());
        c.bench_function(name, |b| b.iter(|| black_box(motion.plan())));
    }
    bench_overhead(c, &transit);
    bench_motion(c, "transit plan, RRTConnect", &transit, tc, &rrt);
    bench_motion(c, "transfer plan, RRTConnect", &transfer, fc, &rrt);
    bench_motion(c, "transit plan, PRM", &transit, tc, &prm);
    bench_motion(c, "transfer plan, PRM", &transfer, fc, &prm);
    let regrasp_settings = RegraspSettings::default();
    let mut group_of_tasks = c.benchmark_group("task");
    group_of_tasks.sample_size(10);
    group_of_tasks.bench_function(
        "regrasp task (paper scene): graph, motions, certification",
        |b| {
            b.iter(|| {
                black_box(regrasp::plan(
                    world,
                    task,
                    &scene.settings,
                    &regrasp_settings,
                ))
            })
        },
    );
    group_of_tasks.finish();
    c.bench_function("single-arm task (paper scene)", |b| {
        b.iter(|| black_box(single_arm::plan(world, task, &scene.settings)))
    });
    let dir = tempfile::tempdir().expect("a temporary folder");
    if let Some(mesh) = support::mesh_ur3_scene(dir.path()) {
        let checker = support::mesh_ur3_checker(&mesh);
        let group = mesh.world.arm("arm").expect("the arm group");
        let goals = vec![support::MESH_Q1.to_vec()];
        let query = MotionQuery {
            lower: group.chain().lower(),
            upper: group.chain().upper(),
            start: &support::MESH_Q0,
            goals: &goals,
        };
        let settings = support::mesh_ur3_planner(&mesh);
        bench_motion(
            c,
            "mesh UR3 q0 → q1, RRTConnect",
            &query,
            &checker,
            &settings,
        );
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(20)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    targets = bench_plan
}
criterion_main!(benches);
