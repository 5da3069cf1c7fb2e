//! Build script: packs the HTML viewer's JavaScript: three.js from the workspace's
//! `viewer/node_modules` (installed by `scripts/bootstrap.sh` with `npm ci`) and the viewer's
//! own `viewer/src/viewer.js`, their import specifiers rewritten to placeholders that the
//! page's loader replaces with blob URLs, each gzip-compressed and base64-encoded into
//! `$OUT_DIR/viewer_lib.js`.

fn main() {
    pack_viewer();
}

const NO_THREE: &str = "three.js not found in viewer/node_modules (the HTML viewer embeds it): \
run `bash scripts/bootstrap.sh` (it runs `npm ci` in viewer/)";

/// One module of the viewer: its file and the import specifiers to rewrite into the
/// placeholders of `viewer/src/loader.js`.
struct Module {
    key: &'static str,
    file: &'static str,
    imports: &'static [(&'static str, &'static str)],
}

const MODULES: [Module; 4] = [
    Module {
        key: "core",
        file: "../../viewer/node_modules/three/build/three.core.js",
        imports: &[],
    },
    Module {
        key: "three",
        file: "../../viewer/node_modules/three/build/three.module.js",
        imports: &[("'./three.core.js'", "'__three_core__'")],
    },
    Module {
        key: "controls",
        file: "../../viewer/node_modules/three/examples/jsm/controls/OrbitControls.js",
        imports: &[("from 'three'", "from '__three__'")],
    },
    Module {
        key: "viewer",
        file: "../../viewer/src/viewer.js",
        imports: &[
            ("from 'three'", "from '__three__'"),
            (
                "from 'three/addons/controls/OrbitControls.js'",
                "from '__three_controls__'",
            ),
        ],
    },
];

fn pack_viewer() {
    use base64::Engine as _;
    use std::io::Write as _;
    let mut lib = String::from("window.__tetherplanLib = {");
    for module in &MODULES {
        println!("cargo:rerun-if-changed={}", module.file);
        let mut text = match std::fs::read_to_string(module.file) {
            Ok(text) => text,
            Err(err) if module.file.contains("node_modules") => {
                panic!("{NO_THREE}\n({}: {err})", module.file)
            }
            Err(err) => panic!("{}: {err}", module.file),
        };
        for (from, to) in module.imports {
            if !text.contains(from) {
                panic!(
                    "{}: no import {from} to rewrite (has three.js changed its layout? \
                     viewer/package-lock.json pins the version the viewer was written for)",
                    module.file
                );
            }
            text = text.replace(from, to);
        }
        let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::best());
        let packed = gz
            .write_all(text.as_bytes())
            .and_then(|()| gz.finish())
            .unwrap_or_else(|err| panic!("{}: gzip: {err}", module.file));
        let encoded = base64::engine::general_purpose::STANDARD.encode(packed);
        lib.push_str(&format!("{}: \"{encoded}\", ", module.key));
    }
    lib.push_str("};\n");
    let out_dir = std::env::var("OUT_DIR").expect("cargo sets OUT_DIR for build scripts");
    let out = std::path::Path::new(&out_dir).join("viewer_lib.js");
    std::fs::write(&out, lib).unwrap_or_else(|err| panic!("{}: {err}", out.display()));
}
