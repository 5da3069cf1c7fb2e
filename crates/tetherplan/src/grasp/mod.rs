//! Antipodal grasp sampling for the parallel gripper on the tool's collision geometry.
//!
//! As Wan's regrasp planner makes them: [`sample_grasps`] casts rays at the tool's whole
//! collision geometry (every shape: handle and shaft) from random directions to find surface
//! points, closes the fingers along each point's normal to find the opposite contact and
//! keeps the antipodal pairs that fit in the stroke with nearly antiparallel normals, turns
//! the approach direction about the closing axis ([`GraspSamplerSettings::rolls`], 8 as Wan),
//! drops the poses where the open gripper ([`Gripper`]) intersects the tool, ranks and
//! deduplicates them, and orders them so that every prefix spreads over the tool: each next
//! grasp is the one farthest (in position and orientation) from those before it. There is
//! no fixed count unless [`GraspSamplerSettings::max_grasps`] caps it. [`combine`] merges
//! the result with the grasps written in the scene.

mod antipodal;
pub mod fingers;
mod gripper;
mod surface;

pub use fingers::{FingerValues, Fingers};
pub use gripper::Gripper;

pub use crate::config::SceneGrasps;
use crate::error::{Error, Result};
use crate::math::{Iso3, Vec3};
use crate::robot::LinkShape;
use antipodal::{contact_pair, roll_frames, PairLimits};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use surface::Surface;

/// A named grasp: the gripper's centre frame (TCP) in the tool frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Grasp {
    /// Name, for reports.
    pub name: String,
    /// TCP pose in the tool frame.
    pub pose: Iso3,
}

/// Parameters of [`sample_grasps`].
#[derive(Debug, Clone, PartialEq)]
pub struct GraspSamplerSettings {
    /// Rays cast at the tool to find surface points (default 600).
    pub samples: usize,
    /// Approach directions about the closing axis per contact pair, evenly spaced from a
    /// random phase (default 8).
    pub rolls: usize,
    /// Largest finger opening (m) of a gripper whose fingers are fixed to the hand (default
    /// 0.085, the 2F-85's stroke). A gripper with moving fingers gives its own opening
    /// ([`Gripper::opening`], from its joint limits and finger geometry), which replaces it
    /// and raises [`GraspSamplerSettings::min_width`] to the closed opening.
    pub stroke: f64,
    /// Margin (m) kept between the grasped width and the stroke (default 0.005).
    pub clearance: f64,
    /// Smallest grasped width (m; default 0).
    pub min_width: f64,
    /// Half-angle (degrees) of the friction cone about the contact line in which the
    /// opposite contact's normal must lie (default 18°: Wan's dot product of the two normals
    /// below −0.95).
    pub friction_cone_deg: f64,
    /// Seed of the random generator: the same seed gives the same grasps (default 0).
    pub seed: u64,
    /// Most grasps returned (default: no limit, every distinct grasp).
    pub max_grasps: usize,
    /// Two grasps whose centres are closer than this (m; default 0.01) and whose
    /// orientations differ by less than [`GraspSamplerSettings::dedup_angle_deg`] are
    /// duplicates: only the better one is kept.
    pub dedup_distance: f64,
    /// Angle (degrees) below which two close grasps are duplicates (default 10°).
    pub dedup_angle_deg: f64,
    /// Point (tool frame) that grasps are preferred close to, for example the centre of mass;
    /// `None` (default) for the centre of the tool's bounding box.
    pub reference: Option<Vec3>,
}

impl Default for GraspSamplerSettings {
    /// ```
    /// let s = tetherplan::grasp::GraspSamplerSettings::default();
    /// assert_eq!((s.samples, s.rolls, s.max_grasps, s.seed), (600, 8, usize::MAX, 0));
    /// assert!((s.stroke - 0.085).abs() < 1e-12 && (s.clearance - 0.005).abs() < 1e-12);
    /// assert_eq!((s.min_width, s.friction_cone_deg), (0.0, 18.0));
    /// assert_eq!((s.dedup_distance, s.dedup_angle_deg, s.reference), (0.01, 10.0, None));
    /// ```
    fn default() -> Self {
        GraspSamplerSettings {
            samples: 600,
            rolls: 8,
            stroke: 0.085,
            clearance: 0.005,
            min_width: 0.0,
            friction_cone_deg: 18.0,
            seed: 0,
            max_grasps: usize::MAX,
            dedup_distance: 0.01,
            dedup_angle_deg: 10.0,
            reference: None,
        }
    }
}

impl GraspSamplerSettings {
    /// Checks that every value is usable; [`Error::Invalid`] names the first that is not, as
    /// `grasp_sampler.FIELD`.
    pub fn validate(&self) -> Result<()> {
        let bad = |field: &str, why: &str| {
            Err(Error::invalid(
                format!("grasp_sampler.{field}"),
                format!("grasp sampler settings: {why}"),
            ))
        };
        let counts = [
            ("samples", self.samples),
            ("rolls", self.rolls),
            ("max_grasps", self.max_grasps),
        ];
        if let Some((field, _)) = counts.iter().find(|(_, v)| *v == 0) {
            return bad(field, "must be at least 1");
        }
        let lengths = [
            ("stroke", self.stroke),
            ("clearance", self.clearance),
            ("min_width", self.min_width),
            ("dedup_distance", self.dedup_distance),
            ("dedup_angle_deg", self.dedup_angle_deg),
        ];
        if let Some((field, v)) = lengths.iter().find(|(_, v)| !(v.is_finite() && *v >= 0.0)) {
            return bad(field, &format!("is {v}; must be finite and not negative"));
        }
        if self.stroke - self.clearance <= self.min_width {
            return bad(
                "stroke",
                &format!(
                    "{} minus clearance {} must exceed min_width {}",
                    self.stroke, self.clearance, self.min_width
                ),
            );
        }
        if !(self.friction_cone_deg > 0.0 && self.friction_cone_deg < 90.0) {
            return bad(
                "friction_cone_deg",
                &format!("is {}; must lie in (0, 90)", self.friction_cone_deg),
            );
        }
        if self
            .reference
            .is_some_and(|r| !r.iter().all(|c| c.is_finite()))
        {
            return bad("reference", "must be finite");
        }
        Ok(())
    }
}

/// Antipodal grasps of the tool made of `tool_shapes` (tool frame) by `gripper`, named
/// `sampled_000`, `sampled_001`, ...; empty when none fits.
///
/// Grasps are ranked by `misalignment / friction_cone + distance / radius` (lower is
/// better): the angle between the opposite contact's normal and the contact line, and the
/// distance of the grasp centre from [`GraspSamplerSettings::reference`], the latter
/// relative to the radius of the tool's bounding sphere. Duplicates of a better grasp are
/// dropped; the best comes first, then each next is the one farthest from all before it
/// ([`spread`]), so that the first few already cover the tool. Equal scores keep sampling
/// order, so the result depends only on the inputs and the seed.
///
/// # Errors
///
/// [`Error::Invalid`] for a tool without shapes, unusable settings, or shapes parry cannot
/// test against each other.
pub fn sample_grasps(
    tool_shapes: &[LinkShape],
    gripper: &Gripper,
    settings: &GraspSamplerSettings,
) -> Result<Vec<Grasp>> {
    settings.validate()?;
    let surface = Surface::new(tool_shapes)?;
    let reference = settings.reference.unwrap_or(surface.centre().coords);
    let cone = settings.friction_cone_deg.to_radians();
    let limits = match gripper.opening {
        Some((closed, open)) => PairLimits {
            min_width: settings.min_width.max(closed),
            max_width: open - settings.clearance,
            cos_cone: cone.cos(),
        },
        None => PairLimits {
            min_width: settings.min_width,
            max_width: settings.stroke - settings.clearance,
            cos_cone: cone.cos(),
        },
    };
    if limits.max_width <= limits.min_width {
        return Ok(Vec::new());
    }
    let mut rng = ChaCha8Rng::seed_from_u64(settings.seed);
    let mut candidates: Vec<(f64, Iso3)> = Vec::new();
    for _ in 0..settings.samples {
        let Some(point) = surface.random_point(&mut rng) else {
            continue;
        };
        let phase = rng.random_range(0.0..std::f64::consts::TAU);
        let Some(pair) = contact_pair(&surface, &point, &limits) else {
            continue;
        };
        let score =
            pair.misalignment / cone + (pair.centre.coords - reference).norm() / surface.radius;
        for frame in roll_frames(&pair, settings.rolls, phase) {
            let pose = frame * gripper.tcp_in_grasp_frame;
            if !gripper.collides(&pose, tool_shapes)? {
                candidates.push((score, pose));
            }
        }
    }
    candidates.sort_by(|a, b| a.0.total_cmp(&b.0));
    let angle = settings.dedup_angle_deg.to_radians();
    let mut kept: Vec<Iso3> = Vec::new();
    for (_, pose) in candidates {
        let duplicate = kept.iter().any(|k| {
            (k.translation.vector - pose.translation.vector).norm() < settings.dedup_distance
                && k.rotation.angle_to(&pose.rotation) < angle
        });
        if !duplicate {
            kept.push(pose);
        }
    }
    let mut kept = spread(kept, surface.radius);
    kept.truncate(settings.max_grasps);
    Ok(kept
        .into_iter()
        .enumerate()
        .map(|(i, pose)| Grasp {
            name: format!("sampled_{i:03}"),
            pose,
        })
        .collect())
}

/// `grasps` reordered so that every prefix spreads over the tool: the first stays first,
/// each next is the one whose nearest earlier grasp is farthest, in centre distance relative
/// to `radius` plus orientation difference relative to π (ties: the earlier in `grasps`).
// `!(apart >= d)`: a NaN is measured, as before the position term's shortcut.
#[allow(clippy::neg_cmp_op_on_partial_ord)]
fn spread(grasps: Vec<Iso3>, radius: f64) -> Vec<Iso3> {
    let apart = |a: &Iso3, b: &Iso3| (a.translation.vector - b.translation.vector).norm() / radius;
    // The distance, from its position term `apart(a, b)`.
    let distance = |apart: f64, a: &Iso3, b: &Iso3| {
        apart + a.rotation.angle_to(&b.rotation) / std::f64::consts::PI
    };
    let mut left = grasps;
    let mut ordered = Vec::with_capacity(left.len());
    if left.is_empty() {
        return ordered;
    }
    ordered.push(left.remove(0));
    // Distance from each grasp left to the nearest ordered one.
    let mut nearest: Vec<f64> = left
        .iter()
        .map(|g| distance(apart(g, &ordered[0]), g, &ordered[0]))
        .collect();
    while !left.is_empty() {
        let mut best = 0;
        for (i, d) in nearest.iter().enumerate() {
            if *d > nearest[best] {
                best = i;
            }
        }
        let next = left.remove(best);
        nearest.remove(best);
        for (g, d) in left.iter().zip(nearest.iter_mut()) {
            // The distance is at least the position term (the angle's is not negative): where
            // that is no nearer, the angle (an atan2) is not needed. (A NaN is measured.)
            let position = apart(g, &next);
            if !(position >= *d) {
                *d = d.min(distance(position, g, &next));
            }
        }
        ordered.push(next);
    }
    ordered
}

/// The candidate grasps, tried in order: the scene's `scene` grasps and `sampled` ones,
/// combined as `mode` says.
pub fn combine(scene: &[Grasp], sampled: Vec<Grasp>, mode: SceneGrasps) -> Vec<Grasp> {
    match mode {
        SceneGrasps::Replace if !scene.is_empty() => scene.to_vec(),
        _ => scene.iter().cloned().chain(sampled).collect(),
    }
}
