//! `eqln reproduce`: the paper's comparison on the built-in tasks, on the same splits — TP-EQLN
//! with both presets, EQLN without the task parameter (the paper's Fig. 5), the activation
//! ablation of §3.6, and Gaussian Mixture Regression — written as a Markdown report.
//!
//! Not yet part of it (the reproduction issue stays open): the MLP and Gaussian-process
//! baselines, CNMP, and the plots.

use std::fmt::Write as _;
use std::process::ExitCode;
use std::time::Instant;

use anyhow::{Context, Result};
use eqln_codegen::equations::{print, Format, Names};
use eqln_core::baselines::gmr::Gmr;
use eqln_core::data::{BuiltinTask, Demonstration, Split, Task};
use eqln_core::expr::model_dag;
use eqln_core::expr::poly::expand;
use eqln_core::model::Model;
use eqln_core::train::{Preset, TrainConfig};
use eqln_core::units::UnitKind;

use super::train_with_bar;
use crate::args::ReproduceArgs;

/// The paper's TP-GMM uses 30 components (§4).
const GMR_COMPONENTS: usize = 30;
const GMR_ITERATIONS: usize = 100;

/// One method's scores on a task.
struct Row {
    method: String,
    training_mse: f64,
    extrapolation_mse: f64,
    /// Φ1 only: mean |max z predicted − max z demonstrated| per split.
    highest_point: Option<(f64, f64)>,
    seconds: f64,
}

/// Mean over the demonstrations of `split` of a per-demonstration score.
fn mean_over(task: &Task, split: Split, score: &dyn Fn(&Demonstration) -> f64) -> f64 {
    let v: Vec<f64> = task
        .demos
        .iter()
        .zip(&task.splits)
        .filter(|(_, s)| **s == split)
        .map(|(d, _)| score(d))
        .collect();
    if v.is_empty() {
        f64::NAN
    } else {
        v.iter().sum::<f64>() / v.len() as f64
    }
}

fn score(
    task: &Task,
    method: String,
    seconds: f64,
    predict: &dyn Fn(&[f64], f64) -> Vec<f64>,
) -> Row {
    let d = task.outputs.len();
    let mse = |demo: &Demonstration| {
        let mut s = 0.0;
        for (i, &t) in demo.time.iter().enumerate() {
            let y = predict(&demo.gamma, t);
            s += y
                .iter()
                .zip(&demo.values[i * d..(i + 1) * d])
                .map(|(p, v)| (p - v).powi(2))
                .sum::<f64>();
        }
        s / (demo.time.len() * d) as f64
    };
    let highest = |demo: &Demonstration| {
        let z = 2;
        let truth = (0..demo.time.len())
            .map(|i| demo.values[i * d + z])
            .fold(f64::MIN, f64::max);
        let pred = demo
            .time
            .iter()
            .map(|&t| predict(&demo.gamma, t)[z])
            .fold(f64::MIN, f64::max);
        (pred - truth).abs()
    };
    let highest_point = (task.name == "phi1").then(|| {
        (
            mean_over(task, Split::Training, &highest),
            mean_over(task, Split::Extrapolation, &highest),
        )
    });
    Row {
        method,
        training_mse: mean_over(task, Split::Training, &mse),
        extrapolation_mse: mean_over(task, Split::Extrapolation, &mse),
        highest_point,
        seconds,
    }
}

/// The task with its task parameters removed: the network sees time only.
fn without_gamma(task: &Task) -> Task {
    let mut t = task.clone();
    t.params.clear();
    t.domain.feature_box.clear();
    t.domain.training_box.clear();
    for d in &mut t.demos {
        d.gamma.clear();
    }
    t
}

fn schedule(mut config: TrainConfig, quick: bool, seed: Option<u64>) -> TrainConfig {
    if quick {
        config.epochs = 300;
        config.restarts = 2;
    }
    if let Some(s) = seed {
        config.seed = s;
    }
    config
}

fn train_model(task: &Task, config: &TrainConfig, quiet: bool) -> Result<(Model, f64)> {
    let (report, seconds) = train_with_bar(task, config, &[], quiet, None)?;
    Ok((report.model, seconds))
}

fn run_task(kind: BuiltinTask, args: &ReproduceArgs, report: &mut String) -> Result<()> {
    let task = kind.task();
    let mut rows = Vec::new();
    let mut equation = None;
    for preset in [Preset::Default, Preset::Paper] {
        let config = schedule(TrainConfig::for_task(preset, kind), args.quick, args.seed);
        let (model, seconds) = train_model(&task, &config, args.quiet)?;
        if preset == Preset::Default && kind == BuiltinTask::Toy {
            equation = expand(&model_dag(&model)).ok().map(|e| {
                let names = Names {
                    inputs: vec!["g".into(), "t".into()],
                    outputs: vec!["f".into()],
                };
                print(&e.rounded(3), &names, Format::Text)
                    .trim_end()
                    .to_string()
            });
        }
        if preset == Preset::Default {
            let path = args.out.join(format!("{}-tp-eqln.json", kind.name()));
            model
                .save(&path)
                .with_context(|| format!("writing {}", path.display()))?;
        }
        let name = format!("TP-EQLN ({} preset)", preset.name());
        rows.push(score(&task, name, seconds, &|g, t| model.evaluate(g, t)));
    }
    // EQLN without the task parameter (Fig. 5).
    let plain = without_gamma(&task);
    let config = schedule(
        TrainConfig::for_task(Preset::Default, kind),
        args.quick,
        args.seed,
    );
    let (model, seconds) = train_model(&plain, &config, args.quiet)?;
    rows.push(score(&task, "EQLN without γ".into(), seconds, &|_, t| {
        model.evaluate(&[], t)
    }));
    // Activation ablation (§3.6): one unit type removed from every hidden layer.
    for (kind_removed, label) in [
        (UnitKind::Cos, "cos"),
        (UnitKind::Sigmoid, "σ"),
        (UnitKind::Mul, "product"),
        (UnitKind::Sech, "sech"),
    ] {
        let mut config = schedule(
            TrainConfig::for_task(Preset::Default, kind),
            args.quick,
            args.seed,
        );
        for layer in &mut config.hidden {
            *layer.get_mut(kind_removed) = 0;
        }
        let (model, seconds) = train_model(&task, &config, args.quiet)?;
        let name = format!("TP-EQLN without {label}");
        rows.push(score(&task, name, seconds, &|g, t| model.evaluate(g, t)));
    }
    // Gaussian Mixture Regression on [γ, t] → outputs of the training demonstrations.
    let start = Instant::now();
    let d = task.outputs.len();
    let (mut x, mut y) = (Vec::new(), Vec::new());
    for (demo, split) in task.demos.iter().zip(&task.splits) {
        if *split != Split::Training {
            continue;
        }
        for (i, &t) in demo.time.iter().enumerate() {
            let mut row = demo.gamma.clone();
            row.push(t);
            x.push(row);
            y.push(demo.values[i * d..(i + 1) * d].to_vec());
        }
    }
    let (k, iterations) = if args.quick {
        (5, 20)
    } else {
        (GMR_COMPONENTS, GMR_ITERATIONS)
    };
    let gmr = Gmr::fit(&x, &y, k, iterations, args.seed.unwrap_or(0));
    let seconds = start.elapsed().as_secs_f64();
    rows.push(score(
        &task,
        format!("GMR ({k} components)"),
        seconds,
        &|g, t| {
            let mut q = g.to_vec();
            q.push(t);
            gmr.predict(&q)
        },
    ));

    let _ = writeln!(report, "## {}\n", kind.name());
    let phi1 = kind == BuiltinTask::Phi1;
    if phi1 {
        let _ = writeln!(
            report,
            "| method | training MSE | extrapolation MSE | highest point error, training | highest point error, extrapolation | seconds |\n|---|---|---|---|---|---|"
        );
    } else {
        let _ = writeln!(
            report,
            "| method | training MSE | extrapolation MSE | seconds |\n|---|---|---|---|"
        );
    }
    for r in &rows {
        match r.highest_point {
            Some((a, b)) => {
                let _ = writeln!(
                    report,
                    "| {} | {:.3e} | {:.3e} | {a:.3e} | {b:.3e} | {:.1} |",
                    r.method, r.training_mse, r.extrapolation_mse, r.seconds
                );
            }
            None => {
                let _ = writeln!(
                    report,
                    "| {} | {:.3e} | {:.3e} | {:.1} |",
                    r.method, r.training_mse, r.extrapolation_mse, r.seconds
                );
            }
        }
    }
    if let Some(eq) = equation {
        let _ = writeln!(
            report,
            "\nLearned (TP-EQLN, default preset, 3 significant digits): `{eq}`\n\nGround truth (§3.5, eq. 7): `{}`",
            super::demo::GROUND_TRUTH
        );
    }
    report.push('\n');
    Ok(())
}

pub fn run(args: ReproduceArgs) -> Result<ExitCode> {
    let kinds: Vec<BuiltinTask> = match args.task.as_str() {
        "all" => BuiltinTask::ALL.to_vec(),
        name => vec![BuiltinTask::from_name(name)?],
    };
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating {}", args.out.display()))?;
    let start = Instant::now();
    let mut report = String::from("# eqln reproduce\n\n");
    let _ = writeln!(
        report,
        "Schedule: {}. Each method is trained and scored on the task's own split (training and \
         extrapolation demonstrations); MSE is the mean over a split's demonstrations.\n",
        if args.quick {
            "`--quick` (300 epochs, 2 starts, GMR with 5 components and 20 EM steps): a smoke test, not the paper's numbers"
        } else {
            "each task's preset schedule (SPEC §3 / paper Table 2)"
        }
    );
    for kind in kinds {
        run_task(kind, &args, &mut report)?;
    }
    let _ = writeln!(report, "Wall time: {:.0} s.", start.elapsed().as_secs_f64());
    let path = args.out.join("report.md");
    eqln_core::atomic_file::write_atomically(&path, |w| {
        std::io::Write::write_all(w, report.as_bytes())
    })
    .with_context(|| format!("writing {}", path.display()))?;
    println!("{report}");
    println!("report written to {}", path.display());
    Ok(ExitCode::SUCCESS)
}
