//! The task planner's certification policy: every step is certified by the independent
//! checker as it is planned, and which refusals end the step.

use crate::error::{Error, NoPlanCause, Result};
use crate::motion::certify::{certify_motion, discontinuity, refused, CertifySettings};
use crate::motion::description::Motion;
use crate::plan::{Certificate, CheckKind};
use crate::world::World;

/// Certifies `motion`, the step called `name` that becomes segment `index` of the plan. A
/// motion the certifier refuses is a failed motion ([`Error::NoPlan`]), except that an
/// unconstrained task keeps motions whose only fault is θ or the cable: reporting those is
/// what the unconstrained mode is for.
pub(super) fn certify_step(
    world: &World,
    index: usize,
    motion: &Motion,
    settings: &CertifySettings,
    constrained: bool,
    name: &str,
) -> Result<Certificate> {
    let certificate = certify_motion(world, index, motion, settings);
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

/// Certifies `motion` as [`certify_step`] does, along its blended curve when it has blends.
/// Where the certifier cannot prove the curve, the blends of the corners next to the refusal
/// shrink to a quarter, then to nothing (the motion stops there), and the curve is certified
/// again, up to [`BLEND_RETRIES`] times; then the motion is certified (and will be timed)
/// along its polyline, so the verdict on the path is the polyline's. Returns the certificate and the
/// blends it proved (all zero for the polyline).
pub(super) fn certify_blended(
    world: &World,
    index: usize,
    motion: &Motion,
    settings: &CertifySettings,
    constrained: bool,
    name: &str,
) -> Result<(Certificate, Vec<f64>)> {
    let mut blends = motion.blends.to_vec();
    for _ in 0..=BLEND_RETRIES {
        if !blends.iter().any(|b| *b > 0.0) {
            break;
        }
        let blended = Motion {
            blends: &blends,
            ..*motion
        };
        let certificate = certify_motion(world, index, &blended, settings);
        let Some(failure) = &certificate.failure else {
            return Ok((certificate, blends));
        };
        // A blend rounds its corner within half of each leg beside it: a refusal between two
        // corners is near the blends of those two, the nearest blended waypoints on either
        // side. Each is first cut to a quarter (a quarter of the deviation), then removed.
        let at = failure.waypoint.max(0.0);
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
            blends[i] = if blends[i] == motion.blends[i] {
                blends[i] / 4.0
            } else {
                0.0
            };
        }
        if !changed {
            break;
        }
    }
    let polyline = Motion {
        blends: &[],
        ..*motion
    };
    let certificate = certify_step(world, index, &polyline, settings, constrained, name)?;
    Ok((certificate, vec![0.0; motion.blends.len()]))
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
