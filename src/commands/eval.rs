//! `eqln eval`: MSE of a model per demonstration and per split.

use std::io::Write;
use std::process::ExitCode;

use anyhow::Result;
use eqln_core::data::Split;
use eqln_core::evaluate::mse_per_demonstration;
use serde_json::json;

use super::train::print_means;
use crate::args::EvalArgs;
use crate::source::task_for_model;

pub fn run(args: EvalArgs) -> Result<ExitCode> {
    let model = crate::export::load_model(&args.model, args.pick.as_deref())?;
    let task = task_for_model(&model, &args.data, &args.columns)?;
    let eval = mse_per_demonstration(&model, &task);
    let mut out = std::io::stdout().lock();
    if args.json {
        let doc = json!({
            "model": args.model.display().to_string(),
            "task": task.name,
            "params": task.params,
            "outputs": task.outputs,
            "demos": eval.demos,
            "training_mse": eval.mean(Split::Training),
            "extrapolation_mse": eval.mean(Split::Extrapolation),
            "training_demos": task.count(Split::Training),
            "extrapolation_demos": task.count(Split::Extrapolation),
            "nonzero_parameters": model.nonzero_count(),
        });
        writeln!(out, "{}", serde_json::to_string_pretty(&doc)?)?;
        return Ok(ExitCode::SUCCESS);
    }
    writeln!(
        out,
        "{:>5}  {:<24} {:<13} {:>11} {:>11}",
        "demo",
        task.params.join(", "),
        "split",
        "MSE",
        "max |err|"
    )?;
    for d in &eval.demos {
        let gamma = d
            .gamma
            .iter()
            .map(|g| format!("{g:.4}"))
            .collect::<Vec<_>>()
            .join(", ");
        writeln!(
            out,
            "{:>5}  {:<24} {:<13} {:>11.3e} {:>11.3e}",
            d.index, gamma, d.split, d.mse, d.max_abs_error
        )?;
    }
    drop(out);
    print_means(&eval)?;
    Ok(ExitCode::SUCCESS)
}
