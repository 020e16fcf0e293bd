//! `eqln train`: build the task and configuration, train, write the model atomically.

use std::process::ExitCode;

use anyhow::{anyhow, bail, Context, Result};
use eqln_core::data::csv_file::CsvColumns;
use eqln_core::data::{NetworkPreset, Split};
use eqln_core::evaluate::evaluate;
use eqln_core::train::{parse_groups, Preset, TrainConfig};
use eqln_core::units::UnitCounts;

use super::{apply_overrides, train_with_bar};
use crate::args::TrainArgs;
use crate::source::{builtin, csv_task, CsvTaskSpec};

/// Network and schedule for CSV tasks when the user gives none: one hidden layer of
/// `2 x {I, sin, cos, sigma, x, sech}`, batch 150, 20 000 epochs (the paper's Table 2 values
/// for its smaller real-robot tasks).
fn csv_network(layers: Option<usize>, units: Option<usize>) -> NetworkPreset {
    NetworkPreset {
        hidden: vec![UnitCounts::uniform(units.unwrap_or(2)); layers.unwrap_or(1)],
        batch_size: 150,
        epochs: 20_000,
    }
}

pub fn run(args: TrainArgs) -> Result<ExitCode> {
    let preset = Preset::from_name(&args.preset)?;
    let (task, base) = match (&args.data.task, &args.data.csv) {
        (Some(name), _) => {
            let (kind, task) = builtin(name)?;
            (task, TrainConfig::for_task(preset, kind))
        }
        (None, Some(path)) => {
            let time = args
                .time
                .clone()
                .ok_or_else(|| anyhow!("--csv needs --time COLUMN"))?;
            if args.outputs.is_empty() {
                bail!("--csv needs --outputs COLUMN,...");
            }
            let spec = CsvTaskSpec {
                path,
                columns: CsvColumns {
                    params: args.params.clone(),
                    time,
                    outputs: args.outputs.clone(),
                    demo: args.data.demo_column.clone(),
                },
                train_box: args.train_box.as_deref(),
                feature_box: args.feature_box.as_deref(),
                workspace: args.workspace.as_deref(),
            };
            let net = csv_network(args.layers, args.units);
            (csv_task(&spec)?, TrainConfig::preset(preset, &net))
        }
        (None, None) => bail!("give the demonstrations with --task NAME or --csv FILE"),
    };
    let groups = match &args.networks {
        None => Vec::new(),
        Some(text) => parse_groups(text, &task.outputs).context("--networks")?,
    };
    let config = apply_overrides(base, &args.overrides)?;
    let (mut report, seconds) = train_with_bar(
        &task,
        &config,
        &groups,
        args.quiet,
        args.checkpoint.as_deref(),
    )?;
    if let Some(training) = report.model.training.as_object_mut() {
        training.insert("preset".into(), preset.name().into());
    }
    report
        .model
        .save(&args.output)
        .with_context(|| format!("writing the model to {}", args.output.display()))?;
    let eval = evaluate(&report.model, &task);
    println!(
        "trained `{}` ({} preset, {} epochs, {} starts) in {seconds:.1} s; selected start {:?}",
        task.name,
        preset.name(),
        config.epochs,
        config.restarts,
        report.selected
    );
    print_means(&eval);
    println!("non-zero parameters: {}", report.model.nonzero_count());
    println!("model written to {}", args.output.display());
    Ok(ExitCode::SUCCESS)
}

/// Prints the mean MSE of the training and extrapolation splits.
pub fn print_means(eval: &eqln_core::evaluate::Evaluation) {
    for split in [Split::Training, Split::Extrapolation] {
        match eval.mean(split) {
            Some(m) => println!("{:>13} MSE: {m:.3e}", split.name()),
            None => println!("{:>13} MSE: (no demonstrations)", split.name()),
        }
    }
}
