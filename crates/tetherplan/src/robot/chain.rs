//! Serial kinematic chains (planning groups): forward kinematics and the geometric Jacobian.

use super::model::{JointKind, Robot};
use crate::error::{Error, Result};
use crate::math::{Iso3, UnitQuat, UnitVec3};
use nalgebra::{Matrix6xX, Translation3, Vector6};

/// One movable joint of a [`Chain`].
#[derive(Debug, Clone)]
pub struct ChainJoint {
    /// Joint name.
    pub name: String,
    /// Fixed transform from the previous movable joint's moved frame (or the chain base) to
    /// this joint's frame; fixed joints in between are folded in.
    pub origin: Iso3,
    /// Motion axis in this joint's frame.
    pub axis: UnitVec3,
    /// `true` for prismatic joints, `false` for revolute ones.
    pub prismatic: bool,
}

/// A serial chain of a robot from a base link to a tip link.
#[derive(Debug, Clone)]
pub struct Chain {
    /// Group name (for example `left_arm`).
    name: String,
    /// Index of the base link in the robot.
    base_link: usize,
    /// Index of the tip link in the robot.
    tip_link: usize,
    /// Movable joints from base to tip.
    joints: Vec<ChainJoint>,
    /// Fixed transform from the last movable joint's moved frame to the tip link frame.
    tip_offset: Iso3,
    /// For each chain joint, its index in the robot's full configuration vector.
    dof_indices: Vec<usize>,
    /// For each chain joint, its index in [`Robot::joints`].
    robot_joints: Vec<usize>,
    /// Lower joint limits.
    lower: Vec<f64>,
    /// Upper joint limits.
    upper: Vec<f64>,
    /// Joint velocity limits.
    max_velocity: Vec<f64>,
    /// Joint effort limits.
    max_effort: Vec<f64>,
}

impl Chain {
    /// Group name (for example `left_arm`).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Index of the base link in the robot.
    pub fn base_link(&self) -> usize {
        self.base_link
    }

    /// Index of the tip link in the robot.
    pub fn tip_link(&self) -> usize {
        self.tip_link
    }

    /// Movable joints from base to tip.
    pub fn joints(&self) -> &[ChainJoint] {
        &self.joints
    }

    /// Fixed transform from the last movable joint's moved frame to the tip link frame.
    pub fn tip_offset(&self) -> Iso3 {
        self.tip_offset
    }

    /// For each chain joint, its index in the robot's full configuration vector.
    pub fn dof_indices(&self) -> &[usize] {
        &self.dof_indices
    }

    /// For each chain joint, its index in [`Robot::joints`].
    pub fn robot_joints(&self) -> &[usize] {
        &self.robot_joints
    }

    /// Lower joint limits.
    pub fn lower(&self) -> &[f64] {
        &self.lower
    }

    /// Upper joint limits.
    pub fn upper(&self) -> &[f64] {
        &self.upper
    }

    /// Joint velocity limits.
    pub fn max_velocity(&self) -> &[f64] {
        &self.max_velocity
    }

    /// Joint effort limits.
    pub fn max_effort(&self) -> &[f64] {
        &self.max_effort
    }
}

impl Chain {
    /// The chain of `robot` from link `base` to link `tip` (names), called `name`.
    pub fn new(robot: &Robot, name: &str, base: &str, tip: &str) -> Result<Self> {
        let base_link = robot
            .link_index(base)
            .ok_or_else(|| Error::Robot(format!("group `{name}`: no link called `{base}`")))?;
        let tip_link = robot
            .link_index(tip)
            .ok_or_else(|| Error::Robot(format!("group `{name}`: no link called `{tip}`")))?;
        let path = robot
            .path_joints(base_link, tip_link)
            .map_err(|e| Error::Robot(format!("group `{name}`: {e}")))?;
        let mut joints = Vec::new();
        let mut dof_indices = Vec::new();
        let mut robot_joints = Vec::new();
        let (mut lower, mut upper, mut max_velocity, mut max_effort) =
            (vec![], vec![], vec![], vec![]);
        let mut pending = Iso3::identity();
        for &j in &path {
            let joint = &robot.joints()[j];
            if joint.kind == JointKind::Fixed {
                pending *= joint.origin;
                continue;
            }
            joints.push(ChainJoint {
                name: joint.name.clone(),
                origin: pending * joint.origin,
                axis: joint.axis,
                prismatic: joint.kind == JointKind::Prismatic,
            });
            pending = Iso3::identity();
            dof_indices.push(joint.dof_index.unwrap_or(usize::MAX));
            robot_joints.push(j);
            let (lo, hi) = if joint.kind == JointKind::Continuous {
                (-2.0 * std::f64::consts::PI, 2.0 * std::f64::consts::PI)
            } else {
                (joint.lower, joint.upper)
            };
            lower.push(lo);
            upper.push(hi);
            max_velocity.push(joint.max_velocity);
            max_effort.push(joint.max_effort);
        }
        if joints.is_empty() {
            return Err(Error::Robot(format!(
                "group `{name}`: no movable joint between `{base}` and `{tip}`"
            )));
        }
        Ok(Chain {
            name: name.to_string(),
            base_link,
            tip_link,
            joints,
            tip_offset: pending,
            dof_indices,
            robot_joints,
            lower,
            upper,
            max_velocity,
            max_effort,
        })
    }

    /// Number of movable joints.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// Names of the movable joints, base to tip.
    pub fn joint_names(&self) -> Vec<&str> {
        self.joints.iter().map(|j| j.name.as_str()).collect()
    }

    /// `true` when every value of `q` lies within the joint limits.
    pub fn within_limits(&self, q: &[f64]) -> bool {
        q.len() == self.dof()
            && q.iter()
                .zip(self.lower.iter().zip(&self.upper))
                .all(|(&v, (&lo, &hi))| v >= lo && v <= hi)
    }

    #[inline]
    fn joint_motion(joint: &ChainJoint, q: f64) -> Iso3 {
        if joint.prismatic {
            joint.origin * Translation3::from(joint.axis.into_inner() * q)
        } else {
            joint.origin * UnitQuat::from_axis_angle(&joint.axis, q)
        }
    }

    /// Pose of the tip link in the base link frame at configuration `q`.
    #[inline]
    pub fn fk(&self, q: &[f64]) -> Iso3 {
        debug_assert_eq!(q.len(), self.dof());
        let mut t = Iso3::identity();
        for (joint, &qi) in self.joints.iter().zip(q) {
            t *= Self::joint_motion(joint, qi);
        }
        t * self.tip_offset
    }

    /// Geometric Jacobian of the tip origin in the base frame: rows 0–2 linear velocity,
    /// rows 3–5 angular velocity, one column per joint.
    pub fn jacobian(&self, q: &[f64]) -> Matrix6xX<f64> {
        let mut columns = Vec::with_capacity(self.dof());
        self.jacobian_columns(q, &mut columns);
        Matrix6xX::from_columns(&columns)
    }

    /// The columns of [`Chain::jacobian`] at `q`, written into `columns` (cleared first, so
    /// that repeated calls reuse its storage), and the tip pose [`Chain::fk`] at `q`, both
    /// from one pass along the chain.
    pub fn jacobian_columns(&self, q: &[f64], columns: &mut Vec<Vector6<f64>>) -> Iso3 {
        debug_assert_eq!(q.len(), self.dof());
        columns.clear();
        // A revolute joint's linear column is axis × (tip − origin): the pass stores
        // origin × axis, and the tip's part is added once the tip is known.
        let mut t = Iso3::identity();
        for (joint, &qi) in self.joints.iter().zip(q) {
            let frame = t * joint.origin;
            let axis = frame.rotation * joint.axis.into_inner();
            columns.push(if joint.prismatic {
                Vector6::new(axis.x, axis.y, axis.z, 0.0, 0.0, 0.0)
            } else {
                let m = frame.translation.vector.cross(&axis);
                Vector6::new(m.x, m.y, m.z, axis.x, axis.y, axis.z)
            });
            t *= Self::joint_motion(joint, qi);
        }
        let tip = t * self.tip_offset;
        for (column, joint) in columns.iter_mut().zip(&self.joints) {
            if !joint.prismatic {
                let axis = column.fixed_rows::<3>(3).into_owned();
                let moment = axis.cross(&tip.translation.vector);
                let mut linear = column.fixed_rows_mut::<3>(0);
                linear += moment;
            }
        }
        tip
    }
}
