//! `tetherplan bench mbm`: a problem file's typed errors (file and field named), and on a
//! tiny hand-written file (`tests/fixtures/mbm_tiny.json`: a free-space problem, one around a
//! wall, one whose start is inside a sphere) the query on the fetched Panda of
//! `example-robot-data`, reproducible by seed. The robot tests skip without the fetched
//! robots unless `TETHERPLAN_REQUIRE_ROBOTS` is set.

use std::path::{Path, PathBuf};
use std::process::Command;
use tetherplan_cli::bench::mbm::{self, MbmSettings, ProblemFile, PANDA_FILES};
use tetherplan_cli::error::CliError;

fn repo() -> PathBuf {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../..")).to_path_buf()
}

fn fixture() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/mbm_tiny.json")
}

fn fixture_json() -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(fixture()).expect("the fixture")).expect("JSON")
}

/// The fetched Panda's URDF and SRDF, or `None` (the test skips) when they are missing and
/// not required.
fn panda() -> Option<[PathBuf; 2]> {
    let files = PANDA_FILES.map(|f| repo().join("assets/robots/fetched").join(f));
    if files.iter().all(|f| f.is_file()) {
        return Some(files);
    }
    assert!(
        std::env::var_os("TETHERPLAN_REQUIRE_ROBOTS").is_none(),
        "TETHERPLAN_REQUIRE_ROBOTS is set but {} is missing: run scripts/fetch-robots.sh",
        files[0].display()
    );
    eprintln!("skipped: no fetched Panda (run scripts/fetch-robots.sh)");
    None
}

/// The field and message of the error of parsing `json`.
fn parse_error(json: &serde_json::Value) -> (String, String) {
    match ProblemFile::parse(&json.to_string(), Path::new("bad.json")) {
        Err(CliError::Problems {
            file,
            field,
            message,
        }) => {
            assert_eq!(file, Path::new("bad.json"));
            (field, message)
        }
        other => panic!("expected a problem file error, got {other:?}"),
    }
}

#[test]
fn the_fixture_parses_into_its_sets_and_obstacles() {
    let file = ProblemFile::parse(&fixture_json().to_string(), &fixture()).expect("parses");
    let names: Vec<&str> = file.sets.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(names, ["free", "obstacle"]);
    let around = &file.sets[1].problems[0];
    let kinds: Vec<&str> = around
        .obstacles
        .iter()
        .map(|o| o.shape.type_name())
        .collect();
    assert_eq!(kinds, ["sphere", "cylinder", "box"]);
    // The wall: half extents doubled, turned 45° about z.
    let wall = &around.obstacles[2];
    assert_eq!(
        wall.shape,
        tetherplan::scene::Shape::Box {
            size: [0.1, 0.1, 0.6]
        }
    );
    assert!(
        (wall.pose.rpy_deg[2] - 45.0).abs() < 1e-4,
        "{:?}",
        wall.pose
    );
    assert!(matches!(
        file.select(&["cage".to_string()]),
        Err(CliError::Argument { flag: "--sets", .. })
    ));
}

#[test]
fn malformed_problems_are_errors_naming_the_field() {
    let mut negative = fixture_json();
    negative["problems"]["obstacle"][0]["cylinder"][0]["radius"] = (-0.04).into();
    let (field, _) = parse_error(&negative);
    assert_eq!(field, "problems.obstacle[0].cylinder[0].radius");

    let mut short = fixture_json();
    short["problems"]["free"][0]["start"] = serde_json::json!([0.0, 1.0]);
    let (field, message) = parse_error(&short);
    assert_eq!(field, "problems.free[0].start");
    assert!(message.contains("2 values"), "{message}");

    let mut mistyped = fixture_json();
    mistyped["problems"]["obstacle"][0]["box"][0]["half_extents"] = "wide".into();
    let (field, _) = parse_error(&mistyped);
    assert_eq!(field, "problems.obstacle[0].box[0].half_extents");

    let mut no_goals = fixture_json();
    no_goals["problems"]["free"][0]["goals"] = serde_json::json!([]);
    assert_eq!(parse_error(&no_goals).0, "problems.free[0].goals");

    let mut turned = fixture_json();
    turned["problems"]["obstacle"][0]["box"][0]["orientation_quat_xyzw"] =
        serde_json::json!([0.0, 0.0, 0.0, 2.0]);
    assert_eq!(
        parse_error(&turned).0,
        "problems.obstacle[0].box[0].orientation_quat_xyzw"
    );

    let mut other_robot = fixture_json();
    other_robot["robot"] = "ur5".into();
    assert_eq!(parse_error(&other_robot).0, "robot");
}

#[test]
fn the_cli_names_the_file_and_field_of_a_malformed_problem_and_exits_2() {
    let dir = tempfile::tempdir().expect("temp dir");
    let bad = dir.path().join("bad.json");
    let mut json = fixture_json();
    json["problems"]["obstacle"][1]["sphere"][0]
        .as_object_mut()
        .expect("a sphere")
        .remove("radius");
    std::fs::write(&bad, json.to_string()).expect("written");
    let missing = dir.path().join("missing.json");
    for (file, expected) in [
        (
            &bad,
            "`problems.obstacle[1].sphere[0]`: missing field `radius`",
        ),
        (&missing, "missing.json"),
    ] {
        let run = Command::new(env!("CARGO_BIN_EXE_tetherplan"))
            .args(["bench", "mbm"])
            .arg(file)
            .output()
            .expect("runs");
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert_eq!(run.status.code(), Some(2), "{stderr}");
        assert!(stderr.contains(expected), "{stderr}");
        assert!(stderr.contains(&file.display().to_string()), "{stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
}

#[test]
fn the_tiny_suite_is_solved_around_the_wall_and_reproducible() {
    let Some([urdf, srdf]) = panda() else { return };
    let world = mbm::panda_world(&urdf, &srdf).expect("the Panda loads");
    let fingers = world.arm(mbm::PANDA_ARM).expect("the arm").fingers();
    let home = world.home_configuration();
    // The finger joint and the one that mimics it.
    let open = fingers.expect("the fingers").open.clone();
    assert_eq!(open, [mbm::PANDA_FINGERS_OPEN; 2]);
    let names = world.joint_names();
    let finger = |name: &str| home[names.iter().position(|n| n == name).expect(name)];
    assert_eq!(finger("panda_finger_joint1"), mbm::PANDA_FINGERS_OPEN);
    assert_eq!(finger("panda_finger_joint2"), mbm::PANDA_FINGERS_OPEN);
    let file = ProblemFile::load(&fixture()).expect("the fixture loads");
    let sets = file.select(&[]).expect("every set");
    let settings = MbmSettings::default();
    let mut reported = Vec::new();
    let runs = mbm::run(&world, &file, &sets, &settings, |set, runs| {
        reported.push((set.name.clone(), runs.len()))
    })
    .expect("runs");
    assert_eq!(
        reported,
        [("free".to_string(), 1), ("obstacle".to_string(), 2)]
    );
    let [free, around, inside] = runs.as_slice() else {
        panic!("{runs:?}")
    };
    // Free space: the straight motion.
    assert!(free.invalid.is_none() && free.solved, "{free:?}");
    assert_eq!(free.waypoints, 2);
    // The wall blocks the straight motion: RRTConnect goes around it.
    assert!(around.invalid.is_none() && around.solved, "{around:?}");
    assert!(around.waypoints > 2, "{around:?}");
    assert!(around.time_s > 0.0);
    // The start is inside the sphere: invalid, not planned.
    let why = inside.invalid.as_deref().expect("invalid");
    assert!(
        why.starts_with("start:") && why.contains("on_the_hand"),
        "{why}"
    );
    assert!(!inside.solved);
    let summaries: Vec<_> = sets
        .iter()
        .map(|s| {
            let runs: Vec<_> = runs.iter().filter(|r| r.set == s.name).cloned().collect();
            mbm::summarize(&s.name, &runs)
        })
        .collect();
    assert_eq!(
        (
            summaries[1].problems,
            summaries[1].valid,
            summaries[1].solved
        ),
        (2, 1, 1)
    );
    assert_eq!(summaries[1].median_s, Some(around.time_s));

    // Without the wall the same problem takes the straight motion.
    let mut open = file.clone();
    open.sets[1].problems[0]
        .obstacles
        .retain(|o| o.name != "wall");
    let open_sets = open.select(&["obstacle".to_string()]).expect("the set");
    let open_runs = mbm::run(&world, &open, &open_sets, &settings, |_, _| {}).expect("runs");
    assert_eq!(open_runs[0].waypoints, 2, "{:?}", open_runs[0]);

    // Seeded per problem: the same run again gives the same paths.
    let again = mbm::run(&world, &file, &sets, &settings, |_, _| {}).expect("runs");
    let outline = |runs: &[mbm::ProblemRun]| -> Vec<(u64, usize, Option<String>)> {
        runs.iter()
            .map(|r| (r.seed, r.waypoints, r.invalid.clone()))
            .collect()
    };
    assert_eq!(outline(&runs), outline(&again));
    assert_ne!(free.seed, around.seed);

    // A file whose joints are not the arm's, in its order, is refused naming `joints`.
    let mut swapped = file.clone();
    swapped.joints.swap(0, 1);
    match mbm::run(&world, &swapped, &sets, &settings, |_, _| {}) {
        Err(CliError::Problems { field, .. }) => assert_eq!(field, "joints"),
        other => panic!("expected a problem file error, got {other:?}"),
    }
}

#[test]
fn the_cli_prints_a_line_per_set() {
    let Some([urdf, srdf]) = panda() else { return };
    let run = Command::new(env!("CARGO_BIN_EXE_tetherplan"))
        .args(["bench", "mbm"])
        .arg(fixture())
        .arg("--urdf")
        .arg(&urdf)
        .arg("--srdf")
        .arg(&srdf)
        .args(["--sets", "obstacle"])
        .output()
        .expect("runs");
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(
        run.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let row = stdout
        .lines()
        .find(|l| l.starts_with("obstacle"))
        .unwrap_or_else(|| panic!("{stdout}"));
    let cells: Vec<&str> = row.split_whitespace().collect();
    assert_eq!(cells[1..4], ["2", "1", "1"], "{row}");
    assert!(!stdout.lines().any(|l| l.starts_with("free")), "{stdout}");
}
