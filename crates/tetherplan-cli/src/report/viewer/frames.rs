//! The plan sampled at a fixed frame rate on the curve the robot runs ([`Plan::sample`]), then
//! forward kinematics, the tool pose, the cable, θ and the cable-contact check per frame.

use super::encode::pose_array;
use tetherplan::error::{Error, Result};
use tetherplan::plan::{Plan, Segment, SegmentKind, ToolState};
use tetherplan::world::World;

/// Frames per second of plan time.
pub const FRAME_RATE: f64 = 60.0;

/// The sampled plan.
pub(super) struct Frames {
    /// Plan time (s) of each frame.
    pub times: Vec<f64>,
    /// Segment index of each frame.
    pub segment: Vec<usize>,
    /// Per frame, the pose (7 numbers) of every moving body: the moving links, then the tool.
    pub poses: Vec<f64>,
    /// Per frame, 12 numbers (world): the connection point, the end of the part of the cable
    /// that must stay clear, `b = R·t_b` and the reference direction `a`.
    pub cable: Vec<f64>,
    /// θ (degrees) per frame.
    pub theta_deg: Vec<f64>,
    /// Per frame, the index in `contact_names` of the link touching the cable, or −1.
    pub contact: Vec<i64>,
    /// Names of the links that touch the cable somewhere.
    pub contact_names: Vec<String>,
}

/// Checks that `plan` was made for `world`'s robot: same joints, known arms, waypoints,
/// times, velocities and arc lengths that agree. Fails with [`Error::Plan`] naming the segment.
pub(super) fn check_fits(world: &World, plan: &Plan) -> Result<()> {
    let joints = world.joint_names();
    if plan.joint_names != joints {
        return Err(Error::Plan(format!(
            "the plan's joints ({}) are not the robot's ({})",
            plan.joint_names.join(", "),
            joints.join(", ")
        )));
    }
    for (i, s) in plan.segments.iter().enumerate() {
        let fail = |what: String| Error::Plan(format!("segment {i} (`{}`): {what}", s.name));
        if s.waypoints.is_empty() || s.waypoints.len() != s.times.len() {
            return Err(fail(format!(
                "{} waypoints and {} times (need as many, at least one)",
                s.waypoints.len(),
                s.times.len()
            )));
        }
        if let Some(k) = s
            .waypoints
            .iter()
            .position(|q| q.len() != joints.len() || q.iter().any(|v| !v.is_finite()))
        {
            return Err(fail(format!(
                "waypoint {k} is not {} finite joint values",
                joints.len()
            )));
        }
        if s.times.iter().any(|t| !t.is_finite()) || s.times.windows(2).any(|w| w[1] < w[0]) {
            return Err(fail("times are not finite and non-decreasing".into()));
        }
        if s.velocities.len() != s.waypoints.len() {
            return Err(fail(format!(
                "{} velocities for {} waypoints (a plan written before velocities were: plan it again)",
                s.velocities.len(),
                s.waypoints.len()
            )));
        }
        if !s.path.is_empty() && s.arc_length.len() != s.waypoints.len() {
            return Err(fail(format!(
                "{} arc lengths for {} waypoints",
                s.arc_length.len(),
                s.waypoints.len()
            )));
        }
        let arms = [Some(s.arm.as_str()), held_by(s)];
        if let Some(arm) = arms.into_iter().flatten().find(|a| world.arm(a).is_err()) {
            return Err(fail(format!("unknown arm `{arm}`")));
        }
    }
    Ok(())
}

fn held_by(segment: &Segment) -> Option<&str> {
    match &segment.tool {
        ToolState::Held { arm, .. } => Some(arm),
        ToolState::Resting { .. } | ToolState::Absent => None,
    }
}

/// A frame: its segment, its plan time and the configuration then.
type Place = (usize, f64, Vec<f64>);

/// The frames: uniform in time at [`FRAME_RATE`] on the curve the robot runs
/// ([`Plan::sampler`], exact), or every sample of every segment when the plan has no duration.
fn places(plan: &Plan) -> Result<Vec<Place>> {
    let duration = plan.duration();
    if duration <= 0.0 {
        return Ok(plan
            .segments
            .iter()
            .enumerate()
            .flat_map(|(s, seg)| {
                seg.waypoints
                    .iter()
                    .zip(&seg.times)
                    .map(move |(q, &t)| (s, t, q.clone()))
            })
            .collect());
    }
    let sampler = plan.sampler();
    let count = (duration * FRAME_RATE).ceil() as usize + 1;
    (0..count)
        .map(|i| {
            let t = (i as f64 / FRAME_RATE).min(duration);
            let s = plan
                .segments
                .iter()
                .position(|seg| seg.times.last().is_some_and(|&end| end >= t))
                .unwrap_or(plan.segments.len() - 1);
            let (q, _) = sampler.at(t).ok_or_else(|| {
                Error::Plan(format!("segment {s}: no timed samples to run at {t} s"))
            })?;
            Ok((s, t, q))
        })
        .collect()
}

/// Samples `plan` (checked with [`check_fits`]); `moving` are the robot links whose poses
/// are recorded, the tool's pose comes after theirs.
pub(super) fn sample(world: &World, plan: &Plan, moving: &[usize]) -> Result<Frames> {
    let tether = world.tether();
    let all_links: Vec<usize> = (0..world.robot().links().len()).collect();
    let first_grasp = plan
        .segments
        .iter()
        .position(|s| s.kind == SegmentKind::Transfer);
    let mut frames = Frames {
        times: Vec::new(),
        segment: Vec::new(),
        poses: Vec::new(),
        cable: Vec::new(),
        theta_deg: Vec::new(),
        contact: Vec::new(),
        contact_names: Vec::new(),
    };
    for (s, time, q) in places(plan)? {
        let segment = &plan.segments[s];
        let poses = world.link_poses(&q);
        let tool_pose = match &segment.tool {
            ToolState::Resting { pose } => *pose,
            ToolState::Held { arm, grasp } => {
                let group = world
                    .arm(arm)
                    .map_err(|_| Error::Plan(format!("unknown arm `{arm}`")))?;
                poses[group.chain().tip_link()] * grasp.inverse()
            }
            ToolState::Absent => {
                return Err(Error::Plan(format!(
                    "segment `{}` has no tool: the viewer shows plans with the tool",
                    segment.name
                )))
            }
        };
        for &l in moving {
            frames.poses.extend(pose_array(&poses[l]));
        }
        frames.poses.extend(pose_array(&tool_pose));
        // The cable part the checks keep clear: all of it until the grasp, then all but the
        // grasp clearance next to the connection point (as the certifier checks it).
        let grasped = first_grasp.is_some_and(|g| s >= g);
        let (anchor, connection) = tether.cable_segment(&tool_pose);
        let checked = if grasped {
            tether.cable_segment_after_grasp(&tool_pose)
        } else {
            Some((anchor, connection))
        };
        let touching = checked.and_then(|(a, b)| {
            world
                .collision()
                .capsule_collision(&poses, &all_links, a, b, tether.cable_radius)
        });
        frames.contact.push(match touching {
            None => -1,
            Some(l) => {
                let name = &world.robot().links()[l].name;
                let index = match frames.contact_names.iter().position(|n| n == name) {
                    Some(i) => i,
                    None => {
                        frames.contact_names.push(name.clone());
                        frames.contact_names.len() - 1
                    }
                };
                index as i64
            }
        });
        let end = checked.map_or(anchor, |(_, end)| end);
        let b = tether.connection_vector(&tool_pose);
        let a = tether.reference_vector(&tool_pose);
        frames.cable.extend(
            [connection.coords, end.coords, b, a]
                .iter()
                .flat_map(|v| [v.x, v.y, v.z]),
        );
        frames.theta_deg.push(tether.theta(&tool_pose).to_degrees());
        frames.times.push(time);
        frames.segment.push(s);
    }
    Ok(frames)
}
