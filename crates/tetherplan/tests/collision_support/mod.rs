//! Hand-made robots for the collision tests and benchmark.

use nalgebra::{Translation3, Vector3};
use parry3d_f64::shape::SharedShape;
use tetherplan::config::Shape;
use tetherplan::math::{iso_xyz_rpy, Iso3, UnitVec3};
use tetherplan::robot::{Joint, JointKind, Link, LinkShape, Robot};

/// A link with the given shapes.
pub fn link(name: &str, collision: Vec<LinkShape>) -> Link {
    Link {
        name: name.to_string(),
        parent_joint: None,
        collision,
    }
}

/// A box of full side lengths `size` centred at `xyz` in the link frame.
pub fn cuboid(xyz: [f64; 3], size: [f64; 3]) -> LinkShape {
    LinkShape {
        origin: Iso3::translation(xyz[0], xyz[1], xyz[2]),
        shape: SharedShape::cuboid(size[0] / 2.0, size[1] / 2.0, size[2] / 2.0),
        source: Shape::Box { size },
    }
}

/// A capsule along the link's x axis from `x0` to `x1` (hemisphere centres), of `radius`.
pub fn capsule_x(x0: f64, x1: f64, radius: f64) -> LinkShape {
    let length = x1 - x0;
    LinkShape {
        // The capsule's own axis is z: turn it onto x.
        origin: iso_xyz_rpy(
            [(x0 + x1) / 2.0, 0.0, 0.0],
            [0.0, std::f64::consts::FRAC_PI_2, 0.0],
        ),
        shape: SharedShape::capsule_z(length / 2.0, radius),
        source: Shape::Capsule { radius, length },
    }
}

/// A sphere of `radius` centred at `xyz` in the link frame.
pub fn ball(xyz: [f64; 3], radius: f64) -> LinkShape {
    LinkShape {
        origin: Iso3::translation(xyz[0], xyz[1], xyz[2]),
        shape: SharedShape::ball(radius),
        source: Shape::Sphere { radius },
    }
}

/// A joint from link `parent` to link `child` placed at `origin` in the parent frame.
pub fn joint(
    name: &str,
    kind: JointKind,
    parent: usize,
    child: usize,
    origin: Iso3,
    axis: [f64; 3],
) -> Joint {
    Joint {
        name: name.to_string(),
        kind,
        parent_link: parent,
        child_link: child,
        origin,
        axis: UnitVec3::new_normalize(Vector3::new(axis[0], axis[1], axis[2])),
        lower: -std::f64::consts::PI,
        upper: std::f64::consts::PI,
        max_velocity: 1.0,
        max_effort: 1.0,
        dof_index: None,
    }
}

/// A revolute joint about z at `(x, y, z)` in the parent frame.
pub fn revolute_z(name: &str, parent: usize, child: usize, xyz: [f64; 3]) -> Joint {
    joint(
        name,
        JointKind::Revolute,
        parent,
        child,
        Translation3::new(xyz[0], xyz[1], xyz[2]).into(),
        [0.0, 0.0, 1.0],
    )
}

/// A planar arm in the xy plane: `base` (box at the origin, links 0), `link1` (1) and
/// `link2` (2), capsules along x of length 0.4 from x = 0.05, joined by revolute z joints at
/// the origin and at x = 0.5. Folding `j2` to ±π lays link2 back over link1 and the base.
pub fn folding_arm() -> Robot {
    let links = vec![
        link("base", vec![cuboid([0.0, 0.0, 0.0], [0.2, 0.2, 0.2])]),
        link("link1", vec![capsule_x(0.05, 0.45, 0.03)]),
        link("link2", vec![capsule_x(0.05, 0.45, 0.03)]),
    ];
    let joints = vec![
        revolute_z("j1", 0, 1, [0.0; 3]),
        revolute_z("j2", 1, 2, [0.5, 0.0, 0.0]),
    ];
    Robot::new("folding_arm", links, joints).expect("hand-made robot is valid")
}

/// A link of [`arm`]: name suffix, joint kind, joint origin, joint axis and shapes.
type LinkSpec = (&'static str, JointKind, Iso3, [f64; 3], Vec<LinkShape>);

/// One UR-like arm hanging off link `parent` at `mount`: eight links (shoulder, upper arm,
/// forearm, three wrists, flange without geometry, gripper), named `{side}_...`.
fn arm(side: &str, parent: usize, mount: Iso3, links: &mut Vec<Link>, joints: &mut Vec<Joint>) {
    let y = [0.0, 1.0, 0.0];
    let z = [0.0, 0.0, 1.0];
    let specs: [LinkSpec; 8] = [
        (
            "shoulder",
            JointKind::Revolute,
            mount,
            z,
            vec![capsule_x(-0.02, 0.02, 0.06)],
        ),
        (
            "upper_arm",
            JointKind::Revolute,
            iso_xyz_rpy([0.0, 0.0, 0.15], [0.0; 3]),
            y,
            vec![capsule_x(0.05, 0.24, 0.05)],
        ),
        (
            "forearm",
            JointKind::Revolute,
            Iso3::translation(0.25, 0.0, 0.0),
            y,
            vec![capsule_x(0.04, 0.21, 0.04)],
        ),
        (
            "wrist_1",
            JointKind::Revolute,
            Iso3::translation(0.22, 0.0, 0.0),
            y,
            vec![capsule_x(0.0, 0.05, 0.035)],
        ),
        (
            "wrist_2",
            JointKind::Revolute,
            Iso3::translation(0.09, 0.0, 0.0),
            z,
            vec![capsule_x(0.0, 0.04, 0.035)],
        ),
        (
            "wrist_3",
            JointKind::Revolute,
            Iso3::translation(0.08, 0.0, 0.0),
            [1.0, 0.0, 0.0],
            vec![capsule_x(0.0, 0.02, 0.035)],
        ),
        (
            "flange",
            JointKind::Fixed,
            Iso3::translation(0.04, 0.0, 0.0),
            z,
            vec![],
        ),
        (
            "gripper",
            JointKind::Fixed,
            Iso3::translation(0.01, 0.0, 0.0),
            z,
            vec![
                cuboid([0.05, 0.0, 0.0], [0.1, 0.08, 0.03]),
                cuboid([0.12, 0.0, 0.0], [0.04, 0.02, 0.02]),
            ],
        ),
    ];
    let mut prev = parent;
    for (name, kind, origin, axis, shapes) in specs {
        links.push(link(&format!("{side}_{name}"), shapes));
        let child = links.len() - 1;
        joints.push(joint(
            &format!("{side}_{name}_joint"),
            kind,
            prev,
            child,
            origin,
            axis,
        ));
        prev = child;
    }
}

/// A dual-arm robot of 20 links: `world` (no geometry), `table` and `torso` fixed on it,
/// `head` on a pan joint, and two eight-link UR-like arms on the torso's sides.
pub fn dual_arm() -> Robot {
    let mut links = vec![
        link("world", vec![]),
        link("table", vec![cuboid([0.0, 0.0, -0.05], [1.2, 0.8, 0.1])]),
        link("torso", vec![cuboid([0.0, 0.0, 0.3], [0.2, 0.3, 0.6])]),
        link("head", vec![ball([0.0, 0.0, 0.1], 0.1)]),
    ];
    let mut joints = vec![
        joint(
            "table_joint",
            JointKind::Fixed,
            0,
            1,
            Iso3::identity(),
            [0.0, 0.0, 1.0],
        ),
        joint(
            "torso_joint",
            JointKind::Fixed,
            1,
            2,
            Iso3::translation(-0.4, 0.0, 0.0),
            [0.0, 0.0, 1.0],
        ),
        revolute_z("head_pan", 2, 3, [0.0, 0.0, 0.65]),
    ];
    arm(
        "left",
        2,
        iso_xyz_rpy([0.0, 0.2, 0.5], [-std::f64::consts::FRAC_PI_2, 0.0, 0.0]),
        &mut links,
        &mut joints,
    );
    arm(
        "right",
        2,
        iso_xyz_rpy([0.0, -0.2, 0.5], [std::f64::consts::FRAC_PI_2, 0.0, 0.0]),
        &mut links,
        &mut joints,
    );
    Robot::new("dual_arm", links, joints).expect("hand-made robot is valid")
}
