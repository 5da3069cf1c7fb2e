//! Edge cases of the bundled scene (assets/scenes/paper.toml), each changed in one place:
//! every one gives a certified plan or an error that says what is wrong, in bounded time.
//!
//! Plans with the OMPL bridge: built with the `ompl` feature (the default).
#![cfg(feature = "ompl")]

mod support;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use tetherplan::plan::Plan;
use tetherplan::regrasp::{self, RegraspSettings};
use tetherplan::scene::{parse_scene, Scene};
use tetherplan::Error;

fn asset(rel: &str) -> PathBuf {
    support::repo_root().join("assets").join(rel)
}

/// paper.toml with each `(from, to)` replaced once (each `from` must occur), built as if
/// it were a file next to paper.toml.
fn scene_with(replacements: &[(&str, &str)]) -> tetherplan::Result<Scene> {
    let mut text = std::fs::read_to_string(asset("scenes/paper.toml")).expect("paper.toml");
    for (from, to) in replacements {
        assert!(text.contains(from), "paper.toml has no `{from}`");
        text = text.replacen(from, to, 1);
    }
    Scene::from_config(parse_scene(&text, &asset("scenes/edge.toml"))?)
}

fn plan_both_arms(scene: &Scene) -> tetherplan::Result<Plan> {
    regrasp::plan(
        &scene.world,
        &scene.task,
        &scene.settings,
        &RegraspSettings::default(),
    )
}

/// `f()` and the time it took, asserting that it took less than `limit_s`.
fn bounded<T>(what: &str, limit_s: f64, f: impl FnOnce() -> T) -> T {
    let t0 = Instant::now();
    let out = f();
    let took = t0.elapsed();
    assert!(
        took < Duration::from_secs_f64(limit_s),
        "{what} took {took:?}, more than {limit_s} s"
    );
    out
}

fn expect_no_plan(result: tetherplan::Result<Plan>, needle: &str) {
    match result {
        Err(Error::NoPlan { why, .. }) => assert!(why.contains(needle), "`{needle}` not in: {why}"),
        other => panic!(
            "expected NoPlan naming `{needle}`, got {:?}",
            other.map(|p| p.certified())
        ),
    }
}

fn expect_scene_error(result: tetherplan::Result<Scene>, field: &str) {
    match result {
        Err(Error::Scene {
            field: f, message, ..
        }) => {
            assert_eq!(f, field, "{message}")
        }
        other => panic!("expected a scene error on `{field}`, got {:?}", other.err()),
    }
}

/// A binary STL of a UV sphere of `radius` with `2 · rings · segments` triangles.
fn write_sphere_stl(path: &Path, radius: f32, rings: u32, segments: u32) {
    let vertex = |i: u32, j: u32| {
        let theta = std::f32::consts::PI * i as f32 / rings as f32;
        let phi = 2.0 * std::f32::consts::PI * j as f32 / segments as f32;
        [
            radius * theta.sin() * phi.cos(),
            radius * theta.sin() * phi.sin(),
            radius * theta.cos(),
        ]
    };
    let count = 2 * rings * segments;
    let mut out = std::io::BufWriter::new(std::fs::File::create(path).expect("create STL"));
    out.write_all(&[0u8; 80]).expect("header");
    out.write_all(&count.to_le_bytes()).expect("count");
    for i in 0..rings {
        for j in 0..segments {
            let (a, b) = (vertex(i, j), vertex(i + 1, j));
            let (c, d) = (vertex(i + 1, j + 1), vertex(i, j + 1));
            for triangle in [[a, b, c], [a, c, d]] {
                out.write_all(&[0u8; 12]).expect("normal");
                for v in triangle {
                    for x in v {
                        out.write_all(&x.to_le_bytes()).expect("vertex");
                    }
                }
                out.write_all(&[0u8; 2]).expect("attribute");
            }
        }
    }
    out.flush().expect("flush STL");
}

/// A million-triangle obstacle mesh (behind the robot) loads as a convex hull in bounded
/// time, and the task still plans and certifies.
#[test]
fn a_million_triangle_obstacle_loads_and_the_task_plans() {
    let dir = tempfile::tempdir().expect("temp dir");
    let stl = dir.path().join("sphere.stl");
    write_sphere_stl(&stl, 0.05, 500, 1000);
    let obstacle = format!(
        "[[environment]]\nname = \"ball\"\ntype = \"mesh\"\nfile = \"{}\"\npose = {{ xyz = [-0.4, 0.0, 1.2] }}\n\n[task]",
        stl.display()
    );
    let scene = bounded("loading a 1M-triangle mesh", 60.0, || {
        scene_with(&[("\n[task]", &format!("\n{obstacle}"))])
    })
    .expect("the scene loads");
    assert!(scene.world.obstacles().iter().any(|o| o.name == "ball"));
    let plan = bounded("planning", 120.0, || plan_both_arms(&scene)).expect("plans");
    assert!(plan.certified(), "{:?}", plan.failure());
}

/// The anchor exactly at the tool's connection point at the start, (0.38, 0, 1.32) +
/// (0, 0, 0.075): a cable of zero length.
#[test]
fn a_cable_of_zero_length_is_an_error_on_the_anchor() {
    expect_scene_error(
        scene_with(&[("anchor = [0.38, 0.0, 1.85]", "anchor = [0.38, 0.0, 1.395]")]),
        "balancer.anchor",
    );
}

#[test]
fn an_anchor_below_the_tool_is_an_error_on_the_anchor() {
    expect_scene_error(
        scene_with(&[("anchor = [0.38, 0.0, 1.85]", "anchor = [0.38, 0.0, 1.0]")]),
        "balancer.anchor",
    );
}

#[test]
fn a_tool_out_of_both_arms_reach_has_no_plan_at_the_start() {
    let scene = scene_with(&[
        ("xyz = [0.38, 0.0, 1.32]", "xyz = [1.6, 0.0, 1.32]"),
        ("anchor = [0.38, 0.0, 1.85]", "anchor = [1.6, 0.0, 1.85]"),
    ])
    .expect("the scene loads");
    expect_no_plan(
        bounded("planning", 60.0, || plan_both_arms(&scene)),
        "at the start",
    );
}

/// The table top spans z in [1.070, 1.094] at x in [0.05, 0.85].
#[test]
fn a_goal_inside_the_table_has_no_plan_at_the_goal() {
    let scene = scene_with(&[("xyz = [0.42, 0.12, 1.36]", "xyz = [0.45, 0.0, 1.08]")])
        .expect("the scene loads");
    expect_no_plan(
        bounded("planning", 60.0, || plan_both_arms(&scene)),
        "at the goal",
    );
}

/// Every arm joint limited to its home value ± 0.05 rad: the arms can hardly move, and no
/// IK branch of any grasp at the start is within the limits.
#[test]
fn joint_limits_that_exclude_every_ik_branch_give_no_plan_at_the_start() {
    let mut urdf = std::fs::read_to_string(asset("robots/ur3_dual.urdf")).expect("URDF");
    let joints = [
        "shoulder_pan",
        "shoulder_lift",
        "elbow",
        "wrist_1",
        "wrist_2",
        "wrist_3",
    ];
    let homes = [
        ("left", [15.0, -60.0, -120.0, -180.0, -120.0, 0.0]),
        ("right", [-15.0, -120.0, 120.0, 0.0, 120.0, 180.0]),
    ];
    let full = r#"<limit lower="-6.283185307179586" upper="6.283185307179586""#;
    for (arm, home_deg) in homes {
        for (joint, home) in joints.iter().zip(home_deg) {
            let at = urdf
                .find(&format!(r#"<joint name="{arm}_{joint}_joint""#))
                .unwrap_or_else(|| panic!("no joint {arm}_{joint}"));
            let offset = at + urdf[at..].find(full).expect("its limit");
            let home = f64::to_radians(home);
            let narrow = format!(r#"<limit lower="{}" upper="{}""#, home - 0.05, home + 0.05);
            urdf.replace_range(offset..offset + full.len(), &narrow);
        }
    }
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("narrow.urdf");
    std::fs::write(&path, urdf).expect("write URDF");
    let scene = scene_with(&[(
        "urdf = \"../robots/ur3_dual.urdf\"",
        &format!("urdf = \"{}\"", path.display()),
    )])
    .expect("the scene loads");
    expect_no_plan(
        bounded("planning", 60.0, || plan_both_arms(&scene)),
        "at the start",
    );
}

/// Thousands of grasps (3000 listed around the handle, plus up to 3000 sampled): loading
/// and planning end in bounded time, the regrasp graph taking the first
/// [`RegraspSettings::max_grasps`] of them (the task lists them best first).
#[test]
fn thousands_of_grasps_plan_in_bounded_time() {
    let listed: String = (0..3000)
        .map(|k| {
            let yaw = 90.0 + 360.0 * f64::from(k) / 3000.0;
            let z = -0.04 + 0.04 * f64::from(k % 3);
            format!(
                "[[task.grasps]]\nname = \"listed_{k}\"\npose = {{ xyz = [0.0, 0.0, {z}], rpy_deg = [90.0, 0.0, {yaw}] }}\n\n"
            )
        })
        .collect();
    let scene = bounded("loading 3000 grasps and sampling 3000", 120.0, || {
        scene_with(&[
            (
                "approach_distance = 0.08",
                "approach_distance = 0.08\nsampled_grasps = 3000",
            ),
            ("\n[planner]", &format!("\n{listed}[planner]")),
        ])
    })
    .expect("the scene loads");
    assert!(
        scene.task.grasps.len() > 3000,
        "{} grasps",
        scene.task.grasps.len()
    );
    let plan = bounded("planning", 120.0, || plan_both_arms(&scene)).expect("plans");
    assert!(plan.certified(), "{:?}", plan.failure());
}
