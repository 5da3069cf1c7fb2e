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
use crate::grasp::{Grasp, Gripper};
use crate::math::Iso3;
use crate::motion::checker::ArmChecker;
use crate::plan::Plan;
use crate::task::steps::{Branches, Stepper, ThenCarry, ToolAt};
use crate::task::{PlanSettings, Task};
use crate::world::{Group, World};
use graph::{Costs, Edge, Node, Place};
use handover::HandoverSettings;
use std::cell::{OnceCell, RefCell};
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
    /// graph (default: 32). The handovers between grasps grow with the square of their
    /// number: thousands of grasps would make the search take hours.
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

fn place_pose(task: &Task, handovers: &[Iso3], place: Place) -> Iso3 {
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
struct NodeTests<'w> {
    world: &'w World,
    task: &'w Task,
    handovers: Vec<Iso3>,
    pruned_by_theta: usize,
    /// How many candidate handover poses there were before θ pruning.
    candidate_handovers: usize,
    /// [`RegraspSettings::max_grasps`].
    max_grasps: usize,
    /// Every arm at home, before the grasp (for picking).
    before: Stepper<'w>,
    /// Every arm at home, after the grasp (for the other places).
    after: Stepper<'w>,
    arms: Vec<ArmTests<'w>>,
    grippers: Vec<Gripper>,
    valid: RefCell<HashMap<Node, bool>>,
    receiver: RefCell<HashMap<Node, bool>>,
    reaches: RefCell<HashMap<Node, bool>>,
    lets_go: RefCell<HashMap<Node, bool>>,
    reaches_goal: RefCell<HashMap<Node, bool>>,
    /// Whether two grippers (arm and grasp each) can hold the tool together, decided once in
    /// the tool frame and reused at every pose.
    shareable: RefCell<HashMap<[(usize, usize); 2], bool>>,
}

/// The checkers of one arm's node tests, each built when first needed.
struct ArmTests<'w> {
    group: &'w Group,
    at_start: OnceCell<ArmChecker<'w>>,
    at_goal: OnceCell<ArmChecker<'w>>,
    at_handover: Vec<OnceCell<ArmChecker<'w>>>,
    hold: Vec<OnceCell<ArmChecker<'w>>>,
}

/// The checker in `cell`, built by `build` the first time.
fn built<'c, 'w>(
    cell: &'c OnceCell<ArmChecker<'w>>,
    build: impl FnOnce() -> Result<ArmChecker<'w>>,
) -> Result<&'c ArmChecker<'w>> {
    match cell.get() {
        Some(checker) => Ok(checker),
        None => {
            let checker = build()?;
            Ok(cell.get_or_init(|| checker))
        }
    }
}

impl<'w> NodeTests<'w> {
    /// The tests of `task`'s graph, with the arms that do not move where `rest` has them.
    fn new(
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
            .filter(|p| !task.constrained || world.tether.within_threshold(p))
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
            .groups
            .iter()
            .map(|group| ArmTests {
                group,
                at_start: OnceCell::new(),
                at_goal: OnceCell::new(),
                at_handover: handovers.iter().map(|_| OnceCell::new()).collect(),
                hold: task.grasps.iter().map(|_| OnceCell::new()).collect(),
            })
            .collect();
        let grippers = world
            .groups
            .iter()
            .map(|g| g.gripper(&world.robot))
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
            valid: RefCell::new(HashMap::new()),
            receiver: RefCell::new(HashMap::new()),
            reaches: RefCell::new(HashMap::new()),
            lets_go: RefCell::new(HashMap::new()),
            reaches_goal: RefCell::new(HashMap::new()),
            shareable: RefCell::new(HashMap::new()),
        })
    }

    /// Every candidate node (arm, grasp, place), sorted.
    fn candidates(&self) -> Vec<Node> {
        let places: Vec<Place> = std::iter::once(Place::Start)
            .chain((0..self.handovers.len()).map(Place::Handover))
            .chain(std::iter::once(Place::Goal))
            .collect();
        let mut nodes = Vec::new();
        for arm in 0..self.arms.len() {
            for grasp in 0..self.task.grasps.len().min(self.max_grasps) {
                nodes.extend(places.iter().map(|&place| Node { arm, grasp, place }));
            }
        }
        nodes
    }

    fn pose(&self, place: Place) -> Iso3 {
        place_pose(self.task, &self.handovers, place)
    }

    fn arm(&self, node: &Node) -> Result<&ArmTests<'w>> {
        self.arms
            .get(node.arm)
            .ok_or_else(|| Error::Query(format!("no arm with index {}", node.arm)))
    }

    fn grasp(&self, node: &Node) -> Result<&'w Grasp> {
        self.task
            .grasps
            .get(node.grasp)
            .ok_or_else(|| Error::Query(format!("no grasp with index {}", node.grasp)))
    }

    /// `cache[node]`, computed by `test` the first time.
    fn cached(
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
    fn valid(&self, node: &Node) -> Result<bool> {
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
                        .target_branches_with(
                            group,
                            grasp,
                            goal,
                            hold()?,
                            Some(at_goal),
                            Branches::First,
                        )
                        .is_ok()
                }
                Place::Handover(k) => self
                    .after
                    .target_branches_with(
                        group,
                        grasp,
                        &self.handovers[k],
                        hold()?,
                        None,
                        Branches::First,
                    )
                    .is_ok(),
            })
        })
    }

    /// Whether the arm of the valid handover node `node` can reach its grasp there with a
    /// straight approach (and so receive the tool).
    fn receiver(&self, node: &Node) -> Result<bool> {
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
    fn lets_go(&self, giver: &Node) -> Result<bool> {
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
                .target_branches_with(group, grasp, pose, hold, Some(at_handover), Branches::First)
                .is_ok())
        })
    }

    /// Whether the arm of the valid node `from` (at the start or at a handover pose), once
    /// it holds the tool there, has a goal branch that no joint wall separates from it
    /// ([`crate::task::turns`]): from at least one of the configurations its straight
    /// approach to the grasp ends in, the transfer to the goal has a goal to plan to. Such a
    /// transfer would otherwise fail only after the motions before it were planned.
    fn reaches_goal(&self, from: &Node) -> Result<bool> {
        Self::cached(&self.reaches_goal, from, || {
            let arm = self.arm(from)?;
            let (group, grasp) = (arm.group, self.grasp(from)?);
            let approaches = match from.place {
                Place::Start => {
                    let start = &self.task.start;
                    let at_start =
                        built(&arm.at_start, || self.before.resting_checker(group, start))?;
                    self.before
                        .approaches(group, start, grasp, at_start, Branches::All)
                }
                Place::Handover(k) => {
                    let pose = &self.handovers[k];
                    let at_handover = built(&arm.at_handover[k], || {
                        self.after.resting_checker(group, pose)
                    })?;
                    self.after
                        .approaches(group, pose, grasp, at_handover, Branches::All)
                }
                Place::Goal => return Ok(true),
            };
            let Ok(approaches) = approaches else {
                return Ok(false);
            };
            let to_goal = ThenCarry {
                to: &self.task.goal,
                then_release: true,
                home_first: None,
            };
            Ok(approaches
                .iter()
                .filter_map(|path| path.last())
                .any(|holding| {
                    self.after
                        .carry_from(group, grasp, holding, to_goal)
                        .is_ok()
                }))
        })
    }

    /// Whether the grippers of `giver` and `receiver` keep clear of each other, both
    /// holding the tool: decided in the tool frame, once per pair of (arm, grasp).
    fn shareable(&self, giver: &Node, receiver: &Node) -> bool {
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
    fn grippers_clear(&self, giver: &Node, receiver: &Node) -> bool {
        if !self.shareable(giver, receiver) {
            return false;
        }
        let task = self.task;
        let tether = &self.world.tether;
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
    fn reaches(&self, node: &Node) -> Result<bool> {
        Self::cached(&self.reaches, node, || {
            let group = self.arm(node)?.group;
            let q = self.after.configuration();
            let target = self.world.arm_base_pose(group, q).inverse()
                * (self.pose(node.place) * self.grasp(node)?.pose);
            Ok(!group
                .ik
                .solve_all(&target, &crate::world::arm_values(q, &group.chain))?
                .is_empty())
        })
    }

    /// Whether `edge`, from a node reached by the search (or the virtual start), is an edge
    /// of the graph. A handover node's own test waits until the search leaves it (its only
    /// edge in is the transfer from the start, which checks only that its arm reaches it by
    /// IK): most handover nodes are reached but never left, when no receiver can take the
    /// tool there, and their test is the costly part of the search.
    fn exists(&self, edge: &Edge) -> Result<bool> {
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
    fn handover_nodes_found(&self) -> usize {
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
            return Err(Error::Query(format!(
                "handover pose {k} does not exist: the task has {} after θ pruning",
                tests.handovers.len()
            )));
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

/// Why the regrasp planner found no plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum NoPlanCause {
    /// No arm has a valid IK branch with a straight approach at the start for any grasp (or
    /// the task has no grasps).
    NoIkAtStart,
    /// No arm can hold the tool at the goal with a valid IK branch and a straight retreat.
    NoIkAtGoal,
    /// θ at the goal pose is above the threshold (constrained): no grasp can help.
    ThetaAtGoal,
    /// The graph has no route left from the start to the goal.
    NoRoute,
    /// Motion planning failed [`RegraspSettings::max_motion_failures`] times.
    MotionBudget,
}

impl NoPlanCause {
    /// Every cause, in the order reports list them.
    pub const ALL: [NoPlanCause; 5] = [
        NoPlanCause::NoIkAtStart,
        NoPlanCause::NoIkAtGoal,
        NoPlanCause::ThetaAtGoal,
        NoPlanCause::NoRoute,
        NoPlanCause::MotionBudget,
    ];

    /// The cause in words, for reports.
    pub fn describe(self) -> &'static str {
        match self {
            NoPlanCause::NoIkAtStart => "no IK at the start",
            NoPlanCause::NoIkAtGoal => "no IK at the goal",
            NoPlanCause::ThetaAtGoal => "θ at the goal",
            NoPlanCause::NoRoute => "no route",
            NoPlanCause::MotionBudget => "motion budget spent",
        }
    }
}

/// A task without a plan: the cause, and why in words.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NoPlan {
    /// The cause.
    pub cause: NoPlanCause,
    /// The reason in words (as [`Error::NoPlan`] carries it).
    pub why: String,
}

impl NoPlan {
    fn new(cause: NoPlanCause, why: String) -> Self {
        NoPlan { cause, why }
    }
}

/// Plans `task` with both arms and handovers where needed.
///
/// The graph's nodes and edges are tested as its search reaches them, each once, so the
/// route is a cheapest one of the graph of the valid nodes and edges
/// ([`graph::lazy_shortest_path`]).
///
/// Fails with [`Error::NoPlan`] saying why: θ above the threshold at the goal, no node at the
/// start or the goal, every handover pose pruned, or motion planning failed on named edges
/// after the allowed number of tries ([`plan_or_cause`] gives the cause as a value).
pub fn plan(
    world: &World,
    task: &Task,
    settings: &PlanSettings,
    regrasp: &RegraspSettings,
) -> Result<Plan> {
    plan_or_cause(world, task, settings, regrasp)?.map_err(|no| Error::NoPlan(no.why))
}

/// The regrasp planner of one world: plans tasks from wherever the robot is, and can bring
/// the robot to a given configuration at the end.
///
/// ```no_run
/// # fn main() -> tetherplan::Result<()> {
/// use tetherplan::regrasp::Planner;
/// let scene = tetherplan::scene::Scene::load("assets/scenes/paper.toml".as_ref())?;
/// let planner = Planner::new(&scene.world, scene.settings.clone());
/// let here = scene.world.home_configuration();
/// let plan = planner.plan(&scene.task, &here)?;
/// assert!(plan.certified);
/// # Ok(())
/// # }
/// ```
pub struct Planner<'w> {
    world: &'w World,
    settings: PlanSettings,
    regrasp: RegraspSettings,
}

impl<'w> Planner<'w> {
    /// The planner of `world` with `settings` and the default [`RegraspSettings`].
    pub fn new(world: &'w World, settings: PlanSettings) -> Self {
        Planner {
            world,
            settings,
            regrasp: RegraspSettings::default(),
        }
    }

    /// The same planner with these regrasp settings.
    pub fn with_regrasp(self, regrasp: RegraspSettings) -> Self {
        Planner { regrasp, ..self }
    }

    /// Plans `task` from the full robot configuration `start` (every joint of the robot,
    /// as [`World::home_configuration`] orders them).
    ///
    /// # Errors
    /// [`Error::Query`] when `start` has the wrong length, a value outside its joint's limits
    /// or not finite; [`Error::NoPlan`] as [`plan`].
    pub fn plan(&self, task: &Task, start: &[f64]) -> Result<Plan> {
        self.plan_or_cause(task, start, None)?
            .map_err(|no| Error::NoPlan(no.why))
    }

    /// [`Planner::plan`], then every arm moves (gripper open, the tool left at the goal) to
    /// its values in the full configuration `end`, one arm after the other.
    ///
    /// # Errors
    /// As [`Planner::plan`], for `end` as for `start`.
    pub fn plan_returning(&self, task: &Task, start: &[f64], end: &[f64]) -> Result<Plan> {
        self.plan_or_cause(task, start, Some(end))?
            .map_err(|no| Error::NoPlan(no.why))
    }

    /// [`Planner::plan`] or [`Planner::plan_returning`], with "no plan" answered as
    /// `Ok(Err(NoPlan))`, its cause typed.
    pub fn plan_or_cause(
        &self,
        task: &Task,
        start: &[f64],
        end: Option<&[f64]>,
    ) -> Result<std::result::Result<Plan, NoPlan>> {
        self.world.check_configuration(start, "start")?;
        if let Some(end) = end {
            self.world.check_configuration(end, "end")?;
        }
        search_and_follow(self.world, task, &self.settings, &self.regrasp, start, end)
    }
}

/// [`plan`], with a task that has no plan answered as `Ok(Err(NoPlan))`, its cause typed;
/// `Err` only for errors other than "no plan" (bad settings, a checker panic, ...).
pub fn plan_or_cause(
    world: &World,
    task: &Task,
    settings: &PlanSettings,
    regrasp: &RegraspSettings,
) -> Result<std::result::Result<Plan, NoPlan>> {
    search_and_follow(
        world,
        task,
        settings,
        regrasp,
        &world.home_configuration(),
        None,
    )
}

/// Searches the graph and plans the route's motions from full configuration `start`,
/// repairing failed motions; at the end, with `end`, every arm moves to its values there.
fn search_and_follow(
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
        Err(Error::NoPlan(why)) => {
            let cause = if task.grasps.is_empty() {
                NoPlanCause::NoIkAtStart
            } else {
                NoPlanCause::ThetaAtGoal
            };
            return Ok(Err(NoPlan::new(cause, why)));
        }
        Err(other) => return Err(other),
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
    if !any_valid(Place::Goal)? {
        return Ok(Err(NoPlan::new(
            NoPlanCause::NoIkAtGoal,
            format!(
                "no arm has an IK branch at the goal for any grasp that passes collision and θ{}",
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
        let cost = |edge: &Edge, base: f64| match edge {
            _ if removed.contains(edge) => None,
            Edge::Handover(a, b) => Some(
                base + regrasp.costs.handover
                    * pair_failures.get(&pair(a, b)).copied().unwrap_or(0.0),
            ),
            _ => Some(base),
        };
        let mut test_error = None;
        let route = graph::lazy_shortest_path(
            &candidates,
            |p| tests.pose(p),
            &regrasp.costs,
            cost,
            |edge| {
                tests.exists(edge).unwrap_or_else(|e| {
                    test_error.get_or_insert(e);
                    false
                })
            },
        );
        if let Some(e) = test_error {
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
            Err((edge, Error::NoPlan(why))) => {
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
fn no_route(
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

/// The motions planned so far for a task's routes, by route prefix: a route found after a
/// repair resumes after the longest prefix it shares with the routes tried before it.
/// Re-planning that prefix would give the same motions (each motion planner query is seeded
/// by the settings alone, and a prefix's motions depend only on the configuration it starts
/// from), so this saves the time and changes nothing else.
struct PlannedPrefixes<'w> {
    /// The stepper at the task's start, before any motion.
    start: Stepper<'w>,
    /// The stepper after each route prefix whose motions were planned, by that prefix and the
    /// edge after it (when there is one).
    after: HashMap<Vec<Edge>, Stepper<'w>>,
}

impl<'w> PlannedPrefixes<'w> {
    fn new(start: Stepper<'w>) -> Self {
        PlannedPrefixes {
            start,
            after: HashMap::new(),
        }
    }

    /// Plans the motions of `route` one by one, from the longest prefix already planned; on
    /// failure returns the edge whose motion failed.
    fn follow(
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
fn follow_edge<'w>(
    stepper: &mut Stepper<'w>,
    world: &'w World,
    task: &Task,
    handovers: &[Iso3],
    edge: &Edge,
    next: Option<&Edge>,
) -> std::result::Result<(), Box<(Edge, Error)>> {
    let group = |n: &Node| &world.groups[n.arm];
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
fn return_to<'w>(
    stepper: &mut Stepper<'w>,
    world: &'w World,
    task: &Task,
    route: &[Edge],
    end: Option<&[f64]>,
) -> std::result::Result<(), Box<(Edge, Error)>> {
    let (Some(end), Some(last)) = (end, route.last()) else {
        return Ok(());
    };
    for group in &world.groups {
        let target = crate::world::arm_values(end, &group.chain);
        if crate::world::arm_values(stepper.configuration(), &group.chain) != target {
            stepper
                .go_to(group, ToolAt::Free(task.goal), &target, "return to the end")
                .map_err(|e| Box::new((*last, e)))?;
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
