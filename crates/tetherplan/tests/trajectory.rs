//! Executable trajectories: the timed plan respects the joints' velocity and acceleration
//! limits when sampled (within 1 %: the limits are imposed at the timing grid's points, and
//! a blend's arc turns a little between two), runs the certified curve, and exports as JSON
//! and CSV.
//!
//! Plans with the OMPL bridge: built with the `ompl` feature (the default).
#![cfg(feature = "ompl")]

mod support;

use std::path::Path;
use tetherplan::motion::blend::corners;
use tetherplan::motion::certify::certify_sequence;
use tetherplan::plan::{Plan, SegmentKind};
use tetherplan::regrasp::{self, RegraspSettings};
use tetherplan::robot::urdf::parse_urdf;
use tetherplan::scene::Scene;
use tetherplan::trajectory::Trajectory;
use tetherplan::Error;

/// The plan of `scene`'s task.
fn planned(scene: &Scene) -> Plan {
    regrasp::plan(
        &scene.world,
        &scene.task,
        &scene.settings,
        &RegraspSettings::default(),
    )
    .unwrap_or_else(|e| panic!("the task plans: {e}"))
}

/// The paper scene and its task's plan.
fn paper_plan() -> (Scene, Plan) {
    let scene = support::paper();
    let plan = planned(&scene);
    (scene, plan)
}

#[test]
fn the_sampled_trajectory_keeps_the_velocity_and_acceleration_limits_and_stays_certified() {
    let (scene, plan) = paper_plan();
    assert!(plan.certified(), "{:?}", plan.failure());
    let limits = scene.world.joint_limits();
    let period = 1e-3;
    let trajectory = Trajectory::of(&plan, period).expect("a trajectory");
    assert!(
        trajectory.samples.len() > 100,
        "{} samples",
        trajectory.samples.len()
    );
    let mut moving = 0;
    let mut fastest = 0.0f64;
    for pair in trajectory.samples.windows(2) {
        let (a, b) = (&pair[0], &pair[1]);
        let dt = b.t - a.t;
        if dt <= 0.0 {
            continue;
        }
        for j in 0..a.positions.len() {
            let (v, vmax, amax) = (
                b.velocities[j],
                limits.velocity()[j],
                limits.acceleration()[j],
            );
            assert!(
                v.abs() <= vmax * 1.01,
                "joint {j} at {} s: {v} rad/s > {vmax}",
                b.t
            );
            let accel = (b.velocities[j] - a.velocities[j]) / dt;
            assert!(
                accel.abs() <= amax * 1.01,
                "joint {j} at {} s: {accel} rad/s² > {amax}",
                b.t
            );
            // Positions follow the velocities (no jump): the trapezoidal rule is exact at a
            // constant acceleration, and off by at most amax·dt²/4 where it switches.
            let mean = 0.5 * (a.velocities[j] + b.velocities[j]);
            let drift = (b.positions[j] - a.positions[j] - mean * dt).abs();
            assert!(
                drift <= amax * dt * dt / 4.0 + 1e-12,
                "joint {j} jumps by {drift} at {} s",
                b.t
            );
            fastest = fastest.max(v.abs() / vmax).max(accel.abs() / amax);
        }
        moving += usize::from(b.velocities.iter().any(|v| v.abs() > 1e-9));
    }
    assert!(moving > 10, "the robot moves");
    // The profile reaches a limit somewhere (it is time-optimal along each stretch).
    assert!(fastest > 0.99, "no limit is ever reached: {fastest}");
    // Each segment starts and ends at rest, and the timed path is still certified.
    for s in &plan.segments {
        assert_eq!(s.velocities.len(), s.waypoints.len());
        for v in [s.velocities.first(), s.velocities.last()]
            .into_iter()
            .flatten()
        {
            assert!(v.iter().all(|x| x.abs() < 1e-12), "{}: {v:?}", s.name);
        }
    }
    let certificates = certify_sequence(&scene.world, &plan.motions(), &scene.settings.certify);
    assert_eq!(certificates.len(), plan.segments.len());
    for (i, c) in certificates.iter().enumerate() {
        assert!(c.certified, "segment {i}: {:?}", c.failure);
    }
    // Sampling at a waypoint's time gives the waypoint.
    let s = &plan.segments[0];
    let k = s.waypoints.len() / 2;
    let (q, _) = plan.sample(s.times[k]).expect("a sample");
    let gap = q
        .iter()
        .zip(&s.waypoints[k])
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(gap < 1e-9, "{gap}");
}

#[test]
fn the_trajectory_exports_as_json_and_csv() {
    let (_, plan) = paper_plan();
    let trajectory = Trajectory::of(&plan, 0.01).expect("a trajectory");
    let csv = trajectory.to_csv();
    let mut lines = csv.lines();
    let header = lines.next().expect("a header");
    let columns = 1 + 2 * plan.joint_names.len();
    assert_eq!(header.split(',').count(), columns, "{header}");
    assert!(header.starts_with("t,") && header.contains("_velocity"));
    assert_eq!(lines.clone().count(), trajectory.samples.len());
    assert!(
        lines
            .all(|l| l.split(',').count() == columns
                && l.split(',').all(|v| v.parse::<f64>().is_ok()))
    );
    let json: serde_json::Value =
        serde_json::from_str(&trajectory.to_json().expect("JSON")).expect("valid JSON");
    assert_eq!(
        json["samples"].as_array().map(Vec::len),
        Some(trajectory.samples.len())
    );
    let end = json["samples"][trajectory.samples.len() - 1]["t"]
        .as_f64()
        .unwrap_or(-1.0);
    assert!((end - plan.duration()).abs() < 1e-12);
}

#[test]
fn a_period_of_zero_or_too_small_is_refused() {
    let (_, plan) = paper_plan();
    for period in [0.0, -1.0, f64::NAN, 1e-300] {
        match Trajectory::of(&plan, period) {
            Err(Error::Invalid { field, .. }) => assert_eq!(field, "trajectory.period_s"),
            other => panic!("period {period}: {other:?}"),
        }
    }
}

#[test]
fn a_velocity_limit_of_zero_is_an_error() {
    let urdf = r#"<robot name="r"><link name="a"/><link name="b"/>
        <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
        <axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="0" effort="1"/></joint></robot>"#;
    match parse_urdf(urdf, Path::new(".")) {
        Err(Error::Urdf { message, .. }) => assert!(message.contains("velocity"), "{message}"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn the_paper_plan_runs_its_certified_curve_without_stopping_at_each_turn() {
    let (scene, plan) = paper_plan();
    assert_eq!(plan.format, tetherplan::plan::PLAN_FORMAT);
    // Issue 18's figures: at most 4.5 s of motion (7.42 s when every turn stopped), the
    // straight approach and retreat at most 1 s each.
    assert!(plan.duration() <= 4.5, "{} s", plan.duration());
    let mut total = 0.0;
    for s in &plan.segments {
        total += s.duration();
        if matches!(s.kind, SegmentKind::Approach | SegmentKind::Retreat) {
            assert!(s.duration() <= 1.0, "{}: {} s", s.name, s.duration());
            // The straight Cartesian run turns at its waypoints; each turn is blended.
            assert!(
                s.blends.iter().filter(|b| **b > 0.0).count() + 2 >= s.path.len(),
                "{}",
                s.name
            );
        }
        // The samples lie on the curve that was certified, from the path's start to its end.
        let curve = s.curve();
        for (q, &at) in s.waypoints.iter().zip(&s.arc_length) {
            let gap = q
                .iter()
                .zip(curve.point(at))
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(gap < 1e-12, "{}: {gap}", s.name);
        }
        assert_eq!(s.waypoints.first(), s.path.first(), "{}", s.name);
        assert_eq!(s.waypoints.last(), s.path.last(), "{}", s.name);
    }
    assert!((total - plan.duration()).abs() < 1e-9);
    // Under the limits of today's timing: the URDF's speeds and 180 °/s².
    let limits = scene.world.joint_limits();
    assert!(limits
        .acceleration()
        .iter()
        .all(|a| (a.to_degrees() - 180.0).abs() < 1e-9));
}

#[test]
fn the_scene_file_sets_the_blend_deviation_and_zero_stops_at_every_corner() {
    let (scene, blended) = paper_plan();
    assert!((scene.settings.max_blend_deviation - 0.25f64.to_radians()).abs() < 1e-15);
    assert!(blended
        .segments
        .iter()
        .any(|s| s.blends.iter().any(|&b| b > 0.0)));
    let mut config = support::paper_config();
    config.planner.max_blend_deviation_deg = 0.0;
    let scene = Scene::from_config(config).expect("the paper scene without blends");
    assert_eq!(scene.settings.max_blend_deviation, 0.0);
    let plan = planned(&scene);
    assert!(plan.certified(), "{:?}", plan.failure());
    assert!(plan
        .segments
        .iter()
        .all(|s| s.blends.iter().all(|&b| b == 0.0)));
    // Stopping at every corner takes longer than running through them.
    assert!(plan.duration() > blended.duration());
}

#[test]
fn a_refused_blend_changes_only_the_corners_next_to_it() {
    // On the handover layout the transfers run θ within a fraction of a degree of the
    // threshold: some of their corners cannot be blended (or only a little), the others
    // keep their blends.
    let scene = support::bundled_scene("paper_handover.toml");
    let plan = planned(&scene);
    assert!(plan.certified(), "{:?}", plan.failure());
    let partly_blended = plan.segments.iter().any(|s| {
        // The path's corners as the blends see them, without its two ends.
        let corners = corners(&s.path);
        let turns = corners
            .get(1..corners.len().saturating_sub(1))
            .unwrap_or(&[]);
        turns.iter().any(|&i| s.blends[i] > 0.0) && turns.iter().any(|&i| s.blends[i] == 0.0)
    });
    assert!(
        partly_blended,
        "no segment keeps some blends and stops at other corners"
    );
    // The certificate is the blended curve's: it re-certifies as timed.
    let recertified = certify_sequence(&scene.world, &plan.motions(), &scene.settings.certify);
    assert!(recertified.iter().all(|c| c.certified), "{recertified:?}");
}
