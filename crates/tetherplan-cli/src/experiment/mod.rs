//! The paper's experiment (its Table 1): 5 goal pitches × 8 start rolls × {constrained,
//! unconstrained}, each task planned with the regrasp planner and labelled twice: by the
//! independent checker ([`Cell::label`], ours: every check counts), and by the paper's own
//! criterion ([`Cell::paper_label`]: only a bend past θ, the cable hit before the grasp and
//! no plan fail), from θ re-checked over the whole plan and the cable before the grasp
//! ([`oracle::paper_findings`]).
//!
//! A cell's start pose is the scene's start turned by the row's roll about the tool's own x
//! axis; its goal is the scene's goal turned by the column's pitch about the tool's own y
//! axis (rotations "in the tool's frame of reference", as in the paper).
//!
//! The experiment runs on a layout (a scene file: its robot, tool, start, goal and grasps)
//! with one edge-cost model of the regrasp graph ([`CostModel`]): Wan et al.'s, as the
//! paper's baseline planner searched, or tetherplan's.

pub mod oracle;
pub mod reach;
pub mod soak;
pub mod table;

use oracle::{paper_findings, OracleSettings, PaperFindings};
use rayon::prelude::*;
use serde::Serialize;
use tetherplan::error::{Error, Result};
use tetherplan::math::{Iso3, UnitQuat, Vec3};
use tetherplan::plan::{CheckKind, Plan, ToolState};
use tetherplan::regrasp::graph::CostModel;
use tetherplan::regrasp::{self, RegraspSettings};
use tetherplan::scene::Scene;
use tetherplan::task::Task;

/// Goal pitches of the paper's columns (degrees).
pub const GOAL_PITCHES_DEG: [f64; 5] = [-20.0, -10.0, 0.0, 10.0, 20.0];
/// Start rolls of the paper's rows (degrees).
pub const START_ROLLS_DEG: [f64; 8] = [0.0, 10.0, 15.0, 30.0, 45.0, 60.0, 75.0, 90.0];

/// The paper's labels of a task.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Label {
    /// `∘`: certified plan.
    Success,
    /// `×`: θ above the threshold somewhere in the plan.
    Bend,
    /// `⋆`: the robot touched the cable before grasping the tool.
    CableCollision,
    /// `⊗`: the planner found no plan.
    NoPlan,
    /// `!`: another failed check (a collision, touching the cable after the grasp); the
    /// paper has no symbol for it.
    Collision,
}

impl Label {
    /// The paper's symbol.
    pub fn symbol(self) -> &'static str {
        match self {
            Label::Success => "∘",
            Label::Bend => "×",
            Label::CableCollision => "⋆",
            Label::NoPlan => "⊗",
            Label::Collision => "!",
        }
    }

    /// The label of a planning result, from the independent checker's verdict.
    pub fn of(result: &Result<Plan>) -> Label {
        match result {
            Err(_) => Label::NoPlan,
            Ok(plan) => match plan.failure().map(|f| f.check) {
                None => Label::Success,
                Some(CheckKind::Theta) => Label::Bend,
                Some(CheckKind::CableBeforeGrasp) => Label::CableCollision,
                Some(_) => Label::Collision,
            },
        }
    }

    /// The label of a planning result by the paper's own criterion: `⊗` without a plan;
    /// `⋆` when the robot touches the cable before the grasp, `×` when θ passes the
    /// threshold, each by any segment's certificate or by `findings` (the whole plan
    /// re-checked, [`paper_findings`]); `⋆` first, as it happens before any bend can (the
    /// tool moves only once grasped); else `∘`. Other failed checks (a collision, the cable
    /// touched after the grasp) do not count: the paper has no label for them.
    pub fn by_paper(result: &Result<Plan>, findings: &PaperFindings) -> Label {
        let Ok(plan) = result else {
            return Label::NoPlan;
        };
        let certified = |kind: CheckKind| {
            plan.segments
                .iter()
                .filter_map(|s| s.certificate.failure.as_ref())
                .any(|f| f.check == kind)
        };
        if findings.cable_before_grasp.is_some() || certified(CheckKind::CableBeforeGrasp) {
            Label::CableCollision
        } else if findings.bend.is_some() || certified(CheckKind::Theta) {
            Label::Bend
        } else {
            Label::Success
        }
    }

    /// Whether the label is a success.
    pub fn is_success(self) -> bool {
        self == Label::Success
    }
}

/// One task of the experiment and its outcome.
#[derive(Debug, Clone, Serialize)]
pub struct Cell {
    /// The layout: the name of its scene file without the extension (`paper`).
    pub layout: String,
    /// The edge-cost model the regrasp planner searched with.
    pub costs: CostModel,
    /// `true` for the constrained planner, `false` for the unconstrained baseline.
    pub constrained: bool,
    /// The row: start roll (degrees).
    pub start_roll_deg: f64,
    /// The column: goal pitch (degrees).
    pub goal_pitch_deg: f64,
    /// The label given by the independent checker (ours: every failed check counts).
    pub label: Label,
    /// The label by the paper's criterion ([`Label::by_paper`]).
    pub paper_label: Label,
    /// Wall-clock planning time (s), graph, motions and certification.
    pub planning_time_s: f64,
    /// Number of handovers in the plan.
    pub handovers: usize,
    /// Each arm's peak cable-induced joint torque (N·m, largest |τ| over its joints while it
    /// holds the tool), in the world's group order; 0 for an arm that never holds it.
    pub peak_torque: Vec<f64>,
    /// Why there is no plan, for `⊗`; the failed check, for `×`, `⋆` and `!`.
    pub reason: Option<String>,
    /// The plan, when one was found.
    pub plan: Option<Plan>,
}

/// One run of the experiment: a layout and the cost model to search its graphs with.
#[derive(Debug, Clone, Copy)]
pub struct Setup<'a> {
    /// The layout's scene (its start, goal, grasps and settings).
    pub scene: &'a Scene,
    /// The layout's name (see [`Cell::layout`]).
    pub layout: &'a str,
    /// The edge-cost model; [`CostModel::Wan`]'s ties are shuffled with the scene's planner
    /// seed (`[planner] seed`).
    pub costs: CostModel,
}

impl Setup<'_> {
    /// The regrasp settings of this run: `base` with the run's costs.
    fn regrasp_settings(&self, base: &RegraspSettings) -> RegraspSettings {
        RegraspSettings {
            costs: self.costs.costs(self.scene.settings.planner.seed),
            ..base.clone()
        }
    }
}

/// Runs every cell of the experiment of `setup`, in parallel over the cores. RRTConnect
/// seeds each query from the settings' seed, so the results do not depend on the order the
/// cells run in.
pub fn run(setup: &Setup, regrasp_settings: &RegraspSettings) -> Result<Vec<Cell>> {
    let regrasp_settings = setup.regrasp_settings(regrasp_settings);
    let mut jobs = Vec::new();
    for constrained in [true, false] {
        for roll in START_ROLLS_DEG {
            for pitch in GOAL_PITCHES_DEG {
                jobs.push((constrained, roll, pitch));
            }
        }
    }
    jobs.par_iter()
        .map(|&(constrained, roll, pitch)| {
            run_cell(setup, &regrasp_settings, constrained, roll, pitch)
        })
        .collect()
}

/// Plans one cell of `setup` with `regrasp_settings` (whose costs are used as they are).
pub fn run_cell(
    setup: &Setup,
    regrasp_settings: &RegraspSettings,
    constrained: bool,
    start_roll_deg: f64,
    goal_pitch_deg: f64,
) -> Result<Cell> {
    let scene = setup.scene;
    let task = cell_task(scene, constrained, start_roll_deg, goal_pitch_deg);
    let started = std::time::Instant::now();
    let result = regrasp::plan(&scene.world, &task, &scene.settings, regrasp_settings);
    let planning_time_s = started.elapsed().as_secs_f64();
    let label = Label::of(&result);
    let findings = match &result {
        Ok(plan) => paper_findings(
            &scene.world,
            plan,
            &OracleSettings {
                max_joint_step: scene.settings.certify.max_joint_step,
            },
        ),
        Err(_) => PaperFindings::default(),
    };
    let paper_label = Label::by_paper(&result, &findings);
    let (reason, plan) = match result {
        Ok(plan) => (
            plan.failure()
                .as_ref()
                .map(|f| format!("{:?}: {}", f.check, f.detail)),
            Some(plan),
        ),
        Err(Error::NoPlan { why, .. }) => (Some(why), None),
        Err(other) => return Err(other),
    };
    let groups: Vec<&str> = scene.world.groups().iter().map(|g| g.name()).collect();
    Ok(Cell {
        layout: setup.layout.to_string(),
        costs: setup.costs,
        constrained,
        start_roll_deg,
        goal_pitch_deg,
        label,
        paper_label,
        planning_time_s,
        handovers: plan.as_ref().map_or(0, handovers),
        peak_torque: groups
            .iter()
            .map(|arm| plan.as_ref().map_or(0.0, |p| peak_torque(p, arm)))
            .collect(),
        reason,
        plan,
    })
}

/// The task of one cell: the scene's task in the given mode, its start turned by
/// `start_roll_deg` about the tool's own x axis, its goal by `goal_pitch_deg` about its own y.
pub fn cell_task(
    scene: &Scene,
    constrained: bool,
    start_roll_deg: f64,
    goal_pitch_deg: f64,
) -> Task {
    let mut task = scene.task.clone();
    task.constrained = constrained;
    task.start = turned(&task.start, Vec3::x(), start_roll_deg);
    task.goal = turned(&task.goal, Vec3::y(), goal_pitch_deg);
    task
}

/// `pose` turned by `degrees` about its own `axis`.
fn turned(pose: &Iso3, axis: Vec3, degrees: f64) -> Iso3 {
    pose * UnitQuat::from_axis_angle(&nalgebra::Unit::new_normalize(axis), degrees.to_radians())
}

/// How many times the tool passes from one arm to the other.
pub fn handovers(plan: &Plan) -> usize {
    let mut holders: Vec<&str> = Vec::new();
    for segment in &plan.segments {
        if let ToolState::Held { arm, .. } = &segment.tool {
            if holders.last() != Some(&arm.as_str()) {
                holders.push(arm);
            }
        }
    }
    holders.len().saturating_sub(1)
}

/// The largest |τ| on any joint of `arm` while it holds the tool.
pub fn peak_torque(plan: &Plan, arm: &str) -> f64 {
    plan.segments
        .iter()
        .filter(|s| matches!(&s.tool, ToolState::Held { arm: holder, .. } if holder == arm))
        .flat_map(|s| s.torques.iter().flatten())
        .fold(0.0, |peak, t| peak.max(t.abs()))
}

/// Success rate (fraction) of the cells of one mode, by our criterion ([`Cell::label`]).
pub fn success_rate(cells: &[Cell], constrained: bool) -> f64 {
    success_rate_by(cells, constrained, |c| c.label)
}

/// Success rate (fraction) of the cells of one mode, by the paper's criterion
/// ([`Cell::paper_label`]).
pub fn paper_success_rate(cells: &[Cell], constrained: bool) -> f64 {
    success_rate_by(cells, constrained, |c| c.paper_label)
}

/// Success rate (fraction) of the cells of one mode with the label `label(cell)`.
fn success_rate_by(cells: &[Cell], constrained: bool, label: impl Fn(&Cell) -> Label) -> f64 {
    let mode: Vec<&Cell> = cells
        .iter()
        .filter(|c| c.constrained == constrained)
        .collect();
    let successes = mode.iter().filter(|c| label(c).is_success()).count();
    if mode.is_empty() {
        0.0
    } else {
        successes as f64 / mode.len() as f64
    }
}

/// Mean over the cells of one mode in which `arm` (group index) held the tool of its peak
/// cable-induced torque; `None` when it never held it.
pub fn mean_peak_torque(cells: &[Cell], constrained: bool, arm: usize) -> Option<f64> {
    let peaks: Vec<f64> = cells
        .iter()
        .filter(|c| c.constrained == constrained)
        .filter_map(|c| c.peak_torque.get(arm).copied())
        .filter(|&t| t > 0.0)
        .collect();
    (!peaks.is_empty()).then(|| peaks.iter().sum::<f64>() / peaks.len() as f64)
}
