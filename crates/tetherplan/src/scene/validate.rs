//! Range and reference checks on a parsed scene; every error names the field path. The
//! world's sections are checked by [`crate::world::WorldBuilder`]'s own checks.

use std::path::Path;

use super::schema::SceneConfig;
use crate::error::Result;
use crate::fields::{self, invalid};
use crate::world::builder::check_parts;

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
        crate::task::MAX_APPROACH_DISTANCE_M,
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
    fields::positive(
        "certify.max_joint_step_deg",
        scene.certify.max_joint_step_deg,
    )
}
