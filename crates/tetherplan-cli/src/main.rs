//! The `tetherplan` command-line tool: [`tetherplan_cli::command`] parses and runs the
//! commands; this sets up the log output and turns an error into exit code 2.

use clap::Parser;
use std::process::ExitCode;
use tetherplan_cli::command::{run, Cli};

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
