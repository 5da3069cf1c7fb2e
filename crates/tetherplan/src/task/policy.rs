//! The task planner's certification policy: every step is certified by the independent
//! checker as it is planned, and which refusals end the step.

use crate::error::{Error, NoPlanCause, Result};
use crate::motion::certify::{
    certify_motion, certify_retrying, discontinuity, refused, CertifySettings,
};
use crate::motion::description::Motion;
use crate::plan::{Certificate, CheckKind};
use crate::world::World;

/// `certificate`, of the step called `name`, or the failed motion its refusal makes: a motion
/// the certifier refuses is a failed motion ([`Error::NoPlan`]), except that an
/// unconstrained task keeps motions whose only fault is θ or the cable: reporting those is
/// what the unconstrained mode is for.
fn judged(certificate: Certificate, constrained: bool, name: &str) -> Result<Certificate> {
    if let Some(failure) = &certificate.failure {
        let tether_only = matches!(
            failure.check,
            CheckKind::Theta | CheckKind::CableBeforeGrasp | CheckKind::CableAfterGrasp
        );
        if constrained || !tether_only {
            return Err(Error::no_plan(
                NoPlanCause::Refused,
                format!(
                    "the certifier refused the {name} ({:?} at waypoint {:.2}: {})",
                    failure.check, failure.waypoint, failure.detail
                ),
            ));
        }
    }
    Ok(certificate)
}

/// How many times a blended curve that the certifier refuses is certified again, each time
/// with smaller blends next to the refusal, before the whole polyline is certified instead.
const BLEND_RETRIES: usize = 3;

/// Certifies `motion`, the step called `name` that becomes segment `index` of the plan, as
/// [`judged`], along its blended curve when it has blends.
/// Where the certifier cannot prove the curve, the blends of the corners next to the refusal
/// shrink to a quarter, then to nothing (the motion stops there), and the curve is certified
/// again, up to [`BLEND_RETRIES`] times; then the motion is certified (and will be timed)
/// along its polyline, so the verdict on the path is the polyline's. Returns the certificate
/// and the blends it proved (all zero for the polyline). The certifier goes on from where a
/// refused curve and the next one part ([`certify_retrying`]), with the same certificates as
/// certifying each curve from its start.
pub(super) fn certify_blended(
    world: &World,
    index: usize,
    motion: &Motion,
    settings: &CertifySettings,
    constrained: bool,
    name: &str,
) -> Result<(Certificate, Vec<f64>)> {
    let blended = |blends: &[f64]| blends.iter().any(|b| *b > 0.0);
    let (certificate, blends) = if blended(motion.blends) {
        let mut refusals = 0;
        certify_retrying(world, index, motion, settings, |refused, blends| {
            if !blended(blends) {
                return false;
            }
            refusals += 1;
            if refusals > BLEND_RETRIES || !shrink_near(refused_at(refused), motion.blends, blends)
            {
                blends.fill(0.0);
            }
            true
        })
    } else {
        // Nothing to retry: the walk keeps no checkpoints.
        (certify_motion(world, index, motion, settings), Vec::new())
    };
    if blended(&blends) {
        return Ok((certificate, blends));
    }
    let polyline = vec![0.0; motion.blends.len()];
    Ok((judged(certificate, constrained, name)?, polyline))
}

/// The waypoint position where `certificate` was refused (0 if it was not).
fn refused_at(certificate: &Certificate) -> f64 {
    certificate.failure.as_ref().map_or(0.0, |f| f.waypoint)
}

/// Shrinks the blends next to waypoint position `at` (`original` as planned): a blend rounds
/// its corner within half of each leg beside it, so a refusal between two corners is near the
/// blends of those two, the nearest blended waypoints on either side. Each is first cut to a
/// quarter (a quarter of the deviation), then removed. Whether any blend changed.
fn shrink_near(at: f64, original: &[f64], blends: &mut [f64]) -> bool {
    let at = at.max(0.0);
    let before = (0..=at.floor() as usize)
        .rev()
        .find(|&i| blends.get(i).is_some_and(|b| *b > 0.0));
    let after = (at.ceil() as usize..blends.len()).find(|&i| blends[i] > 0.0);
    let mut changed = false;
    for i in [before, after.filter(|&a| Some(a) != before)]
        .into_iter()
        .flatten()
    {
        changed = true;
        blends[i] = if blends[i] == original[i] {
            blends[i] / 4.0
        } else {
            0.0
        };
    }
    changed
}

/// The certificate of segment `index` of a finished plan: refused when it does not start at
/// `start` where the previous one ended (`previous_end`), else `planned`, the one it was
/// given when it was planned.
pub(super) fn joined(
    index: usize,
    previous_end: Option<&Vec<f64>>,
    start: Option<&Vec<f64>>,
    planned: Certificate,
) -> Certificate {
    match discontinuity(index, previous_end, start) {
        Some(failure) => refused(failure),
        None => planned,
    }
}
