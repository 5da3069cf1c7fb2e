//! `tetherplan.WorldBuilder`: a scene from its parts — the robot, its arms, the tool, the
//! balancer, the obstacles — and a task, instead of a scene file.
//!
//! The parts take the scene file's keys and units (metres, kilograms, newtons, degrees), and
//! the core's `WorldBuilder` checks them with the scene file's messages, naming each field as
//! the scene file spells it (`balancer.tension_n`, `robot.groups[1].home_deg`). Poses are 4×4
//! homogeneous matrices, as everywhere in the Python API.

use crate::arrays::{pose_from_matrix, scene_pose};
use crate::errors::to_py;
use crate::scene::{constrained, Scene, SceneParts};
use crate::sources::{builder_of, file_key, tool_start, Sources, Step};
use numpy::{AllowTypeChange, PyArrayLike2};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use serde::de::DeserializeOwned;
use serde_json::{json, Map, Value};
use std::path::{Path, PathBuf};
use tetherplan::config::Shape;
use tetherplan::math::Iso3;
use tetherplan::regrasp::RegraspSettings;
use tetherplan::scene::{
    build_task, BalancerConfig, GroupConfig, ObstacleConfig, ReferenceDirection, TaskConfig,
    ToolConfig, ToolShape,
};
use tetherplan::task::PlanSettings;
use tetherplan::Error;

/// Builds a scene from its parts; every method but `build` changes this builder and returns
/// it, so calls chain::
///
///     scene = (tetherplan.WorldBuilder()
///              .urdf_file("assets/robots/ur3_dual.urdf")
///              .group("left_arm", base_link="left_base_link", tip_link="left_tcp",
///                     ik="ur", home_deg=[15, -60, -120, -180, -120, 0])
///              .tool("screwdriver", mass_kg=0.3, connection_point=[0, 0, 0.075],
///                    shapes=[{"type": "cylinder", "radius": 0.016, "length": 0.15}],
///                    start=tetherplan.pose([0.38, 0, 1.32], [0, 0, 0]))
///              .balancer(anchor=[0.38, 0, 1.85])
///              .build(goal=tetherplan.pose([0.42, 0.12, 1.36], [0, 0, 0])))
///
/// A shape (of the tool or an obstacle) is a dict with the scene file's keys: "type" ("box",
/// "cylinder", "sphere", "capsule" or "mesh"), the kind's own keys ("size"; "radius",
/// "length"; "radius"; "file", "scale") and an optional "pose" (4×4, default identity). A
/// mesh "file" is relative to the working directory.
///
/// A value out of range raises `SceneError` naming the field as the scene file spells it; a
/// missing part (no robot, no tool, ...) raises it from `build`.
#[pyclass(module = "tetherplan")]
pub struct WorldBuilder {
    /// The calls so far, replayed on the core builder by `build` (and by a process that
    /// unpickles the scene).
    steps: Vec<Step>,
    /// Groups added so far, to name the next one in errors (`robot.groups[i]`).
    groups: usize,
    /// Obstacles added so far, to name the next one in errors (`environment[i]`).
    obstacles: usize,
}

/// A `SceneError` naming `field` as the scene file spells it.
fn invalid(field: &str, message: impl ToString) -> PyErr {
    to_py(Error::Invalid {
        field: field.to_owned(),
        message: message.to_string(),
    })
}

/// A value of a scene-file part from its keys; errors name `field`.
fn from_json<T: DeserializeOwned>(field: &str, value: Value) -> PyResult<T> {
    serde_json::from_value(value).map_err(|e| invalid(field, e))
}

/// `value` (None, bool, int, float, str, path, dict, list, tuple or numpy array) as JSON, to
/// be read as a scene file's value; `field` names it in errors.
fn json_value(value: &Bound<'_, PyAny>, field: &str) -> PyResult<Value> {
    if value.is_none() {
        return Ok(Value::Null);
    }
    if let Ok(flag) = value.cast::<PyBool>() {
        return Ok(Value::Bool(flag.is_true()));
    }
    if value.cast::<PyInt>().is_ok() {
        return Ok(Value::from(value.extract::<i64>()?));
    }
    if let Ok(number) = value.cast::<PyFloat>() {
        return serde_json::Number::from_f64(number.value())
            .map(Value::Number)
            .ok_or_else(|| invalid(field, "must be finite"));
    }
    if let Ok(text) = value.cast::<PyString>() {
        return Ok(Value::String(text.to_cow()?.into_owned()));
    }
    if let Ok(dict) = value.cast::<PyDict>() {
        let mut map = Map::new();
        for (key, item) in dict.iter() {
            let key: String = key.extract()?;
            let inner = json_value(&item, &format!("{field}.{key}"))?;
            map.insert(key, inner);
        }
        return Ok(Value::Object(map));
    }
    if value.cast::<PyList>().is_ok() || value.cast::<PyTuple>().is_ok() {
        return value
            .try_iter()?
            .enumerate()
            .map(|(i, item)| json_value(&item?, &format!("{field}[{i}]")))
            .collect::<PyResult<_>>()
            .map(Value::Array);
    }
    if value.hasattr("__fspath__")? {
        let path: PathBuf = value.extract()?;
        return Ok(Value::String(path.to_string_lossy().into_owned()));
    }
    if value.hasattr("tolist")? {
        return json_value(&value.call_method0("tolist")?, field);
    }
    Err(PyTypeError::new_err(format!(
        "{field}: {} is not a number, string, list or dict",
        value.get_type().name()?
    )))
}

/// The pose of a 4×4 matrix argument; `field` names it in errors.
fn pose_arg(matrix: &Bound<'_, PyAny>, field: &str) -> PyResult<Iso3> {
    let matrix: PyArrayLike2<'_, f64, AllowTypeChange> = matrix
        .extract()
        .map_err(|_| PyValueError::new_err(format!("{field}: a pose is a 4×4 matrix")))?;
    pose_from_matrix(matrix, field)
}

/// A pose (4×4 matrix) argument as a scene file writes it, in JSON; `field` names it.
fn pose_json(matrix: &Bound<'_, PyAny>, field: &str) -> PyResult<Value> {
    let pose = scene_pose(&pose_arg(matrix, field)?);
    Ok(json!({ "xyz": pose.xyz, "rpy_deg": pose.rpy_deg }))
}

/// A shape dict (see the class) as the scene file's shape table in JSON; `field` names it.
fn shape_json(shape: &Bound<'_, PyAny>, field: &str) -> PyResult<Map<String, Value>> {
    let dict = shape.cast::<PyDict>().map_err(|_| {
        PyValueError::new_err(format!(
            "{field}: a shape is a dict with the scene file's keys (\"type\", its size keys, \"pose\")"
        ))
    })?;
    let mut map = Map::new();
    for (key, value) in dict.iter() {
        let key: String = key
            .extract()
            .map_err(|_| PyValueError::new_err(format!("{field}: the keys are strings")))?;
        let item_field = format!("{field}.{key}");
        let item = if key == "pose" {
            pose_json(&value, &item_field)?
        } else {
            json_value(&value, &item_field)?
        };
        map.insert(key, item);
    }
    Ok(map)
}

/// A mesh shape's file as an absolute path (the builder's mesh files are relative to the
/// working directory when given, wherever the scene is rebuilt).
fn absolute_mesh(shape: &mut Shape) {
    if let Shape::Mesh { path, .. } = shape {
        *path = file_key(path);
    }
}

/// The scene that `steps` and `task` build: the world of the core builder, the task (its arm
/// the first group's), the scene file's default planner and regrasp settings. `rebuilt` is
/// the folder the files were written to and the sources they came from, when the scene is
/// rebuilt from a pickle; without it, the files the steps name are read.
pub fn build_scene(
    steps: &[Step],
    mut task: TaskConfig,
    rebuilt: Option<(&Path, &Sources)>,
) -> tetherplan::Result<SceneParts> {
    let world = builder_of(steps, rebuilt.map(|(root, _)| root)).build()?;
    // The task's arm is the one single-arm plans use, and `Scene.plan(arm=...)` names it.
    task.arm = world
        .groups()
        .first()
        .map(|g| g.name().to_string())
        .unwrap_or_default();
    // `build` succeeded, so there is a tool, and its start.
    let start = tool_start(steps).unwrap_or_default();
    let settings = PlanSettings::default();
    let task_built = build_task(&world, &task, &start, settings.planner.seed)?;
    let sources = match rebuilt {
        Some((_, sources)) => sources.clone(),
        None => Sources::of_steps(steps, &task, &world)?,
    };
    Ok(SceneParts {
        world,
        task: task_built,
        settings,
        regrasp: RegraspSettings::default(),
        origin: "built".into(),
        sources,
    })
}

#[pymethods]
impl WorldBuilder {
    /// A builder with no parts.
    #[new]
    fn new() -> Self {
        WorldBuilder {
            steps: Vec::new(),
            groups: 0,
            obstacles: 0,
        }
    }

    /// The robot from the URDF file at `path` (mesh file names relative to its folder).
    fn urdf_file(mut slf: PyRefMut<'_, Self>, path: PathBuf) -> PyRefMut<'_, Self> {
        slf.steps.push(Step::UrdfFile(file_key(&path)));
        slf
    }

    /// The robot from URDF text; relative and `package://` mesh file names are resolved
    /// from `base_dir` (default: the working directory).
    #[pyo3(signature = (text, base_dir=None))]
    fn urdf<'py>(
        mut slf: PyRefMut<'py, Self>,
        text: &str,
        base_dir: Option<PathBuf>,
    ) -> PyRefMut<'py, Self> {
        let base_dir = file_key(&base_dir.unwrap_or_else(|| PathBuf::from(".")));
        slf.steps.push(Step::UrdfText {
            text: text.to_owned(),
            base_dir,
        });
        slf
    }

    /// Link pairs never checked against each other from the SRDF file at `path` (its
    /// `disable_collisions`), besides adjacent links. Without an SRDF, the pairs that 10,000
    /// random configurations never bring into contact are found (and cached) at `build`.
    fn srdf_file(mut slf: PyRefMut<'_, Self>, path: PathBuf) -> PyRefMut<'_, Self> {
        slf.steps.push(Step::SrdfFile(file_key(&path)));
        slf
    }

    /// As `srdf_file`, from SRDF text.
    fn srdf<'py>(mut slf: PyRefMut<'py, Self>, text: &str) -> PyRefMut<'py, Self> {
        slf.steps.push(Step::SrdfText(text.to_owned()));
        slf
    }

    /// Adds an arm (planning group): the chain from `base_link` to `tip_link` (the grasp
    /// centre, its z axis the approach axis), its IK solver `ik` ("ur" or "numeric"), its home
    /// configuration `home_deg` (degrees, one value per joint of the chain) and the joints'
    /// acceleration limit `max_acceleration_deg_s2` (°/s², default as the scene file's: 180).
    /// Names must be unique.
    #[pyo3(signature = (name, *, base_link, tip_link, ik, home_deg, max_acceleration_deg_s2=None))]
    fn group(
        mut slf: PyRefMut<'_, Self>,
        name: String,
        base_link: String,
        tip_link: String,
        ik: String,
        home_deg: Vec<f64>,
        max_acceleration_deg_s2: Option<f64>,
    ) -> PyResult<PyRefMut<'_, Self>> {
        let field = format!("robot.groups[{}]", slf.groups);
        // The numbers are set after reading, for the core's checks to name what is wrong.
        let value = json!({
            "name": name,
            "base_link": base_link,
            "tip_link": tip_link,
            "ik": ik,
            "home_deg": [],
        });
        let mut group: GroupConfig = from_json(&field, value)?;
        group.home_deg = home_deg;
        if let Some(limit) = max_acceleration_deg_s2 {
            group.max_acceleration_deg_s2 = limit;
        }
        slf.groups += 1;
        slf.steps.push(Step::Group(group));
        Ok(slf)
    }

    /// The tethered tool: its `name`, mass `mass_kg` (kg) and centre of mass (tool frame, m;
    /// default the origin), the point `connection_point` (tool frame, m) where the cable
    /// attaches, its collision `shapes` (a list of shape dicts, in the tool frame) and its
    /// pose `start` (4×4, world) hanging from the balancer at the start.
    #[pyo3(signature = (name, *, mass_kg, connection_point, shapes, start, center_of_mass=None))]
    fn tool<'py>(
        mut slf: PyRefMut<'py, Self>,
        name: String,
        mass_kg: f64,
        connection_point: [f64; 3],
        shapes: Vec<Bound<'py, PyAny>>,
        start: Bound<'py, PyAny>,
        center_of_mass: Option<[f64; 3]>,
    ) -> PyResult<PyRefMut<'py, Self>> {
        let shapes = shapes
            .iter()
            .enumerate()
            .map(|(i, shape)| {
                let field = format!("tool.shapes[{i}]");
                let mut shape: ToolShape =
                    from_json(&field, Value::Object(shape_json(shape, &field)?))?;
                absolute_mesh(&mut shape.shape);
                Ok(shape)
            })
            .collect::<PyResult<Vec<_>>>()?;
        let start = scene_pose(&pose_arg(&start, "tool.start")?);
        let tool = ToolConfig {
            name,
            mass_kg,
            center_of_mass: center_of_mass.unwrap_or_default(),
            connection_point,
            shapes,
            start,
        };
        slf.steps.push(Step::Tool(tool));
        Ok(slf)
    }

    /// The tool balancer: where its cable leaves it, `anchor` (world, m), and, each by
    /// default as the scene file's: the reference direction of the cable angle θ
    /// (`reference`, "world_z" or "cable"), the largest allowed θ (`threshold_deg`, in
    /// (0, 180]), the cable's tension (`tension_n`, N) and radius (`cable_radius`, m), and the
    /// distance from the connection point within which the gripper may touch the cable after
    /// the grasp (`grasp_clearance`, m).
    #[pyo3(signature = (*, anchor, reference=None, threshold_deg=None, tension_n=None, cable_radius=None, grasp_clearance=None))]
    fn balancer(
        mut slf: PyRefMut<'_, Self>,
        anchor: [f64; 3],
        reference: Option<String>,
        threshold_deg: Option<f64>,
        tension_n: Option<f64>,
        cable_radius: Option<f64>,
        grasp_clearance: Option<f64>,
    ) -> PyResult<PyRefMut<'_, Self>> {
        let mut balancer = BalancerConfig::new(anchor);
        if let Some(reference) = reference {
            balancer.reference =
                from_json::<ReferenceDirection>("balancer.reference", Value::String(reference))?;
        }
        balancer.threshold_deg = threshold_deg.unwrap_or(balancer.threshold_deg);
        balancer.tension_n = tension_n.unwrap_or(balancer.tension_n);
        balancer.cable_radius = cable_radius.unwrap_or(balancer.cable_radius);
        balancer.grasp_clearance = grasp_clearance.unwrap_or(balancer.grasp_clearance);
        slf.steps.push(Step::Balancer(balancer));
        Ok(slf)
    }

    /// Adds a static obstacle `name` of the shape `shape` (a shape dict, its pose in the
    /// world). Names must be unique.
    fn obstacle<'py>(
        mut slf: PyRefMut<'py, Self>,
        name: String,
        shape: Bound<'py, PyAny>,
    ) -> PyResult<PyRefMut<'py, Self>> {
        let field = format!("environment[{}]", slf.obstacles);
        let mut table = shape_json(&shape, &field)?;
        if table.contains_key("name") {
            return Err(PyValueError::new_err(format!(
                "{field}: the obstacle's name is the argument `name`, not a key of its shape"
            )));
        }
        table.insert("name".into(), Value::String(name));
        let mut obstacle: ObstacleConfig = from_json(&field, Value::Object(table))?;
        absolute_mesh(&mut obstacle.shape);
        slf.obstacles += 1;
        slf.steps.push(Step::Obstacle(obstacle));
        Ok(slf)
    }

    /// How much (m) the planner's checker grows the static scene and the cable (default
    /// 0.005; 0: the exact geometry the certifier checks).
    fn planning_margin(mut slf: PyRefMut<'_, Self>, margin: f64) -> PyRefMut<'_, Self> {
        slf.steps.push(Step::PlanningMargin(margin));
        slf
    }

    /// Checks every part, builds the world and returns a `Scene` (the same as `Scene.load`
    /// gives) whose task brings the tool from its start to `goal` (4×4, world). The builder
    /// is left as it was: build again after changing it.
    ///
    /// - `grasps`: a dict from grasp names to TCP poses in the tool frame (4×4), tried in
    ///   order; antipodal grasps sampled on the tool (with the first arm's gripper) are tried
    ///   after them: at most `sampled_grasps` (0: none; default: every one found).
    /// - `mode`: "constrained" (default) or "unconstrained"; `approach_distance`: the length
    ///   (m) of the straight approach and retreat (default as the scene file's: 0.08).
    ///
    /// The planner settings are the scene file's defaults; `Scene.plan` takes others. The GIL
    /// is released while building (without an SRDF, the first build of a robot samples its
    /// never-colliding link pairs). Raises `SceneError` naming the field of a missing part or
    /// a value out of range, or the robot file's error; `ValueError` for a malformed
    /// argument.
    #[pyo3(signature = (goal, *, grasps=None, sampled_grasps=None, mode=None, approach_distance=None))]
    fn build(
        &self,
        py: Python<'_>,
        goal: Bound<'_, PyAny>,
        grasps: Option<Bound<'_, PyDict>>,
        sampled_grasps: Option<usize>,
        mode: Option<&str>,
        approach_distance: Option<f64>,
    ) -> PyResult<Scene> {
        let mut task = json!({ "goal": pose_json(&goal, "goal")?, "arm": "" });
        if let Some(mode) = mode {
            let mode = if constrained(mode)? {
                "constrained"
            } else {
                "unconstrained"
            };
            task["mode"] = json!(mode);
        }
        if let Some(count) = sampled_grasps {
            task["sampled_grasps"] = json!(count);
        }
        if let Some(grasps) = grasps {
            let list = grasps
                .iter()
                .map(|(name, pose)| {
                    let name: String = name.extract().map_err(|_| {
                        PyValueError::new_err("grasps: the keys are grasp names (strings)")
                    })?;
                    let pose = pose_json(&pose, &format!("grasps['{name}']"))?;
                    Ok(json!({ "name": name, "pose": pose }))
                })
                .collect::<PyResult<Vec<_>>>()?;
            task["grasps"] = Value::Array(list);
        }
        let mut task: TaskConfig = from_json("task", task)?;
        if let Some(distance) = approach_distance {
            task.approach_distance = distance;
        }
        let steps = self.steps.clone();
        py.detach(move || build_scene(&steps, task, None))
            .map(Scene::new)
            .map_err(to_py)
    }

    fn __repr__(&self) -> String {
        format!(
            "<tetherplan.WorldBuilder: {} arms, {} obstacles, {}>",
            self.groups,
            self.obstacles,
            if tool_start(&self.steps).is_some() {
                "a tool"
            } else {
                "no tool"
            }
        )
    }
}
