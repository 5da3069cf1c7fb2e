//! The sphere models: they cover every link's shapes (points inside the shapes, not only
//! vertices), on the bundled robot and on a small mesh robot made here; their "apart" and
//! "touching" verdicts agree with parry's exact test on the hulls; and the planner's
//! self-collision verdicts (spheres, then the hill-climbing hull test) equal parry's.
//!
//! With `TETHERPLAN_ROBOTS` set to the folder `scripts/fetch-robots.sh` fills, the same
//! checks run on the real UR3 and Panda of `example-robot-data`.

mod support;

use parry3d_f64::query;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use tetherplan::collision::spheres::Verdict;
use tetherplan::collision::{Acm, CollisionModel, LinkMask};
use tetherplan::math::{Iso3, Point3};
use tetherplan::robot::urdf::{load_urdf, parse_urdf};
use tetherplan::robot::Robot;

fn bundled() -> Robot {
    load_urdf(&support::bundled_urdf()).expect("bundled robot")
}

/// An ASCII STL of the convex hull-like tube: `sides`-gon rings along z from 0 to
/// `length`, radius varying along it (every ring's vertices are on the hull).
fn tube_stl(sides: usize, rings: usize, length: f64, radius: f64, twist: f64) -> String {
    let ring = |k: usize| -> Vec<[f64; 3]> {
        let z = length * k as f64 / (rings - 1) as f64;
        let t = k as f64 / (rings - 1) as f64;
        let r = radius * (1.0 - 0.4 * (t - 0.5).abs()) * if k % 2 == 0 { 1.0 } else { 0.97 };
        (0..sides)
            .map(|i| {
                let a = std::f64::consts::TAU * i as f64 / sides as f64 + twist * t;
                [r * a.cos() * 1.3, r * a.sin(), z]
            })
            .collect()
    };
    let mut s = String::from("solid tube\n");
    let mut facet = |a: [f64; 3], b: [f64; 3], c: [f64; 3]| {
        let _ = writeln!(s, "facet normal 0 0 0\nouter loop");
        for v in [a, b, c] {
            let _ = writeln!(s, "vertex {} {} {}", v[0], v[1], v[2]);
        }
        let _ = writeln!(s, "endloop\nendfacet");
    };
    let rings_v: Vec<Vec<[f64; 3]>> = (0..rings).map(ring).collect();
    for k in 0..rings - 1 {
        for i in 0..sides {
            let j = (i + 1) % sides;
            facet(rings_v[k][i], rings_v[k][j], rings_v[k + 1][j]);
            facet(rings_v[k][i], rings_v[k + 1][j], rings_v[k + 1][i]);
        }
    }
    for i in 1..sides - 1 {
        facet(rings_v[0][0], rings_v[0][i + 1], rings_v[0][i]);
        let last = &rings_v[rings - 1];
        facet(last[0], last[i], last[i + 1]);
    }
    s.push_str("endsolid tube\n");
    s
}

/// A small four-link arm of STL tubes (a few dozen hull vertices per link), written into
/// `dir`: links fold back onto each other, so that it can hit itself.
fn mesh_robot(dir: &Path) -> Robot {
    let links = [
        ("base", 0.15, 0.06),
        ("upper", 0.35, 0.05),
        ("fore", 0.3, 0.04),
        ("hand", 0.12, 0.035),
    ];
    for (i, (name, length, radius)) in links.iter().enumerate() {
        std::fs::write(
            dir.join(format!("{name}.stl")),
            tube_stl(16, 5, *length, *radius, 0.3 * i as f64),
        )
        .expect("write mesh");
    }
    let mut urdf = String::from("<robot name=\"tubes\">\n");
    for (name, _, _) in &links {
        let _ = writeln!(
            urdf,
            "<link name=\"{name}\"><collision><geometry><mesh filename=\"{name}.stl\"/></geometry></collision></link>"
        );
    }
    for (k, axis) in ["0 0 1", "0 1 0", "0 1 0"].iter().enumerate() {
        let (parent, length, _) = links[k];
        let child = links[k + 1].0;
        let _ = writeln!(
            urdf,
            "<joint name=\"j{k}\" type=\"revolute\"><parent link=\"{parent}\"/><child link=\"{child}\"/>\
             <origin xyz=\"0 0 {length}\"/><axis xyz=\"{axis}\"/>\
             <limit lower=\"-3.0\" upper=\"3.0\" effort=\"1\" velocity=\"1\"/></joint>"
        );
    }
    urdf.push_str("</robot>\n");
    parse_urdf(&urdf, dir).expect("mesh robot")
}

fn model(robot: &Robot) -> CollisionModel {
    CollisionModel::new(robot, &Acm::adjacent(robot), Vec::new()).expect("model")
}

/// Every point inside each shape of each link (uniform samples in the shape's box, kept if
/// inside, and the hull's vertices) lies in one of the link's covering balls.
fn assert_covered(robot: &Robot, samples_per_shape: usize) {
    let model = model(robot);
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut checked = 0;
    for (l, link) in robot.links().iter().enumerate() {
        let Some(spheres) = model.sphere_model(l) else {
            assert!(link.collision.is_empty());
            continue;
        };
        let balls: Vec<_> = (0..spheres.len()).map(|i| spheres.ball(i)).collect();
        let covered = |p: &Point3| balls.iter().any(|b| (p - b.centre).norm() <= b.radius);
        for shape in &link.collision {
            let aabb = shape.shape.compute_local_aabb();
            let mut points: Vec<Point3> = shape
                .shape
                .as_convex_polyhedron()
                .map(|h| h.points().to_vec())
                .unwrap_or_default();
            for _ in 0..samples_per_shape {
                let p = Point3::new(
                    rng.random_range(aabb.mins.x..=aabb.maxs.x),
                    rng.random_range(aabb.mins.y..=aabb.maxs.y),
                    rng.random_range(aabb.mins.z..=aabb.maxs.z),
                );
                if shape.shape.contains_local_point(&p) {
                    points.push(p);
                }
            }
            for p in &points {
                let in_link = shape.origin * p;
                assert!(covered(&in_link), "{}: {in_link:?} not covered", link.name);
            }
            checked += points.len();
        }
    }
    assert!(checked > 1000, "{checked} points checked");
}

/// On random configurations: where the spheres of two links say apart, parry's exact test
/// of their shapes says apart; where they say touching, it says touching; and the model's
/// self-collision verdict is parry's.
fn assert_spheres_agree_with_hulls(robot: &Robot, states: usize) {
    let model = model(robot);
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let mut poses = vec![Iso3::identity(); robot.links().len()];
    let shaped: Vec<usize> = (0..robot.links().len())
        .filter(|&l| model.has_geometry(l))
        .collect();
    let all = LinkMask::all(robot.links().len());
    let (mut apart, mut hit, mut touching) = (0, 0, 0);
    for _ in 0..states {
        let q: Vec<f64> = robot
            .dof_joints()
            .iter()
            .map(|&j| {
                let joint = &robot.joints()[j];
                rng.random_range(joint.lower.max(-3.2)..joint.upper.min(3.2))
            })
            .collect();
        robot.link_poses(&q, &Iso3::identity(), &mut poses);
        let exact = |a: usize, b: usize| {
            robot.links()[a].collision.iter().any(|sa| {
                robot.links()[b].collision.iter().any(|sb| {
                    query::intersection_test(
                        &(poses[a] * sa.origin),
                        &*sa.shape,
                        &(poses[b] * sb.origin),
                        &*sb.shape,
                    )
                    .expect("supported pair")
                })
            })
        };
        for (i, &a) in shaped.iter().enumerate() {
            for &b in &shaped[i + 1..] {
                let (Some(sa), Some(sb)) = (model.sphere_model(a), model.sphere_model(b)) else {
                    unreachable!("links with geometry have sphere models");
                };
                let truth = exact(a, b);
                touching += usize::from(truth);
                match sa.against(sb, &poses[a].inv_mul(&poses[b])) {
                    Verdict::Apart => {
                        apart += 1;
                        assert!(!truth, "{a}, {b} apart by spheres but touching at {q:?}");
                    }
                    Verdict::Hit => {
                        hit += 1;
                        assert!(truth, "{a}, {b} touching by spheres but apart at {q:?}");
                    }
                    Verdict::Unknown => {}
                }
            }
        }
        let expected = model
            .self_pairs()
            .iter()
            .copied()
            .find(|&(a, b)| exact(a, b));
        assert_eq!(model.self_collision(&poses, &all), expected, "at {q:?}");
    }
    assert!(
        apart > 0 && hit > 0 && touching > 0,
        "{apart} apart, {hit} hit, {touching} touching"
    );
}

#[test]
fn spheres_cover_the_bundled_robot() {
    assert_covered(&bundled(), 3000);
}

#[test]
fn spheres_cover_a_mesh_robot() {
    let dir = tempfile::tempdir().expect("tempdir");
    assert_covered(&mesh_robot(dir.path()), 20_000);
}

#[test]
fn spheres_agree_with_the_exact_test_on_the_bundled_robot() {
    assert_spheres_agree_with_hulls(&bundled(), 300);
}

#[test]
fn spheres_agree_with_the_exact_hull_test_on_a_mesh_robot() {
    let dir = tempfile::tempdir().expect("tempdir");
    assert_spheres_agree_with_hulls(&mesh_robot(dir.path()), 2000);
}

/// The real UR3 and Panda from `scripts/fetch-robots.sh`, when `TETHERPLAN_ROBOTS` names its
/// folder (opt-in: the meshes are not in the repository).
fn fetched() -> Vec<Robot> {
    let Some(dir) = std::env::var_os("TETHERPLAN_ROBOTS").map(PathBuf::from) else {
        eprintln!("TETHERPLAN_ROBOTS not set: skipping the fetched robots");
        return Vec::new();
    };
    let robots = dir.join("6.0.0/example-robot-data/robots");
    [
        "ur_description/urdf/ur3_robot.urdf",
        "panda_description/urdf/panda.urdf",
    ]
    .iter()
    .map(|urdf| load_urdf(&robots.join(urdf)).expect("fetched robot loads"))
    .collect()
}

#[test]
fn spheres_cover_the_fetched_robots_and_agree_with_their_hulls() {
    for robot in fetched() {
        assert_covered(&robot, 5000);
        assert_spheres_agree_with_hulls(&robot, 300);
    }
}
