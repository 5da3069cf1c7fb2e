//! `tetherplan bench mbm`: the Panda MotionBenchMaker problems that VAMP ships, planned with
//! tetherplan's single-arm RRTConnect query.
//!
//! A problem file ([`ProblemFile::load`]) holds sets of problems (`table_pick`, `box`,
//! `cage`, ...), each a start, goals and obstacles (spheres, cylinders, boxes), in the JSON
//! layout of VAMP's `resources/problem_tar_to_pkl_json.py`; `scripts/mbm_problems.py` makes it
//! from VAMP's `resources/panda/problems.tar.bz2`. The robot is the Panda of
//! `example-robot-data` ([`panda_world`]: its URDF's convex hulls and its SRDF's collision
//! pairs, planning margin 0, the fingers open as its SRDF has them).
//!
//! Each problem is planned as [`ArmCall::plan_qpos`] plans it, without the certifier and the
//! timing that follow: [`ArmCall::motion`] builds the free motion (the arm's checker with the
//! problem's obstacles, no tool), and [`FreeMotion::plan`] is the query that is timed — the
//! straight motion when it is valid, else OMPL's RRTConnect on one thread, range 1.0, motions
//! checked every 1/32 rad (VAMP's Panda settings), no simplification (VAMP's planning time
//! excludes its simplifier too). A problem is valid when its start and goal are within the
//! joint limits and valid for that checker; only valid ones are planned. Each problem's seed
//! is [`run_seed`]`(base seed, set, index, 0)`, so a run is reproducible problem by problem.
//!
//! [`ArmCall::plan_qpos`]: tetherplan::task::arm::ArmCall::plan_qpos
//! [`FreeMotion::plan`]: tetherplan::motion::free::FreeMotion::plan

use super::task::run_seed;
use crate::error::{CliError, Result};
use nalgebra::{Quaternion, UnitQuaternion};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;
use tetherplan::error::Error;
use tetherplan::scene::{
    BalancerConfig, GroupConfig, IkKind, ObstacleConfig, Pose, Shape, ToolConfig, ToolShape,
};
use tetherplan::task::arm::ArmCall;
use tetherplan::task::steps::ToolAt;
use tetherplan::task::PlanSettings;
use tetherplan::world::{set_arm, World, WorldBuilder};

/// The MotionBenchMaker sets of the Panda, in VAMP's order; a file's sets are run in this
/// order, any others after them by name.
pub const MBM_SETS: [&str; 7] = [
    "table_pick",
    "table_under_pick",
    "box",
    "bookshelf_small",
    "bookshelf_tall",
    "bookshelf_thin",
    "cage",
];

/// The arm's group: `panda_link0` to `panda_hand_tcp` (the SRDF's end effector).
pub const PANDA_ARM: &str = "panda_arm";

/// Each finger's opening (m) in every configuration of the suite: the URDF's upper limit.
pub const PANDA_FINGERS_OPEN: f64 = 0.04;

/// The Panda's files under the fetched robots (`scripts/fetch-robots.sh`):
/// `example-robot-data`'s `panda_description`, URDF and SRDF.
pub const PANDA_FILES: [&str; 2] = [
    "example-robot-data/robots/panda_description/urdf/panda.urdf",
    "example-robot-data/robots/panda_description/srdf/panda.srdf",
];

/// One problem: the arm's start and goals (joint values in the file's joint order) and the
/// obstacles.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// Its index in the set (the number of VAMP's `sceneNNNN.yaml`).
    pub index: u32,
    /// The arm's start.
    pub start: Vec<f64>,
    /// The arm's goals: the motion may end at any of them.
    pub goals: Vec<Vec<f64>>,
    /// The obstacles, world frame (the Panda's base at the origin).
    pub obstacles: Vec<ObstacleConfig>,
}

/// A named set of problems.
#[derive(Debug, Clone, PartialEq)]
pub struct ProblemSet {
    /// Its name (`table_pick`, ...).
    pub name: String,
    /// Its problems, in the file's order.
    pub problems: Vec<Problem>,
}

/// A problem file: the arm's joint names and the sets.
#[derive(Debug, Clone, PartialEq)]
pub struct ProblemFile {
    /// The file it was read from.
    pub file: PathBuf,
    /// The names of the arm's joints, in the order of every start and goal.
    pub joints: Vec<String>,
    /// The sets, [`MBM_SETS`] first in their order, any others after them by name.
    pub sets: Vec<ProblemSet>,
}

#[derive(Deserialize)]
struct RawFile {
    robot: String,
    joints: Vec<String>,
    problems: BTreeMap<String, Vec<RawProblem>>,
}

#[derive(Deserialize)]
struct RawProblem {
    index: u32,
    start: Vec<f64>,
    goals: Vec<Vec<f64>>,
    #[serde(default)]
    sphere: Vec<RawSphere>,
    #[serde(default)]
    cylinder: Vec<RawCylinder>,
    #[serde(default, rename = "box")]
    boxes: Vec<RawBox>,
}

#[derive(Deserialize)]
struct RawSphere {
    name: String,
    position: [f64; 3],
    radius: f64,
}

#[derive(Deserialize)]
struct RawCylinder {
    name: String,
    position: [f64; 3],
    orientation_quat_xyzw: [f64; 4],
    radius: f64,
    length: f64,
}

#[derive(Deserialize)]
struct RawBox {
    name: String,
    position: [f64; 3],
    orientation_quat_xyzw: [f64; 4],
    half_extents: [f64; 3],
}

impl ProblemFile {
    /// Reads and checks the problem file at `path`.
    ///
    /// # Errors
    /// [`tetherplan::Error::Io`] when it cannot be read; [`CliError::Problems`] naming the
    /// file and the field (`problems.box[3].cylinder[0].radius`) for malformed JSON, a
    /// missing or mistyped field, a robot other than `panda`, a start or goal with the wrong
    /// number of values or a value not finite, a problem without goals, a length that is
    /// not positive or a rotation that is not one.
    pub fn load(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        Self::parse(&text, path)
    }

    /// Parses and checks problem JSON `text`; `file` names it in errors.
    ///
    /// # Errors
    /// As [`ProblemFile::load`], but for reading.
    pub fn parse(text: &str, file: &Path) -> Result<Self> {
        let fail = |field: String, message: String| CliError::Problems {
            file: file.to_path_buf(),
            field,
            message,
        };
        let mut deserializer = serde_json::Deserializer::from_str(text);
        let raw: RawFile = serde_path_to_error::deserialize(&mut deserializer).map_err(|e| {
            let field = e.path().to_string();
            fail(field, e.into_inner().to_string())
        })?;
        deserializer
            .end()
            .map_err(|e| fail(String::new(), e.to_string()))?;
        if raw.robot != "panda" {
            return Err(fail(
                "robot".into(),
                format!("`{}`: the suite is the Panda's (`panda`)", raw.robot),
            ));
        }
        let dof = raw.joints.len();
        let mut sets = Vec::new();
        for (name, problems) in raw.problems {
            let problems = problems
                .into_iter()
                .enumerate()
                .map(|(i, p)| problem(p, dof, &format!("problems.{name}[{i}]")))
                .collect::<std::result::Result<Vec<_>, _>>()
                .map_err(|(field, message)| fail(field, message))?;
            sets.push(ProblemSet { name, problems });
        }
        sets.sort_by_key(|s| {
            let known = MBM_SETS.iter().position(|&n| n == s.name);
            (known.unwrap_or(MBM_SETS.len()), s.name.clone())
        });
        Ok(ProblemFile {
            file: file.to_path_buf(),
            joints: raw.joints,
            sets,
        })
    }

    /// The sets called `names`, in the file's order; every set when `names` is empty.
    ///
    /// # Errors
    /// [`CliError::Argument`] (`--sets`) for a name that is no set of the file, listing them.
    pub fn select(&self, names: &[String]) -> Result<Vec<&ProblemSet>> {
        if let Some(unknown) = names
            .iter()
            .find(|n| !self.sets.iter().any(|s| &s.name == *n))
        {
            let known: Vec<&str> = self.sets.iter().map(|s| s.name.as_str()).collect();
            return Err(CliError::argument(
                "--sets",
                format!(
                    "no set `{unknown}` in {}; its sets: {}",
                    self.file.display(),
                    known.join(", ")
                ),
            ));
        }
        Ok(self
            .sets
            .iter()
            .filter(|s| names.is_empty() || names.contains(&s.name))
            .collect())
    }
}

/// A field's path and what is wrong with it.
type FieldError = (String, String);

/// The checked problem of `raw` (`dof` values a configuration), `at` its field path.
fn problem(raw: RawProblem, dof: usize, at: &str) -> std::result::Result<Problem, FieldError> {
    configuration(&raw.start, dof, &format!("{at}.start"))?;
    if raw.goals.is_empty() {
        return Err((format!("{at}.goals"), "no goal".into()));
    }
    for (i, goal) in raw.goals.iter().enumerate() {
        configuration(goal, dof, &format!("{at}.goals[{i}]"))?;
    }
    let mut obstacles = Vec::new();
    for (i, s) in raw.sphere.into_iter().enumerate() {
        let at = format!("{at}.sphere[{i}]");
        positive(s.radius, &format!("{at}.radius"))?;
        obstacles.push(ObstacleConfig {
            name: s.name,
            shape: Shape::Sphere { radius: s.radius },
            pose: pose(s.position, [0.0, 0.0, 0.0, 1.0], &at)?,
        });
    }
    for (i, c) in raw.cylinder.into_iter().enumerate() {
        let at = format!("{at}.cylinder[{i}]");
        positive(c.radius, &format!("{at}.radius"))?;
        positive(c.length, &format!("{at}.length"))?;
        obstacles.push(ObstacleConfig {
            name: c.name,
            shape: Shape::Cylinder {
                radius: c.radius,
                length: c.length,
            },
            pose: pose(c.position, c.orientation_quat_xyzw, &at)?,
        });
    }
    for (i, b) in raw.boxes.into_iter().enumerate() {
        let at = format!("{at}.box[{i}]");
        for (k, h) in b.half_extents.iter().enumerate() {
            positive(*h, &format!("{at}.half_extents[{k}]"))?;
        }
        obstacles.push(ObstacleConfig {
            name: b.name,
            shape: Shape::Box {
                size: b.half_extents.map(|h| 2.0 * h),
            },
            pose: pose(b.position, b.orientation_quat_xyzw, &at)?,
        });
    }
    Ok(Problem {
        index: raw.index,
        start: raw.start,
        goals: raw.goals,
        obstacles,
    })
}

/// Checks that `q` has `dof` finite values.
fn configuration(q: &[f64], dof: usize, at: &str) -> std::result::Result<(), FieldError> {
    if q.len() != dof {
        return Err((
            at.into(),
            format!("{} values, the file has {dof} joints", q.len()),
        ));
    }
    match q.iter().position(|v| !v.is_finite()) {
        Some(i) => Err((format!("{at}[{i}]"), "not a finite number".into())),
        None => Ok(()),
    }
}

/// Checks that `value` is a finite length above 0.
fn positive(value: f64, at: &str) -> std::result::Result<(), FieldError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err((at.into(), format!("{value}: not a length above 0")))
    }
}

/// The pose of `position` and quaternion `xyzw` (normalized), `at` the object's path.
fn pose(position: [f64; 3], xyzw: [f64; 4], at: &str) -> std::result::Result<Pose, FieldError> {
    if let Some(i) = position.iter().position(|v| !v.is_finite()) {
        return Err((format!("{at}.position[{i}]"), "not a finite number".into()));
    }
    let [x, y, z, w] = xyzw;
    let norm = xyzw.iter().map(|v| v * v).sum::<f64>().sqrt();
    if !(norm.is_finite() && (norm - 1.0).abs() < 1e-3) {
        return Err((
            format!("{at}.orientation_quat_xyzw"),
            format!("{xyzw:?}: not a unit quaternion (length {norm})"),
        ));
    }
    let (roll, pitch, yaw) =
        UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z)).euler_angles();
    Ok(Pose {
        xyz: position,
        rpy_deg: [roll, pitch, yaw].map(f64::to_degrees),
    })
}

/// The Panda of `example-robot-data` from `urdf` and `srdf`, its arm [`PANDA_ARM`] with
/// numeric IK, the fingers at [`PANDA_FINGERS_OPEN`], planning margin 0 and no obstacle. A world needs a tool and a balancer: the
/// paper's screwdriver hangs 5 m away, and the suite plans without it ([`ToolAt::Absent`]).
///
/// # Errors
/// The world builder's ([`WorldBuilder::build`]): files that do not load, links missing.
pub fn panda_world(urdf: &Path, srdf: &Path) -> Result<World> {
    let far = [5.0, 0.0, 0.3];
    let world = WorldBuilder::new()
        .urdf_file(urdf)
        .srdf_file(srdf)
        .group(GroupConfig {
            name: PANDA_ARM.into(),
            base_link: "panda_link0".into(),
            tip_link: "panda_hand_tcp".into(),
            ik: IkKind::Numeric,
            home_deg: vec![0.0, -45.0, 0.0, -135.0, 0.0, 90.0, 45.0],
            max_acceleration_deg_s2: 180.0,
            // Open as far as the URDF lets them (MotionBenchMaker's Panda holds them at
            // 0.065 m, beyond this one's limit).
            finger_joints: vec!["panda_finger_joint1".into()],
            fingers_open: vec![PANDA_FINGERS_OPEN],
            fingers_closed: vec![0.0],
        })
        .tool(ToolConfig {
            name: "screwdriver".into(),
            mass_kg: 0.3,
            center_of_mass: [0.0, 0.0, -0.03],
            connection_point: [0.0, 0.0, 0.075],
            shapes: vec![ToolShape {
                shape: Shape::Cylinder {
                    radius: 0.016,
                    length: 0.15,
                },
                pose: Pose::default(),
            }],
            start: Pose {
                xyz: far,
                rpy_deg: [0.0; 3],
            },
        })
        .balancer(BalancerConfig::new([far[0], far[1], far[2] + 0.5]))
        .planning_margin(0.0)
        .build()?;
    Ok(world)
}

/// How the suite is planned.
#[derive(Debug, Clone, PartialEq)]
pub struct MbmSettings {
    /// The base seed of every problem's seed ([`run_seed`]).
    pub seed: u64,
    /// Time limit of one query (s).
    pub time_limit_s: f64,
    /// RRTConnect's range (rad).
    pub range: f64,
    /// The longest joint-space step between checked states of a motion (rad).
    pub joint_step: f64,
}

impl Default for MbmSettings {
    /// VAMP's Panda settings: range 1.0, a step of 1/32 rad; seed 1, 10 s a query.
    fn default() -> Self {
        MbmSettings {
            seed: 1,
            time_limit_s: 10.0,
            range: 1.0,
            joint_step: 1.0 / 32.0,
        }
    }
}

impl MbmSettings {
    /// The plan settings of the problem with seed `seed`: RRTConnect with the range, no
    /// simplification, the straight motion first, the joint step both as the planner's and
    /// the straight motion's resolution.
    pub fn plan_settings(&self, seed: u64) -> PlanSettings {
        let mut settings = PlanSettings::default();
        settings.planner.planner = "RRTConnect".into();
        settings.planner.params = vec![("range".into(), self.range.to_string())];
        settings.planner.time_limit_s = self.time_limit_s;
        settings.planner.max_iterations = 0;
        settings.planner.simplify = false;
        settings.planner.seed = seed;
        // Coarser than any step: `free::planner_settings` lowers it to the joint step.
        settings.planner.resolution = 0.5;
        settings.certify.max_joint_step = self.joint_step;
        settings.straight_first = true;
        settings
    }
}

/// What one problem gave.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ProblemRun {
    /// The set's name.
    pub set: String,
    /// The problem's index.
    pub index: u32,
    /// The seed it was planned with.
    pub seed: u64,
    /// Why the problem is invalid (start or goal outside the limits or in collision);
    /// `None` for a valid problem, which was planned.
    pub invalid: Option<String>,
    /// Whether the query found a path.
    pub solved: bool,
    /// The states of the path found (2: the straight motion); 0 when none was.
    pub waypoints: usize,
    /// Wall time of the query (s); 0 for an invalid problem.
    pub time_s: f64,
}

/// Plans every problem of `sets` in `world` (its arm [`PANDA_ARM`]) with `settings`, one
/// after the other on this thread, `on_set` called after each set.
///
/// # Errors
/// [`CliError::Problems`] naming the problem for an obstacle the world refuses (a duplicate
/// name), and for joints of the file that are not the arm's; errors of the planner other
/// than finding no path.
pub fn run(
    world: &World,
    file: &ProblemFile,
    sets: &[&ProblemSet],
    settings: &MbmSettings,
    mut on_set: impl FnMut(&ProblemSet, &[ProblemRun]),
) -> Result<Vec<ProblemRun>> {
    let group = world.arm(PANDA_ARM)?;
    let chain = group.chain();
    let arm_joints: Vec<&str> = chain.joints().iter().map(|j| j.name.as_str()).collect();
    if file.joints != arm_joints {
        return Err(CliError::Problems {
            file: file.file.clone(),
            field: "joints".into(),
            message: format!(
                "{:?}: the arm's joints are {arm_joints:?}, in that order",
                file.joints
            ),
        });
    }
    let mut runs = Vec::new();
    for set in sets {
        let first = runs.len();
        for (i, problem) in set.problems.iter().enumerate() {
            let seed = run_seed(settings.seed, &set.name, &problem.index.to_string(), 0);
            let scene = world
                .clone()
                .with_obstacles(problem.obstacles.iter().cloned())
                .map_err(|e| CliError::Problems {
                    file: file.file.clone(),
                    field: format!("problems.{}[{i}]", set.name),
                    message: e.to_string(),
                })?;
            let plan_settings = settings.plan_settings(seed);
            let outcome = plan_problem(&scene, &plan_settings, problem)?;
            runs.push(ProblemRun {
                set: set.name.clone(),
                index: problem.index,
                seed,
                invalid: outcome.invalid,
                solved: outcome.waypoints > 0,
                waypoints: outcome.waypoints,
                time_s: outcome.time_s,
            });
        }
        on_set(set, &runs[first..]);
    }
    Ok(runs)
}

/// What planning one problem gave.
struct Outcome {
    /// Why it is invalid; `None` when it was planned.
    invalid: Option<String>,
    /// The states of the path found; 0 when none was.
    waypoints: usize,
    /// The query's wall time (s).
    time_s: f64,
}

/// Plans `problem` in `scene`.
fn plan_problem(scene: &World, settings: &PlanSettings, problem: &Problem) -> Result<Outcome> {
    let group = scene.arm(PANDA_ARM)?;
    let invalid = |why: String| {
        Ok(Outcome {
            invalid: Some(why),
            waypoints: 0,
            time_s: 0.0,
        })
    };
    let mut q = scene.home_configuration();
    set_arm(&mut q, group.chain(), &problem.start);
    let call = match ArmCall::new(scene, settings, false, &q, ToolAt::Absent) {
        Ok(call) => call,
        Err(Error::Invalid { message, .. }) => return invalid(format!("start: {message}")),
        Err(e) => return Err(e.into()),
    };
    // VAMP's rule: valid when the start is and any goal is; the query may end at any valid
    // goal.
    let (mut motion, mut goals, mut why) = (None, Vec::new(), Vec::new());
    for goal in &problem.goals {
        match call.motion(group, goal) {
            Ok(m) => match m.checker.explain(goal) {
                Some(reason) => why.push(format!("goal: {reason}")),
                None => {
                    goals.push(goal.clone());
                    motion.get_or_insert(m);
                }
            },
            Err(Error::Invalid { message, .. }) => why.push(format!("goal: {message}")),
            Err(e) => return Err(e.into()),
        }
    }
    let Some(mut motion) = motion else {
        return invalid(why.join("; "));
    };
    if let Some(reason) = motion.checker.explain(&motion.start) {
        return invalid(format!("start: {reason}"));
    }
    motion.goals = goals;
    let started = Instant::now();
    let result = motion.plan();
    let time_s = started.elapsed().as_secs_f64();
    let waypoints = match result {
        Ok(path) => path.len(),
        Err(Error::NoPlan { .. }) => 0,
        Err(e) => return Err(e.into()),
    };
    Ok(Outcome {
        invalid: None,
        waypoints,
        time_s,
    })
}

/// What one set gave.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SetSummary {
    /// The set's name.
    pub set: String,
    /// Its problems.
    pub problems: usize,
    /// Its valid problems (planned).
    pub valid: usize,
    /// The valid problems the query solved.
    pub solved: usize,
    /// The median query time of the solved problems (s), as pandas' `describe` interpolates
    /// it (VAMP's `evaluate_mbm.py` reports that); `None` when none was solved.
    pub median_s: Option<f64>,
    /// Their 95th percentile (s), likewise.
    pub p95_s: Option<f64>,
}

/// The summary of one set's `runs`.
pub fn summarize(set: &str, runs: &[ProblemRun]) -> SetSummary {
    let mut times: Vec<f64> = runs.iter().filter(|r| r.solved).map(|r| r.time_s).collect();
    times.sort_by(f64::total_cmp);
    SetSummary {
        set: set.to_string(),
        problems: runs.len(),
        valid: runs.iter().filter(|r| r.invalid.is_none()).count(),
        solved: times.len(),
        median_s: quantile(&times, 0.5),
        p95_s: quantile(&times, 0.95),
    }
}

/// The `p` quantile of `sorted`, linearly interpolated between the nearest ranks (pandas'
/// and numpy's default); `None` when it is empty.
///
/// ```
/// use tetherplan_cli::bench::mbm::quantile;
/// assert_eq!(quantile(&[1.0, 2.0, 3.0, 4.0], 0.5), Some(2.5));
/// assert_eq!(quantile(&[1.0, 2.0, 3.0, 4.0], 0.75), Some(3.25));
/// assert_eq!(quantile(&[], 0.5), None);
/// ```
pub fn quantile(sorted: &[f64], p: f64) -> Option<f64> {
    let last = sorted.len().checked_sub(1)?;
    let position = p * last as f64;
    let below = position.floor() as usize;
    let above = position.ceil() as usize;
    let t = position - below as f64;
    Some(sorted[below] + (sorted[above.min(last)] - sorted[below]) * t)
}

/// The table of `summaries`: per set problems, valid, solved, median and p95 query time.
pub fn render_table(summaries: &[SetSummary]) -> String {
    let ms = |t: Option<f64>| t.map_or("-".to_string(), |t| format!("{:.3}", t * 1e3));
    let mut out = format!(
        "{:<18} {:>8} {:>6} {:>7} {:>10} {:>10}\n",
        "set", "problems", "valid", "solved", "median ms", "p95 ms"
    );
    for s in summaries {
        out += &format!(
            "{:<18} {:>8} {:>6} {:>7} {:>10} {:>10}\n",
            s.set,
            s.problems,
            s.valid,
            s.solved,
            ms(s.median_s),
            ms(s.p95_s)
        );
    }
    out
}
