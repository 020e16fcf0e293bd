//! Operon, the general symbolic-regression engine the zoo compares with: `zoo/operon.py` run on
//! the same training rows, its seeds scored against the far set, and the seed a user would pick.

use std::path::Path;
use std::process::Command;

use anyhow::{Context, Result};
use eqln_core::data::Split;
use serde::{Deserialize, Serialize};

use crate::data::LawData;
use crate::run::{scored, MethodResult};

/// Operon's result: the seed with the lowest training MSE (what a user would pick), and how
/// many seeds recovered the law.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct OperonResult {
    /// The training-selected seed's scores.
    pub picked: MethodResult,
    /// Seeds whose far error reached [`crate::run::RECOVERED`].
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::{law_data, Design};
    use crate::laws::{self, Law};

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
