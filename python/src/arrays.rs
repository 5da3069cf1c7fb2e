//! Conversions between the library's types and numpy arrays: poses as 4×4 homogeneous
//! matrices (and as a scene file writes them), lists of configurations as 2-D arrays.

use nalgebra::{Matrix3, Rotation3, Translation3, UnitQuaternion};
use numpy::ndarray::Array2;
use numpy::{AllowTypeChange, IntoPyArray, PyArray2, PyArrayLike2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use tetherplan::math::Iso3;
use tetherplan::scene::Pose;

/// How far a pose's rotation block may be from orthonormal (Frobenius norm of RᵀR − I), and
/// its last row from (0, 0, 0, 1).
const POSE_TOLERANCE: f64 = 1e-6;

/// `pose` as a scene file writes it: translation and roll, pitch, yaw in degrees.
pub fn scene_pose(pose: &Iso3) -> Pose {
    let (roll, pitch, yaw) = pose.rotation.euler_angles();
    let t = pose.translation.vector;
    Pose {
        xyz: [t.x, t.y, t.z],
        rpy_deg: [roll, pitch, yaw].map(f64::to_degrees),
    }
}

/// `pose` as a 4×4 homogeneous matrix.
pub fn pose_matrix<'py>(py: Python<'py>, pose: &Iso3) -> Bound<'py, PyArray2<f64>> {
    let m = pose.to_homogeneous();
    Array2::from_shape_fn((4, 4), |(r, c)| m[(r, c)]).into_pyarray(py)
}

/// The pose of a 4×4 homogeneous matrix (anything numpy turns into one); `what` names the
/// argument in the error.
pub fn pose_from_matrix(
    matrix: PyArrayLike2<'_, f64, AllowTypeChange>,
    what: &str,
) -> PyResult<Iso3> {
    let view = matrix.as_array();
    if view.dim() != (4, 4) {
        return Err(PyValueError::new_err(format!(
            "{what}: a pose is a 4×4 homogeneous matrix, not {:?}",
            view.dim()
        )));
    }
    if view.iter().any(|v| !v.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "{what}: a pose must be finite"
        )));
    }
    let last_row = [view[(3, 0)], view[(3, 1)], view[(3, 2)], view[(3, 3)] - 1.0];
    let rotation = Matrix3::from_fn(|r, c| view[(r, c)]);
    let skew = (rotation.transpose() * rotation - Matrix3::identity()).norm();
    if last_row.iter().any(|v| v.abs() > POSE_TOLERANCE) || skew > POSE_TOLERANCE {
        return Err(PyValueError::new_err(format!(
            "{what}: not a rigid transform (its rotation block must be orthonormal with determinant 1 and its last row 0 0 0 1)"
        )));
    }
    if rotation.determinant() < 0.0 {
        return Err(PyValueError::new_err(format!(
            "{what}: the rotation block is a reflection (determinant −1)"
        )));
    }
    Ok(Iso3::from_parts(
        Translation3::new(view[(0, 3)], view[(1, 3)], view[(2, 3)]),
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(rotation)),
    ))
}

/// `rows` as a 2-D array with `columns` columns (the row count is `rows.len()`). Every row
/// must have `columns` values.
pub fn rows_array<'py>(
    py: Python<'py>,
    rows: &[Vec<f64>],
    columns: usize,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let flat: Vec<f64> = rows.iter().flatten().copied().collect();
    Array2::from_shape_vec((rows.len(), columns), flat)
        .map(|a| a.into_pyarray(py))
        .map_err(|e| PyValueError::new_err(format!("rows of unequal length: {e}")))
}
