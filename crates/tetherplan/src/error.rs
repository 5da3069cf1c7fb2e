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
    /// A motion query is malformed (dimension mismatch, empty goal, bad bounds, ...).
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
    /// Planning ran but found no motion; `what` says which motion and why.
    #[error("no plan: {0}")]
    NoPlan(String),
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

    /// Shorthand for an [`Error::Io`].
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            source,
        }
    }
}
