//! An application built on the tetherplan core crate alone: builds the dual-arm UR3 world in
//! code, plans the tool's move with both arms (handovers where needed), prints each certified
//! segment and writes the timed trajectory as CSV (`trajectory.csv`, every 10 ms).
//!
//! `cargo run --release -p downstream`

use std::path::Path;
use std::process::ExitCode;
use tetherplan::trajectory::Trajectory;

fn run() -> tetherplan::Result<bool> {
    let urdf = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/robots/ur3_dual.urdf"
    ));
    let world = downstream::world(urdf)?;
    let plan = downstream::plan(&world)?;
    for (i, segment) in plan.segments.iter().enumerate() {
        println!(
            "{i}: {}, {} waypoints, {:.2} s, certified: {}",
            segment.name,
            segment.waypoints.len(),
            segment.times.last().copied().unwrap_or(0.0),
            segment.certificate.certified
        );
    }
    let out = Path::new("trajectory.csv");
    std::fs::write(out, Trajectory::of(&plan, 0.01)?.to_csv())
        .map_err(|e| tetherplan::Error::io(out, e))?;
    println!("trajectory written to {}", out.display());
    Ok(plan.certified())
}

fn main() -> ExitCode {
    match run() {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        Err(err) => {
            eprintln!("error: {err}");
            ExitCode::from(2)
        }
    }
}
