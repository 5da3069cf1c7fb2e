//! Inverse kinematics: closed-form UR IK derived from two URDF conventions, joint limits,
//! singularities, rejection of non-UR chains, and numeric IK on 6- and 7-DOF chains.

use nalgebra::{Translation3, Unit};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::{FRAC_PI_2, PI, TAU};
use tetherplan::math::{iso_xyz_rpy, Iso3, UnitQuat, Vec3};
use tetherplan::robot::ik::{self, Ik, IkKind, IkSolutions, NumericIk, NumericIkSettings, UrIk};
use tetherplan::robot::{Chain, Joint, JointKind, Link, Robot};
use tetherplan::Error;

const D: [f64; 6] = [0.1519, 0.0, 0.0, 0.11235, 0.08535, 0.0819];
const A: [f64; 6] = [0.0, -0.24365, -0.21325, 0.0, 0.0, 0.0];
const ALPHA: [f64; 6] = [FRAC_PI_2, 0.0, 0.0, FRAC_PI_2, -FRAC_PI_2, 0.0];
const TOOL: f64 = 0.2;
const WIDE: [(f64, f64); 6] = [(-TAU, TAU); 6];
const LEFT: [(f64, f64); 6] = [
    (-5.0 * PI / 3.0, -PI / 3.0),
    (-PI, 0.0),
    (0.0, PI),
    (PI / 6.0, 7.0 * PI / 6.0),
    (-PI, PI),
    (-PI, PI),
];

/// The paper's left-arm mount: rotx(−3π/4) at (0, 0.2585, 1.6105).
fn left_mount() -> Iso3 {
    iso_xyz_rpy([0.0, 0.2585, 1.6105], [-3.0 * PI / 4.0, 0.0, 0.0])
}

fn translate(x: f64, y: f64, z: f64) -> Iso3 {
    Iso3::from_parts(Translation3::new(x, y, z), UnitQuat::identity())
}

/// Tz(d) · Tx(a) · Rx(α).
fn dh_origin(d: f64, a: f64, alpha: f64) -> Iso3 {
    translate(0.0, 0.0, d) * translate(a, 0.0, 0.0) * iso_xyz_rpy([0.0; 3], [alpha, 0.0, 0.0])
}

/// One joint of a serial robot: joint `i` connects link `i` to link `i + 1`.
struct Spec {
    origin: Iso3,
    axis: Vec3,
    kind: JointKind,
    limits: (f64, f64),
}

fn fixed(origin: Iso3) -> Spec {
    Spec {
        origin,
        axis: Vec3::z(),
        kind: JointKind::Fixed,
        limits: (0.0, 0.0),
    }
}

fn revolute(origin: Iso3, axis: Vec3, limits: (f64, f64)) -> Spec {
    Spec {
        origin,
        axis,
        kind: JointKind::Revolute,
        limits,
    }
}

/// A serial robot from `specs`, and its chain from the first link `world` to the last `tip`.
fn serial_chain(specs: Vec<Spec>) -> Chain {
    let n = specs.len();
    let link = |i: usize| {
        let name = match i {
            0 => "world".to_string(),
            i if i == n => "tip".to_string(),
            i => format!("link{i}"),
        };
        Link {
            name,
            parent_joint: None,
            collision: vec![],
        }
    };
    let joints = specs
        .into_iter()
        .enumerate()
        .map(|(i, s)| Joint {
            name: format!("joint{i}"),
            kind: s.kind,
            parent_link: i,
            child_link: i + 1,
            origin: s.origin,
            axis: Unit::new_normalize(s.axis),
            lower: s.limits.0,
            upper: s.limits.1,
            max_velocity: 1.0,
            max_effort: 1.0,
            dof_index: None,
        })
        .collect();
    let robot = Robot::new("test", (0..=n).map(link).collect(), joints).expect("valid test robot");
    Chain::new(&robot, "arm", "world", "tip").expect("valid test chain")
}

/// UR3 from the official DH table written as URDF joints (axes z), on `mount`, with a tool
/// 0.2 m along the flange z axis.
fn ur3_dh(mount: Iso3, limits: [(f64, f64); 6]) -> Chain {
    let mut specs = vec![
        fixed(mount),
        revolute(Iso3::identity(), Vec3::z(), limits[0]),
    ];
    for i in 0..5 {
        specs.push(revolute(
            dh_origin(D[i], A[i], ALPHA[i]),
            Vec3::z(),
            limits[i + 1],
        ));
    }
    specs.push(fixed(dh_origin(D[5], A[5], ALPHA[5])));
    specs.push(fixed(translate(0.0, 0.0, TOOL)));
    serial_chain(specs)
}

/// The same UR3 in the (older) ur_description convention: y joint axes, pitched frames,
/// shoulder and elbow offsets along the joint axes, the elbow axis reversed to (0, −1, 0),
/// the `ee_link` with x along the flange axis and the tool 0.2 m along that x.
fn ur3_description_style(mount: Iso3) -> Chain {
    let (shoulder_offset, elbow_offset) = (0.1198, -0.0925);
    let wrist_1_length = D[3] - elbow_offset - shoulder_offset;
    let l = (-TAU, TAU);
    serial_chain(vec![
        fixed(iso_xyz_rpy([0.1, -0.05, 0.3], [0.0, 0.0, 0.4])),
        fixed(mount),
        revolute(translate(0.0, 0.0, D[0]), Vec3::z(), l),
        revolute(
            iso_xyz_rpy([0.0, shoulder_offset, 0.0], [0.0, FRAC_PI_2, 0.0]),
            Vec3::y(),
            l,
        ),
        revolute(translate(0.0, elbow_offset, -A[1]), -Vec3::y(), l),
        revolute(
            iso_xyz_rpy([0.0, 0.0, -A[2]], [0.0, FRAC_PI_2, 0.0]),
            Vec3::y(),
            l,
        ),
        revolute(translate(0.0, wrist_1_length, 0.0), Vec3::z(), l),
        revolute(translate(0.0, 0.0, D[4]), Vec3::y(), l),
        fixed(iso_xyz_rpy([0.0, D[5], 0.0], [0.0, 0.0, FRAC_PI_2])),
        fixed(translate(TOOL, 0.0, 0.0)),
    ])
}

/// A 7-DOF arm with the iiwa-like axis pattern z, y, z, y, z, y, z.
fn seven_dof() -> Chain {
    let lim = [2.96, 2.09, 2.96, 2.09, 2.96, 2.09, 3.05];
    let z = [0.0, 0.34, 0.2, 0.2, 0.2, 0.2, 0.126];
    let mut specs: Vec<Spec> = (0..7)
        .map(|i| {
            let axis = if i % 2 == 0 { Vec3::z() } else { Vec3::y() };
            revolute(translate(0.0, 0.0, z[i]), axis, (-lim[i], lim[i]))
        })
        .collect();
    specs.push(fixed(iso_xyz_rpy([0.0, 0.0, 0.1], [0.3, 0.0, 0.0])));
    serial_chain(specs)
}

fn random_q(chain: &Chain, rng: &mut ChaCha8Rng) -> Vec<f64> {
    chain
        .lower()
        .iter()
        .zip(chain.upper())
        .map(|(&lo, &hi)| rng.random_range(lo..=hi))
        .collect()
}

fn q6(q: &[f64]) -> [f64; 6] {
    q.try_into().expect("six joint values")
}

/// Rotation angle between two rotations, accurate near zero.
fn angle_between(a: &UnitQuat, b: &UnitQuat) -> f64 {
    a.angle_to(b)
}

fn pose_error(a: &Iso3, b: &Iso3) -> (f64, f64) {
    (
        (a.translation.vector - b.translation.vector).norm(),
        angle_between(&a.rotation, &b.rotation),
    )
}

fn wrapped(x: f64) -> f64 {
    x.sin().atan2(x.cos())
}

fn same_modulo_2pi(a: &[f64], b: &[f64], tol: f64) -> bool {
    a.iter().zip(b).all(|(x, y)| wrapped(x - y).abs() < tol)
}

/// `true` when `q` is near a singularity of the UR closed form: wrist (sin θ5 ≈ 0), elbow
/// (sin θ3 ≈ 0) or shoulder (wrist centre at distance ≈ |d4| from axis 1).
fn near_singular(ik: &UrIk, q: &[f64; 6]) -> bool {
    let p = ik.params();
    let theta = |i: usize| p.signs[i] * q[i] + p.offsets[i];
    let t06 = p.base.inverse() * ik.fk(q) * p.tip.inverse();
    let wc = t06.translation.vector - t06.rotation * Vec3::z() * p.d6;
    let ratio = p.d4 / wc.x.hypot(wc.y);
    theta(4).sin().abs() < 1e-3
        || theta(2).sin().abs() < 1e-3
        || (1.0 - ratio * ratio).sqrt() < 1e-3
}

#[derive(Debug, Default)]
struct RoundTrip {
    poses: usize,
    solutions: usize,
    singular_skipped: usize,
    original_missing: usize,
    no_solution: usize,
}

/// FK → solve → FK for `n` random in-limit configurations, asserting that every solution
/// reproduces the pose within 1e-9 and is within the limits.
fn round_trip(chain: &Chain, ik: &UrIk, n: usize, seed: u64) -> RoundTrip {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut stats = RoundTrip::default();
    let mut out = IkSolutions::new();
    for _ in 0..n {
        let q = q6(&random_q(chain, &mut rng));
        let target = chain.fk(&q);
        ik.solve_into(&target, &[0.0; 6], &mut out);
        stats.poses += 1;
        stats.solutions += out.len();
        if out.is_empty() {
            stats.no_solution += 1;
        }
        for sol in &out {
            let (dp, dr) = pose_error(&chain.fk(sol), &target);
            assert!(
                dp <= 1e-9 && dr <= 1e-9,
                "q {q:?}: solution {sol:?} is off by {dp:e} m, {dr:e} rad"
            );
            assert!(
                chain.within_limits(sol),
                "solution {sol:?} outside the limits"
            );
        }
        if near_singular(ik, &q) {
            stats.singular_skipped += 1;
        } else if !out.iter().any(|s| same_modulo_2pi(s, &q, 1e-6)) {
            stats.original_missing += 1;
        }
    }
    stats
}

#[test]
fn derives_the_official_ur3_parameters() {
    let chain = ur3_dh(left_mount(), WIDE);
    let ik = UrIk::new(&chain).expect("UR3 is UR-like");
    let p = ik.params();
    let expected = [
        (p.d1, 0.1519),
        (p.a2, -0.24365),
        (p.a3, -0.21325),
        (p.d4, 0.11235),
        (p.d5, 0.08535),
    ];
    for (got, want) in expected {
        assert!((got - want).abs() < 1e-12, "{got} != {want}");
    }
    assert!(
        (p.d6 - (0.0819 + TOOL)).abs() < 1e-12,
        "d6 {} includes the tool",
        p.d6
    );
    assert_eq!(p.signs, [1.0; 6]);
    assert!(
        p.offsets.iter().all(|o| o.abs() < 1e-12),
        "offsets {:?}",
        p.offsets
    );
    let (dp, dr) = pose_error(&p.base, &left_mount());
    assert!(dp < 1e-12 && dr < 1e-12, "base is the mount");
    assert!(
        p.tip.translation.vector.norm() < 1e-12 && p.tip.rotation.angle() < 1e-12,
        "tip {:?}",
        p.tip
    );
}

#[test]
fn ur3_round_trip_10000_poses() {
    let chain = ur3_dh(left_mount(), WIDE);
    let ik = UrIk::new(&chain).expect("UR3 is UR-like");
    let stats = round_trip(&chain, &ik, 10_000, 1);
    println!("{stats:?}");
    assert_eq!(stats.no_solution, 0);
    assert_eq!(stats.original_missing, 0);
    assert!(stats.singular_skipped < 200, "{stats:?}");
    // Most poses have several branches (up to 8), all within the ±2π limits.
    assert!(
        stats.solutions as f64 > 6.0 * stats.poses as f64,
        "{stats:?}"
    );
}

#[test]
fn ur_description_convention_gives_the_same_robot() {
    let mount = iso_xyz_rpy([0.0, -0.2585, 1.6105], [3.0 * PI / 4.0, 0.0, 0.0]);
    let chain = ur3_description_style(mount);
    let ik = UrIk::new(&chain).expect("ur_description UR3 is UR-like");
    let p = ik.params();
    // Joint 1's frame is at the shoulder in this convention, so d1 = 0 and DH frame 0 is at
    // the shoulder; the shoulder point is the same either way.
    assert!(p.d1.abs() < 1e-12, "d1 = {}", p.d1);
    let shoulder =
        iso_xyz_rpy([0.1, -0.05, 0.3], [0.0, 0.0, 0.4]) * mount * translate(0.0, 0.0, D[0]);
    let derived = p.base * translate(0.0, 0.0, p.d1);
    assert!((shoulder.translation.vector - derived.translation.vector).norm() < 1e-12);
    let magnitudes = [
        (p.a2, A[1]),
        (p.a3, A[2]),
        (p.d4, D[3]),
        (p.d5, D[4]),
        (p.d6, D[5] + TOOL),
    ];
    for (got, want) in magnitudes {
        assert!((got.abs() - want.abs()).abs() < 1e-12, "{got} vs {want}");
    }
    assert_eq!(
        p.signs[2], -1.0,
        "the elbow axis is reversed: {:?}",
        p.signs
    );
    assert!(
        p.offsets.iter().any(|o| o.abs() > 0.1),
        "this convention has zero offsets: {:?}",
        p.offsets
    );
    let stats = round_trip(&chain, &ik, 10_000, 2);
    println!("{stats:?}");
    assert_eq!(stats.no_solution, 0);
    assert_eq!(stats.original_missing, 0);
    assert!(stats.singular_skipped < 200, "{stats:?}");
}

#[test]
fn paper_joint_ranges_are_applied() {
    let limited = ur3_dh(left_mount(), LEFT);
    let wide = ur3_dh(left_mount(), WIDE);
    let ik_limited = UrIk::new(&limited).expect("UR3 is UR-like");
    let ik_wide = UrIk::new(&wide).expect("UR3 is UR-like");
    let stats = round_trip(&limited, &ik_limited, 10_000, 3);
    println!("{stats:?}");
    assert_eq!(stats.no_solution, 0);
    assert_eq!(stats.original_missing, 0);

    let in_limits_mod_2pi = |q: &[f64; 6]| {
        q.iter().zip(&LEFT).all(|(&v, &(lo, hi))| {
            [-TAU, 0.0, TAU]
                .iter()
                .any(|k| (lo..=hi).contains(&(v + k)))
        })
    };
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    let (mut n_limited, mut n_wide) = (0, 0);
    for _ in 0..2000 {
        let target = wide.fk(&random_q(&wide, &mut rng));
        let (l, w) = (ik_limited.solve(&target), ik_wide.solve(&target));
        n_limited += l.len();
        n_wide += w.len();
        for s in &l {
            assert!(limited.within_limits(s));
            assert!(
                w.iter().any(|x| same_modulo_2pi(x, s, 1e-9)),
                "limited solution {s:?} not a branch"
            );
        }
        for x in w.iter().filter(|x| in_limits_mod_2pi(x)) {
            assert!(
                l.iter().any(|s| same_modulo_2pi(x, s, 1e-9)),
                "in-limit branch {x:?} dropped"
            );
        }
    }
    assert!(
        n_limited * 4 < n_wide,
        "limits removed too few branches: {n_limited} of {n_wide}"
    );
}

#[test]
fn wrapping_picks_the_variant_closest_to_the_reference() {
    let chain = ur3_dh(left_mount(), WIDE);
    let ik = UrIk::new(&chain).expect("UR3 is UR-like");
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut out = IkSolutions::new();
    for _ in 0..500 {
        let target = chain.fk(&random_q(&chain, &mut rng));
        let reference = q6(&random_q(&chain, &mut rng));
        ik.solve_into(&target, &reference, &mut out);
        assert!(!out.is_empty());
        for sol in &out {
            for i in 0..6 {
                for k in [-TAU, TAU] {
                    let other = sol[i] + k;
                    if (-TAU..=TAU).contains(&other) {
                        assert!((other - reference[i]).abs() >= (sol[i] - reference[i]).abs());
                    }
                }
            }
        }
    }
}

#[test]
fn singular_configurations_give_valid_solutions() {
    let chain = ur3_dh(left_mount(), WIDE);
    let ik = UrIk::new(&chain).expect("UR3 is UR-like");
    let cases: [[f64; 6]; 5] = [
        [0.0; 6],
        [0.3, -1.0, 1.2, 0.4, 0.0, 0.7],
        [0.3, -1.0, 1.2, 0.4, PI, 0.7],
        [0.5, -0.7, 0.0, 1.0, 1.1, -0.2],
        [1.0, -FRAC_PI_2, 0.0, -FRAC_PI_2, 0.0, 0.0],
    ];
    let mut out = IkSolutions::new();
    for q in cases {
        let target = chain.fk(&q);
        let reference = [0.0, 0.0, 0.0, 0.0, 0.0, q[5]];
        ik.solve_into(&target, &reference, &mut out);
        assert!(!out.is_empty(), "no solution at singular {q:?}");
        for sol in &out {
            assert!(sol.iter().all(|v| v.is_finite()));
            let (dp, dr) = pose_error(&chain.fk(sol), &target);
            assert!(
                dp <= 1e-9 && dr <= 1e-9,
                "{q:?}: {sol:?} off by {dp:e} m, {dr:e} rad"
            );
        }
        assert!(
            out.iter().any(|s| same_modulo_2pi(s, &q, 1e-6)),
            "{q:?} not among {:?}",
            out.as_slice()
        );
    }
}

#[test]
fn unreachable_pose_has_no_solution() {
    let chain = ur3_dh(left_mount(), WIDE);
    let ik = UrIk::new(&chain).expect("UR3 is UR-like");
    let far = chain.fk(&[0.0; 6]) * translate(3.0, 0.0, 0.0);
    assert!(ik.solve(&far).is_empty());
}

fn expect_ik_error(chain: &Chain, needle: &str) {
    match UrIk::new(chain) {
        Err(Error::Ik(msg)) => assert!(msg.contains(needle), "message `{msg}` lacks `{needle}`"),
        other => panic!("expected Error::Ik containing `{needle}`, got {other:?}"),
    }
}

#[test]
fn non_ur_chains_are_rejected() {
    // Axes 2 and 3 not parallel.
    let mut specs = vec![revolute(Iso3::identity(), Vec3::z(), WIDE[0])];
    for i in 0..5 {
        let twist = if i == 1 { 0.3 } else { ALPHA[i] };
        specs.push(revolute(
            dh_origin(D[i], A[i], twist),
            Vec3::z(),
            WIDE[i + 1],
        ));
    }
    specs.push(fixed(dh_origin(D[5], 0.0, 0.0)));
    expect_ik_error(&serial_chain(specs), "must be parallel");

    // Axes 1 and 2 do not intersect.
    let mut specs = vec![revolute(Iso3::identity(), Vec3::z(), WIDE[0])];
    for i in 0..5 {
        let a = if i == 0 { 0.05 } else { A[i] };
        specs.push(revolute(
            dh_origin(D[i], a, ALPHA[i]),
            Vec3::z(),
            WIDE[i + 1],
        ));
    }
    specs.push(fixed(dh_origin(D[5], 0.0, 0.0)));
    expect_ik_error(&serial_chain(specs), "must intersect");

    // Prismatic joint.
    let mut specs = vec![revolute(Iso3::identity(), Vec3::z(), WIDE[0])];
    for i in 0..5 {
        let mut s = revolute(dh_origin(D[i], A[i], ALPHA[i]), Vec3::z(), WIDE[i + 1]);
        if i == 4 {
            s.kind = JointKind::Prismatic;
        }
        specs.push(s);
    }
    specs.push(fixed(dh_origin(D[5], 0.0, 0.0)));
    expect_ik_error(&serial_chain(specs), "prismatic");

    expect_ik_error(&seven_dof(), "7 movable joints");
    assert!(matches!(
        ik::for_chain(&seven_dof(), IkKind::Ur),
        Err(Error::Ik(_))
    ));
}

fn check_numeric(chain: &Chain, ik: &NumericIk, target: &Iso3, sol: &[f64]) {
    let (dp, dr) = pose_error(&chain.fk(sol), target);
    assert!(
        dp <= 1e-9 && dr <= 1e-9,
        "numeric solution off by {dp:e} m, {dr:e} rad"
    );
    assert!(
        chain.within_limits(sol),
        "numeric solution {sol:?} outside the limits"
    );
    assert_eq!(ik.settings().tolerance_position, 1e-9);
}

#[test]
fn numeric_ik_converges_on_ur3_with_paper_limits() {
    let chain = ur3_dh(left_mount(), LEFT);
    let ik = NumericIk::new(&chain, NumericIkSettings::default()).expect("valid settings");
    let mut rng = ChaCha8Rng::seed_from_u64(6);
    for _ in 0..200 {
        let target = chain.fk(&random_q(&chain, &mut rng));
        let seed = random_q(&chain, &mut rng);
        let sol = ik.solve(&target, &seed).expect("reachable pose converges");
        check_numeric(&chain, &ik, &target, &sol);
    }
}

#[test]
fn numeric_ik_converges_on_7dof() {
    let chain = seven_dof();
    let ik = NumericIk::new(&chain, NumericIkSettings::default()).expect("valid settings");
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for _ in 0..200 {
        let target = chain.fk(&random_q(&chain, &mut rng));
        let sol = ik
            .solve(&target, &[0.0; 7])
            .expect("reachable pose converges");
        check_numeric(&chain, &ik, &target, &sol);
    }
}

#[test]
fn numeric_ik_is_deterministic() {
    let chain = seven_dof();
    let settings = NumericIkSettings {
        max_iterations: 5,
        restarts: 50,
        seed: 42,
        ..Default::default()
    };
    let a = NumericIk::new(&chain, settings.clone()).expect("valid settings");
    let b = NumericIk::new(&chain, settings).expect("valid settings");
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    let mut solved = 0;
    for _ in 0..20 {
        let target = chain.fk(&random_q(&chain, &mut rng));
        let seed = random_q(&chain, &mut rng);
        let (x, y) = (a.solve(&target, &seed), b.solve(&target, &seed));
        assert_eq!(x, y);
        assert_eq!(x, a.solve(&target, &seed));
        solved += usize::from(x.is_some());
    }
    assert!(
        solved > 0,
        "few iterations with restarts should solve some poses"
    );
}

#[test]
fn numeric_ik_rejects_bad_settings_and_inputs() {
    let chain = seven_dof();
    let bad = NumericIkSettings {
        tolerance_position: 0.0,
        ..Default::default()
    };
    match NumericIk::new(&chain, bad) {
        Err(Error::Ik(msg)) => assert!(msg.contains("tolerance_position"), "{msg}"),
        other => panic!("expected an error, got {other:?}"),
    }
    let ik = NumericIk::new(
        &chain,
        NumericIkSettings {
            restarts: 2,
            ..Default::default()
        },
    )
    .expect("valid");
    let target = chain.fk(&[0.1; 7]);
    assert_eq!(
        ik.solve(&target, &[0.0; 6]),
        None,
        "seed of the wrong length"
    );
    assert_eq!(
        ik.solve(&(target * translate(5.0, 0.0, 0.0)), &[0.0; 7]),
        None,
        "unreachable"
    );
}

#[test]
fn ik_enum_solves_and_sorts_by_distance() {
    let chain = ur3_dh(left_mount(), WIDE);
    let q = [0.4, -1.2, 1.1, -0.6, 0.9, 0.3];
    let target = chain.fk(&q);
    let ur = ik::for_chain(&chain, IkKind::Ur).expect("UR3 is UR-like");
    let all = ur.solve_all(&target, &q).expect("reference has 6 values");
    assert!(all.len() == 8, "{} solutions", all.len());
    assert!(same_modulo_2pi(&all[0], &q, 1e-9), "nearest first");
    let dist = |s: &[f64]| s.iter().zip(&q).map(|(a, b)| (a - b).powi(2)).sum::<f64>();
    assert!(all.windows(2).all(|w| dist(&w[0]) <= dist(&w[1])));
    assert!(matches!(
        ur.solve_all(&target, &[0.0; 5]),
        Err(Error::Ik(_))
    ));
    // The closed form's nearest solution is solve_all's first, from random references and
    // from references on a grid of π/2.
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for i in 0..200 {
        let reference: Vec<f64> = if i % 2 == 0 {
            random_q(&chain, &mut rng)
        } else {
            (0..6)
                .map(|_| f64::from(rng.random_range(-2..=2i8)) * FRAC_PI_2)
                .collect()
        };
        let target = chain.fk(&random_q(&chain, &mut rng));
        let first = ur
            .solve_all(&target, &reference)
            .expect("6 values")
            .into_iter()
            .next();
        assert_eq!(
            ur.solve_nearest(&target, &reference).expect("6 values"),
            first
        );
    }
    assert!(matches!(
        ur.solve_nearest(&target, &[0.0; 5]),
        Err(Error::Ik(_))
    ));

    let numeric = ik::for_chain(&chain, IkKind::Numeric).expect("numeric IK fits any chain");
    let seed = [0.3, -1.1, 1.0, -0.5, 0.8, 0.2];
    let sol = numeric
        .solve_nearest(&target, &seed)
        .expect("6 values")
        .expect("converges");
    assert!(pose_error(&chain.fk(&sol), &target).0 < 1e-9);
    assert!(matches!(ur, Ik::Ur(_)) && matches!(numeric, Ik::Numeric(_)));
    assert_eq!((ur.dof(), numeric.dof()), (6, 6));
}

#[test]
fn ik_kind_reads_from_toml() {
    #[derive(serde::Deserialize)]
    struct Group {
        ik: IkKind,
    }
    let ur: Group = toml::from_str("ik = \"ur\"").expect("valid");
    let numeric: Group = toml::from_str("ik = \"numeric\"").expect("valid");
    assert_eq!((ur.ik, numeric.ik), (IkKind::Ur, IkKind::Numeric));
    assert!(toml::from_str::<Group>("ik = \"Ur\"").is_err());
    let settings: NumericIkSettings = toml::from_str("seed = 3\nrestarts = 4").expect("valid");
    assert_eq!(
        (settings.seed, settings.restarts, settings.max_iterations),
        (3, 4, 100)
    );
}
