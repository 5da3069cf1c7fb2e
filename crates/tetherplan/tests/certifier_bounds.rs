//! The certifier's capsule bounds ([`ProofBounds::BallsAndCapsules`], the default) decide the
//! same as its balls alone ([`ProofBounds::Balls`], the certifier before them): on the plans
//! of random tasks of the bundled scene (their own certificates re-made with balls only), and
//! on those plans with waypoints pushed into collision or past θ; and on Baxter as shipped,
//! whose torso and pedestal (hundreds of convex pieces) the default certifier tests through
//! groups of pieces. The verdict, the failing check, segment, waypoint and detail, and the
//! largest θ must all agree. (The past soak violations are cross-checked in
//! `past_violations.rs`.)
//!
//! `TETHERPLAN_CERTIFIER_TASKS=N` plans N tasks instead of 12 (the closing figures ran 200,
//! in a release build).
#![cfg(feature = "ompl")]

mod support;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use tetherplan::math::{iso_xyz_rpy, Vec3};
use tetherplan::motion::certify::{certify_sequence, CertifySettings, ProofBounds};
use tetherplan::plan::{Certificate, Plan};
use tetherplan::regrasp::{self, RegraspSettings};
use tetherplan::scene::Scene;
use tetherplan::world::World;

/// The certificates of `plan`'s segments with `bounds`.
fn certify_with(
    world: &World,
    plan: &Plan,
    scene: &Scene,
    bounds: ProofBounds,
) -> Vec<Certificate> {
    let settings = CertifySettings {
        bounds,
        ..scene.settings.certify
    };
    certify_sequence(world, &plan.motions(), &settings)
}

/// Asserts that two certificates decide the same, naming `what`.
fn assert_same_verdict(balls: &Certificate, capsules: &Certificate, what: &str) {
    assert_eq!(balls.certified, capsules.certified, "{what}");
    assert_eq!(balls.failure, capsules.failure, "{what}");
    assert!(
        (balls.max_theta_deg - capsules.max_theta_deg).abs() < 1e-9,
        "{what}: θ {} against {}",
        balls.max_theta_deg,
        capsules.max_theta_deg
    );
}

/// A random task of the bundled scene: the tool hanging within a few cm of the scene's
/// start, the goal in the box of the paper's goals, the planner seeded from `seed`.
fn task_world(
    scene: &Scene,
    seed: u64,
) -> (
    World,
    tetherplan::task::Task,
    tetherplan::task::PlanSettings,
) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut task = scene.task.clone();
    let start = scene.task.start.translation.vector
        + Vec3::new(
            rng.random_range(-0.05..0.05),
            rng.random_range(-0.05..0.05),
            rng.random_range(-0.03..0.03),
        );
    let world = scene
        .world
        .clone()
        .with_anchor(Vec3::new(start.x, start.y, scene.world.tether().anchor.z))
        .expect("a valid anchor");
    task.start = iso_xyz_rpy(
        [start.x, start.y, start.z],
        [rng.random_range(0.0..1.5), 0.0, 0.0],
    );
    task.goal = iso_xyz_rpy(
        [
            rng.random_range(0.30..0.50),
            rng.random_range(-0.20..0.20),
            rng.random_range(1.28..1.45),
        ],
        [0.0, 0.0, rng.random_range(-3.1..3.1)],
    );
    let mut settings = scene.settings.clone();
    settings.planner.seed = rng.random();
    (world, task, settings)
}

/// Pushes a random inner waypoint of a random segment of `plan` off its path, by up to 0.05–0.6
/// rad on every joint; `None` when the segment drawn has no inner waypoint.
fn perturbed(plan: &Plan, rng: &mut ChaCha8Rng) -> Option<(Plan, String)> {
    let mut bent = plan.clone();
    let s = rng.random_range(0..bent.segments.len());
    let path = &mut bent.segments[s].path;
    if path.len() < 3 {
        return None;
    }
    let k = rng.random_range(1..path.len() - 1);
    let push = rng.random_range(0.05..0.6);
    for q in path[k].iter_mut() {
        *q += rng.random_range(-push..push);
    }
    Some((bent, format!("waypoint {k} of segment {s} pushed")))
}

/// Certifies `plan` with balls only and with the default bounds, asserts that they decide
/// the same (naming `what`), and returns how many segments were refused.
fn assert_bounds_agree(world: &World, plan: &Plan, scene: &Scene, what: &str) -> usize {
    let (old, new) = (
        certify_with(world, plan, scene, ProofBounds::Balls),
        certify_with(world, plan, scene, ProofBounds::BallsAndCapsules),
    );
    assert_eq!(old.len(), new.len(), "{what}");
    for (i, (old, new)) in old.iter().zip(&new).enumerate() {
        assert_same_verdict(old, new, &format!("{what}; segment {i}"));
    }
    new.iter().filter(|c| !c.certified).count()
}

#[test]
fn capsule_bounds_decide_as_the_balls_alone() {
    let scene = support::paper();
    let tasks: u64 = std::env::var("TETHERPLAN_CERTIFIER_TASKS")
        .ok()
        .and_then(|n| n.parse().ok())
        .unwrap_or(12);
    let regrasp = RegraspSettings::default();
    let (mut plans, mut perturbed_plans, mut refused) = (0, 0, 0);
    let (mut states_balls, mut states_capsules) = (0usize, 0usize);
    let mut rng = ChaCha8Rng::seed_from_u64(99);
    for seed in 0..tasks {
        let (world, task, settings) = task_world(&scene, seed);
        let Ok(plan) = regrasp::plan(&world, &task, &settings, &regrasp) else {
            continue;
        };
        plans += 1;
        let balls = certify_with(&world, &plan, &scene, ProofBounds::Balls);
        for (i, (segment, old)) in plan.segments.iter().zip(&balls).enumerate() {
            assert!(segment.certificate.certified, "task {seed} segment {i}");
            assert_same_verdict(
                old,
                &segment.certificate,
                &format!("task {seed} segment {i}"),
            );
            states_balls += old.states_checked;
            states_capsules += segment.certificate.states_checked;
        }
        // Waypoints pushed off the path: into the other arm, the tool, the cable, or past θ.
        for _ in 0..4 {
            let Some((bent, what)) = perturbed(&plan, &mut rng) else {
                continue;
            };
            refused += assert_bounds_agree(&world, &bent, &scene, &format!("task {seed}, {what}"));
            perturbed_plans += 1;
        }
    }
    println!(
        "{plans} plans of {tasks} tasks, {perturbed_plans} perturbed plans ({refused} segments refused); \
         states checked: {states_balls} with balls only, {states_capsules} with capsules"
    );
    assert!(
        plans * 2 > tasks as usize,
        "{plans} of {tasks} tasks planned"
    );
    assert!(
        refused >= perturbed_plans / 4,
        "{refused} refusals in {perturbed_plans} perturbed plans"
    );
}

#[test]
fn groups_of_pieces_decide_as_every_pair_on_baxter() {
    if support::fetched("baxter/baxter.urdf").is_none() {
        return;
    }
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let (mut perturbed_plans, mut refused) = (0, 0);
    for name in ["baxter.toml", "baxter_handover.toml"] {
        let scene = support::bundled_scene(name);
        let regrasp = scene
            .regrasp_settings()
            .expect("the scene's regrasp settings");
        let plan = regrasp::plan(&scene.world, &scene.task, &scene.settings, &regrasp)
            .unwrap_or_else(|e| panic!("{name} plans: {e}"));
        assert_eq!(assert_bounds_agree(&scene.world, &plan, &scene, name), 0);
        for _ in 0..8 {
            let Some((bent, what)) = perturbed(&plan, &mut rng) else {
                continue;
            };
            refused += assert_bounds_agree(&scene.world, &bent, &scene, &format!("{name}, {what}"));
            perturbed_plans += 1;
        }
    }
    println!("Baxter: {perturbed_plans} perturbed plans, {refused} segments refused");
    assert!(
        refused >= perturbed_plans / 4,
        "{refused} refusals in {perturbed_plans} perturbed plans"
    );
}
