//! The scene file's structure: one serde struct per TOML table.
//!
//! Units: metres, kilograms, newtons, seconds. Angles stay in degrees in the `*_deg` fields,
//! exactly as written; the `*_rad` accessors and [`Pose::to_iso`] convert to radians.

use std::collections::BTreeMap;
use std::fmt;
use std::path::PathBuf;

use serde::{Deserialize, Deserializer, Serialize};

use super::shape::{ObstacleConfig, Pose, ToolShape};

/// A whole scene: robot, tool, balancer, obstacles, task and planner settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneConfig {
    /// The scene file this was read from (not a TOML key; set by the loader).
    #[serde(skip)]
    pub file: PathBuf,
    /// `[robot]`: the robot model and its planning groups (required).
    pub robot: RobotConfig,
    /// `[tool]`: the tethered tool (required).
    pub tool: ToolConfig,
    /// `[balancer]`: the tool balancer and its cable (required).
    pub balancer: BalancerConfig,
    /// `[[environment]]`: extra static obstacles in the world (default: none).
    #[serde(default)]
    pub environment: Vec<ObstacleConfig>,
    /// `[task]`: what to do with the tool (required).
    pub task: TaskConfig,
    /// `[planner]`: OMPL settings (default: every field at its default).
    #[serde(default)]
    pub planner: PlannerConfig,
    /// `[certify]`: the dense re-check of planned motions (default: every field at its default).
    #[serde(default)]
    pub certify: CertifyConfig,
    /// `[handover]`: the regrasp planner's candidate handover poses (default: Wan's).
    #[serde(default)]
    pub handover: HandoverConfig,
    /// `[regrasp]`: the regrasp graph's search (default: every field at its default).
    #[serde(default)]
    pub regrasp: RegraspConfig,
}

/// `[regrasp]`: how the regrasp planner weighs the routes of its graph.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RegraspConfig {
    /// The edge-cost model: `"tetherplan"` (handovers cost two transfers, a transfer more
    /// the more the tool turns), `"wan"` (Wan et al.'s: every edge 1, ties between
    /// equally short routes shuffled by `planner.seed`) or `"torque"` (tetherplan's, a
    /// transfer costing more the larger the cable-induced joint torque and the smaller the θ
    /// margin where the tool is held: `regrasp::graph::Costs::torque`) (default:
    /// `"tetherplan"`).
    #[serde(default)]
    pub costs: CostModel,
}

/// `[handover]`: candidate tool poses for handing the tool between the arms: every position
/// with every orientation.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HandoverConfig {
    /// Tool positions (world, m) (default: a grid between the two arms' bases, in front of
    /// the robot, of the points both arms reach).
    #[serde(default)]
    pub positions: Option<Vec<[f64; 3]>>,
    /// Tool orientations as roll, pitch, yaw in degrees (default: Wan's: the tool's axis at
    /// each of the 42 vertices of a level-1 icosphere, spun about it `spins` times).
    #[serde(default)]
    pub orientations_rpy_deg: Option<Vec<[f64; 3]>>,
    /// Spins about the tool's axis per icosphere vertex, at least 1 (default: 8, 336
    /// orientations); unused with `orientations_rpy_deg`.
    #[serde(default)]
    pub spins: Option<usize>,
}

/// `[robot]`: the robot model files and its planning groups.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotConfig {
    /// The URDF file; relative to the scene file in the TOML, resolved after loading.
    pub urdf: PathBuf,
    /// An SRDF file whose `disable_collisions` pairs apply; resolved like `urdf`
    /// (default: none).
    #[serde(default)]
    pub srdf: Option<PathBuf>,
    /// `[[robot.groups]]`: the planning groups (arms), at least one, names unique.
    pub groups: Vec<GroupConfig>,
}

impl RobotConfig {
    /// The group with this name.
    pub fn group(&self, name: &str) -> Option<&GroupConfig> {
        self.groups.iter().find(|g| g.name == name)
    }
}

/// `[[robot.groups]]`: one planning group, a serial chain from `base_link` to `tip_link`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GroupConfig {
    /// Group name, for example `left_arm`.
    pub name: String,
    /// First link of the chain.
    pub base_link: String,
    /// Last link of the chain: the grasp centre frame, its z axis the approach axis.
    pub tip_link: String,
    /// Which inverse kinematics solver to use.
    pub ik: IkKind,
    /// Home configuration (degrees), one value per joint of the chain (the count is checked
    /// against the robot model by whoever builds the group, not here).
    pub home_deg: Vec<f64>,
    /// Acceleration limit of each of the chain's joints (degrees/s²), positive; URDF has
    /// none (default: 180).
    #[serde(default = "default_max_acceleration_deg_s2")]
    pub max_acceleration_deg_s2: f64,
    /// The joints that move the gripper's fingers, by name; joints that mimic them are
    /// added (default: none named: an SRDF `end_effector` of the group, or the joints found
    /// on the model, `grasp::Fingers::detect`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub finger_joints: Vec<String>,
    /// Value (m or rad) of each of `finger_joints` with the gripper open (default: the limit
    /// that spreads the fingers).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub fingers_open: Vec<f64>,
    /// Value (m or rad) of each of `finger_joints` with the gripper closed (default: the
    /// other limit).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub fingers_closed: Vec<f64>,
}

fn default_max_acceleration_deg_s2() -> f64 {
    180.0
}

impl GroupConfig {
    /// Home configuration in radians.
    pub fn home_rad(&self) -> Vec<f64> {
        self.home_deg.iter().map(|d| d.to_radians()).collect()
    }
}

/// `[tool]`: the tethered tool, in its own tool frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ToolConfig {
    /// Tool name, for messages and reports.
    pub name: String,
    /// Mass (kg), positive.
    pub mass_kg: f64,
    /// Centre of mass in the tool frame (m) (default: `[0, 0, 0]`).
    #[serde(default)]
    pub center_of_mass: [f64; 3],
    /// Where the cable attaches (the paper's t_b), in the tool frame (m).
    pub connection_point: [f64; 3],
    /// `[[tool.shapes]]`: collision shapes in the tool frame, at least one.
    pub shapes: Vec<ToolShape>,
    /// `[tool.start]`: the tool's pose in the world at the start (hanging from the cable).
    pub start: Pose,
}

/// `[balancer]`: the tool balancer and its cable.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BalancerConfig {
    /// Where the cable leaves the balancer, in the world (m).
    pub anchor: [f64; 3],
    /// The reference direction of the cable angle θ (default: `world_z`).
    #[serde(default)]
    pub reference: ReferenceDirection,
    /// The largest allowed cable angle θ (degrees), in (0, 180] (default: 95).
    #[serde(default = "default_threshold_deg")]
    pub threshold_deg: f64,
    /// Cable tension (N), positive (default: 3.0).
    #[serde(default = "default_tension_n")]
    pub tension_n: f64,
    /// Cable radius for collision checking (m), positive (default: 0.004).
    #[serde(default = "default_cable_radius")]
    pub cable_radius: f64,
    /// After the grasp, the gripper may touch the cable within this distance of the
    /// connection point (m), at least 0 (default: 0.04).
    #[serde(default = "default_grasp_clearance")]
    pub grasp_clearance: f64,
}

impl BalancerConfig {
    /// A balancer whose cable leaves at `anchor` (world, m), every other field at the scene
    /// file's default.
    pub fn new(anchor: [f64; 3]) -> Self {
        BalancerConfig {
            anchor,
            reference: ReferenceDirection::default(),
            threshold_deg: default_threshold_deg(),
            tension_n: default_tension_n(),
            cable_radius: default_cable_radius(),
            grasp_clearance: default_grasp_clearance(),
        }
    }

    /// The threshold angle θ in radians.
    pub fn threshold_rad(&self) -> f64 {
        self.threshold_deg.to_radians()
    }
}

fn default_threshold_deg() -> f64 {
    95.0
}
fn default_tension_n() -> f64 {
    3.0
}
fn default_cable_radius() -> f64 {
    0.004
}
fn default_grasp_clearance() -> f64 {
    0.04
}

/// `[task]`: the single-arm pick-and-move task.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaskConfig {
    /// The group that picks the tool; one of `robot.groups` names.
    pub arm: String,
    /// Whether the tether constraints apply (default: `constrained`).
    #[serde(default)]
    pub mode: TaskMode,
    /// Length of the linear approach and retreat along the gripper axis (m), at least 0
    /// (default: 0.08).
    #[serde(default = "default_approach_distance")]
    pub approach_distance: f64,
    /// `[task.goal]`: the tool's pose in the world at the goal.
    pub goal: Pose,
    /// `[[task.grasps]]`: candidate grasps, names unique (default: none).
    #[serde(default)]
    pub grasps: Vec<GraspConfig>,
    /// How many antipodal grasps to sample on the tool's whole geometry, with the first
    /// group's gripper and the planner's seed, as Wan's planner samples them (0: none)
    /// (default: every distinct grasp the sampler finds).
    #[serde(default)]
    pub sampled_grasps: Option<usize>,
    /// How the scene's grasps combine with the sampled ones: `add` (scene first) or
    /// `replace` (only the scene's, when it has any) (default: `add`).
    #[serde(default = "default_scene_grasps")]
    pub scene_grasps: SceneGrasps,
}

fn default_scene_grasps() -> SceneGrasps {
    SceneGrasps::Add
}

fn default_approach_distance() -> f64 {
    0.08
}

/// Whether the tether constraints apply.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TaskMode {
    /// `"constrained"`: θ stays within the threshold and the robot keeps off the cable.
    #[default]
    Constrained,
    /// `"unconstrained"`: the paper's baseline, with no θ check and no cable obstacle.
    Unconstrained,
}

/// `[[task.grasps]]`: one grasp, the TCP (group tip link) pose in the tool frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GraspConfig {
    /// Grasp name, unique among the grasps.
    pub name: String,
    /// TCP pose in the tool frame (default: identity).
    #[serde(default)]
    pub pose: Pose,
}

/// `[planner]`: OMPL settings for every arm motion.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlannerConfig {
    /// OMPL geometric planner name (default: `RRTConnect`).
    pub name: String,
    /// Time limit of one planning query (s), positive (default: 1.0).
    pub time_limit_s: f64,
    /// Whether to simplify found paths (default: true).
    pub simplify: bool,
    /// State validity checking resolution, a fraction of the space extent, in (0, 1)
    /// (default: 0.005).
    pub resolution: f64,
    /// Random seed (default: 1).
    pub seed: u64,
    /// Planner iterations of one query before it gives up, whatever the time (0: no limit);
    /// with it, a failure does not depend on the machine's load (default: 0).
    pub max_iterations: u32,
    /// Take a free motion's straight joint-space path to the nearest goal when it is valid,
    /// before asking OMPL (default: true).
    pub straight_first: bool,
    /// Largest joint-space distance (degrees) by which the blends that round a path's
    /// corners may stray from the certified path, in [0, 5.73] (0.1 rad); the certifier
    /// proves the blended curve within it. 0: no blends, the motion stops wherever its path
    /// turns (default: 0.25).
    pub max_blend_deviation_deg: f64,
    /// `[planner.params]`: planner parameters for OMPL's `ParamSet`, sorted by key. TOML
    /// strings are kept, integers and floats are written in Rust's shortest form, booleans
    /// become `"1"`/`"0"` (default: none).
    #[serde(deserialize_with = "deserialize_params")]
    pub params: BTreeMap<String, String>,
}

impl Default for PlannerConfig {
    fn default() -> Self {
        PlannerConfig {
            name: "RRTConnect".to_owned(),
            time_limit_s: 1.0,
            simplify: true,
            resolution: 0.005,
            seed: 1,
            max_iterations: 0,
            straight_first: true,
            max_blend_deviation_deg: 0.25,
            params: BTreeMap::new(),
        }
    }
}

/// `[certify]`: the dense re-check of planned motions.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CertifyConfig {
    /// Largest joint step between re-checked states (degrees), positive (default: 0.5).
    pub max_joint_step_deg: f64,
}

impl CertifyConfig {
    /// The largest joint step in radians.
    pub fn max_joint_step_rad(&self) -> f64 {
        self.max_joint_step_deg.to_radians()
    }
}

impl Default for CertifyConfig {
    fn default() -> Self {
        CertifyConfig {
            max_joint_step_deg: 0.5,
        }
    }
}

/// One `[planner.params]` value, stringified.
struct ParamValue(String);

impl<'de> Deserialize<'de> for ParamValue {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        deserializer.deserialize_any(ParamVisitor)
    }
}

struct ParamVisitor;

impl serde::de::Visitor<'_> for ParamVisitor {
    type Value = ParamValue;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a string, an integer, a finite float or a boolean")
    }

    fn visit_bool<E: serde::de::Error>(self, v: bool) -> Result<ParamValue, E> {
        Ok(ParamValue(if v { "1" } else { "0" }.to_owned()))
    }

    fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<ParamValue, E> {
        Ok(ParamValue(v.to_string()))
    }

    fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<ParamValue, E> {
        Ok(ParamValue(v.to_string()))
    }

    fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<ParamValue, E> {
        if v.is_finite() {
            Ok(ParamValue(v.to_string()))
        } else {
            Err(E::invalid_value(serde::de::Unexpected::Float(v), &self))
        }
    }

    fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<ParamValue, E> {
        Ok(ParamValue(v.to_owned()))
    }
}

/// Deserializes a table of planner parameters, each value stringified as for
/// [`PlannerConfig::params`].
pub fn deserialize_params<'de, D: Deserializer<'de>>(
    deserializer: D,
) -> Result<BTreeMap<String, String>, D::Error> {
    let raw = BTreeMap::<String, ParamValue>::deserialize(deserializer)?;
    Ok(raw.into_iter().map(|(k, v)| (k, v.0)).collect())
}

/// The named edge-cost models (the scene's `[regrasp] costs`, `tetherplan plan --costs`,
/// `tetherplan paper --costs`).
#[derive(
    Debug, Clone, Copy, Default, PartialEq, Eq, Hash, serde::Deserialize, serde::Serialize,
)]
#[serde(rename_all = "snake_case")]
pub enum CostModel {
    /// tetherplan's costs (`Costs::default`): handovers cost two transfers, and a
    /// transfer costs more the more the tool turns.
    #[default]
    Tetherplan,
    /// Wan et al.'s (`Costs::wan`): every edge 1, ties shuffled by the seed.
    Wan,
    /// tetherplan's costs with the cable's load (`Costs::torque`): a transfer costs more the
    /// larger the cable-induced joint torque and the smaller the θ margin where the arm
    /// holds the tool.
    Torque,
}

impl CostModel {
    /// Every cost model, in the order their names are listed in messages.
    pub const ALL: [CostModel; 3] = [CostModel::Tetherplan, CostModel::Wan, CostModel::Torque];

    /// The model's name, as in scene files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            CostModel::Tetherplan => "tetherplan",
            CostModel::Wan => "wan",
            CostModel::Torque => "torque",
        }
    }

    /// The model called `name` (one of [`CostModel::names`]).
    pub fn from_name(name: &str) -> Option<Self> {
        CostModel::ALL.into_iter().find(|m| m.name() == name)
    }

    /// Every model's name, quoted and separated by commas, for messages: "`tetherplan`,
    /// `wan`, `torque`".
    pub fn names() -> String {
        CostModel::ALL
            .iter()
            .map(|m| format!("`{}`", m.name()))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// Which IK solver a chain uses (scene TOML: `"ur"` or `"numeric"`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum IkKind {
    /// Closed form for UR-type 6R arms (`robot::ik::UrIk`).
    Ur,
    /// Damped least squares for any chain (`robot::ik::NumericIk`).
    Numeric,
}

/// Which direction the cable is measured against.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ReferenceDirection {
    /// The world z axis, as in the paper (the balancer is straight above the tool).
    #[default]
    WorldZ,
    /// The real cable direction, from the tool's connection point to the balancer's anchor.
    Cable,
}

/// How the grasps written in the scene combine with sampled ones.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SceneGrasps {
    /// The scene's grasps first, then the sampled ones.
    Add,
    /// Only the scene's grasps (sampled ones are used only when the scene has none).
    Replace,
}
