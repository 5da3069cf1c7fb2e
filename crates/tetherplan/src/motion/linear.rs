//! Straight-line (Cartesian) motions of the gripper along its own axis: approach and retreat.

use crate::math::{Iso3, Vec3};
use nalgebra::Translation3;

/// Largest joint change (rad) allowed between two consecutive steps of a straight-line
/// motion: more means the IK branch flipped or the arm passed a singularity.
pub const MAX_JOINT_JUMP: f64 = 0.25;

/// Joint path that moves the tip from `start_pose` (reached at configuration `start_q`)
/// by `displacement`, given in the tip frame, in a straight line with Cartesian steps no
/// longer than `step` (m).
///
/// `nearest_ik(pose, reference)` returns the IK solution of `pose` closest to `reference`
/// (or `None`). Returns `None` when some step has no solution or needs a joint jump larger
/// than [`MAX_JOINT_JUMP`]. The first waypoint is `start_q`.
pub fn straight_line(
    start_pose: &Iso3,
    start_q: &[f64],
    displacement: &Vec3,
    step: f64,
    mut nearest_ik: impl FnMut(&Iso3, &[f64]) -> Option<Vec<f64>>,
) -> Option<Vec<Vec<f64>>> {
    let steps = ((displacement.norm() / step).ceil() as usize).max(1);
    let mut path = vec![start_q.to_vec()];
    for k in 1..=steps {
        let fraction = k as f64 / steps as f64;
        let pose = start_pose * Translation3::from(displacement * fraction);
        let previous = path.last()?;
        let q = nearest_ik(&pose, previous)?;
        let jump = q
            .iter()
            .zip(previous)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        if jump > MAX_JOINT_JUMP {
            return None;
        }
        path.push(q);
    }
    Some(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_of_a_point_robot() {
        // A "robot" whose configuration is its tip position: IK is the identity.
        let start = Iso3::translation(0.0, 0.0, 0.0);
        let path = straight_line(
            &start,
            &[0.0, 0.0, 0.0],
            &Vec3::new(0.0, 0.0, 0.1),
            0.01,
            |pose, _| Some(pose.translation.vector.as_slice().to_vec()),
        )
        .expect("identity IK always solves");
        assert_eq!(path.len(), 11);
        assert!((path[10][2] - 0.1).abs() < 1e-12);
        assert!(path
            .windows(2)
            .all(|w| (w[1][2] - w[0][2] - 0.01).abs() < 1e-12));
    }

    #[test]
    fn a_jump_breaks_the_line() {
        let start = Iso3::identity();
        let result = straight_line(
            &start,
            &[0.0],
            &Vec3::new(0.0, 0.0, 0.1),
            0.01,
            |pose, _| {
                Some(vec![if pose.translation.vector.z > 0.05 {
                    1.0
                } else {
                    0.0
                }])
            },
        );
        assert!(result.is_none());
    }
}
