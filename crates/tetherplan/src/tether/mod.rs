//! The tool balancer's cable: the bending angle θ, the cable as an obstacle, and the wrench
//! and joint torques the cable and the tool's weight put on the arm holding the tool.
//!
//! `t_b` ([`Tether::connection_point`]) is the cable's connection point in the tool frame.
//! With the tool at pose `T = (R, p)`, `b = R · t_b` and `θ = arccos(a·b / (|a||b|))`, where
//! `a` is the reference direction: world z (the paper's choice, the balancer being straight
//! above the tool) or the real cable direction from the connection point to the anchor.

pub use crate::config::ReferenceDirection;
use crate::math::{Iso3, Point3, Vec3};
use nalgebra::{DVector, Matrix6xX, Vector6};

/// Standard gravity (m/s²).
pub const GRAVITY: f64 = 9.80665;

/// The balancer, its cable and the bending limit.
#[derive(Debug, Clone, PartialEq)]
pub struct Tether {
    /// The point (world) where the cable leaves the balancer.
    pub anchor: Vec3,
    /// `t_b`: the cable's connection point on the tool, in the tool frame.
    pub connection_point: Vec3,
    /// The reference direction `a`.
    pub reference: ReferenceDirection,
    /// Largest allowed θ (rad).
    pub threshold: f64,
    /// Cable tension (N), pulling the connection point towards the anchor.
    pub tension: f64,
    /// Radius of the cable (m), for collision.
    pub cable_radius: f64,
    /// Length of cable next to the connection point (m) that the gripper holding the tool
    /// may touch after the grasp.
    pub grasp_clearance: f64,
}

/// Mass properties of the tool.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ToolMass {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass in the tool frame.
    pub center_of_mass: Vec3,
}

/// A wrench on the gripper: force and the moment about the gripper's centre point, in the
/// frame the inputs were given in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wrench {
    /// Force (N).
    pub force: Vec3,
    /// Moment (N·m) about the reference point.
    pub moment: Vec3,
}

impl Wrench {
    /// The wrench as `[force; moment]`, the row order of [`crate::robot::Chain::jacobian`].
    pub fn to_vector(&self) -> Vector6<f64> {
        Vector6::new(
            self.force.x,
            self.force.y,
            self.force.z,
            self.moment.x,
            self.moment.y,
            self.moment.z,
        )
    }
}

impl Tether {
    /// Where the cable is attached, in the world, with the tool at `tool_pose`.
    #[inline]
    pub fn connection_world(&self, tool_pose: &Iso3) -> Vec3 {
        tool_pose
            .transform_point(&Point3::from(self.connection_point))
            .coords
    }

    /// The reference direction `a` (not normalized) for the tool at `tool_pose`.
    #[inline]
    pub fn reference_vector(&self, tool_pose: &Iso3) -> Vec3 {
        match self.reference {
            ReferenceDirection::WorldZ => Vec3::z(),
            ReferenceDirection::Cable => self.anchor - self.connection_world(tool_pose),
        }
    }

    /// `b = R · t_b`: the tool's connection vector in the world.
    #[inline]
    pub fn connection_vector(&self, tool_pose: &Iso3) -> Vec3 {
        tool_pose.rotation * self.connection_point
    }

    /// θ (rad) for the tool at `tool_pose`; π when `a` or `b` has zero length (treated as the
    /// worst bend, so that a degenerate cable never passes).
    pub fn theta(&self, tool_pose: &Iso3) -> f64 {
        let a = self.reference_vector(tool_pose);
        let b = self.connection_vector(tool_pose);
        let denom = a.norm() * b.norm();
        if denom.is_nan() || denom <= f64::EPSILON {
            return std::f64::consts::PI;
        }
        (a.dot(&b) / denom).clamp(-1.0, 1.0).acos()
    }

    /// `true` when θ ≤ threshold; the fast form used on the planning hot path (no `acos`).
    #[inline]
    pub fn within_threshold(&self, tool_pose: &Iso3) -> bool {
        let a = self.reference_vector(tool_pose);
        let b = self.connection_vector(tool_pose);
        let denom = (a.norm_squared() * b.norm_squared()).sqrt();
        denom > f64::EPSILON && a.dot(&b) >= self.threshold.cos() * denom
    }

    /// The cable as a segment from the anchor to the connection point, in the world.
    #[inline]
    pub fn cable_segment(&self, tool_pose: &Iso3) -> (Point3, Point3) {
        (
            Point3::from(self.anchor),
            Point3::from(self.connection_world(tool_pose)),
        )
    }

    /// The part of the cable that must stay clear of the robot once the tool is held: the
    /// segment from the anchor to [`Tether::grasp_clearance`] short of the connection point.
    /// `None` when the cable is shorter than the clearance.
    pub fn cable_segment_after_grasp(&self, tool_pose: &Iso3) -> Option<(Point3, Point3)> {
        let (anchor, connection) = self.cable_segment(tool_pose);
        let along = anchor - connection;
        let length = along.norm();
        (length > self.grasp_clearance)
            .then(|| (anchor, connection + along * (self.grasp_clearance / length)))
    }

    /// The force (world) the cable puts on the tool at its connection point: the tension
    /// along the cable towards the anchor (zero for a cable of zero length).
    pub fn cable_force(&self, tool_pose: &Iso3) -> Vec3 {
        let along = self.anchor - self.connection_world(tool_pose);
        let length = along.norm();
        if length > f64::EPSILON {
            along * (self.tension / length)
        } else {
            Vec3::zeros()
        }
    }

    /// The wrench (world axes, moment about `grip_point`) that the cable and the tool's
    /// weight put on a gripper holding the tool at `tool_pose`.
    pub fn gripper_wrench(&self, tool: &ToolMass, tool_pose: &Iso3, grip_point: &Vec3) -> Wrench {
        let cable = self.cable_force(tool_pose);
        let weight = Vec3::new(0.0, 0.0, -tool.mass * GRAVITY);
        let com = tool_pose
            .transform_point(&Point3::from(tool.center_of_mass))
            .coords;
        let connection = self.connection_world(tool_pose);
        Wrench {
            force: cable + weight,
            moment: (connection - grip_point).cross(&cable) + (com - grip_point).cross(&weight),
        }
    }
}

impl Tether {
    /// The reference torque (N·m) of the torque-aware edge costs
    /// ([`crate::regrasp::graph::Costs::torque`]): `T·|t_b| + m·g·|c|`, the moment that the
    /// cable's tension at the connection point and the tool's weight at its centre of mass
    /// make about the tool frame's origin with the tool lying horizontal under a vertical
    /// cable.
    pub fn reference_torque(&self, tool: &ToolMass) -> f64 {
        self.tension * self.connection_point.norm()
            + tool.mass * GRAVITY * tool.center_of_mass.norm()
    }
}

/// Joint torques `τ = Jᵀ w` that an external wrench `w` on the tip induces, for a geometric
/// Jacobian `J` (rows: linear, angular) expressed in the same frame and about the same point
/// as `w`.
pub fn joint_torques(jacobian: &Matrix6xX<f64>, wrench: &Wrench) -> DVector<f64> {
    jacobian.transpose() * wrench.to_vector()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::iso_xyz_rpy;
    use std::f64::consts::{FRAC_PI_2, PI};

    fn tether() -> Tether {
        Tether {
            anchor: Vec3::new(0.0, 0.0, 2.0),
            connection_point: Vec3::new(0.0, 0.0, 0.1),
            reference: ReferenceDirection::WorldZ,
            threshold: 95f64.to_radians(),
            tension: 10.0,
            cable_radius: 0.005,
            grasp_clearance: 0.05,
        }
    }

    #[test]
    fn theta_follows_the_tool_rotation() {
        let t = tether();
        let hanging = iso_xyz_rpy([0.0, 0.0, 1.0], [0.0, 0.0, 0.0]);
        assert!(t.theta(&hanging).abs() < 1e-12);
        let rolled = iso_xyz_rpy([0.0, 0.0, 1.0], [FRAC_PI_2, 0.0, 0.0]);
        assert!((t.theta(&rolled) - FRAC_PI_2).abs() < 1e-12);
        let upside_down = iso_xyz_rpy([0.0, 0.0, 1.0], [PI, 0.0, 0.0]);
        assert!((t.theta(&upside_down) - PI).abs() < 1e-9);
        // 100° roll is past the 95° threshold, 90° is not.
        assert!(t.within_threshold(&rolled));
        let past = iso_xyz_rpy([0.0, 0.0, 1.0], [100f64.to_radians(), 0.0, 0.0]);
        assert!(!t.within_threshold(&past));
        assert!((t.theta(&past) - 100f64.to_radians()).abs() < 1e-12);
    }

    #[test]
    fn cable_reference_uses_the_real_cable_direction() {
        let mut t = tether();
        t.reference = ReferenceDirection::Cable;
        // Tool hanging upright 1 m to the side of the anchor and 1 m below: the cable leans
        // 45° from the tool's axis.
        let pose = iso_xyz_rpy([1.0, 0.0, 0.9], [0.0, 0.0, 0.0]);
        assert!((t.theta(&pose) - PI / 4.0).abs() < 1e-12);
    }

    #[test]
    fn zero_length_cable_never_passes() {
        let mut t = tether();
        t.reference = ReferenceDirection::Cable;
        let pose = iso_xyz_rpy([0.0, 0.0, 1.9], [0.0, 0.0, 0.0]);
        assert_eq!(t.theta(&pose), PI);
        assert!(!t.within_threshold(&pose));
        assert_eq!(t.cable_force(&pose), Vec3::zeros());
    }

    #[test]
    fn wrench_of_a_hanging_tool_held_at_its_axis() {
        let t = tether();
        let tool = ToolMass {
            mass: 1.0,
            center_of_mass: Vec3::new(0.0, 0.0, -0.1),
        };
        let pose = iso_xyz_rpy([0.0, 0.0, 1.0], [0.0, 0.0, 0.0]);
        let grip = Vec3::new(0.0, 0.0, 1.0);
        let w = t.gripper_wrench(&tool, &pose, &grip);
        // Cable pulls up with 10 N, weight down with g N; everything on the z axis: no moment.
        assert!((w.force - Vec3::new(0.0, 0.0, 10.0 - GRAVITY)).norm() < 1e-12);
        assert!(w.moment.norm() < 1e-12);
        // Held 0.2 m to the side, the weight and the cable make moments about x.
        let grip_side = Vec3::new(0.0, 0.2, 1.0);
        let w = t.gripper_wrench(&tool, &pose, &grip_side);
        let expected_mx = -0.2 * 10.0 - (-0.2) * GRAVITY;
        assert!((w.moment.x - expected_mx).abs() < 1e-9, "{:?}", w.moment);
    }

    #[test]
    fn torques_are_jacobian_transpose_times_wrench() {
        // One revolute joint about z at the origin, tip at (1, 0, 0): a force of 2 N along y
        // at the tip gives 2 N·m about the joint.
        let mut jac = Matrix6xX::zeros(1);
        jac[(1, 0)] = 1.0;
        jac[(5, 0)] = 1.0;
        let w = Wrench {
            force: Vec3::new(0.0, 2.0, 0.0),
            moment: Vec3::zeros(),
        };
        assert!((joint_torques(&jac, &w)[0] - 2.0).abs() < 1e-12);
        let w = Wrench {
            force: Vec3::zeros(),
            moment: Vec3::new(0.0, 0.0, 3.0),
        };
        assert!((joint_torques(&jac, &w)[0] - 3.0).abs() < 1e-12);
    }

    #[test]
    fn the_reference_torque_is_the_horizontal_tools_moment() {
        let t = tether();
        let tool = ToolMass {
            mass: 1.0,
            center_of_mass: Vec3::new(0.0, 0.0, -0.1),
        };
        // Lying horizontal, the cable pulls up 0.1 m from the origin, the weight pulls down
        // 0.1 m on the other side: both turn the same way.
        let lying = iso_xyz_rpy([0.0, 0.0, 1.0], [FRAC_PI_2, 0.0, 0.0]);
        let mut vertical = t.clone();
        vertical.anchor = t.connection_world(&lying) + Vec3::new(0.0, 0.0, 1.0);
        let w = vertical.gripper_wrench(&tool, &lying, &lying.translation.vector);
        let expected = 10.0 * 0.1 + GRAVITY * 0.1;
        assert!((t.reference_torque(&tool) - expected).abs() < 1e-12);
        assert!((w.moment.norm() - expected).abs() < 1e-9, "{:?}", w.moment);
    }

    #[test]
    fn grasp_clearance_shortens_the_cable_obstacle() {
        let t = tether();
        let pose = iso_xyz_rpy([0.0, 0.0, 1.0], [0.0, 0.0, 0.0]);
        let (a, b) = t
            .cable_segment_after_grasp(&pose)
            .expect("cable longer than clearance");
        assert!((a.z - 2.0).abs() < 1e-12);
        assert!((b.z - 1.15).abs() < 1e-12);
    }
}
