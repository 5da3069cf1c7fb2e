//! The independent certifier: re-checks a finished plan densely, with code of its own, and
//! proves that nothing touches *between* the states it checks.
//!
//! It shares no code path with the planner's validity checker ([`super::checker`]): link
//! poses come from a full-tree [`crate::robot::Robot::link_poses`] (not the incremental
//! update), every shape pair goes to parry's exact test unless cheap bounds computed here
//! from the exact shapes prove the two apart: parry's bounding sphere of each shape, and
//! where those overlap, a capsule around each; for a link of many shapes (a concave mesh's
//! convex pieces), a ball around each group of nearby shapes first, so that the groups far
//! from the other body are skipped whole ([`ProofBounds`], [`super::shape_groups`]; bounds
//! that cannot change a verdict: no planner spheres, no prepared pair lists); and θ is
//! computed here as `atan2(|a×b|, a·b)` from the raw tether fields.
//! Only the model data (shapes, tether parameters) is shared; of the allowed-collision
//! matrix it trusts the robot's own set-up (adjacent links and every pair its SRDF disables,
//! for any reason, as MoveIt does: [`crate::collision::Acm::is_trusted`]) and checks the
//! pairs that tetherplan's sampling found never colliding
//! ([`AllowReason::Sampled`]). Each certificate lists the pairs it trusted
//! ([`Certificate::trusted_pairs`]).
//!
//! Between two consecutive checked states, every pair that could touch is proven apart with
//! the bounds of [`super::sweep`]: if the pair's clearances at the two states sum to more than
//! the longest path its points can travel along the straight segment between them, no state
//! in between can bring them together. θ is bounded the same way by how far the tool and the
//! cable's direction can turn. A pair or a θ not proven is checked again on the two halves of
//! the segment, down to a joint step of [`MIN_SWEEP_STEP`]; what is still unproven there
//! fails the certificate. So a certified segment is safe in every state along it, not only
//! in the states checked. Each pair's clearance bound is carried along the walk (conservative
//! advancement): a pair proven apart by *d* stays proven while it travels less than *d*, so
//! exact distances are computed only where the known bound and the cheap bounds fall short,
//! and at a new state the pair is not tested again while its travel since the last proven
//! state is less than *d*.
//!
//! **The curve the robot runs.** A motion with blends ([`Motion::blends`]) is run along its
//! polyline with the corners rounded by circular arcs ([`super::blend::Curve`]), each within
//! its deviation `δ` (rad) of the polyline, near its corner. On each step of the polyline that
//! such a blend reaches, the certifier proves a *tube* safe: every configuration within `δ`,
//! joint by joint, of every state of the step. It does so with the same bounds, by counting
//! the travel along the step plus a detour of `δ` out and back on every joint (the clearances
//! at the step's ends must exceed the travel along `a → p → q → p → b` for any `p` on the
//! step and `q` within `δ` of it); θ likewise. For two links, the detour counts only the
//! joints that are not above both (those move the two together, [`SweepBounds::pair_path`]). Every point of an arc lies within its `δ` of
//! a polyline point within the blend's length of its corner, so the curve itself is proven,
//! not only the polyline it came from. The arcs lie in the convex hull of polyline points,
//! so they keep within the joint limits too. A step that the tube cannot be proven for once
//! it is as short as its margin fails the certificate (the planner then times that motion
//! along its polyline, stopping where it turns).

use super::blend::{straight_drift, Curve};
use super::certificate::{Certificate, CheckKind, TrustedPair, Violation};
use super::description::{Motion, ToolState};
use super::shape_groups::{self, ShapeGroup};
use super::sweep::{self, path_from_factors, SweepBounds};
use crate::collision::hull::{distance_from, exact_intersection, HullSupport};
use crate::collision::AllowReason;
use crate::math::{Iso3, Point3, Vec3};
use crate::tether::ReferenceDirection;
use crate::world::World;
use parry3d_f64::bounding_volume::BoundingSphere;
use parry3d_f64::query;
use parry3d_f64::shape::{Capsule, Shape, SupportMap};
use std::cell::{Cell, OnceCell};
use std::ops::ControlFlow;

/// The smallest joint step (rad) down to which the certifier halves a segment to prove a pair
/// apart or θ below the threshold between two checked states; what is still unproven at this
/// step fails the certificate.
pub const MIN_SWEEP_STEP: f64 = 1e-6;

/// A link of more shapes than this (a concave mesh's convex pieces) is tested through groups
/// of its shapes ([`shape_groups`]), with [`ProofBounds::BallsAndCapsules`]; fewer shapes
/// are tested pair by pair.
const GROUPED_ABOVE: usize = 16;

/// Settings of the dense re-check.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CertifySettings {
    /// Largest joint step (rad) between two re-checked states (default: 0.5°); the clearance
    /// proof between them halves it where needed.
    pub max_joint_step: f64,
    /// The cheap distance bounds tried before an exact distance (default:
    /// [`ProofBounds::BallsAndCapsules`]).
    pub bounds: ProofBounds,
}

/// Which cheap lower bounds on the distance of two shapes the certifier tries before parry's
/// exact test or distance. Every bound is a true lower bound, so the choice changes how much
/// exact work a certificate takes, never what it proves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ProofBounds {
    /// parry's bounding ball of each shape only (the certifier before capsule bounds; kept to
    /// cross-check the faster one).
    Balls,
    /// The balls, and a capsule around each shape (its own axis for a cylinder or a capsule,
    /// else along the longest side of its box) where the balls do not decide; and a link of
    /// many shapes tested through groups of nearby shapes, a group skipped whole where its
    /// ball is far enough ([`shape_groups`]).
    #[default]
    BallsAndCapsules,
}

impl Default for CertifySettings {
    /// ```
    /// let s = tetherplan::motion::certify::CertifySettings::default();
    /// assert!((s.max_joint_step.to_degrees() - 0.5).abs() < 1e-12);
    /// ```
    fn default() -> Self {
        CertifySettings {
            max_joint_step: 0.5f64.to_radians(),
            bounds: ProofBounds::default(),
        }
    }
}

/// Certifies motions in order, as the segments of a plan. A motion that does not start where
/// the previous one ended fails with [`CheckKind::Continuity`]: nothing jumps, the fingers
/// of a gripper included (they move in motions of their own, [`Motion::gripping`]).
pub fn certify_sequence(
    world: &World,
    motions: &[Motion],
    settings: &CertifySettings,
) -> Vec<Certificate> {
    motions
        .iter()
        .enumerate()
        .map(|(index, motion)| {
            let previous_end = index
                .checked_sub(1)
                .and_then(|i| motions[i].waypoints.last());
            match discontinuity(index, previous_end, motion.waypoints.first()) {
                Some(failure) => refused(failure),
                None => certify_motion(world, index, motion, settings),
            }
        })
        .collect()
}

/// The failure of segment `index` when it starts at `start` away from where the previous
/// segment ended (`previous_end`); `None` when they meet or either is missing.
pub fn discontinuity(
    index: usize,
    previous_end: Option<&Vec<f64>>,
    start: Option<&Vec<f64>>,
) -> Option<Violation> {
    let (end, start) = (previous_end?, start?);
    let gap = max_abs_difference(end, start);
    (gap.is_nan() || gap > 1e-9).then(|| Violation {
        check: CheckKind::Continuity,
        segment: index,
        waypoint: 0.0,
        detail: format!(
            "starts {gap:.3e} rad away from where segment {} ended",
            index.saturating_sub(1)
        ),
    })
}

/// The certificate of a segment that failed before any state was checked.
pub fn refused(failure: Violation) -> Certificate {
    Certificate {
        certified: false,
        failure: Some(failure),
        max_theta_deg: 0.0,
        states_checked: 0,
        trusted_pairs: Vec::new(),
    }
}

/// Re-checks `motion` densely, as segment `index` of a plan, and proves it safe between the
/// checked states.
pub fn certify_motion(
    world: &World,
    index: usize,
    motion: &Motion,
    settings: &CertifySettings,
) -> Certificate {
    let hulls = Hulls::new(world, settings.bounds);
    DenseChecker::new(world, &hulls, motion).certificate(index, motion, settings, None)
}

/// [`certify_motion`] of `motion`, then of its waypoints with other blends for as long as
/// `retry` asks: given each refused certificate and its blends, `retry` changes the blends
/// and returns `true` to certify again, or returns `false` to stop. Returns the last
/// certificate and the blends it was given.
///
/// Each certificate is the one [`certify_motion`] gives for its blends, to the last bit (the
/// states checked and θ included), but a walk after a refusal does not start again from the
/// first waypoint: it goes on from the last waypoint it had reached before the first stretch
/// of the polyline whose margin the new blends change (every step before it was proven with
/// the same margins, from the same states), with the clearances, separating axes and tally
/// the first walk had there.
pub fn certify_retrying(
    world: &World,
    index: usize,
    motion: &Motion,
    settings: &CertifySettings,
    mut retry: impl FnMut(&Certificate, &mut Vec<f64>) -> bool,
) -> (Certificate, Vec<f64>) {
    let hulls = Hulls::new(world, settings.bounds);
    let mut checker = DenseChecker::new(world, &hulls, motion);
    let mut blends = motion.blends.to_vec();
    let mut checkpoints = Vec::new();
    loop {
        let certificate = checker.certificate(index, motion, settings, Some(&mut checkpoints));
        if certificate.certified || !retry(&certificate, &mut blends) {
            return (certificate, blends);
        }
        let margins = Margins::new(motion.waypoints, &blends);
        let same_until = checker.margins.same_until(&margins);
        checkpoints.retain(|c: &Checkpoint| margins.along[c.waypoint] < same_until);
        checker.margins = margins;
    }
}

/// How far (rad, on every joint) the curve a motion runs may stray from the polyline's points
/// along each part of it: what its straight legs may stray from the waypoints they run
/// through ([`straight_drift`]) everywhere, plus the deviation of each blend within the
/// blend's length of its corner, along the polyline.
#[derive(Debug, Clone, Default)]
struct Margins {
    /// The polyline's length from its start to each waypoint.
    along: Vec<f64>,
    drift: f64,
    /// Whether each joint takes more than one value along the waypoints.
    moving: Vec<bool>,
    /// Each blend's stretch of the polyline (from, to, as lengths along it) and deviation.
    blends: Vec<(f64, f64, f64)>,
}

impl Margins {
    fn new(waypoints: &[Vec<f64>], blends: &[f64]) -> Self {
        let drift = straight_drift(waypoints);
        let moving = match waypoints.first() {
            Some(first) => (0..first.len())
                .map(|j| waypoints.iter().any(|q| q[j] != first[j]))
                .collect(),
            None => Vec::new(),
        };
        let mut along = vec![0.0; waypoints.len()];
        for k in 1..waypoints.len() {
            let step = waypoints[k]
                .iter()
                .zip(&waypoints[k - 1])
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>()
                .sqrt();
            along[k] = along[k - 1] + step;
        }
        if blends.iter().all(|b| !(*b > 0.0)) {
            return Margins {
                along,
                drift,
                moving,
                blends: Vec::new(),
            };
        }
        let blends = Curve::new(waypoints, blends)
            .blends()
            .iter()
            .map(|b| {
                // Padded by the drift: the legs are chords of the polyline's stretches.
                let corner = along[b.corner];
                let reach = b.length + drift;
                (corner - reach, corner + reach, b.deviation)
            })
            .collect();
        Margins {
            along,
            drift,
            moving,
            blends,
        }
    }

    /// The polyline's length up to waypoint position `at` (fractional between two).
    fn length_at(&self, at: f64) -> f64 {
        let Some(last) = self.along.len().checked_sub(1) else {
            return 0.0;
        };
        let k = (at.max(0.0).floor() as usize).min(last);
        match self.along.get(k + 1) {
            Some(next) => self.along[k] + (at - k as f64).clamp(0.0, 1.0) * (next - self.along[k]),
            None => self.along[last],
        }
    }

    /// The polyline length before which every step has the same margin by these margins as
    /// by `other` (of the same waypoints): where the first blend's stretch that only one of
    /// them has begins (∞ when they have the same blends).
    fn same_until(&self, other: &Margins) -> f64 {
        let first_not_in = |a: &Margins, b: &Margins| {
            a.blends
                .iter()
                .filter(|blend| !b.blends.contains(blend))
                .map(|&(start, _, _)| start)
                .fold(f64::INFINITY, f64::min)
        };
        first_not_in(self, other).min(first_not_in(other, self))
    }

    /// The margin of the polyline between waypoint positions `from` and `to`.
    fn between(&self, from: f64, to: f64) -> f64 {
        let (a, b) = (self.length_at(from), self.length_at(to));
        self.blends
            .iter()
            .filter(|&&(start, end, _)| b >= start && a <= end)
            .map(|&(_, _, deviation)| deviation + self.drift)
            .fold(self.drift, f64::max)
    }
}

/// The pairs the certifier trusts from the robot's set-up (any allowed reason but
/// adjacency and tetherplan's own sampling) that have a link moving along `waypoints`.
fn trusted_pairs(world: &World, waypoints: &[Vec<f64>]) -> Vec<TrustedPair> {
    let robot = world.robot();
    let moved_joints: Vec<usize> = match waypoints.first() {
        Some(first) => robot
            .dof_joints()
            .iter()
            .enumerate()
            .filter(|&(i, _)| {
                waypoints
                    .iter()
                    .any(|q| q.get(i).zip(first.get(i)).is_some_and(|(a, b)| a != b))
            })
            .map(|(_, &j)| j)
            .collect(),
        None => Vec::new(),
    };
    let mut moving = vec![false; robot.links().len()];
    for l in robot.links_moved_by(&moved_joints) {
        moving[l] = true;
    }
    let links = robot.links();
    world
        .acm()
        .allowed_pairs()
        .filter(|&(a, b, reason)| {
            reason.is_trusted()
                && reason != AllowReason::Adjacent
                && (moving[a] || moving[b])
                && !links[a].collision.is_empty()
                && !links[b].collision.is_empty()
        })
        .map(|(a, b, reason)| TrustedPair {
            link1: links[a].name.clone(),
            link2: links[b].name.clone(),
            reason: reason.as_str().to_string(),
        })
        .collect()
}

fn max_abs_difference(a: &[f64], b: &[f64]) -> f64 {
    if a.len() != b.len() {
        return f64::INFINITY;
    }
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// `a + (b − a)·t`, joint by joint.
fn lerp(a: &[f64], b: &[f64], t: f64) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| x + (y - x) * t).collect()
}

/// θ from the raw vectors, computed differently from [`crate::tether::Tether::theta`].
fn angle_between(a: &Vec3, b: &Vec3) -> Option<f64> {
    let cross = a.cross(b).norm();
    let dot = a.dot(b);
    (a.norm() > 1e-12 && b.norm() > 1e-12).then(|| cross.atan2(dot))
}

/// A failed check, and where along the segment (in waypoints).
struct Failed {
    check: CheckKind,
    at: f64,
    detail: String,
}

/// What a walk along a segment met.
#[derive(Debug, Clone, Default)]
struct Tally {
    max_theta: f64,
    states: usize,
}

/// A bound on where a shape is: a ball around it, or (for the cable) a capsule.
#[derive(Debug, Clone, Copy)]
enum Bound {
    Ball { centre: Point3, radius: f64 },
    Capsule { a: Point3, b: Point3, radius: f64 },
}

impl Bound {
    /// A lower bound (m, possibly negative) on the distance between what `self` and `other`
    /// bound; −∞ when it has no cheap bound.
    fn gap(&self, other: &Bound) -> f64 {
        match (self, other) {
            (
                Bound::Ball {
                    centre: c,
                    radius: r,
                },
                Bound::Ball {
                    centre: d,
                    radius: s,
                },
            ) => (c - d).norm() - r - s,
            (Bound::Ball { centre, radius }, Bound::Capsule { a, b, radius: r })
            | (Bound::Capsule { a, b, radius: r }, Bound::Ball { centre, radius }) => {
                let ab = b - a;
                let t = ((centre - a).dot(&ab) / ab.norm_squared().max(f64::MIN_POSITIVE))
                    .clamp(0.0, 1.0);
                (centre - (a + ab * t)).norm() - radius - r
            }
            (Bound::Capsule { .. }, Bound::Capsule { .. }) => f64::NEG_INFINITY,
        }
    }
}

/// The shape of a placement: one of the model's, or the cable's capsule at one state.
#[derive(Clone, Copy)]
enum ShapeOf<'a> {
    Model(&'a dyn Shape),
    Cable(Capsule),
}

impl ShapeOf<'_> {
    fn get(&self) -> &dyn Shape {
        match self {
            ShapeOf::Model(shape) => *shape,
            ShapeOf::Cable(capsule) => capsule,
        }
    }
}

/// What the certifier derives once from each of the model's shapes: parry's bounding sphere
/// of it in its own frame, and for a convex hull its hill-climbing support map (the exact
/// hull: a faster way to the same support points), built when an exact test first needs it
/// (the bounds decide most pairs, and a mesh robot has hundreds of pieces).
struct ShapeData {
    ball: BoundingSphere,
    /// A capsule holding the shape, in its own frame: `(a, b, radius)`.
    capsule: Option<(Point3, Point3, f64)>,
    hull: OnceCell<Option<HullSupport>>,
}

impl ShapeData {
    fn of(shape: &dyn Shape, bounds: ProofBounds) -> Self {
        ShapeData {
            ball: shape.compute_local_bounding_sphere(),
            capsule: match bounds {
                ProofBounds::Balls => None,
                ProofBounds::BallsAndCapsules => Some(capsule_around(shape)),
            },
            hull: OnceCell::new(),
        }
    }

    /// The support map of `shape` (the shape this data was derived from), for a hull.
    fn hull(&self, shape: &dyn Shape) -> Option<&HullSupport> {
        self.hull.get_or_init(|| HullSupport::of(shape)).as_ref()
    }
}

/// A capsule `(a, b, radius)` holding `shape`, in its frame: a capsule itself; a cylinder's
/// axis with its radius; else the segment through the middle of its box along the box's
/// longest side, with the half diagonal of the other two sides for radius (every point of the
/// box is that near the segment).
fn capsule_around(shape: &dyn Shape) -> (Point3, Point3, f64) {
    if let Some(capsule) = shape.as_capsule() {
        return (capsule.segment.a, capsule.segment.b, capsule.radius);
    }
    if let Some(cylinder) = shape.as_cylinder() {
        let h = Vec3::y() * cylinder.half_height;
        return (Point3::from(-h), Point3::from(h), cylinder.radius);
    }
    let aabb = shape.compute_local_aabb();
    let (centre, half) = (aabb.center(), aabb.half_extents());
    let long = half.imax();
    let mut along = Vec3::zeros();
    along[long] = half[long];
    let across = (half.norm_squared() - half[long] * half[long])
        .max(0.0)
        .sqrt();
    (centre - along, centre + along, across)
}

/// The [`ShapeData`] of every shape of the model, built once per certified motion.
struct Hulls {
    /// Per link, per shape.
    links: Vec<Vec<ShapeData>>,
    /// Where each link's shapes begin in [`DenseChecker::still_links`] (every link's, placed
    /// once), and their end (one more entry).
    link_start: Vec<usize>,
    /// Per link, the groups of its shapes (none for a link of few shapes, or with
    /// [`ProofBounds::Balls`]), their balls in the link frame.
    groups: Vec<Vec<ShapeGroup>>,
    /// Where each link's groups begin in [`DenseChecker::still_centres`], and their end.
    group_start: Vec<usize>,
    tool: Vec<ShapeData>,
    obstacles: Vec<ShapeData>,
}

impl Hulls {
    fn new(world: &World, bounds: ProofBounds) -> Self {
        let mut link_start = vec![0];
        for link in world.robot().links() {
            link_start.push(link_start[link_start.len() - 1] + link.collision.len());
        }
        let links: Vec<Vec<ShapeData>> = world
            .robot()
            .links()
            .iter()
            .map(|l| {
                l.collision
                    .iter()
                    .map(|s| ShapeData::of(&*s.shape, bounds))
                    .collect()
            })
            .collect();
        let groups: Vec<Vec<ShapeGroup>> = world
            .robot()
            .links()
            .iter()
            .zip(&links)
            .map(|(link, data)| {
                if bounds == ProofBounds::Balls || data.len() <= GROUPED_ABOVE {
                    return Vec::new();
                }
                let balls: Vec<(Point3, f64)> = link
                    .collision
                    .iter()
                    .zip(data)
                    .map(|(s, d)| (s.origin * d.ball.center, d.ball.radius))
                    .collect();
                // √n shapes a group: about as many groups as shapes in each.
                shape_groups::pack(&balls, (data.len() as f64).sqrt().ceil() as usize)
            })
            .collect();
        let mut group_start = vec![0];
        for link_groups in &groups {
            group_start.push(group_start[group_start.len() - 1] + link_groups.len());
        }
        Hulls {
            link_start,
            links,
            groups,
            group_start,
            tool: world
                .tool()
                .shapes
                .iter()
                .map(|s| ShapeData::of(&*s.shape, bounds))
                .collect(),
            obstacles: world
                .obstacles()
                .iter()
                .map(|o| ShapeData::of(&*o.shape, bounds))
                .collect(),
        }
    }
}

/// A shape placed in the world at one state, with its bound.
#[derive(Clone, Copy)]
struct Placement<'a> {
    shape: ShapeOf<'a>,
    /// What the certifier derived from the shape (none for the cable).
    data: Option<&'a ShapeData>,
    pose: Iso3,
    bound: Bound,
    /// A capsule holding the shape, in the world (`a`, `b`, radius): a second bound, for
    /// where the ball does not decide.
    capsule: Option<(Point3, Point3, f64)>,
}

impl<'a> Placement<'a> {
    /// `shape` (with its [`ShapeData`]) at `pose`, bounded by parry's bounding sphere of it.
    fn of(shape: &'a dyn Shape, data: &'a ShapeData, pose: Iso3) -> Self {
        Placement {
            shape: ShapeOf::Model(shape),
            data: Some(data),
            pose,
            bound: Bound::Ball {
                centre: pose * data.ball.center,
                radius: data.ball.radius,
            },
            capsule: data.capsule.map(|(a, b, r)| (pose * a, pose * b, r)),
        }
    }

    /// The capsule of `radius` around the world segment `a`–`b`.
    fn cable(a: Point3, b: Point3, radius: f64) -> Self {
        Placement {
            shape: ShapeOf::Cable(Capsule::new(a, b, radius)),
            data: None,
            pose: Iso3::identity(),
            bound: Bound::Capsule { a, b, radius },
            capsule: Some((a, b, radius)),
        }
    }

    /// The shape's hill-climbing support map, for a convex hull.
    fn hull(&self) -> Option<&'a HullSupport> {
        self.data.and_then(|data| data.hull(self.shape.get()))
    }
}

/// Something the certifier keeps apart from other things.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Body {
    Link(usize),
    Tool,
    Obstacle(usize),
    Cable,
}

/// Two bodies that must not touch.
#[derive(Debug, Clone, Copy)]
struct Pair {
    x: Body,
    y: Body,
}

/// A walk's proof up to one waypoint ([`DenseChecker::walk`]): enough to go on from there
/// as the walk would have.
struct Checkpoint<'a> {
    waypoint: usize,
    /// The state at the waypoint.
    state: Placed<'a>,
    tally: Tally,
    /// [`DenseChecker::clearance`] and [`DenseChecker::checked_once`] there.
    clearance: Vec<f64>,
    checked_once: bool,
    /// [`DenseChecker::axes`] there, pair after pair.
    axes: Vec<Vec3>,
}

/// Everything the checks read of one state.
#[derive(Clone)]
struct Placed<'a> {
    /// Position along the segment, in waypoints.
    at: f64,
    q: Vec<f64>,
    /// The moving links' shapes in the world, link after link (link `l`'s from
    /// [`DenseChecker::moving_start`]`[l]`; the still links' are in
    /// [`DenseChecker::still_links`]).
    links: Vec<Placement<'a>>,
    /// The centres of the moving grouped links' group balls in the world, link after link
    /// (link `l`'s from [`DenseChecker::moving_group_start`]`[l]`).
    group_centres: Vec<Point3>,
    /// The tool's shapes in the world.
    tool: Vec<Placement<'a>>,
    /// The part of the cable that is an obstacle here, if any.
    cable: Vec<Placement<'a>>,
    /// Distance (m) from the tool's cable connection point to the anchor.
    cable_length: f64,
    /// θ (rad) while the tool moves, else 0.
    theta: f64,
}

impl Body {
    /// Where the body's travel is in [`Travel::bodies`], for a robot of `link_count` links:
    /// the links' first, then the tool's, the cable's and the obstacles' (0).
    fn slot(self, link_count: usize) -> usize {
        match self {
            Body::Link(l) => l,
            Body::Tool => link_count,
            Body::Cable => link_count + 1,
            Body::Obstacle(_) => link_count + 2,
        }
    }
}

/// Bounds on how far each body can travel along one straight step, and on how far θ can
/// change.
struct Travel {
    /// Per body, at its [`Body::slot`].
    bodies: Vec<f64>,
    /// With a detour (a blend's tube): each link's travel along the step alone, and the
    /// detour's travel on each joint that moves along the motion (2 δ; rad, or m for a
    /// prismatic joint).
    detour: Option<(Vec<f64>, f64)>,
    theta: f64,
}

impl Travel {
    /// The two bodies' travel together, given their [`Body::slot`]s.
    fn of_pair(&self, [x, y]: [usize; 2]) -> f64 {
        self.bodies[x] + self.bodies[y]
    }
}

/// The travel bounds of a step, or why they are not bounded ([`DenseChecker::travel`]).
type StepTravel = Result<Travel, Unproven>;

/// Why a step between two states is not yet proven safe.
struct Unproven {
    check: CheckKind,
    what: String,
}

/// The checks of one segment.
struct DenseChecker<'a> {
    world: &'a World,
    hulls: &'a Hulls,
    tool_was_grasped: bool,
    /// Whether there is a tool (and its cable) at all ([`ToolState::Absent`]).
    tool_present: bool,
    /// The arm holding the tool: its TCP link and the tool's pose in that link's frame.
    holder: Option<(usize, Iso3)>,
    /// Where the tool rests, when no arm holds it.
    resting: Iso3,
    /// An arm named by the segment that the world does not have.
    unknown_arm: Option<String>,
    /// In a close or an open ([`Motion::gripping`]): the gripping arm, and the indices (in a
    /// full configuration) of its finger joints, the only joints that may move.
    gripping: Option<(String, Vec<usize>)>,
    bounds: SweepBounds,
    /// How far the tool's shapes and its cable connection point are from the holder's TCP.
    tool_reach: f64,
    connection_reach: f64,
    obstacles: Vec<Placement<'a>>,
    /// Every pair that must not touch.
    pairs: Vec<Pair>,
    /// Each pair's two [`Body::slot`]s.
    slots: Vec<[usize; 2]>,
    /// The factors of each pair of links' [`SweepBounds::pair_path`] on a detour of the same
    /// travel on every joint that moves along the motion ([`SweepBounds::pair_path_factors`]):
    /// pair `i`'s are `detour_factors[s..m]` (its first link's) and `[m..e]` (its second's),
    /// `[s, m, e] = detour_split[i]`; none for other pairs.
    detour_factors: Vec<f64>,
    detour_split: Vec<[usize; 3]>,
    /// For each pair, whether neither body moves along the motion: the pair is the same at
    /// every state (bitwise: its joints keep their values), so checking it once is enough.
    still: Vec<bool>,
    /// Whether a state has been checked: the still pairs are then known apart.
    checked_once: bool,
    /// Per link, whether no joint above it moves along the motion: its shapes are the same at
    /// every state, and placed once, in [`DenseChecker::still_links`].
    link_still: Vec<bool>,
    /// Where each link's shapes begin in [`Placed::links`] (only the moving links' are there),
    /// and their end; likewise its groups in [`Placed::group_centres`].
    moving_start: Vec<usize>,
    moving_group_start: Vec<usize>,
    /// The shapes of every link at the first state placed (link `l`'s from
    /// [`Hulls::link_start`]`[l]`), and their groups' centres: those of the still links are
    /// read from here.
    still_links: Vec<Placement<'a>>,
    still_centres: Vec<Point3>,
    /// For each pair, a lower bound (m) on its clearance at the last state proven safe (the
    /// end of the last step proven); −∞ where not known.
    clearance: Vec<f64>,
    /// For each pair, the separating axis each of its shape pairs' exact test last found
    /// (shape `i` of `x` and `j` of `y` at `i * shapes of y + j`): the next test of that
    /// pair starts from it.
    axes: Vec<Vec<Cell<Vec3>>>,
    /// Scratch for the bounds at the end of the step being proven.
    next_clearance: Vec<f64>,
    /// Scratch link poses.
    poses: Vec<Iso3>,
    /// The buffers of states no longer needed ([`Placed::links`], [`Placed::group_centres`]),
    /// for the next states placed.
    spare: Vec<(Vec<Placement<'a>>, Vec<Point3>)>,
    /// How far the curve may stray from the polyline's points along it.
    margins: Margins,
}

impl<'a> DenseChecker<'a> {
    /// The checks of `motion`: the tool where [`Motion::tool`] says, and the links that may
    /// touch it those of the holder's gripper and of the gripping arm's
    /// ([`Motion::gripping`]).
    fn new(world: &'a World, hulls: &'a Hulls, motion: &Motion) -> Self {
        let mut unknown_arm = None;
        let mut group_of = |arm: &str| match world.arm(arm) {
            Ok(group) => Some(group),
            Err(_) => {
                unknown_arm.get_or_insert_with(|| arm.to_string());
                None
            }
        };
        let (holder, resting, mut touching) = match motion.tool {
            ToolState::Held { arm, grasp } => match group_of(arm) {
                Some(group) => (
                    Some((group.chain().tip_link(), grasp.inverse())),
                    Iso3::identity(),
                    group.gripper_links().to_vec(),
                ),
                None => (None, Iso3::identity(), Vec::new()),
            },
            ToolState::Resting { pose } => (None, *pose, Vec::new()),
            ToolState::Absent => (None, Iso3::identity(), Vec::new()),
        };
        let gripping = motion.gripping.and_then(&mut group_of).map(|group| {
            touching.extend_from_slice(group.gripper_links());
            let fingers = group.fingers().map_or(&[][..], |f| &f.dof_indices[..]);
            (group.name().to_string(), fingers.to_vec())
        });
        let tool_present = *motion.tool != ToolState::Absent;
        let tool_in_holder = holder.map_or(Iso3::identity(), |(_, pose)| pose);
        let pairs = pairs(world, &touching, tool_present);
        let link_count = world.robot().links().len();
        let slots = pairs
            .iter()
            .map(|pair| [pair.x.slot(link_count), pair.y.slot(link_count)])
            .collect();
        let mut checker = DenseChecker {
            world,
            hulls,
            tool_was_grasped: motion.tool_was_grasped,
            tool_present,
            holder,
            resting,
            unknown_arm,
            gripping,
            bounds: SweepBounds::new(world.robot()),
            tool_reach: sweep::reach(&tool_in_holder, &world.tool().shapes),
            connection_reach: (tool_in_holder * Point3::from(world.tether().connection_point))
                .coords
                .norm(),
            obstacles: world
                .obstacles()
                .iter()
                .zip(&hulls.obstacles)
                .map(|(o, hull)| Placement::of(&*o.shape, hull, o.pose))
                .collect(),
            clearance: vec![f64::NEG_INFINITY; pairs.len()],
            next_clearance: vec![f64::NEG_INFINITY; pairs.len()],
            axes: pairs
                .iter()
                .map(|pair| {
                    let count = shape_count(world, pair.x) * shape_count(world, pair.y);
                    vec![Cell::new(Vec3::zeros()); count]
                })
                .collect(),
            still: vec![false; pairs.len()],
            checked_once: false,
            link_still: Vec::new(),
            moving_start: Vec::new(),
            moving_group_start: Vec::new(),
            still_links: Vec::new(),
            still_centres: Vec::new(),
            detour_factors: Vec::new(),
            detour_split: Vec::new(),
            pairs,
            slots,
            poses: vec![Iso3::identity(); world.robot().links().len()],
            spare: Vec::new(),
            margins: Margins::new(motion.waypoints, motion.blends),
        };
        checker.still = checker.still_pairs();
        (checker.detour_factors, checker.detour_split) = checker.detour_factors();
        checker.find_still_links();
        checker
    }

    /// [`DenseChecker::detour_factors`] and [`DenseChecker::detour_split`].
    fn detour_factors(&self) -> (Vec<f64>, Vec<[usize; 3]>) {
        let mut factors = Vec::new();
        let split = self
            .pairs
            .iter()
            .map(|pair| {
                let start = factors.len();
                let firsts = match (pair.x, pair.y) {
                    (Body::Link(x), Body::Link(y)) => {
                        self.bounds
                            .pair_path_factors(x, y, &self.margins.moving, &mut factors)
                    }
                    _ => 0,
                };
                [start, start + firsts, factors.len()]
            })
            .collect();
        (factors, split)
    }

    /// The deviation margin (rad) of the step from `a` to `b`.
    fn margin(&self, a: &Placed, b: &Placed) -> f64 {
        self.margins.between(a.at, b.at)
    }

    /// The certificate of `motion` (this checker's, with its current margins) as segment
    /// `index`, from a walk along its waypoints ([`DenseChecker::walk`]).
    fn certificate(
        &mut self,
        index: usize,
        motion: &Motion,
        settings: &CertifySettings,
        checkpoints: Option<&mut Vec<Checkpoint<'a>>>,
    ) -> Certificate {
        let mut tally = Tally::default();
        let outcome = self.walk(
            motion.waypoints,
            settings.max_joint_step,
            &mut tally,
            checkpoints,
        );
        Certificate {
            certified: outcome.is_ok(),
            failure: outcome.err().map(|failed| Violation {
                check: failed.check,
                segment: index,
                waypoint: failed.at,
                detail: failed.detail,
            }),
            max_theta_deg: tally.max_theta.to_degrees(),
            states_checked: tally.states,
            trusted_pairs: trusted_pairs(self.world, motion.waypoints),
        }
    }

    /// Checks the states along `waypoints`, at most `max_step` apart, and proves the
    /// segment safe between each two.
    ///
    /// Given `checkpoints`, the walk goes on from the last of them if there is one (then
    /// `tally` becomes its tally), and adds one at each waypoint it then reaches but the last.
    fn walk(
        &mut self,
        waypoints: &[Vec<f64>],
        max_step: f64,
        tally: &mut Tally,
        mut checkpoints: Option<&mut Vec<Checkpoint<'a>>>,
    ) -> Result<(), Failed> {
        if let Some(arm) = &self.unknown_arm {
            return Err(Failed {
                check: CheckKind::Collision,
                at: 0.0,
                detail: format!("unknown arm `{arm}`"),
            });
        }
        let Some(last) = waypoints.len().checked_sub(1) else {
            return Err(Failed {
                check: CheckKind::Continuity,
                at: 0.0,
                detail: "segment has no waypoints".into(),
            });
        };
        if let Some((arm, fingers)) = &self.gripping {
            let names = self.world.robot().dof_joints();
            for (k, q) in waypoints.iter().enumerate() {
                let moved = (0..q.len().min(waypoints[0].len()))
                    .find(|i| !fingers.contains(i) && q[*i] != waypoints[0][*i]);
                if let Some(i) = moved {
                    return Err(Failed {
                        check: CheckKind::Continuity,
                        at: k as f64,
                        detail: format!(
                            "`{}` moves while {arm} grips: only its finger joints may",
                            names
                                .get(i)
                                .map_or("?", |&j| &self.world.robot().joints()[j].name)
                        ),
                    });
                }
            }
        }
        let mut previous: Option<Placed> = None;
        let mut start = 0;
        if let Some(checkpoint) = checkpoints.as_deref().and_then(|c| c.last()) {
            previous = Some(self.restore(checkpoint, tally));
            start = checkpoint.waypoint;
        }
        for k in start..=last {
            let steps = if k == last {
                1
            } else {
                let gap = max_abs_difference(&waypoints[k], &waypoints[k + 1]);
                ((gap / max_step).ceil() as usize).max(1)
            };
            let resumed = k == start && previous.is_some();
            for s in usize::from(resumed)..steps {
                let t = s as f64 / steps as f64;
                let q = if k == last {
                    waypoints[k].clone()
                } else {
                    lerp(&waypoints[k], &waypoints[k + 1], t)
                };
                let (state, travel) = self.visit(q, k as f64 + t, previous.as_ref(), tally)?;
                if let Some(before) = &previous {
                    // `visit` bounded the step from `before`; never skip its proof.
                    let travel = travel.unwrap_or_else(|| self.travel(before, &state));
                    self.sweep(before, &state, travel, tally)?;
                }
                if let (0, true, Some(checkpoints)) = (s, k < last, checkpoints.as_deref_mut()) {
                    checkpoints.push(self.checkpoint(k, &state, tally));
                }
                if let Some(done) = previous.replace(state) {
                    self.recycle(done);
                }
            }
        }
        Ok(())
    }

    /// What the walk has proven when it reaches waypoint `waypoint` at `state`.
    fn checkpoint(&self, waypoint: usize, state: &Placed<'a>, tally: &Tally) -> Checkpoint<'a> {
        Checkpoint {
            waypoint,
            state: state.clone(),
            tally: tally.clone(),
            clearance: self.clearance.clone(),
            checked_once: self.checked_once,
            axes: self.axes.iter().flatten().map(Cell::get).collect(),
        }
    }

    /// The walk's proof as at `checkpoint`, into `tally`; its state, to walk on from.
    fn restore(&mut self, checkpoint: &Checkpoint<'a>, tally: &mut Tally) -> Placed<'a> {
        tally.clone_from(&checkpoint.tally);
        self.clearance.clone_from(&checkpoint.clearance);
        for (axis, &saved) in self.axes.iter().flatten().zip(&checkpoint.axes) {
            axis.set(saved);
        }
        self.checked_once = checkpoint.checked_once;
        checkpoint.state.clone()
    }

    /// Places and checks one state, reached by a straight step from `from` (the last state
    /// proven, whose clearances [`DenseChecker::clearance`] holds) if given; with the bounds on
    /// that step's travel ([`DenseChecker::travel`]), which its proof reads again.
    fn visit(
        &mut self,
        q: Vec<f64>,
        at: f64,
        from: Option<&Placed<'a>>,
        tally: &mut Tally,
    ) -> Result<(Placed<'a>, Option<StepTravel>), Failed> {
        tally.states += 1;
        let state = self
            .place(q, at)
            .map_err(|(check, detail)| Failed { check, at, detail })?;
        let travel = from.map(|from| self.travel(from, &state));
        let known_travel = travel.as_ref().and_then(|t| t.as_ref().ok());
        self.check(&state, known_travel)
            .map_err(|(check, detail)| Failed { check, at, detail })?;
        self.checked_once = true;
        tally.max_theta = tally.max_theta.max(state.theta);
        Ok((state, travel))
    }

    /// Proves the straight step from `a` to `b` safe, halving it where needed; `travel` is
    /// [`DenseChecker::travel`] of the step.
    fn sweep(
        &mut self,
        a: &Placed<'a>,
        b: &Placed<'a>,
        travel: StepTravel,
        tally: &mut Tally,
    ) -> Result<(), Failed> {
        let Some(unproven) = self.unproven(a, b, travel) else {
            return Ok(());
        };
        let step = max_abs_difference(&a.q, &b.q);
        if step <= MIN_SWEEP_STEP {
            return Err(Failed {
                check: unproven.check,
                at: a.at,
                detail: format!(
                    "{} between waypoint positions {:.6} and {:.6}, steps of {MIN_SWEEP_STEP:e} rad apart",
                    unproven.what, a.at, b.at
                ),
            });
        }
        let margin = self.margin(a, b);
        if margin > 0.0 && step <= margin {
            // Shorter steps cannot prove the tube: its detour does not shrink with them.
            return Err(Failed {
                check: unproven.check,
                at: a.at,
                detail: format!(
                    "{} within the blend's deviation of {margin:.2e} rad between waypoint positions {:.6} and {:.6}",
                    unproven.what, a.at, b.at
                ),
            });
        }
        let (middle, first_half) =
            self.visit(lerp(&a.q, &b.q, 0.5), (a.at + b.at) / 2.0, Some(a), tally)?;
        let first_half = first_half.unwrap_or_else(|| self.travel(a, &middle));
        self.sweep(a, &middle, first_half, tally)?;
        let second_half = self.travel(&middle, b);
        self.sweep(&middle, b, second_half, tally)?;
        self.recycle(middle);
        Ok(())
    }

    /// The tool's world pose at the current scratch link poses.
    fn tool_pose(&self) -> Iso3 {
        match self.holder {
            Some((tip, tool_in_tip)) => self.poses[tip] * tool_in_tip,
            None => self.resting,
        }
    }

    /// The world geometry of configuration `q` and its θ; fails on a joint outside its
    /// limits or an undefined cable direction.
    fn place(&mut self, q: Vec<f64>, at: f64) -> Result<Placed<'a>, (CheckKind, String)> {
        let world = self.world;
        let robot = world.robot();
        if q.len() != robot.dof() || q.iter().any(|v| !v.is_finite()) {
            return Err((
                CheckKind::JointLimits,
                format!(
                    "configuration has {} finite values, robot has {} joints",
                    q.iter().filter(|v| v.is_finite()).count(),
                    robot.dof()
                ),
            ));
        }
        for (i, &j) in robot.dof_joints().iter().enumerate() {
            let joint = &robot.joints()[j];
            if q[i] < joint.lower - 1e-9 || q[i] > joint.upper + 1e-9 {
                return Err((
                    CheckKind::JointLimits,
                    format!(
                        "{} = {:.4} outside [{:.4}, {:.4}]",
                        joint.name, q[i], joint.lower, joint.upper
                    ),
                ));
            }
        }
        robot.link_poses(&q, &world.root_pose(), &mut self.poses);
        if self.still_links.is_empty() {
            let (mut links, mut centres) = Default::default();
            self.placed_links(|_| true, &mut links, &mut centres);
            (self.still_links, self.still_centres) = (links, centres);
        }
        let (mut links, mut group_centres) = self.spare.pop().unwrap_or_default();
        self.placed_links(|l| !self.link_still[l], &mut links, &mut group_centres);
        if !self.tool_present {
            // No tool, no cable, no θ: a cable of length 0 never passes the grasp
            // clearance, so [`DenseChecker::travel`] gives it no travel.
            return Ok(Placed {
                at,
                q,
                links,
                group_centres,
                tool: Vec::new(),
                cable: Vec::new(),
                cable_length: 0.0,
                theta: 0.0,
            });
        }
        let tool_pose = self.tool_pose();
        let tool = world
            .tool()
            .shapes
            .iter()
            .zip(&self.hulls.tool)
            .map(|(s, hull)| Placement::of(&*s.shape, hull, tool_pose * s.origin))
            .collect();
        let tether = world.tether();
        let connection = tool_pose * Point3::from(tether.connection_point);
        let anchor = Point3::from(tether.anchor);
        let along = anchor - connection;
        let cable_length = along.norm();
        let cable_end = if !self.tool_was_grasped {
            Some(connection)
        } else if cable_length > tether.grasp_clearance {
            Some(connection + along * (tether.grasp_clearance / cable_length))
        } else {
            None
        };
        let cable = cable_end
            .map(|end| Placement::cable(anchor, end, tether.cable_radius))
            .into_iter()
            .collect();
        let theta = if self.holder.is_some() {
            let b = tool_pose.rotation * tether.connection_point;
            let a = match tether.reference {
                ReferenceDirection::WorldZ => Vec3::z(),
                ReferenceDirection::Cable => along,
            };
            angle_between(&a, &b).ok_or((
                CheckKind::Theta,
                "cable direction undefined (zero-length cable)".to_string(),
            ))?
        } else {
            0.0
        };
        Ok(Placed {
            at,
            q,
            links,
            group_centres,
            tool,
            cable,
            cable_length,
            theta,
        })
    }

    /// The shapes of the links that `wanted` picks, and their groups' centres, at the scratch
    /// link poses, link after link, into `shapes` and `centres` (emptied first).
    fn placed_links(
        &self,
        wanted: impl Fn(usize) -> bool,
        shapes: &mut Vec<Placement<'a>>,
        centres: &mut Vec<Point3>,
    ) {
        let hulls = self.hulls;
        let chosen = || {
            let links = self.world.robot().links().iter().zip(&self.poses);
            links.enumerate().filter(|(l, _)| wanted(*l))
        };
        shapes.clear();
        shapes.extend(chosen().flat_map(|(l, (link, pose))| {
            link.collision
                .iter()
                .zip(&hulls.links[l])
                .map(move |(s, data)| Placement::of(&*s.shape, data, pose * s.origin))
        }));
        centres.clear();
        centres.extend(
            chosen()
                .filter(|(l, _)| !hulls.groups[*l].is_empty())
                .flat_map(|(l, (_, pose))| hulls.groups[l].iter().map(move |g| pose * g.centre)),
        );
    }

    /// Keeps the buffers of a state no longer needed for the next one placed.
    fn recycle(&mut self, state: Placed<'a>) {
        self.spare.push((state.links, state.group_centres));
    }

    /// The shapes of `body` at `state`.
    fn body<'s>(&'s self, body: Body, state: &'s Placed<'a>) -> Shapes<'s, 'a> {
        match body {
            Body::Link(l) => {
                let (hulls, still) = (self.hulls, self.link_still[l]);
                // Still links are placed once per motion, the moving ones at each state.
                let (shapes, shape_start, centres, group_start) = if still {
                    (
                        &self.still_links,
                        &hulls.link_start,
                        &self.still_centres,
                        &hulls.group_start,
                    )
                } else {
                    (
                        &state.links,
                        &self.moving_start,
                        &state.group_centres,
                        &self.moving_group_start,
                    )
                };
                Shapes {
                    pieces: &shapes[shape_start[l]..shape_start[l + 1]],
                    groups: &hulls.groups[l],
                    centres: &centres[group_start[l]..group_start[l + 1]],
                }
            }
            Body::Tool => Shapes::plain(&state.tool),
            Body::Obstacle(o) => Shapes::plain(std::slice::from_ref(&self.obstacles[o])),
            Body::Cable => Shapes::plain(&state.cable),
        }
    }

    fn name(&self, body: Body) -> &str {
        match body {
            Body::Link(l) => &self.world.robot().links()[l].name,
            Body::Tool => "the tool",
            Body::Obstacle(o) => &self.world.obstacles()[o].name,
            Body::Cable => "the cable",
        }
    }

    /// "x hits y", and for two links the rule that has the pair checked and what geometry
    /// each is tested as.
    fn hit(&self, pair: &Pair) -> String {
        let hit = format!("{} hits {}", self.name(pair.x), self.name(pair.y));
        match (pair.x, pair.y) {
            (Body::Link(a), Body::Link(b)) => {
                let links = self.world.robot().links();
                format!(
                    "{hit} ({}; {}: {}; {}: {})",
                    self.world.acm().pair_rule(a, b),
                    links[a].name,
                    links[a].geometry_summary(),
                    links[b].name,
                    links[b].geometry_summary()
                )
            }
            _ => hit,
        }
    }

    /// The check that fails when `pair` touches.
    fn check_of(&self, pair: &Pair) -> CheckKind {
        match pair.x {
            Body::Cable => self.cable_check(),
            _ => CheckKind::Collision,
        }
    }

    /// The check that fails when something touches the cable.
    fn cable_check(&self) -> CheckKind {
        if self.tool_was_grasped {
            CheckKind::CableAfterGrasp
        } else {
            CheckKind::CableBeforeGrasp
        }
    }

    /// Which links do not move along the motion ([`DenseChecker::link_still`], from
    /// [`Margins::moving`]), and where the moving links' shapes and groups go in a placed
    /// state.
    fn find_still_links(&mut self) {
        let links = self.world.robot().links().len();
        self.link_still = (0..links)
            .map(|l| !self.bounds.moved_by(l, &self.margins.moving))
            .collect();
        let (mut shapes, mut groups) = (vec![0], vec![0]);
        for l in 0..links {
            let moving = !self.link_still[l];
            let count = |start: &[usize]| usize::from(moving) * (start[l + 1] - start[l]);
            shapes.push(shapes[l] + count(&self.hulls.link_start));
            groups.push(groups[l] + count(&self.hulls.group_start));
        }
        (self.moving_start, self.moving_group_start) = (shapes, groups);
    }

    /// Which pairs do not move along the motion ([`DenseChecker::still`]), from
    /// [`Margins::moving`].
    fn still_pairs(&self) -> Vec<bool> {
        let moving = &self.margins.moving;
        let tool_still = self
            .holder
            .is_none_or(|(tip, _)| !self.bounds.moved_by(tip, moving));
        let still = |body: Body| match body {
            Body::Link(l) => !self.bounds.moved_by(l, moving),
            Body::Tool | Body::Cable => tool_still,
            Body::Obstacle(_) => true,
        };
        self.pairs
            .iter()
            .map(|pair| still(pair.x) && still(pair.y))
            .collect()
    }

    /// The checks of one placed state: collisions, the cable and θ; the pairs that do not
    /// move only at the first state checked. With `travel`, the bounds on how far the bodies
    /// moved from the last state proven: a pair whose clearance there exceeds its two bodies'
    /// travel cannot touch here, and is not tested again.
    fn check(
        &self,
        state: &Placed<'a>,
        travel: Option<&Travel>,
    ) -> Result<(), (CheckKind, String)> {
        let pairs = self.pairs.iter().zip(&self.slots).zip(&self.axes);
        for (((pair, &slots), axes), (&still, &known)) in
            pairs.zip(self.still.iter().zip(&self.clearance))
        {
            if still && self.checked_once {
                continue;
            }
            if travel.is_some_and(|travel| known > travel.of_pair(slots)) {
                continue;
            }
            if touch(self.body(pair.x, state), self.body(pair.y, state), axes) {
                let what = match pair.x {
                    Body::Cable => format!("{} touches the cable", self.name(pair.y)),
                    Body::Tool => format!("tool hits {}", self.name(pair.y)),
                    _ => self.hit(pair),
                };
                return Err((self.check_of(pair), what));
            }
        }
        let threshold = self.world.tether().threshold;
        if state.theta > threshold {
            return Err((
                CheckKind::Theta,
                format!(
                    "θ = {:.2}° above the {:.2}° threshold",
                    state.theta.to_degrees(),
                    threshold.to_degrees()
                ),
            ));
        }
        Ok(())
    }

    /// How far everything can travel along the straight step from `a` to `b` (and, with a
    /// deviation margin, out to the tube's edge and back); `Err` when the cable's end may come
    /// or go within the step (it passes the grasp clearance).
    fn travel(&self, a: &Placed<'a>, b: &Placed<'a>) -> StepTravel {
        // Along the step, and out to the tube's edge and back on every joint.
        // Only the joints that move along the motion stray: the curve lies in the affine
        // span of the waypoints, where the others keep their value.
        let detour = 2.0 * self.margin(a, b);
        let dq: Vec<f64> =
            b.q.iter()
                .zip(&a.q)
                .enumerate()
                .map(|(j, (y, x))| {
                    let moving = self.margins.moving.get(j).copied().unwrap_or(true);
                    (y - x).abs() + if moving { detour } else { 0.0 }
                })
                .collect();
        let link_count = self.world.robot().links().len();
        let mut bodies = Vec::with_capacity(link_count + 3);
        bodies.extend((0..link_count).map(|l| self.bounds.link_path(l, &dq)));
        let detour = (detour > 0.0).then(|| {
            let along: Vec<f64> = b.q.iter().zip(&a.q).map(|(y, x)| y - x).collect();
            let step = (0..link_count)
                .map(|l| self.bounds.link_path(l, &along))
                .collect();
            (step, detour)
        });
        let (tool, connection, turn) = match self.holder {
            Some((tip, _)) => (
                self.bounds.path_within(tip, self.tool_reach, &dq),
                self.bounds.path_within(tip, self.connection_reach, &dq),
                self.bounds.rotation(tip, &dq),
            ),
            None => (0.0, 0.0, 0.0),
        };
        // The cable's points move with its end near the tool, which moves up to
        // (1 + clearance / length) times as far as the connection point.
        let shortest = (a.cable_length + b.cable_length - connection) / 2.0;
        let longest = (a.cable_length + b.cable_length + connection) / 2.0;
        let clearance = if self.tool_was_grasped {
            self.world.tether().grasp_clearance
        } else {
            0.0
        };
        let cable = match (a.cable.is_empty(), b.cable.is_empty()) {
            (true, true) if longest <= clearance => 0.0,
            (false, false) if shortest > clearance => connection * (1.0 + clearance / shortest),
            _ => {
                return Err(Unproven {
                    check: self.cable_check(),
                    what: "the cable's end passes the grasp clearance".into(),
                })
            }
        };
        // With the cable as reference, its direction turns by at most the connection point's
        // path over the cable's length.
        let reference_turn = match self.world.tether().reference {
            ReferenceDirection::WorldZ => 0.0,
            ReferenceDirection::Cable if shortest > 0.0 => connection / shortest,
            ReferenceDirection::Cable => f64::INFINITY,
        };
        bodies.extend([tool, cable, 0.0]);
        Ok(Travel {
            bodies,
            detour,
            theta: turn + reference_turn,
        })
    }

    /// The first pair (or θ) not proven safe along the straight step from `a` to `b`, if any,
    /// given the step's `travel`. When all are proven, the pairs' clearance bounds move on to
    /// `b`.
    fn unproven(&mut self, a: &Placed<'a>, b: &Placed<'a>, travel: StepTravel) -> Option<Unproven> {
        let travel = match travel {
            Ok(travel) => travel,
            Err(unproven) => return Some(unproven),
        };
        if self.holder.is_some() {
            let threshold = self.world.tether().threshold;
            if (a.theta + b.theta + travel.theta) / 2.0 > threshold {
                return Some(Unproven {
                    check: CheckKind::Theta,
                    what: format!(
                        "θ not proven below the {:.2}° threshold",
                        threshold.to_degrees()
                    ),
                });
            }
        }
        let mut next = std::mem::take(&mut self.next_clearance);
        let unproven = self.prove_pairs(a, b, &travel, &mut next);
        if unproven.is_none() {
            next = std::mem::replace(&mut self.clearance, next);
        }
        self.next_clearance = next;
        unproven
    }

    /// Proves every pair apart along the step from `a` to `b` (see
    /// [`DenseChecker::unproven`]), writing their clearance bounds at `b` to `next_clearance`;
    /// the first pair not proven, if any.
    fn prove_pairs(
        &self,
        a: &Placed<'a>,
        b: &Placed<'a>,
        travel: &Travel,
        next_clearance: &mut [f64],
    ) -> Option<Unproven> {
        let count = self.pairs.len();
        let (slots, clearance) = (&self.slots[..count], &self.clearance[..count]);
        let next_clearance = &mut next_clearance[..count];
        for i in 0..count {
            let mut reach = travel.of_pair(slots[i]);
            let known = clearance[i];
            if known > reach {
                // Proven by the clearance known at the start, with the two bodies' own travel.
                // A tighter reach would only tighten the clearance carried on; the verdicts
                // of later steps do not depend on it (prove_apart's last test is exact at
                // both ends).
                next_clearance[i] = known - reach;
                continue;
            }
            let pair = self.pairs[i];
            // Two links' distance changes on the tube's detour only by the joints that are
            // not above both (the step's own travel counted as before).
            if let (Some((step, detour)), Body::Link(x), Body::Link(y)) =
                (&travel.detour, pair.x, pair.y)
            {
                let [start, middle, end] = self.detour_split[i];
                let factors = &self.detour_factors;
                let (own_x, own_y) = (&factors[start..middle], &factors[middle..end]);
                reach = reach.min(step[x] + step[y] + path_from_factors(*detour, own_x, own_y));
            }
            next_clearance[i] = if reach == 0.0 {
                // Neither moves: the checks of the two states decide.
                known
            } else {
                let ends = [
                    (self.body(pair.x, a), self.body(pair.y, a)),
                    (self.body(pair.x, b), self.body(pair.y, b)),
                ];
                match prove_apart(ends, known, reach, &self.axes[i]) {
                    Some(clearance) => clearance,
                    None => {
                        return Some(Unproven {
                            check: self.check_of(&pair),
                            what: format!(
                                "{} and {} not proven apart",
                                self.name(pair.x),
                                self.name(pair.y)
                            ),
                        })
                    }
                }
            };
        }
        None
    }
}

/// Every pair of bodies the certifier keeps apart, in the order it reports them: link
/// against link (but for the pairs the allowed-collision matrix allows by construction) and
/// against each obstacle, the tool against every link but the holding gripper's
/// (`gripper_links`) and against the obstacles, then the cable against every link; the
/// tool's and the cable's only when there is a tool (`tool_present`).
fn pairs(world: &World, gripper_links: &[usize], tool_present: bool) -> Vec<Pair> {
    let links = world.robot().links();
    let shaped: Vec<usize> = (0..links.len())
        .filter(|&l| !links[l].collision.is_empty())
        .collect();
    let obstacles = 0..world.obstacles().len();
    let mut pairs = Vec::new();
    for (i, &a) in shaped.iter().enumerate() {
        for &b in &shaped[i + 1..] {
            if !world.acm().is_trusted(a, b) {
                pairs.push(Pair {
                    x: Body::Link(a),
                    y: Body::Link(b),
                });
            }
        }
        for o in obstacles.clone() {
            pairs.push(Pair {
                x: Body::Link(a),
                y: Body::Obstacle(o),
            });
        }
    }
    if !tool_present {
        return pairs;
    }
    for &l in &shaped {
        if !gripper_links.contains(&l) {
            pairs.push(Pair {
                x: Body::Tool,
                y: Body::Link(l),
            });
        }
    }
    for o in obstacles {
        pairs.push(Pair {
            x: Body::Tool,
            y: Body::Obstacle(o),
        });
    }
    for &l in &shaped {
        pairs.push(Pair {
            x: Body::Cable,
            y: Body::Link(l),
        });
    }
    pairs
}

/// Proves two bodies apart along a step in which their points travel at most `reach` (m)
/// together, given their shapes at the step's two ends and `known`, a lower bound on their
/// clearance at its start. If their clearances at the two ends sum to more than `reach`, no
/// state in between brings them together. Returns a lower bound on their clearance at the
/// step's end, or `None` when not proven. Exact distances are computed only when the cheaper
/// bounds (the known clearance, the bounding balls) do not prove it; `axes` as in
/// [`exact_gap`].
fn prove_apart(
    ends: [(Shapes, Shapes); 2],
    known: f64,
    reach: f64,
    axes: &[Cell<Vec3>],
) -> Option<f64> {
    let [(xa, ya), (xb, yb)] = ends;
    if [xa, ya, xb, yb]
        .iter()
        .any(|shapes| shapes.pieces.is_empty())
    {
        // Only the cable can be missing, and [`DenseChecker::travel`] proves it missing all
        // along the step (or refuses the step): nothing to prove, nothing known after it.
        return Some(f64::NEG_INFINITY);
    }
    let known = if known.is_finite() {
        known
    } else {
        ball_gap(xa, ya)
    };
    if known > reach {
        return Some(known - reach);
    }
    let start = known.max(0.0);
    let end = ball_gap(xb, yb);
    if start + end.max(0.0) > reach {
        return Some(end.max(known - reach));
    }
    let end = exact_gap(xb, yb, axes);
    if start + end > reach {
        return Some(end);
    }
    (exact_gap(xa, ya, axes) + end > reach).then_some(end)
}

/// A body's shapes at one state, with the groups of a link of many shapes.
#[derive(Clone, Copy)]
struct Shapes<'s, 'a> {
    pieces: &'s [Placement<'a>],
    /// The groups of `pieces` (none: tested pair by pair), and their balls' centres here.
    groups: &'s [ShapeGroup],
    centres: &'s [Point3],
}

impl<'s, 'a> Shapes<'s, 'a> {
    /// `pieces`, not grouped.
    fn plain(pieces: &'s [Placement<'a>]) -> Self {
        Shapes {
            pieces,
            groups: &[],
            centres: &[],
        }
    }

    /// The ball of group `g`.
    fn group_ball(&self, g: usize) -> Bound {
        Bound::Ball {
            centre: self.centres[g],
            radius: self.groups[g].radius,
        }
    }
}

/// Calls `visit(i, j)` for shape pairs `i` of `x` and `j` of `y`, skipping those that are
/// surely more than `cutoff` (m) apart by their groups' balls; `visit` gives the cutoff from
/// then on, or `Break` to stop. With neither body grouped, every pair is visited in order.
/// Else the pairs of groups (or of a group and a shape of the other body) are visited
/// nearest first by their balls, until the rest are all beyond the cutoff: a pair skipped
/// has a lower bound above the cutoff, since each shape's ball lies in its group's. A NaN
/// bound (of a group, or as the cutoff) never skips a pair.
fn for_near_pairs(
    x: Shapes,
    y: Shapes,
    mut cutoff: f64,
    mut visit: impl FnMut(usize, usize) -> ControlFlow<(), f64>,
) {
    if x.groups.is_empty() && y.groups.is_empty() {
        for i in 0..x.pieces.len() {
            for j in 0..y.pieces.len() {
                if visit(i, j).is_break() {
                    return;
                }
            }
        }
        return;
    }
    // Groups or single shapes of each side: (lower bound, index on x, on y).
    let (x_single, y_single) = (x.groups.is_empty(), y.groups.is_empty());
    let bound = |shapes: &Shapes, single: bool, i: usize| {
        if single {
            shapes.pieces[i].bound
        } else {
            shapes.group_ball(i)
        }
    };
    let count = |shapes: &Shapes, single: bool| {
        if single {
            shapes.pieces.len()
        } else {
            shapes.groups.len()
        }
    };
    let mut blocks = Vec::with_capacity(count(&x, x_single) * count(&y, y_single));
    for i in 0..count(&x, x_single) {
        let bx = bound(&x, x_single, i);
        for j in 0..count(&y, y_single) {
            let lower = bx.gap(&bound(&y, y_single, j));
            // NaN first: never skipped.
            blocks.push((
                if lower.is_nan() {
                    f64::NEG_INFINITY
                } else {
                    lower
                },
                i,
                j,
            ));
        }
    }
    blocks.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
    for (lower, bi, bj) in blocks {
        if lower > cutoff {
            return;
        }
        let (one_x, one_y) = ([bi], [bj]);
        let xs = if x_single {
            &one_x[..]
        } else {
            &x.groups[bi].members
        };
        let ys = if y_single {
            &one_y[..]
        } else {
            &y.groups[bj].members
        };
        for &i in xs {
            for &j in ys {
                match visit(i, j) {
                    ControlFlow::Continue(next) => cutoff = next,
                    ControlFlow::Break(()) => return,
                }
            }
        }
    }
}

/// The smallest lower bound on the distance between the shapes of `x` and those of `y` from
/// their bounds; +∞ when either has none, NaN when a bound it reaches is NaN (which proves
/// nothing; a group whose ball is NaN is always reached).
fn ball_gap(x: Shapes, y: Shapes) -> f64 {
    let mut nearest = f64::INFINITY;
    for_near_pairs(x, y, nearest, |i, j| {
        nearest = nan_min(nearest, gap(&x.pieces[i], &y.pieces[j], nearest));
        ControlFlow::Continue(nearest)
    });
    nearest
}

// `!(balls > enough)`: a NaN bound is not enough.
#[allow(clippy::neg_cmp_op_on_partial_ord)]
/// A lower bound (m, possibly negative; NaN if a bound is) on the distance between `p` and
/// `q`: their balls' gap, or where that is not above `enough` and both have a capsule, the
/// larger of it and the capsules' gap. So `min(enough, gap)` is `min(enough, the larger of
/// the two gaps)` whatever `enough` is.
fn gap(p: &Placement, q: &Placement, enough: f64) -> f64 {
    let balls = p.bound.gap(&q.bound);
    if !(balls > enough) {
        if let (Some((a, b, r)), Some((c, d, s))) = (p.capsule, q.capsule) {
            // Less 10 nm against rounding in the closest points.
            let capsules = segments_distance(&a, &b, &c, &d) - r - s - 1e-8;
            if balls.is_nan() || capsules.is_nan() {
                return f64::NAN;
            }
            return balls.max(capsules);
        }
    }
    balls
}

/// The distance between the segments `a`–`b` and `c`–`d` (either may be a point, shorter than
/// 1 nm), from their closest points: each parameter clamped to its segment, the other's then
/// recomputed (Ericson, "Real-Time Collision Detection", 5.1.9); −∞ (no bound) for segments
/// within 1e-4 rad of parallel, where those points are ill-conditioned.
fn segments_distance(a: &Point3, b: &Point3, c: &Point3, d: &Point3) -> f64 {
    let (u, v, w) = (b - a, d - c, a - c);
    let (uu, vv, uv, uw, vw) = (u.dot(&u), v.dot(&v), u.dot(&v), u.dot(&w), v.dot(&w));
    let tiny = 1e-18;
    let (s, t) = if uu <= tiny && vv <= tiny {
        (0.0, 0.0)
    } else if uu <= tiny {
        (0.0, (vw / vv).clamp(0.0, 1.0))
    } else if vv <= tiny {
        ((-uw / uu).clamp(0.0, 1.0), 0.0)
    } else {
        let denominator = uu * vv - uv * uv;
        if denominator <= 1e-8 * uu * vv {
            return f64::NEG_INFINITY;
        }
        let s = ((uv * vw - vv * uw) / denominator).clamp(0.0, 1.0);
        let t = (uv * s + vw) / vv;
        if t < 0.0 {
            ((-uw / uu).clamp(0.0, 1.0), 0.0)
        } else if t > 1.0 {
            (((uv - uw) / uu).clamp(0.0, 1.0), 1.0)
        } else {
            (s, t)
        }
    };
    ((a + u * s) - (c + v * t)).norm()
}

/// The smaller of `a` and `b`, NaN if either is (unlike `f64::min`, which drops a NaN).
fn nan_min(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else {
        a.min(b)
    }
}

// `!(gap >= nearest)`: a NaN bound is measured, never skipped.
#[allow(clippy::neg_cmp_op_on_partial_ord)]
/// The distance (m) between the shapes of `x` and those of `y`: the exact distance of each
/// shape pair whose bounds could be nearer than the nearest pair so far (a NaN bound could
/// be: it is measured); NaN if any measured distance is. `axes`: the shape pairs'
/// remembered separating axes (`p` of `x` and `q` of `y` at `p * y.pieces.len() + q`; a missing
/// one is none), which GJK starts from and updates.
fn exact_gap(x: Shapes, y: Shapes, axes: &[Cell<Vec3>]) -> f64 {
    let mut nearest = f64::INFINITY;
    for_near_pairs(x, y, nearest, |i, j| {
        let (p, q) = (&x.pieces[i], &y.pieces[j]);
        if !(gap(p, q, nearest) >= nearest) {
            nearest = nan_min(nearest, distance(p, q, axes.get(i * y.pieces.len() + j)));
        }
        ControlFlow::Continue(nearest)
    });
    nearest
}

// `!(gap > 0.0)`: a NaN bound never counts as apart.
#[allow(clippy::neg_cmp_op_on_partial_ord)]
/// Whether any shape of `x` touches any of `y`. A NaN bound never counts as apart. `axes`
/// as in [`exact_gap`].
fn touch(x: Shapes, y: Shapes, axes: &[Cell<Vec3>]) -> bool {
    let mut hit = false;
    for_near_pairs(x, y, 0.0, |i, j| {
        let (p, q) = (&x.pieces[i], &y.pieces[j]);
        hit = !(gap(p, q, 0.0) > 0.0) && exact_touch(p, q, axes.get(i * y.pieces.len() + j));
        if hit {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(0.0)
        }
    });
    hit
}

/// Number of shapes of `body` ([`DenseChecker::body`]; the cable is one capsule).
fn shape_count(world: &World, body: Body) -> usize {
    match body {
        Body::Link(l) => world.robot().links()[l].collision.len(),
        Body::Tool => world.tool().shapes.len(),
        Body::Obstacle(_) | Body::Cable => 1,
    }
}

/// parry's exact intersection test of two placed shapes (GJK on the hill-climbing support
/// map where one is a hull, from the pair's remembered separating `axis`; a GJK that stalls
/// counts as touching). An unsupported shape pair is treated as touching: the certifier
/// never passes what it cannot check.
fn exact_touch(p: &Placement, q: &Placement, axis: Option<&Cell<Vec3>>) -> bool {
    let (p_hull, q_hull) = (p.hull(), q.hull());
    if p_hull.is_some() || q_hull.is_some() {
        let mut start = axis.map_or(Vec3::zeros(), Cell::get);
        if let Some(hit) = exact_intersection(
            &p.pose,
            p.shape.get(),
            p_hull,
            &q.pose,
            q.shape.get(),
            q_hull,
            &mut start,
        ) {
            if let Some(axis) = axis {
                axis.set(start);
            }
            return hit;
        }
    }
    query::intersection_test(&p.pose, p.shape.get(), &q.pose, q.shape.get()).unwrap_or(true)
}

/// The distance (m) between two placed shapes (GJK on the hill-climbing support map where
/// one is a hull, from the pair's remembered separating `axis`); 0 for an unsupported pair,
/// which is then never proven apart.
fn distance(p: &Placement, q: &Placement, axis: Option<&Cell<Vec3>>) -> f64 {
    let (p_hull, q_hull) = (p.hull(), q.hull());
    if p_hull.is_some() || q_hull.is_some() {
        let gp: Option<&dyn SupportMap> = match p_hull {
            Some(h) => Some(h),
            None => p.shape.get().as_support_map(),
        };
        let gq: Option<&dyn SupportMap> = match q_hull {
            Some(h) => Some(h),
            None => q.shape.get().as_support_map(),
        };
        if let (Some(gp), Some(gq)) = (gp, gq) {
            let mut start = axis.map_or(Vec3::zeros(), Cell::get);
            let distance = distance_from(&p.pose.inv_mul(&q.pose), gp, gq, &mut start);
            if let Some(axis) = axis {
                axis.set(start);
            }
            return distance;
        }
    }
    query::distance(&p.pose, p.shape.get(), &q.pose, q.shape.get()).unwrap_or(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use parry3d_f64::shape::Ball;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn ball_at(shape: &Ball, centre: Point3, radius: f64) -> Placement<'_> {
        Placement {
            shape: ShapeOf::Model(shape),
            data: None,
            pose: Iso3::translation(centre.x, centre.y, centre.z),
            bound: Bound::Ball { centre, radius },
            capsule: None,
        }
    }

    fn plain<'s, 'a>(pieces: &'s [Placement<'a>]) -> Shapes<'s, 'a> {
        Shapes::plain(pieces)
    }

    fn random_point(rng: &mut ChaCha8Rng, scale: f64) -> Point3 {
        Point3::new(
            rng.random_range(-scale..scale),
            rng.random_range(-scale..scale),
            rng.random_range(-scale..scale),
        )
    }

    /// The segment distance is never above the distance of any two points of the segments,
    /// and comes within a sampling step of the nearest sampled pair (or gives no bound).
    #[test]
    fn segments_distance_is_a_tight_lower_bound() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let mut bounded = 0;
        for case in 0..2000 {
            let (a, mut b, c, d) = (
                random_point(&mut rng, 0.3),
                random_point(&mut rng, 0.3),
                random_point(&mut rng, 0.3),
                random_point(&mut rng, 0.3),
            );
            if case % 10 == 0 {
                b = a; // a point
            }
            let got = segments_distance(&a, &b, &c, &d);
            let n = 200;
            let mut nearest = f64::INFINITY;
            for i in 0..=n {
                let p = a + (b - a) * (i as f64 / n as f64);
                for j in 0..=n {
                    let q = c + (d - c) * (j as f64 / n as f64);
                    nearest = nearest.min((p - q).norm());
                }
            }
            assert!(got <= nearest + 1e-12, "case {case}: {got} > {nearest}");
            if got.is_finite() {
                let step = ((b - a).norm() + (d - c).norm()) / n as f64;
                assert!(got >= nearest - step, "case {case}: {got} ≪ {nearest}");
                bounded += 1;
            }
        }
        assert!(bounded > 1900, "{bounded} of 2000 bounded");
    }

    /// Every support point of a shape (its farthest point in a direction) lies in the capsule
    /// around it, and the gap of two placed shapes never exceeds parry's distance.
    #[test]
    fn the_capsules_hold_their_shapes_and_their_gaps_are_lower_bounds() {
        use crate::math::UnitQuat;
        use parry3d_f64::shape::SharedShape;
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let cloud: Vec<Point3> = (0..30).map(|_| random_point(&mut rng, 0.05)).collect();
        let shapes = [
            SharedShape::cylinder(0.1, 0.03),
            SharedShape::capsule_z(0.07, 0.02),
            SharedShape::cuboid(0.02, 0.09, 0.04),
            SharedShape::ball(0.05),
            SharedShape::cone(0.06, 0.03),
            SharedShape::convex_hull(&cloud).expect("a hull"),
        ];
        for shape in &shapes {
            let (a, b, r) = capsule_around(&**shape);
            let support = shape.as_support_map().expect("a support map");
            for _ in 0..500 {
                let dir = random_point(&mut rng, 1.0).coords;
                let p = support.local_support_point(&dir);
                let d = Bound::Capsule { a, b, radius: 0.0 }.gap(&Bound::Ball {
                    centre: p,
                    radius: 0.0,
                });
                assert!(d <= r + 1e-12, "{:?}: {d} > {r}", shape.shape_type());
            }
        }
        let data: Vec<ShapeData> = shapes
            .iter()
            .map(|s| ShapeData::of(&**s, ProofBounds::BallsAndCapsules))
            .collect();
        let mut decided = 0;
        for _ in 0..5000 {
            let (i, j) = (
                rng.random_range(0..shapes.len()),
                rng.random_range(0..shapes.len()),
            );
            let pose = |rng: &mut ChaCha8Rng| {
                Iso3::from_parts(
                    random_point(rng, 0.15).coords.into(),
                    UnitQuat::from_scaled_axis(random_point(rng, 3.0).coords),
                )
            };
            let (pa, pb) = (pose(&mut rng), pose(&mut rng));
            let p = Placement::of(&*shapes[i], &data[i], pa);
            let q = Placement::of(&*shapes[j], &data[j], pb);
            let exact = query::distance(&pa, &*shapes[i], &pb, &*shapes[j]).expect("convex");
            let cheap = gap(&p, &q, f64::INFINITY);
            assert!(cheap <= exact + 1e-12, "{i} {j}: {cheap} > {exact}");
            decided += usize::from(cheap > p.bound.gap(&q.bound) && cheap > 0.0);
        }
        // The capsules decide pairs that the balls alone do not.
        assert!(decided > 500, "{decided}");
    }

    #[test]
    fn a_nan_bound_never_proves_apart() {
        let shape = Ball::new(0.1);
        let far = ball_at(&shape, Point3::new(5.0, 0.0, 0.0), 0.1);
        let near = ball_at(&shape, Point3::new(0.0, 0.0, 0.0), 0.1);
        // Overlapping `near`, with a bound that went NaN.
        let lost = Placement {
            bound: Bound::Ball {
                centre: Point3::new(f64::NAN, 0.0, 0.0),
                radius: 0.1,
            },
            ..ball_at(&shape, Point3::new(0.05, 0.0, 0.0), 0.1)
        };
        assert!(ball_gap(plain(&[near]), plain(&[far])) > 4.0);
        assert!(ball_gap(plain(&[near]), plain(&[lost, far])).is_nan());
        assert!(ball_gap(plain(&[near]), plain(&[far, lost])).is_nan());
        // A NaN bound is not "apart": the exact test runs, and finds the overlap.
        assert!(touch(plain(&[lost]), plain(&[near]), &[]));
        assert!(!touch(plain(&[far]), plain(&[near]), &[]));
        assert!(
            exact_gap(plain(&[near]), plain(&[lost]), &[]).partial_cmp(&0.0)
                != Some(std::cmp::Ordering::Greater)
        );
        assert_eq!(
            prove_apart(
                [
                    (plain(&[near]), plain(&[lost])),
                    (plain(&[near]), plain(&[lost]))
                ],
                f64::NEG_INFINITY,
                0.01,
                &[]
            ),
            None
        );
        assert!(prove_apart(
            [
                (plain(&[near]), plain(&[far])),
                (plain(&[near]), plain(&[far]))
            ],
            f64::NEG_INFINITY,
            0.01,
            &[]
        )
        .is_some());
    }

    /// The groups of `body` (balls placed at the identity), about `size` shapes each, and
    /// their centres.
    fn grouped(body: &[Placement], size: usize) -> (Vec<ShapeGroup>, Vec<Point3>) {
        let balls: Vec<_> = body
            .iter()
            .map(|p| match p.bound {
                Bound::Ball { centre, radius } => (centre, radius),
                Bound::Capsule { .. } => unreachable!("balls only"),
            })
            .collect();
        let groups = shape_groups::pack(&balls, size);
        let centres = groups.iter().map(|g| g.centre).collect();
        (groups, centres)
    }

    #[test]
    fn a_nan_bound_in_a_group_is_never_skipped() {
        let shape = Ball::new(0.1);
        let mut many: Vec<Placement> = (0..20)
            .map(|i| ball_at(&shape, Point3::new(10.0 + f64::from(i), 0.0, 0.0), 0.1))
            .collect();
        // Overlapping `near`, with a bound that went NaN, among far ones.
        many[7] = Placement {
            bound: Bound::Ball {
                centre: Point3::new(f64::NAN, 0.0, 0.0),
                radius: 0.1,
            },
            ..ball_at(&shape, Point3::new(0.05, 0.0, 0.0), 0.1)
        };
        let (groups, centres) = grouped(&many, 4);
        let x = Shapes {
            pieces: &many,
            groups: &groups,
            centres: &centres,
        };
        let near = [ball_at(&shape, Point3::origin(), 0.1)];
        assert!(ball_gap(x, plain(&near)).is_nan());
        assert!(touch(x, plain(&near), &[]));
        assert!(
            exact_gap(x, plain(&near), &[]).partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater)
        );
    }

    #[test]
    fn groups_give_the_answers_of_every_pair() {
        let shape = Ball::new(1.0);
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for round in 0..200 {
            // A body of many balls, and another of a few, near it or not.
            let many: Vec<Placement> = (0..rng.random_range(17..60))
                .map(|_| ball_at(&shape, random_point(&mut rng, 1.0), 1.0))
                .collect();
            let offset = random_point(&mut rng, 4.0).coords;
            let few: Vec<Placement> = (0..rng.random_range(1..5))
                .map(|_| ball_at(&shape, random_point(&mut rng, 0.5) + offset, 1.0))
                .collect();
            let (many_groups, many_centres) = grouped(&many, rng.random_range(1..10));
            let (few_groups, few_centres) = grouped(&few, rng.random_range(1..10));
            let grouped = |pieces, groups, centres| Shapes {
                pieces,
                groups,
                centres,
            };
            let x = grouped(&many[..], &many_groups[..], &many_centres[..]);
            let y_grouped = grouped(&few[..], &few_groups[..], &few_centres[..]);
            for y in [plain(&few), y_grouped] {
                for (a, b) in [(x, y), (y, x)] {
                    let (pa, pb) = (plain(a.pieces), plain(b.pieces));
                    assert_eq!(ball_gap(a, b), ball_gap(pa, pb), "round {round}");
                    let exact = exact_gap(a, b, &[]);
                    assert!(
                        (exact - exact_gap(pa, pb, &[])).abs() < 1e-9,
                        "round {round}"
                    );
                    assert_eq!(touch(a, b, &[]), touch(pa, pb, &[]), "round {round}");
                }
            }
        }
    }
}
