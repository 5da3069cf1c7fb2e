//! `tetherplan plan SCENE`: plans the scene's task and prints its summary; writes the plan,
//! its trajectory, its viewer page and its plots on request.

use super::{arm_names, load, parse_cost_model, plot_both};
use crate::error::{CliError, Result};
use crate::report::{plots, summary::plan_summary, viewer, write_plan_json};
use clap::{Args, ValueEnum};
use std::path::PathBuf;
use std::process::ExitCode;
use tetherplan::regrasp;
use tetherplan::regrasp::handover::Orientations;
use tetherplan::task::single_arm;

/// The arguments of `tetherplan plan`.
#[derive(Args)]
pub struct PlanArgs {
    /// The scene file (TOML).
    pub scene: PathBuf,
    /// Write the plan as JSON here.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Plan with this arm alone (no handover).
    #[arg(long)]
    pub arm: Option<String>,
    /// Plan with the scene's `task.arm` alone (no handover).
    #[arg(long)]
    pub single_arm: bool,
    /// Override the scene's mode.
    #[arg(long, value_enum)]
    pub mode: Option<Mode>,
    /// Override the scene's OMPL planner.
    #[arg(long)]
    pub planner: Option<String>,
    /// Override the scene's seed.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Override the scene's edge-cost model of the regrasp graph (`regrasp.costs`):
    /// `tetherplan`, `wan` or `torque` (see `tetherplan paper --help`).
    #[arg(long, value_parser = parse_cost_model)]
    pub costs: Option<tetherplan::regrasp::graph::CostModel>,
    /// Override the scene's number of sampled grasps (`task.sampled_grasps`).
    #[arg(long)]
    pub sampled_grasps: Option<usize>,
    /// Override the scene's handover positions (`handover.positions`): world x,y,z in
    /// metres, positions separated by `;`, e.g. `0.4,0,1.3;0.4,0,1.4`.
    #[arg(long)]
    pub handover_positions: Option<String>,
    /// Override the scene's handover orientations with Wan's icosphere spun this many
    /// times about the tool's axis (`handover.spins`; 8: 336 orientations), at least 1.
    #[arg(long)]
    pub handover_spins: Option<usize>,
    /// Write `theta.png`/`.svg` here, and for a constrained plan `torques.png`/`.svg`
    /// beside the unconstrained plan of the same task.
    #[arg(long)]
    pub plots: Option<PathBuf>,
    /// Write the plan's viewer page (one self-contained HTML file) here.
    #[arg(long)]
    pub html: Option<PathBuf>,
    /// Write the timed trajectory (positions and velocities sampled every
    /// --trajectory-period s) here: JSON for a `.json` file, else CSV.
    #[arg(long)]
    pub trajectory: Option<PathBuf>,
    /// The trajectory's sampling period (s).
    #[arg(long, default_value_t = 0.01)]
    pub trajectory_period: f64,
}

/// The tether constraints on or off.
#[derive(Clone, Copy, ValueEnum)]
pub enum Mode {
    /// θ within the threshold, the cable an obstacle.
    Constrained,
    /// Neither: the baseline.
    Unconstrained,
}

/// Handover positions written `x,y,z;x,y,z;…` (metres).
fn parse_positions(text: &str) -> Result<Vec<[f64; 3]>> {
    const FLAG: &str = "--handover-positions";
    text.split(';')
        .map(|p| {
            let values: Vec<f64> = p
                .split(',')
                .map(|v| v.trim().parse::<f64>())
                .collect::<std::result::Result<_, _>>()
                .map_err(|e| CliError::argument(FLAG, format!("`{p}`: {e}")))?;
            match values.as_slice() {
                [x, y, z] if values.iter().all(|v| v.is_finite()) => Ok([*x, *y, *z]),
                _ => Err(CliError::argument(
                    FLAG,
                    format!("`{p}` is not three finite numbers x,y,z"),
                )),
            }
        })
        .collect()
}

/// Plans, prints and writes what was asked; exits 0 for a certified plan, 1 for a plan the
/// certifier refused.
pub fn run(args: PlanArgs) -> Result<ExitCode> {
    let mut scene = load(&args.scene, args.sampled_grasps)?;
    let alone = args.single_arm || args.arm.is_some();
    if let Some(arm) = args.arm {
        scene.task.arm = arm;
    }
    if let Some(mode) = args.mode {
        scene.task.constrained = matches!(mode, Mode::Constrained);
    }
    if let Some(planner) = args.planner {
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
    if let Some(seed) = args.seed {
        scene.settings.planner.seed = seed;
    }
    let mut regrasp_settings = scene.regrasp_settings()?;
    if let Some(model) = args.costs {
        regrasp_settings.costs = model.costs(scene.settings.planner.seed);
    }
    if let Some(positions) = args.handover_positions {
        regrasp_settings.handover.positions = Some(parse_positions(&positions)?);
    }
    match args.handover_spins {
        Some(0) => return Err(CliError::argument("--handover-spins", "must be at least 1")),
        Some(spins) => regrasp_settings.handover.orientations = Orientations::Icosphere { spins },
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
    if let Some(out) = args.out {
        write_plan_json(&plan, &out)?;
        println!("plan written to {}", out.display());
    }
    if let Some(path) = args.trajectory {
        let timed = tetherplan::trajectory::Trajectory::of(&plan, args.trajectory_period)?;
        let text = if path.extension().is_some_and(|e| e == "json") {
            timed.to_json()?
        } else {
            timed.to_csv()
        };
        std::fs::write(&path, text).map_err(|e| tetherplan::Error::io(&path, e))?;
        println!("trajectory written to {}", path.display());
    }
    if let Some(html) = args.html {
        let mode = if plan.constrained {
            "constrained"
        } else {
            "unconstrained"
        };
        let title = format!("{}: {mode} plan", args.scene.display());
        viewer::write_plan_page(&scene.world, &plan, &title, &html)?;
        println!("viewer written to {}", html.display());
    }
    if let Some(dir) = args.plots {
        let threshold = scene.world.tether().threshold.to_degrees();
        plot_both(&dir, "theta", |path| {
            plots::theta_plot(&plan, threshold, path)
        })?;
        if plan.constrained {
            let mut task = scene.task.clone();
            task.constrained = false;
            match plan_task(&task) {
                Ok(baseline) => {
                    let arms = arm_names(&scene);
                    plot_both(&dir, "torques", |path| {
                        plots::torque_plot(&plan, &baseline, &arms, path)
                    })?;
                }
                Err(e) => eprintln!("no torque plot: the unconstrained task: {e}"),
            }
        }
        println!("plots written to {}", dir.display());
    }
    Ok(if plan.certified() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn handover_positions_parse_and_name_the_flag() {
        assert_eq!(
            parse_positions("0.4,0,1.3; 0.4,0,1.4").expect("parses"),
            vec![[0.4, 0.0, 1.3], [0.4, 0.0, 1.4]]
        );
        for bad in ["0.4,0", "0.4,0,x", "0.4,0,inf"] {
            let e = parse_positions(bad).expect_err(bad).to_string();
            assert!(e.starts_with("--handover-positions: `"), "{e}");
        }
    }
}
