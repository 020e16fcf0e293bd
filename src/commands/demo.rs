//! `eqln demo`: the README's main job — train the toy task (§3.5) with the default preset and
//! show how well the learned model extrapolates.

use std::process::ExitCode;

use anyhow::{Context, Result};
use eqln_core::data::BuiltinTask;
use eqln_core::evaluate::evaluate;
use eqln_core::train::{Preset, TrainConfig};

use super::train::print_means;
use super::{apply_overrides, train_with_bar};
use crate::args::DemoArgs;

pub fn run(args: DemoArgs) -> Result<ExitCode> {
    let kind = BuiltinTask::Toy;
    let task = kind.task();
    let config = apply_overrides(
        TrainConfig::for_task(Preset::Default, kind),
        &args.overrides,
    )?;
    println!(
        "eqln demo: learning the toy function of the paper's §3.5 from {} of its {} gammas \
         ({} epochs × {} starts)",
        task.count(eqln_core::data::Split::Training),
        task.demos.len(),
        config.epochs,
        config.restarts
    );
    let (mut report, seconds) = train_with_bar(&task, &config, &[], args.quiet)?;
    if let Some(training) = report.model.training.as_object_mut() {
        training.insert("preset".into(), Preset::Default.name().into());
    }
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating {}", args.out.display()))?;
    let model_path = args.out.join("model.json");
    report.model.save(&model_path)?;
    let eval = evaluate(&report.model, &task);
    println!(
        "trained in {seconds:.1} s (selected start {})",
        report.selected[0]
    );
    print_means(&eval);
    println!("non-zero parameters: {}", report.model.nonzero_count());
    println!("model written to {}", model_path.display());
    Ok(ExitCode::SUCCESS)
}
