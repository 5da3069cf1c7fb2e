//! The `tetherplan` command-line tool.

use clap::{Parser, Subcommand, ValueEnum};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use tetherplan::plan::Plan;
use tetherplan::regrasp;
use tetherplan::regrasp::graph::CostModel;
use tetherplan::regrasp::handover::Orientations;
use tetherplan::scene::Scene;
use tetherplan::task::single_arm;
use tetherplan_cli::experiment::{self, table};
use tetherplan_cli::report::{
    plots, read_plan_json, summary::plan_summary, viewer, write_plan_json,
};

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
        /// Override the scene's handover positions (`handover.positions`): world x,y,z in
        /// metres, positions separated by `;`, e.g. `0.4,0,1.3;0.4,0,1.4`.
        #[arg(long)]
        handover_positions: Option<String>,
        /// Override the scene's handover orientations with Wan's icosphere spun this many
        /// times about the tool's axis (`handover.spins`; 8: 336 orientations), at least 1.
        #[arg(long)]
        handover_spins: Option<usize>,
        /// Write `theta.png`/`.svg` here, and for a constrained plan `torques.png`/`.svg`
        /// beside the unconstrained plan of the same task.
        #[arg(long)]
        plots: Option<PathBuf>,
        /// Write the plan's viewer page (one self-contained HTML file) here.
        #[arg(long)]
        html: Option<PathBuf>,
        /// Write the timed trajectory (positions and velocities sampled every
        /// --trajectory-period s) here: JSON for a `.json` file, else CSV.
        #[arg(long)]
        trajectory: Option<PathBuf>,
        /// The trajectory's sampling period (s).
        #[arg(long, default_value_t = 0.01)]
        trajectory_period: f64,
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
        /// The layout: a scene whose start, goal, grasps and settings the experiment varies;
        /// repeat for several layouts (`--scene assets/scenes/paper.toml --scene
        /// assets/scenes/paper_handover.toml`).
        #[arg(long = "scene", default_value = "assets/scenes/paper.toml")]
        scenes: Vec<PathBuf>,
        /// The regrasp graph's edge-cost models, comma separated: `tetherplan` (handovers
        /// cost more, transfers more the more the tool turns) and `wan` (Wan et al.'s: every
        /// edge 1, ties shuffled by the scene's planner seed) [default: each scene's
        /// `[regrasp] costs`].
        #[arg(long, value_delimiter = ',', value_parser = parse_cost_model)]
        costs: Vec<CostModel>,
        /// Write `experiment.csv` and `experiment.json` (with the plans) into this folder.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Override the scene's number of sampled grasps (`task.sampled_grasps`).
        #[arg(long)]
        sampled_grasps: Option<usize>,
        /// Write here `experiment.png`/`.svg` (one `experiment_LAYOUT_COSTS` per run when
        /// there are several), and `theta` and `torques` of the task whose two modes differ
        /// most (see the README).
        #[arg(long)]
        plots: Option<PathBuf>,
        /// Write the experiment's pages here: `index.html` with the two tables, each cell
        /// linking to the viewer page of its task (one folder `LAYOUT_COSTS` per run when
        /// there are several).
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
    /// Checks a new set-up without planning: collisions at home, each arm's reach of the
    /// tool's start and goal, the gripper against the tool, the grasps that survive, and the
    /// likely fix of each problem. Exits 0 when ready, 1 on problems, 2 when the scene cannot
    /// load.
    Check {
        /// The scene file (TOML).
        scene: PathBuf,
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
    tetherplan::motion::ompl::forward_logs_to_tracing();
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

/// Handover positions written `x,y,z;x,y,z;…` (metres).
fn parse_positions(text: &str) -> tetherplan::Result<Vec<[f64; 3]>> {
    text.split(';')
        .map(|p| {
            let values: Vec<f64> = p
                .split(',')
                .map(|v| v.trim().parse::<f64>())
                .collect::<Result<_, _>>()
                .map_err(|e| {
                    tetherplan::Error::Query(format!("--handover-positions: `{p}`: {e}"))
                })?;
            match values.as_slice() {
                [x, y, z] if values.iter().all(|v| v.is_finite()) => Ok([*x, *y, *z]),
                _ => Err(tetherplan::Error::Query(format!(
                    "--handover-positions: `{p}` is not three finite numbers x,y,z"
                ))),
            }
        })
        .collect()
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

/// Parses a cost model's name for clap.
fn parse_cost_model(name: &str) -> Result<CostModel, String> {
    CostModel::from_name(name)
        .ok_or_else(|| format!("unknown cost model `{name}` (expected `tetherplan` or `wan`)"))
}

/// The experiment's most telling task for the θ and torque plots: of the tasks with a
/// certified constrained plan and an unconstrained plan (same layout, costs, start and goal),
/// the one whose two plans' largest θ differ most; ties go to the first. Its constrained and
/// unconstrained plans.
fn telling_cell_pair(cells: &[experiment::Cell]) -> Option<(&Plan, &Plan)> {
    let mut best: Option<(f64, &Plan, &Plan)> = None;
    for c in cells.iter().filter(|c| c.constrained) {
        let twin = cells.iter().find(|u| {
            !u.constrained
                && u.layout == c.layout
                && u.costs == c.costs
                && u.start_roll_deg == c.start_roll_deg
                && u.goal_pitch_deg == c.goal_pitch_deg
        });
        let (Some(constrained), Some(unconstrained)) = (
            c.plan.as_ref().filter(|p| p.certified),
            twin.and_then(|u| u.plan.as_ref()),
        ) else {
            continue;
        };
        let difference = (unconstrained.max_theta_deg() - constrained.max_theta_deg()).abs();
        if best.is_none_or(|(d, _, _)| difference > d) {
            best = Some((difference, constrained, unconstrained));
        }
    }
    best.map(|(_, c, u)| (c, u))
}

/// A name for one run of the experiment in file names: `LAYOUT_COSTS`.
fn run_name(cell: &experiment::Cell) -> String {
    format!("{}_{}", cell.layout, cell.costs.name())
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
            handover_positions,
            handover_spins,
            plots: plot_dir,
            html,
            trajectory,
            trajectory_period,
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
                let dropped = scene.settings.switch_planner(&planner)?;
                if !dropped.is_empty() {
                    eprintln!(
                        "note: planner `{planner}` has no parameter {}: dropped from the scene's [planner.params]",
                        dropped
                            .iter()
                            .map(|k| format!("`{k}`"))
                            .collect::<Vec<_>>()
                            .join(", ")
                    );
                }
            }
            if let Some(seed) = seed {
                scene.settings.planner.seed = seed;
            }
            let mut regrasp_settings = scene.regrasp_settings()?;
            if let Some(positions) = handover_positions {
                regrasp_settings.handover.positions = Some(parse_positions(&positions)?);
            }
            match handover_spins {
                Some(0) => {
                    return Err(tetherplan::Error::Query(
                        "--handover-spins must be at least 1".to_string(),
                    ))
                }
                Some(spins) => {
                    regrasp_settings.handover.orientations = Orientations::Icosphere { spins }
                }
                None => {}
            }
            let plan_task = |task: &tetherplan::task::Task| {
                if alone {
                    single_arm::plan(&scene.world, task, &scene.settings)
                } else {
                    regrasp::plan(&scene.world, task, &scene.settings, &regrasp_settings)
                }
            };
            let plan = plan_task(&scene.task)?;
            let from_scene = scene.config.task.grasps.len().min(scene.task.grasps.len());
            println!(
                "grasps: {} ({} from the scene, {} sampled){}",
                scene.task.grasps.len(),
                from_scene,
                scene.task.grasps.len() - from_scene,
                if alone {
                    String::new()
                } else {
                    format!(
                        "; the regrasp graph uses the first {}",
                        regrasp_settings.max_grasps.min(scene.task.grasps.len())
                    )
                }
            );
            print!("{}", plan_summary(&plan));
            if let Some(out) = out {
                write_plan_json(&plan, &out)?;
                println!("plan written to {}", out.display());
            }
            if let Some(path) = trajectory {
                let timed = tetherplan::trajectory::Trajectory::of(&plan, trajectory_period)?;
                let text = if path.extension().is_some_and(|e| e == "json") {
                    timed.to_json()?
                } else {
                    timed.to_csv()
                };
                std::fs::write(&path, text).map_err(|e| tetherplan::Error::io(&path, e))?;
                println!("trajectory written to {}", path.display());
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
            scenes,
            costs,
            out,
            sampled_grasps,
            plots: plot_dir,
            html,
        } => {
            let mut layouts = Vec::new();
            for path in &scenes {
                let name = path.file_stem().map_or_else(
                    || path.display().to_string(),
                    |s| s.to_string_lossy().into_owned(),
                );
                layouts.push((name, load(path, sampled_grasps)?));
            }
            let mut cells = Vec::new();
            for (layout, scene) in &layouts {
                let models = if costs.is_empty() {
                    vec![scene.config.regrasp.costs]
                } else {
                    costs.clone()
                };
                for model in models {
                    let setup = experiment::Setup {
                        scene,
                        layout,
                        costs: model,
                    };
                    cells.extend(experiment::run(&setup, &scene.regrasp_settings()?)?);
                }
            }
            let Some((_, first_scene)) = layouts.first() else {
                return Err(tetherplan::Error::Query("no scene given".to_string()));
            };
            let arms: Vec<&str> = first_scene
                .world
                .groups
                .iter()
                .map(|g| g.name.as_str())
                .collect();
            print!("{}", table::render_runs(&cells, &arms));
            if cells.iter().any(|c| c.costs == CostModel::Wan) {
                println!(
                    "(wan: ties shuffled with each scene's planner seed, {})",
                    layouts
                        .iter()
                        .map(|(name, s)| format!("{name}: {}", s.settings.planner.seed))
                        .collect::<Vec<_>>()
                        .join(", ")
                );
            }
            let runs = table::runs(&cells);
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
                for run in &runs {
                    let name = if runs.len() == 1 {
                        "experiment".to_string()
                    } else {
                        format!("experiment_{}", run_name(run[0]))
                    };
                    let run: Vec<experiment::Cell> = run.iter().map(|&c| c.clone()).collect();
                    plot_both(&dir, &name, |path| plots::experiment_figure(&run, path))?;
                }
                match telling_cell_pair(&cells) {
                    Some((constrained, unconstrained)) => {
                        let threshold = first_scene.world.tether.threshold.to_degrees();
                        plot_both(&dir, "theta", |path| {
                            plots::theta_comparison_plot(
                                constrained,
                                unconstrained,
                                threshold,
                                path,
                            )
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
                for run in &runs {
                    let Some((_, scene)) = layouts.iter().find(|(name, _)| *name == run[0].layout)
                    else {
                        continue;
                    };
                    let folder = if runs.len() == 1 {
                        dir.clone()
                    } else {
                        dir.join(run_name(run[0]))
                    };
                    let run: Vec<experiment::Cell> = run.iter().map(|&c| c.clone()).collect();
                    let index = viewer::write_experiment_pages(&scene.world, &run, &folder)?;
                    println!("experiment pages written to {}", index.display());
                }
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
        Command::Check { scene } => {
            let report = tetherplan_cli::check::check_file(&scene);
            print!("{}", report.text);
            Ok(ExitCode::from(report.verdict.code()))
        }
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
