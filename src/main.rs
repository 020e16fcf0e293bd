//! `eqln`: learn a robot skill from demonstrations as equations (TP-EQLN).
//!
//! The binary is thin: argument parsing and printing. The work lives in `eqln-core`.

/// `println!` that hands a write error back to the caller instead of panicking, so that
/// `eqln … | head` closing the pipe ends the command quietly (`exit::is_broken_pipe`). Use it in
/// functions returning `anyhow::Result`.
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        // Lines that name a task, a file or a column may carry what a user's file held.
        let line = eqln_core::names::terminal_safe(&format!($($arg)*));
        writeln!(std::io::stdout().lock(), "{line}")?
    }};
}

mod args;
mod commands;
mod progress;
mod source;

use std::process::ExitCode;

use eqln_cli::{exit, export};

fn main() -> ExitCode {
    exit::stop_on_interrupt("eqln");
    exit::status("eqln", run())
}

fn run() -> anyhow::Result<ExitCode> {
    let cli: args::Cli = match exit::parse_args() {
        Ok(cli) => cli,
        Err(code) => return Ok(code),
    };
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
