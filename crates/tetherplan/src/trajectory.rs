//! A plan's timed trajectory sampled at a fixed period, for a robot controller: JSON and CSV.

use crate::error::{Error, Result};
use crate::plan::Plan;
use serde::Serialize;

/// Most samples one trajectory may have (a period too small for the plan's duration is
/// refused rather than filling the memory).
pub const MAX_SAMPLES: usize = 10_000_000;

/// One sample of the trajectory.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sample {
    /// Time (s) from the start of the plan.
    pub t: f64,
    /// Joint positions (rad or m), order of [`Trajectory::joint_names`].
    pub positions: Vec<f64>,
    /// Joint velocities (rad/s or m/s).
    pub velocities: Vec<f64>,
}

/// A plan sampled every `period_s`, its last sample at the plan's end.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Trajectory {
    /// The robot's movable joints.
    pub joint_names: Vec<String>,
    /// Time (s) between two samples.
    pub period_s: f64,
    /// The samples, in time order.
    pub samples: Vec<Sample>,
}

impl Trajectory {
    /// `plan` sampled every `period_s` seconds on the curve the robot runs ([`Plan::sample`]:
    /// exact at each sample).
    ///
    /// # Errors
    /// [`Error::Invalid`] for a period that is not a positive number or gives more than
    /// [`MAX_SAMPLES`] samples; [`Error::Plan`] for a plan without velocities.
    pub fn of(plan: &Plan, period_s: f64) -> Result<Self> {
        let field = "trajectory.period_s";
        crate::config::fields::positive(field, period_s)?;
        let duration = plan.duration();
        let count = (duration / period_s).ceil();
        if count.is_nan() || count >= MAX_SAMPLES as f64 {
            return Err(crate::config::fields::invalid(
                field,
                format!("{period_s} s gives more than {MAX_SAMPLES} samples over {duration} s"),
            ));
        }
        let count = count as usize;
        let sampler = plan.sampler();
        let samples = (0..=count)
            .map(|k| {
                let t = (k as f64 * period_s).min(duration);
                sampler
                    .at(t)
                    .map(|(positions, velocities)| Sample {
                        t,
                        positions,
                        velocities,
                    })
                    .ok_or_else(|| {
                        Error::Plan("the plan has no timed waypoints with velocities".into())
                    })
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(Trajectory {
            joint_names: plan.joint_names.clone(),
            period_s,
            samples,
        })
    }

    /// The trajectory as JSON: `{ joint_names, period_s, samples: [{ t, positions, velocities }] }`.
    pub fn to_json(&self) -> Result<String> {
        serde_json::to_string_pretty(self).map_err(|e| Error::Plan(format!("trajectory JSON: {e}")))
    }

    /// The trajectory as CSV: a header `t,<joint>,...,<joint>_velocity,...`, then one row per
    /// sample.
    pub fn to_csv(&self) -> String {
        let mut out = String::from("t");
        for name in &self.joint_names {
            out.push(',');
            out.push_str(name);
        }
        for name in &self.joint_names {
            out.push_str(&format!(",{name}_velocity"));
        }
        out.push('\n');
        for s in &self.samples {
            out.push_str(&format!("{}", s.t));
            for v in s.positions.iter().chain(&s.velocities) {
                out.push_str(&format!(",{v}"));
            }
            out.push('\n');
        }
        out
    }
}
