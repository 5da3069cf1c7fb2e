//! Numeric inverse kinematics for any chain: damped least squares (Levenberg–Marquardt) on
//! [`Chain::jacobian_columns`], with seeded random restarts; for redundant chains (7-DOF
//! arms), a walk along the self-motion (the Jacobian's null space) from each solution found,
//! so that one call returns several distinct branches.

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
/// assert_eq!(s.branches, 5);
/// assert_eq!(s.budget, 1000);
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
    /// Random starts, uniform within the joint limits, tried after the seed start (until
    /// enough solutions are found or the budget is spent). Tight limits leave many poses a
    /// single in-limit solution whose basin random starts must hit, hence the default of 50;
    /// a start that stops improving ends early.
    pub restarts: usize,
    /// At most this many distinct solutions from [`NumericIk::solve_branches`] (default 5: on
    /// the Panda, 4.92 of them valid on average in `tests/panda_ik.rs`, 2026-12-24).
    pub branches: usize,
    /// Iterations one call may spend over all its starts and walks: it bounds the cost of a
    /// pose that has no solution (default 1000).
    pub budget: usize,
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
            branches: 5,
            budget: 1000,
            seed: 0,
        }
    }
}

/// Two solutions are distinct branches when they lie at least this far apart (rad, the
/// Euclidean norm of their difference).
pub const DISTINCT_BRANCHES: f64 = 0.3;

/// Length (rad, Euclidean) of one step along the self-motion before the iteration brings
/// the tip back onto the target.
const SELF_MOTION_STEP: f64 = 0.5;

/// Steps of the self-motion walk in each direction from a solution.
const SELF_MOTION_STEPS: usize = 6;

/// Damped least squares IK of one chain, within its joint limits.
#[derive(Debug, Clone)]
pub struct NumericIk {
    chain: Chain,
    settings: NumericIkSettings,
}

/// Iterations over which a start must cut its squared error by [`STALL_FACTOR`] to go on
/// (4: a start that fails is dropped sooner, and on the Panda's bench poses no fewer
/// branches are found; 3 begins to lose some).
const STALL_ITERATIONS: usize = 4;

/// Random configurations drawn for each random start, of which the search iterates from the
/// one whose tip lies nearest the target: a forward-kinematics pass each (about 0.3 µs on
/// the Panda) against some 20 iterations for a start that fails (4: fewer starts fail, 8
/// gains little more on the Panda's bench poses).
const START_CANDIDATES: usize = 4;

/// See [`STALL_ITERATIONS`].
const STALL_FACTOR: f64 = 0.5;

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
    /// range (no iterations, a tolerance that is not positive, a negative damping, no branch
    /// or no budget) or when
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
        if settings.branches == 0 {
            return Err(bad("branches", "must be at least 1"));
        }
        if settings.budget == 0 {
            return Err(bad("budget", "must be at least 1"));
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
    /// [`NumericIkSettings::restarts`] random starts, within [`NumericIkSettings::budget`]
    /// iterations. `None` when no start converges, when the target lies beyond the chain's
    /// reach, or when `seed_q` does not have one value per joint. Deterministic.
    pub fn solve(&self, target: &Iso3, seed_q: &[f64]) -> Option<Vec<f64>> {
        self.search(target, seed_q, 1).into_iter().next()
    }

    /// Up to [`NumericIkSettings::branches`] solutions (as [`NumericIk::solve`]'s), pairwise
    /// at least [`DISTINCT_BRANCHES`] apart, the one iterated from `seed_q` first when it
    /// converges. From each solution the search walks along the self-motion both ways (steps
    /// in the Jacobian's null space, each brought back onto the target), so a redundant
    /// chain yields several branches of one pose; random starts find the others. Empty when
    /// no solution is found within the budget. Deterministic.
    pub fn solve_branches(&self, target: &Iso3, seed_q: &[f64]) -> Vec<Vec<f64>> {
        self.search(target, seed_q, self.settings.branches)
    }

    /// The search of [`NumericIk::solve_branches`], stopping at `wanted` solutions.
    fn search(&self, target: &Iso3, seed_q: &[f64], wanted: usize) -> Vec<Vec<f64>> {
        let n = self.chain.dof();
        let mut found: Vec<Vec<f64>> = Vec::new();
        if seed_q.len() != n || wanted == 0 || !self.within_reach(target) {
            return found;
        }
        let mut work = Work {
            budget: self.settings.budget,
            columns: Vec::with_capacity(n),
        };
        let mut rng = ChaCha8Rng::seed_from_u64(self.settings.seed);
        for start in 0..=self.settings.restarts {
            if found.len() >= wanted || work.budget == 0 {
                break;
            }
            let q = if start == 0 {
                seed_q
                    .iter()
                    .enumerate()
                    .map(|(i, &v)| self.clamp(i, v))
                    .collect()
            } else {
                self.random_start(target, &mut rng)
            };
            let Some(q) = self.iterate(target, q, &mut work) else {
                continue;
            };
            if !is_new(&found, &q) {
                continue;
            }
            found.push(q.clone());
            if n > 6 {
                self.walk(target, &q, wanted, &mut found, &mut work);
            }
        }
        found
    }

    /// Walks the self-motion from solution `from` both ways, adding each new solution to
    /// `found` until it holds `wanted`, a step fails to converge or lands on a known one.
    fn walk(
        &self,
        target: &Iso3,
        from: &[f64],
        wanted: usize,
        found: &mut Vec<Vec<f64>>,
        work: &mut Work,
    ) {
        for sign in [1.0, -1.0] {
            let mut q = from.to_vec();
            // The first step follows the null space's projection of the all-ones direction,
            // later ones the previous step, so the walk keeps its way.
            let mut heading = DVector::from_element(q.len(), sign);
            for _ in 0..SELF_MOTION_STEPS {
                if found.len() >= wanted || work.budget == 0 {
                    return;
                }
                self.chain.jacobian_columns(&q, &mut work.columns);
                let Some(step) = null_space_step(&work.columns, &heading) else {
                    break;
                };
                let start: Vec<f64> = (0..q.len())
                    .map(|i| self.clamp(i, q[i] + step[i]))
                    .collect();
                let Some(next) = self.iterate(target, start, work) else {
                    break;
                };
                if !is_new(found, &next) {
                    break;
                }
                heading = DVector::from_iterator(q.len(), next.iter().zip(&q).map(|(a, b)| a - b));
                found.push(next.clone());
                q = next;
            }
        }
    }

    /// Whether the target's position lies within the reach of a chain of revolute joints
    /// (the sum of its link lengths from the first joint's origin); always for a chain with
    /// a prismatic joint.
    fn within_reach(&self, target: &Iso3) -> bool {
        let joints = self.chain.joints();
        if joints.iter().any(|j| j.prismatic) {
            return true;
        }
        let reach: f64 = joints
            .iter()
            .skip(1)
            .map(|j| j.origin.translation.vector.norm())
            .sum::<f64>()
            + self.chain.tip_offset().translation.vector.norm();
        let first = joints[0].origin.translation.vector;
        (target.translation.vector - first).norm() <= reach + self.settings.tolerance_position
    }

    /// A random start: of [`START_CANDIDATES`] configurations drawn uniformly within the
    /// joint limits, the one whose tip lies nearest the position of `target`.
    fn random_start(&self, target: &Iso3, rng: &mut ChaCha8Rng) -> Vec<f64> {
        let gap =
            |q: &[f64]| (self.chain.fk(q).translation.vector - target.translation.vector).norm();
        let mut best = self.uniform_start(rng);
        let mut nearest = gap(&best);
        for _ in 1..START_CANDIDATES {
            let q = self.uniform_start(rng);
            let d = gap(&q);
            if d < nearest {
                (best, nearest) = (q, d);
            }
        }
        best
    }

    /// A configuration drawn uniformly within the joint limits (0, clamped, for an unbounded
    /// joint).
    fn uniform_start(&self, rng: &mut ChaCha8Rng) -> Vec<f64> {
        (0..self.chain.dof())
            .map(|i| {
                let (lo, hi) = (self.chain.lower()[i], self.chain.upper()[i]);
                let v = lo + rng.random::<f64>() * (hi - lo);
                if v.is_finite() {
                    v
                } else {
                    self.clamp(i, 0.0)
                }
            })
            .collect()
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

    /// Levenberg–Marquardt from `q`, projecting every step onto the joint limits, spending
    /// at most [`NumericIkSettings::max_iterations`] of `work`'s budget.
    fn iterate(&self, target: &Iso3, mut q: Vec<f64>, work: &mut Work) -> Option<Vec<f64>> {
        let n = q.len();
        let mut err = pose_error(&self.chain.jacobian_columns(&q, &mut work.columns), target);
        let mut cost = err.0.norm_squared() + err.1.norm_squared();
        let mut lambda = self.settings.damping.max(DAMPING_RANGE.0);
        let mut columns = Vec::with_capacity(n);
        let mut trial = q.clone();
        let mut checkpoint = cost;
        for iteration in 1..=self.settings.max_iterations {
            if self.converged(&err) {
                return Some(q);
            }
            if work.budget == 0 {
                return None;
            }
            if iteration % STALL_ITERATIONS == 0 {
                // A start that converges gains orders of magnitude in a few iterations; one
                // that has not halved its error in this many is caught (often against a
                // limit): its budget goes to other starts.
                if cost > STALL_FACTOR * checkpoint {
                    return None;
                }
                checkpoint = cost;
            }
            work.budget -= 1;
            let e = Vector6::new(err.0.x, err.0.y, err.0.z, err.1.x, err.1.y, err.1.z);
            let Some(y) = damped_gram(&work.columns, lambda)
                .cholesky()
                .map(|c| c.solve(&e))
            else {
                lambda = (lambda * 4.0).min(DAMPING_RANGE.1);
                continue;
            };
            for (i, t) in trial.iter_mut().enumerate() {
                *t = self.clamp(i, q[i] + work.columns[i].dot(&y));
            }
            let trial_err = pose_error(&self.chain.jacobian_columns(&trial, &mut columns), target);
            let trial_cost = trial_err.0.norm_squared() + trial_err.1.norm_squared();
            if trial_cost < cost {
                std::mem::swap(&mut q, &mut trial);
                std::mem::swap(&mut work.columns, &mut columns);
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

/// What one call's iterations share: the iterations left, and the Jacobian columns at the
/// current configuration.
struct Work {
    budget: usize,
    columns: Vec<Vector6<f64>>,
}

/// J Jᵀ + λ² I for the Jacobian of `columns`.
fn damped_gram(columns: &[Vector6<f64>], lambda: f64) -> Matrix6<f64> {
    columns
        .iter()
        .fold(Matrix6::identity() * (lambda * lambda), |a, c| {
            a + c * c.transpose()
        })
}

/// A step of length [`SELF_MOTION_STEP`] along `heading` projected onto the null space of
/// the Jacobian of `columns` (I − J⁺J), or `None` when the projection all but vanishes.
fn null_space_step(columns: &[Vector6<f64>], heading: &DVector<f64>) -> Option<DVector<f64>> {
    let jz: Vector6<f64> = columns
        .iter()
        .zip(heading.iter())
        .fold(Vector6::zeros(), |s, (c, h)| s + c * *h);
    let y = damped_gram(columns, 0.0).cholesky()?.solve(&jz);
    let projected = DVector::from_iterator(
        columns.len(),
        columns
            .iter()
            .zip(heading.iter())
            .map(|(c, h)| h - c.dot(&y)),
    );
    let norm = projected.norm();
    (norm > 1e-6 * heading.norm().max(1.0)).then(|| projected * (SELF_MOTION_STEP / norm))
}

/// Whether `q` lies at least [`DISTINCT_BRANCHES`] from every solution in `found`.
fn is_new(found: &[Vec<f64>], q: &[f64]) -> bool {
    found
        .iter()
        .all(|f| super::distance2(f, q) >= DISTINCT_BRANCHES * DISTINCT_BRANCHES)
}
