//! Constant polishing: Levenberg–Marquardt on the free (non-pruned) parameters of a network,
//! minimising the squared error over samples, to convergence.
//!
//! Adam with a decaying rate leaves a pruned network near, not at, the optimum of its
//! structure. On noise-free data a structure that can state the law then fits to round-off,
//! while a near miss stalls orders of magnitude above it, so polishing both finishes the fit
//! and sharpens selection (SPEC §3).
//!
//! The Jacobian rows come from the network's own backward pass, one sample at a time; the
//! normal equations `(JᵀJ + λ·D) δ = −Jᵀr` (Marquardt's scaling `D = diag(JᵀJ)`) are solved by
//! nalgebra's Cholesky factorisation, and λ follows Nielsen's update. Parameters outside the
//! mask never move, so pruned weights stay exactly zero. Polishing stops at the iteration
//! limit, at round-off, when a step gains less than the relative tolerance, or when 50
//! iterations together gain less than 1 %.

use nalgebra::{DMatrix, DVector};

use crate::data::Samples;
use crate::evaluate::mse;
use crate::network::{BatchWorkspace, Network};

/// When polishing stops.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PolishConfig {
    /// Most Levenberg–Marquardt iterations (accepted or rejected steps).
    pub max_iterations: usize,
    /// Stop when an accepted step lowers the squared error by less than this fraction.
    pub relative_tolerance: f64,
}

impl PolishConfig {
    /// At most `max_iterations` iterations, the default tolerance otherwise.
    pub fn with_iterations(max_iterations: usize) -> PolishConfig {
        PolishConfig {
            max_iterations,
            ..PolishConfig::default()
        }
    }
}

impl Default for PolishConfig {
    fn default() -> PolishConfig {
        PolishConfig {
            max_iterations: 200,
            relative_tolerance: 1e-10,
        }
    }
}

/// A polished network and how polishing went.
#[derive(Clone, Debug)]
pub struct Polished {
    /// The network with its free parameters optimised (never worse than the input).
    pub network: Network,
    /// MSE over the samples (every output) before polishing.
    pub mse_before: f64,
    /// MSE over the samples after polishing.
    pub mse: f64,
    /// Iterations run.
    pub iterations: usize,
}

/// The free parameters of `net`: those not exactly zero.
pub fn nonzero_mask(net: &Network) -> Vec<bool> {
    net.params().iter().map(|&p| p != 0.0).collect()
}

/// The best of `trials` (each a network and its free parameters), every one polished on
/// `samples` and then scored by `score`: that score and the network. Scores below `floor`
/// count as the floor, and the first of equal scores wins, so that the result does not depend
/// on the thread count. `None` if no trial has a finite score.
pub(crate) fn best_polished(
    trials: Vec<(Network, Vec<bool>)>,
    samples: &Samples,
    config: &PolishConfig,
    score: &(dyn Fn(&Network) -> f64 + Sync),
    floor: f64,
) -> Option<(f64, Network)> {
    use rayon::prelude::*;
    let scored: Vec<(f64, Network)> = trials
        .into_par_iter()
        .map(|(trial, mask)| {
            let p = polish(&trial, &mask, samples, config);
            (score(&p.network), p.network)
        })
        .collect();
    scored
        .into_iter()
        .filter(|(s, _)| s.is_finite())
        .min_by(|a, b| a.0.max(floor).total_cmp(&b.0.max(floor)))
}

/// Squared error of `net` over `samples` (sum over samples and outputs).
fn sse(net: &Network, samples: &Samples, ws: &mut BatchWorkspace) -> f64 {
    let pred = crate::train::predict(net, samples, ws);
    pred.iter()
        .zip(&samples.y)
        .map(|(p, y)| (p - y) * (p - y))
        .sum()
}

/// Iterations over which polishing must gain [`STALL_GAIN`] of the squared error to go on.
const STALL_WINDOW: usize = 50;
/// Smallest relative gain over [`STALL_WINDOW`] iterations.
const STALL_GAIN: f64 = 0.01;

/// Jacobian rows gathered before each `JᵀJ` update (one matrix product per block).
const BLOCK: usize = 128;

/// `JᵀJ`, `Jᵀr` and `Σ r²` over every sample and output, for the free parameters `free`.
fn normal_equations(
    net: &Network,
    samples: &Samples,
    free: &[usize],
    ws: &mut BatchWorkspace,
    grad: &mut [f64],
) -> (DMatrix<f64>, DVector<f64>, f64) {
    let p = free.len();
    let (k, d) = (samples.inputs, samples.outputs);
    let mut jtj = DMatrix::<f64>::zeros(p, p);
    let mut jtr = DVector::<f64>::zeros(p);
    let mut cost = 0.0;
    // One column per Jacobian row, so that the update is a plain product (matrixmultiply).
    let mut block = DMatrix::<f64>::zeros(p, BLOCK);
    let mut res = DVector::<f64>::zeros(BLOCK);
    let mut filled = 0;
    let mut unit = vec![0.0; d];
    let flush = |block: &DMatrix<f64>,
                 res: &DVector<f64>,
                 rows: usize,
                 jtj: &mut DMatrix<f64>,
                 jtr: &mut DVector<f64>| {
        let b = block.columns(0, rows);
        let bt = b.transpose();
        jtj.gemm(1.0, &b, &bt, 1.0);
        jtr.gemv(1.0, &b, &res.rows(0, rows), 1.0);
    };
    for s in 0..samples.len() {
        let x = &samples.x[s * k..(s + 1) * k];
        let out = net.forward_batch(x, 1, ws).to_vec();
        for o in 0..d {
            let r = out[o] - samples.y[s * d + o];
            cost += r * r;
            grad.fill(0.0);
            unit.fill(0.0);
            unit[o] = 1.0;
            net.backward_batch(x, 1, ws, &unit, grad);
            for (c, &i) in free.iter().enumerate() {
                block[(c, filled)] = grad[i];
            }
            res[filled] = r;
            filled += 1;
            if filled == BLOCK {
                flush(&block, &res, filled, &mut jtj, &mut jtr);
                filled = 0;
            }
        }
    }
    if filled > 0 {
        flush(&block, &res, filled, &mut jtj, &mut jtr);
    }
    (jtj, jtr, cost)
}

/// Polishes the parameters of `net` where `mask` is true on `samples`.
///
/// Deterministic; never returns a network with a larger error than it was given.
pub fn polish(net: &Network, mask: &[bool], samples: &Samples, config: &PolishConfig) -> Polished {
    let mut ws = BatchWorkspace::new(net, 256);
    let n_values = (samples.len() * samples.outputs).max(1) as f64;
    let mut best = net.clone();
    let mut cost = sse(&best, samples, &mut ws);
    let mse_before = cost / n_values;
    let free: Vec<usize> = (0..mask.len()).filter(|&i| mask[i]).collect();
    if free.is_empty() || samples.is_empty() || !cost.is_finite() {
        return Polished {
            network: best,
            mse_before,
            mse: mse_before,
            iterations: 0,
        };
    }
    // Squared error below which the fit is round-off: relative RMS error 1e-16 of the data.
    let scale: f64 = samples
        .y
        .iter()
        .map(|y| y * y)
        .sum::<f64>()
        .max(f64::MIN_POSITIVE);
    let floor = 1e-32 * scale;
    let mut single = BatchWorkspace::new(net, 1);
    let mut grad = vec![0.0; net.params().len()];
    let (mut jtj, mut jtr, _) = normal_equations(&best, samples, &free, &mut single, &mut grad);
    let max_diag = (0..free.len()).map(|i| jtj[(i, i)]).fold(0.0, f64::max);
    let mut lambda = 1e-3;
    let mut nu = 2.0;
    let mut iterations = 0;
    let mut trial = best.clone();
    // Stalled: less than STALL_GAIN gained over the last STALL_WINDOW iterations (a local
    // minimum or a plateau; a structure that states the law gains orders of magnitude).
    let mut window_start = cost;
    while iterations < config.max_iterations && cost > floor {
        iterations += 1;
        if iterations % STALL_WINDOW == 0 {
            if cost > window_start * (1.0 - STALL_GAIN) {
                break;
            }
            window_start = cost;
        }
        let p = free.len();
        let mut a = jtj.clone();
        for i in 0..p {
            // Marquardt's scaling, floored so that a parameter without gradient still damps.
            let di = jtj[(i, i)].max(1e-12 * max_diag).max(1e-300);
            a[(i, i)] += lambda * di;
        }
        let Some(chol) = a.cholesky() else {
            lambda *= nu;
            nu *= 2.0;
            continue;
        };
        let delta = chol.solve(&(-&jtr));
        trial.params_mut().copy_from_slice(best.params());
        for (&i, &d) in free.iter().zip(delta.iter()) {
            trial.params_mut()[i] += d;
        }
        if trial.params().iter().any(|v| !v.is_finite()) {
            lambda *= nu;
            nu *= 2.0;
            continue;
        }
        let new_cost = sse(&trial, samples, &mut ws);
        // Predicted decrease of the linearised model: −2δᵀJᵀr − δᵀJᵀJδ.
        let predicted = -(2.0 * delta.dot(&jtr) + delta.dot(&(&jtj * &delta)));
        if new_cost.is_finite() && new_cost < cost {
            let rho = if predicted > 0.0 {
                (cost - new_cost) / predicted
            } else {
                1.0
            };
            lambda *= (1.0 - (2.0 * rho - 1.0).powi(3)).max(1.0 / 3.0);
            nu = 2.0;
            let improvement = (cost - new_cost) / cost;
            std::mem::swap(&mut best, &mut trial);
            cost = new_cost;
            if improvement < config.relative_tolerance {
                break;
            }
            (jtj, jtr, _) = normal_equations(&best, samples, &free, &mut single, &mut grad);
        } else {
            lambda *= nu;
            nu *= 2.0;
            if lambda > 1e16 {
                break;
            }
        }
    }
    let pred = crate::train::predict(&best, samples, &mut ws);
    Polished {
        mse: mse(&pred, &samples.y),
        network: best,
        mse_before,
        iterations,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::network::Architecture;
    use crate::units::UnitCounts;
    use crate::units::UnitKind;

    /// y = 0.3 + 0.7·sin(1.3·g − 0.4·t) + 0.25·(g + 0.5)·(t − 1), as a one-layer network.
    fn law() -> Network {
        let arch = Architecture {
            inputs: 2,
            hidden: vec![UnitCounts::of(&[UnitKind::Sin, UnitKind::Mul])],
            outputs: 1,
        };
        // Rows: sin, mul a, mul b (columns g, t); biases; output weights, bias.
        let params = vec![
            1.3, -0.4, 1.0, 0.0, 0.0, 1.0, // weights
            0.0, 0.5, -1.0, // biases
            0.7, 0.25, // output weights
            0.3,  // output bias
        ];
        Network::from_params(arch, params).expect("shape")
    }

    fn samples(net: &Network) -> Samples {
        let mut s = Samples::empty(2, 1);
        for i in 0..12 {
            for j in 0..40 {
                let (g, t) = (0.2 + 0.1 * i as f64, 0.05 * j as f64);
                s.x.extend([g, t]);
                s.y.extend(net.forward(&[g, t]));
            }
        }
        s
    }

    #[test]
    fn a_perturbed_right_structure_polishes_to_round_off() {
        let truth = law();
        let data = samples(&truth);
        let mut start = truth.clone();
        for (i, p) in start.params_mut().iter_mut().enumerate() {
            if *p != 0.0 {
                *p *= 1.0 + 0.05 * if i % 2 == 0 { 1.0 } else { -1.0 };
            }
        }
        let mask = nonzero_mask(&start);
        let out = polish(&start, &mask, &data, &PolishConfig::default());
        assert!(
            out.mse_before > 1e-5,
            "the perturbation matters: {}",
            out.mse_before
        );
        assert!(out.mse < 1e-24, "MSE after polishing {:e}", out.mse);
        // The product's factors may trade a scale, so compare the function, far outside the
        // samples too.
        for &(g, t) in &[(0.5, 1.0), (3.0, -2.0), (-4.0, 6.0)] {
            let (a, b) = (out.network.forward(&[g, t])[0], truth.forward(&[g, t])[0]);
            assert!(
                (a - b).abs() < 1e-9 * b.abs().max(1.0),
                "{a} vs {b} at ({g}, {t})"
            );
        }
        // Pruned parameters stay exactly zero.
        for (p, m) in out.network.params().iter().zip(&mask) {
            if !m {
                assert_eq!(*p, 0.0);
            }
        }
    }

    #[test]
    fn a_wrong_structure_stalls_and_is_never_made_worse() {
        let truth = law();
        let data = samples(&truth);
        let mut wrong = truth.clone();
        // Remove the product's t: the structure cannot state the law any more.
        wrong.params_mut()[5] = 0.0;
        let mask = nonzero_mask(&wrong);
        let out = polish(&wrong, &mask, &data, &PolishConfig::default());
        assert!(out.mse <= out.mse_before);
        assert!(
            out.mse > 1e-8,
            "a near miss cannot fit to round-off: {:e}",
            out.mse
        );
    }
}
