//! Numeric inverse kinematics for any chain: damped least squares (Levenberg–Marquardt) on
//! [`Chain::fk`] and [`Chain::jacobian`], with seeded random restarts.

use crate::error::{Error, Result};
use crate::math::{Iso3, Vec3};
use crate::robot::chain::Chain;
use nalgebra::{DVector, Matrix6, Vector6};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Settings of [`NumericIk`].
///
/// ```
/// let s = tetherplan::robot::ik::NumericIkSettings::default();
/// assert_eq!(s.max_iterations, 100);
/// assert_eq!(s.tolerance_position, 1e-9);
/// assert_eq!(s.tolerance_rotation, 1e-9);
/// assert_eq!(s.damping, 1e-2);
/// assert_eq!(s.restarts, 50);
/// assert_eq!(s.seed, 0);
/// ```
#[derive(Debug, Clone, PartialEq, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct NumericIkSettings {
    /// Iterations per start (each iteration evaluates one step; rejected steps count).
    pub max_iterations: usize,
    /// Converged when the tip position error is at most this (m). Default 1e-9 m: the
    /// Gauss–Newton end of the iteration converges quadratically, so a tight tolerance costs
    /// one or two extra iterations and makes numeric solutions as exact as closed-form ones.
    pub tolerance_position: f64,
    /// Converged when the tip rotation error is at most this (rad). Default 1e-9 rad.
    pub tolerance_rotation: f64,
    /// Initial damping λ of the step Δq = Jᵀ (J Jᵀ + λ² I)⁻¹ e (λ in the units of the error,
    /// m or rad); it is halved after an accepted step and quadrupled after a rejected one.
    pub damping: f64,
    /// Random starts, uniform within the joint limits, tried after the seed start fails.
    /// Tight limits leave many poses a single in-limit solution whose basin random starts
    /// must hit, hence the default of 50; a start that stops improving ends early.
    pub restarts: usize,
    /// Seed of the random starts: a solve depends only on its inputs and this seed.
    pub seed: u64,
}

impl Default for NumericIkSettings {
    fn default() -> Self {
        NumericIkSettings {
            max_iterations: 100,
            tolerance_position: 1e-9,
            tolerance_rotation: 1e-9,
            damping: 1e-2,
            restarts: 50,
            seed: 0,
        }
    }
}

/// Damped least squares IK of one chain, within its joint limits.
#[derive(Debug, Clone)]
pub struct NumericIk {
    chain: Chain,
    settings: NumericIkSettings,
}

/// Smallest and largest damping used while iterating.
const DAMPING_RANGE: (f64, f64) = (1e-12, 1e6);

/// Position and rotation error (base frame) from `current` to `target`.
fn pose_error(current: &Iso3, target: &Iso3) -> (Vec3, Vec3) {
    let dp = target.translation.vector - current.translation.vector;
    let dr = (target.rotation * current.rotation.inverse()).scaled_axis();
    (dp, dr)
}

impl NumericIk {
    /// Numeric IK for `chain`; fails with [`Error::Ik`] naming the setting that is out of
    /// range (no iterations, a tolerance that is not positive, a negative damping) or when
    /// the chain's limits are not one ordered pair per joint.
    pub fn new(chain: &Chain, settings: NumericIkSettings) -> Result<Self> {
        let bad = |field: &str, why: &str| Error::Ik(format!("numeric IK setting `{field}` {why}"));
        if settings.max_iterations == 0 {
            return Err(bad("max_iterations", "must be at least 1"));
        }
        if !(settings.tolerance_position > 0.0 && settings.tolerance_position.is_finite()) {
            return Err(bad("tolerance_position", "must be a positive number"));
        }
        if !(settings.tolerance_rotation > 0.0 && settings.tolerance_rotation.is_finite()) {
            return Err(bad("tolerance_rotation", "must be a positive number"));
        }
        if !(settings.damping >= 0.0 && settings.damping.is_finite()) {
            return Err(bad("damping", "must be a non-negative number"));
        }
        super::ur::check_limits(chain)?;
        Ok(NumericIk {
            chain: chain.clone(),
            settings,
        })
    }

    /// The chain.
    pub fn chain(&self) -> &Chain {
        &self.chain
    }

    /// The settings.
    pub fn settings(&self) -> &NumericIkSettings {
        &self.settings
    }

    /// A configuration within the joint limits whose tip pose (chain base frame) is `target`
    /// within the tolerances: iterates from `seed_q` (clamped into the limits), then from
    /// [`NumericIkSettings::restarts`] random starts. `None` when no start converges or when
    /// `seed_q` does not have one value per joint. Deterministic.
    pub fn solve(&self, target: &Iso3, seed_q: &[f64]) -> Option<Vec<f64>> {
        if seed_q.len() != self.chain.dof() {
            return None;
        }
        let start: Vec<f64> = seed_q
            .iter()
            .enumerate()
            .map(|(i, &v)| self.clamp(i, v))
            .collect();
        if let Some(q) = self.iterate(target, start) {
            return Some(q);
        }
        let mut rng = ChaCha8Rng::seed_from_u64(self.settings.seed);
        for _ in 0..self.settings.restarts {
            let start = (0..self.chain.dof())
                .map(|i| {
                    let (lo, hi) = (self.chain.lower()[i], self.chain.upper()[i]);
                    let v = lo + rng.random::<f64>() * (hi - lo);
                    if v.is_finite() {
                        v
                    } else {
                        self.clamp(i, 0.0)
                    }
                })
                .collect();
            if let Some(q) = self.iterate(target, start) {
                return Some(q);
            }
        }
        None
    }

    /// Value `v` of joint `i` clamped into its limits (non-finite values become 0 first).
    fn clamp(&self, i: usize, v: f64) -> f64 {
        let v = if v.is_finite() { v } else { 0.0 };
        v.clamp(self.chain.lower()[i], self.chain.upper()[i])
    }

    fn converged(&self, (dp, dr): &(Vec3, Vec3)) -> bool {
        dp.norm() <= self.settings.tolerance_position
            && dr.norm() <= self.settings.tolerance_rotation
    }

    /// Levenberg–Marquardt from `q`, projecting every step onto the joint limits.
    fn iterate(&self, target: &Iso3, mut q: Vec<f64>) -> Option<Vec<f64>> {
        let mut err = pose_error(&self.chain.fk(&q), target);
        let mut cost = err.0.norm_squared() + err.1.norm_squared();
        let mut lambda = self.settings.damping.max(DAMPING_RANGE.0);
        let mut trial = q.clone();
        for _ in 0..self.settings.max_iterations {
            if self.converged(&err) {
                return Some(q);
            }
            let jac = self.chain.jacobian(&q);
            let e = Vector6::new(err.0.x, err.0.y, err.0.z, err.1.x, err.1.y, err.1.z);
            let a: Matrix6<f64> = &jac * jac.transpose() + Matrix6::identity() * (lambda * lambda);
            let Some(y) = a.cholesky().map(|c| c.solve(&e)) else {
                lambda = (lambda * 4.0).min(DAMPING_RANGE.1);
                continue;
            };
            let dq: DVector<f64> = jac.transpose() * y;
            for (i, t) in trial.iter_mut().enumerate() {
                *t = self.clamp(i, q[i] + dq[i]);
            }
            let trial_err = pose_error(&self.chain.fk(&trial), target);
            let trial_cost = trial_err.0.norm_squared() + trial_err.1.norm_squared();
            if trial_cost < cost {
                std::mem::swap(&mut q, &mut trial);
                err = trial_err;
                cost = trial_cost;
                lambda = (lambda * 0.5).max(DAMPING_RANGE.0);
            } else if lambda >= DAMPING_RANGE.1 {
                // Steps of any size fail to improve: a local minimum (often against a limit).
                return None;
            } else {
                lambda = (lambda * 4.0).min(DAMPING_RANGE.1);
            }
        }
        self.converged(&err).then_some(q)
    }
}
