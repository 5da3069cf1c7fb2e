//! Candidate tool poses for handing the tool from one arm to the other, as Wan's regrasp
//! planner makes them: every position of a small grid with every orientation of a fixed
//! set — by default the tool's axis pointing at each of the 42 vertices of a level-1
//! icosphere, spun about that axis at 8 angles (0°, 45°, …, 315°): 336 orientations.
//!
//! The default positions are not world coordinates: [`default_positions`] places a grid
//! between the two arms' bases, in front of the robot, and keeps the points both arms reach.

use crate::error::{Error, Result};
use crate::math::{iso_xyz_rpy, Iso3, UnitQuat, Vec3};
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

    /// Every candidate pose in `world`, positions outer, orientations inner.
    ///
    /// # Errors
    /// [`Error::Invalid`] when the default positions are asked of a world without two arms.
    pub fn poses(&self, world: &World) -> Result<Vec<Iso3>> {
        let positions = match &self.positions {
            Some(list) => list.clone(),
            None => default_positions(world)?,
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

/// The default handover positions of `world`: a 3 × 3 × 3 grid, [`GRID_SPACING`] apart,
/// centred in front of the midpoint of the first two arms' bases at home (forward: the
/// direction, across the line between the bases, in which the two home TCPs lie), at the
/// height of the home TCPs; of its points, those where both arms reach the tool's centre
/// with their TCP from at least a quarter of the 42 icosphere directions (closed-form IK,
/// joint limits), the best reached first, at most 9.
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
    let middle = (base(a) + base(b)) / 2.0;
    let across = (base(b) - base(a)).normalize();
    let tcps = (tcp(a) + tcp(b)) / 2.0;
    let ahead = tcps - middle;
    let forward = (ahead - across * ahead.dot(&across))
        .try_normalize(1e-9)
        .unwrap_or_else(Vec3::x);
    let up = across.cross(&forward);
    // Half the reach ahead of the bases' midpoint, at the TCPs' height.
    let centre = Vec3::new(middle.x, middle.y, tcps.z) + forward * (tcps - middle).dot(&forward);
    let directions = icosphere_vertices();
    let reached = |g: &crate::world::Group, p: &Vec3| -> Result<usize> {
        let base_pose = poses[g.chain().base_link()];
        let mut count = 0;
        for z in &directions {
            let rotation = UnitQuat::rotation_between(&Vec3::z(), z).unwrap_or_else(|| {
                UnitQuat::from_axis_angle(&Vec3::x_axis(), std::f64::consts::PI)
            });
            let target = base_pose.inverse() * Iso3::from_parts(Translation3::from(*p), rotation);
            if !g.ik().solve_all(&target, g.home())?.is_empty() {
                count += 1;
            }
        }
        Ok(count)
    };
    let mut scored = Vec::new();
    for i in -1..=1 {
        for j in -1..=1 {
            for k in -1..=1 {
                let p = centre
                    + (forward * i as f64 + across * j as f64 + up * k as f64) * GRID_SPACING;
                let score = reached(a, &p)?.min(reached(b, &p)?);
                if score * 4 >= directions.len() {
                    scored.push((score, (p - centre).norm(), [p.x, p.y, p.z]));
                }
            }
        }
    }
    scored.sort_by(|x, y| y.0.cmp(&x.0).then(x.1.total_cmp(&y.1)));
    Ok(scored.into_iter().take(9).map(|(_, _, p)| p).collect())
}
