//! Free motions of one arm: the straight joint-space motion to the nearest goal when it is
//! valid, else OMPL's path; either way the path ends exactly on one of the goals.

use crate::error::{Error, Result};
use crate::motion::checker::ArmChecker;
use crate::motion::interpolate::densify;
use crate::motion::ompl::{self, MotionQuery, PlannerSettings};
use crate::world::Group;

/// One free motion ready for OMPL: start, goal set, validity checker and settings.
pub struct FreeMotion<'w> {
    /// The moving arm.
    pub group: &'w Group,
    /// Start configuration of the arm.
    pub start: Vec<f64>,
    /// Goal configurations of the arm (the path ends exactly on one of them).
    pub goals: Vec<Vec<f64>>,
    /// Validity of the motion's states.
    pub checker: ArmChecker<'w>,
    /// Planner settings, checking motions no coarser than the certifier's joint step.
    pub planner: PlannerSettings,
    /// The certifier's joint step (rad): the straight motion to a goal is checked at it.
    pub joint_step: f64,
    /// Whether to try the straight motion to the nearest goal before OMPL.
    pub straight_first: bool,
    /// What the motion is, for failure reports (for example `left_arm transfer`).
    pub what: String,
}

impl FreeMotion<'_> {
    /// Plans the motion; the path ends exactly on one of the goals. The straight joint-space
    /// motion to the nearest goal that it reaches validly (every state at the certifier's
    /// joint step) is taken when there is one: no path is shorter; otherwise OMPL plans.
    ///
    /// # Errors
    /// Settings that OMPL would refuse are refused either way ([`ompl::check`]).
    pub fn plan(&self) -> Result<Vec<Vec<f64>>> {
        let chain = self.group.chain();
        let query = MotionQuery {
            lower: chain.lower(),
            upper: chain.upper(),
            start: &self.start,
            goals: &self.goals,
        };
        ompl::check(&query, &self.planner)?;
        if let Some(direct) = self.straight_first.then(|| self.direct()).flatten() {
            return Ok(direct);
        }
        let mut path =
            ompl::plan_reusing(&query, &self.checker, &self.planner).map_err(|e| match e {
                Error::NoPlan { cause, why } => {
                    Error::no_plan(cause, format!("{}: {why}", self.what))
                }
                other => other,
            })?;
        let end = self.goals[closest(&self.goals, path.last())].clone();
        match path.last_mut() {
            Some(last) => *last = end,
            None => path.push(end),
        }
        Ok(path)
    }

    /// The straight motion from the start to the nearest goal it reaches validly.
    fn direct(&self) -> Option<Vec<Vec<f64>>> {
        let mut goals: Vec<&Vec<f64>> = self.goals.iter().collect();
        goals.sort_by(|a, b| distance(a, &self.start).total_cmp(&distance(b, &self.start)));
        goals.into_iter().find_map(|goal| {
            let path = vec![self.start.clone(), goal.clone()];
            let dense = densify(&path, self.joint_step);
            self.checker
                .first_rejected(&dense)
                .is_none()
                .then_some(path)
        })
    }
}

/// The configured planner settings for a free motion of an arm with joint limits
/// `lower`..`upper`, checking motions no coarser than the certifier's joint step (OMPL's
/// resolution is a fraction of the space's extent).
pub fn planner_settings(
    configured: &PlannerSettings,
    lower: &[f64],
    upper: &[f64],
    max_joint_step: f64,
) -> PlannerSettings {
    let extent = lower
        .iter()
        .zip(upper)
        .map(|(l, u)| (u - l).powi(2))
        .sum::<f64>()
        .sqrt();
    let mut settings = configured.clone();
    if extent > 0.0 {
        settings.resolution = settings.resolution.min(max_joint_step / extent);
    }
    settings
}

/// Index of the configuration in `candidates` nearest to `q` (0 when `q` is `None`): the goal
/// a planned path ended on.
pub fn closest(candidates: &[Vec<f64>], q: Option<&Vec<f64>>) -> usize {
    let Some(q) = q else { return 0 };
    (0..candidates.len())
        .min_by(|&a, &b| distance(&candidates[a], q).total_cmp(&distance(&candidates[b], q)))
        .unwrap_or(0)
}

/// Squared joint-space distance between `a` and `b`.
fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum()
}
