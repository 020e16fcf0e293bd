//! `eqln reproduce`: the paper's comparison on the built-in tasks, on the same splits — TP-EQLN
//! with both presets, EQLN without the task parameter (the paper's Fig. 5), the activation
//! ablation of §3.6, and three baselines (GMR, a tanh MLP, a Gaussian process) — scored on the
//! training and extrapolation demonstrations and on demonstrations further out than the
//! paper's range, written as a Markdown report with plots and a CSV of every score.
//!
//! CNMP, the paper's fourth comparison, is not implemented.

mod methods;
mod plots;
mod report;
mod score;

use std::process::ExitCode;
use std::time::Instant;

use anyhow::{Context, Result};
use eqln_core::data::BuiltinTask;
use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};

use crate::args::ReproduceArgs;
use methods::{FitContext, Method};
use report::TaskResult;

fn run_task(
    kind: BuiltinTask,
    args: &ReproduceArgs,
    bars: &MultiProgress,
    overall: &ProgressBar,
) -> Result<TaskResult> {
    let task = kind.task();
    let cases = score::cases(kind, &task);
    let ctx = FitContext {
        kind,
        quick: args.quick,
        seed: args.seed,
        quiet: args.quiet,
        bars,
    };
    let mut scored = Vec::new();
    let mut default_model = None;
    for method in Method::all() {
        let label = method.label(args.quick);
        overall.set_message(format!("{}: {label}", kind.name()));
        let (fitted, seconds) = methods::fit(method, &task, &ctx)
            .with_context(|| format!("{}: {label}", kind.name()))?;
        scored.push(score::score(
            method,
            label,
            seconds,
            &fitted,
            &cases,
            task.outputs.len(),
        ));
        if method == Method::TpEqln(eqln_core::train::Preset::Default) {
            if let Some(model) = fitted.model() {
                let path = args.out.join(format!("{}-tp-eqln.json", kind.name()));
                model
                    .save(&path)
                    .with_context(|| format!("writing {}", path.display()))?;
                default_model = Some(model.clone());
            }
        }
        overall.inc(1);
    }
    let figures = plots::draw(&args.out, &task, &cases, &scored)?;
    report::write_scores_csv(&args.out, &task, &cases, &scored)?;
    Ok(TaskResult {
        kind,
        cases,
        scored,
        figures,
        default_model,
    })
}

/// Runs the comparison on the chosen tasks and writes the report.
pub fn run(args: ReproduceArgs) -> Result<ExitCode> {
    let kinds: Vec<BuiltinTask> = match args.task.as_str() {
        "all" => BuiltinTask::ALL.to_vec(),
        name => vec![BuiltinTask::from_name(name)?],
    };
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating {}", args.out.display()))?;
    let start = Instant::now();
    let bars = MultiProgress::with_draw_target(if args.quiet {
        ProgressDrawTarget::hidden()
    } else {
        ProgressDrawTarget::stderr()
    });
    let overall = bars.add(ProgressBar::new((kinds.len() * Method::all().len()) as u64));
    overall.set_style(
        ProgressStyle::with_template("{elapsed_precise} method {pos}/{len} {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let mut results = Vec::new();
    for kind in kinds {
        results.push(run_task(kind, &args, &bars, &overall)?);
    }
    overall.finish_and_clear();
    let text = report::render(&results, args.quick, start.elapsed().as_secs_f64());
    let path = args.out.join("report.md");
    eqln_core::atomic_file::write_atomically(&path, |w| w.write_all(text.as_bytes()))
        .with_context(|| format!("writing {}", path.display()))?;
    println!("{text}");
    println!("report written to {}", path.display());
    Ok(ExitCode::SUCCESS)
}
