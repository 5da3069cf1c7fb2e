//! tetherplan: manipulation planning of tethered tools hanging from a tool balancer.
//!
//! Rust owns the world model ([`robot`], [`collision`], [`tether`]), the state validity
//! checker and the task planner; OMPL's sampling planners, reached through a `cxx` bridge
//! ([`motion::ompl`]), plan each arm motion. Every returned plan carries the verdict of an
//! independent certifier ([`motion::certify`]).
//!
//! # Features
//!
//! `ompl` (default) builds the OMPL bridge and everything that plans with it: `motion::ompl`,
//! `motion::free`, the single-arm steps (`task::steps`, `task::single_arm`, `task::arm`) and
//! the regrasp planner (`regrasp::plan`, `regrasp::Planner`). Without it
//! (`default-features = false`) the robot model, collision, tether, grasps, config, scene
//! loading, the certifier and timing build and test where libompl-dev is absent; planner
//! names are checked against [`motion::planner::PLANNER_NAMES`], kept beside the bridge.
//!
//! # Layers
//!
//! The modules form layers, each importing only from those below it (`tests/layers.rs`
//! holds this order, `collision/` file by file):
//!
//! | layer | modules | what |
//! |---|---|---|
//! | 0 | [`math`], [`markup`], [`error`], [`causes`] | no project imports |
//! | 1 | [`config`] | the plain serde data of scene files and their field checks |
//! | 2 | [`robot`] | URDF model, FK, Jacobian, IK, joint limits |
//! | 3 | [`collision`] | shapes and distances, sphere covers and the ACM, the collision model |
//! | 4 | [`tether`] | cable, θ, torque |
//! | 5 | [`grasp`] | grippers, grasp sampling |
//! | 6 | [`world`] | the world, built from config through a validating builder |
//! | 7 | [`motion`] | state checker, OMPL bridge, certifier, timing |
//! | 8 | [`plan`], [`trajectory`] | the public result |
//! | 9 | [`task`] | the single-arm steps |
//! | 10 | [`regrasp`] | the dual-arm graph and search |
//! | 11 | [`scene`] | loading files, assembling worlds and tasks |
//!
//! # Using it
//!
//! A [`world::World`] is built once, by [`world::WorldBuilder`] (or from a scene file by
//! [`scene::Scene::load`], which uses the builder): the robot from a URDF file or string, its
//! planning groups, the tool, the balancer and the static obstacles, all validated with the
//! scene file's checks. A [`task::Task`] says where the tool is and where it goes, and with
//! which grasps; [`task::single_arm::plan`] (one arm) or [`regrasp::plan`] (both arms, with
//! handovers) returns a [`plan::Plan`]: segments of waypoints with times, joint velocities,
//! θ, torques and a certificate each. [`plan::Plan::sample`] gives the configuration and
//! velocity at any time.
//!
//! ```
//! use tetherplan::grasp::Grasp;
//! use tetherplan::math::iso_xyz_rpy;
//! use tetherplan::regrasp::{self, RegraspSettings};
//! use tetherplan::scene::{
//!     BalancerConfig, GroupConfig, IkKind, ObstacleConfig, Pose, Shape, ToolConfig, ToolShape,
//! };
//! use tetherplan::task::{PlanSettings, Task};
//! use tetherplan::world::WorldBuilder;
//!
//! # fn main() -> tetherplan::Result<()> {
//! let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets/robots/ur3_dual.urdf");
//! let arm = |side: &str, home_deg: [f64; 6]| GroupConfig {
//!     name: format!("{side}_arm"),
//!     base_link: format!("{side}_base_link"),
//!     tip_link: format!("{side}_tcp"),
//!     ik: IkKind::Ur,
//!     home_deg: home_deg.to_vec(),
//!     max_acceleration_deg_s2: 180.0,
//!     finger_joints: vec![],
//!     fingers_open: vec![],
//!     fingers_closed: vec![],
//! };
//! let start = Pose { xyz: [0.38, 0.0, 1.32], rpy_deg: [0.0; 3] };
//! let world = WorldBuilder::new()
//!     .urdf_file(urdf)
//!     .group(arm("left", [15.0, -60.0, -120.0, -180.0, -120.0, 0.0]))
//!     .group(arm("right", [-15.0, -120.0, 120.0, 0.0, 120.0, 180.0]))
//!     .tool(ToolConfig {
//!         name: "screwdriver".into(),
//!         mass_kg: 0.3,
//!         center_of_mass: [0.0, 0.0, -0.03],
//!         connection_point: [0.0, 0.0, 0.075],
//!         shapes: vec![ToolShape {
//!             shape: Shape::Cylinder { radius: 0.016, length: 0.15 },
//!             pose: Pose::default(),
//!         }],
//!         start,
//!     })
//!     .balancer(BalancerConfig::new([0.38, 0.0, 1.85]))
//!     .obstacle(ObstacleConfig {
//!         name: "pillar".into(),
//!         shape: Shape::Box { size: [0.1, 0.1, 2.0] },
//!         pose: Pose { xyz: [1.5, 1.5, 1.0], rpy_deg: [0.0; 3] },
//!     })
//!     .build()?;
//! let deg = f64::to_radians;
//! let grasp = |name: &str, yaw_deg: f64| Grasp {
//!     name: name.into(),
//!     pose: iso_xyz_rpy([0.0; 3], [deg(90.0), 0.0, deg(yaw_deg)]),
//! };
//! let task = Task {
//!     arm: "left_arm".into(),
//!     constrained: true,
//!     approach_distance: 0.08,
//!     start: start.to_iso(),
//!     goal: iso_xyz_rpy([0.42, 0.12, 1.36], [0.0; 3]),
//!     grasps: vec![grasp("front", 90.0), grasp("from_left", 0.0)],
//! };
//! let settings = PlanSettings::default();
//! let plan = regrasp::plan(&world, &task, &settings, &RegraspSettings::default())?;
//! assert!(plan.certified());
//! let (q, _velocity) = plan.sample(plan.duration() / 2.0).expect("a timed plan");
//! assert_eq!(q.len(), plan.joint_names.len());
//! # Ok(()) }
//! ```
#![warn(missing_docs)]

pub mod causes;
pub mod collision;
pub mod config;
pub mod error;
pub mod grasp;
pub mod markup;
pub mod math;
pub mod motion;
pub mod plan;
pub mod regrasp;
pub mod robot;
pub mod scene;
pub mod task;
pub mod tether;
pub mod trajectory;
pub mod world;

pub use error::{Error, Result};
