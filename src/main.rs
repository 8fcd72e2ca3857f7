//! `lamella`: from asymptotic–geodesic gridshell webs to everything a workshop needs.
//!
//! Exit codes: 0 ok, 1 a check failed or warnings were denied, 2 bad input or usage, 3 I/O or
//! environment, 129/130/143 interrupted by SIGHUP/SIGINT/SIGTERM.

use std::process::ExitCode;

use clap::Parser;

use lamella::output;

mod cli;
mod commands;
mod optimize_report;

use cli::{Cli, Command};
use commands::*;

fn main() -> ExitCode {
    output::install_signal_cleanup();
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            // Help and version go to standard output (exit 0, or 3 when it cannot be written),
            // usage errors to standard error (exit 2).
            use clap::error::ErrorKind;
            if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
                output::emit_raw(&e.render().to_string());
                return ExitCode::from(if output::stdout_failed() { 3 } else { 0 });
            }
            let _ = e.print();
            return ExitCode::from(u8::try_from(e.exit_code()).unwrap_or(2));
        }
    };
    let result = match cli.command {
        Command::Check(a) => run_check(a),
        Command::Import(a) => run_import(a),
        Command::Web(a) => run_web(a),
        Command::Optimize(a) => run_optimize(a),
        Command::Bench(a) => lamella::bench::run(a.webs, a.repeat),
        Command::Refine(a) => run_refine(a),
        Command::Strips(a) => run_strips(a),
        Command::Build(a) => run_build(a),
        Command::Systems(a) => run_systems(a),
    };
    match result {
        Ok(()) if output::stdout_failed() => ExitCode::from(3),
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            output::say(&format!("lamella: {e}"));
            ExitCode::from(e.exit_code())
        }
    }
}
