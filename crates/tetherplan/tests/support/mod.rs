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

/// `relative` under the folder of the robots `scripts/fetch-robots.sh` fetches
/// (`assets/robots/fetched`, for example `example-robot-data/robots/panda_description`), or
/// `None` (the test skips, with a note) when it is missing. With `TETHERPLAN_REQUIRE_ROBOTS`
/// set, as `.ci/run` sets it, a missing robot fails the test instead.
pub fn fetched(relative: &str) -> Option<PathBuf> {
    let path = repo_root().join("assets/robots/fetched").join(relative);
    if path.exists() {
        return Some(path);
    }
    assert!(
        std::env::var_os("TETHERPLAN_REQUIRE_ROBOTS").is_none(),
        "TETHERPLAN_REQUIRE_ROBOTS is set but {} is missing: run scripts/fetch-robots.sh",
        path.display()
    );
    eprintln!(
        "skipped: {} is missing (run scripts/fetch-robots.sh; set TETHERPLAN_REQUIRE_ROBOTS=1 to make this a failure)",
        path.display()
    );
    None
}

/// A scene file of `assets/scenes`, loaded and built.
pub fn bundled_scene(name: &str) -> Scene {
    let path = repo_root().join("assets/scenes").join(name);
    Scene::load(&path).unwrap_or_else(|e| panic!("{} loads: {e}", path.display()))
}

/// Multiplier of the timing bounds of tests (`TETHERPLAN_TEST_TIME_SCALE`, default 1, for
/// slow machines).
pub fn time_scale() -> f64 {
    std::env::var("TETHERPLAN_TEST_TIME_SCALE")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1.0)
}
