//! `eqln reproduce`: the command's side of the research harness (`eqln-reproduce`), which runs
//! the comparison and writes the report; this prints it.

use std::process::ExitCode;

use anyhow::Result;
use eqln_core::model::Model;
use eqln_core::search::SearchConfig;
use eqln_core::train::{TrainConfig, TrainReport};
use eqln_reproduce::Run;

use crate::args::ReproduceArgs;

/// The command's trainers, with its progress bars.
struct WithBars;

impl eqln_reproduce::Trainers for WithBars {
    fn train(&self, run: &Run<'_>, config: &TrainConfig) -> Result<(TrainReport, f64)> {
        super::train_with_bar(Some(run.bars), run.task, config, &[], run.quiet, None)
    }

    fn search(&self, run: &Run<'_>, config: &SearchConfig) -> Result<(Model, f64)> {
        super::search_in(run.bars, run.task, config, run.quiet)
    }
}

/// Runs the comparison on the chosen tasks, writes the report and prints it.
pub fn run(args: ReproduceArgs) -> Result<ExitCode> {
    let (text, path) = eqln_reproduce::run(
        eqln_reproduce::ReproduceArgs {
            tasks: args.task.kinds(),
            quick: args.quick,
            out: args.out,
            seed: args.seed,
            noise: args.noise,
            quiet: args.quiet,
        },
        &WithBars,
    )?;
    say!("{text}");
    say!("report written to {}", path.display());
    Ok(ExitCode::SUCCESS)
}
