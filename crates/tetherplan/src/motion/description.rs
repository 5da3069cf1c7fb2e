//! What a motion is, as the independent certifier sees it: the robot's configurations in
//! order, where the tool is, and whether it has been grasped yet.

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
}
