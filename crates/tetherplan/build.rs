//! Build script: with the `ompl` feature (the default), finds OMPL through pkg-config and
//! compiles the C++ side of the bridge; without it, does nothing.
//!
//! Debian's `ompl.pc` (libompl-dev 1.5.2) has a partly broken `Libs` line
//! (`-L_link_dirs-NOTFOUND` and absolute boost `.so` paths that need not exist), so it is
//! probed for include paths only; the link line (`-lompl`, which pulls its own boost and ode
//! dependencies in through the shared library) is written here.

const MISSING: &str =
    "OMPL not found: install Debian's libompl-dev (apt-get install libompl-dev pkg-config)";

fn main() {
    // Without the `ompl` feature there is no bridge to build and nothing to link.
    if std::env::var_os("CARGO_FEATURE_OMPL").is_none() {
        return;
    }
    let ompl = match pkg_config::Config::new()
        .atleast_version("1.5")
        .cargo_metadata(false)
        .probe("ompl")
    {
        Ok(lib) => lib,
        Err(err) => panic!("{MISSING}\n(pkg-config: {err})"),
    };

    if let Ok(libdir) = pkg_config::get_variable("ompl", "libdir") {
        if !libdir.is_empty() {
            println!("cargo:rustc-link-search=native={libdir}");
            // For crates that link C++ programs against OMPL (`DEP_OMPL_LIBDIR`).
            println!("cargo:libdir={libdir}");
        }
    }
    println!("cargo:rustc-link-lib=dylib=ompl");
    // OMPL's include directories for crates that compile C++ against OMPL too
    // (`DEP_OMPL_INCLUDE` in their build scripts; crates/tetherplan-ompl).
    if let Ok(dirs) = std::env::join_paths(&ompl.include_paths) {
        println!("cargo:include={}", dirs.to_string_lossy());
    }

    let mut build = cxx_build::bridge("src/motion/ompl.rs");
    build
        .file("cpp/bridge.cc")
        .file("cpp/benchmark.cc")
        .std("c++17")
        .flag_if_supported("-Wno-deprecated-declarations")
        .flag_if_supported("-Wno-unused-parameter");
    for dir in &ompl.include_paths {
        build.include(dir);
    }
    build.compile("tetherplan_ompl_bridge");

    println!("cargo:rerun-if-changed=src/motion/ompl.rs");
    println!("cargo:rerun-if-changed=cpp/bridge.h");
    println!("cargo:rerun-if-changed=cpp/bridge.cc");
    println!("cargo:rerun-if-changed=cpp/problem.h");
    println!("cargo:rerun-if-changed=cpp/benchmark.h");
    println!("cargo:rerun-if-changed=cpp/benchmark.cc");
}
