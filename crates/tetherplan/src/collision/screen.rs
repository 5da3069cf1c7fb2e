//! [`Screen`]: the states of one motion checked several at once by the bodies' covering
//! balls ([`super::spheres`]), in SIMD lanes ([`Lanes`]: `f64` for one state, `wide`'s
//! `f64x4` for four), so that the exact tests run only where the balls cannot clear a state.
//!
//! A screen is built once per motion. It holds the moving joints as a program of rigid
//! transforms (forward kinematics in lanes), the covering balls of every body it tests in
//! structure-of-arrays form (in the frame of the moving link that carries the body, or in the
//! world for what does not move), the closed forms ([`Primitive`]) of the obstacles and of the
//! resting tool, the cable and a cone (the tether's θ bound), and one entry per test of the
//! exact check, in that check's order. A run over [`Lanes::WIDTH`] states tells, per test,
//! the states it does not clear.
//!
//! A test clears a state when every covering ball of one body is farther than the sum of the
//! radii plus [`SCREEN_MARGIN`] from every covering ball of the other (or, against closed
//! forms and the cable, farther than its radius plus the margin from each part). Why the
//! exact check then finds no contact either:
//! - the balls are those the exact tests start from (the links' sphere models, the
//!   obstacles' and the tool's covers), and those tests call a pair apart on the same
//!   comparison: the balls of one body against the other's balls or closed forms. Balls
//!   apart by the margin are apart there too (the lanes' transforms and theirs differ by
//!   rounding, ~1e-15 m, far below the margin), and the closed forms lie inside their own
//!   body's balls, so a ball apart from those balls by the margin is apart from them;
//! - a link of more than 16 shapes (a concave mesh's convex pieces) is tested against
//!   another link with an outer shape (the hull of all a link's pieces, or its only shape)
//!   by the two outer shapes' balls, grouped a few at a time (the groups only cull): the
//!   exact test of two such links tests those outer shapes first (its bounds' test) and
//!   calls the pair apart when they are, the outer shapes holding every shape of their
//!   links. Against anything else such a link is left to the exact tests;
//! - what the exact check tests without balls (two capsules' segments, the outer shapes of
//!   two links of pieces by GJK, the held tool against an obstacle by parry) is then apart
//!   by at least the margin, which those exact computations resolve; pairs parry cannot test
//!   are never cleared.
//!
//! A state the screen does not clear goes to the exact tests that it did not clear, unless
//! the screen proves it invalid: the cone, which it decides both ways when the state is clear
//! of the bound by a relative 1e-9, and a contact with a body in closed form (a still link's
//! or an obstacle's parts, the resting tool), where an inner ball of the other body (a ball
//! inside it) reaches into a part by more than [`HIT_DEPTH`] plus the margin. The exact test
//! of that pair compares the same inner balls and closed forms and finds the overlap, or,
//! testing the pair the other way round, runs an exact test on two shapes that overlap by
//! more than the margin; the tests before either reject only shapes apart. Values that are
//! not finite or beyond ±1e4 are never screened.

use super::geometry::{LinkGeometry, PlacedShape};
use super::model::{CollisionModel, MovingShape};
use super::spheres::{CoverBall, Primitive, SphereSet, HIT_DEPTH};
use crate::math::{Iso3, Point3, Vec3};
use crate::robot::{JointKind, Robot};
use parry3d_f64::query;
use std::ops::{Add, Div, Mul, Sub};
use wide::{f64x4, CmpGt};

/// How much farther apart (m) than the sum of their radii two balls must be for a test to
/// clear a state: far above the rounding of the lanes' transforms against the exact
/// check's, and above the errors of parry's exact tests.
pub const SCREEN_MARGIN: f64 = 1e-5;

/// Joint values beyond this (rad or m), or not finite, send the state to the exact check.
const GUARD: f64 = 1e4;

/// How far (relative) a cone's state must be from its bound to be decided by the screen.
const CONE_SLACK: f64 = 1e-9;

/// The number type a screen runs on: one value per state, [`Lanes::WIDTH`] states at once.
/// Lane masks are bytes, bit `i` for lane `i`.
pub trait Lanes:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self>
{
    /// Number of states in one value (at most 8).
    const WIDTH: usize;
    /// `v` in every lane.
    fn splat(v: f64) -> Self;
    /// Lane `i` set to `f(i)`.
    fn from_fn(f: impl FnMut(usize) -> f64) -> Self;
    /// Square root, per lane.
    fn sqrt(self) -> Self;
    /// Sine and cosine, per lane.
    fn sin_cos(self) -> (Self, Self);
    /// [`Lanes::sin_cos`] of each of `values` into `out` (as long as `values`).
    fn sin_cos_each(values: &[Self], out: &mut [(Self, Self)]) {
        for (v, o) in values.iter().zip(out) {
            *o = v.sin_cos();
        }
    }
    /// The larger value, per lane (either one when one is NaN).
    fn max(self, other: Self) -> Self;
    /// The smaller value, per lane (either one when one is NaN).
    fn min(self, other: Self) -> Self;
    /// Absolute value, per lane.
    fn abs(self) -> Self;
    /// Mask of the lanes where `self > other` (not where either is NaN).
    fn gt(self, other: Self) -> u8;
}

impl Lanes for f64 {
    const WIDTH: usize = 1;
    #[inline]
    fn splat(v: f64) -> Self {
        v
    }
    #[inline]
    fn from_fn(mut f: impl FnMut(usize) -> f64) -> Self {
        f(0)
    }
    #[inline]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline]
    fn sin_cos(self) -> (Self, Self) {
        f64::sin_cos(self)
    }
    /// Four values at a time in `f64x4`.
    fn sin_cos_each(values: &[Self], out: &mut [(Self, Self)]) {
        for (v, o) in values.chunks(4).zip(out.chunks_mut(4)) {
            let lanes = f64x4::from_fn(|i| v.get(i).copied().unwrap_or(0.0));
            let (s, c) = lanes.sin_cos();
            let (s, c) = (s.to_array(), c.to_array());
            for (i, o) in o.iter_mut().enumerate() {
                *o = (s[i], c[i]);
            }
        }
    }
    #[inline]
    fn max(self, other: Self) -> Self {
        f64::max(self, other)
    }
    #[inline]
    fn min(self, other: Self) -> Self {
        f64::min(self, other)
    }
    #[inline]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline]
    fn gt(self, other: Self) -> u8 {
        u8::from(self > other)
    }
}

impl Lanes for f64x4 {
    const WIDTH: usize = 4;
    #[inline]
    fn splat(v: f64) -> Self {
        f64x4::splat(v)
    }
    #[inline]
    fn from_fn(mut f: impl FnMut(usize) -> f64) -> Self {
        f64x4::new([f(0), f(1), f(2), f(3)])
    }
    #[inline]
    fn sqrt(self) -> Self {
        f64x4::sqrt(self)
    }
    #[inline]
    fn sin_cos(self) -> (Self, Self) {
        f64x4::sin_cos(self)
    }
    #[inline]
    fn max(self, other: Self) -> Self {
        self.fast_max(other)
    }
    #[inline]
    fn min(self, other: Self) -> Self {
        self.fast_min(other)
    }
    #[inline]
    fn abs(self) -> Self {
        f64x4::abs(self)
    }
    #[inline]
    fn gt(self, other: Self) -> u8 {
        // Four lanes: the mask fits the low four bits.
        (self.cmp_gt(other).move_mask() & 0b1111) as u8
    }
}

/// A row-major 3×3 matrix.
type M3 = [f64; 9];
/// A point or vector.
type V3 = [f64; 3];

fn m3_of(iso: &Iso3) -> (M3, V3) {
    let r = iso.rotation.to_rotation_matrix();
    let m = r.matrix();
    let t = iso.translation.vector;
    (
        [
            m[(0, 0)],
            m[(0, 1)],
            m[(0, 2)],
            m[(1, 0)],
            m[(1, 1)],
            m[(1, 2)],
            m[(2, 0)],
            m[(2, 1)],
            m[(2, 2)],
        ],
        [t.x, t.y, t.z],
    )
}

fn v3(p: &Point3) -> V3 {
    [p.x, p.y, p.z]
}

fn mat_mul(a: &M3, b: &M3) -> M3 {
    let mut out = [0.0; 9];
    for i in 0..3 {
        for j in 0..3 {
            out[3 * i + j] = (0..3).map(|k| a[3 * i + k] * b[3 * k + j]).sum();
        }
    }
    out
}

fn mat_vec(a: &M3, v: &V3) -> V3 {
    [
        a[0] * v[0] + a[1] * v[1] + a[2] * v[2],
        a[3] * v[0] + a[4] * v[1] + a[5] * v[2],
        a[6] * v[0] + a[7] * v[1] + a[8] * v[2],
    ]
}

/// A rigid transform per lane: `world = r · local + t`.
#[derive(Debug, Clone, Copy)]
struct Frame<L> {
    r: [L; 9],
    t: [L; 3],
}

impl<L: Lanes> Frame<L> {
    #[inline]
    fn splat(r: &M3, t: &V3) -> Self {
        Frame {
            r: r.map(L::splat),
            t: t.map(L::splat),
        }
    }

    /// The transform of a constant point.
    #[inline]
    fn point(&self, p: &V3) -> [L; 3] {
        let r = &self.r;
        let (x, y, z) = (L::splat(p[0]), L::splat(p[1]), L::splat(p[2]));
        [
            r[0] * x + r[1] * y + r[2] * z + self.t[0],
            r[3] * x + r[4] * y + r[5] * z + self.t[1],
            r[6] * x + r[7] * y + r[8] * z + self.t[2],
        ]
    }

    /// The rotation of a constant vector.
    #[inline]
    fn vector(&self, v: &V3) -> [L; 3] {
        let r = &self.r;
        let (x, y, z) = (L::splat(v[0]), L::splat(v[1]), L::splat(v[2]));
        [
            r[0] * x + r[1] * y + r[2] * z,
            r[3] * x + r[4] * y + r[5] * z,
            r[6] * x + r[7] * y + r[8] * z,
        ]
    }

    /// This transform followed (on the local side) by `(r, t)`.
    #[inline]
    fn then(&self, r: &[L; 9], t: &[L; 3]) -> Self {
        let a = &self.r;
        let mut out = [L::splat(0.0); 9];
        for i in 0..3 {
            for j in 0..3 {
                out[3 * i + j] =
                    a[3 * i] * r[j] + a[3 * i + 1] * r[3 + j] + a[3 * i + 2] * r[6 + j];
            }
        }
        let tt = [
            a[0] * t[0] + a[1] * t[1] + a[2] * t[2] + self.t[0],
            a[3] * t[0] + a[4] * t[1] + a[5] * t[2] + self.t[1],
            a[6] * t[0] + a[7] * t[1] + a[8] * t[2] + self.t[2],
        ];
        Frame { r: out, t: tt }
    }
}

#[inline]
fn splat3<L: Lanes>(v: &V3) -> [L; 3] {
    v.map(L::splat)
}

#[inline]
fn sub3<L: Lanes>(a: &[L; 3], b: &[L; 3]) -> [L; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

#[inline]
fn dot3<L: Lanes>(a: &[L; 3], b: &[L; 3]) -> L {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline]
fn dist2<L: Lanes>(a: &[L; 3], b: &[L; 3]) -> L {
    let d = sub3(a, b);
    dot3(&d, &d)
}

/// Mask of the lanes where `d2 > reach²` does not hold: near (or NaN).
#[inline]
fn near<L: Lanes>(d2: L, reach: f64) -> u8 {
    !d2.gt(L::splat(reach * reach))
}

/// Squared distance from `p` to the segment from `a` along `ab` (`inv` = 1 / |ab|²).
#[inline]
fn segment_d2<L: Lanes>(p: &[L; 3], a: &[L; 3], ab: &[L; 3], inv: L) -> L {
    let ap = sub3(p, a);
    let t = (dot3(&ap, ab) * inv).max(L::splat(0.0)).min(L::splat(1.0));
    let e = [ap[0] - ab[0] * t, ap[1] - ab[1] * t, ap[2] - ab[2] * t];
    dot3(&e, &e)
}

/// Mask of the lanes where the ball of radius `r` at `p` (in the primitive's frame) does
/// not reach `primitive` grown by `reach`: its distance exceeds `r + reach`, compared in
/// squares (every primitive is a core grown by a border).
#[inline]
fn apart_from<L: Lanes>(primitive: &Primitive, p: &[L; 3], reach: f64) -> u8 {
    let (d2, border) = core_distance2(primitive, p);
    let grown = border + reach;
    d2.gt(L::splat(grown * grown))
}

/// The squared distance from `p` (in the primitive's frame) to `primitive`'s core, and the
/// border the core is grown by.
#[inline]
fn core_distance2<L: Lanes>(primitive: &Primitive, p: &[L; 3]) -> (L, f64) {
    let zero = L::splat(0.0);
    match *primitive {
        Primitive::Ball(r) => (dot3(p, p), r),
        Primitive::Cuboid(h, border) => {
            let e = [
                (p[0].abs() - L::splat(h.x)).max(zero),
                (p[1].abs() - L::splat(h.y)).max(zero),
                (p[2].abs() - L::splat(h.z)).max(zero),
            ];
            (dot3(&e, &e), border)
        }
        Primitive::Capsule { a, b, radius } => {
            let ab = b - a;
            let n2 = ab.norm_squared();
            let inv = if n2 > 0.0 { 1.0 / n2 } else { 0.0 };
            let d2 = segment_d2(
                p,
                &splat3(&v3(&a)),
                &splat3(&[ab.x, ab.y, ab.z]),
                L::splat(inv),
            );
            (d2, radius)
        }
        Primitive::Cylinder(half_height, radius, border) => {
            let radial = (p[0] * p[0] + p[2] * p[2]).sqrt();
            let dr = (radial - L::splat(radius)).max(zero);
            let dy = (p[1].abs() - L::splat(half_height)).max(zero);
            (dr * dr + dy * dy, border)
        }
    }
}

/// Mask of the lanes where `p` (in the primitive's frame) is nearer to `primitive` than
/// `reach` (or inside it), compared in squares. (A NaN coordinate may count as near: the
/// run never screens states with values that are not finite.)
#[inline]
fn nearer_than<L: Lanes>(primitive: &Primitive, p: &[L; 3], reach: f64) -> u8 {
    let (d2, border) = core_distance2(primitive, p);
    let grown = border + reach;
    L::splat(grown * grown).gt(d2)
}

/// How a moving joint places its child link in its parent's frame.
#[derive(Debug, Clone)]
enum Motion {
    /// A constant transform (a fixed joint, or a joint the screen's values do not move).
    Fixed,
    /// A rotation: `o + sin q · p + (1 − cos q) · k` (Rodrigues, with `o` the joint origin's
    /// rotation and `p`, `k` its products with the axis' cross matrix and its square).
    Revolute { p: M3, k: M3, input: usize },
    /// A translation by `d · q`, `d` the axis in the parent frame.
    Prismatic { d: V3, input: usize },
}

/// The frame a moving joint's parent link is in.
#[derive(Debug, Clone)]
enum Parent {
    /// A moving link's frame (the index of the step that places it).
    Step(usize),
    /// A link that does not move: its world pose.
    Still(M3, V3),
}

/// One moving joint: its child's frame is its parent's times `(o, t)` moved by `motion`.
#[derive(Debug, Clone)]
struct Step {
    parent: Parent,
    o: M3,
    t: V3,
    motion: Motion,
}

/// Where a body is: carried by a moving link (step index, and the body's frame in the
/// link's) or still in the world.
#[derive(Debug, Clone)]
enum Attach {
    Step(usize),
    Still(M3, V3),
}

/// A body's covering balls, in its carrier's frame (`step`) or in the world, in groups (a
/// link's shapes) and clusters of groups (near one another), each with a ball around it,
/// and a ball around all.
#[derive(Debug, Clone)]
struct BallSet {
    /// The moving link's step, `None` for balls in the world.
    step: Option<usize>,
    centres: Vec<V3>,
    radii: Vec<f64>,
    /// The radius of each ball's inner ball, which lies inside the body (0 for none).
    inners: Vec<f64>,
    groups: Vec<BallGroup>,
    clusters: Vec<BallGroup>,
    bound: V3,
    bound_radius: f64,
    /// Index of the first ball's world centre in [`ScreenScratch::centres`].
    offset: usize,
    /// Index of the first group's world centre in [`ScreenScratch::group_centres`].
    group_offset: usize,
    /// Index of the first cluster's world centre in [`ScreenScratch::cluster_centres`].
    cluster_offset: usize,
}

/// Items `start..end` (balls of a group, or groups of a cluster), with a ball around them.
#[derive(Debug, Clone)]
struct BallGroup {
    start: usize,
    end: usize,
    bound: V3,
    radius: f64,
}

/// Most groups in a cluster.
const CLUSTER: usize = 8;

/// Most groups (shapes) of a body the screen tests by its shapes' balls. A link of more is
/// tested by its outer shape's balls against a link that has one too (as the exact test's
/// bounds test compares them), and left to the exact tests otherwise.
const MAX_GROUPS: usize = 16;

impl BallSet {
    /// The balls of each of `sets` (one group each) placed by `pose` (in the frame of
    /// `step`, or the world).
    fn new(sets: &[Vec<CoverBall>], pose: &Iso3, step: Option<usize>) -> Self {
        let mut centres = Vec::new();
        let mut radii = Vec::new();
        let mut inners = Vec::new();
        let mut groups = Vec::with_capacity(sets.len());
        for set in sets {
            let start = centres.len();
            for ball in set {
                centres.push(v3(&(pose * ball.centre)));
                radii.push(ball.radius);
                inners.push(ball.inner);
            }
            let (bound, radius) = bound_of(&centres[start..], &radii[start..]);
            groups.push(BallGroup {
                start,
                end: centres.len(),
                bound,
                radius,
            });
        }
        // Groups near one another next to one another (median splits along the widest
        // axis of their centres), then cut into clusters.
        let mut order: Vec<usize> = (0..groups.len()).collect();
        median_order(&mut order, &groups);
        let groups: Vec<BallGroup> = order.into_iter().map(|g| groups[g].clone()).collect();
        let clusters = groups
            .chunks(CLUSTER)
            .enumerate()
            .map(|(k, chunk)| {
                let centres: Vec<V3> = chunk.iter().map(|g| g.bound).collect();
                let radii: Vec<f64> = chunk.iter().map(|g| g.radius).collect();
                let (bound, radius) = bound_of(&centres, &radii);
                BallGroup {
                    start: k * CLUSTER,
                    end: k * CLUSTER + chunk.len(),
                    bound,
                    radius,
                }
            })
            .collect();
        let (bound, bound_radius) = bound_of(&centres, &radii);
        BallSet {
            step,
            centres,
            radii,
            inners,
            groups,
            clusters,
            bound,
            bound_radius,
            offset: 0,
            group_offset: 0,
            cluster_offset: 0,
        }
    }
}

/// The balls of `set`.
fn balls_of(set: &SphereSet) -> Vec<CoverBall> {
    (0..set.len()).map(|i| set.ball(i)).collect()
}

/// Most balls in one group of an outer shape's balls.
const OUTER_GROUP: usize = 4;

/// `balls` cut into groups of at most [`OUTER_GROUP`] near one another (median splits along
/// the widest spread of their centres), so that the groups' balls cull the pairs of two
/// outer shapes' two dozen balls each.
fn split_balls(mut balls: Vec<CoverBall>) -> Vec<Vec<CoverBall>> {
    if balls.len() <= OUTER_GROUP {
        return vec![balls];
    }
    let spread = |axis: usize| {
        let (lo, hi) = balls
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), b| {
                (lo.min(b.centre[axis]), hi.max(b.centre[axis]))
            });
        hi - lo
    };
    let axis = (0..3)
        .max_by(|&a, &b| spread(a).total_cmp(&spread(b)))
        .unwrap_or(0);
    balls.sort_by(|a, b| a.centre[axis].total_cmp(&b.centre[axis]));
    let right = balls.split_off(balls.len() / 2);
    let mut groups = split_balls(balls);
    groups.extend(split_balls(right));
    groups
}

/// Orders `items` (indices in `groups`) so that groups near one another come together:
/// split at the median along the widest spread of their centres, recursively.
fn median_order(items: &mut [usize], groups: &[BallGroup]) {
    if items.len() <= CLUSTER {
        return;
    }
    let spread = |axis: usize| {
        let values = items.iter().map(|&g| groups[g].bound[axis]);
        let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
        hi - lo
    };
    let axis = (0..3)
        .max_by(|&a, &b| spread(a).total_cmp(&spread(b)))
        .unwrap_or(0);
    items.sort_by(|&a, &b| groups[a].bound[axis].total_cmp(&groups[b].bound[axis]));
    // Keep whole clusters on each side.
    let half = items.len().div_ceil(2 * CLUSTER) * CLUSTER;
    let (left, right) = items.split_at_mut(half.min(items.len()));
    median_order(left, groups);
    median_order(right, groups);
}

/// A ball around balls (centre, radius): the middle of their centres' box, and the
/// farthest reach from it. Non-finite values give a NaN or infinite radius: never apart.
fn bound_of(centres: &[V3], radii: &[f64]) -> (V3, f64) {
    if centres.is_empty() {
        return ([0.0; 3], f64::INFINITY);
    }
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for c in centres {
        for i in 0..3 {
            lo[i] = lo[i].min(c[i]);
            hi[i] = hi[i].max(c[i]);
        }
    }
    let mid = [
        (lo[0] + hi[0]) / 2.0,
        (lo[1] + hi[1]) / 2.0,
        (lo[2] + hi[2]) / 2.0,
    ];
    let radius = centres.iter().zip(radii).fold(0.0, |m: f64, (c, r)| {
        let d = ((c[0] - mid[0]).powi(2) + (c[1] - mid[1]).powi(2) + (c[2] - mid[2]).powi(2))
            .sqrt()
            + r;
        if m.is_nan() || d.is_nan() {
            f64::NAN
        } else {
            m.max(d)
        }
    });
    (mid, radius * (1.0 + 1e-12))
}

/// A body's parts in closed form, in the world: each with the transform from the world to
/// its frame.
#[derive(Debug, Clone)]
struct PartSet {
    parts: Vec<(M3, V3, Primitive)>,
    /// Each part's box in its frame (lower and upper corners).
    boxes: Vec<(V3, V3)>,
    bound: V3,
    bound_radius: f64,
}

impl PartSet {
    /// `parts` (in a body's frame) of the body at world pose `pose`.
    fn new(parts: &[(Iso3, Primitive)], pose: &Iso3) -> Self {
        let mut centres = Vec::with_capacity(parts.len());
        let mut radii = Vec::with_capacity(parts.len());
        let placed = parts
            .iter()
            .map(|(origin, primitive)| {
                let world = pose * origin;
                let (centre, radius) = primitive.bounding_ball();
                centres.push(v3(&(world * centre)));
                radii.push(radius);
                let (r, t) = m3_of(&world.inverse());
                (r, t, *primitive)
            })
            .collect();
        let (bound, bound_radius) = bound_of(&centres, &radii);
        PartSet {
            boxes: parts.iter().map(|(_, p)| local_box(p)).collect(),
            parts: placed,
            bound,
            bound_radius,
        }
    }
}

/// The box of `primitive` in its frame: lower and upper corners.
fn local_box(primitive: &Primitive) -> (V3, V3) {
    let half = |h: V3| ([-h[0], -h[1], -h[2]], h);
    match *primitive {
        Primitive::Ball(r) => half([r; 3]),
        Primitive::Cuboid(h, border) => half([h.x + border, h.y + border, h.z + border]),
        Primitive::Capsule { a, b, radius } => (
            [
                a.x.min(b.x) - radius,
                a.y.min(b.y) - radius,
                a.z.min(b.z) - radius,
            ],
            [
                a.x.max(b.x) + radius,
                a.y.max(b.y) + radius,
                a.z.max(b.z) + radius,
            ],
        ),
        Primitive::Cylinder(half_height, radius, border) => {
            half([radius + border, half_height + border, radius + border])
        }
    }
}

/// The cable when it moves with a link (the tool held): from the still `anchor` to `end` in
/// the link's frame, without `clearance` next to the end when given.
#[derive(Debug, Clone)]
struct MovingCable {
    attach: Attach,
    anchor: V3,
    end: V3,
    clearance: Option<f64>,
    radius: f64,
}

/// What one test of a screen compares.
#[derive(Debug, Clone)]
enum Test {
    /// Two ball sets.
    Balls(usize, usize),
    /// A ball set and a part set.
    Parts(usize, usize),
    /// A ball set and the moving cable.
    Cable(usize),
    /// A part set and the moving cable.
    CableParts(usize),
    /// A test the exact check does not run: it clears every state.
    Clear,
    /// A test the screen cannot clear.
    Exact,
}

/// Where the tool is, for [`Screen::new`].
#[derive(Debug, Clone, Copy)]
pub enum Place {
    /// Still at this world pose.
    World(Iso3),
    /// Carried by link `link` (an index in [`Robot::links`]), at this pose in its frame.
    Link(usize, Iso3),
}

/// The cable, for [`Screen::new`]: a capsule of `radius` around a segment.
#[derive(Debug, Clone, Copy)]
pub enum ScreenCable {
    /// A still segment from `a` to `b` (world).
    Still {
        /// One end.
        a: Point3,
        /// The other end.
        b: Point3,
        /// The capsule's radius (m).
        radius: f64,
    },
    /// From the still `anchor` (world) to `end`, a point in link `link`'s frame; without
    /// the `clearance` (m) next to `end` when given, and not tested at all when the cable is
    /// no longer than it.
    Moving {
        /// The link that carries the end (an index in [`Robot::links`]).
        link: usize,
        /// The still end (world).
        anchor: Point3,
        /// The moving end, in the link frame.
        end: Point3,
        /// Length (m) left out next to `end`.
        clearance: Option<f64>,
        /// The capsule's radius (m).
        radius: f64,
    },
}

/// A bound on the angle between a vector carried by a link and an axis, for
/// [`Screen::new`]: `a · b ≥ cos · |a| |b|` with `b` = `vector` turned with link `link` and
/// `a` the axis; a state where `|a| |b|` is not above `f64::EPSILON` fails.
#[derive(Debug, Clone, Copy)]
pub struct ScreenCone {
    /// The link (an index in [`Robot::links`]).
    pub link: usize,
    /// The vector, in the link frame.
    pub vector: Vec3,
    /// The axis.
    pub axis: ConeAxis,
    /// The cosine of the largest angle.
    pub cos: f64,
}

/// The axis of a [`ScreenCone`].
#[derive(Debug, Clone, Copy)]
pub enum ConeAxis {
    /// A world direction.
    World(Vec3),
    /// From `from`, a point in the cone link's frame, to `target`, a world point.
    Towards {
        /// The world point.
        target: Point3,
        /// The point in the link frame.
        from: Point3,
    },
}

/// One test of a screen: two bodies the exact check tests against each other.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Pair {
    /// Two robot links (indices in [`Robot::links`]).
    Links(usize, usize),
    /// A link and an obstacle (an index in [`CollisionModel::obstacles`]).
    LinkObstacle {
        /// The link.
        link: usize,
        /// The obstacle.
        obstacle: usize,
    },
    /// A link and the tool.
    LinkTool(usize),
    /// The tool and an obstacle, tested exactly by parry's intersection test.
    ToolObstacle(usize),
    /// A link and the cable.
    LinkCable(usize),
}

/// What the tests are about, for [`Screen::new`]: the moving joints, where the rest is, and
/// the tool, the cable and the cone when there are some.
#[derive(Debug, Clone, Copy)]
pub struct ScreenSetup<'a> {
    /// The robot.
    pub robot: &'a Robot,
    /// Indices in [`Robot::joints`] of the joints that move, parents first
    /// ([`Robot::update_link_poses`]'s order).
    pub moving_joints: &'a [usize],
    /// For each value of a screened state, its index in a full configuration.
    pub inputs: &'a [usize],
    /// The full configuration the other joints stay at.
    pub full_q: &'a [f64],
    /// The world pose of every link at `full_q`.
    pub poses: &'a [Iso3],
    /// The tool and where it is.
    pub tool: Option<(&'a MovingShape, Place)>,
    /// The cable.
    pub cable: Option<ScreenCable>,
    /// The cone.
    pub cone: Option<ScreenCone>,
}

/// The sphere screen of one motion (see the module documentation).
#[derive(Debug, Clone)]
pub struct Screen {
    inputs: usize,
    steps: Vec<Step>,
    sets: Vec<BallSet>,
    part_sets: Vec<PartSet>,
    cable: Option<MovingCable>,
    cone: Option<(Attach, V3, ConeAxisData, f64)>,
    tests: Vec<Test>,
    /// Number of moving balls (their world centres in the scratch).
    moving_balls: usize,
    /// Number of moving ball groups (their world centres in the scratch).
    moving_groups: usize,
    /// Number of moving clusters (their world centres in the scratch).
    moving_clusters: usize,
}

#[derive(Debug, Clone)]
enum ConeAxisData {
    World(V3),
    Towards(V3, V3),
}

/// Working memory of [`Screen::run`], for one lane type (start from `Default`): the run sizes
/// it, and once grown to a screen it does not allocate.
#[derive(Debug, Clone, Default)]
pub struct ScreenScratch<L> {
    /// Sine and cosine of each value.
    trig: Vec<(L, L)>,
    frames: Vec<Frame<L>>,
    centres: Vec<[L; 3]>,
    group_centres: Vec<[L; 3]>,
    cluster_centres: Vec<[L; 3]>,
    bounds: Vec<[L; 3]>,
    /// The run whose world centres each moving set's clusters, each cluster's groups and
    /// each group's balls hold (placed when a test first reaches them).
    set_run: Vec<u32>,
    cluster_run: Vec<u32>,
    group_run: Vec<u32>,
    run: u32,
}

/// What a run found for its lanes (bit `i` for lane `i`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Screened {
    /// States outside the cone: invalid.
    pub cone_fails: u8,
    /// States some test did not clear (or whose cone was not decided): for the exact check.
    pub unclear: u8,
    /// States where a body's inner ball reaches into a still body's closed form: in
    /// collision, as the exact check finds them.
    pub contact: u8,
}

impl Screen {
    /// The screen of `pairs` (in the exact check's order) for the motion `setup`.
    ///
    /// # Panics
    /// If an index in `setup` or `pairs` is out of range for the robot or the model.
    pub fn new(model: &CollisionModel, setup: &ScreenSetup, pairs: &[Pair]) -> Self {
        let robot = setup.robot;
        let joints = robot.joints();
        let mut step_of = vec![None; robot.links().len()];
        let mut steps = Vec::with_capacity(setup.moving_joints.len());
        for &j in setup.moving_joints {
            let joint = &joints[j];
            let parent = match step_of[joint.parent_link] {
                Some(s) => Parent::Step(s),
                None => {
                    let (r, t) = m3_of(&setup.poses[joint.parent_link]);
                    Parent::Still(r, t)
                }
            };
            let input = joint
                .dof_index
                .and_then(|d| setup.inputs.iter().position(|&i| i == d));
            let (o, t) = m3_of(&joint.origin);
            let step = match (joint.kind, input) {
                (JointKind::Revolute | JointKind::Continuous, Some(input)) => {
                    let a = joint.axis.into_inner();
                    let cross = [0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0];
                    let p = mat_mul(&o, &cross);
                    let k = mat_mul(&p, &cross);
                    Step {
                        parent,
                        o,
                        t,
                        motion: Motion::Revolute { p, k, input },
                    }
                }
                (JointKind::Prismatic, Some(input)) => {
                    let a = joint.axis.into_inner();
                    Step {
                        parent,
                        o,
                        t,
                        motion: Motion::Prismatic {
                            d: mat_vec(&o, &[a.x, a.y, a.z]),
                            input,
                        },
                    }
                }
                _ => {
                    let value = joint
                        .dof_index
                        .and_then(|d| setup.full_q.get(d).copied())
                        .unwrap_or(0.0);
                    let (o, t) = m3_of(&joint.transform(value));
                    Step {
                        parent,
                        o,
                        t,
                        motion: Motion::Fixed,
                    }
                }
            };
            step_of[joint.child_link] = Some(steps.len());
            steps.push(step);
        }
        let attach = |link: usize, offset: &Iso3| match step_of[link] {
            Some(s) => (Attach::Step(s), *offset),
            None => {
                let world = setup.poses[link] * offset;
                let (r, t) = m3_of(&world);
                (Attach::Still(r, t), world)
            }
        };
        let mut screen = Screen {
            inputs: setup.inputs.len(),
            steps,
            sets: Vec::new(),
            part_sets: Vec::new(),
            cable: None,
            cone: setup.cone.map(|cone| {
                let (at, _) = attach(cone.link, &Iso3::identity());
                let axis = match cone.axis {
                    ConeAxis::World(v) => ConeAxisData::World([v.x, v.y, v.z]),
                    ConeAxis::Towards { target, from } => {
                        ConeAxisData::Towards(v3(&target), v3(&from))
                    }
                };
                (
                    at,
                    [cone.vector.x, cone.vector.y, cone.vector.z],
                    axis,
                    cone.cos,
                )
            }),
            tests: Vec::with_capacity(pairs.len()),
            moving_balls: 0,
            moving_groups: 0,
            moving_clusters: 0,
        };
        let mut still_cable = None;
        match setup.cable {
            Some(ScreenCable::Still { a, b, radius }) => {
                still_cable = Some(PartSet::new(
                    &[(Iso3::identity(), Primitive::Capsule { a, b, radius })],
                    &Iso3::identity(),
                ));
            }
            Some(ScreenCable::Moving {
                link,
                anchor,
                end,
                clearance,
                radius,
            }) => {
                let (at, _) = attach(link, &Iso3::identity());
                screen.cable = Some(MovingCable {
                    attach: at,
                    anchor: v3(&anchor),
                    end: v3(&end),
                    clearance,
                    radius,
                });
            }
            None => {}
        }
        let still_cable = still_cable.map(|c| {
            screen.part_sets.push(c);
            screen.part_sets.len() - 1
        });
        // Each body's balls (or parts) once, made when a test first needs them.
        let mut link_set = vec![None; robot.links().len()];
        let mut link_outer = vec![None; robot.links().len()];
        let mut link_parts = vec![None; robot.links().len()];
        let mut obstacle_body: Vec<Option<Body>> = vec![None; model.obstacle_geometry().len()];
        let mut tool_body: Option<Body> = None;
        let mut tool_balls: Option<usize> = None;
        for pair in pairs {
            let test = match *pair {
                Pair::Links(a, b) => {
                    // A still link in closed form is tested as such (as the exact tests do).
                    let parts =
                        |l: usize, screen: &mut Screen, cache: &mut [Option<Option<usize>>]| {
                            step_of[l]
                                .is_none()
                                .then(|| screen.still_parts(model, l, setup.poses, cache))
                                .flatten()
                        };
                    let (moving, still) = match (parts(b, &mut screen, &mut link_parts), step_of[a])
                    {
                        (Some(p), Some(_)) => (a, Some(p)),
                        _ => match (parts(a, &mut screen, &mut link_parts), step_of[b]) {
                            (Some(p), Some(_)) => (b, Some(p)),
                            _ => (a, None),
                        },
                    };
                    match still {
                        Some(p) => match screen.link_balls(model, moving, &attach, &mut link_set) {
                            Some(balls) => Test::Parts(balls, p),
                            None => Test::Clear,
                        },
                        None => match screen.link_pair(
                            model,
                            (a, b),
                            &attach,
                            &mut link_set,
                            &mut link_outer,
                        ) {
                            Some(test) => test,
                            None => Test::Clear,
                        },
                    }
                }
                Pair::LinkObstacle { link, obstacle } => {
                    let body = screen.obstacle(model, obstacle, &mut obstacle_body);
                    match screen.link_balls(model, link, &attach, &mut link_set) {
                        Some(balls) => body.against(balls),
                        None => Test::Clear,
                    }
                }
                Pair::LinkTool(link) => match setup.tool {
                    Some((shape, place)) => {
                        let body = match (tool_body, place) {
                            (Some(body), _) => body,
                            (None, Place::World(pose)) => screen.body(shape.placed(), &pose),
                            (None, Place::Link(..)) => Body::Balls(screen.tool_balls(
                                shape.placed(),
                                &place,
                                &attach,
                                &mut tool_balls,
                            )),
                        };
                        tool_body = Some(body);
                        let still = match (body, step_of[link]) {
                            (Body::Balls(tool), None) => screen
                                .still_parts(model, link, setup.poses, &mut link_parts)
                                .map(|p| Test::Parts(tool, p)),
                            _ => None,
                        };
                        match (
                            still,
                            screen.link_balls(model, link, &attach, &mut link_set),
                        ) {
                            (Some(test), _) => test,
                            (None, Some(balls)) => body.against(balls),
                            (None, None) => Test::Clear,
                        }
                    }
                    None => Test::Clear,
                },
                Pair::ToolObstacle(o) => match setup.tool {
                    Some((shape, place)) if parry_tests(shape, model, o) => {
                        let balls =
                            screen.tool_balls(shape.placed(), &place, &attach, &mut tool_balls);
                        screen.obstacle(model, o, &mut obstacle_body).against(balls)
                    }
                    Some(_) => Test::Exact,
                    None => Test::Clear,
                },
                Pair::LinkCable(link) => {
                    let still = match (&screen.cable, step_of[link]) {
                        (Some(_), None) => {
                            screen.still_parts(model, link, setup.poses, &mut link_parts)
                        }
                        _ => None,
                    };
                    match (
                        still,
                        screen.link_balls(model, link, &attach, &mut link_set),
                    ) {
                        (Some(p), _) => Test::CableParts(p),
                        (None, Some(balls)) => match (&screen.cable, still_cable) {
                            (Some(_), _) => Test::Cable(balls),
                            (None, Some(parts)) => Test::Parts(balls, parts),
                            (None, None) => Test::Clear,
                        },
                        (None, None) => Test::Clear,
                    }
                }
            };
            screen.tests.push(test);
        }
        // A body of very many shapes (a concave mesh's convex pieces) is left to the exact
        // tests where its outer shape could not stand in for it (against obstacles, the
        // tool, the cable, a link without an outer shape): their bounding-sphere tree
        // rejects it sooner than its hundreds of balls could.
        let many = |set: usize| screen.sets[set].groups.len() > MAX_GROUPS;
        for test in &mut screen.tests {
            let exact = match *test {
                Test::Balls(a, b) => many(a) || many(b),
                Test::Parts(a, _) | Test::Cable(a) => many(a),
                Test::CableParts(_) | Test::Clear | Test::Exact => false,
            };
            if exact {
                *test = Test::Exact;
            }
        }
        screen
    }

    /// The balls of `sets` (a group each) placed by `pose` in the frame of `attach` (a
    /// step, or the world when `None`), added to the screen.
    fn ball_set(&mut self, sets: &[Vec<CoverBall>], pose: &Iso3, attach: Option<Attach>) -> usize {
        let step = match attach {
            Some(Attach::Step(s)) => Some(s),
            // A pose already in the world.
            Some(Attach::Still(..)) | None => None,
        };
        let mut balls = BallSet::new(sets, pose, step);
        if step.is_some() {
            balls.offset = self.moving_balls;
            self.moving_balls += balls.radii.len();
            balls.group_offset = self.moving_groups;
            self.moving_groups += balls.groups.len();
            balls.cluster_offset = self.moving_clusters;
            self.moving_clusters += balls.clusters.len();
        }
        self.sets.push(balls);
        self.sets.len() - 1
    }

    /// The ball set of link `link`, made on first use; `None` for a link without geometry.
    fn link_balls(
        &mut self,
        model: &CollisionModel,
        link: usize,
        attach: &impl Fn(usize, &Iso3) -> (Attach, Iso3),
        link_set: &mut [Option<usize>],
    ) -> Option<usize> {
        if let Some(set) = link_set[link] {
            return Some(set);
        }
        let geometry = model.geometry(link)?;
        let shapes: Vec<Vec<CoverBall>> = geometry
            .shapes
            .iter()
            .map(|s| balls_of(&s.spheres))
            .collect();
        let (at, pose) = attach(link, &Iso3::identity());
        let set = self.ball_set(&shapes, &pose, Some(at));
        link_set[link] = Some(set);
        Some(set)
    }

    /// The test of links `a` and `b` by their balls, made on first use; `None` when either
    /// has no geometry. Each link's shapes' balls, unless either link has more than
    /// [`MAX_GROUPS`] shapes and both have an outer shape (the hull of all their pieces, or
    /// their only shape: [`LinkGeometry::outer`]): then the outer shapes' balls, the outer
    /// shapes being what the exact test tests first (its bounds' test,
    /// [`LinkGeometry::bounds_apart`]). (Their shapes' balls as well, for the states the outer
    /// ones do not clear, cost a batch of the mesh UR3 more than the exact tests they save,
    /// in groups by shape and in a binary tree of balls alike.)
    fn link_pair(
        &mut self,
        model: &CollisionModel,
        (a, b): (usize, usize),
        attach: &impl Fn(usize, &Iso3) -> (Attach, Iso3),
        link_set: &mut [Option<usize>],
        link_outer: &mut [Option<usize>],
    ) -> Option<Test> {
        let (ga, gb) = (model.geometry(a)?, model.geometry(b)?);
        let many = |g: &LinkGeometry| g.shapes.len() > MAX_GROUPS;
        if (many(ga) || many(gb)) && ga.outer().is_some() && gb.outer().is_some() {
            return Some(Test::Balls(
                self.outer_balls(model, a, attach, link_set, link_outer)?,
                self.outer_balls(model, b, attach, link_set, link_outer)?,
            ));
        }
        Some(Test::Balls(
            self.link_balls(model, a, attach, link_set)?,
            self.link_balls(model, b, attach, link_set)?,
        ))
    }

    /// The balls of link `link`'s outer shape: its bound's, made on first use, or, for a
    /// link of one shape, that shape's ([`Screen::link_balls`]).
    fn outer_balls(
        &mut self,
        model: &CollisionModel,
        link: usize,
        attach: &impl Fn(usize, &Iso3) -> (Attach, Iso3),
        link_set: &mut [Option<usize>],
        link_outer: &mut [Option<usize>],
    ) -> Option<usize> {
        let Some(bound) = &model.geometry(link)?.bound else {
            return self.link_balls(model, link, attach, link_set);
        };
        if let Some(set) = link_outer[link] {
            return Some(set);
        }
        let (at, pose) = attach(link, &Iso3::identity());
        let set = self.ball_set(&split_balls(balls_of(&bound.spheres)), &pose, Some(at));
        link_outer[link] = Some(set);
        Some(set)
    }

    /// The parts of still link `link` (at its pose in `poses`) when all its shapes have a
    /// closed form, made on first use.
    fn still_parts(
        &mut self,
        model: &CollisionModel,
        link: usize,
        poses: &[Iso3],
        cache: &mut [Option<Option<usize>>],
    ) -> Option<usize> {
        if let Some(parts) = cache[link] {
            return parts;
        }
        let parts = model.geometry(link).and_then(|geometry| {
            let mut parts = Vec::new();
            for shape in geometry.shapes.iter() {
                parts.extend_from_slice(shape.primitives()?);
            }
            self.part_sets.push(PartSet::new(&parts, &poses[link]));
            Some(self.part_sets.len() - 1)
        });
        cache[link] = Some(parts);
        parts
    }

    /// Obstacle `o`'s balls or parts, made on first use.
    fn obstacle(&mut self, model: &CollisionModel, o: usize, bodies: &mut [Option<Body>]) -> Body {
        if let Some(body) = bodies[o] {
            return body;
        }
        let geometry = &model.obstacle_geometry()[o];
        let body = self.body(geometry.placed(), &geometry.obstacle.pose);
        bodies[o] = Some(body);
        body
    }

    /// A still body's parts when they all have a closed form, else its balls.
    fn body(&mut self, placed: &PlacedShape, pose: &Iso3) -> Body {
        match placed.primitives() {
            Some(parts) => {
                self.part_sets.push(PartSet::new(parts, pose));
                Body::Parts(self.part_sets.len() - 1)
            }
            None => Body::Balls(self.ball_set(&[balls_of(&placed.spheres)], pose, None)),
        }
    }

    /// The tool's balls, in the world or in the frame of the link that carries it, made on
    /// first use.
    fn tool_balls(
        &mut self,
        placed: &PlacedShape,
        place: &Place,
        attach: &impl Fn(usize, &Iso3) -> (Attach, Iso3),
        cache: &mut Option<usize>,
    ) -> usize {
        if let Some(set) = *cache {
            return set;
        }
        let set = match *place {
            Place::World(pose) => self.ball_set(&[balls_of(&placed.spheres)], &pose, None),
            Place::Link(link, offset) => {
                let (at, pose) = attach(link, &offset);
                self.ball_set(&[balls_of(&placed.spheres)], &pose, Some(at))
            }
        };
        *cache = Some(set);
        set
    }

    /// Number of tests (the `pairs` it was built with).
    pub fn test_count(&self) -> usize {
        self.tests.len()
    }

    /// Sizes `scratch` for this screen and starts a new run number.
    fn fit<L: Lanes>(&self, scratch: &mut ScreenScratch<L>) {
        let zero = Frame::splat(&[0.0; 9], &[0.0; 3]);
        scratch
            .trig
            .resize(self.inputs, (L::splat(0.0), L::splat(1.0)));
        scratch.frames.resize(self.steps.len(), zero);
        scratch
            .centres
            .resize(self.moving_balls, [L::splat(0.0); 3]);
        scratch
            .group_centres
            .resize(self.moving_groups, [L::splat(0.0); 3]);
        scratch
            .cluster_centres
            .resize(self.moving_clusters, [L::splat(0.0); 3]);
        scratch.bounds.resize(self.sets.len(), [L::splat(0.0); 3]);
        scratch.set_run.resize(self.sets.len(), 0);
        scratch.cluster_run.resize(self.moving_clusters, 0);
        scratch.group_run.resize(self.moving_groups, 0);
        // A new run number: every placed centre is stale (all of them once it wraps).
        scratch.run = scratch.run.wrapping_add(1);
        if scratch.run == 0 {
            scratch.set_run.fill(0);
            scratch.cluster_run.fill(0);
            scratch.group_run.fill(0);
            scratch.run = 1;
        }
    }

    /// Screens [`Lanes::WIDTH`] states: `q[k]` holds value `k` of each (one lane per
    /// state), `active` the lanes to screen. Sets `unclear[t]` to the active lanes test `t`
    /// does not clear (lanes outside the cone are left out: they are invalid already).
    ///
    /// # Panics
    /// If `q` has fewer values than the setup had `inputs`, or `unclear` fewer than
    /// [`Screen::test_count`].
    pub fn run<L: Lanes>(
        &self,
        q: &[L],
        active: u8,
        scratch: &mut ScreenScratch<L>,
        unclear: &mut [u8],
    ) -> Screened {
        self.fit(scratch);
        let mut screened = active;
        for v in &q[..self.inputs] {
            screened &= L::splat(GUARD).gt(v.abs());
        }
        let forced = active & !screened;
        self.kinematics(q, scratch);
        for (k, set) in self.sets.iter().enumerate() {
            scratch.bounds[k] = match set.step {
                Some(s) => scratch.frames[s].point(&set.bound),
                None => splat3(&set.bound),
            };
        }
        // A lane whose cone is not decided is still screened: the exact check always tests
        // the cone, and then only the tests the screen did not clear.
        let (cone_fails, cone_unclear) = self.cone(scratch, screened);
        let mut live = screened & !cone_fails;
        let mut contact = 0;
        let cable = self.cable.as_ref().map(|c| self.cable_lanes(c, scratch));
        let mut any = forced | cone_unclear;
        for (t, test) in self.tests.iter().enumerate() {
            let found = if live == 0 {
                0
            } else {
                match *test {
                    Test::Balls(a, b) => self.balls(a, b, live, scratch),
                    Test::Parts(a, p) => {
                        // A lane in collision needs no further test.
                        let (found, hit) = self.parts(a, p, live, scratch);
                        contact |= hit;
                        live &= !hit;
                        found
                    }
                    Test::Cable(a) => match &cable {
                        Some(c) => self.cable_test(a, c, live, scratch),
                        None => 0,
                    },
                    Test::CableParts(p) => match &cable {
                        Some(c) => self.cable_parts(p, c, live),
                        None => 0,
                    },
                    Test::Clear => 0,
                    Test::Exact => live,
                }
            };
            let u = found | forced;
            unclear[t] = u;
            any |= u;
        }
        Screened {
            cone_fails,
            unclear: any & !contact,
            contact,
        }
    }

    fn kinematics<L: Lanes>(&self, q: &[L], scratch: &mut ScreenScratch<L>) {
        let one = L::splat(1.0);
        L::sin_cos_each(&q[..self.inputs], &mut scratch.trig);
        for (n, step) in self.steps.iter().enumerate() {
            let parent = match &step.parent {
                Parent::Step(s) => scratch.frames[*s],
                Parent::Still(r, t) => Frame::splat(r, t),
            };
            let frame = match &step.motion {
                Motion::Fixed => parent.then(&step.o.map(L::splat), &splat3(&step.t)),
                Motion::Revolute { p, k, input } => {
                    let (s, c) = scratch.trig[*input];
                    let omc = one - c;
                    let mut r = [L::splat(0.0); 9];
                    for i in 0..9 {
                        r[i] = L::splat(step.o[i]) + s * L::splat(p[i]) + omc * L::splat(k[i]);
                    }
                    parent.then(&r, &splat3(&step.t))
                }
                Motion::Prismatic { d, input } => {
                    let v = q[*input];
                    let t = [
                        L::splat(step.t[0]) + L::splat(d[0]) * v,
                        L::splat(step.t[1]) + L::splat(d[1]) * v,
                        L::splat(step.t[2]) + L::splat(d[2]) * v,
                    ];
                    parent.then(&step.o.map(L::splat), &t)
                }
            };
            scratch.frames[n] = frame;
        }
    }

    fn frame<L: Lanes>(&self, attach: &Attach, scratch: &ScreenScratch<L>) -> Frame<L> {
        match attach {
            Attach::Step(s) => scratch.frames[*s],
            Attach::Still(r, t) => Frame::splat(r, t),
        }
    }

    /// `(fails, unclear)` lanes of the cone among `lanes`.
    fn cone<L: Lanes>(&self, scratch: &ScreenScratch<L>, lanes: u8) -> (u8, u8) {
        let Some((attach, vector, axis, cos)) = &self.cone else {
            return (0, 0);
        };
        let f = self.frame(attach, scratch);
        let b = f.vector(vector);
        let a = match axis {
            ConeAxisData::World(v) => splat3(v),
            ConeAxisData::Towards(target, from) => sub3(&splat3(target), &f.point(from)),
        };
        let denom = (dot3(&a, &a) * dot3(&b, &b)).sqrt();
        let excess = dot3(&a, &b) - L::splat(*cos) * denom;
        let slack = denom * L::splat(CONE_SLACK);
        let sure = denom.gt(L::splat(CONE_SLACK));
        let pass = sure & excess.gt(slack);
        let fail = sure & (L::splat(0.0) - slack).gt(excess);
        (lanes & fail, lanes & !pass & !fail)
    }

    /// The world centres of set `k`'s clusters, once per run.
    #[inline]
    fn place<L: Lanes>(&self, k: usize, scratch: &mut ScreenScratch<L>) {
        let set = &self.sets[k];
        let Some(step) = set.step else { return };
        if scratch.set_run[k] == scratch.run {
            return;
        }
        let frame = scratch.frames[step];
        for (c, cluster) in set.clusters.iter().enumerate() {
            scratch.cluster_centres[set.cluster_offset + c] = frame.point(&cluster.bound);
        }
        scratch.set_run[k] = scratch.run;
    }

    /// The world centres of cluster `c`'s groups, once per run.
    #[inline]
    fn place_cluster<L: Lanes>(&self, set: &BallSet, c: usize, scratch: &mut ScreenScratch<L>) {
        let Some(step) = set.step else { return };
        let slot = set.cluster_offset + c;
        if scratch.cluster_run[slot] == scratch.run {
            return;
        }
        let frame = scratch.frames[step];
        let cluster = &set.clusters[c];
        for g in cluster.start..cluster.end {
            scratch.group_centres[set.group_offset + g] = frame.point(&set.groups[g].bound);
        }
        scratch.cluster_run[slot] = scratch.run;
    }

    /// The world centres of group `g`'s balls, once per run.
    #[inline]
    fn place_group<L: Lanes>(&self, set: &BallSet, g: usize, scratch: &mut ScreenScratch<L>) {
        let Some(step) = set.step else { return };
        let slot = set.group_offset + g;
        if scratch.group_run[slot] == scratch.run {
            return;
        }
        let frame = scratch.frames[step];
        let group = &set.groups[g];
        for i in group.start..group.end {
            scratch.centres[set.offset + i] = frame.point(&set.centres[i]);
        }
        scratch.group_run[slot] = scratch.run;
    }

    #[inline]
    fn cluster_centre<L: Lanes>(
        &self,
        set: &BallSet,
        c: usize,
        scratch: &ScreenScratch<L>,
    ) -> [L; 3] {
        match set.step {
            Some(_) => scratch.cluster_centres[set.cluster_offset + c],
            None => splat3(&set.clusters[c].bound),
        }
    }

    #[inline]
    fn group_centre<L: Lanes>(
        &self,
        set: &BallSet,
        g: usize,
        scratch: &ScreenScratch<L>,
    ) -> [L; 3] {
        match set.step {
            Some(_) => scratch.group_centres[set.group_offset + g],
            None => splat3(&set.groups[g].bound),
        }
    }

    #[inline]
    fn centre<L: Lanes>(&self, set: &BallSet, i: usize, scratch: &ScreenScratch<L>) -> [L; 3] {
        match set.step {
            Some(_) => scratch.centres[set.offset + i],
            None => splat3(&set.centres[i]),
        }
    }

    /// The groups of set `k` whose balls may reach something, as `f(group, open lanes)`
    /// for each group (its balls placed) within `reach(centre, radius)`'s lanes, for the
    /// lanes `open` and not yet in `*unclear` (which `f` adds to); stops once every open
    /// lane is unclear.
    #[inline]
    fn visit_groups<L: Lanes>(
        &self,
        k: usize,
        open: u8,
        unclear: &mut u8,
        scratch: &mut ScreenScratch<L>,
        reach: &impl Fn(&[L; 3], f64) -> u8,
        f: &mut impl FnMut(usize, u8, &mut u8, &mut ScreenScratch<L>),
    ) {
        let set = &self.sets[k];
        self.place(k, scratch);
        for (c, cluster) in set.clusters.iter().enumerate() {
            let open_c =
                open & !*unclear & reach(&self.cluster_centre(set, c, scratch), cluster.radius);
            if open_c == 0 {
                continue;
            }
            self.place_cluster(set, c, scratch);
            for g in cluster.start..cluster.end {
                let group = &set.groups[g];
                let open_g =
                    open_c & !*unclear & reach(&self.group_centre(set, g, scratch), group.radius);
                if open_g == 0 {
                    continue;
                }
                self.place_group(set, g, scratch);
                f(g, open_g, unclear, scratch);
            }
            if open & !*unclear == 0 {
                return;
            }
        }
    }

    /// The lanes among `live` where sets `a` and `b` are not proven apart: set against set,
    /// then cluster, group and ball of `a` against cluster, group and ball of `b`.
    fn balls<L: Lanes>(&self, a: usize, b: usize, live: u8, scratch: &mut ScreenScratch<L>) -> u8 {
        let (sa, sb) = (&self.sets[a], &self.sets[b]);
        let (ba, bb) = (scratch.bounds[a], scratch.bounds[b]);
        let near_sets = live
            & near(
                dist2(&ba, &bb),
                sa.bound_radius + sb.bound_radius + SCREEN_MARGIN,
            );
        if near_sets == 0 || sa.radii.is_empty() || sb.radii.is_empty() {
            // (No ball proves nothing apart.)
            return near_sets;
        }
        let mut unclear = 0;
        let reach_b = |c: &[L; 3], r: f64| near(dist2(c, &bb), r + sb.bound_radius + SCREEN_MARGIN);
        self.visit_groups(
            a,
            near_sets,
            &mut unclear,
            scratch,
            &reach_b,
            &mut |ga, open, unclear, scratch| {
                let group_a = &sa.groups[ga];
                let ca = self.group_centre(sa, ga, scratch);
                let reach_a =
                    |c: &[L; 3], r: f64| near(dist2(c, &ca), r + group_a.radius + SCREEN_MARGIN);
                self.visit_groups(
                    b,
                    open,
                    unclear,
                    scratch,
                    &reach_a,
                    &mut |gb, open, unclear, scratch| {
                        let group_b = &sb.groups[gb];
                        let cb = self.group_centre(sb, gb, scratch);
                        for i in group_a.start..group_a.end {
                            let ci = self.centre(sa, i, scratch);
                            let ri = sa.radii[i];
                            let open_i = open
                                & !*unclear
                                & near(dist2(&ci, &cb), ri + group_b.radius + SCREEN_MARGIN);
                            if open_i == 0 {
                                continue;
                            }
                            for j in group_b.start..group_b.end {
                                let cj = self.centre(sb, j, scratch);
                                *unclear |= open_i
                                    & near(dist2(&ci, &cj), ri + sb.radii[j] + SCREEN_MARGIN);
                                if open_i & !*unclear == 0 {
                                    break;
                                }
                            }
                        }
                    },
                );
            },
        );
        unclear
    }

    /// The lanes among `live` where set `a` and part set `p` are not proven apart (set
    /// against set, then each cluster, group and ball against each part), and those where
    /// they are proven in contact: a ball's inner ball reaches into a part by more than
    /// [`HIT_DEPTH`] plus [`SCREEN_MARGIN`] (the exact test finds that overlap too: by the same
    /// balls and closed forms when it tests the pair in this order, by an exact test of the
    /// two shapes otherwise; its box and sphere tests before either never reject shapes that
    /// overlap).
    fn parts<L: Lanes>(
        &self,
        a: usize,
        p: usize,
        live: u8,
        scratch: &mut ScreenScratch<L>,
    ) -> (u8, u8) {
        let (sa, ps) = (&self.sets[a], &self.part_sets[p]);
        let bp = splat3(&ps.bound);
        let near_sets = live
            & near(
                dist2(&scratch.bounds[a], &bp),
                sa.bound_radius + ps.bound_radius + SCREEN_MARGIN,
            );
        if near_sets == 0 || sa.radii.is_empty() || ps.parts.is_empty() {
            return (near_sets, 0);
        }
        let mut unclear = 0;
        let mut hit = 0;
        // A ball reaches the parts unless it is apart from each.
        let reach = |c: &[L; 3], r: f64| {
            let mut all_apart = lane_mask::<L>();
            for (rot, t, primitive) in &ps.parts {
                let local = Frame::splat(rot, t).point_lanes(c);
                all_apart &= apart_from(primitive, &local, r + SCREEN_MARGIN);
                if all_apart == 0 {
                    break;
                }
            }
            !all_apart
        };
        // The lanes where the inner ball of radius `inner` at `c` reaches into a part by
        // more than the hit depth and the margin.
        let reaches_into = |c: &[L; 3], inner: f64| {
            let reach = inner - HIT_DEPTH - SCREEN_MARGIN;
            let mut into = 0;
            for (rot, t, primitive) in &ps.parts {
                let local = Frame::splat(rot, t).point_lanes(c);
                into |= nearer_than(primitive, &local, reach);
            }
            into
        };
        self.visit_groups(
            a,
            near_sets,
            &mut unclear,
            scratch,
            &reach,
            &mut |g, open, unclear, scratch| {
                let group = &sa.groups[g];
                // Lanes already unclear still look for a contact among the group's balls.
                for i in group.start..group.end {
                    let open_i = open & !hit;
                    if open_i == 0 {
                        break;
                    }
                    let c = self.centre(sa, i, scratch);
                    let fresh = open_i & !*unclear;
                    if fresh != 0 {
                        *unclear |= fresh & reach(&c, sa.radii[i]);
                    }
                    let look = open_i & *unclear;
                    if look != 0 && sa.inners[i] > HIT_DEPTH + SCREEN_MARGIN {
                        hit |= look & reaches_into(&c, sa.inners[i]);
                    }
                }
            },
        );
        (unclear, hit)
    }

    /// The moving cable's segment in lanes.
    fn cable_lanes<L: Lanes>(
        &self,
        cable: &MovingCable,
        scratch: &ScreenScratch<L>,
    ) -> CableLanes<L> {
        let f = self.frame(&cable.attach, scratch);
        let a = splat3(&cable.anchor);
        let mut b = f.point(&cable.end);
        let all = lane_mask::<L>();
        let (tested, band) = match cable.clearance {
            None => (all, 0),
            Some(clearance) => {
                let along = sub3(&a, &b);
                let length = dot3(&along, &along).sqrt();
                let tested = length.gt(L::splat(clearance + SCREEN_MARGIN));
                let skipped = L::splat(clearance - SCREEN_MARGIN).gt(length);
                let scale = L::splat(clearance) / length;
                for i in 0..3 {
                    b[i] = b[i] + along[i] * scale;
                }
                (tested, all & !tested & !skipped)
            }
        };
        let ab = sub3(&b, &a);
        let inv = L::splat(1.0) / dot3(&ab, &ab);
        CableLanes {
            a,
            ab,
            inv,
            tested,
            band,
            radius: cable.radius,
        }
    }

    /// The lanes among `live` where part set `p` and the moving cable are not proven apart:
    /// a part is apart when the cable's segment, grown by its radius and the margin, lies
    /// beyond a face of the part's box (in the part's frame), or beyond a plane along the
    /// segment and an edge of the box ([`beyond_edges`]).
    fn cable_parts<L: Lanes>(&self, p: usize, cable: &CableLanes<L>, live: u8) -> u8 {
        let ps = &self.part_sets[p];
        let band = live & cable.band;
        let d2 = segment_d2(&splat3(&ps.bound), &cable.a, &cable.ab, cable.inv);
        let mut open =
            live & cable.tested & near(d2, ps.bound_radius + cable.radius + SCREEN_MARGIN);
        let reach = L::splat(cable.radius + SCREEN_MARGIN);
        let b = [
            cable.a[0] + cable.ab[0],
            cable.a[1] + cable.ab[1],
            cable.a[2] + cable.ab[2],
        ];
        let mut found = 0;
        for ((r, t, _), (lo, hi)) in ps.parts.iter().zip(&ps.boxes) {
            if open & !found == 0 {
                break;
            }
            let frame = Frame::splat(r, t);
            let (pa, pb) = (frame.point_lanes(&cable.a), frame.point_lanes(&b));
            let mut apart = 0;
            for i in 0..3 {
                apart |= (pa[i].min(pb[i]) - reach).gt(L::splat(hi[i]));
                apart |= L::splat(lo[i]).gt(pa[i].max(pb[i]) + reach);
            }
            if open & !found & !apart != 0 {
                apart |= beyond_edges(&pa, &pb, lo, hi, reach);
            }
            found |= open & !apart;
        }
        open &= found;
        band | open
    }

    /// The lanes among `live` where set `a` and the moving cable are not proven apart.
    fn cable_test<L: Lanes>(
        &self,
        a: usize,
        cable: &CableLanes<L>,
        live: u8,
        scratch: &mut ScreenScratch<L>,
    ) -> u8 {
        let sa = &self.sets[a];
        let band = live & cable.band;
        let reach = |c: &[L; 3], r: f64| {
            near(
                segment_d2(c, &cable.a, &cable.ab, cable.inv),
                r + cable.radius + SCREEN_MARGIN,
            )
        };
        let near_sets = live & cable.tested & reach(&scratch.bounds[a], sa.bound_radius);
        if near_sets == 0 || sa.radii.is_empty() {
            return band | near_sets;
        }
        let mut found = 0;
        self.visit_groups(
            a,
            near_sets,
            &mut found,
            scratch,
            &reach,
            &mut |g, open, found, scratch| {
                let group = &sa.groups[g];
                for i in group.start..group.end {
                    let open_i = open & !*found;
                    if open_i == 0 {
                        break;
                    }
                    *found |= open_i & reach(&self.centre(sa, i, scratch), sa.radii[i]);
                }
            },
        );
        band | found
    }
}

/// The moving cable's segment for one run.
#[derive(Debug, Clone, Copy)]
struct CableLanes<L> {
    a: [L; 3],
    ab: [L; 3],
    inv: L,
    /// Lanes whose cable is tested.
    tested: u8,
    /// Lanes too near the clearance's length to tell whether the cable is tested.
    band: u8,
    radius: f64,
}

/// The lanes where the segment `pa`–`pb`, grown by `reach`, is apart from the box
/// `lo`–`hi` (all in the box's frame) along an axis `d × e_i`: the segment's direction `d`
/// crossed with one of the box's edge directions. These are the separating axes of a
/// segment and a box that the box's faces miss, as when a long cable passes a box's edge
/// slantwise. Along a unit axis `n ⟂ d` the segment projects to the point `pa · n` and the
/// box to `c · n ± Σ h_k |n_k|` (centre `c`, half sizes `h`), so a gap `s` there, with
/// `s > reach |n|`, puts the two more than `reach` apart. A segment parallel to an edge
/// (`n` = 0) is never apart by that axis.
fn beyond_edges<L: Lanes>(pa: &[L; 3], pb: &[L; 3], lo: &V3, hi: &V3, reach: L) -> u8 {
    let d = sub3(pb, pa);
    let zero = L::splat(0.0);
    let mut apart = 0;
    for i in 0..3 {
        let (j, k) = ((i + 1) % 3, (i + 2) % 3);
        // `d × e_i` has no `i` component; its `j` and `k` ones are `d_k` and `−d_j`.
        let (nj, nk) = (d[k], zero - d[j]);
        let offset = |m: usize| pa[m] - L::splat((lo[m] + hi[m]) / 2.0);
        let half = |m: usize| L::splat((hi[m] - lo[m]) / 2.0);
        let gap =
            (offset(j) * nj + offset(k) * nk).abs() - (half(j) * nj.abs() + half(k) * nk.abs());
        apart |= gap.gt(zero) & (gap * gap).gt(reach * reach * (nj * nj + nk * nk));
    }
    apart
}

/// Every lane.
fn lane_mask<L: Lanes>() -> u8 {
    ((1u16 << L::WIDTH) - 1) as u8
}

impl<L: Lanes> Frame<L> {
    /// The transform of a point given per lane.
    #[inline]
    fn point_lanes(&self, p: &[L; 3]) -> [L; 3] {
        let r = &self.r;
        [
            r[0] * p[0] + r[1] * p[1] + r[2] * p[2] + self.t[0],
            r[3] * p[0] + r[4] * p[1] + r[5] * p[2] + self.t[1],
            r[6] * p[0] + r[7] * p[1] + r[8] * p[2] + self.t[2],
        ]
    }
}

/// Whether parry's intersection test takes the tool `shape` and obstacle `o` (tried once,
/// with the two a million metres apart): a pair it cannot test counts as touching in the
/// exact check, so the screen must never clear it.
fn parry_tests(shape: &MovingShape, model: &CollisionModel, o: usize) -> bool {
    let obstacle = &model.obstacle_geometry()[o].obstacle;
    let t = obstacle.pose.translation.vector;
    let far = Iso3::translation(t.x + 1e6, t.y, t.z);
    query::intersection_test(&far, &**shape.shape(), &obstacle.pose, &*obstacle.shape).is_ok()
}

/// A body the screen tests balls against: its balls, or its parts in closed form.
#[derive(Debug, Clone, Copy)]
enum Body {
    Balls(usize),
    Parts(usize),
}

impl Body {
    /// The test of ball set `balls` against this body.
    fn against(self, balls: usize) -> Test {
        match self {
            Body::Balls(b) => Test::Balls(balls, b),
            Body::Parts(p) => Test::Parts(balls, p),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use parry3d_f64::shape::{Cuboid, Segment};

    /// The distance from the segment `a`–`b` to the box `lo`–`hi`, by parry.
    fn distance(a: V3, b: V3, lo: V3, hi: V3) -> f64 {
        let half = Vec3::new(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) / 2.0;
        let centre = Iso3::translation(
            (lo[0] + hi[0]) / 2.0,
            (lo[1] + hi[1]) / 2.0,
            (lo[2] + hi[2]) / 2.0,
        );
        let segment = Segment::new(Point3::from(a), Point3::from(b));
        query::distance(&centre, &Cuboid::new(half), &Iso3::identity(), &segment)
            .expect("parry measures a box and a segment")
    }

    #[test]
    fn a_cable_passing_a_box_edge_slantwise_is_apart_by_the_edge_axes() {
        // The unit cube, and a segment across its (x = 1, y = 1) edge, 0.05 m outside it:
        // every face plane has the segment on both sides.
        let (lo, hi) = ([0.0; 3], [1.0; 3]);
        let off = 1.0 + 0.05 / 2f64.sqrt();
        let (a, b) = ([off + 2.0, off - 2.0, 0.5], [off - 2.0, off + 2.0, 0.5]);
        assert!((distance(a, b, lo, hi) - 0.05).abs() < 1e-9);
        assert_eq!(beyond_edges::<f64>(&a, &b, &lo, &hi, 0.04), 1);
        assert_eq!(beyond_edges::<f64>(&a, &b, &lo, &hi, 0.06), 0);
    }

    proptest::proptest! {
        /// What the edge axes call apart by `reach` is farther than `reach` from the box.
        #[test]
        fn apart_by_the_edge_axes_is_apart(
            a in proptest::array::uniform3(-2.0..2.0f64),
            b in proptest::array::uniform3(-2.0..2.0f64),
            lo in proptest::array::uniform3(-1.0..0.0f64),
            size in proptest::array::uniform3(0.01..1.0f64),
            reach in 0.0..0.5f64,
        ) {
            let hi = [lo[0] + size[0], lo[1] + size[1], lo[2] + size[2]];
            if beyond_edges::<f64>(&a, &b, &lo, &hi, reach) != 0 {
                let d = distance(a, b, lo, hi);
                proptest::prop_assert!(d > reach - 1e-12, "{d} within {reach}");
            }
        }
    }
}
