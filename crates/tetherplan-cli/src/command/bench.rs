//! `tetherplan bench`: planner configurations benchmarked on a scene's task or the paper's
//! ([`crate::bench`]); `tetherplan bench mbm`: the Panda MotionBenchMaker suite
//! ([`crate::bench::mbm`]).

use crate::bench::mbm::{self, MbmSettings, ProblemFile, PANDA_FILES};
use crate::bench::{self, configs::PlannerConfigs, motion::MotionLogs, problems};
use crate::error::{CliError, Result};
use clap::{Args, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;
use tetherplan::scene::Scene;

/// The arguments of `tetherplan bench`: a suite, or a scene's planner configurations.
#[derive(Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct BenchArgs {
    /// A suite of its own instead of a scene.
    #[command(subcommand)]
    pub suite: Option<Suite>,
    /// The planner configurations on a scene.
    #[command(flatten)]
    pub scene: SceneArgs,
}

/// A benchmark suite of its own.
#[derive(Subcommand)]
pub enum Suite {
    /// The Panda MotionBenchMaker problems that VAMP ships (converted by
    /// scripts/mbm_problems.py), planned with the single-arm RRTConnect query on one thread;
    /// per set the problems, the valid ones, the solved ones, median and p95 query time.
    Mbm(MbmArgs),
}

/// The arguments of `tetherplan bench mbm`.
#[derive(Args)]
pub struct MbmArgs {
    /// The problem file (JSON, as scripts/mbm_problems.py writes it).
    pub problems: PathBuf,
    /// The sets to run, comma separated (default: every set of the file).
    #[arg(long, value_delimiter = ',')]
    pub sets: Vec<String>,
    /// The Panda's URDF (default: the fetched example-robot-data Panda under
    /// assets/robots/fetched).
    #[arg(long)]
    pub urdf: Option<PathBuf>,
    /// The Panda's SRDF (default: the fetched one beside the URDF's folder).
    #[arg(long)]
    pub srdf: Option<PathBuf>,
    /// The base seed of the problems' seeds.
    #[arg(long, default_value_t = MbmSettings::default().seed)]
    pub seed: u64,
    /// Time limit of one query (s).
    #[arg(long, default_value_t = MbmSettings::default().time_limit_s)]
    pub time: f64,
    /// Writes the settings, the per-set summaries and every problem's run as JSON here.
    #[arg(long)]
    pub json: Option<PathBuf>,
}

/// The arguments of `tetherplan bench SCENE`.
#[derive(Args)]
pub struct SceneArgs {
    /// A scene file (TOML; its own task), or `paper`: tasks of the paper experiment on
    /// assets/scenes/paper.toml (see --tasks).
    #[arg(required = true)]
    pub scene: Option<String>,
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

/// Runs the suite or the scene's benchmark.
pub fn run(args: BenchArgs) -> Result<ExitCode> {
    match args.suite {
        Some(Suite::Mbm(args)) => run_mbm(args),
        None => run_scene(args.scene),
    }
}

/// Runs the MotionBenchMaker suite and prints each set's line as it ends, then the table.
fn run_mbm(args: MbmArgs) -> Result<ExitCode> {
    let file = ProblemFile::load(&args.problems)?;
    let sets = file.select(&args.sets)?;
    let fetched = PathBuf::from("assets/robots/fetched");
    let urdf = args.urdf.unwrap_or_else(|| fetched.join(PANDA_FILES[0]));
    let srdf = args.srdf.unwrap_or_else(|| fetched.join(PANDA_FILES[1]));
    let world = mbm::panda_world(&urdf, &srdf)?;
    let settings = MbmSettings {
        seed: args.seed,
        time_limit_s: args.time,
        ..MbmSettings::default()
    };
    println!(
        "Panda MotionBenchMaker: {} ({} sets), RRTConnect range {}, step {:.5} rad, one thread, \
         seed {}, {} s a query",
        file.file.display(),
        sets.len(),
        settings.range,
        settings.joint_step,
        settings.seed,
        settings.time_limit_s
    );
    let runs = mbm::run(&world, &file, &sets, &settings, |set, runs| {
        eprint!("{}", mbm::render_table(&[mbm::summarize(&set.name, runs)]));
    })?;
    let summaries: Vec<_> = sets
        .iter()
        .map(|set| {
            let runs: Vec<_> = runs.iter().filter(|r| r.set == set.name).cloned().collect();
            mbm::summarize(&set.name, &runs)
        })
        .collect();
    print!("{}", mbm::render_table(&summaries));
    if let Some(path) = &args.json {
        let json = serde_json::json!({
            "problems": file.file,
            "urdf": urdf,
            "srdf": srdf,
            "seed": settings.seed,
            "time_limit_s": settings.time_limit_s,
            "range": settings.range,
            "joint_step": settings.joint_step,
            "sets": summaries,
            "runs": runs,
        });
        let text = serde_json::to_string_pretty(&json)
            .map_err(|e| tetherplan::Error::Plan(format!("the JSON report: {e}")))?;
        std::fs::write(path, text).map_err(|e| tetherplan::Error::io(path, e))?;
        println!("written: {}", path.display());
    }
    Ok(ExitCode::SUCCESS)
}

/// Runs the scene's benchmark and prints where its files went and its table.
fn run_scene(args: SceneArgs) -> Result<ExitCode> {
    let scene_arg = args
        .scene
        .ok_or_else(|| CliError::argument("SCENE", "give a scene file, `paper` or a suite"))?;
    let paper = scene_arg == "paper";
    let scene_path = if paper {
        PathBuf::from("assets/scenes/paper.toml")
    } else {
        PathBuf::from(&scene_arg)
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
