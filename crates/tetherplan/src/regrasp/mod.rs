//! The dual-arm regrasp planner (Wan et al.) with the tether constraints.
//!
//! 1. Places: the start pose, the goal pose and the candidate handover poses, the latter
//!    pruned by θ before any IK (constrained mode).
//! 2. Nodes (arm, grasp, place) that have an IK branch passing collision and θ
//!    ([`graph::Graph`]); handover edges only between grasps whose grippers keep clear of
//!    each other and of the cable.
//! 3. Search the cheapest route, plan its motions one by one with the [`Stepper`]; when a
//!    motion fails, remove its edge and search again, until a plan is found or
//!    [`RegraspSettings::max_motion_failures`] is spent.
//!
//! The planner (`plan`, `Planner`) is built with the `ompl` feature; the settings, the graph
//! and the handover poses are not.
//!
//! Either arm may pick; single-arm routes are found where they exist (they are cheaper),
//! routes with handovers where they are needed.

#[cfg(feature = "ompl")]
mod feasibility;
pub mod graph;
pub mod handover;
#[cfg(feature = "ompl")]
mod planner;
#[cfg(feature = "ompl")]
mod route;
#[cfg(feature = "ompl")]
mod search;

#[cfg(feature = "ompl")]
pub use feasibility::arms_with_a_node;
#[cfg(feature = "ompl")]
pub use planner::{plan, plan_or_cause, Planner};

pub use crate::error::{NoPlan, NoPlanCause};
use graph::Costs;
use handover::HandoverSettings;

/// Settings of the regrasp planner.
#[derive(Debug, Clone, PartialEq)]
pub struct RegraspSettings {
    /// Candidate handover poses.
    pub handover: HandoverSettings,
    /// Edge costs of the graph.
    pub costs: Costs,
    /// Motion planning failures allowed before giving up (default: 24).
    pub max_motion_failures: usize,
    /// Only the first this many of the task's grasps (which it lists best first) enter the
    /// graph (default: 32). The handovers between grasps grow with the square of their
    /// number: thousands of grasps would make the search take hours.
    pub max_grasps: usize,
}

impl Default for RegraspSettings {
    /// ```
    /// let s = tetherplan::regrasp::RegraspSettings::default();
    /// assert_eq!(s.max_motion_failures, 24);
    /// assert_eq!(s.max_grasps, 32);
    /// ```
    fn default() -> Self {
        RegraspSettings {
            handover: HandoverSettings::default(),
            costs: Costs::default(),
            max_motion_failures: 24,
            max_grasps: 32,
        }
    }
}
