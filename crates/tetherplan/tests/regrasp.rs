//! The dual-arm regrasp planner on the bundled scene.
//!
//! Plans with the OMPL bridge: built with the `ompl` feature (the default).
#![cfg(feature = "ompl")]

mod support;

use support::paper;

use tetherplan::math::{iso_xyz_rpy, Vec3};
use tetherplan::plan::{CheckKind, Plan, ToolState};
use tetherplan::regrasp::{self, RegraspSettings};
use tetherplan::scene::Scene;
use tetherplan::Error;

/// The tool hangs on the left, where only the left arm reaches with the scene's four
/// grasps; the goal is on the right, where only the right arm reaches with them.
fn across() -> Scene {
    let mut scene = paper();
    // The scene's own grasps come first; the sampled ones would let one arm do it all.
    scene.task.grasps.truncate(scene.config.task.grasps.len());
    scene.task.start = iso_xyz_rpy([0.36, 0.22, 1.32], [0.0; 3]);
    scene.world = scene
        .world
        .clone()
        .with_anchor(Vec3::new(0.36, 0.22, 1.85))
        .expect("a valid anchor");
    scene.task.goal = iso_xyz_rpy([0.40, -0.30, 1.30], [0.0; 3]);
    // The iteration limit, never the clock, ends a motion that fails, however loaded the
    // machine: the same seed gives the same plan.
    scene.settings.planner.time_limit_s = 60.0;
    scene
}

/// The scene's task planned with both arms and the default regrasp settings.
fn plan_both_arms(scene: &Scene) -> tetherplan::Result<Plan> {
    regrasp::plan(
        &scene.world,
        &scene.task,
        &scene.settings,
        &RegraspSettings::default(),
    )
}

/// Every segment's waypoints.
fn paths(plan: &Plan) -> Vec<Vec<Vec<f64>>> {
    plan.segments.iter().map(|s| s.waypoints.clone()).collect()
}

/// The arms that hold the tool, in order.
fn holders(plan: &Plan) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for segment in &plan.segments {
        if let ToolState::Held { arm, .. } = &segment.tool {
            if out.last() != Some(arm) {
                out.push(arm.clone());
            }
        }
    }
    out
}

#[test]
fn a_task_one_arm_can_do_needs_no_handover() {
    let scene = paper();
    let plan = plan_both_arms(&scene).expect("plans");
    assert!(plan.certified(), "{:?}", plan.failure());
    assert_eq!(holders(&plan).len(), 1);
    // The same seed gives the same plan.
    let again = plan_both_arms(&scene).expect("plans");
    assert_eq!(paths(&plan), paths(&again));
    assert!(plan.repairs.is_empty());
}

#[test]
fn a_goal_out_of_the_picking_arms_reach_is_handed_over_once() {
    let scene = across();
    for arm in ["left_arm", "right_arm"] {
        let mut task = scene.task.clone();
        task.arm = arm.into();
        assert!(
            tetherplan::task::single_arm::plan(&scene.world, &task, &scene.settings).is_err(),
            "{arm} alone"
        );
    }
    let plan = plan_both_arms(&scene).expect("plans");
    assert!(plan.certified(), "{:?}", plan.failure());
    assert_eq!(holders(&plan), ["left_arm", "right_arm"]);
    // The plan ends with the tool at the goal, left there by the right arm.
    let last = plan.segments.last().expect("segments");
    assert_eq!(last.arm, "right_arm");
    let ToolState::Resting { pose } = last.tool else {
        panic!("the tool is left at the goal")
    };
    assert!((pose.translation.vector - scene.task.goal.translation.vector).norm() < 1e-9);
    // Both arms bear the cable's load at some point; θ stays within the threshold.
    assert!(plan.max_theta_deg() <= 95.0);
    // The planner gives up on an iteration limit, not on time (`across`), so even the
    // motions that fail on the way fail the same way: the same seed gives the same plan.
    let again = plan_both_arms(&scene).expect("plans");
    assert_eq!(paths(&plan), paths(&again));
    assert_eq!(plan.repairs.len(), again.repairs.len());
}

#[test]
fn every_failed_motion_is_repaired_or_reported() {
    // Every motion that OMPL must plan fails within one iteration, so the route's motions
    // fail until the budget is spent: with a budget of one, the error names the failed edge.
    let mut scene = across();
    scene.settings.planner.max_iterations = 1;
    scene.settings.straight_first = false;
    let settings = RegraspSettings {
        max_motion_failures: 1,
        ..RegraspSettings::default()
    };
    match regrasp::plan_or_cause(&scene.world, &scene.task, &scene.settings, &settings)
        .expect("runs")
    {
        Err(no) => {
            assert_eq!(no.cause, regrasp::NoPlanCause::MotionBudget, "{}", no.why);
            assert!(
                no.why.contains("motion planning failed 1 times") && no.why.contains(" by "),
                "{}",
                no.why
            );
        }
        Ok(plan) => panic!("planned with one-iteration motions: {:?}", plan.repairs),
    }
    // With the default settings, the dead receiver transits of the old handover route are
    // no longer tried (their goals lie past the elbow's fold), and whatever else failed on
    // the way is listed in the plan by edge.
    let plan = plan_both_arms(&across()).expect("plans");
    assert!(plan.certified(), "{:?}", plan.failure());
    for repair in &plan.repairs {
        assert!(
            [" by ", "handover at "]
                .iter()
                .any(|edge| repair.contains(edge)),
            "{repair}"
        );
    }
    assert!(plan.repairs.len() <= 2, "{:?}", plan.repairs);
}

#[test]
fn a_task_plans_from_any_start_configuration_and_returns_to_an_end() {
    let scene = paper();
    let planner = regrasp::Planner::new(&scene.world, scene.settings.clone());
    let mut start = scene.world.home_configuration();
    // Both arms turned away from home at the shoulder pan.
    for group in scene.world.groups() {
        start[group.chain().dof_indices()[0]] += 10f64.to_radians();
    }
    let home = scene.world.home_configuration();
    let plan = planner
        .plan_returning(&scene.task, &start, &home)
        .expect("plans");
    assert!(plan.certified(), "{:?}", plan.failure());
    let first = &plan.segments[0].waypoints[0];
    assert!(first.iter().zip(&start).all(|(a, b)| (a - b).abs() < 1e-12));
    let last = plan
        .segments
        .last()
        .and_then(|s| s.waypoints.last())
        .expect("a waypoint");
    assert!(
        last.iter().zip(&home).all(|(a, b)| (a - b).abs() < 1e-9),
        "{last:?}"
    );
    // From home, the plan is the one of `regrasp::plan`.
    let from_home = planner.plan(&scene.task, &home).expect("plans");
    assert_eq!(
        paths(&from_home),
        paths(&plan_both_arms(&scene).expect("plans"))
    );
    // A configuration of the wrong size or outside the limits is refused by name.
    match planner.plan(&scene.task, &start[..3]) {
        Err(Error::Invalid { field, message }) => {
            assert_eq!(field, "start");
            assert!(message.contains("start configuration"), "{message}");
        }
        other => panic!("expected an invalid-input error, got {other:?}"),
    }
    let mut outside = start.clone();
    outside[0] = 100.0;
    assert!(matches!(
        planner.plan(&scene.task, &outside),
        Err(Error::Invalid { field, .. }) if field == "start"
    ));
}

#[test]
fn a_goal_that_bends_the_cable_is_no_plan_constrained_and_a_bend_unconstrained() {
    // The tool lies tilted 110° at the goal: θ = 110° there, whatever the route. Sampled
    // grasps give the arms a way to hold it that way.
    let path = support::paper_path();
    let mut config = tetherplan::scene::load_scene(&path).expect("paper scene");
    config.task.sampled_grasps = Some(16);
    let mut scene = Scene::from_config(config).expect("builds");
    let t = scene.task.goal.translation.vector;
    scene.task.goal = iso_xyz_rpy([t.x, t.y, t.z], [110f64.to_radians(), 0.0, 0.0]);
    match plan_both_arms(&scene) {
        Err(Error::NoPlan { why, .. }) => assert!(why.contains("θ at the goal"), "{why}"),
        other => panic!("expected no plan, got {other:?}"),
    }
    scene.task.constrained = false;
    let plan = plan_both_arms(&scene).expect("plans");
    assert!(!plan.certified());
    // The first failure may be the cable touched on the way; the bend is there either way.
    assert!(plan.failure().is_some());
    let peak = plan
        .segments
        .iter()
        .flat_map(|s| s.theta_deg.iter().copied())
        .fold(0.0, f64::max);
    assert!(peak > 109.0, "θ peaks at {peak}°");
}

#[test]
fn no_node_at_the_start_is_reported() {
    let mut scene = paper();
    scene.task.start = iso_xyz_rpy([1.2, 0.0, 1.3], [0.0; 3]);
    scene.world = scene
        .world
        .clone()
        .with_anchor(Vec3::new(1.2, 0.0, 1.85))
        .expect("a valid anchor");
    match plan_both_arms(&scene) {
        Err(Error::NoPlan { why, .. }) => assert!(why.contains("at the start"), "{why}"),
        other => panic!("expected no plan, got {other:?}"),
    }
}

#[test]
fn a_cable_across_the_direct_route_is_hit_unconstrained_and_avoided_constrained() {
    // The cable leaves the tool sideways, towards the left arm, across its way to the tool.
    let mut scene = paper();
    scene.world = scene
        .world
        .clone()
        .with_anchor(Vec3::new(0.30, 0.45, 1.42))
        .expect("a valid anchor");
    scene.task.constrained = false;
    let baseline = plan_both_arms(&scene).expect("plans");
    assert!(!baseline.certified());
    let failure = baseline.failure().expect("a failure");
    assert_eq!(failure.check, CheckKind::CableBeforeGrasp, "{failure:?}");
    scene.task.constrained = true;
    let detour = plan_both_arms(&scene).expect("plans");
    assert!(detour.certified(), "{:?}", detour.failure());
}
