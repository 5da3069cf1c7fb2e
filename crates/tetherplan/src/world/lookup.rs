//! What a program holding a world asks of it by name — its arms, its joints — and the check
//! of a full robot configuration it passes in, with errors that list what there is. The
//! Python bindings and the C++ plugin wrap a scene with these.

use super::{Group, World};
use crate::error::{Error, Result};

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
    /// [`Error::Invalid`] naming the arm and listing the world's arms.
    pub fn arm_index(&self, name: &str) -> Result<usize> {
        self.groups
            .iter()
            .position(|g| g.name == name)
            .ok_or_else(|| {
                Error::invalid(
                    "arm",
                    format!(
                        "`{name}` is not an arm of the scene; its arms: {}",
                        self.arm_names().join(", ")
                    ),
                )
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
    /// [`Error::Invalid`]: the wrong number of values, or the first joint whose value is not
    /// finite or outside its limits.
    pub fn check_configuration(&self, q: &[f64], what: &str) -> Result<()> {
        let robot = &self.robot;
        if q.len() != robot.dof() {
            return Err(Error::invalid(
                what,
                format!(
                    "the {what} configuration has {} values, the robot has {} joints",
                    q.len(),
                    robot.dof()
                ),
            ));
        }
        for (&j, &v) in robot.dof_joints().iter().zip(q) {
            let joint = &robot.joints()[j];
            if !v.is_finite() {
                return Err(Error::invalid(
                    what,
                    format!(
                        "the {what} configuration puts joint `{}` at {v}, not a finite number",
                        joint.name
                    ),
                ));
            }
            if !(v >= joint.lower && v <= joint.upper) {
                return Err(Error::invalid(
                    what,
                    format!(
                        "the {what} configuration puts joint `{}` at {v}, outside [{}, {}]",
                        joint.name, joint.lower, joint.upper
                    ),
                ));
            }
        }
        Ok(())
    }
}
