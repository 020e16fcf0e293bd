//! A law's demonstrations, as a user would record them: a grid of 5–10 task parameters in the
//! training box (the middle third of the feature box), or the sparse design's fewest that span
//! it, 40 time steps each, optionally with
//! Gaussian noise of 1 % of each output's training range; and the far set, whose task
//! parameters lie up to the training box's width outside it (the rest of the feature box),
//! noise-free, on which extrapolation is scored.

use eqln_core::data::{Demonstration, Task};
use eqln_core::domain::{Domain, Workspace};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::laws::Law;

/// Time steps per demonstration.
pub const STEPS: usize = 40;

/// Noise standard deviation as a fraction of each output's range over the training set.
pub const NOISE_FRACTION: f64 = 0.01;

/// A law's data for one variant.
pub struct LawData {
    /// The training task (the user's demonstrations, with boxes and a workspace).
    pub task: Task,
    /// The far demonstrations, noise-free.
    pub far: Vec<Demonstration>,
    /// Noise standard deviation per output (zeros for the noise-free variant).
    pub sigma: Vec<f64>,
}

/// How the training demonstrations are placed in the training box.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Design {
    /// 7 levels of one parameter, 3 × 3 of two, 2 × 2 × 2 of three (5–10 demonstrations, as in
    /// the paper).
    #[default]
    Grid,
    /// The fewest a user might record: 3 levels of one parameter, the 4 corners of two, the 8
    /// of three. No hull vertex can be held out with enough left to fit, so there is no edge.
    Sparse,
}

impl Design {
    /// Whether this is the grid (what result files written before designs existed hold).
    pub fn is_grid(&self) -> bool {
        *self == Design::Grid
    }

    /// Training levels per parameter.
    fn levels(self, params: usize) -> usize {
        match (self, params) {
            (Design::Grid, 1) => 7,
            (Design::Grid, 2) => 3,
            (Design::Sparse, 1) => 3,
            _ => 2,
        }
    }
}

fn grid(boxes: &[[f64; 2]], per: usize) -> Vec<Vec<f64>> {
    let mut out = vec![Vec::new()];
    for &[lo, hi] in boxes {
        out = out
            .into_iter()
            .flat_map(|p| {
                (0..per).map(move |i| {
                    let mut q = p.clone();
                    q.push(if per == 1 {
                        0.5 * (lo + hi)
                    } else {
                        lo + (hi - lo) * i as f64 / (per - 1) as f64
                    });
                    q
                })
            })
            .collect();
    }
    out
}

fn demonstration(law: &Law, gamma: Vec<f64>) -> Demonstration {
    let [t0, t1] = law.time;
    let time: Vec<f64> = (0..STEPS)
        .map(|i| t0 + (t1 - t0) * i as f64 / (STEPS - 1) as f64)
        .collect();
    let values = time.iter().flat_map(|&t| (law.f)(&gamma, t)).collect();
    Demonstration {
        gamma,
        time,
        values,
    }
}

/// The training box: the middle third of the feature box, per parameter.
pub fn training_box(law: &Law) -> Vec<[f64; 2]> {
    let [lo, hi] = law.feature_box;
    let w = (hi - lo) / 3.0;
    vec![[lo + w, hi - w]; law.params]
}

/// The law's data in `design`; `noisy` adds the noise with a seed derived from the law's name.
pub fn law_data(law: &Law, noisy: bool, design: Design) -> anyhow::Result<LawData> {
    let train_box = training_box(law);
    let feature_box = vec![law.feature_box; law.params];
    let mut demos: Vec<Demonstration> = grid(&train_box, design.levels(law.params))
        .into_iter()
        .map(|g| demonstration(law, g))
        .collect();
    // Far set: a 4-level grid over the feature box, outside the training box.
    let inside = |g: &[f64]| {
        g.iter()
            .zip(&train_box)
            .all(|(v, [lo, hi])| *v >= lo - 1e-12 && *v <= hi + 1e-12)
    };
    let far: Vec<Demonstration> = grid(&feature_box, 4)
        .into_iter()
        .filter(|g| !inside(g))
        .map(|g| demonstration(law, g))
        .collect();
    let d = law.outputs;
    let range = |k: usize| {
        let vals = demos
            .iter()
            .flat_map(|m| m.values.iter().skip(k).step_by(d));
        let (lo, hi) = vals.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
        (lo, hi)
    };
    let ranges: Vec<(f64, f64)> = (0..d).map(range).collect();
    let sigma: Vec<f64> = ranges
        .iter()
        .map(|(lo, hi)| {
            if noisy {
                NOISE_FRACTION * (hi - lo)
            } else {
                0.0
            }
        })
        .collect();
    if noisy {
        let mut rng = ChaCha8Rng::seed_from_u64(crate::laws::name_seed(law.name));
        for demo in &mut demos {
            for (i, v) in demo.values.iter_mut().enumerate() {
                // Box–Muller.
                let u1: f64 = 1.0 - rng.random::<f64>();
                let u2: f64 = rng.random::<f64>();
                *v += sigma[i % d] * (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos();
            }
        }
    }
    // The workspace a user would give: the training outputs' range, widened by its width on
    // each side (the search itself does not use it).
    let workspace = Workspace {
        min: ranges
            .iter()
            .map(|(lo, hi)| lo - (hi - lo).max(1e-3))
            .collect(),
        max: ranges
            .iter()
            .map(|(lo, hi)| hi + (hi - lo).max(1e-3))
            .collect(),
    };
    let names = |prefix: &str, n: usize| -> Vec<String> {
        (0..n).map(|i| format!("{prefix}{}", i + 1)).collect()
    };
    let task = Task::new(
        law.name,
        names("g", law.params),
        "t",
        names("y", d),
        Domain {
            feature_box,
            training_box: train_box,
            time: law.time,
        },
        Some(workspace),
        demos,
    )?;
    Ok(LawData { task, far, sigma })
}

/// Mean over outputs of the far MSE divided by the variance of that output over the far set
/// (a constant output's variance counts as 1e-300, so any error shows).
pub fn relative_far_mse(
    far: &[Demonstration],
    outputs: usize,
    predict: &dyn Fn(&[f64], f64) -> Vec<f64>,
) -> (f64, f64) {
    let mut sq = vec![0.0; outputs];
    let mut sum = vec![0.0; outputs];
    let mut sum2 = vec![0.0; outputs];
    let mut n = 0usize;
    for demo in far {
        for (i, &t) in demo.time.iter().enumerate() {
            let y = predict(&demo.gamma, t);
            for k in 0..outputs {
                let want = demo.values[i * outputs + k];
                let e = y.get(k).copied().unwrap_or(f64::NAN) - want;
                sq[k] += e * e;
                sum[k] += want;
                sum2[k] += want * want;
            }
            n += 1;
        }
    }
    let n = n.max(1) as f64;
    let mse = sq.iter().sum::<f64>() / (n * outputs as f64);
    let rel = (0..outputs)
        .map(|k| {
            let var = (sum2[k] / n - (sum[k] / n).powi(2)).max(1e-300);
            sq[k] / n / var
        })
        .sum::<f64>()
        / outputs as f64;
    // NaN (a model that fails) is the worst there is.
    let worst = |v: f64| if v.is_nan() { f64::INFINITY } else { v };
    (worst(mse), worst(rel))
}

#[cfg(test)]
mod tests {
    use super::*;
    use eqln_core::data::Split;
    use eqln_core::search::edge::{edge_split, vertex_folds};

    #[test]
    fn the_grid_has_an_edge_and_the_sparse_design_holds_its_vertices_out_in_turn() {
        for law in crate::laws::all() {
            let grid = law_data(&law, false, Design::Grid).unwrap().task;
            let sparse = law_data(&law, true, Design::Sparse).unwrap().task;
            let count = |t: &Task| t.demos_in(Split::Training).count();
            assert_eq!(count(&sparse), [3, 4, 8][law.params - 1], "{}", law.name);
            // Every γ a vertex, but the middle of three on a line.
            let folds = vertex_folds(&sparse).len();
            assert_eq!(folds, [2, 4, 8][law.params - 1], "{}", law.name);
            assert!(edge_split(&sparse).is_none(), "{}", law.name);
            // The grid: an edge wherever two levels per parameter leave inner γ.
            assert_eq!(edge_split(&grid).is_some(), law.params < 3, "{}", law.name);
        }
    }
}
