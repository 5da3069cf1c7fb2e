//! Plans the bundled paper scene from Rust and prints what happened.
//!
//! `cargo run --release --example plan_paper`

use std::path::Path;
use tetherplan::scene::Scene;
use tetherplan::task::single_arm;
use tetherplan_cli::report::summary::plan_summary;

fn main() -> tetherplan::Result<()> {
    let scene = Scene::load(Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/scenes/paper.toml"
    )))?;
    for constrained in [true, false] {
        let mut task = scene.task.clone();
        task.constrained = constrained;
        let plan = single_arm::plan(&scene.world, &task, &scene.settings)?;
        print!("{}", plan_summary(&plan));
        if let Some(transfer) = plan
            .segments
            .iter()
            .find(|s| s.certificate.max_theta_deg > 0.0)
        {
            let peak = transfer
                .torques
                .iter()
                .flatten()
                .fold(0.0f64, |m, t| m.max(t.abs()));
            println!("peak cable-induced joint torque while carrying: {peak:.3} N·m\n");
        }
    }
    Ok(())
}
