//! The tether constraint at the motion level: a transfer built to need a large tilt.
//!
//! The arm holds the tool at its grasp configuration in the paper's scene. Goal `A` turns
//! the last wrist joint by 270° (the tool ends rolled 90° about the horizontal approach
//! axis, θ = 90°, inside the 95° threshold), so reaching it directly rolls the tool through
//! upside down. Goal `B` reaches the same tool pose by turning the wrist 90° the other way.
//!
//! Plans with the OMPL bridge: built with the `ompl` feature (the default).
#![cfg(feature = "ompl")]

mod support;

use std::f64::consts::{FRAC_PI_2, PI};
use tetherplan::motion::certify::{certify_motion, CertifySettings};
use tetherplan::motion::checker::{ArmChecker, CableRule, Carry, MotionSpec};
use tetherplan::motion::ompl::{self, MotionQuery};
use tetherplan::plan::{Certificate, CheckKind, Segment, SegmentKind, ToolState};
use tetherplan::scene::Scene;
use tetherplan::task::single_arm;
use tetherplan::world::{arm_values, set_arm};
use tetherplan::Error;

struct Setup {
    scene: Scene,
    /// Full configuration with the left arm at the grasp.
    grasp_q: Vec<f64>,
    grasp: tetherplan::math::Iso3,
    goal_a: Vec<f64>,
    goal_b: Vec<f64>,
}

fn setup() -> Setup {
    let scene = support::paper();
    let plan =
        single_arm::plan(&scene.world, &scene.task, &scene.settings).expect("the paper task plans");
    let transfer = plan
        .segments
        .iter()
        .find(|s| s.kind == SegmentKind::Transfer)
        .expect("a transfer");
    let ToolState::Held { grasp, .. } = transfer.tool.clone() else {
        panic!("the transfer holds the tool")
    };
    let grasp_q = transfer.waypoints[0].clone();
    let group = scene.world.arm("left_arm").expect("left arm");
    let arm = arm_values(&grasp_q, group.chain());
    let (long, short) = if arm[5] - 1.5 * PI >= group.chain().lower()[5] {
        (-1.5 * PI, FRAC_PI_2)
    } else {
        (1.5 * PI, -FRAC_PI_2)
    };
    let mut goal_a = arm.clone();
    goal_a[5] += long;
    let mut goal_b = arm;
    goal_b[5] += short;
    Setup {
        scene,
        grasp_q,
        grasp,
        goal_a,
        goal_b,
    }
}

/// Certifies the arm path as a transfer of the held tool.
fn certify(setup: &Setup, arm_path: &[Vec<f64>]) -> Certificate {
    certify_with(setup, arm_path, &setup.scene.settings.certify)
}

/// [`certify`] with the certifier's `settings`.
fn certify_with(setup: &Setup, arm_path: &[Vec<f64>], settings: &CertifySettings) -> Certificate {
    let world = &setup.scene.world;
    let group = world.arm("left_arm").expect("left arm");
    let waypoints: Vec<Vec<f64>> = arm_path
        .iter()
        .map(|a| {
            let mut q = setup.grasp_q.clone();
            set_arm(&mut q, group.chain(), a);
            q
        })
        .collect();
    let n = waypoints.len();
    let segment = Segment {
        name: "transfer".into(),
        kind: SegmentKind::Transfer,
        arm: "left_arm".into(),
        tool: ToolState::Held {
            arm: "left_arm".into(),
            grasp: setup.grasp,
        },
        gripper_closed: true,
        waypoints,
        times: vec![0.0; n],
        velocities: Vec::new(),
        path: Vec::new(),
        blends: Vec::new(),
        arc_length: Vec::new(),
        theta_deg: vec![0.0; n],
        torques: vec![Vec::new(); n],
        certificate: Certificate {
            certified: false,
            failure: None,
            max_theta_deg: 0.0,
            states_checked: 0,
            trusted_pairs: Vec::new(),
        },
    };
    certify_motion(world, 0, &segment.motion(true), settings)
}

fn transfer(
    setup: &Setup,
    constrained: bool,
    goals: &[Vec<f64>],
) -> tetherplan::Result<Vec<Vec<f64>>> {
    let world = &setup.scene.world;
    let group = world.arm("left_arm").expect("left arm");
    let spec = MotionSpec {
        carry: Carry::Held(setup.grasp),
        cable: if constrained {
            CableRule::AfterGrasp
        } else {
            CableRule::Ignore
        },
        check_theta: constrained,
    };
    let checker = ArmChecker::new(world, group, &setup.grasp_q, spec).expect("checker");
    let start = arm_values(&setup.grasp_q, group.chain());
    for goal in goals {
        assert!(
            checker.check(goal),
            "goal invalid: {:?}",
            checker.explain(goal)
        );
    }
    let mut settings = setup.scene.settings.planner.clone();
    settings.time_limit_s = 2.0;
    let query = MotionQuery {
        lower: group.chain().lower(),
        upper: group.chain().upper(),
        start: &start,
        goals,
    };
    ompl::plan(&query, &checker, &settings)
}

#[test]
fn unconstrained_transfer_rolls_the_tool_past_the_threshold() {
    let setup = setup();
    let path =
        transfer(&setup, false, std::slice::from_ref(&setup.goal_a)).expect("unconstrained plans");
    let certificate = certify(&setup, &path);
    assert!(!certificate.certified);
    let failure = certificate.failure.expect("a failed check");
    assert_eq!(failure.check, CheckKind::Theta, "{failure:?}");
}

#[test]
fn constrained_transfer_never_bends_the_cable() {
    let setup = setup();
    // To the same goal it either finds a path that keeps θ in bounds, or none at all.
    match transfer(&setup, true, std::slice::from_ref(&setup.goal_a)) {
        Ok(path) => {
            let certificate = certify(&setup, &path);
            assert!(certificate.certified, "{:?}", certificate.failure);
        }
        Err(Error::NoPlan { .. }) => {}
        Err(other) => panic!("unexpected error {other}"),
    }
    // Offered both ways to the same tool pose, it takes the one that keeps θ in bounds.
    let path = transfer(&setup, true, &[setup.goal_a.clone(), setup.goal_b.clone()])
        .expect("constrained plans");
    let certificate = certify(&setup, &path);
    assert!(certificate.certified, "{:?}", certificate.failure);
    assert!(certificate.max_theta_deg <= 95.0);
    assert_eq!(path.last(), Some(&setup.goal_b));
}

/// With a joint step coarser than the whole turn, the dense check sees only the two ends of
/// the straight wrist turn, both within the threshold: the certifier still finds θ above it
/// in between, where the tool rolls through upside down, and proves the short way safe.
/// (The cable near the tool is left out, by a long grasp clearance: rolled upside down, the
/// tool winds it around the fingers, which the certifier would report first.)
#[test]
fn theta_is_bounded_between_the_checked_states() {
    let mut setup = setup();
    setup.scene.world = setup
        .scene
        .world
        .clone()
        .with_grasp_clearance(0.3)
        .expect("a valid clearance");
    let group = setup.scene.world.arm("left_arm").expect("left arm");
    let grasp_arm = arm_values(&setup.grasp_q, group.chain());
    let one_step = CertifySettings {
        max_joint_step: 300f64.to_radians(),
        ..CertifySettings::default()
    };
    let long_way = certify_with(
        &setup,
        &[grasp_arm.clone(), setup.goal_a.clone()],
        &one_step,
    );
    let failure = long_way
        .failure
        .expect("θ exceeds the threshold on the long way");
    assert_eq!(failure.check, CheckKind::Theta, "{failure:?}");
    assert!(
        failure.waypoint > 0.0 && failure.waypoint < 1.0,
        "{failure:?}"
    );
    let short_way = certify_with(&setup, &[grasp_arm, setup.goal_b.clone()], &one_step);
    assert!(short_way.certified, "{:?}", short_way.failure);
    assert!(short_way.states_checked > 2, "{short_way:?}");
}
