//! `tetherplan check SCENE`, the doctor of a new set-up: it runs on every bundled and fetched
//! scene, and on broken scenes it names each problem with its fix.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

fn repo() -> PathBuf {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../..")).to_path_buf()
}

/// Runs `tetherplan check SCENE`: its exit code and its output.
fn check(scene: &Path) -> (Option<i32>, String) {
    let run = Command::new(env!("CARGO_BIN_EXE_tetherplan"))
        .arg("check")
        .arg(scene)
        .output()
        .expect("runs");
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&run.stdout),
        String::from_utf8_lossy(&run.stderr)
    );
    (run.status.code(), text)
}

/// The paper scene's text with its URDF at an absolute path, edited by `edit`, written in
/// `dir` as `name.toml`.
fn paper_variant(dir: &Path, name: &str, edit: impl Fn(String) -> String) -> PathBuf {
    let text = std::fs::read_to_string(repo().join("assets/scenes/paper.toml"))
        .expect("paper scene")
        .replace(
            "\"../robots/",
            &format!("\"{}/assets/robots/", repo().display()),
        );
    let edited = edit(text.clone());
    assert_ne!(edited, text, "{name}: the edit changed nothing");
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, edited).expect("write");
    path
}

/// Replaces `old` (which must occur) by `new`.
fn replaced(text: &str, old: &str, new: &str) -> String {
    assert!(text.contains(old), "`{old}` not found");
    text.replace(old, new)
}

/// The problems part of a report: after the `problems:` line.
fn problems(text: &str) -> &str {
    text.split_once("\nproblems: ").map_or("", |(_, p)| p)
}

#[test]
fn every_bundled_scene_is_checked_in_seconds_and_the_paper_scenes_are_ready() {
    let mut scenes: Vec<PathBuf> = std::fs::read_dir(repo().join("assets/scenes"))
        .expect("scenes folder")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    scenes.sort();
    let fetched = repo()
        .join("assets/robots/fetched/dual_panda/dual_panda.srdf")
        .is_file();
    let required = std::env::var_os("TETHERPLAN_REQUIRE_ROBOTS").is_some();
    assert!(
        fetched || !required,
        "TETHERPLAN_REQUIRE_ROBOTS is set but the fetched robots are missing: run scripts/fetch-robots.sh"
    );
    let mut checked = 0;
    for scene in &scenes {
        let name = scene
            .file_stem()
            .expect("stem")
            .to_string_lossy()
            .to_string();
        let needs_fetch = std::fs::read_to_string(scene)
            .expect("reads")
            .contains("robots/fetched/");
        if needs_fetch && !fetched {
            eprintln!("skipped {name}: no fetched robots (scripts/fetch-robots.sh)");
            continue;
        }
        let started = Instant::now();
        let (code, text) = check(scene);
        let took = started.elapsed();
        eprintln!(
            "{name} ({:.1} s, exit {code:?}):\n{text}",
            took.as_secs_f64()
        );
        if name.starts_with("paper") {
            assert_eq!(code, Some(0), "{name}:\n{text}");
            assert!(text.contains("ready: no problem found"), "{name}:\n{text}");
        } else {
            // A fetched robot loads; whatever it reports comes with a fix.
            assert!(matches!(code, Some(0 | 1)), "{name}:\n{text}");
            if code == Some(1) {
                assert!(problems(&text).contains("fix: "), "{name}:\n{text}");
            }
        }
        for part in [
            "home: ",
            " at the tool's start: IK for ",
            " at the tool's goal: IK for ",
            "grasps that survive: ",
            "opening ",
        ] {
            assert!(text.contains(part), "{name}: no `{part}`:\n{text}");
        }
        // The test profile (opt-level 1) on a loaded machine: the bound is loose. A release
        // build takes 0.2 s on the paper scene and about 14-18 s on the 7-DOF robots with a
        // handover (docs/own-robot.md).
        assert!(took < Duration::from_secs(240), "{name}: {took:?}");
        checked += 1;
    }
    assert!(checked >= 2);
}

#[test]
fn a_home_in_collision_is_named_with_its_fix() {
    let dir = tempfile::tempdir().expect("temp dir");
    // A crate around the left arm's TCP at home.
    let paper = tetherplan::scene::Scene::load(&repo().join("assets/scenes/paper.toml"))
        .expect("paper scene");
    let world = &paper.world;
    let left = world.arm("left_arm").expect("left arm");
    let tcp = world.link_poses(&world.home_configuration())[left.chain().tip_link()]
        .translation
        .vector;
    let scene = paper_variant(dir.path(), "home_hit", |t| {
        replaced(
            &t,
            "# [[environment]]\n# name = \"fixture\"",
            &format!(
                "[[environment]]\nname = \"crate\"\ntype = \"box\"\nsize = [0.1, 0.1, 0.1]\n\
                 pose = {{ xyz = [{}, {}, {}] }}\n# name = \"fixture\"",
                tcp.x, tcp.y, tcp.z
            ),
        )
    });
    let (code, text) = check(&scene);
    assert_eq!(code, Some(1), "{text}");
    let p = problems(&text);
    assert!(p.contains("at home") && p.contains("crate"), "{text}");
    assert!(p.contains("fix: move the obstacle"), "{text}");
}

#[test]
fn a_gripper_too_narrow_for_the_tool_is_named_with_its_fix() {
    let dir = tempfile::tempdir().expect("temp dir");
    // A tool 120 mm thick at its narrowest: the 2F-85-like gripper opens 85 mm.
    let scene = paper_variant(dir.path(), "fat_tool", |t| {
        replaced(
            &replaced(&t, "radius = 0.016", "radius = 0.06"),
            "radius = 0.004\nlength = 0.10",
            "radius = 0.06\nlength = 0.10",
        )
    });
    let (code, text) = check(&scene);
    assert_eq!(code, Some(1), "{text}");
    let p = problems(&text);
    assert!(
        p.contains("no part of the tool fits (narrowest 120.0 mm)"),
        "{text}"
    );
    assert!(
        p.contains("fix: a gripper or fingers that open wider"),
        "{text}"
    );
}

#[test]
fn a_tool_out_of_reach_is_named_with_its_fix() {
    let dir = tempfile::tempdir().expect("temp dir");
    let scene = paper_variant(dir.path(), "far_tool", |t| {
        replaced(
            &replaced(&t, "xyz = [0.38, 0.0, 1.32]", "xyz = [2.5, 0.0, 1.32]"),
            "anchor = [0.38, 0.0, 1.85]",
            "anchor = [2.5, 0.0, 1.85]",
        )
    });
    let (code, text) = check(&scene);
    assert_eq!(code, Some(1), "{text}");
    let p = problems(&text);
    assert!(
        p.contains("no arm can grasp the tool at its start"),
        "{text}"
    );
    assert!(p.contains("fix: move `tool.start`"), "{text}");
    assert!(text.contains("no IK (out of reach"), "{text}");
}

#[test]
fn a_tcp_inside_a_link_is_named_with_its_fix() {
    let dir = tempfile::tempdir().expect("temp dir");
    // The left TCP 7.5 cm from the gripper's mounting face: inside its body.
    let urdf = dir.path().join("ur3_dual.urdf");
    let text = std::fs::read_to_string(repo().join("assets/robots/ur3_dual.urdf")).expect("urdf");
    let moved = replaced(
        &text,
        "<child link=\"left_tcp\"/>\n    <origin xyz=\"0 0 0.15\"",
        "<child link=\"left_tcp\"/>\n    <origin xyz=\"0 0 0.075\"",
    );
    std::fs::write(&urdf, moved).expect("write");
    let scene = paper_variant(dir.path(), "tcp_inside", |t| {
        replaced(
            &t,
            &format!("{}/assets/robots/ur3_dual.urdf", repo().display()),
            &urdf.display().to_string(),
        )
    });
    let (code, text) = check(&scene);
    assert_eq!(code, Some(1), "{text}");
    let p = problems(&text);
    assert!(
        p.contains("left_arm: the TCP `left_tcp` lies inside link `left_gripper_base`"),
        "{text}"
    );
    assert!(
        p.contains("fix: the TCP must be the grasp centre"),
        "{text}"
    );
}

#[test]
fn a_scene_that_does_not_load_exits_2_with_a_fix() {
    let dir = tempfile::tempdir().expect("temp dir");
    let scene = paper_variant(dir.path(), "no_urdf", |t| {
        replaced(&t, "ur3_dual.urdf", "no_such_robot.urdf")
    });
    let (code, text) = check(&scene);
    assert_eq!(code, Some(2), "{text}");
    assert!(text.contains("does not load"), "{text}");
    assert!(text.contains("fix: "), "{text}");
}
