//! Safe Rust API over OMPL's geometric planners (Debian's libompl-dev 1.5), through `cxx`.
//!
//! A query is a box-bounded joint space, one start configuration and a *set* of goal
//! configurations (for example every IK branch of a pose: OMPL's `GoalStates`). The planner
//! is chosen by name from [`planner_names`] and tuned with string parameters (see
//! [`planner_parameters`]); validity is decided by a Rust [`StateValidity`] checker.
//!
//! # Errors
//! Malformed queries and settings give [`Error::Query`], unknown planners
//! [`Error::UnknownPlanner`], refused parameters [`Error::PlannerParameter`], C++ exceptions
//! [`Error::Ompl`], a panicking checker [`Error::CheckerPanic`] (planning is stopped and the
//! process goes on), and a query without an *exact* solution [`Error::NoPlan`]
//! (approximate solutions are not solutions).
//!
//! # Seeds and reproducibility
//! OMPL's `RNG::setSeed` is process-global and only takes effect before OMPL creates its
//! first random number generator. This module therefore seeds OMPL exactly once per process:
//! with the [`PlannerSettings::seed`] of the first [`plan`] or [`check`] call, or with the default seed
//! (1) if [`planner_parameters`] runs first. Later seeds do not touch the global seed.
//!
//! In addition, every query installs its own state sampler whose generator is seeded from
//! that query's seed (one stream per sampler the planner allocates), and the path simplifier
//! is seeded the same way. So a query repeated with the same seed gives the same path, even
//! after other queries in the same process, for planners whose only randomness comes from
//! the state sampler and that stop on the first solution: **RRTConnect** (tested), and the
//! simplified path on top of it. Planners that also draw from a generator of their own
//! (created from the global seed sequence, so it depends on how many OMPL generators the
//! process made before) are reproducible only as the same sequence of queries in a fresh
//! process (checked for RRT, KPIECE1, EST and BITstar): RRT and the other goal-biased trees
//! (RRTstar, TRRT, LBTRRT, ...), KPIECE, EST, SBL, BITstar, ... **PRM** is not reproducible
//! even then (checked): besides its own generator it builds the roadmap on the calling
//! thread while another thread looks for a solution, and it switches between growing and
//! expanding the roadmap on wall-clock time. Multi-threaded planners (pRRT, CForest,
//! AnytimePathShortening) are not reproducible either.
//!
//! Threads do not change this: the global seed is set under a `Once`, OMPL hands out the
//! global seed sequence under a mutex, and everything else a query uses (space, samplers,
//! planner, simplifier) is its own. So seeded RRTConnect queries, and whole tasks planned
//! with them, give the same paths from several threads at once as one after the other
//! (tested in `tests/concurrency.rs`), as long as the time limit does not end a search (use
//! [`PlannerSettings::max_iterations`] as the give-up).
//!
//! # Stopping
//! Planning stops at the time limit, when the checker panicked, when the query's
//! [`CancelToken`] is cancelled (from any thread; [`plan`] then returns
//! [`Error::Cancelled`]), and (with [`PlannerSettings::stop_at_first_solution`]) at the first
//! exact solution; optimizing planners are told to stop there through an optimization
//! objective that any path satisfies. LBTRRT and LazyLBTRRT ignore that objective and always
//! use the full time.
//!
//! The time limit covers planning *and* simplification: [`plan`] returns within about one
//! checker call of it, even with a slow checker. OMPL only polls its termination condition
//! between iterations, and one iteration can check many states (a long motion, RRT*'s
//! rewiring, PRM's roadmap threads); so once the limit has passed or the token is cancelled,
//! the bridge answers every further validity query with "invalid" without calling the
//! checker. "Invalid" is always safe: planners and the simplifier only keep states and
//! motions that were checked valid, so the path returned is as valid as without a limit.
//!
//! # Threads
//! RRTConnect, PRM and most planners call the checker from the calling thread (PRM also
//! from its solution-checking thread); pRRT, CForest and AnytimePathShortening call it
//! from several threads at once. Hence `StateValidity: Send + Sync`.
//!
//! # Logging
//! After [`forward_logs_to_tracing`] (the application's choice: it replaces OMPL's output
//! handler for the whole process), OMPL's messages go to `tracing` with target `"ompl"`
//! (OMPL's debug, info, warn and error levels map to the same `tracing` levels), with the C++
//! file and line as fields. Without it OMPL keeps its own handler.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Mutex, Once};
use std::time::{Duration, Instant};

pub use super::cancel::CancelToken;
use super::planner::{check_planner, validate, validate_limits, validate_query};
pub use super::planner::{planner_names, MotionQuery, PlannerSettings, StateValidity};
use crate::error::{Error, NoPlanCause, Result};

mod benchmark;
pub use benchmark::{benchmark, BenchmarkPlanner, BenchmarkSettings};

#[cxx::bridge(namespace = "tetherplan")]
mod ffi {
    /// One planner parameter, as OMPL's `ParamSet::setParam` takes it.
    struct Param {
        key: String,
        value: String,
    }

    /// A validated query and its settings. `goals` holds the goal set row by row.
    struct PlanRequest<'a> {
        lower: &'a [f64],
        upper: &'a [f64],
        start: &'a [f64],
        goals: &'a [f64],
        planner: &'a str,
        params: &'a [Param],
        simplify: bool,
        resolution: f64,
        seed: u64,
        stop_at_first_solution: bool,
        max_iterations: u32,
    }

    /// What planning gave: the path's states row by row when `solved`.
    struct PlanOutcome {
        solved: bool,
        status: String,
        elapsed_s: f64,
        states: Vec<f64>,
        rejected_param: bool,
        rejected_index: usize,
    }

    /// One planner of a benchmark: a configuration name, a planner of the table, parameters.
    struct BenchPlanner {
        name: String,
        planner: String,
        params: Vec<Param>,
    }

    /// A validated benchmark of one query. `goals` holds the goal set row by row.
    struct BenchRequest<'a> {
        lower: &'a [f64],
        upper: &'a [f64],
        start: &'a [f64],
        goals: &'a [f64],
        planners: &'a [BenchPlanner],
        experiment: &'a str,
        log_path: &'a str,
        time_limit_s: f64,
        max_memory_mb: f64,
        runs: u32,
        simplify: bool,
        resolution: f64,
        seed: u64,
        stop_at_first_solution: bool,
    }

    /// What a benchmark gave: whether the log was saved, or which parameter was refused.
    struct BenchOutcome {
        rejected_param: bool,
        rejected_planner: usize,
        rejected_index: usize,
        aborted: bool,
        saved: bool,
    }

    extern "Rust" {
        type CheckerHandle<'a>;
        fn checker_is_valid(handle: &CheckerHandle<'_>, q: &[f64]) -> bool;
        fn checker_should_stop(handle: &CheckerHandle<'_>) -> bool;
        fn ompl_log(level: u8, message: &[u8], file: &[u8], line: i32);
    }

    unsafe extern "C++" {
        include!("tetherplan/cpp/bridge.h");

        fn init_process(seed: u64);
        fn install_log_handler();
        /// The bridge's own planner table, read only by the test that keeps
        /// `motion::planner::PLANNER_NAMES` equal to it.
        #[allow(dead_code)]
        fn planner_names() -> Vec<String>;
        fn planner_params(name: &str) -> Result<Vec<String>>;
        fn plan(checker: &CheckerHandle<'_>, request: &PlanRequest<'_>) -> Result<PlanOutcome>;

        include!("tetherplan/cpp/benchmark.h");

        fn benchmark(
            checker: &CheckerHandle<'_>,
            request: &BenchRequest<'_>,
        ) -> Result<BenchOutcome>;
    }
}

/// The parameter names of planner `name` (the keys [`PlannerSettings::params`] may use).
pub fn planner_parameters(name: &str) -> Result<Vec<String>> {
    check_planner(name)?;
    init_process(PlannerSettings::default().seed);
    ffi::planner_params(name).map_err(ompl_error)
}

/// Plans a motion from `query.start` to any of `query.goals`.
///
/// Returns the path's states (start first, a goal last), simplified if
/// [`PlannerSettings::simplify`]; straight segments between them are valid at OMPL's
/// [`PlannerSettings::resolution`]. Returns within [`PlannerSettings::time_limit_s`] plus
/// about one checker call; [`Error::Cancelled`] when [`PlannerSettings::cancel`] was
/// cancelled before it returned.
pub fn plan(
    query: &MotionQuery,
    checker: &dyn StateValidity,
    settings: &PlannerSettings,
) -> Result<Vec<Vec<f64>>> {
    validate(query, settings)?;
    check_planner(&settings.planner)?;
    let cancelled = || {
        settings
            .cancel
            .as_ref()
            .is_some_and(CancelToken::is_cancelled)
    };
    if cancelled() {
        return Err(Error::Cancelled);
    }
    init_process(settings.seed);

    let goals: Vec<f64> = query.goals.iter().flatten().copied().collect();
    let params = ffi_params(&settings.params);
    let request = ffi::PlanRequest {
        lower: query.lower,
        upper: query.upper,
        start: query.start,
        goals: &goals,
        planner: &settings.planner,
        params: &params,
        simplify: settings.simplify,
        resolution: settings.resolution,
        seed: settings.seed,
        stop_at_first_solution: settings.stop_at_first_solution,
        max_iterations: settings.max_iterations,
    };
    // No deadline for a limit too far away for the clock.
    let deadline = Duration::try_from_secs_f64(settings.time_limit_s)
        .ok()
        .and_then(|limit| Instant::now().checked_add(limit));
    let handle = CheckerHandle::new(checker, deadline, settings.cancel.as_ref());
    // The C++ side keeps a reference to `handle` only inside this call: every OMPL object
    // that can call the checker (space information, planner, its threads, the simplifier)
    // is created and destroyed within `ffi::plan`, so the borrow of `checker` outlives it.
    let result = ffi::plan(&handle, &request);
    if let Some(message) = handle.take_panic() {
        return Err(Error::CheckerPanic(message));
    }
    if cancelled() {
        return Err(Error::Cancelled);
    }
    let outcome = result.map_err(ompl_error)?;
    if outcome.rejected_param {
        return Err(rejected_param(
            &settings.planner,
            &settings.params,
            outcome.rejected_index,
        ));
    }
    if !outcome.solved {
        return Err(Error::no_plan(
            NoPlanCause::MotionNotFound,
            format!(
                "{} found no exact solution ({}) after {:.3} s",
                settings.planner, outcome.status, outcome.elapsed_s
            ),
        ));
    }
    Ok(outcome
        .states
        .chunks(query.lower.len())
        .map(<[f64]>::to_vec)
        .collect())
}

/// Checks `query` and `settings` as [`plan`] would before planning, without planning: the
/// query's shape and bounds, the settings' numbers, the planner's name and that it has every
/// parameter named in [`PlannerSettings::params`] (their values are checked by [`plan`]),
/// and that the plan is not cancelled. For callers that may answer a query without OMPL (a
/// straight motion, for example) and must still reject settings that OMPL would refuse.
///
/// # Errors
/// As [`plan`]: [`Error::Query`], [`Error::UnknownPlanner`], [`Error::PlannerParameter`],
/// [`Error::Cancelled`].
pub fn check(query: &MotionQuery, settings: &PlannerSettings) -> Result<()> {
    if settings
        .cancel
        .as_ref()
        .is_some_and(CancelToken::is_cancelled)
    {
        return Err(Error::Cancelled);
    }
    validate(query, settings)?;
    check_planner(&settings.planner)?;
    // The settings' seed, as `plan` would (before `planner_parameters` seeds by default).
    init_process(settings.seed);
    let valid = planner_parameters(&settings.planner)?;
    match settings
        .params
        .iter()
        .find(|(key, _)| !valid.iter().any(|v| v == key))
    {
        Some((key, value)) => Err(Error::PlannerParameter {
            planner: settings.planner.clone(),
            key: key.clone(),
            value: value.clone(),
            valid,
        }),
        None => Ok(()),
    }
}

/// Seeds OMPL's global RNG, once per process.
fn init_process(seed: u64) {
    static INIT: Once = Once::new();
    INIT.call_once(|| ffi::init_process(seed));
}

/// Sends OMPL's log messages to `tracing` (target `ompl`, OMPL's level, file and line), for
/// the whole process: OMPL has one output handler. The library never installs it by itself,
/// so a host with its own OMPL handler (MoveIt, say) keeps it; an application calls this
/// when it wants OMPL's messages among its own (the `tetherplan` binary does). Calling it
/// again does nothing.
pub fn forward_logs_to_tracing() {
    static INSTALL: Once = Once::new();
    INSTALL.call_once(ffi::install_log_handler);
}

/// The parameters as the bridge takes them.
fn ffi_params(params: &[(String, String)]) -> Vec<ffi::Param> {
    params
        .iter()
        .map(|(key, value)| ffi::Param {
            key: key.clone(),
            value: value.clone(),
        })
        .collect()
}

/// The error for the parameter `params[index]` that `planner` refused.
fn rejected_param(planner: &str, params: &[(String, String)], index: usize) -> Error {
    let (key, value) = params.get(index).cloned().unwrap_or_default();
    match ffi::planner_params(planner) {
        Ok(valid) => Error::PlannerParameter {
            planner: planner.to_string(),
            key,
            value,
            valid,
        },
        Err(e) => ompl_error(e),
    }
}

fn ompl_error(exception: cxx::Exception) -> Error {
    Error::Ompl(exception.what().to_string())
}

/// The Rust checker as OMPL's C++ `StateValidityChecker` sees it (opaque to C++).
struct CheckerHandle<'a> {
    checker: &'a dyn StateValidity,
    /// The end of the time limit.
    deadline: Option<Instant>,
    /// The query's cancel token.
    cancel: Option<&'a CancelToken>,
    /// Set when the checker panicked.
    aborted: AtomicBool,
    /// The first panic's message.
    panic: Mutex<Option<String>>,
}

impl<'a> CheckerHandle<'a> {
    fn new(
        checker: &'a dyn StateValidity,
        deadline: Option<Instant>,
        cancel: Option<&'a CancelToken>,
    ) -> Self {
        CheckerHandle {
            checker,
            deadline,
            cancel,
            aborted: AtomicBool::new(false),
            panic: Mutex::new(None),
        }
    }

    fn take_panic(&self) -> Option<String> {
        if !self.aborted.load(Ordering::Acquire) {
            return None;
        }
        let message = self
            .panic
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
            .take();
        Some(message.unwrap_or_else(|| "(no message)".to_string()))
    }
}

fn checker_is_valid(handle: &CheckerHandle<'_>, q: &[f64]) -> bool {
    if checker_should_stop(handle) {
        return false;
    }
    match catch_unwind(AssertUnwindSafe(|| handle.checker.is_valid(q))) {
        Ok(valid) => valid,
        Err(payload) => {
            let message = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "(non-string panic payload)".to_string());
            let mut slot = handle
                .panic
                .lock()
                .unwrap_or_else(|poisoned| poisoned.into_inner());
            slot.get_or_insert(message);
            handle.aborted.store(true, Ordering::Release);
            false
        }
    }
}

/// The planner's termination condition, also polled before every check: the checker
/// panicked, the plan was cancelled or the time limit has passed.
fn checker_should_stop(handle: &CheckerHandle<'_>) -> bool {
    handle.aborted.load(Ordering::Acquire)
        || handle.cancel.is_some_and(CancelToken::is_cancelled)
        || handle
            .deadline
            .is_some_and(|deadline| Instant::now() >= deadline)
}

fn ompl_log(level: u8, message: &[u8], file: &[u8], line: i32) {
    // A panicking subscriber must not unwind into C++.
    let _ = catch_unwind(|| {
        let message = String::from_utf8_lossy(message);
        let file = String::from_utf8_lossy(file);
        match level {
            0 => tracing::debug!(target: "ompl", %file, line, "{}", message.trim_end()),
            1 => tracing::info!(target: "ompl", %file, line, "{}", message.trim_end()),
            2 => tracing::warn!(target: "ompl", %file, line, "{}", message.trim_end()),
            _ => tracing::error!(target: "ompl", %file, line, "{}", message.trim_end()),
        }
    });
}

#[cfg(test)]
mod tests {
    use super::{ffi, planner_names};

    /// The list scene files and settings are checked against without OMPL is the bridge's.
    #[test]
    fn planner_names_are_the_bridges() {
        assert_eq!(planner_names(), ffi::planner_names());
    }
}
