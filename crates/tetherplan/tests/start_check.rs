//! The regrasp planner checks the start configuration once, before any graph node or motion:
//! a start in collision is one "no plan" cause (`InvalidStart`) that names what hits what.
//! (That a valid start passes is held by every test that plans the paper scene.)
//!
//! Plans with the OMPL bridge: built with the `ompl` feature (the default).
#![cfg(feature = "ompl")]

mod support;

use tetherplan::error::NoPlanCause;
use tetherplan::regrasp::Planner;
use tetherplan::scene::{ObstacleConfig, Pose, Shape};
use tetherplan::task::arm::tcp_pose;
use tetherplan::world::arm_values;

#[test]
fn a_start_in_collision_is_one_cause_naming_what_hits_what() {
    let scene = support::paper();
    let start = scene.world.home_configuration();
    // A box around the first arm's TCP at home.
    let group = &scene.world.groups()[0];
    let tcp = tcp_pose(&scene.world, group, &arm_values(&start, group.chain())).unwrap();
    let world = scene
        .world
        .clone()
        .with_obstacle(ObstacleConfig {
            name: "crate_at_the_tcp".into(),
            shape: Shape::Box {
                size: [0.08, 0.08, 0.08],
            },
            pose: Pose {
                xyz: tcp.translation.vector.into(),
                rpy_deg: [0.0; 3],
            },
        })
        .unwrap();
    let planner = Planner::new(&world, scene.settings.clone());
    let no_plan = planner
        .plan_or_cause(&scene.task, &start, None)
        .unwrap()
        .expect_err("the start is in collision");
    assert_eq!(no_plan.cause, NoPlanCause::InvalidStart);
    assert!(
        no_plan.why.contains("start configuration is invalid")
            && no_plan.why.contains("crate_at_the_tcp"),
        "{}",
        no_plan.why
    );
}
