//! Joint velocity and acceleration limits, as timing and the certifier read them.

use crate::error::{Error, Result};

/// Joint velocity and acceleration limits, one per joint, each positive (infinity: no limit).
#[derive(Debug, Clone, PartialEq)]
pub struct JointLimits {
    velocity: Vec<f64>,
    acceleration: Vec<f64>,
}

impl JointLimits {
    /// The limits `velocity` (rad/s or m/s) and `acceleration` (rad/s² or m/s²) of each joint.
    ///
    /// # Errors
    /// [`Error::Invalid`] (field `joint_limits`) when the lists differ in length or a limit is not
    /// positive.
    pub fn new(velocity: Vec<f64>, acceleration: Vec<f64>) -> Result<Self> {
        if velocity.len() != acceleration.len() {
            return Err(Error::Invalid {
                field: "joint_limits".into(),
                message: format!(
                    "{} velocity and {} acceleration limits",
                    velocity.len(),
                    acceleration.len()
                ),
            });
        }
        for (kind, values) in [("velocity", &velocity), ("acceleration", &acceleration)] {
            if let Some((i, v)) = values
                .iter()
                .enumerate()
                .find(|(_, v)| v.is_nan() || **v <= 0.0)
            {
                return Err(Error::Invalid {
                    field: format!("joint_limits.{kind}[{i}]"),
                    message: format!("{v}: it must be positive"),
                });
            }
        }
        Ok(JointLimits {
            velocity,
            acceleration,
        })
    }

    /// The speed limit of each joint.
    pub fn velocity(&self) -> &[f64] {
        &self.velocity
    }

    /// The acceleration limit of each joint.
    pub fn acceleration(&self) -> &[f64] {
        &self.acceleration
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn non_positive_limits_are_refused() {
        assert!(JointLimits::new(vec![0.0], vec![1.0]).is_err());
        assert!(JointLimits::new(vec![1.0], vec![f64::NAN]).is_err());
    }
}
