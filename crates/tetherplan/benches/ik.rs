//! IK benchmarks: all-branch closed-form UR3 IK and one numeric solve.

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{Translation3, Unit};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::{FRAC_PI_2, PI};
use std::hint::black_box;
use tetherplan::math::{Iso3, UnitQuat, Vec3};
use tetherplan::robot::ik::{IkSolutions, NumericIk, NumericIkSettings, UrIk};
use tetherplan::robot::{Chain, Joint, JointKind, Link, Robot};

/// Tz(d) · Tx(a) · Rx(α).
fn dh_origin(d: f64, a: f64, alpha: f64) -> Iso3 {
    Iso3::from_parts(Translation3::new(0.0, 0.0, d), UnitQuat::identity())
        * Iso3::from_parts(
            Translation3::new(a, 0.0, 0.0),
            UnitQuat::from_axis_angle(&Vec3::x_axis(), alpha),
        )
}

/// The UR3 (official DH values) on a tilted mount, with a 0.2 m tool: chain `world` → `tool`.
fn ur3_chain() -> Chain {
    let d = [0.1519, 0.0, 0.0, 0.11235, 0.08535, 0.0819];
    let a = [0.0, -0.24365, -0.21325, 0.0, 0.0, 0.0];
    let alpha = [FRAC_PI_2, 0.0, 0.0, FRAC_PI_2, -FRAC_PI_2, 0.0];
    let names = ["world", "base", "l1", "l2", "l3", "l4", "l5", "l6", "tool"];
    let links = names
        .iter()
        .map(|n| Link {
            name: n.to_string(),
            parent_joint: None,
            collision: vec![],
        })
        .collect();
    let mount = Iso3::from_parts(
        Translation3::new(0.0, 0.2585, 1.6105),
        UnitQuat::from_axis_angle(&Vec3::x_axis(), -3.0 * PI / 4.0),
    );
    let joint = |i: usize, origin: Iso3, kind: JointKind| Joint {
        name: format!("j{i}"),
        kind,
        parent_link: i,
        child_link: i + 1,
        origin,
        axis: Unit::new_normalize(Vec3::z()),
        lower: -2.0 * PI,
        upper: 2.0 * PI,
        max_velocity: 1.0,
        max_effort: 1.0,
        dof_index: None,
    };
    let mut joints = vec![
        joint(0, mount, JointKind::Fixed),
        joint(1, Iso3::identity(), JointKind::Revolute),
    ];
    for i in 0..5 {
        joints.push(joint(
            i + 2,
            dh_origin(d[i], a[i], alpha[i]),
            JointKind::Revolute,
        ));
    }
    joints.push(joint(7, dh_origin(d[5] + 0.2, 0.0, 0.0), JointKind::Fixed));
    let robot = Robot::new("ur3", links, joints).expect("bench robot is valid");
    Chain::new(&robot, "arm", "world", "tool").expect("bench chain is valid")
}

fn random_q(rng: &mut ChaCha8Rng) -> [f64; 6] {
    std::array::from_fn(|_| rng.random_range(-PI..PI))
}

fn bench_ik(c: &mut Criterion) {
    let chain = ur3_chain();
    let ik = UrIk::new(&chain).expect("UR3 chain is UR-like");
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let poses: Vec<Iso3> = (0..256).map(|_| chain.fk(&random_q(&mut rng))).collect();
    let mut out = IkSolutions::new();
    let mut i = 0;
    c.bench_function("ur3_ik_all_branches", |b| {
        b.iter(|| {
            i = (i + 1) % poses.len();
            ik.solve_into(black_box(&poses[i]), &[0.0; 6], &mut out);
            out.len()
        })
    });

    let numeric =
        NumericIk::new(&chain, NumericIkSettings::default()).expect("default settings are valid");
    let target = chain.fk(&[0.4, -1.2, 1.1, -0.6, 0.9, 0.3]);
    let seed = [0.2, -1.0, 0.8, -0.4, 0.6, 0.0];
    c.bench_function("ur3_numeric_ik_one_solve", |b| {
        b.iter(|| numeric.solve(black_box(&target), &seed))
    });
}

criterion_group!(benches, bench_ik);
criterion_main!(benches);
