//! The regrasp planner's API: plan a task, from home or any configuration, with the cause
//! of a failure as a value.

use super::search::search_and_follow;
use super::RegraspSettings;
use crate::error::{Error, NoPlan, Result};
use crate::plan::Plan;
use crate::task::{PlanSettings, Task};
use crate::world::World;

/// Plans `task` with both arms and handovers where needed.
///
/// The graph's nodes and edges are tested as its search reaches them, each once, so the
/// route is a cheapest one of the graph of the valid nodes and edges
/// ([`graph::lazy_shortest_path`]).
///
/// Fails with [`Error::NoPlan`] saying why: θ above the threshold at the goal, no node at the
/// start or the goal, every handover pose pruned, or motion planning failed on named edges
/// after the allowed number of tries ([`plan_or_cause`] gives the cause as a value).
pub fn plan(
    world: &World,
    task: &Task,
    settings: &PlanSettings,
    regrasp: &RegraspSettings,
) -> Result<Plan> {
    plan_or_cause(world, task, settings, regrasp)?.map_err(Error::from)
}

/// The regrasp planner of one world: plans tasks from wherever the robot is, and can bring
/// the robot to a given configuration at the end.
///
/// ```no_run
/// # fn main() -> tetherplan::Result<()> {
/// use tetherplan::regrasp::Planner;
/// let scene = tetherplan::scene::Scene::load("assets/scenes/paper.toml".as_ref())?;
/// let planner = Planner::new(&scene.world, scene.settings.clone());
/// let here = scene.world.home_configuration();
/// let plan = planner.plan(&scene.task, &here)?;
/// assert!(plan.certified());
/// # Ok(())
/// # }
/// ```
pub struct Planner<'w> {
    world: &'w World,
    settings: PlanSettings,
    regrasp: RegraspSettings,
}

impl<'w> Planner<'w> {
    /// The planner of `world` with `settings` and the default [`RegraspSettings`].
    pub fn new(world: &'w World, settings: PlanSettings) -> Self {
        Planner {
            world,
            settings,
            regrasp: RegraspSettings::default(),
        }
    }

    /// The same planner with these regrasp settings.
    pub fn with_regrasp(self, regrasp: RegraspSettings) -> Self {
        Planner { regrasp, ..self }
    }

    /// Plans `task` from the full robot configuration `start` (every joint of the robot,
    /// as [`World::home_configuration`] orders them).
    ///
    /// # Errors
    /// [`Error::Invalid`] when `start` has the wrong length, a value outside its joint's limits
    /// or not finite; [`Error::NoPlan`] as [`plan`].
    pub fn plan(&self, task: &Task, start: &[f64]) -> Result<Plan> {
        self.plan_or_cause(task, start, None)?.map_err(Error::from)
    }

    /// [`Planner::plan`], then every arm moves (gripper open, the tool left at the goal) to
    /// its values in the full configuration `end`, one arm after the other.
    ///
    /// # Errors
    /// As [`Planner::plan`], for `end` as for `start`.
    pub fn plan_returning(&self, task: &Task, start: &[f64], end: &[f64]) -> Result<Plan> {
        self.plan_or_cause(task, start, Some(end))?
            .map_err(Error::from)
    }

    /// [`Planner::plan`] or [`Planner::plan_returning`], with "no plan" answered as
    /// `Ok(Err(NoPlan))`, its cause typed.
    pub fn plan_or_cause(
        &self,
        task: &Task,
        start: &[f64],
        end: Option<&[f64]>,
    ) -> Result<std::result::Result<Plan, NoPlan>> {
        self.world.check_configuration(start, "start")?;
        if let Some(end) = end {
            self.world.check_configuration(end, "end")?;
        }
        search_and_follow(self.world, task, &self.settings, &self.regrasp, start, end)
    }
}

/// [`plan`], with a task that has no plan answered as `Ok(Err(NoPlan))`, its cause typed;
/// `Err` only for errors other than "no plan" (bad settings, a checker panic, ...).
pub fn plan_or_cause(
    world: &World,
    task: &Task,
    settings: &PlanSettings,
    regrasp: &RegraspSettings,
) -> Result<std::result::Result<Plan, NoPlan>> {
    search_and_follow(
        world,
        task,
        settings,
        regrasp,
        &world.home_configuration(),
        None,
    )
}
