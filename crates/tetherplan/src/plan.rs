//! A plan: ordered motion segments over the whole robot, with θ, torques and the
//! independent checker's verdict on every segment.

pub use crate::motion::certificate::{Certificate, CheckKind, TrustedPair, Violation};
pub use crate::motion::description::{GripEvent, GripKind, ToolState};

use crate::motion::blend::Curve;
use crate::motion::description::Motion;
use crate::motion::timing;
use serde::{Deserialize, Serialize};
use std::borrow::Cow;

/// The version of the plan format this library writes ([`Plan::format`]). Format 2 (issue
/// 18): a segment holds its certified polyline (`path`) and blends, and its `waypoints`,
/// `times`, `velocities` and `arc_length` are samples of the timed curve. Format 1, plans
/// without a `format` field, had the polyline in `waypoints` and stopped at every turn.
/// Format 3 (issue 21): moving finger joints close to the grasp's width while an arm holds
/// the tool, and the plan's `events` mark each close and open ([`GripEvent`]); plans of
/// format 2 and before have no events, their fingers open throughout. Format 4: the fingers
/// no longer jump at an event; they close and open in segments of their own
/// ([`SegmentKind::Close`], [`SegmentKind::Open`]), timed under the finger joints' limits
/// while the arm stands still, and each event names its segment and gives its
/// `duration_s`. Plans of format 3 are still read; their jumps fail the certifier's
/// continuity check (a controller cannot run them).
pub const PLAN_FORMAT: u32 = 4;

fn format_1() -> u32 {
    1
}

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
    /// The arm stands still while its gripper's finger joints close on the tool, from open
    /// to the grasp's width (grippers with moving fingers only); the tool is where it was
    /// before (resting, or held by the other arm in a handover).
    Close,
    /// The arm stands still while its gripper's finger joints open, releasing the tool; the
    /// tool is where it stays after (resting, or held by the other arm in a handover).
    Open,
}

impl SegmentKind {
    /// Whether the tool has been grasped once segments of `kinds` have run: from the first
    /// transfer on (the certifier's rule for when the cable's grasp clearance applies).
    pub fn grasped_after(kinds: impl IntoIterator<Item = SegmentKind>) -> bool {
        kinds.into_iter().any(|kind| kind == SegmentKind::Transfer)
    }

    /// Whether a segment of this kind moves only a gripper's fingers (a close or an open).
    pub fn is_grip(self) -> bool {
        matches!(self, SegmentKind::Close | SegmentKind::Open)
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
    /// Whether the moving arm's gripper is closed (at the end, for a close or an open; on a
    /// gripper with moving fingers, its finger joints in the waypoints say how far:
    /// [`Plan::events`]).
    pub gripper_closed: bool,
    /// The certified path: the planned polyline of full robot configurations (order of
    /// [`Plan::joint_names`]). Empty in plans of format 1, whose `waypoints` were the path.
    #[serde(default)]
    pub path: Vec<Vec<f64>>,
    /// The blend length (rad) at each waypoint of [`Segment::path`]: the curve the robot
    /// runs is the path with these corners rounded by circular arcs
    /// ([`crate::motion::blend`]); 0 where it goes straight on or stops.
    #[serde(default)]
    pub blends: Vec<f64>,
    /// Samples of the timed curve at its timing grid: full robot configurations.
    pub waypoints: Vec<Vec<f64>>,
    /// Time (s) of each sample from the start of the plan.
    pub times: Vec<f64>,
    /// Joint velocity (rad/s or m/s, order of [`Plan::joint_names`]) at each sample. Empty in
    /// plans written before velocities were.
    #[serde(default)]
    pub velocities: Vec<Vec<f64>>,
    /// Arc length (rad, joint space) along the curve of each sample; between two samples the
    /// path acceleration is constant (see [`Plan::sample`]). Empty in plans of format 1.
    #[serde(default)]
    pub arc_length: Vec<f64>,
    /// θ (degrees) of the tool at each sample.
    pub theta_deg: Vec<f64>,
    /// Joint torques (N·m) that the cable and the tool's weight put on the arm holding the
    /// tool (the arm of [`ToolState::Held`]) at each sample, in that arm's joint order;
    /// empty while the tool rests.
    pub torques: Vec<Vec<f64>>,
    /// The independent checker's verdict on this segment (its curve: the path with its
    /// blends). A failure's position is in waypoints of [`Segment::path`].
    pub certificate: Certificate,
}

/// A whole plan. Its verdict, [`Plan::certified`] and [`Plan::failure`], is derived from the
/// segments' certificates; the plan JSON writes both beside the segments for its readers.
#[derive(Debug, Clone, Deserialize)]
pub struct Plan {
    /// The plan format's version ([`PLAN_FORMAT`] for the plans this library writes; 1 for
    /// plans written before the field).
    #[serde(default = "format_1")]
    pub format: u32,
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
    /// Each gripper's closes and opens, in time order: the segments in which its finger
    /// joints (robot joints, in [`Plan::joint_names`]) move (in plans of format 3: where they
    /// jumped between two segments). Only grippers with moving fingers have events; empty in
    /// plans of format 2 and before.
    #[serde(default)]
    pub events: Vec<GripEvent>,
}

impl Segment {
    /// The segment as a motion to certify: its path and blends (the curve it runs), its arm
    /// gripping in a close or an open; `tool_was_grasped` is whether the tool has been in a
    /// gripper at or before it.
    pub fn motion(&self, tool_was_grasped: bool) -> Motion<'_> {
        Motion {
            waypoints: self.certified_path(),
            blends: &self.blends,
            tool: &self.tool,
            tool_was_grasped,
            gripping: self.kind.is_grip().then_some(self.arm.as_str()),
        }
    }

    /// How long the segment's motion takes (s): from its first sample's time to its last.
    pub fn duration(&self) -> f64 {
        match (self.times.first(), self.times.last()) {
            (Some(start), Some(end)) => end - start,
            _ => 0.0,
        }
    }

    /// The certified polyline: [`Segment::path`], or the waypoints of a format-1 plan.
    pub fn certified_path(&self) -> &[Vec<f64>] {
        if self.path.is_empty() {
            &self.waypoints
        } else {
            &self.path
        }
    }

    /// The curve the segment runs: its path with its blends.
    pub fn curve(&self) -> Curve {
        Curve::new(self.certified_path(), &self.blends)
    }

    /// The arc length of each sample: [`Segment::arc_length`], or, in a plan of format 1
    /// (which ran its polyline, stopping wherever it turns), the length along the waypoints.
    pub fn sample_arc_lengths(&self) -> Cow<'_, [f64]> {
        if !self.arc_length.is_empty() || !self.path.is_empty() {
            return Cow::Borrowed(&self.arc_length);
        }
        let mut along = 0.0;
        let mut lengths = Vec::with_capacity(self.waypoints.len());
        for (k, q) in self.waypoints.iter().enumerate() {
            if let Some(previous) = k.checked_sub(1).map(|j| &self.waypoints[j]) {
                along += q
                    .iter()
                    .zip(previous)
                    .map(|(a, b)| (a - b).powi(2))
                    .sum::<f64>()
                    .sqrt();
            }
            lengths.push(along);
        }
        Cow::Owned(lengths)
    }
}

/// Samples a plan's timed curves at any time; it builds each segment's curve once.
#[derive(Debug, Clone)]
pub struct Sampler<'a> {
    plan: &'a Plan,
    curves: Vec<Curve>,
    arc_lengths: Vec<Cow<'a, [f64]>>,
}

impl Sampler<'_> {
    /// The configuration and joint velocity at time `t` (s from the start, clamped to the
    /// plan's duration), as [`Plan::sample`].
    pub fn at(&self, t: f64) -> Option<(Vec<f64>, Vec<f64>)> {
        let segments = &self.plan.segments;
        let i = segments
            .iter()
            .position(|s| s.times.last().is_some_and(|&end| t <= end))
            .or(segments.len().checked_sub(1))?;
        let s = &segments[i];
        timing::sample(
            &self.curves[i],
            &s.times,
            &s.velocities,
            &self.arc_lengths[i],
            t,
        )
    }
}

/// The plan as its JSON file holds it: the plan's fields, its derived verdict and its
/// duration of motion ([`Plan::duration`]).
#[derive(Serialize)]
struct PlanJson<'a> {
    format: u32,
    joint_names: &'a [String],
    constrained: bool,
    segments: Vec<SegmentJson<'a>>,
    certified: bool,
    failure: Option<&'a Violation>,
    duration_s: f64,
    planning_time_s: f64,
    repairs: &'a [String],
    events: &'a [GripEvent],
}

/// A segment as the plan JSON holds it: its fields and its duration ([`Segment::duration`]).
#[derive(Serialize)]
struct SegmentJson<'a> {
    #[serde(flatten)]
    segment: &'a Segment,
    duration_s: f64,
}

impl Serialize for Plan {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        PlanJson {
            format: self.format,
            joint_names: &self.joint_names,
            constrained: self.constrained,
            segments: self
                .segments
                .iter()
                .map(|segment| SegmentJson {
                    segment,
                    duration_s: segment.duration(),
                })
                .collect(),
            certified: self.certified(),
            failure: self.failure(),
            duration_s: self.duration(),
            planning_time_s: self.planning_time_s,
            repairs: &self.repairs,
            events: &self.events,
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

    /// Total duration (s) of the time-parameterized plan: the last sample's time.
    pub fn duration(&self) -> f64 {
        self.segments
            .last()
            .and_then(|s| s.times.last().copied())
            .unwrap_or(0.0)
    }

    /// The configuration and joint velocity at time `t` (s from the start, clamped to the
    /// plan's duration) on the curve the robot runs: exact, the path acceleration being
    /// constant between two samples (a plan of format 1 is sampled along its polyline). `None`
    /// for a plan with no samples, or one whose segments carry no velocities. To sample many
    /// times, [`Plan::sampler`] builds the curves once.
    pub fn sample(&self, t: f64) -> Option<(Vec<f64>, Vec<f64>)> {
        self.sampler().at(t)
    }

    /// A sampler of the plan's timed curves.
    pub fn sampler(&self) -> Sampler<'_> {
        Sampler {
            plan: self,
            curves: self.segments.iter().map(Segment::curve).collect(),
            arc_lengths: self
                .segments
                .iter()
                .map(Segment::sample_arc_lengths)
                .collect(),
        }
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
