//! `eqln-reproduce`, the research harness: the rivals and baselines TP-EQLN is compared with
//! ([`baselines`]), and `eqln reproduce`'s comparison ([`run`]).
//!
//! `eqln reproduce`: the paper's comparison on the built-in tasks, on the same splits — TP-EQLN
//! with both presets, EQLN without the task parameter (the paper's Fig. 5), the activation
//! ablation of §3.6, the paper's two rivals (TP-GMM and CNMP) and three baselines of ours (GMR,
//! a tanh MLP, a Gaussian process) — scored on the training and extrapolation demonstrations
//! and on demonstrations further out than the paper's range, written as a Markdown report with
//! plots and a CSV of every score.

pub mod baselines;
mod methods;
mod plots;
mod report;
mod score;
mod structure;

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result};
use eqln_core::data::{BuiltinTask, Task};
use eqln_core::model::Model;
use eqln_core::search::SearchConfig;
use eqln_core::train::{TrainConfig, TrainReport};
use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};

use methods::{FitContext, Method};
use report::TaskResult;

/// How the harness trains TP-EQLN: the command gives its own trainers, which draw their
/// progress bars below the harness's.
pub trait Trainers: Sync {
    /// Trains `config`; the report and the wall time in seconds.
    fn train(&self, run: &Run<'_>, config: &TrainConfig) -> Result<(TrainReport, f64)>;
    /// Runs the default preset's search; the model and the wall time in seconds.
    fn search(&self, run: &Run<'_>, config: &SearchConfig) -> Result<(Model, f64)>;
}

/// One run the harness asks its [`Trainers`] for.
pub struct Run<'a> {
    /// The task to learn.
    pub task: &'a Task,
    /// The harness's bars, below which the run draws its own.
    pub bars: &'a MultiProgress,
    /// No progress bars.
    pub quiet: bool,
}

/// What `eqln reproduce` runs (its command-line flags).
#[derive(Clone, Debug)]
pub struct ReproduceArgs {
    /// The built-in tasks to run.
    pub tasks: Vec<BuiltinTask>,
    /// A short schedule (300 epochs, 2 starts): a smoke test, not the paper's numbers.
    pub quick: bool,
    /// Folder for the report and the models.
    pub out: PathBuf,
    /// Seed of every method (default: each preset's).
    pub seed: Option<u64>,
    /// Seeded Gaussian noise on the training outputs: `auto` or a standard deviation.
    pub noise: Option<String>,
    /// Do not show progress bars.
    pub quiet: bool,
}

fn run_task(
    kind: BuiltinTask,
    args: &ReproduceArgs,
    trainers: &dyn Trainers,
    bars: &MultiProgress,
    overall: &ProgressBar,
) -> Result<TaskResult> {
    let clean = kind.task();
    let cases = score::cases(kind, &clean);
    let task = add_noise(clean, noise_sigma(kind, args.noise.as_deref())?);
    let ctx = FitContext {
        kind,
        quick: args.quick,
        seed: args.seed,
        quiet: args.quiet,
        bars,
        trainers,
    };
    let mut scored = Vec::new();
    let mut default_model = None;
    let mut cnmp_curve = None;
    std::thread::scope(|scope| -> Result<()> {
        // CNMP trains on one core for about a minute; the trainers' restarts keep both cores
        // busy, so CNMP runs beside them instead of after them.
        let mut background = Method::all_for(kind)
            .contains(&Method::Cnmp)
            .then(|| scope.spawn(|| methods::fit(Method::Cnmp, &task, &ctx)));
        for method in Method::all_for(kind) {
            let label = method.label(args.quick);
            overall.set_message(format!("{}: {label}", kind.name()));
            let fit = match background.take_if(|_| method == Method::Cnmp) {
                Some(handle) => handle
                    .join()
                    .unwrap_or_else(|_| Err(anyhow::anyhow!("CNMP's training thread panicked"))),
                None => methods::fit(method, &task, &ctx),
            };
            let (fitted, seconds) = fit.with_context(|| format!("{}: {label}", kind.name()))?;
            scored.push(score::score(
                method,
                label,
                seconds,
                &fitted,
                &cases,
                task.outputs.len(),
            ));
            if let Some(curve) = fitted.loss_curve() {
                cnmp_curve = Some(curve.to_vec());
            }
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
        Ok(())
    })?;
    let figures = plots::draw(
        &args.out,
        &task,
        &cases,
        &scored,
        default_model.as_ref(),
        cnmp_curve.as_deref(),
    )?;
    report::write_scores_csv(&args.out, &task, &cases, &scored)?;
    let structure = default_model
        .as_ref()
        .map(|m| structure::judge(kind, m))
        .unwrap_or_default();
    Ok(TaskResult {
        kind,
        cases,
        scored,
        figures,
        default_model,
        structure,
        cnmp_curve,
    })
}

/// The noise level of `--noise` for a task: `auto` is 2 mm for Φ1–Φ4 and 0.01 for the toy
/// task (the evaluation protocol of docs/results.md), a number is used as given.
fn noise_sigma(kind: BuiltinTask, text: Option<&str>) -> Result<f64> {
    match text {
        None => Ok(0.0),
        Some("auto") => Ok(if kind == BuiltinTask::Toy {
            0.01
        } else {
            0.002
        }),
        Some(v) => {
            let sigma: f64 = v.parse().map_err(|_| {
                anyhow::anyhow!(
                    "--noise `{}`: expected auto or a number",
                    eqln_core::names::shown(v)
                )
            })?;
            if !(sigma.is_finite() && sigma >= 0.0) {
                anyhow::bail!("--noise {sigma}: must be a non-negative number");
            }
            Ok(sigma)
        }
    }
}

/// The task with seeded Gaussian noise of `sigma` added to its training demonstrations'
/// outputs (the extrapolation demonstrations are only scored on, against the clean cases).
fn add_noise(mut task: Task, sigma: f64) -> Task {
    use rand::{RngExt, SeedableRng};
    if sigma == 0.0 {
        return task;
    }
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(NOISE_SEED);
    for (demo, split) in task.demos.iter_mut().zip(&task.splits) {
        if *split != eqln_core::data::Split::Training {
            continue;
        }
        for v in &mut demo.values {
            // Box–Muller.
            let u1: f64 = 1.0 - rng.random::<f64>();
            let u2: f64 = rng.random::<f64>();
            *v += sigma * (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos();
        }
    }
    task
}

/// Seed of `--noise`.
const NOISE_SEED: u64 = 0x006e_015e;

/// Runs the comparison on the chosen tasks and writes the report; returns the report's text
/// and where it was written.
pub fn run(args: ReproduceArgs, trainers: &dyn Trainers) -> Result<(String, PathBuf)> {
    let kinds: Vec<BuiltinTask> = args.tasks.clone();
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating {}", args.out.display()))?;
    let start = Instant::now();
    let bars = MultiProgress::with_draw_target(if args.quiet {
        ProgressDrawTarget::hidden()
    } else {
        ProgressDrawTarget::stderr()
    });
    let methods: usize = kinds.iter().map(|k| Method::all_for(*k).len()).sum();
    let overall = bars.add(ProgressBar::new(methods as u64));
    overall.set_style(
        ProgressStyle::with_template("{elapsed_precise} method {pos}/{len} {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let mut results = Vec::new();
    for kind in kinds {
        results.push(run_task(kind, &args, trainers, &bars, &overall)?);
    }
    overall.finish_and_clear();
    let noise = match args.noise.as_deref() {
        None => "the noise-free ground truth".to_string(),
        Some("auto") => "the ground truth plus Gaussian noise of 2 mm (Φ1–Φ4) and 0.01 (toy) per \
                         output and time step (seeded), the kinesthetic-teaching protocol"
            .to_string(),
        Some(v) => format!(
            "the ground truth plus Gaussian noise of σ = {v} per output and time step (seeded)"
        ),
    };
    let text = report::render(&results, args.quick, &noise, start.elapsed().as_secs_f64());
    let path = args.out.join("report.md");
    eqln_core::atomic_file::write_atomically(&path, |w| w.write_all(text.as_bytes()))
        .with_context(|| format!("writing {}", path.display()))?;
    Ok((text, path))
}
