//! Grippers from the robot model: finger joints (prismatic or revolute, `<mimic>` honoured)
//! found on the model, their open and closed values from the limits, and the opening from
//! the finger geometry — on a small synthetic hand always, and on the Panda and Baxter of
//! `example-robot-data` when fetched (`scripts/fetch-robots.sh`; with
//! `TETHERPLAN_REQUIRE_ROBOTS` set, as `.ci/run` sets it, missing robots fail the test).

mod support;

use support::fetched;
use tetherplan::grasp::{sample_grasps, FingerValues, Fingers, GraspSamplerSettings};
use tetherplan::robot::urdf::{load_urdf, parse_urdf};
use tetherplan::robot::Robot;
use tetherplan::scene::{BalancerConfig, GroupConfig, IkKind, Pose, Shape, ToolConfig, ToolShape};
use tetherplan::world::WorldBuilder;

/// A one-joint arm with a hand whose two fingers slide along the TCP's x, the second
/// mimicking the first; each finger's pad is 0.01 m thick, its inner face at the joint
/// value plus 0.005 m from the centre.
const HAND: &str = r#"<robot name="hand">
  <link name="base"><collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
  <link name="palm"><collision><origin xyz="0 0 0.5"/><geometry><box size="0.12 0.04 0.02"/></geometry></collision></link>
  <link name="left"><collision><origin xyz="0.01 0 0.55"/><geometry><box size="0.01 0.02 0.06"/></geometry></collision></link>
  <link name="right"><collision><origin xyz="-0.01 0 0.55"/><geometry><box size="0.01 0.02 0.06"/></geometry></collision></link>
  <link name="tcp"/>
  <joint name="turn" type="revolute"><parent link="base"/><child link="palm"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
  <joint name="left_finger" type="prismatic"><parent link="palm"/><child link="left"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.03" velocity="0.1" effort="10"/></joint>
  <joint name="right_finger" type="prismatic"><parent link="palm"/><child link="right"/><axis xyz="-1 0 0"/>
    <limit lower="0" upper="0.03" velocity="0.1" effort="10"/><mimic joint="left_finger"/></joint>
  <joint name="tcp_joint" type="fixed"><parent link="palm"/><child link="tcp"/><origin xyz="0 0 0.56"/></joint>
</robot>"#;

fn hand() -> Robot {
    parse_urdf(HAND, std::path::Path::new(".")).expect("the hand parses")
}

fn joint(robot: &Robot, name: &str) -> usize {
    robot.joint_index(name).expect(name)
}

#[test]
fn mimic_is_read_and_applied() {
    let robot = hand();
    let right = joint(&robot, "right_finger");
    let mimic = robot.mimic(right).expect("the right finger mimics");
    assert_eq!(mimic.leader, joint(&robot, "left_finger"));
    assert_eq!((mimic.multiplier, mimic.offset), (1.0, 0.0));
    let mut q = vec![0.0; robot.dof()];
    q[robot.joints()[joint(&robot, "left_finger")]
        .dof_index
        .unwrap()] = 0.02;
    robot.apply_mimics(&mut q);
    assert_eq!(q[robot.joints()[right].dof_index.unwrap()], 0.02);
}

#[test]
fn fingers_are_found_with_their_opening_from_limits_and_geometry() {
    let robot = hand();
    let tcp = robot.link_index("tcp").unwrap();
    let fingers = Fingers::detect(&robot, tcp, &[joint(&robot, "turn")])
        .unwrap()
        .expect("two fingers");
    assert_eq!(fingers.names, ["left_finger", "right_finger"]);
    assert_eq!(
        (fingers.open.clone(), fingers.closed.clone()),
        (vec![0.03, 0.03], vec![0.0, 0.0])
    );
    // Inner faces at ±(q + 0.005): 0.01 closed, 0.07 open.
    assert!(
        (fingers.closed_width() - 0.01).abs() < 1e-9,
        "{}",
        fingers.closed_width()
    );
    assert!(
        (fingers.open_width() - 0.07).abs() < 1e-9,
        "{}",
        fingers.open_width()
    );
    assert!(fingers.closing_axis.x.abs() > 0.999);
    let v = fingers.values_for_width(0.04);
    assert!(
        (v[0] - 0.015).abs() < 1e-9 && (v[1] - 0.015).abs() < 1e-9,
        "{v:?}"
    );
    // Named with values: the same joints, the given open value.
    let named = Fingers::named(
        &robot,
        tcp,
        &["left_finger".to_string()],
        FingerValues {
            open: Some(&[0.02]),
            closed: None,
        },
    )
    .unwrap();
    assert_eq!(named.open, [0.02, 0.02]);
    assert!((named.open_width() - 0.05).abs() < 1e-9);
    // Out of limits, or an unknown joint: an error naming it.
    let err = Fingers::named(
        &robot,
        tcp,
        &["left_finger".to_string()],
        FingerValues {
            open: Some(&[0.5]),
            closed: None,
        },
    )
    .unwrap_err()
    .to_string();
    assert!(
        err.contains("fingers_open") && err.contains("left_finger"),
        "{err}"
    );
    let err = Fingers::named(&robot, tcp, &["thumb".to_string()], FingerValues::default())
        .unwrap_err()
        .to_string();
    assert!(err.contains("thumb"), "{err}");
}

#[test]
fn a_world_opens_the_fingers_at_home_and_grasps_fit_the_opening() {
    let start = Pose {
        xyz: [0.0, 0.3, 0.56],
        rpy_deg: [0.0; 3],
    };
    let world = WorldBuilder::new()
        .urdf_str(HAND, ".")
        .group(GroupConfig {
            name: "arm".into(),
            base_link: "base".into(),
            tip_link: "tcp".into(),
            ik: IkKind::Numeric,
            home_deg: vec![0.0],
            max_acceleration_deg_s2: 180.0,
            finger_joints: vec![],
            fingers_open: vec![],
            fingers_closed: vec![],
        })
        .tool(ToolConfig {
            name: "tool".into(),
            mass_kg: 0.3,
            center_of_mass: [0.0; 3],
            connection_point: [0.0, 0.0, 0.05],
            shapes: vec![ToolShape {
                shape: Shape::Cylinder {
                    radius: 0.015,
                    length: 0.1,
                },
                pose: Pose::default(),
            }],
            start,
        })
        .balancer(BalancerConfig::new([0.0, 0.3, 1.5]))
        .build()
        .expect("the hand world builds");
    let group = world.arm("arm").expect("the arm group");
    let fingers = group.fingers().expect("fingers found");
    let home = world.home_configuration();
    for (&i, &open) in fingers.dof_indices.iter().zip(&fingers.open) {
        assert_eq!(home[i], open);
    }
    assert!(world.joint_names().contains(&"right_finger".to_string()));
    let gripper = group.gripper(world.robot()).unwrap();
    assert_eq!(
        gripper.opening,
        Some((fingers.closed_width(), fingers.open_width()))
    );
    let grasps = sample_grasps(
        &world.tool().shapes,
        &gripper,
        &GraspSamplerSettings {
            max_grasps: 40,
            ..GraspSamplerSettings::default()
        },
    )
    .unwrap();
    assert!(!grasps.is_empty());
    for g in &grasps {
        let w = gripper
            .grasp_width(&g.pose, &world.tool().shapes)
            .expect("the fingers' line meets the tool");
        assert!(w >= 0.01 && w <= 0.07 - 0.005 + 1e-9, "{}: {w}", g.name);
    }
}

/// The hand world with `group` changed by `edit` and, if given, the SRDF text `srdf`.
fn hand_world(
    edit: impl FnOnce(&mut GroupConfig),
    srdf: Option<&str>,
) -> tetherplan::error::Result<tetherplan::world::World> {
    let mut group = GroupConfig {
        name: "arm".into(),
        base_link: "base".into(),
        tip_link: "tcp".into(),
        ik: IkKind::Numeric,
        home_deg: vec![0.0],
        max_acceleration_deg_s2: 180.0,
        finger_joints: vec![],
        fingers_open: vec![],
        fingers_closed: vec![],
    };
    edit(&mut group);
    let mut builder = WorldBuilder::new().urdf_str(HAND, ".").group(group);
    if let Some(srdf) = srdf {
        builder = builder.srdf_str(srdf);
    }
    builder
        .tool(ToolConfig {
            name: "tool".into(),
            mass_kg: 0.3,
            center_of_mass: [0.0; 3],
            connection_point: [0.0, 0.0, 0.05],
            shapes: vec![ToolShape {
                shape: Shape::Cylinder {
                    radius: 0.015,
                    length: 0.1,
                },
                pose: Pose::default(),
            }],
            start: Pose {
                xyz: [0.0, 0.3, 0.56],
                rpy_deg: [0.0; 3],
            },
        })
        .balancer(BalancerConfig::new([0.0, 0.3, 1.5]))
        .build()
}

/// The open and closed values of the world's only group's finger joints.
fn finger_values(world: &tetherplan::world::World) -> (Vec<f64>, Vec<f64>) {
    let fingers = world
        .arm("arm")
        .unwrap()
        .fingers()
        .expect("fingers")
        .clone();
    (fingers.open, fingers.closed)
}

#[test]
fn a_group_names_its_fingers_and_their_values_and_an_srdf_end_effector_serves_too() {
    // Found on the model: open at the limit that spreads them, closed at the other.
    let found = hand_world(|_| {}, None).unwrap();
    assert_eq!(finger_values(&found), (vec![0.03, 0.03], vec![0.0, 0.0]));

    // Named in the group: the mimic follows its leader.
    let named = hand_world(
        |g| {
            g.finger_joints = vec!["left_finger".into()];
            g.fingers_open = vec![0.025];
            g.fingers_closed = vec![0.004];
        },
        None,
    )
    .unwrap();
    assert_eq!(
        finger_values(&named),
        (vec![0.025, 0.025], vec![0.004, 0.004])
    );
    let home = named.home_configuration();
    let right = named
        .joint_names()
        .iter()
        .position(|n| n == "right_finger")
        .unwrap();
    assert_eq!(home[right], 0.025, "home opens the fingers");

    // Values without joints, and a value out of the limits, name their field.
    let err = hand_world(|g| g.fingers_open = vec![0.02], None)
        .unwrap_err()
        .to_string();
    assert!(err.contains("robot.groups[0].fingers_open"), "{err}");
    let err = hand_world(
        |g| {
            g.finger_joints = vec!["left_finger".into()];
            g.fingers_closed = vec![0.5];
        },
        None,
    )
    .unwrap_err()
    .to_string();
    assert!(
        err.contains("robot.groups[0].finger_joints") && err.contains("0.5"),
        "{err}"
    );

    // An SRDF end effector of the arm, with "open" and "closed" states.
    let srdf = |closed: &str| {
        format!(
            r#"<robot name="hand">
  <group name="hand"><joint name="left_finger"/><joint name="right_finger"/></group>
  <group_state name="open" group="hand"><joint name="left_finger" value="0.02"/></group_state>
  <group_state name="{closed}" group="hand"><joint name="left_finger" value="0.001"/></group_state>
  <end_effector name="gripper" parent_link="tcp" group="hand" parent_group="arm"/>
</robot>"#
        )
    };
    for closed in ["close", "closed"] {
        let world = hand_world(|_| {}, Some(&srdf(closed))).unwrap();
        assert_eq!(
            finger_values(&world),
            (vec![0.02, 0.02], vec![0.001, 0.001])
        );
    }
    // The group's own keys come first.
    let world = hand_world(
        |g| {
            g.finger_joints = vec!["left_finger".into()];
            g.fingers_open = vec![0.025];
        },
        Some(&srdf("close")),
    )
    .unwrap();
    assert_eq!(finger_values(&world).0, vec![0.025, 0.025]);
    // A state value that is no number names the end effector.
    let bad = srdf("close").replace("value=\"0.001\"", "value=\"shut\"");
    let err = hand_world(|_| {}, Some(&bad)).unwrap_err().to_string();
    assert!(
        err.contains("robot.srdf") && err.contains("gripper"),
        "{err}"
    );
}

/// Indices of the joints called `names`.
fn joints(robot: &Robot, names: &[String]) -> Vec<usize> {
    names.iter().map(|n| joint(robot, n)).collect()
}

#[test]
fn the_panda_hand_opens_80_mm_with_its_mimic_finger() {
    let Some(dir) = fetched("example-robot-data/robots/panda_description") else {
        return;
    };
    let robot = load_urdf(&dir.join("urdf/panda.urdf")).unwrap();
    let tcp = robot.link_index("panda_hand_tcp").unwrap();
    let arm: Vec<String> = (1..=7).map(|i| format!("panda_joint{i}")).collect();
    let fingers = Fingers::detect(&robot, tcp, &joints(&robot, &arm))
        .unwrap()
        .expect("the Panda's fingers");
    assert_eq!(
        fingers.names,
        ["panda_finger_joint1", "panda_finger_joint2"]
    );
    assert_eq!(fingers.open, [0.04, 0.04]);
    assert_eq!(fingers.closed, [0.0, 0.0]);
    assert!(
        (fingers.open_width() - 0.08).abs() < 1e-3,
        "{}",
        fingers.open_width()
    );
    assert!(
        fingers.closed_width().abs() < 1e-3,
        "{}",
        fingers.closed_width()
    );
    // The Panda's fingers close along its TCP's y.
    assert!(
        fingers.closing_axis.y.abs() > 0.999,
        "{:?}",
        fingers.closing_axis
    );
}

#[test]
fn baxter_s_electric_gripper_opens_from_its_limits_with_a_negative_mimic() {
    let Some(dir) = fetched("example-robot-data/robots/baxter_description") else {
        return;
    };
    let robot = load_urdf(&dir.join("urdf/baxter.urdf")).unwrap();
    let tcp = robot.link_index("left_gripper").unwrap();
    let arm: Vec<String> = ["s0", "s1", "e0", "e1", "w0", "w1", "w2"]
        .iter()
        .map(|j| format!("left_{j}"))
        .collect();
    let fingers = Fingers::detect(&robot, tcp, &joints(&robot, &arm))
        .unwrap()
        .expect("Baxter's fingers");
    assert_eq!(
        fingers.names,
        ["l_gripper_l_finger_joint", "l_gripper_r_finger_joint"]
    );
    assert!((fingers.open[0] - 0.020833).abs() < 1e-9 && (fingers.open[1] + 0.020833).abs() < 1e-9);
    assert_eq!(fingers.closed, [0.0, 0.0]);
    // Paddle tips' inner faces at ±(0.01725 - 0.0015 - 0.0045 - 0.00325) = ±8 mm at the
    // TCP: 16 mm closed, 16 + 2 × 20.8 mm open.
    assert!(
        (fingers.closed_width() - 0.016).abs() < 1e-6,
        "{}",
        fingers.closed_width()
    );
    assert!(
        (fingers.open_width() - 0.057666).abs() < 1e-6,
        "{}",
        fingers.open_width()
    );
}
