//! A plan: ordered motion segments over the whole robot, with θ, torques and the
//! independent checker's verdict on every segment.

pub use crate::motion::certificate::{Certificate, CheckKind, TrustedPair, Violation};
pub use crate::motion::description::ToolState;

use crate::motion::description::Motion;
use crate::motion::timing;
use serde::{Deserialize, Serialize};

/// What a motion segment does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SegmentKind {
    /// The arm moves with an empty gripper; the tool rests (hanging) where it is.
    Transit,
    /// Straight-line approach along the gripper axis to the grasp, gripper open.
    Approach,
    /// The arm carries the tool in its closed gripper.
    Transfer,
    /// Straight-line retreat along the gripper axis after releasing the tool.
    Retreat,
}

impl SegmentKind {
    /// Whether the tool has been grasped once segments of `kinds` have run: from the first
    /// transfer on (the certifier's rule for when the cable's grasp clearance applies).
    pub fn grasped_after(kinds: impl IntoIterator<Item = SegmentKind>) -> bool {
        kinds.into_iter().any(|kind| kind == SegmentKind::Transfer)
    }
}

/// One motion of one arm.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Segment {
    /// Readable name, for example `left_arm transfer to goal`.
    pub name: String,
    /// What the segment does.
    pub kind: SegmentKind,
    /// The planning group that moves.
    pub arm: String,
    /// Where the tool is.
    pub tool: ToolState,
    /// Whether the moving arm's gripper is closed.
    pub gripper_closed: bool,
    /// Waypoints: full robot configurations (order of [`Plan::joint_names`]).
    pub waypoints: Vec<Vec<f64>>,
    /// Time (s) of each waypoint from the start of the plan.
    pub times: Vec<f64>,
    /// Joint velocity (rad/s or m/s, order of [`Plan::joint_names`]) at each waypoint; the
    /// acceleration is constant between two waypoints (see [`Plan::sample`]). Empty in plans
    /// written before velocities were.
    #[serde(default)]
    pub velocities: Vec<Vec<f64>>,
    /// θ (degrees) of the tool at each waypoint.
    pub theta_deg: Vec<f64>,
    /// Joint torques (N·m) that the cable and the tool's weight put on the arm holding the
    /// tool (the arm of [`ToolState::Held`]) at each waypoint, in that arm's joint order;
    /// empty while the tool rests.
    pub torques: Vec<Vec<f64>>,
    /// The independent checker's verdict on this segment.
    pub certificate: Certificate,
}

/// A whole plan. Its verdict, [`Plan::certified`] and [`Plan::failure`], is derived from the
/// segments' certificates; the plan JSON writes both beside the segments for its readers.
#[derive(Debug, Clone, Deserialize)]
pub struct Plan {
    /// Names of the robot's movable joints, the order of every waypoint.
    pub joint_names: Vec<String>,
    /// Whether the tether constraints were applied while planning.
    pub constrained: bool,
    /// The segments, in execution order.
    pub segments: Vec<Segment>,
    /// Wall-clock planning time (s), certification included.
    pub planning_time_s: f64,
    /// What failed before this plan was found (a grasp that did not work, a motion whose
    /// graph edge was removed), in order.
    pub repairs: Vec<String>,
}

impl Segment {
    /// The segment as a motion to certify; `tool_was_grasped` is whether the tool has been in
    /// a gripper at or before it.
    pub fn motion(&self, tool_was_grasped: bool) -> Motion<'_> {
        Motion {
            waypoints: &self.waypoints,
            tool: &self.tool,
            tool_was_grasped,
        }
    }
}

/// The plan as its JSON file holds it: the plan's fields and its derived verdict.
#[derive(Serialize)]
struct PlanJson<'a> {
    joint_names: &'a [String],
    constrained: bool,
    segments: &'a [Segment],
    certified: bool,
    failure: Option<&'a Violation>,
    planning_time_s: f64,
    repairs: &'a [String],
}

impl Serialize for Plan {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        PlanJson {
            joint_names: &self.joint_names,
            constrained: self.constrained,
            segments: &self.segments,
            certified: self.certified(),
            failure: self.failure(),
            planning_time_s: self.planning_time_s,
            repairs: &self.repairs,
        }
        .serialize(serializer)
    }
}

impl Plan {
    /// `true` only when the plan has segments and every one is certified.
    pub fn certified(&self) -> bool {
        !self.segments.is_empty() && self.segments.iter().all(|s| s.certificate.certified)
    }

    /// The first failed check of the whole plan, when not certified.
    pub fn failure(&self) -> Option<&Violation> {
        self.segments
            .iter()
            .find_map(|s| s.certificate.failure.as_ref())
    }

    /// The segments as motions to certify, in order, each grasped from the first transfer on.
    pub fn motions(&self) -> Vec<Motion<'_>> {
        (0..self.segments.len())
            .map(|i| {
                let grasped =
                    SegmentKind::grasped_after(self.segments[..=i].iter().map(|s| s.kind));
                self.segments[i].motion(grasped)
            })
            .collect()
    }

    /// Total duration (s) of the time-parameterized plan.
    pub fn duration(&self) -> f64 {
        self.segments
            .last()
            .and_then(|s| s.times.last().copied())
            .unwrap_or(0.0)
    }

    /// The configuration and joint velocity at time `t` (s from the start, clamped to the
    /// plan's duration): exact, the acceleration being constant between two waypoints. `None`
    /// for a plan with no waypoints, or one whose segments carry no velocities.
    pub fn sample(&self, t: f64) -> Option<(Vec<f64>, Vec<f64>)> {
        let segment = self
            .segments
            .iter()
            .find(|s| s.times.last().is_some_and(|&end| t <= end))
            .or(self.segments.last())?;
        timing::sample(&segment.waypoints, &segment.times, &segment.velocities, t)
    }

    /// Largest θ (degrees) in the plan: the certifier's dense maximum over the segments in
    /// which the tool moves, and θ at every waypoint, which also covers what follows a
    /// refusal (the certifier stops at its first failure).
    pub fn max_theta_deg(&self) -> f64 {
        self.segments
            .iter()
            .flat_map(|s| {
                std::iter::once(s.certificate.max_theta_deg).chain(s.theta_deg.iter().copied())
            })
            .fold(0.0, f64::max)
    }
}
