//! Range and reference checks on a parsed scene; every error names the field path.

use std::collections::HashSet;
use std::path::Path;

use super::schema::SceneConfig;
use super::shape::{Pose, Shape};
use crate::error::{Error, Result};

/// Checks every value of `scene` (read from `file`) and returns the first problem found.
pub fn validate(scene: &SceneConfig, file: &Path) -> Result<()> {
    let c = Check { file };
    let robot = &scene.robot;
    c.non_empty_list("robot.groups", robot.groups.len())?;
    c.unique_names("robot.groups", robot.groups.iter().map(|g| g.name.as_str()))?;
    for (i, g) in robot.groups.iter().enumerate() {
        let f = format!("robot.groups[{i}]");
        c.non_empty_str(&format!("{f}.base_link"), &g.base_link)?;
        c.non_empty_str(&format!("{f}.tip_link"), &g.tip_link)?;
        c.non_empty_list(&format!("{f}.home_deg"), g.home_deg.len())?;
        c.finite_all(&format!("{f}.home_deg"), &g.home_deg)?;
    }

    let tool = &scene.tool;
    c.non_empty_str("tool.name", &tool.name)?;
    c.positive("tool.mass_kg", tool.mass_kg)?;
    c.finite_all("tool.center_of_mass", &tool.center_of_mass)?;
    c.finite_all("tool.connection_point", &tool.connection_point)?;
    c.non_empty_list("tool.shapes", tool.shapes.len())?;
    for (i, s) in tool.shapes.iter().enumerate() {
        c.shape(&format!("tool.shapes[{i}]"), &s.shape, &s.pose)?;
    }
    c.pose("tool.start", &tool.start)?;

    let b = &scene.balancer;
    c.finite_all("balancer.anchor", &b.anchor)?;
    c.finite("balancer.threshold_deg", b.threshold_deg)?;
    if !(b.threshold_deg > 0.0 && b.threshold_deg <= 180.0) {
        return Err(c.err(
            "balancer.threshold_deg",
            format!("{} is outside (0, 180]", b.threshold_deg),
        ));
    }
    c.positive("balancer.tension_n", b.tension_n)?;
    c.positive("balancer.cable_radius", b.cable_radius)?;
    c.non_negative("balancer.grasp_clearance", b.grasp_clearance)?;

    c.unique_names(
        "environment",
        scene.environment.iter().map(|o| o.name.as_str()),
    )?;
    for (i, o) in scene.environment.iter().enumerate() {
        c.shape(&format!("environment[{i}]"), &o.shape, &o.pose)?;
    }

    let task = &scene.task;
    if robot.group(&task.arm).is_none() {
        let names: Vec<&str> = robot.groups.iter().map(|g| g.name.as_str()).collect();
        return Err(c.err(
            "task.arm",
            format!(
                "`{}` is not a group; robot.groups are: {}",
                task.arm,
                names.join(", ")
            ),
        ));
    }
    c.non_negative("task.approach_distance", task.approach_distance)?;
    c.pose("task.goal", &task.goal)?;
    c.unique_names("task.grasps", task.grasps.iter().map(|g| g.name.as_str()))?;
    for (i, g) in task.grasps.iter().enumerate() {
        c.pose(&format!("task.grasps[{i}].pose"), &g.pose)?;
    }

    let p = &scene.planner;
    c.non_empty_str("planner.name", &p.name)?;
    c.positive("planner.time_limit_s", p.time_limit_s)?;
    c.finite("planner.resolution", p.resolution)?;
    if !(p.resolution > 0.0 && p.resolution < 1.0) {
        return Err(c.err(
            "planner.resolution",
            format!("{} is outside (0, 1)", p.resolution),
        ));
    }
    c.positive(
        "certify.max_joint_step_deg",
        scene.certify.max_joint_step_deg,
    )
}

/// The checks, each naming the field and the scene file.
struct Check<'a> {
    file: &'a Path,
}

impl Check<'_> {
    fn err(&self, field: &str, message: impl Into<String>) -> Error {
        Error::scene(self.file, field, message)
    }

    fn finite(&self, field: &str, v: f64) -> Result<()> {
        if v.is_finite() {
            Ok(())
        } else {
            Err(self.err(field, format!("{v} is not a finite number")))
        }
    }

    fn finite_all(&self, field: &str, values: &[f64]) -> Result<()> {
        for (i, &v) in values.iter().enumerate() {
            self.finite(&format!("{field}[{i}]"), v)?;
        }
        Ok(())
    }

    fn positive(&self, field: &str, v: f64) -> Result<()> {
        self.finite(field, v)?;
        if v > 0.0 {
            Ok(())
        } else {
            Err(self.err(field, format!("{v} must be positive")))
        }
    }

    fn positive_all(&self, field: &str, values: &[f64]) -> Result<()> {
        for (i, &v) in values.iter().enumerate() {
            self.positive(&format!("{field}[{i}]"), v)?;
        }
        Ok(())
    }

    fn non_negative(&self, field: &str, v: f64) -> Result<()> {
        self.finite(field, v)?;
        if v >= 0.0 {
            Ok(())
        } else {
            Err(self.err(field, format!("{v} must not be negative")))
        }
    }

    fn non_empty_str(&self, field: &str, s: &str) -> Result<()> {
        if s.trim().is_empty() {
            Err(self.err(field, "must not be empty"))
        } else {
            Ok(())
        }
    }

    fn non_empty_list(&self, field: &str, len: usize) -> Result<()> {
        if len == 0 {
            Err(self.err(field, "needs at least one entry"))
        } else {
            Ok(())
        }
    }

    /// Names of the entries of the list `field` are non-empty and unique.
    fn unique_names<'n>(&self, field: &str, names: impl Iterator<Item = &'n str>) -> Result<()> {
        let mut seen = HashSet::new();
        for (i, name) in names.enumerate() {
            let f = format!("{field}[{i}].name");
            self.non_empty_str(&f, name)?;
            if !seen.insert(name) {
                return Err(self.err(&f, format!("duplicate name `{name}`")));
            }
        }
        Ok(())
    }

    fn pose(&self, field: &str, pose: &Pose) -> Result<()> {
        self.finite_all(&format!("{field}.xyz"), &pose.xyz)?;
        self.finite_all(&format!("{field}.rpy_deg"), &pose.rpy_deg)
    }

    fn shape(&self, field: &str, shape: &Shape, pose: &Pose) -> Result<()> {
        match shape {
            Shape::Box { size } => self.positive_all(&format!("{field}.size"), size)?,
            Shape::Cylinder { radius, length } | Shape::Capsule { radius, length } => {
                self.positive(&format!("{field}.radius"), *radius)?;
                self.positive(&format!("{field}.length"), *length)?;
            }
            Shape::Sphere { radius } => self.positive(&format!("{field}.radius"), *radius)?,
            Shape::Mesh { scale, .. } => self.positive_all(&format!("{field}.scale"), scale)?,
        }
        self.pose(&format!("{field}.pose"), pose)
    }
}
