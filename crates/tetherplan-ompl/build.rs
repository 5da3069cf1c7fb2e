//! Build script: compiles the plugin's C++ side (cpp/plugin.cc, against the public header in
//! include/ and OMPL's headers) and the cxx bridge of src/lib.rs into the crate, so that the
//! static library holds everything a C++ program needs besides OMPL itself.
//!
//! OMPL's include and library directories come from the core crate's build script
//! (`links = "ompl"` makes them `DEP_OMPL_INCLUDE` and `DEP_OMPL_LIBDIR`).

fn main() {
    let mut build = cxx_build::bridge("src/lib.rs");
    build
        .file("cpp/plugin.cc")
        .include("include")
        .std("c++17")
        .flag_if_supported("-Wno-deprecated-declarations")
        .flag_if_supported("-Wno-unused-parameter");
    let includes = std::env::var("DEP_OMPL_INCLUDE").unwrap_or_default();
    for dir in std::env::split_paths(&includes) {
        build.include(dir);
    }
    // The example's test (tests/cpp_example.rs) compiles and links a C++ program the same way.
    println!("cargo:rustc-env=TETHERPLAN_OMPL_INCLUDE={includes}");
    println!(
        "cargo:rustc-env=TETHERPLAN_OMPL_LIBDIR={}",
        std::env::var("DEP_OMPL_LIBDIR").unwrap_or_default()
    );
    build.compile("tetherplan_ompl_plugin");

    println!("cargo:rerun-if-changed=src/lib.rs");
    println!("cargo:rerun-if-changed=cpp/plugin.cc");
    println!("cargo:rerun-if-changed=include/tetherplan/ompl.hpp");
}
