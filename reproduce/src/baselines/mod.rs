//! Baseline regressors the paper compares TP-EQLN with, on the same splits: Gaussian Mixture
//! Regression ([`gmr`]), Gaussian-process regression ([`gp`]), the paper's TP-GMM ([`tpgmm`])
//! and CNMP ([`cnmp`]), and a plain tanh MLP trained by eqln's own trainer ([`mlp`]).
//!
//! Every rival but the MLP (which is a TP-EQLN network of tanh units, trained and predicted
//! like one) is a [`Baseline`]: fitted from a task's [`TrainingData`] and a configuration of
//! its own, and then a [`Predictor`] of whole demonstrations.

pub mod cnmp;
pub mod gmr;
pub mod gp;
pub mod mlp;
pub mod tpgmm;

use eqln_core::data::{rows_of, Demonstration, Split, Task};
use eqln_core::Result;

/// What a rival is fitted to: a task's training demonstrations.
#[derive(Clone, Debug)]
pub struct TrainingData<'a> {
    /// The demonstrations, in the task's order.
    pub demos: Vec<&'a Demonstration>,
    /// Outputs per time step.
    pub outputs: usize,
}

impl<'a> TrainingData<'a> {
    /// The training split of `task`.
    pub fn of(task: &'a Task) -> TrainingData<'a> {
        TrainingData {
            demos: task.demos_in(Split::Training).map(|(_, d)| d).collect(),
            outputs: task.outputs.len(),
        }
    }

    /// One `[γ, t] → outputs` row per time step, demonstration after demonstration.
    pub fn rows(&self) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
        rows_of(self.demos.iter().copied(), self.outputs)
    }
}

/// A fitted rival's predictions.
pub trait Predictor {
    /// Predictions at every time step of `demo`, flattened like its values. What the method
    /// reads besides γ and time comes from `demo` too (TP-GMM its frames, CNMP its start
    /// point, as in the paper); where `demo` lacks it, the values are NaN.
    fn predict_demo(&self, demo: &Demonstration) -> Vec<f64>;

    /// The training loss by step, for the methods trained by steps (CNMP).
    fn loss_curve(&self) -> Option<&[cnmp::LossPoint]> {
        None
    }
}

/// A rival: fitted on training demonstrations with a configuration of its own.
pub trait Baseline: Predictor + Sized {
    /// How it is fitted.
    type Config;

    /// Fits it on `data`.
    fn fit(data: &TrainingData<'_>, config: &Self::Config) -> Result<Self>;
}

/// Predictions of a pointwise regressor `f([γ, t])` at every time step of `demo`.
pub(crate) fn pointwise(demo: &Demonstration, f: impl Fn(&[f64]) -> Vec<f64>) -> Vec<f64> {
    let mut row = demo.gamma.clone();
    row.push(0.0);
    let last = row.len() - 1;
    demo.time
        .iter()
        .flat_map(|&t| {
            row[last] = t;
            f(&row)
        })
        .collect()
}
