//! The `tetherplan` binary end to end.

use std::path::Path;
use std::process::Command;

fn tetherplan() -> Command {
    Command::new(env!("CARGO_BIN_EXE_tetherplan"))
}

fn paper() -> std::path::PathBuf {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../..")).join("assets/scenes/paper.toml")
}

#[test]
fn plan_prints_a_summary_and_writes_certified_json() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("plan.json");
    let run = tetherplan()
        .arg("plan")
        .arg(paper())
        .arg("--out")
        .arg(&out)
        .output()
        .expect("runs");
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(
        run.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert!(stdout.contains("certified: yes"), "{stdout}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).expect("json written"))
            .expect("valid JSON");
    assert_eq!(json["certified"], true);
    assert_eq!(json["joint_names"].as_array().map(Vec::len), Some(12));
    let segments = json["segments"].as_array().expect("segments");
    assert_eq!(segments.len(), 4);
    for segment in segments {
        assert_eq!(segment["certificate"]["certified"], true);
        let waypoints = segment["waypoints"].as_array().expect("waypoints").len();
        assert_eq!(segment["theta_deg"].as_array().expect("θ").len(), waypoints);
    }
}

#[test]
fn unconstrained_plan_is_reported_with_its_verdict() {
    let run = tetherplan()
        .arg("plan")
        .arg(paper())
        .args(["--mode", "unconstrained"])
        .output()
        .expect("runs");
    let stdout = String::from_utf8_lossy(&run.stdout);
    // Exit 0 for a certified plan, 1 for a plan the certifier rejected; never a crash.
    match run.status.code() {
        Some(0) => assert!(stdout.contains("certified: yes"), "{stdout}"),
        Some(1) => assert!(stdout.contains("certified: NO"), "{stdout}"),
        other => panic!(
            "exit {other:?}: {stdout}\n{}",
            String::from_utf8_lossy(&run.stderr)
        ),
    }
}

#[test]
fn a_bad_scene_names_the_field() {
    let dir = tempfile::tempdir().expect("temp dir");
    let text = std::fs::read_to_string(paper())
        .expect("paper scene")
        .replace("threshold_deg = 95.0", "threshold_deg = 200.0");
    let scene = dir.path().join("bad.toml");
    std::fs::write(
        &scene,
        text.replace(
            "../robots/",
            &format!("{}/../../assets/robots/", env!("CARGO_MANIFEST_DIR")),
        ),
    )
    .expect("write");
    let run = tetherplan().arg("plan").arg(&scene).output().expect("runs");
    assert_eq!(run.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(stderr.contains("balancer.threshold_deg"), "{stderr}");
}

/// A scene whose `[regrasp] costs` is `"torque"` loads and plans a certified plan, and
/// `--costs` overrides a scene's model on `plan`; an unknown name lists every model.
#[test]
fn the_torque_costs_plan_from_the_scene_and_the_command_line() {
    let dir = tempfile::tempdir().expect("temp dir");
    let text = std::fs::read_to_string(paper()).expect("paper scene");
    let commented = "# [regrasp]\n# costs = \"tetherplan\"";
    assert!(
        text.contains(commented),
        "paper.toml's [regrasp] example moved"
    );
    let scene = dir.path().join("torque.toml");
    std::fs::write(
        &scene,
        text.replace(commented, "[regrasp]\ncosts = \"torque\"")
            .replace(
                "../robots/",
                &format!("{}/../../assets/robots/", env!("CARGO_MANIFEST_DIR")),
            ),
    )
    .expect("write");
    let run = tetherplan().arg("plan").arg(&scene).output().expect("runs");
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(
        run.status.success() && stdout.contains("certified: yes"),
        "{stdout}\n{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let run = tetherplan()
        .arg("plan")
        .arg(paper())
        .args(["--costs", "torque"])
        .output()
        .expect("runs");
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    for command in ["plan", "paper"] {
        let mut run = tetherplan();
        run.arg(command);
        if command == "plan" {
            run.arg(paper());
        }
        let run = run.args(["--costs", "fewest"]).output().expect("runs");
        assert_eq!(run.status.code(), Some(2), "{command}");
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert!(
            ["--costs", "fewest", "`tetherplan`", "`wan`", "`torque`"]
                .iter()
                .all(|word| stderr.contains(word)),
            "{command}: {stderr}"
        );
    }
}

#[test]
fn an_unknown_planner_lists_the_valid_ones() {
    let run = tetherplan()
        .arg("plan")
        .arg(paper())
        .args(["--planner", "NoSuchPlanner"])
        .output()
        .expect("runs");
    assert_eq!(run.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(
        stderr.contains("NoSuchPlanner") && stderr.contains("RRTConnect") && stderr.contains("PRM"),
        "{stderr}"
    );
}

#[test]
fn another_planner_drops_the_scene_parameters_it_lacks_and_plans() {
    let dir = tempfile::tempdir().expect("temp dir");
    let csv = dir.path().join("trajectory.csv");
    let run = tetherplan()
        .arg("plan")
        .arg(paper())
        .args(["--planner", "PRM", "--trajectory"])
        .arg(&csv)
        .output()
        .expect("runs");
    let stdout = String::from_utf8_lossy(&run.stdout);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "{stdout}\n{stderr}");
    assert!(
        stderr.contains("`PRM` has no parameter `range`"),
        "{stderr}"
    );
    assert!(stdout.contains("certified: yes"), "{stdout}");
    let text = std::fs::read_to_string(&csv).expect("trajectory written");
    assert!(
        text.starts_with("t,") && text.lines().count() > 10,
        "{text}"
    );
}

#[test]
fn the_handover_orientations_can_be_set_on_the_command_line() {
    // The tool hangs where only the right arm reaches it and the goal is where only the left
    // arm places it (with the scene's four grasps), so a plan needs a handover; at a
    // handover position out of both arms' reach, the failure counts the candidate poses:
    // 42 icosphere axes × the spins given.
    let dir = tempfile::tempdir().expect("temp dir");
    let text = std::fs::read_to_string(paper())
        .expect("paper scene")
        .replace("xyz = [0.38, 0.0, 1.32]", "xyz = [0.36, 0.22, 1.32]")
        .replace("anchor = [0.38, 0.0, 1.85]", "anchor = [0.36, 0.22, 1.85]")
        .replace("xyz = [0.42, 0.12, 1.36]", "xyz = [0.40, -0.30, 1.30]")
        .replace(
            "../robots/",
            &format!("{}/../../assets/robots/", env!("CARGO_MANIFEST_DIR")),
        );
    let scene = dir.path().join("across.toml");
    std::fs::write(&scene, text).expect("write");
    let run = |spins: &str| {
        tetherplan()
            .arg("plan")
            .arg(&scene)
            .args(["--sampled-grasps", "0", "--handover-positions", "3,3,3"])
            .args(["--handover-spins", spins])
            .output()
            .expect("runs")
    };
    let two = run("2");
    let stderr = String::from_utf8_lossy(&two.stderr);
    assert_ne!(two.status.code(), Some(0), "{stderr}");
    assert!(stderr.contains("of 84 handover poses"), "{stderr}");
    let zero = run("0");
    assert_eq!(zero.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&zero.stderr);
    assert!(stderr.contains("--handover-spins"), "{stderr}");
}
