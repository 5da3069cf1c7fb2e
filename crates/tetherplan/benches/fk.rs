//! Forward kinematics of the bundled dual-arm UR3: one arm chain, and every link pose.

use criterion::{criterion_group, criterion_main, Criterion};
use std::f64::consts::PI;
use std::hint::black_box;
use std::path::Path;
use tetherplan::math::Iso3;
use tetherplan::robot::urdf::load_urdf;
use tetherplan::robot::Chain;

fn fk(c: &mut Criterion) {
    let path = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
        .join("assets/robots/ur3_dual.urdf");
    let robot = match load_urdf(&path) {
        Ok(robot) => robot,
        Err(e) => panic!("{e}"),
    };
    let arm = match Chain::new(&robot, "left_arm", "left_base_link", "left_flange") {
        Ok(arm) => arm,
        Err(e) => panic!("{e}"),
    };
    // The paper's home of the left arm.
    let q = [
        PI / 12.0,
        -PI / 3.0,
        -2.0 * PI / 3.0,
        -PI,
        -2.0 * PI / 3.0,
        0.0,
    ];
    c.bench_function("ur3_chain_fk", |b| b.iter(|| arm.fk(black_box(&q))));
    let q_all: Vec<f64> = (0..robot.dof()).map(|i| 0.1 * i as f64 - 0.5).collect();
    let mut poses = vec![Iso3::identity(); robot.links().len()];
    c.bench_function("ur3_dual_link_poses", |b| {
        b.iter(|| robot.link_poses(black_box(&q_all), &Iso3::identity(), black_box(&mut poses)))
    });
}

criterion_group!(benches, fk);
criterion_main!(benches);
