//! Antipodal contact pairs on the tool's surface and the gripper frames that grasp them.

use super::surface::{Surface, SurfacePoint};
use crate::math::{Iso3, Point3, UnitQuat, Vec3};
use nalgebra::{Matrix3, Rotation3, Translation3};

/// Two finger contacts on one line, both within the friction cone.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ContactPair {
    /// Midpoint of the two contacts: the grasp centre.
    pub centre: Point3,
    /// Unit closing direction (from the second contact towards the sampled one).
    pub axis: Vec3,
    /// Angle (rad) between the second contact's inward normal and the contact line.
    pub misalignment: f64,
}

/// Limits a contact pair must satisfy.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PairLimits {
    pub min_width: f64,
    pub max_width: f64,
    pub cos_cone: f64,
}

/// The antipodal pair through `p` along its normal, if the fingers closing along that
/// normal would touch `p` first and an opposite contact within the limits.
pub(crate) fn contact_pair(
    surface: &Surface,
    p: &SurfacePoint,
    limits: &PairLimits,
) -> Option<ContactPair> {
    let tol = 1e-6 + 1e-4 * surface.radius;
    let n = p.normal;
    // Something else on the line would be touched before `p`.
    let first = surface.entry_along(p.point, n)?;
    if (first.point - p.point).norm() > tol {
        return None;
    }
    let opposite = surface.entry_along(p.point, -n)?;
    let width = (p.point - opposite.point).dot(&n);
    if width <= tol || width < limits.min_width || width > limits.max_width {
        return None;
    }
    let cos = (-opposite.normal).dot(&n).clamp(-1.0, 1.0);
    if cos < limits.cos_cone {
        return None;
    }
    Some(ContactPair {
        centre: nalgebra::center(&p.point, &opposite.point),
        axis: n,
        misalignment: cos.acos(),
    })
}

/// TCP frames grasping `pair`: x along the closing axis, the approach z turned about x by
/// `phase + 2πk/rolls` for k in `0..rolls`, y = z × x.
pub(crate) fn roll_frames(pair: &ContactPair, rolls: usize, phase: f64) -> Vec<Iso3> {
    let x = pair.axis;
    // Any unit vector ⟂ x: cross x with the world axis it is least aligned with.
    let least = x.iamin();
    let u = x.cross(&Vec3::ith(least, 1.0)).normalize();
    let w = x.cross(&u);
    (0..rolls)
        .map(|k| {
            let angle = phase + std::f64::consts::TAU * k as f64 / rolls as f64;
            let z = u * angle.cos() + w * angle.sin();
            let y = z.cross(&x);
            let rotation = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, y, z]));
            Iso3::from_parts(
                Translation3::from(pair.centre.coords),
                UnitQuat::from_rotation_matrix(&rotation),
            )
        })
        .collect()
}
