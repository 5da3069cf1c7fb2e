//! Task level: the whole regrasp planner with each planner configuration, run after run, in
//! parallel over the cores, each run on a seed of its own.

use super::problems::BenchTask;
use crate::experiment::{handovers, peak_torque, Label};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use serde::Serialize;
use std::time::Instant;
use tetherplan::error::{Error, Result};
use tetherplan::motion::ompl::BenchmarkPlanner;
use tetherplan::plan::Plan;
use tetherplan::regrasp::{self, RegraspSettings};
use tetherplan::task::PlanSettings;
use tetherplan::world::World;

/// One run of the regrasp planner on one task with one planner configuration.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TaskRun {
    /// The planner configuration's name.
    pub config: String,
    /// Its OMPL planner.
    pub planner: String,
    /// The task's name.
    pub task: String,
    /// The run's index (from 0).
    pub run: u32,
    /// The seed of every motion query of the run ([`run_seed`]).
    pub seed: u64,
    /// The independent checker's label (`success` only for a certified plan).
    pub label: Label,
    /// Wall-clock planning time (s): graph, motions and certification.
    pub planning_time_s: f64,
    /// For a certified plan: its joint-space length (rad), the sum over its segments of the
    /// Euclidean distances between consecutive waypoints.
    pub path_length_rad: Option<f64>,
    /// For a certified plan: its number of handovers.
    pub handovers: Option<usize>,
    /// For a certified plan: the smallest θ margin (degrees), the threshold minus the largest
    /// θ while the tool moved.
    pub theta_margin_deg: Option<f64>,
    /// For a certified plan: the peak cable-induced joint torque |τ| (N·m) over both arms.
    pub peak_torque_nm: Option<f64>,
}

impl TaskRun {
    /// `true` for a certified plan.
    pub fn success(&self) -> bool {
        self.label == Label::Success
    }
}

/// The seed of run `run` of configuration `config` on task `task` under the base seed `base`:
/// a hash of the four, so that it does not depend on which thread runs it, or when.
///
/// ```
/// use tetherplan_cli::bench::task::run_seed;
/// assert_eq!(run_seed(1, "PRM_default", "scene", 0), run_seed(1, "PRM_default", "scene", 0));
/// assert_ne!(run_seed(1, "PRM_default", "scene", 0), run_seed(1, "PRM_default", "scene", 1));
/// ```
pub fn run_seed(base: u64, config: &str, task: &str, run: u32) -> u64 {
    // FNV-1a over the names (a 0 byte between them), then splitmix64 with the base and run.
    let mut hash: u64 = 0xCBF2_9CE4_8422_2325;
    for byte in config.bytes().chain([0]).chain(task.bytes()) {
        hash = (hash ^ u64::from(byte)).wrapping_mul(0x0000_0100_0000_01B3);
    }
    let mut z = hash ^ base.wrapping_add(0x9E37_79B9_7F4A_7C15u64.wrapping_mul(u64::from(run) + 1));
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Runs the regrasp planner `runs` times on every task of `tasks` with every configuration of
/// `configs` (planner and parameters replaced in `settings`, the seed from [`run_seed`] of
/// `settings.planner.seed`), spread over rayon's thread pool; the results come in the order
/// configuration, task, run. With `progress`, a progress bar is drawn on stderr when it is a
/// terminal.
///
/// Errors other than [`Error::NoPlan`] (a refused parameter, a checker panic, an OMPL
/// exception) stop the benchmark.
pub fn run_tasks(
    world: &World,
    tasks: &[BenchTask],
    settings: &PlanSettings,
    regrasp_settings: &RegraspSettings,
    configs: &[BenchmarkPlanner],
    runs: u32,
    progress: bool,
) -> Result<Vec<TaskRun>> {
    let mut jobs = Vec::new();
    for config in configs {
        for task in tasks {
            for run in 0..runs {
                jobs.push((config, task, run));
            }
        }
    }
    let target = if progress {
        ProgressDrawTarget::stderr()
    } else {
        ProgressDrawTarget::hidden()
    };
    let bar = ProgressBar::with_draw_target(Some(jobs.len() as u64), target);
    if let Ok(style) =
        ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {pos}/{len} runs, ETA {eta}")
    {
        bar.set_style(style.progress_chars("=> "));
    }
    let threshold_deg = world.tether().threshold.to_degrees();
    let results = jobs
        .par_iter()
        .map(|&(config, task, run)| {
            let mut run_settings = settings.clone();
            run_settings.planner.planner.clone_from(&config.planner);
            run_settings.planner.params.clone_from(&config.params);
            run_settings.planner.seed =
                run_seed(settings.planner.seed, &config.name, &task.name, run);
            let started = Instant::now();
            let result = regrasp::plan(world, &task.task, &run_settings, regrasp_settings);
            let planning_time_s = started.elapsed().as_secs_f64();
            let label = Label::of(&result);
            let plan = match result {
                Ok(plan) => Some(plan).filter(|p| p.certified()),
                Err(Error::NoPlan { .. }) => None,
                Err(other) => return Err(other),
            };
            bar.inc(1);
            Ok(TaskRun {
                config: config.name.clone(),
                planner: config.planner.clone(),
                task: task.name.clone(),
                run,
                seed: run_settings.planner.seed,
                label,
                planning_time_s,
                path_length_rad: plan.as_ref().map(path_length),
                handovers: plan.as_ref().map(handovers),
                theta_margin_deg: plan.as_ref().map(|p| threshold_deg - p.max_theta_deg()),
                peak_torque_nm: plan.as_ref().map(|p| {
                    world
                        .groups()
                        .iter()
                        .map(|g| peak_torque(p, g.name()))
                        .fold(0.0, f64::max)
                }),
            })
        })
        .collect();
    bar.finish_and_clear();
    results
}

/// The plan's joint-space length (rad): Euclidean distances between consecutive waypoints of
/// each segment's certified path, summed over the segments.
pub fn path_length(plan: &Plan) -> f64 {
    plan.segments
        .iter()
        .flat_map(|s| s.certified_path().windows(2))
        .map(|pair| {
            pair[0]
                .iter()
                .zip(&pair[1])
                .map(|(a, b)| (a - b) * (a - b))
                .sum::<f64>()
                .sqrt()
        })
        .sum()
}
