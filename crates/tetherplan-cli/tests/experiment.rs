//! The paper's experiment: cells, labels, tables and CSV.

use std::path::Path;
use tetherplan_cli::experiment::{self, table, Label};
use tetherplan::regrasp::RegraspSettings;
use tetherplan::scene::Scene;

fn paper() -> Scene {
    Scene::load(&Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../..")).join("assets/scenes/paper.toml"))
        .expect("paper scene")
}

#[test]
fn cells_are_labelled_by_the_independent_checker() {
    let scene = paper();
    let settings = RegraspSettings::default();
    let upright = experiment::run_cell(&scene, &settings, true, 0.0, 10.0).expect("runs");
    assert_eq!(upright.label, Label::Success, "{:?}", upright.reason);
    let plan = upright.plan.as_ref().expect("a plan");
    assert!(plan.certified);
    assert!(upright.peak_torque.iter().any(|&t| t > 0.0));
    assert_eq!(upright.handovers, experiment::handovers(plan));
    // The bundled grasps cannot take the tool lying on its side (roll 90°): no plan, and the
    // reason says where it failed.
    let lying = experiment::run_cell(&scene, &settings, true, 90.0, 0.0).expect("runs");
    assert_eq!(lying.label, Label::NoPlan);
    assert!(lying.plan.is_none());
    assert!(
        lying.reason.as_deref().is_some_and(|r| r.contains("start")),
        "{:?}",
        lying.reason
    );

    let cells = vec![upright, lying];
    let text = table::render(&cells, &["left_arm", "right_arm"]);
    assert!(text.contains("constrained: tetherplan") && text.contains("unconstrained: tetherplan"));
    assert!(
        text.contains("success: constrained 50.0% (paper 77.5%)"),
        "{text}"
    );
    let dir = tempfile::tempdir().expect("temp dir");
    let csv = dir.path().join("experiment.csv");
    table::write_csv(&cells, &["left_arm", "right_arm"], &csv).expect("writes");
    let text = std::fs::read_to_string(&csv).expect("reads");
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("mode,start_roll_deg,goal_pitch_deg,label,symbol,planning_time_s,handovers,peak_torque_left_arm_nm,peak_torque_right_arm_nm,reason")
    );
    assert!(lines
        .next()
        .is_some_and(|l| l.starts_with("constrained,0,10,success,∘,")));
    assert!(lines
        .next()
        .is_some_and(|l| l.starts_with("constrained,90,0,no_plan,⊗,")));
}

#[test]
fn the_published_tables_match_the_published_rates() {
    let successes = |rows: &[&str]| {
        rows.iter()
            .flat_map(|r| r.chars())
            .filter(|&c| c == '∘')
            .count()
    };
    assert_eq!(successes(&table::PAPER_CONSTRAINED), 31); // 77.5% of 40
                                                          // The unconstrained table as printed counts 22 successes (55%); the paper's text says
                                                          // 57.5%. Both are quoted as published.
    assert_eq!(successes(&table::PAPER_UNCONSTRAINED), 22);
    assert_eq!(table::median(&[3.0, 1.0, 2.0]), 2.0);
    assert_eq!(table::median(&[4.0, 1.0, 2.0, 3.0]), 2.5);
}
