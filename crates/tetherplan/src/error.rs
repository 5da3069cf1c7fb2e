//! The one error type of the public API.
//!
//! Every fallible public function returns [`Result`]. Errors name what was wrong and where:
//! the file, the TOML field path, the planner parameter, the plan segment. Dependency error
//! types (`cxx::Exception`, `urdf_rs::UrdfError`, `toml::de::Error`) are turned into text
//! here so that they stay out of the public API.

use std::path::PathBuf;

/// Result with the crate's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Everything that can go wrong in tetherplan.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// What the operating system said.
        source: std::io::Error,
    },
    /// A URDF file is malformed or describes an invalid robot.
    #[error("URDF {path}: {message}")]
    Urdf {
        /// The URDF file (or `<string>` when parsed from memory).
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// An SRDF file (allowed-collision pairs) is malformed or names an unknown link.
    #[error("SRDF {path}: {message}")]
    Srdf {
        /// The SRDF file (or `<string>` when parsed from memory).
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// A mesh file could not be loaded or is degenerate.
    #[error("mesh {path}: {message}")]
    Mesh {
        /// The mesh file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// A scene file is malformed or a value is out of range.
    #[error("scene {file}: field `{field}`: {message}")]
    Scene {
        /// The scene file (or `<string>`).
        file: PathBuf,
        /// Dotted path of the offending field, for example `tether.threshold_deg`.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// A planner configuration file (`assets/planners.toml`) is malformed, or a configuration
    /// names an unknown planner, parameter or value.
    #[error("planner configs {file}: `{field}`: {message}")]
    PlannerConfig {
        /// The configuration file (or `<string>`).
        file: PathBuf,
        /// Dotted path of the offending item, for example `configs.RRTConnect_short.range`.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// A value given to the library (a part of a world, a setting) is missing or out of
    /// range; `field` is named as the scene file spells it, for example `balancer.tension_n`.
    #[error("field `{field}`: {message}")]
    Invalid {
        /// Dotted path of the offending field.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// A kinematic chain or planning group is invalid (unknown link, not a chain, ...).
    #[error("robot model: {0}")]
    Robot(String),
    /// Inverse kinematics could not be set up for a chain (for example: not UR-like).
    #[error("inverse kinematics: {0}")]
    Ik(String),
    /// The planner name is not one of OMPL's geometric planners known to tetherplan.
    #[error("unknown planner `{name}`; valid planners: {}", valid.join(", "))]
    UnknownPlanner {
        /// The requested name.
        name: String,
        /// Every valid planner name.
        valid: Vec<String>,
    },
    /// A planner parameter is not one the planner has, or its value was refused.
    #[error("planner `{planner}` has no parameter `{key}` (or refused value `{value}`); its parameters: {}", valid.join(", "))]
    PlannerParameter {
        /// The planner.
        planner: String,
        /// The parameter key.
        key: String,
        /// The value given.
        value: String,
        /// The parameters the planner has.
        valid: Vec<String>,
    },
    /// An OMPL motion query is malformed (dimension mismatch, empty goal, bad bounds, ...).
    #[error("motion query: {0}")]
    Query(String),
    /// OMPL threw a C++ exception.
    #[error("OMPL: {0}")]
    Ompl(String),
    /// The Rust state validity checker panicked while OMPL was planning; planning was stopped.
    #[error("state validity checker panicked: {0}")]
    CheckerPanic(String),
    /// A plan (read from a file, or given to a report) is malformed or does not fit the
    /// world it is shown in.
    #[error("plan: {0}")]
    Plan(String),
    /// Planning was stopped through its [`CancelToken`](crate::motion::CancelToken).
    #[error("planning was cancelled")]
    Cancelled,
    /// Planning ran but found no plan: `cause` says which kind of failure, `why` which motion
    /// and why in words.
    #[error("no plan: {why}")]
    NoPlan {
        /// The kind of failure.
        cause: NoPlanCause,
        /// Which motion or check failed, and why.
        why: String,
    },
}

/// Why a task has no plan: the kind of failure, for programs that act on it (the words are in
/// [`Error::NoPlan`]'s `why`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[non_exhaustive]
pub enum NoPlanCause {
    /// The task has no grasps to try.
    NoGrasps,
    /// θ at the goal pose is above the threshold (constrained): no grasp can help.
    ThetaAtGoal,
    /// No arm has a valid IK branch with a straight approach at the start for any grasp.
    NoIkAtStart,
    /// No arm can hold the tool at the goal with a valid IK branch and a straight retreat.
    NoIkAtGoal,
    /// An arm's state before a motion is already invalid (in collision, or θ past the
    /// threshold), so no motion can start from it.
    InvalidStart,
    /// A joint wall (a turn that no state can pass) separates the start from every goal
    /// branch of a motion.
    JointWall,
    /// The sampling planner found no exact solution for a motion within its budget.
    MotionNotFound,
    /// The independent certifier refused a planned motion.
    Refused,
    /// The regrasp graph has no route left from the start to the goal.
    NoRoute,
    /// Motion planning failed as many times as the regrasp planner allows.
    MotionBudget,
}

impl NoPlanCause {
    /// Every cause, in the order reports list them.
    pub const ALL: [NoPlanCause; 10] = [
        NoPlanCause::NoGrasps,
        NoPlanCause::ThetaAtGoal,
        NoPlanCause::NoIkAtStart,
        NoPlanCause::NoIkAtGoal,
        NoPlanCause::InvalidStart,
        NoPlanCause::JointWall,
        NoPlanCause::MotionNotFound,
        NoPlanCause::Refused,
        NoPlanCause::NoRoute,
        NoPlanCause::MotionBudget,
    ];

    /// The cause in words, for reports.
    pub fn describe(self) -> &'static str {
        match self {
            NoPlanCause::NoGrasps => "no grasps",
            NoPlanCause::ThetaAtGoal => "θ at the goal",
            NoPlanCause::NoIkAtStart => "no IK at the start",
            NoPlanCause::NoIkAtGoal => "no IK at the goal",
            NoPlanCause::InvalidStart => "invalid start state",
            NoPlanCause::JointWall => "joint wall",
            NoPlanCause::MotionNotFound => "no motion found",
            NoPlanCause::Refused => "refused by the certifier",
            NoPlanCause::NoRoute => "no route",
            NoPlanCause::MotionBudget => "motion budget spent",
        }
    }

    /// The cause's name in snake case, as the plan JSON and the Python bindings spell it.
    pub fn name(self) -> &'static str {
        match self {
            NoPlanCause::NoGrasps => "no_grasps",
            NoPlanCause::ThetaAtGoal => "theta_at_goal",
            NoPlanCause::NoIkAtStart => "no_ik_at_start",
            NoPlanCause::NoIkAtGoal => "no_ik_at_goal",
            NoPlanCause::InvalidStart => "invalid_start",
            NoPlanCause::JointWall => "joint_wall",
            NoPlanCause::MotionNotFound => "motion_not_found",
            NoPlanCause::Refused => "refused",
            NoPlanCause::NoRoute => "no_route",
            NoPlanCause::MotionBudget => "motion_budget",
        }
    }
}

/// A task without a plan: the cause, and why in words.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NoPlan {
    /// The kind of failure.
    pub cause: NoPlanCause,
    /// Which motion or check failed, and why.
    pub why: String,
}

impl NoPlan {
    /// The failure `cause`, with `why` in words.
    pub fn new(cause: NoPlanCause, why: impl Into<String>) -> Self {
        NoPlan {
            cause,
            why: why.into(),
        }
    }
}

impl From<NoPlan> for Error {
    fn from(no: NoPlan) -> Self {
        Error::NoPlan {
            cause: no.cause,
            why: no.why,
        }
    }
}

impl Error {
    /// Shorthand for an [`Error::Scene`].
    pub fn scene(
        file: impl Into<PathBuf>,
        field: impl Into<String>,
        message: impl Into<String>,
    ) -> Self {
        Error::Scene {
            file: file.into(),
            field: field.into(),
            message: message.into(),
        }
    }

    /// The error as one of the scene file `file`: an [`Error::Invalid`] becomes the
    /// [`Error::Scene`] of the same field and message; other errors stay as they are.
    pub fn in_scene(self, file: impl Into<PathBuf>) -> Self {
        match self {
            Error::Invalid { field, message } => Error::scene(file, field, message),
            other => other,
        }
    }

    /// Shorthand for an [`Error::NoPlan`].
    pub fn no_plan(cause: NoPlanCause, why: impl Into<String>) -> Self {
        NoPlan::new(cause, why).into()
    }

    /// Shorthand for an [`Error::Invalid`] of `field`.
    pub fn invalid(field: impl Into<String>, message: impl Into<String>) -> Self {
        Error::Invalid {
            field: field.into(),
            message: message.into(),
        }
    }

    /// Shorthand for an [`Error::Io`].
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            source,
        }
    }
}
