//! The soak's oracle on the dual Panda's handover plan (issue 21): it follows each close and
//! open of the fingers on its own, as the certifier does: the plan re-checks clean, a ball
//! where the first close's fingers pass halfway is found between that sweep's ends (in the
//! plan from that close on: the approach before it passes the ball too), and a
//! close in which an arm joint moves is a fault. Skips without the fetched robots unless
//! `TETHERPLAN_REQUIRE_ROBOTS` is set.

#[path = "../../tetherplan/tests/support/mod.rs"]
mod support;

use support::{ball_in_the_fingers_way, bundled_scene, fetched, BALL};
use tetherplan::regrasp::Planner;
use tetherplan_cli::experiment::oracle::{recheck, OracleSettings};

#[test]
fn the_oracle_follows_the_fingers_through_each_close_and_open() {
    let Some(_) = fetched("dual_panda/dual_panda.urdf") else {
        return;
    };
    let scene = bundled_scene("dual_panda.toml");
    let world = &scene.world;
    let plan = Planner::new(world, scene.settings.clone())
        .plan(&scene.task, &world.home_configuration())
        .expect("the dual Panda plans");
    assert!(plan.certified(), "{:?}", plan.failure());
    let settings = OracleSettings {
        max_joint_step: scene.settings.certify.max_joint_step / 5.0,
    };
    assert_eq!(recheck(world, &plan, &settings), None);

    // The open fingers of the approach pass the ball too: the plan from the close on.
    let index = plan.events[0].segment;
    let length = plan.segments[index].curve().length();
    let crowded = ball_in_the_fingers_way(world, &plan, 0);
    let mut from_the_close = plan.clone();
    from_the_close.segments.drain(..index);
    let finding = recheck(&crowded, &from_the_close, &settings).expect("the ball is found");
    assert_eq!(finding.segment, 0, "{finding:?}");
    assert!(finding.what.contains(BALL), "{finding:?}");
    assert!(
        finding.at > 0.0 && finding.at < length,
        "found at {} of {length}, not between the sweep's ends: {finding:?}",
        finding.at
    );

    let mut moving = plan.clone();
    let arm_joint = world
        .arm(&plan.events[0].arm)
        .expect("the arm")
        .chain()
        .dof_indices()[0];
    let sweep = &mut moving.segments[index];
    sweep.path.last_mut().expect("a path")[arm_joint] += 1e-3;
    let finding = recheck(world, &moving, &settings).expect("a fault");
    assert_eq!(finding.segment, index, "{finding:?}");
    assert!(finding.what.contains("moves while"), "{finding:?}");
}
