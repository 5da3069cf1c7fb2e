//! What the on-disk caches (the sampled collision matrix, the links' sphere models) share:
//! the folder, atomic writes, and a stable key of the robot's collision geometry.

use crate::math::Point3;
use crate::robot::Robot;
use parry3d_f64::shape::{Shape, TypedShape};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The cache directory, `$XDG_CACHE_HOME/tetherplan` or `$HOME/.cache/tetherplan`, if one of
/// the variables is set to an absolute path.
pub(super) fn cache_dir() -> Option<PathBuf> {
    let absolute = |var: &str| {
        std::env::var_os(var)
            .map(PathBuf::from)
            .filter(|p| p.is_absolute())
    };
    let base =
        absolute("XDG_CACHE_HOME").or_else(|| absolute("HOME").map(|home| home.join(".cache")))?;
    Some(base.join("tetherplan"))
}

/// Writes `text` to `file` through a temporary file and a rename, so that a concurrent reader
/// never sees a partial file.
pub(super) fn write_atomically(file: &Path, text: &str) -> std::io::Result<()> {
    if let Some(dir) = file.parent() {
        std::fs::create_dir_all(dir)?;
    }
    let tmp = file.with_extension(format!("tmp{}", std::process::id()));
    std::fs::write(&tmp, text)?;
    std::fs::rename(&tmp, file).inspect_err(|_| {
        let _ = std::fs::remove_file(&tmp);
    })
}

/// Appends to `s` a line per link and per collision shape: its name, its source, its pose,
/// its box and a hash of its exact geometry (a hull's every vertex).
pub(super) fn describe_links(robot: &Robot, s: &mut String) {
    // Writing to a String cannot fail; f64 `{:?}` is the shortest exact representation.
    for link in robot.links() {
        let _ = writeln!(s, "link {:?}", link.name);
        for shape in &link.collision {
            let aabb = shape.shape.compute_local_aabb();
            let _ = writeln!(
                s,
                " shape {:?} at {:?} {:?} box {:?} {:?} geometry {:016x}",
                shape.source,
                shape.origin.translation.vector.as_slice(),
                shape.origin.rotation.coords.as_slice(),
                aabb.mins.coords.as_slice(),
                aabb.maxs.coords.as_slice(),
                geometry_hash(&*shape.shape)
            );
        }
    }
}

/// Hash of what a shape's box does not give: its kind, border radius, a hull's vertices and
/// a compound's parts.
fn geometry_hash(shape: &dyn Shape) -> u64 {
    let mut s = format!("{:?}", shape.shape_type());
    match shape.as_typed_shape() {
        TypedShape::ConvexPolyhedron(h) => write_points(&mut s, h.points(), 0.0),
        TypedShape::RoundConvexPolyhedron(h) => {
            write_points(&mut s, h.inner_shape.points(), h.border_radius)
        }
        TypedShape::RoundCuboid(c) => write_points(&mut s, &[], c.border_radius),
        TypedShape::RoundCylinder(c) => write_points(&mut s, &[], c.border_radius),
        TypedShape::Compound(c) => {
            for (pose, part) in c.shapes() {
                let _ = write!(
                    s,
                    " part {:?} {:?} {:016x}",
                    pose.translation.vector.as_slice(),
                    pose.rotation.coords.as_slice(),
                    geometry_hash(&**part)
                );
            }
        }
        _ => {}
    }
    fnv1a(s.as_bytes())
}

/// Appends `border` and `points` to `s`.
fn write_points(s: &mut String, points: &[Point3], border: f64) {
    let _ = write!(s, " border {border:?}");
    for p in points {
        let _ = write!(s, " {:?}", p.coords.as_slice());
    }
}

/// 64-bit FNV-1a.
pub(super) fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}
