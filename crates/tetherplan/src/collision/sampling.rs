//! Allowed pairs found by sampling random configurations, as MoveIt's setup assistant does,
//! and an on-disk cache of the result.
//!
//! Sampling is an approximation: a pair that collides only in a small corner of the
//! configuration space may be missed and wrongly allowed as "never colliding". Use many
//! samples ([`DEFAULT_SAMPLES`] = 10,000, MoveIt's default, is the least advisable for a
//! 6-DoF arm) and review the result (see [`Acm::to_srdf`]) before trusting it.

use super::acm::{Acm, AllowReason};
use super::disk_cache::{cache_dir, describe_links, fnv1a, write_atomically};
use super::model::CollisionModel;
use crate::error::{Error, Result};
use crate::math::Iso3;
use crate::robot::{JointKind, Robot};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::fmt::Write as _;

/// Number of random configurations to sample by default.
pub const DEFAULT_SAMPLES: usize = 10_000;

impl Acm {
    /// `base` plus the pairs that never (reason [`AllowReason::Sampled`]) or always
    /// ([`AllowReason::Always`]) collide over `samples` random configurations drawn uniformly
    /// within the joint limits (continuous joints over [−π, π]) from a generator seeded with
    /// `seed`: the same inputs give the same matrix.
    ///
    /// Only pairs of links with geometry that `base` does not allow are sampled. With
    /// `samples == 0` nothing is added. See the module documentation: sampling can miss rare
    /// collisions, use at least [`DEFAULT_SAMPLES`].
    ///
    /// Fails if a revolute or prismatic joint has an infinite limit.
    pub fn sample_never_colliding(
        robot: &Robot,
        base: Acm,
        samples: usize,
        seed: u64,
    ) -> Result<Acm> {
        let ranges = sampling_ranges(robot)?;
        let model = CollisionModel::new(robot, &base, Vec::new())?;
        let mut acm = base;
        if samples == 0 {
            return Ok(acm);
        }
        // Pairs not yet seen both colliding and free: (a, b, ever colliding, ever free).
        let mut undecided: Vec<(usize, usize, bool, bool)> = model
            .self_pairs()
            .iter()
            .map(|&(a, b)| (a, b, false, false))
            .collect();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut q = vec![0.0; robot.dof()];
        let mut poses = vec![Iso3::identity(); robot.links().len()];
        for _ in 0..samples {
            if undecided.is_empty() {
                break;
            }
            for (qi, &(lo, hi)) in q.iter_mut().zip(&ranges) {
                *qi = rng.random_range(lo..=hi);
            }
            robot.link_poses(&q, &Iso3::identity(), &mut poses);
            undecided.retain_mut(|(a, b, hit, free)| {
                if model.links_collide(&poses, *a, *b) {
                    *hit = true;
                } else {
                    *free = true;
                }
                !(*hit && *free)
            });
        }
        for (a, b, hit, free) in undecided {
            match (hit, free) {
                (false, _) => acm.allow_because(a, b, AllowReason::Sampled),
                (true, false) => acm.allow_because(a, b, AllowReason::Always),
                (true, true) => {}
            }
        }
        Ok(acm)
    }

    /// [`Acm::sample_never_colliding`], cached on disk.
    ///
    /// The result is stored as SRDF under `$XDG_CACHE_HOME/tetherplan/` (or
    /// `$HOME/.cache/tetherplan/`), in a file named after a stable 64-bit FNV-1a hash of the
    /// robot's description (links, shapes, joints, limits), `base`, `samples` and `seed`. A
    /// missing or unreadable cache entry is computed and written; if no cache directory is
    /// writable the result is just computed.
    pub fn sampled_cached(robot: &Robot, base: Acm, samples: usize, seed: u64) -> Result<Acm> {
        let key = cache_key(robot, &base, samples, seed);
        let file = cache_dir().map(|dir| dir.join(format!("acm-{key:016x}.srdf")));
        if let Some(file) = &file {
            if let Ok(text) = std::fs::read_to_string(file) {
                match Acm::from_srdf_str(robot, &text) {
                    Ok(acm) => return Ok(acm),
                    Err(e) => tracing::warn!("ignoring cache entry {}: {e}", file.display()),
                }
            }
        }
        let acm = Acm::sample_never_colliding(robot, base, samples, seed)?;
        if let Some(file) = &file {
            if let Err(e) = write_atomically(file, &acm.to_srdf(robot)) {
                tracing::warn!("cannot write cache entry {}: {e}", file.display());
            }
        }
        Ok(acm)
    }
}

/// Sampling interval of each movable joint, in configuration-vector order.
fn sampling_ranges(robot: &Robot) -> Result<Vec<(f64, f64)>> {
    let joints = robot.joints();
    robot
        .dof_joints()
        .iter()
        .map(|&j| {
            let joint = &joints[j];
            match joint.kind {
                JointKind::Continuous => Ok((-std::f64::consts::PI, std::f64::consts::PI)),
                _ if joint.lower.is_finite() && joint.upper.is_finite() => {
                    Ok((joint.lower, joint.upper))
                }
                _ => Err(Error::Robot(format!(
                    "joint `{}` has an infinite limit [{}, {}]: cannot sample it",
                    joint.name, joint.lower, joint.upper
                ))),
            }
        })
        .collect()
}

/// Stable hash of everything the sampled matrix depends on.
fn cache_key(robot: &Robot, base: &Acm, samples: usize, seed: u64) -> u64 {
    // Writing to a String cannot fail; f64 `{:?}` is the shortest exact representation.
    let mut s = String::from("tetherplan-acm-v3\n");
    let _ = writeln!(s, "robot {:?} samples {samples} seed {seed}", robot.name);
    describe_links(robot, &mut s);
    for joint in robot.joints() {
        let _ = writeln!(
            s,
            "joint {:?} {:?} {} {} at {:?} {:?} axis {:?} limits {:?} {:?}",
            joint.name,
            joint.kind,
            joint.parent_link,
            joint.child_link,
            joint.origin.translation.vector.as_slice(),
            joint.origin.rotation.coords.as_slice(),
            joint.axis.as_slice(),
            joint.lower,
            joint.upper
        );
    }
    for (a, b, reason) in base.allowed_pairs() {
        let _ = writeln!(s, "allowed {a} {b} {reason:?}");
    }
    fnv1a(s.as_bytes())
}
