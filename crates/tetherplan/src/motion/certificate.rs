//! The independent certifier's verdict on a motion: which check failed, where, and what it
//! met.

use serde::{Deserialize, Serialize};

/// Which check of the independent checker failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CheckKind {
    /// A joint value outside its limits.
    JointLimits,
    /// Two consecutive waypoints are not connected (a jump larger than the planner allows),
    /// a segment does not start where the one before ended, or a joint other than the
    /// gripper's fingers moves in a close or an open.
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
    /// Index of the segment in [`Plan::segments`](crate::plan::Plan::segments).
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
    /// The link pairs, with at least one link that moves in the segment, that the certifier
    /// did not check because the robot's set-up disables them (its SRDF, for any reason but
    /// adjacency), as the planner does: MoveIt's one collision policy. Empty when no SRDF
    /// pair concerns the segment.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub trusted_pairs: Vec<TrustedPair>,
}

/// A link pair that the certifier trusted without checking it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct TrustedPair {
    /// First link's name.
    pub link1: String,
    /// Second link's name.
    pub link2: String,
    /// Why it is disabled, as the SRDF spells it (`Never`, `Default`, `Always`, `User`).
    pub reason: String,
}
