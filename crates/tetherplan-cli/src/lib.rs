//! The `tetherplan` command-line tool's library: the paper's experiment and the soak
//! ([`experiment`]), planner benchmarks ([`bench`](mod@bench)), and the plan's reports: terminal
//! summary, JSON, plots and the HTML viewer ([`report`]); `tetherplan check`, the doctor of a
//! new set-up ([`check`]). The planner itself is the
//! [`tetherplan`] core crate.
#![warn(missing_docs)]

pub mod bench;
pub mod check;
pub mod experiment;
pub mod report;
