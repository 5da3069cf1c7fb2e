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
//! with the [`PlannerSettings::seed`] of the first [`plan`] or [`check`] call, or with the
//! default seed (1) if [`planner_parameters`] or [`check_motion`] runs first. Later seeds do
//! not touch the global seed.
//!
//! In addition, every query seeds from its own seed its state samplers (one stream per
//! sampler the planner allocates), the planner's own generator where the planner keeps one
//! that a subclass can reach (OMPL's `rng_`: RRT's goal bias, RRTstar, EST, SBL, KPIECE1,
//! PRM, ...) and the path simplifier. So a query repeated with the same seed gives the same
//! path, even after other queries in the same process, and whether OMPL was set up for it
//! alone ([`plan`]) or kept from query to query ([`PlannerSession`], [`plan_reusing`]), for
//! planners whose only randomness is that and that stop on the first solution:
//! **RRTConnect**, **RRT**, **EST**, **RRTstar** and **LazyPRM** (tested), and the simplified
//! path on top of them. KPIECE1 and its kin also draw from their grid's generator, which OMPL keeps
//! private: they are reproducible only as the same sequence of queries in a fresh process.
//! **PRM** is not reproducible even then: it builds the roadmap on the calling thread while
//! another thread looks for a solution, and it switches between growing and expanding the
//! roadmap on wall-clock time. Multi-threaded planners (pRRT, CForest,
//! AnytimePathShortening) are not reproducible either.
//!
//! Threads do not change this: the global seed is set under a `Once`, OMPL hands out the
//! global seed sequence under a mutex, and everything else a query uses (space, samplers,
//! planner, simplifier) is its own, or its thread's session's. So seeded RRTConnect
//! queries, and whole tasks planned with them, give the same paths from several threads at
//! once as one after the other (tested in `tests/concurrency.rs`), as long as the time limit
//! does not end a search (use [`PlannerSettings::max_iterations`] as the give-up).
//!
//! # Sessions
//! Setting OMPL up (space information, problem definition, planner) is a fixed cost per
//! query. A [`PlannerSession`] keeps the set-up of one joint space and planner configuration
//! and, for each query, sets the checker, start and goals, reseeds, plans and clears the
//! planner; [`plan_reusing`] keeps such sessions per thread (the task planners' free motions
//! use it). The paths are [`plan`]'s.
//!
//! # Motion checks
//! Planners check a motion (an edge) with the bridge's motion validator: the states OMPL's
//! `DiscreteMotionValidator` checks (the end state and the interior states at steps of at
//! most [`PlannerSettings::resolution`] of the space's extent, by OMPL's interpolation),
//! sent to [`StateValidity::check_batch`] 4 at a time, coarse to fine in OMPL's bisection
//! order (in order for the planners that keep a motion's valid part, KPIECE and others), up
//! to the first batch with an invalid state. The verdicts, and hence the plans, are OMPL's
//! own ([`check_motion`] compares the two validators). A checker whose every check so far
//! took more than a millisecond a state is asked one state at a time, so that the time limit
//! and the cancel token still stop a plan within about one state's check.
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

use std::cell::RefCell;
use std::collections::VecDeque;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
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

    /// What a planner session is made for: a joint space and a planner configuration.
    struct SessionRequest<'a> {
        lower: &'a [f64],
        upper: &'a [f64],
        planner: &'a str,
        params: &'a [Param],
        resolution: f64,
        stop_at_first_solution: bool,
    }

    /// One validated query of a session. `goals` holds the goal set row by row.
    struct QueryRequest<'a> {
        start: &'a [f64],
        goals: &'a [f64],
        simplify: bool,
        seed: u64,
        max_iterations: u32,
    }

    /// What planning gave: the path's states row by row when `solved`.
    struct PlanOutcome {
        solved: bool,
        status: String,
        elapsed_s: f64,
        states: Vec<f64>,
    }

    /// One motion to check, `from` to `to`, in a joint space at a resolution: with OMPL's
    /// `DiscreteMotionValidator` or the bridge's batched one, with or without the last valid
    /// state (`in_order`).
    struct MotionCheckRequest<'a> {
        lower: &'a [f64],
        upper: &'a [f64],
        from: &'a [f64],
        to: &'a [f64],
        resolution: f64,
        batched: bool,
        in_order: bool,
    }

    /// A motion check's verdict, last valid fraction (`in_order`, invalid motions) and the
    /// validator's counts of valid and invalid motions afterwards.
    struct MotionCheck {
        valid: bool,
        last_valid: f64,
        valid_count: u32,
        invalid_count: u32,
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
        fn checker_first_invalid(handle: &CheckerHandle<'_>, states: &[f64], dim: usize) -> usize;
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

        type Session;
        fn new_session(request: &SessionRequest<'_>) -> Result<UniquePtr<Session>>;
        fn rejected_param(self: &Session) -> usize;
        fn session_plan(
            session: Pin<&mut Session>,
            checker: &CheckerHandle<'_>,
            request: &QueryRequest<'_>,
        ) -> Result<PlanOutcome>;
        fn check_motion(
            checker: &CheckerHandle<'_>,
            request: &MotionCheckRequest<'_>,
        ) -> Result<MotionCheck>;

        include!("tetherplan/cpp/benchmark.h");

        fn benchmark(
            checker: &CheckerHandle<'_>,
            request: &BenchRequest<'_>,
        ) -> Result<BenchOutcome>;
    }
}

// SAFETY: a session's OMPL objects (space information, problem definition, planner,
// samplers, simplifier) hold no thread-local state and no reference to the thread that made
// them; a `PlannerSession` moves them between threads only between queries (`plan` takes
// `&mut self`), and the threads a planner starts end inside its query.
unsafe impl Send for ffi::Session {}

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
///
/// Sets OMPL up for this query alone (a one-shot [`PlannerSession`]); [`plan_reusing`] gives
/// the same paths and keeps the set-up for the next query.
pub fn plan(
    query: &MotionQuery,
    checker: &dyn StateValidity,
    settings: &PlannerSettings,
) -> Result<Vec<Vec<f64>>> {
    PlannerSession::new().plan(query, checker, settings)
}

/// How many planner sessions [`plan_reusing`] keeps per thread: enough for the arms of a
/// dual-arm task, each with its planner configuration.
const SESSIONS_PER_THREAD: usize = 4;

thread_local! {
    /// [`plan_reusing`]'s sessions on this thread, the most recently used first.
    static SESSIONS: RefCell<VecDeque<PlannerSession>> = const { RefCell::new(VecDeque::new()) };
}

/// As [`plan`], with a [`PlannerSession`] of this thread for the query's joint space and
/// planner configuration (made on the first such query, kept for the next ones; a thread
/// keeps the four most recently used). The same query and seed give the
/// same path as [`plan`], for the planners whose paths a seed decides (see the seeds).
pub fn plan_reusing(
    query: &MotionQuery,
    checker: &dyn StateValidity,
    settings: &PlannerSettings,
) -> Result<Vec<Vec<f64>>> {
    // Taken out while it plans, so that a checker that plans (on this thread) does not find
    // the cache borrowed.
    let taken = SESSIONS.with(|cell| {
        let mut sessions = cell.try_borrow_mut().ok()?;
        let index = sessions.iter().position(|s| s.fits(query, settings))?;
        sessions.remove(index)
    });
    let mut session = taken.unwrap_or_default();
    let result = session.plan(query, checker, settings);
    SESSIONS.with(|cell| {
        if let Ok(mut sessions) = cell.try_borrow_mut() {
            sessions.push_front(session);
            sessions.truncate(SESSIONS_PER_THREAD);
        }
    });
    result
}

/// OMPL's set-up for one joint space and planner configuration, kept across queries: the
/// space information (joint space, validity checker, batched motion validator), the problem
/// definition and the planner. Each query sets the checker, the start and the goals, reseeds
/// every generator that outlives a query from the query's seed, plans, and leaves the
/// planner's trees or roadmap to be cleared by the next query (or the session's drop).
///
/// A query whose bounds or planner configuration ([`PlannerSettings::planner`], `params`,
/// `resolution`, `stop_at_first_solution`) differ from the last one's sets OMPL up again.
/// The other settings (seed, time limit, simplification, iteration limit, cancel token) are
/// the query's own. A session plans one query at a time (`&mut self`); the planners that
/// use threads (PRM, pRRT, CForest, ...) join them before [`PlannerSession::plan`] returns.
#[derive(Default)]
pub struct PlannerSession {
    built: Option<BuiltSession>,
}

/// A session's OMPL objects and what they were made for.
struct BuiltSession {
    made_for: SessionKey,
    session: cxx::UniquePtr<ffi::Session>,
}

/// What OMPL's set-up depends on: the bounds and the planner configuration.
struct SessionKey {
    lower: Vec<f64>,
    upper: Vec<f64>,
    planner: String,
    params: Vec<(String, String)>,
    resolution: f64,
    stop_at_first_solution: bool,
}

impl SessionKey {
    fn matches(&self, query: &MotionQuery, settings: &PlannerSettings) -> bool {
        self.lower == query.lower
            && self.upper == query.upper
            && self.planner == settings.planner
            && self.params == settings.params
            && self.resolution == settings.resolution
            && self.stop_at_first_solution == settings.stop_at_first_solution
    }
}

impl PlannerSession {
    /// A session that sets OMPL up at its first query.
    pub fn new() -> Self {
        Self::default()
    }

    /// Whether the session is set up for `query`'s bounds and `settings`' planner
    /// configuration (the next [`PlannerSession::plan`] of it reuses the set-up).
    pub fn fits(&self, query: &MotionQuery, settings: &PlannerSettings) -> bool {
        self.built
            .as_ref()
            .is_some_and(|built| built.made_for.matches(query, settings))
    }

    /// Plans `query` as [`plan`] does (same checks, errors, stopping and paths), reusing the
    /// session's set-up when it [`fits`](PlannerSession::fits).
    ///
    /// # Errors
    /// As [`plan`].
    pub fn plan(
        &mut self,
        query: &MotionQuery,
        checker: &dyn StateValidity,
        settings: &PlannerSettings,
    ) -> Result<Vec<Vec<f64>>> {
        validate(query, settings)?;
        let fits = self.fits(query, settings);
        if !fits {
            check_planner(&settings.planner)?;
        }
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
        if !fits {
            self.built = None;
            self.built = Some(BuiltSession::new(query, settings)?);
        }
        let Some(built) = self.built.as_mut() else {
            return Err(Error::Ompl(
                "the planner session was not set up".to_string(),
            ));
        };

        let goals: Vec<f64> = query.goals.iter().flatten().copied().collect();
        let request = ffi::QueryRequest {
            start: query.start,
            goals: &goals,
            simplify: settings.simplify,
            seed: settings.seed,
            max_iterations: settings.max_iterations,
        };
        // No deadline for a limit too far away for the clock.
        let deadline = Duration::try_from_secs_f64(settings.time_limit_s)
            .ok()
            .and_then(|limit| Instant::now().checked_add(limit));
        let handle = CheckerHandle::new(checker, deadline, settings.cancel.as_ref());
        // The C++ side keeps a reference to `handle` only inside this call: the session
        // forgets it before returning, and every thread that can call the checker (PRM's,
        // pRRT's, ...) is joined by then, so the borrow of `checker` outlives its use.
        let result = ffi::session_plan(built.session.pin_mut(), &handle, &request);
        if result.is_err() {
            // An exception may have left the OMPL objects half way: set up afresh next time.
            self.built = None;
        }
        if let Some(message) = handle.take_panic() {
            return Err(Error::CheckerPanic(message));
        }
        if cancelled() {
            return Err(Error::Cancelled);
        }
        let outcome = result.map_err(ompl_error)?;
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
}

impl BuiltSession {
    /// OMPL's objects for `query`'s bounds and `settings`' planner configuration.
    fn new(query: &MotionQuery, settings: &PlannerSettings) -> Result<Self> {
        let params = ffi_params(&settings.params);
        let request = ffi::SessionRequest {
            lower: query.lower,
            upper: query.upper,
            planner: &settings.planner,
            params: &params,
            resolution: settings.resolution,
            stop_at_first_solution: settings.stop_at_first_solution,
        };
        let session = ffi::new_session(&request).map_err(ompl_error)?;
        let rejected = session.rejected_param();
        if rejected < settings.params.len() {
            return Err(rejected_param(
                &settings.planner,
                &settings.params,
                rejected,
            ));
        }
        Ok(BuiltSession {
            made_for: SessionKey {
                lower: query.lower.to_vec(),
                upper: query.upper.to_vec(),
                planner: settings.planner.clone(),
                params: settings.params.clone(),
                resolution: settings.resolution,
                stop_at_first_solution: settings.stop_at_first_solution,
            },
            session,
        })
    }
}

/// Which motion validator [`check_motion`] checks a motion with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MotionValidator {
    /// OMPL's `DiscreteMotionValidator`, one state at a time ([`StateValidity::is_valid`]).
    Discrete,
    /// The bridge's validator, which planning uses: the same states in batches
    /// ([`StateValidity::check_batch`]).
    Batched,
}

/// A motion's verdict from [`check_motion`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotionVerdict {
    /// Whether every state the validator checks is valid (the start is not checked).
    pub valid: bool,
    /// With `in_order` and an invalid motion, the fraction of the motion up to the last
    /// valid state that OMPL's validators report: `(j − 1) / n` for a first invalid state
    /// `j / n`.
    pub last_valid: Option<f64>,
    /// The validator's count of valid motions afterwards (1 or 0).
    pub valid_count: u32,
    /// The validator's count of invalid motions afterwards (0 or 1).
    pub invalid_count: u32,
}

/// Checks the straight motion from `query.start` to `query.goals[0]` in `query`'s joint
/// space at `resolution` (as [`PlannerSettings::resolution`]) as a planner does, with
/// `validator`: as RRTConnect, PRM and most planners check an edge (the end state, then the
/// interior states coarse to fine), or with `in_order`, as KPIECE and the planners that keep
/// a motion's valid part check it (in order, reporting the last valid state). For comparing
/// the bridge's validator with OMPL's.
///
/// # Errors
/// [`Error::Query`] for a malformed query or resolution; [`Error::Ompl`] for a resolution
/// OMPL refuses; [`Error::CheckerPanic`] when the checker panicked.
pub fn check_motion(
    query: &MotionQuery,
    resolution: f64,
    validator: MotionValidator,
    in_order: bool,
    checker: &dyn StateValidity,
) -> Result<MotionVerdict> {
    validate_query(query)?;
    validate_limits(1.0, resolution)?;
    init_process(PlannerSettings::default().seed);
    let handle = CheckerHandle::new(checker, None, None);
    let request = ffi::MotionCheckRequest {
        lower: query.lower,
        upper: query.upper,
        from: query.start,
        to: &query.goals[0],
        resolution,
        batched: validator == MotionValidator::Batched,
        in_order,
    };
    let result = ffi::check_motion(&handle, &request);
    if let Some(message) = handle.take_panic() {
        return Err(Error::CheckerPanic(message));
    }
    let check = result.map_err(ompl_error)?;
    Ok(MotionVerdict {
        valid: check.valid,
        last_valid: (in_order && !check.valid).then_some(check.last_valid),
        valid_count: check.valid_count,
        invalid_count: check.invalid_count,
    })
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
    /// The fastest check per state timed so far, in nanoseconds (`u64::MAX`: none yet).
    fastest_ns: AtomicU64,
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
            fastest_ns: AtomicU64::new(u64::MAX),
            panic: Mutex::new(None),
        }
    }

    /// Records a panic of the checker (the first one's message) and stops planning; the
    /// verdict for the state: invalid.
    fn record_panic(&self, payload: &(dyn std::any::Any + Send)) -> bool {
        let message = payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "(non-string panic payload)".to_string());
        let mut slot = self
            .panic
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner());
        slot.get_or_insert(message);
        self.aborted.store(true, Ordering::Release);
        false
    }

    /// Notes that `count` states were checked since `started`.
    fn time_checks(&self, started: Instant, count: usize) {
        let per_state = started.elapsed().as_nanos() / count.max(1) as u128;
        let per_state = u64::try_from(per_state).unwrap_or(u64::MAX - 1);
        self.fastest_ns.fetch_min(per_state, Ordering::Relaxed);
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
    catch_unwind(AssertUnwindSafe(|| handle.checker.is_valid(q)))
        .unwrap_or_else(|payload| handle.record_panic(payload.as_ref()))
}

/// The batches the motion validator sends (`kBatch` in `cpp/bridge.cc`) fit this without an
/// allocation.
const BATCH_ON_STACK: usize = 16;

/// A checker slower than this per state, in every check seen so far, is asked one state at a
/// time (see [`checker_first_invalid`]).
const SLOW_STATE_NS: u64 = 1_000_000;

/// Checks the states of `states` (`dim` values each) with the checker's
/// [`StateValidity::check_batch`]: the index of the first invalid one, or their number when
/// all are valid. As [`checker_is_valid`], 0 (invalid) once planning must stop or after a
/// panic.
///
/// A batch is one checker call: planning can only stop between batches. So that a query
/// with a time limit or a cancel token still stops within about one state's check with a
/// slow checker (a batch of 4 states of 20 ms each would overrun the limit by 80 ms), the
/// checks of such a query are timed, and once even the fastest of them took more than
/// [`SLOW_STATE_NS`] per state, its states are checked one at a time ([`checker_is_valid`],
/// which tests the deadline before each; still timed, so that a check slowed down by a
/// busy machine does not keep a fast checker from its batches). For such a checker batches
/// gain nothing anyway.
fn checker_first_invalid(handle: &CheckerHandle<'_>, states: &[f64], dim: usize) -> usize {
    let started = Instant::now();
    if should_stop_at(handle, started) {
        return 0;
    }
    let count = states.len().checked_div(dim).unwrap_or(0);
    let timed = handle.deadline.is_some() || handle.cancel.is_some();
    let fastest = handle.fastest_ns.load(Ordering::Relaxed);
    if timed && fastest != u64::MAX && fastest > SLOW_STATE_NS {
        for (i, q) in states.chunks_exact(dim).enumerate() {
            let at = Instant::now();
            let valid = checker_is_valid(handle, q);
            handle.time_checks(at, 1);
            if !valid {
                return i;
            }
        }
        return count;
    }
    let mut on_stack = [false; BATCH_ON_STACK];
    let mut on_heap = Vec::new();
    let valid: &mut [bool] = if count <= BATCH_ON_STACK {
        &mut on_stack[..count]
    } else {
        on_heap.resize(count, false);
        &mut on_heap
    };
    let states = &states[..count * dim];
    let first_invalid = match catch_unwind(AssertUnwindSafe(|| {
        handle.checker.check_batch(states, valid)
    })) {
        Ok(()) => valid.iter().position(|v| !v).unwrap_or(count),
        Err(payload) => {
            handle.record_panic(payload.as_ref());
            0
        }
    };
    if timed {
        handle.time_checks(started, count);
    }
    first_invalid
}

/// The planner's termination condition, also polled before every check: the checker
/// panicked, the plan was cancelled or the time limit has passed.
fn checker_should_stop(handle: &CheckerHandle<'_>) -> bool {
    should_stop_at(handle, Instant::now())
}

/// [`checker_should_stop`] at the time `now`.
fn should_stop_at(handle: &CheckerHandle<'_>, now: Instant) -> bool {
    handle.aborted.load(Ordering::Acquire)
        || handle.cancel.is_some_and(CancelToken::is_cancelled)
        || handle.deadline.is_some_and(|deadline| now >= deadline)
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
