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
        Some("layout,costs,mode,start_roll_deg,goal_pitch_deg,label,symbol,paper_label,paper_symbol,planning_time_s,handovers,duration_s,segment_durations_s,peak_torque_left_arm_nm,peak_torque_right_arm_nm,reason")
    );
    assert!(lines
        .next()
        .is_some_and(|l| l.starts_with("paper,tetherplan,constrained,0,10,success,∘,success,∘,")));
    assert!(lines
        .next()
        .is_some_and(|l| l.starts_with("paper,tetherplan,constrained,90,0,no_plan,⊗,no_plan,⊗,")));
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

/// The paper's criterion on constructed cases, from one certified plan: a cable touched only
/// after the grasp fails ours and passes the paper's; a bend past θ hidden behind an earlier
/// finding of ours is found by the re-check of the whole plan; so is a cable hit before the
/// grasp; no plan fails both.
#[test]
fn the_papers_criterion_labels_what_it_counts() {
    use tetherplan::plan::{CheckKind, SegmentKind, Violation};
    use tetherplan_cli::experiment::oracle::{paper_findings, OracleSettings};
    let scene = paper();
    let setup = experiment::Setup {
        scene: &scene,
        layout: "paper",
        costs: CostModel::Tetherplan,
    };
    let cell =
        experiment::run_cell(&setup, &RegraspSettings::default(), true, 0.0, 20.0).expect("runs");
    assert_eq!(
        (cell.label, cell.paper_label),
        (Label::Success, Label::Success)
    );
    let plan = cell.plan.expect("a plan");
    let oracle = OracleSettings {
        max_joint_step: scene.settings.certify.max_joint_step,
    };
    let clean = paper_findings(&scene.world, &plan, &oracle);
    assert!(clean.bend.is_none() && clean.cable_before_grasp.is_none());
    // The goal is pitched 20°: the whole plan's largest θ is about that.
    assert!(
        (clean.max_theta_deg - plan.max_theta_deg()).abs() < 0.5 && clean.max_theta_deg > 15.0,
        "{} against {}",
        clean.max_theta_deg,
        plan.max_theta_deg()
    );
    let transfer = plan
        .segments
        .iter()
        .position(|s| s.kind == SegmentKind::Transfer)
        .expect("a transfer");
    let failing = |check: CheckKind| {
        let mut failed = plan.clone();
        let certificate = &mut failed.segments[transfer].certificate;
        certificate.certified = false;
        certificate.failure = Some(Violation {
            check,
            segment: transfer,
            waypoint: 1.0,
            detail: "constructed".into(),
        });
        Ok(failed)
    };

    let after_grasp = failing(CheckKind::CableAfterGrasp);
    assert_eq!(Label::of(&after_grasp), Label::Collision);
    assert_eq!(Label::by_paper(&after_grasp, &clean), Label::Success);

    // A threshold of 10° below the goal's 20°: the re-check finds the bend past our
    // (constructed) collision in the same segment.
    let mut config = scene.config.clone();
    config.balancer.threshold_deg = 10.0;
    let strict = tetherplan::scene::Scene::from_config(config).expect("builds");
    let bent = paper_findings(&strict.world, &plan, &oracle);
    let bend = bent.bend.as_ref().expect("a bend past 10°");
    assert!(
        bend.segment >= transfer && bend.what.contains("threshold"),
        "{bend:?}"
    );
    assert!(bent.cable_before_grasp.is_none());
    let collided = failing(CheckKind::Collision);
    assert_eq!(Label::of(&collided), Label::Collision);
    assert_eq!(Label::by_paper(&collided, &bent), Label::Bend);
    // Our certificate's bend counts for the paper too.
    assert_eq!(
        Label::by_paper(&failing(CheckKind::Theta), &clean),
        Label::Bend
    );

    // The anchor moved to where the holding arm's gripper starts: the whole cable runs into
    // it before the grasp.
    let Some(tetherplan::plan::ToolState::Held { arm, .. }) =
        plan.segments.get(transfer).map(|s| s.tool.clone())
    else {
        panic!("the transfer holds the tool");
    };
    let group = scene.world.arm(&arm).expect("the arm");
    let home_tcp = scene
        .world
        .link_poses(&plan.segments[0].certified_path()[0])[group.chain().tip_link()]
    .translation
    .vector;
    let crossed = scene
        .world
        .clone()
        .with_anchor(home_tcp)
        .expect("moves the anchor");
    let hit = paper_findings(&crossed, &plan, &oracle);
    let cable = hit.cable_before_grasp.as_ref().expect("the cable hit");
    assert!(
        cable.segment < transfer && cable.what.contains("cable"),
        "{cable:?}"
    );
    assert_eq!(
        Label::by_paper(&Ok(plan.clone()), &hit),
        Label::CableCollision
    );

    let none: tetherplan::Result<tetherplan::plan::Plan> =
        Err(tetherplan::Error::invalid("task", "constructed"));
    assert_eq!(Label::by_paper(&none, &clean), Label::NoPlan);
}

/// The torque comparison is signed: more torque with the constraint is `+x% (more)`.
#[test]
fn the_torque_change_is_signed() {
    assert_eq!(table::relative_change(1.123, 1.0), "+12.3% (more)");
    assert_eq!(table::relative_change(0.919, 1.0), "-8.1% (less)");
    assert_eq!(table::relative_change(1.0, 1.0), "+0.0% (the same)");
}
