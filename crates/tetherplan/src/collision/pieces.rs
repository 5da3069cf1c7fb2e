//! Concave collision meshes as convex pieces that cover them, cached on disk beside the
//! sphere models.
//!
//! A mesh's convex hull can swallow links that are really free (a shoulder inside the hull
//! of a torso). [`convex_pieces`] replaces each concave mesh of a robot's links by convex
//! pieces: a mesh counts as concave when its own volume is below [`CONVEX_ENOUGH`] of its
//! hull's; primitives, convex meshes and meshes that are not closed (no volume to compare)
//! keep their hull, so robots without concave meshes are unchanged.
//!
//! The decomposition splits the mesh's box into boxes (a binary space partition with
//! axis-aligned planes) and takes as the piece of each box C the convex hull of the solid
//! mesh within it: of the mesh's triangles clipped to C and of the corners of C that lie
//! inside the mesh (winding number ≥ ½). That hull holds every vertex of the polyhedron
//! `solid ∩ C`, so the pieces cover the solid mesh exactly: its surface and its inside. A
//! box is split while its piece reaches out of the mesh by more than [`OVERSHOOT`] (measured
//! on a grid of points on each of the piece's faces), at the plane that leaves the least
//! piece volume among six (along each axis, halfway and through the point that reaches farthest
//! out), down to [`MAX_DEPTH`] splits. The grid is coarse and the depth bounded, so a piece
//! may reach out farther than [`OVERSHOOT`] between the measured points: `tests/pieces.rs`
//! measures how far on Baxter's torso. parry's VHACD approximates a mesh by voxels: its
//! pieces need not cover the mesh.
//!
//! The pieces of a mesh are cached as `pieces-KEY.txt` in the cache folder (see
//! [`super::Acm::sampled_cached`]), KEY a hash of the mesh file's bytes, its scale and the
//! decomposition's settings; an entry holds one line of vertex coordinates per piece (none
//! for a mesh used as its hull), so a cached load hashes the file but does not parse or
//! decompose it. An entry that does not parse, or whose pieces are not hulls, is ignored
//! and rewritten. The planner's checker, the certifier and the soak's oracle all read the
//! world's robot, so they all test the same pieces.

use super::disk_cache::{cache_dir, fnv1a, write_atomically};
use crate::config::Shape;
use crate::error::{Error, Result};
use crate::math::Point3;
use crate::robot::mesh::load_mesh;
use crate::robot::{LinkShape, Robot};
use parry3d_f64::bounding_volume::{Aabb, BoundingVolume};
use parry3d_f64::query::PointQuery;
use parry3d_f64::shape::{SharedShape, TriMesh, TypedShape};
use std::cell::RefCell;
use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::Path;

/// A mesh whose volume is at least this fraction of its convex hull's is used as its hull.
pub const CONVEX_ENOUGH: f64 = 0.9;

/// How far (m) a piece may reach out of the mesh at its sampled points before its box is
/// split: well within the planner's margin ([`crate::world::PLANNING_MARGIN`], 5 mm).
pub const OVERSHOOT: f64 = 0.002;

/// Most splits from the mesh's box to a piece's box.
pub const MAX_DEPTH: usize = 12;

/// Steps along two sides of each face of a piece at which [`Solid::overshoot`] measures.
const FACE_GRID: usize = 4;

/// Bump when the decomposition changes, so that older entries are not read.
const FORMAT: &str = "tetherplan-pieces-v5";

/// The same robot with every concave collision mesh replaced by its convex pieces (each a
/// [`LinkShape`] with the mesh's origin and source); see the [module documentation](self).
///
/// # Errors
/// [`Error::Mesh`] for a mesh file that cannot be read again.
pub fn convex_pieces(robot: &Robot) -> Result<Robot> {
    let links: Vec<usize> = (0..robot.links().len())
        .filter(|&l| {
            robot.links()[l]
                .collision
                .iter()
                .any(|s| matches!(s.source, Shape::Mesh { .. }))
        })
        .collect();
    if links.is_empty() {
        return Ok(robot.clone());
    }
    let mut out = robot.clone();
    for l in links {
        let mut shapes = Vec::new();
        for shape in &robot.links()[l].collision {
            match &shape.source {
                Shape::Mesh { path, scale } => {
                    for piece in mesh_pieces(path, *scale, &shape.shape)? {
                        shapes.push(LinkShape {
                            shape: piece,
                            ..shape.clone()
                        });
                    }
                }
                _ => shapes.push(shape.clone()),
            }
        }
        out.set_link_shapes(l, shapes);
    }
    Ok(out)
}

/// The convex pieces of the mesh file at `path` scaled by `scale`, whose hull is `hull`:
/// the hull alone when the mesh is convex enough or not closed. Read from the cache when
/// an entry for this file, scale and decomposition exists; computed and written otherwise.
///
/// # Errors
/// [`Error::Io`] or [`Error::Mesh`] for a mesh file that cannot be read or parsed.
pub fn mesh_pieces(path: &Path, scale: [f64; 3], hull: &SharedShape) -> Result<Vec<SharedShape>> {
    let Some(hull_volume) = hull_volume(hull) else {
        return Ok(vec![hull.clone()]);
    };
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    let key = key(&bytes, scale);
    let file = cache_dir().map(|dir| dir.join(format!("pieces-{key:016x}.txt")));
    if let Some(file) = &file {
        if let Ok(text) = std::fs::read_to_string(file) {
            match parse(&text) {
                Ok(pieces) if pieces.is_empty() => return Ok(vec![hull.clone()]),
                Ok(pieces) => return Ok(pieces),
                Err(e) => tracing::warn!("ignoring cache entry {}: {e}", file.display()),
            }
        }
    }
    let pieces = decompose(path, scale, hull_volume)?;
    if let Some(file) = &file {
        if let Err(e) = write_atomically(file, &to_text(&pieces)) {
            tracing::warn!("cannot write cache entry {}: {e}", file.display());
        }
    }
    Ok(if pieces.is_empty() {
        vec![hull.clone()]
    } else {
        pieces
    })
}

/// The pieces of the mesh at `path` (scaled by `scale`), or none when the mesh is convex
/// enough for its hull (of volume `hull_volume`) or not closed.
fn decompose(path: &Path, scale: [f64; 3], hull_volume: f64) -> Result<Vec<SharedShape>> {
    let (points, triangles) = load_mesh(path, scale)?;
    let volume = closed_volume(&points, &triangles);
    if !(volume > 0.0) || volume >= CONVEX_ENOUGH * hull_volume {
        return Ok(Vec::new());
    }
    let solid = Solid::new(points, triangles).ok_or_else(|| Error::Mesh {
        path: path.to_path_buf(),
        message: "not a triangle mesh parry can query".to_string(),
    })?;
    let all: Vec<usize> = (0..solid.triangles.len()).collect();
    let mut pieces = Vec::new();
    solid.split(solid.bounds, &all, 0, &mut pieces);
    let pieces: Vec<SharedShape> = pieces
        .into_iter()
        .filter_map(|p| SharedShape::convex_hull(&p.points))
        .collect();
    if pieces.is_empty() {
        return Err(Error::Mesh {
            path: path.to_path_buf(),
            message: "the convex decomposition of this concave mesh gave no piece".to_string(),
        });
    }
    Ok(pieces)
}

/// A closed triangle mesh, with what the decomposition asks of it.
struct Solid {
    points: Vec<Point3>,
    triangles: Vec<[u32; 3]>,
    /// The same triangles, for distances to the surface.
    surface: TriMesh,
    /// The mesh's box, slightly grown so that no vertex lies on its sides.
    bounds: Aabb,
    /// Whether the centre of each cube of side [`INSIDE_GRID`] asked about is inside.
    centres: RefCell<HashMap<[i64; 3], bool>>,
}

/// Side (m) of the cubes whose centres' insideness [`Solid::inside`] reuses: a point
/// farther from the surface than from its cube's centre is inside exactly when the centre is
/// (the segment between them does not cross the surface).
const INSIDE_GRID: f64 = 0.01;

/// The piece of one box: the points whose hull it is, and that hull's volume.
struct Piece {
    points: Vec<Point3>,
    volume: f64,
}

impl Solid {
    fn new(points: Vec<Point3>, triangles: Vec<[u32; 3]>) -> Option<Solid> {
        let surface = TriMesh::new(points.clone(), triangles.clone()).ok()?;
        let bounds = surface.local_aabb().loosened(1e-6);
        Some(Solid {
            points,
            triangles,
            surface,
            bounds,
            centres: RefCell::new(HashMap::new()),
        })
    }

    /// Winding number of the mesh around `p` (1 inside a closed mesh, 0 outside; the sum
    /// over shells where shells overlap).
    fn winding(&self, p: &Point3) -> f64 {
        let total: f64 = self
            .triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| self.points[i as usize] - p);
                let (la, lb, lc) = (a.norm(), b.norm(), c.norm());
                let num = a.dot(&b.cross(&c));
                let den = la * lb * lc + a.dot(&b) * lc + b.dot(&c) * la + c.dot(&a) * lb;
                2.0 * num.atan2(den)
            })
            .sum();
        (total / (4.0 * std::f64::consts::PI)).abs()
    }

    /// Whether `p` is inside the solid (winding number ≥ ½), `distance` from its surface.
    fn inside(&self, p: &Point3, distance: f64) -> bool {
        let cube = p.coords.map(|c| (c / INSIDE_GRID).floor() as i64);
        let centre = Point3::from(cube.map(|c| (c as f64 + 0.5) * INSIDE_GRID));
        if distance <= (p - centre).norm() {
            return self.winding(p) >= 0.5;
        }
        let key = [cube.x, cube.y, cube.z];
        if let Some(&inside) = self.centres.borrow().get(&key) {
            return inside;
        }
        let inside = self.winding(&centre) >= 0.5;
        self.centres.borrow_mut().insert(key, inside);
        inside
    }

    /// Adds to `out` the pieces of box `cell`, whose triangles (indices) are among `tris`,
    /// splitting it while its piece overshoots.
    fn split(&self, cell: Aabb, tris: &[usize], depth: usize, out: &mut Vec<Piece>) {
        let (mine, piece) = self.piece(&cell, tris);
        let Some(piece) = piece else { return };
        let size = cell.extents();
        let worst = self.overshoot(&piece);
        let Some((_, out_at)) =
            worst.filter(|(d, _)| *d > OVERSHOOT && depth < MAX_DEPTH && size.max() > OVERSHOOT)
        else {
            out.push(piece);
            return;
        };
        let mut best: Option<(f64, Aabb, Aabb)> = None;
        for axis in 0..3 {
            // Through the point that reaches farthest out (it lies over a concavity), and
            // halfway.
            let through = (out_at[axis] - cell.mins[axis]) / size[axis];
            for fraction in [through.clamp(0.05, 0.95), 0.5] {
                let at = cell.mins[axis] + fraction * size[axis];
                let (mut low, mut high) = (cell, cell);
                low.maxs[axis] = at;
                high.mins[axis] = at;
                let volume = |c: &Aabb| self.piece(c, &mine).1.map_or(0.0, |p| p.volume);
                let total = volume(&low) + volume(&high);
                if best.as_ref().is_none_or(|(v, _, _)| total < *v) {
                    best = Some((total, low, high));
                }
            }
        }
        if let Some((_, low, high)) = best {
            self.split(low, &mine, depth + 1, out);
            self.split(high, &mine, depth + 1, out);
        }
    }

    /// The triangles of `tris` that reach into `cell`, and the piece of `cell` (`None` when
    /// the solid does not reach into it).
    fn piece(&self, cell: &Aabb, tris: &[usize]) -> (Vec<usize>, Option<Piece>) {
        let mut points = Vec::new();
        let mut mine = Vec::new();
        for &t in tris {
            let corners = self.triangles[t].map(|i| self.points[i as usize]);
            let clipped = clip_to_box(&corners, cell);
            if !clipped.is_empty() {
                mine.push(t);
                points.extend(clipped);
            }
        }
        // The corners' insideness is computed exactly (not from the cache of cube centres,
        // which assumes a closed surface between a point and its centre): the cover rests
        // on it.
        points.extend(
            cell.vertices()
                .into_iter()
                .filter(|c| self.winding(c) >= 0.5),
        );
        let Some((vertices, faces)) = hull(&points).or_else(|| hull(&thickened(&points))) else {
            return (mine, None);
        };
        let volume = closed_volume(&vertices, &faces);
        (
            mine,
            Some(Piece {
                points: vertices,
                volume,
            }),
        )
    }

    /// How far the piece reaches out of the solid beyond [`OVERSHOOT`], at the points of a
    /// grid on each of its faces ([`FACE_GRID`] steps along two sides), and the point where it reaches farthest; `None` when it does not.
    fn overshoot(&self, piece: &Piece) -> Option<(f64, Point3)> {
        let (vertices, faces) = hull(&piece.points)?;
        let mut worst: Option<(f64, Point3)> = None;
        for f in &faces {
            let [a, b, c] = f.map(|i| vertices[i as usize]);
            for i in 0..=FACE_GRID {
                for j in 0..=FACE_GRID - i {
                    let (u, v) = (i as f64 / FACE_GRID as f64, j as f64 / FACE_GRID as f64);
                    let p = a + (b - a) * u + (c - a) * v;
                    let d = self.surface.distance_to_local_point(&p, false);
                    if d > worst.map_or(OVERSHOOT, |w| w.0) && !self.inside(&p, d) {
                        worst = Some((d, p));
                    }
                }
            }
        }
        worst
    }
}

/// The convex hull of `points` as vertices and triangles, `None` when they span no volume.
fn hull(points: &[Point3]) -> Option<(Vec<Point3>, Vec<[u32; 3]>)> {
    if points.len() < 4 {
        return None;
    }
    let (vertices, faces) = parry3d_f64::transformation::try_convex_hull(points).ok()?;
    (faces.len() >= 4 && closed_volume(&vertices, &faces) > 0.0).then_some((vertices, faces))
}

/// `points` (on a plane: a flat patch of the surface alone in its box) and their copies
/// [`FLAT`] above and below that plane, so that their hull has a volume; `points` unchanged
/// when they do not span a plane.
fn thickened(points: &[Point3]) -> Vec<Point3> {
    let Some(&a) = points.first() else {
        return Vec::new();
    };
    let normal = points
        .iter()
        .flat_map(|b| points.iter().map(move |c| (b - a).cross(&(c - a))))
        .max_by(|x, y| x.norm_squared().total_cmp(&y.norm_squared()));
    let Some(normal) = normal.and_then(|n| n.try_normalize(1e-18)) else {
        return points.to_vec();
    };
    let offset = normal * FLAT;
    points
        .iter()
        .flat_map(|p| [p + offset, p - offset])
        .collect()
}

/// Half the thickness (m) given to a flat piece.
const FLAT: f64 = 1e-7;

/// The part of triangle `corners` inside `cell` (Sutherland–Hodgman against its six sides):
/// the vertices of a convex polygon, empty when they do not meet.
fn clip_to_box(corners: &[Point3; 3], cell: &Aabb) -> Vec<Point3> {
    let mut polygon: Vec<Point3> = corners.to_vec();
    for axis in 0..3 {
        for (bound, keep_below) in [(cell.maxs[axis], true), (cell.mins[axis], false)] {
            let inside = |p: &Point3| {
                if keep_below {
                    p[axis] <= bound
                } else {
                    p[axis] >= bound
                }
            };
            let mut next = Vec::with_capacity(polygon.len() + 2);
            for (i, a) in polygon.iter().enumerate() {
                let b = &polygon[(i + 1) % polygon.len()];
                if inside(a) {
                    next.push(*a);
                }
                if inside(a) != inside(b) {
                    let t = (bound - a[axis]) / (b[axis] - a[axis]);
                    let mut p = a + (b - a) * t;
                    p[axis] = bound;
                    next.push(p);
                }
            }
            polygon = next;
            if polygon.is_empty() {
                return polygon;
            }
        }
    }
    polygon
}

/// Volume of a convex hull shape, `None` for any other shape.
fn hull_volume(shape: &SharedShape) -> Option<f64> {
    match shape.as_typed_shape() {
        TypedShape::ConvexPolyhedron(_) => Some(shape.mass_properties(1.0).mass()),
        _ => None,
    }
}

/// Volume enclosed by `triangles` (by the divergence theorem): exact for a closed mesh,
/// whatever its winding; small or meaningless for an open one.
fn closed_volume(points: &[Point3], triangles: &[[u32; 3]]) -> f64 {
    let six_v: f64 = triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| points[i as usize].coords);
            a.dot(&b.cross(&c))
        })
        .sum();
    (six_v / 6.0).abs()
}

/// Stable hash of the mesh file's bytes, its scale and the decomposition's settings.
fn key(bytes: &[u8], scale: [f64; 3]) -> u64 {
    let head = format!(
        "{FORMAT}\nscale {scale:?}\nconvex enough {CONVEX_ENOUGH:?} overshoot {OVERSHOOT:?} depth {MAX_DEPTH}\n"
    );
    fnv1a(head.as_bytes()) ^ fnv1a(bytes).rotate_left(1)
}

/// The cache entry of `pieces` (convex hulls): a line of vertex coordinates per piece.
fn to_text(pieces: &[SharedShape]) -> String {
    let mut s = format!("{FORMAT}\n");
    for piece in pieces {
        if let Some(hull) = piece.as_convex_polyhedron() {
            for p in hull.points() {
                let _ = write!(s, "{:?} {:?} {:?} ", p.x, p.y, p.z);
            }
            s.push('\n');
        }
    }
    s
}

/// The pieces of a cache entry (none: the mesh is used as its hull), or what is wrong
/// with it.
fn parse(text: &str) -> std::result::Result<Vec<SharedShape>, String> {
    let mut lines = text.lines().enumerate();
    if lines.next().map(|(_, l)| l) != Some(FORMAT) {
        return Err(format!("first line is not `{FORMAT}`"));
    }
    let mut pieces = Vec::new();
    for (n, line) in lines {
        let values: Vec<f64> = line
            .split_whitespace()
            .map(|v| v.parse::<f64>().ok().filter(|v| v.is_finite()))
            .collect::<Option<_>>()
            .ok_or_else(|| format!("line {}: not a list of numbers", n + 1))?;
        if values.len() % 3 != 0 || values.len() < 12 {
            return Err(format!("line {}: not the vertices of a hull", n + 1));
        }
        let points: Vec<Point3> = values
            .chunks(3)
            .map(|c| Point3::new(c[0], c[1], c[2]))
            .collect();
        pieces.push(
            SharedShape::convex_hull(&points).ok_or_else(|| format!("line {}: no hull", n + 1))?,
        );
    }
    Ok(pieces)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_entry_reads_back_and_a_bad_one_is_refused() {
        let cube: Vec<Point3> = (0..8)
            .map(|i| Point3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64))
            .collect();
        let pieces = vec![SharedShape::convex_hull(&cube).unwrap()];
        let back = parse(&to_text(&pieces)).unwrap();
        assert_eq!(back.len(), 1);
        assert_eq!(
            back[0].as_convex_polyhedron().unwrap().points().len(),
            pieces[0].as_convex_polyhedron().unwrap().points().len()
        );
        assert!(parse("other\n").unwrap_err().contains("first line"));
        assert!(parse(&format!("{FORMAT}\n1 2 3\n"))
            .unwrap_err()
            .contains("hull"));
        assert!(parse(&format!("{FORMAT}\n1 2 x\n"))
            .unwrap_err()
            .contains("numbers"));
        assert!(parse(&format!("{FORMAT}\n")).unwrap().is_empty());
    }
}
