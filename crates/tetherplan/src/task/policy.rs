//! The task planner's certification policy: every step is certified by the independent
//! checker as it is planned, and which refusals end the step.

use crate::error::{Error, NoPlanCause, Result};
use crate::motion::certify::{certify_motion, discontinuity, refused, CertifySettings};
use crate::motion::description::{GripEvent, Motion};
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
/// without the blends next to the refusal, before the whole polyline is certified instead.
const BLEND_RETRIES: usize = 3;

/// Certifies `motion` as [`certify_step`] does, along its blended curve when it has blends.
/// Where the certifier cannot prove the curve, the corners next to the refusal are run
/// unblended (the motion stops there) and the curve is certified again, up to
/// [`BLEND_RETRIES`] times; then the motion is certified (and will be timed) along its
/// polyline, so the verdict on the path is the polyline's. Returns the certificate and the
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
        // A blend rounds the corner at its waypoint within the two path pieces beside it:
        // the refusal between waypoints i and i + 1 is near the blends of both.
        let near = failure.waypoint.floor().max(0.0) as usize;
        let mut removed = false;
        for blend in blends.iter_mut().skip(near).take(2) {
            removed |= *blend > 0.0;
            *blend = 0.0;
        }
        if !removed {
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
/// `start` where the previous one ended (`previous_end`) with the gripper `events` between
/// them applied, else `planned`, the one it was given when it was planned.
pub(super) fn joined(
    world: &World,
    index: usize,
    previous_end: Option<&Vec<f64>>,
    start: Option<&Vec<f64>>,
    events: &[GripEvent],
    planned: Certificate,
) -> Certificate {
    match discontinuity(world, index, previous_end, start, events) {
        Some(failure) => refused(failure),
        None => planned,
    }
}
