//! The independent certifier: re-checks a finished plan densely, with code of its own, and
//! proves that nothing touches *between* the states it checks.
//!
//! It shares no code path with the planner's validity checker ([`super::checker`]): link
//! poses come from a full-tree [`crate::robot::Robot::link_poses`] (not the incremental
//! update), every shape pair goes to parry's exact test unless parry's own bounding spheres
//! of the two shapes are apart (a cull computed here that cannot change a verdict: no planner
//! spheres, no prepared pair lists), and θ is computed here as `atan2(|a×b|, a·b)` from the
//! raw tether fields.
//! Only the model data (shapes, tether parameters) is shared; of the allowed-collision
//! matrix it trusts only the structural entries (adjacent links, pairs that always overlap,
//! and pairs the user disabled), and checks the pairs that sampling found "never" colliding.
//!
//! Between two consecutive checked states, every pair that could touch is proven apart with
//! the bounds of [`super::sweep`]: if the pair's clearances at the two states sum to more than
//! the longest path its points can travel along the straight segment between them, no state
//! in between can bring them together. θ is bounded the same way by how far the tool and the
//! cable's direction can turn. A pair or a θ not proven is checked again on the two halves of
//! the segment, down to a joint step of [`MIN_SWEEP_STEP`]; what is still unproven there
//! fails the certificate. So a certified segment is safe in every state along it, not only
//! in the states checked.

use super::sweep::{self, SweepBounds};
use crate::collision::{Acm, AllowReason};
use crate::math::{Iso3, Point3, Vec3};
use crate::plan::{Certificate, CheckKind, Segment, SegmentKind, ToolState, Violation};
use crate::tether::ReferenceDirection;
use crate::world::World;
use parry3d_f64::query;
use parry3d_f64::shape::{Capsule, Shape};

/// The smallest joint step (rad) down to which the certifier halves a segment to prove a pair
/// apart or θ below the threshold between two checked states; what is still unproven at this
/// step fails the certificate.
pub const MIN_SWEEP_STEP: f64 = 1e-6;

/// Settings of the dense re-check.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CertifySettings {
    /// Largest joint step (rad) between two re-checked states (default: 0.5°); the clearance
    /// proof between them halves it where needed.
    pub max_joint_step: f64,
}

impl Default for CertifySettings {
    /// ```
    /// let s = tetherplan::motion::certify::CertifySettings::default();
    /// assert!((s.max_joint_step.to_degrees() - 0.5).abs() < 1e-12);
    /// ```
    fn default() -> Self {
        CertifySettings {
            max_joint_step: 0.5f64.to_radians(),
        }
    }
}

/// Certifies every segment of a plan in order. The whole cable is an obstacle until the
/// first transfer (the grasp); after it, all but the grasp clearance. A segment that does
/// not start where the previous one ended fails with [`CheckKind::Continuity`].
pub fn certify_segments(
    world: &World,
    segments: &[Segment],
    settings: &CertifySettings,
) -> Vec<Certificate> {
    let mut grasped = false;
    segments
        .iter()
        .enumerate()
        .map(|(index, segment)| {
            grasped |= segment.kind == SegmentKind::Transfer;
            let previous_end = index
                .checked_sub(1)
                .and_then(|i| segments[i].waypoints.last());
            match discontinuity(index, previous_end, segment.waypoints.first()) {
                Some(failure) => refused(failure),
                None => certify_segment(world, index, segment, grasped, settings),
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
    }
}

/// Re-checks one segment densely and proves it safe between the checked states.
/// `tool_was_grasped` is whether the tool has been in a gripper at or before this segment
/// (before that, touching the cable at all is a failure).
pub fn certify_segment(
    world: &World,
    index: usize,
    segment: &Segment,
    tool_was_grasped: bool,
    settings: &CertifySettings,
) -> Certificate {
    certify_motion(
        world,
        index,
        &segment.waypoints,
        &segment.tool,
        tool_was_grasped,
        settings,
    )
}

/// [`certify_segment`] of the motion through `waypoints` with the tool `tool`, as segment
/// `index` of a plan.
pub fn certify_motion(
    world: &World,
    index: usize,
    waypoints: &[Vec<f64>],
    tool: &ToolState,
    tool_was_grasped: bool,
    settings: &CertifySettings,
) -> Certificate {
    let mut checker = DenseChecker::new(world, tool, tool_was_grasped);
    let mut tally = Tally::default();
    let outcome = checker.walk(waypoints, settings.max_joint_step, &mut tally);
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
    }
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
#[derive(Default)]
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
    /// The bounding ball of `shape` at `pose` (in the frame `pose` is given in).
    fn ball_of(pose: &Iso3, shape: &dyn Shape) -> Bound {
        let local = shape.compute_local_bounding_sphere();
        Bound::Ball {
            centre: pose * local.center,
            radius: local.radius,
        }
    }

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

/// A shape placed in the world at one state, with its bound.
#[derive(Debug, Clone, Copy)]
struct Placement {
    pose: Iso3,
    bound: Bound,
}

impl Placement {
    fn of(pose: Iso3, shape: &dyn Shape) -> Placement {
        Placement {
            pose,
            bound: Bound::ball_of(&pose, shape),
        }
    }
}

/// Everything the checks read of one state.
struct Placed {
    /// Position along the segment, in waypoints.
    at: f64,
    q: Vec<f64>,
    /// For each link, its shapes in the world.
    links: Vec<Vec<Placement>>,
    /// The tool's shapes in the world.
    tool: Vec<Placement>,
    /// Distance (m) from the tool's cable connection point to the anchor.
    cable_length: f64,
    /// The part of the cable that is an obstacle here, if any, and its placement.
    cable: Option<(Capsule, Placement)>,
    /// θ (rad) while the tool moves, else 0.
    theta: f64,
}

/// One side of a pair along a segment: its shapes at the segment's two ends and how far any
/// point of it can travel in between.
struct Swept<'s> {
    shapes: [&'s [&'s dyn Shape]; 2],
    placements: [&'s [Placement]; 2],
    path: f64,
}

/// Whether every shape of `x` provably stays apart from every shape of `y` along the segment:
/// their clearances at its two ends sum to more than their combined paths.
fn swept_apart(x: &Swept, y: &Swept) -> bool {
    let reach = x.path + y.path;
    if reach == 0.0 {
        // Neither moves: the checks of the two states decide.
        return true;
    }
    let exact = |end: usize, i: usize, j: usize| {
        distance(
            &x.placements[end][i].pose,
            x.shapes[end][i],
            &y.placements[end][j].pose,
            y.shapes[end][j],
        )
    };
    (0..x.placements[0].len()).all(|i| {
        (0..y.placements[0].len()).all(|j| {
            let gap = |end: usize| x.placements[end][i].bound.gap(&y.placements[end][j].bound);
            let (mut first, mut second) = (gap(0), gap(1));
            if first.max(0.0) + second.max(0.0) > reach {
                return true;
            }
            first = exact(0, i, j);
            if first + second.max(0.0) > reach {
                return true;
            }
            second = exact(1, i, j);
            first + second > reach
        })
    })
}

/// Why a segment between two states is not yet proven safe.
struct Unproven {
    check: CheckKind,
    what: String,
}

/// The checks of one segment.
struct DenseChecker<'a> {
    world: &'a World,
    acm: &'a Acm,
    tool_was_grasped: bool,
    /// The arm holding the tool: its TCP link and the tool's pose in that link's frame.
    holder: Option<(usize, Iso3)>,
    /// Where the tool rests, when no arm holds it.
    resting: Iso3,
    /// An arm named by the segment that the world does not have.
    unknown_arm: Option<String>,
    /// Links the tool may touch: the holding gripper's, when held.
    gripper_links: &'a [usize],
    bounds: SweepBounds,
    /// How far the tool's shapes and its cable connection point are from the holder's TCP.
    tool_reach: f64,
    connection_reach: f64,
    link_shapes: Vec<Vec<&'a dyn Shape>>,
    tool_shapes: Vec<&'a dyn Shape>,
    obstacle_shapes: Vec<&'a dyn Shape>,
    obstacles: Vec<Placement>,
    /// Scratch link poses.
    poses: Vec<Iso3>,
}

impl<'a> DenseChecker<'a> {
    fn new(world: &'a World, tool: &ToolState, tool_was_grasped: bool) -> Self {
        let (holder, resting, unknown_arm, gripper_links) = match tool {
            ToolState::Held { arm, grasp } => match world.group(arm) {
                Some(group) => (
                    Some((group.chain.tip_link, grasp.inverse())),
                    Iso3::identity(),
                    None,
                    group.gripper_links.as_slice(),
                ),
                None => (None, Iso3::identity(), Some(arm.clone()), &[][..]),
            },
            ToolState::Resting { pose } => (None, *pose, None, &[][..]),
        };
        let tool_in_holder = holder.map_or(Iso3::identity(), |(_, pose)| pose);
        DenseChecker {
            world,
            acm: &world.acm,
            tool_was_grasped,
            holder,
            resting,
            unknown_arm,
            gripper_links,
            bounds: SweepBounds::new(&world.robot),
            tool_reach: sweep::reach(&tool_in_holder, &world.tool.shapes),
            connection_reach: (tool_in_holder * Point3::from(world.tether.connection_point))
                .coords
                .norm(),
            link_shapes: world
                .robot
                .links()
                .iter()
                .map(|l| l.collision.iter().map(|s| &*s.shape).collect())
                .collect(),
            tool_shapes: world.tool.shapes.iter().map(|s| &*s.shape).collect(),
            obstacle_shapes: world.obstacles.iter().map(|o| &*o.shape).collect(),
            obstacles: world
                .obstacles
                .iter()
                .map(|o| Placement::of(o.pose, &*o.shape))
                .collect(),
            poses: vec![Iso3::identity(); world.robot.links().len()],
        }
    }

    /// Checks the states along `waypoints`, at most `max_step` apart, and proves the
    /// segment safe between each two.
    fn walk(
        &mut self,
        waypoints: &[Vec<f64>],
        max_step: f64,
        tally: &mut Tally,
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
        let mut previous: Option<Placed> = None;
        for k in 0..=last {
            let steps = if k == last {
                1
            } else {
                let gap = max_abs_difference(&waypoints[k], &waypoints[k + 1]);
                ((gap / max_step).ceil() as usize).max(1)
            };
            for s in 0..steps {
                let t = s as f64 / steps as f64;
                let q = if k == last {
                    waypoints[k].clone()
                } else {
                    lerp(&waypoints[k], &waypoints[k + 1], t)
                };
                let state = self.visit(q, k as f64 + t, tally)?;
                if let Some(before) = &previous {
                    self.sweep(before, &state, tally)?;
                }
                previous = Some(state);
            }
        }
        Ok(())
    }

    /// Places and checks one state.
    fn visit(&mut self, q: Vec<f64>, at: f64, tally: &mut Tally) -> Result<Placed, Failed> {
        tally.states += 1;
        let state = self
            .place(q, at)
            .map_err(|(check, detail)| Failed { check, at, detail })?;
        self.check(&state)
            .map_err(|(check, detail)| Failed { check, at, detail })?;
        tally.max_theta = tally.max_theta.max(state.theta);
        Ok(state)
    }

    /// Proves the straight segment from `a` to `b` safe, halving it where needed.
    fn sweep(&mut self, a: &Placed, b: &Placed, tally: &mut Tally) -> Result<(), Failed> {
        let Some(unproven) = self.unproven(a, b) else {
            return Ok(());
        };
        if max_abs_difference(&a.q, &b.q) <= MIN_SWEEP_STEP {
            return Err(Failed {
                check: unproven.check,
                at: a.at,
                detail: format!(
                    "{} between waypoint positions {:.6} and {:.6}, steps of {MIN_SWEEP_STEP:e} rad apart",
                    unproven.what, a.at, b.at
                ),
            });
        }
        let middle = self.visit(lerp(&a.q, &b.q, 0.5), (a.at + b.at) / 2.0, tally)?;
        self.sweep(a, &middle, tally)?;
        self.sweep(&middle, b, tally)
    }

    /// Whether the pair `(a, b)` may overlap by construction; pairs allowed only because
    /// sampling never saw them collide are still checked here.
    fn structurally_allowed(&self, a: usize, b: usize) -> bool {
        matches!(self.acm.reason(a, b), Some(reason) if reason != AllowReason::Never)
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
    fn place(&mut self, q: Vec<f64>, at: f64) -> Result<Placed, (CheckKind, String)> {
        let robot = &self.world.robot;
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
        robot.link_poses(&q, &self.world.root_pose, &mut self.poses);
        let links = robot
            .links()
            .iter()
            .zip(&self.poses)
            .map(|(link, pose)| {
                link.collision
                    .iter()
                    .map(|s| Placement::of(pose * s.origin, &*s.shape))
                    .collect()
            })
            .collect();
        let tool_pose = self.tool_pose();
        let tool = self
            .world
            .tool
            .shapes
            .iter()
            .map(|s| Placement::of(tool_pose * s.origin, &*s.shape))
            .collect();
        let tether = &self.world.tether;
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
        let cable = cable_end.map(|end| {
            (
                Capsule::new(anchor, end, tether.cable_radius),
                Placement {
                    pose: Iso3::identity(),
                    bound: Bound::Capsule {
                        a: anchor,
                        b: end,
                        radius: tether.cable_radius,
                    },
                },
            )
        });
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
            tool,
            cable_length,
            cable,
            theta,
        })
    }

    /// The checks of one placed state: collisions, the cable and θ.
    fn check(&self, state: &Placed) -> Result<(), (CheckKind, String)> {
        let links = self.world.robot.links();
        let obstacles = &self.world.obstacles;
        // Robot against itself and against the static obstacles.
        for a in 0..links.len() {
            for b in a + 1..links.len() {
                if !self.structurally_allowed(a, b)
                    && touch(
                        (&self.link_shapes[a], &state.links[a]),
                        (&self.link_shapes[b], &state.links[b]),
                    )
                {
                    return Err((
                        CheckKind::Collision,
                        format!("{} hits {}", links[a].name, links[b].name),
                    ));
                }
            }
            for (o, obstacle) in obstacles.iter().enumerate() {
                if touch(
                    (&self.link_shapes[a], &state.links[a]),
                    (&self.obstacle_shapes[o..=o], &self.obstacles[o..=o]),
                ) {
                    return Err((
                        CheckKind::Collision,
                        format!("{} hits {}", links[a].name, obstacle.name),
                    ));
                }
            }
        }
        // The tool against the robot and the obstacles.
        let tool = (&self.tool_shapes[..], &state.tool[..]);
        for (l, link) in links.iter().enumerate() {
            if !self.gripper_links.contains(&l)
                && touch(tool, (&self.link_shapes[l], &state.links[l]))
            {
                return Err((CheckKind::Collision, format!("tool hits {}", link.name)));
            }
        }
        for (o, obstacle) in obstacles.iter().enumerate() {
            if touch(tool, (&self.obstacle_shapes[o..=o], &self.obstacles[o..=o])) {
                return Err((CheckKind::Collision, format!("tool hits {}", obstacle.name)));
            }
        }
        // The cable.
        if let Some((capsule, placement)) = &state.cable {
            let cable: [&dyn Shape; 1] = [capsule];
            for (l, link) in links.iter().enumerate() {
                if touch(
                    (&cable, std::slice::from_ref(placement)),
                    (&self.link_shapes[l], &state.links[l]),
                ) {
                    return Err((
                        self.cable_check(),
                        format!("{} touches the cable", link.name),
                    ));
                }
            }
        }
        // θ, while the tool moves.
        let threshold = self.world.tether.threshold;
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

    fn cable_check(&self) -> CheckKind {
        if self.tool_was_grasped {
            CheckKind::CableAfterGrasp
        } else {
            CheckKind::CableBeforeGrasp
        }
    }

    /// The first pair (or θ) not proven safe along the straight segment from `a` to `b`, if
    /// any.
    fn unproven(&self, a: &Placed, b: &Placed) -> Option<Unproven> {
        let dq: Vec<f64> = b.q.iter().zip(&a.q).map(|(y, x)| y - x).collect();
        let links = self.world.robot.links();
        let link_paths: Vec<f64> = (0..links.len())
            .map(|l| self.bounds.link_path(l, &dq))
            .collect();
        let link = |l: usize| Swept {
            shapes: [&self.link_shapes[l], &self.link_shapes[l]],
            placements: [&a.links[l], &b.links[l]],
            path: link_paths[l],
        };
        let obstacle = |o: usize| Swept {
            shapes: [&self.obstacle_shapes[o..=o], &self.obstacle_shapes[o..=o]],
            placements: [&self.obstacles[o..=o], &self.obstacles[o..=o]],
            path: 0.0,
        };
        let collision = |what: String| {
            Some(Unproven {
                check: CheckKind::Collision,
                what,
            })
        };
        for x in 0..links.len() {
            for y in x + 1..links.len() {
                if link_paths[x] + link_paths[y] > 0.0
                    && !self.structurally_allowed(x, y)
                    && !swept_apart(&link(x), &link(y))
                {
                    return collision(format!(
                        "{} and {} not proven apart",
                        links[x].name, links[y].name
                    ));
                }
            }
            for (o, named) in self.world.obstacles.iter().enumerate() {
                if !swept_apart(&link(x), &obstacle(o)) {
                    return collision(format!(
                        "{} and {} not proven apart",
                        links[x].name, named.name
                    ));
                }
            }
        }
        let (tool_path, connection_path, turn) = match self.holder {
            Some((tip, _)) => (
                self.bounds.path_within(tip, self.tool_reach, &dq),
                self.bounds.path_within(tip, self.connection_reach, &dq),
                self.bounds.rotation(tip, &dq),
            ),
            None => (0.0, 0.0, 0.0),
        };
        let tool = Swept {
            shapes: [&self.tool_shapes, &self.tool_shapes],
            placements: [&a.tool, &b.tool],
            path: tool_path,
        };
        for (l, named) in links.iter().enumerate() {
            if !self.gripper_links.contains(&l) && !swept_apart(&tool, &link(l)) {
                return collision(format!("the tool and {} not proven apart", named.name));
            }
        }
        for (o, named) in self.world.obstacles.iter().enumerate() {
            if !swept_apart(&tool, &obstacle(o)) {
                return collision(format!("the tool and {} not proven apart", named.name));
            }
        }
        // The cable's points move with its end near the tool, which moves up to
        // (1 + clearance / length) times as far as the connection point.
        let shortest = (a.cable_length + b.cable_length - connection_path) / 2.0;
        let longest = (a.cable_length + b.cable_length + connection_path) / 2.0;
        let clearance = if self.tool_was_grasped {
            self.world.tether.grasp_clearance
        } else {
            0.0
        };
        match (&a.cable, &b.cable) {
            (None, None) if longest <= clearance => {}
            (Some((capsule_a, placement_a)), Some((capsule_b, placement_b)))
                if shortest > clearance =>
            {
                let shapes: [[&dyn Shape; 1]; 2] = [[capsule_a], [capsule_b]];
                let cable = Swept {
                    shapes: [&shapes[0], &shapes[1]],
                    placements: [
                        std::slice::from_ref(placement_a),
                        std::slice::from_ref(placement_b),
                    ],
                    path: connection_path * (1.0 + clearance / shortest),
                };
                for (l, named) in links.iter().enumerate() {
                    if !swept_apart(&cable, &link(l)) {
                        return Some(Unproven {
                            check: self.cable_check(),
                            what: format!("{} and the cable not proven apart", named.name),
                        });
                    }
                }
            }
            _ => {
                return Some(Unproven {
                    check: self.cable_check(),
                    what: "the cable's end passes the grasp clearance".into(),
                })
            }
        }
        // θ: the tool turns by at most `turn`; with the cable as reference, the cable's
        // direction turns by at most the connection point's path over the cable's length.
        if self.holder.is_some() {
            let reference_turn = match self.world.tether.reference {
                ReferenceDirection::WorldZ => 0.0,
                ReferenceDirection::Cable if shortest > 0.0 => connection_path / shortest,
                ReferenceDirection::Cable => f64::INFINITY,
            };
            let highest = (a.theta + b.theta + turn + reference_turn) / 2.0;
            if highest > self.world.tether.threshold {
                return Some(Unproven {
                    check: CheckKind::Theta,
                    what: format!(
                        "θ not proven below the {:.2}° threshold",
                        self.world.tether.threshold.to_degrees()
                    ),
                });
            }
        }
        None
    }
}

/// Whether any shape of `a` touches any of `b`, each given with its shapes' placements.
fn touch(a: (&[&dyn Shape], &[Placement]), b: (&[&dyn Shape], &[Placement])) -> bool {
    a.0.iter().zip(a.1).any(|(sa, pa)| {
        b.0.iter().zip(b.1).any(|(sb, pb)| {
            pa.bound.gap(&pb.bound) <= 0.0 && intersects(&pa.pose, *sa, &pb.pose, *sb)
        })
    })
}

fn intersects(pose_a: &Iso3, a: &dyn Shape, pose_b: &Iso3, b: &dyn Shape) -> bool {
    // An unsupported shape pair is treated as touching: the certifier never passes what it
    // cannot check.
    query::intersection_test(pose_a, a, pose_b, b).unwrap_or(true)
}

/// The distance (m) between two placed shapes; 0 for an unsupported pair, which is then never
/// proven apart.
fn distance(pose_a: &Iso3, a: &dyn Shape, pose_b: &Iso3, b: &dyn Shape) -> f64 {
    query::distance(pose_a, a, pose_b, b).unwrap_or(0.0)
}
