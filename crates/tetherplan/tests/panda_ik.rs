//! Numeric IK on 7-DOF arms as they ship: the dual Panda from `example-robot-data`
//! (`scripts/fetch-robots.sh`). A reachable pose gets several distinct valid branches (the
//! self-motion is sampled), and a pose out of reach fails fast. Skips without the fetched
//! robots unless `TETHERPLAN_REQUIRE_ROBOTS` is set.
//!
//! Plans with the OMPL bridge: built with the `ompl` feature (the default).
#![cfg(feature = "ompl")]

mod support;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::time::Instant;
use support::{bundled_scene, fetched, time_scale};
use tetherplan::math::Iso3;
use tetherplan::robot::ik::DISTINCT_BRANCHES;
use tetherplan::scene::Scene;
use tetherplan::task::arm::{invalidity, tcp_pose, ArmCall};
use tetherplan::task::steps::ToolAt;
use tetherplan::world::{arm_values, set_arm};

/// The dual Panda scene (`assets/scenes/dual_panda.toml`), if the robots are fetched.
fn dual_panda() -> Option<Scene> {
    fetched("dual_panda/dual_panda.urdf")?;
    Some(bundled_scene("dual_panda.toml"))
}

#[test]
fn a_reachable_panda_pose_gets_at_least_four_distinct_valid_branches_on_average() {
    let Some(scene) = dual_panda() else { return };
    let world = &scene.world;
    let group = world.arm("left_arm").expect("left arm");
    let home = world.home_configuration();
    let resting = ToolAt::Free(scene.task.start);
    let call = ArmCall::new(world, &scene.settings, false, &home, resting).expect("call");
    let reference = arm_values(&home, group.chain());
    let chain = group.chain();
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let (mut poses, mut branches, mut least) = (0usize, 0usize, usize::MAX);
    let mut spent = 0.0;
    while poses < 60 {
        // A reachable pose: the TCP at a valid configuration drawn within the limits.
        let arm: Vec<f64> = (0..chain.dof())
            .map(|i| rng.random_range(chain.lower()[i]..chain.upper()[i]))
            .collect();
        let mut q = home.clone();
        set_arm(&mut q, chain, &arm);
        if invalidity(world, &scene.settings, false, &q, resting)
            .expect("checks")
            .is_some()
        {
            continue;
        }
        let target = tcp_pose(world, group, &arm).expect("fk");
        let started = Instant::now();
        let solutions = call.ik(group, &target, &reference).expect("ik");
        spent += started.elapsed().as_secs_f64();
        for (i, a) in solutions.iter().enumerate() {
            let reached = tcp_pose(world, group, a).expect("fk");
            assert!(
                (reached.to_homogeneous() - target.to_homogeneous()).norm() < 1e-8,
                "a solution misses the pose"
            );
            for b in &solutions[..i] {
                let d = a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum::<f64>();
                assert!(
                    d.sqrt() >= DISTINCT_BRANCHES,
                    "two branches {} rad apart",
                    d.sqrt()
                );
            }
        }
        poses += 1;
        branches += solutions.len();
        least = least.min(solutions.len());
    }
    let mean = branches as f64 / poses as f64;
    eprintln!(
        "{poses} reachable poses: {mean:.2} valid branches on average, least {least}, {:.0} µs per call (IK and validity checks)",
        spent / poses as f64 * 1e6
    );
    assert!(mean >= 4.0, "{mean:.2} valid branches on average");
}

#[test]
fn a_pose_out_of_reach_fails_fast() {
    let Some(scene) = dual_panda() else { return };
    let group = scene.world.arm("left_arm").expect("left arm");
    let home = arm_values(&scene.world.home_configuration(), group.chain());
    let reach_of_links = |d: f64| Iso3::translation(d, 0.0, 0.5);
    let scale = time_scale();
    // 3 m away: beyond the sum of the link lengths; 1.2 m: within it, but beyond the
    // Panda's true reach, so the search spends its whole budget.
    for (distance, bound_s) in [(3.0, 20e-6), (1.2, 2e-3)] {
        let calls = 20;
        let start = Instant::now();
        for _ in 0..calls {
            let solutions = group
                .ik()
                .solve_all(&reach_of_links(distance), &home)
                .expect("ik");
            assert!(solutions.is_empty(), "{distance} m is out of reach");
        }
        let per_call = start.elapsed().as_secs_f64() / calls as f64;
        eprintln!("{distance} m away: {:.1} µs per call", per_call * 1e6);
        assert!(
            per_call <= bound_s * scale,
            "{distance} m away: {:.1} µs per call",
            per_call * 1e6
        );
    }
}
