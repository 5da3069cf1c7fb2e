//! Links that do not move in a motion, placed in the world once: their shapes' world poses,
//! bounding-sphere centres and world boxes, so that a state check transforms only the moving
//! links.
//!
//! A test of a moving link against a fixed one gives the same verdict as
//! [`LinkGeometry::intersects`] at the fixed link's pose (the same sphere, box and exact tests
//! on bitwise the same world values); the world boxes only add conservative rejections
//! before them.

use super::distance::segments_distance_squared;
use super::geometry::{sphere_near_box, spheres_overlap, LinkGeometry, PlacedShape};
use super::spheres::Verdict;
use crate::math::{Iso3, Point3, Vec3};
use parry3d_f64::bounding_volume::{Aabb, BoundingVolume};

/// How much the world boxes are grown (m), so that rounding never makes their rejection
/// stricter than the tests they guard.
const BOX_SLACK: f64 = 1e-9;

/// The world values of one shape of a fixed link (the shape itself is the link geometry's).
#[derive(Debug, Clone)]
struct FixedShape {
    /// World pose of the shape (the link's pose times the shape's origin).
    pose: Iso3,
    /// World centre of the shape's bounding sphere.
    centre: Point3,
    /// World end points of the axis, for a capsule.
    segment: Option<(Point3, Point3)>,
    /// World box of the shape's local box, grown by [`BOX_SLACK`].
    aabb: Aabb,
}

/// A link that does not move, placed in the world.
#[derive(Debug, Clone)]
pub(super) struct FixedLink {
    /// World centre of the link's bounding sphere.
    centre: Point3,
    radius: f64,
    /// World box of all its shapes.
    pub(super) aabb: Aabb,
    shapes: Vec<FixedShape>,
    /// The link's geometry (for its tree and bound, in the link frame) and world pose.
    geometry: LinkGeometry,
    pose: Iso3,
    /// World centres of the spheres of the geometry's tree, by node.
    tree_centres: Vec<Point3>,
}

impl FixedLink {
    /// `geometry` at the world pose `pose`.
    pub(super) fn new(geometry: &LinkGeometry, pose: &Iso3) -> Self {
        let centre = pose * geometry.centre;
        let shapes: Vec<FixedShape> = geometry
            .shapes
            .iter()
            .map(|s| {
                let world = pose * s.origin;
                FixedShape {
                    pose: world,
                    centre: geometry.shape_centre(s, pose, &centre),
                    segment: s.capsule.as_ref().map(|c| (pose * c.a, pose * c.b)),
                    aabb: s.aabb.transform_by(&world).loosened(BOX_SLACK),
                }
            })
            .collect();
        let aabb = shapes
            .iter()
            .map(|s| s.aabb)
            .reduce(|a, b| a.merged(&b))
            .unwrap_or_else(|| Aabb::new(centre, centre));
        FixedLink {
            centre,
            radius: geometry.radius,
            aabb,
            shapes,
            tree_centres: geometry.tree.node_centres(pose),
            geometry: geometry.clone(),
            pose: *pose,
        }
    }

    /// Whether the moving `link` at `pose` (world sphere centre `centre`) intersects this
    /// link. `link_first`: whether the moving link has the lower index (the pair's order
    /// in [`LinkGeometry::intersects`], which the asymmetric tests follow). `axes`: the
    /// remembered separating axes of the shape pairs (shape `i` of `link` and `j` of this
    /// link at `i * shapes + j`, the bounds' pair last), or empty.
    #[inline]
    pub(super) fn hit_by(
        &self,
        link: &LinkGeometry,
        pose: &Iso3,
        centre: &Point3,
        link_first: bool,
        axes: &mut [Vec3],
    ) -> bool {
        if !(spheres_overlap(centre, link.radius, &self.centre, self.radius)
            && sphere_touches_box(centre, link.radius, &self.aabb))
        {
            return false;
        }
        let count = self.shapes.len();
        let bounds_axis = axes.get_mut(link.shapes.len() * count);
        let apart = if link_first {
            link.bounds_apart(pose, &self.geometry, &self.pose, bounds_axis)
        } else {
            self.geometry
                .bounds_apart(&self.pose, link, pose, bounds_axis)
        };
        if apart {
            return false;
        }
        let tree = &link.tree;
        tree.any_pair_placed(
            |n| pose * tree.centre(n),
            &self.geometry.tree,
            |n| self.tree_centres[n],
            |i, j| {
                let a = &link.shapes[i];
                let ca = link.shape_centre(a, pose, centre);
                let b = (&self.geometry.shapes[j], &self.pose);
                self.shapes[j].hit_by(b, a, pose, &ca, link_first, axes.get_mut(i * count + j))
            },
        )
    }

    /// Number of shapes.
    pub(super) fn shape_count(&self) -> usize {
        self.shapes.len()
    }
}

impl FixedShape {
    /// Whether the moving shape `a` of a link at `pa` (world sphere centre `ca`) intersects
    /// this shape, `b` of its link at `link_pose`: `shapes_intersect` with this shape's world
    /// values precomputed.
    #[inline]
    fn hit_by(
        &self,
        (b, link_pose): (&PlacedShape, &Iso3),
        a: &PlacedShape,
        pa: &Iso3,
        ca: &Point3,
        a_first: bool,
        axis: Option<&mut Vec3>,
    ) -> bool {
        if !spheres_overlap(ca, a.radius, &self.centre, b.radius)
            || !sphere_touches_box(ca, a.radius, &self.aabb)
        {
            return false;
        }
        if let (Some(sa), Some((b0, b1)), Some(sb)) = (&a.capsule, &self.segment, &b.capsule) {
            let (a0, a1) = (pa * sa.a, pa * sa.b);
            let (d2, r) = if a_first {
                (
                    segments_distance_squared(&a0, &a1, b0, b1),
                    sa.radius + sb.radius,
                )
            } else {
                (
                    segments_distance_squared(b0, b1, &a0, &a1),
                    sb.radius + sa.radius,
                )
            };
            return d2 <= r * r;
        }
        let wa = pa * a.origin;
        if !(sphere_near_box(&self.centre, b.radius, &wa, &a.aabb)
            && sphere_near_box(ca, a.radius, &self.pose, &b.aabb))
        {
            return false;
        }
        if a_first {
            match a.sphere_verdict(pa, b, link_pose) {
                Verdict::Apart => false,
                Verdict::Hit => true,
                Verdict::Unknown => a.exact_with(&wa, b, &self.pose, axis),
            }
        } else {
            match b.sphere_verdict(link_pose, a, pa) {
                Verdict::Apart => false,
                Verdict::Hit => true,
                Verdict::Unknown => b.exact_with(&self.pose, a, &wa, axis),
            }
        }
    }
}

/// Whether the sphere (world `centre`, `radius`) reaches the world box `aabb`.
#[inline]
pub(super) fn sphere_touches_box(centre: &Point3, radius: f64, aabb: &Aabb) -> bool {
    let mut d2 = 0.0;
    for i in 0..3 {
        let excess = (aabb.mins[i] - centre[i])
            .max(centre[i] - aabb.maxs[i])
            .max(0.0);
        d2 += excess * excess;
    }
    d2 <= radius * radius
}
