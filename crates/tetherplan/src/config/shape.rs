//! Poses and collision shapes as written in a scene file.
//!
//! A shape entry is one flat TOML table: `type` picks the kind, the kind's own keys give its
//! size, and `pose` places it. Entries are read through [`RawShape`], which knows every key of
//! every kind (so that serde reports exact field paths and lines), and then checked against
//! the keys the chosen kind allows.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use crate::math::Iso3;

/// A rigid placement: translation and URDF-style roll, pitch, yaw in degrees.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pose {
    /// Translation x, y, z (m) (default: `[0, 0, 0]`).
    #[serde(default)]
    pub xyz: [f64; 3],
    /// Roll, pitch, yaw (degrees): fixed-axis rotations about x, then y, then z, as in URDF
    /// (default: `[0, 0, 0]`).
    #[serde(default)]
    pub rpy_deg: [f64; 3],
}

impl Pose {
    /// Roll, pitch, yaw in radians.
    pub fn rpy_rad(&self) -> [f64; 3] {
        self.rpy_deg.map(f64::to_radians)
    }

    /// The transform this pose describes.
    pub fn to_iso(&self) -> Iso3 {
        crate::math::iso_xyz_rpy(self.xyz, self.rpy_rad())
    }
}

/// A collision primitive or mesh, in its own frame, as written in a URDF or a scene file;
/// the robot model keeps it beside each built shape so that viewers draw the same geometry.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum Shape {
    /// A box with the given full side lengths.
    Box {
        /// Side lengths x, y, z (m).
        size: [f64; 3],
    },
    /// A cylinder along its local z axis.
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Length (m).
        length: f64,
    },
    /// A sphere.
    Sphere {
        /// Radius (m).
        radius: f64,
    },
    /// A capsule along its local z axis.
    Capsule {
        /// Radius (m).
        radius: f64,
        /// Length of the segment between the two hemisphere centres (m).
        length: f64,
    },
    /// A mesh file, used as its convex hull, or as convex pieces when it is concave (robot
    /// links: `collision::convex_pieces`).
    Mesh {
        /// The mesh file (in files: key `file`; resolved against the file's folder when
        /// loaded).
        #[serde(rename = "file")]
        path: PathBuf,
        /// Scale applied to the mesh.
        scale: [f64; 3],
    },
}

impl Shape {
    /// The shape's `type` in files (`box`, `cylinder`, `sphere`, `capsule`, `mesh`).
    pub fn type_name(&self) -> &'static str {
        match self {
            Shape::Box { .. } => "box",
            Shape::Cylinder { .. } => "cylinder",
            Shape::Sphere { .. } => "sphere",
            Shape::Capsule { .. } => "capsule",
            Shape::Mesh { .. } => "mesh",
        }
    }
}

fn unit_scale() -> [f64; 3] {
    [1.0; 3]
}

/// One collision shape of the tool, placed in the tool frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawShape")]
pub struct ToolShape {
    /// The geometry (TOML keys `type` and the kind's own keys).
    #[serde(flatten)]
    pub shape: Shape,
    /// Placement in the tool frame (default: identity).
    pub pose: Pose,
}

/// A named static obstacle, placed in the world frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawShape")]
pub struct ObstacleConfig {
    /// Name, unique among the obstacles.
    pub name: String,
    /// The geometry (TOML keys `type` and the kind's own keys).
    #[serde(flatten)]
    pub shape: Shape,
    /// Placement in the world frame (default: identity).
    pub pose: Pose,
}

/// The kinds of [`Shape`], as spelled in the `type` key.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(rename_all = "snake_case")]
enum ShapeKind {
    Box,
    Cylinder,
    Sphere,
    Capsule,
    Mesh,
}

impl ShapeKind {
    fn name(self) -> &'static str {
        match self {
            ShapeKind::Box => "box",
            ShapeKind::Cylinder => "cylinder",
            ShapeKind::Sphere => "sphere",
            ShapeKind::Capsule => "capsule",
            ShapeKind::Mesh => "mesh",
        }
    }

    /// The size keys this kind accepts.
    fn keys(self) -> &'static [&'static str] {
        match self {
            ShapeKind::Box => &["size"],
            ShapeKind::Cylinder | ShapeKind::Capsule => &["radius", "length"],
            ShapeKind::Sphere => &["radius"],
            ShapeKind::Mesh => &["file", "scale"],
        }
    }
}

/// Every key any shape entry may have; [`RawShape::into_parts`] checks them against the kind.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawShape {
    name: Option<String>,
    #[serde(rename = "type")]
    kind: ShapeKind,
    size: Option<[f64; 3]>,
    radius: Option<f64>,
    length: Option<f64>,
    file: Option<PathBuf>,
    scale: Option<[f64; 3]>,
    #[serde(default)]
    pose: Pose,
}

impl RawShape {
    /// Splits into name, shape and pose. `named` says whether the entry may have a `name`
    /// (obstacles) or not (tool shapes). Messages follow serde's wording
    /// (``unknown field `k` ``, ``missing field `k` ``) so the loader can name the key, and
    /// carry [`CONVERSION_MARK`].
    fn into_parts(self, named: bool) -> Result<(Option<String>, Shape, Pose), String> {
        let kind = self.kind;
        let present = [
            ("size", self.size.is_some()),
            ("radius", self.radius.is_some()),
            ("length", self.length.is_some()),
            ("file", self.file.is_some()),
            ("scale", self.scale.is_some()),
            ("name", self.name.is_some()),
        ];
        for (key, is_present) in present {
            let allowed = kind.keys().contains(&key) || (named && key == "name");
            if is_present && !allowed {
                let mut expected = vec!["type"];
                if named {
                    expected.push("name");
                }
                expected.extend_from_slice(kind.keys());
                expected.push("pose");
                let expected: Vec<String> = expected.iter().map(|k| format!("`{k}`")).collect();
                return Err(format!(
                    "unknown field `{key}`{CONVERSION_MARK}{}`, expected one of {}",
                    kind.name(),
                    expected.join(", ")
                ));
            }
        }
        let shape = match kind {
            ShapeKind::Box => Shape::Box {
                size: self.size.ok_or_else(|| missing("size", kind.name()))?,
            },
            ShapeKind::Cylinder => Shape::Cylinder {
                radius: self.radius.ok_or_else(|| missing("radius", kind.name()))?,
                length: self.length.ok_or_else(|| missing("length", kind.name()))?,
            },
            ShapeKind::Sphere => Shape::Sphere {
                radius: self.radius.ok_or_else(|| missing("radius", kind.name()))?,
            },
            ShapeKind::Capsule => Shape::Capsule {
                radius: self.radius.ok_or_else(|| missing("radius", kind.name()))?,
                length: self.length.ok_or_else(|| missing("length", kind.name()))?,
            },
            ShapeKind::Mesh => Shape::Mesh {
                path: self.file.ok_or_else(|| missing("file", kind.name()))?,
                scale: self.scale.unwrap_or_else(unit_scale),
            },
        };
        Ok((self.name, shape, self.pose))
    }
}

/// Marks the messages of shape conversion errors. Those are found after the entry has been
/// read, where TOML knows only the span of the whole array, so the loader gives no line.
pub(super) const CONVERSION_MARK: &str = " for type `";

fn missing(key: &str, what: &str) -> String {
    format!("missing field `{key}`{CONVERSION_MARK}{what}`")
}

impl TryFrom<RawShape> for ToolShape {
    type Error = String;

    fn try_from(raw: RawShape) -> Result<Self, String> {
        let (_, shape, pose) = raw.into_parts(false)?;
        Ok(ToolShape { shape, pose })
    }
}

impl TryFrom<RawShape> for ObstacleConfig {
    type Error = String;

    fn try_from(raw: RawShape) -> Result<Self, String> {
        let (name, shape, pose) = raw.into_parts(true)?;
        let name = name.ok_or_else(|| missing("name", shape.type_name()))?;
        Ok(ObstacleConfig { name, shape, pose })
    }
}
