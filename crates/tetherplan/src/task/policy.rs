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

/// Certifies `motion` as [`certify_step`] does, along its blended curve when it has blends:
/// when the certifier cannot prove the curve, the motion is certified (and will be timed)
/// along its polyline instead, so the verdict on the path is the polyline's. Returns the
/// certificate and whether the blends were proven (and are kept).
pub(super) fn certify_blended(
    world: &World,
    index: usize,
    motion: &Motion,
    settings: &CertifySettings,
    constrained: bool,
    name: &str,
) -> Result<(Certificate, bool)> {
    if motion.blends.iter().any(|b| *b > 0.0) {
        let certificate = certify_motion(world, index, motion, settings);
        if certificate.certified {
            return Ok((certificate, true));
        }
    }
    let polyline = Motion {
        blends: &[],
        ..*motion
    };
    certify_step(world, index, &polyline, settings, constrained, name).map(|c| (c, false))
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
