//! The certifier proves a motion safe between the states it checks: with states far apart,
//! an obstacle that only the motion between them meets still fails the certificate.

mod support;

use tetherplan::math::Iso3;
use tetherplan::motion::certify::{certify_motion, CertifySettings};
use tetherplan::plan::{Certificate, CheckKind, Segment, SegmentKind, ToolState};
use tetherplan::scene::{ObstacleConfig, Pose, Shape};
use tetherplan::world::{set_arm, World, WorldBuilder};

/// The left arm turning its first joint by 40° from home, the tool resting at the start.
fn turn_from_home(world: &World, start: Iso3) -> Segment {
    let group = world.arm("left_arm").expect("left arm");
    let from = world.home_configuration();
    let mut arm = group.home().to_vec();
    arm[0] += 40f64.to_radians();
    let mut to = from.clone();
    set_arm(&mut to, group.chain(), &arm);
    Segment {
        name: "turn".into(),
        kind: SegmentKind::Transit,
        arm: "left_arm".into(),
        tool: ToolState::Resting { pose: start },
        gripper_closed: false,
        waypoints: vec![from, to],
        times: vec![0.0, 1.0],
        velocities: Vec::new(),
        theta_deg: vec![0.0, 0.0],
        torques: vec![Vec::new(), Vec::new()],
        certificate: Certificate {
            certified: false,
            failure: None,
            max_theta_deg: 0.0,
            states_checked: 0,
            trusted_pairs: Vec::new(),
        },
    }
}

/// A joint step coarser than the whole motion: the dense check sees only its two ends.
fn one_step() -> CertifySettings {
    CertifySettings {
        max_joint_step: 60f64.to_radians(),
    }
}

#[test]
fn an_obstacle_met_only_between_two_checked_states_fails_the_certificate() {
    let scene = support::paper();
    let world = &scene.world;
    let segment = turn_from_home(world, scene.task.start);
    let clear = certify_motion(world, 0, &segment.motion(false), &one_step());
    assert!(clear.certified, "{:?}", clear.failure);
    // The proof between the two ends needed states in between.
    assert!(clear.states_checked > 2, "{clear:?}");

    // A 1 cm ball where the middle of the gripper's base passes halfway: clear of both ends
    // (it moves about 20 cm between them), in the way in the middle.
    let group = world.arm("left_arm").expect("left arm");
    let base_link = world
        .robot()
        .link_index("left_gripper_base")
        .expect("the paper robot's left gripper base");
    assert!(group.moving_links().contains(&base_link));
    let centre_at = |q: &[f64]| {
        let shape = &world.robot().links()[base_link].collision[0];
        let local = shape.shape.compute_local_bounding_sphere().center;
        world.link_poses(q)[base_link] * shape.origin * local
    };
    let middle: Vec<f64> = segment.waypoints[0]
        .iter()
        .zip(&segment.waypoints[1])
        .map(|(a, b)| (a + b) / 2.0)
        .collect();
    let centre = centre_at(&middle);
    for end in &segment.waypoints {
        assert!(
            (centre_at(end) - centre).norm() > 0.08,
            "the ends are clear"
        );
    }
    let with_pebble = WorldBuilder::from_config(&scene.config)
        .obstacle(ObstacleConfig {
            name: "pebble".into(),
            shape: Shape::Sphere { radius: 0.01 },
            pose: Pose {
                xyz: centre.coords.into(),
                rpy_deg: [0.0; 3],
            },
        })
        .build()
        .expect("the paper world with a pebble");
    let met = certify_motion(&with_pebble, 0, &segment.motion(false), &one_step());
    assert!(!met.certified);
    let failure = met.failure.expect("a failure");
    assert_eq!(failure.check, CheckKind::Collision, "{failure:?}");
    assert!(failure.detail.contains("pebble"), "{failure:?}");
    assert!(
        failure.waypoint > 0.0 && failure.waypoint < 1.0,
        "found between the two ends: {failure:?}"
    );
}
