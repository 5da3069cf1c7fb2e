//! The default handover positions (`regrasp::handover::default_positions`) for arm layouts
//! other than the paper's: arms whose chains start at one link.

mod support;

use tetherplan::math::{Iso3, UnitQuat, Vec3};
use tetherplan::regrasp::handover::{default_positions, icosphere_vertices};
use tetherplan::robot::ik::IkKind;
use tetherplan::scene::Scene;

/// How many of the 42 icosphere directions the arm reaches `p` from (its IK, joint limits).
fn directions_reached(world: &tetherplan::world::World, arm: usize, p: [f64; 3]) -> usize {
    let group = &world.groups()[arm];
    let poses = world.link_poses(&world.home_configuration());
    let base = poses[group.chain().base_link()];
    icosphere_vertices()
        .iter()
        .filter(|z| {
            let rotation = UnitQuat::rotation_between(&Vec3::z(), z).unwrap_or_else(|| {
                UnitQuat::from_axis_angle(&Vec3::x_axis(), std::f64::consts::PI)
            });
            let target = base.inverse()
                * Iso3::from_parts(nalgebra::Translation3::new(p[0], p[1], p[2]), rotation);
            !group
                .ik()
                .solve_all(&target, group.home())
                .expect("IK runs")
                .is_empty()
        })
        .count()
}

/// The paper's dual UR3 with both arms' chains starting at the torso, the one link both arms
/// hang off (as Baxter's do): the line between the base links has length 0, yet the default
/// positions lie between the two shoulders, in front of the robot, and both arms reach each of
/// them from a quarter of the directions or more.
#[test]
fn arms_sharing_a_base_link_get_handover_positions_both_reach() {
    let mut config = support::paper_config();
    for group in &mut config.robot.groups {
        group.base_link = "torso".to_string();
        group.ik = IkKind::Ur;
    }
    let scene = Scene::from_config(config).expect("the scene builds with torso-based chains");
    let world = &scene.world;
    assert_eq!(
        world.groups()[0].chain().base_link(),
        world.groups()[1].chain().base_link(),
        "one base link"
    );
    let positions = default_positions(world).expect("positions");
    assert!(!positions.is_empty(), "no handover position");
    assert!(positions.len() <= 9);
    for p in &positions {
        assert!(p.iter().all(|v| v.is_finite()), "{p:?}");
        // Between the shoulders (y = ±0.2585 at the mounts), in front of the torso.
        assert!(p[1].abs() < 0.26, "{p:?} is not between the arms");
        assert!(p[0] > 0.0, "{p:?} is not in front of the robot");
        for arm in 0..2 {
            assert!(
                directions_reached(world, arm, *p) * 4 >= 42,
                "arm {arm} does not reach {p:?}"
            );
        }
    }
}

/// The paper's own layout keeps its positions exactly: the rule as it was before arms on one
/// base link were handled (a 3 × 3 × 3 grid on the line between the base links, both arms
/// reaching from a quarter of the directions, the best reached first), computed here on its
/// own, gives the same points in the same order.
#[test]
fn the_paper_layout_keeps_its_positions() {
    let scene = support::paper();
    let world = &scene.world;
    let [a, b] = [0, 1];
    let poses = world.link_poses(&world.home_configuration());
    let base = |arm: usize| {
        poses[world.groups()[arm].chain().base_link()]
            .translation
            .vector
    };
    let tcp = |arm: usize| {
        poses[world.groups()[arm].chain().tip_link()]
            .translation
            .vector
    };
    let middle = (base(a) + base(b)) / 2.0;
    let across = (base(b) - base(a)).normalize();
    let tcps = (tcp(a) + tcp(b)) / 2.0;
    let ahead = tcps - middle;
    let forward = (ahead - across * ahead.dot(&across)).normalize();
    let up = across.cross(&forward);
    let centre = Vec3::new(middle.x, middle.y, tcps.z) + forward * (tcps - middle).dot(&forward);
    let mut scored = Vec::new();
    for i in -1..=1 {
        for j in -1..=1 {
            for k in -1..=1 {
                let p = centre
                    + (forward * f64::from(i) + across * f64::from(j) + up * f64::from(k))
                        * tetherplan::regrasp::handover::GRID_SPACING;
                let p = [p.x, p.y, p.z];
                let score = directions_reached(world, a, p).min(directions_reached(world, b, p));
                if score * 4 >= 42 {
                    let distance = (Vec3::from(p) - centre).norm();
                    scored.push((score, distance, p));
                }
            }
        }
    }
    scored.sort_by(|x, y| y.0.cmp(&x.0).then(x.1.total_cmp(&y.1)));
    let expected: Vec<[f64; 3]> = scored.into_iter().take(9).map(|(_, _, p)| p).collect();
    let positions = default_positions(world).expect("positions");
    assert_eq!(positions, expected);
    assert_eq!(positions.len(), 4, "{positions:?}");
}
