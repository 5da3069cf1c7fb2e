//! Conservative sphere models of the links: spheres that together cover every point of a
//! link's collision shapes (not only their vertices), each with an inner radius whose ball
//! lies inside the shapes; and the closed-form distances from a point to the primitives
//! (ball, box, capsule, cylinder, and their rounded forms).
//!
//! How a shape is covered, with the proof:
//! - a ball: itself;
//! - a capsule of radius r around a segment cut into n pieces of length s: balls of radius
//!   √(r² + s²/4) at the n + 1 cut points (a point of the capsule is within r of a point of
//!   the segment, perpendicular to it or at an end, and that point within s/2 of a cut);
//! - a cylinder or a box: cut across its longest axis into slabs; each slab's ball has the
//!   slab's centre and its half diagonal for radius;
//! - a convex hull: cut across the longest axis of its box into slabs; the part of the hull in
//!   a slab is the convex hull of the hull's vertices in the slab and of the points where
//!   its edges cross the slab's two planes, so the ball around those points covers it (a
//!   ball is convex);
//! - a rounded shape: the inner shape's balls grown by the border radius; a compound: its
//!   parts' balls; any other shape: parry's bounding sphere of it.
//!
//! Every radius is then grown by [`SLACK`] plus a relative 1e-9 against rounding; a contact
//! is proven only by an overlap deeper than [`HIT_DEPTH`]. A ball's
//! inner radius is the distance from its centre to the shape's surface when the centre is
//! inside (0 otherwise): two inner balls that overlap prove that the shapes intersect.

use super::fit::Polytope;
use crate::math::{Iso3, Point3, Vec3};
use parry3d_f64::shape::{ConvexPolyhedron, Shape, TypedShape};
use parry3d_f64::transformation::convex_hull;

/// Absolute growth (m) of every covering radius, against rounding: pairs nearer than this
/// always go to the exact test.
pub const SLACK: f64 = 1e-7;

/// How deep (m) two inner balls (or an inner ball and a shape) must overlap to prove a
/// contact: exact tests may call shallower overlaps apart.
pub const HIT_DEPTH: f64 = 1e-7;

/// Most balls one shape is cut into along its longest axis.
const MAX_SLABS: usize = 8;

/// One covering ball in a link's (or shape's) frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoverBall {
    /// Centre.
    pub centre: Point3,
    /// Radius: the ball covers its part of the shape.
    pub radius: f64,
    /// Radius of a ball around the same centre inside the shape (0 when none).
    pub inner: f64,
}

/// The covering balls of `shape` placed at `origin`.
pub fn cover(shape: &dyn Shape, origin: &Iso3) -> Vec<CoverBall> {
    let mut balls = Vec::new();
    cover_into(shape, origin, 0.0, &mut balls);
    if balls.is_empty() {
        // (A compound of no parts.) An empty set would prove every pair apart.
        balls.push(bounding_ball(shape, origin, 0.0));
    }
    for b in &mut balls {
        b.radius = b.radius * (1.0 + 1e-9) + SLACK;
    }
    balls
}

fn cover_into(shape: &dyn Shape, origin: &Iso3, border: f64, out: &mut Vec<CoverBall>) {
    let at = |p: Point3| origin * p;
    match shape.as_typed_shape() {
        TypedShape::Ball(b) => out.push(CoverBall {
            centre: at(Point3::origin()),
            radius: b.radius + border,
            inner: b.radius + border,
        }),
        TypedShape::Capsule(c) => {
            let (a, b, r) = (c.segment.a, c.segment.b, c.radius + border);
            let length = (b - a).norm();
            let n = ((length / r).ceil() as usize).clamp(1, MAX_SLABS);
            let s = length / n as f64;
            let radius = (r * r + s * s / 4.0).sqrt();
            for k in 0..=n {
                let t = k as f64 / n as f64;
                out.push(CoverBall {
                    centre: at(a + (b - a) * t),
                    radius,
                    inner: r,
                });
            }
        }
        TypedShape::Cylinder(c) => {
            cylinder(c.half_height, c.radius, border, origin, out);
        }
        TypedShape::RoundCylinder(c) => cylinder(
            c.inner_shape.half_height,
            c.inner_shape.radius,
            border + c.border_radius,
            origin,
            out,
        ),
        TypedShape::Cuboid(c) => cuboid(&c.half_extents, border, origin, out),
        TypedShape::RoundCuboid(c) => cuboid(
            &c.inner_shape.half_extents,
            border + c.border_radius,
            origin,
            out,
        ),
        TypedShape::ConvexPolyhedron(h) => hull(h, border, origin, out),
        TypedShape::RoundConvexPolyhedron(h) => {
            hull(&h.inner_shape, border + h.border_radius, origin, out)
        }
        TypedShape::Compound(c) => {
            for (pose, part) in c.shapes() {
                cover_into(&**part, &(origin * pose), border, out);
            }
        }
        _ => out.push(bounding_ball(shape, origin, border)),
    }
}

/// parry's bounding sphere of `shape` placed at `origin`, grown by `border`, as one ball with
/// no inner ball.
fn bounding_ball(shape: &dyn Shape, origin: &Iso3, border: f64) -> CoverBall {
    let sphere = shape.compute_bounding_sphere(origin);
    CoverBall {
        centre: sphere.center,
        radius: sphere.radius + border,
        inner: 0.0,
    }
}

/// Number of slabs for a shape `length` long and about `width` across.
fn slab_count(length: f64, width: f64) -> usize {
    if width > 0.0 {
        ((length / width).ceil() as usize).clamp(1, MAX_SLABS)
    } else {
        MAX_SLABS
    }
}

/// A cylinder along y (parry's), grown by `border`.
fn cylinder(half_height: f64, radius: f64, border: f64, origin: &Iso3, out: &mut Vec<CoverBall>) {
    let n = slab_count(2.0 * half_height, radius);
    let t = 2.0 * half_height / n as f64;
    let cover_radius = (radius * radius + t * t / 4.0).sqrt() + border;
    for k in 0..n {
        let y = -half_height + t * (k as f64 + 0.5);
        let to_end = half_height - y.abs();
        out.push(CoverBall {
            centre: origin * Point3::new(0.0, y, 0.0),
            radius: cover_radius,
            inner: radius.min(to_end) + border,
        });
    }
}

/// A box of half extents `h`, grown by `border`.
fn cuboid(h: &Vec3, border: f64, origin: &Iso3, out: &mut Vec<CoverBall>) {
    let long = h.imax();
    let width = (0..3)
        .filter(|&i| i != long)
        .map(|i| h[i])
        .fold(0.0, f64::max);
    let n = slab_count(2.0 * h[long], 2.0 * width);
    let t = 2.0 * h[long] / n as f64;
    let mut half = *h;
    half[long] = t / 2.0;
    let cover_radius = half.norm() + border;
    let smallest = h.min();
    for k in 0..n {
        let mut centre = Point3::origin();
        centre[long] = -h[long] + t * (k as f64 + 0.5);
        let to_end = h[long] - centre[long].abs();
        out.push(CoverBall {
            centre: origin * centre,
            radius: cover_radius,
            inner: smallest.min(to_end) + border,
        });
    }
}

/// A convex hull, grown by `border`.
fn hull(h: &ConvexPolyhedron, border: f64, origin: &Iso3, out: &mut Vec<CoverBall>) {
    // Its triangles, from parry's hull of its vertices (the faces parry merged may be
    // slightly out of plane).
    let (points, triangles) = convex_hull(h.points());
    match Polytope::from_triangles(&points, &triangles) {
        Some(p) => polytope(&p, border, origin, out),
        None => out.push(bounding_ball(h, origin, border)),
    }
}

/// The balls fitted to `p` ([`super::fit`]), grown by `border`.
fn polytope(p: &Polytope, border: f64, origin: &Iso3, out: &mut Vec<CoverBall>) {
    out.extend(p.cover().into_iter().map(|b| CoverBall {
        centre: origin * b.centre,
        radius: b.radius + border,
        inner: b.depth + border,
    }));
}

/// A shape with a closed-form distance from a point, in its own frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Primitive {
    /// A ball of this radius.
    Ball(f64),
    /// A box of these half extents, grown by a border radius.
    Cuboid(Vec3, f64),
    /// The points within `radius` of the segment `a`–`b`.
    Capsule {
        /// One end of the axis.
        a: Point3,
        /// The other end.
        b: Point3,
        /// Radius.
        radius: f64,
    },
    /// A cylinder along y (half height, radius), grown by a border radius.
    Cylinder(f64, f64, f64),
}

impl Primitive {
    /// The closed form of `shape`, `None` for other kinds.
    pub fn of(shape: &dyn Shape) -> Option<Self> {
        Some(match shape.as_typed_shape() {
            TypedShape::Ball(b) => Primitive::Ball(b.radius),
            TypedShape::Cuboid(c) => Primitive::Cuboid(c.half_extents, 0.0),
            TypedShape::RoundCuboid(c) => {
                Primitive::Cuboid(c.inner_shape.half_extents, c.border_radius)
            }
            TypedShape::Capsule(c) => Primitive::Capsule {
                a: c.segment.a,
                b: c.segment.b,
                radius: c.radius,
            },
            TypedShape::Cylinder(c) => Primitive::Cylinder(c.half_height, c.radius, 0.0),
            TypedShape::RoundCylinder(c) => Primitive::Cylinder(
                c.inner_shape.half_height,
                c.inner_shape.radius,
                c.border_radius,
            ),
            _ => return None,
        })
    }

    /// Centre and radius of a ball around the shape, in its frame.
    pub fn bounding_ball(&self) -> (Point3, f64) {
        match *self {
            Primitive::Ball(r) => (Point3::origin(), r),
            Primitive::Cuboid(h, border) => (Point3::origin(), h.norm() + border),
            Primitive::Capsule { a, b, radius } => {
                (nalgebra::center(&a, &b), (b - a).norm() / 2.0 + radius)
            }
            Primitive::Cylinder(half_height, radius, border) => (
                Point3::origin(),
                (half_height * half_height + radius * radius).sqrt() + border,
            ),
        }
    }

    /// Distance (m) from `p` (in the shape's frame) to the shape; 0 inside. NaN in, NaN out.
    #[inline]
    pub fn distance(&self, p: &Point3) -> f64 {
        match *self {
            Primitive::Ball(r) => (p.coords.norm() - r).max(0.0),
            Primitive::Cuboid(h, border) => {
                let e = (p.coords.abs() - h).sup(&Vec3::zeros());
                (e.norm() - border).max(0.0)
            }
            Primitive::Capsule { a, b, radius } => {
                (super::distance::segment_distance_squared(p, &a, &b).sqrt() - radius).max(0.0)
            }
            Primitive::Cylinder(half_height, radius, border) => {
                let radial = (p.x * p.x + p.z * p.z).sqrt();
                let dr = (radial - radius).max(0.0);
                let dy = (p.y.abs() - half_height).max(0.0);
                ((dr * dr + dy * dy).sqrt() - border).max(0.0)
            }
        }
    }
}

/// What the spheres of two bodies prove about them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// No covering ball of one reaches one of the other: they are apart.
    Apart,
    /// Two inner balls overlap: they intersect.
    Hit,
    /// Neither: an exact test decides.
    Unknown,
}

/// A link's covering balls as structure of arrays, in the link frame (or, once placed, in
/// the world), with a ball around all of them.
#[derive(Debug, Clone, Default)]
pub struct SphereSet {
    x: Vec<f64>,
    y: Vec<f64>,
    z: Vec<f64>,
    r: Vec<f64>,
    inner: Vec<f64>,
    /// Centre and radius of a ball around all the balls.
    bound_centre: Point3,
    bound_radius: f64,
}

/// Sets of at most this many balls are culled by a bit mask (larger ones are not culled).
const MASKED: usize = 64;

impl SphereSet {
    /// The set of `balls`.
    pub fn new(balls: &[CoverBall]) -> Self {
        let (lo, hi) = balls.iter().fold(
            (Vec3::repeat(f64::INFINITY), Vec3::repeat(f64::NEG_INFINITY)),
            |(lo, hi), b| (lo.inf(&b.centre.coords), hi.sup(&b.centre.coords)),
        );
        let bound_centre = if balls.is_empty() {
            Point3::origin()
        } else {
            Point3::from((lo + hi) / 2.0)
        };
        // A NaN centre or radius makes the bound NaN: then nothing is culled.
        let bound_radius = balls
            .iter()
            .map(|b| (b.centre - bound_centre).norm() + b.radius)
            .fold(0.0, |m: f64, d| {
                if m.is_nan() || d.is_nan() {
                    f64::NAN
                } else {
                    m.max(d)
                }
            });
        SphereSet {
            x: balls.iter().map(|b| b.centre.x).collect(),
            y: balls.iter().map(|b| b.centre.y).collect(),
            z: balls.iter().map(|b| b.centre.z).collect(),
            r: balls.iter().map(|b| b.radius).collect(),
            inner: balls.iter().map(|b| b.inner).collect(),
            bound_centre,
            bound_radius: bound_radius * (1.0 + 1e-12),
        }
    }

    /// Number of balls.
    pub fn len(&self) -> usize {
        self.r.len()
    }

    /// Whether there is no ball.
    pub fn is_empty(&self) -> bool {
        self.r.is_empty()
    }

    /// Ball `i`.
    pub fn ball(&self, i: usize) -> CoverBall {
        CoverBall {
            centre: Point3::new(self.x[i], self.y[i], self.z[i]),
            radius: self.r[i],
            inner: self.inner[i],
        }
    }

    // `!(d > reach)`: a NaN distance is near, never apart.
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    /// The balls that may reach a ball of `radius` at `centre` (this set's frame), as a bit
    /// mask; every bit for a set of more than [`MASKED`] balls.
    #[inline]
    fn near_mask(&self, centre: &Point3, radius: f64) -> u64 {
        if self.len() > MASKED {
            return u64::MAX;
        }
        let mut mask = 0u64;
        for i in 0..self.len() {
            let (dx, dy, dz) = (
                self.x[i] - centre.x,
                self.y[i] - centre.y,
                self.z[i] - centre.z,
            );
            let reach = self.r[i] + radius;
            let near = !(dx * dx + dy * dy + dz * dz > reach * reach);
            mask |= u64::from(near) << i;
        }
        mask
    }

    /// The indices of the balls in `mask` (all of them beyond [`MASKED`] balls).
    #[inline]
    fn masked(&self, mask: u64) -> impl Iterator<Item = usize> + '_ {
        let all = self.len() > MASKED;
        let mut bits = mask;
        let mut next = 0;
        std::iter::from_fn(move || {
            if all {
                next += 1;
                return (next <= self.len()).then_some(next - 1);
            }
            (bits != 0).then(|| {
                let i = bits.trailing_zeros() as usize;
                bits &= bits - 1;
                i
            })
        })
    }

    // `!(d > reach)`: a NaN distance is near, never apart.
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    /// What the balls of `self` and those of `other` prove, with `other`'s frame placed at
    /// `other_to_self` in this set's frame. Each set's balls are first culled by the other's
    /// bounding ball.
    #[inline]
    pub fn against(&self, other: &SphereSet, other_to_self: &Iso3) -> Verdict {
        let mine = self.near_mask(&(other_to_self * other.bound_centre), other.bound_radius);
        if mine == 0 {
            return Verdict::Apart;
        }
        let theirs = other.near_mask(
            &other_to_self.inverse_transform_point(&self.bound_centre),
            self.bound_radius,
        );
        let m = other_to_self.rotation.to_rotation_matrix();
        let m = m.matrix();
        let t = &other_to_self.translation.vector;
        let mut near = false;
        for j in other.masked(theirs) {
            let (x, y, z) = (other.x[j], other.y[j], other.z[j]);
            let cx = m[(0, 0)] * x + m[(0, 1)] * y + m[(0, 2)] * z + t.x;
            let cy = m[(1, 0)] * x + m[(1, 1)] * y + m[(1, 2)] * z + t.y;
            let cz = m[(2, 0)] * x + m[(2, 1)] * y + m[(2, 2)] * z + t.z;
            let (r, ri) = (other.r[j], other.inner[j]);
            for i in self.masked(mine) {
                let (dx, dy, dz) = (self.x[i] - cx, self.y[i] - cy, self.z[i] - cz);
                let d2 = dx * dx + dy * dy + dz * dz;
                let core = ri + self.inner[i] - HIT_DEPTH;
                if ri > 0.0 && self.inner[i] > 0.0 && core > 0.0 && d2 < core * core {
                    return Verdict::Hit;
                }
                let reach = r + self.r[i];
                near |= !(d2 > reach * reach);
            }
        }
        if near {
            Verdict::Unknown
        } else {
            Verdict::Apart
        }
    }

    // `!(d > radius)`: a NaN distance is near, never apart.
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    /// What the balls prove against `primitive` placed at `pose`. The balls are first culled
    /// by the primitive's bounding ball.
    #[inline]
    pub fn against_primitive(&self, primitive: &Primitive, pose: &Iso3) -> Verdict {
        let (centre, radius) = primitive.bounding_ball();
        let mask = self.near_mask(&(pose * centre), radius);
        let mut near = false;
        for i in self.masked(mask) {
            let p = pose.inverse_transform_point(&Point3::new(self.x[i], self.y[i], self.z[i]));
            let d = primitive.distance(&p);
            if d < self.inner[i] - HIT_DEPTH {
                return Verdict::Hit;
            }
            near |= !(d > self.r[i]);
        }
        if near {
            Verdict::Unknown
        } else {
            Verdict::Apart
        }
    }

    /// What the balls prove against the capsule of `radius` around the segment `a`–`b`.
    #[inline]
    pub fn against_capsule(&self, a: &Point3, b: &Point3, radius: f64) -> Verdict {
        let capsule = Primitive::Capsule {
            a: *a,
            b: *b,
            radius,
        };
        self.against_primitive(&capsule, &Iso3::identity())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::UnitQuat;
    use parry3d_f64::shape::SharedShape;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Every point inside `shape` (sampled in its box, kept if inside, and its vertices for a
    /// hull) is inside some covering ball; every inner ball is inside the shape.
    fn assert_covers(shape: &SharedShape) {
        let origin = Iso3::from_parts(
            Vec3::new(0.1, -0.2, 0.3).into(),
            UnitQuat::from_euler_angles(0.3, -1.1, 0.7),
        );
        let balls = cover(&**shape, &origin);
        assert!(!balls.is_empty());
        let aabb = shape.compute_local_aabb();
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let mut inside = 0;
        for _ in 0..20_000 {
            let p = Point3::new(
                rng.random_range(aabb.mins.x..=aabb.maxs.x),
                rng.random_range(aabb.mins.y..=aabb.maxs.y),
                rng.random_range(aabb.mins.z..=aabb.maxs.z),
            );
            if shape.contains_local_point(&p) {
                inside += 1;
                let w = origin * p;
                assert!(
                    balls.iter().any(|b| (w - b.centre).norm() <= b.radius),
                    "{:?}: {p:?} uncovered",
                    shape.shape_type()
                );
            }
        }
        assert!(inside > 1000, "{inside} samples inside");
        // (A ball's inner ball is the ball itself; its centre has no surface projection.
        // parry projects points inside a round shape onto themselves: use the inner shape.)
        let (core, border) = core_of(&**shape);
        for b in balls
            .iter()
            .filter(|b| b.inner > 0.0 && shape.as_ball().is_none())
        {
            let local = origin.inverse_transform_point(&b.centre);
            let projection = core.project_local_point(&local, false);
            let depth = if projection.is_inside {
                (projection.point - local).norm() + border
            } else {
                border - (projection.point - local).norm()
            };
            assert!(
                b.inner <= depth + 1e-9,
                "{:?}: inner {} > {depth}",
                shape.shape_type(),
                b.inner
            );
        }
    }

    /// The inner shape and border radius of a round shape; the shape and 0 otherwise.
    fn core_of(shape: &dyn Shape) -> (&dyn Shape, f64) {
        match shape.as_typed_shape() {
            TypedShape::RoundCylinder(c) => (&c.inner_shape, c.border_radius),
            TypedShape::RoundCuboid(c) => (&c.inner_shape, c.border_radius),
            TypedShape::RoundConvexPolyhedron(c) => (&c.inner_shape, c.border_radius),
            _ => (shape, 0.0),
        }
    }

    #[test]
    fn the_balls_cover_every_primitive() {
        for shape in [
            SharedShape::ball(0.05),
            SharedShape::capsule_z(0.12, 0.03),
            SharedShape::cylinder(0.0725, 0.0455),
            SharedShape::cylinder(0.01, 0.064),
            SharedShape::round_cylinder(0.05, 0.03, 0.005),
            SharedShape::cuboid(0.01, 0.01, 0.0225),
            SharedShape::cuboid(0.4, 0.3, 0.02),
            SharedShape::round_cuboid(0.1, 0.02, 0.05, 0.005),
        ] {
            assert_covers(&shape);
        }
    }

    #[test]
    fn the_balls_cover_a_hull_not_only_its_vertices() {
        // A long, twisted hull: the slabs' crossing points matter.
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let cloud: Vec<Point3> = (0..300)
            .map(|_| {
                let z: f64 = rng.random_range(-0.2..0.2);
                let a = z * 4.0;
                let (u, v): (f64, f64) =
                    (rng.random_range(-0.05..0.05), rng.random_range(-0.02..0.02));
                Point3::new(u * a.cos() - v * a.sin(), u * a.sin() + v * a.cos(), z)
            })
            .collect();
        let hull = SharedShape::convex_hull(&cloud).expect("hull");
        assert_covers(&hull);
        assert_covers(&SharedShape::round_convex_hull(&cloud, 0.01).expect("round hull"));
    }

    #[test]
    fn closed_form_distances_match_parry() {
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        for shape in [
            SharedShape::ball(0.05),
            SharedShape::capsule_y(0.1, 0.03),
            SharedShape::cylinder(0.07, 0.04),
            SharedShape::round_cylinder(0.07, 0.04, 0.01),
            SharedShape::cuboid(0.05, 0.02, 0.1),
            SharedShape::round_cuboid(0.05, 0.02, 0.1, 0.01),
        ] {
            let primitive = Primitive::of(&*shape).expect("closed form");
            for _ in 0..2000 {
                let p = Point3::new(
                    rng.random_range(-0.2..0.2),
                    rng.random_range(-0.2..0.2),
                    rng.random_range(-0.2..0.2),
                );
                let (core, border) = core_of(&*shape);
                let expected = (core.distance_to_local_point(&p, true) - border).max(0.0);
                let got = primitive.distance(&p);
                assert!(
                    (got - expected).abs() < 1e-9,
                    "{:?} at {p:?}: {got} vs {expected}",
                    shape.shape_type()
                );
            }
        }
    }

    #[test]
    fn nan_is_never_apart() {
        let set = SphereSet::new(&[CoverBall {
            centre: Point3::new(f64::NAN, 0.0, 0.0),
            radius: 0.1,
            inner: 0.0,
        }]);
        let far = SphereSet::new(&[CoverBall {
            centre: Point3::new(10.0, 0.0, 0.0),
            radius: 0.1,
            inner: 0.0,
        }]);
        assert_eq!(set.against(&far, &Iso3::identity()), Verdict::Unknown);
        assert_eq!(
            set.against_primitive(&Primitive::Ball(0.1), &Iso3::translation(10.0, 0.0, 0.0)),
            Verdict::Unknown
        );
    }
}
