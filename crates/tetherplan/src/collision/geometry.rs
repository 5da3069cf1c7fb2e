//! Shapes with their cheap bounding volumes, and the pairwise tests the queries share.
//!
//! A pair of shapes is rejected, cheapest first, by: their bounding spheres; for two capsules,
//! the exact distance between their segments (no further test); each one's bounding sphere
//! against the other's box (its local AABB, placed in the world: an oriented box); and only
//! then their covering balls (whose inner balls also prove a contact, where GJK would iterate
//! to find it), and parry's exact intersection test or GJK on a hull's hill-climbing support
//! map. The bounds of two links of many pieces skip the balls ([`LinkGeometry::bounds_apart`]):
//! bounds that touch prove nothing. A shape and the cable's capsule are rejected by the
//! sphere, then (unless the shape is a capsule: exact segment distance) by the capsule's box
//! in the shape's frame against the shape's box, before parry.

use super::distance::{segment_distance_squared, segments_distance_squared};
use super::hull::{axis_separates, exact_intersection, HullSupport};
use super::shape::Obstacle;
use super::spheres::{cover, CoverBall, Primitive, SphereSet, Verdict};
use super::tree::ShapeTree;
use crate::math::{Iso3, Point3, Vec3};
use parry3d_f64::bounding_volume::{Aabb, BoundingSphere, BoundingVolume};
use parry3d_f64::query;
use parry3d_f64::shape::{Capsule, Shape, SharedShape, TypedShape};
use std::sync::Arc;

/// The axis segment and radius of a capsule, in the frame it is placed in.
#[derive(Debug, Clone, Copy)]
pub(super) struct SweptSegment {
    pub(super) a: Point3,
    pub(super) b: Point3,
    pub(super) radius: f64,
}

/// A shape placed in a frame (a link's, or its own for a moving shape), with its bounding
/// sphere in that frame and its box in its own frame.
#[derive(Debug, Clone)]
pub(super) struct PlacedShape {
    pub(super) origin: Iso3,
    shape: SharedShape,
    pub(super) centre: Point3,
    pub(super) radius: f64,
    pub(super) aabb: Aabb,
    pub(super) capsule: Option<SweptSegment>,
    /// The hill-climbing support map, for a convex hull.
    hull: Option<Arc<HullSupport>>,
    /// The shape's parts in closed form (in the frame it is placed in), when they all have one.
    primitives: Option<Vec<(Iso3, Primitive)>>,
    /// The shape itself in closed form, in its own frame (not for a compound).
    closed_form: Option<Primitive>,
    /// The balls covering the shape, in the frame it is placed in.
    pub(super) spheres: SphereSet,
}

impl PlacedShape {
    /// `shape` at `origin`, with the balls [`cover`] fits to it.
    pub(super) fn new(origin: Iso3, shape: SharedShape) -> Self {
        let balls = cover(&*shape, &origin);
        Self::with_cover(origin, shape, &balls)
    }

    /// `shape` at `origin`, covered by `balls` (in the frame it is placed in).
    pub(super) fn with_cover(origin: Iso3, shape: SharedShape, balls: &[CoverBall]) -> Self {
        let closed_form = Primitive::of(&*shape);
        let primitives = match shape.as_compound() {
            Some(compound) => compound
                .shapes()
                .iter()
                .map(|(pose, part)| Some((origin * pose, Primitive::of(&**part)?)))
                .collect(),
            None => closed_form.map(|p| vec![(origin, p)]),
        };
        let sphere = shape.compute_bounding_sphere(&origin);
        let capsule = shape.as_capsule().map(|c| SweptSegment {
            a: origin * c.segment.a,
            b: origin * c.segment.b,
            radius: c.radius,
        });
        PlacedShape {
            origin,
            closed_form,
            aabb: shape.compute_local_aabb(),
            hull: HullSupport::of(&*shape).map(Arc::new),
            spheres: SphereSet::new(balls),
            shape,
            centre: sphere.center,
            radius: sphere.radius,
            capsule,
            primitives,
        }
    }

    /// What the spheres prove about this shape in frame `pa` against `b` in frame `pb`: this
    /// shape's balls against `b`'s parts in closed form (or the other way round), else ball
    /// against ball.
    ///
    /// Not symmetric: `a.sphere_verdict(pa, b, pb)` and `b.sphere_verdict(pb, a, pa)` may
    /// differ near a contact, where one closed form proves an overlap of [`HIT_DEPTH`](super::spheres::HIT_DEPTH) that
    /// parry's exact test on the other order misses (its support-map projection onto a round
    /// cylinder errs by about 2e-7 m). Callers test a pair in one order: its lower link first.
    #[inline]
    pub(super) fn sphere_verdict(&self, pa: &Iso3, b: &PlacedShape, pb: &Iso3) -> Verdict {
        let against_parts = |balls: &SphereSet, parts: &[(Iso3, Primitive)], relative: Iso3| {
            let mut all_apart = true;
            for (origin, primitive) in parts {
                match balls.against_primitive(primitive, &(relative * origin)) {
                    Verdict::Hit => return Verdict::Hit,
                    Verdict::Unknown => all_apart = false,
                    Verdict::Apart => {}
                }
            }
            if all_apart {
                Verdict::Apart
            } else {
                Verdict::Unknown
            }
        };
        match (&self.primitives, &b.primitives) {
            (_, Some(parts)) => against_parts(&self.spheres, parts, pa.inv_mul(pb)),
            (Some(parts), None) => against_parts(&b.spheres, parts, pb.inv_mul(pa)),
            (None, None) => self.spheres.against(&b.spheres, &pa.inv_mul(pb)),
        }
    }

    /// The exact test of this shape at world pose `pa` against `b` at `pb` (world poses of
    /// the shapes themselves): in closed form for a ball against a primitive, GJK on the
    /// hill-climbing support map when either is a hull (from the pair's remembered
    /// separating `axis`, if given: see [`exact_intersection`]), parry's test otherwise.
    #[inline]
    pub(super) fn exact_with(
        &self,
        pa: &Iso3,
        b: &PlacedShape,
        pb: &Iso3,
        axis: Option<&mut Vec3>,
    ) -> bool {
        if let Some(hit) = ball_touches(self, pa, b, pb).or_else(|| ball_touches(b, pb, self, pa)) {
            return hit;
        }
        if self.hull.is_some() || b.hull.is_some() {
            if let Some(hit) = exact_intersection(
                pa,
                &*self.shape,
                self.hull.as_deref(),
                pb,
                &*b.shape,
                b.hull.as_deref(),
                axis.unwrap_or(&mut Vec3::zeros()),
            ) {
                return hit;
            }
        }
        exact(pa, &*self.shape, pb, &*b.shape)
    }

    /// Whether the pair's remembered separating `axis` (zero for none) still separates this
    /// shape at world pose `pa` from `b` at `pb` (world poses of the shapes themselves): the
    /// first step of [`PlacedShape::exact_with`] for a hull, alone.
    #[inline]
    fn axis_separates(&self, pa: &Iso3, b: &PlacedShape, pb: &Iso3, axis: &Vec3) -> bool {
        (self.hull.is_some() || b.hull.is_some())
            && axis_separates(
                pa,
                &*self.shape,
                self.hull.as_deref(),
                pb,
                &*b.shape,
                b.hull.as_deref(),
                axis,
            )
    }

    pub(super) fn shape(&self) -> &SharedShape {
        &self.shape
    }

    /// The shape's parts in closed form (in the frame it is placed in), when they all have one.
    pub(super) fn primitives(&self) -> Option<&[(Iso3, Primitive)]> {
        self.primitives.as_deref()
    }
}

// `!(d > r)`: a NaN distance touches, never apart.
#[allow(clippy::neg_cmp_op_on_partial_ord)]
/// Whether `ball` at world pose `pb` touches `other` at `po` (world poses of the shapes),
/// by the closed-form distance from the ball's centre: exact, where parry's GJK projection
/// onto a round shape errs by up to about 2e-7 m. `None` unless `ball` is a ball and `other`
/// a primitive.
#[inline]
fn ball_touches(ball: &PlacedShape, pb: &Iso3, other: &PlacedShape, po: &Iso3) -> Option<bool> {
    let radius = ball.shape.as_ball()?.radius;
    let primitive = other.closed_form.as_ref()?;
    let centre = po.inverse_transform_point(&Point3::from(pb.translation.vector));
    Some(!(primitive.distance(&centre) > radius))
}

/// Whether shape `a` in frame `pa` (world bounding-sphere centre `ca`) intersects shape `b`
/// in frame `pb` (centre `cb`); `axis`: the pair's remembered separating axis, if any.
#[inline]
pub(super) fn shapes_intersect(
    a: &PlacedShape,
    pa: &Iso3,
    ca: &Point3,
    b: &PlacedShape,
    pb: &Iso3,
    cb: &Point3,
    axis: Option<&mut Vec3>,
) -> bool {
    if !spheres_overlap(ca, a.radius, cb, b.radius) {
        return false;
    }
    if let (Some(sa), Some(sb)) = (&a.capsule, &b.capsule) {
        let r = sa.radius + sb.radius;
        return segments_distance_squared(&(pa * sa.a), &(pa * sa.b), &(pb * sb.a), &(pb * sb.b))
            <= r * r;
    }
    let wa = pa * a.origin;
    if !sphere_near_box(cb, b.radius, &wa, &a.aabb) {
        return false;
    }
    let wb = pb * b.origin;
    if !sphere_near_box(ca, a.radius, &wb, &b.aabb) {
        return false;
    }
    match a.sphere_verdict(pa, b, pb) {
        Verdict::Apart => false,
        Verdict::Hit => true,
        Verdict::Unknown => a.exact_with(&wa, b, &wb, axis),
    }
}

/// Whether shape `a` in frame `pa` intersects the world capsule `capsule`, given the squared
/// distance `d2` from `a`'s world bounding-sphere centre to the capsule's segment.
#[inline]
fn shape_intersects_capsule(a: &PlacedShape, pa: &Iso3, d2: f64, capsule: &Capsule) -> bool {
    let reach = a.radius + capsule.radius;
    if d2 > reach * reach {
        return false;
    }
    let (ca, cb) = (&capsule.segment.a, &capsule.segment.b);
    match &a.capsule {
        Some(s) => {
            let r = s.radius + capsule.radius;
            segments_distance_squared(&(pa * s.a), &(pa * s.b), ca, cb) <= r * r
        }
        None => {
            let placed = pa * a.origin;
            capsule_near_box(ca, cb, capsule.radius, &placed, &a.aabb)
                && match a.spheres.against_capsule(
                    &pa.inverse_transform_point(ca),
                    &pa.inverse_transform_point(cb),
                    capsule.radius,
                ) {
                    Verdict::Apart => return false,
                    Verdict::Hit => return true,
                    Verdict::Unknown => true,
                }
                && match &a.hull {
                    Some(hull) => exact_intersection(
                        &placed,
                        &*a.shape,
                        Some(hull),
                        &Iso3::identity(),
                        capsule,
                        None,
                        &mut Vec3::zeros(),
                    )
                    .unwrap_or(true),
                    None => exact(&placed, &*a.shape, &Iso3::identity(), capsule),
                }
        }
    }
}

/// The collision geometry of one link: its shapes, a sphere bounding all of them, a tree
/// over their bounding spheres and the conservative sphere model covering them
/// ([`super::spheres`]), in the link frame.
#[derive(Debug, Clone)]
pub(super) struct LinkGeometry {
    /// The shapes (shared: a clone of the geometry, as a motion's check takes, is cheap).
    pub(super) shapes: Arc<[PlacedShape]>,
    pub(super) centre: Point3,
    pub(super) radius: f64,
    /// The shapes' bounding spheres as a tree: the tests below visit only the shapes whose
    /// spheres can reach the other side.
    pub(super) tree: Arc<ShapeTree>,
    /// For a link of several convex polyhedra (a concave mesh's pieces), the convex hull of
    /// all their vertices: it holds every piece, so a pair of links whose bounds are apart is
    /// apart without a look at the pieces.
    pub(super) bound: Option<Arc<PlacedShape>>,
    pub(super) spheres: Arc<SphereSet>,
}

impl LinkGeometry {
    /// The geometry of a link with `shapes` (`(origin in the link frame, shape)`, capsules
    /// already merged: see [`super::capsules`]) covered by `covers` (one list of balls per
    /// shape, in the link frame), or `None` if it has no shape.
    pub(super) fn new(shapes: Vec<(Iso3, SharedShape)>, covers: &[Vec<CoverBall>]) -> Option<Self> {
        let shapes: Vec<PlacedShape> = shapes
            .into_iter()
            .zip(covers)
            .map(|((origin, shape), balls)| PlacedShape::with_cover(origin, shape, balls))
            .collect();
        let first = shapes.first()?;
        let mut sphere = BoundingSphere::new(first.centre, first.radius);
        for s in &shapes[1..] {
            sphere.merge(&BoundingSphere::new(s.centre, s.radius));
        }
        let balls: Vec<CoverBall> = covers.iter().flatten().copied().collect();
        let bounds: Vec<(Point3, f64)> = shapes.iter().map(|s| (s.centre, s.radius)).collect();
        let bound = pieces_bound(&shapes).map(Arc::new);
        Some(LinkGeometry {
            shapes: shapes.into(),
            bound,
            centre: sphere.center,
            radius: sphere.radius,
            tree: Arc::new(ShapeTree::new(&bounds)),
            spheres: Arc::new(SphereSet::new(&balls)),
        })
    }

    /// How many remembered separating axes a test of this link against `other` uses: one per
    /// pair of shapes, and one for the pair of bounds.
    pub(super) fn pair_axes(&self, other_shapes: usize) -> usize {
        self.shapes.len() * other_shapes + 1
    }

    /// Whether the bounds of this link at `pose` and of `other` at `other_pose` prove them
    /// apart (the links' spheres overlap already); `axis`: the bounds' remembered separating
    /// axis. A link without a bound is its only shape, or else it cannot prove anything.
    #[inline]
    pub(super) fn bounds_apart(
        &self,
        pose: &Iso3,
        other: &LinkGeometry,
        other_pose: &Iso3,
        axis: Option<&mut Vec3>,
    ) -> bool {
        if self.bound.is_none() && other.bound.is_none() {
            return false;
        }
        let (Some(a), Some(b)) = (self.outer(), other.outer()) else {
            return false;
        };
        // Their boxes, then the remembered axis first: either proves the bounds apart in a
        // few dozen products or two support points, where their balls (two dozen each)
        // cost hundreds of distances.
        let (wa, wb) = (pose * a.origin, other_pose * b.origin);
        if boxes_apart(&wa, &a.aabb, &wb, &b.aabb)
            || axis
                .as_ref()
                .is_some_and(|axis| a.axis_separates(&wa, b, &wb, axis))
        {
            return true;
        }
        // Then their spheres and the exact test, without their balls: bounds that touch
        // prove nothing, so the balls could only prove them apart, at a higher cost than GJK.
        let (ca, cb) = (pose * a.centre, other_pose * b.centre);
        !spheres_overlap(&ca, a.radius, &cb, b.radius) || !a.exact_with(&wa, b, &wb, axis)
    }

    /// One shape that holds all of this link's: its bound, or its only shape.
    pub(super) fn outer(&self) -> Option<&PlacedShape> {
        match (&self.bound, &*self.shapes) {
            (Some(bound), _) => Some(bound),
            (None, [only]) => Some(only),
            _ => None,
        }
    }

    /// World bounding-sphere centre of shape `s` of this link at `pose`, given the link's
    /// world centre `centre` (which it is, for a link of one shape).
    #[inline]
    pub(super) fn shape_centre(&self, s: &PlacedShape, pose: &Iso3, centre: &Point3) -> Point3 {
        if self.shapes.len() == 1 {
            *centre
        } else {
            pose * s.centre
        }
    }

    /// Whether this link at `pose` (world sphere centre `centre`) intersects link `other` at
    /// `other_pose` (centre `other_centre`). The link spheres are assumed to overlap already.
    /// `axes`: the remembered separating axes of the shape pairs (shape `i` of this link and
    /// `j` of `other` at `i * other.shapes.len() + j`, the bounds' pair last: see
    /// [`LinkGeometry::pair_axes`]), or empty.
    #[inline]
    pub(super) fn intersects(
        &self,
        pose: &Iso3,
        centre: &Point3,
        other: &LinkGeometry,
        other_pose: &Iso3,
        other_centre: &Point3,
        axes: &mut [Vec3],
    ) -> bool {
        let count = other.shapes.len();
        let bounds_axis = axes.get_mut(self.shapes.len() * count);
        if self.bounds_apart(pose, other, other_pose, bounds_axis) {
            return false;
        }
        self.tree.any_pair(pose, &other.tree, other_pose, |i, j| {
            let (a, b) = (&self.shapes[i], &other.shapes[j]);
            let ca = self.shape_centre(a, pose, centre);
            let cb = other.shape_centre(b, other_pose, other_centre);
            shapes_intersect(
                a,
                pose,
                &ca,
                b,
                other_pose,
                &cb,
                axes.get_mut(i * count + j),
            )
        })
    }

    /// Whether this link at `pose` (world sphere centre `centre`) intersects `shape` placed
    /// at `shape_pose` (world sphere centre `shape_centre`).
    #[inline]
    pub(super) fn intersects_shape(
        &self,
        pose: &Iso3,
        centre: &Point3,
        shape: &PlacedShape,
        shape_pose: &Iso3,
        shape_centre: &Point3,
    ) -> bool {
        if !spheres_overlap(centre, self.radius, shape_centre, shape.radius) {
            return false;
        }
        self.tree.any_near(
            pose,
            |c, r| spheres_overlap(c, r, shape_centre, shape.radius),
            |i| {
                let a = &self.shapes[i];
                let ca = self.shape_centre(a, pose, centre);
                shapes_intersect(a, pose, &ca, shape, shape_pose, shape_centre, None)
            },
        )
    }

    /// Whether this link at `pose` (world sphere centre `centre`) intersects the world
    /// `capsule`.
    #[inline]
    pub(super) fn intersects_capsule(
        &self,
        pose: &Iso3,
        centre: &Point3,
        capsule: &Capsule,
    ) -> bool {
        let (a, b) = (&capsule.segment.a, &capsule.segment.b);
        let d2 = segment_distance_squared(centre, a, b);
        let reach = self.radius + capsule.radius;
        if d2 > reach * reach {
            return false;
        }
        let single = self.shapes.len() == 1;
        self.tree.any_near(
            pose,
            |c, r| {
                let reach = r + capsule.radius;
                segment_distance_squared(c, a, b) <= reach * reach
            },
            |i| {
                let s = &self.shapes[i];
                let d2 = if single {
                    d2
                } else {
                    segment_distance_squared(&(pose * s.centre), a, b)
                };
                shape_intersects_capsule(s, pose, d2, capsule)
            },
        )
    }
}

/// The hull of all the vertices of `shapes` (at their origins), when there are several and
/// all are convex polyhedra, plain or round (a static link's pieces grown by the planning
/// margin): grown by the largest border, it holds every piece (a piece is its own hull grown
/// by its border, and its hull lies in the hull of all the vertices).
fn pieces_bound(shapes: &[PlacedShape]) -> Option<PlacedShape> {
    if shapes.len() < 2 {
        return None;
    }
    let mut points = Vec::new();
    let mut border: f64 = 0.0;
    for s in shapes {
        let (polyhedron, b) = match s.shape.as_typed_shape() {
            TypedShape::ConvexPolyhedron(p) => (p, 0.0),
            TypedShape::RoundConvexPolyhedron(round) => (&round.inner_shape, round.border_radius),
            _ => return None,
        };
        border = border.max(b);
        points.extend(polyhedron.points().iter().map(|p| s.origin * p));
    }
    let hull = if border > 0.0 {
        SharedShape::round_convex_hull(&points, border)?
    } else {
        SharedShape::convex_hull(&points)?
    };
    Some(PlacedShape::new(Iso3::identity(), hull))
}

/// A static obstacle with what its prefilter needs: the local box.
#[derive(Debug, Clone)]
pub(super) struct ObstacleGeometry {
    pub(super) obstacle: Obstacle,
    aabb: Aabb,
    placed: PlacedShape,
}

impl ObstacleGeometry {
    /// The obstacle's shape, with its covering balls, in the obstacle frame.
    pub(super) fn placed(&self) -> &PlacedShape {
        &self.placed
    }

    pub(super) fn new(obstacle: Obstacle) -> Self {
        let aabb = obstacle.shape.compute_local_aabb();
        let placed = PlacedShape::new(Iso3::identity(), obstacle.shape.clone());
        ObstacleGeometry {
            obstacle,
            aabb,
            placed,
        }
    }

    /// Whether `link` at `pose`, whose world sphere centre is `centre`, intersects the obstacle.
    /// `axes`: the remembered separating axes of the link's shapes against it, or empty.
    #[inline]
    pub(super) fn hits_link(
        &self,
        link: &LinkGeometry,
        pose: &Iso3,
        centre: &Point3,
        axes: &mut [Vec3],
    ) -> bool {
        let op = &self.obstacle.pose;
        if !sphere_near_box(centre, link.radius, op, &self.aabb) {
            return false;
        }
        link.tree.any_near(
            pose,
            |c, r| sphere_near_box(c, r, op, &self.aabb),
            |k| {
                let s = &link.shapes[k];
                let cs = link.shape_centre(s, pose, centre);
                let ws = pose * s.origin;
                (link.shapes.len() == 1 || sphere_near_box(&cs, s.radius, op, &self.aabb))
                    && match s.sphere_verdict(pose, &self.placed, op) {
                        Verdict::Apart => false,
                        Verdict::Hit => true,
                        Verdict::Unknown => s.exact_with(&ws, &self.placed, op, axes.get_mut(k)),
                    }
            },
        )
    }
}

/// Whether two spheres overlap (touching counts).
#[inline]
pub(super) fn spheres_overlap(a: &Point3, ra: f64, b: &Point3, rb: f64) -> bool {
    (a - b).norm_squared() <= (ra + rb) * (ra + rb)
}

/// Whether the sphere (world `centre`, `radius`) reaches the box `aabb` placed at `box_pose`.
#[inline]
pub(super) fn sphere_near_box(centre: &Point3, radius: f64, box_pose: &Iso3, aabb: &Aabb) -> bool {
    let p = box_pose.inverse_transform_point(centre);
    let mut d2 = 0.0;
    for i in 0..3 {
        let excess = (aabb.mins[i] - p[i]).max(p[i] - aabb.maxs[i]).max(0.0);
        d2 += excess * excess;
    }
    d2 <= radius * radius
}

/// How much farther apart (m) than their extents two boxes must be along an axis for
/// [`boxes_apart`], against rounding.
const BOX_GAP: f64 = 1e-9;

/// Whether the boxes `a` placed at `pa` and `b` at `pb` are apart: the separating-axis
/// test of two oriented boxes (their 3 + 3 face normals and 9 edge cross products), each
/// axis proving them apart only by more than [`BOX_GAP`]; the products' absolute values
/// are grown by 1e-12 so that a cross product of nearly parallel edges proves nothing.
#[inline]
pub(super) fn boxes_apart(pa: &Iso3, a: &Aabb, pb: &Iso3, b: &Aabb) -> bool {
    let ra = pa.rotation.to_rotation_matrix();
    let rb = pb.rotation.to_rotation_matrix();
    let r = ra.matrix().transpose() * rb.matrix();
    let abs = r.abs().add_scalar(1e-12);
    let t = ra.inverse_transform_vector(&(pb * b.center() - pa * a.center()));
    let (ea, eb) = (a.half_extents(), b.half_extents());
    for i in 0..3 {
        if t[i].abs() > ea[i] + eb.dot(&abs.row(i).transpose()) + BOX_GAP {
            return true;
        }
    }
    for j in 0..3 {
        if t.dot(&r.column(j)).abs() > ea.dot(&abs.column(j)) + eb[j] + BOX_GAP {
            return true;
        }
    }
    for i in 0..3 {
        let (i1, i2) = ((i + 1) % 3, (i + 2) % 3);
        for j in 0..3 {
            let (j1, j2) = ((j + 1) % 3, (j + 2) % 3);
            let reach_a = ea[i1] * abs[(i2, j)] + ea[i2] * abs[(i1, j)];
            let reach_b = eb[j1] * abs[(i, j2)] + eb[j2] * abs[(i, j1)];
            if (t[i2] * r[(i1, j)] - t[i1] * r[(i2, j)]).abs() > reach_a + reach_b + BOX_GAP {
                return true;
            }
        }
    }
    false
}

/// Whether the capsule of `radius` around the world segment `[a, b]` may reach the box `aabb`
/// placed at `box_pose`: the segment's box in the box frame, grown by `radius`, overlaps
/// `aabb`. Conservative: it holds whenever the capsule intersects the box.
#[inline]
fn capsule_near_box(a: &Point3, b: &Point3, radius: f64, box_pose: &Iso3, aabb: &Aabb) -> bool {
    let (pa, pb) = (
        box_pose.inverse_transform_point(a),
        box_pose.inverse_transform_point(b),
    );
    (0..3).all(|i| {
        pa[i].min(pb[i]) - radius <= aabb.maxs[i] && pa[i].max(pb[i]) + radius >= aabb.mins[i]
    })
}

/// parry's exact intersection test; shape pairs parry cannot test count as colliding, to stay
/// on the safe side (convex shapes, meshes and compounds are all supported).
#[inline]
pub(super) fn exact(pa: &Iso3, a: &dyn Shape, pb: &Iso3, b: &dyn Shape) -> bool {
    query::intersection_test(pa, a, pb, b).unwrap_or(true)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{UnitQuat, Vec3};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// A link of many convex pieces (as a concave mesh becomes) against another, through
    /// the tree and the bounds, gives parry's verdict over all pairs of pieces; the other's
    /// pieces are round (a static link's, grown by the planning margin), and so is its bound.
    #[test]
    fn links_of_many_pieces_agree_with_parry_over_all_pairs() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let piece = |rng: &mut ChaCha8Rng, x: f64, border: f64| {
            let points: Vec<Point3> = (0..12)
                .map(|_| {
                    Point3::new(
                        x + rng.random_range(-0.02..0.02),
                        rng.random_range(-0.02..0.02),
                        rng.random_range(-0.02..0.02),
                    )
                })
                .collect();
            let shape = if border > 0.0 {
                SharedShape::round_convex_hull(&points, border)
            } else {
                SharedShape::convex_hull(&points)
            };
            (Iso3::identity(), shape.expect("a hull"))
        };
        let link = |rng: &mut ChaCha8Rng, n: usize, border: f64| {
            let shapes: Vec<(Iso3, SharedShape)> = (0..n)
                .map(|k| piece(rng, 0.03 * k as f64, border))
                .collect();
            let covers: Vec<Vec<CoverBall>> = shapes.iter().map(|(o, s)| cover(&**s, o)).collect();
            (
                LinkGeometry::new(shapes.clone(), &covers).expect("shapes"),
                shapes,
            )
        };
        let (a, shapes_a) = link(&mut rng, 12, 0.0);
        let (b, shapes_b) = link(&mut rng, 5, 0.004);
        let round = |g: &LinkGeometry| {
            g.bound
                .as_ref()
                .and_then(|bound| bound.shape.as_round_convex_polyhedron())
                .map(|hull| hull.border_radius)
        };
        assert!(a.bound.is_some() && round(&a).is_none());
        assert_eq!(round(&b), Some(0.004));
        // The separating axes each test leaves, tried first by the next (as in a check).
        let mut axes = vec![Vec3::zeros(); a.pair_axes(b.shapes.len())];
        let (mut hits, mut misses) = (0, 0);
        for _ in 0..3000 {
            let axis = Vec3::new(rng.random(), rng.random(), rng.random()) * 6.0;
            let t = Vec3::new(
                rng.random_range(-0.1..0.45),
                rng.random_range(-0.08..0.08),
                rng.random_range(-0.08..0.08),
            );
            let pa = Iso3::identity();
            let pb = Iso3::from_parts(t.into(), UnitQuat::from_scaled_axis(axis));
            let (ca, cb) = (pa * a.centre, pb * b.centre);
            if !spheres_overlap(&ca, a.radius, &cb, b.radius) {
                continue;
            }
            let expected = shapes_a.iter().any(|(oa, sa)| {
                shapes_b
                    .iter()
                    .any(|(ob, sb)| exact(&(pa * oa), &**sa, &(pb * ob), &**sb))
            });
            assert_eq!(
                a.intersects(&pa, &ca, &b, &pb, &cb, &mut axes),
                expected,
                "at {pb:?}"
            );
            if expected {
                hits += 1;
            } else {
                misses += 1;
            }
        }
        assert!(hits > 200 && misses > 200, "{hits} hits, {misses} misses");
    }

    /// Two boxes proven apart never touch (parry), and most boxes apart are proven so.
    #[test]
    fn boxes_apart_only_when_parry_finds_them_apart() {
        let mut rng = ChaCha8Rng::seed_from_u64(12);
        let (mut proven, mut apart) = (0, 0);
        for _ in 0..20_000 {
            let mut placed = || {
                let h = Vec3::new(
                    rng.random_range(0.001..0.1),
                    rng.random_range(0.001..0.1),
                    rng.random_range(0.001..0.3),
                );
                let centre = Point3::new(
                    rng.random_range(-0.05..0.05),
                    rng.random_range(-0.05..0.05),
                    rng.random_range(-0.05..0.05),
                );
                let pose = Iso3::from_parts(
                    Vec3::new(
                        rng.random_range(-0.3..0.3),
                        rng.random_range(-0.3..0.3),
                        rng.random_range(-0.3..0.3),
                    )
                    .into(),
                    UnitQuat::from_scaled_axis(
                        Vec3::new(rng.random(), rng.random(), rng.random()) * 6.0,
                    ),
                );
                (
                    pose,
                    Aabb::new(centre - h, centre + h),
                    SharedShape::cuboid(h.x, h.y, h.z),
                )
            };
            let ((pa, a, sa), (pb, b, sb)) = (placed(), placed());
            let at = |pose: &Iso3, aabb: &Aabb| {
                pose * Iso3::translation(aabb.center().x, aabb.center().y, aabb.center().z)
            };
            let touching = exact(&at(&pa, &a), &*sa, &at(&pb, &b), &*sb);
            let got = boxes_apart(&pa, &a, &pb, &b);
            assert!(!(got && touching), "{a:?} at {pa:?}, {b:?} at {pb:?}");
            proven += usize::from(got);
            apart += usize::from(!touching);
        }
        assert!(
            apart > 2_000 && proven * 10 >= apart * 9,
            "{proven} of {apart} proven apart"
        );
    }

    /// The cheap rejections never change parry's verdict: random placements of cylinders,
    /// round cylinders, capsules, boxes and balls against each other and against a capsule
    /// (the cable), many of them touching.
    #[test]
    fn the_prefilters_agree_with_parry() {
        let shapes = [
            SharedShape::cylinder(0.1, 0.04),
            SharedShape::round_cylinder(0.1, 0.04, 0.005),
            SharedShape::capsule_y(0.08, 0.03),
            SharedShape::cuboid(0.05, 0.02, 0.07),
            SharedShape::ball(0.04),
        ];
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let pose = |rng: &mut ChaCha8Rng| {
            let axis = Vec3::new(rng.random(), rng.random(), rng.random()) - Vec3::repeat(0.5);
            Iso3::from_parts(
                Vec3::new(
                    rng.random_range(-0.06..0.06),
                    rng.random_range(-0.06..0.06),
                    rng.random_range(-0.06..0.06),
                )
                .into(),
                UnitQuat::from_scaled_axis(axis * 6.0),
            )
        };
        let (mut touching, mut apart) = (0, 0);
        for _ in 0..20_000 {
            let a = &shapes[rng.random_range(0..shapes.len())];
            let b = &shapes[rng.random_range(0..shapes.len())];
            let (origin_a, origin_b) = (pose(&mut rng), pose(&mut rng));
            let (pa, pb) = (pose(&mut rng), pose(&mut rng));
            let placed_a = PlacedShape::new(origin_a, a.clone());
            let placed_b = PlacedShape::new(origin_b, b.clone());
            let (wa, wb) = (pa * origin_a, pb * origin_b);
            let ca = pa * placed_a.centre;
            let cb = pb * placed_b.centre;
            let expected = exact(&wa, &**a, &wb, &**b);
            let got = shapes_intersect(&placed_a, &pa, &ca, &placed_b, &pb, &cb, None);
            assert_eq!(
                got,
                expected,
                "{:?} at {wa:?} against {:?} at {wb:?}",
                a.shape_type(),
                b.shape_type()
            );
            let cable = Capsule::new(
                pb * Point3::new(-0.3, 0.0, 0.0),
                pb * Point3::new(0.3, 0.0, 0.0),
                0.01,
            );
            let d2 = segment_distance_squared(&ca, &cable.segment.a, &cable.segment.b);
            let expected_cable = exact(&wa, &**a, &Iso3::identity(), &cable);
            assert_eq!(
                shape_intersects_capsule(&placed_a, &pa, d2, &cable),
                expected_cable,
                "{:?} at {wa:?} against the cable",
                a.shape_type()
            );
            if expected {
                touching += 1;
            } else {
                apart += 1;
            }
        }
        assert!(
            touching > 2_000 && apart > 2_000,
            "{touching} touching, {apart} apart"
        );
    }
}
