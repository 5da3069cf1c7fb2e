//! What the benches share: the paper scene's motions (the library's
//! [`tetherplan_cli::bench::problems::paper_motions`]) and the real UR3 of PyPI's
//! `example-robot-data` (STL collision meshes), when `scripts/fetch-robots.sh` has fetched it.

#![allow(dead_code)] // Each bench uses part of this module.

use std::path::{Path, PathBuf};
use tetherplan::math::Iso3;
use tetherplan::motion::checker::{ArmChecker, CableRule, Carry, MotionSpec};
use tetherplan::motion::free::planner_settings;
use tetherplan::motion::ompl::PlannerSettings;
use tetherplan::scene::Scene;
use tetherplan_cli::bench::problems::{self, TaskMotions};

/// The bundled paper scene, found from this crate's folder (benches run in it).
pub fn paper_scene() -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/scenes/paper.toml");
    Scene::load(&path).expect("paper scene loads")
}

/// The transit and transfer of the first usable grasp of the paper scene's task arm.
pub fn paper_motions(scene: &Scene) -> TaskMotions<'_> {
    problems::paper_motions(scene).expect("the paper scene's task has a transit and a transfer")
}

/// The start of the mesh UR3 query: (0, −1.57, 1.57, −1.57, −1.57, 0).
pub const MESH_Q0: [f64; 6] = [0.0, -1.57, 1.57, -1.57, -1.57, 0.0];
/// The goal of the mesh UR3 query: (1.5, −1, 1, −1, −1.5, 0.5).
pub const MESH_Q1: [f64; 6] = [1.5, -1.0, 1.0, -1.0, -1.5, 0.5];

/// The fetched UR3's URDF: under `$TETHERPLAN_ROBOTS`, or the default cache of
/// `scripts/fetch-robots.sh`.
pub fn mesh_ur3_urdf() -> Option<PathBuf> {
    let cache = std::env::var_os("TETHERPLAN_ROBOTS")
        .map(PathBuf::from)
        .or_else(|| {
            let base = std::env::var_os("XDG_CACHE_HOME")
                .map(PathBuf::from)
                .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cache")))?;
            Some(base.join("tetherplan/robots"))
        })?;
    let urdf = cache.join("6.0.0/example-robot-data/robots/ur_description/urdf/ur3_robot.urdf");
    if urdf.is_file() {
        Some(urdf)
    } else {
        println!(
            "{} missing: run scripts/fetch-robots.sh for the mesh UR3 benches",
            urdf.display()
        );
        None
    }
}

/// A scene of the fetched mesh UR3 alone (no obstacles): the paper's tool and balancer,
/// 3 m away from the arm so that they never matter, written next to `dir`.
pub fn mesh_ur3_scene(dir: &std::path::Path) -> Option<Scene> {
    let urdf = mesh_ur3_urdf()?;
    let toml = format!(
        r#"
[robot]
urdf = "{urdf}"

[[robot.groups]]
name = "arm"
base_link = "base_link"
tip_link = "tool0"
ik = "ur"
home_deg = [0.0, -90.0, 90.0, -90.0, -90.0, 0.0]

[tool]
name = "screwdriver"
mass_kg = 0.3
center_of_mass = [0.0, 0.0, -0.03]
connection_point = [0.0, 0.0, 0.075]

[[tool.shapes]]
type = "cylinder"
radius = 0.016
length = 0.15
pose = {{ xyz = [0.0, 0.0, 0.0] }}

[tool.start]
xyz = [3.0, 0.0, 0.3]

[balancer]
anchor = [3.0, 0.0, 0.8]
reference = "world_z"
threshold_deg = 95.0
tension_n = 3.0
cable_radius = 0.004
grasp_clearance = 0.04

[task]
arm = "arm"
mode = "constrained"
approach_distance = 0.08

[task.goal]
xyz = [3.0, 0.1, 0.3]

[[task.grasps]]
name = "front"
pose = {{ xyz = [0.0, 0.0, 0.0], rpy_deg = [90.0, 0.0, 90.0] }}

[planner]
name = "RRTConnect"
time_limit_s = 1.0
simplify = true
resolution = 0.005
seed = 1
max_iterations = 2000

[planner.params]
range = 0.5

[certify]
max_joint_step_deg = 0.5
"#,
        urdf = urdf.display()
    );
    let file = dir.join("ur3_mesh.toml");
    std::fs::write(&file, toml).expect("write the mesh UR3 scene");
    Some(Scene::load(&file).expect("the mesh UR3 scene loads"))
}

/// The checker of a motion of the mesh UR3 scene's arm: the tool resting, the whole cable an
/// obstacle (as the paper's transit checker), both far away.
pub fn mesh_ur3_checker(scene: &Scene) -> ArmChecker<'_> {
    let world = &scene.world;
    let group = world.arm("arm").expect("the arm group");
    let tool_pose: Iso3 = scene.task.start;
    ArmChecker::new(
        world,
        group,
        &world.home_configuration(),
        MotionSpec {
            carry: Carry::Resting(tool_pose),
            cable: CableRule::Whole,
            check_theta: false,
        },
    )
    .expect("the mesh UR3 checker")
}

/// The scene's planner settings, checking motions no coarser than the certifier's joint step
/// (as the task's free motions do).
pub fn mesh_ur3_planner(scene: &Scene) -> PlannerSettings {
    let group = scene.world.arm("arm").expect("the arm group");
    planner_settings(
        &scene.settings.planner,
        group.chain().lower(),
        group.chain().upper(),
        scene.settings.certify.max_joint_step,
    )
}
