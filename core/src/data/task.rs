//! A task: named demonstrations with their task parameters, split into training and extrapolation.

use crate::domain::{Domain, Workspace};
use crate::error::{Error, Result};
use crate::names::{check_name, quoted};

/// One demonstrated trajectory: a task-parameter vector and the trajectory sampled over time.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Demonstration {
    /// Task parameters gamma.
    pub gamma: Vec<f64>,
    /// Network time input of every sample.
    pub time: Vec<f64>,
    /// Outputs, `[sample][output]` flattened row-major.
    pub values: Vec<f64>,
}

impl Demonstration {
    /// Number of time samples.
    pub fn len(&self) -> usize {
        self.time.len()
    }

    /// Whether the demonstration has no samples.
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }

    /// The outputs at sample `i`.
    pub fn value(&self, i: usize, outputs: usize) -> &[f64] {
        &self.values[i * outputs..(i + 1) * outputs]
    }
}

/// Which part of a task a demonstration belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Split {
    /// Inside the training box: used for training.
    Training,
    /// Outside the training box: used only to measure extrapolation.
    Extrapolation,
}

impl Split {
    /// Lower-case name, as printed in reports.
    pub fn name(self) -> &'static str {
        match self {
            Split::Training => "training",
            Split::Extrapolation => "extrapolation",
        }
    }
}

/// A set of demonstrations with names, domain and split.
#[derive(Clone, Debug, PartialEq)]
pub struct Task {
    /// Short name (`phi1`, a CSV file's stem, ...).
    pub name: String,
    /// Names of the task parameters, in network input order.
    pub params: Vec<String>,
    /// Name of the time input.
    pub time: String,
    /// Names of the outputs.
    pub outputs: Vec<String>,
    /// Feature box, training box and time range.
    pub domain: Domain,
    /// Workspace bounds used by the penalty term, if any.
    pub workspace: Option<Workspace>,
    /// The demonstrations.
    pub demos: Vec<Demonstration>,
    /// Split of each demonstration, parallel to `demos`.
    pub splits: Vec<Split>,
}

/// Largest magnitude of a demonstration's number: squares and sums of squares of many of
/// them (the mean squared error) stay finite in f64.
pub const MAX_DATA_MAGNITUDE: f64 = 1e100;

impl Task {
    /// Builds a task, assigning each demonstration to the training split when its gamma lies in
    /// the domain's training box, and checking that every name follows [`crate::names`], that
    /// no name is used twice and that everything has consistent dimensions.
    /// (A task may have no training demonstration: it can still be evaluated on.)
    pub fn new(
        name: impl Into<String>,
        params: Vec<String>,
        time: impl Into<String>,
        outputs: Vec<String>,
        domain: Domain,
        workspace: Option<Workspace>,
        demos: Vec<Demonstration>,
    ) -> Result<Task> {
        let name = name.into();
        let bad = |reason: String| Error::InvalidTask {
            task: name.clone(),
            reason,
        };
        let time = time.into();
        let (n, d) = (params.len(), outputs.len());
        if d == 0 {
            return Err(bad("no outputs".into()));
        }
        let roles = params
            .iter()
            .map(|p| ("parameter", p))
            .chain([("time", &time)])
            .chain(outputs.iter().map(|o| ("output", o)));
        let mut seen: Vec<&String> = Vec::new();
        for (role, name) in roles {
            check_name(name).map_err(|p| bad(format!("{role} name: {p}")))?;
            if seen.contains(&name) {
                return Err(bad(format!("the name {} is used twice", quoted(name))));
            }
            seen.push(name);
        }
        if domain.feature_box.len() != n || domain.training_box.len() != n {
            return Err(bad(format!(
                "{n} parameters but boxes of {} and {} intervals",
                domain.feature_box.len(),
                domain.training_box.len()
            )));
        }
        if let Some(ws) = &workspace {
            if ws.min.len() != d || ws.max.len() != d {
                return Err(bad(format!(
                    "{d} outputs but workspace bounds of other length"
                )));
            }
        }
        for (i, demo) in demos.iter().enumerate() {
            if demo.gamma.len() != n
                || demo.values.len() != demo.time.len() * d
                || demo.time.len() < 2
            {
                return Err(bad(format!(
                    "demonstration {i} has {} parameters, {} time steps and {} values \
                     (expected {n} parameters, at least 2 time steps, {d} values per step)",
                    demo.gamma.len(),
                    demo.time.len(),
                    demo.values.len()
                )));
            }
            let too_large = |v: &f64| !(v.is_finite() && v.abs() <= MAX_DATA_MAGNITUDE);
            if let Some(v) = demo.gamma.iter().chain(&demo.time).find(|v| too_large(v)) {
                return Err(bad(format!(
                    "demonstration {i} has the input {v:e}: inputs must be finite and at most \
                     {MAX_DATA_MAGNITUDE:e} in magnitude"
                )));
            }
            if let Some(k) = demo.values.iter().position(too_large) {
                return Err(bad(format!(
                    "demonstration {i}, output {}: {:e} is more than {MAX_DATA_MAGNITUDE:e} in \
                     magnitude, which no finite loss can fit (its square overflows); rescale \
                     the output",
                    quoted(&outputs[k % d]),
                    demo.values[k]
                )));
            }
        }
        let splits = demos
            .iter()
            .map(|demo| {
                if domain.in_training_box(&demo.gamma) {
                    Split::Training
                } else {
                    Split::Extrapolation
                }
            })
            .collect::<Vec<_>>();
        Ok(Task {
            name,
            params,
            time,
            outputs,
            domain,
            workspace,
            demos,
            splits,
        })
    }

    /// Demonstrations of one split, with their index in `demos`.
    pub fn demos_in(&self, split: Split) -> impl Iterator<Item = (usize, &Demonstration)> {
        self.demos
            .iter()
            .enumerate()
            .filter(move |(i, _)| self.splits[*i] == split)
    }

    /// Number of demonstrations in one split.
    pub fn count(&self, split: Split) -> usize {
        self.splits.iter().filter(|&&s| s == split).count()
    }

    /// Every sample of one split as a regression row: inputs `[gamma…, t]` and the outputs
    /// (what the baselines fit).
    pub fn rows(&self, split: Split) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
        rows_of(self.demos_in(split).map(|(_, d)| d), self.outputs.len())
    }
}

/// Every sample of `demos` (each with `outputs` outputs) as a regression row: inputs
/// `[gamma…, t]` and the outputs, demonstration after demonstration.
pub fn rows_of<'a>(
    demos: impl IntoIterator<Item = &'a Demonstration>,
    outputs: usize,
) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let d = outputs;
    let (mut x, mut y) = (Vec::new(), Vec::new());
    for demo in demos {
        for (i, &t) in demo.time.iter().enumerate() {
            let mut row = demo.gamma.clone();
            row.push(t);
            x.push(row);
            y.push(demo.values[i * d..(i + 1) * d].to_vec());
        }
    }
    (x, y)
}
