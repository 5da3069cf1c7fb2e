//! Output for people and programs: the plan as JSON, a readable terminal summary, plots and
//! the HTML viewer.

pub mod plots;
pub mod summary;
pub mod viewer;

use std::path::Path;
use tetherplan::error::{Error, Result};
use tetherplan::plan::{Plan, PLAN_FORMAT};

/// Writes `plan` as pretty-printed JSON to `path`.
pub fn write_plan_json(plan: &Plan, path: &Path) -> Result<()> {
    let text = serde_json::to_string_pretty(plan)
        .map_err(|e| Error::io(path, std::io::Error::other(e.to_string())))?;
    std::fs::write(path, text).map_err(|e| Error::io(path, e))
}

/// Reads a plan written by [`write_plan_json`], of any format up to
/// [`tetherplan::plan::PLAN_FORMAT`]. Fails with [`Error::Io`] when the file cannot be read
/// and [`Error::Plan`] naming the file, line and field when it is not a plan, or naming its
/// format when it is newer than this build reads.
pub fn read_plan_json(path: &Path) -> Result<Plan> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let mut deserializer = serde_json::Deserializer::from_str(&text);
    let plan: Plan = serde_path_to_error::deserialize(&mut deserializer).map_err(|e| {
        Error::Plan(format!(
            "{}: field `{}`: {}",
            path.display(),
            e.path(),
            e.inner()
        ))
    })?;
    if plan.format > PLAN_FORMAT {
        return Err(Error::Plan(format!(
            "{}: field `format`: plan format {} is newer than this build reads ({PLAN_FORMAT})",
            path.display(),
            plan.format
        )));
    }
    Ok(plan)
}
