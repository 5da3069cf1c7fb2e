//! The single-arm task: home → transit → approach → grasp → transfer → release → retreat.
//!
//! Grasps are tried in order. For a grasp, the pre-grasp configurations whose straight
//! approach is valid become the transit's goal set, and the goal configurations that are
//! valid with the tool held and whose straight retreat is valid become the transfer's goal
//! set, so OMPL picks the IK branch. The finished plan is certified by
//! [`crate::motion::certify`]; a plan is returned even when the certifier rejects it (the
//! unconstrained baseline usually is), with `certified = false` and the failed check.

use super::{Grasp, PlanSettings, Task};
use crate::error::{Error, Result};
use crate::math::{Iso3, Vec3};
use crate::motion::certify::certify_segments;
use crate::motion::checker::{ArmChecker, CableRule, Carry, MotionSpec};
use crate::motion::interpolate::densify;
use crate::motion::linear::straight_line;
use crate::motion::ompl::{self, MotionQuery, PlannerSettings};
use crate::motion::timing::waypoint_times;
use crate::plan::{Certificate, Plan, Segment, SegmentKind, ToolState};
use crate::tether::{joint_torques, Wrench};
use crate::world::{arm_values, set_arm, Group, World};
use nalgebra::Translation3;
use std::time::Instant;

/// Plans `task` with the arm `task.arm`, trying each grasp in turn.
///
/// Fails with [`Error::NoPlan`] naming, for every grasp, why it failed (no IK at the
/// pre-grasp, no valid goal configuration, motion planning failed on a named motion), or
/// why no grasp can work (θ above the threshold at the goal in constrained mode).
pub fn plan(world: &World, task: &Task, settings: &PlanSettings) -> Result<Plan> {
    let started = Instant::now();
    let group = world.group(&task.arm).ok_or_else(|| {
        Error::Query(format!(
            "task arm `{}` is not a group of the robot",
            task.arm
        ))
    })?;
    if task.grasps.is_empty() {
        return Err(Error::NoPlan("the task has no grasps".into()));
    }
    if task.constrained && !world.tether.within_threshold(&task.goal) {
        return Err(Error::NoPlan(format!(
            "θ at the goal pose is {:.1}°, above the {:.1}° threshold: no grasp can place the tool there",
            world.tether.theta(&task.goal).to_degrees(),
            world.tether.threshold.to_degrees()
        )));
    }
    let mut reasons = Vec::new();
    for grasp in &task.grasps {
        match plan_with_grasp(world, group, task, grasp, settings) {
            Ok(drafts) => return Ok(finish(world, group, task, drafts, settings, started)),
            Err(Error::NoPlan(reason)) => reasons.push(format!("grasp `{}`: {reason}", grasp.name)),
            Err(other) => return Err(other),
        }
    }
    Err(Error::NoPlan(reasons.join("; ")))
}

/// The cable rules before and after the grasp for the task's mode.
fn cable_rules(task: &Task) -> (CableRule, CableRule) {
    if task.constrained {
        (CableRule::Whole, CableRule::AfterGrasp)
    } else {
        (CableRule::Ignore, CableRule::Ignore)
    }
}

/// A segment before certification: the arm's joint path and what it does.
struct Draft {
    name: String,
    kind: SegmentKind,
    tool: ToolState,
    gripper_closed: bool,
    arm_path: Vec<Vec<f64>>,
}

/// The free motions of one grasp before planning: the transit from home to a pre-grasp
/// configuration and the transfer from the grasp configuration to a goal configuration,
/// with their validity checkers and the arm's planner settings.
pub struct GraspMotions<'w> {
    /// The arm's home configuration: the transit's start.
    pub home: Vec<f64>,
    /// Every pre-grasp IK branch whose straight approach is valid: the approach's arm
    /// path, pre-grasp configuration first, grasp configuration last.
    pub approaches: Vec<Vec<Vec<f64>>>,
    /// Every goal IK branch valid with the tool held and with a valid straight retreat:
    /// the retreat's arm path, goal configuration first.
    pub retreats: Vec<Vec<Vec<f64>>>,
    /// Validity of transit states (tool resting at its start pose).
    pub transit_checker: ArmChecker<'w>,
    /// Validity of transfer states (tool held with the grasp).
    pub transfer_checker: ArmChecker<'w>,
    /// The planner settings for this arm (see [`PlanSettings::planner`]), checking motions
    /// no coarser than the certifier's joint step.
    pub planner: PlannerSettings,
}

impl GraspMotions<'_> {
    /// The transit's goal set: the first configuration of every approach.
    pub fn transit_goals(&self) -> Vec<Vec<f64>> {
        self.approaches.iter().map(|p| p[0].clone()).collect()
    }

    /// The transfer's goal set: the first configuration of every retreat.
    pub fn transfer_goals(&self) -> Vec<Vec<f64>> {
        self.retreats.iter().map(|p| p[0].clone()).collect()
    }

    /// The transfer's start after approach `approach`: its grasp configuration (empty if
    /// there is no such approach).
    pub fn transfer_start(&self, approach: usize) -> Vec<f64> {
        self.approaches
            .get(approach)
            .and_then(|p| p.last())
            .cloned()
            .unwrap_or_default()
    }
}

/// The motions of `grasp` for `task` with the arm `group`: computes the pre-grasp and goal
/// IK branches and keeps those whose straight approach or retreat is valid.
///
/// Fails with [`Error::NoPlan`] when something static already collides, home is in
/// collision, or no branch is usable at the pre-grasp or the goal.
pub fn grasp_motions<'w>(
    world: &'w World,
    group: &'w Group,
    task: &Task,
    grasp: &Grasp,
    settings: &PlanSettings,
) -> Result<GraspMotions<'w>> {
    let home = world.home_configuration();
    let home_arm = arm_values(&home, &group.chain);
    let base_inverse = world.arm_base_pose(group, &home).inverse();
    let (before, after) = cable_rules(task);
    let reach = MotionSpec {
        carry: Carry::Resting(task.start),
        cable: before,
        check_theta: false,
    };
    let carry = MotionSpec {
        carry: Carry::Held(grasp.pose),
        cable: after,
        check_theta: task.constrained,
    };
    let leave = MotionSpec {
        carry: Carry::Resting(task.goal),
        cable: after,
        check_theta: false,
    };
    let reach_checker = ArmChecker::new(world, group, &home, reach)?;
    let carry_checker = ArmChecker::new(world, group, &home, carry)?;
    let leave_checker = ArmChecker::new(world, group, &home, leave)?;
    if let Some(contact) = reach_checker.static_contact() {
        return Err(Error::NoPlan(format!("before the arm moves, {contact}")));
    }
    if !reach_checker.check(&home_arm) {
        return Err(Error::NoPlan(format!(
            "the home configuration of {} is in collision",
            group.name
        )));
    }
    let d = task.approach_distance;
    let step = settings.certify.max_joint_step;
    // A straight move of the gripper along its axis from `q`, valid in every dense state.
    let linear = |from: &Iso3,
                  q: &[f64],
                  along: f64,
                  checker: &ArmChecker|
     -> std::result::Result<Vec<Vec<f64>>, String> {
        let path = straight_line(
            from,
            q,
            &Vec3::new(0.0, 0.0, along),
            settings.linear_step,
            |pose, reference| group.ik.solve_nearest(pose, reference).ok().flatten(),
        )
        .ok_or_else(|| "the IK branch breaks along the straight line".to_string())?;
        match densify(&path, step).iter().find_map(|q| checker.explain(q)) {
            Some(why) => Err(why),
            None => Ok(path),
        }
    };

    // Approach: from each pre-grasp branch straight to the grasp.
    let tcp_grasp = base_inverse * task.start * grasp.pose;
    let tcp_pregrasp = tcp_grasp * Translation3::new(0.0, 0.0, -d);
    let pregrasps = group.ik.solve_all(&tcp_pregrasp, &home_arm)?;
    if pregrasps.is_empty() {
        return Err(Error::NoPlan(format!(
            "no IK for {} at the pre-grasp pose",
            group.name
        )));
    }
    let approaches = usable(
        pregrasps
            .iter()
            .map(|q| linear(&tcp_pregrasp, q, d, &reach_checker)),
    )
    .map_err(|why| {
        Error::NoPlan(format!(
            "no pre-grasp IK branch has a valid straight approach ({why})"
        ))
    })?;

    // Goal: branches valid with the tool held and with a valid straight retreat.
    let tcp_goal = base_inverse * task.goal * grasp.pose;
    let goal_branches = group.ik.solve_all(&tcp_goal, &home_arm)?;
    if goal_branches.is_empty() {
        return Err(Error::NoPlan(format!(
            "no IK for {} at the goal pose",
            group.name
        )));
    }
    let retreats = usable(
        goal_branches
            .iter()
            .map(|q| match carry_checker.explain(q) {
                Some(why) => Err(format!("holding the tool at the goal: {why}")),
                None => linear(&tcp_goal, q, -d, &leave_checker),
            }),
    )
    .map_err(|why| {
        Error::NoPlan(format!(
            "no goal IK branch is valid with the tool held and a straight retreat ({why})"
        ))
    })?;

    let planner = planner_settings(
        &settings.planner,
        &group.chain.lower,
        &group.chain.upper,
        step,
    );
    Ok(GraspMotions {
        home: home_arm,
        approaches,
        retreats,
        transit_checker: reach_checker,
        transfer_checker: carry_checker,
        planner,
    })
}

fn plan_with_grasp(
    world: &World,
    group: &Group,
    task: &Task,
    grasp: &Grasp,
    settings: &PlanSettings,
) -> Result<Vec<Draft>> {
    let motions = grasp_motions(world, group, task, grasp, settings)?;
    let transit_goals = motions.transit_goals();
    let transit = motion(
        group,
        &motions.home,
        &transit_goals,
        &motions.transit_checker,
        &motions.planner,
        "transit to the pre-grasp",
    )?;
    let chosen = closest(&transit_goals, transit.last());
    let approach = motions.approaches[chosen].clone();
    let grasp_q = motions.transfer_start(chosen);
    let transfer_goals = motions.transfer_goals();
    let transfer = motion(
        group,
        &grasp_q,
        &transfer_goals,
        &motions.transfer_checker,
        &motions.planner,
        "transfer to the goal",
    )?;
    let retreat = motions.retreats[closest(&transfer_goals, transfer.last())].clone();

    let arm = group.name.clone();
    let held = ToolState::Held {
        arm: arm.clone(),
        grasp: grasp.pose,
    };
    Ok(vec![
        Draft {
            name: format!("{arm} transit to the pre-grasp"),
            kind: SegmentKind::Transit,
            tool: ToolState::Resting { pose: task.start },
            gripper_closed: false,
            arm_path: densify(&transit, settings.output_step),
        },
        Draft {
            name: format!("{arm} approach and grasp"),
            kind: SegmentKind::Approach,
            tool: ToolState::Resting { pose: task.start },
            gripper_closed: false,
            arm_path: approach,
        },
        Draft {
            name: format!("{arm} transfer to the goal"),
            kind: SegmentKind::Transfer,
            tool: held,
            gripper_closed: true,
            arm_path: densify(&transfer, settings.output_step),
        },
        Draft {
            name: format!("{arm} release and retreat"),
            kind: SegmentKind::Retreat,
            tool: ToolState::Resting { pose: task.goal },
            gripper_closed: false,
            arm_path: retreat,
        },
    ])
}

/// The successful results, or (when there is none) the distinct reasons of the failures.
fn usable<T>(
    results: impl Iterator<Item = std::result::Result<T, String>>,
) -> std::result::Result<Vec<T>, String> {
    let mut ok = Vec::new();
    let mut reasons: Vec<String> = Vec::new();
    for result in results {
        match result {
            Ok(value) => ok.push(value),
            Err(why) if !reasons.contains(&why) => reasons.push(why),
            Err(_) => {}
        }
    }
    if ok.is_empty() {
        Err(reasons.join("; "))
    } else {
        Ok(ok)
    }
}

/// The planner settings for one arm: the configured ones, checking motions no coarser than
/// the certifier's joint step (OMPL's resolution is a fraction of the space's extent).
fn planner_settings(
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

/// Plans one free motion; the path ends exactly on one of `goals`.
fn motion(
    group: &Group,
    start: &[f64],
    goals: &[Vec<f64>],
    checker: &ArmChecker,
    planner: &PlannerSettings,
    what: &str,
) -> Result<Vec<Vec<f64>>> {
    let query = MotionQuery {
        lower: &group.chain.lower,
        upper: &group.chain.upper,
        start,
        goals,
    };
    let mut path = ompl::plan(&query, checker, planner).map_err(|e| match e {
        Error::NoPlan(why) => Error::NoPlan(format!("{} {what}: {why}", group.name)),
        other => other,
    })?;
    let end = goals[closest(goals, path.last())].clone();
    match path.last_mut() {
        Some(last) => *last = end,
        None => path.push(end),
    }
    Ok(path)
}

/// Index of the configuration in `candidates` nearest to `q` (0 when `q` is `None`).
fn closest(candidates: &[Vec<f64>], q: Option<&Vec<f64>>) -> usize {
    let Some(q) = q else { return 0 };
    let distance = |c: &Vec<f64>| c.iter().zip(q).map(|(a, b)| (a - b).powi(2)).sum::<f64>();
    (0..candidates.len())
        .min_by(|&a, &b| distance(&candidates[a]).total_cmp(&distance(&candidates[b])))
        .unwrap_or(0)
}

/// Turns drafts into certified, time-parameterized segments with θ and torques.
fn finish(
    world: &World,
    group: &Group,
    task: &Task,
    drafts: Vec<Draft>,
    settings: &PlanSettings,
    started: Instant,
) -> Plan {
    let home = world.home_configuration();
    let velocity: Vec<f64> = world
        .robot
        .dof_joints()
        .iter()
        .map(|&j| world.robot.joints()[j].max_velocity)
        .collect();
    let mut t0 = 0.0;
    let mut segments: Vec<Segment> = drafts
        .into_iter()
        .map(|draft| {
            let waypoints: Vec<Vec<f64>> = draft
                .arm_path
                .iter()
                .map(|arm_q| {
                    let mut q = home.clone();
                    set_arm(&mut q, &group.chain, arm_q);
                    q
                })
                .collect();
            let times = waypoint_times(&waypoints, &velocity, t0);
            t0 = times.last().copied().unwrap_or(t0);
            let (theta_deg, torques) = profiles(world, group, &draft.tool, &waypoints);
            Segment {
                name: draft.name,
                kind: draft.kind,
                arm: task.arm.clone(),
                tool: draft.tool,
                gripper_closed: draft.gripper_closed,
                waypoints,
                times,
                theta_deg,
                torques,
                certificate: Certificate {
                    certified: false,
                    failure: None,
                    max_theta_deg: 0.0,
                    states_checked: 0,
                },
            }
        })
        .collect();
    let certificates = certify_segments(world, &segments, &settings.certify);
    for (segment, certificate) in segments.iter_mut().zip(certificates) {
        segment.certificate = certificate;
    }
    let failure = segments.iter().find_map(|s| s.certificate.failure.clone());
    Plan {
        joint_names: world
            .robot
            .dof_joints()
            .iter()
            .map(|&j| world.robot.joints()[j].name.clone())
            .collect(),
        constrained: task.constrained,
        certified: failure.is_none(),
        failure,
        segments,
        planning_time_s: started.elapsed().as_secs_f64(),
    }
}

/// θ (degrees) and the moving arm's cable-induced joint torques at every waypoint.
fn profiles(
    world: &World,
    group: &Group,
    tool: &ToolState,
    waypoints: &[Vec<f64>],
) -> (Vec<f64>, Vec<Vec<f64>>) {
    let mut theta = Vec::with_capacity(waypoints.len());
    let mut torques = Vec::with_capacity(waypoints.len());
    for q in waypoints {
        match tool {
            ToolState::Resting { pose } => {
                theta.push(world.tether.theta(pose).to_degrees());
                torques.push(vec![0.0; group.chain.dof()]);
            }
            ToolState::Held { grasp, .. } => {
                let poses = world.link_poses(q);
                let tcp = poses[group.chain.tip_link];
                let tool_pose = tcp * grasp.inverse();
                theta.push(world.tether.theta(&tool_pose).to_degrees());
                let wrench = world.tether.gripper_wrench(
                    &world.tool.mass,
                    &tool_pose,
                    &tcp.translation.vector,
                );
                let to_base = poses[group.chain.base_link].rotation.inverse();
                let in_base = Wrench {
                    force: to_base * wrench.force,
                    moment: to_base * wrench.moment,
                };
                let jacobian = group.chain.jacobian(&arm_values(q, &group.chain));
                torques.push(joint_torques(&jacobian, &in_base).iter().copied().collect());
            }
        }
    }
    (theta, torques)
}
