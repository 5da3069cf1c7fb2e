//! The crate's layers run one way: every `crate::` and `super::` path in the source (in `use`
//! lines and inline alike, comments left out) resolves to a module, and no module reaches
//! one in a layer above its own. Inside `collision/`, each file is a layer of its own.
//!
//! The order is the one the crate docs give (`src/lib.rs`); a new module or collision file
//! must be given its place here.

use std::collections::BTreeSet;
use std::fs;
use std::path::{Path, PathBuf};

/// The crate's top modules, bottom first; modules in one entry share a layer.
const LAYERS: &[&[&str]] = &[
    &["math", "markup", "error", "causes"],
    &["config"],
    &["robot"],
    &["collision"],
    &["tether"],
    &["grasp"],
    &["world"],
    &["motion"],
    &["plan", "trajectory"],
    &["task"],
    &["regrasp"],
    &["scene"],
];

/// The files of `collision/`, bottom first: plain shapes and distances, the sphere covers
/// and the allowed-collision matrix, then the model that assembles them and its checks.
const COLLISION: &[&str] = &[
    "hull",
    "fit",
    "distance",
    "mask",
    "shape",
    "tree",
    "spheres",
    "capsules",
    "disk_cache",
    "sphere_cache",
    "acm",
    "pieces",
    "geometry",
    "fixed",
    "model",
    "prepared",
    "sampling",
    "screen",
];

fn src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in fs::read_dir(dir).expect("src is readable") {
        let path = entry.expect("a directory entry").path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The module path of a source file: `src/a/b.rs` and `src/a/b/mod.rs` are `[a, b]`.
fn module_of(file: &Path) -> Vec<String> {
    let rel = file.strip_prefix(src()).expect("under src");
    let mut parts: Vec<String> = rel
        .iter()
        .map(|p| p.to_string_lossy().trim_end_matches(".rs").to_string())
        .collect();
    if parts.last().is_some_and(|p| p == "mod" || p == "lib") {
        parts.pop();
    }
    parts
}

/// The source without comments (line comments, doc comments and block comments) and without
/// the contents of string literals.
fn code_of(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let bytes = text.as_bytes();
    let mut i = 0;
    while i < bytes.len() {
        if text[i..].starts_with("//") {
            while i < bytes.len() && bytes[i] != b'\n' {
                i += 1;
            }
        } else if text[i..].starts_with("/*") {
            let end = text[i + 2..]
                .find("*/")
                .map_or(bytes.len(), |e| i + 2 + e + 2);
            out.extend(text[i..end].chars().filter(|&c| c == '\n'));
            i = end;
        } else if bytes[i] == b'"' {
            out.push('"');
            i += 1;
            while i < bytes.len() && bytes[i] != b'"' {
                if bytes[i] == b'\\' {
                    i += 1;
                }
                if bytes.get(i) == Some(&b'\n') {
                    out.push('\n');
                }
                i += 1;
            }
            out.push('"');
            i += 1;
        } else {
            let c = text[i..].chars().next().expect("a char");
            out.push(c);
            i += c.len_utf8();
        }
    }
    out
}

/// Every `crate::a::b` and `super::x` path of `code`, as written, with its line; `use`
/// groups (`crate::{a, b::c}`) are expanded.
fn paths_in(code: &str) -> Vec<(usize, String)> {
    let mut found = Vec::new();
    for (n, line) in code.lines().enumerate() {
        let mut rest = line;
        while let Some(at) = ["crate::", "super::"]
            .iter()
            .filter_map(|p| rest.find(p))
            .min()
        {
            let before = rest[..at].chars().last();
            let tail = &rest[at..];
            let len = tail
                .find(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':'))
                .unwrap_or(tail.len());
            let path = tail[..len].trim_end_matches(':').to_string();
            if before.is_none_or(|c| !(c.is_alphanumeric() || c == '_')) {
                if tail[len..].starts_with('{') {
                    let group_end = tail[len..].find('}').map_or(tail.len(), |e| len + e);
                    for item in tail[len + 1..group_end].split(',') {
                        let item = item.trim().trim_start_matches('{');
                        let head = item
                            .split(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':'))
                            .next()
                            .unwrap_or("");
                        if !head.is_empty() && head != "self" {
                            found.push((n + 1, format!("{path}::{head}")));
                        }
                    }
                }
                found.push((n + 1, path));
            }
            rest = &rest[at + len.max(1)..];
        }
    }
    found
}

/// The module a path written in module `here` names: its leading module segments (the
/// rest, an item's name, does not change the layer).
fn target_of(path: &str, here: &[String]) -> Vec<String> {
    let mut segments: Vec<&str> = path.split("::").filter(|s| !s.is_empty()).collect();
    let mut module: Vec<String> = match segments.first() {
        Some(&"crate") => {
            segments.remove(0);
            Vec::new()
        }
        _ => here.to_vec(),
    };
    while segments.first() == Some(&"super") {
        segments.remove(0);
        module.pop();
    }
    module.extend(segments.iter().map(|s| s.to_string()));
    module
}

fn layer(module: &str) -> Option<usize> {
    LAYERS.iter().position(|l| l.contains(&module))
}

/// Why `target`, reached from `here`, runs upward; `None` when it does not.
fn upward(here: &[String], target: &[String]) -> Option<String> {
    let (Some(from), Some(to)) = (here.first(), target.first()) else {
        return None;
    };
    if from != to {
        let (a, b) = (layer(from)?, layer(to)?);
        return (b > a).then(|| format!("`{from}` (layer {a}) imports `{to}` (layer {b})"));
    }
    if from == "collision" && here.len() >= 2 && target.len() >= 2 {
        let rank = |f: &str| COLLISION.iter().position(|c| *c == f);
        let (a, b) = (rank(&here[1])?, rank(&target[1])?);
        return (b > a).then(|| {
            format!(
                "collision/{}.rs imports collision/{}.rs, a later layer",
                here[1], target[1]
            )
        });
    }
    None
}

#[test]
fn no_module_imports_from_a_layer_above_its_own() {
    let mut files = Vec::new();
    rust_files(&src(), &mut files);
    files.sort();
    let mut problems = BTreeSet::new();
    for file in &files {
        let module = module_of(file);
        if let Some(top) = module.first() {
            assert!(
                layer(top).is_some(),
                "module `{top}` has no layer: give it one in tests/layers.rs"
            );
            if top == "collision" && module.len() >= 2 {
                assert!(
                    COLLISION.contains(&module[1].as_str()),
                    "collision/{}.rs has no layer: give it one in tests/layers.rs",
                    module[1]
                );
            }
        }
        let text = fs::read_to_string(file).expect("a readable source file");
        for (line, path) in paths_in(&code_of(&text)) {
            let target = target_of(&path, &module);
            if module.first().map(String::as_str) == Some("collision")
                && target.first().map(String::as_str) == Some("collision")
                && target.len() >= 2
                && !COLLISION.contains(&target[1].as_str())
            {
                problems.insert(format!(
                    "{}:{line}: `{path}`: inside collision/, name the file (collision::FILE::item), not the module's re-export",
                    file.display()
                ));
            }
            if let Some(why) = upward(&module, &target) {
                problems.insert(format!("{}:{line}: `{path}`: {why}", file.display()));
            }
        }
    }
    assert!(
        problems.is_empty(),
        "imports that run upward:\n{}",
        problems.into_iter().collect::<Vec<_>>().join("\n")
    );
}

#[test]
fn the_checker_finds_an_upward_import_and_skips_comments() {
    let here = vec!["robot".to_string(), "chain".to_string()];
    let code = code_of(
        "use crate::math::Iso3;\n/// [`crate::scene::Scene`]\nuse crate::{error::Error, world::World};\nlet s = \"crate::task\";\n",
    );
    let found: Vec<String> = paths_in(&code)
        .into_iter()
        .filter_map(|(_, path)| upward(&here, &target_of(&path, &here)))
        .collect();
    assert_eq!(
        found,
        ["`robot` (layer 2) imports `world` (layer 6)"],
        "{code}"
    );
    let collision = vec!["collision".to_string(), "spheres".to_string()];
    assert!(upward(
        &collision,
        &target_of("super::model::CollisionModel", &collision)
    )
    .is_some());
    assert!(upward(&collision, &target_of("super::fit::Polytope", &collision)).is_none());
}
