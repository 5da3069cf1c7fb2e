//! The library refuses steps, limits and values no real set-up has, with a typed error naming
//! the field, instead of hanging or running out of memory.
//!
//! Plans with the OMPL bridge: built with the `ompl` feature (the default).
#![cfg(feature = "ompl")]

mod support;

use support::{paper, paper_path};

use tetherplan::regrasp::{self, RegraspSettings};
use tetherplan::scene::parse_scene;
use tetherplan::task::single_arm;
use tetherplan::Error;

fn expect_invalid(result: tetherplan::Result<tetherplan::plan::Plan>, expected: &str) {
    match result {
        Err(Error::Invalid { field, message }) => {
            assert_eq!(field, expected, "{message}");
            assert!(
                message.contains("outside") || message.contains("not a finite"),
                "{message}"
            );
        }
        other => panic!("{expected}: {:?}", other.map(|p| p.certified())),
    }
}

#[test]
fn zero_or_tiny_steps_are_refused_by_both_planners() {
    let scene = paper();
    for step in [0.0, 1e-300, f64::NAN, -1.0] {
        for (field, set) in [
            (
                "output_step",
                (|s, v| s.output_step = v) as fn(&mut tetherplan::task::PlanSettings, f64),
            ),
            ("linear_step", |s, v| s.linear_step = v),
            ("certify.max_joint_step", |s, v| {
                s.certify.max_joint_step = v
            }),
        ] {
            let mut settings = scene.settings.clone();
            set(&mut settings, step);
            expect_invalid(
                single_arm::plan(&scene.world, &scene.task, &settings),
                field,
            );
            expect_invalid(
                regrasp::plan(
                    &scene.world,
                    &scene.task,
                    &settings,
                    &RegraspSettings::default(),
                ),
                field,
            );
        }
    }
}

#[test]
fn an_approach_distance_beyond_a_metre_is_refused() {
    let scene = paper();
    let mut task = scene.task.clone();
    task.approach_distance = 1e9;
    expect_invalid(
        single_arm::plan(&scene.world, &task, &scene.settings),
        "task.approach_distance",
    );
}

#[test]
fn values_no_real_set_up_has_are_refused_with_the_field_and_the_file() {
    let text = std::fs::read_to_string(paper_path()).expect("paper scene text");
    for (from, to, field) in [
        ("tension_n = 3.0", "tension_n = 1e308", "balancer.tension_n"),
        ("mass_kg = 0.3", "mass_kg = 5e4", "tool.mass_kg"),
        (
            "cable_radius = 0.004",
            "cable_radius = 2.0",
            "balancer.cable_radius",
        ),
        (
            "anchor = [0.38, 0.0, 1.85]",
            "anchor = [0.38, 0.0, 1e12]",
            "balancer.anchor[2]",
        ),
        (
            "max_acceleration_deg_s2 = 180.0",
            "max_acceleration_deg_s2 = 1e9",
            "robot.groups[0].max_acceleration_deg_s2",
        ),
    ] {
        assert!(text.contains(from), "{from}");
        let edited = text.replacen(from, to, 1);
        match parse_scene(&edited, &paper_path()) {
            Err(Error::Scene {
                field: f, message, ..
            }) => {
                assert_eq!(f, field, "{message}");
                assert!(message.contains("range of real set-ups"), "{message}");
            }
            other => panic!("{to}: {:?}", other.map(|_| ())),
        }
    }
}
