//! The GP, GMR and TP-GMM baselines of `eqln reproduce` (full schedules) on every built-in
//! task: the training and extrapolation MSE of each, printed to full precision so that two
//! versions of the baselines' numerics can be compared digit by digit. TP-GMM is given every
//! demonstration's frames, the extrapolation ones too, as in the paper.
//!
//! `cargo run --release -p eqln-reproduce --example baseline_scores`

use eqln_core::data::{BuiltinTask, Split, Task};
use eqln_core::evaluate;
use eqln_reproduce::baselines::cnmp::{Cnmp, CnmpConfig};
use eqln_reproduce::baselines::gmr::{Gmr, GmrConfig};
use eqln_reproduce::baselines::gp::{Gp, GpConfig};
use eqln_reproduce::baselines::tpgmm::{FramedDemonstration, TpGmm, TpGmmConfig};
use eqln_reproduce::baselines::{Baseline, TrainingData};

/// The mean over `split`'s demonstrations of each one's MSE under `predict`.
fn mse(task: &Task, split: Split, predict: &dyn Fn(&[f64]) -> Vec<f64>) -> f64 {
    let per_demo: Vec<f64> = task
        .demos_in(split)
        .map(|(_, demo)| {
            let pred: Vec<f64> = demo
                .time
                .iter()
                .flat_map(|&t| {
                    let mut x = demo.gamma.clone();
                    x.push(t);
                    predict(&x)
                })
                .collect();
            evaluate::mse(&pred, &demo.values)
        })
        .collect();
    per_demo.iter().sum::<f64>() / per_demo.len().max(1) as f64
}

fn main() {
    // `baseline_scores [CNMP steps [task [CNMP targets per step]]]`: CNMP is trained only when
    // steps are given.
    let args: Vec<String> = std::env::args().collect();
    let cnmp_steps: usize = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(0);
    let only = args.get(2).cloned();
    let targets: Option<usize> = args.get(3).and_then(|a| a.parse().ok());
    for kind in BuiltinTask::ALL {
        if only.as_deref().is_some_and(|o| o != kind.name()) {
            continue;
        }
        let task = kind.task();
        let (x, y) = task.rows(Split::Training);
        match Gp::fit_rows(&x, &y, &GpConfig::default()) {
            Ok(gp) => {
                let f = |q: &[f64]| gp.predict(q);
                println!(
                    "{:5} GP  training {:.15e}  extrapolation {:.15e}  log likelihood {:.15e}",
                    kind.name(),
                    mse(&task, Split::Training, &f),
                    mse(&task, Split::Extrapolation, &f),
                    gp.log_likelihood()
                );
            }
            Err(e) => println!("{:5} GP  failed: {e}", kind.name()),
        }
        let gmr = Gmr::fit_rows(&x, &y, &GmrConfig::default());
        let f = |q: &[f64]| gmr.predict(q);
        println!(
            "{:5} GMR training {:.15e}  extrapolation {:.15e}",
            kind.name(),
            mse(&task, Split::Training, &f),
            mse(&task, Split::Extrapolation, &f)
        );
        if let Some(points) = kind.tp_gmm_frames() {
            let outputs = task.outputs.len();
            let framed: Vec<FramedDemonstration> = task
                .demos_in(Split::Training)
                .filter_map(|(_, demo)| FramedDemonstration::new(demo, &points, outputs))
                .collect();
            let start = std::time::Instant::now();
            match TpGmm::fit_framed(&framed, outputs, TpGmmConfig::default()) {
                Ok(model) => {
                    let score = |split| {
                        let per: Vec<f64> = task
                            .demos_in(split)
                            .map(|(_, demo)| {
                                let pred = model.reproduce_demo(&points, demo).unwrap_or_default();
                                evaluate::mse(&pred, &demo.values)
                            })
                            .collect();
                        per.iter().sum::<f64>() / per.len().max(1) as f64
                    };
                    println!(
                        "{:5} TP-GMM training {:.15e}  extrapolation {:.15e}  ({} EM steps, {:.1} s)",
                        kind.name(),
                        score(Split::Training),
                        score(Split::Extrapolation),
                        model.iterations(),
                        start.elapsed().as_secs_f64()
                    );
                }
                Err(e) => println!("{:5} TP-GMM failed: {e}", kind.name()),
            }
        }
        if cnmp_steps > 0 {
            let outputs = task.outputs.len();
            let data = TrainingData::of(&task);
            let start = std::time::Instant::now();
            let mut config = CnmpConfig::paper_network(cnmp_steps);
            config.targets = targets.unwrap_or(config.targets);
            match Cnmp::fit(&data, &config) {
                Ok(model) => {
                    let score = |split| {
                        let per: Vec<f64> = task
                            .demos_in(split)
                            .map(|(_, d)| {
                                let start = [(d.time[0], d.value(0, outputs))];
                                let pred =
                                    model.predict(&start, &d.gamma, &d.time).unwrap_or_default();
                                evaluate::mse(&pred, &d.values)
                            })
                            .collect();
                        per.iter().sum::<f64>() / per.len().max(1) as f64
                    };
                    let curve = model.loss_curve();
                    let tail: Vec<String> = curve
                        .iter()
                        .step_by((curve.len() / 10).max(1))
                        .map(|p| format!("{}:{:.3}", p.step, p.loss))
                        .collect();
                    println!(
                        "{:5} CNMP training {:.15e}  extrapolation {:.15e}  ({cnmp_steps} steps, {:.1} s; loss {})",
                        kind.name(),
                        score(Split::Training),
                        score(Split::Extrapolation),
                        start.elapsed().as_secs_f64(),
                        tail.join(" ")
                    );
                }
                Err(e) => println!("{:5} CNMP failed: {e}", kind.name()),
            }
        }
    }
}
