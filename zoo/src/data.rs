//! A law's demonstrations, as a user would record them: a grid of 5–10 task parameters in the
//! training box (the middle third of the feature box), 40 time steps each, optionally with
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

/// Training levels per parameter: 7 for one parameter, 3×3 for two, 2×2×2 for three.
fn levels(params: usize) -> usize {
    match params {
        1 => 7,
        2 => 3,
        _ => 2,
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

/// The law's data; `noisy` adds the noise with a seed derived from the law's name.
pub fn law_data(law: &Law, noisy: bool) -> anyhow::Result<LawData> {
    let train_box = training_box(law);
    let feature_box = vec![law.feature_box; law.params];
    let mut demos: Vec<Demonstration> = grid(&train_box, levels(law.params))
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
