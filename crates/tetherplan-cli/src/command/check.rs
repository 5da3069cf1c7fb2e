//! `tetherplan check SCENE`: [`crate::check`], the doctor of a new set-up.

use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;

/// The arguments of `tetherplan check`.
#[derive(Args)]
pub struct CheckArgs {
    /// The scene file (TOML).
    pub scene: PathBuf,
}

/// Prints the check's report; exits 0 ready, 1 problems found, 2 the scene cannot load.
pub fn run(args: CheckArgs) -> ExitCode {
    let report = crate::check::check_file(&args.scene);
    print!("{}", report.text);
    ExitCode::from(report.verdict.code())
}
