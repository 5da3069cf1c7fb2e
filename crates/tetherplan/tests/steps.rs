//! The single-arm steps' shortcuts against the steps they stand for.
//!
//! `task::steps` is built with the `ompl` feature (the default), so this test is too.
#![cfg(feature = "ompl")]

mod support;

use support::paper;

use nalgebra::Translation3;
use tetherplan::error::NoPlanCause;
use tetherplan::regrasp::handover::HandoverSettings;
use tetherplan::task::steps::{Branches, Stepper, ThenCarry};
use tetherplan::Error;

/// [`Stepper::carry_from`], which stops at the first goal branch that will do, answers as
/// [`Stepper::carry_motion`] of the stepper holding the tool does, its error included:
/// holding the tool by every approach branch of a few grasps, carrying it to the goal, back
/// to the start, out of reach and to some of the handover poses, with and without the
/// release. The paper scene gives no joint wall and no invalid transfer start here, so those
/// two errors are not among the cases.
#[test]
fn carry_from_answers_as_the_carry_motion() {
    let scene = paper();
    let (world, task) = (&scene.world, &scene.task);
    let stepper = Stepper::starting_at(
        world,
        &scene.settings,
        task.constrained,
        task.approach_distance,
        world.home_configuration(),
    );
    // The goal, the start, out of reach, and handover poses (some held validly, some in
    // collision, some out of reach).
    let mut targets = vec![
        task.goal,
        task.start,
        task.goal * Translation3::new(0.0, 0.0, 3.0),
    ];
    let handovers = HandoverSettings::default()
        .poses(world)
        .expect("the paper's handover poses");
    targets.extend(handovers.iter().step_by(97).take(24));
    let mut answers = Vec::new();
    for group in world.groups() {
        let at_start = stepper
            .resting_checker(group, &task.start)
            .expect("a checker");
        for grasp in task.grasps.iter().take(4) {
            let Ok(paths) = stepper.approaches(group, &task.start, grasp, &at_start, Branches::All)
            else {
                continue;
            };
            for holding in paths.iter().filter_map(|path| path.last()) {
                let held = stepper
                    .holding_at(group, grasp, holding, None)
                    .expect("the stepper holding the tool");
                for to in &targets {
                    for then_release in [true, false] {
                        let then = ThenCarry {
                            to,
                            then_release,
                            home_first: None,
                        };
                        let asked = stepper
                            .carry_from(group, grasp, holding, then)
                            .map_err(cause_and_why);
                        let motion = held
                            .carry_motion(group, grasp, to, then_release)
                            .map(|_| ())
                            .map_err(cause_and_why);
                        assert_eq!(asked, motion, "{} `{}`", group.name(), grasp.name);
                        answers.push(asked.clone());
                    }
                }
            }
        }
    }
    // Each way of answering was met: carried on, no usable branch, no IK at all.
    let met = |what: &str| {
        answers
            .iter()
            .any(|a| a.as_ref().err().is_some_and(|(_, why)| why.contains(what)))
    };
    assert!(answers.iter().any(Result::is_ok), "{answers:?}");
    assert!(met("is usable at the target"), "{answers:?}");
    assert!(met("no IK for"), "{answers:?}");
}

/// A "no plan" error's cause and words, or the whole error in words for any other.
fn cause_and_why(error: Error) -> (Option<NoPlanCause>, String) {
    match error {
        Error::NoPlan { cause, why } => (Some(cause), why),
        other => (None, other.to_string()),
    }
}
