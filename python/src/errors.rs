//! tetherplan's errors as Python exceptions, with the library's own messages.
//!
//! `tetherplan.Error` is the base of them all; its subclasses sort the library's errors by
//! what the caller can do about them: fix the input (`SceneError`), fix the planner's
//! settings or query (`PlannerError`), accept that there is no plan (`NoPlanError`). A
//! malformed argument of a Python call is a `ValueError`. A `NoPlanError` carries the
//! library's [`NoPlanCause`] as its `cause`, a member of the `tetherplan.NoPlanCause` enum.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyDict;
use tetherplan::error::NoPlanCause;
use tetherplan::Error;

pub use classes::{
    CancelledError, Error as TetherplanError, NoPlanError, PlanTimeoutError, PlannerError,
    SceneError,
};

/// The exception classes, each declared with the name the package exports it by
/// (`tetherplan.Error`, ...), so that pickle finds them again.
mod classes {
    use pyo3::create_exception;
    use pyo3::exceptions::PyException;

    create_exception!(
        tetherplan,
        Error,
        PyException,
        "Any error of tetherplan; the message is the library's."
    );
    create_exception!(
    tetherplan,
    SceneError,
    Error,
    "A scene, robot, mesh or planner-configuration file (or a value in it) is invalid; the message names the file and the field."
);
    create_exception!(
        tetherplan,
        PlannerError,
        Error,
        "An unknown planner or parameter, a malformed query, or an OMPL failure."
    );
    create_exception!(
        tetherplan,
        NoPlanError,
        Error,
        "Planning ran and found no plan; the message says which motion failed and why."
    );
    create_exception!(
        tetherplan,
        CancelledError,
        Error,
        "Planning was cancelled through a `CancelToken`, or stopped at its time limit."
    );
    create_exception!(
        tetherplan,
        PlanTimeoutError,
        CancelledError,
        "Planning stopped at the whole call's time limit `timeout_s`."
    );
}

/// The `tetherplan.NoPlanCause` enum class, built once per interpreter.
static NO_PLAN_CAUSE: PyOnceLock<Py<PyAny>> = PyOnceLock::new();

/// `tetherplan.NoPlanCause`: a `str` enum with one member per library cause, named in upper
/// snake case, its value the cause's [`NoPlanCause::name`] (as the plan JSON spells it).
fn no_plan_cause_enum(py: Python<'_>) -> PyResult<&Bound<'_, PyAny>> {
    NO_PLAN_CAUSE
        .get_or_try_init(py, || {
            let members: Vec<(String, &str)> = NoPlanCause::ALL
                .iter()
                .map(|cause| (cause.name().to_uppercase(), cause.name()))
                .collect();
            let options = PyDict::new(py);
            options.set_item("type", py.get_type::<pyo3::types::PyString>())?;
            options.set_item("module", "tetherplan")?;
            let class = py
                .import("enum")?
                .getattr("Enum")?
                .call(("NoPlanCause", members), Some(&options))?;
            // `str(cause)` is the name the plan JSON spells, as for a `str`.
            class.setattr(
                "__str__",
                py.get_type::<pyo3::types::PyString>().getattr("__str__")?,
            )?;
            class.setattr(
                "__doc__",
                "Why planning found no plan: the library's kinds of failure, each value the \
                 cause's name as the plan JSON spells it.",
            )?;
            Ok(class.unbind())
        })
        .map(|class| class.bind(py))
}

/// Adds the exception classes and the `NoPlanCause` enum to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("NoPlanCause", no_plan_cause_enum(py)?)?;
    m.add("Error", py.get_type::<TetherplanError>())?;
    m.add("SceneError", py.get_type::<SceneError>())?;
    m.add("PlannerError", py.get_type::<PlannerError>())?;
    m.add("NoPlanError", py.get_type::<NoPlanError>())?;
    m.add("CancelledError", py.get_type::<CancelledError>())?;
    m.add("PlanTimeoutError", py.get_type::<PlanTimeoutError>())?;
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
        Error::NoPlan { cause, .. } => no_plan_error(cause, message),
        Error::Cancelled => CancelledError::new_err(message),
        _ => TetherplanError::new_err(message),
    }
}

/// A `NoPlanError` with `message`, its `cause` attribute the enum member of `cause` (kept
/// through pickling: an exception pickles its attributes).
fn no_plan_error(cause: NoPlanCause, message: String) -> PyErr {
    Python::attach(|py| {
        let err = NoPlanError::new_err(message);
        let member = no_plan_cause_enum(py).and_then(|class| class.call1((cause.name(),)));
        match member.and_then(|member| err.value(py).setattr("cause", member)) {
            Ok(()) => err,
            Err(failure) => failure,
        }
    })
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
