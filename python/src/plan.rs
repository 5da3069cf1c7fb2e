//! A plan and its segments, read-only, with numpy arrays for the waypoints, times, θ and
//! torques.

use crate::arrays::{pose_matrix, rows_array};
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::Arc;
use tetherplan::plan::{Plan as CorePlan, Segment as CoreSegment, ToolState, Violation};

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

/// In words, for `failure`: the check, the segment, where along it and what.
fn describe(failure: &Violation) -> String {
    format!(
        "{} in segment {} at waypoint {:.2}: {}",
        snake_name(&failure.check),
        failure.segment,
        failure.waypoint,
        failure.detail
    )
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

    /// The first failed check of the whole plan, in words; None when certified.
    #[getter]
    fn failure(&self) -> Option<String> {
        self.plan.failure().map(describe)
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
            .map_err(|e| crate::errors::TetherplanError::new_err(format!("plan: {e}")))
    }

    fn __len__(&self) -> usize {
        self.plan.segments.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "<tetherplan.Plan: {} segments, {:.2} s of motion, certified={}>",
            self.plan.segments.len(),
            self.plan.duration(),
            if self.plan.certified() { "True" } else { "False" }
        )
    }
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

    /// What the segment does: "transit", "approach", "transfer" or "retreat".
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

    /// Where the tool is: {"state": "resting", "pose": 4×4} or
    /// {"state": "held", "arm": name, "grasp": 4×4 TCP pose in the tool frame}.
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
        }
        Ok(dict)
    }

    /// Waypoints: an (N, joints) array of full robot configurations (rad), columns in the
    /// order of `Plan.joint_names`.
    #[getter]
    fn waypoints<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        rows_array(py, &self.segment().waypoints, self.plan.joint_names.len())
    }

    /// Time (s) of each waypoint from the start of the plan: an (N,) array.
    #[getter]
    fn times<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.segment().times.clone().into_pyarray(py)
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

    /// This segment's failed check, in words; None when certified.
    #[getter]
    fn failure(&self) -> Option<String> {
        self.segment().certificate.failure.as_ref().map(describe)
    }

    /// Largest θ (degrees) met while the tool moved in this segment; 0 when it did not.
    #[getter]
    fn max_theta_deg(&self) -> f64 {
        self.segment().certificate.max_theta_deg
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
