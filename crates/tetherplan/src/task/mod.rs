//! Tasks: what to do with the tool, and the planners that turn a task into a [`Plan`].
//!
//! [`single_arm`] plans home → transit → approach → grasp → transfer → release → retreat
//! with one arm; [`arm`] plans one free motion of one arm, to joint values or a TCP pose, and
//! answers IK, FK and validity questions, as mplib's planner does.
//!
//! [`Plan`]: crate::plan::Plan

#[cfg(feature = "ompl")]
pub mod arm;
#[cfg(feature = "ompl")]
mod policy;
#[cfg(feature = "ompl")]
mod profile;
#[cfg(feature = "ompl")]
pub(crate) use profile::held_load;
#[cfg(feature = "ompl")]
pub mod single_arm;
#[cfg(feature = "ompl")]
pub mod steps;
pub mod turns;

use crate::config::fields;
use crate::error::{Error, NoPlanCause, Result};
use crate::grasp::Grasp;
use std::f64::consts::PI;

/// Smallest joint step (rad) of the output paths and of the certifier's re-check.
pub const MIN_JOINT_STEP: f64 = 1e-4;

pub use crate::config::MAX_APPROACH_DISTANCE_M;
use crate::math::Iso3;
use crate::motion::certify::CertifySettings;
use crate::motion::planner::PlannerSettings;
use crate::world::World;

/// Pick the hanging tool and bring it to a goal pose.
#[derive(Debug, Clone, PartialEq)]
pub struct Task {
    /// The arm (group name) that picks, for single-arm plans.
    pub arm: String,
    /// Whether the tether constraints apply (θ and the cable as an obstacle).
    pub constrained: bool,
    /// Length (m) of the straight approach to the grasp and of the retreat after release.
    pub approach_distance: f64,
    /// The tool's pose (world) at the start, hanging from the balancer.
    pub start: Iso3,
    /// The tool's pose (world) at the goal.
    pub goal: Iso3,
    /// Candidate grasps, tried in order.
    pub grasps: Vec<Grasp>,
}

impl Task {
    /// Checks the task and the settings before planning: [`PlanSettings::check`], a finite
    /// approach distance in [0, 1] m, finite start, goal and grasp poses, then
    /// [`Task::check_goal`].
    pub fn check(&self, world: &World, settings: &PlanSettings) -> Result<()> {
        settings.check()?;
        fields::within(
            "task.approach_distance",
            self.approach_distance,
            0.0,
            MAX_APPROACH_DISTANCE_M,
            "m",
        )?;
        let finite = |pose: &Iso3| {
            pose.translation.vector.iter().all(|v| v.is_finite())
                && pose.rotation.coords.iter().all(|v| v.is_finite())
        };
        for (field, pose) in [("task.start", &self.start), ("task.goal", &self.goal)]
            .into_iter()
            .chain(self.grasps.iter().map(|g| ("task.grasps", &g.pose)))
        {
            if !finite(pose) {
                return Err(fields::invalid(field, "the pose is not finite"));
            }
        }
        self.check_goal(world)
    }

    /// Fails with [`Error::NoPlan`] when no plan can exist whatever the grasp or the arm: no
    /// grasps, or (constrained) θ above the threshold at the goal.
    pub fn check_goal(&self, world: &World) -> Result<()> {
        if self.grasps.is_empty() {
            return Err(Error::no_plan(
                NoPlanCause::NoGrasps,
                "the task has no grasps",
            ));
        }
        if self.constrained && !world.tether().within_threshold(&self.goal) {
            return Err(Error::no_plan(NoPlanCause::ThetaAtGoal, format!(
                "θ at the goal pose is {:.1}°, above the {:.1}° threshold: no grasp can place the tool there",
                world.tether().theta(&self.goal).to_degrees(),
                world.tether().threshold.to_degrees()
            )));
        }
        Ok(())
    }
}

/// How to plan: the OMPL planner, the certifier and the resolution of output paths.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanSettings {
    /// The OMPL planner for every free motion.
    pub planner: PlannerSettings,
    /// The independent dense re-check.
    pub certify: CertifySettings,
    /// Cartesian step (m) of straight-line approach and retreat (default: 5 mm).
    pub linear_step: f64,
    /// Largest joint step (rad) between the waypoints written to a plan (default: 2°).
    pub output_step: f64,
    /// Take the straight joint-space motion to the nearest goal when it is valid, before
    /// asking OMPL (default: true; no path is shorter). Off, every free motion is OMPL's.
    pub straight_first: bool,
    /// Largest joint-space distance (rad) by which the blends that round a path's corners
    /// may stray from it (default: 0.25°); the certifier proves the blended curve within it.
    /// 0: no blends, the motion stops wherever its path turns.
    pub max_blend_deviation: f64,
}

impl PlanSettings {
    /// Checks every step: `linear_step` in [10 µm, 0.1 m], `output_step` and
    /// `certify.max_joint_step` in [1e-4, π] rad (a step of 0, or a tiny one, would make
    /// a path of unbounded length), and `max_blend_deviation` in [0, 0.1] rad.
    ///
    /// # Errors
    /// [`Error::Invalid`] naming the field.
    pub fn check(&self) -> Result<()> {
        fields::within("linear_step", self.linear_step, 1e-5, 0.1, "m")?;
        fields::within("output_step", self.output_step, MIN_JOINT_STEP, PI, "rad")?;
        fields::within(
            "certify.max_joint_step",
            self.certify.max_joint_step,
            MIN_JOINT_STEP,
            PI,
            "rad",
        )?;
        fields::within(
            "max_blend_deviation",
            self.max_blend_deviation,
            0.0,
            0.1,
            "rad",
        )
    }

    /// Switches every free motion to OMPL planner `name`, keeping the parameters it has and
    /// dropping the others (another planner's `range`, say); returns the dropped keys.
    ///
    /// # Errors
    /// [`Error::UnknownPlanner`] for a name OMPL does not have.
    #[cfg(feature = "ompl")]
    pub fn switch_planner(&mut self, name: &str) -> Result<Vec<String>> {
        let known = crate::motion::ompl::planner_parameters(name)?;
        let (kept, dropped): (Vec<_>, Vec<_>) = std::mem::take(&mut self.planner.params)
            .into_iter()
            .partition(|(key, _)| known.contains(key));
        self.planner.params = kept;
        self.planner.planner = name.to_string();
        Ok(dropped.into_iter().map(|(key, _)| key).collect())
    }
}

impl Default for PlanSettings {
    /// ```
    /// let s = tetherplan::task::PlanSettings::default();
    /// assert_eq!(s.planner.planner, "RRTConnect");
    /// assert!((s.linear_step - 0.005).abs() < 1e-12);
    /// assert!(s.straight_first);
    /// ```
    fn default() -> Self {
        PlanSettings {
            planner: PlannerSettings::default(),
            certify: CertifySettings::default(),
            linear_step: 0.005,
            output_step: 2f64.to_radians(),
            straight_first: true,
            max_blend_deviation: 0.25f64.to_radians(),
        }
    }
}

impl Task {
    /// The candidate grasps' names, in the order the planner tries them.
    pub fn grasp_names(&self) -> Vec<String> {
        self.grasps.iter().map(|g| g.name.clone()).collect()
    }

    /// The grasp `name`.
    ///
    /// # Errors
    /// [`Error::Invalid`] naming the grasp and listing the task's grasps.
    pub fn grasp(&self, name: &str) -> Result<&Grasp> {
        self.grasps.iter().find(|g| g.name == name).ok_or_else(|| {
            Error::invalid(
                "grasp",
                format!(
                    "no grasp `{name}` in the task; its grasps: {}",
                    self.grasp_names().join(", ")
                ),
            )
        })
    }
}
