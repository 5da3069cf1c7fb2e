//! What a motion planning query is and how it is planned, apart from the planner that plans
//! it: the query ([`MotionQuery`]), the validity checker it is planned with
//! ([`StateValidity`]), the planner settings ([`PlannerSettings`]), the names of the planners
//! the OMPL bridge has ([`PLANNER_NAMES`], kept here beside the bridge so that scene files and
//! settings can be checked without OMPL), and the checks of all of them. The bridge itself,
//! `motion::ompl`, is built with the `ompl` feature.

use super::cancel::CancelToken;
use crate::error::{Error, Result};

/// The names of every planner the OMPL bridge accepts, in its order. The bridge's own table
/// (`cpp/bridge.cc`) is tested to hold exactly these.
pub const PLANNER_NAMES: &[&str] = &[
    "RRTConnect",
    "RRT",
    "RRTstar",
    "RRTsharp",
    "RRTXstatic",
    "InformedRRTstar",
    "SORRTstar",
    "BiTRRT",
    "TRRT",
    "LBTRRT",
    "LazyLBTRRT",
    "LazyRRT",
    "pRRT",
    "BITstar",
    "ABITstar",
    "AITstar",
    "PRM",
    "PRMstar",
    "LazyPRM",
    "LazyPRMstar",
    "SPARS",
    "SPARStwo",
    "KPIECE1",
    "BKPIECE1",
    "LBKPIECE1",
    "EST",
    "BiEST",
    "ProjEST",
    "SBL",
    "STRIDE",
    "PDST",
    "FMT",
    "BFMT",
    "RLRT",
    "BiRLRT",
    "CForest",
    "AnytimePathShortening",
];

/// [`PLANNER_NAMES`] as owned strings (the form errors carry them in).
pub fn planner_names() -> Vec<String> {
    PLANNER_NAMES.iter().map(|name| name.to_string()).collect()
}

/// Decides whether a joint configuration is valid (collision free, within constraints, ...).
///
/// Called by OMPL for every state it checks, possibly from several threads at once. A panic
/// is caught: planning stops and the planner returns [`Error::CheckerPanic`]. Closures
/// `Fn(&[f64]) -> bool + Send + Sync` implement it.
pub trait StateValidity: Send + Sync {
    /// `true` if the configuration `q` (one value per joint) is valid.
    fn is_valid(&self, q: &[f64]) -> bool;

    /// Checks a batch of configurations at once: `states` holds `valid.len()` of them, one
    /// after the other (`states.len() / valid.len()` values each), and `valid[i]` becomes
    /// [`is_valid`](Self::is_valid) of the `i`-th. A checker that can check several states
    /// together (SIMD lanes) overrides it; the answers must be those of `is_valid`.
    fn check_batch(&self, states: &[f64], valid: &mut [bool]) {
        if valid.is_empty() {
            return;
        }
        let dof = states.len() / valid.len();
        for (q, v) in states.chunks_exact(dof).zip(valid.iter_mut()) {
            *v = self.is_valid(q);
        }
    }
}

impl<F: Fn(&[f64]) -> bool + Send + Sync> StateValidity for F {
    fn is_valid(&self, q: &[f64]) -> bool {
        self(q)
    }
}

/// One motion planning query in a box-bounded joint space.
#[derive(Debug, Clone, Copy)]
pub struct MotionQuery<'a> {
    /// Lower joint bounds, one per joint.
    pub lower: &'a [f64],
    /// Upper joint bounds, one per joint; each strictly above its lower bound.
    pub upper: &'a [f64],
    /// Start configuration, within the bounds.
    pub start: &'a [f64],
    /// The goal set (at least one configuration, each within the bounds): reaching any
    /// of them solves the query.
    pub goals: &'a [Vec<f64>],
}

/// How to plan a query.
///
/// ```
/// let settings = tetherplan::motion::planner::PlannerSettings::default();
/// assert_eq!(settings.planner, "RRTConnect");
/// assert!(settings.params.is_empty());
/// assert_eq!(settings.time_limit_s, 1.0);
/// assert!(settings.simplify);
/// assert_eq!(settings.resolution, 0.005);
/// assert_eq!(settings.seed, 1);
/// assert!(settings.stop_at_first_solution);
/// assert!(settings.cancel.is_none());
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct PlannerSettings {
    /// Planner name, one of [`planner_names`] (default: `"RRTConnect"`).
    pub planner: String,
    /// Planner parameters as `(key, value)` pairs, set in order through OMPL's
    /// `ParamSet::setParam`; see [`planner_parameters`] (default: none).
    pub params: Vec<(String, String)>,
    /// Wall-clock limit for planning and simplification together, in seconds, finite and
    /// positive (default: 1.0); see the OMPL bridge's documentation on stopping.
    pub time_limit_s: f64,
    /// Shorten the solution with OMPL's path simplifier (default: true): vertex reduction
    /// and rounds of shortcutting, without OMPL's final B-spline smoothing (which cost more
    /// than the rest together and shortened little). The path's states are returned as OMPL
    /// gives them, without densification.
    pub simplify: bool,
    /// OMPL's state validity checking resolution: the longest motion segment that is
    /// checked without intermediate states, as a fraction of the space's extent, strictly
    /// between 0 and 1 (OMPL checks the range; a refusal comes back as [`Error::Ompl`])
    /// (default: 0.005).
    pub resolution: f64,
    /// Seed of this query's samplers; see the OMPL bridge's documentation on seeds (default: 1).
    pub seed: u64,
    /// Stop as soon as an exact solution exists, instead of optimizing until the time
    /// limit (default: true).
    pub stop_at_first_solution: bool,
    /// Stop after this many evaluations of the termination condition (about one per planner
    /// iteration), whatever the time; 0 for no limit (default: 0). A failure on this limit
    /// does not depend on the machine's speed, so results stay reproducible under load when
    /// it ends the search before `time_limit_s` does.
    pub max_iterations: u32,
    /// Stops the plan when cancelled, from any thread; see [`CancelToken`] (default: none).
    pub cancel: Option<CancelToken>,
}

impl Default for PlannerSettings {
    fn default() -> Self {
        PlannerSettings {
            planner: "RRTConnect".to_string(),
            params: Vec::new(),
            time_limit_s: 1.0,
            simplify: true,
            resolution: 0.005,
            seed: 1,
            stop_at_first_solution: true,
            max_iterations: 0,
            cancel: None,
        }
    }
}

/// Checks that `name` is one of [`PLANNER_NAMES`].
///
/// # Errors
/// [`Error::UnknownPlanner`], with the valid names.
pub fn check_planner(name: &str) -> Result<()> {
    let valid = planner_names();
    if valid.iter().any(|known| known == name) {
        Ok(())
    } else {
        Err(Error::UnknownPlanner {
            name: name.to_string(),
            valid,
        })
    }
}

/// Checks `query` ([`validate_query`]) and the limits of `settings` ([`validate_limits`]).
///
/// # Errors
/// [`Error::Query`] naming the first value that is wrong.
pub fn validate(query: &MotionQuery, settings: &PlannerSettings) -> Result<()> {
    validate_query(query)?;
    validate_limits(settings.time_limit_s, settings.resolution)
}

/// Checks the time limit (finite, positive) and the resolution (finite) of the settings.
///
/// # Errors
/// [`Error::Query`] naming the setting.
pub fn validate_limits(time_limit_s: f64, resolution: f64) -> Result<()> {
    if !(time_limit_s.is_finite() && time_limit_s > 0.0) {
        return Err(Error::Query(format!(
            "settings `time_limit_s` = {time_limit_s} must be finite and positive"
        )));
    }
    if !resolution.is_finite() {
        return Err(Error::Query(format!(
            "settings `resolution` = {resolution} must be finite"
        )));
    }
    Ok(())
}

/// Checks the shape of `query` (one value per joint everywhere, a goal at least), that
/// every value is finite, each lower bound below its upper bound, and the start and goals
/// within the bounds.
///
/// # Errors
/// [`Error::Query`] naming the first value that is wrong.
pub fn validate_query(query: &MotionQuery) -> Result<()> {
    let dim = query.lower.len();
    let fail = |message: String| Err(Error::Query(message));
    if dim == 0 {
        return fail("the joint space has no joints (`lower` is empty)".to_string());
    }
    let same_dim = [("upper", query.upper), ("start", query.start)];
    for (name, values) in same_dim {
        if values.len() != dim {
            return fail(format!(
                "`{name}` has {} values, `lower` has {dim}",
                values.len()
            ));
        }
    }
    if query.goals.is_empty() {
        return fail("the goal set is empty".to_string());
    }
    for (i, goal) in query.goals.iter().enumerate() {
        if goal.len() != dim {
            return fail(format!(
                "`goals[{i}]` has {} values, `lower` has {dim}",
                goal.len()
            ));
        }
    }
    for (name, values) in [
        ("lower", query.lower),
        ("upper", query.upper),
        ("start", query.start),
    ] {
        check_finite(name, values)?;
    }
    for (i, goal) in query.goals.iter().enumerate() {
        check_finite(&format!("goals[{i}]"), goal)?;
    }
    for (j, (lo, hi)) in query.lower.iter().zip(query.upper).enumerate() {
        if lo >= hi {
            return fail(format!(
                "joint {j}: lower bound {lo} is not below upper bound {hi}"
            ));
        }
    }
    check_within("start", query.start, query)?;
    for (i, goal) in query.goals.iter().enumerate() {
        check_within(&format!("goals[{i}]"), goal, query)?;
    }
    Ok(())
}

fn check_finite(name: &str, values: &[f64]) -> Result<()> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(j) => Err(Error::Query(format!(
            "`{name}[{j}]` = {} is not finite",
            values[j]
        ))),
        None => Ok(()),
    }
}

fn check_within(name: &str, q: &[f64], query: &MotionQuery) -> Result<()> {
    for (j, ((v, lo), hi)) in q.iter().zip(query.lower).zip(query.upper).enumerate() {
        if v < lo || v > hi {
            return Err(Error::Query(format!(
                "`{name}[{j}]` = {v} is outside the bounds [{lo}, {hi}]"
            )));
        }
    }
    Ok(())
}
