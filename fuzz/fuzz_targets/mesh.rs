//! Arbitrary bytes as a mesh file: the first byte picks the format (even: `.stl`, binary or
//! ASCII; odd: `.obj`), the rest is the file's content. Loading never panics, and every
//! failure is a mesh error naming the file.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::path::PathBuf;
use tetherplan::Error;

fuzz_target!(|data: &[u8]| {
    let Some((&selector, content)) = data.split_first() else {
        return;
    };
    let extension = if selector % 2 == 0 { "stl" } else { "obj" };
    // One file per process, rewritten for every input.
    let path: PathBuf = std::env::temp_dir().join(format!(
        "tetherplan-fuzz-mesh-{}.{extension}",
        std::process::id()
    ));
    if std::fs::write(&path, content).is_err() {
        return;
    }
    match tetherplan::robot::mesh::load_convex_mesh(&path, [1.0, 1.0, 1.0]) {
        Ok(_) => {}
        Err(Error::Mesh { path: named, .. }) => assert_eq!(named, path),
        Err(other) => panic!("unexpected error kind: {other}"),
    }
});
