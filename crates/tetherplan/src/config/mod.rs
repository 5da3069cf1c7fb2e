//! The plain data of scene files (TOML): robot, tool, balancer, obstacles, task and planner
//! settings, with their field checks. The bottom layer above `math` and `error`: it imports
//! nothing else of the crate, and every other layer may read it.
//!
//! [`load_scene`] and [`parse_scene`] return a [`SceneConfig`] that is plain, validated data:
//! - unknown keys, missing required keys and wrong types are [`Error::Scene`] errors naming
//!   the dotted field path (for example `planner.tim_limit_s`) and the line;
//! - values are checked, each error naming the field path: every number is finite; sizes,
//!   radii, lengths, mesh scales, `tool.mass_kg`, `balancer.tension_n`,
//!   `balancer.cable_radius`, `planner.time_limit_s` and `certify.max_joint_step_deg` are
//!   positive; `balancer.grasp_clearance` and `task.approach_distance` are not negative;
//!   `balancer.threshold_deg` is in (0, 180] and `planner.resolution` in (0, 1); the lists
//!   `robot.groups`, `tool.shapes` and every `home_deg` are non-empty; every name and link is
//!   non-empty, group, obstacle and grasp names are unique in their list, and
//!   `task.arm` names a group;
//! - file paths (`robot.urdf`, `robot.srdf`, mesh `file`s) are resolved relative to the
//!   scene file's directory and exist.
//!
//! Angles keep the file's unit, degrees, in the `*_deg` fields; the `*_rad` accessors and
//! [`Pose::to_iso`] give radians. Building robots and collision worlds from this data is the
//! job of other modules.

pub(crate) mod fields;
mod files;
mod schema;
mod shape;
mod validate;

use std::path::Path;

pub use schema::deserialize_params;
pub use schema::{
    BalancerConfig, CertifyConfig, CostModel, GraspConfig, GroupConfig, HandoverConfig, IkKind,
    PlannerConfig, ReferenceDirection, RegraspConfig, RobotConfig, SceneConfig, SceneGrasps,
    TaskConfig, TaskMode, ToolConfig,
};
pub use shape::{ObstacleConfig, Pose, Shape, ToolShape};
pub use validate::{check_parts, MAX_APPROACH_DISTANCE_M};

use crate::error::{Error, Result};

/// Reads, parses and validates the scene file at `path`.
pub fn load_scene(path: &Path) -> Result<SceneConfig> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    parse_scene(&text, path)
}

/// Parses and validates scene TOML `text`. `file` names the scene in messages, and relative
/// paths in the scene are resolved against its directory.
pub fn parse_scene(text: &str, file: &Path) -> Result<SceneConfig> {
    let deserializer =
        toml::Deserializer::parse(text).map_err(|e| toml_error(text, file, "", &e))?;
    let mut scene: SceneConfig = serde_path_to_error::deserialize(deserializer).map_err(|e| {
        let path = e.path().to_string();
        let path = if path == "." { String::new() } else { path };
        toml_error(text, file, &path, e.inner())
    })?;
    scene.file = file.to_path_buf();
    validate::validate(&scene, file)?;
    files::resolve(&mut scene, file)?;
    Ok(scene)
}

/// An [`Error::Scene`] from a TOML error found at field `path` (empty: the document root).
/// Serde names an unknown or missing key only in its message; that key is appended to the path.
fn toml_error(text: &str, file: &Path, path: &str, e: &toml::de::Error) -> Error {
    let message = e.message();
    let field = match named_key(message) {
        Some(key) if path.is_empty() => key.to_owned(),
        Some(key) if path == key || path.ends_with(&format!(".{key}")) => path.to_owned(),
        Some(key) => format!("{path}.{key}"),
        None => path.to_owned(),
    };
    let before = e
        .span()
        .filter(|_| !message.contains(shape::CONVERSION_MARK))
        .and_then(|span| text.get(..span.start));
    let message = match before {
        Some(before) => {
            let line = before.matches('\n').count() + 1;
            let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
            format!("line {line}, column {column}: {message}")
        }
        None => message.to_owned(),
    };
    Error::scene(file, field, message)
}

/// The key in a serde ``unknown field `k` `` or ``missing field `k` `` message.
fn named_key(message: &str) -> Option<&str> {
    ["unknown field `", "missing field `"]
        .iter()
        .find_map(|prefix| {
            let rest = message.strip_prefix(prefix)?;
            rest.find('`').map(|end| &rest[..end])
        })
}
