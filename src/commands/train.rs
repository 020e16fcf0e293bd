//! `eqln train`: build the task and configuration, then either the paper preset's three-phase
//! training or the default preset's structure search (whole, or one shard of it); write the
//! model (or the shard's results) atomically.

use std::path::Path;
use std::process::ExitCode;
use std::time::Instant;

use anyhow::{anyhow, bail, Context, Result};
use eqln_core::data::csv_file::CsvColumns;
use eqln_core::data::{NetworkPreset, Split, Task};
use eqln_core::evaluate::mse_per_demonstration;
use eqln_core::model::Model;
use eqln_core::search::{
    network_groups, run_shard, search, shard_candidates, Observer, SearchConfig, Shard,
};
use eqln_core::syntax::parse_groups;
use eqln_core::train::{Preset, TrainConfig};

use super::{apply_overrides, apply_search_overrides, train_with_bar, CheckpointWriter};
use crate::args::TrainArgs;
use crate::progress::SearchBars;
use crate::source::{builtin, csv_task, CsvTaskSpec};

/// The task and, for the paper preset, its network and schedule.
fn task_of(args: &TrainArgs) -> Result<(Task, NetworkPreset)> {
    match (args.data.task, &args.data.csv) {
        (Some(name), _) => {
            let (kind, task) = builtin(name);
            Ok((task, kind.network_preset()))
        }
        (None, Some(path)) => {
            let time = args
                .columns
                .time
                .clone()
                .ok_or_else(|| anyhow!("--csv needs --time COLUMN"))?;
            if args.columns.outputs.is_empty() {
                bail!("--csv needs --outputs COLUMN,...");
            }
            let spec = CsvTaskSpec {
                path,
                columns: CsvColumns {
                    params: args.columns.params.clone(),
                    time,
                    outputs: args.columns.outputs.clone(),
                    demo: args.data.demo_column.clone(),
                },
                train_box: args.train_box.as_deref(),
                feature_box: args.feature_box.as_deref(),
                workspace: args.workspace.as_deref(),
            };
            Ok((
                csv_task(&spec)?,
                NetworkPreset::for_demonstrations(args.layers, args.units),
            ))
        }
        (None, None) => bail!("give the demonstrations with --task NAME or --csv FILE"),
    }
}

pub fn run(args: TrainArgs) -> Result<ExitCode> {
    // Where the results go is checked before hours of training, not after.
    for path in [args.output.as_deref(), args.checkpoint.as_deref()]
        .into_iter()
        .flatten()
    {
        eqln_core::atomic_file::check_target(path)?;
    }
    let preset = args.preset.preset();
    let (task, net) = task_of(&args)?;
    let groups = match &args.networks {
        None => Vec::new(),
        Some(text) => parse_groups(text, &task.outputs).context("--networks")?,
    };
    match preset {
        Preset::Paper => {
            if args.shard.is_some() {
                bail!("--shard splits the default preset's search; the paper preset has none");
            }
            if args.time_budget.is_some() {
                bail!("--time-budget limits the default preset's search; the paper preset runs its epochs");
            }
            let config = apply_overrides(TrainConfig::paper(&net), &args.overrides)?;
            train_paper(&args, &task, &config, &groups)
        }
        Preset::Default => {
            let mut config = apply_search_overrides(SearchConfig::standard(), &args.overrides)?;
            if args.layers.is_some() || args.units.is_some() {
                let shape = [args.layers.unwrap_or(1), args.units.unwrap_or(1)];
                config.space = config.space.with_shapes(&[shape]);
            }
            match &args.shard {
                Some(text) => {
                    let shard = Shard::parse(text).map_err(|e| anyhow!("--shard {e}"))?;
                    let dir = args.out.as_deref().unwrap_or(Path::new("."));
                    train_shard(&args, &task, &config, &groups, shard, dir)
                }
                None => train_search(&args, &task, &config, &groups),
            }
        }
    }
}

fn output(args: &TrainArgs) -> Result<&Path> {
    args.output
        .as_deref()
        .ok_or_else(|| anyhow!("give the model file with -o FILE"))
}

fn train_paper(
    args: &TrainArgs,
    task: &Task,
    config: &TrainConfig,
    groups: &[Vec<usize>],
) -> Result<ExitCode> {
    let path = output(args)?;
    let (mut report, seconds) = train_with_bar(
        None,
        task,
        config,
        groups,
        args.quiet,
        args.checkpoint.as_deref(),
    )?;
    if let Some(training) = report.model.training.as_object_mut() {
        training.insert("preset".into(), Preset::Paper.name().into());
    }
    report
        .model
        .save(path)
        .with_context(|| format!("writing the model to {}", path.display()))?;
    say!(
        "trained `{}` (paper preset, {} epochs, {} starts) in {seconds:.1} s; selected start {:?}",
        task.name,
        config.schedule.epochs,
        config.restarts,
        report.selected
    );
    print_means(&mse_per_demonstration(&report.model, task))?;
    say!("non-zero parameters: {}", report.model.nonzero_count());
    say!("model written to {}", path.display());
    Ok(ExitCode::SUCCESS)
}

/// How a search process reports and when it stops.
struct Running<'a> {
    /// No progress bars.
    quiet: bool,
    /// Where the finished brackets' model is saved as they finish (whole searches only).
    checkpoint: Option<&'a Path>,
    /// Seconds after which the search stops (`--time-budget`).
    time_budget: Option<f64>,
}

/// Runs the search (or one shard) with progress bars; returns the wall time too.
fn with_bars<T>(
    task: &Task,
    config: &SearchConfig,
    groups: &[Vec<usize>],
    shard: Shard,
    running: Running<'_>,
    run: impl FnOnce(&Observer<'_>) -> Result<T>,
) -> Result<(T, f64)> {
    let Running {
        quiet,
        checkpoint,
        time_budget,
    } = running;
    let networks = network_groups(task, groups).len();
    let bars = SearchBars::new(
        shard_candidates(config, networks, shard),
        config.schedule.epochs,
        quiet,
        None,
    );
    let writer = CheckpointWriter::new(checkpoint);
    let save = |model: &Model| writer.save(model);
    let deadline = time_budget.map(|s| {
        let end = Instant::now() + std::time::Duration::from_secs_f64(s);
        move || Instant::now() >= end
    });
    let observer = Observer {
        search: &|p| bars.search(p),
        training: &|p| bars.training(p),
        checkpoint: writer.is_on().then_some(&save as &(dyn Fn(&Model) + Sync)),
        stop: deadline.as_ref().map(|d| d as &(dyn Fn() -> bool + Sync)),
    };
    let start = Instant::now();
    let result = run(&observer);
    bars.finish();
    writer.tell_failure();
    Ok((result?, start.elapsed().as_secs_f64()))
}

fn train_search(
    args: &TrainArgs,
    task: &Task,
    config: &SearchConfig,
    groups: &[Vec<usize>],
) -> Result<ExitCode> {
    let path = output(args)?;
    let (model, seconds) = with_bars(
        task,
        config,
        groups,
        Shard::WHOLE,
        Running {
            quiet: args.quiet,
            checkpoint: args.checkpoint.as_deref(),
            time_budget: args.time_budget,
        },
        |obs| Ok(search(task, config, groups, obs)?),
    )?;
    model
        .save(path)
        .with_context(|| format!("writing the model to {}", path.display()))?;
    let candidates = shard_candidates(config, network_groups(task, groups).len(), Shard::WHOLE);
    say!(
        "searched `{}` (default preset, {candidates} candidates of {} epochs) in {seconds:.1} s",
        task.name,
        config.schedule.epochs
    );
    if let Some(b) = model.training.get("time_budget") {
        let closed = if config.fits_polynomials() {
            "the closed forms and "
        } else {
            ""
        };
        say!(
            "the time budget ran out: {closed}{} of {} brackets finished (no refinement or sibling seeds)",
            b["finished_brackets"],
            b["brackets"]
        );
    }
    print_picks(&model)?;
    print_means(&mse_per_demonstration(&model, task))?;
    say!("non-zero parameters: {}", model.nonzero_count());
    say!("model written to {}", path.display());
    Ok(ExitCode::SUCCESS)
}

fn train_shard(
    args: &TrainArgs,
    task: &Task,
    config: &SearchConfig,
    groups: &[Vec<usize>],
    shard: Shard,
    dir: &Path,
) -> Result<ExitCode> {
    let (result, seconds) = with_bars(
        task,
        config,
        groups,
        shard,
        Running {
            quiet: args.quiet,
            checkpoint: None,
            time_budget: None,
        },
        |obs| Ok(run_shard(task, config, groups, shard, obs)?),
    )?;
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let path = dir.join(format!("shard-{}-of-{}.json", shard.index, shard.count));
    let text = serde_json::to_string(&result)? + "\n";
    eqln_core::atomic_file::write_atomically(&path, |w| w.write_all(text.as_bytes()))
        .with_context(|| format!("writing {}", path.display()))?;
    say!(
        "shard {}/{} of `{}`: {} brackets in {seconds:.1} s, written to {}",
        shard.index,
        shard.count,
        task.name,
        result.brackets.len(),
        path.display()
    );
    say!(
        "merge the {} shards with: eqln select {} -o model.json",
        shard.count,
        dir.display()
    );
    Ok(ExitCode::SUCCESS)
}

/// One line per network: the picked candidate and the size of its front.
pub fn print_picks(model: &Model) -> Result<()> {
    let Some(record) = model.search_record() else {
        return Ok(());
    };
    for f in &record.networks {
        let names: Vec<&str> = f
            .outputs
            .iter()
            .map(|&o| model.outputs[o].as_str())
            .collect();
        let e = &f.front[f.picked];
        say!(
            "{:>13}: picked {} of {} on the front ({} finalists): {} parameters, {} MSE {:.3e}, from {} (L1 {})",
            names.join(", "),
            f.picked,
            f.front.len(),
            f.finalists,
            e.complexity,
            record.score_name(),
            e.score,
            e.family,
            e.l1
        );
    }
    Ok(())
}

/// Prints the mean MSE of the training and extrapolation splits.
pub fn print_means(eval: &eqln_core::evaluate::Evaluation) -> Result<()> {
    for split in [Split::Training, Split::Extrapolation] {
        match eval.mean(split) {
            Some(m) => say!("{:>13} MSE: {m:.3e}", split.name()),
            None => say!("{:>13} MSE: (no demonstrations)", split.name()),
        }
    }
    Ok(())
}
