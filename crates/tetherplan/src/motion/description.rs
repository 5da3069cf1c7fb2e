//! What a motion is, as the independent certifier sees it: the robot's configurations in
//! order, where the tool is, whether it has been grasped yet, and the arm whose gripper
//! closes on the tool or opens from it during the motion.

use crate::math::Iso3;
use serde::{Deserialize, Serialize};

/// Where the tool is during a motion.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "state", rename_all = "snake_case")]
pub enum ToolState {
    /// The tool rests at a fixed pose (hanging from the balancer, or placed at the goal).
    Resting {
        /// Tool pose in the world.
        #[serde(with = "crate::math::pose_json")]
        pose: Iso3,
    },
    /// The tool is held by a gripper.
    Held {
        /// The planning group (arm) holding it.
        arm: String,
        /// The grasp: the gripper's centre frame (TCP) in the tool frame.
        #[serde(with = "crate::math::pose_json")]
        grasp: Iso3,
    },
    /// There is no tool (an arm-level motion without it): neither the tool nor its cable is
    /// in the scene, and θ does not apply.
    Absent,
}

/// One motion to certify: full robot configurations in order, with the tool where
/// [`Motion::tool`] says, and the blends that round the corners of the path between them
/// (the curve the robot runs, [`crate::motion::blend::Curve`]).
#[derive(Debug, Clone, Copy)]
pub struct Motion<'a> {
    /// Full robot configurations (the order of the robot's movable joints).
    pub waypoints: &'a [Vec<f64>],
    /// The blend length (rad) at each waypoint ([`crate::motion::blend`]); empty or zeros:
    /// the motion runs the polyline itself.
    pub blends: &'a [f64],
    /// Where the tool is during the motion.
    pub tool: &'a ToolState,
    /// Whether the tool has been in a gripper at or before this motion; before that,
    /// touching the cable at all is a failure.
    pub tool_was_grasped: bool,
    /// The arm whose gripper closes on the tool or opens from it in this motion (a segment
    /// of kind close or open, [`crate::plan::SegmentKind`]: its arm stands still while its
    /// finger joints move): its gripper links may touch the tool, as the holder's do, and no
    /// joint but its fingers may move. `None` for every other motion.
    pub gripping: Option<&'a str>,
}

/// What a gripper does at a [`GripEvent`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GripKind {
    /// The fingers close on the tool, to the grasp's width.
    Close,
    /// The fingers open, releasing the tool.
    Open,
}

/// A gripper closing on the tool or opening. From plan format 4 on it is a timed motion, the
/// segment `segment` of kind close or open ([`crate::plan::SegmentKind`]): the arm stands
/// still while its finger joints go from the values the segment before ends with to
/// [`GripEvent::values`], timed from rest to rest under the finger joints' own velocity
/// limits and the arm's acceleration limit, and certified as every segment is. In plans of
/// format 3 the fingers jumped at the event, between the segment before `segment` and
/// `segment` itself (`duration_s` 0); such a jump fails the certifier's continuity check.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GripEvent {
    /// Index of the segment in which the fingers move (format 3: the segment that starts
    /// with the fingers as the event leaves them).
    pub segment: usize,
    /// Time (s from the start of the plan) at which the fingers start moving: the start of
    /// that segment.
    pub time: f64,
    /// How long (s) the fingers take to move: the duration of that segment (0 in plans of
    /// format 3, whose fingers jumped).
    #[serde(default)]
    pub duration_s: f64,
    /// The planning group (arm) whose gripper acts.
    pub arm: String,
    /// Whether the gripper closes or opens.
    pub kind: GripKind,
    /// The opening (m) between the fingers after the event: the grasp's width for a
    /// close, the gripper's open width for an open.
    pub width_m: f64,
    /// The finger joints the event sets, by name (entries of the plan's `joint_names`).
    pub joints: Vec<String>,
    /// Their values (m or rad) after the event (where the segment `segment` ends), in the
    /// order of [`GripEvent::joints`].
    pub values: Vec<f64>,
}
