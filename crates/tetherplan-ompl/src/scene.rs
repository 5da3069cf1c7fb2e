//! The scene behind `tetherplan::Scene`: a scene file loaded and built, and what a C++
//! program needs of it to set up an OMPL query (arms, joint bounds, home, the task's poses
//! and grasps, IK).

use crate::ffi::Pose;
use nalgebra::{Quaternion, Translation3};
use std::sync::Arc;
use tetherplan::error::{Error, Result};
use tetherplan::math::{Iso3, UnitQuat};
use tetherplan::scene::Scene;
use tetherplan::world::Group;

/// A loaded scene, shared with the validity checkers made from it.
pub struct SceneHandle {
    pub(crate) scene: Arc<Scene>,
}

/// Reads, validates and builds the scene file at `path`.
pub fn load_scene(path: &str) -> Result<Box<SceneHandle>> {
    Ok(Box::new(SceneHandle {
        scene: Arc::new(Scene::load(path.as_ref())?),
    }))
}

/// `a` then `b`: the pose `b`, given in the frame `a`, in the frame `a` is given in.
pub fn compose(a: &Pose, b: &Pose) -> Result<Pose> {
    Ok(pose(&(iso(a)? * iso(b)?)))
}

/// The pose as an isometry; the quaternion is normalized (it must not be zero).
pub(crate) fn iso(pose: &Pose) -> Result<Iso3> {
    let [x, y, z, w] = pose.quaternion_xyzw;
    let values = pose.position.iter().chain(&pose.quaternion_xyzw);
    let norm = (x * x + y * y + z * z + w * w).sqrt();
    if values.into_iter().any(|v| !v.is_finite()) || norm < 1e-9 {
        return Err(Error::Query(format!(
            "pose {:?} {:?}: the position must be finite and the quaternion (x, y, z, w) finite and not zero",
            pose.position, pose.quaternion_xyzw
        )));
    }
    let [px, py, pz] = pose.position;
    Ok(Iso3::from_parts(
        Translation3::new(px, py, pz),
        UnitQuat::from_quaternion(Quaternion::new(w, x, y, z)),
    ))
}

/// The isometry as a pose.
pub(crate) fn pose(iso: &Iso3) -> Pose {
    let t = iso.translation.vector;
    let q = iso.rotation.quaternion().coords;
    Pose {
        position: [t.x, t.y, t.z],
        quaternion_xyzw: [q.x, q.y, q.z, q.w],
    }
}

impl SceneHandle {
    /// The arm `name`, or an error listing the arms.
    fn group(&self, name: &str) -> Result<&Group> {
        self.scene.world.arm(name)
    }

    /// A full robot configuration (one value per robot joint, within the joint limits),
    /// checked.
    pub(crate) fn robot_configuration<'q>(&self, robot_q: &'q [f64]) -> Result<&'q [f64]> {
        self.scene.world.check_configuration(robot_q, "robot")?;
        Ok(robot_q)
    }

    /// The arms (planning group names).
    pub fn arms(&self) -> Vec<String> {
        self.scene.world.arm_names()
    }

    /// The robot's movable joints, the order of a full configuration.
    pub fn joint_names(&self) -> Vec<String> {
        self.scene.world.joint_names()
    }

    /// Every arm at home: a full configuration.
    pub fn home(&self) -> Vec<f64> {
        self.scene.world.home_configuration()
    }

    /// The tool's pose (world) at the start of the scene's task.
    pub fn tool_start(&self) -> Pose {
        pose(&self.scene.task.start)
    }

    /// The tool's goal pose (world) of the scene's task.
    pub fn goal(&self) -> Pose {
        pose(&self.scene.task.goal)
    }

    /// The task's grasps, in the order the planner tries them.
    pub fn grasp_names(&self) -> Vec<String> {
        self.scene.task.grasp_names()
    }

    /// The grasp `name`: the TCP pose in the tool frame.
    pub fn grasp(&self, name: &str) -> Result<Pose> {
        Ok(pose(&self.scene.task.grasp(name)?.pose))
    }

    /// The cable's bending threshold θ (degrees).
    pub fn threshold_deg(&self) -> f64 {
        self.scene.world.tether().threshold.to_degrees()
    }

    /// The arm's number of joints.
    pub fn arm_dof(&self, arm: &str) -> Result<usize> {
        Ok(self.group(arm)?.chain().dof())
    }

    /// The arm's lower joint limits (rad).
    pub fn arm_lower(&self, arm: &str) -> Result<Vec<f64>> {
        Ok(self.group(arm)?.chain().lower().to_vec())
    }

    /// The arm's upper joint limits (rad).
    pub fn arm_upper(&self, arm: &str) -> Result<Vec<f64>> {
        Ok(self.group(arm)?.chain().upper().to_vec())
    }

    /// The arm's joint values within the full configuration `robot_q`.
    pub fn arm_values(&self, arm: &str, robot_q: &[f64]) -> Result<Vec<f64>> {
        let group = self.group(arm)?;
        let robot_q = self.robot_configuration(robot_q)?;
        Ok(tetherplan::world::arm_values(robot_q, group.chain()))
    }

    /// Every IK branch (within the joint limits) that puts the arm's TCP at `tcp` (world),
    /// with the rest of the robot at `robot_q`, nearest to the arm's values in `robot_q`
    /// first; row by row (each row one value per arm joint). Empty when out of reach.
    pub fn ik(&self, arm: &str, robot_q: &[f64], tcp: &Pose) -> Result<Vec<f64>> {
        let group = self.group(arm)?;
        let robot_q = self.robot_configuration(robot_q)?;
        let world = &self.scene.world;
        let base = world.arm_base_pose(group, robot_q);
        let target = base.inverse() * iso(tcp)?;
        let reference = tetherplan::world::arm_values(robot_q, group.chain());
        Ok(group.ik().solve_all(&target, &reference)?.concat())
    }
}
