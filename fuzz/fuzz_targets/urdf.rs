//! Arbitrary bytes, read as UTF-8, as URDF text whose meshes resolve from `assets/robots`:
//! parsing never panics.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let Ok(xml) = std::str::from_utf8(data) else {
        return;
    };
    let base_dir = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/robots"));
    let _ = tetherplan::robot::urdf::parse_urdf(xml, base_dir);
});
