//! The robots `scripts/fetch-robots.sh` fetches (`assets/robots/fetched`): a test that needs
//! them skips with a note when they are missing, unless `TETHERPLAN_REQUIRE_ROBOTS` is set
//! (`.ci/run` sets it): then it fails.

use std::path::{Path, PathBuf};

/// `relative` under the fetched robots' folder (for example
/// `example-robot-data/robots/panda_description`), or `None` (skip) when it is missing.
pub fn fetched(relative: &str) -> Option<PathBuf> {
    let dir = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets/robots/fetched"))
        .join(relative);
    if dir.exists() {
        return Some(dir);
    }
    assert!(
        std::env::var_os("TETHERPLAN_REQUIRE_ROBOTS").is_none(),
        "TETHERPLAN_REQUIRE_ROBOTS is set but {} is missing: run scripts/fetch-robots.sh",
        dir.display()
    );
    eprintln!(
        "skipped: {} is missing (run scripts/fetch-robots.sh; set TETHERPLAN_REQUIRE_ROBOTS=1 to make this a failure)",
        dir.display()
    );
    None
}
