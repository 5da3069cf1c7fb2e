//! The search: a cheapest route through the lazily tested graph, its motions followed one by
//! one, a failed motion's edge removed and the search run again.

use super::feasibility::NodeTests;
use super::graph::{self, Edge, Node, Place};
use super::route::{return_to, PlannedPrefixes};
use super::RegraspSettings;
use crate::error::{Error, NoPlan, NoPlanCause, Result};
use crate::plan::Plan;
use crate::task::arm::invalidity;
use crate::task::steps::{Stepper, ToolAt};
use crate::task::{PlanSettings, Task};
use crate::world::World;
use foldhash::{HashMap, HashMapExt, HashSet, HashSetExt};
use std::time::Instant;

/// Searches the graph and plans the route's motions from full configuration `start`,
/// repairing failed motions; at the end, with `end`, every arm moves to its values there.
pub(super) fn search_and_follow(
    world: &World,
    task: &Task,
    settings: &PlanSettings,
    regrasp: &RegraspSettings,
    start: &[f64],
    end: Option<&[f64]>,
) -> Result<std::result::Result<Plan, NoPlan>> {
    let started = Instant::now();
    match task.check(world, settings) {
        Ok(()) => {}
        Err(Error::NoPlan { cause, why }) => return Ok(Err(NoPlan { cause, why })),
        Err(other) => return Err(other),
    }
    // The start is checked once, before any node or motion: a start in collision is one
    // cause, named with the pair and the rule that has it checked, not one per grasp.
    if let Some(why) = invalidity(
        world,
        settings,
        task.constrained,
        start,
        ToolAt::Free(task.start),
    )? {
        return Ok(Err(NoPlan::new(
            NoPlanCause::InvalidStart,
            format!("the start configuration is invalid, before any motion: {why}"),
        )));
    }
    if !grasps_left_out(task, regrasp).is_empty() {
        tracing::info!(
            "the regrasp graph uses the first {} of the task's {} grasps",
            regrasp.max_grasps,
            task.grasps.len()
        );
    }
    let tests = NodeTests::new(world, task, settings, regrasp, start)?;
    let candidates = tests.candidates();
    let any_valid = |place: Place| -> Result<bool> {
        for node in candidates.iter().filter(|n| n.place == place) {
            if tests.valid(node)? {
                return Ok(true);
            }
        }
        Ok(false)
    };
    if !any_valid(Place::Start)? {
        return Ok(Err(NoPlan::new(
            NoPlanCause::NoIkAtStart,
            format!(
                "no arm has a collision-free IK branch at the start for any grasp{}",
                grasps_left_out(task, regrasp)
            ),
        )));
    }
    // The arms that can end a route: they hold the tool at the goal with some grasp.
    let mut ending_arms = std::collections::HashSet::new();
    for node in candidates.iter().filter(|n| n.place == Place::Goal) {
        if !ending_arms.contains(&node.arm) && tests.valid(node)? {
            ending_arms.insert(node.arm);
        }
    }
    if ending_arms.is_empty() {
        let mut why_per_arm = Vec::new();
        for (arm, group) in world.groups().iter().enumerate() {
            let causes = candidates
                .iter()
                .filter(|n| n.place == Place::Goal && n.arm == arm)
                .map(|n| tests.goal_failure(n))
                .collect::<Result<Vec<_>>>()?;
            why_per_arm.push(format!(
                "{}: {}",
                group.name(),
                crate::causes::grouped(causes, "grasp", "grasps")
            ));
        }
        return Ok(Err(NoPlan::new(
            NoPlanCause::NoIkAtGoal,
            format!(
                "no arm has an IK branch at the goal for any grasp that passes collision and θ \
                 ({}){}",
                why_per_arm.join(" — "),
                grasps_left_out(task, regrasp)
            ),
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
    // Each failure's motion and cause, for reports that group identical causes.
    let mut failure_causes: Vec<(String, String)> = Vec::new();
    let mut planned = PlannedPrefixes::new(Stepper::starting_at(
        world,
        settings,
        task.constrained,
        task.approach_distance,
        start.to_vec(),
    ));
    while failures.len() < regrasp.max_motion_failures {
        let load_error = std::cell::Cell::new(None);
        let cost = |edge: &Edge, base: f64| match edge {
            _ if removed.contains(edge) => None,
            Edge::Handover(a, b) => Some(
                base + regrasp.costs.handover
                    * pair_failures.get(&pair(a, b)).copied().unwrap_or(0.0),
            ),
            Edge::Transfer(a, b) => match tests.transfer_load(a, b, &regrasp.costs) {
                Ok(load) => Some(base + load),
                Err(e) => {
                    load_error.set(Some(e));
                    None
                }
            },
            _ => Some(base),
        };
        let mut test_error = None;
        let route = graph::lazy_shortest_path(
            &candidates,
            |p| tests.pose(p),
            &regrasp.costs,
            &ending_arms,
            cost,
            |edge| {
                tests.exists(edge).unwrap_or_else(|e| {
                    test_error.get_or_insert(e);
                    false
                })
            },
        );
        if let Some(e) = test_error.or(load_error.take()) {
            return Err(e);
        }
        tracing::debug!(
            nodes_tested = tests.valid.borrow().len(),
            receivers_tested = tests.receiver.borrow().len(),
            after_s = started.elapsed().as_secs_f64(),
            "regrasp graph searched"
        );
        let Some(route) = route else {
            return Ok(Err(NoPlan::new(
                NoPlanCause::NoRoute,
                no_route(task, &tests, regrasp, &failure_causes),
            )));
        };
        let followed = planned
            .follow(world, task, &tests.handovers, &route)
            .and_then(|mut stepper| {
                return_to(&mut stepper, world, task, &route, end).map(|()| stepper)
            });
        match followed.map_err(|e| *e) {
            Ok(stepper) => {
                return Ok(Ok(Plan {
                    repairs: failures,
                    ..stepper.finish(started)
                }))
            }
            Err((edge, Error::NoPlan { why, .. })) => {
                let motion = describe(world, task, &edge);
                let failure = format!("{motion}: {why}");
                tracing::debug!(after_s = started.elapsed().as_secs_f64(), "{failure}");
                failures.push(failure);
                failure_causes.push((motion, why));
                if let Edge::Handover(a, b) = edge {
                    *pair_failures.entry(pair(&a, &b)).or_default() += 1.0;
                }
                removed.insert(edge);
            }
            Err((_, other)) => return Err(other),
        }
    }
    Ok(Err(NoPlan::new(
        NoPlanCause::MotionBudget,
        format!(
            "motion planning failed {} times, the budget: {}",
            failures.len(),
            crate::causes::grouped_items(failure_causes, "motions")
        ),
    )))
}

/// Why no route is left; `failures`: each failed motion and its cause (identical causes are
/// counted, not repeated).
pub(super) fn no_route(
    task: &Task,
    tests: &NodeTests,
    regrasp: &RegraspSettings,
    failures: &[(String, String)],
) -> String {
    let candidates = tests.candidate_handovers;
    let mut why = format!(
        "no route from the start to the goal: {} of {candidates} handover poses pruned by θ, {} valid handover nodes found by the search",
        tests.pruned_by_theta,
        tests.handover_nodes_found()
    );
    if !failures.is_empty() {
        why.push_str(&format!(
            "; motions that failed: {}",
            crate::causes::grouped_items(failures.iter().cloned(), "motions")
        ));
    }
    why.push_str(&grasps_left_out(task, regrasp));
    why
}

/// What [`RegraspSettings::max_grasps`] left out, for failure reports; empty when nothing.
pub(super) fn grasps_left_out(task: &Task, regrasp: &RegraspSettings) -> String {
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

/// An edge in words, for failure reports.
pub(super) fn describe(world: &World, task: &Task, edge: &Edge) -> String {
    let place = |p: Place| match p {
        Place::Start => "the start".to_string(),
        Place::Goal => "the goal".to_string(),
        Place::Handover(k) => format!("handover pose {k}"),
    };
    let hold = |n: &Node| {
        format!(
            "{} with `{}`",
            world.groups()[n.arm].name(),
            task.grasps[n.grasp].name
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
