//! The soak test: many random tasks, every returned plan re-checked by an independent
//! oracle ([`super::oracle`]) far more densely than the planner's own certificate; the tasks
//! without a plan counted by cause, the plans with a handover counted, and the planning time
//! of every task.
//!
//! The tasks are drawn from a [`Region`]: on the paper's robot, the paper's goal box (so the
//! soak figures stay comparable from one version to the next); on any other robot, the
//! places where its arms hold the tool ([`Region::reach`]).

use super::handovers;
use super::oracle::{recheck, OracleSettings};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use std::collections::{BTreeMap, BTreeSet};
use std::time::Instant;
use tetherplan::error::{Error, Result};
use tetherplan::math::{iso_xyz_rpy, Vec3};
use tetherplan::plan::Plan;
use tetherplan::regrasp::handover::default_positions;
use tetherplan::regrasp::{self, NoPlanCause, RegraspSettings};
use tetherplan::scene::Scene;
use tetherplan::task::arm::invalidity;
use tetherplan::task::steps::{Branches, Stepper, ToolAt};
use tetherplan::task::{PlanSettings, Task};
use tetherplan::world::World;

/// How much denser than the certifier's joint step the oracle re-checks.
pub const ORACLE_DENSITY: f64 = 5.0;

/// The robot (URDF `<robot name>`) of the paper's scenes, whose soak keeps the paper's
/// goal box ([`Region::Paper`]).
pub const PAPER_ROBOT: &str = "ur3_dual";

/// The paper's goal box (world, m): x, y, z ranges.
pub const PAPER_GOAL_BOX: [[f64; 2]; 3] = [[0.30, 0.50], [-0.20, 0.20], [1.28, 1.45]];

/// Edge (m) of the cells of a [`Region::reach`].
pub const REACH_CELL: f64 = 0.10;

/// Random arm configurations sampled per arm to find a [`Region::reach`].
pub const REACH_SAMPLES: usize = 20_000;

/// Largest tilt (from upright) of the tool in the soak's goals, and of the held tool in the
/// configurations that make a [`Region::reach`].
pub const MAX_TILT_DEG: f64 = 30.0;

/// The least drop (m) of a start cell's centre below the balancer's anchor.
const MIN_CABLE_DROP: f64 = 0.25;

/// Draws a [`Region::Reach`] task may take until its ends are [`holdable`]; after the last,
/// the task is planned as drawn (and its failure counted).
pub const MAX_DRAWS: usize = 50;

/// A cell of a [`Region::reach`]: its centre, and the arms that hold the tool in it.
#[derive(Debug, Clone, PartialEq)]
pub struct Cell {
    /// The cell's centre (world, m).
    pub centre: [f64; 3],
    /// Indices (in the world's groups) of the arms that hold the tool in the cell.
    pub arms: BTreeSet<usize>,
}

/// Where the soak draws the tool's starts and goals.
#[derive(Debug, Clone, PartialEq)]
pub enum Region {
    /// The paper's draws, kept for the paper's robot ([`PAPER_ROBOT`]): the tool hangs within
    /// ±5 cm (±3 cm in z) of the scene's start, and the goal lies in [`PAPER_GOAL_BOX`].
    Paper,
    /// Cells ([`REACH_CELL`] on a side) where the scene's arms hold the tool: the tool
    /// starts in a cell below the balancer's anchor and ends in one, both drawn uniformly
    /// inside the cell. Even task seeds draw a start and a goal that one arm both reaches;
    /// odd ones, where there is such a pair, a start that only some arms reach and a goal
    /// that only the others reach (a handover).
    Reach {
        /// The cells where the tool may start.
        starts: Vec<Cell>,
        /// The cells where the tool may end.
        goals: Vec<Cell>,
    },
}

/// Which region the soak uses: [`Region::for_scene`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum RegionChoice {
    /// [`Region::Paper`] on the paper's robot, else [`Region::reach`].
    Auto,
    /// Always [`Region::Paper`].
    Paper,
    /// Always [`Region::reach`].
    Reach,
}

impl Region {
    /// The region `choice` gives for `scene`.
    pub fn for_scene(scene: &Scene, choice: RegionChoice) -> Result<Region> {
        match choice {
            RegionChoice::Paper => Ok(Region::Paper),
            RegionChoice::Reach => Region::reach(scene),
            RegionChoice::Auto if scene.world.robot().name == PAPER_ROBOT => Ok(Region::Paper),
            RegionChoice::Auto => Region::reach(scene),
        }
    }

    /// The cells where the scene's arms hold the tool. For each arm, [`REACH_SAMPLES`]
    /// configurations drawn uniformly within its joint limits (seeded, so the region is the
    /// scene's), each holding the tool with one of the scene's grasps in turn; those with the
    /// tool within [`MAX_TILT_DEG`] of upright and no collision (links, obstacles, the tool;
    /// the cable is left to the tasks) mark the cell of the tool's centre as reached by the
    /// arm. A start cell also lies at least 0.25 m below the balancer's anchor.
    pub fn reach(scene: &Scene) -> Result<Region> {
        let world = &scene.world;
        let task = &scene.task;
        let stepper = Stepper::new(world, &scene.settings, false, task.approach_distance);
        let home = world.home_configuration();
        let cos_tilt = MAX_TILT_DEG.to_radians().cos();
        let per_arm: Vec<BTreeSet<[i64; 3]>> = world
            .groups()
            .par_iter()
            .enumerate()
            .map(|(arm, group)| {
                let mut rng = ChaCha8Rng::seed_from_u64(arm as u64);
                let base = world.arm_base_pose(group, &home);
                let checkers = task
                    .grasps
                    .iter()
                    .map(|g| stepper.holding_checker(group, g))
                    .collect::<Result<Vec<_>>>()?;
                let mut cells = BTreeSet::new();
                if task.grasps.is_empty() {
                    return Ok(cells);
                }
                let chain = group.chain();
                for i in 0..REACH_SAMPLES {
                    let q: Vec<f64> = chain
                        .lower()
                        .iter()
                        .zip(chain.upper())
                        .map(|(&lo, &hi)| rng.random_range(lo..=hi))
                        .collect();
                    let k = i % task.grasps.len();
                    let tool = base * chain.fk(&q) * task.grasps[k].pose.inverse();
                    if (tool.rotation * Vec3::z()).z < cos_tilt || checkers[k].explain(&q).is_some()
                    {
                        continue;
                    }
                    cells.insert(cell_of(&tool.translation.vector));
                }
                Ok(cells)
            })
            .collect::<Result<_>>()?;
        let mut arms: BTreeMap<[i64; 3], BTreeSet<usize>> = BTreeMap::new();
        for (arm, cells) in per_arm.iter().enumerate() {
            for &c in cells {
                arms.entry(c).or_default().insert(arm);
            }
        }
        let goals: Vec<Cell> = arms
            .into_iter()
            .map(|(c, arms)| Cell {
                centre: c.map(|i| i as f64 * REACH_CELL),
                arms,
            })
            .collect();
        let ceiling = world.tether().anchor.z - MIN_CABLE_DROP;
        let starts = goals
            .iter()
            .filter(|c| c.centre[2] <= ceiling)
            .cloned()
            .collect();
        Ok(Region::Reach { starts, goals })
    }

    /// Whether some start cell and goal cell have no arm in common (a task between them
    /// needs a handover). Always `false` for [`Region::Paper`].
    fn has_handover_pairs(&self) -> bool {
        match self {
            Region::Paper => false,
            Region::Reach { starts, goals } => starts
                .iter()
                .any(|s| goals.iter().any(|g| s.arms.is_disjoint(&g.arms))),
        }
    }

    /// The region in words, for the report: the paper's box, or the cells' bounds and which
    /// arms reach them.
    pub fn describe(&self, arm_names: &[&str]) -> String {
        match self {
            Region::Paper => format!(
                "region: the paper's (the start within ±5 cm of the scene's, ±3 cm in z; \
                 goals in x {:.2}–{:.2}, y {:.2}–{:.2}, z {:.2}–{:.2} m)",
                PAPER_GOAL_BOX[0][0],
                PAPER_GOAL_BOX[0][1],
                PAPER_GOAL_BOX[1][0],
                PAPER_GOAL_BOX[1][1],
                PAPER_GOAL_BOX[2][0],
                PAPER_GOAL_BOX[2][1]
            ),
            Region::Reach { starts, goals } => format!(
                "region: where the arms hold the tool ({:.2} m cells, tilt ≤ {MAX_TILT_DEG}°): \
                 starts in {}; goals in {}",
                REACH_CELL,
                describe_cells(starts, arm_names),
                describe_cells(goals, arm_names)
            ),
        }
    }
}

/// The index of the [`REACH_CELL`] that holds `p`.
fn cell_of(p: &Vec3) -> [i64; 3] {
    [p.x, p.y, p.z].map(|v| (v / REACH_CELL).round() as i64)
}

/// `N cells (x a–b, y c–d, z e–f m; ARM only n, ..., both n)`.
fn describe_cells(cells: &[Cell], arm_names: &[&str]) -> String {
    if cells.is_empty() {
        return "no cell".to_string();
    }
    let bound = |axis: usize| {
        let values = cells.iter().map(|c| c.centre[axis]);
        let low = values.clone().fold(f64::INFINITY, f64::min) - REACH_CELL / 2.0;
        let high = values.fold(f64::NEG_INFINITY, f64::max) + REACH_CELL / 2.0;
        format!("{low:.2}–{high:.2}")
    };
    let mut by_arms: BTreeMap<&BTreeSet<usize>, usize> = BTreeMap::new();
    for c in cells {
        *by_arms.entry(&c.arms).or_default() += 1;
    }
    let reach = by_arms
        .iter()
        .map(|(arms, n)| {
            let names: Vec<&str> = arms
                .iter()
                .map(|&a| arm_names.get(a).copied().unwrap_or("?"))
                .collect();
            if arms.len() == 1 {
                format!("{} only {n}", names.join(""))
            } else {
                format!("{} {n}", names.join(" and "))
            }
        })
        .collect::<Vec<_>>()
        .join(", ");
    format!(
        "{} cells (x {}, y {}, z {} m; {reach})",
        cells.len(),
        bound(0),
        bound(1),
        bound(2)
    )
}

/// What the soak found.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SoakCounts {
    /// Tasks run.
    pub tasks: usize,
    /// Tasks that returned a plan.
    pub plans: usize,
    /// Returned plans that hand the tool from one arm to the other at least once.
    pub handover_plans: usize,
    /// Returned plans that the oracle (or their own certificate) found unsafe: θ above the
    /// threshold, the cable touched, a collision, a joint limit or a jump.
    pub violations: usize,
    /// The seed of each task with a violation and what was found.
    pub violating: Vec<(u64, String)>,
    /// The tasks without a plan, by cause.
    pub failures: BTreeMap<NoPlanCause, usize>,
    /// The planning time (s) of every task, planned or not, in task order.
    pub times_s: Vec<f64>,
    /// Draws of [`Region::Reach`] tasks put back because an end was not [`holdable`].
    pub redrawn: usize,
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

    /// The report: failures by cause, the time per task, `handovers: H of P plans`, then
    /// `plans: P/N, violations: V`.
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
            "redrawn: {} draws (the tool blocked where it hangs, or held at neither end by \
             the arms the task is drawn for)\n",
            self.redrawn
        ));
        out.push_str(&format!(
            "handovers: {} of {} plans\n",
            self.handover_plans, self.plans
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
    /// A plan: its number of handovers, and the first fault found in it (`None`: safe).
    Planned(usize, Option<String>),
    /// No plan, for this cause (and why, in the planner's words).
    Unplanned(NoPlanCause, String),
}

impl std::fmt::Display for Outcome {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Outcome::Planned(handovers, None) => write!(f, "planned, {handovers} handovers"),
            Outcome::Planned(handovers, Some(fault)) => {
                write!(f, "planned, {handovers} handovers, UNSAFE: {fault}")
            }
            Outcome::Unplanned(cause, why) => write!(f, "no plan ({}): {why}", cause.describe()),
        }
    }
}

/// Plans `tasks` random constrained tasks on `scene`, drawn from `region`: the tool hangs
/// under the balancer (moved above it) at a random roll (0°–90°), the goal is a random pose
/// tilted at most [`MAX_TILT_DEG`] and turned at random about the vertical, the planner's
/// seed is random; task `i` draws everything from `seed + i`, so a run is reproducible.
/// Each returned plan is re-checked by the oracle at [`ORACLE_DENSITY`] times the
/// certifier's density.
///
/// # Errors
/// [`Error::Invalid`] for a region without a start or a goal cell (no arm holds the tool
/// anywhere: `tetherplan check` says why).
pub fn soak(scene: &Scene, region: &Region, tasks: usize, seed: u64) -> Result<SoakCounts> {
    if let Region::Reach { starts, goals } = region {
        if starts.is_empty() || goals.is_empty() {
            return Err(empty());
        }
    }
    // The default handover positions depend on the robot and its home only, not on the
    // tasks' anchors: found once, not once per task.
    let mut settings = scene.regrasp_settings()?;
    if settings.handover.positions.is_none() {
        settings.handover.positions = Some(default_positions(&scene.world)?);
    }
    let outcomes: Vec<(u64, Outcome, f64, usize)> = (0..tasks)
        .into_par_iter()
        .map(|i| {
            let task_seed = seed.wrapping_add(i as u64);
            soak_task(scene, &settings, region, task_seed)
                .map(|(outcome, time, redrawn)| (task_seed, outcome, time, redrawn))
        })
        .collect::<Result<_>>()?;
    let mut counts = SoakCounts {
        tasks,
        ..SoakCounts::default()
    };
    for (task_seed, outcome, time, redrawn) in outcomes {
        counts.times_s.push(time);
        counts.redrawn += redrawn;
        match outcome {
            Outcome::Planned(handovers, fault) => {
                counts.plans += 1;
                if handovers > 0 {
                    counts.handover_plans += 1;
                }
                if let Some(why) = fault {
                    counts.violating.push((task_seed, why));
                }
            }
            Outcome::Unplanned(cause, _) => *counts.failures.entry(cause).or_default() += 1,
        }
    }
    counts.violations = counts.violating.len();
    Ok(counts)
}

/// The error of a region without a start or a goal cell.
fn empty() -> Error {
    Error::Invalid {
        field: "task.grasps".to_string(),
        message: "no arm holds the tool with these grasps anywhere, upright and clear of \
                  collisions: the soak has no region to draw tasks from (`tetherplan check` \
                  says why)"
            .to_string(),
    }
}

/// A point drawn uniformly inside `cell`.
fn inside(rng: &mut ChaCha8Rng, cell: &Cell) -> Vec3 {
    let h = REACH_CELL / 2.0;
    let [x, y, z] = cell.centre;
    Vec3::new(
        x + rng.random_range(-h..h),
        y + rng.random_range(-h..h),
        z + rng.random_range(-h..h),
    )
}

/// The start position, start roll (rad) and goal position of a task of `region` (see
/// [`Region`]), drawn in this order; `None` when the region has no start or no goal cell.
fn draw_places(
    rng: &mut ChaCha8Rng,
    region: &Region,
    scene: &Scene,
    seed: u64,
) -> Option<(Vec3, f64, Vec3)> {
    let draw_roll = |rng: &mut ChaCha8Rng| rng.random_range(0.0..90f64).to_radians();
    match region {
        Region::Paper => {
            let hang = scene.task.start.translation.vector
                + Vec3::new(
                    rng.random_range(-0.05..0.05),
                    rng.random_range(-0.05..0.05),
                    rng.random_range(-0.03..0.03),
                );
            let roll = draw_roll(rng);
            let [x, y, z] = PAPER_GOAL_BOX.map(|[lo, hi]| rng.random_range(lo..hi));
            Some((hang, roll, Vec3::new(x, y, z)))
        }
        Region::Reach { starts, goals } => {
            if starts.is_empty() || goals.is_empty() {
                return None;
            }
            let wanted = |s: &Cell, g: &Cell| (seed % 2 == 1) == s.arms.is_disjoint(&g.arms);
            let paired: Vec<&Cell> = starts
                .iter()
                .filter(|s| goals.iter().any(|g| wanted(s, g)))
                .collect();
            let (start, goal) = match paired.as_slice() {
                // No pair of the kind wanted: any start, any goal.
                [] => (
                    &starts[rng.random_range(0..starts.len())],
                    &goals[rng.random_range(0..goals.len())],
                ),
                paired => {
                    let start = paired[rng.random_range(0..paired.len())];
                    let fitting: Vec<&Cell> = goals.iter().filter(|g| wanted(start, g)).collect();
                    (start, fitting[rng.random_range(0..fitting.len())])
                }
            };
            let hang = inside(rng, start);
            let roll = draw_roll(rng);
            Some((hang, roll, inside(rng, goal)))
        }
    }
}

/// One random task, planned with `regrasp_settings` (their handover positions found): how it
/// ended, its planning time (s), and how many of its draws were put back (see
/// [`MAX_DRAWS`]).
fn soak_task(
    scene: &Scene,
    regrasp_settings: &RegraspSettings,
    region: &Region,
    seed: u64,
) -> Result<(Outcome, f64, usize)> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut task = scene.task.clone();
    let mut settings = scene.settings.clone();
    task.constrained = true;
    let mut draws = 0;
    let world = loop {
        draws += 1;
        let (hang, roll, goal) = draw_places(&mut rng, region, scene, seed).ok_or_else(empty)?;
        let world = scene.world.clone().with_anchor(Vec3::new(
            hang.x,
            hang.y,
            scene.world.tether().anchor.z,
        ))?;
        task.start = iso_xyz_rpy([hang.x, hang.y, hang.z], [roll, 0.0, 0.0]);
        let tilt = MAX_TILT_DEG.to_radians();
        task.goal = iso_xyz_rpy(
            [goal.x, goal.y, goal.z],
            [
                rng.random_range(-tilt..tilt),
                rng.random_range(-tilt..tilt),
                rng.random_range(-std::f64::consts::PI..std::f64::consts::PI),
            ],
        );
        let kept = match region {
            Region::Paper => true,
            Region::Reach { .. } => {
                draws == MAX_DRAWS
                    || holdable(
                        &world,
                        &task,
                        &scene.settings,
                        region,
                        regrasp_settings.max_grasps,
                        seed % 2 == 1,
                    )?
            }
        };
        if kept {
            break world;
        }
    };
    settings.planner.seed = rng.random();
    let started = Instant::now();
    let outcome = regrasp::plan_or_cause(&world, &task, &settings, regrasp_settings)?;
    let time = started.elapsed().as_secs_f64();
    let outcome = match outcome {
        Ok(plan) => Outcome::Planned(
            handovers(&plan),
            violation(&world, &plan, &settings.certify),
        ),
        Err(no) => Outcome::Unplanned(no.cause, no.why),
    };
    tracing::info!(seed, time_s = time, draws, "soak task: {outcome}");
    Ok((outcome, time, draws - 1))
}

/// Whether a drawn task's ends are ones the soak means to plan: the tool hangs at
/// `task.start` clear of the robot at home (with its cable); some arm picks it there (a
/// valid straight approach to one of the first `max_grasps` of the task's grasps, those the
/// regrasp graph uses) and some arm places it at `task.goal` (holding it there with θ below
/// the threshold, and retreating straight), as the planner's own node tests decide. With
/// `handover` (odd task seeds), no arm does both with one grasp, when the region has start
/// and goal cells that no arm shares at all; else some arm does.
fn holdable(
    world: &World,
    task: &Task,
    settings: &PlanSettings,
    region: &Region,
    max_grasps: usize,
    handover: bool,
) -> Result<bool> {
    let home = world.home_configuration();
    if invalidity(world, settings, true, &home, ToolAt::Free(task.start))?.is_some() {
        return Ok(false);
    }
    let before = Stepper::new(world, settings, true, task.approach_distance);
    let after = Stepper::new(world, settings, true, task.approach_distance).after_grasp();
    let found = |test: Result<Vec<Vec<Vec<f64>>>>| match test {
        Ok(_) => Ok(true),
        Err(Error::NoPlan { .. }) => Ok(false),
        Err(other) => Err(other),
    };
    let handover = handover && region.has_handover_pairs();
    let (mut picks, mut places) = (false, false);
    for group in world.groups() {
        let at_start = before.resting_checker(group, &task.start)?;
        let at_goal = after.resting_checker(group, &task.goal)?;
        for grasp in task.grasps.iter().take(max_grasps) {
            let picked =
                found(before.approaches(group, &task.start, grasp, &at_start, Branches::First))?;
            if !picked && !(handover && !places) {
                continue;
            }
            let hold = after.holding_checker(group, grasp)?;
            let placed = found(after.target_branches_with(
                group,
                grasp,
                &task.goal,
                &hold,
                Some(&at_goal),
                Branches::First,
            ))?;
            if picked && placed {
                return Ok(!handover);
            }
            (picks, places) = (picks || picked, places || placed);
        }
    }
    Ok(handover && picks && places)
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
