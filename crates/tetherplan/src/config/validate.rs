//! Range and reference checks on a parsed scene; every error names the field path.
//! [`check_parts`] checks the world's sections, for the scene loader and for
//! [`crate::world::WorldBuilder`] alike.

use std::path::Path;

use super::fields::{self, invalid};
use super::schema::{BalancerConfig, GroupConfig, SceneConfig, ToolConfig};
use super::shape::ObstacleConfig;
use crate::error::Result;

/// Largest tool mass (kg): spring balancers carry up to a few hundred kilograms.
pub const MAX_TOOL_MASS_KG: f64 = 1000.0;
/// Largest cable tension (N).
pub const MAX_TENSION_N: f64 = 10_000.0;
/// Largest cable radius (m).
pub const MAX_CABLE_RADIUS_M: f64 = 0.1;
/// Largest joint acceleration limit (°/s²).
pub const MAX_ACCELERATION_DEG_S2: f64 = 100_000.0;
/// Longest straight approach and retreat (m).
pub const MAX_APPROACH_DISTANCE_M: f64 = 1.0;

/// Checks every value of `scene` (read from `file`) and returns the first problem found.
pub fn validate(scene: &SceneConfig, file: &Path) -> Result<()> {
    check(scene).map_err(|e| e.in_scene(file))
}

fn check(scene: &SceneConfig) -> Result<()> {
    let robot = &scene.robot;
    check_parts(
        &robot.groups,
        &scene.tool,
        &scene.balancer,
        &scene.environment,
    )?;

    let task = &scene.task;
    if robot.group(&task.arm).is_none() {
        let names: Vec<&str> = robot.groups.iter().map(|g| g.name.as_str()).collect();
        return Err(invalid(
            "task.arm",
            format!(
                "`{}` is not a group; robot.groups are: {}",
                task.arm,
                names.join(", ")
            ),
        ));
    }
    fields::non_negative("task.approach_distance", task.approach_distance)?;
    fields::within(
        "task.approach_distance",
        task.approach_distance,
        0.0,
        MAX_APPROACH_DISTANCE_M,
        "m",
    )?;
    fields::pose("task.goal", &task.goal)?;
    fields::unique_names("task.grasps", task.grasps.iter().map(|g| g.name.as_str()))?;
    for (i, g) in task.grasps.iter().enumerate() {
        fields::pose(&format!("task.grasps[{i}].pose"), &g.pose)?;
    }

    let p = &scene.planner;
    fields::non_empty_str("planner.name", &p.name)?;
    fields::positive("planner.time_limit_s", p.time_limit_s)?;
    fields::finite("planner.resolution", p.resolution)?;
    if !(p.resolution > 0.0 && p.resolution < 1.0) {
        return Err(invalid(
            "planner.resolution",
            format!("{} is outside (0, 1)", p.resolution),
        ));
    }
    fields::within(
        "planner.max_blend_deviation_deg",
        p.max_blend_deviation_deg,
        0.0,
        0.1f64.to_degrees(),
        "°",
    )?;
    fields::positive(
        "certify.max_joint_step_deg",
        scene.certify.max_joint_step_deg,
    )
}

/// Checks the values of the world's parts, as the scene file's loader does; the first
/// problem found is the error.
pub fn check_parts(
    groups: &[GroupConfig],
    tool: &ToolConfig,
    balancer: &BalancerConfig,
    obstacles: &[ObstacleConfig],
) -> Result<()> {
    fields::non_empty_list("robot.groups", groups.len())?;
    fields::unique_names("robot.groups", groups.iter().map(|g| g.name.as_str()))?;
    for (i, g) in groups.iter().enumerate() {
        let f = format!("robot.groups[{i}]");
        fields::non_empty_str(&format!("{f}.base_link"), &g.base_link)?;
        fields::non_empty_str(&format!("{f}.tip_link"), &g.tip_link)?;
        fields::non_empty_list(&format!("{f}.home_deg"), g.home_deg.len())?;
        fields::finite_all(&format!("{f}.home_deg"), &g.home_deg)?;
        fields::positive(
            &format!("{f}.max_acceleration_deg_s2"),
            g.max_acceleration_deg_s2,
        )?;
        fields::within(
            &format!("{f}.max_acceleration_deg_s2"),
            g.max_acceleration_deg_s2,
            0.0,
            MAX_ACCELERATION_DEG_S2,
            "°/s²",
        )?;
    }

    fields::non_empty_str("tool.name", &tool.name)?;
    fields::positive("tool.mass_kg", tool.mass_kg)?;
    fields::within("tool.mass_kg", tool.mass_kg, 0.0, MAX_TOOL_MASS_KG, "kg")?;
    fields::position("tool.center_of_mass", &tool.center_of_mass)?;
    fields::position("tool.connection_point", &tool.connection_point)?;
    fields::non_empty_list("tool.shapes", tool.shapes.len())?;
    for (i, s) in tool.shapes.iter().enumerate() {
        fields::shape(&format!("tool.shapes[{i}]"), &s.shape, &s.pose)?;
    }
    fields::pose("tool.start", &tool.start)?;

    let b = balancer;
    fields::position("balancer.anchor", &b.anchor)?;
    fields::finite("balancer.threshold_deg", b.threshold_deg)?;
    if !(b.threshold_deg > 0.0 && b.threshold_deg <= 180.0) {
        return Err(invalid(
            "balancer.threshold_deg",
            format!("{} is outside (0, 180]", b.threshold_deg),
        ));
    }
    fields::positive("balancer.tension_n", b.tension_n)?;
    fields::within("balancer.tension_n", b.tension_n, 0.0, MAX_TENSION_N, "N")?;
    fields::positive("balancer.cable_radius", b.cable_radius)?;
    fields::within(
        "balancer.cable_radius",
        b.cable_radius,
        0.0,
        MAX_CABLE_RADIUS_M,
        "m",
    )?;
    fields::non_negative("balancer.grasp_clearance", b.grasp_clearance)?;
    fields::within(
        "balancer.grasp_clearance",
        b.grasp_clearance,
        0.0,
        fields::MAX_LENGTH_M,
        "m",
    )?;

    fields::unique_names("environment", obstacles.iter().map(|o| o.name.as_str()))?;
    for (i, o) in obstacles.iter().enumerate() {
        fields::shape(&format!("environment[{i}]"), &o.shape, &o.pose)?;
    }
    Ok(())
}
