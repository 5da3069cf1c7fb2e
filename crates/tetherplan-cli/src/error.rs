//! The command-line tool's errors: a malformed argument, or an error of the core library.

/// An error of a `tetherplan` command. Every one exits with code 2.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// A command-line argument is malformed or out of range; `flag` names it as typed
    /// (`--handover-spins`).
    #[error("{flag}: {message}")]
    Argument {
        /// The argument, as typed on the command line.
        flag: &'static str,
        /// What is wrong with it.
        message: String,
    },
    /// A problem file of `tetherplan bench mbm` is malformed: `field` is the path of the
    /// offending value (`problems.box[3].cylinder[0].radius`; empty for JSON that does not
    /// parse at all).
    #[error("problems {}: `{field}`: {message}", file.display())]
    Problems {
        /// The problem file.
        file: std::path::PathBuf,
        /// The path of the field.
        field: String,
        /// What is wrong with it.
        message: String,
    },
    /// An error of the core library (a scene that does not load, no plan, a file not
    /// written, ...).
    #[error(transparent)]
    Core(#[from] tetherplan::Error),
}

/// The result of a command.
pub type Result<T> = std::result::Result<T, CliError>;

impl CliError {
    /// A [`CliError::Argument`].
    pub fn argument(flag: &'static str, message: impl Into<String>) -> Self {
        CliError::Argument {
            flag,
            message: message.into(),
        }
    }
}
