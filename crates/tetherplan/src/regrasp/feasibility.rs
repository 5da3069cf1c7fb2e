//! The node and edge tests of a task's regrasp graph, each run at most once, when the
//! search first asks for it.

use super::graph::{Costs, Edge, Node, Place};
use super::RegraspSettings;
use crate::error::{Error, Result};
use crate::grasp::{Grasp, Gripper};
use crate::math::Iso3;
use crate::motion::checker::ArmChecker;
use crate::task::held_load;
use crate::task::steps::{Branches, Stepper, ThenCarry};
use crate::task::{PlanSettings, Task};
use crate::world::{Group, World};
use foldhash::HashMap;
use std::cell::{OnceCell, RefCell};

pub(super) fn place_pose(task: &Task, handovers: &[Iso3], place: Place) -> Iso3 {
    match place {
        Place::Start => task.start,
        Place::Goal => task.goal,
        Place::Handover(k) => handovers[k],
    }
}

/// The node and handover tests of the regrasp graph of one task, each run at most once, when
/// first asked: with the other arm at home, a node is valid when its arm can reach the grasp
/// with a valid straight approach (start), hold the tool there validly (handover), or hold it
/// and retreat straight (goal); a handover needs the receiver to reach its grasp there with a
/// straight approach, the two grippers clear of each other and of the cable, and the giver
/// able to let go there; a transfer to the goal needs a goal branch that no joint wall
/// separates from where the arm holds the tool.
pub(super) struct NodeTests<'w> {
    world: &'w World,
    task: &'w Task,
    pub(super) handovers: Vec<Iso3>,
    /// How many candidate handover poses θ pruning removed.
    pub(super) pruned_by_theta: usize,
    /// How many candidate handover poses there were before θ pruning.
    pub(super) candidate_handovers: usize,
    /// [`RegraspSettings::max_grasps`].
    max_grasps: usize,
    /// Every arm at home, before the grasp (for picking).
    before: Stepper<'w>,
    /// Every arm at home, after the grasp (for the other places).
    after: Stepper<'w>,
    arms: Vec<ArmTests<'w>>,
    grippers: Vec<Gripper>,
    pub(super) valid: RefCell<HashMap<Node, bool>>,
    pub(super) receiver: RefCell<HashMap<Node, bool>>,
    reaches: RefCell<HashMap<Node, bool>>,
    lets_go: RefCell<HashMap<Node, bool>>,
    reaches_goal: RefCell<HashMap<Node, bool>>,
    /// [`NodeTests::peak_torque`] of each node asked for.
    peak_torques: RefCell<HashMap<Node, Option<f64>>>,
    /// Whether two grippers (arm and grasp each) can hold the tool together, decided once in
    /// the tool frame and reused at every pose.
    shareable: RefCell<HashMap<[(usize, usize); 2], bool>>,
}

/// The checkers of one arm's node tests, each built when first needed.
pub(super) struct ArmTests<'w> {
    group: &'w Group,
    at_start: LazyChecker<'w>,
    at_goal: LazyChecker<'w>,
    at_handover: Vec<LazyChecker<'w>>,
    /// One per grasp the graph uses (the task's first [`RegraspSettings::max_grasps`]).
    hold: Vec<LazyChecker<'w>>,
}

/// A checker built when first needed, boxed: a search builds few of the thousands it could
/// need (one per handover pose and grasp), so an unbuilt one is a pointer, not a checker.
pub(super) type LazyChecker<'w> = OnceCell<Box<ArmChecker<'w>>>;

/// The checker in `cell`, built by `build` the first time.
pub(super) fn built<'c, 'w>(
    cell: &'c LazyChecker<'w>,
    build: impl FnOnce() -> Result<ArmChecker<'w>>,
) -> Result<&'c ArmChecker<'w>> {
    match cell.get() {
        Some(checker) => Ok(checker),
        None => {
            let checker = Box::new(build()?);
            Ok(cell.get_or_init(|| checker))
        }
    }
}

impl<'w> NodeTests<'w> {
    /// The tests of `task`'s graph, with the arms that do not move where `rest` has them.
    pub(super) fn new(
        world: &'w World,
        task: &'w Task,
        settings_plan: &'w PlanSettings,
        settings: &RegraspSettings,
        rest: &[f64],
    ) -> Result<Self> {
        let candidates = settings.handover.poses(world)?;
        let handovers: Vec<Iso3> = candidates
            .iter()
            .copied()
            .filter(|p| !task.constrained || world.tether().within_threshold(p))
            .collect();
        let pruned_by_theta = candidates.len() - handovers.len();
        let candidate_handovers = candidates.len();
        let stepper = || {
            Stepper::starting_at(
                world,
                settings_plan,
                task.constrained,
                task.approach_distance,
                rest.to_vec(),
            )
        };
        let arms = world
            .groups()
            .iter()
            .map(|group| ArmTests {
                group,
                at_start: OnceCell::new(),
                at_goal: OnceCell::new(),
                at_handover: handovers.iter().map(|_| OnceCell::new()).collect(),
                hold: (0..task.grasps.len().min(settings.max_grasps))
                    .map(|_| OnceCell::new())
                    .collect(),
            })
            .collect();
        let grippers = world
            .groups()
            .iter()
            .map(|g| g.gripper(world.robot()))
            .collect::<Result<Vec<Gripper>>>()?;
        Ok(NodeTests {
            world,
            task,
            handovers,
            pruned_by_theta,
            candidate_handovers,
            max_grasps: settings.max_grasps,
            before: stepper(),
            after: stepper().after_grasp(),
            arms,
            grippers,
            valid: RefCell::new(HashMap::default()),
            receiver: RefCell::new(HashMap::default()),
            reaches: RefCell::new(HashMap::default()),
            lets_go: RefCell::new(HashMap::default()),
            reaches_goal: RefCell::new(HashMap::default()),
            peak_torques: RefCell::new(HashMap::default()),
            shareable: RefCell::new(HashMap::default()),
        })
    }

    /// Every candidate node (arm, grasp, place), sorted.
    pub(super) fn candidates(&self) -> Vec<Node> {
        let places: Vec<Place> = std::iter::once(Place::Start)
            .chain((0..self.handovers.len()).map(Place::Handover))
            .chain(std::iter::once(Place::Goal))
            .collect();
        let grasps = self.task.grasps.len().min(self.max_grasps);
        let mut nodes = Vec::with_capacity(self.arms.len() * grasps * places.len());
        for arm in 0..self.arms.len() {
            for grasp in 0..grasps {
                nodes.extend(places.iter().map(|&place| Node { arm, grasp, place }));
            }
        }
        nodes
    }

    pub(super) fn pose(&self, place: Place) -> Iso3 {
        place_pose(self.task, &self.handovers, place)
    }

    pub(super) fn arm(&self, node: &Node) -> Result<&ArmTests<'w>> {
        self.arms
            .get(node.arm)
            .ok_or_else(|| Error::invalid("arm", format!("no arm with index {}", node.arm)))
    }

    pub(super) fn grasp(&self, node: &Node) -> Result<&'w Grasp> {
        self.task
            .grasps
            .get(node.grasp)
            .ok_or_else(|| Error::invalid("grasp", format!("no grasp with index {}", node.grasp)))
    }

    /// `cache[node]`, computed by `test` the first time.
    pub(super) fn cached(
        cache: &RefCell<HashMap<Node, bool>>,
        node: &Node,
        test: impl FnOnce() -> Result<bool>,
    ) -> Result<bool> {
        if let Some(&known) = cache.borrow().get(node) {
            return Ok(known);
        }
        let verdict = test()?;
        cache.borrow_mut().insert(*node, verdict);
        Ok(verdict)
    }

    /// Whether `node` is a node of the graph.
    pub(super) fn valid(&self, node: &Node) -> Result<bool> {
        Self::cached(&self.valid, node, || {
            let arm = self.arm(node)?;
            let (group, grasp) = (arm.group, self.grasp(node)?);
            let hold = || {
                built(&arm.hold[node.grasp], || {
                    self.after.holding_checker(group, grasp)
                })
            };
            Ok(match node.place {
                Place::Start => {
                    let start = &self.task.start;
                    let at_start =
                        built(&arm.at_start, || self.before.resting_checker(group, start))?;
                    at_start.static_contact().is_none()
                        && self
                            .before
                            .approaches(group, start, grasp, at_start, Branches::First)
                            .is_ok()
                }
                Place::Goal => {
                    let goal = &self.task.goal;
                    let at_goal = built(&arm.at_goal, || self.after.resting_checker(group, goal))?;
                    self.after
                        .target_usable(group, grasp, goal, hold()?, Some(at_goal))
                }
                Place::Handover(k) => {
                    self.after
                        .target_usable(group, grasp, &self.handovers[k], hold()?, None)
                }
            })
        })
    }

    /// Why goal node `node`, which [`NodeTests::valid`] found invalid, is not valid, in words
    /// that do not name its grasp (so that identical causes can be counted): out of reach,
    /// the fault of its IK branch nearest the rest configuration holding the tool there, or
    /// that no branch both holds it and retreats straight.
    pub(super) fn goal_failure(&self, node: &Node) -> Result<String> {
        let branches = self.holding_branches(node)?;
        let Some(nearest) = branches.first() else {
            return Ok("no IK (the pose is out of the arm's reach)".to_string());
        };
        let arm = self.arm(node)?;
        let (group, grasp) = (arm.group, self.grasp(node)?);
        let hold = built(&arm.hold[node.grasp], || {
            self.after.holding_checker(group, grasp)
        })?;
        let q = crate::world::arm_values(nearest, group.chain());
        Ok(match hold.explain(&q) {
            Some(why) => format!("holding the tool there, {why}"),
            None => "no IK branch both holds the tool there and retreats straight".to_string(),
        })
    }

    /// Whether the arm of the valid handover node `node` can reach its grasp there with a
    /// straight approach (and so receive the tool).
    pub(super) fn receiver(&self, node: &Node) -> Result<bool> {
        let Place::Handover(k) = node.place else {
            return Ok(false);
        };
        Self::cached(&self.receiver, node, || {
            let arm = self.arm(node)?;
            let (group, pose) = (arm.group, &self.handovers[k]);
            let at_handover = built(&arm.at_handover[k], || {
                self.after.resting_checker(group, pose)
            })?;
            Ok(self
                .after
                .approaches(group, pose, self.grasp(node)?, at_handover, Branches::First)
                .is_ok())
        })
    }

    /// Whether the arm of the valid handover node `giver` can open its gripper there and
    /// retreat straight, the tool left in place (tested with the receiver where
    /// [`NodeTests::receiver`] tests it, at rest): a handover from a giver that cannot let go
    /// would fail after the receiver's whole transit.
    pub(super) fn lets_go(&self, giver: &Node) -> Result<bool> {
        let Place::Handover(k) = giver.place else {
            return Ok(false);
        };
        Self::cached(&self.lets_go, giver, || {
            let arm = self.arm(giver)?;
            let (group, grasp, pose) = (arm.group, self.grasp(giver)?, &self.handovers[k]);
            let hold = built(&arm.hold[giver.grasp], || {
                self.after.holding_checker(group, grasp)
            })?;
            let at_handover = built(&arm.at_handover[k], || {
                self.after.resting_checker(group, pose)
            })?;
            Ok(self
                .after
                .target_usable(group, grasp, pose, hold, Some(at_handover)))
        })
    }

    /// Whether the arm of the valid node `from` (at the start or at a handover pose), once
    /// it holds the tool there, has a goal branch that no joint wall separates from it
    /// ([`crate::task::turns`]): from at least one of the configurations its straight
    /// approach to the grasp ends in, the transfer to the goal has a goal to plan to. Such a
    /// transfer would otherwise fail only after the motions before it were planned.
    pub(super) fn reaches_goal(&self, from: &Node) -> Result<bool> {
        Self::cached(&self.reaches_goal, from, || {
            let arm = self.arm(from)?;
            let (group, grasp) = (arm.group, self.grasp(from)?);
            let to_goal = ThenCarry {
                to: &self.task.goal,
                then_release: true,
                home_first: None,
            };
            // Branch by branch: the approaches after the first that carries on to the goal
            // are not tested.
            let carries_on = |path: std::result::Result<Vec<Vec<f64>>, String>| {
                path.as_ref()
                    .ok()
                    .and_then(|path| path.last())
                    .is_some_and(|holding| {
                        self.after
                            .carry_from(group, grasp, holding, to_goal)
                            .is_ok()
                    })
            };
            let found = match from.place {
                Place::Start => {
                    let start = &self.task.start;
                    let at_start =
                        built(&arm.at_start, || self.before.resting_checker(group, start))?;
                    self.before
                        .approach_per_branch(group, start, grasp, at_start)
                        .map(|mut paths| paths.any(carries_on))
                }
                Place::Handover(k) => {
                    let pose = &self.handovers[k];
                    let at_handover = built(&arm.at_handover[k], || {
                        self.after.resting_checker(group, pose)
                    })?;
                    self.after
                        .approach_per_branch(group, pose, grasp, at_handover)
                        .map(|mut paths| paths.any(carries_on))
                }
                Place::Goal => return Ok(true),
            };
            Ok(found.unwrap_or(false))
        })
    }

    /// Whether the grippers of `giver` and `receiver` keep clear of each other, both
    /// holding the tool: decided in the tool frame, once per pair of (arm, grasp).
    pub(super) fn shareable(&self, giver: &Node, receiver: &Node) -> bool {
        let key = [(giver.arm, giver.grasp), (receiver.arm, receiver.grasp)];
        if let Some(&known) = self.shareable.borrow().get(&key) {
            return known;
        }
        let grasps = &self.task.grasps;
        let (a, b) = (&self.grippers[giver.arm], &self.grippers[receiver.arm]);
        let clear = !a.touches(&grasps[giver.grasp].pose, b, &grasps[receiver.grasp].pose);
        self.shareable.borrow_mut().insert(key, clear);
        clear
    }

    /// Whether the grippers of `giver` and `receiver` (nodes at one place) keep clear of
    /// each other ([`NodeTests::shareable`]) and, constrained, of the cable.
    pub(super) fn grippers_clear(&self, giver: &Node, receiver: &Node) -> bool {
        if !self.shareable(giver, receiver) {
            return false;
        }
        let task = self.task;
        let tether = self.world.tether();
        let pose = self.pose(giver.place);
        let clear_of_cable = |node: &Node| {
            let tcp = pose * task.grasps[node.grasp].pose;
            !task.constrained
                || tether
                    .cable_segment_after_grasp(&pose)
                    .is_none_or(|(a, b)| {
                        !self.grippers[node.arm].touches_capsule(
                            &tcp,
                            a,
                            b,
                            self.world.planning_cable_radius(),
                        )
                    })
        };
        clear_of_cable(giver) && clear_of_cable(receiver)
    }

    /// Whether the arm of handover node `node` has an IK solution (within its joint limits)
    /// for its grasp there: a necessary condition of [`NodeTests::valid`], a thousand times
    /// cheaper.
    pub(super) fn reaches(&self, node: &Node) -> Result<bool> {
        Self::cached(&self.reaches, node, || {
            Ok(!self.holding_branches(node)?.is_empty())
        })
    }

    /// The full configurations, the other arms at rest, in which the arm of `node` holds the
    /// tool with its grasp at its place: its IK branches within the joint limits, nearest
    /// the rest configuration first (no collision or θ test).
    fn holding_branches(&self, node: &Node) -> Result<Vec<Vec<f64>>> {
        let group = self.arm(node)?.group;
        let q = self.after.configuration();
        let target = self.world.arm_base_pose(group, q).inverse()
            * (self.pose(node.place) * self.grasp(node)?.pose);
        let branches = group
            .ik()
            .solve_all(&target, &crate::world::arm_values(q, group.chain()))?;
        Ok(branches
            .into_iter()
            .map(|arm| {
                let mut full = q.to_vec();
                crate::world::set_arm(&mut full, group.chain(), &arm);
                full
            })
            .collect())
    }

    /// The peak cable-induced joint torque (N·m, the largest `|τ_j|` of `τ = Jᵀ w`) on the
    /// arm of `node` holding the tool there with its grasp, at its IK branch nearest the
    /// rest configuration; `None` when it has none. Computed once per node.
    pub(super) fn peak_torque(&self, node: &Node) -> Result<Option<f64>> {
        if let Some(&known) = self.peak_torques.borrow().get(node) {
            return Ok(known);
        }
        let (group, grasp) = (self.arm(node)?.group, self.grasp(node)?);
        let peak = self.holding_branches(node)?.first().map(|q| {
            held_load(self.world, group, &grasp.pose, q)
                .1
                .iter()
                .fold(0.0, |peak: f64, t| peak.max(t.abs()))
        });
        self.peak_torques.borrow_mut().insert(*node, peak);
        Ok(peak)
    }

    /// The load part of the cost of a transfer from `from` to `to` under `costs`
    /// ([`Costs::torque`]'s formula): 0 when the costs do not weigh the load.
    pub(super) fn transfer_load(&self, from: &Node, to: &Node, costs: &Costs) -> Result<f64> {
        if !costs.weighs_load() {
            return Ok(0.0);
        }
        let tether = self.world.tether();
        let mut torque: f64 = 0.0;
        let mut theta: f64 = 0.0;
        for node in [from, to] {
            torque = torque.max(self.peak_torque(node)?.unwrap_or(0.0));
            theta = theta.max(tether.theta(&self.pose(node.place)));
        }
        Ok(costs.load(
            torque,
            theta,
            tether.reference_torque(&self.world.tool().mass),
            tether.threshold,
        ))
    }

    /// Whether `edge`, from a node reached by the search (or the virtual start), is an edge
    /// of the graph. A handover node's own test waits until the search leaves it (its only
    /// edge in is the transfer from the start, which checks only that its arm reaches it by
    /// IK): most handover nodes are reached but never left, when no receiver can take the
    /// tool there, and their test is the costly part of the search.
    pub(super) fn exists(&self, edge: &Edge) -> Result<bool> {
        let handover = |n: &Node| matches!(n.place, Place::Handover(_));
        Ok(match edge {
            Edge::Transfer(_, n) if handover(n) => self.reaches(n)?,
            Edge::Transfer(from, n) if handover(from) => {
                self.valid(from)? && self.valid(n)? && self.reaches_goal(from)?
            }
            Edge::Transfer(from, n) => self.valid(n)? && self.reaches_goal(from)?,
            Edge::Pick(n) => self.valid(n)?,
            Edge::Handover(giver, receiver) => {
                // The receiver carries the tool on to the goal with the grasp it takes.
                let at_goal = Node {
                    place: Place::Goal,
                    ..*receiver
                };
                self.shareable(giver, receiver)
                    && self.valid(&at_goal)?
                    && self.valid(giver)?
                    && self.valid(receiver)?
                    && self.grippers_clear(giver, receiver)
                    && self.receiver(receiver)?
                    && self.lets_go(giver)?
            }
            Edge::Place(_) => true,
        })
    }

    /// How many of the nodes tested so far are valid handover nodes.
    pub(super) fn handover_nodes_found(&self) -> usize {
        self.valid
            .borrow()
            .iter()
            .filter(|(n, &valid)| valid && matches!(n.place, Place::Handover(_)))
            .count()
    }
}

/// The arms (indices in the world's groups) with a valid node at `place` of `task`'s regrasp
/// graph (its first [`RegraspSettings::max_grasps`] grasps, the handover poses of
/// `regrasp`), every arm at home: at the start, the arms that can pick the tool (a grasp
/// reached by a valid straight approach); at the goal, the arms that can place it (a grasp
/// that holds it there validly and retreats straight). No motion is planned.
pub fn arms_with_a_node(
    world: &World,
    task: &Task,
    settings: &PlanSettings,
    regrasp: &RegraspSettings,
    place: Place,
) -> Result<Vec<usize>> {
    let tests = NodeTests::new(world, task, settings, regrasp, &world.home_configuration())?;
    if let Place::Handover(k) = place {
        if k >= tests.handovers.len() {
            return Err(Error::invalid(
                "handover",
                format!(
                    "handover pose {k} does not exist: the task has {} after θ pruning",
                    tests.handovers.len()
                ),
            ));
        }
    }
    let mut arms = Vec::new();
    for arm in 0..tests.arms.len() {
        for grasp in 0..task.grasps.len().min(regrasp.max_grasps) {
            if tests.valid(&Node { arm, grasp, place })? {
                arms.push(arm);
                break;
            }
        }
    }
    Ok(arms)
}
