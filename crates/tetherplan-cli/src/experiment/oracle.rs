//! The soak's oracle: an independent re-check of a finished plan that shares no code with
//! the certifier's proof (`tetherplan::motion::certify`) nor with the planner's checker.
//!
//! It computes every link pose with forward kinematics of its own (joint by joint from the
//! URDF's origins and axes), visits states along the curve every segment runs (its path with
//! the corners blended, [`tetherplan::motion::blend::Curve`], which [`Plan::sample`] follows;
//! not the chord between waypoints) at most [`OracleSettings::max_joint_step`] apart (by
//! default a fifth of the certifier's step), after checking that the segment's timed samples
//! lie on that curve, and at each state asks parry for the exact distance of every shape pair
//! whose world boxes overlap: link–link (except the pairs the model allows by construction: adjacent,
//! always overlapping, disabled by the user), link–obstacle, tool–link (except the holding
//! gripper), tool–obstacle and cable–link (the whole cable until the first transfer, after
//! it all but the grasp clearance next to the tool), with the model's exact shapes and cable
//! radius. θ is `acos` of the normalized dot product, checked whenever an arm holds the tool.
//! Joint limits are checked too, and that each segment starts where the one before ended
//! (nothing jumps, a gripper's fingers included). In a close or an open (the arm's fingers
//! move, [`SegmentKind::is_grip`]) no other joint may move, and that arm's gripper may touch
//! the tool as the holder's does. It samples (no proof between its states): a disagreement
//! with the certifier at this density means the certifier is wrong.

use nalgebra::{Translation3, UnitQuaternion};
use parry3d_f64::bounding_volume::{Aabb, BoundingVolume};
use parry3d_f64::query;
use parry3d_f64::shape::{Capsule, Shape};
use tetherplan::math::{Iso3, Point3};
use tetherplan::motion::blend::Curve;
use tetherplan::plan::{Plan, SegmentKind, ToolState};
use tetherplan::robot::JointKind;
use tetherplan::tether::ReferenceDirection;
use tetherplan::world::World;

/// How densely the oracle re-checks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OracleSettings {
    /// Largest joint step (rad) between two checked states.
    pub max_joint_step: f64,
}

/// What the oracle found wrong first: the segment, the arc length along its curve, and what.
#[derive(Debug, Clone, PartialEq)]
pub struct Finding {
    /// Index of the segment.
    pub segment: usize,
    /// Position along the segment's curve: its arc length (rad, joint space).
    pub at: f64,
    /// What is wrong.
    pub what: String,
}

/// A body that must keep clear of others.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Body {
    Link(usize),
    Tool,
    Cable,
    Obstacle(usize),
}

/// The first fault the oracle finds in `plan`, or `None`.
pub fn recheck(world: &World, plan: &Plan, settings: &OracleSettings) -> Option<Finding> {
    let mut grasped = false;
    let mut previous_end: Option<&Vec<f64>> = None;
    for (index, segment) in plan.segments.iter().enumerate() {
        grasped |= segment.kind == SegmentKind::Transfer;
        let fault = |at: f64, what: String| Finding {
            segment: index,
            at,
            what,
        };
        let path = segment.certified_path();
        if path.is_empty() {
            return Some(fault(0.0, "no waypoints".into()));
        }
        if let (Some(end), Some(first)) = (previous_end, path.first()) {
            let gap = max_abs_difference(end, first);
            if gap.is_nan() || gap > 1e-9 {
                return Some(fault(
                    0.0,
                    format!("starts {gap:.2e} rad from the last end"),
                ));
            }
        }
        previous_end = path.last();
        let state = match StateCheck::of(world, segment, grasped) {
            Ok(state) => state,
            Err(what) => return Some(fault(0.0, what)),
        };
        if let Some(what) = state.moves_beside_the_fingers(path) {
            return Some(fault(0.0, what));
        }
        let curve = segment.curve();
        if let Some(what) = off_the_curve(segment, &curve) {
            return Some(fault(0.0, what));
        }
        let mut found = None;
        walk(&curve, settings.max_joint_step, |q, along| {
            found = state.fault(q).map(|what| fault(along, what));
            found.is_none()
        });
        if found.is_some() {
            return found;
        }
    }
    None
}

/// What the paper's success criterion looks at in a plan, found over the whole plan (every
/// state of every segment, not stopping at the first fault of another kind): θ above the
/// threshold while an arm holds the tool (the paper's `×`) and a link touching the cable
/// before the grasp (`⋆`), each the first in the plan's order.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PaperFindings {
    /// The first state where θ is above the threshold with the tool in a gripper.
    pub bend: Option<Finding>,
    /// The first state before the grasp (before the first transfer) where a link touches
    /// the cable.
    pub cable_before_grasp: Option<Finding>,
    /// The largest θ (degrees) met with the tool in a gripper; 0 when no arm holds it.
    pub max_theta_deg: f64,
}

/// Re-checks θ over the whole of `plan` and the cable before the grasp, as
/// [`recheck`] does but without its other checks and without stopping: states along every
/// segment's curve at most [`OracleSettings::max_joint_step`] apart. A segment whose arm is
/// not in `world` is skipped (its fault is [`recheck`]'s to report).
pub fn paper_findings(world: &World, plan: &Plan, settings: &OracleSettings) -> PaperFindings {
    let mut findings = PaperFindings::default();
    let mut grasped = false;
    for (index, segment) in plan.segments.iter().enumerate() {
        grasped |= segment.kind == SegmentKind::Transfer;
        let Ok(state) = StateCheck::of(world, segment, grasped) else {
            continue;
        };
        if state.holder.is_none() && grasped {
            continue;
        }
        let finding = |at: f64, what: String| Finding {
            segment: index,
            at,
            what,
        };
        walk(&segment.curve(), settings.max_joint_step, |q, along| {
            let poses = own_forward_kinematics(world, q);
            let tool_pose = state.tool_pose(&poses);
            if let Some(theta) = tool_pose.and_then(|pose| state.theta(&pose)) {
                findings.max_theta_deg = findings.max_theta_deg.max(theta.to_degrees());
                if findings.bend.is_none() {
                    findings.bend = state.bend(theta).map(|what| finding(along, what));
                }
            }
            if !grasped && findings.cable_before_grasp.is_none() {
                findings.cable_before_grasp = state
                    .contact(&poses, tool_pose.as_ref(), |x, y| {
                        matches!(
                            (x, y),
                            (Body::Cable, Body::Link(_)) | (Body::Link(_), Body::Cable)
                        )
                    })
                    .map(|what| finding(along, what));
            }
            true
        });
    }
    findings
}

/// Visits states along `curve` in order, from its start to its end, with `visit(q, along)`
/// (`along` its arc length) until `visit` returns `false`. Along the curve, each joint's
/// rate of change is its part of the unit tangent: a step of `max_joint_step` over the
/// largest part moves no joint farther (to first order on an arc, whose tangent turns little
/// within one step). No step crosses a break between pieces, where the tangent may jump.
fn walk(curve: &Curve, max_joint_step: f64, mut visit: impl FnMut(&[f64], f64) -> bool) {
    let length = curve.length();
    let breaks = curve.breaks();
    let mut along = 0.0;
    loop {
        let q = curve.point(along);
        if !visit(&q, along) || along >= length {
            return;
        }
        let (tangent, _) = curve.derivatives(along, true);
        let rate = tangent.iter().map(|d| d.abs()).fold(0.0, f64::max);
        let step = max_joint_step / rate.max(1e-6);
        let next_break = breaks
            .iter()
            .copied()
            .find(|&b| b > along)
            .unwrap_or(length);
        along = (along + step).min(next_break);
    }
}

/// What is wrong with `segment`'s samples, if anything: each must be the point of `curve`
/// at its arc length (the samples [`Plan::sample`] interpolates are the curve certified).
fn off_the_curve(segment: &tetherplan::plan::Segment, curve: &Curve) -> Option<String> {
    let lengths = segment.sample_arc_lengths();
    if lengths.len() != segment.waypoints.len() {
        return Some(format!(
            "{} samples and {} arc lengths",
            segment.waypoints.len(),
            lengths.len()
        ));
    }
    segment
        .waypoints
        .iter()
        .zip(lengths.iter())
        .enumerate()
        .find_map(|(k, (q, &s))| {
            let gap = max_abs_difference(q, &curve.point(s));
            (gap.is_nan() || gap > 1e-9)
                .then(|| format!("sample {k} is {gap:.2e} rad off the curve at arc length {s:.4}"))
        })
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

/// The checks of one state of one segment.
struct StateCheck<'w> {
    world: &'w World,
    /// The arm holding the tool, and the tool's pose in its TCP frame.
    holder: Option<(&'w tetherplan::world::Group, Iso3)>,
    /// The arm whose fingers move in a close or an open.
    gripping: Option<&'w tetherplan::world::Group>,
    /// Where the tool rests when no arm holds it (neither: there is no tool, nor its cable).
    resting: Option<Iso3>,
    /// Whether the tool has been transferred at or before this segment.
    grasped: bool,
}

/// One shape placed in the world.
struct Placed<'a> {
    body: Body,
    shape: &'a dyn Shape,
    pose: Iso3,
    aabb: Aabb,
}

impl<'w> StateCheck<'w> {
    /// The checks of the states of `segment` of a plan in `world`; `grasped`: whether the
    /// tool has been transferred at or before it. Fails naming an arm that `world` lacks.
    fn of(
        world: &'w World,
        segment: &tetherplan::plan::Segment,
        grasped: bool,
    ) -> Result<Self, String> {
        let holder = match &segment.tool {
            ToolState::Held { arm, grasp } => match world.arm(arm) {
                Ok(group) => Some((group, grasp.inverse())),
                Err(_) => return Err(format!("unknown arm `{arm}`")),
            },
            ToolState::Resting { .. } | ToolState::Absent => None,
        };
        let gripping = match segment.kind.is_grip() {
            true => Some(
                world
                    .arm(&segment.arm)
                    .map_err(|_| format!("unknown arm `{}`", segment.arm))?,
            ),
            false => None,
        };
        Ok(StateCheck {
            world,
            holder,
            gripping,
            resting: match segment.tool {
                ToolState::Resting { pose } => Some(pose),
                ToolState::Held { .. } | ToolState::Absent => None,
            },
            grasped,
        })
    }

    /// In a close or an open: the first joint other than the gripping arm's fingers that
    /// takes another value along `path` than at its start.
    fn moves_beside_the_fingers(&self, path: &[Vec<f64>]) -> Option<String> {
        let group = self.gripping?;
        let fingers = group.fingers().map_or(&[][..], |f| &f.dof_indices[..]);
        let first = path.first()?;
        let robot = self.world.robot();
        robot.dof_joints().iter().enumerate().find_map(|(i, &j)| {
            let moves = !fingers.contains(&i) && path.iter().any(|q| q.get(i) != first.get(i));
            moves.then(|| {
                format!(
                    "joint `{}` moves while {} grips",
                    robot.joints()[j].name,
                    group.name()
                )
            })
        })
    }

    /// What is wrong at full configuration `q`, if anything.
    fn fault(&self, q: &[f64]) -> Option<String> {
        let robot = self.world.robot();
        for &j in robot.dof_joints() {
            let joint = &robot.joints()[j];
            let v = joint.dof_index.map_or(0.0, |i| q[i]);
            if !(v >= joint.lower - 1e-9 && v <= joint.upper + 1e-9) {
                return Some(format!(
                    "joint `{}` at {v:.4} outside its limits",
                    joint.name
                ));
            }
        }
        let poses = own_forward_kinematics(self.world, q);
        let tool_pose = self.tool_pose(&poses);
        if let Some(what) = tool_pose
            .and_then(|pose| self.theta(&pose))
            .and_then(|theta| self.bend(theta))
        {
            return Some(what);
        }
        self.contact(&poses, tool_pose.as_ref(), |x, y| {
            self.must_keep_apart(x, y)
        })
    }

    /// The tool's pose with the links at `poses`; `None` without a tool.
    fn tool_pose(&self, poses: &[Iso3]) -> Option<Iso3> {
        match self.holder {
            Some((group, tool_in_tcp)) => Some(poses[group.chain().tip_link()] * tool_in_tcp),
            None => self.resting,
        }
    }

    /// θ (rad, `acos` of the normalized dot product) of the tool at `tool_pose` when an arm
    /// holds it; `None` when it rests.
    fn theta(&self, tool_pose: &Iso3) -> Option<f64> {
        self.holder?;
        let tether = self.world.tether();
        let b = tool_pose.rotation * tether.connection_point;
        let connection = tool_pose * Point3::from(tether.connection_point);
        let a = match tether.reference {
            ReferenceDirection::WorldZ => nalgebra::Vector3::z(),
            ReferenceDirection::Cable => tether.anchor - connection.coords,
        };
        let cos = a.dot(&b) / (a.norm() * b.norm());
        Some(cos.clamp(-1.0, 1.0).acos())
    }

    /// What is wrong with θ `theta` (rad): above the threshold, or not a number.
    fn bend(&self, theta: f64) -> Option<String> {
        let threshold = self.world.tether().threshold;
        (theta.is_nan() || theta > threshold + 1e-9).then(|| {
            format!(
                "θ {:.3}° above the {:.1}° threshold",
                theta.to_degrees(),
                threshold.to_degrees()
            )
        })
    }

    /// The first contact, with the links at `poses` and the tool at `tool_pose` (neither the
    /// tool nor its cable when `None`), between two bodies for which `keep_apart` holds.
    fn contact(
        &self,
        poses: &[Iso3],
        tool_pose: Option<&Iso3>,
        keep_apart: impl Fn(Body, Body) -> bool,
    ) -> Option<String> {
        let world = self.world;
        let cable = tool_pose.and_then(|pose| self.cable(pose));
        let mut placed: Vec<Placed> = Vec::new();
        for (l, link) in world.robot().links().iter().enumerate() {
            for s in &link.collision {
                placed.push(place(Body::Link(l), &*s.shape, poses[l] * s.origin));
            }
        }
        if let Some(tool_pose) = tool_pose {
            for s in &world.tool().shapes {
                placed.push(place(Body::Tool, &*s.shape, tool_pose * s.origin));
            }
        }
        for (o, obstacle) in world.obstacles().iter().enumerate() {
            placed.push(place(Body::Obstacle(o), &*obstacle.shape, obstacle.pose));
        }
        if let Some(capsule) = &cable {
            placed.push(place(Body::Cable, capsule, Iso3::identity()));
        }
        for (i, x) in placed.iter().enumerate() {
            for y in &placed[i + 1..] {
                if !keep_apart(x.body, y.body) || !x.aabb.intersects(&y.aabb) {
                    continue;
                }
                match query::distance(&x.pose, x.shape, &y.pose, y.shape) {
                    Ok(d) if d > 0.0 => {}
                    Ok(d) => {
                        return Some(format!(
                            "{} touches {} (distance {d:.2e} m)",
                            self.name(x.body),
                            self.name(y.body)
                        ))
                    }
                    Err(_) => {
                        return Some(format!(
                            "parry cannot measure {} against {}",
                            self.name(x.body),
                            self.name(y.body)
                        ))
                    }
                }
            }
        }
        None
    }

    /// The part of the cable that must stay clear, as a capsule in the world.
    fn cable(&self, tool_pose: &Iso3) -> Option<Capsule> {
        let tether = self.world.tether();
        let anchor = Point3::from(tether.anchor);
        let connection = tool_pose * Point3::from(tether.connection_point);
        let end = if self.grasped {
            let along = anchor - connection;
            let length = along.norm();
            if length <= tether.grasp_clearance {
                return None;
            }
            connection + along * (tether.grasp_clearance / length)
        } else {
            connection
        };
        Some(Capsule::new(anchor, end, tether.cable_radius))
    }

    fn must_keep_apart(&self, x: Body, y: Body) -> bool {
        let may_touch_tool = |l: usize| {
            self.holder
                .iter()
                .map(|(group, _)| *group)
                .chain(self.gripping)
                .any(|group| group.gripper_links().contains(&l))
        };
        match (x, y) {
            (Body::Link(a), Body::Link(b)) => a != b && !self.world.acm().is_trusted(a, b),
            (Body::Tool, Body::Link(l)) | (Body::Link(l), Body::Tool) => !may_touch_tool(l),
            (Body::Cable, Body::Link(_)) | (Body::Link(_), Body::Cable) => true,
            (Body::Link(_) | Body::Tool, Body::Obstacle(_))
            | (Body::Obstacle(_), Body::Link(_) | Body::Tool) => true,
            _ => false,
        }
    }

    fn name(&self, body: Body) -> String {
        match body {
            Body::Link(l) => self.world.robot().links()[l].name.clone(),
            Body::Tool => "the tool".into(),
            Body::Cable => "the cable".into(),
            Body::Obstacle(o) => self.world.obstacles()[o].name.clone(),
        }
    }
}

fn place(body: Body, shape: &dyn Shape, pose: Iso3) -> Placed<'_> {
    Placed {
        body,
        shape,
        aabb: shape.compute_aabb(&pose),
        pose,
    }
}

/// Every link's world pose at `q`, computed here joint by joint from the model's joint
/// origins and axes (not through the robot model's own forward kinematics).
fn own_forward_kinematics(world: &World, q: &[f64]) -> Vec<Iso3> {
    let robot = world.robot();
    let links = robot.links();
    let mut poses: Vec<Option<Iso3>> = vec![None; links.len()];
    poses[robot.root_link()] = Some(world.root_pose());
    // Joints in any order: sweep until every reachable link is placed.
    let mut placed_any = true;
    while placed_any {
        placed_any = false;
        for joint in robot.joints() {
            if poses[joint.child_link].is_some() {
                continue;
            }
            let Some(parent) = poses[joint.parent_link] else {
                continue;
            };
            let v = joint.dof_index.map_or(0.0, |i| q[i]);
            let motion = match joint.kind {
                JointKind::Revolute | JointKind::Continuous => Iso3::from_parts(
                    Translation3::identity(),
                    UnitQuaternion::from_axis_angle(&joint.axis, v),
                ),
                JointKind::Prismatic => Iso3::from_parts(
                    Translation3::from(joint.axis.into_inner() * v),
                    UnitQuaternion::identity(),
                ),
                JointKind::Fixed => Iso3::identity(),
            };
            poses[joint.child_link] = Some(parent * joint.origin * motion);
            placed_any = true;
        }
    }
    poses
        .into_iter()
        .map(|p| p.unwrap_or(world.root_pose()))
        .collect()
}
