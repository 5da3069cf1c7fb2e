//! The parallel gripper's collision geometry in its TCP frame, taken from the robot model.

use crate::error::{Error, Result};
use crate::math::{Iso3, Point3};
use crate::robot::{JointKind, LinkShape, Robot};
use parry3d_f64::query;
use parry3d_f64::shape::Capsule;

/// A parallel gripper: the collision shapes of its links, placed in the TCP frame (z =
/// approach direction, x = finger-closing direction, origin = grasp centre).
#[derive(Debug, Clone)]
pub struct Gripper {
    /// Collision shapes; [`LinkShape::origin`] is the shape's pose in the TCP frame.
    pub shapes: Vec<LinkShape>,
}

impl Gripper {
    /// Collects the collision shapes of `gripper_links` (indices in [`Robot::links`]) in the
    /// frame of `tcp_link`.
    ///
    /// # Errors
    ///
    /// [`Error::Robot`] when an index is out of range, a gripper link is not rigidly attached
    /// to the TCP link (a non-fixed joint lies between them) or the links carry no shapes.
    pub fn from_robot(robot: &Robot, tcp_link: usize, gripper_links: &[usize]) -> Result<Self> {
        let n = robot.links().len();
        if let Some(bad) = std::iter::once(&tcp_link)
            .chain(gripper_links)
            .find(|&&l| l >= n)
        {
            return Err(Error::Robot(format!(
                "gripper: link index {bad} out of range (the robot has {n} links)"
            )));
        }
        let mut poses = vec![Iso3::identity(); n];
        robot.link_poses(&vec![0.0; robot.dof()], &Iso3::identity(), &mut poses);
        let tcp_root = rigid_root(robot, tcp_link);
        let tcp_inverse = poses[tcp_link].inverse();
        let mut shapes = Vec::new();
        for &l in gripper_links {
            let link = &robot.links()[l];
            if rigid_root(robot, l) != tcp_root {
                return Err(Error::Robot(format!(
                    "gripper: link `{}` is not rigidly attached to the TCP link `{}`",
                    link.name,
                    robot.links()[tcp_link].name
                )));
            }
            let in_tcp = tcp_inverse * poses[l];
            shapes.extend(link.collision.iter().map(|s| LinkShape {
                origin: in_tcp * s.origin,
                ..s.clone()
            }));
        }
        if shapes.is_empty() {
            return Err(Error::Robot(format!(
                "gripper: the links given for TCP `{}` have no collision shapes",
                robot.links()[tcp_link].name
            )));
        }
        Ok(Gripper { shapes })
    }

    /// Whether the gripper, with its TCP at `tcp_in_tool`, intersects any of `tool_shapes`.
    ///
    /// # Errors
    ///
    /// [`Error::Invalid`] when parry cannot test a pair of shapes.
    pub fn collides(&self, tcp_in_tool: &Iso3, tool_shapes: &[LinkShape]) -> Result<bool> {
        for g in &self.shapes {
            let g_pose = tcp_in_tool * g.origin;
            for t in tool_shapes {
                let hit = query::intersection_test(&g_pose, &*g.shape, &t.origin, &*t.shape)
                    .map_err(|_| {
                        Error::invalid(
                            "tool.shapes",
                            format!(
                                "grasp: cannot test gripper shape {:?} against tool shape {:?}",
                                g.source, t.source
                            ),
                        )
                    })?;
                if hit {
                    return Ok(true);
                }
            }
        }
        Ok(false)
    }
}

impl Gripper {
    /// Whether this gripper with its TCP at `tcp` touches `other` with its TCP at
    /// `other_tcp` (both in one frame); a pair parry cannot test counts as touching.
    pub fn touches(&self, tcp: &Iso3, other: &Gripper, other_tcp: &Iso3) -> bool {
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

    /// Whether this gripper with its TCP at `tcp` touches the capsule of `radius` around the
    /// segment `a`–`b` (the cable); a pair parry cannot test counts as touching.
    pub fn touches_capsule(&self, tcp: &Iso3, a: Point3, b: Point3, radius: f64) -> bool {
        let capsule = Capsule::new(a, b, radius);
        self.shapes.iter().any(|s| {
            query::intersection_test(&Iso3::identity(), &capsule, &(tcp * s.origin), &*s.shape)
                .unwrap_or(true)
        })
    }
}

/// The topmost link reached from `link` through fixed joints only: two links are rigidly
/// attached exactly when they share it.
fn rigid_root(robot: &Robot, mut link: usize) -> usize {
    while let Some(j) = robot.links()[link].parent_joint {
        let joint = &robot.joints()[j];
        if joint.kind != JointKind::Fixed {
            break;
        }
        link = joint.parent_link;
    }
    link
}
