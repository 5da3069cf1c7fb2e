//! Time parameterization of joint paths under joint velocity and acceleration limits.
//!
//! The timed trajectory follows the path exactly (the certified path, nothing blended): it
//! runs each straight stretch of the path — consecutive waypoints in the same joint-space
//! direction — with a trapezoidal (or, when too short to reach full speed, triangular) speed
//! profile, starting and ending at rest, so velocity is continuous everywhere and each joint
//! stays within its velocity and acceleration limits. Where the path turns, the robot stops:
//! a velocity that changes direction without stopping needs an infinite acceleration.
//!
//! The instants where the profile switches between accelerating, cruising and braking are
//! inserted as waypoints on the straight stretch (they do not change the path), so that the
//! acceleration is constant between any two waypoints and [`sample`] is exact.

use crate::robot::JointLimits;

/// Two stretch directions closer than this (difference of unit vectors) are the same
/// direction: the path does not turn there.
const SAME_DIRECTION: f64 = 1e-9;

/// A joint path with a time and a joint velocity at each waypoint; between two waypoints the
/// acceleration is constant.
#[derive(Debug, Clone, PartialEq)]
pub struct TimedPath {
    /// Waypoints: the path's own, and the profile's switch points on its straight stretches.
    pub waypoints: Vec<Vec<f64>>,
    /// Time (s) of each waypoint.
    pub times: Vec<f64>,
    /// Joint velocity (rad/s or m/s) at each waypoint.
    pub velocities: Vec<Vec<f64>>,
    /// Index in [`TimedPath::waypoints`] of each waypoint of the path that was timed.
    pub original: Vec<usize>,
}

/// Times `path` from rest at `t0` to rest, following it exactly under `limits` (one per
/// value of each waypoint).
pub fn time_path(path: &[Vec<f64>], limits: &JointLimits, t0: f64) -> TimedPath {
    let mut timed = TimedPath {
        waypoints: Vec::with_capacity(path.len()),
        times: Vec::with_capacity(path.len()),
        velocities: Vec::with_capacity(path.len()),
        original: Vec::with_capacity(path.len()),
    };
    let Some(first) = path.first() else {
        return timed;
    };
    timed.push(first.clone(), t0, vec![0.0; first.len()]);
    timed.original.push(0);
    let mut start = 0;
    while start + 1 < path.len() {
        let end = stretch_end(path, start);
        time_stretch(&path[start..=end], limits, &mut timed);
        start = end;
    }
    timed
}

impl TimedPath {
    /// The position, in waypoints of this path, of position `at` (in waypoints, fractional
    /// between two) along the path that was timed: the switch points inserted between two of
    /// its waypoints lie on the straight line between them.
    pub fn position_of(&self, at: f64) -> f64 {
        let Some(&last) = self.original.last() else {
            return at;
        };
        let i = at.floor().max(0.0) as usize;
        if i + 1 >= self.original.len() {
            return last as f64;
        }
        let (a, b) = (self.original[i], self.original[i + 1]);
        let fraction = at - i as f64;
        let span = distance(&self.waypoints[b], &self.waypoints[a]);
        if span == 0.0 {
            return a as f64;
        }
        let along = |j: usize| distance(&self.waypoints[j], &self.waypoints[a]) / span;
        (a..b)
            .find(|&j| along(j + 1) >= fraction)
            .map_or(b as f64, |j| {
                let (from, to) = (along(j), along(j + 1));
                let within = if to > from {
                    (fraction - from) / (to - from)
                } else {
                    0.0
                };
                j as f64 + within.clamp(0.0, 1.0)
            })
    }

    fn push(&mut self, q: Vec<f64>, t: f64, v: Vec<f64>) {
        self.waypoints.push(q);
        self.times.push(t);
        self.velocities.push(v);
    }
}

/// The index of the last waypoint of the straight stretch that starts at `start`.
fn stretch_end(path: &[Vec<f64>], start: usize) -> usize {
    let direction = |k: usize| unit(&difference(&path[k + 1], &path[k]));
    let first = direction(start);
    let mut end = start + 1;
    while end + 1 < path.len() {
        let next = direction(end);
        let same = match (&first, &next) {
            (Some(a), Some(b)) => {
                difference(a, b).iter().map(|x| x * x).sum::<f64>().sqrt() < SAME_DIRECTION
            }
            // A repeated waypoint does not turn the path.
            (_, None) => true,
            (None, Some(_)) => false,
        };
        if !same {
            break;
        }
        end += 1;
    }
    end
}

/// Times the straight stretch `stretch` (its first waypoint already pushed, at rest) and
/// pushes the rest of its waypoints and the profile's switch points, ending at rest.
fn time_stretch(stretch: &[Vec<f64>], limits: &JointLimits, out: &mut TimedPath) {
    let a = &stretch[0];
    let b = &stretch[stretch.len() - 1];
    let d = difference(b, a);
    // The path parameter u in [0, 1]: q = a + u·d; joint i moves at u'·d_i.
    let bound = |limit: &[f64]| {
        d.iter()
            .zip(limit)
            .filter(|(di, _)| **di != 0.0)
            .map(|(di, l)| l / di.abs())
            .fold(f64::INFINITY, f64::min)
    };
    let (v_max, a_max) = (bound(limits.velocity()), bound(limits.acceleration()));
    let t0 = *out.times.last().unwrap_or(&0.0);
    if !(v_max.is_finite() && a_max.is_finite()) {
        // Nothing moves (or no joint is limited): the stretch takes no time.
        for q in &stretch[1..] {
            out.original.push(out.waypoints.len());
            out.push(q.clone(), t0, vec![0.0; d.len()]);
        }
        return;
    }
    let profile = Profile::new(v_max, a_max);
    let velocity = |u_dot: f64| d.iter().map(|x| x * u_dot).collect::<Vec<_>>();
    let point = |u: f64| a.iter().zip(&d).map(|(x, y)| x + y * u).collect::<Vec<_>>();
    // The stretch's own waypoints at their parameter, and the switch points.
    let length_sq: f64 = d.iter().map(|x| x * x).sum();
    let mut marks: Vec<(f64, Option<&Vec<f64>>)> = stretch[1..]
        .iter()
        .map(|q| {
            let along: f64 = difference(q, a).iter().zip(&d).map(|(x, y)| x * y).sum();
            ((along / length_sq).clamp(0.0, 1.0), Some(q))
        })
        .collect();
    for u in profile.switches() {
        marks.push((u, None));
    }
    marks.sort_by(|x, y| x.0.total_cmp(&y.0));
    for (u, q) in marks {
        let (t, u_dot) = profile.at(u);
        if q.is_some() {
            out.original.push(out.waypoints.len());
        }
        let q = q.cloned().unwrap_or_else(|| point(u));
        let v = if u >= 1.0 {
            vec![0.0; d.len()]
        } else {
            velocity(u_dot)
        };
        out.push(q, t0 + t, v);
    }
}

/// A rest-to-rest speed profile of the path parameter from 0 to 1 under speed `v` and
/// acceleration `a`: accelerate, cruise (when full speed is reached), brake.
#[derive(Debug, Clone, Copy)]
struct Profile {
    /// Peak speed.
    peak: f64,
    /// Acceleration.
    accel: f64,
    /// Parameter travelled while accelerating (and while braking).
    ramp: f64,
    /// Duration of the cruise.
    cruise: f64,
}

impl Profile {
    fn new(v: f64, a: f64) -> Self {
        // Reaching v takes v²/(2a) of the parameter; both ramps must fit in 1.
        let peak = v.min((a).sqrt());
        let ramp = peak * peak / (2.0 * a);
        let cruise = (1.0 - 2.0 * ramp).max(0.0) / peak;
        Profile {
            peak,
            accel: a,
            ramp,
            cruise,
        }
    }

    /// Parameters where the acceleration changes, strictly inside (0, 1).
    fn switches(&self) -> Vec<f64> {
        let mut s = vec![self.ramp];
        if self.cruise > 0.0 {
            s.push(1.0 - self.ramp);
        }
        s.retain(|u| *u > 0.0 && *u < 1.0);
        s
    }

    fn ramp_time(&self) -> f64 {
        self.peak / self.accel
    }

    /// Time (from the stretch's start) and speed at parameter `u`.
    fn at(&self, u: f64) -> (f64, f64) {
        let tr = self.ramp_time();
        if u <= self.ramp {
            let t = (2.0 * u / self.accel).sqrt();
            (t, self.accel * t)
        } else if u <= 1.0 - self.ramp {
            (tr + (u - self.ramp) / self.peak, self.peak)
        } else {
            let left = (1.0 - u).max(0.0);
            let t_left = (2.0 * left / self.accel).sqrt();
            (2.0 * tr + self.cruise - t_left, self.accel * t_left)
        }
    }
}

/// Configuration and joint velocity at time `t` (clamped to the path's time span) of the
/// path through `waypoints` at `times` with `velocities`, the acceleration constant between
/// two waypoints; `None` for no waypoints or lists of different lengths.
pub fn sample(
    waypoints: &[Vec<f64>],
    times: &[f64],
    velocities: &[Vec<f64>],
    t: f64,
) -> Option<(Vec<f64>, Vec<f64>)> {
    if times.len() != waypoints.len() || velocities.len() != waypoints.len() {
        return None;
    }
    let last = times.len().checked_sub(1)?;
    if t >= times[last] {
        return Some((waypoints[last].clone(), velocities[last].clone()));
    }
    let k = times.partition_point(|&tk| tk <= t).saturating_sub(1);
    Some(between(
        (&waypoints[k], &velocities[k], times[k]),
        (&waypoints[k + 1], &velocities[k + 1], times[k + 1]),
        t,
    ))
}

/// Configuration and velocity at `t` between two timed waypoints, at constant acceleration.
pub fn between(
    (q0, v0, t0): (&[f64], &[f64], f64),
    (q1, v1, t1): (&[f64], &[f64], f64),
    t: f64,
) -> (Vec<f64>, Vec<f64>) {
    let span = t1 - t0;
    if span <= 0.0 {
        return (q1.to_vec(), v1.to_vec());
    }
    let tau = (t - t0).clamp(0.0, span);
    let q = q0
        .iter()
        .zip(v0)
        .zip(v1)
        .map(|((q, a), b)| q + a * tau + 0.5 * (b - a) / span * tau * tau)
        .collect();
    let v = v0
        .iter()
        .zip(v1)
        .map(|(a, b)| a + (b - a) / span * tau)
        .collect();
    (q, v)
}

fn difference(a: &[f64], b: &[f64]) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| x - y).collect()
}

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

fn unit(v: &[f64]) -> Option<Vec<f64>> {
    let n = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    (n > 0.0).then(|| v.iter().map(|x| x / n).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn limits(v: f64, a: f64, n: usize) -> JointLimits {
        JointLimits::new(vec![v; n], vec![a; n]).expect("positive limits")
    }

    #[test]
    fn a_long_stretch_cruises_at_the_speed_limit() {
        // 4 rad at 1 rad/s and 1 rad/s²: 1 s up, 3 s cruise, 1 s down.
        let path = vec![vec![0.0], vec![2.0], vec![4.0]];
        let timed = time_path(&path, &limits(1.0, 1.0, 1), 10.0);
        assert!(
            (timed.times.last().copied().unwrap_or(0.0) - 15.0).abs() < 1e-9,
            "{timed:?}"
        );
        assert_eq!(timed.original, vec![0, 2, 4]);
        let (q, v) =
            sample(&timed.waypoints, &timed.times, &timed.velocities, 12.5).expect("a timed path");
        assert!(
            (q[0] - 2.0).abs() < 1e-9 && (v[0] - 1.0).abs() < 1e-9,
            "{q:?} {v:?}"
        );
    }

    #[test]
    fn a_short_stretch_is_triangular_and_the_path_stops_where_it_turns() {
        let path = vec![vec![0.0, 0.0], vec![1.0, 0.0], vec![1.0, 1.0]];
        let timed = time_path(&path, &limits(10.0, 1.0, 2), 0.0);
        // Each leg: 2·sqrt(1/1) = 2 s, at rest at the corner.
        assert!((timed.times.last().copied().unwrap_or(0.0) - 4.0).abs() < 1e-9);
        let corner = timed.original[1];
        assert!(timed.velocities[corner].iter().all(|v| v.abs() < 1e-12));
        assert!((timed.position_of(1.5) - (corner as f64 + 1.0)).abs() < 1e-9);
    }
}
