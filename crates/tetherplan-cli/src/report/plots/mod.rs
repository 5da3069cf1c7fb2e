//! Plots of a plan and of the experiment, as PNG or SVG (chosen by the file's extension):
//! [`figure`] holds the plumbing every plot shares (backends, font, PNG encoding), [`plan`]
//! the plan's θ and torque plots, [`experiment`] the experiment's figure.

pub mod experiment;
pub(crate) mod figure;
pub mod plan;

pub use experiment::experiment_figure;
pub(crate) use figure::{styled, write_figure, Drawn, Figure, FONT};
pub use plan::{theta_comparison_plot, theta_plot, torque_plot};
