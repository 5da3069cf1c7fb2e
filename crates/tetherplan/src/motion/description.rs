//! What a motion is, as the independent certifier sees it: the robot's configurations in
//! order, where the tool is, whether it has been grasped yet, and the gripper events that
//! set finger joints just before it starts.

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
    /// The gripper events between the previous motion and this one: the only joints in
    /// which this motion may start away from where the previous one ended are the finger
    /// joints they set, at the values they set.
    pub events: &'a [GripEvent],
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

/// A gripper closing on the tool or opening, between two segments of a plan: the arm stands
/// still while its finger joints go from the values the previous segment ends with to
/// [`GripEvent::values`], which the segment `segment` starts with.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GripEvent {
    /// Index of the segment that starts with the fingers as the event leaves them (the
    /// event happens just before it).
    pub segment: usize,
    /// Time (s from the start of the plan) of the event: the start of that segment.
    pub time: f64,
    /// The planning group (arm) whose gripper acts.
    pub arm: String,
    /// Whether the gripper closes or opens.
    pub kind: GripKind,
    /// The opening (m) between the fingers after the event: the grasp's width for a
    /// close, the gripper's open width for an open.
    pub width_m: f64,
    /// The finger joints the event sets, by name (entries of the plan's `joint_names`).
    pub joints: Vec<String>,
    /// Their values (m or rad) after the event, in the order of [`GripEvent::joints`].
    pub values: Vec<f64>,
}
