//! Closed-form inverse kinematics of UR-type 6R arms (UR3, UR5, UR10 and their e-series).
//!
//! [`UrIk::new`] derives a standard Denavit–Hartenberg model with the UR twist angles
//! α = (π/2, 0, 0, π/2, −π/2, 0) from the chain's geometry at q = 0, whatever URDF
//! convention the chain was written in:
//!
//! ```text
//! chain.fk(q) = base · A1(θ1) · … · A6(θ6) · tip,   θi = signs[i] · q[i] + offsets[i],
//! Ai(θ) = Rz(θ) · Tz(di) · Tx(ai) · Rx(αi),  with a1 = d2 = d3 = a4 = a5 = a6 = 0.
//! ```
//!
//! Conventions of the derivation (any chain that fits the structure gets a valid model;
//! these rules only pick one of the equivalent ones):
//! - DH frame 0 sits at the foot of the perpendicular to axis 1 from the origin of joint 1's
//!   frame (for a URDF, usually the base link or the shoulder); its x axis is x1 at q = 0,
//!   so `offsets[0] = 0`.
//! - The DH z axes are the joint axes with signs chosen so that d1, d4, d5 and d6 are
//!   non-negative; `signs[i]` is −1 where the DH z axis is opposite to the chain's axis.
//! - x2 and x3 point along the links with the sign that keeps them closest to x1 at q = 0
//!   (for the official UR parameters this gives a2, a3 < 0).
//! - d6 reaches the foot of the perpendicular from the chain tip origin to axis 6, so it
//!   includes a tool offset along the flange axis; `tip` holds the rest (rotation and any
//!   off-axis offset). DH frame 6 has x6 = x5 at q = 0, so `offsets[5] = 0`.
//!
//! [`UrIk::solve_into`] returns one solution per analytic branch (shoulder left/right ×
//! wrist flip × elbow up/down, at most 8), each mapped into the joint limits with the
//! multiple of 2π that brings it closest to a reference configuration; branches without an
//! in-limit variant are dropped, and coinciding branches (at singularities) are reported
//! once. Every returned solution has been checked against the DH model to reproduce the
//! target within [`VERIFY_TOL`].

use crate::error::{Error, Result};
use crate::math::{Iso3, UnitQuat, Vec3};
use crate::robot::chain::Chain;
use nalgebra::{Matrix3, Rotation3, Translation3};
use std::f64::consts::{PI, TAU};

/// Tolerance of the structure checks: |cos| between axes that must be perpendicular or
/// parallel, and the distance (m) between axes that must intersect.
pub const STRUCTURE_TOL: f64 = 1e-9;
/// Tolerance (m for the tip position, rad for the tip rotation) of the checks that the DH
/// model reproduces `Chain::fk` and that each IK solution reproduces its target.
pub const VERIFY_TOL: f64 = 1e-9;
/// A solution up to this far (rad) outside a joint limit is clamped onto it.
const LIMIT_EPS: f64 = 1e-10;
/// Below this, |sin θ5| is a wrist singularity and θ6 is taken from the reference.
const WRIST_SINGULAR: f64 = 1e-10;
/// Cosines up to this far beyond ±1 (rounding at a singularity) are clamped.
const COS_SLACK: f64 = 1e-9;
/// Shorter planar distances (m) are degenerate.
const TINY: f64 = 1e-12;

/// Twist angles of the UR DH model as (cos α, sin α).
const ALPHA: [(f64, f64); 6] = [
    (0.0, 1.0),
    (1.0, 0.0),
    (1.0, 0.0),
    (0.0, 1.0),
    (0.0, -1.0),
    (1.0, 0.0),
];

/// The DH model of a UR-type arm, derived by [`UrIk::new`] (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct UrParams {
    /// Offset along axis 1 from DH frame 0 to the shoulder (m).
    pub d1: f64,
    /// Upper arm length (m, signed).
    pub a2: f64,
    /// Forearm length (m, signed).
    pub a3: f64,
    /// Total offset along the parallel axes 2–4 (m).
    pub d4: f64,
    /// Offset along axis 5 from axis 4 to axis 6 (m).
    pub d5: f64,
    /// Offset along axis 6 from axis 5 to DH frame 6 (m), including a tool offset on axis 6.
    pub d6: f64,
    /// DH frame 0 in the chain base frame.
    pub base: Iso3,
    /// The chain tip in DH frame 6.
    pub tip: Iso3,
    /// DH angle at chain q = 0, per joint (rad).
    pub offsets: [f64; 6],
    /// +1 where the DH z axis is the chain's joint axis, −1 where it is opposite.
    pub signs: [f64; 6],
}

/// Up to 8 IK solutions stored inline (no heap allocation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkSolutions {
    q: [[f64; 6]; 8],
    len: usize,
}

impl Default for IkSolutions {
    fn default() -> Self {
        Self::new()
    }
}

impl IkSolutions {
    /// Maximum number of solutions: one per analytic branch.
    pub const CAPACITY: usize = 8;

    /// An empty set.
    pub const fn new() -> Self {
        IkSolutions {
            q: [[0.0; 6]; 8],
            len: 0,
        }
    }

    /// Number of solutions.
    pub fn len(&self) -> usize {
        self.len
    }

    /// `true` when there is no solution.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The solutions.
    pub fn as_slice(&self) -> &[[f64; 6]] {
        &self.q[..self.len]
    }

    /// Iterates over the solutions.
    pub fn iter(&self) -> std::slice::Iter<'_, [f64; 6]> {
        self.as_slice().iter()
    }

    fn clear(&mut self) {
        self.len = 0;
    }

    /// Adds `q` unless an equal solution (within 1e-9 per joint) is already stored.
    fn push_distinct(&mut self, q: [f64; 6]) {
        let duplicate = self
            .as_slice()
            .iter()
            .any(|s| s.iter().zip(&q).all(|(a, b)| (a - b).abs() < 1e-9));
        if !duplicate && self.len < Self::CAPACITY {
            self.q[self.len] = q;
            self.len += 1;
        }
    }
}

impl<'a> IntoIterator for &'a IkSolutions {
    type Item = &'a [f64; 6];
    type IntoIter = std::slice::Iter<'a, [f64; 6]>;
    fn into_iter(self) -> Self::IntoIter {
        self.iter()
    }
}

/// An angle kept as its cosine and sine, so that sums and differences need no trigonometry.
#[derive(Debug, Clone, Copy)]
struct Angle {
    c: f64,
    s: f64,
}

impl Angle {
    fn of(value: f64) -> Self {
        let (s, c) = value.sin_cos();
        Angle { c, s }
    }

    /// The direction of (x, y); callers make sure it is not the zero vector.
    fn of_xy(x: f64, y: f64) -> Self {
        let inv = 1.0 / norm2(x, y);
        Angle {
            c: x * inv,
            s: y * inv,
        }
    }

    fn add(self, o: Angle) -> Self {
        Angle {
            c: self.c * o.c - self.s * o.s,
            s: self.s * o.c + self.c * o.s,
        }
    }

    fn sub(self, o: Angle) -> Self {
        Angle {
            c: self.c * o.c + self.s * o.s,
            s: self.s * o.c - self.c * o.s,
        }
    }

    fn value(self) -> f64 {
        self.s.atan2(self.c)
    }
}

/// A rigid transform as a rotation matrix and a translation (cheaper to chain than [`Iso3`]).
#[derive(Debug, Clone, Copy)]
struct Tf {
    r: Matrix3<f64>,
    p: Vec3,
}

impl Tf {
    fn from_iso(iso: &Iso3) -> Self {
        Tf {
            r: iso.rotation.to_rotation_matrix().into_inner(),
            p: iso.translation.vector,
        }
    }

    fn to_iso(self) -> Iso3 {
        let rotation = UnitQuat::from_rotation_matrix(&Rotation3::from_matrix_unchecked(self.r));
        Iso3::from_parts(Translation3::from(self.p), rotation)
    }

    fn mul(&self, o: &Tf) -> Tf {
        Tf {
            r: self.r * o.r,
            p: self.r * o.p + self.p,
        }
    }

    fn inverse(&self) -> Tf {
        let rt = self.r.transpose();
        Tf {
            r: rt,
            p: -(rt * self.p),
        }
    }

    /// Rz(θ) · Tz(d) · Tx(a) · Rx(α), with α given as (cos α, sin α).
    fn dh(t: Angle, d: f64, a: f64, (ca, sa): (f64, f64)) -> Tf {
        #[rustfmt::skip]
        let r = Matrix3::new(
            t.c, -t.s * ca, t.s * sa,
            t.s, t.c * ca, -t.c * sa,
            0.0, sa, ca,
        );
        Tf {
            r,
            p: Vec3::new(a * t.c, a * t.s, d),
        }
    }
}

/// Closed-form IK of a UR-type 6R chain (see the module documentation).
#[derive(Debug, Clone)]
pub struct UrIk {
    params: UrParams,
    d: [f64; 6],
    a: [f64; 6],
    base_inv: Tf,
    tip_inv: Tf,
    /// Tip origin in DH frame 6: the point whose position the verification compares.
    tip_point: Vec3,
    lower: [f64; 6],
    upper: [f64; 6],
}

/// A joint axis at q = 0 in the chain base frame.
#[derive(Debug, Clone, Copy)]
struct Line {
    p: Vec3,
    u: Vec3,
}

impl Line {
    fn project(&self, x: &Vec3) -> Vec3 {
        self.p + self.u * (x - self.p).dot(&self.u)
    }
}

fn ik_err(chain: &Chain, msg: String) -> Error {
    Error::Ik(format!(
        "chain `{}` is not a UR-type arm: {msg}",
        chain.name()
    ))
}

fn sign_of(x: f64) -> f64 {
    if x < 0.0 {
        -1.0
    } else {
        1.0
    }
}

/// Checks that `chain` has one ordered, non-NaN pair of limits per joint.
pub(crate) fn check_limits(chain: &Chain) -> Result<()> {
    let n = chain.dof();
    if chain.lower().len() != n || chain.upper().len() != n {
        return Err(Error::Ik(format!(
            "chain `{}` has {n} joints but {} lower and {} upper limits",
            chain.name(),
            chain.lower().len(),
            chain.upper().len()
        )));
    }
    for (j, (lo, hi)) in chain
        .joints()
        .iter()
        .zip(chain.lower().iter().zip(chain.upper()))
    {
        if lo.is_nan() || hi.is_nan() || lo > hi {
            return Err(Error::Ik(format!(
                "chain `{}`: joint `{}` has invalid limits [{lo}, {hi}]",
                chain.name(),
                j.name
            )));
        }
    }
    Ok(())
}

/// The point where lines `l` and `m` (joint numbers `i`, `j`) intersect.
fn intersection(chain: &Chain, l: &Line, m: &Line, i: usize, j: usize) -> Result<Vec3> {
    let w = l.p - m.p;
    let b = l.u.dot(&m.u);
    let den = 1.0 - b * b;
    if den < STRUCTURE_TOL {
        return Err(ik_err(
            chain,
            format!("axes of joints {i} and {j} are parallel, they must intersect"),
        ));
    }
    let (dl, dm) = (l.u.dot(&w), m.u.dot(&w));
    let on_l = l.p + l.u * ((b * dm - dl) / den);
    let on_m = m.p + m.u * ((dm - b * dl) / den);
    let gap = (on_l - on_m).norm();
    if gap > STRUCTURE_TOL {
        return Err(ik_err(
            chain,
            format!("axes of joints {i} and {j} must intersect, they are {gap:e} m apart"),
        ));
    }
    Ok((on_l + on_m) * 0.5)
}

fn check_perpendicular(chain: &Chain, l: &Line, m: &Line, i: usize, j: usize) -> Result<()> {
    let c = l.u.dot(&m.u);
    if c.abs() > STRUCTURE_TOL {
        return Err(ik_err(
            chain,
            format!("axes of joints {i} and {j} must be perpendicular (cos = {c:e})"),
        ));
    }
    Ok(())
}

fn check_parallel(chain: &Chain, l: &Line, m: &Line, i: usize, j: usize) -> Result<()> {
    let s = l.u.cross(&m.u).norm();
    if s > STRUCTURE_TOL {
        return Err(ik_err(
            chain,
            format!("axes of joints {i} and {j} must be parallel (sin = {s:e})"),
        ));
    }
    Ok(())
}

/// Signed angle from `from` to `to` about `axis` (all unit, `from` and `to` ⟂ `axis`).
fn angle_about(from: &Vec3, to: &Vec3, axis: &Vec3) -> f64 {
    from.cross(to).dot(axis).atan2(from.dot(to))
}

/// The link direction from `from` to `to` (⟂ to the parallel axes), oriented towards `prev`.
fn link_axis(
    chain: &Chain,
    from: &Vec3,
    to: &Vec3,
    prev: &Vec3,
    name: &str,
) -> Result<(Vec3, f64)> {
    let v = to - from;
    let len = v.norm();
    if len < STRUCTURE_TOL {
        return Err(ik_err(
            chain,
            format!("{name} is zero: the closed form needs two non-degenerate links"),
        ));
    }
    let x = v / len * sign_of(v.dot(prev));
    Ok((x, v.dot(&x)))
}

impl UrIk {
    /// Derives the DH model of `chain` (see the module documentation) and checks it against
    /// [`Chain::fk`] on fixed configurations.
    ///
    /// Fails with [`Error::Ik`] naming the reason when the chain does not have 6 revolute
    /// joints with the UR structure: axis 1 ⟂ axis 2 and intersecting, axes 2, 3, 4
    /// parallel, axis 4 ⟂ axis 5 and intersecting, axis 5 ⟂ axis 6 and intersecting, links
    /// 2 and 3 of non-zero length; or when the model does not reproduce the chain within
    /// [`VERIFY_TOL`].
    pub fn new(chain: &Chain) -> Result<Self> {
        if chain.dof() != 6 {
            return Err(ik_err(
                chain,
                format!("it has {} movable joints, not 6", chain.dof()),
            ));
        }
        check_limits(chain)?;
        if let Some(j) = chain.joints().iter().find(|j| j.prismatic) {
            return Err(ik_err(chain, format!("joint `{}` is prismatic", j.name)));
        }
        let mut lines = [Line {
            p: Vec3::zeros(),
            u: Vec3::z(),
        }; 6];
        let mut t = Iso3::identity();
        for (line, joint) in lines.iter_mut().zip(chain.joints()) {
            t *= joint.origin;
            *line = Line {
                p: t.translation.vector,
                u: t.rotation * joint.axis.into_inner(),
            };
        }
        let [l1, l2, l3, l4, l5, l6] = lines;
        check_perpendicular(chain, &l1, &l2, 1, 2)?;
        check_parallel(chain, &l2, &l3, 2, 3)?;
        check_parallel(chain, &l2, &l4, 2, 4)?;
        check_perpendicular(chain, &l4, &l5, 4, 5)?;
        check_perpendicular(chain, &l5, &l6, 5, 6)?;
        let o1 = intersection(chain, &l1, &l2, 1, 2)?;
        let o4 = intersection(chain, &l4, &l5, 4, 5)?;
        let o5 = intersection(chain, &l5, &l6, 5, 6)?;
        let tip0 = chain.fk(&[0.0; 6]);
        let o0 = l1.project(&lines[0].p);
        let o2 = l3.project(&o1);
        let o3 = l4.project(&o2);
        let o6 = l6.project(&tip0.translation.vector);

        let s1 = sign_of((o1 - o0).dot(&l1.u));
        let s2 = sign_of((o4 - o3).dot(&l2.u));
        let s5 = sign_of((o5 - o4).dot(&l5.u));
        let s6 = sign_of((o6 - o5).dot(&l6.u));
        let signs = [
            s1,
            s2,
            s2 * sign_of(l3.u.dot(&l2.u)),
            s2 * sign_of(l4.u.dot(&l2.u)),
            s5,
            s6,
        ];
        let z0 = l1.u * s1;
        let z1 = l2.u * s2;
        let z4 = l5.u * s5;
        let z5 = l6.u * s6;
        let x1 = z0.cross(&z1).normalize();
        let (x2, a2) = link_axis(chain, &o1, &o2, &x1, "link 2 (a2)")?;
        let (x3, a3) = link_axis(chain, &o2, &o3, &x2, "link 3 (a3)")?;
        let x4 = z1.cross(&z4).normalize();
        let x5 = z5.cross(&z4).normalize();
        let offsets = [
            0.0,
            angle_about(&x1, &x2, &z1),
            angle_about(&x2, &x3, &z1),
            angle_about(&x3, &x4, &z1),
            angle_about(&x4, &x5, &z4),
            0.0,
        ];
        let (d1, d4, d5, d6) = (
            (o1 - o0).dot(&z0),
            (o4 - o3).dot(&z1),
            (o5 - o4).dot(&z4),
            (o6 - o5).dot(&z5),
        );
        let base = Tf {
            r: Matrix3::from_columns(&[x1, z0.cross(&x1), z0]),
            p: o0,
        };
        let mut ik = UrIk {
            params: UrParams {
                d1,
                a2,
                a3,
                d4,
                d5,
                d6,
                base: base.to_iso(),
                tip: Iso3::identity(),
                offsets,
                signs,
            },
            d: [d1, 0.0, 0.0, d4, d5, d6],
            a: [0.0, a2, a3, 0.0, 0.0, 0.0],
            base_inv: base.inverse(),
            tip_inv: Tf::from_iso(&Iso3::identity()),
            tip_point: Vec3::zeros(),
            lower: [0.0; 6],
            upper: [0.0; 6],
        };
        let tip = ik
            .dh_fk(&offsets.map(Angle::of))
            .inverse()
            .mul(&ik.base_inv)
            .mul(&Tf::from_iso(&tip0));
        ik.params.tip = tip.to_iso();
        ik.tip_inv = tip.inverse();
        ik.tip_point = tip.p;
        for (i, (lo, hi)) in chain.lower().iter().zip(chain.upper()).enumerate() {
            ik.lower[i] = *lo;
            ik.upper[i] = *hi;
        }
        ik.self_check(chain)?;
        Ok(ik)
    }

    /// Compares [`UrIk::fk`] with [`Chain::fk`] on fixed configurations.
    fn self_check(&self, chain: &Chain) -> Result<()> {
        const CHECKS: [[f64; 6]; 5] = [
            [0.0; 6],
            [0.3, -1.1, 0.7, 2.0, -0.5, 1.3],
            [-2.5, 0.4, -2.9, -0.8, 1.7, -3.0],
            [1.0, 2.0, -1.5, 0.5, 0.0, -0.7],
            [PI, -PI / 2.0, PI / 2.0, -PI, PI / 2.0, 2.5],
        ];
        for q in &CHECKS {
            let (ours, theirs) = (self.fk(q), chain.fk(q));
            let dp = (ours.translation.vector - theirs.translation.vector).norm();
            let dr = ours.rotation.angle_to(&theirs.rotation);
            if dp > VERIFY_TOL || dr > VERIFY_TOL {
                return Err(Error::Ik(format!(
                    "chain `{}`: derived UR model differs from the chain's FK at q = {q:?} by {dp:e} m, {dr:e} rad",
                    chain.name()
                )));
            }
        }
        Ok(())
    }

    /// The derived DH model.
    pub fn params(&self) -> &UrParams {
        &self.params
    }

    /// Tip pose in the chain base frame at `q`, through the DH model (equals [`Chain::fk`]).
    pub fn fk(&self, q: &[f64; 6]) -> Iso3 {
        let angles = self.angles(q);
        self.base_inv
            .inverse()
            .mul(&self.dh_fk(&angles))
            .mul(&self.tip_inv.inverse())
            .to_iso()
    }

    /// DH angles of chain configuration `q`.
    fn angles(&self, q: &[f64; 6]) -> [Angle; 6] {
        let mut out = [Angle { c: 1.0, s: 0.0 }; 6];
        for (i, o) in out.iter_mut().enumerate() {
            *o = Angle::of(self.params.signs[i] * q[i] + self.params.offsets[i]);
        }
        out
    }

    /// DH frame 6 in DH frame 0.
    #[inline]
    fn dh_fk(&self, t: &[Angle; 6]) -> Tf {
        let mut f = Tf::dh(t[0], self.d[0], self.a[0], ALPHA[0]);
        for i in 1..6 {
            f = f.mul(&Tf::dh(t[i], self.d[i], self.a[i], ALPHA[i]));
        }
        f
    }

    /// `true` when DH angles θ2, θ3, θ4 (`t`) reproduce `t14`, the target's DH frame 4 in DH
    /// frame 1 (A1⁻¹ · target · (A5 A6)⁻¹ for the branch's θ1, θ5, θ6), within
    /// [`VERIFY_TOL`] in rotation angle and in the position of the tip (`tip_in_4`, in
    /// frame 4). Since A1 and A5 A6 are rigid, this is the DH model's full FK check
    /// A1 · A2 A3 A4 · A5 A6 = target, at a fraction of its cost: A2 A3 A4 is written out
    /// (rotation Rz(θ2 + θ3 + θ4) · Rx(π/2), origin (a2 c2 + a3 c23, a2 s2 + a3 s23, d4)).
    #[inline]
    fn reproduces(&self, [t2, t3, t4]: [Angle; 3], t14: &Tf, tip_in_4: &Vec3) -> bool {
        let t23 = t2.add(t3);
        let t234 = t23.add(t4);
        #[rustfmt::skip]
        let r = Matrix3::new(
            t234.c, 0.0, t234.s,
            t234.s, 0.0, -t234.c,
            0.0, 1.0, 0.0,
        );
        let (a2, a3) = (self.a[1], self.a[2]);
        let p = Vec3::new(a2 * t2.c + a3 * t23.c, a2 * t2.s + a3 * t23.s, self.d[3]);
        let dr = r - t14.r;
        let dp = dr * tip_in_4 + (p - t14.p);
        // ‖R1 − R2‖_F = 2√2 |sin(φ/2)| ≈ √2 φ for a rotation angle φ between them.
        const TOL2: f64 = VERIFY_TOL * VERIFY_TOL;
        dp.norm_squared() <= TOL2 && dr.norm_squared() * 0.5 <= TOL2
    }

    /// All solutions with the reference configuration 0 (see [`UrIk::solve_into`]).
    pub fn solve(&self, target: &Iso3) -> Vec<[f64; 6]> {
        let mut out = IkSolutions::new();
        self.solve_into(target, &[0.0; 6], &mut out);
        out.as_slice().to_vec()
    }

    /// Writes into `out` the joint configurations whose tip pose (in the chain base frame)
    /// is `target`: one per analytic branch, each joint moved by the multiple of 2π that
    /// brings it closest to `reference` within the joint limits (branches with no in-limit
    /// variant are dropped; coinciding branches are stored once).
    ///
    /// At a wrist singularity (sin θ5 ≈ 0) joint 6 takes its `reference` value; when the
    /// wrist centre is on axis 1 and d4 = 0, joint 1 does. Non-finite `reference` values
    /// count as 0. No heap allocation.
    pub fn solve_into(&self, target: &Iso3, reference: &[f64; 6], out: &mut IkSolutions) {
        out.clear();
        let reference = reference.map(|r| if r.is_finite() { r } else { 0.0 });
        let t = self.base_inv.mul(&Tf::from_iso(target)).mul(&self.tip_inv);
        let theta_ref =
            |i: usize| Angle::of(self.params.signs[i] * reference[i] + self.params.offsets[i]);
        let (r, p) = (&t.r, &t.p);
        let [d1, _, _, d4, d5, d6] = self.d;
        let (a2, a3) = (self.a[1], self.a[2]);
        // Wrist centre (origin of DH frame 5): its distance along z1 from axis 1 is d4.
        let wx = p.x - d6 * r[(0, 2)];
        let wy = p.y - d6 * r[(1, 2)];
        let rr = norm2(wx, wy);
        let shoulder = if rr < TINY {
            if d4.abs() > TINY {
                return;
            }
            [theta_ref(0); 2]
        } else {
            let ratio = d4 / rr;
            if ratio.abs() > 1.0 + COS_SLACK {
                return;
            }
            let ratio = ratio.clamp(-1.0, 1.0);
            let c = (1.0 - ratio * ratio).sqrt();
            let phi = Angle {
                c: wx / rr,
                s: wy / rr,
            };
            [
                phi.add(Angle { c, s: ratio }),
                phi.add(Angle { c: -c, s: ratio }),
            ]
        };
        for t1 in shoulder {
            let v1 = t1.value();
            // z1 = (sin θ1, −cos θ1, 0); cos θ5 = z6 · z1 and (x6 · z1, y6 · z1) =
            // sin θ5 (cos θ6, −sin θ6). |sin θ5| from the latter stays accurate near the wrist
            // singularity, where the square root of 1 − cos² θ5 would not.
            let c5 = r[(0, 2)] * t1.s - r[(1, 2)] * t1.c;
            let vx = r[(0, 0)] * t1.s - r[(1, 0)] * t1.c;
            let vy = r[(0, 1)] * t1.s - r[(1, 1)] * t1.c;
            let s5_abs = norm2(vx, vy);
            let v5_abs = s5_abs.atan2(c5);
            let a1_inv = Tf::dh(t1, d1, 0.0, ALPHA[0]).inverse().mul(&t);
            // θ6 of the flipped wrist (θ5 → −θ5) is θ6 + π; at the singularity it is the reference.
            let singular = s5_abs <= WRIST_SINGULAR;
            let t6_first = if singular {
                theta_ref(5)
            } else {
                Angle::of_xy(vx, -vy)
            };
            let v6_first = t6_first.value();
            for wrist in [1.0, -1.0] {
                let t5 = Angle::of_xy(c5, wrist * s5_abs);
                let (t6, v6) = if singular || wrist > 0.0 {
                    (t6_first, v6_first)
                } else {
                    (
                        Angle {
                            c: -t6_first.c,
                            s: -t6_first.s,
                        },
                        v6_first + PI,
                    )
                };
                let a56 = Tf::dh(t5, d5, 0.0, ALPHA[4]).mul(&Tf::dh(t6, d6, 0.0, ALPHA[5]));
                let tip_in_4 = a56.r * self.tip_point + a56.p;
                // Frame 4 in frame 1: a planar 2R problem for θ2, θ3, then θ4 = θ234 − θ2 − θ3.
                let t14 = a1_inv.mul(&a56.inverse());
                let (x, y) = (t14.p.x, t14.p.y);
                let rho = norm2(x, y);
                let c3 = (rho * rho - a2 * a2 - a3 * a3) / (2.0 * a2 * a3);
                if rho < TINY || c3.abs() > 1.0 + COS_SLACK {
                    continue;
                }
                let c3 = c3.clamp(-1.0, 1.0);
                let s3_abs = (1.0 - c3 * c3).sqrt();
                let (bx, by_abs) = (a2 + a3 * c3, a3 * s3_abs);
                if norm2(bx, by_abs) < TINY {
                    continue;
                }
                let t234 = Angle::of_xy(t14.r[(0, 0)], t14.r[(1, 0)]);
                let toward = Angle::of_xy(x, y);
                let (v234, v_toward) = (t234.value(), toward.value());
                let (v3_abs, beta_abs) = (s3_abs.atan2(c3), by_abs.atan2(bx));
                for elbow in [1.0, -1.0] {
                    let t3 = Angle {
                        c: c3,
                        s: elbow * s3_abs,
                    };
                    let t2 = toward.sub(Angle::of_xy(bx, elbow * by_abs));
                    let t4 = t234.sub(t2.add(t3));
                    if !self.reproduces([t2, t3, t4], &t14, &tip_in_4) {
                        continue;
                    }
                    let v2 = v_toward - elbow * beta_abs;
                    let v3 = elbow * v3_abs;
                    let thetas = [v1, v2, v3, v234 - v2 - v3, wrist * v5_abs, v6];
                    if let Some(q) = self.joint_values(&thetas, &reference) {
                        out.push_distinct(q);
                    }
                }
            }
        }
    }

    /// Chain joint values of DH angles `theta`, wrapped into the limits closest to `reference`.
    #[inline]
    fn joint_values(&self, theta: &[f64; 6], reference: &[f64; 6]) -> Option<[f64; 6]> {
        let mut q = [0.0; 6];
        for i in 0..6 {
            let v = self.params.signs[i] * (theta[i] - self.params.offsets[i]);
            q[i] = wrap_into(v, self.lower[i], self.upper[i], reference[i])?;
        }
        Some(q)
    }
}

/// Euclidean norm of (x, y) (the values here are far from overflow, unlike `hypot`'s cases).
#[inline]
fn norm2(x: f64, y: f64) -> f64 {
    (x * x + y * y).sqrt()
}

/// `v + 2πk` inside [lo, hi] (with [`LIMIT_EPS`] slack, then clamped) for the integer k
/// that brings it closest to `reference`; `None` when no k fits.
///
/// The in-limit variant closest to `reference` is also the one closest to `reference`
/// clamped into the limits; the variant closest to that is within π of it, so at most one
/// step of 2π back into the limits remains.
#[inline]
fn wrap_into(v: f64, lo: f64, hi: f64, reference: f64) -> Option<f64> {
    let gap = reference.clamp(lo, hi) - v;
    // `round` is a library call on baseline x86-64: skip it in the common case.
    let mut x = if gap.abs() <= PI {
        v
    } else {
        v + TAU * (gap / TAU).round()
    };
    if x > hi + LIMIT_EPS {
        x -= TAU;
    } else if x < lo - LIMIT_EPS {
        x += TAU;
    }
    (x >= lo - LIMIT_EPS && x <= hi + LIMIT_EPS).then(|| x.clamp(lo, hi))
}
#[cfg(test)]
mod tests {
    use super::wrap_into;
    use std::f64::consts::{PI, TAU};

    #[test]
    fn wrap_picks_in_limit_variant_closest_to_reference() {
        assert_eq!(wrap_into(0.5, -TAU, TAU, 0.0), Some(0.5));
        assert!((wrap_into(0.5, -TAU, TAU, -5.0).unwrap_or(f64::NAN) - (0.5 - TAU)).abs() < 1e-12);
        assert!((wrap_into(4.0, -PI, 0.0, 0.0).unwrap_or(f64::NAN) - (4.0 - TAU)).abs() < 1e-12);
        assert_eq!(wrap_into(3.0, -PI, 0.0, 0.0), None);
        assert!(
            (wrap_into(0.1, -3.0 * TAU, 3.0 * TAU, 100.0).unwrap_or(f64::NAN) - (0.1 + 2.0 * TAU))
                .abs()
                < 1e-12
        );
        assert_eq!(wrap_into(1.0, -PI / 2.0, PI / 2.0, 0.0), Some(1.0));
        assert_eq!(wrap_into(2.0, -PI / 2.0, PI / 2.0, 0.0), None);
        assert_eq!(wrap_into(-1e-12, 0.0, PI, 0.0), Some(0.0));
    }
}
