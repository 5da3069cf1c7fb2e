//! The physical model a plan is made in: the robot and its arms, the allowed-collision
//! matrix and collision model, the static obstacles, the tool and the balancer's cable.

pub mod builder;
mod lookup;

pub use builder::WorldBuilder;

use crate::collision::{grown_shape, Acm, CollisionModel, Obstacle};
use crate::config::{fields, ObstacleConfig};
use crate::error::{Error, Result};
use crate::grasp::{Fingers, Gripper};
use crate::math::{Iso3, Vec3};
use crate::robot::ik::{self, Ik, IkKind};
use crate::robot::JointLimits;
use crate::robot::{Chain, LinkShape, Robot};
use crate::tether::{Tether, ToolMass};
use std::sync::OnceLock;

/// How much (m) the planner's checker grows the static scene (the obstacles and the robot's
/// links that no joint moves, such as the table) and the cable: its plans clear the exact
/// geometry that the independent certifier checks by this much, so that the certifier's dense
/// re-check does not find a grazing contact between two planned states. The moving arms and
/// the tool get no margin against each other: at a handover the receiver's fingers close
/// around the tool right next to the giver's gripper.
pub const PLANNING_MARGIN: f64 = 0.005;

/// One arm (planning group): its chain, IK and home configuration.
#[derive(Debug, Clone)]
pub struct Group {
    /// Group name, for example `left_arm`.
    name: String,
    /// The chain from the arm's base link to its grasp centre (TCP) link.
    chain: Chain,
    /// Inverse kinematics of `chain`.
    ik: Ik,
    /// Home configuration (rad), one value per chain joint.
    home: Vec<f64>,
    /// Acceleration limit (rad/s² or m/s²) of each of the chain's joints.
    max_acceleration: f64,
    /// Links carried by the arm's last joint (wrist, flange, gripper, fingers, TCP): the ones
    /// that may touch the tool while this arm holds it.
    gripper_links: Vec<usize>,
    /// Links that move when this arm moves.
    moving_links: Vec<usize>,
    /// Indices in [`Robot::joints`] of the joints to update, in order, when this arm moves.
    moving_joints: Vec<usize>,
    /// The gripper's moving fingers (named in the scene or the SRDF, or found on the model);
    /// `None` when its fingers are fixed to the hand.
    fingers: Option<Fingers>,
}

impl Group {
    /// Group name, for example `left_arm`.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The chain from the arm's base link to its grasp centre (TCP) link.
    pub fn chain(&self) -> &Chain {
        &self.chain
    }

    /// Inverse kinematics of `chain`.
    pub fn ik(&self) -> &Ik {
        &self.ik
    }

    /// Home configuration (rad), one value per chain joint.
    pub fn home(&self) -> &[f64] {
        &self.home
    }

    /// Acceleration limit (rad/s² or m/s²) of each of the chain's joints.
    pub fn max_acceleration(&self) -> f64 {
        self.max_acceleration
    }

    /// Links carried by the arm's last joint (wrist, flange, gripper, fingers, TCP): the ones
    /// that may touch the tool while this arm holds it.
    pub fn gripper_links(&self) -> &[usize] {
        &self.gripper_links
    }

    /// Links that move when this arm moves.
    pub fn moving_links(&self) -> &[usize] {
        &self.moving_links
    }

    /// Indices in [`Robot::joints`] of the joints to update, in order, when this arm moves.
    pub fn moving_joints(&self) -> &[usize] {
        &self.moving_joints
    }

    /// The gripper's moving fingers (named in the scene or the SRDF, or found on the model);
    /// `None` when its fingers are fixed to the hand.
    pub fn fingers(&self) -> Option<&Fingers> {
        self.fingers.as_ref()
    }
}

impl Group {
    /// Builds the group `name` of `robot` from `base` to `tip`.
    pub fn new(
        robot: &Robot,
        name: &str,
        base: &str,
        tip: &str,
        ik_kind: IkKind,
        home: Vec<f64>,
        max_acceleration: f64,
    ) -> Result<Self> {
        let chain = Chain::new(robot, name, base, tip)?;
        if home.len() != chain.dof() {
            return Err(Error::Robot(format!(
                "group `{name}`: home has {} values but the chain has {} joints ({})",
                home.len(),
                chain.dof(),
                chain.joint_names().join(", ")
            )));
        }
        if !chain.within_limits(&home) {
            return Err(Error::Robot(format!(
                "group `{name}`: home configuration is outside the joint limits"
            )));
        }
        let ik = ik::for_chain(&chain, ik_kind)
            .map_err(|e| Error::Ik(format!("group `{name}`: {e}")))?;
        let last_joint = *chain
            .robot_joints()
            .last()
            .ok_or_else(|| Error::Robot(format!("group `{name}` has no joints")))?;
        let gripper_links = robot.links_moved_by(&[last_joint]);
        let moving_joints = robot.descendant_joints(chain.robot_joints());
        let moving_links = moving_joints
            .iter()
            .map(|&j| robot.joints()[j].child_link)
            .collect();
        Ok(Group {
            name: name.to_string(),
            chain,
            ik,
            home,
            max_acceleration,
            gripper_links,
            moving_links,
            moving_joints,
            fingers: None,
        })
    }

    /// The arm's gripper: its links' shapes in the TCP frame, fingers open.
    ///
    /// # Errors
    /// As [`Gripper::with_fingers`].
    pub fn gripper(&self, robot: &Robot) -> Result<Gripper> {
        Gripper::with_fingers(
            robot,
            self.chain.tip_link(),
            &self.gripper_links,
            self.fingers.as_ref(),
        )
    }
}

/// The tethered tool.
#[derive(Debug, Clone)]
pub struct Tool {
    /// Name, for reports.
    pub name: String,
    /// Collision shapes in the tool frame.
    pub shapes: Vec<LinkShape>,
    /// Mass and centre of mass.
    pub mass: ToolMass,
}

/// Everything physical: robot, arms, collision, obstacles, tool and cable.
#[derive(Debug, Clone)]
pub struct World {
    /// The robot.
    robot: Robot,
    /// Pose of the robot's root link in the world.
    root_pose: Iso3,
    /// The arms.
    groups: Vec<Group>,
    /// Link pairs never checked against each other.
    acm: Acm,
    /// Static obstacles besides the robot's own links, exact (as the certifier sees them).
    obstacles: Vec<Obstacle>,
    /// The planner's collision model (robot geometry, pairs, obstacles), with the static
    /// scene grown by the planning margin; always built from `obstacles`.
    collision: CollisionModel,
    /// The planning margin (m) `collision` was built with.
    planning_margin: f64,
    /// Velocity and acceleration limits of the movable joints.
    joint_limits: JointLimits,
    /// The tool.
    tool: Tool,
    /// The balancer and its cable.
    tether: Tether,
    /// The default handover positions, which depend on the robot and its arms alone:
    /// computed by [`crate::regrasp::handover::default_positions`] on first use.
    handover_positions: OnceLock<Vec<[f64; 3]>>,
}

impl World {
    /// The robot.
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    /// Pose of the robot's root link in the world.
    pub fn root_pose(&self) -> Iso3 {
        self.root_pose
    }

    /// The arms.
    pub fn groups(&self) -> &[Group] {
        &self.groups
    }

    /// The tool.
    pub fn tool(&self) -> &Tool {
        &self.tool
    }

    /// The balancer and its cable.
    pub fn tether(&self) -> &Tether {
        &self.tether
    }
}

impl World {
    /// Assembles a world from parts [`WorldBuilder`] validated; builds the planner's
    /// collision model from them, with the static scene grown by `planning_margin`.
    fn new(
        robot: Robot,
        groups: Vec<Group>,
        acm: Acm,
        obstacles: Vec<Obstacle>,
        tool: Tool,
        tether: Tether,
        planning_margin: f64,
    ) -> Result<Self> {
        let collision = planning_collision(&robot, &acm, &obstacles, planning_margin)?;
        let joint_limits = joint_limits(&robot, &groups)?;
        Ok(World {
            joint_limits,
            robot,
            root_pose: Iso3::identity(),
            groups,
            acm,
            obstacles,
            collision,
            planning_margin,
            tool,
            tether,
            handover_positions: OnceLock::new(),
        })
    }

    /// Where the default handover positions are kept once computed (they depend on the
    /// robot and its arms, which a world never changes).
    pub(crate) fn handover_positions_memo(&self) -> &OnceLock<Vec<[f64; 3]>> {
        &self.handover_positions
    }

    /// The same world with the planner's checker using `margin` (m) instead of
    /// [`PLANNING_MARGIN`]; 0 makes the checker see the exact geometry the certifier sees.
    pub fn with_planning_margin(mut self, margin: f64) -> Result<Self> {
        if !(margin.is_finite() && margin >= 0.0) {
            return Err(Error::Robot(format!(
                "planning margin {margin} m is not a finite length ≥ 0"
            )));
        }
        self.collision = planning_collision(&self.robot, &self.acm, &self.obstacles, margin)?;
        self.planning_margin = margin;
        Ok(self)
    }

    /// The same world with the balancer's cable leaving it at `anchor` (world frame, m).
    ///
    /// # Errors
    /// [`Error::Invalid`] (field `balancer.anchor`) for a coordinate that is not finite or is
    /// farther from the origin than any real set-up.
    pub fn with_anchor(mut self, anchor: Vec3) -> Result<Self> {
        fields::position("balancer.anchor", anchor.as_slice())?;
        self.tether.anchor = anchor;
        Ok(self)
    }

    /// The same world with the cable free to touch the gripper within `clearance` (m) of the
    /// tool's connection point.
    ///
    /// # Errors
    /// [`Error::Invalid`] (field `balancer.grasp_clearance`) for a negative or non-finite
    /// value.
    pub fn with_grasp_clearance(mut self, clearance: f64) -> Result<Self> {
        fields::non_negative("balancer.grasp_clearance", clearance)?;
        self.tether.grasp_clearance = clearance;
        Ok(self)
    }

    /// The same world with one more static obstacle; the planner's collision model is
    /// rebuilt with it.
    ///
    /// # Errors
    /// [`Error::Invalid`] (field `environment`) for a duplicate name or an unusable shape.
    pub fn with_obstacle(self, obstacle: ObstacleConfig) -> Result<Self> {
        self.with_obstacles([obstacle])
    }

    /// The same world with more static obstacles; the planner's collision model is rebuilt
    /// once, with all of them.
    ///
    /// # Errors
    /// [`Error::Invalid`] (field `environment`) for a duplicate name or an unusable shape.
    pub fn with_obstacles(
        mut self,
        obstacles: impl IntoIterator<Item = ObstacleConfig>,
    ) -> Result<Self> {
        for obstacle in obstacles {
            fields::shape("environment", &obstacle.shape, &obstacle.pose)?;
            if self.obstacles.iter().any(|o| o.name == obstacle.name) {
                return Err(fields::invalid(
                    "environment",
                    format!("duplicate name `{}`", obstacle.name),
                ));
            }
            self.obstacles
                .push(builder::obstacle(&obstacle, "environment")?);
        }
        self.collision = planning_collision(
            &self.robot,
            &self.acm,
            &self.obstacles,
            self.planning_margin,
        )?;
        Ok(self)
    }

    /// Link pairs never checked against each other.
    pub fn acm(&self) -> &Acm {
        &self.acm
    }

    /// The static obstacles besides the robot's own links, exact (as the certifier sees them).
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// The planner's collision model (robot geometry, pairs, obstacles), with the static
    /// scene grown by the planning margin.
    pub fn collision(&self) -> &CollisionModel {
        &self.collision
    }

    /// Velocity (the URDF's) and acceleration (the groups') limits of the movable joints, in
    /// configuration order.
    pub fn joint_limits(&self) -> &JointLimits {
        &self.joint_limits
    }

    /// How much (m) the planner's checker grows the static scene and the cable.
    pub fn planning_margin(&self) -> f64 {
        self.planning_margin
    }

    /// The cable's radius as the planner's checker sees it: grown by the planning margin.
    pub fn planning_cable_radius(&self) -> f64 {
        self.tether.cable_radius + self.planning_margin
    }

    /// The full robot configuration with every arm at home, its fingers open, other joints
    /// at 0 (clamped into their limits) and mimicking joints following their leaders.
    pub fn home_configuration(&self) -> Vec<f64> {
        let mut q: Vec<f64> = self
            .robot
            .dof_joints()
            .iter()
            .map(|&j| {
                let joint = &self.robot.joints()[j];
                0.0f64.clamp(joint.lower, joint.upper)
            })
            .collect();
        for group in &self.groups {
            set_arm(&mut q, &group.chain, &group.home);
            if let Some(f) = &group.fingers {
                f.set(&mut q, &f.open);
            }
        }
        self.robot.apply_mimics(&mut q);
        q
    }

    /// World poses of every link at full configuration `q`.
    pub fn link_poses(&self, q: &[f64]) -> Vec<Iso3> {
        let mut poses = vec![Iso3::identity(); self.robot.links().len()];
        self.robot.link_poses(q, &self.root_pose, &mut poses);
        poses
    }

    /// Pose in the world of `group`'s chain base at full configuration `q`.
    pub fn arm_base_pose(&self, group: &Group, q: &[f64]) -> Iso3 {
        self.link_poses(q)[group.chain.base_link()]
    }
}

/// The planner's collision model: the obstacles and the robot's static links grown by
/// `margin`, the moving links exact.
fn planning_collision(
    robot: &Robot,
    acm: &Acm,
    obstacles: &[Obstacle],
    margin: f64,
) -> Result<CollisionModel> {
    let grown = obstacles
        .iter()
        .map(|o| o.grown(margin))
        .collect::<Result<Vec<_>>>()?;
    let planning_robot =
        robot.with_link_shapes_replaced(&robot.static_links(), |link, shape| {
            let grown = grown_shape(&shape.shape, margin).map_err(|e| {
                Error::Robot(format!("link `{}`: {e} (the planning margin)", link.name))
            })?;
            Ok(LinkShape {
                shape: grown,
                ..shape.clone()
            })
        })?;
    CollisionModel::new_cached(&planning_robot, acm, grown)
}

/// The movable joints' limits: each joint's URDF velocity, and the smallest acceleration limit
/// of the groups it is in (none for joints no group moves).
fn joint_limits(robot: &Robot, groups: &[Group]) -> Result<JointLimits> {
    let mut acceleration = vec![f64::INFINITY; robot.dof()];
    for group in groups {
        let fingers = group.fingers.iter().flat_map(|f| f.dof_indices.iter());
        for &i in group.chain.dof_indices().iter().chain(fingers) {
            acceleration[i] = acceleration[i].min(group.max_acceleration);
        }
    }
    let velocity = robot
        .dof_joints()
        .iter()
        .map(|&j| robot.joints()[j].max_velocity)
        .collect();
    JointLimits::new(velocity, acceleration)
}

/// The arm's joint values within a full configuration.
pub fn arm_values(q: &[f64], chain: &Chain) -> Vec<f64> {
    chain.dof_indices().iter().map(|&i| q[i]).collect()
}

/// Writes the arm's joint values into a full configuration.
pub fn set_arm(q: &mut [f64], chain: &Chain, arm: &[f64]) {
    for (&i, &v) in chain.dof_indices().iter().zip(arm) {
        q[i] = v;
    }
}
