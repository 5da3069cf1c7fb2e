//! The `tetherplan` commands, one module each: [`plan`], [`view`], [`paper`], [`soak`],
//! [`check`], [`planners`] and [`bench`]. [`Cli`] parses the command line and [`run`] runs
//! the command given.

pub mod bench;
pub mod check;
pub mod paper;
pub mod plan;
pub mod planners;
pub mod soak;
pub mod view;

use crate::error::Result;
use clap::{Parser, Subcommand};
use std::path::Path;
use std::process::ExitCode;
use tetherplan::scene::Scene;

/// The command line.
#[derive(Parser)]
#[command(
    name = "tetherplan",
    version,
    about = "Plans the pick of a tool hanging from a tool balancer, keeping its cable safe"
)]
pub struct Cli {
    /// The command to run.
    #[command(subcommand)]
    pub command: Command,
}

/// A command of the tool.
#[derive(Subcommand)]
pub enum Command {
    /// Plans the scene's task with both arms (handovers where needed) and prints a summary;
    /// exits 0 only for a certified plan.
    Plan(plan::PlanArgs),
    /// Writes the viewer page of a plan JSON file: one self-contained HTML file that draws
    /// the scene in 3D and plays the plan.
    View(view::ViewArgs),
    /// Runs the paper's experiment (5 goal pitches × 8 start rolls × constrained and
    /// unconstrained) and prints its tables beside the paper's.
    Paper(paper::PaperArgs),
    /// Plans random constrained tasks and re-checks every returned plan with an independent
    /// oracle; prints the region the tasks are drawn from, the failures by cause, the time per
    /// task, `handovers: H of P plans`, and last `plans: P/N, violations: V`. Exits 1 on any
    /// violation.
    Soak(soak::SoakArgs),
    /// Checks a new set-up without planning: collisions at home, each arm's reach of the
    /// tool's start and goal, the gripper against the tool, the grasps that survive, and the
    /// likely fix of each problem. Exits 0 when ready, 1 on problems, 2 when the scene cannot
    /// load.
    Check(check::CheckArgs),
    /// Lists the OMPL planners tetherplan can use, with their parameters.
    Planners,
    /// Benchmarks planner configurations: the tasks' transit and transfer motions through
    /// OMPL's Benchmark (OMPL logs), and the whole regrasp planner (CSV, JSON, table, plots);
    /// `bench mbm PROBLEMS.json`: the Panda MotionBenchMaker suite.
    Bench(bench::BenchArgs),
}

/// Runs the command of `cli`; its exit code (an error exits 2, see `main`).
pub fn run(cli: Cli) -> Result<ExitCode> {
    match cli.command {
        Command::Plan(args) => plan::run(args),
        Command::View(args) => view::run(args),
        Command::Paper(args) => paper::run(args),
        Command::Soak(args) => soak::run(args),
        Command::Check(args) => Ok(check::run(args)),
        Command::Planners => planners::run(),
        Command::Bench(args) => bench::run(args),
    }
}

/// Parses a cost model's name for clap (`--costs`); the message lists every name.
fn parse_cost_model(
    name: &str,
) -> std::result::Result<tetherplan::regrasp::graph::CostModel, String> {
    tetherplan::regrasp::graph::CostModel::from_name(name).ok_or_else(|| {
        format!(
            "unknown cost model `{name}` (expected one of {})",
            tetherplan::regrasp::graph::CostModel::names()
        )
    })
}

/// Loads a scene file, with the number of sampled grasps overridden when given.
fn load(path: &Path, sampled_grasps: Option<usize>) -> Result<Scene> {
    let mut config = tetherplan::scene::load_scene(path)?;
    if let Some(count) = sampled_grasps {
        config.task.sampled_grasps = Some(count);
    }
    Ok(Scene::from_config(config)?)
}

/// Writes one plot as `DIR/NAME.png` and `DIR/NAME.svg`.
fn plot_both(dir: &Path, name: &str, plot: impl Fn(&Path) -> tetherplan::Result<()>) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| tetherplan::Error::io(dir, e))?;
    for extension in ["png", "svg"] {
        plot(&dir.join(format!("{name}.{extension}")))?;
    }
    Ok(())
}

/// The names of the scene's arms.
fn arm_names(scene: &Scene) -> Vec<&str> {
    scene.world.groups().iter().map(|g| g.name()).collect()
}
