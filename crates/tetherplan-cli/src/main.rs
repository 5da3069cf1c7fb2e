//! The `tetherplan` command-line tool.

use clap::{Parser, Subcommand, ValueEnum};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use tetherplan_cli::experiment::{self, table};
use tetherplan::plan::Plan;
use tetherplan::regrasp::{self, RegraspSettings};
use tetherplan_cli::report::{plots, read_plan_json, summary::plan_summary, viewer, write_plan_json};
use tetherplan::scene::Scene;
use tetherplan::task::single_arm;

#[derive(Parser)]
#[command(
    name = "tetherplan",
    version,
    about = "Plans the pick of a tool hanging from a tool balancer, keeping its cable safe"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Plans the scene's task with both arms (handovers where needed) and prints a summary;
    /// exits 0 only for a certified plan.
    Plan {
        /// The scene file (TOML).
        scene: PathBuf,
        /// Write the plan as JSON here.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Plan with this arm alone (no handover).
        #[arg(long)]
        arm: Option<String>,
        /// Plan with the scene's `task.arm` alone (no handover).
        #[arg(long)]
        single_arm: bool,
        /// Override the scene's mode.
        #[arg(long, value_enum)]
        mode: Option<Mode>,
        /// Override the scene's OMPL planner.
        #[arg(long)]
        planner: Option<String>,
        /// Override the scene's seed.
        #[arg(long)]
        seed: Option<u64>,
        /// Override the scene's number of sampled grasps (`task.sampled_grasps`).
        #[arg(long)]
        sampled_grasps: Option<usize>,
        /// Write `theta.png`/`.svg` here, and for a constrained plan `torques.png`/`.svg`
        /// beside the unconstrained plan of the same task.
        #[arg(long)]
        plots: Option<PathBuf>,
        /// Write the plan's viewer page (one self-contained HTML file) here.
        #[arg(long)]
        html: Option<PathBuf>,
    },
    /// Writes the viewer page of a plan JSON file: one self-contained HTML file that draws
    /// the scene in 3D and plays the plan.
    View {
        /// The plan (from `tetherplan plan --out`).
        plan: PathBuf,
        /// The scene the plan was made in.
        #[arg(long, default_value = "assets/scenes/paper.toml")]
        scene: PathBuf,
        /// The HTML file to write.
        #[arg(short, long, default_value = "plan.html")]
        out: PathBuf,
    },
    /// Runs the paper's experiment (5 goal pitches × 8 start rolls × constrained and
    /// unconstrained) and prints its tables beside the paper's.
    Paper {
        /// The scene whose start, goal, grasps and settings the experiment varies.
        #[arg(long, default_value = "assets/scenes/paper.toml")]
        scene: PathBuf,
        /// Write `experiment.csv` and `experiment.json` (with the plans) into this folder.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Override the scene's number of sampled grasps (`task.sampled_grasps`).
        #[arg(long)]
        sampled_grasps: Option<usize>,
        /// Write `experiment.png`/`.svg` and `theta.png`/`.svg` of the constrained task at
        /// roll 0°, pitch 0° here.
        #[arg(long)]
        plots: Option<PathBuf>,
        /// Write the experiment's pages here: `index.html` with the two tables, each cell
        /// linking to the viewer page of its task.
        #[arg(long)]
        html: Option<PathBuf>,
    },
    /// Plans random constrained tasks and re-checks every returned plan with an independent
    /// oracle; prints the failures by cause and the time per task, and last
    /// `plans: P/N, violations: V`. Exits 1 on any violation.
    Soak {
        /// The scene whose robot, tool and balancer the tasks use.
        #[arg(long, default_value = "assets/scenes/paper.toml")]
        scene: PathBuf,
        /// Number of random tasks.
        #[arg(long, default_value_t = 100)]
        tasks: usize,
        /// Seed of the random tasks (task i uses seed + i).
        #[arg(long, default_value_t = 1)]
        seed: u64,
    },
    /// Lists the OMPL planners tetherplan can use, with their parameters.
    Planners,
    /// Benchmarks planner configurations: the tasks' transit and transfer motions through
    /// OMPL's Benchmark (OMPL logs), and the whole regrasp planner (CSV, JSON, table, plots).
    Bench(BenchArgs),
}

#[derive(clap::Args)]
struct BenchArgs {
    /// A scene file (TOML; its own task), or `paper`: tasks of the paper experiment on
    /// assets/scenes/paper.toml (see --tasks).
    scene: String,
    /// Planner configurations (names from --configs, or planner types), comma separated;
    /// default: the file's `default` set.
    #[arg(long, value_delimiter = ',')]
    planners: Vec<String>,
    /// The planner configuration file (default: the bundled assets/planners.toml).
    #[arg(long)]
    configs: Option<PathBuf>,
    /// Runs of each configuration on each task (and on each motion).
    #[arg(long, default_value_t = 2)]
    runs: u32,
    /// Time limit of one motion query (s); default: the scene's.
    #[arg(long)]
    time: Option<f64>,
    /// Iteration limit of one motion query at the task level (0: none); default: the scene's.
    #[arg(long)]
    max_iterations: Option<u32>,
    /// Let free motions take their straight path when it is valid, before the planner (as
    /// `plan` does); default: every free motion is planned by the configuration's planner.
    #[arg(long)]
    straight_first: bool,
    /// Output folder: ompl/*.log, tasks.csv, tasks.json.
    #[arg(long, default_value = "bench")]
    out: PathBuf,
    /// Folder of the plots (bench_times, bench_success; .png and .svg); default: --out.
    #[arg(long)]
    plots: Option<PathBuf>,
    /// With `paper`: the tasks, like `constrained_roll15_pitch-10`, comma separated, or
    /// `all` (default: three constrained cells).
    #[arg(long, value_delimiter = ',')]
    tasks: Vec<String>,
}

#[derive(Clone, Copy, ValueEnum)]
enum Mode {
    Constrained,
    Unconstrained,
}

fn main() -> ExitCode {
    tracing_subscriber::fmt()
        .with_env_filter(
            tracing_subscriber::EnvFilter::try_from_default_env()
                .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("warn")),
        )
        .with_writer(std::io::stderr)
        .init();
    match run(Cli::parse()) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}

/// Loads a scene file, with the number of sampled grasps overridden when given.
fn load(path: &std::path::Path, sampled_grasps: Option<usize>) -> tetherplan::Result<Scene> {
    let mut config = tetherplan::scene::load_scene(path)?;
    if let Some(count) = sampled_grasps {
        config.task.sampled_grasps = Some(count);
    }
    Scene::from_config(config)
}

/// Writes one plot as `DIR/NAME.png` and `DIR/NAME.svg`.
fn plot_both(
    dir: &Path,
    name: &str,
    plot: impl Fn(&Path) -> tetherplan::Result<()>,
) -> tetherplan::Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| tetherplan::Error::io(dir, e))?;
    for extension in ["png", "svg"] {
        plot(&dir.join(format!("{name}.{extension}")))?;
    }
    Ok(())
}

/// The experiment's most telling task for the θ and torque plots: of the tasks with a
/// certified constrained plan and an unconstrained plan, the one whose constrained plan
/// comes closest to the threshold; its constrained and unconstrained plans.
fn telling_cell_pair(cells: &[experiment::Cell]) -> Option<(&Plan, &Plan)> {
    cells
        .iter()
        .filter(|c| c.constrained)
        .filter_map(|c| {
            let twin = cells.iter().find(|u| {
                !u.constrained
                    && u.start_roll_deg == c.start_roll_deg
                    && u.goal_pitch_deg == c.goal_pitch_deg
            })?;
            let constrained = c.plan.as_ref().filter(|p| p.certified)?;
            Some((constrained, twin.plan.as_ref()?))
        })
        .max_by(|a, b| a.0.max_theta_deg().total_cmp(&b.0.max_theta_deg()))
}

fn run(cli: Cli) -> tetherplan::Result<ExitCode> {
    match cli.command {
        Command::Plan {
            scene,
            out,
            arm,
            single_arm: alone,
            mode,
            planner,
            seed,
            sampled_grasps,
            plots: plot_dir,
            html,
        } => {
            let scene_path = scene;
            let mut scene = load(&scene_path, sampled_grasps)?;
            let alone = alone || arm.is_some();
            if let Some(arm) = arm {
                scene.task.arm = arm;
            }
            if let Some(mode) = mode {
                scene.task.constrained = matches!(mode, Mode::Constrained);
            }
            if let Some(planner) = planner {
                scene.settings.planner.planner = planner;
            }
            if let Some(seed) = seed {
                scene.settings.planner.seed = seed;
            }
            let plan_task = |task: &tetherplan::task::Task| {
                if alone {
                    single_arm::plan(&scene.world, task, &scene.settings)
                } else {
                    regrasp::plan(
                        &scene.world,
                        task,
                        &scene.settings,
                        &RegraspSettings::default(),
                    )
                }
            };
            let plan = plan_task(&scene.task)?;
            print!("{}", plan_summary(&plan));
            if let Some(out) = out {
                write_plan_json(&plan, &out)?;
                println!("plan written to {}", out.display());
            }
            if let Some(html) = html {
                let mode = if plan.constrained {
                    "constrained"
                } else {
                    "unconstrained"
                };
                let title = format!("{}: {mode} plan", scene_path.display());
                viewer::write_plan_page(&scene.world, &plan, &title, &html)?;
                println!("viewer written to {}", html.display());
            }
            if let Some(dir) = plot_dir {
                let threshold = scene.world.tether.threshold.to_degrees();
                plot_both(&dir, "theta", |path| {
                    plots::theta_plot(&plan, threshold, path)
                })?;
                if plan.constrained {
                    let mut task = scene.task.clone();
                    task.constrained = false;
                    match plan_task(&task) {
                        Ok(baseline) => {
                            let arms: Vec<&str> =
                                scene.world.groups.iter().map(|g| g.name.as_str()).collect();
                            plot_both(&dir, "torques", |path| {
                                plots::torque_plot(&plan, &baseline, &arms, path)
                            })?;
                        }
                        Err(e) => eprintln!("no torque plot: the unconstrained task: {e}"),
                    }
                }
                println!("plots written to {}", dir.display());
            }
            Ok(if plan.certified {
                ExitCode::SUCCESS
            } else {
                ExitCode::from(1)
            })
        }
        Command::Paper {
            scene,
            out,
            sampled_grasps,
            plots: plot_dir,
            html,
        } => {
            let scene = load(&scene, sampled_grasps)?;
            let cells = experiment::run(&scene, &RegraspSettings::default())?;
            let arms: Vec<&str> = scene.world.groups.iter().map(|g| g.name.as_str()).collect();
            print!("{}", table::render(&cells, &arms));
            if let Some(dir) = out {
                std::fs::create_dir_all(&dir).map_err(|e| tetherplan::Error::io(&dir, e))?;
                table::write_csv(&cells, &arms, &dir.join("experiment.csv"))?;
                let json = dir.join("experiment.json");
                let text = serde_json::to_string(&cells).map_err(|e| {
                    tetherplan::Error::io(&json, std::io::Error::other(e.to_string()))
                })?;
                std::fs::write(&json, text).map_err(|e| tetherplan::Error::io(&json, e))?;
                println!("results written to {}", dir.display());
            }
            if let Some(dir) = plot_dir {
                plot_both(&dir, "experiment", |path| {
                    plots::experiment_figure(&cells, path)
                })?;
                match telling_cell_pair(&cells) {
                    Some((constrained, unconstrained)) => {
                        let threshold = scene.world.tether.threshold.to_degrees();
                        plot_both(&dir, "theta", |path| {
                            plots::theta_plot(constrained, threshold, path)
                        })?;
                        plot_both(&dir, "torques", |path| {
                            plots::torque_plot(constrained, unconstrained, &arms, path)
                        })?;
                    }
                    None => eprintln!("no θ or torque plot: no task has a plan in both modes"),
                }
                println!("plots written to {}", dir.display());
            }
            if let Some(dir) = html {
                let index = viewer::write_experiment_pages(&scene.world, &cells, &dir)?;
                println!("experiment pages written to {}", index.display());
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::View { plan, scene, out } => {
            let world = Scene::load(&scene)?.world;
            let title = format!("{} in {}", plan.display(), scene.display());
            viewer::write_plan_page(&world, &read_plan_json(&plan)?, &title, &out)?;
            println!("viewer written to {}", out.display());
            Ok(ExitCode::SUCCESS)
        }
        Command::Soak { scene, tasks, seed } => {
            let scene = Scene::load(&scene)?;
            let counts = experiment::soak::soak(&scene, tasks, seed)?;
            print!("{}", counts.report());
            Ok(if counts.violations == 0 {
                ExitCode::SUCCESS
            } else {
                ExitCode::from(1)
            })
        }
        Command::Bench(args) => bench(args),
        Command::Planners => {
            for name in tetherplan::motion::ompl::planner_names() {
                let params = tetherplan::motion::ompl::planner_parameters(&name)?;
                println!("{name}: {}", params.join(", "));
            }
            Ok(ExitCode::SUCCESS)
        }
    }
}

/// `tetherplan bench`.
fn bench(args: BenchArgs) -> tetherplan::Result<ExitCode> {
    use tetherplan_cli::bench::{self, configs::PlannerConfigs, motion::MotionLogs, problems};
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
        return Err(tetherplan::Error::Query(
            "--tasks chooses tasks of `paper`; a scene file has one task".to_string(),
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
        &RegraspSettings::default(),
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
