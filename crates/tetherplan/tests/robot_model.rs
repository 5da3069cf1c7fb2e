//! The bundled dual-arm UR3, URDF loading and its error paths, mesh loading.

mod support;

use nalgebra::{Matrix4, Rotation3, Translation3};
use parry3d_f64::query::intersection_test;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::{FRAC_PI_2, FRAC_PI_3, PI};
use std::path::{Path, PathBuf};
use tetherplan::config::Shape;
use tetherplan::math::{iso_xyz_rpy, Iso3, UnitQuat, Vec3};
use tetherplan::robot::mesh::{load_convex_mesh, resolve_mesh_path};
use tetherplan::robot::urdf::{load_urdf, parse_urdf};
use tetherplan::robot::{Chain, JointKind, Robot};
use tetherplan::Error;

const D: [f64; 6] = [0.1519, 0.0, 0.0, 0.11235, 0.08535, 0.0819];
const A: [f64; 6] = [0.0, -0.24365, -0.21325, 0.0, 0.0, 0.0];
const ALPHA: [f64; 6] = [FRAC_PI_2, 0.0, 0.0, FRAC_PI_2, -FRAC_PI_2, 0.0];
const LEFT_HOME: [f64; 6] = [
    PI / 12.0,
    -FRAC_PI_3,
    -2.0 * FRAC_PI_3,
    -PI,
    -2.0 * FRAC_PI_3,
    0.0,
];
const RIGHT_HOME: [f64; 6] = [
    -PI / 12.0,
    -2.0 * FRAC_PI_3,
    2.0 * FRAC_PI_3,
    0.0,
    2.0 * FRAC_PI_3,
    PI,
];

fn assets() -> PathBuf {
    support::repo_root().join("assets/robots")
}

fn ur3_dual() -> Robot {
    match load_urdf(&assets().join("ur3_dual.urdf")) {
        Ok(robot) => robot,
        Err(e) => panic!("bundled robot does not load: {e}"),
    }
}

fn chain(robot: &Robot, base: &str, tip: &str) -> Chain {
    match Chain::new(robot, base, base, tip) {
        Ok(chain) => chain,
        Err(e) => panic!("chain {base} -> {tip}: {e}"),
    }
}

/// Textbook standard DH: Rz(θ)·Tz(d)·Tx(a)·Rx(α) per joint, written out as matrices.
fn dh_fk(q: &[f64]) -> Matrix4<f64> {
    let mut t = Matrix4::identity();
    for i in 0..6 {
        let (ct, st) = (q[i].cos(), q[i].sin());
        let (ca, sa) = (ALPHA[i].cos(), ALPHA[i].sin());
        #[rustfmt::skip]
        let a = Matrix4::new(
            ct, -st * ca,  st * sa, A[i] * ct,
            st,  ct * ca, -ct * sa, A[i] * st,
            0.0,      sa,       ca, D[i],
            0.0,     0.0,      0.0, 1.0,
        );
        t *= a;
    }
    t
}

fn max_abs_diff(a: &Matrix4<f64>, b: &Matrix4<f64>) -> f64 {
    (a - b).abs().max()
}

fn rx(a: f64) -> UnitQuat {
    UnitQuat::from_axis_angle(&Vec3::x_axis(), a)
}
fn ry(a: f64) -> UnitQuat {
    UnitQuat::from_axis_angle(&Vec3::y_axis(), a)
}
fn rz(a: f64) -> UnitQuat {
    UnitQuat::from_axis_angle(&Vec3::z_axis(), a)
}

#[test]
fn rpy_is_urdf_convention() {
    let (r, p, y) = (0.3, -0.7, 1.9);
    let expected = rz(y) * ry(p) * rx(r);
    let got = iso_xyz_rpy([0.0; 3], [r, p, y]).rotation;
    assert!(got.angle_to(&expected) < 1e-14);
    let xml = r#"<robot name="r"><link name="a"/><link name="b"/>
        <joint name="j" type="fixed"><parent link="a"/><child link="b"/>
        <origin xyz="1 2 3" rpy="0.3 -0.7 1.9"/></joint></robot>"#;
    let robot = parse_urdf(xml, Path::new("."))
        .map_err(|e| e.to_string())
        .unwrap();
    let origin = robot.joints()[0].origin;
    assert!(origin.rotation.angle_to(&expected) < 1e-14);
    assert_eq!(origin.translation.vector, Vec3::new(1.0, 2.0, 3.0));
}

#[test]
fn bundled_robot_structure() {
    let robot = ur3_dual();
    assert_eq!(robot.name, "ur3_dual");
    assert_eq!(robot.links().len(), 27);
    assert_eq!(robot.dof(), 12);
    assert_eq!(robot.links()[robot.root_link()].name, "world");
    let pi = PI;
    // The UR3's own joint ranges, ±360° on every joint (see the README: the ranges quoted
    // from the paper's model do not contain its home configurations in this DH convention).
    let left = [(-2.0 * pi, 2.0 * pi); 6];
    let right = left;
    let names = [
        "shoulder_pan",
        "shoulder_lift",
        "elbow",
        "wrist_1",
        "wrist_2",
        "wrist_3",
    ];
    let effort = [56.0, 56.0, 28.0, 12.0, 12.0, 12.0];
    for (side, limits) in [("left", left), ("right", right)] {
        let arm = chain(
            &robot,
            &format!("{side}_base_link"),
            &format!("{side}_flange"),
        );
        let expected: Vec<String> = names.iter().map(|n| format!("{side}_{n}_joint")).collect();
        assert_eq!(arm.joint_names(), expected);
        for i in 0..6 {
            assert!(
                (arm.lower()[i] - limits[i].0).abs() < 1e-15,
                "{side} joint {i} lower"
            );
            assert!(
                (arm.upper()[i] - limits[i].1).abs() < 1e-15,
                "{side} joint {i} upper"
            );
            let vel = if i < 3 { pi } else { 2.0 * pi };
            assert!((arm.max_velocity()[i] - vel).abs() < 1e-15);
            assert_eq!(arm.max_effort()[i], effort[i]);
        }
        for link in [
            "base_link",
            "shoulder_link",
            "upper_arm_link",
            "forearm_link",
            "wrist_1_link",
            "wrist_2_link",
            "wrist_3_link",
            "flange",
            "gripper_base",
            "finger_a",
            "finger_b",
            "tcp",
        ] {
            assert!(
                robot.link_index(&format!("{side}_{link}")).is_some(),
                "{side}_{link}"
            );
        }
        for link in [
            "base_link",
            "shoulder_link",
            "upper_arm_link",
            "forearm_link",
            "wrist_1_link",
        ] {
            let i = robot
                .link_index(&format!("{side}_{link}"))
                .unwrap_or(usize::MAX);
            assert!(
                !robot.links()[i].collision.is_empty(),
                "{side}_{link} has collision geometry"
            );
        }
    }
}

#[test]
fn arm_fk_equals_textbook_dh() {
    let robot = ur3_dual();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for side in ["left", "right"] {
        let arm = chain(
            &robot,
            &format!("{side}_base_link"),
            &format!("{side}_flange"),
        );
        for _ in 0..100 {
            let q: Vec<f64> = (0..6)
                .map(|_| rng.random_range(-2.0 * PI..2.0 * PI))
                .collect();
            let err = max_abs_diff(&arm.fk(&q).to_homogeneous(), &dh_fk(&q));
            assert!(err < 1e-12, "{side} q={q:?} error {err}");
        }
    }
}

#[test]
fn mount_transforms() {
    let robot = ur3_dual();
    let mut poses = vec![Iso3::identity(); robot.links().len()];
    robot.link_poses(&[0.0; 12], &Iso3::identity(), &mut poses);
    let left = Iso3::from_parts(Translation3::new(0.0, 0.2585, 1.6105), rx(-3.0 * PI / 4.0));
    let right = Iso3::from_parts(
        Translation3::new(0.0, -0.2585, 1.6105),
        rx(3.0 * PI / 4.0) * rz(PI),
    );
    for (name, expected) in [("left_base_link", left), ("right_base_link", right)] {
        let i = robot.link_index(name).unwrap_or(usize::MAX);
        let err = max_abs_diff(&poses[i].to_homogeneous(), &expected.to_homogeneous());
        assert!(err < 1e-12, "{name}: error {err}");
    }
    // The arms point outwards and down, mirror images of each other.
    let lz = left.rotation * Vec3::z();
    let rz_ = right.rotation * Vec3::z();
    assert!(lz.y > 0.7 && lz.z < -0.7 && rz_.y < -0.7 && rz_.z < -0.7);
    let table = robot.link_index("table").unwrap_or(usize::MAX);
    assert!((poses[table].translation.vector - Vec3::new(0.45, 0.0, 1.082)).norm() < 1e-15);
}

#[test]
fn gripper_and_tcp_frames() {
    let robot = ur3_dual();
    for side in ["left", "right"] {
        let flange_to_tcp =
            chain(&robot, &format!("{side}_base_link"), &format!("{side}_tcp")).tip_offset();
        let flange_to_flange = chain(
            &robot,
            &format!("{side}_base_link"),
            &format!("{side}_flange"),
        )
        .tip_offset();
        let offset = flange_to_flange.inverse() * flange_to_tcp;
        let expected = Iso3::from_parts(Translation3::new(0.0, 0.0, 0.0484 + 0.15), rz(FRAC_PI_2));
        assert!(max_abs_diff(&offset.to_homogeneous(), &expected.to_homogeneous()) < 1e-12);
        // Fingers at the fully open 85 mm stroke, one on each side of the TCP along its x.
        let mut poses = vec![Iso3::identity(); robot.links().len()];
        robot.link_poses(&[0.0; 12], &Iso3::identity(), &mut poses);
        let pose = |l: &str| {
            poses[robot
                .link_index(&format!("{side}_{l}"))
                .unwrap_or(usize::MAX)]
        };
        let tcp = pose("tcp");
        let a = tcp.inverse_transform_point(&pose("finger_a").translation.vector.into());
        let b = tcp.inverse_transform_point(&pose("finger_b").translation.vector.into());
        assert!((a.x - b.x - 0.105).abs() < 1e-12 && a.y.abs() < 1e-12 && b.y.abs() < 1e-12);
        assert!(
            a.z < 0.0 && a.z + 0.0225 > 0.0,
            "finger tips reach past the grasp centre"
        );
    }
}

fn home(robot: &Robot) -> Vec<Iso3> {
    let mut q = vec![0.0; robot.dof()];
    for (side, home) in [("left", LEFT_HOME), ("right", RIGHT_HOME)] {
        for (i, n) in [
            "shoulder_pan",
            "shoulder_lift",
            "elbow",
            "wrist_1",
            "wrist_2",
            "wrist_3",
        ]
        .iter()
        .enumerate()
        {
            let j = robot
                .joint_index(&format!("{side}_{n}_joint"))
                .unwrap_or(usize::MAX);
            q[robot.joints()[j].dof_index.unwrap_or(usize::MAX)] = home[i];
        }
    }
    let mut poses = vec![Iso3::identity(); robot.links().len()];
    robot.link_poses(&q, &Iso3::identity(), &mut poses);
    poses
}

#[test]
fn home_tcps_in_front_above_table() {
    let robot = ur3_dual();
    let poses = home(&robot);
    for side in ["left", "right"] {
        let tcp = poses[robot
            .link_index(&format!("{side}_tcp"))
            .unwrap_or(usize::MAX)];
        let p = tcp.translation.vector;
        println!(
            "{side} tcp at home: {p:?}, approach {:?}",
            tcp.rotation * Vec3::z()
        );
        assert!(p.x > 0.05 && p.x < 0.7, "{side} tcp x {}", p.x);
        assert!(p.z > 1.1 && p.z < 1.6, "{side} tcp z {}", p.z);
        assert!(p.y.abs() < 0.6, "{side} tcp y {}", p.y);
    }
}

/// Do links `a` and `b` (indices) collide at `poses`?
fn touch(robot: &Robot, poses: &[Iso3], a: usize, b: usize) -> bool {
    let (la, lb) = (&robot.links()[a], &robot.links()[b]);
    la.collision.iter().any(|sa| {
        lb.collision.iter().any(|sb| {
            let (pa, pb) = (poses[a] * sa.origin, poses[b] * sb.origin);
            intersection_test(&pa, sa.shape.as_ref(), &pb, sb.shape.as_ref()).unwrap_or(true)
        })
    })
}

fn adjacent(robot: &Robot, a: usize, b: usize) -> bool {
    robot
        .joints()
        .iter()
        .any(|j| (j.parent_link, j.child_link) == (a, b) || (j.parent_link, j.child_link) == (b, a))
}

#[test]
fn home_is_collision_free() {
    let robot = ur3_dual();
    let poses = home(&robot);
    let link = |n: &str| robot.link_index(n).unwrap_or(usize::MAX);
    let arm_links = |side: &str| -> Vec<usize> {
        (0..robot.links().len())
            .filter(|&i| robot.links()[i].name.starts_with(side))
            .collect()
    };
    let (table, torso) = (link("table"), link("torso"));
    assert!(!touch(&robot, &poses, table, torso), "table and torso");
    for side in ["left_", "right_"] {
        let links = arm_links(side);
        assert_eq!(links.len(), 12);
        for (k, &a) in links.iter().enumerate() {
            assert!(
                !touch(&robot, &poses, a, table),
                "{} touches the table",
                robot.links()[a].name
            );
            if !adjacent(&robot, a, torso) {
                assert!(
                    !touch(&robot, &poses, a, torso),
                    "{} touches the torso",
                    robot.links()[a].name
                );
            }
            for &b in &links[k + 1..] {
                if !adjacent(&robot, a, b) {
                    let (na, nb) = (&robot.links()[a].name, &robot.links()[b].name);
                    assert!(!touch(&robot, &poses, a, b), "{na} touches {nb}");
                }
            }
        }
    }
    for &a in &arm_links("left_") {
        for &b in &arm_links("right_") {
            assert!(!touch(&robot, &poses, a, b));
        }
    }
    // Adjacent links do overlap (the allowed-collision matrix handles them).
    assert!(touch(
        &robot,
        &poses,
        link("left_upper_arm_link"),
        link("left_forearm_link")
    ));
}

#[test]
fn jacobian_matches_finite_differences() {
    let robot = ur3_dual();
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let h = 1e-6;
    for side in ["left", "right"] {
        let arm = chain(&robot, &format!("{side}_base_link"), &format!("{side}_tcp"));
        for _ in 0..20 {
            let q: Vec<f64> = (0..6).map(|_| rng.random_range(-PI..PI)).collect();
            let jac = arm.jacobian(&q);
            for c in 0..6 {
                let (mut qp, mut qm) = (q.clone(), q.clone());
                qp[c] += h;
                qm[c] -= h;
                let (tp, tm) = (arm.fk(&qp), arm.fk(&qm));
                let lin = (tp.translation.vector - tm.translation.vector) / (2.0 * h);
                let ang = (tp.rotation * tm.rotation.inverse()).scaled_axis() / (2.0 * h);
                for r in 0..3 {
                    assert!((jac[(r, c)] - lin[r]).abs() < 1e-6, "linear ({r},{c})");
                    assert!((jac[(r + 3, c)] - ang[r]).abs() < 1e-6, "angular ({r},{c})");
                }
            }
        }
    }
}

/// Parses `xml` from the assets folder and returns the error text, failing if it parsed.
fn parse_error(xml: &str) -> Error {
    match parse_urdf(xml, &assets()) {
        Ok(_) => panic!("parsed but should not have: {xml}"),
        Err(e) => e,
    }
}

fn one_link(geometry: &str) -> String {
    format!(
        r#"<robot name="r"><link name="body"><collision><geometry>{geometry}</geometry></collision></link></robot>"#
    )
}

fn two_links(joint: &str) -> String {
    format!(r#"<robot name="r"><link name="a"/><link name="b"/>{joint}</robot>"#)
}

#[test]
fn missing_urdf_file() {
    let path = Path::new("/nonexistent/dir/robot.urdf");
    match load_urdf(path) {
        Err(Error::Io { path: p, .. }) => assert_eq!(p, path),
        other => panic!("expected an I/O error, got {other:?}"),
    }
}

#[test]
fn malformed_xml() {
    match parse_error(r#"<robot name="r"><link name="a"></robot>"#) {
        Error::Urdf { path, .. } => assert_eq!(path, Path::new("<string>")),
        other => panic!("{other:?}"),
    }
}

#[test]
fn errors_name_the_file() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("robot_model_errors");
    std::fs::create_dir_all(&dir)
        .map_err(|e| e.to_string())
        .unwrap();
    let file = dir.join("bad.urdf");
    std::fs::write(&file, one_link(r#"<box size="1 -2 3"/>"#))
        .map_err(|e| e.to_string())
        .unwrap();
    let err = load_urdf(&file)
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default();
    assert!(
        err.contains("bad.urdf") && err.contains("`body`") && err.contains("box size y"),
        "{err}"
    );
}

#[test]
fn unknown_and_unsupported_joint_types() {
    let joint = |kind: &str| {
        two_links(&format!(
            r#"<joint name="j1" type="{kind}"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint>"#
        ))
    };
    assert!(matches!(
        parse_error(&joint("telescopic")),
        Error::Urdf { .. }
    ));
    for kind in ["floating", "planar"] {
        let err = parse_error(&joint(kind));
        let text = err.to_string();
        assert!(matches!(err, Error::Urdf { .. }));
        assert!(
            text.contains("`j1`") && text.contains("unsupported joint type") && text.contains(kind),
            "{text}"
        );
    }
}

#[test]
fn zero_axis_and_bad_limits() {
    let err = parse_error(&two_links(
        r#"<joint name="spin" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 0"/></joint>"#,
    ));
    let text = err.to_string();
    assert!(
        matches!(err, Error::Urdf { .. }) && text.contains("`spin`") && text.contains("axis"),
        "{text}"
    );
    let err = parse_error(&two_links(
        r#"<joint name="lift" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 1 0"/>
           <limit lower="1" upper="-1" velocity="1" effort="1"/></joint>"#,
    ));
    assert!(err.to_string().contains("`lift`"), "{err}");
    let err = parse_error(&two_links(
        r#"<joint name="j" type="fixed"><parent link="a"/><child link="nowhere"/></joint>"#,
    ));
    assert!(err.to_string().contains("`nowhere`"), "{err}");
}

#[test]
fn joint_axis_limits_and_continuous() {
    let robot = parse_urdf(
        &two_links(
            r#"<joint name="spin" type="continuous"><parent link="a"/><child link="b"/>
               <axis xyz="0 0 2"/><limit velocity="3" effort="4"/></joint>"#,
        ),
        Path::new("."),
    )
    .map_err(|e| e.to_string())
    .unwrap();
    let j = &robot.joints()[0];
    assert_eq!(j.kind, JointKind::Continuous);
    assert_eq!(j.axis.into_inner(), Vec3::z());
    assert_eq!(
        (j.lower, j.upper, j.max_velocity, j.max_effort),
        (-2.0 * PI, 2.0 * PI, 3.0, 4.0)
    );
}

#[test]
fn bad_dimensions_are_named() {
    for (geometry, field) in [
        (r#"<box size="0.1 -0.2 0.3"/>"#, "box size y"),
        (r#"<cylinder radius="0" length="1"/>"#, "cylinder radius"),
        (r#"<sphere radius="nan"/>"#, "sphere radius"),
        (r#"<capsule radius="0.1" length="-1"/>"#, "capsule length"),
    ] {
        let err = parse_error(&one_link(geometry));
        let text = err.to_string();
        assert!(
            matches!(err, Error::Urdf { .. }) && text.contains("`body`") && text.contains(field),
            "{text}"
        );
    }
}

#[test]
fn primitive_shapes_in_link_frame() {
    let robot = parse_urdf(
        r#"<robot name="r"><link name="body">
            <collision><origin xyz="1 0 0"/><geometry><cylinder radius="0.1" length="0.4"/></geometry></collision>
            <collision><geometry><capsule radius="0.1" length="0.4"/></geometry></collision>
            <collision><geometry><box size="0.2 0.4 0.6"/></geometry></collision>
            <collision><geometry><sphere radius="0.25"/></geometry></collision>
        </link></robot>"#,
        Path::new("."),
    )
    .map_err(|e| e.to_string())
    .unwrap();
    let shapes = &robot.links()[0].collision;
    let extents: Vec<Vec3> = shapes
        .iter()
        .map(|s| s.shape.compute_aabb(&s.origin).half_extents())
        .collect();
    let close = |a: Vec3, b: [f64; 3]| (a - Vec3::from(b)).norm() < 1e-12;
    assert!(
        close(extents[0], [0.1, 0.1, 0.2]),
        "cylinder along z: {:?}",
        extents[0]
    );
    assert!(
        close(extents[1], [0.1, 0.1, 0.3]),
        "capsule along z: {:?}",
        extents[1]
    );
    assert!(close(extents[2], [0.1, 0.2, 0.3]));
    assert!(close(extents[3], [0.25, 0.25, 0.25]));
    assert_eq!(
        shapes[0].source,
        Shape::Cylinder {
            radius: 0.1,
            length: 0.4
        }
    );
    let frame = shapes[0].source_frame();
    assert!(
        max_abs_diff(
            &frame.to_homogeneous(),
            &iso_xyz_rpy([1.0, 0.0, 0.0], [0.0; 3]).to_homogeneous()
        ) < 1e-15
    );
}

fn bounds(shape: &parry3d_f64::shape::SharedShape) -> ([f64; 3], [f64; 3]) {
    let aabb = shape.compute_local_aabb();
    (aabb.mins.coords.into(), aabb.maxs.coords.into())
}

fn assert_bounds(got: ([f64; 3], [f64; 3]), mins: [f64; 3], maxs: [f64; 3]) {
    for i in 0..3 {
        assert!(
            (got.0[i] - mins[i]).abs() < 1e-6 && (got.1[i] - maxs[i]).abs() < 1e-6,
            "{got:?} vs {mins:?} {maxs:?}"
        );
    }
}

fn mesh(name: &str, scale: [f64; 3]) -> parry3d_f64::shape::SharedShape {
    match load_convex_mesh(&assets().join("meshes").join(name), scale) {
        Ok(shape) => shape,
        Err(e) => panic!("{e}"),
    }
}

#[test]
fn meshes_load_with_scale() {
    assert_bounds(
        bounds(&mesh("test_cube.stl", [1.0; 3])),
        [-0.05; 3],
        [0.05; 3],
    );
    assert_bounds(
        bounds(&mesh("test_cube.stl", [2.0, 1.0, 0.5])),
        [-0.1, -0.05, -0.025],
        [0.1, 0.05, 0.025],
    );
    assert_bounds(
        bounds(&mesh("test_tetra.obj", [1.0; 3])),
        [0.0; 3],
        [0.2, 0.1, 0.3],
    );
    assert_bounds(
        bounds(&mesh("test_tetra.obj", [-1.0, 1.0, 1.0])),
        [-0.2, 0.0, 0.0],
        [0.0, 0.1, 0.3],
    );
    // The COLLADA node places the box at (1, 2, 3).
    assert_bounds(
        bounds(&mesh("test_box.dae", [1.0; 3])),
        [1.0, 2.0, 3.0],
        [1.3, 2.2, 3.1],
    );
    assert_bounds(
        bounds(&mesh("test_box.dae", [0.5; 3])),
        [0.5, 1.0, 1.5],
        [0.65, 1.1, 1.55],
    );
}

#[test]
fn mesh_errors() {
    let flat = load_convex_mesh(&assets().join("meshes/test_flat.stl"), [1.0; 3]);
    assert!(
        matches!(&flat, Err(Error::Mesh { message, .. }) if message.contains("degenerate")),
        "{flat:?}"
    );
    let zero = load_convex_mesh(&assets().join("meshes/test_cube.stl"), [1.0, 0.0, 1.0]);
    assert!(matches!(zero, Err(Error::Mesh { .. })));
    let err = parse_error(&one_link(r#"<mesh filename="meshes/absent.stl"/>"#));
    match err {
        Error::Mesh { path, message } => {
            assert_eq!(path, assets().join("meshes/absent.stl"));
            assert!(
                message.contains("`body`") && message.contains("not found"),
                "{message}"
            );
        }
        other => panic!("{other:?}"),
    }
    let err = parse_error(&one_link(r#"<mesh filename="meshes/test_flat.stl"/>"#));
    assert!(
        matches!(&err, Error::Mesh { message, .. } if message.contains("`body`") && message.contains("degenerate"))
    );
    let err = parse_error(&one_link(
        r#"<mesh filename="package://no_such_package/x.stl"/>"#,
    ));
    assert!(
        matches!(&err, Error::Mesh { message, .. } if message.contains("no_such_package")),
        "{err}"
    );
}

#[test]
fn mesh_paths_resolve() {
    let base = assets();
    let ok = |f: &str| {
        resolve_mesh_path(f, &base)
            .map_err(|e| e.to_string())
            .unwrap()
    };
    assert_eq!(ok("meshes/a.stl"), base.join("meshes/a.stl"));
    assert_eq!(ok("/abs/a.stl"), PathBuf::from("/abs/a.stl"));
    assert_eq!(ok("file:///abs/a.stl"), PathBuf::from("/abs/a.stl"));
    // The URDF's own folder is called `robots`; `meshes` is a folder next to the URDF.
    assert_eq!(
        ok("package://robots/meshes/a.stl"),
        base.join("meshes/a.stl")
    );
    assert_eq!(ok("package://meshes/a.stl"), base.join("meshes/a.stl"));
    // An ancestor's sub-folder: `assets/robots` from the `meshes` folder.
    assert_eq!(
        resolve_mesh_path("package://robots/x.stl", &base.join("meshes"))
            .map_err(|e| e.to_string())
            .unwrap(),
        base.join("x.stl")
    );
    assert!(resolve_mesh_path("package:///x.stl", &base).is_err());
}

#[test]
fn ros_like_package_layout_loads() {
    let ws = Path::new(env!("CARGO_TARGET_TMPDIR")).join("robot_model_ws");
    let pkg = ws.join("src/my_robot");
    for dir in ["urdf", "meshes"] {
        std::fs::create_dir_all(pkg.join(dir))
            .map_err(|e| e.to_string())
            .unwrap();
    }
    std::fs::copy(
        assets().join("meshes/test_cube.stl"),
        pkg.join("meshes/cube.stl"),
    )
    .map_err(|e| e.to_string())
    .unwrap();
    let urdf = r#"<robot name="pkg"><link name="body">
        <collision><geometry><mesh filename="package://my_robot/meshes/cube.stl" scale="1 2 3"/></geometry></collision>
        <collision><geometry><mesh filename="../meshes/cube.stl"/></geometry></collision>
        </link></robot>"#;
    let file = pkg.join("urdf/robot.urdf");
    std::fs::write(&file, urdf)
        .map_err(|e| e.to_string())
        .unwrap();
    let robot = load_urdf(&file).map_err(|e| e.to_string()).unwrap();
    let shapes = &robot.links()[0].collision;
    assert_eq!(shapes.len(), 2);
    match &shapes[0].source {
        Shape::Mesh { path, scale } => {
            assert_eq!(path, &pkg.join("meshes/cube.stl"));
            assert_eq!(scale, &[1.0, 2.0, 3.0]);
        }
        other => panic!("{other:?}"),
    }
    assert_bounds(
        bounds(&shapes[0].shape),
        [-0.05, -0.1, -0.15],
        [0.05, 0.1, 0.15],
    );
    assert_bounds(bounds(&shapes[1].shape), [-0.05; 3], [0.05; 3]);
}

#[test]
fn rotations_agree_with_rotation_matrices() {
    // Guards the mount rpy values written in the URDF: rotx(3π/4)·rotz(π) = rpy(−3π/4, 0, π).
    let a = Rotation3::from_axis_angle(&Vec3::x_axis(), 3.0 * PI / 4.0)
        * Rotation3::from_axis_angle(&Vec3::z_axis(), PI);
    let b = iso_xyz_rpy([0.0; 3], [-3.0 * PI / 4.0, 0.0, PI])
        .rotation
        .to_rotation_matrix();
    assert!((a.matrix() - b.matrix()).abs().max() < 1e-15);
}

#[test]
fn collision_geometry_covers_the_arm_skeleton() {
    // The UR3's physical centre line: up the base axis, out along the joint 2 axis by the
    // shoulder offset (0.1198), along the upper arm, back by the elbow offset (−0.0925),
    // along the forearm, to the wrist axes and the gripper body. Every point of it must lie
    // inside the collision geometry of the arm, at any configuration.
    let robot = ur3_dual();
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let (upper, fore) = (0.1198, 0.1198 - 0.0925);
    let links = [
        "base_link",
        "upper_arm_link",
        "forearm_link",
        "wrist_1_link",
        "wrist_2_link",
        "wrist_3_link",
        "flange",
        "gripper_base",
    ];
    for side in ["left", "right"] {
        let arm_links: Vec<usize> = (0..robot.links().len())
            .filter(|&i| robot.links()[i].name.starts_with(side))
            .collect();
        for _ in 0..20 {
            let q: Vec<f64> = (0..robot.dof())
                .map(|_| rng.random_range(-PI..PI))
                .collect();
            let mut poses = vec![Iso3::identity(); robot.links().len()];
            robot.link_poses(&q, &Iso3::identity(), &mut poses);
            let frame: Vec<(Vec3, Vec3)> = links
                .iter()
                .map(|l| {
                    let p = poses[robot
                        .link_index(&format!("{side}_{l}"))
                        .unwrap_or(usize::MAX)];
                    (p.translation.vector, p.rotation * Vec3::z())
                })
                .collect();
            let at = |k: usize, dz: f64| frame[k].0 + frame[k].1 * dz;
            let skeleton = [
                at(0, 0.01),
                at(1, 0.0),
                at(1, upper),
                at(2, upper),
                at(2, fore),
                at(3, fore),
                at(4, 0.0),
                at(5, 0.0),
                at(6, 0.0),
                at(7, 0.095),
            ];
            for (k, seg) in skeleton.windows(2).enumerate() {
                for s in 0..=20 {
                    let p = nalgebra::Point3::from(seg[0].lerp(&seg[1], f64::from(s) / 20.0));
                    let inside = arm_links.iter().any(|&l| {
                        robot.links()[l]
                            .collision
                            .iter()
                            .any(|c| c.shape.as_ref().contains_point(&(poses[l] * c.origin), &p))
                    });
                    assert!(
                        inside,
                        "{side}: skeleton point {p} of segment {k} (step {s}) is outside the arm"
                    );
                }
            }
        }
    }
}

/// Writes a binary STL of `triangles` to the test temporary folder.
fn write_binary_stl(name: &str, triangles: &[[[f32; 3]; 3]]) -> PathBuf {
    let mut bytes = vec![0u8; 80];
    bytes.extend_from_slice(&u32::try_from(triangles.len()).unwrap_or(0).to_le_bytes());
    for tri in triangles {
        bytes.extend_from_slice(&[0u8; 12]);
        for v in tri.iter().flatten() {
            bytes.extend_from_slice(&v.to_le_bytes());
        }
        bytes.extend_from_slice(&[0u8; 2]);
    }
    let path = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    std::fs::write(&path, bytes)
        .map_err(|e| e.to_string())
        .unwrap();
    path
}

#[test]
fn large_meshes_keep_their_extent() {
    // A cube surface in 6 × 80 × 80 quads (≈ 39 000 distinct vertices): corners are kept
    // exactly by the reduction to extreme points.
    let n = 80;
    let mut tris = Vec::new();
    for axis in 0..3 {
        for side in [-1.0f32, 1.0] {
            let p = |i: usize, j: usize| {
                let (u, v) = (
                    i as f32 / n as f32 * 2.0 - 1.0,
                    j as f32 / n as f32 * 2.0 - 1.0,
                );
                let mut c = [0.0; 3];
                c[axis] = side;
                c[(axis + 1) % 3] = u;
                c[(axis + 2) % 3] = v;
                c
            };
            for i in 0..n {
                for j in 0..n {
                    tris.push([p(i, j), p(i + 1, j), p(i + 1, j + 1)]);
                    tris.push([p(i, j), p(i + 1, j + 1), p(i, j + 1)]);
                }
            }
        }
    }
    let cube = load_convex_mesh(&write_binary_stl("big_cube.stl", &tris), [0.1, 0.2, 0.3]);
    let cube = cube.map_err(|e| e.to_string()).unwrap();
    assert_bounds(bounds(&cube), [-0.1, -0.2, -0.3], [0.1, 0.2, 0.3]);
    // A UV sphere of radius 1 with 40 000 vertices: the hull stays inside it and loses
    // less than 0.2 % of its extent.
    let (nu, nv) = (400, 100);
    let s = |i: usize, j: usize| {
        let (u, v) = (
            i as f32 / nu as f32 * std::f32::consts::TAU,
            j as f32 / nv as f32 * std::f32::consts::PI,
        );
        [v.sin() * u.cos(), v.sin() * u.sin(), v.cos()]
    };
    let mut tris = Vec::new();
    for i in 0..nu {
        for j in 0..nv {
            tris.push([s(i, j), s(i + 1, j), s(i + 1, j + 1)]);
            tris.push([s(i, j), s(i + 1, j + 1), s(i, j + 1)]);
        }
    }
    let sphere = load_convex_mesh(&write_binary_stl("big_sphere.stl", &tris), [1.0; 3]);
    let sphere = sphere.map_err(|e| e.to_string()).unwrap();
    let (lo, hi) = bounds(&sphere);
    for i in 0..3 {
        assert!(
            lo[i] < -0.998 && lo[i] >= -1.000_001 && hi[i] > 0.998 && hi[i] <= 1.000_001,
            "{lo:?} {hi:?}"
        );
    }
}
