//! The arm-level calls (`task::arm`) and the single-arm task from a start and to an end other
//! than home, on the bundled paper scene.
//!
//! Plans with the OMPL bridge: built with the `ompl` feature (the default).
#![cfg(feature = "ompl")]

mod support;

use support::paper;
use tetherplan::error::NoPlanCause;
use tetherplan::plan::{SegmentKind, ToolState};
use tetherplan::scene::Scene;
use tetherplan::task::arm::{invalidity, tcp_pose, ArmCall};
use tetherplan::task::single_arm;
use tetherplan::task::steps::ToolAt;
use tetherplan::world::{arm_values, set_arm};
use tetherplan::Error;

/// The home configuration with the left arm turned by `offset_deg` at every joint.
fn left_turned(scene: &Scene, offset_deg: [f64; 6]) -> Vec<f64> {
    let group = scene.world.arm("left_arm").expect("left arm");
    let mut q = scene.world.home_configuration();
    let arm: Vec<f64> = arm_values(&q, group.chain())
        .iter()
        .zip(offset_deg)
        .map(|(v, d)| v + d.to_radians())
        .collect();
    set_arm(&mut q, group.chain(), &arm);
    q
}

#[test]
fn plan_qpos_and_plan_pose_go_from_a_non_home_start_to_the_goal() {
    let scene = paper();
    let world = &scene.world;
    let group = world.arm("left_arm").expect("left arm");
    let start = left_turned(&scene, [10.0, 5.0, -5.0, 5.0, 5.0, 5.0]);
    let goal_q = arm_values(
        &left_turned(&scene, [-20.0, 10.0, 10.0, -10.0, 10.0, 20.0]),
        group.chain(),
    );
    let resting = ToolAt::Free(scene.task.start);
    let call = ArmCall::new(world, &scene.settings, true, &start, resting).expect("call");
    let plan = call.plan_qpos(group, &goal_q).expect("plans");
    assert!(plan.certified(), "{:?}", plan.failure());
    assert_eq!(plan.segments.len(), 1);
    let segment = &plan.segments[0];
    assert_eq!(segment.kind, SegmentKind::Transit);
    assert_eq!(segment.waypoints[0], start);
    let end = segment.waypoints.last().expect("waypoints");
    assert_eq!(arm_values(end, group.chain()), goal_q);

    let target = tcp_pose(world, group, &goal_q).expect("fk");
    let call = ArmCall::new(world, &scene.settings, true, &start, resting).expect("call");
    let plan = call.plan_pose(group, &target).expect("plans");
    assert!(plan.certified(), "{:?}", plan.failure());
    let end = plan.segments[0].waypoints.last().expect("waypoints");
    let reached = tcp_pose(world, group, &arm_values(end, group.chain())).expect("fk");
    assert!((reached.to_homogeneous() - target.to_homogeneous()).norm() < 1e-9);
}

#[test]
fn a_held_tool_moves_in_a_transfer_and_ik_solutions_are_valid() {
    let scene = paper();
    let world = &scene.world;
    let index = world.arm_index("left_arm").expect("left arm");
    let group = &world.groups()[index];
    let grasp = scene.task.grasp("front").expect("grasp").pose;
    let held = ToolAt::HeldBy {
        group: index,
        grasp,
    };
    let start = left_turned(&scene, [10.0, 5.0, -5.0, 5.0, 5.0, 5.0]);
    assert_eq!(
        invalidity(world, &scene.settings, true, &start, held).expect("checks"),
        None
    );
    let call = ArmCall::new(world, &scene.settings, true, &start, held).expect("call");
    let reference = arm_values(&start, group.chain());
    let target = tcp_pose(world, group, &reference).expect("fk");
    let solutions = call.ik(group, &target, &reference).expect("ik");
    assert!(!solutions.is_empty());
    let nearest: f64 = solutions[0]
        .iter()
        .zip(&reference)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(nearest < 1e-9, "the start's own values come first");
    let goal_q = arm_values(
        &left_turned(&scene, [-20.0, 10.0, 10.0, -10.0, 10.0, 20.0]),
        group.chain(),
    );
    let plan = call.plan_qpos(group, &goal_q).expect("plans");
    assert!(plan.certified(), "{:?}", plan.failure());
    let segment = &plan.segments[0];
    assert_eq!(segment.kind, SegmentKind::Transfer);
    assert!(segment.gripper_closed);
    assert!(matches!(&segment.tool, ToolState::Held { arm, .. } if arm == "left_arm"));
}

#[test]
fn bad_goals_and_starts_are_refused_with_their_reason() {
    let scene = paper();
    let world = &scene.world;
    let group = world.arm("left_arm").expect("left arm");
    let resting = ToolAt::Free(scene.task.start);
    let home = world.home_configuration();
    let call = ArmCall::new(world, &scene.settings, true, &home, resting).expect("call");
    match call.plan_qpos(group, &[0.0; 3]) {
        Err(Error::Invalid { message, .. }) => assert!(message.contains("3 values"), "{message}"),
        other => panic!("expected an invalid-input error, got {other:?}"),
    }
    let mut short = home.clone();
    short.pop();
    assert!(matches!(
        ArmCall::new(world, &scene.settings, true, &short, resting),
        Err(Error::Invalid { field, .. }) if field == "start"
    ));
    // A goal that the checker refuses: the left arm's shoulder turned down into the torso
    // or the table, found among a few deterministic offsets.
    let invalid = (1..=12)
        .map(|k| left_turned(&scene, [0.0, 15.0 * k as f64, 0.0, 0.0, 0.0, 0.0]))
        .find_map(|q| {
            invalidity(world, &scene.settings, true, &q, resting)
                .ok()
                .flatten()
                .map(|why| (q, why))
        });
    let (q, why) = invalid.expect("some shoulder angle collides");
    let call = ArmCall::new(world, &scene.settings, true, &home, resting).expect("call");
    match call.plan_qpos(group, &arm_values(&q, group.chain())) {
        Err(Error::NoPlan {
            cause,
            why: message,
        }) => {
            assert_eq!(cause, NoPlanCause::NoIkAtGoal);
            assert!(message.contains("the goal is invalid"), "{message}");
            assert!(message.contains(&why), "{message} names {why}");
        }
        other => panic!("expected no plan, got {other:?}"),
    }
}

#[test]
fn the_single_arm_task_starts_and_ends_anywhere() {
    let scene = paper();
    let start = left_turned(&scene, [10.0, 5.0, -5.0, 5.0, 5.0, 5.0]);
    let end = left_turned(&scene, [-20.0, 10.0, 10.0, -10.0, 10.0, 20.0]);
    let plan = single_arm::plan_between(
        &scene.world,
        &scene.task,
        &scene.settings,
        &start,
        Some(&end),
    )
    .expect("plans");
    assert!(plan.certified(), "{:?}", plan.failure());
    assert_eq!(plan.segments[0].waypoints[0], start);
    let last = plan.segments.last().expect("segments");
    assert_eq!(last.waypoints.last(), Some(&end));
    assert_eq!(last.kind, SegmentKind::Transit);
    assert!(matches!(last.tool, ToolState::Resting { .. }));
}

#[test]
fn without_a_tool_the_arm_goes_where_the_resting_tool_and_its_cable_are() {
    let scene = paper();
    let world = &scene.world;
    let group = world.arm("left_arm").expect("left arm");
    let home = world.home_configuration();
    let resting = ToolAt::Free(scene.task.start);
    // TCP poses of the grasps pushed 0–6 cm deeper along the approach axis (the TCP's z),
    // into the resting tool: their IK solutions that are valid without the tool but hit
    // the tool or its cable when it rests there.
    let absent = ArmCall::new(world, &scene.settings, true, &home, ToolAt::Absent).expect("call");
    let reference = arm_values(&home, group.chain());
    let mut blocked = None;
    'search: for grasp in &scene.task.grasps {
        for depth in [0.0, 0.02, 0.04, 0.06] {
            let tcp = scene.task.start * grasp.pose * nalgebra::Translation3::new(0.0, 0.0, depth);
            for goal in absent.ik(group, &tcp, &reference).expect("ik") {
                let mut q = home.clone();
                set_arm(&mut q, group.chain(), &goal);
                let with_tool =
                    invalidity(world, &scene.settings, true, &q, resting).expect("checks");
                if let Some(why) = with_tool {
                    assert_eq!(
                        invalidity(world, &scene.settings, true, &q, ToolAt::Absent)
                            .expect("checks"),
                        None
                    );
                    blocked = Some((goal, why));
                    break 'search;
                }
            }
        }
    }
    let (goal, why) = blocked.expect("a grasp pose pushed into the tool hits it");
    assert!(why.contains("tool") || why.contains("cable"), "{why}");

    let call = ArmCall::new(world, &scene.settings, true, &home, ToolAt::Absent).expect("call");
    let plan = call
        .plan_qpos(group, &goal)
        .expect("plans without the tool");
    assert!(plan.certified(), "{:?}", plan.failure());
    let segment = &plan.segments[0];
    assert_eq!(segment.tool, ToolState::Absent);
    assert!(segment.theta_deg.iter().all(|&t| t == 0.0));

    // The independent certifier refuses the same path with the tool resting there.
    let tool = ToolState::Resting {
        pose: scene.task.start,
    };
    let motion = tetherplan::motion::description::Motion {
        waypoints: &segment.path,
        blends: &segment.blends,
        tool: &tool,
        tool_was_grasped: false,
        gripping: None,
    };
    let certificate = tetherplan::motion::certify::certify_motion(
        world,
        0,
        &motion,
        &tetherplan::motion::certify::CertifySettings::default(),
    );
    assert!(!certificate.certified, "{certificate:?}");

    let call = ArmCall::new(world, &scene.settings, true, &home, resting).expect("call");
    assert!(matches!(
        call.plan_qpos(group, &goal),
        Err(Error::NoPlan {
            cause: NoPlanCause::NoIkAtGoal,
            ..
        })
    ));
}
