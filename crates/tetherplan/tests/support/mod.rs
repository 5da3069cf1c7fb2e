//! Fixtures shared by the integration tests: the repository's paths and the paper scene.
// Each test file uses its own subset of these.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

use parry3d_f64::bounding_volume::BoundingVolume;
use tetherplan::config::{ObstacleConfig, Pose, Shape};
use tetherplan::plan::Plan;
use tetherplan::scene::{load_scene, Scene, SceneConfig};
use tetherplan::world::World;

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

/// The name of the ball of [`ball_in_the_fingers_way`].
pub const BALL: &str = "ball_in_the_fingers_way";

/// `world` with a ball of 1 mm radius (named [`BALL`]) at the centre of the shapes of the
/// first finger link of `plan`'s event `event` halfway through its close or open: where the
/// fingers pass in the middle of that sweep, and (for fingers that travel farther than the
/// ball's distance to their sides) in neither its first nor its last state.
pub fn ball_in_the_fingers_way(world: &World, plan: &Plan, event: usize) -> World {
    let event = &plan.events[event];
    let path = &plan.segments[event.segment].path;
    let (from, to) = (&path[0], path.last().expect("a path"));
    let halfway: Vec<f64> = from.iter().zip(to).map(|(a, b)| (a + b) / 2.0).collect();
    let fingers = world
        .arm(&event.arm)
        .expect("the event's arm")
        .fingers()
        .expect("fingers");
    let robot = world.robot();
    let link = robot.joints()[fingers.joints[0]].child_link;
    let pose = world.link_poses(&halfway)[link];
    let centre = robot.links()[link]
        .collision
        .iter()
        .map(|s| s.shape.compute_aabb(&(pose * s.origin)))
        .reduce(|a, b| a.merged(&b))
        .expect("the finger has collision shapes")
        .center();
    world
        .clone()
        .with_obstacle(ObstacleConfig {
            name: BALL.into(),
            shape: Shape::Sphere { radius: 0.001 },
            pose: Pose {
                xyz: centre.coords.into(),
                rpy_deg: [0.0; 3],
            },
        })
        .expect("a ball")
}
