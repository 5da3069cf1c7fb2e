//! A built scene's lookups by name (arms, joints, grasps) and the check of a full robot
//! configuration, with errors that list what there is.

mod support;

use support::paper;

#[test]
fn lookups_name_what_there_is() {
    let scene = paper();
    let world = &scene.world;
    assert_eq!(world.arm_names(), ["left_arm", "right_arm"]);
    assert_eq!(world.joint_names().len(), world.robot().dof());
    assert_eq!(world.arm_index("right_arm").ok(), Some(1));
    assert_eq!(
        world.arm("left_arm").map(|g| g.name()).ok(),
        Some("left_arm")
    );
    let err = world.arm("third_arm").map(|_| ()).unwrap_err().to_string();
    assert!(
        err.ends_with("`third_arm` is not an arm of the scene; its arms: left_arm, right_arm"),
        "{err}"
    );
    let names = scene.task.grasp_names();
    assert_eq!(names.first().map(String::as_str), Some("front"));
    assert!(scene.task.grasp("front_low").is_ok());
    let err = scene
        .task
        .grasp("nope")
        .map(|_| ())
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("no grasp `nope` in the task; its grasps: front, front_low"),
        "{err}"
    );
}

#[test]
fn a_configuration_is_checked_for_length_finiteness_and_limits() {
    let world = paper().world;
    let mut q = world.home_configuration();
    assert!(world.check_configuration(&q, "start").is_ok());
    let short = world
        .check_configuration(&q[1..], "start")
        .unwrap_err()
        .to_string();
    assert!(
        short.contains("the start configuration has 11 values, the robot has 12 joints"),
        "{short}"
    );
    q[2] = f64::NAN;
    let nan = world
        .check_configuration(&q, "end")
        .unwrap_err()
        .to_string();
    assert!(
        nan.contains("the end configuration puts joint `")
            && nan.ends_with("at NaN, not a finite number"),
        "{nan}"
    );
    q[2] = 100.0;
    let far = world
        .check_configuration(&q, "end")
        .unwrap_err()
        .to_string();
    assert!(far.contains("at 100, outside ["), "{far}");
}
