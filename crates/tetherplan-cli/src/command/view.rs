//! `tetherplan view PLAN`: the viewer page of a plan JSON file.

use crate::error::Result;
use crate::report::{read_plan_json, viewer};
use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;
use tetherplan::scene::Scene;

/// The arguments of `tetherplan view`.
#[derive(Args)]
pub struct ViewArgs {
    /// The plan (from `tetherplan plan --out`).
    pub plan: PathBuf,
    /// The scene the plan was made in.
    #[arg(long, default_value = "assets/scenes/paper.toml")]
    pub scene: PathBuf,
    /// The HTML file to write.
    #[arg(short, long, default_value = "plan.html")]
    pub out: PathBuf,
}

/// Writes the page.
pub fn run(args: ViewArgs) -> Result<ExitCode> {
    let world = Scene::load(&args.scene)?.world;
    let title = format!("{} in {}", args.plan.display(), args.scene.display());
    viewer::write_plan_page(&world, &read_plan_json(&args.plan)?, &title, &args.out)?;
    println!("viewer written to {}", args.out.display());
    Ok(ExitCode::SUCCESS)
}
