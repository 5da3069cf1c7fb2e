//! Which arm can pick the tool at the start and place it at the goal, for every row (start
//! roll) and column (goal pitch) of the paper experiment on a layout
//! ([`tetherplan_cli::experiment::reach`]): the rule that fixed
//! `assets/scenes/paper_handover.toml` (only the right arm picks, only the left arm places).
//!
//! `cargo run --release --example layout_reach -- assets/scenes/paper_handover.toml`

use std::path::PathBuf;
use std::process::ExitCode;
use tetherplan::scene::Scene;
use tetherplan_cli::experiment::reach::reach;

fn main() -> ExitCode {
    let Some(path) = std::env::args().nth(1).map(PathBuf::from) else {
        eprintln!("usage: layout_reach SCENE.toml");
        return ExitCode::from(2);
    };
    let result = Scene::load(&path).and_then(|scene| {
        let reach = reach(&scene)?;
        Ok(format!(
            "{} ({} grasps)\n{}",
            path.display(),
            scene.task.grasps.len(),
            reach.render()
        ))
    });
    match result {
        Ok(text) => {
            print!("{text}");
            ExitCode::SUCCESS
        }
        Err(err) => {
            eprintln!("error: {err}");
            ExitCode::from(2)
        }
    }
}
