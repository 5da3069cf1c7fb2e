//! Every bundled URDF is standard URDF: urdfdom's `check_urdf` (Debian's liburdfdom-tools,
//! the parser of RViz, MoveIt and pinocchio) accepts it.
//!
//! The test skips (with a message) only when `check_urdf` is missing and
//! `TETHERPLAN_REQUIRE_URDFDOM` is not set; `.ci/run` sets it, and `scripts/bootstrap.sh`
//! installs liburdfdom-tools.

mod support;

use std::path::{Path, PathBuf};
use std::process::Command;

/// The URDF files under `dir`, recursively; symbolic links are not followed (the fetched
/// robots' `assets/robots/fetched` links to a cache outside the repository).
fn urdfs(dir: &Path, out: &mut Vec<PathBuf>) {
    let entries = std::fs::read_dir(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    for entry in entries {
        let entry = entry.expect("a directory entry");
        let path = entry.path();
        if entry.file_type().is_ok_and(|t| t.is_symlink()) {
            continue;
        }
        if path.is_dir() {
            urdfs(&path, out);
        } else if path.extension().is_some_and(|e| e == "urdf") {
            out.push(path);
        }
    }
}

#[test]
fn every_bundled_urdf_passes_urdfdoms_check_urdf() {
    let assets = support::repo_root().join("assets");
    let mut files = Vec::new();
    urdfs(&assets, &mut files);
    assert!(!files.is_empty(), "no URDF under {}", assets.display());
    if Command::new("check_urdf").arg("--help").output().is_err() {
        assert!(
            std::env::var_os("TETHERPLAN_REQUIRE_URDFDOM").is_none(),
            "TETHERPLAN_REQUIRE_URDFDOM is set but check_urdf is missing: run scripts/bootstrap.sh"
        );
        eprintln!(
            "SKIPPED the urdfdom test: check_urdf is missing (scripts/bootstrap.sh installs \
             Debian's liburdfdom-tools; set TETHERPLAN_REQUIRE_URDFDOM=1 to make this a failure)"
        );
        return;
    }
    for file in &files {
        let run = Command::new("check_urdf")
            .arg(file)
            .output()
            .expect("check_urdf runs");
        let stdout = String::from_utf8_lossy(&run.stdout);
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert!(
            run.status.success() && stdout.contains("Successfully Parsed XML"),
            "{}: check_urdf refused it:\n{stdout}\n{stderr}",
            file.display()
        );
        assert!(!stderr.contains("Error"), "{}:\n{stderr}", file.display());
    }
}
