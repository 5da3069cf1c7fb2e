//! The independent certifier: re-checks a finished plan densely, with code of its own.
//!
//! It shares no code path with the planner's validity checker ([`super::checker`]): link
//! poses come from a full-tree [`crate::robot::Robot::link_poses`] (not the incremental update), every
//! shape pair goes straight to parry's exact test (no bounding-sphere prefilter, no prepared
//! pair lists), and θ is computed here as `atan2(|a×b|, a·b)` from the raw tether fields.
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
}

impl<'a> DenseChecker<'a> {
    fn new(world: &'a World, segment: &'a Segment, tool_was_grasped: bool) -> Self {
        let gripper_links: &[usize] = match &segment.tool {
            ToolState::Held { arm, .. } => {
                world.group(arm).map_or(&[], |g| g.gripper_links.as_slice())
            }
            ToolState::Resting { .. } => &[],
        };
        DenseChecker {
            world,
            segment,
            acm: &world.acm,
            tool_was_grasped,
            gripper_links,
            poses: vec![Iso3::identity(); world.robot.links().len()],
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
        let links = robot.links();
        // Robot against itself and against the static obstacles.
        for a in 0..links.len() {
            for b in a + 1..links.len() {
                if !self.structurally_allowed(a, b)
                    && shapes_touch(
                        &links[a].collision,
                        &self.poses[a],
                        &links[b].collision,
                        &self.poses[b],
                    )
                {
                    return Err((
                        CheckKind::Collision,
                        format!("{} hits {}", links[a].name, links[b].name),
                    ));
                }
            }
            for obstacle in &self.world.obstacles {
                for shape in &links[a].collision {
                    let pose = self.poses[a] * shape.origin;
                    if intersects(&pose, &*shape.shape, &obstacle.pose, &*obstacle.shape) {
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
        for (l, link) in links.iter().enumerate() {
            if !self.gripper_links.contains(&l)
                && shapes_touch(tool_shapes, &tool_pose, &link.collision, &self.poses[l])
            {
                return Err((CheckKind::Collision, format!("tool hits {}", link.name)));
            }
        }
        for obstacle in &self.world.obstacles {
            for shape in tool_shapes {
                if intersects(
                    &(tool_pose * shape.origin),
                    &*shape.shape,
                    &obstacle.pose,
                    &*obstacle.shape,
                ) {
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
                for shape in &link.collision {
                    let pose = self.poses[l] * shape.origin;
                    if intersects(&Iso3::identity(), &cable, &pose, &*shape.shape) {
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

fn shapes_touch(a: &[LinkShape], pose_a: &Iso3, b: &[LinkShape], pose_b: &Iso3) -> bool {
    a.iter().any(|sa| {
        b.iter().any(|sb| {
            intersects(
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
