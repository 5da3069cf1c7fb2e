//! Candidate tool poses for handing the tool from one arm to the other.

use crate::math::{iso_xyz_rpy, Iso3};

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
