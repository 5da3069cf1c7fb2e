//! What is benchmarked: the tasks (the scene's own, or the paper experiment's cells) and the
//! motion planning problems inside them.

use crate::experiment::{cell_task, GOAL_PITCHES_DEG, START_ROLLS_DEG};
use tetherplan::error::{Error, NoPlanCause, Result};
use tetherplan::motion::free::FreeMotion;
use tetherplan::scene::Scene;
use tetherplan::task::steps::{Stepper, ThenCarry, ToolAt};
use tetherplan::task::{PlanSettings, Task};
use tetherplan::world::World;

/// One task of a benchmark, with a name for tables, files and seeds.
#[derive(Debug, Clone)]
pub struct BenchTask {
    /// Its name: `scene` for a scene's task, `constrained_roll15_pitch-10` (mode, start roll
    /// and goal pitch in degrees) for a cell of the paper experiment.
    pub name: String,
    /// The task.
    pub task: Task,
}

/// The cells of the paper experiment benchmarked by default: constrained, the scene's own
/// start and goal, a rolled start, a rolled start with a pitched goal (start roll, goal pitch
/// in degrees).
pub const DEFAULT_PAPER_CELLS: [(f64, f64); 3] = [(0.0, 0.0), (30.0, 0.0), (45.0, 10.0)];

/// The scene's own task, named `scene`.
pub fn scene_task(scene: &Scene) -> BenchTask {
    BenchTask {
        name: "scene".to_string(),
        task: scene.task.clone(),
    }
}

/// The paper experiment's tasks on `scene` called `names` (see [`BenchTask::name`]; `all`
/// means all 80 cells), in order; [`DEFAULT_PAPER_CELLS`] when `names` is empty.
pub fn paper_tasks(scene: &Scene, names: &[String]) -> Result<Vec<BenchTask>> {
    let cell = |constrained: bool, roll: f64, pitch: f64| BenchTask {
        name: format!(
            "{}_roll{roll}_pitch{pitch}",
            if constrained {
                "constrained"
            } else {
                "unconstrained"
            }
        ),
        task: cell_task(scene, constrained, roll, pitch),
    };
    let mut all = Vec::new();
    for constrained in [true, false] {
        for roll in START_ROLLS_DEG {
            for pitch in GOAL_PITCHES_DEG {
                all.push(cell(constrained, roll, pitch));
            }
        }
    }
    if names.is_empty() {
        return Ok(DEFAULT_PAPER_CELLS
            .iter()
            .map(|&(roll, pitch)| cell(true, roll, pitch))
            .collect());
    }
    if names.iter().any(|n| n == "all") {
        return Ok(all);
    }
    names
        .iter()
        .map(|name| {
            all.iter()
                .find(|t| &t.name == name)
                .cloned()
                .ok_or_else(|| {
                    Error::invalid(
                        "tasks",
                        format!(
                    "no paper task `{name}`; tasks are named like `constrained_roll15_pitch-10` \
                     (rolls {START_ROLLS_DEG:?}, pitches {GOAL_PITCHES_DEG:?}), or `all`"
                ),
                    )
                })
        })
        .collect()
}

/// The two free motions of a task for its arm (`task.arm`) alone: the transit (home →
/// pre-grasp set, tool hanging) and the transfer (grasp → goal set, tool held).
pub struct TaskMotions<'w> {
    /// Name of the grasp: the first one whose transit and transfer can be set up, as
    /// `single_arm::plan` tries them.
    pub grasp: String,
    /// The transit.
    pub transit: FreeMotion<'w>,
    /// The transfer, from where the transit's planned approach ends.
    pub transfer: FreeMotion<'w>,
}

/// The motions of `task`'s arm; the transit is planned (with `settings`) to know where the
/// transfer starts. Fails with [`Error::NoPlan`] when no grasp gives both.
pub fn task_motions<'w>(
    world: &'w World,
    task: &Task,
    settings: &'w PlanSettings,
) -> Result<TaskMotions<'w>> {
    let group = world.arm(&task.arm)?;
    let mut why = Vec::new();
    for grasp in &task.grasps {
        let mut stepper = Stepper::new(world, settings, task.constrained, task.approach_distance);
        let start = ToolAt::Free(task.start);
        let to_goal = ThenCarry {
            to: &task.goal,
            then_release: true,
            home_first: None,
        };
        let motions = stepper
            .reach_motion(group, start, grasp, Some(to_goal))
            .and_then(|(transit, _)| {
                stepper.reach(group, start, grasp, Some(to_goal))?;
                let (transfer, _) = stepper.carry_motion(group, grasp, &task.goal, true)?;
                Ok((transit, transfer))
            });
        match motions {
            Ok((transit, transfer)) => {
                return Ok(TaskMotions {
                    grasp: grasp.name.clone(),
                    transit,
                    transfer,
                })
            }
            Err(e) => why.push(format!("`{}`: {e}", grasp.name)),
        }
    }
    Err(Error::no_plan(
        NoPlanCause::MotionNotFound,
        format!(
            "no grasp gives {} a transit and a transfer: {}",
            task.arm,
            why.join("; ")
        ),
    ))
}

/// The paper scene's motions (its own task), as the benches use them.
pub fn paper_motions(scene: &Scene) -> Result<TaskMotions<'_>> {
    task_motions(&scene.world, &scene.task, &scene.settings)
}
