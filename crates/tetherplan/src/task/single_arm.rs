//! The single-arm task: start (home by default) → transit → approach → grasp → transfer →
//! release → retreat (→ the end configuration, when given).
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

/// Plans `task` with the arm `task.arm` from home, trying each grasp in turn: as
/// [`plan_between`] from the home configuration, with no end configuration.
///
/// Fails with [`Error::NoPlan`] naming, for every grasp, why it failed (no IK at the
/// pre-grasp, no usable goal configuration, motion planning failed on a named motion), or
/// why no grasp can work (θ above the threshold at the goal in constrained mode).
pub fn plan(world: &World, task: &Task, settings: &PlanSettings) -> Result<Plan> {
    plan_between(world, task, settings, &world.home_configuration(), None)
}

/// Plans `task` with the arm `task.arm` from the full robot configuration `start` (the
/// other arms stay there), trying each grasp in turn; with `end`, every arm then moves to
/// its values in that full configuration, one after the other, the tool left at the goal.
///
/// # Errors
/// [`Error::Invalid`] for an unknown arm or a `start` or `end` that is not a configuration
/// within the joint limits; [`Error::NoPlan`] as [`plan`], a failed move to `end` charged to
/// its grasp.
pub fn plan_between(
    world: &World,
    task: &Task,
    settings: &PlanSettings,
    start: &[f64],
    end: Option<&[f64]>,
) -> Result<Plan> {
    let started = Instant::now();
    world.check_configuration(start, "start")?;
    if let Some(end) = end {
        world.check_configuration(end, "end")?;
    }
    let group = world.arm(&task.arm)?;
    task.check(world, settings)?;
    let mut reasons = Vec::new();
    let mut causes = Vec::new();
    for grasp in &task.grasps {
        let mut stepper = Stepper::starting_at(
            world,
            settings,
            task.constrained,
            task.approach_distance,
            start.to_vec(),
        );
        let to_goal = ThenCarry {
            to: &task.goal,
            then_release: true,
            home_first: None,
        };
        let steps = stepper
            .reach(group, ToolAt::Free(task.start), grasp, Some(to_goal))
            .and_then(|()| stepper.carry(group, grasp, &task.goal, true))
            .and_then(|()| match end {
                Some(end) => {
                    stepper.go_to_configuration(end, ToolAt::Free(task.goal), "return to the end")
                }
                None => Ok(()),
            });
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
