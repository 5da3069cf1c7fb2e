//! Following a route: each edge's motions planned in turn, the motions of a prefix shared
//! with an earlier route reused.

use super::feasibility::place_pose;
use super::graph::{Edge, Node, Place};
use crate::error::Error;
use crate::grasp::Grasp;
use crate::math::Iso3;
use crate::task::steps::{Stepper, ThenCarry, ToolAt};
use crate::task::Task;
use crate::world::{Group, World};
use std::collections::HashMap;

/// The motions planned so far for a task's routes, by route prefix: a route found after a
/// repair resumes after the longest prefix it shares with the routes tried before it.
/// Re-planning that prefix would give the same motions (each motion planner query is seeded
/// by the settings alone, and a prefix's motions depend only on the configuration it starts
/// from), so this saves the time and changes nothing else.
pub(super) struct PlannedPrefixes<'w> {
    /// The stepper at the task's start, before any motion.
    start: Stepper<'w>,
    /// The stepper after each route prefix whose motions were planned, by that prefix and the
    /// edge after it (when there is one).
    after: HashMap<Vec<Edge>, Stepper<'w>>,
}

impl<'w> PlannedPrefixes<'w> {
    pub(super) fn new(start: Stepper<'w>) -> Self {
        PlannedPrefixes {
            start,
            after: HashMap::new(),
        }
    }

    /// Plans the motions of `route` one by one, from the longest prefix already planned; on
    /// failure returns the edge whose motion failed.
    pub(super) fn follow(
        &mut self,
        world: &'w World,
        task: &Task,
        handovers: &[Iso3],
        route: &[Edge],
    ) -> std::result::Result<Stepper<'w>, Box<(Edge, Error)>> {
        // The motions of an edge depend on the edge after it too (`follow_edge`).
        let key = |k: usize| &route[..(k + 2).min(route.len())];
        let done = (0..route.len())
            .rev()
            .find(|&k| self.after.contains_key(key(k)))
            .map_or(0, |k| k + 1);
        let mut stepper = match done {
            0 => self.start.clone(),
            k => self.after[key(k - 1)].clone(),
        };
        for k in done..route.len() {
            follow_edge(
                &mut stepper,
                world,
                task,
                handovers,
                &route[k],
                route.get(k + 1),
            )?;
            self.after.insert(key(k).to_vec(), stepper.clone());
        }
        Ok(stepper)
    }
}

/// Plans the motions of `edge`; on failure returns the edge with the error. A reach (a pick
/// or a handover's) ends in a grasp branch from which the transfer of `next` can start.
pub(super) fn follow_edge<'w>(
    stepper: &mut Stepper<'w>,
    world: &'w World,
    task: &Task,
    handovers: &[Iso3],
    edge: &Edge,
    next: Option<&Edge>,
) -> std::result::Result<(), Box<(Edge, Error)>> {
    let group = |n: &Node| &world.groups()[n.arm];
    let grasp = |n: &Node| -> &Grasp { &task.grasps[n.grasp] };
    let fail = |e: Error| Box::new((*edge, e));
    let next_pose = match next {
        Some(Edge::Transfer(_, to)) => Some((place_pose(task, handovers, to.place), to.place)),
        _ => None,
    };
    let then = |home_first: Option<&'w Group>| {
        next_pose.as_ref().map(|(to, place)| ThenCarry {
            to,
            then_release: *place == Place::Goal,
            home_first,
        })
    };
    match *edge {
        Edge::Pick(n) => stepper
            .reach(group(&n), ToolAt::Free(task.start), grasp(&n), then(None))
            .map_err(fail)?,
        Edge::Transfer(_, to) => {
            let pose = place_pose(task, handovers, to.place);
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
                .reach(
                    group(&receiver),
                    held_by_giver,
                    grasp(&receiver),
                    then(Some(group(&giver))),
                )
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
    Ok(())
}

/// Moves every arm, one after the other, to its values in `end` (when given), the tool left
/// at the goal; a failure is charged to the route's last edge.
pub(super) fn return_to<'w>(
    stepper: &mut Stepper<'w>,
    world: &'w World,
    task: &Task,
    route: &[Edge],
    end: Option<&[f64]>,
) -> std::result::Result<(), Box<(Edge, Error)>> {
    let (Some(end), Some(last)) = (end, route.last()) else {
        return Ok(());
    };
    for group in world.groups() {
        let target = crate::world::arm_values(end, group.chain());
        if crate::world::arm_values(stepper.configuration(), group.chain()) != target {
            stepper
                .go_to(group, ToolAt::Free(task.goal), &target, "return to the end")
                .map_err(|e| Box::new((*last, e)))?;
        }
    }
    Ok(())
}
