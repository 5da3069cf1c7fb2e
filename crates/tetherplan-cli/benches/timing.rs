//! Time parameterization of the paper scene's plans: every segment of the regrasp task's
//! plan and of the single-arm task's plan timed again along the curve it runs (its certified
//! path with the blends the certifier proved, [`Segment::curve`]) by TOPP-RA
//! ([`time_curve`]). The motion each timing gives is printed beside its cost.
//!
//! The timing before issue 18 (a trapezoid per straight stretch of the path, stopping
//! wherever it turns) is not kept as code: its figures are meant to be the criterion baseline
//! `before`, saved by running these benchmark names on that timing (at the commit before
//! issue 18's merge, with `time_path(&segment.waypoints, limits, 0.0)` in place of
//! `time_curve`) with `-- --save-baseline before`, and compared with
//! `cargo bench -p tetherplan-cli --bench timing -- --baseline before`.

mod support;

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use std::time::Duration;
use tetherplan::motion::timing::time_curve;
use tetherplan::plan::{Plan, Segment};
use tetherplan::regrasp::{self, RegraspSettings};
use tetherplan::task::single_arm;

fn bench_timing(c: &mut Criterion) {
    let scene = support::paper_scene();
    let (world, task) = (&scene.world, &scene.task);
    let plans: [(&str, Plan); 2] = [
        (
            "regrasp task",
            regrasp::plan(world, task, &scene.settings, &RegraspSettings::default())
                .expect("the paper task plans"),
        ),
        (
            "single-arm task",
            single_arm::plan(world, task, &scene.settings).expect("the single-arm task plans"),
        ),
    ];
    let limits = world.joint_limits();
    let time = |s: &Segment| time_curve(&s.curve(), limits, 0.0);
    for (name, plan) in &plans {
        let durations: Vec<String> = plan
            .segments
            .iter()
            .map(|s| {
                let timed = time(s);
                format!("{:.3}", timed.times.last().copied().unwrap_or(0.0))
            })
            .collect();
        println!(
            "{name}: {:.3} s of motion; segments (s): {}",
            plan.duration(),
            durations.join(", ")
        );
        c.bench_function(&format!("timing, {name} (paper scene)"), |b| {
            b.iter(|| {
                for s in &plan.segments {
                    black_box(time(black_box(s)));
                }
            })
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(20)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    targets = bench_timing
}
criterion_main!(benches);
