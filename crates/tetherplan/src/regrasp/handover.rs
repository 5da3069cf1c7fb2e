//! Candidate tool poses for handing the tool from one arm to the other, as Wan's regrasp
//! planner makes them: every position of a small grid with every orientation of a fixed
//! set — by default the tool's axis pointing at each of the 42 vertices of a level-1
//! icosphere, spun about that axis at 8 angles (0°, 45°, …, 315°): 336 orientations.
//!
//! The default positions are not world coordinates: [`default_positions`] places a grid
//! between the two arms (their bases, or their shoulders when the arms share a base link), in
//! front of the robot, and keeps the points both arms reach.

use crate::error::{Error, Result};
use crate::math::{iso_xyz_rpy, Iso3, Point3, UnitQuat, Vec3};
use crate::world::World;
use nalgebra::{Translation3, Unit};
use std::f64::consts::TAU;

/// The orientations of the tool at a handover.
#[derive(Debug, Clone, PartialEq)]
pub enum Orientations {
    /// The tool's z axis at each vertex of a level-1 icosphere (42), each spun about that
    /// axis at `spins` evenly spaced angles (Wan: 8).
    Icosphere {
        /// Angles about the axis (at least 1).
        spins: usize,
    },
    /// These orientations, as roll, pitch, yaw (degrees, world axes).
    RpyDeg(Vec<[f64; 3]>),
}

/// The grid of candidate handover poses: every position with every orientation.
#[derive(Debug, Clone, PartialEq)]
pub struct HandoverSettings {
    /// Tool positions (world, m); `None` (default): [`default_positions`].
    pub positions: Option<Vec<[f64; 3]>>,
    /// Tool orientations (default: the icosphere with 8 spins, 336 orientations).
    pub orientations: Orientations,
}

impl Default for HandoverSettings {
    /// ```
    /// use tetherplan::regrasp::handover::{HandoverSettings, Orientations};
    /// let s = HandoverSettings::default();
    /// assert_eq!(s.orientations, Orientations::Icosphere { spins: 8 });
    /// assert_eq!(s.rotations().len(), 336);
    /// assert!(s.positions.is_none());
    /// ```
    fn default() -> Self {
        HandoverSettings {
            positions: None,
            orientations: Orientations::Icosphere { spins: 8 },
        }
    }
}

impl HandoverSettings {
    /// Every candidate orientation, in a fixed order.
    pub fn rotations(&self) -> Vec<UnitQuat> {
        match &self.orientations {
            Orientations::Icosphere { spins } => icosphere_vertices()
                .into_iter()
                .flat_map(|axis| {
                    let tilt = UnitQuat::rotation_between(&Vec3::z(), &axis).unwrap_or_else(
                        // Straight down: turn over about x.
                        || UnitQuat::from_axis_angle(&Vec3::x_axis(), std::f64::consts::PI),
                    );
                    let axis = Unit::new_normalize(axis);
                    (0..*spins).map(move |k| {
                        UnitQuat::from_axis_angle(&axis, TAU * k as f64 / *spins as f64) * tilt
                    })
                })
                .collect(),
            Orientations::RpyDeg(list) => list
                .iter()
                .map(|r| iso_xyz_rpy([0.0; 3], r.map(f64::to_radians)).rotation)
                .collect(),
        }
    }

    /// Every candidate pose in `world`, positions outer, orientations inner. The default
    /// positions are computed once per world.
    ///
    /// # Errors
    /// [`Error::Invalid`] when the default positions are asked of a world without two arms.
    pub fn poses(&self, world: &World) -> Result<Vec<Iso3>> {
        let memo = world.handover_positions_memo();
        let positions = match (&self.positions, memo.get()) {
            (Some(list), _) | (None, Some(list)) => list,
            (None, None) => {
                let positions = default_positions(world)?;
                memo.get_or_init(|| positions)
            }
        };
        let rotations = self.rotations();
        Ok(positions
            .iter()
            .flat_map(|&p| {
                rotations
                    .iter()
                    .map(move |r| Iso3::from_parts(Translation3::new(p[0], p[1], p[2]), *r))
            })
            .collect())
    }
}

/// The 42 unit vertices of a level-1 icosphere: the icosahedron's 12 and its 30 edge
/// midpoints pushed out to the sphere, in a fixed order.
pub fn icosphere_vertices() -> Vec<Vec3> {
    let phi = (1.0 + 5f64.sqrt()) / 2.0;
    let mut vertices: Vec<Vec3> = Vec::with_capacity(42);
    for (a, b) in [(1.0, phi), (-1.0, phi), (1.0, -phi), (-1.0, -phi)] {
        vertices.push(Vec3::new(0.0, a, b).normalize());
        vertices.push(Vec3::new(a, b, 0.0).normalize());
        vertices.push(Vec3::new(b, 0.0, a).normalize());
    }
    // Icosahedron edges join the vertices at the smallest distance.
    let edge = (0..12)
        .flat_map(|i| (0..12).filter(move |&j| j != i).map(move |j| (i, j)))
        .map(|(i, j)| (vertices[i] - vertices[j]).norm())
        .fold(f64::INFINITY, f64::min);
    for i in 0..12 {
        for j in i + 1..12 {
            if ((vertices[i] - vertices[j]).norm() - edge).abs() < 1e-9 {
                vertices.push((vertices[i] + vertices[j]).normalize());
            }
        }
    }
    vertices
}

/// Spacing (m) of the default handover grid.
pub const GRID_SPACING: f64 = 0.08;

/// Points per side of the largest default grid tried ([`default_positions`]).
pub const MAX_GRID_SIDE: i32 = 9;

/// Two points closer than this (m) are one point: no line runs between them.
const SAME_POINT: f64 = 1e-6;

/// The default handover positions of `world`, where both arms reach, for any layout of the
/// arms.
///
/// The grid is centred on the line between the first two arms' "mounts": their base links,
/// or where these are one link (arms that hang off one torso) the origins of their first
/// movable joints (the shoulders), or where those coincide too, their home TCPs. Centred in
/// front of the mounts' midpoint (forward: the direction, across that line, in which the two
/// home TCPs lie), at the height of the home TCPs. A 3 × 3 × 3 grid, [`GRID_SPACING`] apart;
/// of its points, those where both arms reach the tool's centre with their TCP from at least
/// a quarter of the 42 icosphere directions (IK within the joint limits), the best reached
/// first, at most 9. When no point of it qualifies (arms whose common reach lies off that
/// centre), the same test runs on wider grids, 5, 7 and up to [`MAX_GRID_SIDE`] points a
/// side, until one does.
///
/// # Errors
/// [`Error::Invalid`] for a world with fewer than two arms.
pub fn default_positions(world: &World) -> Result<Vec<[f64; 3]>> {
    let [a, b] = match world.groups() {
        [a, b, ..] => [a, b],
        _ => {
            return Err(Error::invalid(
                "robot.groups",
                "handover positions: the world needs two arms",
            ))
        }
    };
    let home = world.home_configuration();
    let poses = world.link_poses(&home);
    let base = |g: &crate::world::Group| poses[g.chain().base_link()].translation.vector;
    let tcp = |g: &crate::world::Group| poses[g.chain().tip_link()].translation.vector;
    let shoulder = |g: &crate::world::Group| {
        g.chain().robot_joints().first().map_or_else(
            || base(g),
            |&j| {
                let joint = &world.robot().joints()[j];
                (poses[joint.parent_link] * Point3::from(joint.origin.translation.vector)).coords
            },
        )
    };
    let mounts = [
        (base(a), base(b)),
        (shoulder(a), shoulder(b)),
        (tcp(a), tcp(b)),
    ];
    let (mount_a, mount_b) = mounts
        .into_iter()
        .find(|(p, q)| (q - p).norm() > SAME_POINT)
        .unwrap_or((base(a), base(b)));
    let middle = (mount_a + mount_b) / 2.0;
    let across = (mount_b - mount_a)
        .try_normalize(SAME_POINT)
        .unwrap_or_else(Vec3::y);
    let tcps = (tcp(a) + tcp(b)) / 2.0;
    let ahead = tcps - middle;
    let forward = (ahead - across * ahead.dot(&across))
        .try_normalize(1e-9)
        .unwrap_or_else(|| {
            across
                .cross(&Vec3::z())
                .try_normalize(1e-9)
                .unwrap_or_else(Vec3::x)
        });
    let up = across.cross(&forward);
    // Half the reach ahead of the mounts' midpoint, at the TCPs' height.
    let centre = Vec3::new(middle.x, middle.y, tcps.z) + forward * (tcps - middle).dot(&forward);
    let directions = icosphere_vertices();
    let rotations: Vec<UnitQuat> = directions
        .iter()
        .map(|z| {
            UnitQuat::rotation_between(&Vec3::z(), z)
                .unwrap_or_else(|| UnitQuat::from_axis_angle(&Vec3::x_axis(), std::f64::consts::PI))
        })
        .collect();
    // A point qualifies for an arm reached from this many directions or more.
    let needed = directions.len().div_ceil(4);
    // The directions an arm reaches `p` from, or 0 as soon as it cannot reach `needed` (out of
    // its reach, or too many directions missed).
    let reached = |g: &crate::world::Group, p: &Vec3| -> Result<usize> {
        let base_pose = poses[g.chain().base_link()];
        let (first_joint, bound) = reach_bound(g.chain());
        if (base_pose * Point3::from(first_joint) - Point3::from(*p)).norm() > bound {
            return Ok(0);
        }
        let mut count = 0;
        for (tried, rotation) in rotations.iter().enumerate() {
            if count + (rotations.len() - tried) < needed {
                return Ok(0);
            }
            let target = base_pose.inverse() * Iso3::from_parts(Translation3::from(*p), *rotation);
            // One solution answers the question: a numeric IK then stops at the first
            // (the same first solution, so the same answer, as `solve_all`'s).
            if g.ik().solve_nearest(&target, g.home())?.is_some() {
                count += 1;
            }
        }
        Ok(count)
    };
    let mut tested = std::collections::HashSet::new();
    let mut scored = Vec::new();
    for half in 1..=MAX_GRID_SIDE / 2 {
        for i in -half..=half {
            for j in -half..=half {
                for k in -half..=half {
                    // Wider grids test only the points the narrower ones did not.
                    if !tested.insert((i, j, k)) {
                        continue;
                    }
                    let p = centre
                        + (forward * i as f64 + across * j as f64 + up * k as f64) * GRID_SPACING;
                    let score = reached(a, &p)?;
                    if score < needed {
                        continue;
                    }
                    let score = score.min(reached(b, &p)?);
                    if score >= needed {
                        scored.push((score, (p - centre).norm(), [p.x, p.y, p.z]));
                    }
                }
            }
        }
        if !scored.is_empty() {
            break;
        }
    }
    scored.sort_by(|x, y| y.0.cmp(&x.0).then(x.1.total_cmp(&y.1)));
    Ok(scored.into_iter().take(9).map(|(_, _, p)| p).collect())
}

/// The arm's first joint's position in its base link frame, and an upper bound (m) of the
/// distance from it to the TCP: the lengths of the fixed offsets between the joints and to
/// the TCP, plus each prismatic joint's longest travel.
fn reach_bound(chain: &crate::robot::Chain) -> (Vec3, f64) {
    let offsets: f64 = chain
        .joints()
        .iter()
        .skip(1)
        .map(|j| j.origin.translation.vector.norm())
        .sum();
    let travel: f64 = chain
        .joints()
        .iter()
        .zip(chain.lower().iter().zip(chain.upper()))
        .filter(|(j, _)| j.prismatic)
        .map(|(_, (lo, hi))| lo.abs().max(hi.abs()))
        .sum();
    let first = chain
        .joints()
        .first()
        .map_or_else(Vec3::zeros, |j| j.origin.translation.vector);
    (
        first,
        offsets + travel + chain.tip_offset().translation.vector.norm(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::load_scene;
    use crate::world::WorldBuilder;
    use std::path::Path;

    /// The default poses are the default positions (kept in the world once computed) with
    /// every rotation, positions outer; positions given in the settings are used as given.
    #[test]
    fn poses_use_the_worlds_default_positions_once_computed() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/scenes/paper.toml");
        let config = load_scene(&path).expect("the paper scene parses");
        let world = &WorldBuilder::from_config(&config)
            .build()
            .expect("the paper world builds");
        assert!(world.handover_positions_memo().get().is_none());
        let settings = HandoverSettings::default();
        let first = settings.poses(world).expect("default poses");
        let positions = default_positions(world).expect("default positions");
        assert_eq!(world.handover_positions_memo().get(), Some(&positions));
        let rotations = settings.rotations();
        assert_eq!(first.len(), positions.len() * rotations.len());
        for (k, pose) in first.iter().enumerate() {
            let p = positions[k / rotations.len()];
            assert_eq!(pose.translation.vector.as_slice(), &p[..]);
            assert_eq!(pose.rotation, rotations[k % rotations.len()]);
        }
        assert_eq!(settings.poses(world).expect("default poses again"), first);
        let given = HandoverSettings {
            positions: Some(vec![[0.1, 0.2, 0.3]]),
            ..HandoverSettings::default()
        };
        let poses = given.poses(world).expect("given poses");
        assert_eq!(poses.len(), rotations.len());
        assert!(poses
            .iter()
            .all(|p| p.translation.vector.as_slice() == [0.1, 0.2, 0.3]));
    }
}
