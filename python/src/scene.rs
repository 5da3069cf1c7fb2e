//! A scene (loaded from a file or made by the builder) and planning on it.

use crate::arm::{ArmGoal, ArmRequest};
use crate::arrays::{pose_from_matrix, pose_matrix};
use crate::builder::build_scene;
use crate::cancel::{run_stoppable, CancelToken};
use crate::errors::{argument_error, to_py};
use crate::plan::Plan;
use crate::sources::{mirrored, Recipe, Sources};
use numpy::{AllowTypeChange, IntoPyArray, PyArray1, PyArray2, PyArrayLike1, PyArrayLike2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyBytes, PyDict, PyTuple};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use tetherplan::regrasp::{Planner, RegraspSettings};
use tetherplan::scene::Scene as CoreScene;
use tetherplan::task::arm::tcp_pose;
use tetherplan::task::{single_arm, PlanSettings, Task};
use tetherplan::world::{set_arm, World};

/// What a scene plans with, wherever it came from.
pub struct SceneParts {
    /// Robot, collision, tool and cable.
    pub world: World,
    /// The task planned by default.
    pub task: Task,
    /// Planner and certifier settings.
    pub settings: PlanSettings,
    /// The regrasp planner's settings (handover poses).
    pub regrasp: RegraspSettings,
    /// Where the scene came from, for `repr`: its file, or "built".
    pub origin: String,
    /// What it was built from, for pickling.
    pub sources: Sources,
}

/// The scene of the scene file at `path`. `rebuilt` is the original's name (for `repr`) and
/// sources when the scene is rebuilt from a pickle; without it, the sources are read.
fn load_parts(path: &Path, rebuilt: Option<(&str, &Sources)>) -> tetherplan::Result<SceneParts> {
    let scene = CoreScene::load(path)?;
    let regrasp = scene.regrasp_settings()?;
    let (origin, sources) = match rebuilt {
        Some((origin, sources)) => (origin.to_owned(), sources.clone()),
        None => (
            scene.config.file.display().to_string(),
            Sources::of_file(&scene.config, &scene.world)?,
        ),
    };
    Ok(SceneParts {
        origin,
        world: scene.world,
        task: scene.task,
        settings: scene.settings,
        regrasp,
        sources,
    })
}

/// The scene that `sources` describe, rebuilt from their files' contents (written under a
/// temporary folder); `origin` names it in `repr`.
fn rebuild(sources: &Sources, origin: &str) -> tetherplan::Result<SceneParts> {
    sources.rebuilt(|root| match &sources.recipe {
        Recipe::File { scene } => load_parts(&mirrored(root, scene), Some((origin, sources))),
        Recipe::Built { steps, task } => build_scene(steps, task.clone(), Some((root, sources))),
    })
}

/// A scene: the robot, its arms, the tool, the balancer and its cable, the obstacles, the
/// task and planner settings; from a scene file (`Scene.load`) or from `WorldBuilder.build`.
/// Immutable; share it between threads freely.
#[pyclass(frozen, module = "tetherplan")]
pub struct Scene {
    scene: Arc<SceneParts>,
}

impl Scene {
    /// Wraps a scene's parts.
    pub fn new(parts: SceneParts) -> Self {
        Scene {
            scene: Arc::new(parts),
        }
    }
}

/// One planning call, ready to run without the GIL.
struct Request {
    scene: Arc<SceneParts>,
    task: Task,
    settings: PlanSettings,
    /// Plan with `task.arm` alone (no handover).
    single_arm: bool,
    /// The robot's full configuration at the start.
    start: Vec<f64>,
    /// The full configuration every arm moves to at the end, if any.
    end: Option<Vec<f64>>,
}

impl Request {
    fn run(self) -> tetherplan::Result<tetherplan::plan::Plan> {
        let world = &self.scene.world;
        if self.single_arm {
            return single_arm::plan_between(
                world,
                &self.task,
                &self.settings,
                &self.start,
                self.end.as_deref(),
            );
        }
        let planner = Planner::new(world, self.settings).with_regrasp(self.scene.regrasp.clone());
        match &self.end {
            None => planner.plan(&self.task, &self.start),
            Some(end) => planner.plan_returning(&self.task, &self.start, end),
        }
    }
}

/// A full robot configuration from `value` (`what` names the argument): either every joint's
/// value in `joint_names` order (a 1-D array-like), or a dict from arm names to that arm's
/// values, every other joint at home. Checked: the length, each value finite and within its
/// joint's limits.
pub fn robot_configuration(
    world: &World,
    value: &Bound<'_, PyAny>,
    what: &str,
) -> PyResult<Vec<f64>> {
    let q = if let Ok(arms) = value.cast::<PyDict>() {
        let mut q = world.home_configuration();
        for (name, values) in arms.iter() {
            let name: String = name.extract().map_err(|_| {
                PyValueError::new_err(format!("{what}: the keys are arm names (strings)"))
            })?;
            let group = world.arm(&name).map_err(|e| argument_error(e, what))?;
            let values = vector(
                &values,
                &format!("{what}['{name}']"),
                "the arm's joint values, a 1-D array of numbers",
            )?;
            let dof = group.chain().dof();
            if values.len() != dof {
                return Err(PyValueError::new_err(format!(
                    "{what}['{name}']: {} values, the arm has {dof} joints",
                    values.len()
                )));
            }
            set_arm(&mut q, group.chain(), &values);
        }
        q
    } else {
        vector(
            value,
            what,
            "a full robot configuration (a 1-D array of numbers, in `joint_names` order) or a dict from arm names to their joint values",
        )?
    };
    world
        .check_configuration(&q, what)
        .map_err(|e| argument_error(e, what))?;
    Ok(q)
}

/// The values of a 1-D array-like of numbers; `what` names the argument and `expected` says
/// what it should be, in the error.
pub fn vector(value: &Bound<'_, PyAny>, what: &str, expected: &str) -> PyResult<Vec<f64>> {
    let array: PyArrayLike1<'_, f64, AllowTypeChange> = value
        .extract()
        .map_err(|_| PyValueError::new_err(format!("{what}: expected {expected}")))?;
    Ok(array.as_array().to_vec())
}

/// Whether the tether constraints apply in `mode`: "constrained" or "unconstrained".
pub fn constrained(mode: &str) -> PyResult<bool> {
    match mode {
        "constrained" => Ok(true),
        "unconstrained" => Ok(false),
        other => Err(PyValueError::new_err(format!(
            "mode: `{other}` is neither \"constrained\" nor \"unconstrained\""
        ))),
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

/// The planner options of a call, each `None` for the scene's own.
#[derive(Default)]
pub struct PlannerOptions<'py> {
    /// An OMPL planner name.
    pub planner: Option<String>,
    /// Its parameters.
    pub params: Option<Bound<'py, PyDict>>,
    /// The planner's seed.
    pub seed: Option<u64>,
    /// Each motion's time limit (s).
    pub time_limit_s: Option<f64>,
    /// Each motion's iteration limit (0: none).
    pub max_iterations: Option<u32>,
    /// Whether paths are simplified.
    pub simplify: Option<bool>,
    /// Whether the straight motion is tried first.
    pub straight_first: Option<bool>,
}

impl<'py> PlannerOptions<'py> {
    /// The options of the arm-level calls.
    pub fn of(
        planner: Option<String>,
        params: Option<Bound<'py, PyDict>>,
        seed: Option<u64>,
        time_limit_s: Option<f64>,
    ) -> Self {
        PlannerOptions {
            planner,
            params,
            seed,
            time_limit_s,
            ..Self::default()
        }
    }

    /// `settings` with these options; `ValueError` for a time limit that is not positive.
    /// A planner other than the settings' starts from its own default parameters.
    pub fn applied_to(self, settings: &PlanSettings) -> PyResult<PlanSettings> {
        let mut settings = settings.clone();
        let p = &mut settings.planner;
        if let Some(name) = self.planner {
            if name != p.planner {
                p.params.clear();
            }
            p.planner = name;
        }
        if let Some(params) = self.params {
            p.params = params
                .iter()
                .map(|(k, v)| Ok((k.str()?.to_string(), param_value(&v)?)))
                .collect::<PyResult<_>>()?;
        }
        if let Some(seed) = self.seed {
            p.seed = seed;
        }
        if let Some(limit) = self.time_limit_s {
            if !(limit.is_finite() && limit > 0.0) {
                return Err(PyValueError::new_err(format!(
                    "time_limit_s: {limit} is not a positive number of seconds"
                )));
            }
            p.time_limit_s = limit;
        }
        if let Some(iterations) = self.max_iterations {
            p.max_iterations = iterations;
        }
        if let Some(simplify) = self.simplify {
            p.simplify = simplify;
        }
        if let Some(straight) = self.straight_first {
            settings.straight_first = straight;
        }
        Ok(settings)
    }
}

impl Scene {
    /// The scene's parts.
    pub fn parts(&self) -> &Arc<SceneParts> {
        &self.scene
    }

    /// The full start configuration of an arm-level call, checked (`None`: home).
    fn start_of(&self, start: Option<Bound<'_, PyAny>>) -> PyResult<Option<Vec<f64>>> {
        start
            .map(|start| robot_configuration(&self.scene.world, &start, "start"))
            .transpose()
    }
}

#[pymethods]
impl Scene {
    /// Reads, validates and builds the scene file (TOML) at `path`. Raises `SceneError`
    /// naming the file and field when it is invalid.
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        py.detach(move || load_parts(&path, None))
            .map(Scene::new)
            .map_err(to_py)
    }

    /// Pickles with what the scene was built from: its recipe (the scene file's path, or the
    /// builder's parts) and the contents of every file it read (scene file, URDF, SRDF,
    /// meshes), so that a process without those files rebuilds it (`Scene._rebuild`).
    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let sources = &self.scene.sources;
        let recipe = serde_json::to_string(&sources.recipe)
            .map_err(|e| PyValueError::new_err(format!("scene: its recipe: {e}")))?;
        let files = PyDict::new(py);
        for (path, bytes) in &sources.files {
            files.set_item(path.to_string_lossy(), PyBytes::new(py, bytes))?;
        }
        let rebuild = py.get_type::<Scene>().getattr("_rebuild")?;
        let args = PyTuple::new(
            py,
            [
                recipe.into_pyobject(py)?.into_any(),
                files.into_any(),
                self.scene.origin.clone().into_pyobject(py)?.into_any(),
            ],
        )?;
        Ok((rebuild, args))
    }

    /// The scene of a pickle (`Scene.__reduce__`): `recipe` (JSON), `files` (the contents of
    /// each file by its path where it was read) and `origin` (the original's name in `repr`).
    /// Raises `SceneError` as loading or building the original would.
    #[staticmethod]
    fn _rebuild(
        py: Python<'_>,
        recipe: &str,
        files: BTreeMap<PathBuf, Vec<u8>>,
        origin: String,
    ) -> PyResult<Self> {
        let recipe: Recipe = serde_json::from_str(recipe)
            .map_err(|e| PyValueError::new_err(format!("recipe: not a scene's recipe: {e}")))?;
        let sources = Sources { recipe, files };
        py.detach(move || rebuild(&sources, &origin))
            .map(Scene::new)
            .map_err(to_py)
    }

    /// The arms (planning group names).
    #[getter]
    fn arms(&self) -> Vec<String> {
        self.scene.world.arm_names()
    }

    /// The robot's movable joint names, the order of every full configuration.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.scene.world.joint_names()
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
        self.scene.task.grasp_names()
    }

    /// The cable's bending threshold θ (degrees).
    #[getter]
    fn threshold_deg(&self) -> f64 {
        self.scene.world.tether().threshold.to_degrees()
    }

    /// Plans the scene's task and returns the certified (or, unconstrained, possibly
    /// uncertified) plan. Every argument defaults to the scene's value.
    ///
    /// - `arm`: plan with this arm alone (no handover); by default the dual-arm
    ///   regrasp planner, which hands the tool over between the arms where it must.
    /// - `mode`: "constrained" (θ and the cable checked while planning) or "unconstrained".
    /// - `planner`: an OMPL planner name (see `planners()`); `params` its parameters as a
    ///   dict (values as strings, numbers or booleans). A `planner` other than the scene's
    ///   starts from that planner's own defaults, not the scene's parameters.
    /// - `seed`, `time_limit_s`, `max_iterations` (0: none), `simplify`, `straight_first`:
    ///   as the scene file's `[planner]`.
    /// - `start`: the robot's configuration at the start (rad; default `home`): every joint
    ///   in `joint_names` order, or a dict from arm names to their joint values (the other
    ///   arms at home). The plan's first waypoint is this configuration; the tool hangs at
    ///   `tool_start` whatever the arms' start.
    /// - `end`: a configuration (same forms) that every arm moves to after the tool is
    ///   placed, one arm after the other, gripper open; by default the arms stay where they
    ///   released the tool.
    /// - `goal`: the tool's goal pose (4×4) instead of the scene's.
    /// - `cancel`: a `CancelToken`; cancelling it (from another thread) raises
    ///   `CancelledError`.
    /// - `timeout_s`: the whole call's time limit (s), over all its motions (each keeps
    ///   `time_limit_s` too); past it, `PlanTimeoutError` (a `CancelledError`). Both stop
    ///   the call at the planner's next state check or motion.
    ///
    /// The GIL is released while planning. Raises `NoPlanError` when there is no plan,
    /// `PlannerError` for an unknown planner or parameter, `ValueError` for malformed
    /// arguments (a `start` or `end` of the wrong length, not finite or outside the joint
    /// limits: the message names the argument and the joint).
    #[pyo3(signature = (*, arm=None, mode=None, planner=None, params=None, seed=None, time_limit_s=None, max_iterations=None, simplify=None, straight_first=None, start=None, end=None, goal=None, cancel=None, timeout_s=None))]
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
        start: Option<Bound<'_, PyAny>>,
        end: Option<Bound<'_, PyAny>>,
        goal: Option<PyArrayLike2<'_, f64, AllowTypeChange>>,
        cancel: Option<PyRef<'_, CancelToken>>,
        timeout_s: Option<f64>,
    ) -> PyResult<Plan> {
        let scene = &self.scene;
        let world = &scene.world;
        let mut task = scene.task.clone();
        let single_arm = arm.is_some();
        if let Some(arm) = arm {
            world.arm(&arm).map_err(|e| argument_error(e, "arm"))?;
            task.arm = arm;
        }
        if let Some(mode) = mode {
            task.constrained = constrained(mode)?;
        }
        let settings = PlannerOptions {
            planner,
            params,
            seed,
            time_limit_s,
            max_iterations,
            simplify,
            straight_first,
        }
        .applied_to(&scene.settings)?;
        if let Some(goal) = goal {
            task.goal = pose_from_matrix(goal, "goal")?;
        }
        let start = match start {
            Some(start) => robot_configuration(world, &start, "start")?,
            None => world.home_configuration(),
        };
        let end = end
            .map(|end| robot_configuration(world, &end, "end"))
            .transpose()?;
        let mut request = Request {
            scene: Arc::clone(scene),
            task,
            settings,
            single_arm,
            start,
            end,
        };
        run_stoppable(py, cancel.as_deref(), timeout_s, None, move |token| {
            request.settings.planner.cancel = token;
            request.run()
        })
        .map(Plan::new)
    }

    /// The indices in `joint_names` (and in every full configuration) of the joints of arm
    /// `arm`, from its base to its tip. Raises `ValueError` for an unknown arm.
    fn arm_joint_indices(&self, arm: &str) -> PyResult<Vec<usize>> {
        let group = self
            .scene
            .world
            .arm(arm)
            .map_err(|e| argument_error(e, "arm"))?;
        Ok(group.chain().dof_indices().to_vec())
    }

    /// The world pose (4×4) of arm `arm`'s TCP (its tip link, the grasp centre) at the arm's
    /// joint values `q_arm` (rad, (arm joints,)), the rest of the robot at home. Raises
    /// `ValueError` for an unknown arm or a `q_arm` of the wrong length or not finite.
    fn fk<'py>(
        &self,
        py: Python<'py>,
        arm: &str,
        q_arm: Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let world = &self.scene.world;
        let group = world.arm(arm).map_err(|e| argument_error(e, "arm"))?;
        let q = vector(
            &q_arm,
            "q_arm",
            "the arm's joint values, a 1-D array of numbers",
        )?;
        let pose = tcp_pose(world, group, &q).map_err(|e| argument_error(e, "q_arm"))?;
        Ok(pose_matrix(py, &pose))
    }

    /// The IK solutions of arm `arm` at TCP pose `tcp_pose` (4×4, world) that are valid (the
    /// planner's checker, the tool resting at `tool_start`, the rest of the robot at home),
    /// each a (arm joints,) array (rad) within the joint limits, nearest to `reference` (the
    /// arm's joint values, default its home) first; empty when there is none. Raises
    /// `ValueError` for an unknown arm or a malformed argument.
    #[pyo3(signature = (arm, tcp_pose, reference=None))]
    fn ik<'py>(
        &self,
        py: Python<'py>,
        arm: &str,
        tcp_pose: PyArrayLike2<'py, f64, AllowTypeChange>,
        reference: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Vec<Bound<'py, PyArray1<f64>>>> {
        let call = ArmRequest::new(
            self,
            arm,
            None,
            Some("resting"),
            None,
            PlannerOptions::default(),
        )?;
        let pose = pose_from_matrix(tcp_pose, "tcp_pose")?;
        let reference = reference
            .map(|r| {
                vector(
                    &r,
                    "reference",
                    "the arm's joint values, a 1-D array of numbers",
                )
            })
            .transpose()?;
        let solutions = py
            .detach(move || call.ik(&pose, reference))
            .map_err(|e| argument_error(e, "reference"))?;
        Ok(solutions.into_iter().map(|q| q.into_pyarray(py)).collect())
    }

    /// Whether the full robot configuration `q` (rad, (joints,) in `joint_names` order, or a
    /// dict from arm names to their values) is valid, as the planner's checker sees it, and
    /// why not: `(True, None)` or `(False, reason)`. `tool` is `"resting"` (at `tool_start`,
    /// its cable an obstacle), a grasp name, the tool held by `holder` (an arm name) with
    /// that grasp, or `None` (no tool and no cable). `mode` as `plan`'s (default the scene's): unconstrained, the cable is not
    /// an obstacle and θ is not checked. Raises `ValueError` for a malformed argument (a `q`
    /// outside the joint limits among them).
    #[pyo3(signature = (q, tool="resting", holder=None, *, mode=None))]
    fn is_valid(
        &self,
        py: Python<'_>,
        q: Bound<'_, PyAny>,
        tool: Option<&str>,
        holder: Option<&str>,
        mode: Option<&str>,
    ) -> PyResult<(bool, Option<String>)> {
        let q = robot_configuration(&self.scene.world, &q, "q")?;
        let holder = match (tool, holder) {
            (Some("resting"), None) | (None, None) => None,
            (Some("resting"), Some(_)) => {
                return Err(PyValueError::new_err(
                    "holder: a resting tool has no holder; give a grasp name as `tool`",
                ))
            }
            (None, Some(_)) => {
                return Err(PyValueError::new_err(
                    "holder: there is no tool to hold (tool=None); give a grasp name as `tool`",
                ))
            }
            (Some(_), None) => {
                return Err(PyValueError::new_err(
                    "holder: a grasped tool needs the arm that holds it",
                ))
            }
            (_, Some(holder)) => Some(holder),
        };
        let arm = holder.unwrap_or_default();
        let call = ArmRequest::new(self, arm, Some(q), tool, mode, PlannerOptions::default())?;
        let why = py
            .detach(move || call.invalidity())
            .map_err(|e| argument_error(e, "q"))?;
        Ok((why.is_none(), why))
    }

    /// Plans arm `arm` from `start` to its joint values `goal_q` (rad, (arm joints,)), the
    /// other joints still: a certified plan of one segment (a transit, or a transfer when
    /// the arm holds the tool), as mplib's `plan_qpos`.
    ///
    /// - `start`: the whole robot's configuration (rad; default `home`): (joints,) in
    ///   `joint_names` order, or a dict from arm names to their values.
    /// - `tool`: `"resting"` (at `tool_start`, its cable an obstacle while constrained), a
    ///   grasp name (`grasps`): the tool held by `arm` with that grasp, or `None`: no tool
    ///   and no cable (the segment's `tool` is `{"state": "absent"}`).
    /// - `mode`, `planner`, `params`, `seed`, `time_limit_s`, `cancel`, `timeout_s`: as
    ///   `plan`'s.
    ///
    /// The GIL is released while planning. Raises `NoPlanError` when the start or the goal
    /// is invalid (saying why) or no motion is found, `ValueError` for a malformed argument
    /// (a `goal_q` of the wrong length or outside the joint limits among them).
    #[pyo3(signature = (arm, goal_q, *, start=None, tool="resting", mode=None, planner=None, params=None, seed=None, time_limit_s=None, cancel=None, timeout_s=None))]
    #[allow(clippy::too_many_arguments)]
    fn plan_qpos(
        &self,
        py: Python<'_>,
        arm: &str,
        goal_q: Bound<'_, PyAny>,
        start: Option<Bound<'_, PyAny>>,
        tool: Option<&str>,
        mode: Option<&str>,
        planner: Option<String>,
        params: Option<Bound<'_, PyDict>>,
        seed: Option<u64>,
        time_limit_s: Option<f64>,
        cancel: Option<PyRef<'_, CancelToken>>,
        timeout_s: Option<f64>,
    ) -> PyResult<Plan> {
        let goal = vector(
            &goal_q,
            "goal_q",
            "the arm's joint values, a 1-D array of numbers",
        )?;
        let start = self.start_of(start)?;
        let options = PlannerOptions::of(planner, params, seed, time_limit_s);
        let call = ArmRequest::new(self, arm, start, tool, mode, options)?;
        call.run(py, cancel.as_deref(), timeout_s, ArmGoal::Joints(goal))
    }

    /// Plans arm `arm` from `start` to TCP pose `tcp_pose` (4×4, world): to whichever of the
    /// arm's valid IK solutions there the planner reaches, as mplib's `plan_pose`. Arguments
    /// as `plan_qpos`'s; raises `NoPlanError` also when no IK solution is valid there.
    #[pyo3(signature = (arm, tcp_pose, *, start=None, tool="resting", mode=None, planner=None, params=None, seed=None, time_limit_s=None, cancel=None, timeout_s=None))]
    #[allow(clippy::too_many_arguments)]
    fn plan_pose(
        &self,
        py: Python<'_>,
        arm: &str,
        tcp_pose: PyArrayLike2<'_, f64, AllowTypeChange>,
        start: Option<Bound<'_, PyAny>>,
        tool: Option<&str>,
        mode: Option<&str>,
        planner: Option<String>,
        params: Option<Bound<'_, PyDict>>,
        seed: Option<u64>,
        time_limit_s: Option<f64>,
        cancel: Option<PyRef<'_, CancelToken>>,
        timeout_s: Option<f64>,
    ) -> PyResult<Plan> {
        let pose = pose_from_matrix(tcp_pose, "tcp_pose")?;
        let start = self.start_of(start)?;
        let options = PlannerOptions::of(planner, params, seed, time_limit_s);
        let call = ArmRequest::new(self, arm, start, tool, mode, options)?;
        call.run(py, cancel.as_deref(), timeout_s, ArmGoal::Pose(pose))
    }

    fn __repr__(&self) -> String {
        format!(
            "<tetherplan.Scene {}: arms {}>",
            self.scene.origin,
            self.arms().join(", ")
        )
    }
}
