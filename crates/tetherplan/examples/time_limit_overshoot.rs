//! Measures how far planning overruns its time limit with a slow state validity checker
//! (10 ms per check) on a query that cannot be solved, so that every run searches until the
//! limit: the median and largest overshoot over 20 runs per planner.
//!
//! `cargo run --release --example time_limit_overshoot`

use std::time::{Duration, Instant};
use tetherplan::motion::ompl::{plan, MotionQuery, PlannerSettings};

/// Runs per planner.
const RUNS: usize = 20;
/// The time limit (s).
const LIMIT_S: f64 = 0.5;
/// What one check costs.
const CHECK: Duration = Duration::from_millis(10);

fn main() -> tetherplan::Result<()> {
    // A wall across the unit square between the start and the goal.
    let slow_wall = |q: &[f64]| {
        std::thread::sleep(CHECK);
        !(0.45..=0.55).contains(&q[0])
    };
    let goals = vec![vec![0.9, 0.5]];
    let query = MotionQuery {
        lower: &[0.0, 0.0],
        upper: &[1.0, 1.0],
        start: &[0.1, 0.5],
        goals: &goals,
    };
    println!(
        "time limit {LIMIT_S} s, {} ms per check, {RUNS} runs each",
        CHECK.as_millis()
    );
    for (planner, stop_at_first_solution) in
        [("RRTConnect", true), ("PRM", true), ("RRTstar", false)]
    {
        let settings = PlannerSettings {
            planner: planner.to_string(),
            time_limit_s: LIMIT_S,
            stop_at_first_solution,
            ..PlannerSettings::default()
        };
        let mut overshoot_ms: Vec<f64> = Vec::with_capacity(RUNS);
        for _ in 0..RUNS {
            let t0 = Instant::now();
            match plan(&query, &slow_wall, &settings) {
                Err(tetherplan::Error::NoPlan { .. }) => {}
                other => println!("{planner}: unexpected outcome {other:?}"),
            }
            overshoot_ms.push((t0.elapsed().as_secs_f64() - LIMIT_S) * 1e3);
        }
        overshoot_ms.sort_by(f64::total_cmp);
        let median = (overshoot_ms[RUNS / 2 - 1] + overshoot_ms[RUNS / 2]) / 2.0;
        println!(
            "{planner:>10}: overshoot median {median:.1} ms, max {:.1} ms",
            overshoot_ms[RUNS - 1]
        );
    }
    Ok(())
}
