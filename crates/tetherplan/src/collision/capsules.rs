//! Capsules written as a cylinder and two balls. Standard URDF has no capsule, so a capsule
//! link is a cylinder with a ball of its radius at each end of its axis; the collision model
//! tests the three as the one capsule they make (one segment distance per capsule pair,
//! instead of nine shape pairs and parry's GJK on the cylinders).
//!
//! The union of a cylinder of radius r (grown by a border b, as the planning margin grows it)
//! and balls of radius r + b centred on its axis ends is exactly the capsule of radius r + b
//! around its axis. The shapes as loaded match only to rounding, so the capsule replacing
//! them runs between the two ball centres with radius max(ball radii, r + b + δ), δ the
//! largest distance from an axis end to its ball's centre: every point of the axis is within
//! δ of the capsule's segment, so the capsule covers the cylinder and both balls, and exceeds
//! their union by at most δ + [`MATCH_TOLERANCE`].

use crate::math::{Iso3, Point3};
use parry3d_f64::shape::{SharedShape, TypedShape};

/// How far (m) a ball's centre may be from a cylinder's axis end, and its radius from the
/// cylinder's, for the three to be one capsule.
pub const MATCH_TOLERANCE: f64 = 1e-9;

/// `shapes` (`(origin, shape)` in a link frame) with each cylinder (plain or round) that has
/// a matching ball at both axis ends replaced, in its place, by the capsule of the three;
/// the balls are dropped. Other shapes are kept in order.
pub(super) fn merge_capsules(shapes: Vec<(Iso3, SharedShape)>) -> Vec<(Iso3, SharedShape)> {
    let balls: Vec<Option<(Point3, f64)>> = shapes
        .iter()
        .map(|(origin, shape)| {
            shape
                .as_ball()
                .map(|b| (Point3::from(origin.translation.vector), b.radius))
        })
        .collect();
    let mut used = vec![false; shapes.len()];
    let mut capsules: Vec<Option<SharedShape>> = vec![None; shapes.len()];
    for (i, (origin, shape)) in shapes.iter().enumerate() {
        let (half_height, reach) = match shape.as_typed_shape() {
            TypedShape::Cylinder(c) => (c.half_height, c.radius),
            TypedShape::RoundCylinder(c) => (
                c.inner_shape.half_height,
                c.inner_shape.radius + c.border_radius,
            ),
            _ => continue,
        };
        let ends = [
            origin * Point3::new(0.0, -half_height, 0.0),
            origin * Point3::new(0.0, half_height, 0.0),
        ];
        let ball_at = |end: &Point3, used: &[bool]| {
            (0..shapes.len()).find_map(|j| {
                let (centre, radius) = balls[j]?;
                let offset = (centre - end).norm();
                (!used[j] && offset <= MATCH_TOLERANCE && (radius - reach).abs() <= MATCH_TOLERANCE)
                    .then_some((j, centre, radius, offset))
            })
        };
        let Some((j, a, ra, da)) = ball_at(&ends[0], &used) else {
            continue;
        };
        used[j] = true;
        let Some((k, b, rb, db)) = ball_at(&ends[1], &used) else {
            used[j] = false;
            continue;
        };
        used[k] = true;
        let radius = ra.max(rb).max(reach + da.max(db));
        capsules[i] = Some(SharedShape::capsule(a, b, radius));
    }
    shapes
        .into_iter()
        .zip(capsules)
        .zip(used)
        .filter(|(_, used)| !used)
        .map(|((shape, capsule), _)| match capsule {
            Some(capsule) => (Iso3::identity(), capsule),
            None => shape,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::spheres::Primitive;
    use crate::math::{UnitQuat, Vec3};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// A box, a ball (radius `ball_radius`), `cylinder` (turned, off the link origin) and
    /// another ball, the balls at ±`ball_offset` along the cylinder's axis: the order a URDF
    /// might list them in.
    fn link(cylinder: SharedShape, ball_offset: f64, ball_radius: f64) -> Vec<(Iso3, SharedShape)> {
        let origin = Iso3::from_parts(
            Vec3::new(-0.1, 0.02, 0.03).into(),
            UnitQuat::from_euler_angles(0.0, std::f64::consts::FRAC_PI_2, 0.3),
        );
        let ball = |s: f64| {
            let p = origin * Point3::new(0.0, s, 0.0);
            (
                Iso3::translation(p.x, p.y, p.z),
                SharedShape::ball(ball_radius),
            )
        };
        vec![
            (
                Iso3::translation(0.0, 0.0, 0.2),
                SharedShape::cuboid(0.02, 0.03, 0.04),
            ),
            ball(ball_offset),
            (origin, cylinder),
            ball(-ball_offset),
        ]
    }

    /// Distance from `p` to the union of `shapes`, in closed form (parry's projection onto
    /// a round cylinder errs by about 1e-7 m).
    fn distance(shapes: &[(Iso3, SharedShape)], p: &Point3) -> f64 {
        shapes
            .iter()
            .map(|(origin, shape)| {
                Primitive::of(&**shape)
                    .expect("a primitive")
                    .distance(&origin.inverse_transform_point(p))
            })
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn a_cylinder_and_its_end_balls_become_the_capsule_they_make() {
        for (cylinder, reach) in [
            (SharedShape::cylinder(0.1, 0.038), 0.038),
            (SharedShape::round_cylinder(0.1, 0.038, 0.005), 0.043),
        ] {
            let shapes = link(cylinder, 0.1, reach);
            let merged = merge_capsules(shapes.clone());
            assert_eq!(merged.len(), 2, "the box and one capsule");
            assert!(merged[0].1.as_cuboid().is_some(), "the box stays first");
            assert!(merged[1].1.as_capsule().is_some());
            // Same points, to rounding: sampled around the link.
            let mut rng = ChaCha8Rng::seed_from_u64(9);
            let (mut inside, mut outside) = (0, 0);
            for _ in 0..20_000 {
                let p = Point3::new(
                    rng.random_range(-0.3..0.1),
                    rng.random_range(-0.1..0.15),
                    rng.random_range(-0.1..0.3),
                );
                let (before, after) = (distance(&shapes, &p), distance(&merged, &p));
                assert!(
                    (before - after).abs() <= 1e-12,
                    "{p:?}: {before} vs {after}"
                );
                if before > 0.0 {
                    outside += 1;
                } else {
                    inside += 1;
                }
            }
            assert!(
                inside > 500 && outside > 500,
                "{inside} inside, {outside} outside"
            );
        }
    }

    #[test]
    fn balls_that_do_not_fit_the_ends_stay_apart() {
        let wrong_radius = link(SharedShape::cylinder(0.1, 0.038), 0.1, 0.04);
        assert_eq!(merge_capsules(wrong_radius).len(), 4);
        // Balls half way along the axis.
        let off_the_ends = link(SharedShape::cylinder(0.1, 0.038), 0.05, 0.038);
        assert_eq!(merge_capsules(off_the_ends).len(), 4);
        // One end only.
        let mut one_end = link(SharedShape::cylinder(0.1, 0.038), 0.1, 0.038);
        one_end.pop();
        assert_eq!(merge_capsules(one_end).len(), 3);
    }

    /// The bundled UR3s' upper arms and forearms (a cylinder and two balls each in the URDF)
    /// are found, as loaded and grown by a planning margin.
    #[test]
    fn the_bundled_arms_capsules_are_found() {
        let urdf = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../assets/robots/ur3_dual.urdf");
        let robot = crate::robot::urdf::load_urdf(&urdf).expect("bundled robot");
        for margin in [0.0, 0.005] {
            let capsules: usize = robot
                .links()
                .iter()
                .map(|link| {
                    let shapes = link
                        .collision
                        .iter()
                        .map(|s| {
                            let grown = crate::collision::shape::grown_shape(&s.shape, margin);
                            (s.origin, grown.expect("growable"))
                        })
                        .collect();
                    merge_capsules(shapes)
                        .iter()
                        .filter(|(_, shape)| shape.as_capsule().is_some())
                        .count()
                })
                .sum();
            assert_eq!(capsules, 4, "margin {margin}");
        }
    }
}
