//! Mesh files as collision shapes: every mesh of a file becomes one convex hull.
//!
//! [`load_convex_mesh`] reads STL, OBJ and COLLADA (`.dae`) files with `mesh-loader`, merges
//! all meshes of the file (COLLADA node transforms are applied by the loader), scales the
//! vertices, removes duplicate vertices and builds the convex hull with parry.
//! [`resolve_mesh_path`] turns a URDF `filename` (`package://`, `file://`, absolute or
//! relative) into a path on disk.

use crate::error::{Error, Result};
use crate::math::{Point3, Vec3};
use parry3d_f64::shape::SharedShape;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// Loads the mesh file at `path`, scales it by `scale` (per axis, in the mesh frame) and
/// returns the convex hull of all its vertices.
///
/// # Errors
///
/// [`Error::Mesh`] naming `path` when the file is missing or unreadable, its format is not
/// STL/OBJ/COLLADA, a vertex or scale factor is not finite, a scale factor is zero, or the
/// points do not span a volume (fewer than 4 non-coplanar points) so that no hull exists.
pub fn load_convex_mesh(path: &Path, scale: [f64; 3]) -> Result<SharedShape> {
    let (points, _) = load_mesh(path, scale)?;
    convex_hull_of(path, points)
}

/// The convex hull of `points`, the distinct vertices of the mesh file at `path` (named in
/// errors).
///
/// # Errors
/// As [`load_convex_mesh`], for points that do not span a volume.
pub fn convex_hull_of(path: &Path, points: Vec<Point3>) -> Result<SharedShape> {
    let fail = |message: String| Error::Mesh {
        path: path.to_path_buf(),
        message,
    };
    if !spans_volume(&points) {
        return Err(fail(format!(
            "degenerate mesh: its {} distinct vertices do not span a volume (need 4 non-coplanar points)",
            points.len()
        )));
    }
    SharedShape::convex_hull(&extreme_points(points))
        .ok_or_else(|| fail("convex hull computation failed".to_string()))
}

/// Loads the mesh file at `path` (all its meshes merged), scaled by `scale`: its distinct
/// vertices and its triangles (indices into them).
///
/// # Errors
/// [`Error::Mesh`] naming `path` as [`load_convex_mesh`] does (but a flat mesh is fine).
pub fn load_mesh(path: &Path, scale: [f64; 3]) -> Result<(Vec<Point3>, Vec<[u32; 3]>)> {
    let fail = |message: String| Error::Mesh {
        path: path.to_path_buf(),
        message,
    };
    if scale.iter().any(|s| !s.is_finite() || *s == 0.0) {
        return Err(fail(format!("scale {scale:?} must be finite and non-zero")));
    }
    let scene = mesh_loader::Loader::default().load(path).map_err(|e| {
        if e.kind() == std::io::ErrorKind::NotFound {
            fail("file not found".to_string())
        } else {
            fail(format!("cannot load: {e}"))
        }
    })?;
    // Deduplicate on the exact f32 bits: STL repeats every vertex once per triangle.
    let mut seen: HashMap<[u32; 3], u32> = HashMap::new();
    let mut points = Vec::new();
    let mut triangles = Vec::new();
    for mesh in &scene.meshes {
        let mut index = Vec::with_capacity(mesh.vertices.len());
        for vertex in &mesh.vertices {
            if !vertex.iter().all(|c| c.is_finite()) {
                return Err(fail(format!("vertex {vertex:?} is not finite")));
            }
            let i = *seen.entry(vertex.map(f32::to_bits)).or_insert_with(|| {
                points.push(Point3::new(
                    f64::from(vertex[0]) * scale[0],
                    f64::from(vertex[1]) * scale[1],
                    f64::from(vertex[2]) * scale[2],
                ));
                (points.len() - 1) as u32
            });
            index.push(i);
        }
        for face in &mesh.faces {
            let corner = |k: usize| index.get(face[k] as usize).copied();
            if let (Some(a), Some(b), Some(c)) = (corner(0), corner(1), corner(2)) {
                if a != b && b != c && a != c {
                    triangles.push([a, b, c]);
                }
            }
        }
    }
    Ok((points, triangles))
}

/// Above this many distinct vertices, the hull is built from [`extreme_points`] only.
const MAX_HULL_INPUT: usize = 4096;
/// Number of directions sampled by [`extreme_points`].
const DIRECTIONS: usize = 2000;
/// Points per block of the spatial index of [`extreme_points`].
const BLOCK: usize = 64;

/// `points` unchanged when there are at most [`MAX_HULL_INPUT`]; otherwise the points that
/// are farthest along one of [`DIRECTIONS`] directions spread evenly over the sphere (a
/// Fibonacci lattice). Their hull is the mesh's hull with its smooth parts slightly
/// flattened (for a sphere of radius r, by about 0.001·r); corners are kept exactly.
///
/// The points are sorted along a Morton curve and cut into blocks of [`BLOCK`] with their
/// bounding boxes, so that each direction only scans the few blocks that can beat the best
/// point found: a million-triangle STL loads in about a second.
fn extreme_points(points: Vec<Point3>) -> Vec<Point3> {
    if points.len() <= MAX_HULL_INPUT {
        return points;
    }
    let points = morton_sorted(points);
    let blocks: Vec<(Vec3, Vec3)> = points
        .chunks(BLOCK)
        .map(|chunk| {
            let (lo, hi) = bounds(chunk);
            ((lo + hi) / 2.0, (hi - lo) / 2.0)
        })
        .collect();
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    let mut keep = vec![false; points.len()];
    let mut bound = vec![0.0; blocks.len()];
    for k in 0..DIRECTIONS {
        let z = 1.0 - 2.0 * (k as f64 + 0.5) / DIRECTIONS as f64;
        let r = (1.0 - z * z).sqrt();
        let (s, c) = (golden * k as f64).sin_cos();
        let dir = Vec3::new(r * c, r * s, z);
        let abs_dir = dir.abs();
        for (b, (centre, half)) in bound.iter_mut().zip(&blocks) {
            *b = dir.dot(centre) + abs_dir.dot(half);
        }
        let scan = |block: usize, best: &mut (usize, f64)| {
            let start = block * BLOCK;
            for (i, p) in points[start..points.len().min(start + BLOCK)]
                .iter()
                .enumerate()
            {
                let v = dir.dot(&p.coords);
                if v > best.1 {
                    *best = (start + i, v);
                }
            }
        };
        let first = bound
            .iter()
            .enumerate()
            .fold(0, |m, (b, &v)| if v > bound[m] { b } else { m });
        let mut best = (first * BLOCK, f64::NEG_INFINITY);
        scan(first, &mut best);
        for (b, &v) in bound.iter().enumerate() {
            if v > best.1 && b != first {
                scan(b, &mut best);
            }
        }
        keep[best.0] = true;
    }
    points
        .into_iter()
        .zip(keep)
        .filter_map(|(p, k)| k.then_some(p))
        .collect()
}

/// Componentwise minimum and maximum of non-empty `points`.
fn bounds(points: &[Point3]) -> (Vec3, Vec3) {
    let first = points.first().map_or(Vec3::zeros(), |p| p.coords);
    points.iter().fold((first, first), |(lo, hi), p| {
        (lo.inf(&p.coords), hi.sup(&p.coords))
    })
}

/// `points` in the order of a 3-D Morton (Z-order) curve over their bounding box, with
/// 10 bits per axis, so that runs of consecutive points are spatially compact.
fn morton_sorted(points: Vec<Point3>) -> Vec<Point3> {
    fn spread(v: u32) -> u32 {
        let v = (v | (v << 16)) & 0x0300_00FF;
        let v = (v | (v << 8)) & 0x0300_F00F;
        let v = (v | (v << 4)) & 0x030C_30C3;
        (v | (v << 2)) & 0x0924_9249
    }
    let (lo, hi) = bounds(&points);
    let scale = (hi - lo).map(|e| if e > 0.0 { 1023.0 / e } else { 0.0 });
    let cell = |p: &Point3, axis: usize| ((p[axis] - lo[axis]) * scale[axis]) as u32;
    let mut keyed: Vec<(u32, Point3)> = points
        .into_iter()
        .map(|p| {
            (
                spread(cell(&p, 0)) | (spread(cell(&p, 1)) << 1) | (spread(cell(&p, 2)) << 2),
                p,
            )
        })
        .collect();
    keyed.sort_unstable_by_key(|&(key, _)| key);
    keyed.into_iter().map(|(_, p)| p).collect()
}

/// `true` when `points` contain 4 points that are not coplanar, relative to the size of the
/// point cloud (so that a flat mesh with rounding noise still counts as flat).
fn spans_volume(points: &[Point3]) -> bool {
    let Some(&p0) = points.first() else {
        return false;
    };
    let farthest = |score: &dyn Fn(&Point3) -> f64| {
        points
            .iter()
            .map(|p| (score(p), *p))
            .fold((0.0, p0), |best, c| if c.0 > best.0 { c } else { best })
    };
    let (d1, p1) = farthest(&|p| (p - p0).norm());
    if d1 == 0.0 {
        return false;
    }
    let tol = d1 * 1e-9;
    let line: Vec3 = (p1 - p0) / d1;
    let (d2, p2) = farthest(&|p| line.cross(&(p - p0)).norm());
    if d2 <= tol {
        return false;
    }
    let normal = line.cross(&(p2 - p0)).normalize();
    let (d3, _) = farthest(&|p| normal.dot(&(p - p0)).abs());
    d3 > tol
}

/// Resolves a URDF mesh `filename` to a path on disk, with relative names taken relative to
/// `base_dir` (the folder of the URDF file).
///
/// - `package://NAME/rest`: the nearest folder, looking at `base_dir` and then each of its
///   ancestors `D` in turn, that is either `D` itself when `D` is called `NAME` (the URDF
///   lives inside the package, for example `NAME/urdf/robot.urdf`) or a sub-folder `D/NAME`
///   (the package sits next to the URDF or next to one of its ancestors); `rest` is then
///   taken inside it. `ROS_PACKAGE_PATH` is not consulted, so the result depends only on
///   the file layout.
/// - `file:///abs/path`: the absolute path; `file://rel/path`: relative to `base_dir`.
/// - Any other absolute path as is; any other relative path relative to `base_dir`.
///
/// The returned file is not checked for existence; [`load_convex_mesh`] reports a missing
/// file.
///
/// # Errors
///
/// [`Error::Mesh`] (with the URL as the path) when a `package://` URL has no package name or
/// no folder called `NAME` is found.
pub fn resolve_mesh_path(filename: &str, base_dir: &Path) -> Result<PathBuf> {
    if let Some(url) = filename.strip_prefix("package://") {
        let (name, rest) = url.split_once('/').unwrap_or((url, ""));
        if name.is_empty() {
            return Err(Error::Mesh {
                path: PathBuf::from(filename),
                message: "`package://` URL without a package name".to_string(),
            });
        }
        for dir in base_dir.ancestors() {
            if dir.file_name().is_some_and(|n| n == name) {
                return Ok(dir.join(rest));
            }
            let candidate = dir.join(name);
            if candidate.is_dir() {
                return Ok(candidate.join(rest));
            }
        }
        return Err(Error::Mesh {
            path: PathBuf::from(filename),
            message: format!(
                "package `{name}` not found: no folder called `{name}` at or next to {} or any of its ancestors",
                base_dir.display()
            ),
        });
    }
    let path = Path::new(filename.strip_prefix("file://").unwrap_or(filename));
    Ok(if path.is_absolute() {
        path.to_path_buf()
    } else {
        base_dir.join(path)
    })
}
