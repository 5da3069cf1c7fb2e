//! Motion planning: OMPL's sampling planners behind a safe Rust API.

pub mod ompl;
