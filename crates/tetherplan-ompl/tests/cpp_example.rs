//! Builds examples/cpp/plan_transfer.cc with the system C++ compiler against this crate's
//! static library, the public header and OMPL, as a C++ user would, and runs it: it must plan
//! the paper scene's transfer with the plugged-in checker and have the path certified; and a
//! missing scene file must come back as a tetherplan::Error with the library's message.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The static library cargo built for this test run: in the test binary's directory, as
/// `libtetherplan_ompl-HASH.a` (one per profile built; the newest is from the current
/// sources, since cargo rebuilt this run's before running it).
fn static_library() -> PathBuf {
    let exe = std::env::current_exe().expect("the test binary's path");
    let deps = exe.parent().expect("the test binary's directory");
    std::fs::read_dir(deps)
        .expect("the test binary's directory is readable")
        .filter_map(|entry| entry.ok().map(|e| e.path()))
        .filter(|path| {
            path.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("libtetherplan_ompl") && n.ends_with(".a"))
        })
        .max_by_key(|path| path.metadata().and_then(|m| m.modified()).ok())
        .unwrap_or_else(|| panic!("no libtetherplan_ompl*.a in {}", deps.display()))
}

/// The example, compiled once per test run.
fn example() -> &'static Path {
    static EXAMPLE: OnceLock<PathBuf> = OnceLock::new();
    EXAMPLE.get_or_init(|| {
        let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("plan_transfer");
        let mut cc = Command::new(std::env::var("CXX").unwrap_or_else(|_| "c++".into()));
        cc.arg("-std=c++17")
            .arg("-O1")
            .arg("-Wall")
            .arg("-Wno-deprecated-declarations")
            .arg(root().join("examples/cpp/plan_transfer.cc"))
            .arg("-I")
            .arg(root().join("crates/tetherplan-ompl/include"));
        for dir in std::env::split_paths(env!("TETHERPLAN_OMPL_INCLUDE")) {
            cc.arg("-I").arg(dir);
        }
        cc.arg("-o").arg(&out).arg(static_library());
        let libdir = env!("TETHERPLAN_OMPL_LIBDIR");
        if !libdir.is_empty() {
            cc.arg(format!("-L{libdir}"));
        }
        cc.args(["-lompl", "-lpthread", "-ldl", "-lm"]);
        let output = cc.output().expect("the C++ compiler (c++) runs");
        assert!(
            output.status.success(),
            "compiling examples/cpp/plan_transfer.cc failed:\n{}",
            String::from_utf8_lossy(&output.stderr)
        );
        out
    })
}

#[test]
fn the_cpp_example_plans_the_transfer_with_the_plugged_in_checker_and_it_is_certified() {
    let scene = root().join("assets/scenes/paper.toml");
    let output = Command::new(example()).arg(&scene).output().unwrap();
    let stdout = String::from_utf8_lossy(&output.stdout);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(
        output.status.code(),
        Some(0),
        "stdout:\n{stdout}\nstderr:\n{stderr}"
    );
    assert!(stdout.contains("certified: yes"), "{stdout}");
    assert!(stdout.starts_with("transfer: "), "{stdout}");
}

#[test]
fn a_missing_scene_is_a_tetherplan_error_with_the_library_message() {
    let missing = root().join("assets/scenes/no_such_scene.toml");
    let output = Command::new(example()).arg(&missing).output().unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    let expected = tetherplan::scene::Scene::load(&missing)
        .expect_err("a missing scene is an error")
        .to_string();
    assert!(
        stderr.contains(&format!("error: {expected}")),
        "stderr: {stderr}\nexpected: {expected}"
    );
}
