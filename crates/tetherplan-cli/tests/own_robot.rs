//! docs/own-robot.md, "Your own robot": the commands its "The commands" section shows run on
//! the dual Panda as the page says (`check` ready, `plan` certified with its files written,
//! `soak` with its region, handovers and no violation).
//!
//! Needs the fetched robots (`scripts/fetch-robots.sh`): skips without them, fails under
//! `TETHERPLAN_REQUIRE_ROBOTS` (set by `.ci/run`).

use std::path::{Path, PathBuf};
use std::process::Command;

fn repo() -> PathBuf {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../..")).to_path_buf()
}

/// The lines of the first ```sh block after the heading `## The commands`.
fn commands(page: &str) -> Vec<String> {
    let section = page
        .split_once("\n## The commands\n")
        .map(|(_, rest)| rest)
        .expect("a `## The commands` section");
    let block = section
        .split_once("```sh\n")
        .and_then(|(_, rest)| rest.split_once("\n```"))
        .map(|(block, _)| block)
        .expect("a ```sh block in it");
    block
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(str::to_string)
        .collect()
}

#[test]
fn the_guides_commands_run_on_the_dual_panda() {
    if !repo()
        .join("assets/robots/fetched/dual_panda/dual_panda.srdf")
        .is_file()
    {
        assert!(
            std::env::var_os("TETHERPLAN_REQUIRE_ROBOTS").is_none(),
            "TETHERPLAN_REQUIRE_ROBOTS is set but the fetched robots are missing: run \
             scripts/fetch-robots.sh"
        );
        eprintln!("skipped: no fetched robots (scripts/fetch-robots.sh)");
        return;
    }
    let page = std::fs::read_to_string(repo().join("docs/own-robot.md")).expect("the guide");
    let lines = commands(&page);
    assert_eq!(lines.len(), 3, "{lines:?}");
    // The files the commands write go to a scratch folder; the scene is the repository's.
    let dir = tempfile::tempdir().expect("temp dir");
    for line in &lines {
        let words: Vec<String> = line
            .split_whitespace()
            .map(|w| {
                if w.starts_with("assets/") {
                    repo().join(w).display().to_string()
                } else {
                    w.to_string()
                }
            })
            .collect();
        assert_eq!(words[0], "tetherplan", "{line}");
        let run = Command::new(env!("CARGO_BIN_EXE_tetherplan"))
            .args(&words[1..])
            .current_dir(dir.path())
            .output()
            .expect("runs");
        let out = String::from_utf8_lossy(&run.stdout);
        let err = String::from_utf8_lossy(&run.stderr);
        assert_eq!(run.status.code(), Some(0), "{line}:\n{out}\n{err}");
        match words[1].as_str() {
            "check" => assert!(out.contains("ready: no problem found"), "{out}"),
            "plan" => {
                assert!(out.contains("certified: yes"), "{out}");
                for file in ["plan.json", "plan.html"] {
                    assert!(dir.path().join(file).is_file(), "{file} not written");
                }
            }
            "soak" => {
                assert!(
                    out.starts_with("region: where the arms hold the tool"),
                    "{out}"
                );
                assert!(out.contains("\nhandovers: "), "{out}");
                assert!(out.contains("violations: 0"), "{out}");
            }
            other => panic!("the guide shows `tetherplan {other}`, which this test does not know"),
        }
    }
}
