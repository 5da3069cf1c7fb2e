//! A plan and its segments, read-only, with numpy arrays for the waypoints, times,
//! velocities, θ and torques; the plan sampled in time (the library's own timing); JSON and
//! pickling.

use crate::arrays::{pose_matrix, rows_array};
use crate::errors::{to_py, TetherplanError};
use numpy::ndarray::{Array1, Array2};
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use std::sync::Arc;
use tetherplan::plan::{GripKind, Plan as CorePlan, Segment as CoreSegment, ToolState, Violation};
use tetherplan::trajectory::Trajectory;

/// The time step (s) of the one-sided difference of the library's velocities that gives a
/// trajectory's accelerations: small against any segment, large against rounding.
const ACCELERATION_STEP_S: f64 = 1e-6;

/// A plan: its segments in execution order and the independent checker's verdict.
#[pyclass(frozen, module = "tetherplan")]
pub struct Plan {
    plan: Arc<CorePlan>,
}

impl Plan {
    /// Wraps a plan.
    pub fn new(plan: CorePlan) -> Self {
        Plan {
            plan: Arc::new(plan),
        }
    }
}

/// The independent checker's first failed check: which `check` (`"joint_limits"`,
/// `"continuity"`, `"collision"`, `"theta"`, `"cable_before_grasp"` or `"cable_after_grasp"`),
/// in which `segment` (index in `Plan.segments`), where along it (`waypoint`, fractional
/// between two waypoints) and what (`detail`, for example what touched what). `str()` gives
/// it in words.
#[pyclass(frozen, module = "tetherplan", name = "Failure")]
pub struct Failure {
    violation: Violation,
}

impl Failure {
    fn of(violation: &Violation) -> Self {
        Failure {
            violation: violation.clone(),
        }
    }
}

#[pymethods]
impl Failure {
    /// The check that failed, as the plan's JSON names it (for example `"collision"`).
    #[getter]
    fn check(&self) -> String {
        snake_name(&self.violation.check)
    }

    /// The index of the failed segment in `Plan.segments`.
    #[getter]
    fn segment(&self) -> usize {
        self.violation.segment
    }

    /// Where along the segment the check failed, in rows of `Segment.path` (fractional between two).
    #[getter]
    fn waypoint(&self) -> f64 {
        self.violation.waypoint
    }

    /// What touched what, or the value that is out of range.
    #[getter]
    fn detail(&self) -> String {
        self.violation.detail.clone()
    }

    fn __str__(&self) -> String {
        let v = &self.violation;
        format!(
            "{} in segment {} at waypoint {:.2}: {}",
            snake_name(&v.check),
            v.segment,
            v.waypoint,
            v.detail
        )
    }

    fn __repr__(&self) -> String {
        format!("<tetherplan.Failure {}>", self.__str__())
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<Failure>()
            .is_ok_and(|other| other.get().violation == self.violation)
    }

    fn __hash__(&self) -> u64 {
        use std::hash::{Hash, Hasher};
        let mut hasher = std::collections::hash_map::DefaultHasher::new();
        self.__str__().hash(&mut hasher);
        hasher.finish()
    }
}

/// The name a unit enum variant has in the plan's JSON (`cable_before_grasp`).
fn snake_name<T: serde::Serialize + std::fmt::Debug>(value: &T) -> String {
    match serde_json::to_value(value) {
        Ok(serde_json::Value::String(name)) => name,
        _ => format!("{value:?}"),
    }
}

#[pymethods]
impl Plan {
    /// True only when the independent checker certified every segment.
    #[getter]
    fn certified(&self) -> bool {
        self.plan.certified()
    }

    /// Whether the tether constraints (θ, the cable as an obstacle) applied while planning.
    #[getter]
    fn constrained(&self) -> bool {
        self.plan.constrained
    }

    /// The robot's joint names: the column order of every segment's waypoints.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.plan.joint_names.clone()
    }

    /// The segments, in execution order.
    #[getter]
    fn segments(&self) -> Vec<Segment> {
        (0..self.plan.segments.len())
            .map(|index| Segment {
                plan: Arc::clone(&self.plan),
                index,
            })
            .collect()
    }

    /// The first failed check of the whole plan (`Failure`: segment, waypoint, check,
    /// detail); None when certified.
    #[getter]
    fn failure(&self) -> Option<Failure> {
        self.plan.failure().map(Failure::of)
    }

    /// Wall-clock planning time (s), certification included.
    #[getter]
    fn planning_time_s(&self) -> f64 {
        self.plan.planning_time_s
    }

    /// What failed before this plan was found, in order.
    #[getter]
    fn repairs(&self) -> Vec<String> {
        self.plan.repairs.clone()
    }

    /// The grippers' events, in order: each a dict with `segment` (the index of the segment,
    /// of kind "close" or "open", in which the fingers move while the arm stands still),
    /// `time` (s, when they start), `duration_s` (how long they take), `arm`, `kind`
    /// ("close" or "open"), `width_m` (the opening after it), `joints` (finger joint names)
    /// and `values` (their values after it, m or rad). Empty for grippers with fixed fingers.
    #[getter]
    fn events<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.plan
            .events
            .iter()
            .map(|event| {
                let dict = PyDict::new(py);
                dict.set_item("segment", event.segment)?;
                dict.set_item("time", event.time)?;
                dict.set_item("duration_s", event.duration_s)?;
                dict.set_item("arm", &event.arm)?;
                dict.set_item(
                    "kind",
                    match event.kind {
                        GripKind::Close => "close",
                        GripKind::Open => "open",
                    },
                )?;
                dict.set_item("width_m", event.width_m)?;
                dict.set_item("joints", &event.joints)?;
                dict.set_item("values", &event.values)?;
                Ok(dict)
            })
            .collect()
    }

    /// Total duration (s) of the time-parameterized plan.
    #[getter]
    fn duration(&self) -> f64 {
        self.plan.duration()
    }

    /// Largest θ (degrees) over the segments in which the tool moves.
    #[getter]
    fn max_theta_deg(&self) -> f64 {
        self.plan.max_theta_deg()
    }

    /// The plan as the CLI's `plan.json` holds it.
    fn to_json(&self) -> PyResult<String> {
        serde_json::to_string_pretty(&*self.plan)
            .map_err(|e| TetherplanError::new_err(format!("plan: {e}")))
    }

    /// The plan of a JSON text as `to_json` (or the CLI's `plan.json`) writes it. Raises
    /// `ValueError` naming what is wrong in the text.
    #[staticmethod]
    fn from_json(text: &str) -> PyResult<Plan> {
        serde_json::from_str::<CorePlan>(text)
            .map(Plan::new)
            .map_err(|e| PyValueError::new_err(format!("text: not a plan's JSON: {e}")))
    }

    /// The robot's configuration (rad, `joint_names` order) and joint velocity (rad/s) at
    /// time `t` (s from the start of the plan, clamped to [0, `duration`]), as the library's
    /// timing gives them: two (joints,) arrays. Raises `ValueError` for a `t` that is not
    /// finite, `Error` for a plan whose segments carry no velocities (a JSON written before
    /// they existed).
    fn sample<'py>(
        &self,
        py: Python<'py>,
        t: f64,
    ) -> PyResult<(Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>)> {
        if !t.is_finite() {
            return Err(PyValueError::new_err(format!(
                "t: {t} is not a finite time"
            )));
        }
        let (q, v) = self.plan.sample(t).ok_or_else(no_velocities)?;
        Ok((q.into_pyarray(py), v.into_pyarray(py)))
    }

    /// The plan sampled every `period_s` seconds (its last sample at `duration`), as the
    /// library's trajectory export samples it, in a dict of numpy arrays, n samples:
    ///
    /// - `"time"`: (n,) s from the start of the plan;
    /// - `"position"`: (n, joints) rad, columns in `joint_names` order;
    /// - `"velocity"`: (n, joints) rad/s;
    /// - `"acceleration"`: (n, joints) rad/s², the change of the library's velocity over the
    ///   next microsecond (the last microsecond at the plan's end);
    /// - `"segment"`: (n,) int64, the index in `segments` of each sample's segment (a sample at
    ///   the boundary of two segments belongs to the later one).
    ///
    /// Raises `ValueError` for a period that is not positive or gives more than ten million
    /// samples, `Error` for a plan without velocities.
    fn trajectory<'py>(&self, py: Python<'py>, period_s: f64) -> PyResult<Bound<'py, PyDict>> {
        let plan = &*self.plan;
        let trajectory = Trajectory::of(plan, period_s).map_err(|e| match e {
            tetherplan::Error::Invalid { message, .. } => {
                PyValueError::new_err(format!("period_s: {message}"))
            }
            other => to_py(other),
        })?;
        let joints = plan.joint_names.len();
        let n = trajectory.samples.len();
        let duration = plan.duration();
        let mut position = Array2::zeros((n, joints));
        let mut velocity = Array2::zeros((n, joints));
        let mut acceleration = Array2::zeros((n, joints));
        for (i, sample) in trajectory.samples.iter().enumerate() {
            for j in 0..joints {
                position[(i, j)] = sample.positions[j];
                velocity[(i, j)] = sample.velocities[j];
            }
            // Forward, so that a switch of the profile at t gives the acceleration after it.
            let (a, b) = if sample.t + ACCELERATION_STEP_S <= duration {
                (sample.t, sample.t + ACCELERATION_STEP_S)
            } else {
                (sample.t - ACCELERATION_STEP_S, sample.t)
            };
            let ((_, va), (_, vb)) = (
                plan.sample(a).ok_or_else(no_velocities)?,
                plan.sample(b).ok_or_else(no_velocities)?,
            );
            for j in 0..joints {
                acceleration[(i, j)] = (vb[j] - va[j]) / (b - a);
            }
        }
        let time: Array1<f64> = trajectory.samples.iter().map(|s| s.t).collect();
        let segment: Array1<i64> = trajectory
            .samples
            .iter()
            .map(|s| segment_at(plan, s.t) as i64)
            .collect();
        let dict = PyDict::new(py);
        dict.set_item("time", time.into_pyarray(py))?;
        dict.set_item("position", position.into_pyarray(py))?;
        dict.set_item("velocity", velocity.into_pyarray(py))?;
        dict.set_item("acceleration", acceleration.into_pyarray(py))?;
        dict.set_item("segment", segment.into_pyarray(py))?;
        Ok(dict)
    }

    /// Pickles by the plan's JSON (`Plan.from_json`).
    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let from_json = py.get_type::<Plan>().getattr("from_json")?;
        Ok((from_json, PyTuple::new(py, [self.to_json()?])?))
    }

    fn __len__(&self) -> usize {
        self.plan.segments.len()
    }

    /// The segment at `index` (negative from the end), as `segments[index]`.
    fn __getitem__(&self, index: isize) -> PyResult<Segment> {
        let len = self.plan.segments.len() as isize;
        let i = if index < 0 { index + len } else { index };
        if !(0..len).contains(&i) {
            return Err(pyo3::exceptions::PyIndexError::new_err(format!(
                "segment {index} of a plan of {len} segments"
            )));
        }
        Ok(Segment {
            plan: Arc::clone(&self.plan),
            index: i as usize,
        })
    }

    fn __repr__(&self) -> String {
        format!(
            "<tetherplan.Plan: {} segments, {:.2} s of motion, certified={}>",
            self.plan.segments.len(),
            self.plan.duration(),
            if self.plan.certified() {
                "True"
            } else {
                "False"
            }
        )
    }
}

/// The error of a plan without velocities.
fn no_velocities() -> PyErr {
    TetherplanError::new_err("plan: the plan has no timed waypoints with velocities")
}

/// The index of the segment that time `t` falls in: the last one starting at or before `t`
/// (at a boundary, the later segment).
fn segment_at(plan: &CorePlan, t: f64) -> usize {
    plan.segments
        .iter()
        .rposition(|s| s.times.first().is_some_and(|&start| start <= t))
        .unwrap_or(0)
}

/// One motion of one arm in a plan.
#[pyclass(frozen, module = "tetherplan")]
pub struct Segment {
    plan: Arc<CorePlan>,
    index: usize,
}

impl Segment {
    /// The segment (`index` comes from [`Plan::segments`], so it is in range).
    fn segment(&self) -> &CoreSegment {
        &self.plan.segments[self.index]
    }
}

#[pymethods]
impl Segment {
    /// Readable name, for example `left_arm transfer`.
    #[getter]
    fn name(&self) -> String {
        self.segment().name.clone()
    }

    /// What the segment does: "transit", "approach", "transfer" or "retreat", or "close" or
    /// "open" (the arm stands still while its gripper's fingers move).
    #[getter]
    fn kind(&self) -> String {
        snake_name(&self.segment().kind)
    }

    /// The arm (planning group) that moves.
    #[getter]
    fn arm(&self) -> String {
        self.segment().arm.clone()
    }

    /// Whether the moving arm's gripper is closed.
    #[getter]
    fn gripper_closed(&self) -> bool {
        self.segment().gripper_closed
    }

    /// Where the tool is: {"state": "resting", "pose": 4×4},
    /// {"state": "held", "arm": name, "grasp": 4×4 TCP pose in the tool frame}, or
    /// {"state": "absent"} (an arm-level motion planned with `tool=None`).
    #[getter]
    fn tool<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let dict = PyDict::new(py);
        match &self.segment().tool {
            ToolState::Resting { pose } => {
                dict.set_item("state", "resting")?;
                dict.set_item("pose", pose_matrix(py, pose))?;
            }
            ToolState::Held { arm, grasp } => {
                dict.set_item("state", "held")?;
                dict.set_item("arm", arm)?;
                dict.set_item("grasp", pose_matrix(py, grasp))?;
            }
            ToolState::Absent => dict.set_item("state", "absent")?,
        }
        Ok(dict)
    }

    /// The certified path: an (M, joints) array of the planned polyline's full robot
    /// configurations (rad), columns in the order of `Plan.joint_names`; the robot runs it with
    /// its corners rounded by `blends`. A `Failure.waypoint` counts in these rows. Empty
    /// (0 rows) in plans of format 1, whose `waypoints` were the path.
    #[getter]
    fn path<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        rows_array(py, &self.segment().path, self.plan.joint_names.len())
    }

    /// The blend length (rad, joint space) at each row of `path`: an (M,) array; 0 where the
    /// curve goes straight on or stops.
    #[getter]
    fn blends<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.segment().blends.clone().into_pyarray(py)
    }

    /// Samples of the timed curve at its timing grid: an (N, joints) array of full robot
    /// configurations (rad), columns in the order of `Plan.joint_names`.
    #[getter]
    fn waypoints<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        rows_array(py, &self.segment().waypoints, self.plan.joint_names.len())
    }

    /// Time (s) of each waypoint from the start of the plan: an (N,) array.
    #[getter]
    fn times<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.segment().times.clone().into_pyarray(py)
    }

    /// Joint velocity (rad/s, `Plan.joint_names` order) at each waypoint, as the library's
    /// timing gives it: an (N, joints) array; (0, joints) for a plan read from a JSON written
    /// before velocities were.
    #[getter]
    fn velocities<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        rows_array(py, &self.segment().velocities, self.plan.joint_names.len())
    }

    /// θ (degrees) of the tool at each waypoint: an (N,) array.
    #[getter]
    fn theta_deg<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.segment().theta_deg.clone().into_pyarray(py)
    }

    /// The joint torques (N·m) that the cable and the tool's weight put on the arm holding
    /// the tool, at each waypoint: an (N, arm joints) array in that arm's joint order; (N, 0)
    /// while the tool rests.
    #[getter]
    fn torques<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let torques = &self.segment().torques;
        let columns = torques.first().map_or(0, Vec::len);
        rows_array(py, torques, columns)
    }

    /// True when the independent checker certified this segment.
    #[getter]
    fn certified(&self) -> bool {
        self.segment().certificate.certified
    }

    /// This segment's failed check (`Failure`); None when certified.
    #[getter]
    fn failure(&self) -> Option<Failure> {
        self.segment().certificate.failure.as_ref().map(Failure::of)
    }

    /// Largest θ (degrees) met while the tool moved in this segment; 0 when it did not.
    #[getter]
    fn max_theta_deg(&self) -> f64 {
        self.segment().certificate.max_theta_deg
    }

    /// Pickles as its plan (by the plan's JSON) and its index in it.
    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let getitem = py.import("operator")?.getattr("getitem")?;
        let plan = Bound::new(
            py,
            Plan {
                plan: Arc::clone(&self.plan),
            },
        )?;
        let args = PyTuple::new(
            py,
            [plan.into_any(), self.index.into_pyobject(py)?.into_any()],
        )?;
        Ok((getitem, args))
    }

    fn __repr__(&self) -> String {
        let s = self.segment();
        format!(
            "<tetherplan.Segment {}: {} waypoints, certified={}>",
            s.name,
            s.waypoints.len(),
            if s.certificate.certified {
                "True"
            } else {
                "False"
            }
        )
    }
}
