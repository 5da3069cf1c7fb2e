//! `tetherplan bench`: planner configurations benchmarked on a scene's task or the paper's
//! ([`crate::bench`]).

use crate::bench::{self, configs::PlannerConfigs, motion::MotionLogs, problems};
use crate::error::{CliError, Result};
use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;
use tetherplan::scene::Scene;

/// The arguments of `tetherplan bench`.
#[derive(Args)]
pub struct BenchArgs {
    /// A scene file (TOML; its own task), or `paper`: tasks of the paper experiment on
    /// assets/scenes/paper.toml (see --tasks).
    pub scene: String,
    /// Planner configurations (names from --configs, or planner types), comma separated;
    /// default: the file's `default` set.
    #[arg(long, value_delimiter = ',')]
    pub planners: Vec<String>,
    /// The planner configuration file (default: the bundled assets/planners.toml).
    #[arg(long)]
    pub configs: Option<PathBuf>,
    /// Runs of each configuration on each task (and on each motion).
    #[arg(long, default_value_t = 2)]
    pub runs: u32,
    /// Time limit of one motion query (s); default: the scene's.
    #[arg(long)]
    pub time: Option<f64>,
    /// Iteration limit of one motion query at the task level (0: none); default: the scene's.
    #[arg(long)]
    pub max_iterations: Option<u32>,
    /// Let free motions take their straight path when it is valid, before the planner (as
    /// `plan` does); default: every free motion is planned by the configuration's planner.
    #[arg(long)]
    pub straight_first: bool,
    /// Output folder: ompl/*.log, tasks.csv, tasks.json.
    #[arg(long, default_value = "bench")]
    pub out: PathBuf,
    /// Folder of the plots (bench_times, bench_success; .png and .svg); default: --out.
    #[arg(long)]
    pub plots: Option<PathBuf>,
    /// With `paper`: the tasks, like `constrained_roll15_pitch-10`, comma separated, or
    /// `all` (default: three constrained cells).
    #[arg(long, value_delimiter = ',')]
    pub tasks: Vec<String>,
}

/// Runs the benchmark and prints where its files went and its table.
pub fn run(args: BenchArgs) -> Result<ExitCode> {
    let paper = args.scene == "paper";
    let scene_path = if paper {
        PathBuf::from("assets/scenes/paper.toml")
    } else {
        PathBuf::from(&args.scene)
    };
    let scene = Scene::load(&scene_path)?;
    let tasks = if paper {
        problems::paper_tasks(&scene, &args.tasks)?
    } else if args.tasks.is_empty() {
        vec![problems::scene_task(&scene)]
    } else {
        return Err(CliError::argument(
            "--tasks",
            "chooses tasks of `paper`; a scene file has one task",
        ));
    };
    let configs = match &args.configs {
        Some(path) => PlannerConfigs::load(path)?,
        None => PlannerConfigs::bundled()?,
    };
    let settings = bench::BenchSettings {
        configs: configs.select(&args.planners)?,
        runs: args.runs,
        time_limit_s: args.time,
        max_iterations: args.max_iterations,
        straight_first: args.straight_first,
        out: args.out.clone(),
        plots: args.plots.clone(),
        progress: true,
    };
    let results = bench::run(
        &scene.world,
        &tasks,
        &scene.settings,
        &scene.regrasp_settings()?,
        &settings,
    )?;
    for (task, logs) in &results.motion_logs {
        match logs {
            MotionLogs::Written(files) => {
                for file in files {
                    println!("OMPL benchmark log: {}", file.display());
                }
            }
            MotionLogs::Skipped(why) => println!("{task}: no motion-level benchmark ({why})"),
        }
    }
    println!(
        "Planner Arena database: ompl_benchmark_statistics {}/*.log -d {}/benchmark.db",
        args.out.join("ompl").display(),
        args.out.join("ompl").display()
    );
    println!(
        "task level: {} configurations × {} tasks × {} runs",
        settings.configs.len(),
        tasks.len(),
        settings.runs
    );
    print!("{}", bench::report::render_table(&results.summaries));
    for file in &results.files {
        println!("written: {}", file.display());
    }
    Ok(ExitCode::SUCCESS)
}
