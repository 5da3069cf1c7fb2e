//! `tetherplan bench`: planner benchmarks at two levels.
//!
//! * **Motion level** ([`motion`]): the transit and the transfer of each task (the first
//!   grasp of the task's arm that gives both, [`problems::task_motions`]) go through OMPL's
//!   own `tools::Benchmark` with every chosen planner configuration, one OMPL benchmark log
//!   per motion in `OUT/ompl/`. Debian's `ompl-demos` turns them into a Planner Arena
//!   database: `ompl_benchmark_statistics OUT/ompl/*.log -d OUT/ompl/benchmark.db`.
//! * **Task level** ([`task`]): the whole regrasp planner with each configuration as its
//!   inner planner, several runs per task; per run the label, planning time, joint-space
//!   path length, handovers, smallest θ margin and peak torque ([`task::TaskRun`]); written
//!   to `OUT/tasks.csv` and `OUT/tasks.json`, summarized per configuration
//!   ([`report::render_table`]), plotted ([`plots`]).
//!
//! Planner configurations are named, MoveIt style ([`configs`], `assets/planners.toml`).
//!
//! Apart from those, [`mbm`] runs the Panda MotionBenchMaker problems that VAMP ships with
//! the single-arm RRTConnect query (`tetherplan bench mbm PROBLEMS.json`).
//!
//! # Seeds, threads and OMPL's global seed
//! OMPL's `RNG::setSeed` is process-global and takes effect only once, before OMPL's first
//! generator; [`motion::ompl`](tetherplan::motion::ompl) sets it once per process (from the first
//! query's seed, or 1 — loading the configurations sets it to 1) and the benchmark never
//! touches it again. What makes runs reproducible is the bridge's per-query seeding: each
//! task-level run plans every motion with the seed [`task::run_seed`]`(base seed,
//! configuration name, task name, run index)`, and that seed drives the query's state
//! samplers and path simplifier. The seed does not depend on the thread that runs it nor on
//! the order of the runs, so the runs can spread over rayon's pool and give the same results
//! with 1 or N threads — for planners whose only randomness is the state sampler
//! (RRTConnect, tested) and runs that end on a solution or the iteration limit rather than the
//! time limit. Planners with a generator of their own (RRTstar, BiTRRT, KPIECE1, ...; it is
//! drawn from the global seed sequence, so it depends on how many generators other threads
//! made before) and PRM-like planners (wall-clock driven roadmap growth) vary from run to
//! run whatever the seed; their figures are measurements of a distribution. The motion level
//! runs sequentially (OMPL's `Benchmark` silences OMPL's process-wide log while it runs).

pub mod configs;
pub mod mbm;
pub mod motion;
pub mod plots;
pub mod problems;
pub mod report;
pub mod task;

use motion::MotionLogs;
use problems::BenchTask;
use report::{ConfigJson, ConfigSummary, TaskReport};
use std::path::{Path, PathBuf};
use task::TaskRun;
use tetherplan::error::{Error, Result};
use tetherplan::motion::ompl::BenchmarkPlanner;
use tetherplan::regrasp::RegraspSettings;
use tetherplan::task::PlanSettings;
use tetherplan::world::World;

/// What to benchmark and where to write it.
#[derive(Debug, Clone, PartialEq)]
pub struct BenchSettings {
    /// The planner configurations, in order.
    pub configs: Vec<BenchmarkPlanner>,
    /// Runs of each configuration on each task (motion level: on each motion), at least 1.
    pub runs: u32,
    /// Time limit of one motion query (s); `None`: the scene's `[planner] time_limit_s`.
    pub time_limit_s: Option<f64>,
    /// Iteration limit of one motion query (0: none, the time limit decides); `None`: the
    /// scene's `[planner] max_iterations`. The limit counts termination-condition checks,
    /// which planners make at very different rates (LazyPRM and BiTRRT spend a 2000 budget in
    /// a fraction of the time RRTConnect does), so comparisons of planners want 0.
    pub max_iterations: Option<u32>,
    /// Whether the task level lets a free motion take its straight path before the inner
    /// planner, as `tetherplan plan` does. Off (the CLI's default), every free motion is
    /// the inner planner's, so the configurations are compared on all of them.
    pub straight_first: bool,
    /// The output folder: `ompl/*.log`, `tasks.csv`, `tasks.json`.
    pub out: PathBuf,
    /// Where the plots go (`bench_times`, `bench_success`, `.png` and `.svg`); `None`: `out`.
    pub plots: Option<PathBuf>,
    /// Draw a progress bar on stderr (only when it is a terminal).
    pub progress: bool,
}

/// What a benchmark measured and wrote.
#[derive(Debug, Clone)]
pub struct BenchResults {
    /// Per task, the OMPL logs written (or why it was skipped).
    pub motion_logs: Vec<(String, MotionLogs)>,
    /// Every task-level run, in the order configuration, task, run.
    pub runs: Vec<TaskRun>,
    /// Per configuration, in order.
    pub summaries: Vec<ConfigSummary>,
    /// Every file written besides the OMPL logs (CSV, JSON, plots).
    pub files: Vec<PathBuf>,
}

/// Runs both levels of the benchmark on `tasks` in `world`, with `plan_settings` (the scene's)
/// as the base of every run, and writes the results.
pub fn run(
    world: &World,
    tasks: &[BenchTask],
    plan_settings: &PlanSettings,
    regrasp_settings: &RegraspSettings,
    settings: &BenchSettings,
) -> Result<BenchResults> {
    if settings.runs == 0 {
        return Err(Error::invalid("runs", "the benchmark needs at least 1 run"));
    }
    if settings.configs.is_empty() {
        return Err(Error::invalid(
            "planners",
            "the benchmark has no planner configuration",
        ));
    }
    let mut base = plan_settings.clone();
    if let Some(t) = settings.time_limit_s {
        base.planner.time_limit_s = t;
    }
    if let Some(n) = settings.max_iterations {
        base.planner.max_iterations = n;
    }
    base.straight_first = settings.straight_first;
    let motion_logs = motion::benchmark_motions(
        world,
        tasks,
        &base,
        &settings.configs,
        settings.runs,
        base.planner.time_limit_s,
        &settings.out.join("ompl"),
    )?;
    let runs = task::run_tasks(
        world,
        tasks,
        &base,
        regrasp_settings,
        &settings.configs,
        settings.runs,
        settings.progress,
    )?;
    let summaries = report::summarize(&runs, &settings.configs);
    let mut files = Vec::new();
    let csv = settings.out.join("tasks.csv");
    report::write_csv(&runs, &csv)?;
    files.push(csv);
    let json = settings.out.join("tasks.json");
    report::write_json(
        &TaskReport {
            configs: settings.configs.iter().map(ConfigJson::of).collect(),
            runs_per_task: settings.runs,
            time_limit_s: base.planner.time_limit_s,
            seed: base.planner.seed,
            summary: &summaries,
            runs: &runs,
        },
        &json,
    )?;
    files.push(json);
    let dir = settings.plots.as_deref().unwrap_or(&settings.out);
    files.extend(write_plots(&runs, &summaries, dir)?);
    Ok(BenchResults {
        motion_logs,
        runs,
        summaries,
        files,
    })
}

/// Writes `bench_times` and `bench_success` as PNG and SVG into `dir`.
fn write_plots(runs: &[TaskRun], summaries: &[ConfigSummary], dir: &Path) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let mut files = Vec::new();
    for extension in ["png", "svg"] {
        let times = dir.join(format!("bench_times.{extension}"));
        plots::time_plot(runs, summaries, &times)?;
        let success = dir.join(format!("bench_success.{extension}"));
        plots::success_plot(summaries, &success)?;
        files.extend([times, success]);
    }
    Ok(files)
}
