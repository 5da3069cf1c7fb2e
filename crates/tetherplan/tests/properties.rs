//! Properties, checked on random inputs with proptest: the UR3 arms' FK/IK round trip, the
//! bending angle θ, the independent certifier against the planner's checker, and the scene
//! validator against mutated scene files.
//!
//! Plans with the OMPL bridge: built with the `ompl` feature (the default).
#![cfg(feature = "ompl")]

mod support;

use nalgebra::Vector6;
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use std::f64::consts::{PI, TAU};
use std::path::PathBuf;
use std::sync::LazyLock;
use tetherplan::math::{Iso3, UnitQuat, Vec3};
use tetherplan::motion::certify::{certify_motion, certify_sequence, CertifySettings};
use tetherplan::motion::checker::{ArmChecker, CableRule, Carry, MotionSpec};
use tetherplan::plan::{Plan, SegmentKind, ToolState};
use tetherplan::robot::chain::Chain;
use tetherplan::robot::ik::{self, Ik, IkKind};
use tetherplan::scene::{parse_scene, Scene};
use tetherplan::task::single_arm;
use tetherplan::tether::{ReferenceDirection, Tether};
use tetherplan::world::World;
use tetherplan::Error;

fn asset(path: &str) -> PathBuf {
    support::repo_root().join("assets").join(path)
}

// ---------------------------------------------------------------------------------------
// (a) FK/IK round trip.

/// Both arms of the bundled dual UR3, each with its closed-form IK.
static ARMS: LazyLock<Vec<(Chain, Ik)>> = LazyLock::new(|| {
    let robot =
        tetherplan::robot::urdf::load_urdf(&asset("robots/ur3_dual.urdf")).expect("bundled URDF");
    ["left", "right"]
        .iter()
        .map(|side| {
            let chain = Chain::new(
                &robot,
                &format!("{side}_arm"),
                &format!("{side}_base_link"),
                &format!("{side}_tcp"),
            )
            .expect("arm chain");
            let ik = ik::for_chain(&chain, IkKind::Ur).expect("UR IK");
            (chain, ik)
        })
        .collect()
});

/// Smallest singular value of the chain's Jacobian at `q`.
fn manipulability(chain: &Chain, q: &[f64]) -> f64 {
    let j = chain.jacobian(q);
    let jjt = &j * j.transpose();
    jjt.symmetric_eigenvalues().min().max(0.0).sqrt()
}

/// Largest joint difference of `a` and `b` modulo 2π.
fn angular_distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| {
            let d = (x - y).rem_euclid(TAU);
            d.min(TAU - d)
        })
        .fold(0.0, f64::max)
}

/// Largest entry-wise difference of two poses (translation and rotation matrix).
fn pose_error(a: &Iso3, b: &Iso3) -> f64 {
    let dt = (a.translation.vector - b.translation.vector).amax();
    let dr = (a.rotation.to_rotation_matrix().matrix() - b.rotation.to_rotation_matrix().matrix())
        .amax();
    dt.max(dr)
}

/// An arm and a configuration within the joint limits (±2π) away from singularities.
fn arm_configuration() -> impl Strategy<Value = (usize, Vec<f64>)> {
    (0..2usize, prop::collection::vec(-TAU + 1e-3..TAU - 1e-3, 6))
        .prop_filter("away from singularities", |(arm, q)| {
            manipulability(&ARMS[*arm].0, q) > 1e-2
        })
}

proptest! {
    #![proptest_config(Config::with_cases(512))]

    #[test]
    fn ik_reproduces_the_pose_and_finds_q((arm, q) in arm_configuration()) {
        let (chain, ik) = &ARMS[arm];
        let target = chain.fk(&q);
        let solutions = ik.solve_all(&target, &q).expect("six values");
        prop_assert!(!solutions.is_empty());
        for s in &solutions {
            prop_assert!(chain.within_limits(s), "{s:?} outside the limits");
            let error = pose_error(&chain.fk(s), &target);
            prop_assert!(error < 1e-9, "solution {s:?} misses the pose by {error:e}");
        }
        let nearest = solutions
            .iter()
            .map(|s| angular_distance(s, &q))
            .fold(f64::INFINITY, f64::min);
        prop_assert!(nearest < 1e-7, "q is not among the solutions (nearest {nearest:e})");
    }
}

// ---------------------------------------------------------------------------------------
// (b) θ.

fn vector(range: f64) -> impl Strategy<Value = Vec3> {
    prop::array::uniform3(-range..range).prop_map(Vec3::from)
}

fn rotation() -> impl Strategy<Value = UnitQuat> {
    vector(PI).prop_map(UnitQuat::from_scaled_axis)
}

fn pose() -> impl Strategy<Value = Iso3> {
    (vector(2.0), rotation()).prop_map(|(t, r)| Iso3::from_parts(t.into(), r))
}

/// A connection point `t_b` of length at least 1 mm.
fn connection_point() -> impl Strategy<Value = Vec3> {
    vector(0.5).prop_filter("not degenerate", |v| v.norm() > 1e-3)
}

fn tether(reference: ReferenceDirection, connection_point: Vec3, threshold: f64) -> Tether {
    Tether {
        anchor: Vec3::new(0.38, 0.0, 1.85),
        connection_point,
        reference,
        threshold,
        tension: 3.0,
        cable_radius: 0.004,
        grasp_clearance: 0.04,
    }
}

fn reference() -> impl Strategy<Value = ReferenceDirection> {
    prop_oneof![
        Just(ReferenceDirection::WorldZ),
        Just(ReferenceDirection::Cable)
    ]
}

/// θ near 0 or π comes from `acos` of a cosine near ±1, which is only good to about 1e-8.
const THETA_TOL: f64 = 1e-7;

proptest! {
    #![proptest_config(Config::with_cases(1024))]

    #[test]
    fn theta_is_an_angle_and_within_threshold_agrees(
        reference in reference(),
        t_b in connection_point(),
        threshold in 1e-6..=PI,
        pose in pose(),
    ) {
        let tether = tether(reference, t_b, threshold);
        let theta = tether.theta(&pose);
        prop_assert!((0.0..=PI).contains(&theta), "θ = {theta}");
        prop_assume!((theta - threshold).abs() > 1e-9);
        prop_assert_eq!(tether.within_threshold(&pose), theta <= threshold);
    }

    #[test]
    fn theta_ignores_spin_about_the_connection_vector_and_translation(
        t_b in connection_point(),
        pose in pose(),
        spin in -PI..PI,
        shift in vector(2.0),
    ) {
        let tether = tether(ReferenceDirection::WorldZ, t_b, 1.0);
        let theta = tether.theta(&pose);
        let b = tether.connection_vector(&pose);
        // Spin about b's own axis through the connection point, in the world frame.
        let c = tether.connection_world(&pose);
        let spun = Iso3::rotation_wrt_point(UnitQuat::from_scaled_axis(b.normalize() * spin), c.into())
            * pose;
        prop_assert!((tether.connection_vector(&spun) - b).norm() < 1e-12);
        prop_assert!((tether.theta(&spun) - theta).abs() < THETA_TOL);
        // The same spin in the tool frame, about t_b.
        let spun_in_tool = pose * UnitQuat::from_scaled_axis(t_b.normalize() * spin);
        prop_assert!((tether.theta(&spun_in_tool) - theta).abs() < THETA_TOL);
        let moved = Iso3::from_parts(shift.into(), UnitQuat::identity()) * pose;
        prop_assert!((tether.theta(&moved) - theta).abs() < THETA_TOL);
    }

    #[test]
    fn cable_theta_ignores_moving_anchor_and_tool_together(
        t_b in connection_point(),
        pose in pose(),
        shift in vector(2.0),
    ) {
        let tether = tether(ReferenceDirection::Cable, t_b, 1.0);
        let theta = tether.theta(&pose);
        let moved_tether = Tether { anchor: tether.anchor + shift, ..tether.clone() };
        let moved = Iso3::from_parts(shift.into(), UnitQuat::identity()) * pose;
        prop_assert!((moved_tether.theta(&moved) - theta).abs() < THETA_TOL);
    }
}

// ---------------------------------------------------------------------------------------
// (c) The certifier against the planner's checker, on a certified plan of the paper scene.

static PAPER_PLAN: LazyLock<(Scene, Plan)> = LazyLock::new(|| {
    let scene = Scene::load(&asset("scenes/paper.toml")).expect("paper scene");
    let plan = single_arm::plan(&scene.world, &scene.task, &scene.settings).expect("plans");
    assert!(plan.certified(), "{:?}", plan.failure());
    (scene, plan)
});

/// Index of the first transfer: segments before it come before the grasp.
fn first_transfer(plan: &Plan) -> usize {
    plan.segments
        .iter()
        .position(|s| s.kind == SegmentKind::Transfer)
        .expect("a transfer")
}

/// The planner's checker of segment `index` of the (constrained) plan.
fn planner_checker<'w>(world: &'w World, plan: &Plan, index: usize) -> ArmChecker<'w> {
    let segment = &plan.segments[index];
    let group = world.arm(&segment.arm).expect("group");
    let carry = match &segment.tool {
        ToolState::Resting { pose } => Carry::Resting(*pose),
        ToolState::Held { grasp, .. } => Carry::Held(*grasp),
        ToolState::Absent => Carry::Absent,
    };
    let cable = if index < first_transfer(plan) {
        CableRule::Whole
    } else {
        CableRule::AfterGrasp
    };
    let spec = MotionSpec {
        carry,
        cable,
        check_theta: true,
    };
    ArmChecker::new(world, group, &segment.waypoints[0], spec).expect("checker")
}

/// A runner outside the `proptest!` macro (no source file to persist failures next to).
fn runner_config(cases: u32) -> Config {
    Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    }
}

#[test]
fn certified_plan_stays_certified_with_a_finer_joint_step() {
    let (scene, plan) = &*PAPER_PLAN;
    let coarse_states: usize = plan
        .segments
        .iter()
        .map(|s| s.certificate.states_checked)
        .sum();
    let mut runner = TestRunner::new(runner_config(6));
    runner
        .run(&(0.05f64..0.5), |step_deg| {
            let settings = CertifySettings {
                max_joint_step: step_deg.to_radians(),
                ..CertifySettings::default()
            };
            let certificates = certify_sequence(&scene.world, &plan.motions(), &settings);
            for (i, c) in certificates.iter().enumerate() {
                prop_assert!(c.certified, "segment {i} at {step_deg}°: {:?}", c.failure);
            }
            let states: usize = certificates.iter().map(|c| c.states_checked).sum();
            // Never fewer states: a step just below the plan's 0.5° can give each of a few
            // long straight segments the same number of sub-steps.
            prop_assert!(states >= coarse_states, "{states} states at {step_deg}°");
            Ok(())
        })
        .expect("finer re-check certifies");
}

#[test]
fn certifier_fails_every_waypoint_the_planners_checker_rejects() {
    let (scene, plan) = &*PAPER_PLAN;
    let settings = CertifySettings {
        max_joint_step: scene.settings.certify.max_joint_step,
        ..CertifySettings::default()
    };
    let grasp_index = first_transfer(plan);
    // The planner's checker keeps a margin from the static scene that the certifier does
    // not; without it, the two judge the same geometry.
    let exact = scene
        .world
        .clone()
        .with_planning_margin(0.0)
        .expect("margin 0");
    let checkers: Vec<ArmChecker> = (0..plan.segments.len())
        .map(|i| planner_checker(&exact, plan, i))
        .collect();
    // The unperturbed plan passes both.
    for (i, segment) in plan.segments.iter().enumerate() {
        let group = scene.world.arm(&segment.arm).expect("group");
        for q in &segment.waypoints {
            let arm_q: Vec<f64> = group.chain().dof_indices().iter().map(|&j| q[j]).collect();
            assert!(
                checkers[i].check(&arm_q),
                "segment {i}: {:?}",
                checkers[i].explain(&arm_q)
            );
        }
    }
    let perturbation = (
        0..plan.segments.len(),
        any::<prop::sample::Index>(),
        prop::array::uniform6(-1.0f64..1.0),
        prop_oneof![0.005f64..0.05, 0.05f64..0.5, 0.5f64..2.0],
    );
    const CASES: u32 = 512;
    let rejected = std::cell::Cell::new(0u32);
    let mut runner = TestRunner::new(runner_config(CASES));
    runner
        .run(&perturbation, |(i, k, direction, magnitude)| {
            let mut segment = plan.segments[i].clone();
            // A waypoint of the certified path (the curve's samples follow from it).
            let k = k.index(segment.path.len());
            let group = scene.world.arm(&segment.arm).expect("group");
            let delta = Vector6::from(direction);
            prop_assume!(delta.norm() > 1e-3);
            let delta = delta.normalize() * magnitude;
            for (d, &j) in delta.iter().zip(group.chain().dof_indices()) {
                segment.path[k][j] += d;
            }
            let arm_q: Vec<f64> = group
                .chain()
                .dof_indices()
                .iter()
                .map(|&j| segment.path[k][j])
                .collect();
            if checkers[i].check(&arm_q) {
                return Ok(());
            }
            rejected.set(rejected.get() + 1);
            let why = checkers[i].explain(&arm_q);
            let certificate = certify_motion(&scene.world, i, &segment.motion(i >= grasp_index), &settings);
            prop_assert!(
                !certificate.certified,
                "segment {i} waypoint {k} moved by {delta:?}: the checker rejects it ({why:?}) but the certifier passes it"
            );
            Ok(())
        })
        .expect("the certifier never passes a rejected state");
    assert!(
        rejected.get() >= CASES / 8,
        "only {} of {CASES} perturbations were rejected by the checker",
        rejected.get()
    );
}

// ---------------------------------------------------------------------------------------
// (d) The scene validator on mutated scene files.

static PAPER_TOML: LazyLock<String> =
    LazyLock::new(|| std::fs::read_to_string(asset("scenes/paper.toml")).expect("paper.toml"));

/// Byte ranges of the numeric values in TOML `text` (outside strings and comments).
fn numeric_values(text: &str) -> Vec<std::ops::Range<usize>> {
    let mut spans = Vec::new();
    let mut line_start = 0;
    for line in text.split_inclusive('\n') {
        let bytes = line.as_bytes();
        let mut in_string = false;
        let mut i = 0;
        while i < bytes.len() {
            let c = bytes[i];
            if c == b'"' {
                in_string = !in_string;
            } else if !in_string && c == b'#' {
                break;
            }
            let starts = !in_string
                && (c.is_ascii_digit()
                    || ((c == b'-' || c == b'+')
                        && bytes.get(i + 1).is_some_and(u8::is_ascii_digit)))
                && (i == 0 || !(bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'_'));
            if starts {
                let end = (i + 1..bytes.len())
                    .find(|&j| {
                        !matches!(
                            bytes[j],
                            b'0'..=b'9' | b'.' | b'e' | b'E' | b'+' | b'-' | b'_'
                        )
                    })
                    .unwrap_or(bytes.len());
                spans.push(line_start + i..line_start + end);
                i = end;
                continue;
            }
            i += 1;
        }
        line_start += line.len();
    }
    spans
}

/// `v` as a TOML float.
fn toml_float(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else if v.is_infinite() {
        if v > 0.0 { "inf" } else { "-inf" }.into()
    } else {
        format!("{v:?}")
    }
}

fn floor_char_boundary(text: &str, mut i: usize) -> usize {
    while !text.is_char_boundary(i) {
        i -= 1;
    }
    i
}

#[derive(Debug, Clone)]
enum Mutation {
    /// Replace the numeric value with this index by this number.
    Number(prop::sample::Index, f64),
    /// Delete the line with this index.
    DeleteLine(prop::sample::Index),
    /// Insert text at this byte position.
    Insert(prop::sample::Index, String),
}

impl Mutation {
    fn apply(&self, text: &str) -> String {
        match self {
            Mutation::Number(index, value) => {
                let spans = numeric_values(text);
                let Some(span) = spans.get(index.index(spans.len().max(1))) else {
                    return text.to_owned();
                };
                format!(
                    "{}{}{}",
                    &text[..span.start],
                    toml_float(*value),
                    &text[span.end..]
                )
            }
            Mutation::DeleteLine(index) => {
                let lines: Vec<&str> = text.split_inclusive('\n').collect();
                let drop = index.index(lines.len().max(1));
                lines
                    .iter()
                    .enumerate()
                    .filter(|&(i, _)| i != drop)
                    .map(|(_, l)| *l)
                    .collect()
            }
            Mutation::Insert(at, garbage) => {
                let at = floor_char_boundary(text, at.index(text.len() + 1));
                format!("{}{garbage}{}", &text[..at], &text[at..])
            }
        }
    }
}

fn number() -> impl Strategy<Value = f64> {
    prop_oneof![
        any::<f64>(),
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(0.0),
        Just(-0.0),
        -1e3..1e3,
        -1.0..0.0,
    ]
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        2 => (any::<prop::sample::Index>(), number()).prop_map(|(i, v)| Mutation::Number(i, v)),
        1 => any::<prop::sample::Index>().prop_map(Mutation::DeleteLine),
        1 => (
            any::<prop::sample::Index>(),
            prop_oneof!["[\\[\\]{}=\",.#'a-z0-9_ \t\n-]{1,24}", any::<String>()]
        )
            .prop_map(|(i, s)| Mutation::Insert(i, s)),
    ]
}

/// Parses `text` as paper.toml and checks that the outcome is Ok or a scene or file error
/// naming the file; returns the field of a scene error.
fn parse_mutated(text: &str) -> Result<Option<String>, TestCaseError> {
    let file = asset("scenes/paper.toml");
    match parse_scene(text, &file) {
        Ok(_) => Ok(None),
        Err(Error::Scene {
            file: named,
            field,
            message,
        }) => {
            prop_assert_eq!(named, file);
            prop_assert!(!message.is_empty());
            Ok(Some(field))
        }
        Err(Error::Io { .. }) => Ok(None),
        Err(other) => Err(TestCaseError::fail(format!("unexpected error: {other}"))),
    }
}

#[test]
fn paper_toml_has_numeric_values_and_parses() {
    assert!(numeric_values(&PAPER_TOML).len() > 50);
    assert!(parse_scene(&PAPER_TOML, &asset("scenes/paper.toml")).is_ok());
}

proptest! {
    #![proptest_config(Config::with_cases(256))]

    #[test]
    fn mutated_scene_is_ok_or_an_error_naming_the_field(mutation in mutation()) {
        let text = mutation.apply(&PAPER_TOML);
        let field = parse_mutated(&text)?;
        if let (Mutation::Number(..), Some(field)) = (&mutation, field) {
            prop_assert!(!field.is_empty(), "a value error names no field");
        }
    }

    #[test]
    fn repeatedly_mutated_scene_never_panics(mutations in prop::collection::vec(mutation(), 1..6)) {
        let text = mutations.iter().fold(PAPER_TOML.clone(), |t, m| m.apply(&t));
        parse_mutated(&text)?;
    }
}
