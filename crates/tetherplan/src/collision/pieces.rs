//! Concave collision meshes as convex pieces that cover them, cached on disk beside the
//! sphere models.
//!
//! A mesh's convex hull can swallow links that are really free (a shoulder inside the hull
//! of a torso). [`convex_pieces`] replaces each concave mesh of a robot's links by convex
//! pieces from parry's VHACD ([`VHACDParameters`] defaults: 64 voxels along the longest
//! side, concavity 0.01), each the exact hull of the mesh's triangles within one part, so
//! the pieces hold the mesh's whole surface. A mesh counts as concave when its own volume is
//! below [`CONVEX_ENOUGH`] of its hull's; primitives, convex meshes and meshes that are not
//! closed (no volume to compare) keep their hull, so robots without concave meshes are
//! unchanged.
//!
//! The pieces of a mesh are cached as `pieces-KEY.txt` in the cache folder (see
//! [`super::Acm::sampled_cached`]), KEY a hash of the mesh file's bytes, its scale and the
//! decomposition's settings; an entry holds one line of vertex coordinates per piece (none
//! for a mesh used as its hull), so a cached load does not read the mesh again. An entry that does not parse, or whose pieces are not hulls, is
//! ignored and rewritten. The planner's checker, the certifier and the soak's oracle all
//! read the world's robot, so they all test the same pieces.

use super::disk_cache::{cache_dir, fnv1a, write_atomically};
use crate::error::{Error, Result};
use crate::math::Point3;
use crate::robot::mesh::load_mesh;
use crate::robot::{LinkShape, Robot, ShapeSource};
use parry3d_f64::shape::{SharedShape, TypedShape};
use parry3d_f64::transformation::vhacd::{VHACDParameters, VHACD};
use std::fmt::Write as _;
use std::path::Path;

/// A mesh whose volume is at least this fraction of its convex hull's is used as its hull.
pub const CONVEX_ENOUGH: f64 = 0.9;

/// Bump when the decomposition changes, so that older entries are not read.
const FORMAT: &str = "tetherplan-pieces-v1";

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
                .any(|s| matches!(s.source, ShapeSource::Mesh { .. }))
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
                ShapeSource::Mesh { path, scale } => {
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
/// the hull alone when the mesh is convex enough or not closed.
pub fn mesh_pieces(path: &Path, scale: [f64; 3], hull: &SharedShape) -> Result<Vec<SharedShape>> {
    let Some(hull_volume) = hull_volume(hull) else {
        return Ok(vec![hull.clone()]);
    };
    let params = VHACDParameters::default();
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    let key = key(&bytes, scale, &params);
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
    let pieces = decompose(path, scale, hull_volume, &params)?;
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

/// The VHACD pieces of the mesh at `path` (scaled by `scale`), or none when the mesh is
/// convex enough for its hull (of volume `hull_volume`) or not closed.
fn decompose(
    path: &Path,
    scale: [f64; 3],
    hull_volume: f64,
    params: &VHACDParameters,
) -> Result<Vec<SharedShape>> {
    let (points, triangles) = load_mesh(path, scale)?;
    let volume = closed_volume(&points, &triangles);
    if !(volume > 0.0) || volume >= CONVEX_ENOUGH * hull_volume {
        return Ok(Vec::new());
    }
    let decomposition = VHACD::decompose(params, &points, &triangles, true);
    let hulls: Vec<Vec<Point3>> = decomposition
        .compute_exact_convex_hulls(&points, &triangles)
        .into_iter()
        .map(|(vertices, _)| vertices)
        .filter(|v| v.len() >= 4)
        .collect();
    let pieces: Vec<SharedShape> = hulls
        .iter()
        .filter_map(|v| SharedShape::convex_hull(v))
        .collect();
    if pieces.is_empty() {
        return Err(Error::Mesh {
            path: path.to_path_buf(),
            message: "the convex decomposition of this concave mesh gave no piece".to_string(),
        });
    }
    Ok(pieces)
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
fn key(bytes: &[u8], scale: [f64; 3], params: &VHACDParameters) -> u64 {
    let head = format!("{FORMAT}\nscale {scale:?}\n{params:?}\n");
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
            SharedShape::convex_hull(&points)
                .ok_or_else(|| format!("line {}: no hull", n + 1))?,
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
        assert!(parse(&format!("{FORMAT}\n1 2 3\n")).unwrap_err().contains("hull"));
        assert!(parse(&format!("{FORMAT}\n1 2 x\n")).unwrap_err().contains("numbers"));
        assert!(parse(&format!("{FORMAT}\n")).unwrap().is_empty());
    }
}
