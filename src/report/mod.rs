//! Output for people and programs: the plan as JSON and a readable terminal summary.

pub mod plots;
pub mod summary;

use crate::error::{Error, Result};
use crate::plan::Plan;
use std::path::Path;

/// Writes `plan` as pretty-printed JSON to `path`.
pub fn write_plan_json(plan: &Plan, path: &Path) -> Result<()> {
    let text = serde_json::to_string_pretty(plan)
        .map_err(|e| Error::io(path, std::io::Error::other(e.to_string())))?;
    std::fs::write(path, text).map_err(|e| Error::io(path, e))
}
