//! `tetherplan planners`: the OMPL planners and their parameters.

use crate::error::Result;
use std::process::ExitCode;

/// Prints each planner with its parameters, one line each.
pub fn run() -> Result<ExitCode> {
    for name in tetherplan::motion::ompl::planner_names() {
        let params = tetherplan::motion::ompl::planner_parameters(&name)?;
        println!("{name}: {}", params.join(", "));
    }
    Ok(ExitCode::SUCCESS)
}
