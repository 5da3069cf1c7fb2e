//! Collision layer: allowed-collision matrix, collision model queries and the prepared check.

mod collision_support;

use collision_support::{ball, capsule_x, cuboid, dual_arm, folding_arm, joint, link, revolute_z};
use parry3d_f64::shape::SharedShape;
use rand::{Rng, SeedableRng};
use std::f64::consts::PI;
use tetherplan::collision::{
    Acm, AllowReason, CollisionModel, Contact, LinkMask, MovingShape, Obstacle,
};
use tetherplan::math::{Iso3, Point3};
use tetherplan::robot::{JointKind, Robot};
use tetherplan::Error;

fn poses(robot: &Robot, q: &[f64]) -> Vec<Iso3> {
    let mut out = vec![Iso3::identity(); robot.links().len()];
    robot.link_poses(q, &Iso3::identity(), &mut out);
    out
}

/// A robot of one link holding a box of full sides `size` at its origin.
fn one_box(size: [f64; 3]) -> Robot {
    Robot::new(
        "box",
        vec![link("box", vec![cuboid([0.0; 3], size)])],
        vec![],
    )
    .unwrap()
}

fn box_obstacle(name: &str, xyz: [f64; 3], half: f64) -> Obstacle {
    Obstacle {
        name: name.to_string(),
        pose: Iso3::translation(xyz[0], xyz[1], xyz[2]),
        shape: SharedShape::cuboid(half, half, half),
    }
}

#[test]
fn two_boxes_overlap_or_not() {
    let robot = one_box([0.2, 0.2, 0.2]);
    let acm = Acm::adjacent(&robot);
    let obstacles = vec![
        box_obstacle("far", [1.0, 0.0, 0.0], 0.1),
        box_obstacle("near", [0.0, 0.0, 0.15], 0.1),
    ];
    let model = CollisionModel::new(&robot, &acm, obstacles).unwrap();
    let at = |x: f64| vec![Iso3::translation(x, 0.0, 0.0)];
    // Overlapping the `near` box (faces 0.05 deep into each other).
    assert_eq!(model.env_collision(&at(0.0), &[0]), Some((0, 1)));
    // Between the two boxes, 0.3 from `near` and 0.3 from `far`.
    assert_eq!(model.env_collision(&at(0.5), &[0]), None);
    // Overlapping `far`.
    assert_eq!(model.env_collision(&at(0.85), &[0]), Some((0, 0)));
    // Just apart from `far` (faces 0.001 apart).
    assert_eq!(model.env_collision(&at(0.799), &[0]), None);
    assert_eq!(
        model.describe(&Contact::Obstacle {
            link: 0,
            obstacle: 1
        }),
        "box hits near"
    );
    // The same through a prepared check.
    let check = model.prepare(&LinkMask::all(1));
    let mut scratch = check.scratch();
    assert_eq!(
        check.check(&at(0.85), &mut scratch),
        Some(Contact::Obstacle {
            link: 0,
            obstacle: 0
        })
    );
    assert_eq!(check.check(&at(0.5), &mut scratch), None);
}

#[test]
fn rotated_obstacle_box_prefilter_is_exact_enough() {
    // A box rotated 45° about z: its corner reaches x = 0.1·√2 ≈ 0.1414 from its centre.
    let robot = one_box([0.02, 0.02, 0.02]);
    let obstacle = Obstacle {
        name: "diamond".into(),
        pose: tetherplan::math::iso_xyz_rpy([0.0; 3], [0.0, 0.0, PI / 4.0]),
        shape: SharedShape::cuboid(0.1, 0.1, 0.1),
    };
    let model = CollisionModel::new(&robot, &Acm::adjacent(&robot), vec![obstacle]).unwrap();
    assert_eq!(
        model.env_collision(&[Iso3::translation(0.15, 0.0, 0.0)], &[0]),
        Some((0, 0))
    );
    assert_eq!(
        model.env_collision(&[Iso3::translation(0.155, 0.0, 0.0)], &[0]),
        None
    );
}

#[test]
fn folding_arm_self_collision_respects_adjacency() {
    let robot = folding_arm();
    let acm = Acm::adjacent(&robot);
    assert!(acm.is_allowed(0, 1) && acm.is_allowed(1, 2) && acm.is_allowed(2, 1));
    assert!(!acm.is_allowed(0, 2));
    assert_eq!(acm.reason(1, 2), Some(AllowReason::Adjacent));
    let model = CollisionModel::new(&robot, &acm, vec![]).unwrap();
    assert_eq!(model.self_pairs(), &[(0, 2)]);
    let all = LinkMask::all(3);
    // Stretched out: free. Folded back (link2 lies over link1, allowed, and over the base).
    assert_eq!(
        model.self_collision(&poses(&robot, &[0.3, 0.0]), &all),
        None
    );
    assert_eq!(
        model.self_collision(&poses(&robot, &[0.3, PI]), &all),
        Some((0, 2))
    );
    assert_eq!(
        model.self_collision(&poses(&robot, &[0.3, -3.0]), &all),
        Some((0, 2))
    );
    // Folded only by 90°: link2 points sideways from x = 0.5, away from the base.
    assert_eq!(
        model.self_collision(&poses(&robot, &[0.3, PI / 2.0]), &all),
        None
    );
    // A moving set holding one link of the pair tests it.
    let base_only = LinkMask::from_links(3, &[0]);
    assert_eq!(
        model.self_collision(&poses(&robot, &[0.0, PI]), &base_only),
        Some((0, 2))
    );
    // A moving set touching neither link of the pair skips it.
    let link1_only = LinkMask::from_links(3, &[1]);
    assert_eq!(
        model.self_collision(&poses(&robot, &[0.0, PI]), &link1_only),
        None
    );
    assert!(model.pairs_for(&link1_only).is_empty());
    assert_eq!(
        model.describe(&Contact::SelfCollision { a: 0, b: 2 }),
        "base hits link2 (checked: not adjacent, not disabled by the SRDF or by sampling; base: box; link2: capsule)"
    );

    // Without the adjacency the overlapping neighbours are reported.
    let model = CollisionModel::new(&robot, &Acm::empty(3), vec![]).unwrap();
    assert_eq!(
        model.self_collision(&poses(&robot, &[0.0, 0.0]), &all),
        Some((0, 1))
    );
}

#[test]
fn prepared_check_of_folding_arm() {
    let robot = folding_arm();
    let table = box_obstacle("table", [0.0, 0.0, -1.0], 0.9);
    let model = CollisionModel::new(&robot, &Acm::adjacent(&robot), vec![table]).unwrap();
    // Moving j2 moves link2 only.
    let j2 = robot.joint_index("j2").unwrap();
    let moving = LinkMask::moved_by(&robot, &[j2]);
    assert_eq!(moving.iter().collect::<Vec<_>>(), vec![2]);
    let check = model.prepare(&moving);
    assert_eq!(check.self_pairs().collect::<Vec<_>>(), vec![(0, 2)]);
    assert_eq!(check.env_links().collect::<Vec<_>>(), vec![2]);
    // A default scratch grows to size on first use.
    let mut scratch = Default::default();
    assert_eq!(check.check(&poses(&robot, &[0.0, 0.0]), &mut scratch), None);
    assert_eq!(
        check.check(&poses(&robot, &[0.0, PI]), &mut scratch),
        Some(Contact::SelfCollision { a: 0, b: 2 })
    );
    // Lowering the whole arm into the table: link2 is the only link tested against it.
    let mut low = poses(&robot, &[0.0, 0.0]);
    for pose in &mut low {
        pose.translation.vector.z = -0.1;
    }
    assert_eq!(
        check.check(&low, &mut scratch),
        Some(Contact::Obstacle {
            link: 2,
            obstacle: 0
        })
    );
    assert_eq!(model.env_collision(&low, &[0, 1, 2]), Some((0, 0)));
}

#[test]
fn adjacency_through_fixed_chains_and_geometry_less_links() {
    // base -rev- a -fixed- b -fixed- c(no geometry) -fixed- d ; a -rev- e(no geometry) -rev- f
    let links = vec![
        link("base", vec![ball([0.0; 3], 0.1)]),
        link("a", vec![ball([0.0; 3], 0.1)]),
        link("b", vec![ball([0.0; 3], 0.1)]),
        link("c", vec![]),
        link("d", vec![ball([0.0; 3], 0.1)]),
        link("e", vec![]),
        link("f", vec![ball([0.0; 3], 0.1)]),
    ];
    let fixed = |name: &str, p: usize, c: usize| {
        joint(
            name,
            JointKind::Fixed,
            p,
            c,
            Iso3::translation(1.0, 0.0, 0.0),
            [0.0, 0.0, 1.0],
        )
    };
    let joints = vec![
        revolute_z("ja", 0, 1, [1.0, 0.0, 0.0]),
        fixed("jb", 1, 2),
        fixed("jc", 2, 3),
        fixed("jd", 3, 4),
        revolute_z("je", 1, 5, [0.0, 1.0, 0.0]),
        revolute_z("jf", 5, 6, [0.0, 1.0, 0.0]),
    ];
    let robot = Robot::new("tree", links, joints).unwrap();
    let acm = Acm::adjacent(&robot);
    let pairs: Vec<(usize, usize)> = acm.allowed_pairs().map(|(a, b, _)| (a, b)).collect();
    // base-a (joint), a-b (joint), a-d (fixed chain), a-f (through e), b-d (through c and
    // the fixed chain); f moves relative to b and d (two revolute joints): tested.
    assert_eq!(pairs, vec![(0, 1), (1, 2), (1, 4), (1, 6), (2, 4)]);
    assert!(acm
        .allowed_pairs()
        .all(|(_, _, r)| r == AllowReason::Adjacent));
}

#[test]
fn acm_from_srdf_text() {
    let robot = folding_arm();
    let srdf = r#"<?xml version="1.0"?>
<robot name="folding_arm">
  <group name="arm"><chain base_link="base" tip_link="link2"/></group>
  <disable_collisions link1="link2" link2="base" reason="User"/>
  <disable_collisions link1="link1" link2="link2" reason="Adjacent"/>
</robot>"#;
    let acm = Acm::from_srdf_str(&robot, srdf).unwrap();
    assert_eq!(acm.reason(0, 2), Some(AllowReason::User));
    assert_eq!(acm.reason(2, 1), Some(AllowReason::Adjacent));
    assert!(!acm.is_allowed(0, 1));
    let model = CollisionModel::new(&robot, &acm, vec![]).unwrap();
    assert_eq!(model.self_pairs(), &[(0, 1)]);

    let bad = r#"<robot name="x"><disable_collisions link1="link1" link2="elbow" reason="Never"/></robot>"#;
    let err = Acm::from_srdf_str(&robot, bad).unwrap_err();
    assert!(matches!(err, Error::Srdf { .. }));
    let message = err.to_string();
    assert!(
        message.contains("`elbow`") && message.contains("<string>") && message.contains("link2"),
        "{message}"
    );

    let missing = r#"<robot name="x"><disable_collisions link1="link1"/></robot>"#;
    assert!(Acm::from_srdf_str(&robot, missing)
        .unwrap_err()
        .to_string()
        .contains("`link2`"));
    assert!(matches!(
        Acm::from_srdf_str(&robot, "<robot"),
        Err(Error::Srdf { .. })
    ));
}

#[test]
fn acm_from_srdf_file_names_the_file() {
    let robot = folding_arm();
    let dir =
        std::env::temp_dir().join(format!("tetherplan-collision-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let good = dir.join("good.srdf");
    std::fs::write(&good, r#"<robot name="a"><disable_collisions link1="base" link2="link2" reason="Never"/></robot>"#).unwrap();
    assert_eq!(
        Acm::from_srdf_file(&robot, &good).unwrap().reason(2, 0),
        Some(AllowReason::Never)
    );
    let bad = dir.join("bad.srdf");
    std::fs::write(
        &bad,
        r#"<robot name="a"><disable_collisions link1="nope" link2="link2"/></robot>"#,
    )
    .unwrap();
    let message = Acm::from_srdf_file(&robot, &bad).unwrap_err().to_string();
    assert!(
        message.contains("bad.srdf") && message.contains("`nope`"),
        "{message}"
    );
    let message = Acm::from_srdf_file(&robot, dir.join("absent.srdf"))
        .unwrap_err()
        .to_string();
    assert!(message.contains("absent.srdf"), "{message}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// base (box) with a two-link arm that can fold onto it, a far post fixed to the base, and a
/// rotor: a ball inside the base on a revolute joint behind a hub, so never adjacent to it.
fn sampling_robot() -> Robot {
    let links = vec![
        link("base", vec![cuboid([0.0; 3], [0.2, 0.2, 0.2])]),
        link("link1", vec![capsule_x(0.05, 0.45, 0.03)]),
        link("link2", vec![capsule_x(0.05, 0.45, 0.03)]),
        link("post", vec![cuboid([0.0; 3], [0.1, 0.1, 1.0])]),
        link("hub", vec![ball([0.0, 0.0, 1.0], 0.05)]),
        link("rotor", vec![ball([0.0; 3], 0.01)]),
    ];
    let joints = vec![
        revolute_z("j1", 0, 1, [0.0; 3]),
        revolute_z("j2", 1, 2, [0.5, 0.0, 0.0]),
        joint(
            "post_joint",
            JointKind::Fixed,
            0,
            3,
            Iso3::translation(5.0, 0.0, 0.0),
            [0.0, 0.0, 1.0],
        ),
        revolute_z("hub_joint", 0, 4, [0.0; 3]),
        revolute_z("rotor_joint", 4, 5, [0.0; 3]),
    ];
    Robot::new("sampling", links, joints).unwrap()
}

#[test]
fn sampling_finds_never_and_always_pairs_and_keeps_sometimes_pairs() {
    let robot = sampling_robot();
    let base = Acm::adjacent(&robot);
    assert_eq!(base.reason(0, 3), Some(AllowReason::Adjacent));
    let acm = Acm::sample_never_colliding(&robot, base.clone(), 2000, 7).unwrap();
    // The far post can never be reached by the arm, the hub or the rotor.
    for link in [1, 2, 4, 5] {
        assert_eq!(
            acm.reason(3, link),
            Some(AllowReason::Sampled),
            "post vs {link}"
        );
    }
    // The rotor spins inside the base: always in collision.
    assert_eq!(acm.reason(0, 5), Some(AllowReason::Always));
    // link2 folds onto the base in some configurations only.
    assert!(!acm.is_allowed(0, 2));
    // The base's own pairs keep their reason.
    assert_eq!(acm.reason(0, 1), Some(AllowReason::Adjacent));
    // Deterministic under the seed; zero samples add nothing.
    assert_eq!(
        Acm::sample_never_colliding(&robot, base.clone(), 2000, 7).unwrap(),
        acm
    );
    assert_eq!(
        Acm::sample_never_colliding(&robot, base.clone(), 0, 7).unwrap(),
        base
    );
}

#[test]
fn sampling_refuses_infinite_limits() {
    let mut j = revolute_z("j", 0, 1, [0.0; 3]);
    j.kind = JointKind::Prismatic;
    j.upper = f64::INFINITY;
    let robot = Robot::new("r", vec![link("a", vec![]), link("b", vec![])], vec![j]).unwrap();
    let err = Acm::sample_never_colliding(&robot, Acm::empty(2), 10, 1).unwrap_err();
    assert!(err.to_string().contains("`j`"), "{err}");
}

#[test]
fn to_srdf_round_trip() {
    let robot = sampling_robot();
    let mut acm = Acm::sample_never_colliding(&robot, Acm::adjacent(&robot), 500, 3).unwrap();
    acm.allow(1, 4);
    let srdf = acm.to_srdf(&robot);
    assert!(
        srdf.contains(r#"<disable_collisions link1="base" link2="rotor" reason="Always"/>"#),
        "{srdf}"
    );
    assert!(
        srdf.contains(r#"link1="link1" link2="hub" reason="User""#),
        "{srdf}"
    );
    assert_eq!(Acm::from_srdf_str(&robot, &srdf).unwrap(), acm);
    // Names needing escapes survive too.
    let odd = Robot::new(
        "a&b",
        vec![
            link("x\"<1>", vec![ball([0.0; 3], 0.1)]),
            link("y'&", vec![ball([0.0; 3], 0.1)]),
        ],
        vec![revolute_z("j", 0, 1, [0.0; 3])],
    )
    .unwrap();
    let acm = Acm::adjacent(&odd);
    assert_eq!(Acm::from_srdf_str(&odd, &acm.to_srdf(&odd)).unwrap(), acm);
}

#[test]
fn union_keeps_reasons() {
    let robot = folding_arm();
    let mut acm = Acm::adjacent(&robot);
    let mut user = Acm::empty(3);
    user.allow(0, 2);
    user.allow(1, 2);
    acm.union_with(&user);
    assert_eq!(acm.reason(0, 2), Some(AllowReason::User));
    assert_eq!(acm.reason(1, 2), Some(AllowReason::Adjacent));
}

#[test]
fn model_refuses_a_matrix_of_another_robot() {
    let err = CollisionModel::new(&folding_arm(), &Acm::empty(5), vec![]).unwrap_err();
    assert!(err.to_string().contains("folding_arm"), "{err}");
}

/// A link holding a long thin box along x from 0 to 2 (centre far from its end) and a small
/// ball at (0, 1, 0), so that its bounding sphere is wide.
fn stick() -> (Robot, CollisionModel) {
    let robot = Robot::new(
        "stick",
        vec![link(
            "stick",
            vec![
                cuboid([1.0, 0.0, 0.0], [2.0, 0.02, 0.02]),
                ball([0.0, 1.0, 0.0], 0.05),
            ],
        )],
        vec![],
    )
    .unwrap();
    let model = CollisionModel::new(&robot, &Acm::adjacent(&robot), vec![]).unwrap();
    (robot, model)
}

#[test]
fn capsule_hits_and_misses_links() {
    let (_, model) = stick();
    let (centre, radius) = model.bounding_sphere(0).unwrap();
    assert!(radius > 1.0 && (centre.x - 1.0).abs() < 0.6);
    let poses = [Iso3::identity()];
    let cable = |x: f64, y: f64, r: f64| {
        model.capsule_collision(
            &poses,
            &[0],
            Point3::new(x, y, -1.0),
            Point3::new(x, y, 1.0),
            r,
        )
    };
    // Vertical cable just touching the stick's far end (x = 2): a hit, far from the centre.
    assert_eq!(cable(2.04, 0.0, 0.05), Some(0));
    assert_eq!(cable(2.06, 0.0, 0.05), None);
    // Near the stick's middle but 0.09 off its side: inside the bounding sphere, no contact.
    assert_eq!(cable(1.0, 0.1, 0.05), None);
    assert_eq!(cable(1.0, 0.05, 0.05), Some(0));
    // The ball, the link's second shape.
    assert_eq!(cable(0.0, 1.09, 0.05), Some(0));
    assert_eq!(cable(0.0, 1.11, 0.05), None);
    // The link placed elsewhere in the world moves with its pose.
    let moved = [Iso3::translation(0.0, 0.0, 5.0)];
    assert_eq!(
        model.capsule_collision(
            &moved,
            &[0],
            Point3::new(2.04, 0.0, -1.0),
            Point3::new(2.04, 0.0, 1.0),
            0.05
        ),
        None
    );
    assert_eq!(
        model.capsule_collision(
            &moved,
            &[0],
            Point3::new(2.04, 0.0, 4.0),
            Point3::new(2.04, 0.0, 6.0),
            0.05
        ),
        Some(0)
    );
    // A degenerate cable (a ball) works too; no links, no hit.
    assert_eq!(
        model.capsule_collision(
            &poses,
            &[0],
            Point3::new(1.5, 0.0, 0.05),
            Point3::new(1.5, 0.0, 0.05),
            0.045
        ),
        Some(0)
    );
    assert_eq!(
        model.capsule_collision(
            &poses,
            &[],
            Point3::new(1.5, 0.0, 0.0),
            Point3::new(1.5, 0.0, 0.0),
            1.0
        ),
        None
    );
}

#[test]
fn moving_shape_hits_and_misses_links() {
    let (_, model) = stick();
    let poses = [Iso3::identity()];
    let tool = MovingShape::new(SharedShape::cuboid(0.05, 0.05, 0.05));
    let at =
        |x: f64, y: f64| model.shape_collision(&poses, &[0], &tool, &Iso3::translation(x, y, 0.0));
    assert_eq!(at(2.04, 0.0), Some(0));
    assert_eq!(at(2.06, 0.0), None);
    assert_eq!(at(1.0, 0.07), None);
    assert_eq!(at(1.0, 0.05), Some(0));
    assert_eq!(at(0.0, 1.09), Some(0));
}

#[test]
fn prepared_check_matches_brute_force_on_dual_arm() {
    let robot = dual_arm();
    assert_eq!(robot.links().len(), 20);
    let acm = Acm::sample_never_colliding(&robot, Acm::adjacent(&robot), 1000, 1).unwrap();
    let obstacles = vec![box_obstacle("crate", [0.3, 0.0, 0.3], 0.15)];
    let model = CollisionModel::new(&robot, &acm, obstacles).unwrap();
    let left: Vec<usize> = (0..robot.joints().len())
        .filter(|&j| robot.joints()[j].name.starts_with("left_"))
        .collect();
    let moving = LinkMask::moved_by(&robot, &left);
    assert_eq!(moving.iter().count(), 8);
    let moving_links: Vec<usize> = moving.iter().collect();
    let check = model.prepare(&moving);
    let mut scratch = check.scratch();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let (mut free, mut hit) = (0, 0);
    for _ in 0..2000 {
        let q: Vec<f64> = (0..robot.dof())
            .map(|_| rng.random_range(-PI..PI))
            .collect();
        let p = poses(&robot, &q);
        let expected_env = model.env_collision(&p, &moving_links);
        let expected_self = model.self_collision(&p, &moving);
        let got = check.check(&p, &mut scratch);
        match got {
            None => {
                free += 1;
                assert_eq!((expected_env, expected_self), (None, None));
            }
            Some(Contact::Obstacle { link, obstacle }) => {
                hit += 1;
                assert_eq!(expected_env, Some((link, obstacle)));
            }
            Some(Contact::SelfCollision { a, b }) => {
                hit += 1;
                assert_eq!((expected_env, expected_self), (None, Some((a, b))));
            }
        }
    }
    assert!(free > 100 && hit > 100, "free {free}, hit {hit}");
}

/// Whether any shape of `a` at `pa` intersects any shape of `b` at `pb`, by parry alone.
fn parry_says(
    a: &tetherplan::robot::Link,
    pa: &Iso3,
    b: &[(Iso3, SharedShape)],
    pb: &Iso3,
) -> bool {
    a.collision.iter().any(|sa| {
        b.iter().any(|(ob, sb)| {
            parry3d_f64::query::intersection_test(&(pa * sa.origin), &*sa.shape, &(pb * ob), &**sb)
                .unwrap()
        })
    })
}

fn random_pose(rng: &mut impl Rng, spread: f64) -> Iso3 {
    let t = [0; 3].map(|_| rng.random_range(-spread..spread));
    let r = [0; 3].map(|_| rng.random_range(-PI..PI));
    tetherplan::math::iso_xyz_rpy(t, r)
}

#[test]
fn prefilters_and_fast_paths_agree_with_parry() {
    let shapes = [
        vec![capsule_x(0.0, 0.3, 0.04)],
        vec![capsule_x(-0.1, 0.1, 0.05)],
        vec![cuboid([0.1, 0.0, 0.0], [0.3, 0.05, 0.02])],
        vec![
            cuboid([0.0; 3], [0.05, 0.05, 0.05]),
            capsule_x(0.1, 0.3, 0.02),
            ball([0.0, 0.2, 0.0], 0.03),
        ],
        vec![ball([0.05, 0.0, 0.0], 0.06)],
    ];
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
    let mut hits = 0;
    for (i, sa) in shapes.iter().enumerate() {
        for sb in &shapes[i..] {
            let robot = Robot::new(
                "pair",
                vec![link("a", sa.clone()), link("b", sb.clone())],
                vec![revolute_z("j", 0, 1, [0.0; 3])],
            )
            .unwrap();
            let b_shapes: Vec<(Iso3, SharedShape)> =
                sb.iter().map(|s| (s.origin, s.shape.clone())).collect();
            // `b` also as a static obstacle (one shape at a time) and as a moving shape.
            let obstacles: Vec<Obstacle> = sb
                .iter()
                .map(|s| Obstacle {
                    name: "o".into(),
                    pose: s.origin,
                    shape: s.shape.clone(),
                })
                .collect();
            let model = CollisionModel::new(&robot, &Acm::empty(2), obstacles).unwrap();
            let all = LinkMask::all(2);
            for _ in 0..3000 {
                let (pa, pb) = (random_pose(&mut rng, 0.25), random_pose(&mut rng, 0.25));
                let expected = parry_says(&robot.links()[0], &pa, &b_shapes, &pb);
                hits += usize::from(expected);
                assert_eq!(
                    model.self_collision(&[pa, pb], &all).is_some(),
                    expected,
                    "{i} at {pa} {pb}"
                );
                let in_world = parry_says(&robot.links()[0], &pa, &b_shapes, &Iso3::identity());
                assert_eq!(model.env_collision(&[pa, pb], &[0]).is_some(), in_world);
                for s in sb {
                    let tool = MovingShape::new(s.shape.clone());
                    let expected = parry_says(
                        &robot.links()[0],
                        &pa,
                        &[(Iso3::identity(), s.shape.clone())],
                        &(pb * s.origin),
                    );
                    assert_eq!(
                        model
                            .shape_collision(&[pa, pb], &[0], &tool, &(pb * s.origin))
                            .is_some(),
                        expected
                    );
                }
                // A cable from a random segment.
                let (c0, c1) = (
                    pb * Point3::new(-0.2, 0.0, 0.0),
                    pb * Point3::new(0.2, 0.0, 0.0),
                );
                let cable = parry3d_f64::shape::Capsule::new(c0, c1, 0.02);
                let expected = robot.links()[0].collision.iter().any(|s| {
                    parry3d_f64::query::intersection_test(
                        &(pa * s.origin),
                        &*s.shape,
                        &Iso3::identity(),
                        &cable,
                    )
                    .unwrap()
                });
                assert_eq!(
                    model
                        .capsule_collision(&[pa, pb], &[0], c0, c1, 0.02)
                        .is_some(),
                    expected
                );
            }
        }
    }
    assert!(hits > 1000, "{hits} hits");
}
