//! Checks of the values a world or a plan is built from; every error names the field path
//! (the scene file's keys: `balancer.tension_n`, `robot.groups[0].home_deg[2]`, ...).

use std::collections::HashSet;

use super::{Pose, Shape};
use crate::error::{Error, Result};

/// An [`Error::Invalid`] for `field`.
pub(crate) fn invalid(field: &str, message: impl Into<String>) -> Error {
    Error::Invalid {
        field: field.to_string(),
        message: message.into(),
    }
}

/// A finite number.
pub(crate) fn finite(field: &str, v: f64) -> Result<()> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(invalid(field, format!("{v} is not a finite number")))
    }
}

/// Finite numbers, each named `field[i]`.
pub(crate) fn finite_all(field: &str, values: &[f64]) -> Result<()> {
    for (i, &v) in values.iter().enumerate() {
        finite(&format!("{field}[{i}]"), v)?;
    }
    Ok(())
}

/// A finite number above 0.
pub(crate) fn positive(field: &str, v: f64) -> Result<()> {
    finite(field, v)?;
    if v > 0.0 {
        Ok(())
    } else {
        Err(invalid(field, format!("{v} must be positive")))
    }
}

/// Finite numbers above 0, each named `field[i]`.
pub(crate) fn positive_all(field: &str, values: &[f64]) -> Result<()> {
    for (i, &v) in values.iter().enumerate() {
        positive(&format!("{field}[{i}]"), v)?;
    }
    Ok(())
}

/// A finite number in `lo..=hi`, in `unit` for the message: the range of real set-ups.
pub(crate) fn within(field: &str, v: f64, lo: f64, hi: f64, unit: &str) -> Result<()> {
    finite(field, v)?;
    if (lo..=hi).contains(&v) {
        Ok(())
    } else {
        Err(invalid(
            field,
            format!("{v} {unit} is outside [{lo}, {hi}] {unit}, the range of real set-ups"),
        ))
    }
}

/// A finite number of at least 0.
pub(crate) fn non_negative(field: &str, v: f64) -> Result<()> {
    finite(field, v)?;
    if v >= 0.0 {
        Ok(())
    } else {
        Err(invalid(field, format!("{v} must not be negative")))
    }
}

/// A name or link that is not blank.
pub(crate) fn non_empty_str(field: &str, s: &str) -> Result<()> {
    if s.trim().is_empty() {
        Err(invalid(field, "must not be empty"))
    } else {
        Ok(())
    }
}

/// A list with at least one entry.
pub(crate) fn non_empty_list(field: &str, len: usize) -> Result<()> {
    if len == 0 {
        Err(invalid(field, "needs at least one entry"))
    } else {
        Ok(())
    }
}

/// Names of the entries of the list `field` are non-empty and unique.
pub(crate) fn unique_names<'n>(field: &str, names: impl Iterator<Item = &'n str>) -> Result<()> {
    let mut seen = HashSet::new();
    for (i, name) in names.enumerate() {
        let f = format!("{field}[{i}].name");
        non_empty_str(&f, name)?;
        if !seen.insert(name) {
            return Err(invalid(&f, format!("duplicate name `{name}`")));
        }
    }
    Ok(())
}

/// Largest size or distance (m) of any shape or position of a scene.
pub(crate) const MAX_LENGTH_M: f64 = 1000.0;

/// Finite positions within [`MAX_LENGTH_M`] of the origin, each named `field[i]`.
pub(crate) fn position(field: &str, values: &[f64]) -> Result<()> {
    for (i, &v) in values.iter().enumerate() {
        within(
            &format!("{field}[{i}]"),
            v,
            -MAX_LENGTH_M,
            MAX_LENGTH_M,
            "m",
        )?;
    }
    Ok(())
}

/// A positive size (m) of at most [`MAX_LENGTH_M`].
pub(crate) fn size(field: &str, v: f64) -> Result<()> {
    positive(field, v)?;
    within(field, v, 0.0, MAX_LENGTH_M, "m")
}

/// A pose with finite angles and a translation within [`MAX_LENGTH_M`] of the origin.
pub(crate) fn pose(field: &str, pose: &Pose) -> Result<()> {
    position(&format!("{field}.xyz"), &pose.xyz)?;
    finite_all(&format!("{field}.rpy_deg"), &pose.rpy_deg)
}

/// A shape with positive sizes, at a finite pose.
pub(crate) fn shape(field: &str, shape: &Shape, at: &Pose) -> Result<()> {
    match shape {
        Shape::Box { size: sides } => {
            for (i, &v) in sides.iter().enumerate() {
                size(&format!("{field}.size[{i}]"), v)?;
            }
        }
        Shape::Cylinder { radius, length } | Shape::Capsule { radius, length } => {
            size(&format!("{field}.radius"), *radius)?;
            size(&format!("{field}.length"), *length)?;
        }
        Shape::Sphere { radius } => size(&format!("{field}.radius"), *radius)?,
        Shape::Mesh { scale, .. } => positive_all(&format!("{field}.scale"), scale)?,
    }
    pose(&format!("{field}.pose"), at)
}
