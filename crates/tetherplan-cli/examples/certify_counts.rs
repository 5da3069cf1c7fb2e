//! The certifier's work on finished plans, for callgrind (whose instruction counts the
//! machine's load does not move) and for comparing two builds' certificates.
//!
//! `make FILE [SEEDS]` plans every bundled scene (those of the fetched robots when
//! `scripts/fetch-robots.sh` has fetched them) with planner seeds `0..SEEDS` (default 6) and
//! writes the plans to `FILE`. `run FILE [ROUNDS]` certifies each plan's motions again
//! (`certify_sequence`, the scene's settings) `ROUNDS` times (default 1) and prints the states
//! checked, the median time of a round and a hash of the certificates (verdict, failure,
//! largest θ and states checked of every segment): two builds that give the same hash on the
//! same file certify alike. Count only the certificates:
//!
//! ```text
//! cargo build --release -p tetherplan-cli --example certify_counts
//! target/release/examples/certify_counts make /tmp/plans.json
//! valgrind --tool=callgrind --collect-atstart=no --toggle-collect='certify_counts::certify_all' \
//!     target/release/examples/certify_counts run /tmp/plans.json
//! callgrind_annotate callgrind.out.<pid> | grep 'PROGRAM TOTALS'
//! ```

use std::collections::hash_map::DefaultHasher;
use std::hash::{Hash, Hasher};
use std::path::{Path, PathBuf};
use std::time::Instant;
use tetherplan::motion::certify::certify_sequence;
use tetherplan::plan::Plan;
use tetherplan::regrasp;
use tetherplan::scene::Scene;

/// The bundled scenes, from this crate's folder.
const SCENES: [&str; 5] = [
    "paper.toml",
    "paper_handover.toml",
    "baxter.toml",
    "baxter_handover.toml",
    "dual_panda.toml",
];

fn scene_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../assets/scenes")
        .join(name)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let number = |i: usize, default: u64| -> Result<u64, Box<dyn std::error::Error>> {
        Ok(args
            .get(i)
            .map(|n| n.parse())
            .transpose()?
            .unwrap_or(default))
    };
    match (args.first().map(String::as_str), args.get(1)) {
        (Some("make"), Some(file)) => make(file, number(2, 6)?),
        (Some("run"), Some(file)) => run(file, number(2, 1)?.max(1) as usize),
        _ => Err("usage: certify_counts make FILE [SEEDS] | run FILE [ROUNDS]".into()),
    }
}

/// Plans every scene that loads with planner seeds `0..seeds` and writes the plans to `file`.
fn make(file: &str, seeds: u64) -> Result<(), Box<dyn std::error::Error>> {
    let mut plans: Vec<(String, Plan)> = Vec::new();
    for name in SCENES {
        let Ok(scene) = Scene::load(&scene_path(name)) else {
            eprintln!("{name} skipped: it does not load (are the robots fetched?)");
            continue;
        };
        let regrasp = scene.regrasp_settings()?;
        for seed in 0..seeds {
            let mut settings = scene.settings.clone();
            settings.planner.seed = seed;
            match regrasp::plan(&scene.world, &scene.task, &settings, &regrasp) {
                Ok(plan) => plans.push((name.to_string(), plan)),
                Err(e) => eprintln!("{name}, seed {seed}: no plan ({e})"),
            }
        }
    }
    std::fs::write(file, serde_json::to_string(&plans)?)?;
    println!("{} plans written to {file}", plans.len());
    Ok(())
}

/// Certifies the plans of `file` `rounds` times.
fn run(file: &str, rounds: usize) -> Result<(), Box<dyn std::error::Error>> {
    let plans: Vec<(String, Plan)> = serde_json::from_str(&std::fs::read_to_string(file)?)?;
    let mut items = Vec::new();
    for (name, plan) in plans {
        items.push((Scene::load(&scene_path(&name))?, plan));
    }
    let mut times = Vec::new();
    let mut outcome = (0, 0);
    for _ in 0..rounds {
        let started = Instant::now();
        outcome = certify_all(&items);
        times.push(started.elapsed().as_secs_f64());
    }
    times.sort_by(f64::total_cmp);
    println!(
        "{} plans, {} states checked, median {:.4} s a round, certificates {:016x}",
        items.len(),
        outcome.0,
        times[times.len() / 2],
        outcome.1
    );
    Ok(())
}

/// Certifies every plan's motions in its scene: the states checked, and a hash of the
/// certificates.
#[inline(never)]
fn certify_all(items: &[(Scene, Plan)]) -> (usize, u64) {
    let mut states = 0;
    let mut hasher = DefaultHasher::new();
    for (scene, plan) in items {
        for c in certify_sequence(&scene.world, &plan.motions(), &scene.settings.certify) {
            states += c.states_checked;
            format!(
                "{} {:?} {} {}",
                c.certified,
                c.failure,
                c.max_theta_deg.to_bits(),
                c.states_checked
            )
            .hash(&mut hasher);
        }
    }
    (states, hasher.finish())
}
