//! A gripper's moving fingers, taken from the robot model: which joints move them, their
//! open and closed values, the direction they close along and the opening between them.
//!
//! The finger joints are named (a group's `finger_joints`, or an SRDF `end_effector`'s
//! group) or found ([`Fingers::detect`]): the movable joints that hang off the links rigidly
//! attached to the TCP and are in no arm's chain, with every movable joint below them and
//! every joint that mimics one of them. Joints that mimic another finger joint follow it
//! ([`crate::robot::Mimic`]); the others (the drivers) move together from closed to open.
//! Without given values, each driver's open end is the joint limit at which its finger
//! links lie farther from the TCP's z axis (the approach axis through the grasp centre).
//!
//! The opening is measured on the finger geometry: the fingers' links split into the two
//! sides that move apart when opening, and the opening is the length of the closing line
//! through the TCP (the grasp centre) between the two sides' first shapes
//! ([`Fingers::width`]); 0 where they meet. Where that line misses a side, the gap between
//! the sides' innermost points along the closing axis; a gripper with only one moving side
//! measures twice the distance from the TCP to it.

use crate::error::{Error, Result};
use crate::math::{Iso3, Point3, UnitVec3, Vec3};
use crate::robot::{JointKind, Robot};
use parry3d_f64::query::Ray;
use parry3d_f64::shape::Shape;

/// Openings sampled between closed and open, for [`Fingers::values_for_width`].
const WIDTH_SAMPLES: usize = 33;

/// The fingers of one gripper; see the [module documentation](self).
#[derive(Debug, Clone, PartialEq)]
pub struct Fingers {
    /// Indices in [`Robot::joints`] of the finger joints (drivers and followers).
    pub joints: Vec<usize>,
    /// Index of each finger joint in a full configuration.
    pub dof_indices: Vec<usize>,
    /// Names of the finger joints.
    pub names: Vec<String>,
    /// Value (m or rad) of each finger joint with the gripper open.
    pub open: Vec<f64>,
    /// Value (m or rad) of each finger joint with the gripper closed.
    pub closed: Vec<f64>,
    /// The direction (unit, TCP frame) along which the fingers close, across the TCP's z.
    pub closing_axis: UnitVec3,
    /// Opening (m) at `WIDTH_SAMPLES` evenly spaced steps from closed (first) to open.
    widths: Vec<f64>,
}

/// Where finger values come from when they are not found from the limits.
#[derive(Debug, Clone, Copy, Default)]
pub struct FingerValues<'a> {
    /// Value of each named joint with the gripper open.
    pub open: Option<&'a [f64]>,
    /// Value of each named joint with the gripper closed.
    pub closed: Option<&'a [f64]>,
}

impl Fingers {
    /// The fingers found on the model: the movable joints that hang off the links rigidly
    /// attached to `tcp_link` and are not among `arm_joints` (indices in [`Robot::joints`] of
    /// every arm's chain), with every movable joint below them and the joints that mimic
    /// them. `None` when there is none (fingers fixed to the hand, or no hand).
    ///
    /// # Errors
    /// As [`Fingers::named`].
    pub fn detect(robot: &Robot, tcp_link: usize, arm_joints: &[usize]) -> Result<Option<Self>> {
        let rigid = rigid_set(robot, tcp_link);
        let hanging: Vec<usize> = robot
            .joints()
            .iter()
            .enumerate()
            .filter(|(j, joint)| {
                joint.kind != JointKind::Fixed
                    && rigid.contains(&joint.parent_link)
                    && !arm_joints.contains(j)
            })
            .map(|(j, _)| j)
            .collect();
        if hanging.is_empty() {
            return Ok(None);
        }
        let names: Vec<String> = robot
            .descendant_joints(&hanging)
            .into_iter()
            .filter(|j| robot.joints()[*j].kind != JointKind::Fixed && !arm_joints.contains(j))
            .map(|j| robot.joints()[j].name.clone())
            .collect();
        Self::named(robot, tcp_link, &names, FingerValues::default()).map(Some)
    }

    /// The fingers moved by the joints called `names` (with the joints that mimic them
    /// added), open and closed at `values` where given (one value per name) and at the
    /// limits otherwise.
    ///
    /// # Errors
    /// [`Error::Robot`] naming the joint or the value: a name that is no movable joint, a
    /// value count that does not match, a value outside the joint's limits, finger links that
    /// do not move apart, or a closing direction along the TCP's z axis (the TCP's z must be
    /// the approach axis, across the closing direction).
    pub fn named(
        robot: &Robot,
        tcp_link: usize,
        names: &[String],
        values: FingerValues,
    ) -> Result<Self> {
        let fail = |m: String| Error::Robot(format!("fingers: {m}"));
        let mut joints = Vec::new();
        for name in names {
            let j = robot
                .joint_index(name)
                .filter(|&j| robot.joints()[j].dof_index.is_some())
                .ok_or_else(|| fail(format!("`{name}` is not a movable joint of the robot")))?;
            if !joints.contains(&j) {
                joints.push(j);
            }
        }
        if joints.is_empty() {
            return Err(fail("no finger joint named".to_string()));
        }
        for (field, given) in [
            ("fingers_open", values.open),
            ("fingers_closed", values.closed),
        ] {
            if let Some(v) = given {
                if v.len() != names.len() {
                    return Err(fail(format!(
                        "{field} has {} values for {} finger joints ({})",
                        v.len(),
                        names.len(),
                        names.join(", ")
                    )));
                }
                for (name, &x) in names.iter().zip(v) {
                    let joint = &robot.joints()[robot.joint_index(name).unwrap_or(0)];
                    if !(x.is_finite() && x >= joint.lower - 1e-12 && x <= joint.upper + 1e-12) {
                        return Err(fail(format!(
                            "{field}: {x} for `{name}` is outside its limits [{}, {}]",
                            joint.lower, joint.upper
                        )));
                    }
                }
            }
        }
        // Joints that mimic a finger joint follow it.
        for (j, _) in robot.joints().iter().enumerate() {
            if let Some(m) = robot.mimic(j) {
                if joints.contains(&m.leader) && !joints.contains(&j) {
                    joints.push(j);
                }
            }
        }
        let follows = |j: usize| robot.mimic(j).filter(|m| joints.contains(&m.leader));
        let given = |vals: Option<&[f64]>, j: usize| {
            let name = &robot.joints()[j].name;
            vals.and_then(|v| names.iter().position(|n| n == name).map(|i| v[i]))
        };
        let tcp_inverse = link_pose(robot, tcp_link, &[]).inverse();
        let mut open = vec![0.0; joints.len()];
        let mut closed = vec![0.0; joints.len()];
        for (k, &j) in joints.iter().enumerate() {
            if follows(j).is_some() {
                continue;
            }
            let joint = &robot.joints()[j];
            let (lo, hi) = (joint.lower, joint.upper);
            // The open end: the limit at which this joint's links lie farther from the TCP's z.
            let spread = |q: f64| -> f64 {
                let moved = robot.links_moved_by(&[j]);
                let poses = poses_with(robot, &[(j, q)]);
                moved
                    .iter()
                    .map(|&l| {
                        let p = (tcp_inverse * poses[l]).translation.vector;
                        p.x.hypot(p.y)
                    })
                    .sum()
            };
            let (o, c) = if spread(hi) >= spread(lo) {
                (hi, lo)
            } else {
                (lo, hi)
            };
            open[k] = given(values.open, j).unwrap_or(o);
            closed[k] = given(values.closed, j).unwrap_or(c);
        }
        for (k, &j) in joints.iter().enumerate() {
            if let Some(m) = follows(j) {
                let lead = joints.iter().position(|&x| x == m.leader).unwrap_or(k);
                let joint = &robot.joints()[j];
                let at = |v: f64| (m.multiplier * v + m.offset).clamp(joint.lower, joint.upper);
                open[k] = given(values.open, j).unwrap_or(at(open[lead]));
                closed[k] = given(values.closed, j).unwrap_or(at(closed[lead]));
            }
        }
        let dof_indices = joints
            .iter()
            .map(|&j| robot.joints()[j].dof_index.unwrap_or(usize::MAX))
            .collect();
        let mut fingers = Fingers {
            names: joints
                .iter()
                .map(|&j| robot.joints()[j].name.clone())
                .collect(),
            joints,
            dof_indices,
            open,
            closed,
            closing_axis: Vec3::x_axis(),
            widths: Vec::new(),
        };
        let tcp_name = &robot.links()[tcp_link].name;
        let sides = fingers.sides(robot, tcp_link).ok_or_else(|| {
            fail(format!(
                "the links of joints {} do not move apart between closed and open (TCP `{tcp_name}`)",
                fingers.names.join(", ")
            ))
        })?;
        fingers.closing_axis = sides.axis;
        let across = sides.axis.into_inner() - Vec3::z() * sides.axis.z;
        if across.norm() < 0.7 {
            return Err(fail(format!(
                "the fingers close along {:?} in the frame of TCP `{tcp_name}`: its z axis must be the approach axis, across the closing direction",
                sides.axis.as_slice()
            )));
        }
        fingers.closing_axis = UnitVec3::new_normalize(across);
        fingers.widths = (0..WIDTH_SAMPLES)
            .map(|i| {
                let s = i as f64 / (WIDTH_SAMPLES - 1) as f64;
                sides.gap(robot, tcp_link, &fingers, s, &fingers.closing_axis)
            })
            .collect();
        Ok(fingers)
    }

    /// Values of the finger joints at `s` from closed (0) to open (1).
    pub fn values_at(&self, s: f64) -> Vec<f64> {
        let s = s.clamp(0.0, 1.0);
        self.closed
            .iter()
            .zip(&self.open)
            .map(|(c, o)| c + s * (o - c))
            .collect()
    }

    /// The opening (m) at `s` from closed (0) to open (1), interpolated between samples.
    pub fn width(&self, s: f64) -> f64 {
        let x = s.clamp(0.0, 1.0) * (WIDTH_SAMPLES - 1) as f64;
        let i = (x.floor() as usize).min(WIDTH_SAMPLES - 2);
        let t = x - i as f64;
        self.widths[i] + t * (self.widths[i + 1] - self.widths[i])
    }

    /// The opening (m) with the gripper open.
    pub fn open_width(&self) -> f64 {
        self.widths.last().copied().unwrap_or(0.0)
    }

    /// The opening (m) with the gripper closed (0 or less when the fingers meet).
    pub fn closed_width(&self) -> f64 {
        self.widths.first().copied().unwrap_or(0.0)
    }

    /// The finger values that open the gripper to `width` (m): the first step from closed
    /// at which the opening reaches it, interpolated; open for a width beyond the opening,
    /// closed for one below the closed opening.
    pub fn values_for_width(&self, width: f64) -> Vec<f64> {
        let n = WIDTH_SAMPLES - 1;
        for i in 0..n {
            let (a, b) = (self.widths[i], self.widths[i + 1]);
            if (a..=b).contains(&width) || (b..=a).contains(&width) {
                let t = if b == a { 0.0 } else { (width - a) / (b - a) };
                return self.values_at((i as f64 + t) / n as f64);
            }
        }
        if width < self.closed_width() {
            self.closed.clone()
        } else {
            self.open.clone()
        }
    }

    /// Writes the finger values `values` (from [`Fingers::values_at`]) into the full
    /// configuration `q`.
    pub fn set(&self, q: &mut [f64], values: &[f64]) {
        for (&i, &v) in self.dof_indices.iter().zip(values) {
            if let Some(x) = q.get_mut(i) {
                *x = v;
            }
        }
    }

    /// The links the finger joints move, split into the two sides that move apart.
    fn sides(&self, robot: &Robot, tcp_link: usize) -> Option<Sides> {
        let tcp_inverse = link_pose(robot, tcp_link, &[]).inverse();
        let centre = |s: f64, l: usize| -> Vec3 {
            let poses = poses_with(robot, &self.assignment(s));
            (tcp_inverse * poses[l]).translation.vector
        };
        let links: Vec<usize> = robot
            .links_moved_by(&self.joints)
            .into_iter()
            .filter(|&l| !robot.links()[l].collision.is_empty())
            .collect();
        let moves: Vec<(usize, Vec3)> = links
            .iter()
            .map(|&l| (l, centre(1.0, l) - centre(0.0, l)))
            .collect();
        let (_, reference) = moves
            .iter()
            .max_by(|a, b| a.1.norm().total_cmp(&b.1.norm()))?;
        if reference.norm() < 1e-9 {
            return None;
        }
        let sum = moves.iter().fold(Vec3::zeros(), |acc, (_, d)| {
            acc + if d.dot(reference) >= 0.0 { *d } else { -d }
        });
        let axis = UnitVec3::try_new(sum, 1e-12)?;
        let tiny = 1e-6 * reference.norm();
        let plus = moves
            .iter()
            .filter(|(_, d)| d.dot(&axis) > tiny)
            .map(|(l, _)| *l)
            .collect();
        let minus = moves
            .iter()
            .filter(|(_, d)| d.dot(&axis) < -tiny)
            .map(|(l, _)| *l)
            .collect();
        Some(Sides { axis, plus, minus })
    }

    /// Every finger joint with its value at `s` from closed to open.
    fn assignment(&self, s: f64) -> Vec<(usize, f64)> {
        self.joints.iter().copied().zip(self.values_at(s)).collect()
    }
}

/// The finger links on the two sides of the gripper.
struct Sides {
    /// Direction (TCP frame) in which the `plus` side moves when opening.
    axis: UnitVec3,
    plus: Vec<usize>,
    minus: Vec<usize>,
}

impl Sides {
    /// The gap (m) along `closing` between the innermost points of the two sides with the
    /// fingers at `s` (twice the plus side's gap to the TCP's z axis when one side is empty).
    fn gap(
        &self,
        robot: &Robot,
        tcp_link: usize,
        fingers: &Fingers,
        s: f64,
        closing: &UnitVec3,
    ) -> f64 {
        let poses = poses_with(robot, &fingers.assignment(s));
        let tcp_inverse = poses[tcp_link].inverse();
        let c = if closing.dot(&self.axis) >= 0.0 {
            closing.into_inner()
        } else {
            -closing.into_inner()
        };
        // Distance from the TCP along `dir` to the first of the links' shapes, if any.
        let reach = |links: &[usize], dir: Vec3| -> Option<f64> {
            let ray = Ray::new(Point3::origin(), dir);
            links
                .iter()
                .flat_map(|&l| {
                    let at = tcp_inverse * poses[l];
                    robot.links()[l].collision.iter().filter_map(move |shape| {
                        shape
                            .shape
                            .cast_ray(&(at * shape.origin), &ray, MAX_REACH, true)
                    })
                })
                .reduce(f64::min)
        };
        match (reach(&self.plus, c), reach(&self.minus, -c)) {
            (Some(a), Some(b)) => a + b,
            (Some(a), None) if self.minus.is_empty() => 2.0 * a,
            // The closing line misses a side: the gap between the sides' innermost points.
            _ => {
                let inner_plus = extreme(robot, &poses, &tcp_inverse, &self.plus, c);
                if self.minus.is_empty() {
                    2.0 * inner_plus
                } else {
                    inner_plus + extreme(robot, &poses, &tcp_inverse, &self.minus, -c)
                }
            }
        }
    }
}

/// Farthest reach (m) of a finger from the TCP measured along the closing line.
const MAX_REACH: f64 = 1.0;

/// The smallest value of `p · dir` over the points `p` of the shapes of `links` (poses
/// `poses`, seen from the TCP by `tcp_inverse`).
fn extreme(robot: &Robot, poses: &[Iso3], tcp_inverse: &Iso3, links: &[usize], dir: Vec3) -> f64 {
    links
        .iter()
        .flat_map(|&l| {
            let at = tcp_inverse * poses[l];
            robot.links()[l]
                .collision
                .iter()
                .map(move |shape| lowest(&*shape.shape, &(at * shape.origin), &dir))
        })
        .fold(f64::INFINITY, f64::min)
}

/// The smallest value of `p · dir` over the points `p` of `shape` placed at `pose`.
fn lowest(shape: &dyn Shape, pose: &Iso3, dir: &Vec3) -> f64 {
    match shape.as_support_map() {
        Some(support) => support.support_point(pose, &-dir).coords.dot(dir),
        None => {
            let aabb = shape.compute_aabb(pose);
            aabb.vertices()
                .iter()
                .map(|v: &Point3| v.coords.dot(dir))
                .fold(f64::INFINITY, f64::min)
        }
    }
}

/// Link poses (root at the origin) with every movable joint at 0 clamped into its limits
/// but the joints `set` (index in [`Robot::joints`], value).
fn poses_with(robot: &Robot, set: &[(usize, f64)]) -> Vec<Iso3> {
    let mut q: Vec<f64> = robot
        .dof_joints()
        .iter()
        .map(|&j| {
            let joint = &robot.joints()[j];
            0.0f64.clamp(joint.lower, joint.upper)
        })
        .collect();
    for &(j, v) in set {
        if let Some(i) = robot.joints()[j].dof_index {
            q[i] = v;
        }
    }
    let mut poses = vec![Iso3::identity(); robot.links().len()];
    robot.link_poses(&q, &Iso3::identity(), &mut poses);
    poses
}

/// Pose of link `link` with the joints `set` as [`poses_with`].
fn link_pose(robot: &Robot, link: usize, set: &[(usize, f64)]) -> Iso3 {
    poses_with(robot, set)[link]
}

/// The SRDF spellings of the closed state of an end effector's group (`group_state` names).
const CLOSED_STATES: [&str; 2] = ["close", "closed"];

impl Fingers {
    /// The fingers of the SRDF `xml`'s `end_effector` that belongs to the arm `arm` (its
    /// `parent_group`) or hangs off a link rigidly attached to the TCP `tcp_link` (its
    /// `parent_link`), moved by the joints of its group's `group_state` named "open", open
    /// at those values and closed at the state named "close" or "closed" (at the limits
    /// without one). `None` when no end effector of the SRDF matches or its group has no
    /// "open" state.
    ///
    /// # Errors
    /// [`Error::Robot`] for an SRDF that does not parse, a state value that is not a number,
    /// a closed state that leaves out a joint of the open one, or as [`Fingers::named`].
    pub fn from_srdf(robot: &Robot, tcp_link: usize, arm: &str, xml: &str) -> Result<Option<Self>> {
        let fail = |m: String| Error::Robot(format!("SRDF end effector: {m}"));
        let doc = roxmltree::Document::parse(xml).map_err(|e| fail(format!("not XML: {e}")))?;
        let rigid = rigid_set(robot, tcp_link);
        let mine = doc
            .descendants()
            .filter(|n| n.has_tag_name("end_effector"))
            .find(|n| {
                n.attribute("parent_group") == Some(arm)
                    || n.attribute("parent_link")
                        .and_then(|l| robot.link_index(l))
                        .is_some_and(|l| rigid.contains(&l))
            });
        let Some(effector) = mine else {
            return Ok(None);
        };
        let Some(group) = effector.attribute("group") else {
            return Ok(None);
        };
        let name = effector.attribute("name").unwrap_or(group);
        let state = |names: &[&str]| -> Result<Option<Vec<(String, f64)>>> {
            let Some(node) = doc.descendants().find(|n| {
                n.has_tag_name("group_state")
                    && n.attribute("group") == Some(group)
                    && n.attribute("name").is_some_and(|s| names.contains(&s))
            }) else {
                return Ok(None);
            };
            node.children()
                .filter(|c| c.has_tag_name("joint"))
                .map(|c| {
                    let joint = c.attribute("name").unwrap_or_default().to_string();
                    let value = c
                        .attribute("value")
                        .and_then(|v| v.trim().parse::<f64>().ok())
                        .filter(|v| v.is_finite())
                        .ok_or_else(|| {
                            fail(format!(
                                "`{name}`: joint `{joint}` of state `{}` has no numeric value",
                                node.attribute("name").unwrap_or_default()
                            ))
                        })?;
                    Ok((joint, value))
                })
                .collect::<Result<Vec<_>>>()
                .map(Some)
        };
        let Some(open) = state(&["open"])? else {
            return Ok(None);
        };
        let names: Vec<String> = open.iter().map(|(j, _)| j.clone()).collect();
        let open_values: Vec<f64> = open.iter().map(|(_, v)| *v).collect();
        let closed_values = match state(&CLOSED_STATES)? {
            Some(closed) => Some(
                names
                    .iter()
                    .map(|j| {
                        closed.iter().find(|(c, _)| c == j).map(|(_, v)| *v).ok_or_else(|| {
                            fail(format!(
                                "`{name}`: the closed state of group `{group}` has no value for `{j}`"
                            ))
                        })
                    })
                    .collect::<Result<Vec<f64>>>()?,
            ),
            None => None,
        };
        let values = FingerValues {
            open: Some(&open_values),
            closed: closed_values.as_deref(),
        };
        Fingers::named(robot, tcp_link, &names, values)
            .map(Some)
            .map_err(|e| fail(format!("`{name}`: {e}")))
    }
}

/// The links rigidly attached to `link`: those reached from it through fixed joints only.
pub(crate) fn rigid_set(robot: &Robot, link: usize) -> Vec<usize> {
    let mut set = vec![link];
    let mut i = 0;
    while i < set.len() {
        let l = set[i];
        for joint in robot.joints() {
            if joint.kind != JointKind::Fixed {
                continue;
            }
            let next = if joint.parent_link == l {
                joint.child_link
            } else if joint.child_link == l {
                joint.parent_link
            } else {
                continue;
            };
            if !set.contains(&next) {
                set.push(next);
            }
        }
        i += 1;
    }
    set
}
