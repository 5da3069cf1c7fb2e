//! `tetherplan soak`: random tasks, every plan re-checked by the oracle
//! ([`crate::experiment::soak`]).

use super::arm_names;
use crate::error::Result;
use crate::experiment::soak::{soak, Region, RegionChoice};
use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;
use tetherplan::scene::Scene;

/// The arguments of `tetherplan soak`.
#[derive(Args)]
pub struct SoakArgs {
    /// The scene whose robot, tool and balancer the tasks use.
    #[arg(long, default_value = "assets/scenes/paper.toml")]
    pub scene: PathBuf,
    /// Number of random tasks.
    #[arg(long, default_value_t = 100)]
    pub tasks: usize,
    /// Seed of the random tasks (task i uses seed + i).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Where the tasks' starts and goals are drawn: `paper` (the paper's goal box), `reach`
    /// (where the scene's arms hold the tool), or `auto` (`paper` on the paper's robot, else
    /// `reach`).
    #[arg(long, value_enum, default_value_t = RegionChoice::Auto)]
    pub region: RegionChoice,
}

/// Prints the region and the soak's report; exits 1 on any violation.
pub fn run(args: SoakArgs) -> Result<ExitCode> {
    let scene = Scene::load(&args.scene)?;
    let region = Region::for_scene(&scene, args.region)?;
    println!("{}", region.describe(&arm_names(&scene)));
    let counts = soak(&scene, &region, args.tasks, args.seed)?;
    print!("{}", counts.report());
    Ok(if counts.violations == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
