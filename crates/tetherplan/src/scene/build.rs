//! From a validated [`SceneConfig`] to the runtime [`Scene`]: the [`World`], the [`Task`]
//! and the [`PlanSettings`].

use crate::config::fields::invalid;
use crate::config::{Pose, SceneConfig, TaskConfig, TaskMode};
use crate::error::{Error, Result};
use crate::grasp::{combine, sample_grasps, Grasp, GraspSamplerSettings};
use crate::motion::certify::CertifySettings;
use crate::motion::planner::PlannerSettings;
use crate::regrasp::handover::{HandoverSettings, Orientations};
use crate::regrasp::RegraspSettings;
use crate::task::{PlanSettings, Task};
use crate::world::{World, WorldBuilder};
use std::path::Path;

/// A loaded scene, ready to plan.
#[derive(Debug, Clone)]
pub struct Scene {
    /// The configuration it was built from.
    pub config: SceneConfig,
    /// Robot, collision, tool and cable.
    pub world: World,
    /// The task of the scene file.
    pub task: Task,
    /// Planner and certifier settings.
    pub settings: PlanSettings,
}

impl Scene {
    /// Reads, validates and builds the scene file at `path`.
    pub fn load(path: &Path) -> Result<Self> {
        Self::from_config(crate::config::load_scene(path)?)
    }

    /// Builds the robot, world ([`WorldBuilder::from_config`]) and task that `config`
    /// describes. Errors name the scene file and field (a group whose links do not exist, a
    /// mesh that cannot be used, a cable of zero length, ...).
    pub fn from_config(config: SceneConfig) -> Result<Self> {
        let file = config.file.clone();
        let world = WorldBuilder::from_config(&config)
            .build()
            .map_err(|e| e.in_scene(&file))?;
        let task = build_task(
            &world,
            &config.task,
            &config.tool.start,
            config.planner.seed,
        )
        .map_err(|e| e.in_scene(&file))?;
        let p = &config.planner;
        let settings = PlanSettings {
            planner: PlannerSettings {
                planner: p.name.clone(),
                params: p
                    .params
                    .iter()
                    .map(|(k, v)| (k.clone(), v.clone()))
                    .collect(),
                time_limit_s: p.time_limit_s,
                simplify: p.simplify,
                resolution: p.resolution,
                seed: p.seed,
                max_iterations: p.max_iterations,
                ..PlannerSettings::default()
            },
            certify: CertifySettings {
                max_joint_step: config.certify.max_joint_step_rad(),
                ..CertifySettings::default()
            },
            straight_first: p.straight_first,
            max_blend_deviation: p.max_blend_deviation_deg.to_radians(),
            ..PlanSettings::default()
        };
        Ok(Scene {
            config,
            world,
            task,
            settings,
        })
    }
}

impl Scene {
    /// The regrasp planner's settings of this scene: the candidate handover poses of its
    /// `[handover]` table, the edge costs of its `[regrasp]` table (the ties of `wan` shuffled
    /// by `planner.seed`), every other field at its default.
    ///
    /// # Errors
    /// [`Error::Scene`] naming the field: a position that is not finite, an orientation that
    /// is not finite, or `spins = 0`.
    pub fn regrasp_settings(&self) -> Result<RegraspSettings> {
        let file = &self.config.file;
        let h = &self.config.handover;
        if let Some(positions) = &h.positions {
            if let Some(i) = positions
                .iter()
                .position(|p| !p.iter().all(|v| v.is_finite()))
            {
                return Err(Error::scene(
                    file,
                    format!("handover.positions[{i}]"),
                    "must be finite",
                ));
            }
        }
        let orientations = match (&h.orientations_rpy_deg, h.spins) {
            (Some(list), _) => {
                if let Some(i) = list.iter().position(|p| !p.iter().all(|v| v.is_finite())) {
                    return Err(Error::scene(
                        file,
                        format!("handover.orientations_rpy_deg[{i}]"),
                        "must be finite",
                    ));
                }
                Orientations::RpyDeg(list.clone())
            }
            (None, Some(0)) => {
                return Err(Error::scene(file, "handover.spins", "must be at least 1"))
            }
            (None, spins) => Orientations::Icosphere {
                spins: spins.unwrap_or(8),
            },
        };
        Ok(RegraspSettings {
            handover: HandoverSettings {
                positions: h.positions.clone(),
                orientations,
            },
            costs: self.config.regrasp.costs.costs(self.config.planner.seed),
            ..RegraspSettings::default()
        })
    }
}

/// The task `config` describes in `world`, the tool hanging at `tool_start`: the task's
/// grasps, with (as `config.sampled_grasps` and `config.scene_grasps` say) antipodal grasps
/// sampled on the world's tool with `seed`. A scene file's `[task]` becomes its task so; a
/// world built otherwise ([`WorldBuilder`]) gets its task the same way.
///
/// # Errors
/// [`Error::Invalid`] naming `task.sampled_grasps` when the grasps cannot be sampled.
pub fn build_task(
    world: &World,
    config: &TaskConfig,
    tool_start: &Pose,
    seed: u64,
) -> Result<Task> {
    let scene_grasps: Vec<Grasp> = config
        .grasps
        .iter()
        .map(|g| Grasp {
            name: g.name.clone(),
            pose: g.pose.to_iso(),
        })
        .collect();
    let sampled = sampled_grasps(world, config.sampled_grasps, seed)
        .map_err(|e| invalid("task.sampled_grasps", e.to_string()))?;
    Ok(Task {
        arm: config.arm.clone(),
        constrained: config.mode == TaskMode::Constrained,
        approach_distance: config.approach_distance,
        start: tool_start.to_iso(),
        goal: config.goal.to_iso(),
        grasps: combine(&scene_grasps, sampled, config.scene_grasps),
    })
}

/// Antipodal grasps on the world's tool for the first arm's gripper (the arms carry the
/// same gripper model), sampled with `seed`: at most `count`, every one found when `None`.
fn sampled_grasps(world: &World, count: Option<usize>, seed: u64) -> Result<Vec<Grasp>> {
    let Some(group) = world.groups().first().filter(|_| count != Some(0)) else {
        return Ok(Vec::new());
    };
    let gripper = group.gripper(world.robot())?;
    let settings = GraspSamplerSettings {
        max_grasps: count.unwrap_or(usize::MAX),
        seed,
        reference: Some(world.tool().mass.center_of_mass),
        ..GraspSamplerSettings::default()
    };
    sample_grasps(&world.tool().shapes, &gripper, &settings)
}
