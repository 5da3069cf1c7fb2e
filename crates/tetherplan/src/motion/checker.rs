//! The planner's state validity checker for one arm motion: joint limits are OMPL's bounds;
//! this checks collisions, the tool, the cable and θ, on the planning hot path.
//!
//! A checker is built once per motion: the other arm's configuration, the static link
//! poses, the self-collision pairs that can change and the links to test against the tool
//! and the cable are all fixed then, so a state check only updates the moving arm's link
//! poses and runs the prebuilt tests. Per-thread scratch memory makes it `Send + Sync`
//! without locks.
//!
//! A batch of states ([`StateValidity::check_batch`]) first goes through the motion's
//! sphere [`Screen`], four states at once in `f64x4` lanes, built on the first batch: the
//! covering balls clear most tests, decide θ far from its bound, and prove many contacts with
//! bodies in closed form (the table, the torso's boxes). Only the tests the screen did not
//! clear run exactly, in the exact check's order, on the link poses
//! [`Robot::update_link_poses`] gives; a state the screen clears entirely, or proves invalid,
//! needs no exact test. The answers are those of the exact check alone, since a test the
//! screen clears would have found no contact there, and one it proves in contact would have
//! found one (see [`crate::collision::screen`]). One state at a time
//! ([`ArmChecker::check`]) runs the exact check alone: on the bundled scene it was faster than
//! the screen for one state (the validity bench, 2026-12-24), and a checker that never sees a
//! batch never builds a screen.
//!
//! [`Robot::update_link_poses`]: crate::robot::Robot::update_link_poses

use super::interpolate::spread_order;
use super::planner::StateValidity;
use crate::collision::screen::{
    ConeAxis, Lanes, Pair, Place, Screen, ScreenCable, ScreenCone, ScreenScratch, ScreenSetup,
};
use crate::collision::{CheckScratch, Contact, LinkMask, MovingShape, PreparedCheck};
use crate::config::ReferenceDirection;
use crate::error::{Error, Result};
use crate::math::{Iso3, Point3, Vec3};
use crate::robot::JointKind;
use crate::world::{set_arm, Group, World};
use parry3d_f64::query;
use parry3d_f64::query::PointQuery;
use parry3d_f64::shape::{Segment, SharedShape};
use std::cell::RefCell;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::OnceLock;
use wide::f64x4;

/// Where the tool is while the arm moves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Carry {
    /// The tool rests at this world pose; the gripper is open.
    Resting(Iso3),
    /// The moving arm holds the tool with this grasp (TCP pose in the tool frame).
    Held(Iso3),
    /// Another arm holds the tool still at `pose` (a handover): the moving arm's gripper is
    /// open, and the holder's gripper may touch the tool.
    HeldByOther {
        /// The tool's world pose.
        pose: Iso3,
        /// Index in [`World::groups`] of the arm that holds it.
        holder: usize,
    },
    /// There is no tool: neither it nor its cable is an obstacle, and θ does not apply.
    Absent,
}

impl Carry {
    /// The tool's pose when it does not move with the arm.
    fn still_pose(&self) -> Option<Iso3> {
        match *self {
            Carry::Resting(pose) | Carry::HeldByOther { pose, .. } => Some(pose),
            Carry::Held(_) | Carry::Absent => None,
        }
    }
}

/// Which part of the cable is an obstacle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CableRule {
    /// The cable is not checked (the unconstrained baseline).
    Ignore,
    /// The whole cable, anchor to connection point: before the tool is grasped.
    Whole,
    /// The cable except [`crate::tether::Tether::grasp_clearance`] next to the connection
    /// point: once the tool has been grasped (no entanglement).
    AfterGrasp,
}

/// What one motion checks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotionSpec {
    /// The tool during the motion.
    pub carry: Carry,
    /// The cable as an obstacle.
    pub cable: CableRule,
    /// Whether θ must stay within the threshold (only meaningful while the tool is held).
    pub check_theta: bool,
}

/// States [`ArmChecker::first_rejected`] checks together: two runs of the screen's lanes.
const SPREAD_BATCH: usize = 8;

/// The validity checker of one motion of one arm.
pub struct ArmChecker<'w> {
    world: &'w World,
    group: &'w Group,
    spec: MotionSpec,
    base_q: Vec<f64>,
    base_poses: Vec<Iso3>,
    robot_check: PreparedCheck,
    tool_shape: MovingShape,
    /// Links tested against the tool.
    tool_links: Vec<usize>,
    /// Links tested against the cable.
    cable_links: Vec<usize>,
    /// Set when something that does not move already collides: no state is valid.
    static_contact: Option<String>,
    /// The tool's pose in the TCP frame (the grasp's inverse), when the moving arm holds it.
    tool_in_tcp: Iso3,
    /// The sphere screen of every test below, in their order, built on the first batch.
    screen: OnceLock<Screen>,
    /// Index of the first test of the tool against `tool_links` (after the robot's tests).
    tool_tests: usize,
    /// Index of the first test of the held tool against the obstacles.
    obstacle_tests: usize,
    /// Index of the first test of the cable against `cable_links`.
    cable_tests: usize,
    id: u64,
}

struct Scratch {
    owner: u64,
    q: Vec<f64>,
    poses: Vec<Iso3>,
    collision: CheckScratch,
    /// Per test, the lanes the screen did not clear.
    unclear: Vec<u8>,
    one: ScreenScratch<f64>,
    four: ScreenScratch<f64x4>,
    lanes: Vec<f64x4>,
}

thread_local! {
    static SCRATCH: RefCell<Scratch> = RefCell::new(Scratch {
        owner: u64::MAX,
        q: Vec::new(),
        poses: Vec::new(),
        collision: CheckScratch::default(),
        unclear: Vec::new(),
        one: ScreenScratch::default(),
        four: ScreenScratch::default(),
        lanes: Vec::new(),
    });
}

static NEXT_ID: AtomicU64 = AtomicU64::new(0);

impl<'w> ArmChecker<'w> {
    /// The checker of a motion of `group` with every other joint at `full_q`.
    pub fn new(
        world: &'w World,
        group: &'w Group,
        full_q: &[f64],
        spec: MotionSpec,
    ) -> Result<Self> {
        if full_q.len() != world.robot().dof() {
            return Err(Error::invalid(
                "configuration",
                format!(
                    "configuration has {} values, the robot has {} joints",
                    full_q.len(),
                    world.robot().dof()
                ),
            ));
        }
        let links = world.robot().links().len();
        let moving = LinkMask::from_links(links, group.moving_links());
        let base_poses = world.link_poses(full_q);
        let robot_check = world.collision().prepare_at(&moving, &base_poses);
        let with_geometry = |l: &usize| world.collision().has_geometry(*l);
        let mut tool_links: Vec<usize> = match spec.carry {
            Carry::Resting(_) | Carry::HeldByOther { .. } => group
                .moving_links()
                .iter()
                .copied()
                .filter(with_geometry)
                .collect(),
            Carry::Held(_) => (0..links)
                .filter(|l| with_geometry(l) && !group.gripper_links().contains(l))
                .collect(),
            Carry::Absent => Vec::new(),
        };
        let mut cable_links: Vec<usize> = match (spec.cable, spec.carry) {
            (CableRule::Ignore, _) | (_, Carry::Absent) => Vec::new(),
            (_, Carry::Resting(_) | Carry::HeldByOther { .. }) => group
                .moving_links()
                .iter()
                .copied()
                .filter(with_geometry)
                .collect(),
            (_, Carry::Held(_)) => (0..links).filter(with_geometry).collect(),
        };
        let shapes: Vec<(Iso3, SharedShape)> = world
            .tool()
            .shapes
            .iter()
            .map(|s| (s.origin, s.shape.clone()))
            .collect();
        let tool_shape = MovingShape::new(SharedShape::compound(shapes));
        if let (Carry::Resting(pose) | Carry::HeldByOther { pose, .. }, Some((centre, reach))) =
            (spec.carry, reach_ball(world, group, &base_poses))
        {
            // The tool stays put: links that can never reach it or its cable are not tested.
            let (tool_centre, tool_radius) = tool_shape.bounding_sphere();
            if (pose * tool_centre - centre).norm() > reach + tool_radius {
                tool_links.clear();
            }
            if let Some((a, b)) = cable_segment(world, spec.cable, &pose) {
                let d = Segment::new(a, b).distance_to_local_point(&centre, true);
                if d > reach + world.planning_cable_radius() {
                    cable_links.clear();
                }
            }
        }
        let tool_in_tcp = match spec.carry {
            Carry::Held(grasp) => grasp.inverse(),
            _ => Iso3::identity(),
        };
        let held = matches!(spec.carry, Carry::Held(_));
        let tool_tests = robot_check.test_count();
        let obstacle_tests = tool_tests + tool_links.len();
        let cable_tests = obstacle_tests
            + if held {
                world.collision().obstacles().len()
            } else {
                0
            };
        let mut checker = ArmChecker {
            world,
            group,
            spec,
            base_q: full_q.to_vec(),
            base_poses,
            robot_check,
            tool_shape,
            tool_links,
            cable_links,
            static_contact: None,
            tool_in_tcp,
            screen: OnceLock::new(),
            tool_tests,
            obstacle_tests,
            cable_tests,
            id: NEXT_ID.fetch_add(1, Ordering::Relaxed),
        };
        checker.static_contact = checker.static_contacts(&moving);
        Ok(checker)
    }

    /// Why no state can be valid, when something that does not move in this motion already
    /// collides (for example the resting tool with the other arm).
    pub fn static_contact(&self) -> Option<&str> {
        self.static_contact.as_deref()
    }

    fn static_contacts(&self, moving: &LinkMask) -> Option<String> {
        let tool_pose = self.spec.carry.still_pose()?;
        let world = self.world;
        let still: Vec<usize> = (0..world.robot().links().len())
            .filter(|&l| !moving.contains(l) && world.collision().has_geometry(l))
            .collect();
        let holder_gripper: &[usize] = match self.spec.carry {
            Carry::HeldByOther { holder, .. } => world
                .groups()
                .get(holder)
                .map_or(&[], |g| g.gripper_links()),
            _ => &[],
        };
        let touchable: Vec<usize> = still
            .iter()
            .copied()
            .filter(|l| !holder_gripper.contains(l))
            .collect();
        if let Some(l) = world.collision().shape_collision(
            &self.base_poses,
            &touchable,
            &self.tool_shape,
            &tool_pose,
        ) {
            return Some(format!(
                "the resting tool hits {}",
                world.robot().links()[l].name
            ));
        }
        if self.spec.cable != CableRule::Ignore {
            if let Some((a, b)) = self.cable_segment(&tool_pose) {
                if let Some(l) = world.collision().capsule_collision(
                    &self.base_poses,
                    &still,
                    a,
                    b,
                    world.planning_cable_radius(),
                ) {
                    return Some(format!(
                        "{} touches the cable",
                        world.robot().links()[l].name
                    ));
                }
            }
        }
        None
    }

    fn cable_segment(&self, tool_pose: &Iso3) -> Option<(Point3, Point3)> {
        cable_segment(self.world, self.spec.cable, tool_pose)
    }

    /// Checks the arm configuration `arm_q` (one value per chain joint) by the exact tests.
    pub fn check(&self, arm_q: &[f64]) -> bool {
        self.rejection(arm_q).is_none()
    }

    /// The motion's sphere screen, built on first use.
    fn screen(&self) -> &Screen {
        self.screen.get_or_init(|| {
            screen_of(
                self.world,
                self.group,
                &self.base_q,
                &self.base_poses,
                &self.spec,
                &self.robot_check,
                (&self.tool_shape, &self.tool_in_tcp),
                &self.tool_links,
                &self.cable_links,
            )
        })
    }

    /// The index of the first of `states` (arm configurations) in spread order
    /// ([`spread_order`]: the two ends, then ever finer halvings) that the check rejects;
    /// `None` when every one is valid. They are checked [`SPREAD_BATCH`] at a time
    /// ([`ArmChecker::check_many`]) in that order, so an invalid state in the middle of a
    /// long motion is met about as early as one at a time.
    pub fn first_rejected(&self, states: &[Vec<f64>]) -> Option<usize> {
        let order: Vec<usize> = spread_order(states.len()).collect();
        let mut values = Vec::new();
        let mut valid = Vec::new();
        order.chunks(SPREAD_BATCH).find_map(|chunk| {
            values.clear();
            values.extend(chunk.iter().flat_map(|&i| states[i].iter().copied()));
            valid.clear();
            valid.resize(chunk.len(), false);
            self.check_many(&values, &mut valid);
            chunk
                .iter()
                .zip(&valid)
                .find(|(_, &ok)| !ok)
                .map(|(&i, _)| i)
        })
    }

    /// Checks the `valid.len()` configurations in `states` (`states.len() / valid.len()`
    /// values each), four at a time in the screen's SIMD lanes: the same answers as
    /// [`ArmChecker::check`].
    pub fn check_many(&self, states: &[f64], valid: &mut [bool]) {
        if valid.is_empty() {
            return;
        }
        let dof = states.len() / valid.len();
        if self.static_contact.is_some() || dof != self.group.chain().dof() {
            valid.fill(false);
            return;
        }
        if dof == 0 {
            valid.fill(self.check(&[]));
            return;
        }
        let screen = self.screen();
        SCRATCH.with(|cell| {
            let mut scratch = cell.borrow_mut();
            let scratch = self.own(&mut scratch);
            scratch.unclear.resize(screen.test_count(), 0);
            for (start, chunk) in (0..valid.len()).step_by(4).zip(valid.chunks_mut(4)) {
                let n = chunk.len();
                let state = |i: usize| &states[(start + i.min(n - 1)) * dof..][..dof];
                scratch.lanes.clear();
                scratch
                    .lanes
                    .extend((0..dof).map(|k| <f64x4 as Lanes>::from_fn(|i| state(i)[k])));
                let active = ((1u16 << n) - 1) as u8;
                let screened = screen.run(
                    &scratch.lanes,
                    active,
                    &mut scratch.four,
                    &mut scratch.unclear,
                );
                for (i, v) in chunk.iter_mut().enumerate() {
                    let bit = 1 << i;
                    *v = (screened.cone_fails | screened.contact) & bit == 0
                        && (screened.unclear & bit == 0 || self.exact(state(i), scratch, i));
                }
            }
        });
    }

    /// Whether the sphere screen alone decides `arm_q`, no exact test needed: it clears
    /// every test (and θ), puts θ out of bounds, or proves a contact. For measures of the
    /// screen's reach.
    pub fn screened(&self, arm_q: &[f64]) -> bool {
        if self.static_contact.is_some() || arm_q.len() != self.group.chain().dof() {
            return false;
        }
        let screen = self.screen();
        SCRATCH.with(|cell| {
            let mut scratch = cell.borrow_mut();
            let scratch = self.own(&mut scratch);
            scratch.unclear.resize(screen.test_count(), 0);
            let screened = screen.run(arm_q, 1, &mut scratch.one, &mut scratch.unclear);
            screened.cone_fails != 0 || screened.contact != 0 || screened.unclear == 0
        })
    }

    /// The thread's scratch, set up for this checker.
    fn own<'s>(&self, scratch: &'s mut Scratch) -> &'s mut Scratch {
        if scratch.owner != self.id {
            scratch.q.clone_from(&self.base_q);
            scratch.poses.clone_from(&self.base_poses);
            scratch.unclear.clear();
            scratch.owner = self.id;
        }
        scratch
    }

    /// The exact tests of `arm_q` that the screen left unclear in lane `lane`.
    fn exact(&self, arm_q: &[f64], scratch: &mut Scratch, lane: usize) -> bool {
        set_arm(&mut scratch.q, self.group.chain(), arm_q);
        self.world.robot().update_link_poses(
            &scratch.q,
            self.group.moving_joints(),
            &mut scratch.poses,
        );
        let unclear = &scratch.unclear;
        self.state_rejection(&scratch.poses, &mut scratch.collision, |t| {
            unclear[t] >> lane & 1 == 0
        })
        .is_none()
    }

    /// Why `arm_q` is invalid, in words (`None` when it is valid): for failure reports.
    pub fn explain(&self, arm_q: &[f64]) -> Option<String> {
        let names = |l: usize| self.world.robot().links()[l].name.as_str();
        Some(match self.rejection(arm_q)? {
            Rejection::Static => self.static_contact.clone().unwrap_or_default(),
            Rejection::Dimension => format!(
                "{} values for {} joints",
                arm_q.len(),
                self.group.chain().dof()
            ),
            Rejection::Theta => {
                format!("θ above {:.1}°", self.world.tether().threshold.to_degrees())
            }
            Rejection::Robot(contact) => self.world.collision().describe(&contact),
            Rejection::Tool(l) => format!("the tool hits {}", names(l)),
            Rejection::ToolObstacle(name) => format!("the tool hits {name}"),
            Rejection::Cable(l) => format!("{} touches the cable", names(l)),
        })
    }

    /// Why `arm_q` is invalid by the exact check alone, every test run (no screen).
    fn rejection(&self, arm_q: &[f64]) -> Option<Rejection> {
        if self.static_contact.is_some() {
            return Some(Rejection::Static);
        }
        if arm_q.len() != self.group.chain().dof() {
            return Some(Rejection::Dimension);
        }
        SCRATCH.with(|cell| {
            let mut scratch = cell.borrow_mut();
            let scratch = self.own(&mut scratch);
            set_arm(&mut scratch.q, self.group.chain(), arm_q);
            self.world.robot().update_link_poses(
                &scratch.q,
                self.group.moving_joints(),
                &mut scratch.poses,
            );
            self.state_rejection(&scratch.poses, &mut scratch.collision, |_| false)
        })
    }

    /// The first rejection of the exact check at link poses `poses`, without the tests for
    /// which `skip` (given the test's index in the screen's order) is true. θ is always
    /// tested.
    fn state_rejection(
        &self,
        poses: &[Iso3],
        scratch: &mut CheckScratch,
        skip: impl Fn(usize) -> bool,
    ) -> Option<Rejection> {
        let world = self.world;
        let held = matches!(self.spec.carry, Carry::Held(_));
        let tool_pose = match self.spec.carry {
            Carry::Held(_) => poses[self.group.chain().tip_link()] * self.tool_in_tcp,
            Carry::Resting(pose) | Carry::HeldByOther { pose, .. } => pose,
            Carry::Absent => {
                return self
                    .robot_check
                    .check_where(poses, scratch, skip)
                    .map(Rejection::Robot)
            }
        };
        if self.spec.check_theta && held && !world.tether().within_threshold(&tool_pose) {
            return Some(Rejection::Theta);
        }
        if let Some(contact) = self.robot_check.check_where(poses, scratch, &skip) {
            return Some(Rejection::Robot(contact));
        }
        let collision = world.collision();
        for (k, &l) in self.tool_links.iter().enumerate() {
            if !skip(self.tool_tests + k)
                && collision
                    .shape_collision(poses, &[l], &self.tool_shape, &tool_pose)
                    .is_some()
            {
                return Some(Rejection::Tool(l));
            }
        }
        if held {
            let shape = self.tool_shape.shape();
            let hit = collision.obstacles().enumerate().find(|(o, obstacle)| {
                !skip(self.obstacle_tests + o)
                    && query::intersection_test(
                        &tool_pose,
                        &**shape,
                        &obstacle.pose,
                        &*obstacle.shape,
                    )
                    .unwrap_or(true)
            });
            if let Some((_, obstacle)) = hit {
                return Some(Rejection::ToolObstacle(obstacle.name.clone()));
            }
        }
        let (a, b) = self.cable_segment(&tool_pose)?;
        let radius = world.planning_cable_radius();
        self.cable_links
            .iter()
            .enumerate()
            .find(|&(k, &l)| {
                !skip(self.cable_tests + k)
                    && collision
                        .capsule_collision(poses, &[l], a, b, radius)
                        .is_some()
            })
            .map(|(_, &l)| Rejection::Cable(l))
    }
}

/// The part of the cable that `rule` tests, with the tool at `tool_pose`.
fn cable_segment(world: &World, rule: CableRule, tool_pose: &Iso3) -> Option<(Point3, Point3)> {
    match rule {
        CableRule::Ignore => None,
        CableRule::Whole => Some(world.tether().cable_segment(tool_pose)),
        CableRule::AfterGrasp => world.tether().cable_segment_after_grasp(tool_pose),
    }
}

/// A ball, in the world, that holds the geometry of every link `group` moves in any of its
/// configurations, with the links it does not move at `base_poses`: centred on the origin of
/// the group's first joint (which its motion leaves in place), of radius the longest chain of
/// joint offsets and prismatic travels from there to a link, plus the link's bounding
/// sphere. `None` when a prismatic joint's travel is infinite.
fn reach_ball(world: &World, group: &Group, base_poses: &[Iso3]) -> Option<(Point3, f64)> {
    let joints = world.robot().joints();
    let first = *group.chain().robot_joints().first()?;
    // How far each moving link's frame origin can be from the first joint's origin; the
    // moving joints come parents first.
    let mut frame_reach = vec![0.0; world.robot().links().len()];
    let mut radius: f64 = 0.0;
    for &j in group.moving_joints() {
        let joint = &joints[j];
        let travel = match joint.kind {
            JointKind::Prismatic => {
                Some(joint.lower.abs().max(joint.upper.abs())).filter(|t| t.is_finite())?
            }
            _ => 0.0,
        };
        let offset = if j == first {
            0.0
        } else {
            frame_reach[joint.parent_link] + joint.origin.translation.vector.norm()
        };
        frame_reach[joint.child_link] = offset + travel;
        if let Some((centre, r)) = world.collision().bounding_sphere(joint.child_link) {
            radius = radius.max(frame_reach[joint.child_link] + centre.coords.norm() + r);
        }
    }
    let joint = &joints[first];
    let centre = base_poses[joint.parent_link] * Point3::from(joint.origin.translation.vector);
    Some((centre, radius * (1.0 + 1e-9) + 1e-9))
}

/// Why a state is invalid.
enum Rejection {
    Static,
    Dimension,
    Theta,
    Robot(Contact),
    Tool(usize),
    ToolObstacle(String),
    Cable(usize),
}

impl StateValidity for ArmChecker<'_> {
    fn is_valid(&self, q: &[f64]) -> bool {
        self.check(q)
    }

    fn check_batch(&self, states: &[f64], valid: &mut [bool]) {
        self.check_many(states, valid);
    }
}

/// The sphere screen of a checker's tests, in the order [`ArmChecker::state_rejection`] runs
/// them: the robot's ([`PreparedCheck::tests`]), the tool against `tool_links`, the held
/// tool against each obstacle, the cable against `cable_links`; with the cone of θ when the
/// moving arm holds the tool and θ is checked.
#[allow(clippy::too_many_arguments)]
fn screen_of(
    world: &World,
    group: &Group,
    full_q: &[f64],
    base_poses: &[Iso3],
    spec: &MotionSpec,
    robot_check: &PreparedCheck,
    (tool_shape, tool_in_tcp): (&MovingShape, &Iso3),
    tool_links: &[usize],
    cable_links: &[usize],
) -> Screen {
    let tip = group.chain().tip_link();
    let tether = world.tether();
    let radius = world.planning_cable_radius();
    let held = matches!(spec.carry, Carry::Held(_));
    let tool = match spec.carry {
        Carry::Resting(pose) | Carry::HeldByOther { pose, .. } => {
            Some((tool_shape, Place::World(pose)))
        }
        Carry::Held(_) => Some((tool_shape, Place::Link(tip, *tool_in_tcp))),
        Carry::Absent => None,
    };
    let connection = tool_in_tcp * Point3::from(tether.connection_point);
    let cable = match (spec.carry, spec.cable) {
        (Carry::Absent, _) | (_, CableRule::Ignore) => None,
        (Carry::Held(_), rule) => Some(ScreenCable::Moving {
            link: tip,
            anchor: Point3::from(tether.anchor),
            end: connection,
            clearance: (rule == CableRule::AfterGrasp).then_some(tether.grasp_clearance),
            radius,
        }),
        (Carry::Resting(pose) | Carry::HeldByOther { pose, .. }, rule) => {
            cable_segment(world, rule, &pose).map(|(a, b)| ScreenCable::Still { a, b, radius })
        }
    };
    let cone = (held && spec.check_theta).then(|| ScreenCone {
        link: tip,
        vector: tool_in_tcp.rotation * tether.connection_point,
        axis: match tether.reference {
            ReferenceDirection::WorldZ => ConeAxis::World(Vec3::z()),
            ReferenceDirection::Cable => ConeAxis::Towards {
                target: Point3::from(tether.anchor),
                from: connection,
            },
        },
        cos: tether.threshold.cos(),
    });
    let mut pairs: Vec<Pair> = robot_check
        .tests()
        .into_iter()
        .map(|contact| match contact {
            Contact::Obstacle { link, obstacle } => Pair::LinkObstacle { link, obstacle },
            Contact::SelfCollision { a, b } => Pair::Links(a, b),
        })
        .collect();
    pairs.extend(tool_links.iter().map(|&l| Pair::LinkTool(l)));
    if held {
        pairs.extend((0..world.collision().obstacles().len()).map(Pair::ToolObstacle));
    }
    pairs.extend(cable_links.iter().map(|&l| Pair::LinkCable(l)));
    let setup = ScreenSetup {
        robot: world.robot(),
        moving_joints: group.moving_joints(),
        inputs: group.chain().dof_indices(),
        full_q,
        poses: base_poses,
        tool,
        cable,
        cone,
    };
    Screen::new(world.collision(), &setup, &pairs)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::load_scene;
    use crate::world::WorldBuilder;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;
    use std::path::Path;

    /// In random configurations of each arm, every moving link's bounding sphere lies in the
    /// arm's reach ball.
    #[test]
    fn the_reach_ball_holds_every_moving_link() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/scenes/paper.toml");
        let config = load_scene(&path).expect("the paper scene parses");
        let world = &WorldBuilder::from_config(&config)
            .build()
            .expect("the paper world builds");
        let home = world.home_configuration();
        let base = world.link_poses(&home);
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for group in world.groups() {
            let (centre, reach) = reach_ball(world, group, &base).expect("revolute arms");
            let mut farthest: f64 = 0.0;
            for _ in 0..2000 {
                let mut q = home.clone();
                let arm: Vec<f64> = (0..group.chain().dof())
                    .map(|k| rng.random_range(group.chain().lower()[k]..=group.chain().upper()[k]))
                    .collect();
                set_arm(&mut q, group.chain(), &arm);
                let poses = world.link_poses(&q);
                for &l in group.moving_links() {
                    if let Some((c, r)) = world.collision().bounding_sphere(l) {
                        let d = (poses[l] * c - centre).norm() + r;
                        assert!(d <= reach, "{}: {d} > {reach}", group.name());
                        farthest = farthest.max(d);
                    }
                }
            }
            // Tight enough to be of use: a stretched arm comes near it.
            assert!(
                farthest > 0.8 * reach,
                "{}: {farthest} of {reach}",
                group.name()
            );
        }
    }
}
