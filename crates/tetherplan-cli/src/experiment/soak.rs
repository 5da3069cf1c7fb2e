//! The soak test: many random tasks, every returned plan re-checked by the independent
//! checker at a finer step than the planner's own certificate.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use tetherplan::error::{Error, Result};
use tetherplan::math::{iso_xyz_rpy, Vec3};
use tetherplan::motion::certify::{certify_sequence, CertifySettings};
use tetherplan::plan::Plan;
use tetherplan::regrasp::{self, RegraspSettings};
use tetherplan::scene::Scene;

/// What the soak found.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct SoakCounts {
    /// Tasks run.
    pub tasks: usize,
    /// Tasks that returned a plan.
    pub plans: usize,
    /// Returned plans that the re-check (or their own certificate) found unsafe: θ above the
    /// threshold, the cable touched, or a collision.
    pub violations: usize,
    /// The seed of each task with a violation and what the checker found.
    pub violating: Vec<(u64, String)>,
}

/// Plans `tasks` random constrained tasks on `scene`: the tool hangs under the balancer at a
/// random roll (0°–90°) and position, the goal is a random pose in front of the robot, the
/// planner's seed is random; task `i` draws everything from `seed + i`, so a run is
/// reproducible. Each returned plan is re-certified with half the scene's joint step.
pub fn soak(scene: &Scene, tasks: usize, seed: u64) -> Result<SoakCounts> {
    let outcomes: Vec<(u64, Option<Option<String>>)> = (0..tasks)
        .into_par_iter()
        .map(|i| {
            let task_seed = seed.wrapping_add(i as u64);
            soak_task(scene, task_seed).map(|outcome| (task_seed, outcome))
        })
        .collect::<Result<_>>()?;
    let violating: Vec<(u64, String)> = outcomes
        .iter()
        .filter_map(|(s, o)| o.clone().flatten().map(|why| (*s, why)))
        .collect();
    Ok(SoakCounts {
        tasks,
        plans: outcomes.iter().filter(|(_, o)| o.is_some()).count(),
        violations: violating.len(),
        violating,
    })
}

/// One random task: `None` when no plan was found, else the violation found in the plan
/// (`None` when it is safe).
fn soak_task(scene: &Scene, seed: u64) -> Result<Option<Option<String>>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut world = scene.world.clone();
    let mut task = scene.task.clone();
    let mut settings = scene.settings.clone();
    task.constrained = true;
    let hang = scene.task.start.translation.vector
        + Vec3::new(
            rng.random_range(-0.05..0.05),
            rng.random_range(-0.05..0.05),
            rng.random_range(-0.03..0.03),
        );
    world.tether.anchor = Vec3::new(hang.x, hang.y, scene.world.tether.anchor.z);
    task.start = iso_xyz_rpy(
        [hang.x, hang.y, hang.z],
        [rng.random_range(0.0..90f64).to_radians(), 0.0, 0.0],
    );
    let goal = [
        rng.random_range(0.30..0.50),
        rng.random_range(-0.20..0.20),
        rng.random_range(1.28..1.45),
    ];
    let tilt = 30f64.to_radians();
    task.goal = iso_xyz_rpy(
        goal,
        [
            rng.random_range(-tilt..tilt),
            rng.random_range(-tilt..tilt),
            rng.random_range(-std::f64::consts::PI..std::f64::consts::PI),
        ],
    );
    settings.planner.seed = rng.random();
    match regrasp::plan(&world, &task, &settings, &RegraspSettings::default()) {
        Ok(plan) => Ok(Some(violation(&world, &plan, &settings.certify))),
        Err(Error::NoPlan(_)) => Ok(None),
        Err(other) => Err(other),
    }
}

/// The first failure of the plan's own certificate or of a re-check at half its joint step.
fn violation(
    world: &tetherplan::world::World,
    plan: &Plan,
    certify: &CertifySettings,
) -> Option<String> {
    let finer = CertifySettings {
        max_joint_step: certify.max_joint_step / 2.0,
    };
    let recheck = certify_sequence(world, &plan.motions(), &finer);
    plan.failure
        .iter()
        .chain(recheck.iter().filter_map(|c| c.failure.as_ref()))
        .next()
        .map(|f| {
            let name = plan
                .segments
                .get(f.segment)
                .map_or("?", |s| s.name.as_str());
            format!(
                "{:?} in segment {} ({name}) at waypoint {:.2}: {}",
                f.check, f.segment, f.waypoint, f.detail
            )
        })
}
