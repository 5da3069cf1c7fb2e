//! Arm-level calls, as mplib's planner offers them: one free motion of one arm from any
//! configuration of the robot to joint values ([`ArmCall::plan_qpos`]) or to a TCP pose
//! ([`ArmCall::plan_pose`]), the arm's valid IK solutions ([`ArmCall::ik`]), its TCP pose
//! ([`tcp_pose`]) and why a configuration is invalid ([`invalidity`]).
//!
//! The tool rests (hanging, its cable an obstacle while the constraints apply), an arm
//! holds it with a grasp, or there is none ([`ToolAt`]). Every motion is planned and certified as the task
//! planners' steps are ([`Stepper::move_to`]): the planner's checker, then the independent
//! certifier on the dense path.

use super::steps::{Stepper, ToolAt};
use super::PlanSettings;
use crate::error::{Error, NoPlanCause, Result};
use crate::math::Iso3;
use crate::motion::free::FreeMotion;
use crate::plan::Plan;
use crate::world::{arm_values, set_arm, Group, World};
use std::time::Instant;

/// One arm-level call: the world, the settings, the robot's start and where the tool is.
pub struct ArmCall<'w> {
    world: &'w World,
    stepper: Stepper<'w>,
    tool: ToolAt,
}

impl<'w> ArmCall<'w> {
    /// A call on `world` with `settings`, the tether constraints on or off (`constrained`),
    /// the robot at full configuration `start` and the tool at `tool` (once held, the
    /// cable's rule after the grasp applies).
    ///
    /// # Errors
    /// [`Error::Invalid`] when `start` is not a configuration within the joint limits or a
    /// holder is not an arm of the world.
    pub fn new(
        world: &'w World,
        settings: &'w PlanSettings,
        constrained: bool,
        start: &[f64],
        tool: ToolAt,
    ) -> Result<Self> {
        world.check_configuration(start, "start")?;
        settings.check()?;
        let stepper = Stepper::starting_at(world, settings, constrained, 0.0, start.to_vec());
        let stepper = match tool {
            ToolAt::HeldBy { group, .. } => {
                if group >= world.groups().len() {
                    return Err(Error::invalid("tool", format!("no arm with index {group}")));
                }
                stepper.after_grasp()
            }
            ToolAt::Free(_) | ToolAt::Absent => stepper,
        };
        Ok(ArmCall {
            world,
            stepper,
            tool,
        })
    }

    /// The solutions of `group`'s IK at TCP pose `tcp` (world) that are valid with the rest
    /// of the robot at the start, nearest to `reference` (the arm's joint values) first.
    ///
    /// # Errors
    /// [`Error::Invalid`] for a `reference` of the wrong length; the checker's errors.
    pub fn ik(&self, group: &'w Group, tcp: &Iso3, reference: &[f64]) -> Result<Vec<Vec<f64>>> {
        check_arm_values(group, reference, "reference", false)?;
        let base = self
            .world
            .arm_base_pose(group, self.stepper.configuration());
        let (checker, _) = self.stepper.motion_checker(group, self.tool)?;
        Ok(group
            .ik()
            .solve_all(&(base.inverse() * tcp), reference)?
            .into_iter()
            .filter(|q| group.chain().within_limits(q) && checker.check(q))
            .collect())
    }

    /// The motion of `group` from the start to arm joint values `goal`, the other joints
    /// still: a plan of one certified segment (a transit, or a transfer when `group` holds
    /// the tool).
    ///
    /// # Errors
    /// [`Error::Invalid`] for a `goal` of the wrong length, not finite or outside the joint
    /// limits; [`Error::NoPlan`] when the start or the goal is invalid (saying why), or no
    /// motion is found or certified.
    pub fn plan_qpos(self, group: &'w Group, goal: &[f64]) -> Result<Plan> {
        check_arm_values(group, goal, "goal", true)?;
        self.plan_to(group, vec![goal.to_vec()], "goal")
    }

    /// The free motion that [`ArmCall::plan_qpos`] plans for `group` to `goal`, before it is
    /// planned: its start, goal, checker and planner settings, as `plan_qpos` builds them.
    /// [`FreeMotion::plan`] plans it alone (no certification, no timing), which is the query
    /// a benchmark of the planner times.
    ///
    /// # Errors
    /// [`Error::Invalid`] for a `goal` of the wrong length, not finite or outside the joint
    /// limits; the checker's errors.
    pub fn motion(&self, group: &'w Group, goal: &[f64]) -> Result<FreeMotion<'w>> {
        check_arm_values(group, goal, "goal", true)?;
        let (checker, _) = self.stepper.motion_checker(group, self.tool)?;
        Ok(self
            .stepper
            .free_motion(group, vec![goal.to_vec()], checker, "to the goal"))
    }

    /// The motion of `group` from the start to TCP pose `tcp` (world): to whichever of its
    /// valid IK solutions ([`ArmCall::ik`], from the start's values) the planner reaches.
    ///
    /// # Errors
    /// [`Error::NoPlan`] when no IK solution is valid there, and as [`ArmCall::plan_qpos`].
    pub fn plan_pose(self, group: &'w Group, tcp: &Iso3) -> Result<Plan> {
        let start = arm_values(self.stepper.configuration(), group.chain());
        let goals = self.ik(group, tcp, &start)?;
        if goals.is_empty() {
            return Err(Error::no_plan(
                NoPlanCause::NoIkAtGoal,
                format!("{}: no valid IK solution at the TCP pose", group.name()),
            ));
        }
        self.plan_to(group, goals, "pose")
    }

    /// The motion of `group` to one of `goals` (`what` names it), checked at both ends.
    fn plan_to(mut self, group: &'w Group, goals: Vec<Vec<f64>>, what: &str) -> Result<Plan> {
        let started = Instant::now();
        let (checker, _) = self.stepper.motion_checker(group, self.tool)?;
        let start = arm_values(self.stepper.configuration(), group.chain());
        if let Some(why) = checker.explain(&start) {
            return Err(Error::no_plan(
                NoPlanCause::InvalidStart,
                format!("{}: the start is invalid: {why}", group.name()),
            ));
        }
        if let [goal] = goals.as_slice() {
            if let Some(why) = checker.explain(goal) {
                return Err(Error::no_plan(
                    NoPlanCause::NoIkAtGoal,
                    format!("{}: the goal is invalid: {why}", group.name()),
                ));
            }
        }
        self.stepper
            .move_to(group, self.tool, goals, &format!("to the {what}"))?;
        Ok(self.stepper.finish(started))
    }
}

/// Checks that `values` has one value per joint of `group`, each finite and (with
/// `within_limits`) within its limits; `what` names them in the error.
fn check_arm_values(group: &Group, values: &[f64], what: &str, within_limits: bool) -> Result<()> {
    let chain = group.chain();
    if values.len() != chain.dof() {
        return Err(Error::invalid(
            what,
            format!(
                "the {what} has {} values, {} has {} joints",
                values.len(),
                group.name(),
                chain.dof()
            ),
        ));
    }
    for (i, &v) in values.iter().enumerate() {
        let (lower, upper) = (chain.lower()[i], chain.upper()[i]);
        if !v.is_finite() || (within_limits && !(lower..=upper).contains(&v)) {
            return Err(Error::invalid(
                what,
                format!(
                    "the {what}'s joint `{}` is {v}, outside its limits [{lower}, {upper}]",
                    chain.joints()[i].name
                ),
            ));
        }
    }
    Ok(())
}

/// The world pose of `group`'s TCP (its chain's tip) at arm joint values `q_arm`, the rest
/// of the robot at home.
///
/// # Errors
/// [`Error::Invalid`] for a `q_arm` of the wrong length or not finite.
pub fn tcp_pose(world: &World, group: &Group, q_arm: &[f64]) -> Result<Iso3> {
    check_arm_values(group, q_arm, "configuration", false)?;
    let mut q = world.home_configuration();
    set_arm(&mut q, group.chain(), q_arm);
    Ok(world.link_poses(&q)[group.chain().tip_link()])
}

/// Why the full robot configuration `q` is invalid with the tool at `tool` (the tether
/// constraints on or off: `constrained`), in the planner's checker's words; `None` when it
/// is valid. Each arm's checker looks at its moving links, the tool and the cable (and θ for
/// the arm that holds the tool).
///
/// # Errors
/// [`Error::Invalid`] when `q` is not a configuration within the joint limits.
pub fn invalidity(
    world: &World,
    settings: &PlanSettings,
    constrained: bool,
    q: &[f64],
    tool: ToolAt,
) -> Result<Option<String>> {
    let call = ArmCall::new(world, settings, constrained, q, tool)?;
    for group in world.groups() {
        let (checker, _) = call.stepper.motion_checker(group, tool)?;
        if let Some(why) = checker.explain(&arm_values(q, group.chain())) {
            return Ok(Some(why));
        }
    }
    Ok(None)
}
