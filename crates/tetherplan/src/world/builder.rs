//! [`WorldBuilder`]: a [`World`] from its parts — the robot (a URDF file or string), its
//! planning groups, the tool, the balancer and the static obstacles — validated once, with the
//! checks and messages of the scene file (whose loader is one user of the builder).
//!
//! The parts are the scene file's sections as Rust values ([`GroupConfig`], [`ToolConfig`],
//! [`BalancerConfig`], [`ObstacleConfig`]), in its units (metres, kilograms, newtons,
//! degrees). Every value error is [`Error::Invalid`](crate::Error::Invalid) naming the field as the scene file
//! spells it (`balancer.tension_n`, `robot.groups[1].home_deg`).

use std::path::{Path, PathBuf};

use super::{Group, Tool, World};
use crate::collision::{convex_pieces, Acm, Obstacle};
use crate::config::fields::{self, invalid};
use crate::config::{
    check_parts, BalancerConfig, GroupConfig, ObstacleConfig, SceneConfig, ToolConfig,
};
use crate::error::{Error, Result};
use crate::grasp::{FingerValues, Fingers};
use crate::math::Vec3;
use crate::robot::urdf::{load_urdf, parse_urdf};
use crate::robot::{LinkShape, Robot};
use crate::tether::{Tether, ToolMass};

/// Configurations sampled to find link pairs that never collide, when no SRDF is given
/// (MoveIt's setup assistant uses 10,000 too).
pub const ACM_SAMPLES: usize = 10_000;

/// Where the robot model comes from.
#[derive(Debug, Clone)]
enum Source {
    /// A file.
    File(PathBuf),
    /// Text; relative file names in it (meshes) are resolved from the folder.
    Text { text: String, base_dir: PathBuf },
}

/// Builds a [`World`]; see the [module documentation](self).
///
/// ```no_run
/// use tetherplan::scene::{BalancerConfig, GroupConfig, IkKind, Pose, Shape, ToolConfig, ToolShape};
/// use tetherplan::world::WorldBuilder;
/// # fn main() -> tetherplan::Result<()> {
/// let world = WorldBuilder::new()
///     .urdf_file("assets/robots/ur3_dual.urdf")
///     .group(GroupConfig {
///         name: "left_arm".into(),
///         base_link: "left_base_link".into(),
///         tip_link: "left_tcp".into(),
///         ik: IkKind::Ur,
///         home_deg: vec![15.0, -60.0, -120.0, -180.0, -120.0, 0.0],
///         max_acceleration_deg_s2: 180.0,
///         finger_joints: vec![],
///         fingers_open: vec![],
///         fingers_closed: vec![],
///     })
///     .tool(ToolConfig {
///         name: "screwdriver".into(),
///         mass_kg: 0.3,
///         center_of_mass: [0.0, 0.0, -0.03],
///         connection_point: [0.0, 0.0, 0.075],
///         shapes: vec![ToolShape {
///             shape: Shape::Cylinder { radius: 0.016, length: 0.15 },
///             pose: Pose::default(),
///         }],
///         start: Pose { xyz: [0.38, 0.0, 1.32], rpy_deg: [0.0; 3] },
///     })
///     .balancer(BalancerConfig::new([0.38, 0.0, 1.85]))
///     .build()?;
/// # Ok(()) }
/// ```
#[derive(Debug, Clone)]
pub struct WorldBuilder {
    robot: Option<Source>,
    srdf: Option<Source>,
    groups: Vec<GroupConfig>,
    tool: Option<ToolConfig>,
    balancer: Option<BalancerConfig>,
    obstacles: Vec<ObstacleConfig>,
    planning_margin: f64,
}

impl Default for WorldBuilder {
    fn default() -> Self {
        Self::new()
    }
}

impl WorldBuilder {
    /// A builder with no parts; the planner's checker grows the static scene by
    /// [`super::PLANNING_MARGIN`].
    pub fn new() -> Self {
        WorldBuilder {
            robot: None,
            srdf: None,
            groups: Vec::new(),
            tool: None,
            balancer: None,
            obstacles: Vec::new(),
            planning_margin: super::PLANNING_MARGIN,
        }
    }

    /// The builder of the world a scene file describes (its paths already resolved, as
    /// [`crate::config::load_scene`] returns it).
    pub fn from_config(config: &SceneConfig) -> Self {
        let mut builder = WorldBuilder::new().urdf_file(&config.robot.urdf);
        if let Some(srdf) = &config.robot.srdf {
            builder = builder.srdf_file(srdf);
        }
        builder.groups = config.robot.groups.clone();
        builder.obstacles = config.environment.clone();
        builder
            .tool(config.tool.clone())
            .balancer(config.balancer.clone())
    }

    /// The robot from the URDF file at `path` (mesh file names relative to its folder).
    pub fn urdf_file(mut self, path: impl AsRef<Path>) -> Self {
        self.robot = Some(Source::File(path.as_ref().to_path_buf()));
        self
    }

    /// The robot from URDF text; relative and `package://` mesh file names are resolved
    /// from `base_dir`.
    pub fn urdf_str(mut self, urdf: &str, base_dir: impl AsRef<Path>) -> Self {
        self.robot = Some(Source::Text {
            text: urdf.to_string(),
            base_dir: base_dir.as_ref().to_path_buf(),
        });
        self
    }

    /// Link pairs never checked against each other from the SRDF file at `path` (its
    /// `disable_collisions`), besides adjacent links. Without an SRDF, the pairs that
    /// [`ACM_SAMPLES`] random configurations never bring into contact are found (and cached).
    pub fn srdf_file(mut self, path: impl AsRef<Path>) -> Self {
        self.srdf = Some(Source::File(path.as_ref().to_path_buf()));
        self
    }

    /// As [`WorldBuilder::srdf_file`], from SRDF text.
    pub fn srdf_str(mut self, srdf: &str) -> Self {
        self.srdf = Some(Source::Text {
            text: srdf.to_string(),
            base_dir: PathBuf::new(),
        });
        self
    }

    /// Adds a planning group (an arm); names must be unique.
    pub fn group(mut self, group: GroupConfig) -> Self {
        self.groups.push(group);
        self
    }

    /// The tethered tool, with its pose hanging at the start.
    pub fn tool(mut self, tool: ToolConfig) -> Self {
        self.tool = Some(tool);
        self
    }

    /// The tool balancer and its cable.
    pub fn balancer(mut self, balancer: BalancerConfig) -> Self {
        self.balancer = Some(balancer);
        self
    }

    /// Adds a static obstacle; names must be unique.
    pub fn obstacle(mut self, obstacle: ObstacleConfig) -> Self {
        self.obstacles.push(obstacle);
        self
    }

    /// How much (m) the planner's checker grows the static scene and the cable (default
    /// [`super::PLANNING_MARGIN`]; 0: the exact geometry the certifier checks).
    pub fn planning_margin(mut self, margin: f64) -> Self {
        self.planning_margin = margin;
        self
    }

    /// Validates every part and builds the world and its collision model.
    ///
    /// # Errors
    /// [`Error::Invalid`](crate::Error::Invalid) naming the field of a missing part or a value out of range (the
    /// checks of the scene file), a group whose links do not exist or whose home is outside
    /// the joint limits, a cable that does not hang; the robot's own errors
    /// ([`Error::Urdf`](crate::Error::Urdf), [`Error::Srdf`](crate::Error::Srdf), [`Error::Mesh`](crate::Error::Mesh), [`Error::Io`](crate::Error::Io)).
    pub fn build(self) -> Result<World> {
        let robot_source = self
            .robot
            .as_ref()
            .ok_or_else(|| invalid("robot.urdf", "no robot: give a URDF file or text"))?;
        let tool = self
            .tool
            .as_ref()
            .ok_or_else(|| invalid("tool", "no tool"))?;
        let balancer = self
            .balancer
            .as_ref()
            .ok_or_else(|| invalid("balancer", "no balancer"))?;
        check_parts(&self.groups, tool, balancer, &self.obstacles)?;
        fields::non_negative("planning_margin", self.planning_margin)?;

        let robot = match robot_source {
            Source::File(path) => load_urdf(path)?,
            Source::Text { text, base_dir } => parse_urdf(text, base_dir)?,
        };
        let robot = convex_pieces(&robot)?;
        let acm = collision_matrix(&robot, self.srdf.as_ref())?;
        let groups = self
            .groups
            .iter()
            .enumerate()
            .map(|(i, g)| {
                Group::new(
                    &robot,
                    &g.name,
                    &g.base_link,
                    &g.tip_link,
                    g.ik,
                    g.home_rad(),
                    g.max_acceleration_deg_s2.to_radians(),
                )
                .map_err(|e| invalid(&format!("robot.groups[{i}]"), e.to_string()))
            })
            .collect::<Result<Vec<_>>>()?;
        let srdf_text = match &self.srdf {
            Some(Source::File(path)) => {
                Some(std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?)
            }
            Some(Source::Text { text, .. }) => Some(text.clone()),
            None => None,
        };
        let groups = with_fingers(&robot, groups, &self.groups, srdf_text.as_deref())?;
        let obstacles = self
            .obstacles
            .iter()
            .enumerate()
            .map(|(i, o)| obstacle(o, &format!("environment[{i}]")))
            .collect::<Result<Vec<_>>>()?;
        let shapes = tool
            .shapes
            .iter()
            .enumerate()
            .map(|(i, s)| {
                LinkShape::from_source(s.shape.clone(), s.pose.to_iso())
                    .map_err(|e| invalid(&format!("tool.shapes[{i}]"), e.to_string()))
            })
            .collect::<Result<Vec<_>>>()?;
        let tether = Tether {
            anchor: Vec3::from(balancer.anchor),
            connection_point: Vec3::from(tool.connection_point),
            reference: balancer.reference,
            threshold: balancer.threshold_rad(),
            tension: balancer.tension_n,
            cable_radius: balancer.cable_radius,
            grasp_clearance: balancer.grasp_clearance,
        };
        check_cable(&tether, tool)?;
        let tool = Tool {
            name: tool.name.clone(),
            shapes,
            mass: ToolMass {
                mass: tool.mass_kg,
                center_of_mass: Vec3::from(tool.center_of_mass),
            },
        };
        World::new(
            robot,
            groups,
            acm,
            obstacles,
            tool,
            tether,
            self.planning_margin,
        )
    }
}

/// The obstacle `config` describes; `field` names it in errors.
pub(super) fn obstacle(config: &ObstacleConfig, field: &str) -> Result<Obstacle> {
    let placed = LinkShape::from_source(config.shape.clone(), config.pose.to_iso())
        .map_err(|e| invalid(field, e.to_string()))?;
    Ok(Obstacle {
        name: config.name.clone(),
        pose: placed.origin,
        shape: placed.shape,
    })
}

/// `groups` with their fingers: named by the group's `finger_joints` (`configs`, one per
/// group), or by an SRDF end effector of the group ([`Fingers::from_srdf`] on `srdf`), or
/// found on the model ([`Fingers::detect`]).
fn with_fingers(
    robot: &Robot,
    mut groups: Vec<Group>,
    configs: &[GroupConfig],
    srdf: Option<&str>,
) -> Result<Vec<Group>> {
    let arm_joints: Vec<usize> = groups
        .iter()
        .flat_map(|g| g.chain.robot_joints().iter().copied())
        .collect();
    for (i, (group, config)) in groups.iter_mut().zip(configs).enumerate() {
        let field = |key: &str| format!("robot.groups[{i}].{key}");
        let tcp = group.chain.tip_link();
        if !config.finger_joints.is_empty() {
            let values = FingerValues {
                open: given(&config.fingers_open),
                closed: given(&config.fingers_closed),
            };
            group.fingers = Some(
                Fingers::named(robot, tcp, &config.finger_joints, values)
                    .map_err(|e| invalid(&field("finger_joints"), e.to_string()))?,
            );
            continue;
        }
        for (key, values) in [
            ("fingers_open", &config.fingers_open),
            ("fingers_closed", &config.fingers_closed),
        ] {
            if !values.is_empty() {
                return Err(invalid(
                    &field(key),
                    "values without `finger_joints`: name the joints they are for",
                ));
            }
        }
        let from_srdf = match srdf {
            Some(xml) => Fingers::from_srdf(robot, tcp, &config.name, xml)
                .map_err(|e| invalid("robot.srdf", e.to_string()))?,
            None => None,
        };
        group.fingers = match from_srdf {
            Some(fingers) => Some(fingers),
            None => Fingers::detect(robot, tcp, &arm_joints)
                .map_err(|e| invalid(&format!("robot.groups[{i}]"), e.to_string()))?,
        };
    }
    Ok(groups)
}

/// `values`, or `None` when there are none.
fn given(values: &[f64]) -> Option<&[f64]> {
    (!values.is_empty()).then_some(values)
}

/// Adjacent links, and the SRDF's pairs or (without one) the sampled never-colliding ones.
fn collision_matrix(robot: &Robot, srdf: Option<&Source>) -> Result<Acm> {
    let mut acm = Acm::adjacent(robot);
    match srdf {
        Some(Source::File(path)) => acm.union_with(&Acm::from_srdf_file(robot, path)?),
        Some(Source::Text { text, .. }) => acm.union_with(&Acm::from_srdf_str(robot, text)?),
        None => acm = Acm::sampled_cached(robot, acm, ACM_SAMPLES, 0)?,
    }
    Ok(acm)
}

/// The cable must hang: the anchor strictly above the tool's connection point at the start.
fn check_cable(tether: &Tether, tool: &ToolConfig) -> Result<()> {
    let connection = tether.connection_world(&tool.start.to_iso());
    let along = tether.anchor - connection;
    if !(along.norm() > tether.grasp_clearance && along.z > 0.0) {
        return Err(invalid(
            "balancer.anchor",
            format!(
                "the anchor {:?} must be above the tool's connection point {:?} at the start, by more than the grasp clearance ({} m)",
                tether.anchor.as_slice(),
                connection.as_slice(),
                tether.grasp_clearance
            ),
        ));
    }
    Ok(())
}
