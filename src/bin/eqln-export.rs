//! `eqln-export MODEL --lang rust|c [-o FILE]`: a model as one dependency-free function.

#[path = "../export.rs"]
mod export;

use std::process::ExitCode;

use clap::Parser;

/// Export an eqln model as dependency-free Rust or C.
#[derive(Parser, Debug)]
#[command(name = "eqln-export", version, about)]
struct Cli {
    #[command(flatten)]
    args: export::ExportArgs,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match export::run(&cli.args) {
        Ok(_) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("eqln-export: error: {err:#}");
            ExitCode::FAILURE
        }
    }
}
