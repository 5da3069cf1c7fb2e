//! URDF files to [`Robot`]s (with `urdf-rs`).
//!
//! What is read: links with their `<collision>` geometry (visuals and inertials are
//! ignored), joints of type `revolute`, `continuous`, `prismatic` and `fixed` with their
//! origin, axis, limits and `<mimic>` ([`Robot::set_mimic`]). `floating`, `planar` and `spherical` joints are refused.
//!
//! Conventions:
//! - `<origin xyz rpy>` is `T(xyz) · Rz(yaw) · Ry(pitch) · Rx(roll)` (URDF's fixed-axis
//!   roll, then pitch, then yaw), which is nalgebra's `UnitQuaternion::from_euler_angles`.
//! - Axes are normalized; a zero axis on a movable joint is an error.
//! - Continuous joints get the limits [−2π, 2π]; fixed joints [0, 0] with zero velocity and
//!   effort. A movable joint's velocity limit must be positive (URDF's default, 0, is refused:
//!   it is not "no limit").
//! - Boxes become cuboids with half the URDF size; spheres balls; capsules (`<capsule radius
//!   length>`, `length` between the hemisphere centres, along local z) parry capsules along
//!   z; meshes the convex hull of the file ([`super::mesh`]).
//! - **Cylinders**: URDF cylinders lie along their local z axis, parry's along local y, so
//!   a cylinder's [`LinkShape::origin`] is the URDF origin times `Rx(π/2)`. The URDF frame
//!   (in which [`Shape::Cylinder`] is along z) is [`LinkShape::source_frame`].

use super::mesh::resolve_mesh_path;
use super::model::{Joint, JointKind, Link, LinkShape, Robot};
use crate::config::Shape;
use crate::error::{Error, Result};
use crate::math::{iso_xyz_rpy, Iso3, UnitVec3, Vec3};
use std::collections::HashMap;
use std::f64::consts::PI;
use std::path::Path;

/// Name used as the file of errors from [`parse_urdf`].
const FROM_STRING: &str = "<string>";

/// Reads and parses the URDF file at `path`; mesh file names are resolved relative to the
/// file's folder (see [`resolve_mesh_path`]).
///
/// # Errors
///
/// [`Error::Io`] when the file cannot be read; [`Error::Urdf`] naming the file and the link
/// or joint for invalid content; [`Error::Mesh`] naming the mesh file, the URDF and the link
/// for a mesh that cannot be used.
pub fn load_urdf(path: &Path) -> Result<Robot> {
    let xml = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let base_dir = path.parent().unwrap_or(Path::new(""));
    parse(&xml, base_dir, path)
}

/// Parses URDF text; relative and `package://` mesh file names are resolved from `base_dir`.
///
/// # Errors
///
/// As [`load_urdf`], with `<string>` as the URDF file name.
pub fn parse_urdf(xml: &str, base_dir: &Path) -> Result<Robot> {
    parse(xml, base_dir, Path::new(FROM_STRING))
}

fn parse(xml: &str, base_dir: &Path, file: &Path) -> Result<Robot> {
    let fail = |message: String| Error::Urdf {
        path: file.to_path_buf(),
        message,
    };
    let urdf = urdf_rs::read_from_string(xml).map_err(|e| fail(format!("cannot parse: {e}")))?;
    let mut index: HashMap<&str, usize> = HashMap::new();
    let mut links = Vec::with_capacity(urdf.links.len());
    for link in &urdf.links {
        if index.insert(link.name.as_str(), links.len()).is_some() {
            return Err(fail(format!("two links are called `{}`", link.name)));
        }
        let mut collision = Vec::with_capacity(link.collision.len());
        for (i, c) in link.collision.iter().enumerate() {
            let what = format!("link `{}` collision {i}", link.name);
            let origin = pose(&c.origin).map_err(|m| fail(format!("{what}: origin {m}")))?;
            collision.push(shape(&c.geometry, origin, base_dir, file, &what)?);
        }
        links.push(Link {
            name: link.name.clone(),
            parent_joint: None,
            collision,
        });
    }
    let mut joints = Vec::with_capacity(urdf.joints.len());
    let mut joint_names = std::collections::HashSet::new();
    for j in &urdf.joints {
        if !joint_names.insert(j.name.as_str()) {
            return Err(fail(format!("two joints are called `{}`", j.name)));
        }
        joints.push(joint(j, &index).map_err(|m| fail(format!("joint `{}`: {m}", j.name)))?);
    }
    let mut robot =
        Robot::new(urdf.name.clone(), links, joints).map_err(|e| fail(e.to_string()))?;
    for j in &urdf.joints {
        if let Some(m) = &j.mimic {
            robot
                .set_mimic(
                    &j.name,
                    &m.joint,
                    m.multiplier.unwrap_or(1.0),
                    m.offset.unwrap_or(0.0),
                )
                .map_err(|e| fail(e.to_string()))?;
        }
    }
    Ok(robot)
}

/// The transform of a URDF `<origin>`, or a message saying which value is not finite.
fn pose(p: &urdf_rs::Pose) -> std::result::Result<Iso3, String> {
    let (xyz, rpy) = (p.xyz.0, p.rpy.0);
    if !xyz.iter().chain(&rpy).all(|v| v.is_finite()) {
        return Err(format!("xyz {xyz:?} rpy {rpy:?} must be finite"));
    }
    Ok(iso_xyz_rpy(xyz, rpy))
}

fn joint(j: &urdf_rs::Joint, index: &HashMap<&str, usize>) -> std::result::Result<Joint, String> {
    use urdf_rs::JointType as T;
    let kind = match j.joint_type {
        T::Revolute => JointKind::Revolute,
        T::Continuous => JointKind::Continuous,
        T::Prismatic => JointKind::Prismatic,
        T::Fixed => JointKind::Fixed,
        T::Floating => return Err("unsupported joint type `floating`".to_string()),
        T::Planar => return Err("unsupported joint type `planar`".to_string()),
        T::Spherical => return Err("unsupported joint type `spherical`".to_string()),
    };
    let link = |name: &str, role: &str| {
        index
            .get(name)
            .copied()
            .ok_or_else(|| format!("{role} link `{name}` does not exist"))
    };
    let parent_link = link(&j.parent.link, "parent")?;
    let child_link = link(&j.child.link, "child")?;
    let origin = pose(&j.origin).map_err(|m| format!("origin {m}"))?;
    let axis_xyz = Vec3::from(j.axis.xyz.0);
    let axis = match UnitVec3::try_new(axis_xyz, 1e-12) {
        Some(axis) if axis_xyz.iter().all(|v| v.is_finite()) => axis,
        _ if kind == JointKind::Fixed => Vec3::x_axis(),
        _ => {
            return Err(format!(
                "axis {:?} must be finite and non-zero",
                j.axis.xyz.0
            ))
        }
    };
    let limit = &j.limit;
    let (lower, upper, max_velocity, max_effort) = match kind {
        JointKind::Fixed => (0.0, 0.0, 0.0, 0.0),
        JointKind::Continuous => (-2.0 * PI, 2.0 * PI, limit.velocity, limit.effort),
        JointKind::Revolute | JointKind::Prismatic => {
            if !(limit.lower.is_finite() && limit.upper.is_finite() && limit.lower <= limit.upper) {
                return Err(format!(
                    "limits lower {} upper {} must be finite with lower <= upper",
                    limit.lower, limit.upper
                ));
            }
            (limit.lower, limit.upper, limit.velocity, limit.effort)
        }
    };
    if kind != JointKind::Fixed && !(max_velocity.is_finite() && max_velocity > 0.0) {
        return Err(format!(
            "limit velocity {max_velocity} must be positive: a plan's timing needs every movable joint's speed limit"
        ));
    }
    if max_effort.is_nan() || max_effort < 0.0 {
        return Err(format!("limit effort {max_effort} must be non-negative"));
    }
    Ok(Joint {
        name: j.name.clone(),
        kind,
        parent_link,
        child_link,
        origin,
        axis,
        lower,
        upper,
        max_velocity,
        max_effort,
        dof_index: None,
    })
}

/// The link shape of one URDF `<collision>` geometry at `origin` ([`LinkShape::from_source`]
/// builds it); errors name the URDF `file` and `what` (the link and collision index).
fn shape(
    geometry: &urdf_rs::Geometry,
    origin: Iso3,
    base_dir: &Path,
    file: &Path,
    what: &str,
) -> Result<LinkShape> {
    use urdf_rs::Geometry as G;
    let source = match geometry {
        G::Box { size } => Shape::Box { size: size.0 },
        &G::Cylinder { radius, length } => Shape::Cylinder { radius, length },
        &G::Sphere { radius } => Shape::Sphere { radius },
        &G::Capsule { radius, length } => Shape::Capsule { radius, length },
        G::Mesh { filename, scale } => Shape::Mesh {
            path: resolve_mesh_path(filename, base_dir).map_err(|e| in_context(e, what, file))?,
            scale: scale.as_ref().map_or([1.0; 3], |s| s.0),
        },
    };
    LinkShape::from_source(source, origin).map_err(|e| in_context(e, what, file))
}

/// Adds the URDF file and the link to an error about one of its shapes.
fn in_context(e: Error, what: &str, file: &Path) -> Error {
    match e {
        Error::Mesh { path, message } => Error::Mesh {
            path,
            message: format!("{what} in {}: {message}", file.display()),
        },
        Error::Robot(message) => Error::Urdf {
            path: file.to_path_buf(),
            message: format!("{what}: {message}"),
        },
        other => other,
    }
}
