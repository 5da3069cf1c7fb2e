//! Python bindings of tetherplan (`import tetherplan`): load a scene or build one from its
//! parts, plan with the dual-arm regrasp planner (from any start configuration) or one arm,
//! read the certified plan's arrays with numpy.
//!
//! The extension module is `tetherplan._native`; the Python package `tetherplan` re-exports
//! it. Planning releases the GIL, so Python threads plan in parallel.
#![warn(missing_docs)]

mod arm;
mod arrays;
mod builder;
mod cancel;
mod errors;
mod plan;
mod scene;
mod sources;

use pyo3::prelude::*;

/// The names of every OMPL planner tetherplan can run.
#[pyfunction]
fn planners() -> Vec<String> {
    tetherplan::motion::ompl::planner_names()
}

/// The parameters of the OMPL planner `name`, as its ParamSet names them.
#[pyfunction]
fn planner_parameters(name: &str) -> PyResult<Vec<String>> {
    tetherplan::motion::ompl::planner_parameters(name).map_err(errors::to_py)
}

/// A pose as a 4×4 homogeneous matrix, from a translation (m) and URDF-style roll, pitch, yaw
/// (rad, fixed axes x, then y, then z).
#[pyfunction]
fn pose<'py>(py: Python<'py>, xyz: [f64; 3], rpy: [f64; 3]) -> Bound<'py, numpy::PyArray2<f64>> {
    arrays::pose_matrix(py, &tetherplan::math::iso_xyz_rpy(xyz, rpy))
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(m)?;
    m.add_class::<scene::Scene>()?;
    m.add_class::<builder::WorldBuilder>()?;
    m.add_class::<plan::Plan>()?;
    m.add_class::<plan::Segment>()?;
    m.add_class::<plan::Failure>()?;
    m.add_class::<cancel::CancelToken>()?;
    m.add_function(wrap_pyfunction!(planners, m)?)?;
    m.add_function(wrap_pyfunction!(planner_parameters, m)?)?;
    m.add_function(wrap_pyfunction!(pose, m)?)?;
    Ok(())
}
