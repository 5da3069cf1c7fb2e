//! The certifier proves a motion safe between the states it checks: with states far apart,
//! an obstacle that only the motion between them meets still fails the certificate.

mod support;

use tetherplan::math::Iso3;
use tetherplan::motion::blend::Curve;
use tetherplan::motion::certify::{certify_motion, certify_retrying, CertifySettings};
use tetherplan::motion::description::Motion;
use tetherplan::plan::{Certificate, CheckKind, Segment, SegmentKind, ToolState};
use tetherplan::scene::{ObstacleConfig, Pose, Shape};
use tetherplan::world::{arm_values, set_arm, World, WorldBuilder};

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
        path: Vec::new(),
        blends: Vec::new(),
        arc_length: Vec::new(),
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
        ..CertifySettings::default()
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

/// The left arm's path from home turning one joint after another, `(joint, degrees)`.
fn turns(world: &World, turns: &[(usize, f64)]) -> Vec<Vec<f64>> {
    let group = world.arm("left_arm").expect("left arm");
    let mut path = vec![world.home_configuration()];
    for &(joint, turn) in turns {
        let mut arm = arm_values(&path[path.len() - 1], group.chain());
        arm[joint] += turn.to_radians();
        let mut q = path[path.len() - 1].clone();
        set_arm(&mut q, group.chain(), &arm);
        path.push(q);
    }
    path
}

/// Where the left arm's finger `left_finger_a` is in `world` at a configuration.
fn finger_at(world: &World) -> impl Fn(&[f64]) -> tetherplan::math::Vec3 + '_ {
    let finger = world
        .robot()
        .link_index("left_finger_a")
        .expect("the paper robot's left finger");
    move |q| world.link_poses(q)[finger].translation.vector
}

/// The motion along `path` with `blends`, the tool at `tool`, nothing gripping.
fn motion<'a>(path: &'a [Vec<f64>], blends: &'a [f64], tool: &'a ToolState) -> Motion<'a> {
    Motion {
        waypoints: path,
        blends,
        tool,
        tool_was_grasped: false,
        gripping: None,
    }
}

/// The certifier proves the blended curve, not only its polyline: a pebble next to a corner
/// that the polyline keeps clear of, but not by the blend's deviation, fails the blended
/// motion's certificate and not the polyline's; a blended certificate never passes where the
/// polyline's fails.
#[test]
fn a_blend_is_refused_where_the_polyline_is_clear_by_less_than_its_deviation() {
    let scene = support::paper();
    let world = &scene.world;
    // Home, the first joint turned by 30°, then the second by 30°: a 90° corner in joint space.
    let path = turns(world, &[(0, 30.0), (1, 30.0)]);
    // A blend that strays 0.17° from the corner (the default allows 0.25°).
    let blends = [0.0, 0.01, 0.0];
    let curve = Curve::new(&path, &blends);
    let deviation = curve.blends()[0].deviation;
    assert!(deviation > 0.15f64.to_radians(), "{deviation}");
    let tool = ToolState::Resting {
        pose: scene.task.start,
    };
    let settings = CertifySettings::default();
    let clear = certify_motion(world, 0, &motion(&path, &blends, &tool), &settings);
    assert!(clear.certified, "{:?}", clear.failure);
    // Pebbles ever farther out from a finger at the corner, away from the arc (which cuts
    // the corner): there the corner's state is the one nearest the pebble.
    let centre_at = finger_at(world);
    let corner = centre_at(&path[1]);
    let outwards = (corner - centre_at(&curve.point(curve.length() / 2.0))).normalize();
    // The certificates with a pebble `mm` millimetres out.
    let verdicts = |mm: f64| {
        let at = corner + outwards * (mm / 1000.0);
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
        let blended = certify_motion(&with_pebble, 0, &motion(&path, &blends, &tool), &settings);
        // The tube holds the polyline: a blended certificate never passes where the polyline's
        // fails.
        assert!(polyline.certified || !blended.certified, "at {mm} mm");
        (polyline, blended)
    };
    // Near the gripper both fail, far out both pass (a pebble out of reach).
    let (near, far) = (0.0, 150.0);
    assert!(!verdicts(near).0.certified && verdicts(far).1.certified);
    // The nearest pebble each certificate passes with, to 1 µm.
    let threshold = |blended: bool| {
        let (mut fails, mut passes) = (near, far);
        while passes - fails > 1e-3 {
            let mm = 0.5 * (fails + passes);
            let (polyline, curve) = verdicts(mm);
            if if blended {
                curve.certified
            } else {
                polyline.certified
            } {
                passes = mm;
            } else {
                fails = mm;
            }
        }
        passes
    };
    let (for_polyline, for_curve) = (threshold(false), threshold(true));
    assert!(
        for_curve > for_polyline + 0.01,
        "the curve passes from {for_curve} mm, the polyline from {for_polyline} mm"
    );
    // Between the two, the pebble fails the blended motion only, and is what it names.
    let (polyline, blended) = verdicts(0.5 * (for_polyline + for_curve));
    assert!(polyline.certified, "{:?}", polyline.failure);
    let failure = blended.failure.expect("the blended motion fails");
    assert!(failure.detail.contains("pebble"), "{failure:?}");
}

/// A world of the paper scene with 5 mm pebbles at `at` (world points), named `pebble 0`, …
fn with_pebbles(scene: &tetherplan::scene::Scene, at: &[tetherplan::math::Vec3]) -> World {
    let mut builder = WorldBuilder::from_config(&scene.config);
    for (i, p) in at.iter().enumerate() {
        builder = builder.obstacle(ObstacleConfig {
            name: format!("pebble {i}"),
            shape: Shape::Sphere { radius: 0.005 },
            pose: Pose {
                xyz: [p.x, p.y, p.z],
                rpy_deg: [0.0; 3],
            },
        });
    }
    builder.build().expect("the paper world with pebbles")
}

/// A walk certified again with other blends goes on from where the blends part, and gives
/// each time the certificate that certifying those blends from the start gives, to the last
/// bit. Along a path of four corners, pebble 1 touches the finger at the last corner (every
/// choice is refused there, late in the walk) and pebble 0 lies off the first corner, where
/// the polyline passes it and the blend does not: a blend added there after a refusal at the
/// last corner must be refused at the first, so the walk goes back that far.
#[test]
fn certifying_other_blends_again_gives_the_certificates_of_a_fresh_walk() {
    let scene = support::paper();
    let world = &scene.world;
    let path = turns(
        world,
        &[(0, 20.0), (1, 20.0), (0, 20.0), (1, 20.0), (0, 20.0)],
    );
    let tool = ToolState::Resting {
        pose: scene.task.start,
    };
    let b = 0.01;
    let only_first = [0.0, b, 0.0, 0.0, 0.0, 0.0];
    let centre_at = finger_at(world);
    let corner = centre_at(&path[1]);
    let curve = Curve::new(&path, &only_first);
    // The arc's middle: its point nearest the corner.
    let gap = |q: &[f64]| {
        q.iter()
            .zip(&path[1])
            .map(|(a, b)| (a - b).powi(2))
            .sum::<f64>()
    };
    let middle = (0..=2000)
        .map(|i| curve.point(curve.length() * i as f64 / 2000.0))
        .min_by(|x, y| gap(x).total_cmp(&gap(y)))
        .expect("points of the curve");
    let outwards = (corner - centre_at(&middle)).normalize();
    let settings = CertifySettings::default();
    let last_corner = centre_at(&path[4]);
    let world_at =
        |mm: f64| with_pebbles(&scene, &[corner + outwards * (mm / 1000.0), last_corner]);
    // Pebble 0 as near as the polyline passes it, to 1 µm, then halfway to where the blend does.
    let passes_from = |blends: &[f64]| {
        let (mut fails, mut passes) = (0.0, 150.0);
        while passes - fails > 1e-3 {
            let mm = 0.5 * (fails + passes);
            let refused =
                certify_motion(&world_at(mm), 0, &motion(&path, blends, &tool), &settings)
                    .failure
                    .is_some_and(|f| f.detail.contains("pebble 0"));
            if refused {
                fails = mm;
            } else {
                passes = mm;
            }
        }
        passes
    };
    let (for_polyline, for_blend) = (passes_from(&[]), passes_from(&only_first));
    assert!(
        for_blend > for_polyline + 0.01,
        "{for_polyline} {for_blend}"
    );
    let pebbles = world_at(0.5 * (for_polyline + for_blend));
    let first = [0.0, 0.0, b, b, b, 0.0];
    let mut next = vec![
        vec![0.0; 6],
        vec![0.0, b, b, b, 0.0, 0.0],
        vec![0.0, 0.0, b / 2.0, b, 0.0, 0.0],
        vec![0.0, 0.0, b, b, b / 4.0, 0.0],
    ];
    let mut refused = Vec::new();
    let (last, last_blends) = certify_retrying(
        &pebbles,
        0,
        &motion(&path, &first, &tool),
        &settings,
        |certificate, blends| {
            refused.push((blends.clone(), certificate.clone()));
            next.pop().map(|then| *blends = then).is_some()
        },
    );
    assert_eq!(refused.len(), 5, "every blend choice refused: {refused:?}");
    assert_eq!(last_blends, vec![0.0; 6]);
    let fresh =
        |blends: &[f64]| certify_motion(&pebbles, 0, &motion(&path, blends, &tool), &settings);
    for (k, (blends, certificate)) in refused.iter().enumerate() {
        let failure = certificate.failure.as_ref().expect("refused");
        let (pebble, at) = if k == 3 {
            ("pebble 0", 0.0..2.0)
        } else {
            ("pebble 1", 3.0..5.0)
        };
        assert!(
            failure.detail.contains(pebble) && at.contains(&failure.waypoint),
            "blends {blends:?}: {failure:?}"
        );
        assert_eq!(certificate, &fresh(blends), "blends {blends:?}");
    }
    assert_eq!(last, fresh(&last_blends));
}
