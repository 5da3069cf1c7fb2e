//! Scene files as a user loads them: [`Scene::load`] reads and checks a scene file
//! ([`crate::config`]), builds its [`World`](crate::world::World) and [`Task`](crate::task::Task)
//! and the planner settings. The top layer: it may use every other module.

mod build;

pub use crate::config::{
    deserialize_params, load_scene, parse_scene, BalancerConfig, CertifyConfig, CostModel,
    GraspConfig, GroupConfig, HandoverConfig, IkKind, ObstacleConfig, PlannerConfig, Pose,
    ReferenceDirection, RobotConfig, SceneConfig, Shape, TaskConfig, TaskMode, ToolConfig,
    ToolShape,
};
pub use crate::world::builder::ACM_SAMPLES;
pub use build::{build_task, Scene};
