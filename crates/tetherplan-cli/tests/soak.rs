//! The soak command's core on a few random tasks: every returned plan re-checks clean.

use std::path::Path;
use tetherplan::scene::Scene;
use tetherplan_cli::experiment::soak::soak;

#[test]
fn random_tasks_return_only_safe_plans_and_are_reproducible() {
    let scene = paper();
    let counts = soak(&scene, 4, 11).expect("runs");
    assert_eq!(counts.tasks, 4);
    assert_eq!(counts.violations, 0, "{counts:?}");
    assert!(counts.plans <= counts.tasks);
    assert_eq!(counts.times_s.len(), 4);
    // The same seed gives the same outcomes (the times vary with the machine).
    let outcomes = |c: &tetherplan_cli::experiment::soak::SoakCounts| {
        (c.plans, c.violating.clone(), c.failures.clone())
    };
    let again = soak(&scene, 4, 11).expect("runs");
    assert_eq!(outcomes(&again), outcomes(&counts));
    // The report ends with the plans and violations, after the causes and the times.
    let report = counts.report();
    let lines: Vec<&str> = report.lines().collect();
    let last = format!("plans: {}/4, violations: 0", counts.plans);
    assert_eq!(lines.last().copied(), Some(last.as_str()));
    assert!(lines
        .iter()
        .any(|l| l.starts_with("failures by cause: no IK at the start ")));
    assert!(lines
        .iter()
        .any(|l| l.starts_with("time per task: median ")));
}

/// Asserts that the soak's tasks of `seeds` each return a plan, and that it re-checks clean.
fn each_plans_clean(seeds: &[u64]) {
    let scene = paper();
    for &seed in seeds {
        let counts = soak(&scene, 1, seed).expect("runs");
        assert_eq!(counts.plans, 1, "seed {seed}: {counts:?}");
        assert_eq!(counts.violations, 0, "seed {seed}: {counts:?}");
    }
}

fn paper() -> Scene {
    Scene::load(
        &Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../..")).join("assets/scenes/paper.toml"),
    )
    .expect("paper scene")
}

/// Tasks in which the soak once found a grazing contact with the table (the tool in a
/// transfer, the left wrist returning home) that the certifier's 0.5° check had missed;
/// the planner's margin around the static scene keeps their plans clear of it.
#[test]
fn the_tasks_that_once_grazed_the_table_now_plan_clear_of_it() {
    each_plans_clean(&[47, 308]);
}

/// Tasks whose plans the soak once found touching the table or the torso in a transfer:
/// OMPL's B-spline smoothing had left a path that touches an invalid region (OMPL only warns
/// about it); the bridge now keeps the planner's own, checked path then.
#[test]
fn the_tasks_whose_smoothed_transfers_touched_the_scene_now_plan_clear_of_it() {
    each_plans_clean(&[1146, 1212, 1225, 1747]);
}

/// Tasks whose plans the soak once found with the giver's fingers grazing the receiver's as
/// the giver returned home after a handover, between two states of the 0.5° certificate: the
/// certifier now proves every pair apart between the states it checks, refuses that motion,
/// and the regrasp planner plans another.
#[test]
fn the_tasks_whose_fingers_grazed_after_a_handover_now_plan_clear_of_them() {
    each_plans_clean(&[3022, 8963]);
}
