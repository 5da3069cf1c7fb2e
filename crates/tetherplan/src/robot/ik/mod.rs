//! Inverse kinematics of a [`Chain`]: closed form for UR-type arms ([`UrIk`]), damped least
//! squares for any chain ([`NumericIk`]), behind one [`Ik`] API.

pub mod numeric;
pub mod ur;

pub use numeric::{NumericIk, NumericIkSettings, DISTINCT_BRANCHES};
pub use ur::{IkSolutions, UrIk, UrParams};

pub use crate::config::IkKind;
use crate::error::{Error, Result};
use crate::math::Iso3;
use crate::robot::chain::Chain;

/// An IK solver for one chain.
// One solver per arm: the closed form's inline tables are not worth a box.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone)]
pub enum Ik {
    /// Closed form, all branches.
    Ur(UrIk),
    /// Numeric: several branches per call ([`NumericIk::solve_branches`]).
    Numeric(NumericIk),
}

/// The IK solver of `kind` for `chain` (numeric IK with [`NumericIkSettings::default`]).
///
/// Fails with [`Error::Ik`] when `kind` is [`IkKind::Ur`] and the chain is not UR-like.
pub fn for_chain(chain: &Chain, kind: IkKind) -> Result<Ik> {
    Ok(match kind {
        IkKind::Ur => Ik::Ur(UrIk::new(chain)?),
        IkKind::Numeric => Ik::Numeric(NumericIk::new(chain, NumericIkSettings::default())?),
    })
}

impl Ik {
    /// Joint configurations (within the joint limits) whose tip pose in the chain base frame
    /// is `target`, sorted by Euclidean distance to `reference`.
    ///
    /// [`Ik::Ur`] returns every analytic branch (at most 8), each wrapped by multiples of 2π
    /// closest to `reference`; [`Ik::Numeric`] the distinct branches of
    /// [`NumericIk::solve_branches`], iterated from `reference` as the seed and along the
    /// self-motion of a redundant chain. Empty when the pose is unreachable (or, numerically, not
    /// found). Fails with [`Error::Ik`] when `reference` does not have one value per joint.
    pub fn solve_all(&self, target: &Iso3, reference: &[f64]) -> Result<Vec<Vec<f64>>> {
        let mut out: Vec<Vec<f64>> = match self {
            Ik::Ur(ik) => self
                .closed_form(ik, target, reference)?
                .iter()
                .map(|q| q.to_vec())
                .collect(),
            Ik::Numeric(ik) => {
                if reference.len() != ik.chain().dof() {
                    return Err(self.length_error(reference));
                }
                ik.solve_branches(target, reference)
            }
        };
        out.sort_by(|a, b| distance2(a, reference).total_cmp(&distance2(b, reference)));
        Ok(out)
    }

    /// The solution of [`Ik::solve_all`] closest to `reference`, if any; numerically, the
    /// first solution [`NumericIk::solve`] finds (iterated from `reference` first), without
    /// the search for other branches.
    pub fn solve_nearest(&self, target: &Iso3, reference: &[f64]) -> Result<Option<Vec<f64>>> {
        match self {
            Ik::Numeric(ik) => {
                if reference.len() != ik.chain().dof() {
                    return Err(self.length_error(reference));
                }
                Ok(ik.solve(target, reference))
            }
            // The first of the closest, as the stable sort of `solve_all` puts first.
            Ik::Ur(ik) => Ok(self
                .closed_form(ik, target, reference)?
                .iter()
                .min_by(|a, b| {
                    distance2(&a[..], reference).total_cmp(&distance2(&b[..], reference))
                })
                .map(|q| q.to_vec())),
        }
    }

    /// The closed form's branches of `target`, in its own order.
    fn closed_form(&self, ik: &UrIk, target: &Iso3, reference: &[f64]) -> Result<IkSolutions> {
        let reference: &[f64; 6] = reference
            .try_into()
            .map_err(|_| self.length_error(reference))?;
        let mut solutions = IkSolutions::new();
        ik.solve_into(target, reference, &mut solutions);
        Ok(solutions)
    }

    /// Number of joints of the chain.
    pub fn dof(&self) -> usize {
        match self {
            Ik::Ur(_) => 6,
            Ik::Numeric(ik) => ik.chain().dof(),
        }
    }

    fn length_error(&self, reference: &[f64]) -> Error {
        Error::Ik(format!(
            "reference configuration has {} values, the chain has {} joints",
            reference.len(),
            self.dof()
        ))
    }
}

/// The squared Euclidean distance between two configurations.
pub(super) fn distance2(q: &[f64], reference: &[f64]) -> f64 {
    q.iter()
        .zip(reference)
        .map(|(a, b)| (a - b) * (a - b))
        .sum()
}
