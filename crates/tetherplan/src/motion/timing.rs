//! Time parameterization of a segment's curve under joint velocity and acceleration limits.
//!
//! A segment's curve is its certified polyline with the corners rounded by circular blends
//! ([`super::blend`]); it is timed from rest to rest by TOPP-RA ([`super::toppra`]). The
//! result is stored as samples of the curve at the timing grid: the configuration, the time,
//! the joint velocity and the arc length `s` of each. Between two samples the path
//! acceleration `s̈` is constant, so [`sample`] gives the exact configuration and velocity at
//! any time: `s(t)` from the two samples' speeds, then the curve at `s(t)`.
//!
//! Jerk is not limited (there is no `max_jerk_deg_s3`): TOPP-RA works in `x = ṡ²` and
//! `u = s̈`, where velocity and acceleration limits are linear constraints on each grid
//! interval and a jerk limit is not (it bounds the change of `u` between intervals, times
//! `ṡ`, a non-convex coupling that the reachability sets cannot carry exactly). The timings
//! the field uses on such paths (mplib's TOPP-RA, MoveIt's TOTG) leave it out as well; the
//! acceleration here is piecewise constant and jumps at gridpoints and where the curve's
//! curvature does.

use super::blend::Curve;
use super::toppra;
use crate::robot::JointLimits;

/// A curve timed from rest to rest: samples at the timing grid.
#[derive(Debug, Clone, PartialEq)]
pub struct TimedCurve {
    /// The curve's configuration at each sample.
    pub waypoints: Vec<Vec<f64>>,
    /// Time (s) of each sample.
    pub times: Vec<f64>,
    /// Joint velocity (rad/s or m/s) at each sample.
    pub velocities: Vec<Vec<f64>>,
    /// Arc length (rad) of each sample along the curve.
    pub arc_length: Vec<f64>,
}

/// Times `curve` from rest at `t0` to rest under `limits` (one per value of each
/// configuration), time-optimally up to the grid's resolution.
pub fn time_curve(curve: &Curve, limits: &JointLimits, t0: f64) -> TimedCurve {
    let profile = toppra::parameterize(curve, limits);
    let velocities = profile
        .s
        .iter()
        .zip(&profile.speed)
        .map(|(&s, &speed)| {
            let (d1, _) = curve.derivatives(s, true);
            d1.iter().map(|d| d * speed).collect()
        })
        .collect();
    TimedCurve {
        waypoints: profile.s.iter().map(|&s| curve.point(s)).collect(),
        times: profile.time.iter().map(|t| t0 + t).collect(),
        velocities,
        arc_length: profile.s,
    }
}

/// The configuration and joint velocity at time `t` (clamped to the samples' time span) on
/// `curve` timed by the samples' `times`, joint `velocities` and `arc_length`: exact, the
/// path acceleration being constant between two samples. The path speed at a sample is its
/// velocity's norm (the curve's tangent is a unit vector). `None` for no samples or lists of
/// different lengths.
pub fn sample(
    curve: &Curve,
    times: &[f64],
    velocities: &[Vec<f64>],
    arc_length: &[f64],
    t: f64,
) -> Option<(Vec<f64>, Vec<f64>)> {
    if times.len() != velocities.len() || times.len() != arc_length.len() {
        return None;
    }
    let last = times.len().checked_sub(1)?;
    let speed = |k: usize| velocities[k].iter().map(|v| v * v).sum::<f64>().sqrt();
    let at = |s: f64, speed: f64| {
        let (d1, _) = curve.derivatives(s, true);
        (curve.point(s), d1.iter().map(|d| d * speed).collect())
    };
    if t >= times[last] {
        return Some(at(arc_length[last], speed(last)));
    }
    let k = times.partition_point(|&tk| tk <= t).saturating_sub(1);
    let (s0, s1) = (arc_length[k], arc_length[k + 1]);
    let (v0, v1) = (speed(k), speed(k + 1));
    let span = times[k + 1] - times[k];
    let tau = (t - times[k]).clamp(0.0, span.max(0.0));
    let accel = if s1 > s0 {
        (v1 * v1 - v0 * v0) / (2.0 * (s1 - s0))
    } else {
        0.0
    };
    let s = (s0 + v0 * tau + 0.5 * accel * tau * tau).clamp(s0, s1);
    Some(at(s, (v0 + accel * tau).max(0.0)))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn limits(v: f64, a: f64, n: usize) -> JointLimits {
        JointLimits::new(vec![v; n], vec![a; n]).expect("positive limits")
    }

    #[test]
    fn sampling_is_exact_and_keeps_the_limits() {
        let path = vec![vec![0.0, 0.0], vec![2.0, 0.0], vec![2.0, 1.0]];
        let curve = Curve::new(&path, &[0.0, 0.4, 0.0]);
        let timed = time_curve(&curve, &limits(1.0, 1.0, 2), 10.0);
        let end = timed.times.last().copied().unwrap_or(0.0);
        assert!(timed.times[0] == 10.0 && end > 12.0);
        let at = |t| {
            sample(
                &curve,
                &timed.times,
                &timed.velocities,
                &timed.arc_length,
                t,
            )
            .expect("samples")
        };
        // At a sample's time: the sample.
        let k = timed.times.len() / 3;
        let (q, v) = at(timed.times[k]);
        for j in 0..2 {
            assert!((q[j] - timed.waypoints[k][j]).abs() < 1e-9);
            assert!((v[j] - timed.velocities[k][j]).abs() < 1e-9);
        }
        // Velocities are the positions' derivative, within the limits (1 % at the arc's
        // discretization).
        let dt = 1e-4;
        let mut t = 10.0;
        let mut previous = at(t);
        while t < end {
            t += dt;
            let now = at(t);
            for j in 0..2 {
                let mean = 0.5 * (now.1[j] + previous.1[j]);
                assert!(
                    (now.0[j] - previous.0[j] - mean * dt).abs() < 1e-6,
                    "at {t}"
                );
                assert!(now.1[j].abs() <= 1.0 + 1e-9, "at {t}: {}", now.1[j]);
                assert!(((now.1[j] - previous.1[j]) / dt).abs() <= 1.01, "at {t}");
            }
            previous = now;
        }
        assert_eq!(at(end + 1.0).0, path[2]);
    }
}
