//! Smooth joint paths: a certified polyline whose corners are rounded by circular arcs within
//! a bounded deviation (Kunz and Stilman's blends, what MoveIt's TOTG runs on).
//!
//! A segment stores its curve as the polyline it was planned on (its `path`) and one *blend
//! length* per waypoint: 0 where the path goes straight on or stops, else the distance `ℓ`
//! (joint-space, rad) from the corner at which a circular arc, tangent to both legs, leaves
//! the incoming leg and joins the outgoing one. An arc turning by `α` has radius
//! `ℓ / tan(α/2)` and stays within `r (1 − cos(α/2))` of the polyline ([`deviation`]): every
//! point of it is that close to a point of the polyline within `ℓ` of the corner. That bound
//! is what the certifier proves a tube around the checked polyline for
//! ([`crate::motion::certify`]).
//!
//! Waypoints in the same joint-space direction as their neighbours (within
//! [`SAME_DIRECTION`]) are not corners: the curve runs straight through them. A corner with
//! no blend is a stop: the curve's direction jumps there, so its speed must be zero.

/// Two leg directions closer than this (difference of unit vectors) are the same direction:
/// the path does not turn there.
pub const SAME_DIRECTION: f64 = 1e-9;

/// Corners that turn by more than this (rad, 179°) are not blended: the path nearly reverses
/// and an arc would have to be tiny; the motion stops there.
pub const MAX_BLENDED_TURN: f64 = 179.0 * std::f64::consts::PI / 180.0;

/// Two consecutive waypoints nearer than this (rad) are one.
const SAME_POINT: f64 = 1e-12;

/// The distance (rad) between the arc of a blend of length `length` at a corner turning by
/// `turn` (rad) and the polyline: `r (1 − cos(turn/2))` with `r = length / tan(turn/2)`.
pub fn deviation(length: f64, turn: f64) -> f64 {
    if length <= 0.0 || turn <= 0.0 {
        return 0.0;
    }
    let half = turn / 2.0;
    length / half.tan() * (1.0 - half.cos())
}

/// The blend length at each waypoint of `path` for arcs that deviate at most
/// `max_deviation` (rad) from it: at each corner (a waypoint where the path turns), the
/// longest `ℓ` within the deviation and within half of each leg (so that two blends never
/// overlap); 0 at the ends, where the path goes straight on, and at corners that turn by more
/// than [`MAX_BLENDED_TURN`]. A `max_deviation` of 0 gives no blends: the motion stops at
/// every corner.
pub fn blend_lengths(path: &[Vec<f64>], max_deviation: f64) -> Vec<f64> {
    let mut lengths = vec![0.0; path.len()];
    if !(max_deviation > 0.0) {
        return lengths;
    }
    let corners = corners(path);
    for w in corners.windows(3) {
        let (a, k, b) = (w[0], w[1], w[2]);
        let (p, c, n) = (&path[a], &path[k], &path[b]);
        let (Some(into), Some(out)) = (unit(&difference(c, p)), unit(&difference(n, c))) else {
            continue;
        };
        let turn = angle(&into, &out);
        if turn > MAX_BLENDED_TURN {
            continue;
        }
        let half = turn / 2.0;
        let by_deviation = max_deviation * half.tan() / (1.0 - half.cos());
        let legs = distance(c, p).min(distance(n, c)) / 2.0;
        let length = by_deviation.min(legs);
        if length.is_finite() && length > 0.0 {
            lengths[k] = length;
        }
    }
    lengths
}

/// The indices of `path`'s ends and of its corners: waypoints where it turns. Repeated
/// waypoints, and waypoints that keep within [`SAME_DIRECTION`] of the direction in which the
/// straight stretch through them started, are left out.
pub fn corners(path: &[Vec<f64>]) -> Vec<usize> {
    let Some(last) = path.len().checked_sub(1) else {
        return Vec::new();
    };
    let mut distinct = vec![0];
    for k in 1..=last {
        if distance(&path[k], &path[distinct[distinct.len() - 1]]) > SAME_POINT {
            distinct.push(k);
        }
    }
    if distinct.len() == 1 {
        return distinct;
    }
    // The end is the path's own last waypoint, even when it repeats the one before.
    let end = distinct.len() - 1;
    distinct[end] = last;
    let mut kept = vec![0];
    let mut stretch: Option<Vec<f64>> = None;
    for j in 1..distinct.len() {
        let here = unit(&difference(&path[distinct[j]], &path[distinct[j - 1]]));
        match (&stretch, &here) {
            (Some(s), Some(h)) if norm(&difference(s, h)) < SAME_DIRECTION => {}
            (None, _) => stretch = here,
            _ => {
                kept.push(distinct[j - 1]);
                stretch = here;
            }
        }
    }
    kept.push(last);
    kept
}

/// A bound (rad) on how far the curve's straight legs (from corner to corner, [`corners`])
/// stray from the waypoints of `path` they run straight through: 0 when every waypoint is a
/// corner, else `2 · SAME_DIRECTION` times the path's length (a waypoint strays that far from
/// the line of its stretch's first direction, and the leg's end likewise), plus
/// the distance under which two waypoints are one.
pub fn straight_drift(path: &[Vec<f64>]) -> f64 {
    if corners(path).len() == path.len() {
        return 0.0;
    }
    let length: f64 = path.windows(2).map(|w| distance(&w[1], &w[0])).sum();
    2.0 * SAME_DIRECTION * length + SAME_POINT
}

/// One piece of a curve.
#[derive(Debug, Clone, PartialEq)]
enum Shape {
    /// `from + direction · s`.
    Line { from: Vec<f64>, direction: Vec<f64> },
    /// `centre + radius (x cos φ + y sin φ)` with `φ = s / radius`.
    Arc {
        centre: Vec<f64>,
        x: Vec<f64>,
        y: Vec<f64>,
        radius: f64,
    },
}

/// A piece of a curve and its length (rad of joint-space arc length).
#[derive(Debug, Clone, PartialEq)]
struct Piece {
    shape: Shape,
    length: f64,
}

/// A blend of a curve: where it is on the polyline and how far it strays from it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Blend {
    /// The corner's index in the polyline's waypoints.
    pub corner: usize,
    /// Its length `ℓ` (rad) along each leg from the corner.
    pub length: f64,
    /// The largest distance (rad) of the arc from the polyline ([`deviation`]).
    pub deviation: f64,
}

/// A joint path parameterized by arc length: lines and circular arcs, the direction
/// continuous but at its stops.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    pieces: Vec<Piece>,
    /// Arc length at the start of each piece.
    starts: Vec<f64>,
    /// Arc length of each stop: where the direction jumps.
    stops: Vec<f64>,
    blends: Vec<Blend>,
    /// The configuration where the curve starts (and is, when it has no pieces).
    start: Vec<f64>,
    end: Vec<f64>,
}

impl Curve {
    /// The curve through `path`, each corner rounded by the blend of its length in `blends`
    /// (one per waypoint; missing or 0: none). A blend that would not fit (longer than half
    /// of a leg, or at a corner that does not turn) is left out.
    pub fn new(path: &[Vec<f64>], blends: &[f64]) -> Curve {
        let start = path.first().cloned().unwrap_or_default();
        let end = path.last().cloned().unwrap_or_default();
        let mut curve = Curve {
            pieces: Vec::new(),
            starts: Vec::new(),
            stops: Vec::new(),
            blends: Vec::new(),
            start: start.clone(),
            end,
        };
        let corners = corners(path);
        if corners.len() < 2 {
            return curve;
        }
        let mut at = start;
        for w in corners.windows(3) {
            let (a, k, b) = (w[0], w[1], w[2]);
            let (p, c, n) = (&path[a], &path[k], &path[b]);
            let (Some(into), Some(out)) = (unit(&difference(c, p)), unit(&difference(n, c))) else {
                continue;
            };
            let turn = angle(&into, &out);
            let length = blends.get(k).copied().unwrap_or(0.0);
            let fits = length > 0.0
                && turn > 0.0
                && turn <= MAX_BLENDED_TURN
                && length <= distance(c, p) / 2.0 * (1.0 + 1e-12)
                && length <= distance(n, c) / 2.0 * (1.0 + 1e-12);
            if !fits {
                curve.line(&at, c);
                if turn > 0.0 {
                    curve.stops.push(curve.length());
                }
                at = c.clone();
                continue;
            }
            let enter = along(c, &into, -length);
            let leave = along(c, &out, length);
            curve.line(&at, &enter);
            // Towards the centre: the part of `out` across `into`.
            let across: Vec<f64> = out
                .iter()
                .zip(&into)
                .map(|(o, i)| o - dot(&out, &into) * i)
                .collect();
            let Some(inward) = unit(&across) else {
                curve.line(&enter, c);
                curve.stops.push(curve.length());
                at = c.clone();
                continue;
            };
            let radius = length / (turn / 2.0).tan();
            let centre = along(&enter, &inward, radius);
            curve.push(
                Shape::Arc {
                    centre,
                    x: inward.iter().map(|v| -v).collect(),
                    y: into.clone(),
                    radius,
                },
                radius * turn,
            );
            curve.blends.push(Blend {
                corner: k,
                length,
                deviation: deviation(length, turn),
            });
            at = leave;
        }
        let last = &path[corners[corners.len() - 1]];
        curve.line(&at, last);
        curve
    }

    fn line(&mut self, from: &[f64], to: &[f64]) {
        let d = difference(to, from);
        let length = norm(&d);
        if let Some(direction) = unit(&d).filter(|_| length > SAME_POINT) {
            self.push(
                Shape::Line {
                    from: from.to_vec(),
                    direction,
                },
                length,
            );
        }
    }

    fn push(&mut self, shape: Shape, length: f64) {
        self.starts.push(self.length());
        self.pieces.push(Piece { shape, length });
    }

    /// Its length (rad of joint-space arc length).
    pub fn length(&self) -> f64 {
        match (self.starts.last(), self.pieces.last()) {
            (Some(s), Some(p)) => s + p.length,
            _ => 0.0,
        }
    }

    /// The blends that round its corners.
    pub fn blends(&self) -> &[Blend] {
        &self.blends
    }

    /// The arc lengths where its direction jumps (corners without a blend): the motion must
    /// stop there.
    pub fn stops(&self) -> &[f64] {
        &self.stops
    }

    /// The arc lengths where a piece ends and the next starts (the curvature jumps), the
    /// curve's ends included, in order.
    pub fn breaks(&self) -> Vec<f64> {
        let mut b = self.starts.clone();
        b.push(self.length());
        b
    }

    /// The length and, for an arc, the radius of each piece, in order (radius ∞ for a line).
    pub fn pieces(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.pieces.iter().map(|p| match p.shape {
            Shape::Line { .. } => (p.length, f64::INFINITY),
            Shape::Arc { radius, .. } => (p.length, radius),
        })
    }

    /// The index of the piece holding arc length `s`: the one that starts there when `s` is
    /// a break and `after`, else the one that ends there.
    fn piece(&self, s: f64, after: bool) -> Option<usize> {
        if self.pieces.is_empty() {
            return None;
        }
        let i = if after {
            self.starts.partition_point(|&start| start <= s)
        } else {
            self.starts.partition_point(|&start| start < s)
        };
        Some(i.saturating_sub(1).min(self.pieces.len() - 1))
    }

    /// The configuration at arc length `s` (clamped to the curve).
    pub fn point(&self, s: f64) -> Vec<f64> {
        let Some(i) = self.piece(s, true) else {
            return self.start.clone();
        };
        if s >= self.length() {
            return self.end.clone();
        }
        let piece = &self.pieces[i];
        let local = (s - self.starts[i]).clamp(0.0, piece.length);
        match &piece.shape {
            Shape::Line { from, direction } => along(from, direction, local),
            Shape::Arc {
                centre,
                x,
                y,
                radius,
            } => {
                let phi = local / radius;
                let (sin, cos) = phi.sin_cos();
                centre
                    .iter()
                    .zip(x.iter().zip(y))
                    .map(|(c, (a, b))| c + radius * (a * cos + b * sin))
                    .collect()
            }
        }
    }

    /// The first and second derivatives `dq/ds`, `d²q/ds²` at arc length `s`, on the piece
    /// that starts there (`after`) or ends there; zeros on a curve without pieces.
    pub fn derivatives(&self, s: f64, after: bool) -> (Vec<f64>, Vec<f64>) {
        let Some(i) = self.piece(s, after) else {
            return (vec![0.0; self.start.len()], vec![0.0; self.start.len()]);
        };
        let piece = &self.pieces[i];
        let local = (s - self.starts[i]).clamp(0.0, piece.length);
        match &piece.shape {
            Shape::Line { direction, .. } => (direction.clone(), vec![0.0; direction.len()]),
            Shape::Arc { x, y, radius, .. } => {
                let phi = local / radius;
                let (sin, cos) = phi.sin_cos();
                let first = x.iter().zip(y).map(|(a, b)| -a * sin + b * cos).collect();
                let second = x
                    .iter()
                    .zip(y)
                    .map(|(a, b)| -(a * cos + b * sin) / radius)
                    .collect();
                (first, second)
            }
        }
    }
}

fn along(from: &[f64], direction: &[f64], s: f64) -> Vec<f64> {
    from.iter().zip(direction).map(|(a, d)| a + d * s).collect()
}

fn difference(a: &[f64], b: &[f64]) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| x - y).collect()
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn norm(v: &[f64]) -> f64 {
    dot(v, v).sqrt()
}

fn distance(a: &[f64], b: &[f64]) -> f64 {
    norm(&difference(a, b))
}

fn unit(v: &[f64]) -> Option<Vec<f64>> {
    let n = norm(v);
    (n > 0.0).then(|| v.iter().map(|x| x / n).collect())
}

/// The angle (rad) between two unit vectors, accurate for small and large angles.
fn angle(a: &[f64], b: &[f64]) -> f64 {
    let sum = norm(&a.iter().zip(b).map(|(x, y)| x + y).collect::<Vec<_>>());
    let diff = norm(&difference(a, b));
    2.0 * diff.atan2(sum)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The distance from `q` to the polyline `path`.
    fn to_polyline(path: &[Vec<f64>], q: &[f64]) -> f64 {
        path.windows(2)
            .map(|w| {
                let d = difference(&w[1], &w[0]);
                let t = (dot(&difference(q, &w[0]), &d) / dot(&d, &d)).clamp(0.0, 1.0);
                distance(q, &along(&w[0], &d, t))
            })
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn straight_and_repeated_waypoints_are_not_corners() {
        let path = vec![
            vec![0.0, 0.0],
            vec![1.0, 0.0],
            vec![1.0, 0.0],
            vec![2.0, 0.0],
            vec![2.0, 1.0],
            vec![2.0, 3.0],
        ];
        assert_eq!(corners(&path), vec![0, 3, 5]);
        let curve = Curve::new(&path, &[]);
        assert!((curve.length() - 5.0).abs() < 1e-12);
        assert_eq!(curve.stops(), &[2.0]);
    }

    #[test]
    fn a_blended_corner_is_tangent_to_both_legs_within_its_deviation() {
        let path = vec![
            vec![0.0, 0.0, 0.0],
            vec![1.0, 0.0, 0.0],
            vec![1.0, 1.0, 0.5],
        ];
        let blends = blend_lengths(&path, 0.05);
        assert!(blends[1] > 0.0 && blends[0] == 0.0 && blends[2] == 0.0);
        let curve = Curve::new(&path, &blends);
        assert!(curve.stops().is_empty());
        let blend = curve.blends()[0];
        assert!((blend.deviation - 0.05).abs() < 1e-9, "{blend:?}");
        // Continuous, within the deviation, ending at the last waypoint.
        let n = 2000;
        let mut worst = 0.0f64;
        for k in 0..=n {
            let s = curve.length() * k as f64 / n as f64;
            let q = curve.point(s);
            worst = worst.max(to_polyline(&path, &q));
            let (d1, _) = curve.derivatives(s, true);
            assert!((norm(&d1) - 1.0).abs() < 1e-9);
        }
        assert!(worst <= blend.deviation + 1e-12 && worst > 0.9 * blend.deviation);
        assert!(distance(&curve.point(curve.length()), &path[2]) < 1e-12);
        // The direction is continuous at each break, and the arc's end is where the line
        // after it starts.
        for s in curve.breaks() {
            let (before, _) = curve.derivatives(s, false);
            let (after, _) = curve.derivatives(s, true);
            assert!(distance(&before, &after) < 1e-9, "at {s}");
            let eps = 1e-9;
            assert!(distance(&curve.point(s - eps), &curve.point(s + eps)) < 1e-8);
        }
    }

    #[test]
    fn blends_fit_within_half_of_each_leg() {
        let path = vec![
            vec![0.0, 0.0],
            vec![0.1, 0.0],
            vec![0.1, 0.1],
            vec![0.2, 0.1],
        ];
        let blends = blend_lengths(&path, 1.0);
        assert!((blends[1] - 0.05).abs() < 1e-12 && (blends[2] - 0.05).abs() < 1e-12);
        let curve = Curve::new(&path, &blends);
        assert_eq!(curve.blends().len(), 2);
        // A reversal is not blended: the motion stops there.
        let back = vec![vec![0.0], vec![1.0], vec![0.5]];
        assert_eq!(blend_lengths(&back, 1.0), vec![0.0; 3]);
        assert_eq!(Curve::new(&back, &[0.0, 0.2, 0.0]).stops(), &[1.0]);
    }
}
