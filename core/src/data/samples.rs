//! Flat training samples: network inputs `[gamma..., t]` and targets, sample-major.

use super::task::{Demonstration, Split, Task};

/// Input/target pairs laid out sample-major, as the batched network passes expect.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Samples {
    /// Inputs per sample (task parameters + 1).
    pub inputs: usize,
    /// Outputs per sample.
    pub outputs: usize,
    /// `[sample][input]`.
    pub x: Vec<f64>,
    /// `[sample][output]`.
    pub y: Vec<f64>,
}

impl Samples {
    /// An empty set of samples of the given widths.
    pub fn empty(inputs: usize, outputs: usize) -> Samples {
        Samples {
            inputs,
            outputs,
            x: Vec::new(),
            y: Vec::new(),
        }
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.x.len().checked_div(self.inputs).unwrap_or(0)
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Appends sample `i` of `demo`, keeping only the output columns `columns`.
    pub fn push(&mut self, demo: &Demonstration, i: usize, all_outputs: usize, columns: &[usize]) {
        self.x.extend_from_slice(&demo.gamma);
        self.x.push(demo.time[i]);
        let v = demo.value(i, all_outputs);
        self.y.extend(columns.iter().map(|&c| v[c]));
    }

    /// All samples of one demonstration, restricted to `columns`.
    pub fn of_demo(demo: &Demonstration, all_outputs: usize, columns: &[usize]) -> Samples {
        let mut s = Samples::empty(demo.gamma.len() + 1, columns.len());
        for i in 0..demo.len() {
            s.push(demo, i, all_outputs, columns);
        }
        s
    }

    /// Splits the training demonstrations of `task` into fitting samples and held-out samples.
    ///
    /// With `holdout_every = k > 0`, time step `i` of every training demonstration is held out
    /// when `i % k == k / 2`; the held-out samples lie inside the training domain and are what
    /// restarts are selected on. `k = 0` holds nothing out.
    pub fn training_split(
        task: &Task,
        columns: &[usize],
        holdout_every: usize,
    ) -> (Samples, Samples) {
        let inputs = task.params.len() + 1;
        let d = task.outputs.len();
        let mut fit = Samples::empty(inputs, columns.len());
        let mut held = Samples::empty(inputs, columns.len());
        for (_, demo) in task.demos_in(Split::Training) {
            for i in 0..demo.len() {
                let target = if holdout_every > 0 && i % holdout_every == holdout_every / 2 {
                    &mut held
                } else {
                    &mut fit
                };
                target.push(demo, i, d, columns);
            }
        }
        (fit, held)
    }
}
