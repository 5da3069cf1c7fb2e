//! The default handover positions (`regrasp::handover::default_positions`) for arm layouts
//! other than the paper's: arms whose chains start at one link.

use std::path::Path;
use tetherplan::math::{Iso3, UnitQuat, Vec3};
use tetherplan::regrasp::handover::{default_positions, icosphere_vertices};
use tetherplan::robot::ik::IkKind;
use tetherplan::scene::{load_scene, Scene};

fn paper() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/scenes/paper.toml")
}

/// How many of the 42 icosphere directions the arm reaches `p` from (its IK, joint limits).
fn directions_reached(world: &tetherplan::world::World, arm: usize, p: [f64; 3]) -> usize {
    let group = &world.groups[arm];
    let poses = world.link_poses(&world.home_configuration());
    let base = poses[group.chain.base_link];
    icosphere_vertices()
        .iter()
        .filter(|z| {
            let rotation = UnitQuat::rotation_between(&Vec3::z(), z).unwrap_or_else(|| {
                UnitQuat::from_axis_angle(&Vec3::x_axis(), std::f64::consts::PI)
            });
            let target = base.inverse()
                * Iso3::from_parts(nalgebra::Translation3::new(p[0], p[1], p[2]), rotation);
            !group
                .ik
                .solve_all(&target, &group.home)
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
    let mut config = load_scene(&paper()).expect("the paper scene reads");
    for group in &mut config.robot.groups {
        group.base_link = "torso".to_string();
        group.ik = IkKind::Ur;
    }
    let scene = Scene::from_config(config).expect("the scene builds with torso-based chains");
    let world = &scene.world;
    assert_eq!(
        world.groups[0].chain.base_link, world.groups[1].chain.base_link,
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

/// The paper's own layout keeps its positions: with the bases apart, the shoulders are not
/// consulted, and the chains' change of base link above moves no position sideways.
#[test]
fn the_paper_layout_positions_are_between_the_bases() {
    let scene = Scene::load(&paper()).expect("the paper scene loads");
    let positions = default_positions(&scene.world).expect("positions");
    assert!((1..=9).contains(&positions.len()), "{positions:?}");
    for p in &positions {
        assert!(p[1].abs() < 0.26 && p[0] > 0.0, "{p:?}");
        for arm in 0..2 {
            assert!(directions_reached(&scene.world, arm, *p) * 4 >= 42, "{p:?}");
        }
    }
}
