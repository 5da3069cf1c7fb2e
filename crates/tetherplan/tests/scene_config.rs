//! Scene TOML: parsing, defaults, path resolution and every kind of error.

mod support;

use std::path::PathBuf;

use tetherplan::regrasp::graph::{CostModel, Costs};
use tetherplan::scene::{
    load_scene, parse_scene, IkKind, ReferenceDirection, SceneConfig, Shape, TaskMode,
};
use tetherplan::Error;

/// A complete scene that leaves every optional field out.
const MINIMAL: &str = r#"
[robot]
urdf = "robots/tiny.urdf"

[[robot.groups]]
name = "left_arm"
base_link = "left_base"
tip_link = "left_tcp"
ik = "ur"
home_deg = [15.0, -60.0, -120.0, -180.0, -120.0, 0.0]

[[robot.groups]]
name = "right_arm"
base_link = "right_base"
tip_link = "right_tcp"
ik = "numeric"
home_deg = [-15.0, -120.0, 120.0, 0.0, 120.0, 180.0]

[tool]
name = "screwdriver"
mass_kg = 0.3
connection_point = [0.0, 0.0, 0.075]

[[tool.shapes]]
type = "cylinder"
radius = 0.016
length = 0.15

[[tool.shapes]]
type = "sphere"
radius = 0.01
pose = { xyz = [0.0, 0.0, -0.125] }

[tool.start]
xyz = [0.40, 0.0, 1.30]

[balancer]
anchor = [0.40, 0.0, 1.85]

[task]
arm = "left_arm"

[task.goal]
xyz = [0.45, 0.10, 1.25]
rpy_deg = [0.0, 90.0, 0.0]
"#;

/// A temporary directory holding the files a scene refers to.
struct Fixture {
    dir: tempfile::TempDir,
}

impl Fixture {
    fn new() -> Fixture {
        let dir = tempfile::tempdir().expect("temp dir");
        std::fs::create_dir(dir.path().join("robots")).expect("robots dir");
        std::fs::write(
            dir.path().join("robots/tiny.urdf"),
            r#"<robot name="tiny"><link name="base"/></robot>"#,
        )
        .expect("write URDF");
        std::fs::write(
            dir.path().join("robots/tiny.srdf"),
            "<robot name=\"tiny\"/>",
        )
        .expect("write SRDF");
        std::fs::write(
            dir.path().join("handle.stl"),
            "solid handle\nendsolid handle\n",
        )
        .expect("write mesh");
        Fixture { dir }
    }

    fn scene_file(&self) -> PathBuf {
        self.dir.path().join("scene.toml")
    }

    fn parse(&self, text: &str) -> tetherplan::Result<SceneConfig> {
        parse_scene(text, &self.scene_file())
    }
}

/// `MINIMAL` with `old` (which must occur in it) replaced by `new`.
fn edit(old: &str, new: &str) -> String {
    assert!(MINIMAL.contains(old), "`{old}` is not in the minimal scene");
    MINIMAL.replacen(old, new, 1)
}

/// `MINIMAL` with `extra` appended (new tables or array entries).
fn append(extra: &str) -> String {
    format!("{MINIMAL}\n{extra}")
}

/// Parses `text`, expects an `Error::Scene` and returns its field and message.
fn scene_error(text: &str) -> (String, String) {
    let fixture = Fixture::new();
    match fixture.parse(text) {
        Err(Error::Scene {
            file,
            field,
            message,
        }) => {
            assert_eq!(file, fixture.scene_file());
            (field, message)
        }
        Err(other) => panic!("expected Error::Scene, got {other:?}"),
        Ok(_) => panic!("expected Error::Scene, the scene parsed"),
    }
}

fn assert_field(text: &str, expected_field: &str) -> String {
    let (field, message) = scene_error(text);
    assert_eq!(field, expected_field, "message: {message}");
    message
}

#[test]
fn minimal_scene_parses_with_defaults() {
    let fixture = Fixture::new();
    let scene = fixture.parse(MINIMAL).expect("minimal scene parses");

    assert_eq!(scene.file, fixture.scene_file());
    assert_eq!(
        scene.robot.urdf,
        fixture.dir.path().join("robots/tiny.urdf")
    );
    assert_eq!(scene.robot.srdf, None);
    assert_eq!(scene.robot.groups.len(), 2);
    assert_eq!(scene.robot.groups[0].ik, IkKind::Ur);
    assert_eq!(scene.robot.groups[1].ik, IkKind::Numeric);
    let right = scene.robot.group("right_arm").expect("right_arm group");
    assert_eq!(right.tip_link, "right_tcp");
    let home = right.home_rad();
    assert_eq!(home.len(), 6);
    assert!((home[5] - std::f64::consts::PI).abs() < 1e-12);

    assert_eq!(scene.tool.center_of_mass, [0.0; 3]);
    assert_eq!(
        scene.tool.shapes[0].shape,
        Shape::Cylinder {
            radius: 0.016,
            length: 0.15
        }
    );
    assert_eq!(scene.tool.shapes[0].pose.xyz, [0.0; 3]);
    assert_eq!(scene.tool.shapes[0].pose.rpy_deg, [0.0; 3]);
    assert_eq!(scene.tool.shapes[1].shape, Shape::Sphere { radius: 0.01 });
    assert_eq!(scene.tool.shapes[1].pose.xyz, [0.0, 0.0, -0.125]);
    assert_eq!(scene.tool.start.rpy_deg, [0.0; 3]);

    let b = &scene.balancer;
    assert_eq!(b.reference, ReferenceDirection::WorldZ);
    assert_eq!(b.threshold_deg, 95.0);
    assert!((b.threshold_rad() - 95f64.to_radians()).abs() < 1e-15);
    assert_eq!(b.tension_n, 3.0);
    assert_eq!(b.cable_radius, 0.004);
    assert_eq!(b.grasp_clearance, 0.04);

    assert!(scene.environment.is_empty());
    assert_eq!(scene.task.arm, "left_arm");
    assert_eq!(scene.task.mode, TaskMode::Constrained);
    assert_eq!(scene.task.approach_distance, 0.08);
    assert!(scene.task.grasps.is_empty());

    assert_eq!(scene.planner.name, "RRTConnect");
    assert_eq!(scene.planner.time_limit_s, 1.0);
    assert!(scene.planner.simplify);
    assert_eq!(scene.planner.resolution, 0.005);
    assert_eq!(scene.planner.seed, 1);
    assert_eq!(scene.planner.max_blend_deviation_deg, 0.25);
    assert!(scene.planner.params.is_empty());
    assert_eq!(scene.certify.max_joint_step_deg, 0.5);
    assert!((scene.certify.max_joint_step_rad() - 0.5f64.to_radians()).abs() < 1e-15);
}

#[test]
fn pose_to_iso_uses_urdf_rpy() {
    let fixture = Fixture::new();
    let scene = fixture.parse(MINIMAL).expect("minimal scene parses");
    let goal = scene.task.goal.to_iso();
    let expected =
        tetherplan::math::iso_xyz_rpy([0.45, 0.10, 1.25], [0.0, 90f64.to_radians(), 0.0]);
    assert!((goal.translation.vector - expected.translation.vector).norm() < 1e-12);
    assert!(goal.rotation.angle_to(&expected.rotation) < 1e-12);
    // Pitch 90° about y turns the tool's z axis onto the world x axis.
    let z = goal.rotation * tetherplan::math::Vec3::z();
    assert!((z - tetherplan::math::Vec3::x()).norm() < 1e-12);
}

#[test]
fn full_scene_keeps_every_value() {
    let fixture = Fixture::new();
    let text = edit(
        "urdf = \"robots/tiny.urdf\"",
        "urdf = \"robots/tiny.urdf\"\nsrdf = \"robots/tiny.srdf\"",
    );
    let text = text.replace(
        "[balancer]\nanchor = [0.40, 0.0, 1.85]",
        "[balancer]\nanchor = [0.40, 0.0, 1.85]\nreference = \"cable\"\nthreshold_deg = 180.0\n\
         tension_n = 5.5\ncable_radius = 0.003\ngrasp_clearance = 0.0",
    );
    let text = text.replace(
        "[task]\narm = \"left_arm\"",
        "[task]\narm = \"right_arm\"\nmode = \"unconstrained\"\napproach_distance = 0.1",
    );
    let text = format!(
        "{text}
[[tool.shapes]]
type = \"mesh\"
file = \"handle.stl\"
scale = [0.001, 0.001, 0.001]

[[task.grasps]]
name = \"side_x\"
pose = {{ xyz = [0.0, 0.0, 0.01], rpy_deg = [0.0, 90.0, 0.0] }}

[[task.grasps]]
name = \"side_y\"

[[environment]]
name = \"fixture\"
type = \"box\"
size = [0.1, 0.2, 0.3]
pose = {{ xyz = [0.5, 0.3, 1.15] }}

[[environment]]
name = \"post\"
type = \"capsule\"
radius = 0.02
length = 0.4

[planner]
name = \"PRM\"
time_limit_s = 2.5
simplify = false
resolution = 0.01
seed = 42

[planner.params]
range = 0.5
max_nearest_neighbors = 8
goal_bias = \"0.05\"
intermediate_states = true
delay_collision_checking = false

[certify]
max_joint_step_deg = 0.25
"
    );
    let scene = fixture.parse(&text).expect("full scene parses");

    assert_eq!(
        scene.robot.srdf,
        Some(fixture.dir.path().join("robots/tiny.srdf"))
    );
    assert_eq!(
        scene.tool.shapes[2].shape,
        Shape::Mesh {
            path: fixture.dir.path().join("handle.stl"),
            scale: [0.001; 3]
        }
    );
    let b = &scene.balancer;
    assert_eq!(b.reference, ReferenceDirection::Cable);
    assert_eq!(
        (
            b.threshold_deg,
            b.tension_n,
            b.cable_radius,
            b.grasp_clearance
        ),
        (180.0, 5.5, 0.003, 0.0)
    );
    assert_eq!(scene.task.arm, "right_arm");
    assert_eq!(scene.task.mode, TaskMode::Unconstrained);
    assert_eq!(scene.task.approach_distance, 0.1);
    assert_eq!(scene.task.grasps.len(), 2);
    assert_eq!(scene.task.grasps[0].name, "side_x");
    assert_eq!(scene.task.grasps[0].pose.xyz, [0.0, 0.0, 0.01]);
    assert_eq!(scene.task.grasps[1].pose.rpy_deg, [0.0; 3]);
    assert_eq!(scene.environment.len(), 2);
    assert_eq!(scene.environment[0].name, "fixture");
    assert_eq!(
        scene.environment[0].shape,
        Shape::Box {
            size: [0.1, 0.2, 0.3]
        }
    );
    assert_eq!(scene.environment[0].pose.xyz, [0.5, 0.3, 1.15]);
    assert_eq!(
        scene.environment[1].shape,
        Shape::Capsule {
            radius: 0.02,
            length: 0.4
        }
    );

    let p = &scene.planner;
    assert_eq!(
        (
            p.name.as_str(),
            p.time_limit_s,
            p.simplify,
            p.resolution,
            p.seed
        ),
        ("PRM", 2.5, false, 0.01, 42)
    );
    let params: Vec<(&str, &str)> = p
        .params
        .iter()
        .map(|(k, v)| (k.as_str(), v.as_str()))
        .collect();
    assert_eq!(
        params,
        [
            ("delay_collision_checking", "0"),
            ("goal_bias", "0.05"),
            ("intermediate_states", "1"),
            ("max_nearest_neighbors", "8"),
            ("range", "0.5"),
        ]
    );
    assert_eq!(scene.certify.max_joint_step_deg, 0.25);
}

#[test]
fn load_scene_reads_the_file_and_resolves_against_its_directory() {
    let fixture = Fixture::new();
    std::fs::write(fixture.scene_file(), MINIMAL).expect("write scene");
    let scene = load_scene(&fixture.scene_file()).expect("scene loads");
    assert_eq!(
        scene.robot.urdf,
        fixture.dir.path().join("robots/tiny.urdf")
    );

    let missing = fixture.dir.path().join("absent.toml");
    match load_scene(&missing) {
        Err(Error::Io { path, .. }) => assert_eq!(path, missing),
        other => panic!("expected Error::Io, got {other:?}"),
    }
}

#[test]
fn unknown_top_level_key_is_named() {
    let message = assert_field(&append("[planer]\nname = \"PRM\""), "planer");
    assert!(message.contains("unknown field `planer`"), "{message}");
}

#[test]
fn unknown_nested_key_is_named_with_its_line() {
    let text = append("[planner]\ntim_limit_s = 2.0");
    let message = assert_field(&text, "planner.tim_limit_s");
    let line = text
        .lines()
        .position(|l| l.starts_with("tim_limit_s"))
        .expect("line")
        + 1;
    assert!(message.contains(&format!("line {line}")), "{message}");

    assert_field(
        &edit(
            "xyz = [0.40, 0.0, 1.30]",
            "xyz = [0.40, 0.0, 1.30]\nrpy = [0.0, 0.0, 0.0]",
        ),
        "tool.start.rpy",
    );
    assert_field(
        &edit("ik = \"ur\"", "ik = \"ur\"\nikk = 1"),
        "robot.groups[0].ikk",
    );
    assert_field(
        &edit(
            "pose = { xyz = [0.0, 0.0, -0.125] }",
            "pose = { xyz = [0.0, 0.0, -0.125], rpy = [0, 0, 0] }",
        ),
        "tool.shapes[1].pose.rpy",
    );
    assert_field(
        &append("[certify]\nmax_joint_step = 0.5"),
        "certify.max_joint_step",
    );
}

#[test]
fn unknown_shape_keys_are_named() {
    assert_field(
        &edit("radius = 0.016", "radus = 0.016"),
        "tool.shapes[0].radus",
    );
    // A key of another shape type, and a name on a tool shape.
    let message = assert_field(
        &edit("radius = 0.01\n", "radius = 0.01\nlength = 0.2\n"),
        "tool.shapes[1].length",
    );
    assert!(message.contains("sphere"), "{message}");
    assert_field(
        &edit("radius = 0.01\n", "radius = 0.01\nname = \"tip\"\n"),
        "tool.shapes[1].name",
    );
    assert_field(
        &append(
            "[[environment]]\nname = \"x\"\ntype = \"box\"\nsize = [1.0, 1.0, 1.0]\nradius = 1.0",
        ),
        "environment[0].radius",
    );
    let message = assert_field(
        &edit("type = \"sphere\"", "type = \"cone\""),
        "tool.shapes[1].type",
    );
    assert!(message.contains("cone"), "{message}");
}

#[test]
fn missing_required_sections_and_keys_are_named() {
    let without_balancer = edit("[balancer]\nanchor = [0.40, 0.0, 1.85]\n", "");
    let message = assert_field(&without_balancer, "balancer");
    assert!(message.contains("missing field"), "{message}");
    let without_task = MINIMAL
        .split("[task]")
        .next()
        .expect("text before [task]")
        .to_owned();
    assert_field(&without_task, "task");
    assert_field(&edit("urdf = \"robots/tiny.urdf\"", ""), "robot.urdf");
    assert_field(&edit("mass_kg = 0.3", ""), "tool.mass_kg");
    assert_field(&edit("length = 0.15", ""), "tool.shapes[0].length");
    assert_field(
        &append("[[environment]]\ntype = \"sphere\"\nradius = 1.0"),
        "environment[0].name",
    );
    assert_field(
        &append("[[environment]]\nname = \"m\"\ntype = \"mesh\""),
        "environment[0].file",
    );
}

#[test]
fn wrong_types_and_enum_values_are_named() {
    assert_field(
        &edit("mass_kg = 0.3", "mass_kg = \"heavy\""),
        "tool.mass_kg",
    );
    assert_field(
        &edit("ik = \"numeric\"", "ik = \"analytic\""),
        "robot.groups[1].ik",
    );
    assert_field(
        &edit("anchor = [0.40, 0.0, 1.85]", "anchor = [0.40, 0.0]"),
        "balancer.anchor",
    );
    assert_field(&append("[planner]\nseed = -1"), "planner.seed");
    let message = assert_field(&append("[regrasp]\ncosts = \"fewest\""), "regrasp.costs");
    for name in ["tetherplan", "wan", "torque"] {
        assert!(message.contains(name), "{name}: {message}");
    }
}

#[test]
fn the_regrasp_cost_model_is_read_from_the_scene() {
    let fixture = Fixture::new();
    let default = fixture.parse(MINIMAL).expect("parses");
    assert_eq!(default.regrasp.costs, CostModel::Tetherplan);
    let wan = fixture
        .parse(&append("[planner]\nseed = 9\n[regrasp]\ncosts = \"wan\""))
        .expect("parses");
    assert_eq!(wan.regrasp.costs, CostModel::Wan);
    let torque = fixture
        .parse(&append("[regrasp]\ncosts = \"torque\""))
        .expect("parses");
    assert_eq!(torque.regrasp.costs, CostModel::Torque);
}

#[test]
fn the_scenes_cost_model_reaches_the_regrasp_settings() {
    let path = support::paper_path();
    let mut config = load_scene(&path).expect("paper.toml loads");
    config.regrasp.costs = CostModel::Wan;
    let seed = config.planner.seed;
    let scene = tetherplan::scene::Scene::from_config(config).expect("builds");
    let costs = scene.regrasp_settings().expect("settings").costs;
    assert_eq!(costs, Costs::wan(seed));
    assert_ne!(costs, Costs::default());
}

#[test]
fn negative_or_zero_sizes_are_refused() {
    let message = assert_field(
        &edit("radius = 0.016", "radius = -0.016"),
        "tool.shapes[0].radius",
    );
    assert!(message.contains("positive"), "{message}");
    assert_field(
        &edit("length = 0.15", "length = 0.0"),
        "tool.shapes[0].length",
    );
    assert_field(&edit("mass_kg = 0.3", "mass_kg = 0.0"), "tool.mass_kg");
    assert_field(
        &edit(
            "anchor = [0.40, 0.0, 1.85]",
            "anchor = [0.40, 0.0, 1.85]\ntension_n = -3.0",
        ),
        "balancer.tension_n",
    );
    assert_field(
        &edit(
            "anchor = [0.40, 0.0, 1.85]",
            "anchor = [0.40, 0.0, 1.85]\ncable_radius = 0.0",
        ),
        "balancer.cable_radius",
    );
    assert_field(
        &edit(
            "anchor = [0.40, 0.0, 1.85]",
            "anchor = [0.40, 0.0, 1.85]\ngrasp_clearance = -0.01",
        ),
        "balancer.grasp_clearance",
    );
    assert_field(
        &edit(
            "arm = \"left_arm\"",
            "arm = \"left_arm\"\napproach_distance = -0.08",
        ),
        "task.approach_distance",
    );
    assert_field(
        &append("[[environment]]\nname = \"b\"\ntype = \"box\"\nsize = [1.0, 0.0, 1.0]"),
        "environment[0].size[1]",
    );
    assert_field(
        &append(
            "[[tool.shapes]]\ntype = \"mesh\"\nfile = \"handle.stl\"\nscale = [1.0, 1.0, -1.0]",
        ),
        "tool.shapes[2].scale[2]",
    );
}

#[test]
fn threshold_must_be_in_zero_to_180() {
    for bad in ["0.0", "181.0", "-10.0"] {
        let text = edit(
            "anchor = [0.40, 0.0, 1.85]",
            &format!("anchor = [0.40, 0.0, 1.85]\nthreshold_deg = {bad}"),
        );
        let message = assert_field(&text, "balancer.threshold_deg");
        assert!(message.contains("(0, 180]"), "{message}");
    }
    let text = edit(
        "anchor = [0.40, 0.0, 1.85]",
        "anchor = [0.40, 0.0, 1.85]\nthreshold_deg = 180.0",
    );
    assert!(Fixture::new().parse(&text).is_ok());
}

#[test]
fn planner_and_certify_ranges() {
    assert_field(
        &append("[planner]\ntime_limit_s = 0.0"),
        "planner.time_limit_s",
    );
    assert_field(&append("[planner]\nresolution = 1.0"), "planner.resolution");
    assert_field(&append("[planner]\nresolution = 0.0"), "planner.resolution");
    assert_field(&append("[planner]\nname = \"\""), "planner.name");
    for deviation in ["-0.1", "6.0"] {
        assert_field(
            &append(&format!("[planner]\nmax_blend_deviation_deg = {deviation}")),
            "planner.max_blend_deviation_deg",
        );
    }
    assert_field(
        &append("[certify]\nmax_joint_step_deg = 0.0"),
        "certify.max_joint_step_deg",
    );
}

#[test]
fn nan_and_infinity_are_refused() {
    let text = edit(
        "anchor = [0.40, 0.0, 1.85]",
        "anchor = [0.40, 0.0, 1.85]\ntension_n = nan",
    );
    let message = assert_field(&text, "balancer.tension_n");
    assert!(message.contains("finite"), "{message}");
    assert_field(
        &edit("xyz = [0.40, 0.0, 1.30]", "xyz = [0.40, nan, 1.30]"),
        "tool.start.xyz[1]",
    );
    assert_field(
        &edit("rpy_deg = [0.0, 90.0, 0.0]", "rpy_deg = [0.0, inf, 0.0]"),
        "task.goal.rpy_deg[1]",
    );
    assert_field(
        &edit("home_deg = [15.0,", "home_deg = [-inf,"),
        "robot.groups[0].home_deg[0]",
    );
    let text = edit(
        "anchor = [0.40, 0.0, 1.85]",
        "anchor = [0.40, 0.0, 1.85]\nthreshold_deg = nan",
    );
    assert_field(&text, "balancer.threshold_deg");
    assert_field(
        &append("[planner.params]\nrange = nan"),
        "planner.params.range",
    );
}

#[test]
fn empty_lists_and_names_are_refused() {
    assert_field(
        &edit(
            "home_deg = [15.0, -60.0, -120.0, -180.0, -120.0, 0.0]",
            "home_deg = []",
        ),
        "robot.groups[0].home_deg",
    );
    assert_field(
        &edit("tip_link = \"left_tcp\"", "tip_link = \"\""),
        "robot.groups[0].tip_link",
    );
    assert_field(
        &edit("name = \"right_arm\"", "name = \"left_arm\""),
        "robot.groups[1].name",
    );
}

#[test]
fn missing_urdf_is_named_with_its_resolved_path() {
    let fixture = Fixture::new();
    let text = edit(
        "urdf = \"robots/tiny.urdf\"",
        "urdf = \"robots/absent.urdf\"",
    );
    match fixture.parse(&text) {
        Err(Error::Scene { field, message, .. }) => {
            assert_eq!(field, "robot.urdf");
            let resolved = fixture.dir.path().join("robots/absent.urdf");
            assert!(
                message.contains(&resolved.display().to_string()),
                "{message}"
            );
        }
        other => panic!("expected Error::Scene, got {other:?}"),
    }
    let text = edit(
        "urdf = \"robots/tiny.urdf\"",
        "urdf = \"robots/tiny.urdf\"\nsrdf = \"robots/absent.srdf\"",
    );
    assert_field(&text, "robot.srdf");
}

#[test]
fn missing_mesh_is_named_with_its_resolved_path() {
    let fixture = Fixture::new();
    let text = append("[[tool.shapes]]\ntype = \"mesh\"\nfile = \"meshes/absent.stl\"");
    match fixture.parse(&text) {
        Err(Error::Scene { field, message, .. }) => {
            assert_eq!(field, "tool.shapes[2].file");
            let resolved = fixture.dir.path().join("meshes/absent.stl");
            assert!(
                message.contains(&resolved.display().to_string()),
                "{message}"
            );
        }
        other => panic!("expected Error::Scene, got {other:?}"),
    }
    let text = append("[[environment]]\nname = \"m\"\ntype = \"mesh\"\nfile = \"absent.obj\"");
    assert_field(&text, "environment[0].file");
}

#[test]
fn unknown_task_arm_is_refused() {
    let message = assert_field(
        &edit("arm = \"left_arm\"", "arm = \"middle_arm\""),
        "task.arm",
    );
    assert!(
        message.contains("middle_arm") && message.contains("right_arm"),
        "{message}"
    );
}

#[test]
fn duplicate_names_are_refused() {
    let text = append("[[task.grasps]]\nname = \"top\"\n\n[[task.grasps]]\nname = \"side\"\n\n[[task.grasps]]\nname = \"top\"");
    let message = assert_field(&text, "task.grasps[2].name");
    assert!(
        message.contains("duplicate") && message.contains("top"),
        "{message}"
    );
    let text = append(
        "[[environment]]\nname = \"b\"\ntype = \"sphere\"\nradius = 1.0\n\n\
         [[environment]]\nname = \"b\"\ntype = \"sphere\"\nradius = 2.0",
    );
    assert_field(&text, "environment[1].name");
}

#[test]
fn planner_params_must_be_scalars() {
    assert_field(
        &append("[planner.params]\nrange = [0.5, 1.0]"),
        "planner.params.range",
    );
    assert_field(
        &append("[planner.params]\nrange = { value = 0.5 }"),
        "planner.params.range",
    );
    assert_field(
        &append("[planner.params.range]\nvalue = 0.5"),
        "planner.params.range",
    );
}

/// The bundled scene of the paper. It needs the bundled robot `assets/robots/ur3_dual.urdf`.
#[test]
fn paper_scene_parses() {
    let path = support::paper_path();
    let scene = load_scene(&path).expect("paper.toml loads");
    assert_eq!(scene.robot.groups.len(), 2);
    assert!(scene.robot.urdf.ends_with("robots/ur3_dual.urdf"));
    assert_eq!(scene.task.arm, "left_arm");
    assert_eq!(scene.tool.connection_point, [0.0, 0.0, 0.075]);
    assert_eq!(scene.tool.shapes.len(), 2);
    assert_eq!(scene.balancer.threshold_deg, 95.0);
    assert_eq!(scene.task.grasps[0].name, "front");
    assert_eq!(
        scene.planner.params.get("range").map(String::as_str),
        Some("0.5")
    );
}
