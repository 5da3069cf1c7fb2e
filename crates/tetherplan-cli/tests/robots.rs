//! The public test robots that `scripts/fetch-robots.sh` fetches and composes (the dual
//! Panda and Baxter from PyPI's `example-robot-data`), and the scenes it writes for them.
//!
//! Without the fetched robots these tests skip with a note, unless
//! `TETHERPLAN_REQUIRE_ROBOTS` is set (`.ci/run` sets it, and `scripts/bootstrap.sh` fetches
//! them): then they fail.

use std::path::{Path, PathBuf};
use tetherplan::collision::{Acm, AllowReason};
use tetherplan::robot::urdf::load_urdf;
use tetherplan::robot::JointKind;

fn repo() -> PathBuf {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../..")).to_path_buf()
}

/// The fetched robots' folder (`assets/robots/fetched`), or `None` (the test skips) when
/// they are missing and not required.
fn fetched() -> Option<PathBuf> {
    let dir = repo().join("assets/robots/fetched");
    if dir.join("dual_panda/dual_panda.srdf").is_file() && dir.join("baxter/baxter.urdf").is_file()
    {
        return Some(dir);
    }
    assert!(
        std::env::var_os("TETHERPLAN_REQUIRE_ROBOTS").is_none(),
        "TETHERPLAN_REQUIRE_ROBOTS is set but the fetched robots are missing in {}: run \
         scripts/fetch-robots.sh",
        dir.display()
    );
    eprintln!(
        "skipped: no fetched robots in {} (run scripts/fetch-robots.sh; set \
         TETHERPLAN_REQUIRE_ROBOTS=1 to make this a failure)",
        dir.display()
    );
    None
}

/// Each fetched scene's URDF and SRDF load: every SRDF pair names links of the robot, every
/// group is a chain of 7 movable joints from its base link to its TCP, with a home value each.
#[test]
fn the_fetched_scenes_robots_and_srdfs_load() {
    let Some(_) = fetched() else { return };
    for name in ["dual_panda", "baxter", "baxter_handover"] {
        let path = repo().join(format!("assets/scenes/{name}.toml"));
        let config = tetherplan::scene::load_scene(&path).expect("the scene file reads");
        let robot = load_urdf(&config.robot.urdf).expect("the URDF loads");
        let srdf = config.robot.srdf.as_ref().expect("an SRDF");
        let acm = Acm::from_srdf_file(&robot, srdf).expect("the SRDF's pairs name links");
        assert!(acm.allowed_pairs().count() > 30, "{name}: few SRDF pairs");
        assert_eq!(config.robot.groups.len(), 2, "{name}");
        for group in &config.robot.groups {
            let base = robot.link_index(&group.base_link).expect("base link");
            let tip = robot.link_index(&group.tip_link).expect("tip link");
            let movable = robot
                .path_joints(base, tip)
                .expect("a chain")
                .into_iter()
                .filter(|&j| robot.joints()[j].kind != JointKind::Fixed)
                .count();
            assert_eq!(movable, 7, "{name}: {}", group.name);
            assert_eq!(group.home_deg.len(), 7, "{name}: {}", group.name);
        }
    }
}

/// The dual Panda's SRDF holds each arm's pairs of `panda.srdf`, prefixed, and disables no
/// pair between the two hands (they meet at every handover); its sampled pairs between the
/// arms are `Never` pairs.
#[test]
fn the_dual_panda_srdf_has_each_arms_pairs_and_checks_the_hands() {
    let Some(dir) = fetched() else { return };
    let robot = load_urdf(&dir.join("dual_panda/dual_panda.urdf")).expect("loads");
    let acm = Acm::from_srdf_file(&robot, dir.join("dual_panda/dual_panda.srdf")).expect("loads");
    let panda = Acm::from_srdf_file(
        &load_urdf(&dir.join("example-robot-data/robots/panda_description/urdf/panda.urdf"))
            .expect("panda loads"),
        dir.join("example-robot-data/robots/panda_description/srdf/panda.srdf"),
    )
    .expect("panda.srdf loads");
    let panda_robot =
        load_urdf(&dir.join("example-robot-data/robots/panda_description/urdf/panda.urdf"))
            .expect("panda loads");
    let name = |i: usize| robot.links()[i].name.clone();
    let index = |n: String| robot.link_index(&n).expect("prefixed link exists");
    let mut per_arm = 0;
    for (a, b, reason) in panda.allowed_pairs() {
        for prefix in ["left_", "right_"] {
            let (pa, pb) = (
                index(format!("{prefix}{}", panda_robot.links()[a].name)),
                index(format!("{prefix}{}", panda_robot.links()[b].name)),
            );
            assert_eq!(acm.reason(pa, pb), Some(reason));
            per_arm += 1;
        }
    }
    assert!(per_arm >= 60, "{per_arm} per-arm pairs");
    let hand = |n: &str| {
        ["hand", "finger", "link7", "link6"]
            .iter()
            .any(|h| n.contains(h))
    };
    for (a, b, reason) in acm.allowed_pairs() {
        let (na, nb) = (name(a), name(b));
        if na.starts_with("left_") && nb.starts_with("right_")
            || na.starts_with("right_") && nb.starts_with("left_")
        {
            assert_eq!(reason, AllowReason::Never, "{na} {nb}");
            assert!(!(hand(&na) && hand(&nb)), "{na} and {nb} are never checked");
        }
    }
}

/// The committed scenes are exactly what `scripts/compose_robots.py` writes.
#[test]
fn the_scenes_are_what_the_compose_script_writes() {
    let Some(dir) = fetched() else { return };
    let out = tempfile::tempdir().expect("temp dir");
    let scenes = out.path().join("scenes");
    std::fs::create_dir_all(&scenes).expect("mkdir");
    let run = std::process::Command::new("python3")
        .arg(repo().join("scripts/compose_robots.py"))
        .arg(dir.join("example-robot-data"))
        .arg(out.path())
        .arg(&scenes)
        .output()
        .expect("python3 runs");
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    for name in ["dual_panda", "baxter", "baxter_handover"] {
        let written =
            std::fs::read_to_string(scenes.join(format!("{name}.toml"))).expect("written");
        let committed = std::fs::read_to_string(repo().join(format!("assets/scenes/{name}.toml")))
            .expect("committed");
        assert_eq!(
            written, committed,
            "{name}.toml differs from the script's output"
        );
    }
    let composed =
        std::fs::read_to_string(out.path().join("dual_panda/dual_panda.urdf")).expect("composed");
    let fetched = std::fs::read_to_string(dir.join("dual_panda/dual_panda.urdf")).expect("fetched");
    assert_eq!(
        composed, fetched,
        "the fetched dual Panda is not the script's"
    );
}

/// `tetherplan plan` on Baxter as shipped: `baxter_handover.toml` gives a certified plan in
/// which the right arm hands the tool over to the left (both arms carry it), `baxter.toml`
/// one in which a single arm picks and places it. Each arm that carries the tool closes its
/// gripper once and opens it once (the plan's events).
#[test]
fn baxter_plans_certified_with_and_without_a_handover() {
    let Some(_) = fetched() else { return };
    for (name, handover) in [("baxter", false), ("baxter_handover", true)] {
        let out = tempfile::tempdir().expect("temp dir");
        let json = out.path().join("plan.json");
        let run = std::process::Command::new(env!("CARGO_BIN_EXE_tetherplan"))
            .arg("plan")
            .arg(repo().join(format!("assets/scenes/{name}.toml")))
            .arg("--out")
            .arg(&json)
            .output()
            .expect("tetherplan runs");
        let text = String::from_utf8_lossy(&run.stdout);
        assert_eq!(
            run.status.code(),
            Some(0),
            "{name}:\n{text}\n{}",
            String::from_utf8_lossy(&run.stderr)
        );
        assert!(text.contains("certified: yes"), "{name}:\n{text}");
        let plan: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&json).expect("plan written"))
                .expect("plan JSON");
        assert_eq!(plan["certified"], true, "{name}");
        let segments = plan["segments"].as_array().expect("segments");
        let mut carriers: Vec<&str> = segments
            .iter()
            .filter(|s| s["kind"] == "transfer")
            .filter_map(|s| s["arm"].as_str())
            .collect();
        carriers.dedup();
        let expected: &[&str] = if handover {
            &["right_arm", "left_arm"]
        } else {
            &[carriers.first().copied().unwrap_or("none")]
        };
        assert_eq!(carriers, expected, "{name}: the arms that carry the tool");
        let events = plan["events"].as_array().expect("events");
        for arm in &carriers {
            let kinds: Vec<&str> = events
                .iter()
                .filter(|e| e["arm"] == *arm)
                .filter_map(|e| e["kind"].as_str())
                .collect();
            assert_eq!(kinds, ["close", "open"], "{name}: {arm}'s gripper");
        }
    }
}

/// The dual Panda scene with its goal changed by `edit` (its robot paths made absolute), in
/// `dir`.
fn dual_panda_variant(dir: &Path, name: &str, edit: impl Fn(&str) -> String) -> PathBuf {
    let text = std::fs::read_to_string(repo().join("assets/scenes/dual_panda.toml"))
        .expect("the scene reads");
    let fetched = repo().join("assets/robots/fetched");
    let text = edit(&text).replace("../robots/fetched", &fetched.to_string_lossy());
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).expect("written");
    path
}

/// `tetherplan plan` on the dual Panda answers fast, with exit 2 and the cause, where no plan
/// exists: a goal 1.5 m above the scene's, out of both arms' reach, and the scene's goal
/// (which the left arm reaches) boxed in by six 1 cm walls, 0.40 m apart, around it; each
/// names its cause per arm and grasp (out of reach, or the wall a link hits). The
/// bound is a guard against a search that runs for minutes (the release build answers in
/// about 1 s), scaled by `TETHERPLAN_TEST_TIME_SCALE`.
#[test]
fn dual_panda_goals_out_of_reach_or_boxed_in_answer_fast_with_the_cause() {
    let Some(_) = fetched() else { return };
    let dir = tempfile::tempdir().expect("temp dir");
    let goal = "[task.goal]\nxyz = [0.45, 0.70, 1.10]";
    let far = dual_panda_variant(dir.path(), "far", |text| {
        assert!(text.contains(goal), "the scene's goal moved");
        text.replace(goal, "[task.goal]\nxyz = [0.45, 0.70, 2.60]")
    });
    let boxed = dual_panda_variant(dir.path(), "boxed", |text| {
        let mut walls = String::new();
        for axis in 0..3 {
            for side in [-1.0, 1.0] {
                let mut size = [0.42; 3];
                size[axis] = 0.01;
                let mut centre = [0.45, 0.70, 1.10];
                centre[axis] += side * 0.205;
                walls.push_str(&format!(
                    "[[environment]]\nname = \"wall_{axis}_{side}\"\ntype = \"box\"\n\
                     size = {size:?}\npose = {{ xyz = {centre:?} }}\n\n"
                ));
            }
        }
        text.replacen("[task]\n", &format!("{walls}[task]\n"), 1)
    });
    let scale: f64 = std::env::var("TETHERPLAN_TEST_TIME_SCALE")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1.0);
    let cases = [
        (
            "out of reach",
            far,
            "left_arm: 32 grasps: no IK (the pose is out of the arm's reach)",
        ),
        ("boxed in", boxed, "hits wall_"),
    ];
    for (name, scene, cause) in cases {
        let started = std::time::Instant::now();
        let run = std::process::Command::new(env!("CARGO_BIN_EXE_tetherplan"))
            .arg("plan")
            .arg(&scene)
            .output()
            .expect("tetherplan runs");
        let took = started.elapsed().as_secs_f64();
        let err = String::from_utf8_lossy(&run.stderr);
        assert_eq!(run.status.code(), Some(2), "{name}: {err}");
        assert!(
            err.contains("no plan: no arm has an IK branch at the goal") && err.contains(cause),
            "{name}: {err}"
        );
        eprintln!("{name}: exit 2 in {took:.2} s: {err}");
        assert!(took <= 10.0 * scale, "{name}: {took:.1} s");
    }
}
