//! The paper's experiment: cells, labels, tables and CSV.

use std::path::Path;
use tetherplan::regrasp::graph::CostModel;
use tetherplan::regrasp::RegraspSettings;
use tetherplan::scene::Scene;
use tetherplan_cli::experiment::{self, table, Label};

fn paper() -> Scene {
    Scene::load(
        &Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../..")).join("assets/scenes/paper.toml"),
    )
    .expect("paper scene")
}

#[test]
fn cells_are_labelled_by_the_independent_checker() {
    let scene = paper();
    let settings = RegraspSettings::default();
    let setup = experiment::Setup {
        scene: &scene,
        layout: "paper",
        costs: CostModel::Tetherplan,
    };
    let upright = experiment::run_cell(&setup, &settings, true, 0.0, 10.0).expect("runs");
    assert_eq!(upright.label, Label::Success, "{:?}", upright.reason);
    let plan = upright.plan.as_ref().expect("a plan");
    assert!(plan.certified());
    assert!(upright.peak_torque.iter().any(|&t| t > 0.0));
    assert_eq!(upright.handovers, experiment::handovers(plan));
    // The scene's four grasps alone cannot take the tool lying on its side (roll 90°): no
    // plan, and the reason says where it failed. (The sampled grasps can.)
    let mut scene_grasps_only = paper();
    scene_grasps_only
        .task
        .grasps
        .truncate(scene_grasps_only.config.task.grasps.len());
    let setup = experiment::Setup {
        scene: &scene_grasps_only,
        ..setup
    };
    let lying = experiment::run_cell(&setup, &settings, true, 90.0, 0.0).expect("runs");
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
        Some("layout,costs,mode,start_roll_deg,goal_pitch_deg,label,symbol,planning_time_s,handovers,duration_s,segment_durations_s,peak_torque_left_arm_nm,peak_torque_right_arm_nm,reason")
    );
    assert!(lines
        .next()
        .is_some_and(|l| l.starts_with("paper,tetherplan,constrained,0,10,success,∘,")));
    assert!(lines
        .next()
        .is_some_and(|l| l.starts_with("paper,tetherplan,constrained,90,0,no_plan,⊗,")));
}

/// Runs of two cost models are told apart in the tables and the CSV, and Wan's costs plan a
/// certified plan too.
#[test]
fn runs_are_grouped_by_layout_and_costs() {
    let scene = paper();
    let settings = RegraspSettings::default();
    let cells: Vec<experiment::Cell> = [CostModel::Tetherplan, CostModel::Wan]
        .into_iter()
        .map(|costs| {
            let setup = experiment::Setup {
                scene: &scene,
                layout: "paper",
                costs,
            };
            experiment::run_cell(&setup, &settings, true, 0.0, 0.0).expect("runs")
        })
        .collect();
    assert_eq!(cells[1].costs, CostModel::Wan);
    assert_eq!(cells[1].label, Label::Success, "{:?}", cells[1].reason);
    assert_eq!(table::runs(&cells).len(), 2);
    let text = table::render_runs(&cells, &["left_arm", "right_arm"]);
    assert!(
        text.contains("== layout paper, costs tetherplan, 1 tasks"),
        "{text}"
    );
    assert!(
        text.contains("== layout paper, costs wan, 1 tasks"),
        "{text}"
    );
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

/// The handover layout keeps to its rule with the planner's own grasps: in every row only
/// the right arm can pick, in every column only the left arm can place, so every plan of it
/// needs a handover.
#[test]
fn the_handover_layout_needs_a_handover() {
    let scene = Scene::load(
        &Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
            .join("assets/scenes/paper_handover.toml"),
    )
    .expect("the handover layout loads");
    let reach = experiment::reach::reach(&scene).expect("the reach test runs");
    assert_eq!(reach.pick.len(), experiment::START_ROLLS_DEG.len());
    assert_eq!(reach.place.len(), experiment::GOAL_PITCHES_DEG.len());
    assert!(
        reach.pick.iter().all(|arms| arms == &["right_arm"]),
        "{}",
        reach.render()
    );
    assert!(
        reach
            .place
            .iter()
            .all(|arms| !arms.iter().any(|a| a == "right_arm")),
        "{}",
        reach.render()
    );
    assert!(
        reach.place.iter().any(|arms| arms == &["left_arm"]),
        "{}",
        reach.render()
    );
}
