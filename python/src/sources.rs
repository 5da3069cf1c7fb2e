//! What a scene was built from — its recipe (a scene file, or the builder's recorded parts)
//! and the bytes of every file the recipe and the robot read — so that a scene pickles and
//! another process, on a machine without those files, rebuilds the same scene.
//!
//! Files are keyed by their canonical path. A process that rebuilds the scene writes each
//! file under a fresh temporary folder at that same path (`/a/b.urdf` at `TMP/a/b.urdf`),
//! so that every relative path and `package://` URL in the scene file and the URDF resolves
//! as it did, builds the scene from there with the library's own loader or builder, and
//! removes the folder. Absolute paths written inside a scene file or a URDF are not
//! rewritten: they must exist where the scene is rebuilt.

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Component, Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use tetherplan::config::Shape;
use tetherplan::scene::{
    BalancerConfig, GroupConfig, ObstacleConfig, SceneConfig, TaskConfig, ToolConfig,
};
use tetherplan::world::{World, WorldBuilder as CoreBuilder};
use tetherplan::{Error, Result};

/// One call of `tetherplan.WorldBuilder`, as the core builder takes it; paths absolute.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Step {
    /// The robot from a URDF file.
    UrdfFile(PathBuf),
    /// The robot from URDF text, its mesh names resolved from `base_dir`.
    UrdfText {
        /// The URDF.
        text: String,
        /// The folder its mesh file names are relative to.
        base_dir: PathBuf,
    },
    /// The SRDF from a file.
    SrdfFile(PathBuf),
    /// The SRDF from text.
    SrdfText(String),
    /// A planning group.
    Group(GroupConfig),
    /// The tool.
    Tool(ToolConfig),
    /// The balancer.
    Balancer(BalancerConfig),
    /// An obstacle.
    Obstacle(ObstacleConfig),
    /// The planner's collision margin (m).
    PlanningMargin(f64),
}

/// How a scene is made.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Recipe {
    /// Loaded from the scene file at this canonical path.
    File {
        /// The scene file.
        scene: PathBuf,
    },
    /// Built by `WorldBuilder`: its calls in order, then `build`'s task.
    Built {
        /// The builder's calls.
        steps: Vec<Step>,
        /// The task `build` made (its arm the first group's).
        task: TaskConfig,
    },
}

/// A scene's recipe and the contents of the files it read.
#[derive(Debug, Clone)]
pub struct Sources {
    /// How the scene is made.
    pub recipe: Recipe,
    /// Every file read, by canonical path.
    pub files: BTreeMap<PathBuf, Vec<u8>>,
}

/// `path` as files are keyed: canonical when it exists, else absolute with `.` and `..`
/// removed.
pub fn file_key(path: &Path) -> PathBuf {
    if let Ok(canonical) = std::fs::canonicalize(path) {
        return canonical;
    }
    let absolute = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    let mut out = PathBuf::new();
    for component in absolute.components() {
        match component {
            Component::CurDir => {}
            Component::ParentDir => {
                out.pop();
            }
            other => out.push(other),
        }
    }
    out
}

/// Where the file at (absolute) `path` is written under `root`.
pub fn mirrored(root: &Path, path: &Path) -> PathBuf {
    let mut out = root.to_path_buf();
    for component in path.components() {
        if let Component::Normal(part) = component {
            out.push(part);
        }
    }
    out
}

/// The mesh files among `shapes`.
fn meshes<'a>(shapes: impl Iterator<Item = &'a Shape>) -> impl Iterator<Item = &'a Path> {
    shapes.filter_map(|s| match s {
        Shape::Mesh { path, .. } => Some(path.as_path()),
        _ => None,
    })
}

/// Every file the world's robot read its link meshes from.
fn robot_meshes(world: &World) -> Vec<PathBuf> {
    let links = world.robot().links();
    meshes(
        links
            .iter()
            .flat_map(|l| l.collision.iter().map(|s| &s.source)),
    )
    .map(Path::to_path_buf)
    .collect()
}

/// Reads every file of `paths` (keyed by [`file_key`]).
fn read_all(paths: impl IntoIterator<Item = PathBuf>) -> Result<BTreeMap<PathBuf, Vec<u8>>> {
    let mut files = BTreeMap::new();
    for path in paths {
        let key = file_key(&path);
        if !files.contains_key(&key) {
            let bytes = std::fs::read(&key).map_err(|e| Error::io(&key, e))?;
            files.insert(key, bytes);
        }
    }
    Ok(files)
}

impl Sources {
    /// The sources of the scene loaded from `config` (paths resolved by the loader) into
    /// `world`: the scene file, the URDF and SRDF, the scene's and the URDF's meshes.
    pub fn of_file(config: &SceneConfig, world: &World) -> Result<Self> {
        let shapes = config.tool.shapes.iter().map(|s| &s.shape);
        let obstacles = config.environment.iter().map(|o| &o.shape);
        let mut paths = vec![config.file.clone(), config.robot.urdf.clone()];
        paths.extend(config.robot.srdf.clone());
        paths.extend(meshes(shapes.chain(obstacles)).map(Path::to_path_buf));
        paths.extend(robot_meshes(world));
        Ok(Sources {
            recipe: Recipe::File {
                scene: file_key(&config.file),
            },
            files: read_all(paths)?,
        })
    }

    /// The sources of a scene built from `steps` and `task` into `world`: the files the
    /// steps name and the URDF's meshes.
    pub fn of_steps(steps: &[Step], task: &TaskConfig, world: &World) -> Result<Self> {
        let mut paths = Vec::new();
        for step in steps {
            match step {
                Step::UrdfFile(path) | Step::SrdfFile(path) => paths.push(path.clone()),
                Step::Tool(tool) => {
                    paths.extend(
                        meshes(tool.shapes.iter().map(|s| &s.shape)).map(Path::to_path_buf),
                    );
                }
                Step::Obstacle(obstacle) => {
                    paths.extend(meshes(std::iter::once(&obstacle.shape)).map(Path::to_path_buf));
                }
                _ => {}
            }
        }
        paths.extend(robot_meshes(world));
        Ok(Sources {
            recipe: Recipe::Built {
                steps: steps.to_vec(),
                task: task.clone(),
            },
            files: read_all(paths)?,
        })
    }

    /// Writes every file under a new temporary folder, at its own path (see the module),
    /// runs `rebuild` with the folder and removes it.
    pub fn rebuilt<T>(&self, rebuild: impl FnOnce(&Path) -> Result<T>) -> Result<T> {
        let root = temporary_folder()?;
        let written = self.files.iter().try_for_each(|(path, bytes)| {
            let target = mirrored(&root, path);
            if let Some(parent) = target.parent() {
                std::fs::create_dir_all(parent).map_err(|e| Error::io(parent, e))?;
            }
            std::fs::write(&target, bytes).map_err(|e| Error::io(&target, e))
        });
        let result = written.and_then(|()| rebuild(&root));
        // A folder left behind costs disk space only; the scene is built either way.
        let _ = std::fs::remove_dir_all(&root);
        result
    }
}

/// A new, empty folder of this process under the system's temporary folder.
fn temporary_folder() -> Result<PathBuf> {
    static NEXT: AtomicU64 = AtomicU64::new(0);
    let base = std::env::temp_dir();
    loop {
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.subsec_nanos());
        let name = format!(
            "tetherplan-scene-{}-{}-{nanos}",
            std::process::id(),
            NEXT.fetch_add(1, Ordering::Relaxed)
        );
        let dir = base.join(name);
        match std::fs::create_dir(&dir) {
            Ok(()) => return Ok(dir),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(Error::io(&dir, e)),
        }
    }
}

/// `step` with every file path it names moved under `root` ([`mirrored`]).
fn moved(step: &Step, root: &Path) -> Step {
    let mesh_moved = |shape: &mut Shape| {
        if let Shape::Mesh { path, .. } = shape {
            *path = mirrored(root, path);
        }
    };
    let mut step = step.clone();
    match &mut step {
        Step::UrdfFile(path) | Step::SrdfFile(path) => *path = mirrored(root, path),
        Step::UrdfText { base_dir, .. } => *base_dir = mirrored(root, base_dir),
        Step::Tool(tool) => tool
            .shapes
            .iter_mut()
            .for_each(|s| mesh_moved(&mut s.shape)),
        Step::Obstacle(obstacle) => mesh_moved(&mut obstacle.shape),
        _ => {}
    }
    step
}

/// The core builder after `steps`, their files under `root` when given.
pub fn builder_of(steps: &[Step], root: Option<&Path>) -> CoreBuilder {
    steps.iter().fold(CoreBuilder::new(), |builder, step| {
        let step = root.map_or_else(|| step.clone(), |root| moved(step, root));
        match step {
            Step::UrdfFile(path) => builder.urdf_file(path),
            Step::UrdfText { text, base_dir } => builder.urdf_str(&text, base_dir),
            Step::SrdfFile(path) => builder.srdf_file(path),
            Step::SrdfText(text) => builder.srdf_str(&text),
            Step::Group(group) => builder.group(group),
            Step::Tool(tool) => builder.tool(tool),
            Step::Balancer(balancer) => builder.balancer(balancer),
            Step::Obstacle(obstacle) => builder.obstacle(obstacle),
            Step::PlanningMargin(margin) => builder.planning_margin(margin),
        }
    })
}

/// The tool's start pose of `steps`: that of their last tool.
pub fn tool_start(steps: &[Step]) -> Option<tetherplan::scene::Pose> {
    steps.iter().rev().find_map(|s| match s {
        Step::Tool(tool) => Some(tool.start),
        _ => None,
    })
}
