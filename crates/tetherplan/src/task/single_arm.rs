//! The single-arm task: home → transit → approach → grasp → transfer → release → retreat.
//!
//! Grasps are tried in order; for each, the [`Stepper`] lets OMPL choose the IK branches
//! through goal sets (pre-grasps with a valid straight approach, goals with a valid straight
//! retreat). The finished plan is certified by [`crate::motion::certify`]; a plan is returned
//! even when the certifier rejects it (the unconstrained baseline often is), with
//! `certified = false` and the failed check.

use super::steps::{Stepper, ThenCarry, ToolAt};
use super::{PlanSettings, Task};
use crate::error::{Error, NoPlanCause, Result};
use crate::plan::Plan;
use crate::world::World;
use std::time::Instant;

/// Plans `task` with the arm `task.arm`, trying each grasp in turn.
///
/// Fails with [`Error::NoPlan`] naming, for every grasp, why it failed (no IK at the
/// pre-grasp, no usable goal configuration, motion planning failed on a named motion), or
/// why no grasp can work (θ above the threshold at the goal in constrained mode).
pub fn plan(world: &World, task: &Task, settings: &PlanSettings) -> Result<Plan> {
    let started = Instant::now();
    let group = world.arm(&task.arm)?;
    task.check(world, settings)?;
    let mut reasons = Vec::new();
    let mut causes = Vec::new();
    for grasp in &task.grasps {
        let mut stepper = Stepper::new(world, settings, task.constrained, task.approach_distance);
        let to_goal = ThenCarry {
            to: &task.goal,
            then_release: true,
            home_first: None,
        };
        let steps = stepper
            .reach(group, ToolAt::Free(task.start), grasp, Some(to_goal))
            .and_then(|()| stepper.carry(group, grasp, &task.goal, true));
        match steps {
            Ok(()) => {
                return Ok(Plan {
                    repairs: reasons,
                    ..stepper.finish(started)
                })
            }
            Err(Error::NoPlan { cause, why }) => {
                causes.push(cause);
                reasons.push(format!("grasp `{}`: {why}", grasp.name));
            }
            Err(other) => return Err(other),
        }
    }
    Err(Error::no_plan(
        most_common(&causes).unwrap_or(NoPlanCause::NoGrasps),
        reasons.join("; "),
    ))
}

/// The cause that most grasps failed with (the first of them on a tie).
fn most_common(causes: &[NoPlanCause]) -> Option<NoPlanCause> {
    let count = |c: &NoPlanCause| causes.iter().filter(|d| *d == c).count();
    causes.iter().copied().rev().max_by_key(|c| count(c))
}
