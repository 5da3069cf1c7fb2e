//! How far the robot's links can move along a straight joint-space segment: the bound behind
//! the certifier's clearance check between two checked states.
//!
//! A revolute joint turning by Δ moves a point at distance r from its axis along an arc of
//! length r·|Δ|; a prismatic joint moves everything below it by |Δ|. Along a straight
//! segment in joint space, the path of any point of a link is therefore at most the sum of
//! these over the link's movable ancestor joints (the bound of Schwarzer, Saha and Latombe,
//! "Exact collision checking of robot paths", 2002). The distances to the axes are bounded
//! once, for every configuration, by the lengths of the kinematic chain, so the bound holds
//! wherever along the segment the robot is.

use crate::math::Iso3;
use crate::robot::{JointKind, LinkShape, Robot};

/// Per-link bounds on how far points of the link travel when the joints move.
#[derive(Debug, Clone)]
pub struct SweepBounds {
    /// For each link, its movable ancestor joints.
    levers: Vec<Vec<Lever>>,
    /// For each link, how far its collision shapes reach from its frame's origin (m).
    reach: Vec<f64>,
}

/// A movable joint above a link.
#[derive(Debug, Clone, Copy)]
struct Lever {
    /// The joint's index in the robot's joints.
    joint: usize,
    /// The joint's index in a full configuration.
    dof: usize,
    /// How it moves the link.
    kind: LeverKind,
}

impl Lever {
    /// A bound (m) on the path of a point within `reach` of the link's origin when the
    /// joints move by `dq`, from this joint's part of the motion.
    fn path(&self, reach: f64, dq: &[f64]) -> f64 {
        let step = dq[self.dof].abs();
        match self.kind {
            LeverKind::Turn { to_origin } => step * (to_origin + reach),
            LeverKind::Slide => step,
        }
    }

    /// [`Lever::path`] per unit of this joint's travel: the path is the travel times this,
    /// to the last bit.
    fn factor(&self, reach: f64) -> f64 {
        match self.kind {
            LeverKind::Turn { to_origin } => to_origin + reach,
            LeverKind::Slide => 1.0,
        }
    }
}

/// [`SweepBounds::pair_path`] from the factors of [`SweepBounds::pair_path_factors`] (`a`'s
/// and `b`'s) when every moving joint travels `travel`: the same terms, summed in the same
/// order, so the same bound to the last bit (the still joints' terms, zeros, left out, can
/// only change the sign of a zero).
pub fn path_from_factors(travel: f64, a: &[f64], b: &[f64]) -> f64 {
    let own = |factors: &[f64]| -> f64 { factors.iter().map(|f| travel * f).sum() };
    own(a) + own(b)
}

#[derive(Debug, Clone, Copy)]
enum LeverKind {
    /// A rotation, with the largest distance (m) of the link's frame origin from the axis
    /// in any configuration.
    Turn { to_origin: f64 },
    /// A translation.
    Slide,
}

impl SweepBounds {
    /// The bounds of `robot`'s links.
    pub fn new(robot: &Robot) -> Self {
        let links = robot.links();
        let mut levers: Vec<Vec<Lever>> = vec![Vec::new(); links.len()];
        for (index, joint) in robot.joints().iter().enumerate() {
            // The child's origin is the parent's, moved by the joint's fixed offset and, for a
            // prismatic joint, by at most its longest travel; a rotation leaves it in place.
            let mut offset = joint.origin.translation.vector.norm();
            if joint.kind == JointKind::Prismatic {
                offset += joint.lower.abs().max(joint.upper.abs());
            }
            let mut own: Vec<Lever> = levers[joint.parent_link]
                .iter()
                .map(|lever| Lever {
                    kind: match lever.kind {
                        LeverKind::Turn { to_origin } => LeverKind::Turn {
                            to_origin: to_origin + offset,
                        },
                        LeverKind::Slide => LeverKind::Slide,
                    },
                    ..*lever
                })
                .collect();
            if let Some(dof) = joint.dof_index {
                own.push(Lever {
                    joint: index,
                    dof,
                    kind: match joint.kind {
                        JointKind::Prismatic => LeverKind::Slide,
                        // The axis passes through the child's origin.
                        _ => LeverKind::Turn { to_origin: 0.0 },
                    },
                });
            }
            levers[joint.child_link] = own;
        }
        SweepBounds {
            levers,
            reach: links
                .iter()
                .map(|l| reach(&Iso3::identity(), &l.collision))
                .collect(),
        }
    }

    /// A bound (m) on the path of any point of `link`'s collision shapes when the joints move
    /// by `dq` along a straight segment.
    pub fn link_path(&self, link: usize, dq: &[f64]) -> f64 {
        self.path_within(link, self.reach[link], dq)
    }

    /// A bound (m) on the path of any point within `reach` (m) of `link`'s frame origin, for
    /// shapes carried by the link, such as a held tool.
    pub fn path_within(&self, link: usize, reach: f64, dq: &[f64]) -> f64 {
        self.levers[link]
            .iter()
            .map(|lever| lever.path(reach, dq))
            .sum()
    }

    /// A bound (m) on how far the distance between any point of `a`'s collision shapes and
    /// any point of `b`'s changes when the joints move by `dq` along a straight segment: the
    /// joints above both links move the two rigidly together and leave their distance as it
    /// is, so only the others count (each on the link it is above). At most
    /// `link_path(a, dq) + link_path(b, dq)`.
    pub fn pair_path(&self, a: usize, b: usize, dq: &[f64]) -> f64 {
        let shared = self.shared_levers(a, b);
        let own = |link: usize| -> f64 {
            self.levers[link][shared..]
                .iter()
                .map(|lever| lever.path(self.reach[link], dq))
                .sum()
        };
        own(a) + own(b)
    }

    /// The factors of [`SweepBounds::pair_path`] when the joints flagged in `moving` (one flag
    /// per configuration value; a missing one counts as moving) all travel the same, and the
    /// others not at all: the bound is then [`path_from_factors`] of that travel. Appends
    /// `a`'s factors, then `b`'s, to `out`, and returns how many are `a`'s.
    pub fn pair_path_factors(
        &self,
        a: usize,
        b: usize,
        moving: &[bool],
        out: &mut Vec<f64>,
    ) -> usize {
        let shared = self.shared_levers(a, b);
        let own = |link: usize| {
            self.levers[link][shared..]
                .iter()
                .filter(|lever| moving.get(lever.dof).copied().unwrap_or(true))
                .map(move |lever| lever.factor(self.reach[link]))
        };
        let before = out.len();
        out.extend(own(a));
        let count = out.len() - before;
        out.extend(own(b));
        count
    }

    /// How many levers `a` and `b` share: a link's levers run from the root down, so the
    /// joints above both links are the levers the two lists begin with.
    fn shared_levers(&self, a: usize, b: usize) -> usize {
        self.levers[a]
            .iter()
            .zip(&self.levers[b])
            .take_while(|(x, y)| x.joint == y.joint)
            .count()
    }

    /// Whether `link` moves when the joints flagged in `moving` (one flag per configuration
    /// value; a missing one counts as moving) do: whether any of them is above it.
    pub fn moved_by(&self, link: usize, moving: &[bool]) -> bool {
        self.levers[link]
            .iter()
            .any(|lever| moving.get(lever.dof).copied().unwrap_or(true))
    }

    /// A bound (rad) on the angle by which `link`'s frame turns when the joints move by `dq`
    /// along a straight segment.
    pub fn rotation(&self, link: usize, dq: &[f64]) -> f64 {
        self.levers[link]
            .iter()
            .filter(|lever| matches!(lever.kind, LeverKind::Turn { .. }))
            .map(|lever| dq[lever.dof].abs())
            .sum()
    }
}

/// How far (m) from the origin of the frame `frame` is given in the `shapes` reach, each
/// placed at `frame * shape.origin`; 0 without shapes.
pub fn reach(frame: &Iso3, shapes: &[LinkShape]) -> f64 {
    shapes
        .iter()
        .map(|s| {
            let ball = s.shape.compute_local_bounding_sphere();
            (frame * s.origin * ball.center).coords.norm() + ball.radius
        })
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{UnitVec3, Vec3};
    use crate::robot::{Joint, Link};
    use parry3d_f64::shape::SharedShape;

    /// A planar arm: a base, a revolute joint about z, a 0.5 m link ending in a ball of
    /// radius 0.1 m, then a prismatic joint along x carrying a second ball.
    fn arm() -> Robot {
        let ball = |at: f64| LinkShape {
            origin: Iso3::translation(at, 0.0, 0.0),
            shape: SharedShape::ball(0.1),
            source: crate::config::Shape::Sphere { radius: 0.1 },
        };
        let link = |name: &str, collision| Link {
            name: name.into(),
            parent_joint: None,
            collision,
        };
        let joint = |name: &str, kind, parent, child, x: f64| Joint {
            name: name.into(),
            kind,
            parent_link: parent,
            child_link: child,
            origin: Iso3::translation(x, 0.0, 0.0),
            axis: UnitVec3::new_normalize(Vec3::z()),
            lower: -0.2,
            upper: 0.3,
            max_velocity: 1.0,
            max_effort: 1.0,
            dof_index: None,
        };
        Robot::new(
            "arm",
            vec![
                link("base", vec![]),
                link("upper", vec![ball(0.5)]),
                link("slider", vec![ball(0.0)]),
            ],
            vec![
                joint("turn", JointKind::Revolute, 0, 1, 0.0),
                joint("slide", JointKind::Prismatic, 1, 2, 0.5),
            ],
        )
        .expect("robot")
    }

    #[test]
    fn a_turn_moves_points_by_their_radius_and_a_slide_by_its_travel() {
        let robot = arm();
        let bounds = SweepBounds::new(&robot);
        // The upper link's ball reaches 0.6 m from the axis.
        assert!((bounds.link_path(1, &[0.1, 0.0]) - 0.06).abs() < 1e-12);
        // The slider's origin is at most 0.5 + 0.3 m from the axis, its ball 0.1 m more.
        assert!((bounds.link_path(2, &[0.1, 0.0]) - 0.09).abs() < 1e-12);
        assert!((bounds.link_path(2, &[0.0, -0.05]) - 0.05).abs() < 1e-12);
        assert_eq!(bounds.link_path(0, &[0.1, 0.1]), 0.0);
        assert!((bounds.rotation(2, &[-0.1, 0.2]) - 0.1).abs() < 1e-12);
        // The turn moves the upper link and the slider together: only the slide parts them.
        assert!((bounds.pair_path(1, 2, &[0.1, -0.05]) - 0.05).abs() < 1e-12);
        assert!((bounds.pair_path(2, 1, &[0.1, 0.0])).abs() < 1e-12);
        // Against the base, which nothing moves, the whole path counts.
        assert!((bounds.pair_path(0, 2, &[0.1, 0.0]) - 0.09).abs() < 1e-12);
    }

    #[test]
    fn the_pair_path_from_its_factors_is_the_same_bound() {
        let robot = arm();
        let bounds = SweepBounds::new(&robot);
        for moving in [[true, true], [true, false], [false, true]] {
            for travel in [0.013, 0.1, 1.0 / 3.0, 0.7] {
                let dq: Vec<f64> = moving
                    .iter()
                    .map(|&m| if m { travel } else { 0.0 })
                    .collect();
                for (a, b) in [(0, 1), (0, 2), (1, 2), (2, 1), (2, 2)] {
                    let mut factors = vec![9.0];
                    let firsts = bounds.pair_path_factors(a, b, &moving, &mut factors);
                    let (x, y) = factors[1..].split_at(firsts);
                    assert_eq!(
                        path_from_factors(travel, x, y),
                        bounds.pair_path(a, b, &dq),
                        "links {a} and {b}, moving {moving:?}, travel {travel}"
                    );
                }
            }
        }
    }

    #[test]
    fn the_distance_of_two_links_changes_by_at_most_their_pair_path() {
        let robot = arm();
        let bounds = SweepBounds::new(&robot);
        let mut poses = vec![Iso3::identity(); 3];
        // The upper ball's far side and the slider ball's near side.
        let gap = |q: &[f64], poses: &mut Vec<Iso3>| {
            robot.link_poses(q, &Iso3::identity(), poses);
            let upper = poses[1] * crate::math::Point3::new(0.6, 0.0, 0.0);
            let slider = poses[2] * crate::math::Point3::new(-0.1, 0.0, 0.0);
            (slider - upper).norm()
        };
        let (a, b) = ([-1.0, -0.2], [2.0, 0.3]);
        let dq = [b[0] - a[0], b[1] - a[1]];
        let change = (gap(&b, &mut poses) - gap(&a, &mut poses)).abs();
        assert!(change > 0.05, "{change}");
        assert!(change <= bounds.pair_path(1, 2, &dq) + 1e-12);
        // Far below the bound without the shared turn's part left out.
        assert!(
            bounds.pair_path(1, 2, &dq) < bounds.link_path(1, &dq) + bounds.link_path(2, &dq) - 1.0
        );
    }

    #[test]
    fn no_point_moves_farther_than_the_bound() {
        let robot = arm();
        let bounds = SweepBounds::new(&robot);
        let mut poses = vec![Iso3::identity(); 3];
        let tip_of = |q: &[f64], poses: &mut Vec<Iso3>| {
            robot.link_poses(q, &Iso3::identity(), poses);
            poses[2] * crate::math::Point3::new(0.1, 0.0, 0.0)
        };
        for (a, b) in [([0.0, -0.2], [1.5, 0.3]), ([-2.0, 0.1], [2.0, -0.1])] {
            let dq = [b[0] - a[0], b[1] - a[1]];
            let start = tip_of(&a, &mut poses);
            let mut path = 0.0;
            let mut previous = start;
            for i in 1..=1000 {
                let t = i as f64 / 1000.0;
                let point = tip_of(&[a[0] + dq[0] * t, a[1] + dq[1] * t], &mut poses);
                path += (point - previous).norm();
                previous = point;
            }
            assert!(path <= bounds.link_path(2, &dq) + 1e-9, "{path}");
        }
    }
}
