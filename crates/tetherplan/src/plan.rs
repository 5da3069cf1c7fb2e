//! A plan: ordered motion segments over the whole robot, with θ, torques and the
//! independent checker's verdict on every segment.

use crate::math::Iso3;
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

/// Where the tool is during a segment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "state", rename_all = "snake_case")]
pub enum ToolState {
    /// The tool rests at a fixed pose (hanging from the balancer, or placed at the goal).
    Resting {
        /// Tool pose in the world.
        #[serde(with = "pose_json")]
        pose: Iso3,
    },
    /// The tool is held by a gripper.
    Held {
        /// The planning group (arm) holding it.
        arm: String,
        /// The grasp: the gripper's centre frame (TCP) in the tool frame.
        #[serde(with = "pose_json")]
        grasp: Iso3,
    },
}

/// Which check of the independent checker failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CheckKind {
    /// A joint value outside its limits.
    JointLimits,
    /// Two consecutive waypoints are not connected (a jump larger than the planner allows).
    Continuity,
    /// Robot–robot, robot–environment or tool–environment/robot collision.
    Collision,
    /// θ above the threshold while the tool moves.
    Theta,
    /// The robot touched the cable before grasping the tool.
    CableBeforeGrasp,
    /// The robot touched the moving cable while carrying the tool (entanglement).
    CableAfterGrasp,
}

/// A failed check, and where.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Violation {
    /// The check that failed.
    pub check: CheckKind,
    /// Index of the segment in [`Plan::segments`].
    pub segment: usize,
    /// Position along the segment, in waypoints (fractional between two waypoints).
    pub waypoint: f64,
    /// What touched what, or the value that is out of range.
    pub detail: String,
}

/// The independent checker's verdict.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Certificate {
    /// `true` only when the independent dense re-check passed.
    pub certified: bool,
    /// The first failed check, when not certified.
    pub failure: Option<Violation>,
    /// Largest θ (degrees) met while the tool moved; 0 when it did not move.
    pub max_theta_deg: f64,
    /// Number of states re-checked.
    pub states_checked: usize,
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
    /// θ (degrees) of the tool at each waypoint.
    pub theta_deg: Vec<f64>,
    /// Joint torques (N·m) that the cable and the tool's weight put on the arm holding the
    /// tool (the arm of [`ToolState::Held`]) at each waypoint, in that arm's joint order;
    /// empty while the tool rests.
    pub torques: Vec<Vec<f64>>,
    /// The independent checker's verdict on this segment.
    pub certificate: Certificate,
}

/// A whole plan.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Plan {
    /// Names of the robot's movable joints, the order of every waypoint.
    pub joint_names: Vec<String>,
    /// Whether the tether constraints were applied while planning.
    pub constrained: bool,
    /// The segments, in execution order.
    pub segments: Vec<Segment>,
    /// `true` only when every segment is certified.
    pub certified: bool,
    /// The first failed check of the whole plan, when not certified.
    pub failure: Option<Violation>,
    /// Wall-clock planning time (s), certification included.
    pub planning_time_s: f64,
    /// What failed before this plan was found (a grasp that did not work, a motion whose
    /// graph edge was removed), in order.
    pub repairs: Vec<String>,
}

impl Plan {
    /// Total duration (s) of the time-parameterized plan.
    pub fn duration(&self) -> f64 {
        self.segments
            .last()
            .and_then(|s| s.times.last().copied())
            .unwrap_or(0.0)
    }

    /// Largest θ (degrees) over all segments in which the tool moves.
    pub fn max_theta_deg(&self) -> f64 {
        self.segments
            .iter()
            .map(|s| s.certificate.max_theta_deg)
            .fold(0.0, f64::max)
    }
}

/// Serializes poses as `{ "xyz": [..], "quat_xyzw": [..] }`, and reads them back.
pub mod pose_json {
    use crate::math::{Iso3, UnitQuat};
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    #[derive(Serialize, Deserialize)]
    struct PoseJson {
        xyz: [f64; 3],
        quat_xyzw: [f64; 4],
    }

    /// Serializes one pose.
    pub fn serialize<S: Serializer>(pose: &Iso3, serializer: S) -> Result<S::Ok, S::Error> {
        let t = pose.translation.vector;
        let q = pose.rotation.quaternion();
        PoseJson {
            xyz: [t.x, t.y, t.z],
            quat_xyzw: [q.i, q.j, q.k, q.w],
        }
        .serialize(serializer)
    }

    /// Reads one pose; the quaternion is normalized (it must not be zero or non-finite).
    pub fn deserialize<'de, D: Deserializer<'de>>(deserializer: D) -> Result<Iso3, D::Error> {
        let p = PoseJson::deserialize(deserializer)?;
        let [x, y, z, w] = p.quat_xyzw;
        let q = nalgebra::Quaternion::new(w, x, y, z);
        let norm = q.norm();
        if !(norm.is_finite() && norm > 1e-9) || p.xyz.iter().any(|v| !v.is_finite()) {
            return Err(serde::de::Error::custom(format!(
                "pose {:?} {:?} is not finite with a non-zero quaternion",
                p.xyz, p.quat_xyzw
            )));
        }
        Ok(Iso3::from_parts(
            nalgebra::Translation3::new(p.xyz[0], p.xyz[1], p.xyz[2]),
            UnitQuat::new_normalize(q),
        ))
    }
}
