//! The certifier proves a motion safe between the states it checks: with states far apart,
//! an obstacle that only the motion between them meets still fails the certificate.

use std::path::Path;
use tetherplan::math::Iso3;
use tetherplan::motion::blend::Curve;
use tetherplan::motion::certify::{certify_motion, CertifySettings};
use tetherplan::motion::description::Motion;
use tetherplan::plan::{Certificate, CheckKind, Segment, SegmentKind, ToolState};
use tetherplan::scene::{ObstacleConfig, Pose, Scene, Shape};
use tetherplan::world::{arm_values, set_arm, World, WorldBuilder};

/// The left arm turning its first joint by 40° from home, the tool resting at the start.
fn turn_from_home(world: &World, start: Iso3) -> Segment {
    let group = world.group("left_arm").expect("left arm");
    let from = world.home_configuration();
    let mut arm = group.home.clone();
    arm[0] += 40f64.to_radians();
    let mut to = from.clone();
    set_arm(&mut to, &group.chain, &arm);
    Segment {
        name: "turn".into(),
        kind: SegmentKind::Transit,
        arm: "left_arm".into(),
        tool: ToolState::Resting { pose: start },
        gripper_closed: false,
        waypoints: vec![from, to],
        times: vec![0.0, 1.0],
        velocities: Vec::new(),
        path: Vec::new(),
        blends: Vec::new(),
        arc_length: Vec::new(),
        duration_s: 0.0,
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
    let scene = Scene::load(
        &Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../..")).join("assets/scenes/paper.toml"),
    )
    .expect("paper scene");
    let world = &scene.world;
    let segment = turn_from_home(world, scene.task.start);
    let clear = certify_motion(world, 0, &segment.motion(false), &one_step());
    assert!(clear.certified, "{:?}", clear.failure);
    // The proof between the two ends needed states in between.
    assert!(clear.states_checked > 2, "{clear:?}");

    // A 1 cm ball where the middle of the gripper's base passes halfway: clear of both ends
    // (it moves about 20 cm between them), in the way in the middle.
    let group = world.group("left_arm").expect("left arm");
    let base_link = world
        .robot
        .link_index("left_gripper_base")
        .expect("the paper robot's left gripper base");
    assert!(group.moving_links.contains(&base_link));
    let centre_at = |q: &[f64]| {
        let shape = &world.robot.links()[base_link].collision[0];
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

/// The certifier proves the blended curve, not only its polyline: a pebble next to a corner
/// that the polyline keeps clear of, but not by the blend's deviation, fails the blended
/// motion's certificate and not the polyline's.
#[test]
fn a_blend_is_refused_where_the_polyline_is_clear_by_less_than_its_deviation() {
    let scene = Scene::load(
        &Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../..")).join("assets/scenes/paper.toml"),
    )
    .expect("paper scene");
    let world = &scene.world;
    let group = world.group("left_arm").expect("left arm");
    // Home, the first joint turned by 30°, then the second by 30°: a 90° corner in joint space.
    let mut path = vec![world.home_configuration()];
    for (joint, turn) in [(0, 30f64), (1, 30f64)] {
        let mut arm = arm_values(&path[path.len() - 1], &group.chain);
        arm[joint] += turn.to_radians();
        let mut q = path[path.len() - 1].clone();
        set_arm(&mut q, &group.chain, &arm);
        path.push(q);
    }
    let curve = Curve::new(&path, &[0.0, 0.2, 0.0]);
    let deviation = curve.blends()[0].deviation;
    assert!(deviation > 0.05, "{deviation}");
    let tool = ToolState::Resting {
        pose: scene.task.start,
    };
    fn motion<'a>(path: &'a [Vec<f64>], blends: &'a [f64], tool: &'a ToolState) -> Motion<'a> {
        Motion {
            waypoints: path,
            blends,
            tool,
            tool_was_grasped: false,
        }
    }
    let settings = CertifySettings::default();
    let clear = certify_motion(world, 0, &motion(&path, &[0.0, 0.2, 0.0], &tool), &settings);
    assert!(clear.certified, "{:?}", clear.failure);
    // Pebbles ever farther out from the gripper at the corner, towards the arc's middle.
    let base_link = world
        .robot
        .link_index("left_gripper_base")
        .expect("the paper robot's left gripper base");
    let centre_at = |q: &[f64]| world.link_poses(q)[base_link].translation.vector;
    let corner = centre_at(&path[1]);
    let middle = centre_at(&curve.point(curve.length() / 2.0));
    let outwards = (middle - corner).normalize();
    let mut refused_blend_only = false;
    for cm in [5.0, 5.5, 6.0, 7.0, 8.0, 10.0, 12.0] {
        let at = corner + outwards * (cm / 100.0);
        let with_pebble = WorldBuilder::from_config(&scene.config)
            .obstacle(ObstacleConfig {
                name: "pebble".into(),
                shape: Shape::Sphere { radius: 0.005 },
                pose: Pose {
                    xyz: [at.x, at.y, at.z],
                    rpy_deg: [0.0; 3],
                },
            })
            .build()
            .expect("the paper world with a pebble");
        let polyline = certify_motion(&with_pebble, 0, &motion(&path, &[], &tool), &settings);
        let blended = certify_motion(
            &with_pebble,
            0,
            &motion(&path, &[0.0, 0.2, 0.0], &tool),
            &settings,
        );
        // The tube holds the polyline: a blended certificate never passes where the polyline's
        // fails.
        assert!(polyline.certified || !blended.certified, "at {cm} cm");
        if polyline.certified && !blended.certified {
            let failure = blended.failure.expect("a failure");
            assert!(failure.detail.contains("pebble"), "{failure:?}");
            refused_blend_only = true;
        }
    }
    assert!(
        refused_blend_only,
        "no pebble was near enough for the blend only"
    );
}
