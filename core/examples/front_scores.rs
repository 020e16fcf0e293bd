//! Every point of a searched model's Pareto fronts, scored after training on the built-in
//! task's extrapolation and far demonstrations (docs/training.md, "Which score decides"):
//!
//! ```text
//! cargo run --release -p eqln-core --example front_scores -- phi2 generated/models/phi2.json
//! ```
//!
//! Prints, per network and front point, its complexity, edge and time-step MSE (what the
//! search saw) and the MSE on that network's outputs over the extrapolation and far sets
//! (what it never saw). A measurement for the docs; nothing feeds back into training.

use std::path::Path;
use std::process::ExitCode;

use eqln_core::data::{BuiltinTask, Demonstration, Split};
use eqln_core::model::{Model, Pick};

/// Mean over `demos` of each one's MSE on the model outputs `outs`.
fn mse(model: &Model, demos: &[&Demonstration], outs: &[usize]) -> f64 {
    let d = model.outputs.len();
    let per_demo = demos.iter().map(|demo| {
        let mut sum = 0.0;
        for (i, &t) in demo.time.iter().enumerate() {
            let y = model.predict(&demo.gamma, t);
            for &o in outs {
                let e = y[o] - demo.values[i * d + o];
                sum += e * e;
            }
        }
        sum / (demo.time.len() * outs.len()) as f64
    });
    per_demo.sum::<f64>() / demos.len().max(1) as f64
}

fn run(task: &str, path: &str) -> Result<(), String> {
    let kind = BuiltinTask::from_name(task).map_err(|e| e.to_string())?;
    let model = Model::load(Path::new(path)).map_err(|e| e.to_string())?;
    let record = model
        .search_record()
        .ok_or_else(|| format!("{path}: no search record (not trained by the default search)"))?;
    let data = kind.task();
    let extrapolation: Vec<&Demonstration> = data
        .demos_in(Split::Extrapolation)
        .map(|(_, d)| d)
        .collect();
    let far_demos = kind.far();
    let far: Vec<&Demonstration> = far_demos.iter().collect();
    println!("pick complexity edge_mse level_mse steps_mse extrapolation_mse far_mse family l1");
    for front in &record.networks {
        let name = &model.outputs[front.outputs[0]];
        println!("network for {name}:");
        for (k, entry) in front.front.iter().enumerate() {
            let picked = model
                .with_pick(&Pick::Named(vec![(name.clone(), k)]))
                .map_err(|e| e.to_string())?;
            println!(
                "{}{k} {} {:.2e} {:.2e} {:.2e} {:.2e} {:.2e} {} {}",
                if k == front.picked { "*" } else { " " },
                entry.complexity,
                entry.edge_mse.unwrap_or(f64::NAN),
                entry.level_mse.unwrap_or(f64::NAN),
                entry.steps_mse,
                mse(&picked, &extrapolation, &front.outputs),
                mse(&picked, &far, &front.outputs),
                entry.family,
                entry.l1
            );
        }
    }
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().collect();
    let [_, task, path] = &args[..] else {
        eprintln!("usage: front_scores TASK MODEL.json");
        return ExitCode::from(2);
    };
    match run(task, path) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("front_scores: {e}");
            ExitCode::FAILURE
        }
    }
}
