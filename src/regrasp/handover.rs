//! Candidate tool poses for handing the tool from one arm to the other.

use crate::math::{iso_xyz_rpy, Iso3, Point3};
use crate::robot::LinkShape;
use crate::world::{Group, World};
use parry3d_f64::query;
use parry3d_f64::shape::Capsule;

/// The grid of candidate handover poses: every position with every orientation.
#[derive(Debug, Clone, PartialEq)]
pub struct HandoverSettings {
    /// Tool positions (world, m) (default: a 3 × 3 × 2 grid in front of the robot, between
    /// the arms: x ∈ {0.32, 0.40, 0.48}, y ∈ {−0.08, 0, 0.08}, z ∈ {1.30, 1.40}).
    pub positions: Vec<[f64; 3]>,
    /// Tool orientations as roll, pitch, yaw (degrees, world axes) (default: upright with
    /// four yaws, and tilted ±30° about x and y).
    pub orientations_rpy_deg: Vec<[f64; 3]>,
}

impl Default for HandoverSettings {
    /// ```
    /// let s = tetherplan::regrasp::handover::HandoverSettings::default();
    /// assert_eq!(s.positions.len() * s.orientations_rpy_deg.len(), 144);
    /// ```
    fn default() -> Self {
        let mut positions = Vec::new();
        for x in [0.32, 0.40, 0.48] {
            for y in [-0.08, 0.0, 0.08] {
                for z in [1.30, 1.40] {
                    positions.push([x, y, z]);
                }
            }
        }
        let orientations_rpy_deg = vec![
            [0.0, 0.0, 0.0],
            [0.0, 0.0, 90.0],
            [0.0, 0.0, 180.0],
            [0.0, 0.0, -90.0],
            [30.0, 0.0, 0.0],
            [-30.0, 0.0, 0.0],
            [0.0, 30.0, 0.0],
            [0.0, -30.0, 0.0],
        ];
        HandoverSettings {
            positions,
            orientations_rpy_deg,
        }
    }
}

impl HandoverSettings {
    /// Every candidate pose, positions outer, orientations inner.
    pub fn poses(&self) -> Vec<Iso3> {
        self.positions
            .iter()
            .flat_map(|&p| {
                self.orientations_rpy_deg
                    .iter()
                    .map(move |r| iso_xyz_rpy(p, r.map(f64::to_radians)))
            })
            .collect()
    }
}

/// A gripper's collision shapes in its TCP frame: the links carried by the arm's last joint.
#[derive(Debug, Clone)]
pub struct GripperShapes {
    shapes: Vec<LinkShape>,
}

impl GripperShapes {
    /// The shapes of `group`'s gripper links, placed in its TCP frame (they are rigidly
    /// attached to it, so any configuration gives the same placement).
    pub fn of(world: &World, group: &Group) -> Self {
        let poses = world.link_poses(&world.home_configuration());
        let tcp_inverse = poses[group.chain.tip_link].inverse();
        let links = world.robot.links();
        let shapes = group
            .gripper_links
            .iter()
            .flat_map(|&l| {
                let in_tcp = tcp_inverse * poses[l];
                links[l].collision.iter().map(move |s| LinkShape {
                    origin: in_tcp * s.origin,
                    ..s.clone()
                })
            })
            .collect();
        GripperShapes { shapes }
    }

    /// Whether this gripper with its TCP at `tcp` touches `other` with its TCP at `other_tcp`.
    pub fn touches(&self, tcp: &Iso3, other: &GripperShapes, other_tcp: &Iso3) -> bool {
        self.shapes.iter().any(|a| {
            other.shapes.iter().any(|b| {
                query::intersection_test(
                    &(tcp * a.origin),
                    &*a.shape,
                    &(other_tcp * b.origin),
                    &*b.shape,
                )
                .unwrap_or(true)
            })
        })
    }

    /// Whether this gripper with its TCP at `tcp` touches the cable segment `a`–`b` of
    /// `radius`.
    pub fn touches_cable(&self, tcp: &Iso3, a: Point3, b: Point3, radius: f64) -> bool {
        let cable = Capsule::new(a, b, radius);
        self.shapes.iter().any(|s| {
            query::intersection_test(&Iso3::identity(), &cable, &(tcp * s.origin), &*s.shape)
                .unwrap_or(true)
        })
    }
}
