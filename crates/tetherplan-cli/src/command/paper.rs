//! `tetherplan paper`: the paper's experiment on one or more layouts, its tables, files,
//! plots and pages.

use super::{arm_names, load, parse_cost_model, plot_both};
use crate::error::{CliError, Result};
use crate::experiment::{self, table};
use crate::report::{plots, viewer};
use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;
use tetherplan::plan::Plan;
use tetherplan::regrasp::graph::CostModel;

/// The arguments of `tetherplan paper`.
#[derive(Args)]
pub struct PaperArgs {
    /// The layout: a scene whose start, goal, grasps and settings the experiment varies;
    /// repeat for several layouts (`--scene assets/scenes/paper.toml --scene
    /// assets/scenes/paper_handover.toml`).
    #[arg(long = "scene", default_value = "assets/scenes/paper.toml")]
    pub scenes: Vec<PathBuf>,
    /// The regrasp graph's edge-cost models, comma separated: `tetherplan` (handovers
    /// cost more, transfers more the more the tool turns), `wan` (Wan et al.'s: every
    /// edge 1, ties shuffled by the scene's planner seed) and `torque` (tetherplan's, plus
    /// the cable-induced torque and the θ margin where the tool is held) [default: each
    /// scene's `[regrasp] costs`].
    #[arg(long, value_delimiter = ',', value_parser = parse_cost_model)]
    pub costs: Vec<CostModel>,
    /// Write `experiment.csv` and `experiment.json` (with the plans) into this folder.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Override the scene's number of sampled grasps (`task.sampled_grasps`).
    #[arg(long)]
    pub sampled_grasps: Option<usize>,
    /// Write here `experiment.png`/`.svg` (one `experiment_LAYOUT_COSTS` per run when
    /// there are several), and `theta` and `torques` of the task whose two modes differ
    /// most (see the README).
    #[arg(long)]
    pub plots: Option<PathBuf>,
    /// Write the experiment's pages here: `index.html` with the two tables, each cell
    /// linking to the viewer page of its task (one folder `LAYOUT_COSTS` per run when
    /// there are several).
    #[arg(long)]
    pub html: Option<PathBuf>,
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
            c.plan.as_ref().filter(|p| p.certified()),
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

/// Runs the experiment on every layout and cost model, prints the tables, and writes what
/// was asked.
pub fn run(args: PaperArgs) -> Result<ExitCode> {
    let mut layouts = Vec::new();
    for path in &args.scenes {
        let name = path.file_stem().map_or_else(
            || path.display().to_string(),
            |s| s.to_string_lossy().into_owned(),
        );
        layouts.push((name, load(path, args.sampled_grasps)?));
    }
    let mut cells = Vec::new();
    for (layout, scene) in &layouts {
        let models = if args.costs.is_empty() {
            vec![scene.config.regrasp.costs]
        } else {
            args.costs.clone()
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
        return Err(CliError::argument("--scene", "no scene given"));
    };
    let arms = arm_names(first_scene);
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
    if let Some(dir) = args.out {
        std::fs::create_dir_all(&dir).map_err(|e| tetherplan::Error::io(&dir, e))?;
        table::write_csv(&cells, &arms, &dir.join("experiment.csv"))?;
        let json = dir.join("experiment.json");
        let text = serde_json::to_string(&cells)
            .map_err(|e| tetherplan::Error::io(&json, std::io::Error::other(e.to_string())))?;
        std::fs::write(&json, text).map_err(|e| tetherplan::Error::io(&json, e))?;
        println!("results written to {}", dir.display());
    }
    if let Some(dir) = args.plots {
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
                let threshold = first_scene.world.tether().threshold.to_degrees();
                plot_both(&dir, "theta", |path| {
                    plots::theta_comparison_plot(constrained, unconstrained, threshold, path)
                })?;
                plot_both(&dir, "torques", |path| {
                    plots::torque_plot(constrained, unconstrained, &arms, path)
                })?;
            }
            None => eprintln!("no θ or torque plot: no task has a plan in both modes"),
        }
        println!("plots written to {}", dir.display());
    }
    if let Some(dir) = args.html {
        for run in &runs {
            let Some((_, scene)) = layouts.iter().find(|(name, _)| *name == run[0].layout) else {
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
