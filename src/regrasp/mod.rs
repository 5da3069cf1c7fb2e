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
//! Either arm may pick; single-arm routes are found where they exist (they are cheaper),
//! routes with handovers where they are needed.

pub mod graph;
pub mod handover;

use crate::error::{Error, Result};
use crate::grasp::Gripper;
use crate::math::Iso3;
use crate::plan::Plan;
use crate::task::steps::{Stepper, ToolAt};
use crate::task::{Grasp, PlanSettings, Task};
use crate::world::World;
use graph::{Costs, Edge, Graph, Node, Place};
use handover::HandoverSettings;
use std::collections::{HashMap, HashSet};
use std::time::Instant;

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
    /// graph (default: 32). The graph's size and the time to build it grow with the square
    /// of the number of grasps: thousands of grasps would take hours.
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

/// The regrasp graph of a task, with the tool pose of every place.
pub struct TaskGraph {
    /// The graph.
    pub graph: Graph,
    /// Tool pose of each handover place kept after θ pruning.
    pub handovers: Vec<Iso3>,
    /// How many candidate handover poses θ pruned.
    pub pruned_by_theta: usize,
}

impl TaskGraph {
    /// The tool pose at `place`.
    pub fn pose(&self, task: &Task, place: Place) -> Iso3 {
        place_pose(task, &self.handovers, place)
    }
}

fn place_pose(task: &Task, handovers: &[Iso3], place: Place) -> Iso3 {
    match place {
        Place::Start => task.start,
        Place::Goal => task.goal,
        Place::Handover(k) => handovers[k],
    }
}

/// Builds the regrasp graph of `task` (all arms of the world, the first
/// [`RegraspSettings::max_grasps`] of the task's grasps): a node
/// is kept when, with the other arm at home, its arm can reach the grasp with a valid
/// straight approach (start), hold the tool there validly (handover), or hold it and
/// retreat straight (goal); a handover edge needs the receiver to reach its grasp there with
/// a straight approach, and the two grippers clear of each other and of the cable.
pub fn build_graph(
    world: &World,
    task: &Task,
    settings_plan: &PlanSettings,
    settings: &RegraspSettings,
) -> Result<TaskGraph> {
    let candidates = settings.handover.poses();
    let handovers: Vec<Iso3> = candidates
        .iter()
        .copied()
        .filter(|p| !task.constrained || world.tether.within_threshold(p))
        .collect();
    let pruned_by_theta = candidates.len() - handovers.len();
    // Every arm at home; before the grasp for picking, after it for the other places.
    let before = Stepper::new(
        world,
        settings_plan,
        task.constrained,
        task.approach_distance,
    );
    let after = Stepper::new(
        world,
        settings_plan,
        task.constrained,
        task.approach_distance,
    )
    .after_grasp();
    let mut nodes = Vec::new();
    // Handover nodes whose arm can also reach the grasp there with a straight approach.
    let mut receivers = HashSet::new();
    for (arm, group) in world.groups.iter().enumerate() {
        let at_start = before.resting_checker(group, &task.start)?;
        let at_goal = after.resting_checker(group, &task.goal)?;
        let at_handover = handovers
            .iter()
            .map(|pose| after.resting_checker(group, pose))
            .collect::<Result<Vec<_>>>()?;
        let pickable = at_start.static_contact().is_none();
        for (g, grasp) in task.grasps.iter().enumerate().take(settings.max_grasps) {
            let hold = after.holding_checker(group, grasp)?;
            let node = |place| Node {
                arm,
                grasp: g,
                place,
            };
            if pickable
                && before
                    .approaches(group, &task.start, grasp, &at_start)
                    .is_ok()
            {
                nodes.push(node(Place::Start));
            }
            if after
                .target_branches_with(group, grasp, &task.goal, &hold, Some(&at_goal))
                .is_ok()
            {
                nodes.push(node(Place::Goal));
            }
            for (k, pose) in handovers.iter().enumerate() {
                if after
                    .target_branches_with(group, grasp, pose, &hold, None)
                    .is_ok()
                {
                    nodes.push(node(Place::Handover(k)));
                    if after
                        .approaches(group, pose, grasp, &at_handover[k])
                        .is_ok()
                    {
                        receivers.insert(node(Place::Handover(k)));
                    }
                }
            }
        }
    }
    let grippers = world
        .groups
        .iter()
        .map(|g| Gripper::from_robot(&world.robot, g.chain.tip_link, &g.gripper_links))
        .collect::<Result<Vec<Gripper>>>()?;
    let tether = &world.tether;
    let can_hand_over = |giver: &Node, receiver: &Node| {
        let pose = place_pose(task, &handovers, giver.place);
        let (tcp_a, tcp_b) = (
            pose * task.grasps[giver.grasp].pose,
            pose * task.grasps[receiver.grasp].pose,
        );
        let clear_of_cable = |gripper: &Gripper, tcp: &Iso3| {
            !task.constrained
                || tether
                    .cable_segment_after_grasp(&pose)
                    .is_none_or(|(a, b)| {
                        !gripper.touches_capsule(tcp, a, b, world.planning_cable_radius())
                    })
        };
        receivers.contains(receiver)
            && !grippers[giver.arm].touches(&tcp_a, &grippers[receiver.arm], &tcp_b)
            && clear_of_cable(&grippers[giver.arm], &tcp_a)
            && clear_of_cable(&grippers[receiver.arm], &tcp_b)
    };
    let graph = Graph::new(
        nodes,
        |p| place_pose(task, &handovers, p),
        can_hand_over,
        &settings.costs,
    );
    Ok(TaskGraph {
        graph,
        handovers,
        pruned_by_theta,
    })
}

/// Plans `task` with both arms and handovers where needed.
///
/// Fails with [`Error::NoPlan`] saying why: θ above the threshold at the goal, no node at the
/// start or the goal, every handover pose pruned, or motion planning failed on named edges
/// after the allowed number of tries.
pub fn plan(
    world: &World,
    task: &Task,
    settings: &PlanSettings,
    regrasp: &RegraspSettings,
) -> Result<Plan> {
    let started = Instant::now();
    task.check_goal(world)?;
    if !grasps_left_out(task, regrasp).is_empty() {
        tracing::info!(
            "the regrasp graph uses the first {} of the task's {} grasps",
            regrasp.max_grasps,
            task.grasps.len()
        );
    }
    let task_graph = build_graph(world, task, settings, regrasp)?;
    let graph = &task_graph.graph;
    tracing::debug!(
        nodes = graph.nodes.len(),
        edges = graph.edges.len(),
        after_s = started.elapsed().as_secs_f64(),
        "regrasp graph built"
    );
    let count = |place: fn(&Place) -> bool| graph.nodes.iter().filter(|n| place(&n.place)).count();
    if count(|p| *p == Place::Start) == 0 {
        return Err(Error::NoPlan(format!(
            "no arm has a collision-free IK branch at the start for any grasp{}",
            grasps_left_out(task, regrasp)
        )));
    }
    if count(|p| *p == Place::Goal) == 0 {
        return Err(Error::NoPlan(format!(
            "no arm has an IK branch at the goal for any grasp that passes collision and θ{}",
            grasps_left_out(task, regrasp)
        )));
    }
    let mut removed = HashSet::new();
    // Handovers between a pair of grasps that already failed somewhere cost more: the
    // receiver's motion is much alike at the other handover poses.
    let mut pair_failures: HashMap<(Node, Node), f64> = HashMap::new();
    let pair = |a: &Node, b: &Node| {
        (
            Node {
                place: Place::Start,
                ..*a
            },
            Node {
                place: Place::Start,
                ..*b
            },
        )
    };
    let mut failures: Vec<String> = Vec::new();
    while failures.len() < regrasp.max_motion_failures {
        let cost = |edge: &Edge, base: f64| match edge {
            _ if removed.contains(edge) => None,
            Edge::Handover(a, b) => Some(
                base + regrasp.costs.handover
                    * pair_failures.get(&pair(a, b)).copied().unwrap_or(0.0),
            ),
            _ => Some(base),
        };
        let Some(route) = graph.shortest_path_with(cost) else {
            return Err(no_route(task, &task_graph, regrasp, &failures));
        };
        let mut stepper = Stepper::new(world, settings, task.constrained, task.approach_distance);
        match follow(&mut stepper, world, task, &task_graph, &route) {
            Ok(()) => {
                return Ok(Plan {
                    repairs: failures,
                    ..stepper.finish(started)
                })
            }
            Err((edge, Error::NoPlan(why))) => {
                let failure = format!("{}: {why}", describe(world, task, &edge));
                tracing::debug!(after_s = started.elapsed().as_secs_f64(), "{failure}");
                failures.push(failure);
                if let Edge::Handover(a, b) = edge {
                    *pair_failures.entry(pair(&a, &b)).or_default() += 1.0;
                }
                removed.insert(edge);
            }
            Err((_, other)) => return Err(other),
        }
    }
    Err(Error::NoPlan(format!(
        "motion planning failed {} times, the budget: {}",
        failures.len(),
        failures.join("; ")
    )))
}

/// Why no route is left.
fn no_route(
    task: &Task,
    task_graph: &TaskGraph,
    regrasp: &RegraspSettings,
    failures: &[String],
) -> Error {
    let handover_nodes = task_graph
        .graph
        .nodes
        .iter()
        .filter(|n| matches!(n.place, Place::Handover(_)))
        .count();
    let candidates = regrasp.handover.poses().len();
    let mut why = format!(
        "no route from the start to the goal: {} of {candidates} handover poses pruned by θ, {handover_nodes} handover nodes",
        task_graph.pruned_by_theta
    );
    if !failures.is_empty() {
        why.push_str(&format!("; motions that failed: {}", failures.join("; ")));
    }
    why.push_str(&grasps_left_out(task, regrasp));
    Error::NoPlan(why)
}

/// What [`RegraspSettings::max_grasps`] left out, for failure reports; empty when nothing.
fn grasps_left_out(task: &Task, regrasp: &RegraspSettings) -> String {
    if task.grasps.len() > regrasp.max_grasps {
        format!(
            "; only the first {} of the task's {} grasps were used (max_grasps)",
            regrasp.max_grasps,
            task.grasps.len()
        )
    } else {
        String::new()
    }
}

/// Plans the motions of `route` one by one; on failure returns the edge whose motion failed.
fn follow<'w>(
    stepper: &mut Stepper<'w>,
    world: &'w World,
    task: &Task,
    task_graph: &TaskGraph,
    route: &[Edge],
) -> std::result::Result<(), (Edge, Error)> {
    let group = |n: &Node| &world.groups[n.arm];
    let grasp = |n: &Node| -> &Grasp { &task.grasps[n.grasp] };
    for edge in route {
        let fail = |e: Error| (*edge, e);
        match *edge {
            Edge::Pick(n) => stepper
                .reach(group(&n), ToolAt::Free(task.start), grasp(&n))
                .map_err(fail)?,
            Edge::Transfer(_, to) => {
                let pose = task_graph.pose(task, to.place);
                stepper
                    .carry(group(&to), grasp(&to), &pose, to.place == Place::Goal)
                    .map_err(fail)?;
            }
            Edge::Handover(giver, receiver) => {
                let held_by_giver = ToolAt::HeldBy {
                    group: giver.arm,
                    grasp: grasp(&giver).pose,
                };
                let held_by_receiver = ToolAt::HeldBy {
                    group: receiver.arm,
                    grasp: grasp(&receiver).pose,
                };
                stepper
                    .reach(group(&receiver), held_by_giver, grasp(&receiver))
                    .map_err(fail)?;
                stepper
                    .release(group(&giver), held_by_receiver)
                    .map_err(fail)?;
                stepper
                    .go_home(group(&giver), held_by_receiver)
                    .map_err(fail)?;
            }
            Edge::Place(_) => {}
        }
    }
    Ok(())
}

/// An edge in words, for failure reports.
fn describe(world: &World, task: &Task, edge: &Edge) -> String {
    let place = |p: Place| match p {
        Place::Start => "the start".to_string(),
        Place::Goal => "the goal".to_string(),
        Place::Handover(k) => format!("handover pose {k}"),
    };
    let hold = |n: &Node| {
        format!(
            "{} with `{}`",
            world.groups[n.arm].name, task.grasps[n.grasp].name
        )
    };
    match edge {
        Edge::Pick(n) => format!("pick by {}", hold(n)),
        Edge::Transfer(a, b) => format!(
            "transfer by {} from {} to {}",
            hold(a),
            place(a.place),
            place(b.place)
        ),
        Edge::Handover(a, b) => format!(
            "handover at {} from {} to {}",
            place(a.place),
            hold(a),
            hold(b)
        ),
        Edge::Place(n) => format!("place by {}", hold(n)),
    }
}
