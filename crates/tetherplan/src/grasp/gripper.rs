//! The parallel gripper's collision geometry in its TCP frame, taken from the robot model.

use super::fingers::Fingers;
use crate::error::{Error, Result};
use crate::math::{Iso3, Point3, UnitQuat, Vec3};
use crate::robot::{JointKind, LinkShape, Robot};
use parry3d_f64::query::{self, Ray};
use parry3d_f64::shape::Capsule;

/// A parallel gripper: the collision shapes of its links, placed in the TCP frame (z =
/// approach direction, origin = grasp centre), with the fingers open.
#[derive(Debug, Clone)]
pub struct Gripper {
    /// Collision shapes; [`LinkShape::origin`] is the shape's pose in the TCP frame.
    pub shapes: Vec<LinkShape>,
    /// The smallest and largest opening (m) of moving fingers, from their joint limits and
    /// geometry ([`Fingers`]); `None` for fingers fixed to the hand, whose opening is the
    /// grasp sampler's [`super::GraspSamplerSettings::stroke`].
    pub opening: Option<(f64, f64)>,
    /// The TCP frame in the grasp sampler's frame (x the closing direction, z the
    /// approach): a turn about z, the identity when the fingers close along the TCP's x.
    pub tcp_in_grasp_frame: Iso3,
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
        Self::with_fingers(robot, tcp_link, gripper_links, None)
    }

    /// As [`Gripper::from_robot`], with the links that `fingers` move placed open (they
    /// need not be rigidly attached to the TCP); the opening and the closing direction come
    /// from `fingers`.
    ///
    /// # Errors
    /// As [`Gripper::from_robot`], for a link neither rigidly attached to the TCP nor moved
    /// by the finger joints.
    pub fn with_fingers(
        robot: &Robot,
        tcp_link: usize,
        gripper_links: &[usize],
        fingers: Option<&Fingers>,
    ) -> Result<Self> {
        let n = robot.links().len();
        if let Some(bad) = std::iter::once(&tcp_link)
            .chain(gripper_links)
            .find(|&&l| l >= n)
        {
            return Err(Error::Robot(format!(
                "gripper: link index {bad} out of range (the robot has {n} links)"
            )));
        }
        let mut q = vec![0.0; robot.dof()];
        let finger_links = match fingers {
            Some(f) => {
                f.set(&mut q, &f.open);
                robot.links_moved_by(&f.joints)
            }
            None => Vec::new(),
        };
        let mut poses = vec![Iso3::identity(); n];
        robot.link_poses(&q, &Iso3::identity(), &mut poses);
        let tcp_root = rigid_root(robot, tcp_link);
        let tcp_inverse = poses[tcp_link].inverse();
        let mut shapes = Vec::new();
        for &l in gripper_links {
            let link = &robot.links()[l];
            if rigid_root(robot, l) != tcp_root && !finger_links.contains(&l) {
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
        let (opening, tcp_in_grasp_frame) = match fingers {
            Some(f) => {
                let c = f.closing_axis;
                let turn = UnitQuat::from_axis_angle(&Vec3::z_axis(), -c.y.atan2(c.x));
                (
                    Some((f.closed_width(), f.open_width())),
                    Iso3::from_parts(nalgebra::Translation3::identity(), turn),
                )
            }
            None => (None, Iso3::identity()),
        };
        Ok(Gripper {
            shapes,
            opening,
            tcp_in_grasp_frame,
        })
    }

    /// The width (m) of the tool between the fingers of a gripper whose TCP is at
    /// `tcp_in_tool`: the extent of `tool_shapes` along the closing direction, on the line
    /// through the TCP; `None` when that line misses the tool.
    pub fn grasp_width(&self, tcp_in_tool: &Iso3, tool_shapes: &[LinkShape]) -> Option<f64> {
        let grasp = tcp_in_tool * self.tcp_in_grasp_frame.inverse();
        let axis = grasp * Vec3::x();
        let centre = Point3::from(grasp.translation.vector);
        let far = 10.0;
        let first_hit = |dir: Vec3| {
            let ray = Ray::new(centre - dir * far, dir);
            tool_shapes
                .iter()
                .filter_map(|s| s.shape.cast_ray(&s.origin, &ray, 2.0 * far, true))
                .fold(None, |best: Option<f64>, t| {
                    Some(best.map_or(t, |b| b.min(t)))
                })
        };
        let (a, b) = (first_hit(axis)?, first_hit(-axis)?);
        Some((2.0 * far - a - b).max(0.0))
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
