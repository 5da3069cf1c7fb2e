//! The physical model a plan is made in: the robot and its arms, the allowed-collision
//! matrix and collision model, the static obstacles, the tool and the balancer's cable.

use crate::collision::{Acm, CollisionModel, Obstacle};
use crate::error::{Error, Result};
use crate::math::Iso3;
use crate::robot::ik::{self, Ik, IkKind};
use crate::robot::{Chain, LinkShape, Robot};
use crate::tether::{Tether, ToolMass};

/// One arm (planning group): its chain, IK and home configuration.
#[derive(Debug, Clone)]
pub struct Group {
    /// Group name, for example `left_arm`.
    pub name: String,
    /// The chain from the arm's base link to its grasp centre (TCP) link.
    pub chain: Chain,
    /// Inverse kinematics of `chain`.
    pub ik: Ik,
    /// Home configuration (rad), one value per chain joint.
    pub home: Vec<f64>,
    /// Links carried by the arm's last joint (wrist, flange, gripper, fingers, TCP): the ones
    /// that may touch the tool while this arm holds it.
    pub gripper_links: Vec<usize>,
    /// Links that move when this arm moves.
    pub moving_links: Vec<usize>,
    /// Indices in [`Robot::joints`] of the joints to update, in order, when this arm moves.
    pub moving_joints: Vec<usize>,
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
            .robot_joints
            .last()
            .ok_or_else(|| Error::Robot(format!("group `{name}` has no joints")))?;
        let gripper_links = robot.links_moved_by(&[last_joint]);
        let moving_joints = robot.descendant_joints(&chain.robot_joints);
        let moving_links = moving_joints
            .iter()
            .map(|&j| robot.joints()[j].child_link)
            .collect();
        Ok(Group {
            name: name.to_string(),
            chain,
            ik,
            home,
            gripper_links,
            moving_links,
            moving_joints,
        })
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
    pub robot: Robot,
    /// Pose of the robot's root link in the world.
    pub root_pose: Iso3,
    /// The arms.
    pub groups: Vec<Group>,
    /// Link pairs never checked against each other.
    pub acm: Acm,
    /// Static obstacles besides the robot's own links.
    pub obstacles: Vec<Obstacle>,
    /// The planner's collision model (robot geometry, pairs, obstacles).
    pub collision: CollisionModel,
    /// The tool.
    pub tool: Tool,
    /// The balancer and its cable.
    pub tether: Tether,
}

impl World {
    /// Assembles a world; builds the collision model from the parts.
    pub fn new(
        robot: Robot,
        groups: Vec<Group>,
        acm: Acm,
        obstacles: Vec<Obstacle>,
        tool: Tool,
        tether: Tether,
    ) -> Result<Self> {
        let collision = CollisionModel::new(&robot, &acm, obstacles.clone())?;
        Ok(World {
            robot,
            root_pose: Iso3::identity(),
            groups,
            acm,
            obstacles,
            collision,
            tool,
            tether,
        })
    }

    /// The group called `name`.
    pub fn group(&self, name: &str) -> Option<&Group> {
        self.groups.iter().find(|g| g.name == name)
    }

    /// The full robot configuration with every arm at home and other joints at 0 (clamped
    /// into their limits).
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
        }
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
        self.link_poses(q)[group.chain.base_link]
    }
}

/// The arm's joint values within a full configuration.
pub fn arm_values(q: &[f64], chain: &Chain) -> Vec<f64> {
    chain.dof_indices.iter().map(|&i| q[i]).collect()
}

/// Writes the arm's joint values into a full configuration.
pub fn set_arm(q: &mut [f64], chain: &Chain, arm: &[f64]) {
    for (&i, &v) in chain.dof_indices.iter().zip(arm) {
        q[i] = v;
    }
}
