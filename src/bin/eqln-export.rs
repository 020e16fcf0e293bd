//! `eqln-export MODEL --lang rust|c [-o FILE]`: a model as one dependency-free function.

use std::process::ExitCode;

use clap::Parser;
use eqln_cli::{exit, export};

/// Export an eqln model as dependency-free Rust or C.
#[derive(Parser, Debug)]
#[command(name = "eqln-export", version, about)]
struct Cli {
    #[command(flatten)]
    args: export::ExportArgs,
}

fn main() -> ExitCode {
    exit::stop_on_interrupt("eqln-export");
    let cli: Cli = match exit::parse_args() {
        Ok(cli) => cli,
        Err(code) => return code,
    };
    exit::status(
        "eqln-export",
        export::run(&cli.args).map(|_| ExitCode::SUCCESS),
    )
}
