//! The single-arm task on the bundled paper scene: plans, their certificates, reproducibility
//! and failure reports.
//!
//! Plans with the OMPL bridge: built with the `ompl` feature (the default).
#![cfg(feature = "ompl")]

mod support;

use support::paper;

use tetherplan::math::iso_xyz_rpy;
use tetherplan::plan::{SegmentKind, ToolState};
use tetherplan::task::single_arm;
use tetherplan::Error;

#[test]
fn either_arm_plans_a_certified_pick_and_place() {
    for arm in ["left_arm", "right_arm"] {
        let mut scene = paper();
        scene.task.arm = arm.to_string();
        let plan = single_arm::plan(&scene.world, &scene.task, &scene.settings).expect("plans");
        assert!(plan.certified(), "{arm}: {:?}", plan.failure());
        let kinds: Vec<SegmentKind> = plan.segments.iter().map(|s| s.kind).collect();
        assert_eq!(
            kinds,
            [
                SegmentKind::Transit,
                SegmentKind::Approach,
                SegmentKind::Transfer,
                SegmentKind::Retreat
            ]
        );
        let group = scene.world.arm(arm).expect("group");
        for segment in &plan.segments {
            assert!(segment.certificate.certified);
            assert_eq!(segment.arm, arm);
            assert_eq!(segment.theta_deg.len(), segment.waypoints.len());
            assert_eq!(segment.times.len(), segment.waypoints.len());
            assert!(segment.times.windows(2).all(|t| t[1] >= t[0]));
            // Only the planning arm moves.
            let other: Vec<usize> = (0..scene.world.robot().dof())
                .filter(|i| !group.chain().dof_indices().contains(i))
                .collect();
            let home = scene.world.home_configuration();
            assert!(segment
                .waypoints
                .iter()
                .all(|q| other.iter().all(|&i| q[i] == home[i])));
        }
        // The tool ends where the task wants it, held by the arm's TCP with the grasp.
        let transfer = &plan.segments[2];
        let ToolState::Held { grasp, .. } = &transfer.tool else {
            panic!("transfer holds the tool")
        };
        let poses = scene
            .world
            .link_poses(transfer.waypoints.last().expect("waypoints"));
        let tool = poses[group.chain().tip_link()] * grasp.inverse();
        assert!((tool.translation.vector - scene.task.goal.translation.vector).norm() < 1e-6);
        assert!(tool.rotation.angle_to(&scene.task.goal.rotation) < 1e-6);
        // Segments join up, and the cable pulls on the joints only while the tool is held.
        for pair in plan.segments.windows(2) {
            assert_eq!(pair[0].waypoints.last(), pair[1].waypoints.first());
        }
        assert!(transfer
            .torques
            .iter()
            .all(|t| t.iter().any(|v| v.abs() > 1e-3)));
        assert!(plan.segments[0]
            .torques
            .iter()
            .all(|t| t.iter().all(|v| *v == 0.0)));
    }
}

#[test]
fn the_same_seed_gives_the_same_plan() {
    let scene = paper();
    let a = single_arm::plan(&scene.world, &scene.task, &scene.settings).expect("plans");
    let b = single_arm::plan(&scene.world, &scene.task, &scene.settings).expect("plans");
    let paths = |p: &tetherplan::plan::Plan| {
        p.segments
            .iter()
            .map(|s| s.waypoints.clone())
            .collect::<Vec<_>>()
    };
    assert_eq!(paths(&a), paths(&b));
}

#[test]
fn a_goal_that_bends_the_cable_is_refused_with_the_reason() {
    let mut scene = paper();
    let t = scene.task.goal.translation.vector;
    scene.task.goal = iso_xyz_rpy([t.x, t.y, t.z], [100f64.to_radians(), 0.0, 0.0]);
    match single_arm::plan(&scene.world, &scene.task, &scene.settings) {
        Err(Error::NoPlan { why, .. }) => assert!(why.contains("θ at the goal"), "{why}"),
        other => panic!("expected no plan, got {other:?}"),
    }
}

#[test]
fn an_unreachable_goal_names_the_missing_ik() {
    let mut scene = paper();
    scene.task.goal = iso_xyz_rpy([1.5, 0.0, 1.3], [0.0, 0.0, 0.0]);
    match single_arm::plan(&scene.world, &scene.task, &scene.settings) {
        Err(Error::NoPlan { why, .. }) => {
            assert!(
                why.contains("grasp `from_left`: left_arm can carry the tool on from none of its grasp branches: no IK for left_arm holding `from_left` at the target pose"),
                "{why}"
            );
            assert!(why.contains("grasp `front`"), "{why}");
        }
        other => panic!("expected no plan, got {other:?}"),
    }
}

#[test]
fn an_unknown_arm_is_an_error() {
    let mut scene = paper();
    scene.task.arm = "third_arm".into();
    let err =
        single_arm::plan(&scene.world, &scene.task, &scene.settings).expect_err("unknown arm");
    assert!(err.to_string().contains("third_arm"));
}
