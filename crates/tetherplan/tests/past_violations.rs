//! The violations that earlier soak runs found, kept as the segments themselves: each file of
//! `tests/fixtures/soak_violations/` holds the stretch of one violating segment around the
//! contact, as the code of that time planned it (its joint waypoints at full precision), the
//! random task's changes to the bundled scene, and what the soak found. Today's certifier must
//! refuse every one of them, for the contact that was found; replaying the soak's seeds
//! instead would only show that today's planner no longer plans those paths.

mod support;

use serde::Deserialize;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use tetherplan::math::{Iso3, Vec3};
use tetherplan::motion::certify::{certify_motion, CertifySettings, ProofBounds};
use tetherplan::motion::description::{Motion, ToolState};
use tetherplan::plan::{Certificate, CheckKind};
use tetherplan::scene::Scene;
use tetherplan::world::World;

/// One past violation, as stored.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PastViolation {
    /// The commit whose code planned the segment, and the soak command that found it.
    found_at: String,
    /// What that soak reported.
    reported: String,
    /// Which check of that time found it.
    found_by: String,
    /// The bundled scene the task changed (relative to the repository root).
    scene: String,
    /// What the random task generator changed in that scene.
    task: TaskChanges,
    /// The violating segment.
    segment: ViolatingSegment,
    /// What today's certifier must refuse it for.
    expected: Expected,
}

/// The random task's changes to the scene.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct TaskChanges {
    /// The balancer's anchor (world, m), above where the tool hangs.
    anchor: [f64; 3],
    /// Where the tool hangs at the start.
    #[serde(with = "tetherplan::math::pose_json")]
    tool_start: Iso3,
    /// Where the tool is to be placed.
    #[serde(with = "tetherplan::math::pose_json")]
    goal: Iso3,
    /// The planner's seed of that task (for the record: the certifier does not plan).
    planner_seed: u64,
}

/// The segment that touched.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ViolatingSegment {
    /// Its index in that plan.
    index: usize,
    /// Its name in that plan.
    name: String,
    /// The arm that moves.
    arm: String,
    /// Where the tool is: resting at a pose, or held by an arm with a grasp.
    tool: ToolState,
    /// Whether the tool had been grasped at or before this segment.
    tool_was_grasped: bool,
    /// The robot's joint names, the order of every waypoint.
    joint_names: Vec<String>,
    /// How many waypoints the whole segment had.
    waypoint_count: usize,
    /// The index in the whole segment of the first waypoint kept.
    first_waypoint: usize,
    /// The robot's configurations around the contact, in order: the whole segment's from
    /// [`ViolatingSegment::first_waypoint`] on.
    waypoints: Vec<Vec<f64>>,
}

/// The refusal a fixture expects.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Expected {
    /// The check that fails.
    check: CheckKind,
    /// The two bodies (links, the tool, an obstacle) whose contact was found, in any order.
    touching: [String; 2],
    /// Where along the whole segment (in waypoints) the soak found the contact; the refusal
    /// must lie within one waypoint of it.
    near_waypoint: f64,
}

fn fixtures_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/soak_violations")
}

fn load(name: &str) -> PastViolation {
    let path = fixtures_dir().join(format!("{name}.json"));
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("reading {}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The bundled scene's world with the task's changes that the certifier sees: the anchor.
/// Checks that the fixture fits that world: the same joints, and a resting tool where the
/// task put it.
fn world_of(past: &PastViolation) -> World {
    let root = support::repo_root();
    let scene = Scene::load(&root.join(&past.scene)).expect("the bundled scene");
    let mut world = scene.world.clone();
    let [x, y, z] = past.task.anchor;
    world = world
        .clone()
        .with_anchor(Vec3::new(x, y, z))
        .expect("a valid anchor");
    assert_eq!(
        world.joint_names(),
        past.segment.joint_names,
        "{}",
        past.found_at
    );
    assert!(
        world.arm(&past.segment.arm).is_ok(),
        "{}: no arm {}",
        past.found_at,
        past.segment.arm
    );
    match &past.segment.tool {
        ToolState::Resting { pose } => assert!(
            [past.task.tool_start, past.task.goal]
                .iter()
                .any(|p| (p.to_homogeneous() - pose.to_homogeneous()).abs().max() < 1e-12),
            "{}: the tool rests neither at the start nor at the goal",
            past.found_at
        ),
        ToolState::Held { arm, .. } => {
            assert!(world.arm(arm).is_ok(), "{}: no arm {arm}", past.found_at);
            assert!(past.segment.tool_was_grasped, "{}", past.found_at);
        }
        ToolState::Absent => panic!("{}: the soak's tasks always have the tool", past.found_at),
    }
    world
}

/// Today's certificate of the fixture's segment, at the bundled scene's joint step, with
/// `bounds`.
fn certify(past: &PastViolation, world: &World, bounds: ProofBounds) -> Certificate {
    let motion = Motion {
        waypoints: &past.segment.waypoints,
        blends: &[],
        tool: &past.segment.tool,
        tool_was_grasped: past.segment.tool_was_grasped,
        gripping: None,
    };
    let settings = CertifySettings {
        bounds,
        ..CertifySettings::default()
    };
    certify_motion(world, past.segment.index, &motion, &settings)
}

/// Asserts that today's certifier refuses each named fixture for its expected contact.
fn each_refused(names: &[&str]) {
    assert!(!names.is_empty());
    for name in names {
        let past = load(name);
        let world = world_of(&past);
        let kept =
            past.segment.first_waypoint..past.segment.first_waypoint + past.segment.waypoints.len();
        assert!(
            kept.len() >= 2 && kept.end <= past.segment.waypoint_count,
            "{name}: waypoints {kept:?} of {}",
            past.segment.waypoint_count
        );
        let certificate = certify(&past, &world, ProofBounds::default());
        // The certifier with its balls alone (before its capsule bounds) decides the same.
        assert_eq!(
            certify(&past, &world, ProofBounds::Balls),
            Certificate {
                states_checked: certificate.states_checked,
                ..certificate.clone()
            },
            "{name}: the certifiers disagree"
        );
        let context = format!(
            "{name} ({}, planner seed {}; segment {} `{}`; then {}: {})",
            past.found_at,
            past.task.planner_seed,
            past.segment.index,
            past.segment.name,
            past.found_by,
            past.reported
        );
        assert!(
            !certificate.certified,
            "{context}: today's certifier passed it"
        );
        let failure = certificate
            .failure
            .unwrap_or_else(|| panic!("{context}: refused without a failure"));
        assert_eq!(failure.check, past.expected.check, "{context}: {failure:?}");
        assert_eq!(failure.segment, past.segment.index, "{context}");
        for body in &past.expected.touching {
            assert!(
                failure.detail.contains(body.as_str()),
                "{context}: the refusal does not name {body}: {failure:?}"
            );
        }
        let at = past.segment.first_waypoint as f64 + failure.waypoint;
        assert!(
            (at - past.expected.near_waypoint).abs() <= 1.0,
            "{context}: refused at waypoint {at}, found at {}: {failure:?}",
            past.expected.near_waypoint
        );
        println!(
            "{name}: {:?} at waypoint {at:.4}: {}",
            failure.check, failure.detail
        );
    }
}

const FINGERS_AFTER_HANDOVER: &[&str] = &["seed_3022", "seed_8963"];
const GRAZING_BEFORE_MARGIN: &[&str] = &["seed_47", "seed_308"];

/// Found at 0fbe313 (the certificate sampled states 0.5° apart and proved nothing between
/// them): right after a handover the giver's fingers touched the receiver's as the giver
/// returned home, between two states that the certificate passed.
#[test]
fn the_fingers_that_touched_after_a_handover_are_refused() {
    each_refused(FINGERS_AFTER_HANDOVER);
}

/// Found before the planning margin (c57c744): grazing contacts with the table between two
/// states 0.5° apart.
#[test]
fn the_grazing_contacts_with_the_table_are_refused() {
    each_refused(GRAZING_BEFORE_MARGIN);
}

/// Every stored fixture is one of the tests' above, so none is left unchecked.
#[test]
fn every_fixture_is_checked() {
    let stored: BTreeSet<String> = std::fs::read_dir(fixtures_dir())
        .expect("the fixtures directory")
        .map(|entry| {
            let path = entry.expect("a directory entry").path();
            assert_eq!(path.extension().and_then(|e| e.to_str()), Some("json"));
            path.file_stem()
                .and_then(|s| s.to_str())
                .expect("a file name")
                .to_string()
        })
        .collect();
    let checked: BTreeSet<String> = [FINGERS_AFTER_HANDOVER, GRAZING_BEFORE_MARGIN]
        .concat()
        .iter()
        .map(|s| s.to_string())
        .collect();
    assert_eq!(stored, checked);
}
