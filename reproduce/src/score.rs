//! What every method is scored on: the task's own demonstrations (training and extrapolation
//! split) and demonstrations further out ([`BuiltinTask::beyond`] and [`BuiltinTask::far`]),
//! with each method's predictions kept for the tables and the plots.

use eqln_core::data::{BuiltinTask, Demonstration, Split, Task};

use super::methods::{Fitted, Method};

/// How far beyond the paper's γ range the `beyond` demonstrations reach, as a fraction of the
/// feature box's width on each side (ours: the paper stops at its box).
pub const BEYOND_MARGIN: f64 = 0.25;

/// Where a demonstration's γ lies.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Region {
    /// Inside the training box (the method was fitted on it).
    Training,
    /// The paper's extrapolation demonstrations: inside the feature box, outside training.
    Extrapolation,
    /// Outside the feature box, up to [`BEYOND_MARGIN`] of its width further out.
    Beyond,
    /// Outside the feature box, up to its whole width further out, where the ground truth
    /// stays inside the workspace ([`BuiltinTask::far`]).
    Far,
}

impl Region {
    /// The regions in report order.
    pub const ALL: [Region; 4] = [
        Region::Training,
        Region::Extrapolation,
        Region::Beyond,
        Region::Far,
    ];
}

/// One demonstration the methods are scored on.
pub struct Case {
    /// The demonstration.
    pub demo: Demonstration,
    /// Where its γ lies.
    pub region: Region,
}

/// The task's demonstrations, then those beyond its feature box.
pub fn cases(kind: BuiltinTask, task: &Task) -> Vec<Case> {
    let own = task.demos.iter().zip(&task.splits).map(|(d, s)| Case {
        demo: d.clone(),
        region: match s {
            Split::Training => Region::Training,
            Split::Extrapolation => Region::Extrapolation,
        },
    });
    let beyond = kind.beyond(BEYOND_MARGIN).into_iter().map(|demo| Case {
        demo,
        region: Region::Beyond,
    });
    let far = kind.far().into_iter().map(|demo| Case {
        demo,
        region: Region::Far,
    });
    own.chain(beyond).chain(far).collect()
}

/// A fitted method's predictions and scores on every case.
pub struct Scored {
    /// The method.
    pub method: Method,
    /// Its label in tables and legends.
    pub label: String,
    /// Wall time of the fit.
    pub seconds: f64,
    /// Per case: the predictions, flattened like the demonstration's values.
    pub predictions: Vec<Vec<f64>>,
    /// Per case: mean squared error over time steps and outputs.
    pub mse: Vec<f64>,
    /// Per case: |max z predicted − max z demonstrated| (Φ1's key metric, §4.1).
    pub highest_point: Vec<f64>,
}

/// The `z` output of Φ1–Φ3.
const Z: usize = 2;

fn max_of(values: &[f64], outputs: usize, index: usize) -> f64 {
    values
        .iter()
        .skip(index)
        .step_by(outputs)
        .copied()
        .fold(f64::NEG_INFINITY, f64::max)
}

/// Predicts and scores `fitted` on every case.
pub fn score(
    method: Method,
    label: String,
    seconds: f64,
    fitted: &Fitted,
    cases: &[Case],
    outputs: usize,
) -> Scored {
    let predictions: Vec<Vec<f64>> = cases.iter().map(|c| fitted.predict_demo(&c.demo)).collect();
    let mse = cases
        .iter()
        .zip(&predictions)
        .map(|(c, p)| {
            let s: f64 = p
                .iter()
                .zip(&c.demo.values)
                .map(|(a, b)| (a - b) * (a - b))
                .sum();
            s / p.len().max(1) as f64
        })
        .collect();
    let highest_point = cases
        .iter()
        .zip(&predictions)
        .map(|(c, p)| {
            if outputs > Z {
                (max_of(p, outputs, Z) - max_of(&c.demo.values, outputs, Z)).abs()
            } else {
                f64::NAN
            }
        })
        .collect();
    Scored {
        method,
        label,
        seconds,
        predictions,
        mse,
        highest_point,
    }
}

impl Scored {
    /// Mean of a per-case score over the cases of `region` (NaN if there are none).
    pub fn mean(&self, per_case: &[f64], cases: &[Case], region: Region) -> f64 {
        let v: Vec<f64> = cases
            .iter()
            .zip(per_case)
            .filter(|(c, _)| c.region == region)
            .map(|(_, s)| *s)
            .collect();
        if v.is_empty() {
            f64::NAN
        } else {
            v.iter().sum::<f64>() / v.len() as f64
        }
    }

    /// Mean MSE over the cases of `region`.
    pub fn mean_mse(&self, cases: &[Case], region: Region) -> f64 {
        self.mean(&self.mse, cases, region)
    }
}

/// Distance of `gamma` outside the training box: the largest excess over the box on any axis,
/// in units of that axis's feature-box width (0 inside the training box).
pub fn distance_outside(gamma: &[f64], task: &Task) -> f64 {
    gamma
        .iter()
        .zip(&task.domain.training_box)
        .zip(&task.domain.feature_box)
        .map(|((g, t), f)| {
            let w = (f[1] - f[0]).max(f64::MIN_POSITIVE);
            (t[0] - g).max(g - t[1]).max(0.0) / w
        })
        .fold(0.0, f64::max)
}
