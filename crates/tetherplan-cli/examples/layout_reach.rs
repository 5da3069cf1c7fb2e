//! Which arm can pick the tool at the start and place it at the goal, for every row (start
//! roll) and column (goal pitch) of the paper experiment on a layout: the rule that fixes
//! `assets/scenes/paper_handover.toml` (only the right arm picks, only the left arm places).
//!
//! An arm "can pick" a start when a node (arm, grasp, start) of the regrasp graph is valid:
//! some grasp has an IK branch reached by a valid straight approach; it "can place" at the
//! goal when some grasp holds the tool there validly and retreats straight. The test uses no
//! motion planning.
//!
//! `cargo run --release --example layout_reach -- assets/scenes/paper_handover.toml`

use std::path::PathBuf;
use std::process::ExitCode;
use tetherplan::regrasp::graph::Place;
use tetherplan::regrasp::handover::HandoverSettings;
use tetherplan::regrasp::{build_graph, RegraspSettings};
use tetherplan::scene::Scene;
use tetherplan_cli::experiment::{cell_task, GOAL_PITCHES_DEG, START_ROLLS_DEG};

fn main() -> ExitCode {
    let Some(path) = std::env::args().nth(1).map(PathBuf::from) else {
        eprintln!("usage: layout_reach SCENE.toml");
        return ExitCode::from(2);
    };
    match report(&path) {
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

/// The arms (names) with a valid node at `place` of the cell's graph.
fn arms_at(scene: &Scene, roll: f64, pitch: f64, place: Place) -> tetherplan::Result<Vec<String>> {
    let task = cell_task(scene, true, roll, pitch);
    let settings = RegraspSettings {
        handover: HandoverSettings {
            positions: Vec::new(),
            orientations_rpy_deg: Vec::new(),
        },
        ..RegraspSettings::default()
    };
    let graph = build_graph(&scene.world, &task, &scene.settings, &settings)?;
    let mut arms: Vec<String> = graph
        .graph
        .nodes
        .iter()
        .filter(|n| n.place == place)
        .map(|n| scene.world.groups[n.arm].name.clone())
        .collect();
    arms.dedup();
    Ok(arms)
}

fn report(path: &std::path::Path) -> tetherplan::Result<String> {
    let scene = Scene::load(path)?;
    let mut out = format!("{} ({} grasps)\n", path.display(), scene.task.grasps.len());
    out.push_str("start roll: arms that can pick\n");
    for roll in START_ROLLS_DEG {
        let arms = arms_at(&scene, roll, 0.0, Place::Start)?;
        out.push_str(&format!("  {roll:>4}°: {}\n", arms.join(", ")));
    }
    out.push_str("goal pitch: arms that can place\n");
    for pitch in GOAL_PITCHES_DEG {
        let arms = arms_at(&scene, 0.0, pitch, Place::Goal)?;
        out.push_str(&format!("  {pitch:>4}°: {}\n", arms.join(", ")));
    }
    Ok(out)
}
