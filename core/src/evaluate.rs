//! Measuring a model against demonstrations: MSE per demonstration and per split.

use crate::data::{Split, Task};
use crate::model::Model;

/// Mean squared error over every sample and output (the figure reported as "MSE").
pub fn mse(pred: &[f64], target: &[f64]) -> f64 {
    if pred.is_empty() {
        return 0.0;
    }
    let sum: f64 = pred
        .iter()
        .zip(target)
        .map(|(p, t)| (p - t) * (p - t))
        .sum();
    sum / pred.len() as f64
}

/// The error of a model on one demonstration.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct DemoError {
    /// Index of the demonstration in the task.
    pub index: usize,
    /// Its task parameters.
    pub gamma: Vec<f64>,
    /// Its split.
    pub split: &'static str,
    /// Mean squared error over its time steps and outputs.
    pub mse: f64,
    /// Largest absolute error over its time steps and outputs.
    pub max_abs_error: f64,
}

/// Errors of a model on every demonstration of a task.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluation {
    /// One entry per demonstration, in task order.
    pub demos: Vec<DemoError>,
}

impl Evaluation {
    /// Mean of the per-demonstration MSE over one split; `None` when the split is empty.
    pub fn mean(&self, split: Split) -> Option<f64> {
        let v: Vec<f64> = self
            .demos
            .iter()
            .filter(|d| d.split == split.name())
            .map(|d| d.mse)
            .collect();
        (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
    }
}

/// Evaluates `model` on every demonstration of `task` (whose outputs must be the model's).
pub fn mse_per_demonstration(model: &Model, task: &Task) -> Evaluation {
    let d = model.outputs.len();
    let mut scratch = model.scratch();
    let mut out = vec![0.0; d];
    let demos = task
        .demos
        .iter()
        .enumerate()
        .map(|(index, demo)| {
            let mut pred = Vec::with_capacity(demo.values.len());
            for &t in &demo.time {
                model.predict_with(&demo.gamma, t, &mut scratch, &mut out);
                pred.extend_from_slice(&out);
            }
            let max_abs_error = pred
                .iter()
                .zip(&demo.values)
                .map(|(p, v)| (p - v).abs())
                .fold(0.0, f64::max);
            DemoError {
                index,
                gamma: demo.gamma.clone(),
                split: task.splits[index].name(),
                mse: mse(&pred, &demo.values),
                max_abs_error,
            }
        })
        .collect();
    Evaluation { demos }
}
