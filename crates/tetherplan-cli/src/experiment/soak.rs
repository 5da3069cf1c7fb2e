//! The soak test: many random tasks, every returned plan re-checked by an independent
//! oracle ([`super::oracle`]) far more densely than the planner's own certificate; the tasks
//! without a plan counted by cause, and the planning time of every task.

use super::oracle::{recheck, OracleSettings};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::time::Instant;
use tetherplan::error::Result;
use tetherplan::math::{iso_xyz_rpy, Vec3};
use tetherplan::plan::Plan;
use tetherplan::regrasp::{self, NoPlanCause};
use tetherplan::scene::Scene;

/// How much denser than the certifier's joint step the oracle re-checks.
pub const ORACLE_DENSITY: f64 = 5.0;

/// What the soak found.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SoakCounts {
    /// Tasks run.
    pub tasks: usize,
    /// Tasks that returned a plan.
    pub plans: usize,
    /// Returned plans that the oracle (or their own certificate) found unsafe: θ above the
    /// threshold, the cable touched, a collision, a joint limit or a jump.
    pub violations: usize,
    /// The seed of each task with a violation and what was found.
    pub violating: Vec<(u64, String)>,
    /// The tasks without a plan, by cause.
    pub failures: BTreeMap<NoPlanCause, usize>,
    /// The planning time (s) of every task, planned or not, in task order.
    pub times_s: Vec<f64>,
}

impl SoakCounts {
    /// The `p`-th quantile (0..=1, nearest rank) of the planning times; 0 without tasks.
    pub fn time_quantile(&self, p: f64) -> f64 {
        let mut times = self.times_s.clone();
        times.sort_by(f64::total_cmp);
        match times.len() {
            0 => 0.0,
            n => times[((p * n as f64).ceil() as usize).clamp(1, n) - 1],
        }
    }

    /// The report: failures by cause, the time per task, then `plans: P/N, violations: V`.
    pub fn report(&self) -> String {
        let mut out = String::new();
        for (seed, why) in &self.violating {
            out.push_str(&format!("violation in the task of seed {seed}: {why}\n"));
        }
        let causes: Vec<String> = NoPlanCause::ALL
            .iter()
            .map(|c| {
                format!(
                    "{} {}",
                    c.describe(),
                    self.failures.get(c).copied().unwrap_or(0)
                )
            })
            .collect();
        out.push_str(&format!("failures by cause: {}\n", causes.join(", ")));
        out.push_str(&format!(
            "time per task: median {:.3} s, p95 {:.3} s\n",
            self.time_quantile(0.5),
            self.time_quantile(0.95)
        ));
        out.push_str(&format!(
            "plans: {}/{}, violations: {}\n",
            self.plans, self.tasks, self.violations
        ));
        out
    }
}

/// How one task ended.
enum Outcome {
    /// A plan, and the first fault found in it (`None`: safe).
    Planned(Option<String>),
    /// No plan, for this cause.
    Unplanned(NoPlanCause),
}

/// Plans `tasks` random constrained tasks on `scene`: the tool hangs under the balancer at a
/// random roll (0°–90°) and position, the goal is a random pose in front of the robot, the
/// planner's seed is random; task `i` draws everything from `seed + i`, so a run is
/// reproducible. Each returned plan is re-certified with half the scene's joint step.
pub fn soak(scene: &Scene, tasks: usize, seed: u64) -> Result<SoakCounts> {
    let outcomes: Vec<(u64, Outcome, f64)> = (0..tasks)
        .into_par_iter()
        .map(|i| {
            let task_seed = seed.wrapping_add(i as u64);
            soak_task(scene, task_seed).map(|(outcome, time)| (task_seed, outcome, time))
        })
        .collect::<Result<_>>()?;
    let mut counts = SoakCounts {
        tasks,
        ..SoakCounts::default()
    };
    for (task_seed, outcome, time) in outcomes {
        counts.times_s.push(time);
        match outcome {
            Outcome::Planned(fault) => {
                counts.plans += 1;
                if let Some(why) = fault {
                    counts.violating.push((task_seed, why));
                }
            }
            Outcome::Unplanned(cause) => *counts.failures.entry(cause).or_default() += 1,
        }
    }
    counts.violations = counts.violating.len();
    Ok(counts)
}

/// One random task: how it ended, and its planning time (s).
fn soak_task(scene: &Scene, seed: u64) -> Result<(Outcome, f64)> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut task = scene.task.clone();
    let mut settings = scene.settings.clone();
    task.constrained = true;
    let hang = scene.task.start.translation.vector
        + Vec3::new(
            rng.random_range(-0.05..0.05),
            rng.random_range(-0.05..0.05),
            rng.random_range(-0.03..0.03),
        );
    let world = scene.world.clone().with_anchor(Vec3::new(
        hang.x,
        hang.y,
        scene.world.tether().anchor.z,
    ))?;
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
    let started = Instant::now();
    let outcome = regrasp::plan_or_cause(&world, &task, &settings, &scene.regrasp_settings()?)?;
    let time = started.elapsed().as_secs_f64();
    Ok((
        match outcome {
            Ok(plan) => Outcome::Planned(violation(&world, &plan, &settings.certify)),
            Err(no) => Outcome::Unplanned(no.cause),
        },
        time,
    ))
}

/// The first failure of the plan's own certificate, else the oracle's first finding at
/// [`ORACLE_DENSITY`] times the certifier's density.
fn violation(
    world: &tetherplan::world::World,
    plan: &Plan,
    certify: &tetherplan::motion::certify::CertifySettings,
) -> Option<String> {
    let name = |segment: usize| {
        plan.segments
            .get(segment)
            .map_or("?", |s| s.name.as_str())
            .to_string()
    };
    if let Some(f) = plan.failure() {
        return Some(format!(
            "its certificate: {:?} in segment {} ({}) at waypoint {:.2}: {}",
            f.check,
            f.segment,
            name(f.segment),
            f.waypoint,
            f.detail
        ));
    }
    let oracle = OracleSettings {
        max_joint_step: certify.max_joint_step / ORACLE_DENSITY,
    };
    recheck(world, plan, &oracle).map(|f| {
        format!(
            "the oracle: segment {} ({}) at arc length {:.4} rad: {}",
            f.segment,
            name(f.segment),
            f.at,
            f.what
        )
    })
}
