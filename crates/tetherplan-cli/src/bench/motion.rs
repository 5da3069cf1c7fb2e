//! Motion level: each task's transit and transfer through OMPL's own `tools::Benchmark`, one
//! OMPL benchmark log per motion.

use super::problems::{task_motions, BenchTask};
use std::path::{Path, PathBuf};
use tetherplan::error::{Error, Result};
use tetherplan::motion::free::FreeMotion;
use tetherplan::motion::ompl::{self, BenchmarkPlanner, BenchmarkSettings, MotionQuery};
use tetherplan::task::PlanSettings;
use tetherplan::world::World;

/// What the motion level did for one task.
#[derive(Debug, Clone, PartialEq)]
pub enum MotionLogs {
    /// The logs written: the transit's, then the transfer's.
    Written(Vec<PathBuf>),
    /// The task has no single-arm transit and transfer to benchmark, and why.
    Skipped(String),
}

/// Benchmarks the transit and the transfer of every task in `tasks` with every planner of
/// `planners` (`runs` runs of at most `time_limit_s` each), writing
/// `DIR/<task>_transit.log` and `DIR/<task>_transfer.log`. The motions use `settings` (the
/// scene's resolution and seed); a task without such motions is skipped.
pub fn benchmark_motions(
    world: &World,
    tasks: &[BenchTask],
    settings: &PlanSettings,
    planners: &[BenchmarkPlanner],
    runs: u32,
    time_limit_s: f64,
    dir: &Path,
) -> Result<Vec<(String, MotionLogs)>> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let mut logs = Vec::new();
    for task in tasks {
        let motions = match task_motions(world, &task.task, settings) {
            Ok(motions) => motions,
            Err(Error::NoPlan { why, .. }) => {
                logs.push((task.name.clone(), MotionLogs::Skipped(why)));
                continue;
            }
            Err(other) => return Err(other),
        };
        let mut written = Vec::new();
        for (what, motion) in [
            ("transit", &motions.transit),
            ("transfer", &motions.transfer),
        ] {
            let name = format!("{}_{what}", task.name);
            let log = dir.join(format!("{name}.log"));
            benchmark_motion(motion, &name, planners, runs, time_limit_s, &log)?;
            written.push(log);
        }
        logs.push((task.name.clone(), MotionLogs::Written(written)));
    }
    Ok(logs)
}

/// One motion through `ompl::benchmark`, with the motion's own resolution and seed.
fn benchmark_motion(
    motion: &FreeMotion,
    experiment: &str,
    planners: &[BenchmarkPlanner],
    runs: u32,
    time_limit_s: f64,
    log: &Path,
) -> Result<()> {
    let chain = motion.group.chain();
    let query = MotionQuery {
        lower: chain.lower(),
        upper: chain.upper(),
        start: &motion.start,
        goals: &motion.goals,
    };
    let settings = BenchmarkSettings {
        experiment: experiment.to_string(),
        runs,
        time_limit_s,
        simplify: motion.planner.simplify,
        resolution: motion.planner.resolution,
        seed: motion.planner.seed,
        stop_at_first_solution: motion.planner.stop_at_first_solution,
        ..BenchmarkSettings::default()
    };
    ompl::benchmark(&query, &motion.checker, planners, &settings, log)
}
