//! Resolution of the file paths in a scene, relative to the scene file, and existence checks.

use std::path::{Path, PathBuf};

use super::schema::SceneConfig;
use super::shape::Shape;
use crate::error::{Error, Result};

/// Makes every file path of `scene` relative to the directory of `file` (absolute paths stay
/// as they are) and checks that each one is an existing file.
pub fn resolve(scene: &mut SceneConfig, file: &Path) -> Result<()> {
    let dir = file.parent().unwrap_or(Path::new(""));
    let existing = |field: &str, path: &mut PathBuf| -> Result<()> {
        *path = dir.join(&*path);
        if path.is_file() {
            Ok(())
        } else {
            Err(Error::scene(
                file,
                field,
                format!("file {} does not exist", path.display()),
            ))
        }
    };
    existing("robot.urdf", &mut scene.robot.urdf)?;
    if let Some(srdf) = &mut scene.robot.srdf {
        existing("robot.srdf", srdf)?;
    }
    for (i, s) in scene.tool.shapes.iter_mut().enumerate() {
        if let Shape::Mesh { path: file, .. } = &mut s.shape {
            existing(&format!("tool.shapes[{i}].file"), file)?;
        }
    }
    for (i, o) in scene.environment.iter_mut().enumerate() {
        if let Shape::Mesh { path: file, .. } = &mut o.shape {
            existing(&format!("environment[{i}].file"), file)?;
        }
    }
    Ok(())
}
