//! OMPL's own benchmark (`ompl::tools::Benchmark`) of one motion query.
//!
//! The C++ side (cpp/benchmark.cc) builds one `SimpleSetup` over the same joint space,
//! seeded samplers and Rust checker as [`plan`](super::plan), adds one planner per
//! [`BenchmarkPlanner`] (allocated by planner name, parameters set through `ParamSet`, named
//! after the configuration), runs `Benchmark::benchmark` and writes OMPL's benchmark log,
//! which `ompl_benchmark_statistics` (Debian's `ompl-demos`) turns into a Planner Arena
//! database.
//!
//! # Errors
//! As [`plan`](super::plan): [`Error::Query`] for a malformed query or settings,
//! [`Error::UnknownPlanner`], [`Error::PlannerParameter`] for a refused parameter, C++
//! exceptions as [`Error::Ompl`], and a panicking checker as [`Error::CheckerPanic`] (the
//! benchmark stops before its next run). An empty planner list, zero runs or an unwritable
//! log are [`Error::Query`] / [`Error::Io`].
//!
//! # Seeds
//! Every sampler the benchmark allocates (one per planner and run, as `Benchmark` clears the
//! planner between runs) takes the next stream of [`BenchmarkSettings::seed`], so a
//! benchmark repeated with the same seed samples the same states. `Benchmark` itself runs
//! each planner on its own time limit (no iteration limit) and simplifies with OMPL's
//! `SimpleSetup` simplifier, whose generator comes from OMPL's process-global seed sequence:
//! the logged times and simplified lengths are measurements, not reproducible figures.
//!
//! # Logging
//! `Benchmark` replaces OMPL's process-wide output handler while it runs (its messages are
//! dropped, not written to a console file); the `tracing` handler is put back afterwards,
//! also when the benchmark stops on an error. OMPL messages of other threads planning at the
//! same time are dropped too: run benchmarks on their own.

use super::{
    check_planner, ffi, ffi_params, init_process, ompl_error, rejected_param, validate_limits,
    validate_query, CheckerHandle, MotionQuery, StateValidity,
};
use crate::{Error, Result};
use std::path::Path;

/// One planner of a benchmark, as a named configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct BenchmarkPlanner {
    /// The configuration's name: the planner's name in the log (`geometric_<name>`).
    pub name: String,
    /// The planner, one of [`planner_names`](super::planner_names).
    pub planner: String,
    /// Its parameters, set in order through OMPL's `ParamSet::setParam`.
    pub params: Vec<(String, String)>,
}

/// How to run a benchmark.
///
/// ```
/// let s = tetherplan::motion::ompl::BenchmarkSettings::default();
/// assert_eq!((s.runs, s.time_limit_s, s.seed), (10, 1.0, 1));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct BenchmarkSettings {
    /// The experiment's name in the log (default: `"tetherplan"`).
    pub experiment: String,
    /// Runs of each planner, at least 1 (default: 10).
    pub runs: u32,
    /// Time limit of one run (s), finite and positive (default: 1.0).
    pub time_limit_s: f64,
    /// Memory limit of one run (MB), OMPL's `maxMem` (default: 4096).
    pub max_memory_mb: f64,
    /// Simplify each solution and log the simplified path too (default: true).
    pub simplify: bool,
    /// OMPL's state validity checking resolution, as in
    /// [`PlannerSettings::resolution`](super::PlannerSettings::resolution) (default: 0.005).
    pub resolution: f64,
    /// Seed of the samplers (default: 1).
    pub seed: u64,
    /// Stop each run at its first exact solution, as
    /// [`PlannerSettings::stop_at_first_solution`](super::PlannerSettings::stop_at_first_solution)
    /// (default: true).
    pub stop_at_first_solution: bool,
}

impl Default for BenchmarkSettings {
    fn default() -> Self {
        BenchmarkSettings {
            experiment: "tetherplan".to_string(),
            runs: 10,
            time_limit_s: 1.0,
            max_memory_mb: 4096.0,
            simplify: true,
            resolution: 0.005,
            seed: 1,
            stop_at_first_solution: true,
        }
    }
}

/// Benchmarks every planner of `planners` on `query` with OMPL's `tools::Benchmark` and
/// writes OMPL's benchmark log to `log`.
pub fn benchmark(
    query: &MotionQuery,
    checker: &dyn StateValidity,
    planners: &[BenchmarkPlanner],
    settings: &BenchmarkSettings,
    log: &Path,
) -> Result<()> {
    validate_query(query)?;
    validate_limits(settings.time_limit_s, settings.resolution)?;
    if planners.is_empty() {
        return Err(Error::Query("the benchmark has no planner".to_string()));
    }
    if settings.runs == 0 {
        return Err(Error::Query("the benchmark has 0 runs".to_string()));
    }
    for planner in planners {
        check_planner(&planner.planner)?;
    }
    let log_path = log.to_str().ok_or_else(|| {
        Error::io(
            log,
            std::io::Error::new(std::io::ErrorKind::InvalidInput, "not a UTF-8 path"),
        )
    })?;
    init_process(settings.seed);

    let goals: Vec<f64> = query.goals.iter().flatten().copied().collect();
    let bench_planners: Vec<ffi::BenchPlanner> = planners
        .iter()
        .map(|p| ffi::BenchPlanner {
            name: p.name.clone(),
            planner: p.planner.clone(),
            params: ffi_params(&p.params),
        })
        .collect();
    let request = ffi::BenchRequest {
        lower: query.lower,
        upper: query.upper,
        start: query.start,
        goals: &goals,
        planners: &bench_planners,
        experiment: &settings.experiment,
        log_path,
        time_limit_s: settings.time_limit_s,
        max_memory_mb: settings.max_memory_mb,
        runs: settings.runs,
        simplify: settings.simplify,
        resolution: settings.resolution,
        seed: settings.seed,
        stop_at_first_solution: settings.stop_at_first_solution,
    };
    // OMPL's Benchmark keeps each run's time limit itself.
    let handle = CheckerHandle::new(checker, None, None);
    // As in `plan`: every OMPL object that refers to `handle` lives inside this call.
    let result = ffi::benchmark(&handle, &request);
    if let Some(message) = handle.take_panic() {
        return Err(Error::CheckerPanic(message));
    }
    let outcome = result.map_err(ompl_error)?;
    if outcome.rejected_param {
        if let Some(planner) = planners.get(outcome.rejected_planner) {
            return Err(rejected_param(
                &planner.planner,
                &planner.params,
                outcome.rejected_index,
            ));
        }
    }
    if !outcome.saved {
        return Err(Error::io(
            log,
            std::io::Error::other("OMPL could not write the benchmark log"),
        ));
    }
    Ok(())
}
