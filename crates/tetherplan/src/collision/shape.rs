//! Plain shapes at the bottom of the collision layers: the scene's static obstacles and the
//! growing of a shape by a margin.

use crate::error::{Error, Result};
use crate::math::Iso3;
use parry3d_f64::shape::{SharedShape, TypedShape};

/// A static obstacle of the scene (table, wall, fixture), placed in the world.
#[derive(Debug, Clone)]
pub struct Obstacle {
    /// Name used in reports ("left_forearm_link hits table").
    pub name: String,
    /// Pose of the shape in the world.
    pub pose: Iso3,
    /// The shape.
    pub shape: SharedShape,
}

impl Obstacle {
    /// The same obstacle grown by `margin` (m) on every side: the Minkowski sum of its shape
    /// with a ball of radius `margin` (parry's round shapes). Fails for a shape kind that
    /// cannot be grown (only boxes, balls, capsules, cylinders, convex hulls and compounds of
    /// these can).
    pub fn grown(&self, margin: f64) -> Result<Obstacle> {
        Ok(Obstacle {
            name: self.name.clone(),
            pose: self.pose,
            shape: grown_shape(&self.shape, margin).map_err(|e| Error::Invalid {
                field: format!("environment `{}`", self.name),
                message: format!("{e} (the planning margin)"),
            })?,
        })
    }
}

/// A shape that [`grown_shape`] cannot grow: parry has no rounded form of its kind.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("cannot grow a {kind} shape by a margin")]
pub struct UngrowableShape {
    /// The shape's kind, as parry names it (or "degenerate convex hull").
    pub kind: String,
}

/// `shape` grown by `margin` (m) on every side: its Minkowski sum with a ball of that radius.
pub fn grown_shape(shape: &SharedShape, margin: f64) -> Result<SharedShape, UngrowableShape> {
    let ungrowable = |kind: String| UngrowableShape { kind };
    Ok(match shape.as_typed_shape() {
        TypedShape::Cuboid(c) => {
            let h = c.half_extents;
            SharedShape::round_cuboid(h.x, h.y, h.z, margin)
        }
        TypedShape::RoundCuboid(c) => {
            let h = c.inner_shape.half_extents;
            SharedShape::round_cuboid(h.x, h.y, h.z, c.border_radius + margin)
        }
        TypedShape::Ball(b) => SharedShape::ball(b.radius + margin),
        TypedShape::Capsule(c) => SharedShape::capsule(c.segment.a, c.segment.b, c.radius + margin),
        TypedShape::Cylinder(c) => SharedShape::round_cylinder(c.half_height, c.radius, margin),
        TypedShape::RoundCylinder(c) => SharedShape::round_cylinder(
            c.inner_shape.half_height,
            c.inner_shape.radius,
            c.border_radius + margin,
        ),
        TypedShape::ConvexPolyhedron(p) => SharedShape::round_convex_hull(p.points(), margin)
            .ok_or_else(|| ungrowable("degenerate convex hull".into()))?,
        TypedShape::Compound(c) => SharedShape::compound(
            c.shapes()
                .iter()
                .map(|(pose, part)| Ok((*pose, grown_shape(part, margin)?)))
                .collect::<Result<Vec<_>, _>>()?,
        ),
        _ => return Err(ungrowable(format!("{:?}", shape.shape_type()))),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Point3;
    use parry3d_f64::query;

    fn touches_ball_at(shape: &SharedShape, x: f64) -> bool {
        let ball = SharedShape::ball(1e-4);
        let at = Iso3::translation(x, 0.0, 0.0);
        query::intersection_test(&Iso3::identity(), &**shape, &at, &*ball).unwrap_or(true)
    }

    #[test]
    fn a_grown_shape_reaches_out_by_the_margin_and_no_further() {
        let hull = SharedShape::convex_hull(&[
            Point3::new(-0.1, -0.1, -0.1),
            Point3::new(0.1, -0.1, -0.1),
            Point3::new(0.0, 0.1, -0.1),
            Point3::new(0.0, 0.0, 0.1),
            Point3::new(0.1, 0.0, 0.0),
        ])
        .expect("hull");
        let shapes = [
            SharedShape::cuboid(0.1, 0.2, 0.3),
            SharedShape::ball(0.1),
            SharedShape::cylinder(0.3, 0.1),
            SharedShape::capsule_z(0.2, 0.1),
            hull,
            SharedShape::compound(vec![(Iso3::identity(), SharedShape::cuboid(0.1, 0.1, 0.1))]),
        ];
        for shape in &shapes {
            let grown = grown_shape(shape, 0.005).expect("growable");
            assert!(!touches_ball_at(shape, 0.104), "{:?}", shape.shape_type());
            assert!(touches_ball_at(&grown, 0.104), "{:?}", shape.shape_type());
            assert!(!touches_ball_at(&grown, 0.106), "{:?}", shape.shape_type());
        }
    }

    #[test]
    fn a_shape_that_cannot_be_grown_is_named() {
        let obstacle = Obstacle {
            name: "slope".into(),
            pose: Iso3::identity(),
            shape: SharedShape::halfspace(crate::math::Vec3::z_axis()),
        };
        let message = obstacle.grown(0.005).expect_err("halfspace").to_string();
        assert!(
            message.contains("slope") && message.contains("HalfSpace"),
            "{message}"
        );
    }
}
