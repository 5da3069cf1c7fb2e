//! Stopping a plan: `tetherplan.CancelToken`, cancelled from any Python thread, and the whole
//! plan's time limit `timeout_s`, both through the library's cancel token.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::sync::mpsc::{channel, RecvTimeoutError, Sender};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};
use tetherplan::motion::CancelToken as CoreToken;

/// How often a plan with both a token and a time limit looks at the token.
const POLL: Duration = Duration::from_millis(5);

/// A flag that stops the plans given it (`Scene.plan(cancel=token)`, and the arm-level
/// calls): `cancel()`, from any thread, makes each of them raise `CancelledError` soon (at the
/// planner's next state check). A token is never reset: use a new one for the next plan.
///
///     token = tetherplan.CancelToken()
///     threading.Timer(0.5, token.cancel).start()
///     scene.plan(cancel=token)       # CancelledError after about 0.5 s
#[pyclass(frozen, module = "tetherplan")]
pub struct CancelToken {
    token: CoreToken,
}

#[pymethods]
impl CancelToken {
    /// A token that is not cancelled.
    #[new]
    fn new() -> Self {
        CancelToken {
            token: CoreToken::new(),
        }
    }

    /// Cancels every plan given this token, now and later. Safe from any thread.
    fn cancel(&self) {
        self.token.cancel();
    }

    /// Whether `cancel()` was called.
    #[getter]
    fn cancelled(&self) -> bool {
        self.token.is_cancelled()
    }

    fn __repr__(&self) -> String {
        format!(
            "<tetherplan.CancelToken cancelled={}>",
            if self.token.is_cancelled() {
                "True"
            } else {
                "False"
            }
        )
    }
}

/// The total time limit `timeout_s` (s) of a call, checked: finite and positive.
pub fn timeout(timeout_s: Option<f64>) -> PyResult<Option<Duration>> {
    timeout_s
        .map(|limit| {
            if limit.is_finite() && limit > 0.0 {
                Ok(Duration::from_secs_f64(limit))
            } else {
                Err(PyValueError::new_err(format!(
                    "timeout_s: {limit} is not a positive number of seconds"
                )))
            }
        })
        .transpose()
}

/// The cancel token of one planning call, made of the caller's token and time limit, and the
/// watchdog that cancels it when the limit passes.
pub struct Stop {
    token: Option<CoreToken>,
    watchdog: Option<(Sender<()>, JoinHandle<bool>)>,
}

impl Stop {
    /// The stop of a call given `cancel` and the time limit `limit`. With a limit, a thread
    /// cancels a token of the call's own when it passes (or, polling, when `cancel` is
    /// cancelled): the caller's token is never cancelled by a time limit, so it can be shared
    /// by several calls.
    pub fn new(cancel: Option<&CancelToken>, limit: Option<Duration>) -> Self {
        let Some(limit) = limit else {
            return Stop {
                token: cancel.map(|c| c.token.clone()),
                watchdog: None,
            };
        };
        let own = CoreToken::new();
        let outer = cancel.map(|c| c.token.clone());
        let (done, wait) = channel::<()>();
        let token = own.clone();
        let deadline = Instant::now() + limit;
        let watchdog = std::thread::spawn(move || loop {
            let left = deadline.saturating_duration_since(Instant::now());
            let step = if outer.is_some() {
                left.min(POLL)
            } else {
                left
            };
            match wait.recv_timeout(step) {
                Ok(()) | Err(RecvTimeoutError::Disconnected) => return false,
                Err(RecvTimeoutError::Timeout) => {
                    if outer.as_ref().is_some_and(CoreToken::is_cancelled) {
                        token.cancel();
                        return false;
                    }
                    if Instant::now() >= deadline {
                        token.cancel();
                        return true;
                    }
                }
            }
        });
        Stop {
            token: Some(own),
            watchdog: Some((done, watchdog)),
        }
    }

    /// The token the call's planner settings take.
    pub fn token(&self) -> Option<CoreToken> {
        self.token.clone()
    }

    /// Ends the watchdog; whether the time limit passed (and cancelled the call).
    pub fn finish(self) -> bool {
        match self.watchdog {
            None => false,
            Some((done, watchdog)) => {
                // The watchdog may have ended already; then there is no one to tell.
                let _ = done.send(());
                watchdog.join().unwrap_or(false)
            }
        }
    }
}

/// Runs `call` without the GIL, given the cancel token made of `cancel` and `timeout_s` (to
/// put in its planner settings). A call stopped by the time limit raises
/// `PlanTimeoutError`; with `argument`, a malformed query is a `ValueError` about that
/// argument ([`crate::errors::argument_error`]); any other error as
/// [`crate::errors::to_py`].
pub fn run_stoppable<T: Send>(
    py: Python<'_>,
    cancel: Option<&CancelToken>,
    timeout_s: Option<f64>,
    argument: Option<&str>,
    call: impl FnOnce(Option<CoreToken>) -> tetherplan::Result<T> + Send,
) -> PyResult<T> {
    let limit = timeout(timeout_s)?;
    let stop = Stop::new(cancel, limit);
    let token = stop.token();
    let result = py.detach(move || {
        let result = call(token);
        (result, stop.finish())
    });
    match result {
        (Err(tetherplan::Error::Cancelled), true) => {
            Err(crate::errors::PlanTimeoutError::new_err(format!(
                "timeout_s: planning stopped at the time limit of {} s",
                timeout_s.unwrap_or_default()
            )))
        }
        (result, _) => result.map_err(|e| match argument {
            Some(what) => crate::errors::argument_error(e, what),
            None => crate::errors::to_py(e),
        }),
    }
}
