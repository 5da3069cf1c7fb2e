//! The `tetherplan` command-line tool: [`tetherplan_cli::command`] parses and runs the
//! commands; this sets up the log output and turns an error into exit code 2.

use clap::Parser;
use std::process::ExitCode;
use tetherplan_cli::command::{run, Cli};

/// mimalloc rather than the system allocator: planning makes many short-lived vectors and a
/// few large graph tables per task, which mimalloc serves in fewer instructions and with
/// fewer page faults than glibc's malloc, for some more resident memory (docs/performance.md,
/// "mimalloc in the CLI").
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() -> ExitCode {
    tetherplan::motion::ompl::forward_logs_to_tracing();
    tracing_subscriber::fmt()
        .with_env_filter(
            tracing_subscriber::EnvFilter::try_from_default_env()
                .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("warn")),
        )
        .with_writer(std::io::stderr)
        .init();
    match run(Cli::parse()) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
