//! tetherplan: manipulation planning of tethered tools hanging from a tool balancer.
//!
//! Rust owns the world model ([`robot`], [`collision`], [`tether`]), the state validity
//! checker and the task planner; OMPL's sampling planners, reached through a `cxx` bridge
//! ([`motion::ompl`]), plan each arm motion.
#![warn(missing_docs)]

pub mod collision;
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
pub mod world;

pub use error::{Error, Result};
