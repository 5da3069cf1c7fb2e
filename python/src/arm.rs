//! The arm-level calls of `Scene` (`plan_qpos`, `plan_pose`, `ik`, `is_valid`), as the
//! library's [`ArmCall`] answers them, ready to run without the GIL.

use crate::cancel::{run_stoppable, CancelToken};
use crate::errors::argument_error;
use crate::plan::Plan;
use crate::scene::{constrained, PlannerOptions, Scene, SceneParts};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::sync::Arc;
use tetherplan::math::Iso3;
use tetherplan::task::arm::{invalidity, ArmCall};
use tetherplan::task::steps::ToolAt;
use tetherplan::task::PlanSettings;

/// Where an arm-level call goes.
pub enum ArmGoal {
    /// The arm's joint values (rad).
    Joints(Vec<f64>),
    /// A TCP pose (world).
    Pose(Iso3),
}

/// One arm-level call: the scene, the arm, the start, the tool, the mode and the settings.
pub struct ArmRequest {
    scene: Arc<SceneParts>,
    /// Index in the world's groups of the arm (of the holder for `is_valid`); `None` for no
    /// arm (`is_valid` of a resting tool).
    arm: Option<usize>,
    start: Vec<f64>,
    tool: ToolAt,
    constrained: bool,
    settings: PlanSettings,
}

impl ArmRequest {
    /// The call on `scene` for arm `arm` ("" for none) from `start` (default home), the tool
    /// `tool` ("resting", a grasp name held by `arm`, or `None`: no tool and no cable), in
    /// `mode` (default the scene's),
    /// with the planner `options`. `ValueError` for an unknown arm, grasp or mode.
    pub fn new(
        scene: &Scene,
        arm: &str,
        start: Option<Vec<f64>>,
        tool: Option<&str>,
        mode: Option<&str>,
        options: PlannerOptions<'_>,
    ) -> PyResult<Self> {
        let parts = scene.parts();
        let world = &parts.world;
        let arm = if arm.is_empty() {
            None
        } else {
            Some(world.arm_index(arm).map_err(|e| argument_error(e, "arm"))?)
        };
        let tool = match tool {
            Some("resting") => ToolAt::Free(parts.task.start),
            Some(grasp) => {
                let pose = parts
                    .task
                    .grasp(grasp)
                    .map_err(|e| argument_error(e, "tool"))?
                    .pose;
                let group = arm.ok_or_else(|| {
                    PyValueError::new_err("tool: a grasped tool needs the arm that holds it")
                })?;
                ToolAt::HeldBy { group, grasp: pose }
            }
            None => ToolAt::Absent,
        };
        let constrained = match mode {
            Some(mode) => constrained(mode)?,
            None => parts.task.constrained,
        };
        Ok(ArmRequest {
            scene: Arc::clone(parts),
            arm,
            start: start.unwrap_or_else(|| world.home_configuration()),
            tool,
            constrained,
            settings: options.applied_to(&parts.settings)?,
        })
    }

    fn call(&self) -> tetherplan::Result<ArmCall<'_>> {
        ArmCall::new(
            &self.scene.world,
            &self.settings,
            self.constrained,
            &self.start,
            self.tool,
        )
    }

    fn group(&self) -> &tetherplan::world::Group {
        // `new` checked the index; `is_valid` alone has no arm and does not ask.
        &self.scene.world.groups()[self.arm.unwrap_or_default()]
    }

    /// The arm's valid IK solutions at `pose`, nearest to `reference` (default its home).
    pub fn ik(
        &self,
        pose: &Iso3,
        reference: Option<Vec<f64>>,
    ) -> tetherplan::Result<Vec<Vec<f64>>> {
        let group = self.group();
        let reference = reference.unwrap_or_else(|| group.home().to_vec());
        self.call()?.ik(group, pose, &reference)
    }

    /// Why the start is invalid, `None` when it is valid.
    pub fn invalidity(&self) -> tetherplan::Result<Option<String>> {
        invalidity(
            &self.scene.world,
            &self.settings,
            self.constrained,
            &self.start,
            self.tool,
        )
    }

    /// Plans the arm to `goal`, without the GIL, stopped by `cancel` or `timeout_s`.
    pub fn run(
        mut self,
        py: Python<'_>,
        cancel: Option<&CancelToken>,
        timeout_s: Option<f64>,
        goal: ArmGoal,
    ) -> PyResult<Plan> {
        let what = match goal {
            ArmGoal::Joints(_) => "goal_q",
            ArmGoal::Pose(_) => "tcp_pose",
        };
        let result = run_stoppable(py, cancel, timeout_s, Some(what), move |token| {
            self.settings.planner.cancel = token;
            let call = self.call()?;
            let group = self.group();
            match &goal {
                ArmGoal::Joints(q) => call.plan_qpos(group, q),
                ArmGoal::Pose(pose) => call.plan_pose(group, pose),
            }
        });
        result.map(Plan::new)
    }
}
