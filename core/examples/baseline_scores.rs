//! The GP and GMR baselines of `eqln reproduce` (full schedules) on every built-in task: the
//! training and extrapolation MSE of each, printed to full precision so that two versions of
//! the baselines' numerics can be compared digit by digit.
//!
//! `cargo run --release -p eqln-core --example baseline_scores`

use eqln_core::baselines::gmr::Gmr;
use eqln_core::baselines::gp::{Gp, GpConfig};
use eqln_core::data::{BuiltinTask, Split, Task};
use eqln_core::train::loss;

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
            loss::mse(&pred, &demo.values)
        })
        .collect();
    per_demo.iter().sum::<f64>() / per_demo.len().max(1) as f64
}

fn main() {
    for kind in BuiltinTask::ALL {
        let task = kind.task();
        let (x, y) = task.rows(Split::Training);
        match Gp::fit(&x, &y, &GpConfig::default()) {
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
        let gmr = Gmr::fit(&x, &y, 30, 100, 0);
        let f = |q: &[f64]| gmr.predict(q);
        println!(
            "{:5} GMR training {:.15e}  extrapolation {:.15e}",
            kind.name(),
            mse(&task, Split::Training, &f),
            mse(&task, Split::Extrapolation, &f)
        );
    }
}
