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
use std::collections::HashSet;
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
    let mut seen: HashSet<[u32; 3]> = HashSet::new();
    let mut points = Vec::new();
    for vertex in scene.meshes.iter().flat_map(|m| m.vertices.iter()) {
        if !vertex.iter().all(|c| c.is_finite()) {
            return Err(fail(format!("vertex {vertex:?} is not finite")));
        }
        if seen.insert(vertex.map(f32::to_bits)) {
            points.push(Point3::new(
                f64::from(vertex[0]) * scale[0],
                f64::from(vertex[1]) * scale[1],
                f64::from(vertex[2]) * scale[2],
            ));
        }
    }
    if !spans_volume(&points) {
        return Err(fail(format!(
            "degenerate mesh: its {} distinct vertices do not span a volume (need 4 non-coplanar points)",
            points.len()
        )));
    }
    SharedShape::convex_hull(&points)
        .ok_or_else(|| fail("convex hull computation failed".to_string()))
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
