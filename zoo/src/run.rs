//! One law, one variant (noise-free or noisy), every method on the same rows: eqln's `default`
//! search (the user's route: demonstrations → search → model → equations), the project's GP and
//! MLP baselines, and Operon through `zoo/operon.py` when pyoperon is installed.

use std::path::Path;
use std::process::Command;
use std::time::Instant;

use anyhow::{Context, Result};
use eqln_core::data::{NetworkPreset, Split};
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

/// Operon's result: the seed with the lowest training MSE (what a user would pick), and how
/// many seeds recovered the law.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct OperonResult {
    /// The training-selected seed's scores.
    pub picked: MethodResult,
    /// Seeds whose far error reached [`RECOVERED`].
    pub seeds_recovered: usize,
    /// Seeds run.
    pub seeds: usize,
    /// Wall time per seed, seconds (eqln's wall time on this law).
    pub seconds_per_seed: f64,
    /// When the picked seed first held the law (its first checkpoint that recovers it;
    /// `zoo/operon.py` checkpoints after 1, 2, 4, …, 32 generations, then at 1, 2, 4, 8, …
    /// seconds; files from before the generation checkpoints have only the seconds). None: it
    /// never did, or the file predates the checkpoints.
    #[serde(default)]
    pub seconds_to_law: Option<f64>,
    /// The same for every seed.
    #[serde(default)]
    pub seeds_seconds_to_law: Vec<Option<f64>>,
    /// Where the times to law come from a separate timing run (`eqln-zoo operon
    /// --timing-only`), its seconds per seed; None: from the run scored here.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub timed_within: Option<f64>,
    /// Seeds run at once, each on one thread (absent in files from before: 1).
    #[serde(default = "one")]
    pub concurrent_seeds: usize,
}

fn one() -> usize {
    1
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

fn scored(data: &LawData, seconds: f64, predict: &dyn Fn(&[f64], f64) -> Vec<f64>) -> MethodResult {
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

/// Writes rows `gamma…, t, outputs…` of `demos` as CSV.
fn write_rows(
    path: &Path,
    demos: &[&eqln_core::data::Demonstration],
    outputs: usize,
) -> Result<()> {
    let mut text = String::new();
    for d in demos {
        for (i, &t) in d.time.iter().enumerate() {
            let mut row: Vec<String> = d.gamma.iter().map(|v| format!("{v:?}")).collect();
            row.push(format!("{t:?}"));
            row.extend(
                d.values[i * outputs..(i + 1) * outputs]
                    .iter()
                    .map(|v| format!("{v:?}")),
            );
            text.push_str(&row.join(","));
            text.push('\n');
        }
    }
    std::fs::write(path, text).with_context(|| format!("writing {}", path.display()))
}

/// How Operon is run: seeds, and how many of them at once (each on one thread).
#[derive(Clone, Copy, Debug)]
pub struct OperonRuns {
    /// Seeds per law.
    pub seeds: usize,
    /// Seeds run at the same time, one thread each: with 2 on 2 cores, Operon's pick over 3
    /// seeds spends 1.5× the processor time eqln had.
    pub jobs: usize,
}

/// One checkpoint of `zoo/operon.py`: what Operon would return had its time ended there.
#[derive(Deserialize)]
struct OperonCheckpoint {
    seconds: f64,
    training_mse: Option<f64>,
    far: Vec<Vec<Option<f64>>>,
}

#[derive(Deserialize)]
struct OperonRun {
    checkpoints: Vec<OperonCheckpoint>,
}

/// One seed's scores: its last checkpoint's training MSE and far scores, and the time of
/// its first checkpoint that recovers the law.
struct SeedOutcome {
    training_mse: f64,
    result: MethodResult,
    seconds_to_law: Option<f64>,
}

/// Scores `zoo/operon.py`'s checkpoints for one seed against the far set.
fn seed_outcome(data: &LawData, run: &OperonRun) -> Result<SeedOutcome> {
    let d = data.task.outputs.len();
    let score = |c: &OperonCheckpoint| {
        // The predictions come in the far set's row order, which is the order the scoring
        // asks for them in.
        let next = std::cell::Cell::new(0usize);
        let lookup = |_: &[f64], _: f64| -> Vec<f64> {
            let r = next.get();
            next.set(r + 1);
            c.far.get(r).map_or_else(
                || vec![f64::NAN; d],
                |row| row.iter().map(|v| v.unwrap_or(f64::NAN)).collect(),
            )
        };
        scored(data, c.seconds, &lookup)
    };
    let last = run
        .checkpoints
        .last()
        .context("operon.py wrote no checkpoint")?;
    let mut scores: Vec<MethodResult> = run.checkpoints.iter().map(score).collect();
    let seconds_to_law = scores.iter().find(|m| m.recovered).map(|m| m.seconds);
    Ok(SeedOutcome {
        training_mse: last.training_mse.unwrap_or(f64::INFINITY),
        result: scores.pop().context("operon.py wrote no checkpoint")?,
        seconds_to_law,
    })
}

/// Runs `zoo/operon.py` with one seed in `dir` (which holds `train.csv` and `far.csv`).
fn operon_seed(
    dir: &Path,
    script: &Path,
    data: &LawData,
    seed: usize,
    seconds: f64,
) -> Result<SeedOutcome> {
    let d = data.task.outputs.len();
    let out = dir.join(format!("far-pred-{seed}.json"));
    let status = Command::new("python3")
        .arg(script)
        .args(["--train", "train.csv", "--far", "far.csv", "--out"])
        .arg(&out)
        .args(["--inputs", &(data.task.params.len() + 1).to_string()])
        .args(["--outputs", &d.to_string()])
        .args(["--seconds", &format!("{seconds:.3}")])
        .args(["--seed", &seed.to_string(), "--threads", "1"])
        .current_dir(dir)
        .output()
        .context("running zoo/operon.py")?;
    anyhow::ensure!(
        status.status.success(),
        "operon.py failed: {}",
        String::from_utf8_lossy(&status.stderr)
    );
    let text = std::fs::read_to_string(&out)?;
    let run: OperonRun = serde_json::from_str(&text).context("reading operon.py's answer")?;
    seed_outcome(data, &run)
}

/// Operon on the same training rows, `runs.seeds` seeds of `seconds` each, through the
/// script; the seed with the lowest training MSE is the pick.
pub fn run_operon(
    data: &LawData,
    script: &Path,
    runs: OperonRuns,
    seconds: f64,
) -> Result<OperonResult> {
    let dir = tempfile::tempdir()?;
    let d = data.task.outputs.len();
    let train: Vec<&eqln_core::data::Demonstration> = data
        .task
        .demos_in(Split::Training)
        .map(|(_, m)| m)
        .collect();
    let far: Vec<&eqln_core::data::Demonstration> = data.far.iter().collect();
    write_rows(&dir.path().join("train.csv"), &train, d)?;
    write_rows(&dir.path().join("far.csv"), &far, d)?;
    let seeds: Vec<usize> = (0..runs.seeds).collect();
    let folder = dir.path();
    let mut outcomes = Vec::new();
    for wave in seeds.chunks(runs.jobs.max(1)) {
        let done: Vec<Result<SeedOutcome>> = std::thread::scope(|s| {
            let handles: Vec<_> = wave
                .iter()
                .map(|&seed| s.spawn(move || operon_seed(folder, script, data, seed, seconds)))
                .collect();
            handles
                .into_iter()
                .map(|h| {
                    h.join().unwrap_or_else(|_| {
                        Err(anyhow::anyhow!("an Operon seed's thread panicked"))
                    })
                })
                .collect()
        });
        for o in done {
            outcomes.push(o?);
        }
    }
    let recovered = outcomes.iter().filter(|o| o.result.recovered).count();
    let seeds_seconds_to_law = outcomes.iter().map(|o| o.seconds_to_law).collect();
    let picked = outcomes
        .into_iter()
        .min_by(|a, b| a.training_mse.total_cmp(&b.training_mse))
        .context("no Operon seed ran")?;
    Ok(OperonResult {
        picked: picked.result,
        seconds_to_law: picked.seconds_to_law,
        seeds_seconds_to_law,
        seeds_recovered: recovered,
        seeds: runs.seeds,
        seconds_per_seed: seconds,
        concurrent_seeds: runs.jobs.max(1),
        timed_within: None,
    })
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::laws;

    /// A checkpoint of `law`'s far set, every prediction the law's value plus `off`.
    fn checkpoint(data: &LawData, law: &Law, seconds: f64, off: f64) -> OperonCheckpoint {
        let far = data
            .far
            .iter()
            .flat_map(|d| {
                d.time.iter().map(|&t| {
                    (law.f)(&d.gamma, t)
                        .into_iter()
                        .map(|v| Some(v + off))
                        .collect()
                })
            })
            .collect();
        OperonCheckpoint {
            seconds,
            training_mse: Some(off * off),
            far,
        }
    }

    #[test]
    fn operon_s_time_to_law_is_its_first_checkpoint_at_the_law_and_its_score_its_last() {
        let law = laws::all().into_iter().next().unwrap();
        let data = law_data(&law, false, Design::Grid).unwrap();
        let run = OperonRun {
            checkpoints: vec![
                checkpoint(&data, &law, 2.0, 0.5),
                checkpoint(&data, &law, 4.0, 0.0),
                checkpoint(&data, &law, 6.0, 0.0),
            ],
        };
        let o = seed_outcome(&data, &run).unwrap();
        assert_eq!(o.seconds_to_law, Some(4.0));
        assert!(o.result.recovered && o.result.far_mse == 0.0);
        assert_eq!(o.result.seconds, 6.0);
        // A seed that leaves the law (or never reaches it) is scored where its time ends.
        let run = OperonRun {
            checkpoints: vec![
                checkpoint(&data, &law, 2.0, 0.0),
                checkpoint(&data, &law, 4.0, 0.5),
            ],
        };
        let o = seed_outcome(&data, &run).unwrap();
        assert_eq!(o.seconds_to_law, Some(2.0));
        assert!(!o.result.recovered && (o.result.far_mse - 0.25).abs() < 1e-12);
        // A missing prediction is no prediction, not a zero.
        let mut gappy = checkpoint(&data, &law, 2.0, 0.0);
        gappy.far[0][0] = None;
        let run = OperonRun {
            checkpoints: vec![gappy],
        };
        let o = seed_outcome(&data, &run).unwrap();
        assert!(!o.result.recovered && o.seconds_to_law.is_none());
        assert!(seed_outcome(
            &data,
            &OperonRun {
                checkpoints: vec![]
            }
        )
        .is_err());
    }

    #[test]
    fn operon_s_answer_reads_nulls_as_missing() {
        let run: OperonRun = serde_json::from_str(
            r#"{"checkpoints": [{"seconds": 1.5, "training_mse": null, "far": [[1.0, null]]}]}"#,
        )
        .unwrap();
        assert_eq!(run.checkpoints[0].far[0], vec![Some(1.0), None]);
        assert_eq!(run.checkpoints[0].training_mse, None);
    }
}
