//! [`HullSupport`]: the exact support map of a convex hull by hill climbing over its
//! vertex adjacency, and [`exact_intersection`], parry's GJK run on it.
//!
//! parry 0.25's `ConvexPolyhedron` support map scans every vertex, and GJK calls it at every
//! step; a mesh hull has hundreds of vertices. On a convex polytope the vertices whose
//! value along a direction is at least `v` form a connected subgraph of its edge graph, so
//! walking from any vertex to a neighbour that is strictly farther along the direction ends
//! at a farthest vertex: the same support value as the scan. The walk starts from the
//! precomputed farthest vertex along the centre of the direction's cell in a cube map
//! ([`CUBE_CELLS`]² cells a face), usually a step or two from the end.

use crate::math::{Iso3, Point3, Vec3};
use parry3d_f64::query::gjk::{self, CSOPoint, GJKResult, VoronoiSimplex};
use parry3d_f64::shape::{ConvexPolyhedron, Shape, SupportMap, TypedShape};

/// A convex hull's vertices with their neighbours, for a hill-climbing support map, and an
/// optional border radius (a round hull: the hull grown by a ball).
#[derive(Debug, Clone)]
pub struct HullSupport {
    points: Vec<Point3>,
    /// Neighbours of vertex `i`: `neighbours[first[i]..first[i + 1]]`.
    first: Vec<u32>,
    neighbours: Vec<u32>,
    /// The farthest vertex along the centre direction of each cell of a cube map
    /// ([`CUBE_CELLS`]² cells on each of the faces +x, −x, +y, −y, +z, −z): where a climb
    /// along a direction in the cell starts.
    starts: Vec<u32>,
    border: f64,
}

impl HullSupport {
    /// The support map of `hull` grown by `border` (m, 0 for the hull itself).
    pub fn new(hull: &ConvexPolyhedron, border: f64) -> Self {
        let points = hull.points().to_vec();
        let n = points.len();
        let mut pairs: Vec<(u32, u32)> = Vec::with_capacity(hull.edges().len() * 2);
        for edge in hull.edges() {
            let (a, b) = (edge.vertices[0], edge.vertices[1]);
            pairs.push((a, b));
            pairs.push((b, a));
        }
        // Face loops too: every edge of the polytope lies on a face's boundary.
        let adj = hull.vertices_adj_to_face();
        for face in hull.faces() {
            let start = face.first_vertex_or_edge as usize;
            let count = face.num_vertices_or_edges as usize;
            for k in 0..count {
                let (a, b) = (adj[start + k], adj[start + (k + 1) % count]);
                pairs.push((a, b));
                pairs.push((b, a));
            }
        }
        pairs.sort_unstable();
        pairs.dedup();
        pairs.retain(|&(a, b)| a != b && (a as usize) < n && (b as usize) < n);
        let mut first = vec![0u32; n + 1];
        for &(a, _) in &pairs {
            first[a as usize + 1] += 1;
        }
        for i in 0..n {
            first[i + 1] += first[i];
        }
        let neighbours = pairs.iter().map(|&(_, b)| b).collect();
        let starts = (0..6 * CUBE_CELLS * CUBE_CELLS)
            .map(|cell| scan(&points, &cell_direction(cell)) as u32)
            .collect();
        HullSupport {
            points,
            first,
            neighbours,
            starts,
            border,
        }
    }

    /// The support map of a convex hull shape (plain or round), `None` for other shapes.
    pub fn of(shape: &dyn Shape) -> Option<Self> {
        match shape.as_typed_shape() {
            TypedShape::ConvexPolyhedron(hull) => Some(HullSupport::new(hull, 0.0)),
            TypedShape::RoundConvexPolyhedron(round) => {
                Some(HullSupport::new(&round.inner_shape, round.border_radius))
            }
            _ => None,
        }
    }

    /// The hull's vertices.
    pub fn points(&self) -> &[Point3] {
        &self.points
    }

    /// The border radius (m).
    pub fn border(&self) -> f64 {
        self.border
    }

    /// Index of a vertex farthest along `dir`.
    #[inline]
    pub fn support_index(&self, dir: &Vec3) -> usize {
        let mut current = self.starts[cube_cell(dir)] as usize;
        let mut value = self.points[current].coords.dot(dir);
        loop {
            let mut best = current;
            let range = self.first[current] as usize..self.first[current + 1] as usize;
            for &n in &self.neighbours[range] {
                let v = self.points[n as usize].coords.dot(dir);
                if v > value {
                    value = v;
                    best = n as usize;
                }
            }
            if best == current {
                return current;
            }
            current = best;
        }
    }
}

/// Cells along each side of a cube-map face.
const CUBE_CELLS: usize = 8;

/// The cube-map cell of direction `dir`: the face of its largest coordinate (sign included),
/// then the cell of the other two coordinates divided by it. Any cell for a zero or NaN
/// direction.
#[inline]
fn cube_cell(dir: &Vec3) -> usize {
    let a = dir.abs();
    let axis = if a.x >= a.y && a.x >= a.z {
        0
    } else if a.y >= a.z {
        1
    } else {
        2
    };
    let face = 2 * axis + usize::from(dir[axis] < 0.0);
    let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
    let side = |c: f64| {
        let t = (c / a[axis] + 1.0) * 0.5 * CUBE_CELLS as f64;
        // `as` saturates, and maps NaN to 0.
        (t as usize).min(CUBE_CELLS - 1)
    };
    (face * CUBE_CELLS + side(dir[u])) * CUBE_CELLS + side(dir[v])
}

/// The direction through the centre of cube-map cell `cell` (see [`cube_cell`]).
fn cell_direction(cell: usize) -> Vec3 {
    let (face, rest) = (
        cell / (CUBE_CELLS * CUBE_CELLS),
        cell % (CUBE_CELLS * CUBE_CELLS),
    );
    let centre = |k: usize| (k as f64 + 0.5) / CUBE_CELLS as f64 * 2.0 - 1.0;
    let axis = face / 2;
    let mut dir = Vec3::zeros();
    dir[axis] = if face % 2 == 0 { 1.0 } else { -1.0 };
    dir[(axis + 1) % 3] = centre(rest / CUBE_CELLS);
    dir[(axis + 2) % 3] = centre(rest % CUBE_CELLS);
    dir
}

/// Index of the point of non-empty `points` farthest along `dir`, by scanning.
fn scan(points: &[Point3], dir: &Vec3) -> usize {
    let mut best = (0, f64::NEG_INFINITY);
    for (i, p) in points.iter().enumerate() {
        let v = p.coords.dot(dir);
        if v > best.1 {
            best = (i, v);
        }
    }
    best.0
}

impl SupportMap for HullSupport {
    #[inline]
    fn local_support_point(&self, dir: &Vec3) -> Point3 {
        let p = self.points[self.support_index(dir)];
        if self.border > 0.0 {
            let norm = dir.norm();
            if norm > 0.0 {
                return p + dir * (self.border / norm);
            }
        }
        p
    }
}

/// Whether `a` at `pa` and `b` at `pb` intersect, by GJK with the hull support maps where
/// given (`hull_a`, `hull_b`, the hills of the shapes' own hulls) and the shapes' own
/// support maps otherwise; touching counts. `None` when a shape has no support map.
///
/// `axis` (in `a`'s frame; zero for none) is the pair's separating axis from an earlier
/// test: when it still separates the shapes, that is the answer, with two support points
/// instead of a GJK run; otherwise GJK runs as without it (from the centres' offset: an
/// axis of an unrelated state is a poor start). A separating axis found is written back.
///
/// Only a proven separating axis reports the shapes apart: GJK that stalls before deciding
/// (parry's `Proximity`) or gives up (parry's `NoIntersection` after 100 iterations, with an
/// axis that does not separate) counts as intersecting.
#[inline]
pub fn exact_intersection(
    pa: &Iso3,
    a: &dyn Shape,
    hull_a: Option<&HullSupport>,
    pb: &Iso3,
    b: &dyn Shape,
    hull_b: Option<&HullSupport>,
    axis: &mut Vec3,
) -> Option<bool> {
    let (ga, gb) = support_maps(a, hull_a, b, hull_b)?;
    let pos12 = pa.inv_mul(pb);
    if still_separates(&pos12, ga, gb, axis) {
        return Some(false);
    }
    let start = nalgebra::Unit::try_new(pos12.translation.vector, 1e-12).unwrap_or(Vec3::x_axis());
    let mut simplex = VoronoiSimplex::new();
    simplex.reset(CSOPoint::from_shapes(&pos12, ga, gb, &start));
    match gjk::closest_points(&pos12, ga, gb, 0.0, false, &mut simplex) {
        GJKResult::NoIntersection(found)
            if separates(&found, &CSOPoint::from_shapes(&pos12, ga, gb, &found)) =>
        {
            *axis = found.into_inner();
            Some(false)
        }
        _ => Some(true),
    }
}

/// Whether `axis` (in `a`'s frame; zero for none), a separating axis of `a` at `pa` and `b`
/// at `pb` from an earlier test, still separates them: the first step of
/// [`exact_intersection`] alone, two support points and no GJK run. `false` when a shape has
/// no support map (or the axis no longer separates).
#[inline]
pub fn axis_separates(
    pa: &Iso3,
    a: &dyn Shape,
    hull_a: Option<&HullSupport>,
    pb: &Iso3,
    b: &dyn Shape,
    hull_b: Option<&HullSupport>,
    axis: &Vec3,
) -> bool {
    support_maps(a, hull_a, b, hull_b)
        .is_some_and(|(ga, gb)| still_separates(&pa.inv_mul(pb), ga, gb, axis))
}

/// The support maps GJK runs on: the hulls' hill climbing where given, the shapes' own
/// otherwise; `None` when a shape has no support map.
#[inline]
fn support_maps<'s>(
    a: &'s dyn Shape,
    hull_a: Option<&'s HullSupport>,
    b: &'s dyn Shape,
    hull_b: Option<&'s HullSupport>,
) -> Option<(&'s dyn SupportMap, &'s dyn SupportMap)> {
    let ga: &dyn SupportMap = match hull_a {
        Some(h) => h,
        None => a.as_support_map()?,
    };
    let gb: &dyn SupportMap = match hull_b {
        Some(h) => h,
        None => b.as_support_map()?,
    };
    Some((ga, gb))
}

/// Whether the remembered `axis` (in `g1`'s frame; zero for none) separates `g1` and `g2` at
/// `pos12` (`g2`'s pose in `g1`'s frame).
#[inline]
fn still_separates(pos12: &Iso3, g1: &dyn SupportMap, g2: &dyn SupportMap, axis: &Vec3) -> bool {
    nalgebra::Unit::try_new(*axis, 0.0).is_some_and(|remembered| {
        separates(
            &remembered,
            &CSOPoint::from_shapes(pos12, g1, g2, &remembered),
        )
    })
}

/// The distance between `g1` and `g2` at `pos12` (`g2`'s pose in `g1`'s frame), by GJK
/// from the support point along `axis` (in `g1`'s frame, towards `g2`; zero for none: from
/// the centres' offset), which the direction found replaces. 0 when they intersect or GJK
/// gives up: never a distance it did not prove.
#[inline]
pub fn distance_from(
    pos12: &Iso3,
    g1: &dyn SupportMap,
    g2: &dyn SupportMap,
    axis: &mut Vec3,
) -> f64 {
    let start = nalgebra::Unit::try_new(*axis, 0.0)
        .or_else(|| nalgebra::Unit::try_new(pos12.translation.vector, 1e-12))
        .unwrap_or(Vec3::x_axis());
    let mut simplex = VoronoiSimplex::new();
    simplex.reset(CSOPoint::from_shapes(pos12, g1, g2, &start));
    match gjk::closest_points(pos12, g1, g2, f64::MAX, true, &mut simplex) {
        GJKResult::ClosestPoints(p1, p2, found) => {
            *axis = found.into_inner();
            (p1 - p2).norm()
        }
        _ => 0.0,
    }
}

/// Whether the support point `support` of the shapes' difference along `dir` proves them
/// apart: the whole difference lies strictly on the far side of the origin's plane.
#[inline]
fn separates(dir: &nalgebra::Unit<Vec3>, support: &CSOPoint) -> bool {
    dir.dot(&support.point.coords) < 0.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn hill_climbing_finds_the_farthest_vertex() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let cloud: Vec<Point3> = (0..400)
            .map(|_| {
                Point3::new(
                    rng.random_range(-0.1..0.1),
                    rng.random_range(-0.02..0.02),
                    rng.random_range(-0.3..0.3),
                )
            })
            .collect();
        let hull = ConvexPolyhedron::from_convex_hull(&cloud).expect("hull");
        let support = HullSupport::new(&hull, 0.0);
        assert!(hull.points().len() > 30, "{} vertices", hull.points().len());
        for _ in 0..5000 {
            let dir = Vec3::new(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
            );
            let climbed = support.points()[support.support_index(&dir)]
                .coords
                .dot(&dir);
            let scanned = hull.points()[scan(hull.points(), &dir)].coords.dot(&dir);
            assert_eq!(climbed, scanned, "{dir:?}");
        }
    }

    /// The remembered axis changes only the work, not the answer: on random placements of
    /// two hulls (many touching), the test and the distance from any axis (none, the last
    /// one found, a random one) agree with parry's on the same shapes.
    #[test]
    fn a_remembered_axis_gives_parrys_answers() {
        let mut rng = ChaCha8Rng::seed_from_u64(8);
        let mut cloud = |n: usize, size: f64| -> Vec<Point3> {
            (0..n)
                .map(|_| {
                    Point3::new(
                        rng.random_range(-size..size),
                        rng.random_range(-size..size) * 0.5,
                        rng.random_range(-size..size) * 2.0,
                    )
                })
                .collect()
        };
        let a = ConvexPolyhedron::from_convex_hull(&cloud(200, 0.05)).expect("hull");
        let b = ConvexPolyhedron::from_convex_hull(&cloud(80, 0.04)).expect("hull");
        let (ha, hb) = (HullSupport::new(&a, 0.0), HullSupport::new(&b, 0.0));
        let mut remembered = Vec3::zeros();
        let (mut touching, mut apart) = (0, 0);
        for _ in 0..3000 {
            let pb = Iso3::from_parts(
                Vec3::new(
                    rng.random_range(-0.12..0.12),
                    rng.random_range(-0.12..0.12),
                    rng.random_range(-0.2..0.2),
                )
                .into(),
                crate::math::UnitQuat::from_scaled_axis(Vec3::new(
                    rng.random_range(-3.0..3.0),
                    rng.random_range(-3.0..3.0),
                    rng.random_range(-3.0..3.0),
                )),
            );
            let pa = Iso3::identity();
            let expected = parry3d_f64::query::intersection_test(&pa, &a, &pb, &b).expect("convex");
            let random = Vec3::new(rng.random(), rng.random(), rng.random()) - Vec3::repeat(0.5);
            for mut axis in [Vec3::zeros(), remembered, random] {
                let got = exact_intersection(&pa, &a, Some(&ha), &pb, &b, Some(&hb), &mut axis);
                assert_eq!(got, Some(expected), "{pb:?}");
            }
            let expected = parry3d_f64::query::distance(&pa, &a, &pb, &b).expect("convex");
            for mut axis in [Vec3::zeros(), remembered, random] {
                let got = distance_from(&pb, &ha, &hb, &mut axis);
                assert!(
                    (got - expected).abs() < 1e-9,
                    "{got} vs {expected} at {pb:?}"
                );
                if got > 0.0 {
                    remembered = axis;
                }
            }
            if expected > 0.0 {
                apart += 1;
            } else {
                touching += 1;
            }
        }
        assert!(
            apart > 500 && touching > 500,
            "{apart} apart, {touching} touching"
        );
    }
}
