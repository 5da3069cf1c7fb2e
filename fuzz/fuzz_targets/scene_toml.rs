//! Arbitrary bytes, read as UTF-8, as a scene file inside `assets/scenes` (so that the
//! bundled URDF resolves): parsing and validation never panic, and every failure is a scene
//! or file error.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::path::Path;
use tetherplan::Error;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let file = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../assets/scenes/fuzz.toml"
    ));
    match tetherplan::scene::parse_scene(text, file) {
        Ok(_) | Err(Error::Scene { .. }) | Err(Error::Io { .. }) => {}
        Err(other) => panic!("unexpected error kind: {other}"),
    }
});
