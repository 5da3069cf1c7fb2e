//! The independent certifier: re-checks a finished plan densely, with code of its own.
//!
//! It shares no code path with the planner's validity checker ([`super::checker`]): link
//! poses come from a full-tree [`crate::robot::Robot::link_poses`] (not the incremental update), every
//! shape pair goes to parry's exact test unless parry's own bounding spheres of the two
//! shapes are apart (a cull computed here that cannot change a verdict: no planner spheres,
//! no prepared pair lists), and θ is computed here as `atan2(|a×b|, a·b)` from the raw
//! tether fields.
//! Only the model data (shapes, tether parameters) is shared; of the allowed-collision
//! matrix it trusts only the structural entries (adjacent links, pairs that always overlap,
//! and pairs the user disabled), and checks the pairs that sampling found "never" colliding.

use crate::collision::{Acm, AllowReason};
use crate::math::{Iso3, Point3, Vec3};
use crate::plan::{Certificate, CheckKind, Segment, SegmentKind, ToolState, Violation};
use crate::robot::LinkShape;
use crate::tether::ReferenceDirection;
use crate::world::World;
use parry3d_f64::query;
use parry3d_f64::shape::Capsule;

/// Settings of the dense re-check.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CertifySettings {
    /// Largest joint step (rad) between two re-checked states (default: 0.5°).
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
            if let (Some(end), Some(start)) = (previous_end, segment.waypoints.first()) {
                let gap = max_abs_difference(end, start);
                if gap.is_nan() || gap > 1e-9 {
                    return Certificate {
                        certified: false,
                        failure: Some(Violation {
                            check: CheckKind::Continuity,
                            segment: index,
                            waypoint: 0.0,
                            detail: format!(
                                "starts {gap:.3e} rad away from where segment {} ended",
                                index - 1
                            ),
                        }),
                        max_theta_deg: 0.0,
                        states_checked: 0,
                    };
                }
            }
            certify_segment(world, index, segment, grasped, settings)
        })
        .collect()
}

/// Re-checks one segment densely. `tool_was_grasped` is whether the tool has been in a
/// gripper at or before this segment (before that, touching the cable at all is a failure).
pub fn certify_segment(
    world: &World,
    index: usize,
    segment: &Segment,
    tool_was_grasped: bool,
    settings: &CertifySettings,
) -> Certificate {
    let mut checker = DenseChecker::new(world, segment, tool_was_grasped);
    let mut max_theta: f64 = 0.0;
    let mut states = 0;
    let fail = |check, waypoint, detail: String, max_theta: f64, states| Certificate {
        certified: false,
        failure: Some(Violation {
            check,
            segment: index,
            waypoint,
            detail,
        }),
        max_theta_deg: max_theta.to_degrees(),
        states_checked: states,
    };
    if segment.waypoints.is_empty() {
        return fail(
            CheckKind::Continuity,
            0.0,
            "segment has no waypoints".into(),
            0.0,
            0,
        );
    }
    let last = segment.waypoints.len() - 1;
    for k in 0..=last {
        let steps = if k == last {
            1
        } else {
            let gap = max_abs_difference(&segment.waypoints[k], &segment.waypoints[k + 1]);
            ((gap / settings.max_joint_step).ceil() as usize).max(1)
        };
        for s in 0..steps {
            let t = s as f64 / steps as f64;
            let q: Vec<f64> = if k == last {
                segment.waypoints[k].clone()
            } else {
                segment.waypoints[k]
                    .iter()
                    .zip(&segment.waypoints[k + 1])
                    .map(|(a, b)| a + (b - a) * t)
                    .collect()
            };
            states += 1;
            match checker.check(&q) {
                Ok(theta) => max_theta = max_theta.max(theta),
                Err((check, detail)) => {
                    return fail(check, k as f64 + t, detail, max_theta, states)
                }
            }
        }
    }
    Certificate {
        certified: true,
        failure: None,
        max_theta_deg: max_theta.to_degrees(),
        states_checked: states,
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

/// θ from the raw vectors, computed differently from [`crate::tether::Tether::theta`].
fn angle_between(a: &Vec3, b: &Vec3) -> Option<f64> {
    let cross = a.cross(b).norm();
    let dot = a.dot(b);
    (a.norm() > 1e-12 && b.norm() > 1e-12).then(|| cross.atan2(dot))
}

/// The checks of one state of one segment.
struct DenseChecker<'a> {
    world: &'a World,
    segment: &'a Segment,
    acm: &'a Acm,
    tool_was_grasped: bool,
    /// Links the tool may touch: the holding gripper's, when held.
    gripper_links: &'a [usize],
    poses: Vec<Iso3>,
    /// Bounding balls of each link's shapes, in the link frame, and of the tool's shapes,
    /// in the tool frame.
    link_balls: Vec<Vec<Ball>>,
    tool_balls: Vec<Ball>,
    /// The same in the world at the state being checked.
    world_balls: Vec<Vec<Ball>>,
    world_tool_balls: Vec<Ball>,
    /// Bounding balls of the obstacles, in the world.
    obstacle_balls: Vec<Ball>,
}

/// A bounding ball of a shape. Two shapes whose balls are apart cannot touch, so the exact
/// test is skipped for them: a cull that never changes a verdict.
#[derive(Debug, Clone, Copy)]
struct Ball {
    centre: Point3,
    radius: f64,
}

impl Ball {
    /// The bounding ball of `shape` at `pose` (in the frame `pose` is given in).
    fn of(pose: &Iso3, shape: &dyn parry3d_f64::shape::Shape) -> Ball {
        let local = shape.compute_local_bounding_sphere();
        Ball {
            centre: pose * local.center,
            radius: local.radius,
        }
    }

    /// The balls of `shapes` (given in their owner's frame).
    fn of_shapes(shapes: &[LinkShape]) -> Vec<Ball> {
        shapes
            .iter()
            .map(|s| Ball::of(&s.origin, &*s.shape))
            .collect()
    }

    fn placed(&self, pose: &Iso3) -> Ball {
        Ball {
            centre: pose * self.centre,
            radius: self.radius,
        }
    }

    fn apart(&self, other: &Ball) -> bool {
        (self.centre - other.centre).norm() > self.radius + other.radius
    }

    /// Whether the ball keeps farther than `radius` from the segment `a`–`b`.
    fn clear_of_segment(&self, a: &Point3, b: &Point3, radius: f64) -> bool {
        let ab = b - a;
        let t =
            ((self.centre - a).dot(&ab) / ab.norm_squared().max(f64::MIN_POSITIVE)).clamp(0.0, 1.0);
        (self.centre - (a + ab * t)).norm() > self.radius + radius
    }
}

impl<'a> DenseChecker<'a> {
    fn new(world: &'a World, segment: &'a Segment, tool_was_grasped: bool) -> Self {
        let gripper_links: &[usize] = match &segment.tool {
            ToolState::Held { arm, .. } => {
                world.group(arm).map_or(&[], |g| g.gripper_links.as_slice())
            }
            ToolState::Resting { .. } => &[],
        };
        let link_balls: Vec<Vec<Ball>> = world
            .robot
            .links()
            .iter()
            .map(|l| Ball::of_shapes(&l.collision))
            .collect();
        let tool_balls = Ball::of_shapes(&world.tool.shapes);
        DenseChecker {
            world,
            segment,
            acm: &world.acm,
            tool_was_grasped,
            gripper_links,
            poses: vec![Iso3::identity(); world.robot.links().len()],
            world_balls: link_balls.clone(),
            world_tool_balls: tool_balls.clone(),
            link_balls,
            tool_balls,
            obstacle_balls: world
                .obstacles
                .iter()
                .map(|o| Ball::of(&o.pose, &*o.shape))
                .collect(),
        }
    }

    /// Whether the pair `(a, b)` may overlap by construction; pairs allowed only because
    /// sampling never saw them collide are still checked here.
    fn structurally_allowed(&self, a: usize, b: usize) -> bool {
        matches!(self.acm.reason(a, b), Some(reason) if reason != AllowReason::Never)
    }

    /// Checks one full configuration; returns θ (rad) of the tool when it moves (else 0).
    fn check(&mut self, q: &[f64]) -> Result<f64, (CheckKind, String)> {
        let robot = &self.world.robot;
        if q.len() != robot.dof() || q.iter().any(|v| !v.is_finite()) {
            return Err((
                CheckKind::JointLimits,
                format!(
                    "configuration has {} finite values, robot has {} joints",
                    q.len(),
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
        robot.link_poses(q, &self.world.root_pose, &mut self.poses);
        for ((world, local), pose) in self
            .world_balls
            .iter_mut()
            .zip(&self.link_balls)
            .zip(&self.poses)
        {
            for (w, l) in world.iter_mut().zip(local) {
                *w = l.placed(pose);
            }
        }
        let links = robot.links();
        let balls = &self.world_balls;
        // Robot against itself and against the static obstacles.
        for a in 0..links.len() {
            for b in a + 1..links.len() {
                if !self.structurally_allowed(a, b)
                    && shapes_touch(
                        (&links[a].collision, &balls[a], &self.poses[a]),
                        (&links[b].collision, &balls[b], &self.poses[b]),
                    )
                {
                    return Err((
                        CheckKind::Collision,
                        format!("{} hits {}", links[a].name, links[b].name),
                    ));
                }
            }
            for (obstacle, obstacle_ball) in self.world.obstacles.iter().zip(&self.obstacle_balls) {
                for (shape, ball) in links[a].collision.iter().zip(&balls[a]) {
                    let pose = self.poses[a] * shape.origin;
                    if !ball.apart(obstacle_ball)
                        && intersects(&pose, &*shape.shape, &obstacle.pose, &*obstacle.shape)
                    {
                        return Err((
                            CheckKind::Collision,
                            format!("{} hits {}", links[a].name, obstacle.name),
                        ));
                    }
                }
            }
        }
        // The tool against the robot and the obstacles.
        let tool_pose = match &self.segment.tool {
            ToolState::Resting { pose } => *pose,
            ToolState::Held { arm, grasp } => {
                let group = self
                    .world
                    .group(arm)
                    .ok_or((CheckKind::Collision, format!("unknown arm `{arm}`")))?;
                self.poses[group.chain.tip_link] * grasp.inverse()
            }
        };
        let tool_shapes = &self.world.tool.shapes;
        for (w, l) in self.world_tool_balls.iter_mut().zip(&self.tool_balls) {
            *w = l.placed(&tool_pose);
        }
        let tool_balls = &self.world_tool_balls;
        for (l, link) in links.iter().enumerate() {
            if !self.gripper_links.contains(&l)
                && shapes_touch(
                    (tool_shapes, tool_balls, &tool_pose),
                    (&link.collision, &balls[l], &self.poses[l]),
                )
            {
                return Err((CheckKind::Collision, format!("tool hits {}", link.name)));
            }
        }
        for (obstacle, obstacle_ball) in self.world.obstacles.iter().zip(&self.obstacle_balls) {
            for (shape, ball) in tool_shapes.iter().zip(tool_balls) {
                if !ball.apart(obstacle_ball)
                    && intersects(
                        &(tool_pose * shape.origin),
                        &*shape.shape,
                        &obstacle.pose,
                        &*obstacle.shape,
                    )
                {
                    return Err((CheckKind::Collision, format!("tool hits {}", obstacle.name)));
                }
            }
        }
        // The cable.
        let tether = &self.world.tether;
        let connection = tool_pose * Point3::from(tether.connection_point);
        let anchor = Point3::from(tether.anchor);
        let held = matches!(self.segment.tool, ToolState::Held { .. });
        let (cable_end, kind) = if self.tool_was_grasped {
            let along = anchor - connection;
            let length = along.norm();
            if length <= tether.grasp_clearance {
                (None, CheckKind::CableAfterGrasp)
            } else {
                (
                    Some(connection + along * (tether.grasp_clearance / length)),
                    CheckKind::CableAfterGrasp,
                )
            }
        } else {
            (Some(connection), CheckKind::CableBeforeGrasp)
        };
        if let Some(end) = cable_end {
            let cable = Capsule::new(anchor, end, tether.cable_radius);
            for (l, link) in links.iter().enumerate() {
                for (shape, ball) in link.collision.iter().zip(&balls[l]) {
                    let pose = self.poses[l] * shape.origin;
                    if !ball.clear_of_segment(&anchor, &end, tether.cable_radius)
                        && intersects(&Iso3::identity(), &cable, &pose, &*shape.shape)
                    {
                        return Err((kind, format!("{} touches the cable", link.name)));
                    }
                }
            }
        }
        // θ, while the tool moves.
        if !held {
            return Ok(0.0);
        }
        let b = tool_pose.rotation * tether.connection_point;
        let a = match tether.reference {
            ReferenceDirection::WorldZ => Vec3::z(),
            ReferenceDirection::Cable => anchor - connection,
        };
        let theta = angle_between(&a, &b).ok_or((
            CheckKind::Theta,
            "cable direction undefined (zero-length cable)".to_string(),
        ))?;
        if theta > tether.threshold {
            return Err((
                CheckKind::Theta,
                format!(
                    "θ = {:.2}° above the {:.2}° threshold",
                    theta.to_degrees(),
                    tether.threshold.to_degrees()
                ),
            ));
        }
        Ok(theta)
    }
}

/// Whether any shape of `a` touches any of `b`, each given with its shapes' world balls and
/// its owner's world pose.
fn shapes_touch(a: (&[LinkShape], &[Ball], &Iso3), b: (&[LinkShape], &[Ball], &Iso3)) -> bool {
    let ((shapes_a, balls_a, pose_a), (shapes_b, balls_b, pose_b)) = (a, b);
    shapes_a.iter().zip(balls_a).any(|(sa, ba)| {
        shapes_b.iter().zip(balls_b).any(|(sb, bb)| {
            !ba.apart(bb)
                && intersects(
                    &(pose_a * sa.origin),
                    &*sa.shape,
                    &(pose_b * sb.origin),
                    &*sb.shape,
                )
        })
    })
}

fn intersects(
    pose_a: &Iso3,
    a: &dyn parry3d_f64::shape::Shape,
    pose_b: &Iso3,
    b: &dyn parry3d_f64::shape::Shape,
) -> bool {
    // An unsupported shape pair is treated as touching: the certifier never passes what it
    // cannot check.
    query::intersection_test(pose_a, a, pose_b, b).unwrap_or(true)
}
