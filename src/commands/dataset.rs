//! `eqln dataset`: a built-in task's demonstrations as CSV.

use std::process::ExitCode;

use anyhow::Result;
use eqln_core::data::csv_file::write_task;
use eqln_core::data::Split;

use crate::args::{DatasetArgs, SplitArg};
use crate::source::builtin;

pub fn run(args: DatasetArgs) -> Result<ExitCode> {
    // `-` reads as "standard output" elsewhere (eqln-export); here it would silently become a
    // file named `-`.
    if args.output.as_os_str() == "-" {
        anyhow::bail!(
            "--output -: eqln dataset writes a CSV file, not standard output; give a file name"
        );
    }
    let (_, mut task) = builtin(args.task);
    if let Some(split) = args.split {
        let keep = match split {
            SplitArg::Training => Split::Training,
            SplitArg::Extrapolation => Split::Extrapolation,
        };
        let (demos, splits): (Vec<_>, Vec<_>) = task
            .demos
            .into_iter()
            .zip(task.splits)
            .filter(|(_, s)| *s == keep)
            .unzip();
        task.demos = demos;
        task.splits = splits;
    }
    write_task(&args.output, &task)?;
    let boxes = |b: &[[f64; 2]]| {
        task.params
            .iter()
            .zip(b)
            .map(|(n, [lo, hi])| format!("{n}={lo}:{hi}"))
            .collect::<Vec<_>>()
            .join(",")
    };
    say!(
        "wrote {} demonstrations ({} training) of `{}` to {}",
        task.demos.len(),
        task.count(Split::Training),
        task.name,
        args.output.display()
    );
    say!(
        "train on it with: eqln train --csv {} --demo-column demo --params {} --time {} \
         --outputs {} --train-box {} --feature-box {}{} -o model.json",
        args.output.display(),
        task.params.join(","),
        task.time,
        task.outputs.join(","),
        boxes(&task.domain.training_box),
        boxes(&task.domain.feature_box),
        task.workspace
            .as_ref()
            .map(|w| format!(
                " --workspace {}",
                task.outputs
                    .iter()
                    .zip(w.min.iter().zip(&w.max))
                    .map(|(n, (lo, hi))| format!("{n}={lo}:{hi}"))
                    .collect::<Vec<_>>()
                    .join(",")
            ))
            .unwrap_or_default()
    );
    Ok(ExitCode::SUCCESS)
}
