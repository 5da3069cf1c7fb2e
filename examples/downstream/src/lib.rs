//! The downstream example's planning calls, kept in a library so that its test can run them:
//! a world built in code with [`WorldBuilder`], a task, a certified plan and its timed
//! trajectory.

use std::path::Path;
use tetherplan::grasp::Grasp;
use tetherplan::math::iso_xyz_rpy;
use tetherplan::plan::Plan;
use tetherplan::regrasp::{self, RegraspSettings};
use tetherplan::scene::{
    BalancerConfig, GroupConfig, IkKind, ObstacleConfig, Pose, Shape, ToolConfig, ToolShape,
};
use tetherplan::task::{PlanSettings, Task};
use tetherplan::world::{World, WorldBuilder};

/// Where the tool hangs at the start.
const START: Pose = Pose {
    xyz: [0.38, 0.0, 1.32],
    rpy_deg: [0.0; 3],
};

/// The dual-arm UR3 of the URDF at `urdf`, a screwdriver hanging from a balancer and a
/// pillar beside the robot.
pub fn world(urdf: &Path) -> tetherplan::Result<World> {
    let arm = |side: &str, home_deg: [f64; 6]| GroupConfig {
        name: format!("{side}_arm"),
        base_link: format!("{side}_base_link"),
        tip_link: format!("{side}_tcp"),
        ik: IkKind::Ur,
        home_deg: home_deg.to_vec(),
        max_acceleration_deg_s2: 180.0,
        finger_joints: vec![],
        fingers_open: vec![],
        fingers_closed: vec![],
    };
    let cylinder = |radius, length, z| ToolShape {
        shape: Shape::Cylinder { radius, length },
        pose: Pose {
            xyz: [0.0, 0.0, z],
            rpy_deg: [0.0; 3],
        },
    };
    WorldBuilder::new()
        .urdf_file(urdf)
        .group(arm("left", [15.0, -60.0, -120.0, -180.0, -120.0, 0.0]))
        .group(arm("right", [-15.0, -120.0, 120.0, 0.0, 120.0, 180.0]))
        .tool(ToolConfig {
            name: "screwdriver".into(),
            mass_kg: 0.3,
            center_of_mass: [0.0, 0.0, -0.03],
            connection_point: [0.0, 0.0, 0.075],
            shapes: vec![cylinder(0.016, 0.15, 0.0), cylinder(0.004, 0.10, -0.125)],
            start: START,
        })
        .balancer(BalancerConfig::new([0.38, 0.0, 1.85]))
        .obstacle(ObstacleConfig {
            name: "pillar".into(),
            shape: Shape::Box {
                size: [0.1, 0.1, 2.0],
            },
            pose: Pose {
                xyz: [1.5, 1.5, 1.0],
                rpy_deg: [0.0; 3],
            },
        })
        .build()
}

/// Brings the tool from its start to a pose 12 cm to the left, with the dual-arm regrasp
/// planner.
pub fn plan(world: &World) -> tetherplan::Result<Plan> {
    let deg = f64::to_radians;
    let task = Task {
        arm: "left_arm".into(),
        constrained: true,
        approach_distance: 0.08,
        start: START.to_iso(),
        goal: iso_xyz_rpy([0.42, 0.12, 1.36], [0.0; 3]),
        grasps: vec![
            Grasp {
                name: "front".into(),
                pose: iso_xyz_rpy([0.0; 3], [deg(90.0), 0.0, deg(90.0)]),
            },
            Grasp {
                name: "from_left".into(),
                pose: iso_xyz_rpy([0.0; 3], [deg(90.0), 0.0, 0.0]),
            },
        ],
    };
    regrasp::plan(
        world,
        &task,
        &PlanSettings::default(),
        &RegraspSettings::default(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use tetherplan::trajectory::Trajectory;

    #[test]
    fn a_world_built_in_code_plans_certified_from_the_core_crate_alone() {
        let urdf = Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../assets/robots/ur3_dual.urdf"
        ));
        let world = world(urdf).expect("the world builds");
        assert_eq!(world.obstacles().len(), 1);
        let plan = plan(&world).expect("the task plans");
        assert!(plan.certified(), "{:?}", plan.failure());
        assert!(!plan.segments.is_empty());
        let trajectory = Trajectory::of(&plan, 0.01).expect("a timed trajectory");
        assert!(trajectory.samples.len() > 10);
    }
}
