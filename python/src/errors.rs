//! tetherplan's errors as Python exceptions, with the library's own messages.
//!
//! `tetherplan.Error` is the base of them all; its subclasses sort the library's errors by
//! what the caller can do about them: fix the input (`SceneError`), fix the planner's
//! settings or query (`PlannerError`), accept that there is no plan (`NoPlanError`). A
//! malformed argument of a Python call is a `ValueError`.

use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyValueError};
use pyo3::prelude::*;
use tetherplan::Error;

create_exception!(
    tetherplan,
    TetherplanError,
    PyException,
    "Any error of tetherplan; the message is the library's."
);
create_exception!(
    tetherplan,
    SceneError,
    TetherplanError,
    "A scene, robot, mesh or planner-configuration file (or a value in it) is invalid; the message names the file and the field."
);
create_exception!(
    tetherplan,
    PlannerError,
    TetherplanError,
    "An unknown planner or parameter, a malformed query, or an OMPL failure."
);
create_exception!(
    tetherplan,
    NoPlanError,
    TetherplanError,
    "Planning ran and found no plan; the message says which motion failed and why."
);
create_exception!(
    tetherplan,
    CancelledError,
    TetherplanError,
    "Planning was cancelled."
);

/// Adds the exception classes to the module (`Error` is the base class's Python name).
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("Error", py.get_type::<TetherplanError>())?;
    m.add("SceneError", py.get_type::<SceneError>())?;
    m.add("PlannerError", py.get_type::<PlannerError>())?;
    m.add("NoPlanError", py.get_type::<NoPlanError>())?;
    m.add("CancelledError", py.get_type::<CancelledError>())?;
    Ok(())
}

/// The Python exception of a library error, with the error's message.
pub fn to_py(err: Error) -> PyErr {
    let message = err.to_string();
    match err {
        Error::Io { .. }
        | Error::Urdf { .. }
        | Error::Srdf { .. }
        | Error::Mesh { .. }
        | Error::Scene { .. }
        | Error::Invalid { .. }
        | Error::PlannerConfig { .. }
        | Error::Robot(_)
        | Error::Ik(_) => SceneError::new_err(message),
        Error::UnknownPlanner { .. }
        | Error::PlannerParameter { .. }
        | Error::Query(_)
        | Error::Ompl(_)
        | Error::CheckerPanic(_) => PlannerError::new_err(message),
        Error::NoPlan { .. } => NoPlanError::new_err(message),
        Error::Cancelled => CancelledError::new_err(message),
        _ => TetherplanError::new_err(message),
    }
}

/// The Python exception of a library error about an argument the caller passed (`what`):
/// `ValueError` with the library's message for a malformed query, after the argument's name
/// (as `"start: the start configuration puts joint …"`); any other error as [`to_py`].
pub fn argument_error(err: Error, what: &str) -> PyErr {
    match err {
        Error::Invalid { message, .. } | Error::Query(message) => {
            PyValueError::new_err(format!("{what}: {message}"))
        }
        other => to_py(other),
    }
}
