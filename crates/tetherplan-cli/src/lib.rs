//! The `tetherplan` command-line tool's library: its commands, one module each
//! ([`command`]), with their errors ([`error`]); the paper's experiment and the soak
//! ([`experiment`]), planner benchmarks ([`bench`](mod@bench)), the plan's reports: terminal
//! summary, JSON, plots and the HTML viewer ([`report`]); and `tetherplan check`, the doctor
//! of a new set-up ([`check`]). The planner itself is the [`tetherplan`] core crate.
#![warn(missing_docs)]

pub mod bench;
pub mod check;
pub mod command;
pub mod error;
pub mod experiment;
pub mod report;
