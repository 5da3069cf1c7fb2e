//! Ray casting on the tool's collision geometry: surface points and their outward normals.

use crate::error::{Error, Result};
use crate::math::{Point3, Vec3};
use crate::robot::LinkShape;
use parry3d_f64::bounding_volume::{Aabb, BoundingVolume};
use parry3d_f64::query::Ray;
use rand::Rng;
use std::f64::consts::PI;

/// A point on the tool's surface with the outward unit normal there.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SurfacePoint {
    pub point: Point3,
    pub normal: Vec3,
}

/// The union of the tool's shapes, in the tool frame.
pub(crate) struct Surface<'a> {
    shapes: &'a [LinkShape],
    aabb: Aabb,
    /// Radius of a sphere about the bounding-box centre that holds the whole tool.
    pub radius: f64,
}

impl<'a> Surface<'a> {
    /// Fails with [`Error::Invalid`] when there are no shapes.
    pub fn new(shapes: &'a [LinkShape]) -> Result<Self> {
        let mut boxes = shapes.iter().map(|s| s.shape.compute_aabb(&s.origin));
        let first = boxes.next().ok_or_else(|| {
            Error::invalid(
                "tool.shapes",
                "grasp sampling: the tool has no collision shapes".to_string(),
            )
        })?;
        let aabb = boxes.fold(first, |a, b| a.merged(&b));
        let radius = aabb.half_extents().norm();
        if !(radius.is_finite() && radius > 0.0) {
            return Err(Error::invalid(
                "tool.shapes",
                format!("grasp sampling: the tool's bounding box {aabb:?} is degenerate"),
            ));
        }
        Ok(Surface {
            shapes,
            aabb,
            radius,
        })
    }

    /// Centre of the tool's bounding box.
    pub fn centre(&self) -> Point3 {
        self.aabb.center()
    }

    /// Distance along the ray at which the ray first enters the tool, within `max_toi`.
    pub fn first_hit(&self, origin: Point3, dir: Vec3, max_toi: f64) -> Option<(f64, Vec3)> {
        let ray = Ray::new(origin, dir);
        self.shapes
            .iter()
            .filter_map(|s| {
                s.shape
                    .cast_ray_and_get_normal(&s.origin, &ray, max_toi, true)
                    .map(|hit| (hit.time_of_impact, hit.normal))
            })
            .min_by(|a, b| a.0.total_cmp(&b.0))
    }

    /// A point hit by a ray from a random direction outside the tool aimed at a random point
    /// of its bounding box; `None` when the ray misses.
    pub fn random_point(&self, rng: &mut impl Rng) -> Option<SurfacePoint> {
        let z: f64 = rng.random_range(-1.0..=1.0);
        let phi: f64 = rng.random_range(0.0..2.0 * PI);
        let r = (1.0 - z * z).max(0.0).sqrt();
        let dir = Vec3::new(r * phi.cos(), r * phi.sin(), z);
        let (lo, hi) = (self.aabb.mins, self.aabb.maxs);
        let mut target = lo;
        for i in 0..3 {
            target[i] = lo[i] + rng.random::<f64>() * (hi[i] - lo[i]);
        }
        let origin = target + dir * (2.0 * self.radius);
        let (toi, normal) = self.first_hit(origin, -dir, 4.0 * self.radius)?;
        Some(SurfacePoint {
            point: origin - dir * toi,
            normal: normal.try_normalize(1e-12)?,
        })
    }

    /// The first point a finger closing along `-dir` from outside the tool, on the line
    /// through `through`, touches.
    pub fn entry_along(&self, through: Point3, dir: Vec3) -> Option<SurfacePoint> {
        let reach = 2.0 * self.radius + (through - self.centre()).norm();
        let origin = through + dir * reach;
        let (toi, normal) = self.first_hit(origin, -dir, 2.0 * reach)?;
        Some(SurfacePoint {
            point: origin - dir * toi,
            normal: normal.try_normalize(1e-12)?,
        })
    }
}
