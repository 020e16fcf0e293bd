//! One law, one variant (noise-free or noisy), every method on the same rows: eqln's `default`
//! search (the user's route: demonstrations → search → model → equations), the project's GP and
//! MLP baselines, and Operon through `zoo/operon.py` when pyoperon is installed.

use std::path::Path;
use std::process::Command;
use std::time::Instant;

use anyhow::{Context, Result};
use eqln_core::data::NetworkPreset;
use eqln_core::expr::model_dag;
use eqln_core::expr::poly::expand;
use eqln_core::model::Model;
use eqln_core::search::{search, Observer, SearchConfig};
use eqln_core::train::{train, TrainConfig};
use eqln_core::units::UnitCounts;
use eqln_reproduce::baselines::gp::{Gp, GpConfig};
use eqln_reproduce::baselines::mlp::mlp_config;
use eqln_reproduce::baselines::{Baseline, TrainingData};
use serde::{Deserialize, Serialize};

use crate::data::{law_data, relative_far_mse, Design, LawData};
use crate::laws::{Half, Law, Source};
use crate::operon::{run_operon, OperonResult, OperonRuns};

/// A law counts as recovered when its far MSE relative to the output's variance is at most
/// this (SPEC §3, "What counts as evidence").
pub const RECOVERED: f64 = 1e-10;

/// How one method did on one law.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct MethodResult {
    /// Far MSE (absolute).
    #[serde(deserialize_with = "null_is_infinite")]
    pub far_mse: f64,
    /// Far MSE relative to each output's variance over the far set, averaged.
    #[serde(deserialize_with = "null_is_infinite")]
    pub far_relative: f64,
    /// `far_relative ≤ RECOVERED`.
    pub recovered: bool,
    /// Wall time of the fit, seconds.
    pub seconds: f64,
}

/// A number as JSON writes it: a non-finite error is written as `null`, and read back as
/// infinite (a method whose prediction overflowed is infinitely far off).
fn null_is_infinite<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::INFINITY))
}

/// eqln's own extras.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct EqlnExtras {
    /// The picked candidates' validation (edge) score, the worst over networks.
    pub edge_score: Option<f64>,
    /// Terms of the expanded printed equations, over all outputs (None: too large to expand).
    pub terms: Option<usize>,
    /// Non-zero parameters.
    pub parameters: usize,
    /// Whether the time budget stopped the search.
    pub stopped_early: bool,
    /// The equations as `eqln show` prints them (4 significant digits).
    pub equations: String,
    /// The equations at full precision as a SymPy script (`eqln show --format sympy`), what
    /// the SRBench check reads.
    #[serde(default)]
    pub sympy: Option<String>,
    /// When the search first held the law: its first checkpoint (one after each closed form, then
    /// one after every bracket) that recovers it, else the final model's wall time if it does.
    /// None: it never did, or the file predates the checkpoints.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seconds_to_law: Option<f64>,
}

/// Everything measured on one law variant.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct LawResult {
    /// The law's name.
    pub law: String,
    /// Its half.
    pub half: Half,
    /// Its source.
    pub source: Source,
    /// Its formula.
    pub formula: String,
    /// Whether the units can state it.
    pub expressible: bool,
    /// The noisy variant.
    pub noisy: bool,
    /// Where the training demonstrations are (absent: the grid).
    #[serde(default, skip_serializing_if = "Design::is_grid")]
    pub design: Design,
    /// Mean noise variance over outputs (0 noise-free).
    pub noise_variance: f64,
    /// eqln `default`.
    pub eqln: MethodResult,
    /// eqln's extras.
    pub eqln_extras: EqlnExtras,
    /// The project's GP.
    pub gp: Option<MethodResult>,
    /// The project's MLP.
    pub mlp: Option<MethodResult>,
    /// Operon (None when pyoperon is missing).
    pub operon: Option<OperonResult>,
    /// The SRBench check of eqln's equations (`zoo/srbench.py`): every output's difference
    /// from the law simplifies to a constant, or its ratio to one. None where SymPy is absent.
    #[serde(default)]
    pub symbolic: Option<bool>,
}

/// What to run.
pub struct RunOptions<'a> {
    /// The search configuration (`standard`, or a small one for `--quick`).
    pub search: SearchConfig,
    /// Seconds per law for eqln's search (`--time-budget`).
    pub time_budget: Option<f64>,
    /// Run the GP and MLP.
    pub baselines: bool,
    /// Run Operon, through this script (None: skip).
    pub operon: Option<&'a Path>,
    /// Operon's seeds.
    pub operon_runs: OperonRuns,
    /// Epochs of the MLP.
    pub mlp_epochs: usize,
}

pub(crate) fn scored(
    data: &LawData,
    seconds: f64,
    predict: &dyn Fn(&[f64], f64) -> Vec<f64>,
) -> MethodResult {
    let (far_mse, far_relative) = relative_far_mse(&data.far, data.task.outputs.len(), predict);
    MethodResult {
        far_mse,
        far_relative,
        recovered: far_relative <= RECOVERED,
        seconds,
    }
}

fn edge_score(model: &Model) -> Option<f64> {
    let record = model.search_record()?;
    record
        .networks
        .iter()
        .map(|f| f.front.get(f.picked).map(|e| e.score))
        .try_fold(0.0f64, |worst, s| s.map(|s| worst.max(s)))
}

/// The printed equations: the number of expanded terms (`None` when the expansion is too
/// large), the text at 4 significant digits, and the SymPy script at full precision with
/// recognised constants.
fn equations(model: &Model) -> (Option<usize>, String, Option<String>) {
    use eqln_codegen::equations::{model_equations, Format};
    let terms = expand(&model_dag(model))
        .ok()
        .map(|e| e.outputs.iter().map(|p| p.terms.len()).sum());
    let region = model.input_region();
    let text = model_equations(model, &region, Some(4), true, Format::Text);
    let sympy = model_equations(model, &region, None, true, Format::Sympy);
    (terms, text, Some(sympy))
}

/// The SRBench check of `result`'s equations against `law` with `zoo/srbench.py`.
pub fn srbench_check(result: &LawResult, law: &Law, script: &Path) -> Result<Option<bool>> {
    let Some(program) = &result.eqln_extras.sympy else {
        return Ok(None);
    };
    let dir = tempfile::tempdir()?;
    let request = dir.path().join("request.json");
    let body = serde_json::json!({ "program": program, "truth": law.sympy });
    std::fs::write(&request, serde_json::to_string(&body)?)?;
    let out = Command::new("python3")
        .arg(script)
        .arg(&request)
        .output()
        .context("running zoo/srbench.py")?;
    anyhow::ensure!(
        out.status.success(),
        "srbench.py failed on {}: {}",
        law.name,
        String::from_utf8_lossy(&out.stderr)
    );
    let verdicts: Vec<bool> = serde_json::from_slice(&out.stdout)
        .with_context(|| format!("srbench.py's answer on {}", law.name))?;
    Ok(Some(!verdicts.is_empty() && verdicts.iter().all(|&v| v)))
}

/// eqln's `default` search on the law's demonstrations.
fn run_eqln(data: &LawData, opts: &RunOptions<'_>) -> Result<(MethodResult, EqlnExtras, Model)> {
    let start = Instant::now();
    let deadline = opts
        .time_budget
        .map(|s| start + std::time::Duration::from_secs_f64(s));
    let stop = move || deadline.is_some_and(|d| Instant::now() >= d);
    // Scored as they come, so that the time to the law counts the search alone (a
    // checkpoint's far error takes milliseconds).
    let first_law: std::sync::Mutex<Option<f64>> = std::sync::Mutex::new(None);
    let at_checkpoint = |m: &Model| {
        let seconds = start.elapsed().as_secs_f64();
        let mut law = first_law
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        if law.is_none() && scored(data, seconds, &|g, t| m.predict(g, t)).recovered {
            *law = Some(seconds);
        }
    };
    let observer = Observer {
        search: &|_| {},
        training: &|_| {},
        checkpoint: Some(&at_checkpoint),
        stop: Some(&stop),
    };
    let model = search(&data.task, &opts.search, &[], &observer)
        .with_context(|| format!("the search on {}", data.task.name))?;
    let seconds = start.elapsed().as_secs_f64();
    let result = scored(data, seconds, &|g, t| model.predict(g, t));
    let seconds_to_law = first_law
        .into_inner()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
        .or(result.recovered.then_some(seconds));
    let (terms, text, sympy) = equations(&model);
    let extras = EqlnExtras {
        edge_score: edge_score(&model),
        terms,
        parameters: model.nonzero_count(),
        stopped_early: model.training.get("time_budget").is_some(),
        equations: text,
        sympy,
        seconds_to_law,
    };
    Ok((result, extras, model))
}

fn run_gp(data: &LawData) -> Result<MethodResult> {
    let start = Instant::now();
    let gp =
        Gp::fit(&TrainingData::of(&data.task), &GpConfig::default()).context("fitting the GP")?;
    let seconds = start.elapsed().as_secs_f64();
    Ok(scored(data, seconds, &|g, t| {
        let mut row = g.to_vec();
        row.push(t);
        gp.predict(&row)
    }))
}

fn run_mlp(data: &LawData, epochs: usize) -> Result<MethodResult> {
    let start = Instant::now();
    let base = TrainConfig::paper(&NetworkPreset {
        hidden: vec![UnitCounts::uniform(1)],
        batch_size: 150,
        epochs,
    });
    let report = train(&data.task, &mlp_config(&base), &[], &|_| {}).context("training the MLP")?;
    let seconds = start.elapsed().as_secs_f64();
    Ok(scored(data, seconds, &|g, t| report.model.predict(g, t)))
}

/// Every method on one law variant, and eqln's model.
pub fn run_law(
    law: &Law,
    noisy: bool,
    design: Design,
    opts: &RunOptions<'_>,
) -> Result<(LawResult, Model)> {
    let data = law_data(law, noisy, design)?;
    let (eqln, extras, model) = run_eqln(&data, opts)?;
    let gp = if opts.baselines {
        Some(run_gp(&data)?)
    } else {
        None
    };
    let mlp = if opts.baselines {
        Some(run_mlp(&data, opts.mlp_epochs)?)
    } else {
        None
    };
    let operon = match opts.operon {
        Some(script) => Some(run_operon(&data, script, opts.operon_runs, eqln.seconds)?),
        None => None,
    };
    let noise_variance =
        data.sigma.iter().map(|s| s * s).sum::<f64>() / data.sigma.len().max(1) as f64;
    let result = LawResult {
        law: law.name.into(),
        half: law.half,
        source: law.source,
        formula: law.formula.into(),
        expressible: law.expressible,
        noisy,
        design,
        noise_variance,
        eqln,
        eqln_extras: extras,
        gp,
        mlp,
        operon,
        symbolic: None,
    };
    Ok((result, model))
}
