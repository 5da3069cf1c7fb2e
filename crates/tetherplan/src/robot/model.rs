//! The robot as a kinematic tree: links, joints, and forward kinematics of every link.

use crate::config::Shape;
use crate::error::{Error, Result};
use crate::math::{Iso3, UnitQuat, UnitVec3, Vec3};
use parry3d_f64::shape::SharedShape;

/// How a joint moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum JointKind {
    /// Rotation about the axis, within limits.
    Revolute,
    /// Rotation about the axis without limits (treated as [−2π, 2π] when planning).
    Continuous,
    /// Translation along the axis, within limits.
    Prismatic,
    /// No motion.
    Fixed,
}

/// A joint between a parent and a child link.
#[derive(Debug, Clone)]
pub struct Joint {
    /// Joint name from the URDF.
    pub name: String,
    /// How the joint moves.
    pub kind: JointKind,
    /// Index of the parent link in [`Robot::links`].
    pub parent_link: usize,
    /// Index of the child link in [`Robot::links`].
    pub child_link: usize,
    /// Pose of the joint frame in the parent link frame.
    pub origin: Iso3,
    /// Motion axis in the joint frame (unit).
    pub axis: UnitVec3,
    /// Lower position limit (rad or m).
    pub lower: f64,
    /// Upper position limit (rad or m).
    pub upper: f64,
    /// Velocity limit (rad/s or m/s).
    pub max_velocity: f64,
    /// Effort limit (N·m or N).
    pub max_effort: f64,
    /// Index of this joint's position in a full configuration vector; `None` for fixed joints.
    pub dof_index: Option<usize>,
}

impl Joint {
    /// Transform from the parent link frame to the child link frame at position `q`.
    #[inline]
    pub fn transform(&self, q: f64) -> Iso3 {
        match self.kind {
            JointKind::Fixed => self.origin,
            JointKind::Revolute | JointKind::Continuous => {
                self.origin * UnitQuat::from_axis_angle(&self.axis, q)
            }
            JointKind::Prismatic => {
                self.origin * nalgebra::Translation3::from(self.axis.into_inner() * q)
            }
        }
    }
}

/// One collision shape of a link, placed in the link frame.
#[derive(Clone)]
pub struct LinkShape {
    /// Pose of the shape in the link frame.
    pub origin: Iso3,
    /// The parry shape.
    pub shape: SharedShape,
    /// What the shape was built from.
    pub source: Shape,
}

impl LinkShape {
    /// Builds the parry shape for `source`, placed at `frame` (in which cylinders and
    /// capsules lie along z, as in URDF). Parry's cylinders lie along y, so a cylinder's
    /// [`LinkShape::origin`] is `frame · Rx(π/2)`. Mesh files become their convex hull.
    ///
    /// Fails with [`Error::Mesh`] for an unusable mesh and [`Error::Robot`] for a dimension
    /// that is not finite and positive (the caller adds where the shape came from).
    pub fn from_source(source: Shape, frame: Iso3) -> Result<Self> {
        let positive =
            |dims: &[(&str, f64)]| match dims.iter().find(|(_, v)| !(v.is_finite() && *v > 0.0)) {
                Some((field, v)) => Err(Error::Robot(format!(
                    "{field} {v} must be finite and positive"
                ))),
                None => Ok(()),
            };
        let (origin, shape) = match &source {
            Shape::Box { size } => {
                positive(&[
                    ("box size x", size[0]),
                    ("box size y", size[1]),
                    ("box size z", size[2]),
                ])?;
                (
                    frame,
                    SharedShape::cuboid(size[0] / 2.0, size[1] / 2.0, size[2] / 2.0),
                )
            }
            &Shape::Cylinder { radius, length } => {
                positive(&[("cylinder radius", radius), ("cylinder length", length)])?;
                (
                    frame * cylinder_turn(),
                    SharedShape::cylinder(length / 2.0, radius),
                )
            }
            &Shape::Sphere { radius } => {
                positive(&[("sphere radius", radius)])?;
                (frame, SharedShape::ball(radius))
            }
            &Shape::Capsule { radius, length } => {
                positive(&[("capsule radius", radius), ("capsule length", length)])?;
                (frame, SharedShape::capsule_z(length / 2.0, radius))
            }
            Shape::Mesh { path, scale } => (frame, super::mesh::load_convex_mesh(path, *scale)?),
        };
        Ok(LinkShape {
            origin,
            shape,
            source,
        })
    }

    /// The frame in which [`LinkShape::source`] is described (cylinders along z): the
    /// inverse of the turn [`LinkShape::from_source`] applies.
    pub fn source_frame(&self) -> Iso3 {
        match self.source {
            Shape::Cylinder { .. } => self.origin * cylinder_turn().inverse(),
            _ => self.origin,
        }
    }
}

/// Turns parry's y-axis cylinder onto the z axis.
fn cylinder_turn() -> UnitQuat {
    UnitQuat::from_axis_angle(&Vec3::x_axis(), std::f64::consts::FRAC_PI_2)
}

impl std::fmt::Debug for LinkShape {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LinkShape")
            .field("origin", &self.origin)
            .field("source", &self.source)
            .finish()
    }
}

/// A rigid link.
#[derive(Debug, Clone)]
pub struct Link {
    /// Link name from the URDF.
    pub name: String,
    /// Index in [`Robot::joints`] of the joint whose child this link is; `None` for the root.
    pub parent_joint: Option<usize>,
    /// Collision geometry in the link frame.
    pub collision: Vec<LinkShape>,
}

impl Link {
    /// The link's collision geometry in a few words, for failure messages: `no geometry`,
    /// or each shape kind with its count, a mesh as `hull of FILE` or `N convex pieces of
    /// FILE` (a concave mesh split by [`crate::collision::convex_pieces`]).
    pub fn geometry_summary(&self) -> String {
        if self.collision.is_empty() {
            return "no geometry".to_string();
        }
        let mut parts: Vec<(String, usize)> = Vec::new();
        for shape in &self.collision {
            let what = match &shape.source {
                Shape::Mesh { path, .. } => format!(
                    "mesh {}",
                    path.file_name().map_or_else(
                        || path.display().to_string(),
                        |n| n.to_string_lossy().into_owned()
                    )
                ),
                other => other.type_name().to_string(),
            };
            match parts.iter_mut().find(|(w, _)| *w == what) {
                Some((_, n)) => *n += 1,
                None => parts.push((what, 1)),
            }
        }
        parts
            .into_iter()
            .map(|(what, n)| match what.strip_prefix("mesh ") {
                Some(file) if n == 1 => format!("hull of {file}"),
                Some(file) => format!("{n} convex pieces of {file}"),
                None if n == 1 => what,
                None => format!("{n}× {what}"),
            })
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// A joint that follows another (URDF `<mimic joint multiplier offset>`): its position is
/// `multiplier · q(leader) + offset`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mimic {
    /// Index in [`Robot::joints`] of the joint it follows.
    pub leader: usize,
    /// Factor on the leader's position (URDF default 1).
    pub multiplier: f64,
    /// Added to it (URDF default 0).
    pub offset: f64,
}

/// A robot: a tree of links connected by joints, rooted at one link placed at the world origin.
#[derive(Debug, Clone)]
pub struct Robot {
    /// Robot name.
    pub name: String,
    links: Vec<Link>,
    /// Joints in topological order: a joint's parent link is the root or the child of an
    /// earlier joint.
    joints: Vec<Joint>,
    root: usize,
    dof_joints: Vec<usize>,
    /// For each joint, the joint it mimics.
    mimics: Vec<Option<Mimic>>,
}

impl Robot {
    /// Builds a robot from its links and joints, checking that they form one tree.
    ///
    /// `joints[*].parent_link/child_link` index `links`; `Link::parent_joint` and
    /// `Joint::dof_index` are filled in here (whatever they held is ignored). Joints are
    /// reordered topologically.
    pub fn new(name: impl Into<String>, mut links: Vec<Link>, joints: Vec<Joint>) -> Result<Self> {
        let name = name.into();
        let n = links.len();
        if n == 0 {
            return Err(Error::Robot(format!("robot `{name}` has no links")));
        }
        let mut parent_of: Vec<Option<usize>> = vec![None; n];
        for (j, joint) in joints.iter().enumerate() {
            if joint.parent_link >= n || joint.child_link >= n {
                return Err(Error::Robot(format!(
                    "joint `{}` refers to a missing link",
                    joint.name
                )));
            }
            if let Some(other) = parent_of[joint.child_link] {
                return Err(Error::Robot(format!(
                    "link `{}` is the child of two joints: `{}` and `{}`",
                    links[joint.child_link].name, joints[other].name, joint.name
                )));
            }
            parent_of[joint.child_link] = Some(j);
        }
        let roots: Vec<usize> = (0..n).filter(|&l| parent_of[l].is_none()).collect();
        if roots.len() != 1 {
            let names: Vec<&str> = roots.iter().map(|&l| links[l].name.as_str()).collect();
            return Err(Error::Robot(format!(
                "robot `{name}` must have exactly one root link, found {}: [{}]",
                roots.len(),
                names.join(", ")
            )));
        }
        let root = roots[0];
        // Topological order by breadth-first walk from the root.
        let mut order: Vec<usize> = Vec::with_capacity(joints.len());
        let mut frontier = vec![root];
        while let Some(link) = frontier.pop() {
            for (j, joint) in joints.iter().enumerate() {
                if joint.parent_link == link {
                    order.push(j);
                    frontier.push(joint.child_link);
                }
            }
        }
        if order.len() != joints.len() {
            return Err(Error::Robot(format!("robot `{name}` has a kinematic loop")));
        }
        let mut sorted: Vec<Joint> = order.iter().map(|&j| joints[j].clone()).collect();
        let mut dof_joints = Vec::new();
        for (j, joint) in sorted.iter_mut().enumerate() {
            joint.dof_index = if joint.kind == JointKind::Fixed {
                None
            } else {
                dof_joints.push(j);
                Some(dof_joints.len() - 1)
            };
            if joint.lower.is_nan() || joint.upper.is_nan() || joint.lower > joint.upper {
                return Err(Error::Robot(format!(
                    "joint `{}` has lower limit {} above upper limit {}",
                    joint.name, joint.lower, joint.upper
                )));
            }
        }
        for link in links.iter_mut() {
            link.parent_joint = None;
        }
        for (j, joint) in sorted.iter().enumerate() {
            links[joint.child_link].parent_joint = Some(j);
        }
        Ok(Robot {
            name,
            mimics: vec![None; sorted.len()],
            links,
            joints: sorted,
            root,
            dof_joints,
        })
    }

    /// Makes joint `follower` follow joint `leader` (names): its position becomes
    /// `multiplier · q(leader) + offset` wherever [`Robot::apply_mimics`] is applied. Both must
    /// be movable, distinct, and the leader must not itself follow a joint.
    pub fn set_mimic(
        &mut self,
        follower: &str,
        leader: &str,
        multiplier: f64,
        offset: f64,
    ) -> Result<()> {
        let fail = |m: String| Error::Robot(format!("joint `{follower}` mimics `{leader}`: {m}"));
        let f = self
            .joint_index(follower)
            .ok_or_else(|| fail("no such joint".to_string()))?;
        let l = self
            .joint_index(leader)
            .ok_or_else(|| fail(format!("no joint called `{leader}`")))?;
        if f == l {
            return Err(fail("a joint cannot mimic itself".to_string()));
        }
        if self.joints[f].dof_index.is_none() || self.joints[l].dof_index.is_none() {
            return Err(fail("both joints must be movable".to_string()));
        }
        if !(multiplier.is_finite() && offset.is_finite()) {
            return Err(fail(format!(
                "multiplier {multiplier} and offset {offset} must be finite"
            )));
        }
        if self.mimics[l].is_some() {
            return Err(fail(format!("`{leader}` itself mimics another joint")));
        }
        self.mimics[f] = Some(Mimic {
            leader: l,
            multiplier,
            offset,
        });
        Ok(())
    }

    /// The joint that joint `joint` (index in [`Robot::joints`]) mimics, if any.
    pub fn mimic(&self, joint: usize) -> Option<&Mimic> {
        self.mimics.get(joint).and_then(Option::as_ref)
    }

    /// Sets every mimicking joint of the full configuration `q` from its leader, clamped
    /// into its own limits.
    pub fn apply_mimics(&self, q: &mut [f64]) {
        for (j, mimic) in self.mimics.iter().enumerate() {
            let Some(m) = mimic else { continue };
            let (Some(fi), Some(li)) = (self.joints[j].dof_index, self.joints[m.leader].dof_index)
            else {
                continue;
            };
            if let (Some(&lead), true) = (q.get(li), fi < q.len()) {
                let joint = &self.joints[j];
                q[fi] = (m.multiplier * lead + m.offset).clamp(joint.lower, joint.upper);
            }
        }
    }

    /// The same robot with each collision shape of the links in `links` replaced by
    /// `replace` of it.
    pub fn with_link_shapes_replaced(
        &self,
        links: &[usize],
        mut replace: impl FnMut(&Link, &LinkShape) -> Result<LinkShape>,
    ) -> Result<Robot> {
        let mut robot = self.clone();
        for &l in links {
            let link = &self.links[l];
            robot.links[l].collision = link
                .collision
                .iter()
                .map(|shape| replace(link, shape))
                .collect::<Result<_>>()?;
        }
        Ok(robot)
    }

    /// Replaces the collision shapes of link `link` (index in [`Robot::links`]; ignored when
    /// out of range) by `shapes`, in the link frame.
    pub fn set_link_shapes(&mut self, link: usize, shapes: Vec<LinkShape>) {
        if let Some(l) = self.links.get_mut(link) {
            l.collision = shapes;
        }
    }

    /// Links whose pose no joint with a degree of freedom changes (tables, stands, bases).
    pub fn static_links(&self) -> Vec<usize> {
        let moved = self.links_moved_by(&self.dof_joints);
        (0..self.links.len())
            .filter(|l| !moved.contains(l))
            .collect()
    }

    /// All links; a link's index is its position here.
    pub fn links(&self) -> &[Link] {
        &self.links
    }

    /// All joints in topological order.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// Index of the root link.
    pub fn root_link(&self) -> usize {
        self.root
    }

    /// Number of movable joints (length of a full configuration vector).
    pub fn dof(&self) -> usize {
        self.dof_joints.len()
    }

    /// Indices in [`Robot::joints`] of the movable joints, in configuration-vector order.
    pub fn dof_joints(&self) -> &[usize] {
        &self.dof_joints
    }

    /// Index of the link called `name`.
    pub fn link_index(&self, name: &str) -> Option<usize> {
        self.links.iter().position(|l| l.name == name)
    }

    /// Index of the joint called `name`.
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }

    /// Poses of every link in the world, for the full configuration `q` (one value per
    /// movable joint, see [`Robot::dof_joints`]) with the root link at `root_pose`.
    ///
    /// `out` must hold one pose per link.
    pub fn link_poses(&self, q: &[f64], root_pose: &Iso3, out: &mut [Iso3]) {
        debug_assert_eq!(q.len(), self.dof());
        debug_assert_eq!(out.len(), self.links.len());
        out[self.root] = *root_pose;
        for joint in &self.joints {
            let qi = joint.dof_index.map_or(0.0, |i| q[i]);
            out[joint.child_link] = out[joint.parent_link] * joint.transform(qi);
        }
    }

    /// The joints on the path from link `from` up to link `to`, where `from` is an ancestor
    /// of `to`, ordered from `from` to `to`.
    pub fn path_joints(&self, from: usize, to: usize) -> Result<Vec<usize>> {
        let mut path = Vec::new();
        let mut link = to;
        while link != from {
            let Some(j) = self.links[link].parent_joint else {
                return Err(Error::Robot(format!(
                    "link `{}` is not an ancestor of link `{}`",
                    self.links[from].name, self.links[to].name
                )));
            };
            path.push(j);
            link = self.joints[j].parent_link;
        }
        path.reverse();
        Ok(path)
    }

    /// Indices of the joints whose child link moves when any joint in `joints` moves
    /// (the joints themselves and all their descendants), in topological order.
    pub fn descendant_joints(&self, joints: &[usize]) -> Vec<usize> {
        let mut moving = vec![false; self.links.len()];
        let mut out = Vec::new();
        for (j, joint) in self.joints.iter().enumerate() {
            if joints.contains(&j) || moving[joint.parent_link] {
                moving[joint.child_link] = true;
                out.push(j);
            }
        }
        out
    }

    /// Links whose pose depends on any joint in `joints`.
    pub fn links_moved_by(&self, joints: &[usize]) -> Vec<usize> {
        self.descendant_joints(joints)
            .iter()
            .map(|&j| self.joints[j].child_link)
            .collect()
    }

    /// Updates in `out` only the link poses that `descendants` (from
    /// [`Robot::descendant_joints`]) move, leaving the others as they are.
    #[inline]
    pub fn update_link_poses(&self, q: &[f64], descendants: &[usize], out: &mut [Iso3]) {
        for &j in descendants {
            let joint = &self.joints[j];
            let qi = joint.dof_index.map_or(0.0, |i| q[i]);
            out[joint.child_link] = out[joint.parent_link] * joint.transform(qi);
        }
    }
}
