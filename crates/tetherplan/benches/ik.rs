//! IK benchmarks: all-branch closed-form UR3 IK and one numeric solve; numeric IK on the
//! Panda (7-DOF) from `example-robot-data`, when `scripts/fetch-robots.sh` has fetched it:
//! the branches of reachable poses from the home seed, as the planner asks for them.

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{Translation3, Unit};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::{FRAC_PI_2, PI};
use std::hint::black_box;
use tetherplan::math::{Iso3, UnitQuat, Vec3};
use tetherplan::robot::ik::{self, IkKind, IkSolutions, NumericIk, NumericIkSettings, UrIk};
use tetherplan::robot::urdf::load_urdf;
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

/// The Panda's arm (`panda_link0` to `panda_hand`), if fetched.
fn panda_chain() -> Option<Chain> {
    let urdf = std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/robots/fetched/example-robot-data/robots/panda_description/urdf/panda.urdf"
    ));
    if !urdf.is_file() {
        eprintln!(
            "skipping the Panda benches: {} is missing (run scripts/fetch-robots.sh)",
            urdf.display()
        );
        return None;
    }
    let robot = load_urdf(urdf).expect("panda.urdf loads");
    Some(Chain::new(&robot, "arm", "panda_link0", "panda_hand").expect("the Panda's arm"))
}

fn bench_panda(c: &mut Criterion) {
    let Some(chain) = panda_chain() else { return };
    let ik = ik::for_chain(&chain, IkKind::Numeric).expect("numeric IK");
    let home: Vec<f64> = [0.0, -45.0, 0.0, -135.0, 0.0, 90.0, 45.0]
        .iter()
        .map(|d: &f64| d.to_radians())
        .collect();
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let poses: Vec<Iso3> = (0..256)
        .map(|_| {
            let q: Vec<f64> = (0..7)
                .map(|i| rng.random_range(chain.lower()[i]..chain.upper()[i]))
                .collect();
            chain.fk(&q)
        })
        .collect();
    let mut i = 0;
    c.bench_function("panda_numeric_ik_branches", |b| {
        b.iter(|| {
            i = (i + 1) % poses.len();
            ik.solve_all(black_box(&poses[i]), &home).map(|s| s.len())
        })
    });
    let mut i = 0;
    c.bench_function("panda_numeric_ik_nearest", |b| {
        b.iter(|| {
            i = (i + 1) % poses.len();
            ik.solve_nearest(black_box(&poses[i]), &home)
        })
    });
}

criterion_group!(benches, bench_ik, bench_panda);
criterion_main!(benches);
