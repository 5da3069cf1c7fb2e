//! Fixtures shared by the integration tests: the repository's paths and the paper scene.
// Each test file uses its own subset of these.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

use tetherplan::scene::{load_scene, Scene, SceneConfig};

/// The repository's root folder (the workspace above `crates/tetherplan`).
pub fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The paper scene's file, `assets/scenes/paper.toml`.
pub fn paper_path() -> PathBuf {
    repo_root().join("assets/scenes/paper.toml")
}

/// The bundled dual-arm UR3, `assets/robots/ur3_dual.urdf`.
pub fn bundled_urdf() -> PathBuf {
    repo_root().join("assets/robots/ur3_dual.urdf")
}

/// The paper scene, loaded and built.
pub fn paper() -> Scene {
    Scene::load(&paper_path()).expect("the paper scene loads")
}

/// The paper scene's configuration, as read from its file.
pub fn paper_config() -> SceneConfig {
    load_scene(&paper_path()).expect("the paper scene parses")
}
