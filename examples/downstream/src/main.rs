//! An application built on the tetherplan core crate alone: plans the bundled paper scene,
//! both arms, handovers where needed, and prints each certified segment.
//!
//! `cargo run --release -p downstream`

use std::path::Path;
use std::process::ExitCode;

fn main() -> ExitCode {
    let scene = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/scenes/paper.toml"
    ));
    match downstream::plan_scene(scene) {
        Ok(plan) => {
            for (i, segment) in plan.segments.iter().enumerate() {
                println!(
                    "{i}: {}, {} waypoints, certified: {}",
                    segment.name,
                    segment.waypoints.len(),
                    segment.certificate.certified
                );
            }
            if plan.certified {
                ExitCode::SUCCESS
            } else {
                ExitCode::FAILURE
            }
        }
        Err(err) => {
            eprintln!("error: {err}");
            ExitCode::from(2)
        }
    }
}
