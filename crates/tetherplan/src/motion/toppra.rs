//! Time-optimal path parameterization by reachability analysis (TOPP-RA; Pham and Pham,
//! T-RO 2018) under joint velocity and acceleration limits.
//!
//! The path parameter `s` (joint-space arc length of a [`Curve`]) is cut into a grid. With
//! `x = ṡ²` and `u = s̈` constant on each grid interval, `x` grows by `2 Δ u` across it, and
//! each joint's velocity `q' ṡ` and acceleration `q' u + q'' x` are linear in `(x, u)`:
//! every limit is a strip in the `(x, u)` plane. The acceleration limits are imposed at both
//! ends of each interval (with the derivatives of the piece the interval lies on), so that
//! they hold along it to second order; velocity limits at every gridpoint, and a speed of 0 at
//! the curve's stops (corners without a blend) and at its ends.
//!
//! A backward pass computes each gridpoint's *controllable set*: the `x` from which the end
//! can still be reached at rest. It is an interval `[0, hi]` (0, standing still, is always
//! controllable), and `hi` is the largest `x` at which the `u`-interval left by the strips and
//! by the next set is not empty. That interval's width is a concave piecewise-linear function
//! of `x`, so Newton's method from the top, stepping to the root of the two lines that bound
//! `u` there, reaches its root in a few steps and never passes it. A greedy forward pass then
//! takes the largest feasible `u` at every gridpoint.

use super::blend::Curve;
use crate::robot::JointLimits;

/// Gridpoints over the whole curve (as many as PyPI `toppra`'s default), before each piece's
/// own minimum and its breaks are added.
pub const GRID_INTERVALS: usize = 400;

/// Largest turn (rad) of an arc within one grid interval: the acceleration on an arc is
/// imposed at the interval's ends, and the arc's direction turns this far in between.
const MAX_TURN_PER_INTERVAL: f64 = 0.02;

/// Squared speeds above this are "no limit" (a joint without a velocity limit).
const NO_LIMIT: f64 = 1e12;

/// Newton steps toward a controllable set's end before giving up on it (standing still,
/// always controllable, is then taken): one step per line of the envelope it crosses.
const MAX_NEWTON_STEPS: usize = 64;

/// A speed profile along a curve: at each gridpoint, its arc length, the path speed `ṡ` and
/// the time from the start.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    /// Arc length (rad) of each gridpoint.
    pub s: Vec<f64>,
    /// Path speed `ṡ` (rad/s) at each gridpoint.
    pub speed: Vec<f64>,
    /// Time (s) from the start of the curve at each gridpoint.
    pub time: Vec<f64>,
}

/// The first and second derivatives of a curve's configuration by its arc length.
type Derivatives = (Vec<f64>, Vec<f64>);

/// A limit `|c u + b x| ≤ a`.
#[derive(Debug, Clone, Copy)]
struct Strip {
    c: f64,
    b: f64,
    a: f64,
}

/// A bound `u ≤ k0 + k1 x` (upper) or `u ≥ k0 + k1 x` (lower).
#[derive(Debug, Clone, Copy)]
struct Line {
    k0: f64,
    k1: f64,
}

impl Line {
    fn at(&self, x: f64) -> f64 {
        self.k0 + self.k1 * x
    }
}

/// The constraints of one grid interval on its start's `(x, u)`.
struct Interval {
    /// Largest `x` at its start: velocity limits, and acceleration strips that do not involve
    /// `u`.
    x_max: f64,
    upper: Vec<Line>,
    lower: Vec<Line>,
    /// Its length `Δ` (rad): `x` at its end is `x + 2 Δ u`.
    length: f64,
}

impl Interval {
    fn new(strips: &[Strip], x_max: f64, length: f64) -> Self {
        let mut x_max = x_max;
        let mut upper = Vec::with_capacity(strips.len());
        let mut lower = Vec::with_capacity(strips.len() + 1);
        for st in strips {
            if !st.a.is_finite() {
                continue;
            }
            if st.c.abs() < 1e-12 {
                if st.b.abs() > 0.0 {
                    x_max = x_max.min(st.a / st.b.abs());
                }
                continue;
            }
            let (hi, lo) = (
                Line {
                    k0: st.a / st.c,
                    k1: -st.b / st.c,
                },
                Line {
                    k0: -st.a / st.c,
                    k1: -st.b / st.c,
                },
            );
            if st.c > 0.0 {
                upper.push(hi);
                lower.push(lo);
            } else {
                upper.push(lo);
                lower.push(hi);
            }
        }
        // The next gridpoint's x stays non-negative.
        lower.push(Line {
            k0: 0.0,
            k1: -1.0 / (2.0 * length),
        });
        Interval {
            x_max,
            upper,
            lower,
            length,
        }
    }

    /// The `u` range at `x`, with the next gridpoint's `x` at most `next_hi`.
    fn range(&self, x: f64, next_hi: f64) -> (f64, f64) {
        let (lo, hi) = self.bounding_lines(x, next_hi);
        (lo.at(x), hi.at(x))
    }

    /// The lines that bound `u` at `x` from below and from above (the landing within
    /// `[0, next_hi]` included).
    fn bounding_lines(&self, x: f64, next_hi: f64) -> (Line, Line) {
        let lowest = |best: Line, line: &Line| if line.at(x) < best.at(x) { *line } else { best };
        let highest = |best: Line, line: &Line| if line.at(x) > best.at(x) { *line } else { best };
        let to_next = Line {
            k0: next_hi / (2.0 * self.length),
            k1: -1.0 / (2.0 * self.length),
        };
        let hi = self.upper.iter().fold(to_next, lowest);
        let below = Line {
            k0: f64::NEG_INFINITY,
            k1: 0.0,
        };
        let lo = self.lower.iter().fold(below, highest);
        (lo, hi)
    }

    /// The largest `x` in `[0, x_max]` from which some `u` keeps within the limits and lands
    /// within `[0, next_hi]`: the controllable set's upper end.
    fn controllable(&self, next_hi: f64) -> f64 {
        let mut x = self.x_max.min(NO_LIMIT);
        // The width hi − lo of the u-range is concave in x and not negative at x = 0: the
        // root of the two bounding lines at x lies between the width's root and x.
        for _ in 0..MAX_NEWTON_STEPS {
            let (lo, hi) = self.bounding_lines(x, next_hi);
            let (lo_x, hi_x) = (lo.at(x), hi.at(x));
            // Up to rounding: landing on a next set of one point (a stop) makes the range a
            // single u, computed two ways.
            if hi_x >= lo_x - 1e-9 * (1.0 + lo_x.abs().max(hi_x.abs())) {
                return x;
            }
            let narrowing = lo.k1 - hi.k1;
            let root = (hi.k0 - lo.k0) / narrowing;
            if !(narrowing > 0.0 && root < x) {
                break;
            }
            x = root.max(0.0);
        }
        0.0
    }
}

/// The time-optimal profile along `curve` from rest to rest under `limits` (one per joint).
pub fn parameterize(curve: &Curve, limits: &JointLimits) -> Profile {
    let s = grid(curve);
    let n = s.len();
    if n < 2 {
        return Profile {
            speed: vec![0.0; n],
            time: vec![0.0; n],
            s,
        };
    }
    let stops = curve.stops();
    let is_stop = |x: f64| {
        stops
            .iter()
            .any(|&p| (p - x).abs() <= 1e-12 * (1.0 + p.abs()))
    };
    // The derivatives at each gridpoint on the piece that ends there and on the one that
    // starts there (the same piece inside it).
    let sides: Vec<[Derivatives; 2]> = s
        .iter()
        .map(|&si| [curve.derivatives(si, false), curve.derivatives(si, true)])
        .collect();
    // Velocity limits at each gridpoint, from both sides of it.
    let x_cap: Vec<f64> = s
        .iter()
        .zip(&sides)
        .enumerate()
        .map(|(i, (&si, sides))| {
            if i == 0 || i == n - 1 || is_stop(si) {
                return 0.0;
            }
            sides
                .iter()
                .map(|(d1, _)| {
                    d1.iter()
                        .zip(limits.velocity())
                        .filter(|(d, _)| d.abs() > 0.0)
                        .map(|(d, v)| (v / d).powi(2))
                        .fold(NO_LIMIT, f64::min)
                })
                .fold(NO_LIMIT, f64::min)
        })
        .collect();
    let mut strips = Vec::with_capacity(2 * limits.acceleration().len());
    let intervals: Vec<Interval> = (0..n - 1)
        .map(|i| {
            let length = s[i + 1] - s[i];
            // The interval's piece: the one that starts at its start and ends at its end.
            let ((d1, d2), (e1, e2)) = (&sides[i][1], &sides[i + 1][0]);
            strips.clear();
            for (j, &a) in limits.acceleration().iter().enumerate() {
                strips.push(Strip {
                    c: d1[j],
                    b: d2[j],
                    a,
                });
                // At the end: q' u + q'' (x + 2 Δ u).
                strips.push(Strip {
                    c: e1[j] + 2.0 * length * e2[j],
                    b: e2[j],
                    a,
                });
            }
            Interval::new(&strips, x_cap[i], length)
        })
        .collect();
    // Backward: controllable sets [0, hi].
    let mut hi = vec![0.0; n];
    for i in (0..n - 1).rev() {
        hi[i] = intervals[i].controllable(hi[i + 1]).min(x_cap[i]);
    }
    hi[0] = 0.0;
    // Forward: the largest feasible acceleration.
    let mut x = vec![0.0; n];
    for i in 0..n - 1 {
        // The range is not empty for x[i] within its controllable set (up to rounding); the
        // upper end keeps the next x within the next set.
        let (_, u) = intervals[i].range(x[i], hi[i + 1]);
        x[i + 1] = (x[i] + 2.0 * intervals[i].length * u).clamp(0.0, hi[i + 1]);
    }
    let speed: Vec<f64> = x.iter().map(|v| v.max(0.0).sqrt()).collect();
    let mut time = vec![0.0; n];
    for i in 0..n - 1 {
        let sum = speed[i] + speed[i + 1];
        let dt = if sum > 0.0 {
            2.0 * (s[i + 1] - s[i]) / sum
        } else {
            0.0
        };
        time[i + 1] = time[i] + dt;
    }
    Profile { s, speed, time }
}

/// The gridpoints along `curve`: every break between pieces, and each piece cut into
/// intervals no longer than the curve's length over [`GRID_INTERVALS`], and (on arcs) turning
/// by at most [`MAX_TURN_PER_INTERVAL`]; at least two intervals a piece, so that a piece
/// between two stops has a gridpoint where it moves.
fn grid(curve: &Curve) -> Vec<f64> {
    let total = curve.length();
    let breaks = curve.breaks();
    if total <= 0.0 || breaks.len() < 2 {
        return vec![0.0];
    }
    let step = total / GRID_INTERVALS as f64;
    let mut s = vec![0.0];
    for ((length, radius), start) in curve.pieces().zip(&breaks) {
        let by_length = (length / step).ceil();
        let by_turn = if radius.is_finite() {
            (length / radius / MAX_TURN_PER_INTERVAL).ceil()
        } else {
            0.0
        };
        let count = by_length.max(by_turn).max(2.0) as usize;
        for k in 1..=count {
            s.push(start + length * k as f64 / count as f64);
        }
    }
    let last = s.len() - 1;
    s[last] = total;
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn limits(v: f64, a: f64, n: usize) -> JointLimits {
        JointLimits::new(vec![v; n], vec![a; n]).expect("positive limits")
    }

    fn duration(p: &Profile) -> f64 {
        p.time.last().copied().unwrap_or(0.0)
    }

    proptest::proptest! {
        /// The controllable set's end is feasible, and a little above it is not (below the
        /// velocity cap).
        #[test]
        fn the_controllable_end_is_the_last_feasible_x(
            joints in proptest::collection::vec((-3.0..3.0f64, -3.0..3.0f64, 0.1..5.0f64), 1..8),
            cap in 0.01..100.0f64,
            length in 1e-4..0.1f64,
            next_hi in 0.0..50.0f64,
        ) {
            let strips: Vec<Strip> = joints.iter().map(|&(c, b, a)| Strip { c, b, a }).collect();
            let interval = Interval::new(&strips, cap, length);
            let end = interval.controllable(next_hi);
            let feasible = |x: f64| {
                let (lo, hi) = interval.range(x, next_hi);
                hi >= lo - 1e-9 * (1.0 + lo.abs().max(hi.abs()))
            };
            proptest::prop_assert!(end >= 0.0 && end <= interval.x_max);
            proptest::prop_assert!(feasible(end), "{end}");
            let above = end * (1.0 + 1e-6) + 1e-9;
            if above < interval.x_max {
                proptest::prop_assert!(!feasible(above), "{end}, {above}");
            }
        }
    }

    #[test]
    fn a_long_straight_line_is_a_trapezoid() {
        // 4 rad at 1 rad/s and 1 rad/s²: 1 s up, 3 s cruise, 1 s down.
        let curve = Curve::new(&[vec![0.0], vec![4.0]], &[]);
        let p = parameterize(&curve, &limits(1.0, 1.0, 1));
        assert!((duration(&p) - 5.0).abs() < 5e-3, "{}", duration(&p));
        let peak = p.speed.iter().copied().fold(0.0, f64::max);
        assert!((peak - 1.0).abs() < 1e-9, "{peak}");
        // Accelerating at the limit: at s = 0.25 (u = 1), ṡ = sqrt(2 · 0.25).
        let k =
            p.s.iter()
                .position(|&s| (s - 0.25).abs() < 1e-9)
                .expect("gridpoint");
        assert!((p.speed[k] - 0.5f64.sqrt()).abs() < 1e-9, "{}", p.speed[k]);
    }

    #[test]
    fn a_short_straight_line_is_a_triangle() {
        // 1 rad at 10 rad/s and 1 rad/s²: 2·sqrt(1/1) = 2 s, peak 1 rad/s at the middle.
        let curve = Curve::new(&[vec![0.0, 0.0], vec![0.6, 0.8]], &[]);
        // Joint 1 moves 0.8 rad per rad of arc: its limits bind.
        let p = parameterize(&curve, &limits(10.0, 0.8, 2));
        assert!((duration(&p) - 2.0).abs() < 5e-3, "{}", duration(&p));
        let peak = p.speed.iter().copied().fold(0.0, f64::max);
        assert!((peak - 1.0).abs() < 1e-2, "{peak}");
        assert_eq!(p.speed[0], 0.0);
        assert_eq!(p.speed[p.speed.len() - 1], 0.0);
    }

    #[test]
    fn the_motion_stops_at_an_unblended_corner_and_slows_on_a_blend() {
        let path = vec![vec![0.0, 0.0], vec![1.0, 0.0], vec![1.0, 1.0]];
        let l = limits(10.0, 1.0, 2);
        let stopped = parameterize(&Curve::new(&path, &[]), &l);
        // Two triangles of 2 s each.
        assert!(
            (duration(&stopped) - 4.0).abs() < 1e-2,
            "{}",
            duration(&stopped)
        );
        let corner = stopped
            .s
            .iter()
            .position(|&s| (s - 1.0).abs() < 1e-12)
            .expect("corner");
        assert_eq!(stopped.speed[corner], 0.0);
        let curve = Curve::new(&path, &[0.0, 0.5, 0.0]);
        let blended = parameterize(&curve, &l);
        assert!(
            duration(&blended) < duration(&stopped) - 0.3,
            "{}",
            duration(&blended)
        );
        // On the arc (radius 0.5), q'' = 1/r: each joint's acceleration q'u + q''x within 1
        // (up to the tolerance of the controllable sets).
        for (k, &s) in blended.s.iter().enumerate() {
            let (d1, d2) = curve.derivatives(s, true);
            let x = blended.speed[k].powi(2);
            if let Some(next) = blended.s.get(k + 1) {
                let u = (blended.speed[k + 1].powi(2) - x) / (2.0 * (next - s));
                for j in 0..2 {
                    assert!((d1[j] * u + d2[j] * x).abs() <= 1.0 + 1e-6, "at {s}");
                }
            }
        }
    }
}
