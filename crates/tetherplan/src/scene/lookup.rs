//! What a program holding a built scene asks of it by name — its arms, its joints, its
//! grasps — and the check of a full robot configuration it passes in, with errors that list
//! what there is. The Python bindings and the C++ plugin wrap a scene with these.

use crate::error::{Error, Result};
use crate::grasp::Grasp;
use crate::task::Task;
use crate::world::{Group, World};

impl World {
    /// The arms (planning group names), in the world's order.
    pub fn arm_names(&self) -> Vec<String> {
        self.groups.iter().map(|g| g.name.clone()).collect()
    }

    /// The robot's movable joint names: the order of every full configuration.
    pub fn joint_names(&self) -> Vec<String> {
        let robot = &self.robot;
        robot
            .dof_joints()
            .iter()
            .map(|&j| robot.joints()[j].name.clone())
            .collect()
    }

    /// The index in [`World::groups`] of the arm `name`.
    ///
    /// # Errors
    /// [`Error::Query`] naming the arm and listing the world's arms.
    pub fn arm_index(&self, name: &str) -> Result<usize> {
        self.groups
            .iter()
            .position(|g| g.name == name)
            .ok_or_else(|| {
                Error::Query(format!(
                    "`{name}` is not an arm of the scene; its arms: {}",
                    self.arm_names().join(", ")
                ))
            })
    }

    /// The arm `name`; errors as [`World::arm_index`].
    pub fn arm(&self, name: &str) -> Result<&Group> {
        Ok(&self.groups[self.arm_index(name)?])
    }

    /// Checks that `q` is a full robot configuration (one value per movable joint, in
    /// [`World::joint_names`] order) within the joint limits; `what` names it in the error.
    ///
    /// # Errors
    /// [`Error::Query`]: the wrong number of values, or the first joint whose value is not
    /// finite or outside its limits.
    pub fn check_configuration(&self, q: &[f64], what: &str) -> Result<()> {
        let robot = &self.robot;
        if q.len() != robot.dof() {
            return Err(Error::Query(format!(
                "the {what} configuration has {} values, the robot has {} joints",
                q.len(),
                robot.dof()
            )));
        }
        for (&j, &v) in robot.dof_joints().iter().zip(q) {
            let joint = &robot.joints()[j];
            if !v.is_finite() {
                return Err(Error::Query(format!(
                    "the {what} configuration puts joint `{}` at {v}, not a finite number",
                    joint.name
                )));
            }
            if !(v >= joint.lower && v <= joint.upper) {
                return Err(Error::Query(format!(
                    "the {what} configuration puts joint `{}` at {v}, outside [{}, {}]",
                    joint.name, joint.lower, joint.upper
                )));
            }
        }
        Ok(())
    }
}

impl Task {
    /// The candidate grasps' names, in the order the planner tries them.
    pub fn grasp_names(&self) -> Vec<String> {
        self.grasps.iter().map(|g| g.name.clone()).collect()
    }

    /// The grasp `name`.
    ///
    /// # Errors
    /// [`Error::Query`] naming the grasp and listing the task's grasps.
    pub fn grasp(&self, name: &str) -> Result<&Grasp> {
        self.grasps.iter().find(|g| g.name == name).ok_or_else(|| {
            Error::Query(format!(
                "no grasp `{name}` in the task; its grasps: {}",
                self.grasp_names().join(", ")
            ))
        })
    }
}

#[cfg(test)]
mod tests {
    use crate::scene::Scene;
    use std::path::Path;

    fn paper() -> Scene {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/scenes/paper.toml");
        Scene::load(&path).expect("the paper scene loads")
    }

    #[test]
    fn lookups_name_what_there_is() {
        let scene = paper();
        let world = &scene.world;
        assert_eq!(world.arm_names(), ["left_arm", "right_arm"]);
        assert_eq!(world.joint_names().len(), world.robot.dof());
        assert_eq!(world.arm_index("right_arm").ok(), Some(1));
        assert_eq!(
            world.arm("left_arm").map(|g| g.name.as_str()).ok(),
            Some("left_arm")
        );
        let err = world.arm("third_arm").map(|_| ()).unwrap_err().to_string();
        assert!(
            err.ends_with("`third_arm` is not an arm of the scene; its arms: left_arm, right_arm"),
            "{err}"
        );
        let names = scene.task.grasp_names();
        assert_eq!(names.first().map(String::as_str), Some("front"));
        assert!(scene.task.grasp("front_low").is_ok());
        let err = scene
            .task
            .grasp("nope")
            .map(|_| ())
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("no grasp `nope` in the task; its grasps: front, front_low"),
            "{err}"
        );
    }

    #[test]
    fn a_configuration_is_checked_for_length_finiteness_and_limits() {
        let world = paper().world;
        let mut q = world.home_configuration();
        assert!(world.check_configuration(&q, "start").is_ok());
        let short = world
            .check_configuration(&q[1..], "start")
            .unwrap_err()
            .to_string();
        assert!(
            short.contains("the start configuration has 11 values, the robot has 12 joints"),
            "{short}"
        );
        q[2] = f64::NAN;
        let nan = world
            .check_configuration(&q, "end")
            .unwrap_err()
            .to_string();
        assert!(
            nan.contains("the end configuration puts joint `")
                && nan.ends_with("at NaN, not a finite number"),
            "{nan}"
        );
        q[2] = 100.0;
        let far = world
            .check_configuration(&q, "end")
            .unwrap_err()
            .to_string();
        assert!(far.contains("at 100, outside ["), "{far}");
    }
}
