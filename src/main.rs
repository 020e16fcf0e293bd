//! `eqln`: learn a robot skill from demonstrations as equations (TP-EQLN).
//!
//! The binary is thin: argument parsing and printing. The work lives in `eqln-core`.

/// `println!` that hands a write error back to the caller instead of panicking, so that
/// `eqln … | head` closing the pipe ends the command quietly (`is_broken_pipe`). Use it in
/// functions returning `anyhow::Result`.
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        writeln!(std::io::stdout().lock(), $($arg)*)?
    }};
}

mod args;
mod commands;
mod export;
mod progress;
mod source;

use std::process::ExitCode;

use clap::Parser;

/// Exit status after Ctrl-C (128 + SIGINT), as shells report it.
const INTERRUPTED: i32 = 130;

fn main() -> ExitCode {
    // Every output is written to a temporary file and renamed into place, so stopping at any
    // moment leaves the old file or the complete new one; Ctrl-C stops at once.
    let _ = ctrlc::set_handler(|| {
        eprintln!("\neqln: interrupted");
        std::process::exit(INTERRUPTED);
    });
    match run() {
        Ok(code) => code,
        Err(err) => {
            if is_broken_pipe(&err) {
                return ExitCode::SUCCESS;
            }
            eprintln!("eqln: error: {err:#}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> anyhow::Result<ExitCode> {
    let cli = args::Cli::parse();
    match cli.command {
        args::Command::Train(a) => commands::train::run(*a),
        args::Command::Eval(a) => commands::eval::run(a),
        args::Command::Demo(a) => commands::demo::run(a),
        args::Command::Dataset(a) => commands::dataset::run(a),
        args::Command::Reproduce(a) => commands::reproduce::run(a),
        args::Command::Show(a) => commands::show::run(a),
        args::Command::Select(a) => commands::select::run(a),
        args::Command::Export(a) => export::run(&a).map(|_| ExitCode::SUCCESS),
    }
}

/// Writing to a closed pipe (`eqln eval … | head`) is not an error.
fn is_broken_pipe(err: &anyhow::Error) -> bool {
    err.chain().any(|cause| {
        cause
            .downcast_ref::<std::io::Error>()
            .is_some_and(|e| e.kind() == std::io::ErrorKind::BrokenPipe)
    })
}
