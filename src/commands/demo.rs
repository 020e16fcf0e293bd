//! `eqln demo`: the README's main job — train the toy task (§3.5) with the default preset and
//! show how well the learned model extrapolates.

use std::process::ExitCode;

use anyhow::{Context, Result};
use eqln_core::data::BuiltinTask;
use eqln_core::evaluate::evaluate;
use eqln_core::train::{Preset, TrainConfig};

use eqln_codegen::equations::{print, Format, Names};
use eqln_core::expr::model_dag;
use eqln_core::expr::poly::expand;

use super::train::print_means;

/// The toy function of the paper's §3.5 (eq. 7), printed like the learned one.
pub const GROUND_TRUTH: &str = "f = −0.112·γ·t − 0.064·γ² − 0.024·t² + 0.256·γ + 0.064·t \
                            − 0.5·cos(1.2·t − 0.15·γ − 1.8) − 0.2·sin(−1.4·γ − 0.8) \
                            + 1.3·σ(1.4·t + 0.5·γ)";
use super::{apply_overrides, train_with_bar};
use crate::args::DemoArgs;
use crate::export::{ExportArgs, LangArg};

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
    let (mut report, seconds) = train_with_bar(&task, &config, &[], args.quiet, None)?;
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
    let dag = model_dag(&report.model);
    let names = Names {
        inputs: vec!["g".into(), "t".into()],
        outputs: vec!["f".into()],
    };
    match expand(&dag) {
        Ok(e) => {
            let learned = print(&e.rounded(3), &names, Format::Text);
            println!("\nlearned (3 significant digits): {}", learned.trim_end());
        }
        Err(_) => println!("\nlearned equation: too large to expand (try more epochs)"),
    }
    println!("ground truth (§3.5, eq. 7):      {GROUND_TRUTH}");
    let mut written = vec![model_path.clone()];
    for (lang, file) in [(LangArg::Rust, "traj.rs"), (LangArg::C, "traj.c")] {
        let mut export = ExportArgs::new(model_path.clone(), lang, Some(args.out.join(file)));
        export.derivatives = true;
        written.extend(crate::export::run(&export)?);
    }
    println!("\nwritten to {}:", args.out.display());
    for path in &written {
        let name = path
            .file_name()
            .map(|f| f.to_string_lossy())
            .unwrap_or_default();
        println!("  {name}");
    }
    println!(
        "see it with: eqln show {} --digits 3 --bounds",
        model_path.display()
    );
    Ok(ExitCode::SUCCESS)
}
