//! Balls fitted to a convex hull, tight enough that most pairs of links near each other are
//! proven apart without an exact test.
//!
//! The polytope is cut by axis-aligned planes into convex pieces, each covered by one ball.
//! A piece is kept as its boundary polygons: cutting it by a plane clips each polygon to one
//! side and closes the cut with the polygon of the crossing points, so a piece's vertices are
//! exactly those of the polytope intersected with a box, and the ball around them covers
//! the piece (a ball is convex). The piece's ball centre minimises the ball's protrusion
//! bound, its radius minus the depth of its centre in the polytope (no point of the ball
//! lies farther than that outside the polytope). The piece of largest protrusion is cut in
//! two across the middle of its extent along the axis whose cut leaves the least protrusion
//! (a piece no cut improves is kept whole), until every protrusion is at most [`TOLERANCE`]
//! or there are [`MAX_BALLS`] pieces.

use crate::math::{Point3, Vec3};

/// Protrusion (m) below which a piece is not cut further.
pub(super) const TOLERANCE: f64 = 0.004;

/// Most balls one polytope is covered by.
pub(super) const MAX_BALLS: usize = 24;

/// A ball covering one piece of a polytope.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct FittedBall {
    /// Centre, in the polytope's frame.
    pub(super) centre: Point3,
    /// Radius: every point of the piece is within it of the centre.
    pub(super) radius: f64,
    /// Depth of the centre in the polytope: the ball of this radius lies inside (0 if the
    /// centre is outside).
    pub(super) depth: f64,
}

/// A convex polytope as its boundary polygons and its facet planes.
#[derive(Debug, Clone)]
pub(super) struct Polytope {
    faces: Vec<Vec<Point3>>,
    /// Outward unit normal `n` and offset `d` of each facet: inside is `n · p ≤ d`.
    planes: Vec<(Vec3, f64)>,
    /// The points the polytope is the hull of: each is covered by the ball of the piece whose
    /// box holds it, whatever rounding did to the facets.
    cloud: Vec<Point3>,
}

/// One piece: the polytope within the box `lo`–`hi` (cut planes so far).
#[derive(Debug, Clone)]
struct Piece {
    faces: Vec<Vec<Point3>>,
    lo: Vec3,
    hi: Vec3,
    ball: FittedBall,
}

impl Piece {
    fn protrusion(&self) -> f64 {
        self.ball.radius - self.ball.depth
    }
}

impl Polytope {
    /// The hull of `points` given by its triangles (indices into `points`), or `None` if no
    /// triangle has an area.
    pub(super) fn from_triangles(points: &[Point3], triangles: &[[u32; 3]]) -> Option<Self> {
        let centroid = points.iter().fold(Vec3::zeros(), |s, p| s + p.coords) / points.len() as f64;
        let mut faces = Vec::with_capacity(triangles.len());
        let mut planes = Vec::with_capacity(triangles.len());
        for t in triangles {
            let [a, b, c] = t.map(|i| points.get(i as usize).copied());
            let (Some(a), Some(b), Some(c)) = (a, b, c) else {
                continue;
            };
            let Some(normal) = (b - a).cross(&(c - a)).try_normalize(0.0) else {
                continue;
            };
            let offset = normal.dot(&a.coords);
            // Outward: the centroid is inside.
            let (normal, offset) = if normal.dot(&centroid) > offset {
                (-normal, -offset)
            } else {
                (normal, offset)
            };
            planes.push((normal, offset));
            faces.push(vec![a, b, c]);
        }
        (!faces.is_empty()).then(|| Polytope {
            faces,
            planes,
            cloud: points.to_vec(),
        })
    }

    /// Depth of `p` in the polytope: its distance to the nearest facet plane, negative
    /// outside.
    fn depth(&self, p: &Vec3) -> f64 {
        self.planes
            .iter()
            .map(|(n, d)| d - n.dot(p))
            .fold(f64::INFINITY, f64::min)
    }

    /// The covering balls, at most [`MAX_BALLS`].
    pub(super) fn cover(&self) -> Vec<FittedBall> {
        let unbounded = Vec3::repeat(f64::INFINITY);
        let Some(whole) = self.piece(self.faces.clone(), -unbounded, unbounded) else {
            return Vec::new();
        };
        let mut pieces = vec![whole];
        // Pieces that no cut improves.
        let mut kept: Vec<Piece> = Vec::new();
        while pieces.len() + kept.len() < MAX_BALLS {
            let Some((worst, _)) = pieces
                .iter()
                .enumerate()
                .filter(|(_, p)| p.protrusion() > TOLERANCE)
                .max_by(|(_, a), (_, b)| a.protrusion().total_cmp(&b.protrusion()))
            else {
                break;
            };
            let piece = pieces.swap_remove(worst);
            match self.best_cut(&piece) {
                Some(parts) => pieces.extend(parts),
                None => kept.push(piece),
            }
        }
        pieces.into_iter().chain(kept).map(|p| p.ball).collect()
    }

    /// The two parts of `piece` cut across the middle of its extent along the axis that
    /// gives the least protrusion of the worse part, if that is less than the piece's own.
    fn best_cut(&self, piece: &Piece) -> Option<Vec<Piece>> {
        let (lo, hi) = bounds(piece.faces.iter().flatten())?;
        (0..3)
            .filter(|&axis| hi[axis] > lo[axis])
            .map(|axis| {
                let cut = (lo[axis] + hi[axis]) / 2.0;
                let (mut below_hi, mut above_lo) = (piece.hi, piece.lo);
                below_hi[axis] = cut;
                above_lo[axis] = cut;
                let below = self.piece(clip(&piece.faces, axis, cut, true), piece.lo, below_hi);
                let above = self.piece(clip(&piece.faces, axis, cut, false), above_lo, piece.hi);
                let parts: Vec<Piece> = below.into_iter().chain(above).collect();
                let worst = parts
                    .iter()
                    .map(Piece::protrusion)
                    .fold(f64::NEG_INFINITY, f64::max);
                (worst, parts)
            })
            .filter(|(worst, parts)| !parts.is_empty() && *worst < piece.protrusion())
            .min_by(|(a, _), (b, _)| a.total_cmp(b))
            .map(|(_, parts)| parts)
    }

    /// The piece bounded by `faces` within the box `lo`–`hi`, with its fitted ball; `None`
    /// if it has no vertex.
    fn piece(&self, faces: Vec<Vec<Point3>>, lo: Vec3, hi: Vec3) -> Option<Piece> {
        let in_box = |p: &&Point3| (0..3).all(|i| p[i] >= lo[i] && p[i] <= hi[i]);
        let points: Vec<Point3> = faces
            .iter()
            .flatten()
            .chain(self.cloud.iter().filter(in_box))
            .copied()
            .collect();
        let ball = self.fit(&points)?;
        Some(Piece {
            faces,
            lo,
            hi,
            ball,
        })
    }

    /// The ball around `points` whose protrusion bound is least, by a compass search from
    /// the centre of their box.
    fn fit(&self, points: &[Point3]) -> Option<FittedBall> {
        let (lo, hi) = bounds(points)?;
        let radius_at = |c: &Vec3| {
            points
                .iter()
                .map(|p| (p.coords - c).norm_squared())
                .fold(0.0, f64::max)
                .sqrt()
        };
        let cost = |c: &Vec3| radius_at(c) - self.depth(c);
        let mut centre = (lo + hi) / 2.0;
        let mut best = cost(&centre);
        let extent = (hi - lo).max();
        let mut step = extent / 4.0;
        while step > extent * 1e-3 {
            let improved = (0..6).find_map(|k| {
                let mut c = centre;
                c[k / 2] += if k % 2 == 0 { step } else { -step };
                let value = cost(&c);
                (value < best).then_some((c, value))
            });
            match improved {
                Some((c, value)) => (centre, best) = (c, value),
                None => step /= 2.0,
            }
        }
        Some(FittedBall {
            centre: Point3::from(centre),
            radius: radius_at(&centre),
            depth: self.depth(&centre).max(0.0),
        })
    }
}

/// The corners of the box around `points`, `None` if there is none.
fn bounds<'a>(points: impl IntoIterator<Item = &'a Point3>) -> Option<(Vec3, Vec3)> {
    let mut points = points.into_iter();
    let first = points.next()?.coords;
    Some(points.fold((first, first), |(lo, hi), p| {
        (lo.inf(&p.coords), hi.sup(&p.coords))
    }))
}

/// The boundary polygons of the part of the polytope bounded by `faces` on one side of the
/// plane `p[axis] = value` (`below`: `p[axis] ≤ value`), closed by the polygon of the cut.
fn clip(faces: &[Vec<Point3>], axis: usize, value: f64, below: bool) -> Vec<Vec<Point3>> {
    let inside = |p: &Point3| {
        if below {
            p[axis] <= value
        } else {
            p[axis] >= value
        }
    };
    let mut out = Vec::with_capacity(faces.len());
    let mut cut: Vec<Point3> = Vec::new();
    for face in faces {
        let mut polygon = Vec::with_capacity(face.len() + 1);
        for (i, current) in face.iter().enumerate() {
            let next = &face[(i + 1) % face.len()];
            let current_in = inside(current);
            if current_in {
                polygon.push(*current);
                if current[axis] == value {
                    cut.push(*current);
                }
            }
            if current_in != inside(next) {
                let t = (value - current[axis]) / (next[axis] - current[axis]);
                let mut p = current + (next - current) * t;
                p[axis] = value;
                polygon.push(p);
                cut.push(p);
            }
        }
        if polygon.len() >= 3 {
            out.push(polygon);
        }
    }
    let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
    cut.sort_by(|a, b| {
        (a[u], a[v])
            .partial_cmp(&(b[u], b[v]))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    cut.dedup();
    if cut.len() >= 3 {
        let centre = cut.iter().fold(Vec3::zeros(), |s, p| s + p.coords) / cut.len() as f64;
        let angle = |p: &Point3| (p[v] - centre[v]).atan2(p[u] - centre[u]);
        cut.sort_by(|a, b| angle(a).total_cmp(&angle(b)));
        out.push(cut);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use parry3d_f64::transformation::convex_hull;

    /// The box of half extents `h`, as the hull of its corners.
    fn cuboid(h: Vec3) -> Polytope {
        let corners: Vec<Point3> = (0..8)
            .map(|k| {
                let s = |bit: usize| if k & (1 << bit) == 0 { -1.0 } else { 1.0 };
                Point3::new(s(0) * h.x, s(1) * h.y, s(2) * h.z)
            })
            .collect();
        let (points, triangles) = convex_hull(&corners);
        Polytope::from_triangles(&points, &triangles).expect("a box has triangles")
    }

    #[test]
    fn a_long_box_gets_several_tight_balls() {
        let h = Vec3::new(0.02, 0.02, 0.2);
        let balls = cuboid(h).cover();
        assert!(balls.len() > 4, "{} balls", balls.len());
        for b in &balls {
            assert!(b.radius - b.depth <= 0.02, "{b:?}");
        }
        for k in 0..8 {
            let s = |bit: usize| if k & (1 << bit) == 0 { -1.0 } else { 1.0 };
            let corner = Point3::new(s(0) * h.x, s(1) * h.y, s(2) * h.z);
            assert!(balls
                .iter()
                .any(|b| (corner - b.centre).norm() <= b.radius + 1e-12));
        }
    }

    #[test]
    fn clipping_a_cube_in_half_keeps_a_closed_half() {
        let cube = cuboid(Vec3::repeat(1.0));
        let half = clip(&cube.faces, 0, 0.25, true);
        let xs: Vec<f64> = half.iter().flatten().map(|p| p.x).collect();
        assert!(xs.iter().all(|&x| x <= 0.25));
        assert!(xs.contains(&0.25) && xs.contains(&-1.0));
        // The cut's polygon runs round the square x = 0.25, |y|, |z| <= 1 (with the points
        // where the triangles' diagonals cross it), through its four corners.
        let cap = half
            .iter()
            .find(|f| f.len() >= 4 && f.iter().all(|p| p.x == 0.25))
            .expect("the cut is closed");
        assert!(cap
            .iter()
            .all(|p| (p.y.abs() - 1.0).abs() < 1e-12 || (p.z.abs() - 1.0).abs() < 1e-12));
        let corners = cap
            .iter()
            .filter(|p| p.y.abs() == 1.0 && p.z.abs() == 1.0)
            .count();
        assert_eq!(corners, 4, "{cap:?}");
    }
}
