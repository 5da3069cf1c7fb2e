//! Antipodal grasp sampling on primitive and mesh tools with the bundled gripper.

mod support;

use parry3d_f64::query::{intersection_test, Ray};
use std::path::PathBuf;
use tetherplan::config::Shape;
use tetherplan::grasp::Grasp;
use tetherplan::grasp::{combine, sample_grasps, GraspSamplerSettings, Gripper, SceneGrasps};
use tetherplan::math::{iso_xyz_rpy, Iso3, Point3, Vec3};
use tetherplan::robot::urdf::load_urdf;
use tetherplan::robot::{LinkShape, Robot};
use tetherplan::Error;

fn assets() -> PathBuf {
    support::repo_root().join("assets")
}

fn robot() -> Robot {
    load_urdf(&assets().join("robots/ur3_dual.urdf")).unwrap()
}

fn gripper(robot: &Robot, side: &str) -> Gripper {
    let index = |name: &str| robot.link_index(&format!("{side}_{name}")).unwrap();
    let links: Vec<usize> = ["gripper_base", "finger_a", "finger_b", "tcp"]
        .iter()
        .map(|n| index(n))
        .collect();
    Gripper::from_robot(robot, index("tcp"), &links).unwrap()
}

fn shape(source: Shape, frame: Iso3) -> LinkShape {
    LinkShape::from_source(source, frame).unwrap()
}

/// The bundled screwdriver (assets/scenes/paper.toml): handle along z, shaft below it.
fn screwdriver() -> Vec<LinkShape> {
    vec![
        shape(
            Shape::Cylinder {
                radius: 0.016,
                length: 0.15,
            },
            Iso3::identity(),
        ),
        shape(
            Shape::Cylinder {
                radius: 0.004,
                length: 0.10,
            },
            Iso3::translation(0.0, 0.0, -0.125),
        ),
    ]
}

fn closing_axis(g: &Grasp) -> Vec3 {
    g.pose.rotation * Vec3::x()
}

/// Independent re-check with parry: does any gripper shape touch any tool shape?
fn collides(gripper: &Gripper, tool: &[LinkShape], tcp: &Iso3) -> bool {
    gripper.shapes.iter().any(|g| {
        tool.iter()
            .any(|t| intersection_test(&(tcp * g.origin), &*g.shape, &t.origin, &*t.shape).unwrap())
    })
}

/// Width of the tool along the grasp's closing axis through its centre, from two rays.
fn width(tool: &[LinkShape], g: &Grasp) -> f64 {
    let centre = Point3::from(g.pose.translation.vector);
    let x = closing_axis(g);
    let entry = |dir: Vec3| {
        let ray = Ray::new(centre + dir, -dir);
        tool.iter()
            .filter_map(|s| s.shape.cast_ray(&s.origin, &ray, 1.0, true))
            .fold(f64::INFINITY, f64::min)
    };
    2.0 - entry(x) - entry(-x)
}

#[test]
fn gripper_geometry_comes_from_the_urdf() {
    let robot = robot();
    let g = gripper(&robot, "left");
    // Body cylinder, palm box and two fingers.
    assert_eq!(g.shapes.len(), 4);
    let fingers: Vec<&LinkShape> = g
        .shapes
        .iter()
        .filter(|s| {
            s.source
                == Shape::Box {
                    size: [0.02, 0.02, 0.045],
                }
        })
        .collect();
    assert_eq!(fingers.len(), 2);
    for f in fingers {
        let t = f.origin.translation.vector;
        // Inner faces 42.5 mm from the TCP: an 85 mm opening; pads reach 5 mm past the TCP.
        assert!((t.x.abs() - 0.0525).abs() < 1e-9, "{t:?}");
        assert!((t.z + 0.0175).abs() < 1e-9, "{t:?}");
    }
    // The right gripper is the same in its own TCP frame.
    let r = gripper(&robot, "right");
    for (a, b) in g.shapes.iter().zip(&r.shapes) {
        assert!((a.origin.translation.vector - b.origin.translation.vector).norm() < 1e-9);
    }
    // The scene's hand-written `front` grasp is collision-free.
    let front = iso_xyz_rpy([0.0; 3], [90f64.to_radians(), 0.0, 90f64.to_radians()]);
    assert!(!g.collides(&front, &screwdriver()).unwrap());
    assert!(collides(
        &g,
        &screwdriver(),
        &Iso3::translation(0.0, 0.0, 0.2)
    ));
}

#[test]
fn gripper_errors() {
    let robot = robot();
    let tcp = robot.link_index("left_tcp").unwrap();
    let n = robot.links().len();
    assert!(matches!(
        Gripper::from_robot(&robot, tcp, &[n]),
        Err(Error::Robot(m)) if m.contains("out of range")
    ));
    let shoulder = robot.link_index("left_base_link").unwrap();
    assert!(matches!(
        Gripper::from_robot(&robot, tcp, &[shoulder]),
        Err(Error::Robot(m)) if m.contains("rigidly")
    ));
    assert!(matches!(
        Gripper::from_robot(&robot, tcp, &[tcp]),
        Err(Error::Robot(m)) if m.contains("no collision shapes")
    ));
}

#[test]
fn screwdriver_grasps_are_antipodal_and_collision_free() {
    let robot = robot();
    let gripper = gripper(&robot, "left");
    let tool = screwdriver();
    let settings = GraspSamplerSettings::default();
    let grasps = sample_grasps(&tool, &gripper, &settings).unwrap();
    assert!(grasps.len() >= 10, "{} grasps", grasps.len());
    assert!(grasps.len() <= settings.max_grasps);
    for (i, g) in grasps.iter().enumerate() {
        assert_eq!(g.name, format!("sampled_{i:03}"));
        let x = closing_axis(g);
        assert!(
            x.z.abs() < 1e-3,
            "{}: closing axis {x:?} not across the handle",
            g.name
        );
        let c = g.pose.translation.vector;
        assert!(
            c.xy().norm() < 0.016,
            "{}: centre {c:?} off the axis",
            g.name
        );
        assert!((-0.175..=0.075).contains(&c.z), "{}: centre {c:?}", g.name);
        let w = width(&tool, g);
        assert!(
            w > 0.0 && w <= settings.stroke - settings.clearance,
            "{}: {w}",
            g.name
        );
        assert!(!collides(&gripper, &tool, &g.pose), "{} collides", g.name);
        // The approach is across the closing axis.
        assert!((g.pose.rotation * Vec3::z()).dot(&x).abs() < 1e-9);
    }
    // Rolls about the closing axis give several approach directions.
    let approaches = grasps
        .iter()
        .map(|g| g.pose.rotation * Vec3::z())
        .filter(|z| z.z.abs() > 0.5)
        .count();
    assert!(approaches > 0 && approaches < grasps.len());
    // No two grasps are duplicates.
    for (i, a) in grasps.iter().enumerate() {
        for b in &grasps[i + 1..] {
            let d = (a.pose.translation.vector - b.pose.translation.vector).norm();
            let angle = a.pose.rotation.angle_to(&b.pose.rotation);
            assert!(d >= settings.dedup_distance || angle >= settings.dedup_angle_deg.to_radians());
        }
    }
}

#[test]
fn sampling_is_deterministic_under_the_seed() {
    let robot = robot();
    let gripper = gripper(&robot, "right");
    let tool = screwdriver();
    let settings = GraspSamplerSettings {
        samples: 80,
        ..Default::default()
    };
    let a = sample_grasps(&tool, &gripper, &settings).unwrap();
    let b = sample_grasps(&tool, &gripper, &settings).unwrap();
    assert!(!a.is_empty());
    assert_eq!(a, b);
    let other = GraspSamplerSettings {
        seed: 7,
        ..settings
    };
    let c = sample_grasps(&tool, &gripper, &other).unwrap();
    assert!(!c.is_empty());
    assert_ne!(a, c);
}

#[test]
fn box_wider_than_the_stroke_is_grasped_across_its_narrow_side_only() {
    let robot = robot();
    let gripper = gripper(&robot, "left");
    let tool = vec![shape(
        Shape::Box {
            size: [0.12, 0.03, 0.06],
        },
        Iso3::identity(),
    )];
    let grasps = sample_grasps(&tool, &gripper, &GraspSamplerSettings::default()).unwrap();
    assert!(!grasps.is_empty());
    for g in &grasps {
        // Never across the 0.12 m side: across the 0.03 m (y) or the 0.06 m (z) one.
        let x = closing_axis(g);
        assert!(x.x.abs() < 1e-9, "{}: closing axis {x:?}", g.name);
        let expected = if x.y.abs() > 0.5 { 0.03 } else { 0.06 };
        assert!((width(&tool, g) - expected).abs() < 1e-6, "{}", g.name);
        assert!(!collides(&gripper, &tool, &g.pose));
    }
    assert!(grasps.iter().any(|g| closing_axis(g).y.abs() > 1.0 - 1e-9));
}

#[test]
fn sphere_larger_than_the_stroke_has_no_grasp() {
    let robot = robot();
    let gripper = gripper(&robot, "left");
    let tool = vec![shape(Shape::Sphere { radius: 0.05 }, Iso3::identity())];
    let grasps = sample_grasps(&tool, &gripper, &GraspSamplerSettings::default()).unwrap();
    assert!(grasps.is_empty());
    // A smaller ball fits.
    let small = vec![shape(Shape::Sphere { radius: 0.03 }, Iso3::identity())];
    assert!(
        !sample_grasps(&small, &gripper, &GraspSamplerSettings::default())
            .unwrap()
            .is_empty()
    );
}

#[test]
fn mesh_tool_is_grasped_across_its_sides() {
    let robot = robot();
    let gripper = gripper(&robot, "left");
    // The 0.1 m test cube scaled into a 0.04 × 0.04 × 0.15 bar, placed off the origin.
    let tool = vec![shape(
        Shape::Mesh {
            path: assets().join("robots/meshes/test_cube.stl"),
            scale: [0.4, 0.4, 1.5],
        },
        Iso3::translation(0.1, 0.0, 0.0),
    )];
    let grasps = sample_grasps(&tool, &gripper, &GraspSamplerSettings::default()).unwrap();
    assert!(grasps.len() >= 5, "{} grasps", grasps.len());
    for g in &grasps {
        let x = closing_axis(g);
        assert!(x.z.abs() < 1e-6, "{}: closing axis {x:?}", g.name);
        assert!((width(&tool, g) - 0.04).abs() < 1e-6);
        assert!(!collides(&gripper, &tool, &g.pose));
    }
}

#[test]
fn bad_input_is_an_error() {
    let robot = robot();
    let gripper = gripper(&robot, "left");
    let ok = GraspSamplerSettings::default();
    assert!(matches!(
        sample_grasps(&[], &gripper, &ok),
        Err(Error::Invalid { field, message }) if field == "tool.shapes" && message.contains("no collision shapes")
    ));
    let tool = screwdriver();
    let cases = [
        (
            "stroke",
            GraspSamplerSettings {
                stroke: 0.0,
                ..ok.clone()
            },
        ),
        (
            "stroke",
            GraspSamplerSettings {
                stroke: f64::NAN,
                ..ok.clone()
            },
        ),
        (
            "min_width",
            GraspSamplerSettings {
                min_width: -1.0,
                ..ok.clone()
            },
        ),
        (
            "stroke",
            GraspSamplerSettings {
                min_width: 0.09,
                ..ok.clone()
            },
        ),
        (
            "samples",
            GraspSamplerSettings {
                samples: 0,
                ..ok.clone()
            },
        ),
        (
            "rolls",
            GraspSamplerSettings {
                rolls: 0,
                ..ok.clone()
            },
        ),
        (
            "friction_cone_deg",
            GraspSamplerSettings {
                friction_cone_deg: 90.0,
                ..ok.clone()
            },
        ),
        (
            "reference",
            GraspSamplerSettings {
                reference: Some(Vec3::new(f64::NAN, 0.0, 0.0)),
                ..ok.clone()
            },
        ),
    ];
    for (field, settings) in cases {
        match sample_grasps(&tool, &gripper, &settings) {
            Err(Error::Invalid { field: named, .. }) => {
                assert_eq!(named, format!("grasp_sampler.{field}"))
            }
            other => panic!("{field}: {other:?}"),
        }
    }
}

#[test]
fn scene_grasps_add_to_or_replace_sampled_ones() {
    let grasp = |name: &str| Grasp {
        name: name.to_string(),
        pose: Iso3::identity(),
    };
    let scene = vec![grasp("front")];
    let sampled = vec![grasp("sampled_000"), grasp("sampled_001")];
    let names = |g: Vec<Grasp>| g.into_iter().map(|g| g.name).collect::<Vec<_>>();
    assert_eq!(
        names(combine(&scene, sampled.clone(), SceneGrasps::Add)),
        ["front", "sampled_000", "sampled_001"]
    );
    assert_eq!(
        names(combine(&scene, sampled.clone(), SceneGrasps::Replace)),
        ["front"]
    );
    assert_eq!(
        names(combine(&[], sampled, SceneGrasps::Replace)),
        ["sampled_000", "sampled_001"]
    );
}
