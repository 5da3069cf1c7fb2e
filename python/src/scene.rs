//! A loaded scene and planning on it.

use crate::arrays::{configuration, pose_from_matrix, pose_matrix};
use crate::errors::to_py;
use crate::plan::Plan;
use numpy::{AllowTypeChange, IntoPyArray, PyArray1, PyArray2, PyArrayLike2};
use pyo3::exceptions::{PyNotImplementedError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict};
use std::path::PathBuf;
use std::sync::Arc;
use tetherplan::regrasp::{self, RegraspSettings};
use tetherplan::scene::Scene as CoreScene;
use tetherplan::task::{single_arm, PlanSettings, Task};

/// A scene: the robot, its arms, the tool, the balancer and its cable, the obstacles, the
/// scene file's task and planner settings. Immutable; share it between threads freely.
#[pyclass(frozen, module = "tetherplan")]
pub struct Scene {
    scene: Arc<CoreScene>,
}

/// One planning call, ready to run without the GIL.
struct Request {
    scene: Arc<CoreScene>,
    task: Task,
    settings: PlanSettings,
    single_arm: bool,
}

impl Request {
    fn run(&self) -> tetherplan::Result<tetherplan::plan::Plan> {
        let world = &self.scene.world;
        if self.single_arm {
            single_arm::plan(world, &self.task, &self.settings)
        } else {
            regrasp::plan(
                world,
                &self.task,
                &self.settings,
                &RegraspSettings::default(),
            )
        }
    }
}

/// An OMPL parameter's value as its ParamSet takes it: booleans as 1 or 0, anything else as
/// Python's `str()` of it.
fn param_value(value: &Bound<'_, PyAny>) -> PyResult<String> {
    if let Ok(flag) = value.cast::<PyBool>() {
        return Ok(if flag.is_true() { "1" } else { "0" }.to_owned());
    }
    Ok(value.str()?.to_string())
}

#[pymethods]
impl Scene {
    /// Reads, validates and builds the scene file (TOML) at `path`. Raises `SceneError`
    /// naming the file and field when it is invalid.
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let scene = py.detach(move || CoreScene::load(&path)).map_err(to_py)?;
        Ok(Scene {
            scene: Arc::new(scene),
        })
    }

    /// The arms (planning group names).
    #[getter]
    fn arms(&self) -> Vec<String> {
        self.scene
            .world
            .groups
            .iter()
            .map(|g| g.name.clone())
            .collect()
    }

    /// The robot's movable joint names, the order of every full configuration.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        let robot = &self.scene.world.robot;
        robot
            .dof_joints()
            .iter()
            .map(|&j| robot.joints()[j].name.clone())
            .collect()
    }

    /// The robot's home configuration (rad): every arm at its home.
    #[getter]
    fn home<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.scene.world.home_configuration().into_pyarray(py)
    }

    /// The tool's pose at the start of the scene's task (4×4), hanging from the balancer.
    #[getter]
    fn tool_start<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        pose_matrix(py, &self.scene.task.start)
    }

    /// The tool's goal pose of the scene's task (4×4).
    #[getter]
    fn goal<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        pose_matrix(py, &self.scene.task.goal)
    }

    /// The task's candidate grasps (names), in the order they are tried.
    #[getter]
    fn grasps(&self) -> Vec<String> {
        self.scene
            .task
            .grasps
            .iter()
            .map(|g| g.name.clone())
            .collect()
    }

    /// The cable's bending threshold θ (degrees).
    #[getter]
    fn threshold_deg(&self) -> f64 {
        self.scene.world.tether.threshold.to_degrees()
    }

    /// Plans the scene's task and returns the certified (or, unconstrained, possibly
    /// uncertified) plan. Every argument defaults to the scene file's value.
    ///
    /// - `arm`: plan with this arm alone (no handover); by default the dual-arm regrasp
    ///   planner, which hands the tool over between the arms where it must.
    /// - `mode`: "constrained" (θ and the cable checked while planning) or "unconstrained".
    /// - `planner`: an OMPL planner name (see `planners()`); `params` its parameters as a
    ///   dict (values as strings, numbers or booleans). A `planner` other than the scene's
    ///   starts from that planner's own defaults, not the scene's parameters.
    /// - `seed`, `time_limit_s`, `max_iterations` (0: none), `simplify`, `straight_first`:
    ///   as the scene file's `[planner]`.
    /// - `start`: the robot's start configuration (full, in `joint_names` order); for now
    ///   only `home` (another start raises NotImplementedError: the core plans from home).
    /// - `goal`: the tool's goal pose (4×4) instead of the scene's.
    ///
    /// The GIL is released while planning. Raises `NoPlanError` when there is no plan,
    /// `PlannerError` for an unknown planner or parameter, `ValueError` for malformed
    /// arguments.
    #[pyo3(signature = (*, arm=None, mode=None, planner=None, params=None, seed=None, time_limit_s=None, max_iterations=None, simplify=None, straight_first=None, start=None, goal=None))]
    #[allow(clippy::too_many_arguments)]
    fn plan(
        &self,
        py: Python<'_>,
        arm: Option<String>,
        mode: Option<&str>,
        planner: Option<String>,
        params: Option<Bound<'_, PyDict>>,
        seed: Option<u64>,
        time_limit_s: Option<f64>,
        max_iterations: Option<u32>,
        simplify: Option<bool>,
        straight_first: Option<bool>,
        start: Option<Vec<f64>>,
        goal: Option<PyArrayLike2<'_, f64, AllowTypeChange>>,
    ) -> PyResult<Plan> {
        let scene = &self.scene;
        let mut task = scene.task.clone();
        let mut settings = scene.settings.clone();
        let single_arm = arm.is_some();
        if let Some(arm) = arm {
            if scene.world.group(&arm).is_none() {
                return Err(PyValueError::new_err(format!(
                    "arm: `{arm}` is not an arm of the scene; its arms: {}",
                    self.arms().join(", ")
                )));
            }
            task.arm = arm;
        }
        match mode {
            None => {}
            Some("constrained") => task.constrained = true,
            Some("unconstrained") => task.constrained = false,
            Some(other) => {
                return Err(PyValueError::new_err(format!(
                    "mode: `{other}` is neither \"constrained\" nor \"unconstrained\""
                )))
            }
        }
        let p = &mut settings.planner;
        if let Some(name) = planner {
            if name != p.planner {
                p.params.clear();
            }
            p.planner = name;
        }
        if let Some(params) = params {
            p.params = params
                .iter()
                .map(|(k, v)| Ok((k.str()?.to_string(), param_value(&v)?)))
                .collect::<PyResult<_>>()?;
        }
        if let Some(seed) = seed {
            p.seed = seed;
        }
        if let Some(limit) = time_limit_s {
            if !(limit.is_finite() && limit > 0.0) {
                return Err(PyValueError::new_err(format!(
                    "time_limit_s: {limit} is not a positive number of seconds"
                )));
            }
            p.time_limit_s = limit;
        }
        if let Some(iterations) = max_iterations {
            p.max_iterations = iterations;
        }
        if let Some(simplify) = simplify {
            p.simplify = simplify;
        }
        if let Some(straight) = straight_first {
            settings.straight_first = straight;
        }
        if let Some(goal) = goal {
            task.goal = pose_from_matrix(goal, "goal")?;
        }
        if let Some(start) = start {
            let start = configuration(start, scene.world.robot.dof(), "start")?;
            if start != scene.world.home_configuration() {
                return Err(PyNotImplementedError::new_err(
                    "start: the core plans from the home configuration only (its entry point for another start is not there yet)",
                ));
            }
        }
        let request = Request {
            scene: Arc::clone(scene),
            task,
            settings,
            single_arm,
        };
        py.detach(move || request.run())
            .map(Plan::new)
            .map_err(to_py)
    }

    fn __repr__(&self) -> String {
        format!(
            "<tetherplan.Scene {}: arms {}>",
            self.scene.config.file.display(),
            self.arms().join(", ")
        )
    }
}
