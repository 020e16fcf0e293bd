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
use eqln_reproduce::baselines::tpgmm::{FramedConfig, FramedTpGmm, TpGmmConfig};
use eqln_reproduce::baselines::{Baseline, Predictor, TrainingData};

/// The mean over `split`'s demonstrations of each one's MSE under `rival`.
fn mse(task: &Task, split: Split, rival: &dyn Predictor) -> f64 {
    let per_demo: Vec<f64> = task
        .demos_in(split)
        .map(|(_, demo)| evaluate::mse(&rival.predict_demo(demo), &demo.values))
        .collect();
    per_demo.iter().sum::<f64>() / per_demo.len().max(1) as f64
}

/// `TASK METHOD training … extrapolation …`, and what follows.
fn line(task: &Task, method: &str, rival: &dyn Predictor, tail: &str) {
    println!(
        "{:5} {method} training {:.15e}  extrapolation {:.15e}{tail}",
        task.name,
        mse(task, Split::Training, rival),
        mse(task, Split::Extrapolation, rival)
    );
}

fn gp(task: &Task, data: &TrainingData<'_>) {
    match Gp::fit(data, &GpConfig::default()) {
        Ok(gp) => line(
            task,
            "GP ",
            &gp,
            &format!("  log likelihood {:.15e}", gp.log_likelihood()),
        ),
        Err(e) => println!("{:5} GP  failed: {e}", task.name),
    }
}

fn gmr(task: &Task, data: &TrainingData<'_>) {
    match Gmr::fit(data, &GmrConfig::default()) {
        Ok(gmr) => line(task, "GMR", &gmr, ""),
        Err(e) => println!("{:5} GMR failed: {e}", task.name),
    }
}

fn tp_gmm(task: &Task, data: &TrainingData<'_>, kind: BuiltinTask) {
    let Some(frames) = kind.tp_gmm_frames() else {
        return;
    };
    let start = std::time::Instant::now();
    let config = FramedConfig {
        frames,
        mixture: TpGmmConfig::default(),
    };
    match FramedTpGmm::fit(data, &config) {
        Ok(model) => {
            let tail = format!(
                "  ({} EM steps, {:.1} s)",
                model.model.iterations(),
                start.elapsed().as_secs_f64()
            );
            line(task, "TP-GMM", &model, &tail);
        }
        Err(e) => println!("{:5} TP-GMM failed: {e}", task.name),
    }
}

fn cnmp(task: &Task, data: &TrainingData<'_>, steps: usize, targets: Option<usize>) {
    let start = std::time::Instant::now();
    let mut config = CnmpConfig::paper_network(steps);
    config.targets = targets.unwrap_or(config.targets);
    match Cnmp::fit(data, &config) {
        Ok(model) => {
            let curve = model.loss_curve();
            let losses: Vec<String> = curve
                .iter()
                .step_by((curve.len() / 10).max(1))
                .map(|p| format!("{}:{:.3}", p.step, p.loss))
                .collect();
            let tail = format!(
                "  ({steps} steps, {:.1} s; loss {})",
                start.elapsed().as_secs_f64(),
                losses.join(" ")
            );
            line(task, "CNMP", &model, &tail);
        }
        Err(e) => println!("{:5} CNMP failed: {e}", task.name),
    }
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
        let data = TrainingData::of(&task);
        gp(&task, &data);
        gmr(&task, &data);
        tp_gmm(&task, &data, kind);
        if cnmp_steps > 0 {
            cnmp(&task, &data, cnmp_steps, targets);
        }
    }
}
