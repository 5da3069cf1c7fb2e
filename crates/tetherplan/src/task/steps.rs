//! Task sequencing: the motion steps every task is made of — reach (transit and straight
//! approach), carry (transfer), release (straight retreat) and return home — planned one after
//! the other from the robot's current configuration ([`FreeMotion`]s), each certified as it is
//! planned (the task's certification policy), and turned into a [`Plan`] with times, θ and
//! torques.
//!
//! Each step picks its IK branch through OMPL's goal set: the reach's goals are the pre-grasp
//! branches whose straight approach is valid, a carry that ends in a release takes the goal
//! branches whose straight retreat is valid.
//!
//! A gripper with moving fingers ([`crate::grasp::Fingers`]) is open in every motion before
//! its grasp and after its release, and closed to the grasp's width
//! ([`crate::grasp::Gripper::grasp_width`]) while it holds the tool: its finger joints take
//! those values in the waypoints, the planner's checker and the certifier check them there
//! (the holding gripper may touch the tool, nothing else). The fingers close and open in
//! segments of their own ([`SegmentKind::Close`], [`SegmentKind::Open`]): the arm stands
//! still while they move, timed as every segment is (under the finger joints' velocity
//! limits) and certified densely (the closing or opening gripper may touch the tool too);
//! the plan's events ([`GripEvent`]) mark each of them.

use super::policy::{certify_blended, joined};
use super::profile::profiles;
use super::{turns, PlanSettings};
use crate::error::{Error, NoPlanCause, Result};
use crate::grasp::Grasp;
use crate::math::{Iso3, Vec3};
use crate::motion::blend::{blend_lengths, Curve};
use crate::motion::checker::{ArmChecker, CableRule, Carry, MotionSpec};
use crate::motion::description::Motion;
use crate::motion::free::{closest, planner_settings, FreeMotion};
use crate::motion::interpolate::densify;
use crate::motion::linear::straight_line;
use crate::motion::timing::time_curve;
use crate::plan::{Certificate, GripEvent, GripKind, Plan, Segment, SegmentKind, ToolState};
use crate::world::{arm_values, set_arm, Group, World};
use nalgebra::Translation3;
use std::cell::OnceCell;
use std::time::Instant;

/// Where the tool is when a step starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ToolAt {
    /// Resting (hanging from the balancer, or left at the goal) at this world pose.
    Free(Iso3),
    /// Held by the arm `group` (index in [`World::groups`]) with `grasp`.
    HeldBy {
        /// The holding arm.
        group: usize,
        /// Its grasp: TCP pose in the tool frame.
        grasp: Iso3,
    },
    /// There is no tool (arm-level motions without it): neither it nor its cable is an
    /// obstacle, and no step can reach for it.
    Absent,
}

/// How many of a target's usable IK branches a search for them returns.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Branches {
    /// Every usable branch (the goals of a motion).
    All,
    /// The first usable one only: enough to tell whether there is one, and the branches
    /// after it are not tested.
    First,
}

/// The transfer that follows a reach, by which [`Stepper::reach`] chooses among the reach's
/// IK branches.
#[derive(Debug, Clone, Copy)]
pub struct ThenCarry<'a> {
    /// The tool pose the transfer carries the tool to.
    pub to: &'a Iso3,
    /// Whether the arm releases the tool there ([`Stepper::carry`]).
    pub then_release: bool,
    /// An arm that goes home before the transfer (the giver, after a handover).
    pub home_first: Option<&'a Group>,
}

/// A segment before certification.
#[derive(Debug, Clone)]
struct Draft {
    name: String,
    kind: SegmentKind,
    arm: String,
    tool: ToolState,
    gripper_closed: bool,
    waypoints: Vec<Vec<f64>>,
    /// The blend length at each waypoint (zero where the curve was not proven).
    blends: Vec<f64>,
    certificate: Certificate,
}

/// Plans steps one after the other from the robot's current configuration.
#[derive(Clone)]
pub struct Stepper<'w> {
    world: &'w World,
    settings: &'w PlanSettings,
    constrained: bool,
    approach_distance: f64,
    q: Vec<f64>,
    grasped: bool,
    drafts: Vec<Draft>,
    /// The gripper events so far; their times are set by [`Stepper::finish`].
    events: Vec<GripEvent>,
}

impl<'w> Stepper<'w> {
    /// A stepper with every arm at home and the tool not yet grasped.
    pub fn new(
        world: &'w World,
        settings: &'w PlanSettings,
        constrained: bool,
        approach_distance: f64,
    ) -> Self {
        Self::starting_at(
            world,
            settings,
            constrained,
            approach_distance,
            world.home_configuration(),
        )
    }

    /// A stepper with the robot at full configuration `q` and the tool not yet grasped.
    /// `q` is taken as given: [`crate::regrasp::Planner::plan`] checks it.
    pub fn starting_at(
        world: &'w World,
        settings: &'w PlanSettings,
        constrained: bool,
        approach_distance: f64,
        q: Vec<f64>,
    ) -> Self {
        Stepper {
            world,
            settings,
            constrained,
            approach_distance,
            q,
            grasped: false,
            drafts: Vec::new(),
            events: Vec::new(),
        }
    }

    /// The robot's configuration after the steps so far.
    pub fn configuration(&self) -> &[f64] {
        &self.q
    }

    fn cable(&self) -> CableRule {
        match (self.constrained, self.grasped) {
            (false, _) => CableRule::Ignore,
            (true, false) => CableRule::Whole,
            (true, true) => CableRule::AfterGrasp,
        }
    }

    fn checker(&self, group: &'w Group, carry: Carry) -> Result<ArmChecker<'w>> {
        self.checker_at(&self.q, group, carry)
    }

    /// As [`Stepper::checker`], with the robot's other joints at `q` instead.
    fn checker_at(&self, q: &[f64], group: &'w Group, carry: Carry) -> Result<ArmChecker<'w>> {
        let spec = MotionSpec {
            carry,
            cable: self.cable(),
            check_theta: self.constrained,
        };
        ArmChecker::new(self.world, group, q, spec)
    }

    /// The finger values of `group`'s gripper and the opening (m) they give: closed on the
    /// tool to the width of `grasp` ([`crate::grasp::Gripper::grasp_width`], within the
    /// gripper's opening; fully closed where the closing line misses the tool), or open
    /// without a grasp. `None` for fingers fixed to the hand.
    ///
    /// # Errors
    /// As [`Group::gripper`].
    fn finger_setting(
        &self,
        group: &Group,
        grasp: Option<&Grasp>,
    ) -> Result<Option<(Vec<f64>, f64)>> {
        let Some(fingers) = group.fingers() else {
            return Ok(None);
        };
        Ok(Some(match grasp {
            None => (fingers.open.clone(), fingers.open_width()),
            Some(grasp) => {
                let width = group
                    .gripper(self.world.robot())?
                    .grasp_width(&grasp.pose, &self.world.tool().shapes)
                    .unwrap_or_else(|| fingers.closed_width())
                    .max(fingers.closed_width())
                    .min(fingers.open_width());
                (fingers.values_for_width(width), width)
            }
        }))
    }

    /// `q` with `group`'s fingers closed on the tool with `grasp`, or open without one
    /// ([`Stepper::finger_setting`]).
    fn with_fingers(&self, q: &[f64], group: &Group, grasp: Option<&Grasp>) -> Result<Vec<f64>> {
        let mut q = q.to_vec();
        if let (Some(fingers), Some((values, _))) =
            (group.fingers(), self.finger_setting(group, grasp)?)
        {
            fingers.set(&mut q, &values);
        }
        Ok(q)
    }

    /// `group`'s gripper closes on the tool with `grasp` (or opens, without a grasp), the
    /// tool at `tool` meanwhile: a segment (certified as [`Stepper::push`] does) in which the
    /// arm stands still while its finger joints go to the values of
    /// [`Stepper::finger_setting`], and a [`GripEvent`] that marks it. Nothing for fingers
    /// fixed to the hand, or fingers already there.
    fn grip(&mut self, group: &Group, grasp: Option<&Grasp>, tool: ToolState) -> Result<()> {
        let (Some(fingers), Some((values, width))) =
            (group.fingers(), self.finger_setting(group, grasp)?)
        else {
            return Ok(());
        };
        let mut after = self.q.clone();
        fingers.set(&mut after, &values);
        if after == self.q {
            return Ok(());
        }
        let (kind, grip_kind, what) = match grasp {
            Some(_) => (SegmentKind::Close, GripKind::Close, "closes on the tool"),
            None => (
                SegmentKind::Open,
                GripKind::Open,
                "opens, releasing the tool",
            ),
        };
        self.events.push(GripEvent {
            segment: self.drafts.len(),
            time: 0.0,
            duration_s: 0.0,
            arm: group.name().to_string(),
            kind: grip_kind,
            width_m: width,
            joints: fingers.names.clone(),
            values,
        });
        let waypoints = vec![self.q.clone(), after];
        self.push_waypoints(
            group,
            format!("{} {what}", group.name()),
            kind,
            tool,
            grasp.is_some(),
            waypoints,
        )
    }

    /// `paths` (each starting at a goal of a motion of `group` with the tool `carry`) moved
    /// by whole joint turns into the start's reach, without the goals walled off from it
    /// ([`turns::into_reach`]); `what` names the motion for the error when none is left.
    fn within_reach(
        &self,
        group: &'w Group,
        carry: Carry,
        paths: Vec<Vec<Vec<f64>>>,
        what: &str,
    ) -> Result<Vec<Vec<Vec<f64>>>> {
        let collisions = self.walls_checker(group, carry)?;
        let start = arm_values(&self.q, group.chain());
        let walls = walls_of(group, &collisions, &start);
        let count = paths.len();
        let reached = turns::into_reach(&walls, paths);
        if reached.is_empty() {
            return Err(walled_off(group, what, count));
        }
        Ok(reached)
    }

    /// The checker by which [`turns::Walls`] finds the joint walls of a motion of `group`
    /// with the tool `carry`: collisions only.
    fn walls_checker(&self, group: &'w Group, carry: Carry) -> Result<ArmChecker<'w>> {
        let spec = MotionSpec {
            carry,
            cable: CableRule::Ignore,
            check_theta: false,
        };
        ArmChecker::new(self.world, group, &self.q, spec)
    }

    fn group(&self, index: usize) -> Result<&'w Group> {
        self.world
            .groups()
            .get(index)
            .ok_or_else(|| Error::invalid("arm", format!("no arm with index {index}")))
    }

    /// The tool's world pose (none without a tool) and the checker's view of it, for an arm
    /// that does not hold it.
    fn still_tool(&self, tool: ToolAt) -> Result<(Option<Iso3>, Carry, ToolState)> {
        Ok(match tool {
            ToolAt::Free(pose) => (
                Some(pose),
                Carry::Resting(pose),
                ToolState::Resting { pose },
            ),
            ToolAt::Absent => (None, Carry::Absent, ToolState::Absent),
            ToolAt::HeldBy { group, grasp } => {
                let holder = self.group(group)?;
                let pose =
                    self.world.link_poses(&self.q)[holder.chain().tip_link()] * grasp.inverse();
                (
                    Some(pose),
                    Carry::HeldByOther {
                        pose,
                        holder: group,
                    },
                    ToolState::Held {
                        arm: holder.name().to_string(),
                        grasp,
                    },
                )
            }
        })
    }

    /// `target` (world) in the frame of `group`'s chain base.
    fn in_arm_base(&self, group: &Group, target: &Iso3) -> Iso3 {
        self.world.arm_base_pose(group, &self.q).inverse() * target
    }

    /// A straight move of the gripper along its axis by `along` (m) from arm configuration
    /// `q` at TCP pose `from` (arm base frame), valid in every dense state.
    fn straight(
        &self,
        group: &Group,
        from: &Iso3,
        q: &[f64],
        along: f64,
        checker: &ArmChecker,
    ) -> std::result::Result<Vec<Vec<f64>>, String> {
        let path = straight_line(
            from,
            q,
            &Vec3::new(0.0, 0.0, along),
            self.settings.linear_step,
            |pose, reference| group.ik().solve_nearest(pose, reference).ok().flatten(),
        )
        .ok_or_else(|| "the IK branch breaks along the straight line".to_string())?;
        let dense = densify(&path, self.settings.certify.max_joint_step);
        match checker.first_rejected(&dense) {
            // The batched check answers as the exact one, which says why.
            Some(i) => Err(checker
                .explain(&dense[i])
                .unwrap_or_else(|| format!("state {i} of the straight line is rejected"))),
            None => Ok(path),
        }
    }

    /// The free motion of `group` from where it is to one of `goals`, checked by `checker`,
    /// with the settings' planner (no coarser than the certifier's joint step); `what` names
    /// it in failure reports.
    pub(super) fn free_motion(
        &self,
        group: &'w Group,
        goals: Vec<Vec<f64>>,
        checker: ArmChecker<'w>,
        what: &str,
    ) -> FreeMotion<'w> {
        FreeMotion {
            group,
            start: arm_values(&self.q, group.chain()),
            goals,
            checker,
            planner: planner_settings(
                &self.settings.planner,
                group.chain().lower(),
                group.chain().upper(),
                self.settings.certify.max_joint_step,
            ),
            joint_step: self.settings.certify.max_joint_step,
            straight_first: self.settings.straight_first,
            what: format!("{} {what}", group.name()),
        }
    }

    /// The transit of `group` to a pre-grasp configuration of `grasp` on the tool at `tool`,
    /// and for each of its goals the straight approach to the grasp; with `then`, only the
    /// goals whose grasp configuration can start that transfer
    /// ([`Stepper::carry_from`]).
    pub fn reach_motion(
        &self,
        group: &'w Group,
        tool: ToolAt,
        grasp: &Grasp,
        then: Option<ThenCarry>,
    ) -> Result<(FreeMotion<'w>, Vec<Vec<Vec<f64>>>)> {
        let (pose, carry, _) = self.still_tool(tool)?;
        let pose = pose.ok_or_else(|| Error::invalid("tool", "there is no tool to reach for"))?;
        let checker = self.checker(group, carry)?;
        if let Some(contact) = checker.static_contact() {
            return Err(Error::no_plan(
                NoPlanCause::InvalidStart,
                format!("before {} moves, {contact}", group.name()),
            ));
        }
        if let Some(why) = checker.explain(&arm_values(&self.q, group.chain())) {
            return Err(Error::no_plan(
                NoPlanCause::InvalidStart,
                format!("{} cannot start its reach: {why}", group.name()),
            ));
        }
        let approaches = self.approaches(group, &pose, grasp, &checker, Branches::All)?;
        let mut approaches =
            self.within_reach(group, carry, approaches, "transit to the pre-grasp")?;
        if let Some(then) = then {
            let mut kept = Vec::new();
            let mut first_failure = None;
            for path in approaches {
                let Some(holding) = path.last() else { continue };
                match self.carry_from(group, grasp, holding, then) {
                    Ok(()) => kept.push(path),
                    Err(Error::NoPlan { cause, why }) => {
                        first_failure.get_or_insert((cause, why));
                    }
                    Err(other) => return Err(other),
                }
            }
            if kept.is_empty() {
                let (cause, why) = first_failure.unwrap_or((NoPlanCause::JointWall, String::new()));
                return Err(Error::no_plan(
                    cause,
                    format!(
                        "{} can carry the tool on from none of its grasp branches: {why}",
                        group.name()
                    ),
                ));
            }
            approaches = kept;
        }
        let goals = approaches.iter().map(|p| p[0].clone()).collect();
        Ok((
            self.free_motion(group, goals, checker, "transit to the pre-grasp"),
            approaches,
        ))
    }

    /// The straight approaches of `group` to `grasp` on the tool at world pose `pose`, one per
    /// pre-grasp IK branch whose approach is valid under `checker` (pre-grasp first), all of
    /// them or the first (`wanted`).
    pub fn approaches(
        &self,
        group: &Group,
        pose: &Iso3,
        grasp: &Grasp,
        checker: &ArmChecker,
        wanted: Branches,
    ) -> Result<Vec<Vec<Vec<f64>>>> {
        usable(
            self.approach_per_branch(group, pose, grasp, checker)?,
            wanted,
        )
        .map_err(|why| {
            Error::no_plan(
                NoPlanCause::NoIkAtStart,
                format!(
                    "no pre-grasp IK branch of {} has a valid straight approach ({why})",
                    group.name()
                ),
            )
        })
    }

    /// As [`Stepper::approaches`], one pre-grasp IK branch at a time: each branch's straight
    /// approach (pre-grasp first), or why it is invalid, tested only when the iterator
    /// reaches it. Fails when the pre-grasp has no IK branch at all.
    pub(crate) fn approach_per_branch<'a>(
        &'a self,
        group: &'a Group,
        pose: &Iso3,
        grasp: &Grasp,
        checker: &'a ArmChecker,
    ) -> Result<impl Iterator<Item = std::result::Result<Vec<Vec<f64>>, String>> + 'a> {
        let d = self.approach_distance;
        let pregrasp =
            self.in_arm_base(group, &(pose * grasp.pose)) * Translation3::new(0.0, 0.0, -d);
        let branches = group
            .ik()
            .solve_all(&pregrasp, &arm_values(&self.q, group.chain()))?;
        if branches.is_empty() {
            return Err(Error::no_plan(
                NoPlanCause::NoIkAtStart,
                format!(
                    "no IK for {} at the pre-grasp of `{}`",
                    group.name(),
                    grasp.name
                ),
            ));
        }
        Ok(branches
            .into_iter()
            .map(move |q| self.straight(group, &pregrasp, &q, d, checker)))
    }

    /// Whether `group`, holding the tool with `grasp` at arm configuration `holding` (the
    /// other arms where they are now, but `then.home_first` at home), has a valid start and
    /// a goal for the transfer `then` that no joint wall separates from it
    /// ([`crate::task::turns`]): the part of [`Stepper::carry`] before its motion is
    /// planned, which fails as it would.
    pub fn carry_from(
        &self,
        group: &'w Group,
        grasp: &Grasp,
        holding: &[f64],
        then: ThenCarry,
    ) -> Result<()> {
        self.holding_at(group, grasp, holding, then.home_first)?
            .carry_possible(group, grasp, then.to, then.then_release)
    }

    /// This stepper as it would be once `group` holds the tool with `grasp` at arm
    /// configuration `holding`, the other arms where they are now but `home_first` at home:
    /// where [`Stepper::carry_from`] asks its question.
    pub fn holding_at(
        &self,
        group: &'w Group,
        grasp: &Grasp,
        holding: &[f64],
        home_first: Option<&'w Group>,
    ) -> Result<Stepper<'w>> {
        let mut q = self.with_fingers(&self.q, group, Some(grasp))?;
        set_arm(&mut q, group.chain(), holding);
        if let Some(home_first) = home_first {
            set_arm(&mut q, home_first.chain(), home_first.home());
            q = self.with_fingers(&q, home_first, None)?;
        }
        Ok(Stepper {
            world: self.world,
            settings: self.settings,
            constrained: self.constrained,
            approach_distance: self.approach_distance,
            q,
            grasped: true,
            drafts: Vec::new(),
            events: Vec::new(),
        })
    }

    /// Transit and straight approach of `group` to `grasp` on the tool at `tool`; the
    /// gripper closes at the end ([`Stepper::grip`]). With `then`, the approach ends in a
    /// branch from which that transfer can start ([`Stepper::reach_motion`]).
    pub fn reach(
        &mut self,
        group: &'w Group,
        tool: ToolAt,
        grasp: &Grasp,
        then: Option<ThenCarry>,
    ) -> Result<()> {
        let (_, _, tool_state) = self.still_tool(tool)?;
        let (motion, approaches) = self.reach_motion(group, tool, grasp, then)?;
        let transit = motion.plan()?;
        let approach = approaches[closest(&motion.goals, transit.last())].clone();
        self.push(
            group,
            format!("{} transit to the pre-grasp", group.name()),
            SegmentKind::Transit,
            tool_state.clone(),
            false,
            &densify(&transit, self.settings.output_step),
        )?;
        self.push(
            group,
            format!("{} approach and grasp", group.name()),
            SegmentKind::Approach,
            tool_state.clone(),
            false,
            &approach,
        )?;
        self.grip(group, Some(grasp), tool_state)?;
        self.grasped = true;
        Ok(())
    }

    /// The IK branches of `group` holding the tool with `grasp` at tool pose `to` that are
    /// valid there (with the other arms where they are now); with `then_release`, only those
    /// whose straight retreat (tool left at `to`) is valid, each with that retreat (else each
    /// as a one-state path).
    pub fn target_branches(
        &self,
        group: &'w Group,
        grasp: &Grasp,
        to: &Iso3,
        then_release: bool,
    ) -> Result<Vec<Vec<Vec<f64>>>> {
        let (hold, leave) = self.target_checkers(group, grasp, to, then_release)?;
        self.target_branches_with(group, grasp, to, &hold, leave.as_ref(), Branches::All)
    }

    /// The checkers of [`Stepper::target_branches`]: holding the tool with `grasp`, and with
    /// `then_release` the retreat that leaves it at `to`.
    fn target_checkers(
        &self,
        group: &'w Group,
        grasp: &Grasp,
        to: &Iso3,
        then_release: bool,
    ) -> Result<(ArmChecker<'w>, Option<ArmChecker<'w>>)> {
        let hold = self.holding_checker(group, grasp)?;
        let leave = if then_release {
            Some(self.resting_checker(group, to)?)
        } else {
            None
        };
        Ok((hold, leave))
    }

    /// [`Stepper::target_branches`] with the checkers given: `hold` from
    /// [`Stepper::holding_checker`], `leave` (the retreat) from [`Stepper::resting_checker`];
    /// all usable branches or the first (`wanted`).
    pub fn target_branches_with(
        &self,
        group: &Group,
        grasp: &Grasp,
        to: &Iso3,
        hold: &ArmChecker,
        leave: Option<&ArmChecker>,
        wanted: Branches,
    ) -> Result<Vec<Vec<Vec<f64>>>> {
        usable(
            self.target_per_branch(group, grasp, to, hold, leave)?,
            wanted,
        )
        .map_err(|why| no_usable_target(group, &why))
    }

    /// Whether [`Stepper::target_branches_with`] would find a usable branch, without saying
    /// why the others fail: the IK branches are checked by `hold` in one batch
    /// ([`ArmChecker::check_many`]: the same answers, but most rejections proven by the
    /// sphere screen rather than the exact check), then, in order, the retreat of each that
    /// passes (with `leave`) until one is usable. `false` when the target has no IK branch
    /// or the IK fails.
    pub fn target_usable(
        &self,
        group: &Group,
        grasp: &Grasp,
        to: &Iso3,
        hold: &ArmChecker,
        leave: Option<&ArmChecker>,
    ) -> bool {
        let Ok((target, branches)) = self.target_ik(group, grasp, to) else {
            return false;
        };
        let values: Vec<f64> = branches.iter().flatten().copied().collect();
        let mut valid = vec![false; branches.len()];
        hold.check_many(&values, &mut valid);
        branches.iter().zip(valid).any(|(q, valid)| {
            valid
                && leave.is_none_or(|leave| {
                    self.straight(group, &target, q, -self.approach_distance, leave)
                        .is_ok()
                })
        })
    }

    /// The target pose of `group`'s TCP (in its arm base frame) holding the tool with
    /// `grasp` at `to`, and its IK branches.
    fn target_ik(&self, group: &Group, grasp: &Grasp, to: &Iso3) -> Result<(Iso3, Vec<Vec<f64>>)> {
        let target = self.in_arm_base(group, &(to * grasp.pose));
        let branches = group
            .ik()
            .solve_all(&target, &arm_values(&self.q, group.chain()))?;
        Ok((target, branches))
    }

    /// As [`Stepper::target_branches_with`], one IK branch at a time: each branch's path
    /// (its retreat, or the branch alone), or why it is not usable, tested only when the
    /// iterator reaches it. Fails when the target has no IK branch at all.
    fn target_per_branch<'a>(
        &'a self,
        group: &'a Group,
        grasp: &Grasp,
        to: &Iso3,
        hold: &'a ArmChecker,
        leave: Option<&'a ArmChecker>,
    ) -> Result<impl Iterator<Item = std::result::Result<Vec<Vec<f64>>, String>> + 'a> {
        let (target, branches) = self.target_ik(group, grasp, to)?;
        if branches.is_empty() {
            return Err(Error::no_plan(
                NoPlanCause::NoIkAtGoal,
                format!(
                    "no IK for {} holding `{}` at the target pose",
                    group.name(),
                    grasp.name
                ),
            ));
        }
        Ok(branches
            .into_iter()
            .map(move |q| match (hold.explain(&q), leave) {
                (Some(why), _) => Err(format!("holding the tool there: {why}")),
                (None, Some(leave)) => {
                    self.straight(group, &target, &q, -self.approach_distance, leave)
                }
                (None, None) => Ok(vec![q]),
            }))
    }

    /// The checker of `group` moving while it holds the tool with `grasp`, its fingers
    /// closed on it.
    pub fn holding_checker(&self, group: &'w Group, grasp: &Grasp) -> Result<ArmChecker<'w>> {
        let q = self.with_fingers(&self.q, group, Some(grasp))?;
        self.checker_at(&q, group, Carry::Held(grasp.pose))
    }

    /// The checker of `group` moving with an open gripper while the tool rests at `pose`.
    pub fn resting_checker(&self, group: &'w Group, pose: &Iso3) -> Result<ArmChecker<'w>> {
        let q = self.with_fingers(&self.q, group, None)?;
        self.checker_at(&q, group, Carry::Resting(*pose))
    }

    /// The same stepper as if the tool had been grasped already (the cable rule after the
    /// grasp applies): to evaluate later steps of a plan.
    pub fn after_grasp(mut self) -> Self {
        self.grasped = true;
        self
    }

    /// The transfer of `group`, holding the tool with `grasp`, to tool pose `to`, with the
    /// goal branches of [`Stepper::target_branches`].
    pub fn carry_motion(
        &self,
        group: &'w Group,
        grasp: &Grasp,
        to: &Iso3,
        then_release: bool,
    ) -> Result<(FreeMotion<'w>, Vec<Vec<Vec<f64>>>)> {
        let checker = self.transfer_checker(group, grasp)?;
        let retreats = self.target_branches(group, grasp, to, then_release)?;
        let retreats = self.within_reach(group, Carry::Held(grasp.pose), retreats, "transfer")?;
        let goals = retreats.iter().map(|p| p[0].clone()).collect();
        Ok((
            self.free_motion(group, goals, checker, "transfer"),
            retreats,
        ))
    }

    /// The checker of the transfer of `group` holding the tool with `grasp`; fails when the
    /// transfer's start, where the arm is now, is invalid under it.
    fn transfer_checker(&self, group: &'w Group, grasp: &Grasp) -> Result<ArmChecker<'w>> {
        let checker = self.checker(group, Carry::Held(grasp.pose))?;
        if let Some(why) = checker.explain(&arm_values(&self.q, group.chain())) {
            return Err(Error::no_plan(
                NoPlanCause::InvalidStart,
                format!("{} cannot start its transfer: {why}", group.name()),
            ));
        }
        Ok(checker)
    }

    /// Whether [`Stepper::carry_motion`] would succeed, failing as it would: the goal
    /// branches are tested one at a time, and the first that is usable and that no joint
    /// wall separates from the start ends the test.
    fn carry_possible(
        &self,
        group: &'w Group,
        grasp: &Grasp,
        to: &Iso3,
        then_release: bool,
    ) -> Result<()> {
        self.transfer_checker(group, grasp)?;
        let (hold, leave) = self.target_checkers(group, grasp, to, then_release)?;
        let start = arm_values(&self.q, group.chain());
        // The walls, found lazily, are built at the first usable branch.
        let collisions = OnceCell::new();
        let walls = OnceCell::new();
        let mut usable_paths = 0;
        let mut reasons = Reasons::default();
        for path in self.target_per_branch(group, grasp, to, &hold, leave.as_ref())? {
            match path {
                Ok(path) => {
                    usable_paths += 1;
                    let walls = match walls.get() {
                        Some(walls) => walls,
                        None => {
                            let checker = self.walls_checker(group, Carry::Held(grasp.pose))?;
                            let checker = collisions.get_or_init(|| checker);
                            walls.get_or_init(|| walls_of(group, checker, &start))
                        }
                    };
                    if !turns::into_reach(walls, vec![path]).is_empty() {
                        return Ok(());
                    }
                }
                Err(why) => reasons.add(why),
            }
        }
        Err(if usable_paths == 0 {
            no_usable_target(group, &reasons.joined())
        } else {
            walled_off(group, "transfer", usable_paths)
        })
    }

    /// Transfer of the tool held by `group` with `grasp` to tool pose `to`; with
    /// `then_release`, the gripper then opens and retreats straight, leaving the tool there.
    pub fn carry(
        &mut self,
        group: &'w Group,
        grasp: &Grasp,
        to: &Iso3,
        then_release: bool,
    ) -> Result<()> {
        let (motion, retreats) = self.carry_motion(group, grasp, to, then_release)?;
        let transfer = motion.plan()?;
        let held = ToolState::Held {
            arm: group.name().to_string(),
            grasp: grasp.pose,
        };
        self.push(
            group,
            format!("{} transfer", group.name()),
            SegmentKind::Transfer,
            held,
            true,
            &densify(&transfer, self.settings.output_step),
        )?;
        if then_release {
            let retreat = retreats[closest(&motion.goals, transfer.last())].clone();
            let left = ToolState::Resting { pose: *to };
            self.grip(group, None, left.clone())?;
            self.push(
                group,
                format!("{} release and retreat", group.name()),
                SegmentKind::Retreat,
                left,
                false,
                &retreat,
            )?;
        }
        Ok(())
    }

    /// `group` opens its gripper and retreats straight along its axis, leaving the tool
    /// at `tool` (held by the other arm in a handover).
    pub fn release(&mut self, group: &'w Group, tool: ToolAt) -> Result<()> {
        let (_, carry, tool_state) = self.still_tool(tool)?;
        self.grip(group, None, tool_state.clone())?;
        let checker = self.checker(group, carry)?;
        let q = arm_values(&self.q, group.chain());
        let tcp = self.world.link_poses(&self.q)[group.chain().tip_link()];
        let from = self.in_arm_base(group, &tcp);
        let retreat = self
            .straight(group, &from, &q, -self.approach_distance, &checker)
            .map_err(|why| {
                Error::no_plan(
                    NoPlanCause::NoIkAtGoal,
                    format!(
                        "{} cannot retreat after releasing the tool: {why}",
                        group.name()
                    ),
                )
            })?;
        self.push(
            group,
            format!("{} release and retreat", group.name()),
            SegmentKind::Retreat,
            tool_state,
            false,
            &retreat,
        )?;
        Ok(())
    }

    /// Transit of `group`, gripper open, back to its home configuration.
    pub fn go_home(&mut self, group: &'w Group, tool: ToolAt) -> Result<()> {
        self.go_to(group, tool, group.home(), "return home")
    }

    /// Transit of `group`, gripper open, to arm configuration `arm_q` (a segment named
    /// `what`, for example `return home`).
    pub fn go_to(
        &mut self,
        group: &'w Group,
        tool: ToolAt,
        arm_q: &[f64],
        what: &str,
    ) -> Result<()> {
        self.move_to(group, tool, vec![arm_q.to_vec()], what)
    }

    /// A free motion of `group` to one of the arm configurations `goals` (the path ends
    /// exactly on one; a segment named `what`): a transit, gripper open, while the tool rests
    /// or another arm holds it; a transfer, gripper closed, when `tool` is held by `group`
    /// itself (the tool has then been grasped: the cable's rule after the grasp applies).
    pub fn move_to(
        &mut self,
        group: &'w Group,
        tool: ToolAt,
        goals: Vec<Vec<f64>>,
        what: &str,
    ) -> Result<()> {
        let held_here = self.holds(group, tool)?;
        if held_here {
            self.grasped = true;
        }
        let (checker, tool_state) = self.motion_checker(group, tool)?;
        let kind = if held_here {
            SegmentKind::Transfer
        } else {
            SegmentKind::Transit
        };
        let motion = self.free_motion(group, goals, checker, what);
        let path = motion.plan()?;
        self.push(
            group,
            format!("{} {what}", group.name()),
            kind,
            tool_state,
            held_here,
            &densify(&path, self.settings.output_step),
        )?;
        Ok(())
    }

    /// Whether `tool` is held by `group` itself.
    fn holds(&self, group: &Group, tool: ToolAt) -> Result<bool> {
        Ok(match tool {
            ToolAt::HeldBy { group: holder, .. } => std::ptr::eq(self.group(holder)?, group),
            ToolAt::Free(_) | ToolAt::Absent => false,
        })
    }

    /// The checker of `group` moving with the tool at `tool` — resting, held by another arm,
    /// or held by `group` itself — and the tool's state in the segment of that motion.
    pub fn motion_checker(
        &self,
        group: &'w Group,
        tool: ToolAt,
    ) -> Result<(ArmChecker<'w>, ToolState)> {
        let (carry, tool_state) = match tool {
            ToolAt::HeldBy { grasp, .. } if self.holds(group, tool)? => (
                Carry::Held(grasp),
                ToolState::Held {
                    arm: group.name().to_string(),
                    grasp,
                },
            ),
            _ => {
                let (_, carry, tool_state) = self.still_tool(tool)?;
                (carry, tool_state)
            }
        };
        Ok((self.checker(group, carry)?, tool_state))
    }

    /// Moves every arm of the world whose values in the full configuration `q` differ from
    /// where it is, one after the other ([`Stepper::go_to`], segments named `what`), the tool
    /// at `tool`.
    pub fn go_to_configuration(&mut self, q: &[f64], tool: ToolAt, what: &str) -> Result<()> {
        for group in self.world.groups() {
            let target = arm_values(q, group.chain());
            if arm_values(&self.q, group.chain()) != target {
                self.go_to(group, tool, &target, what)?;
            }
        }
        Ok(())
    }

    /// Certifies the motion of `group` along `arm_path` (the other joints where they are) and
    /// appends it as the next segment; fails as [`certify_blended`] does.
    fn push(
        &mut self,
        group: &Group,
        name: String,
        kind: SegmentKind,
        tool: ToolState,
        gripper_closed: bool,
        arm_path: &[Vec<f64>],
    ) -> Result<()> {
        let waypoints: Vec<Vec<f64>> = arm_path
            .iter()
            .map(|arm_q| {
                let mut q = self.q.clone();
                set_arm(&mut q, group.chain(), arm_q);
                q
            })
            .collect();
        self.push_waypoints(group, name, kind, tool, gripper_closed, waypoints)
    }

    /// Certifies the motion of `group` through the full configurations `waypoints` (in a
    /// close or an open, its gripper may touch the tool: [`Motion::gripping`]) and appends it
    /// as the next segment; fails as [`certify_blended`] does.
    fn push_waypoints(
        &mut self,
        group: &Group,
        name: String,
        kind: SegmentKind,
        tool: ToolState,
        gripper_closed: bool,
        waypoints: Vec<Vec<f64>>,
    ) -> Result<()> {
        let tool_was_grasped =
            SegmentKind::grasped_after(self.drafts.iter().map(|d| d.kind).chain([kind]));
        let blends = blend_lengths(&waypoints, self.settings.max_blend_deviation);
        let motion = Motion {
            waypoints: &waypoints,
            blends: &blends,
            tool: &tool,
            tool_was_grasped,
            gripping: kind.is_grip().then_some(group.name()),
        };
        let (certificate, blends) = certify_blended(
            self.world,
            self.drafts.len(),
            &motion,
            &self.settings.certify,
            self.constrained,
            &name,
        )?;
        if let Some(last) = waypoints.last() {
            self.q.clone_from(last);
        }
        self.drafts.push(Draft {
            name,
            kind,
            arm: group.name().to_string(),
            tool,
            gripper_closed,
            waypoints,
            blends,
            certificate,
        });
        Ok(())
    }

    /// The plan of the steps so far: each segment's certified curve (its path with the blends
    /// the certifier proved) timed time-optimally under the joints' velocity and acceleration
    /// limits ([`time_curve`]), with θ and torques at its samples, the certificate the
    /// independent checker gave it when it was planned, and the gripper events, each with
    /// the start time and the duration of its segment.
    pub fn finish(self, started: Instant) -> Plan {
        let world = self.world;
        let mut t0 = 0.0;
        let segments: Vec<Segment> = self
            .drafts
            .into_iter()
            .map(|draft| {
                let curve = Curve::new(&draft.waypoints, &draft.blends);
                let timed = time_curve(&curve, world.joint_limits(), t0);
                t0 = timed.times.last().copied().unwrap_or(t0);
                let (theta_deg, torques) = profiles(world, &draft.tool, &timed.waypoints);
                Segment {
                    name: draft.name,
                    kind: draft.kind,
                    arm: draft.arm,
                    tool: draft.tool,
                    gripper_closed: draft.gripper_closed,
                    path: draft.waypoints,
                    blends: draft.blends,
                    waypoints: timed.waypoints,
                    times: timed.times,
                    velocities: timed.velocities,
                    arc_length: timed.arc_length,
                    theta_deg,
                    torques,
                    certificate: draft.certificate,
                }
            })
            .collect();
        let events = self
            .events
            .into_iter()
            .map(|event| {
                let segment = segments.get(event.segment);
                GripEvent {
                    time: segment.and_then(|s| s.times.first().copied()).unwrap_or(t0),
                    duration_s: segment.map_or(0.0, Segment::duration),
                    ..event
                }
            })
            .collect();
        let mut plan = Plan {
            format: crate::plan::PLAN_FORMAT,
            joint_names: world
                .robot()
                .dof_joints()
                .iter()
                .map(|&j| world.robot().joints()[j].name.clone())
                .collect(),
            constrained: self.constrained,
            segments,
            planning_time_s: started.elapsed().as_secs_f64(),
            repairs: Vec::new(),
            events,
        };
        let certificates: Vec<Certificate> = (0..plan.segments.len())
            .map(|index| {
                let segment = &plan.segments[index];
                joined(
                    index,
                    index
                        .checked_sub(1)
                        .and_then(|i| plan.segments[i].path.last()),
                    segment.path.first(),
                    segment.certificate.clone(),
                )
            })
            .collect();
        for (segment, certificate) in plan.segments.iter_mut().zip(certificates) {
            segment.certificate = certificate;
        }
        plan
    }
}

/// The error of a target at which no IK branch of `group` is usable, for the reasons `why`.
fn no_usable_target(group: &Group, why: &str) -> Error {
    Error::no_plan(
        NoPlanCause::NoIkAtGoal,
        format!(
            "no IK branch of {} is usable at the target ({why})",
            group.name()
        ),
    )
}

/// The error of the motion `what` of `group` whose `count` goal branches a joint wall all
/// separates from the start.
fn walled_off(group: &Group, what: &str, count: usize) -> Error {
    Error::no_plan(NoPlanCause::JointWall, format!(
        "{} {what}: a joint wall (a turn no state can pass) separates all {count} goal branches from the start",
        group.name()
    ))
}

/// The successful results (all, or the first: `wanted`), or (when there is none) the
/// distinct reasons of the failures.
fn usable<T>(
    results: impl Iterator<Item = std::result::Result<T, String>>,
    wanted: Branches,
) -> std::result::Result<Vec<T>, String> {
    let mut ok = Vec::new();
    let mut reasons = Reasons::default();
    for result in results {
        match result {
            Ok(value) if wanted == Branches::First => return Ok(vec![value]),
            Ok(value) => ok.push(value),
            Err(why) => reasons.add(why),
        }
    }
    if ok.is_empty() {
        Err(reasons.joined())
    } else {
        Ok(ok)
    }
}

/// The distinct reasons of failed branches, in the order first met.
#[derive(Default)]
struct Reasons(Vec<String>);

impl Reasons {
    fn add(&mut self, why: String) {
        if !self.0.contains(&why) {
            self.0.push(why);
        }
    }

    /// The reasons, joined for a failure report.
    fn joined(&self) -> String {
        self.0.join("; ")
    }
}

/// The joint walls of a motion of `group` from `start`, found by `collisions`.
fn walls_of<'c>(
    group: &'c Group,
    collisions: &'c ArmChecker<'c>,
    start: &'c [f64],
) -> turns::Walls<'c> {
    turns::Walls::new(
        collisions,
        start,
        group.chain().lower(),
        group.chain().upper(),
    )
}
