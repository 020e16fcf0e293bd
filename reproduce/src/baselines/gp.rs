//! Gaussian-process regression: a squared-exponential kernel with one length-scale per input
//! (ARD) plus a noise term, hyper-parameters chosen by maximising the log marginal likelihood.
//!
//! Inputs and outputs are standardised. The outputs share one kernel: the marginal likelihood
//! is summed over them, so one factorisation per step serves every output. The data of the
//! built-in tasks hold thousands of closely spaced samples on smooth trajectories, so the
//! hyper-parameters are fitted on an evenly strided subset and the predictor conditions on a
//! larger one ([`GpConfig`]); both sizes are reported with the result.

// Index loops address several parallel row-major arrays at once; iterators would hide that.
#![allow(clippy::needless_range_loop)]

use nalgebra::{Cholesky, DMatrix, Dyn};

use eqln_core::data::Demonstration;
use eqln_core::train::Adam;
use eqln_core::{Error, Result};

use super::{pointwise, Baseline, Predictor, TrainingData};

/// How a [`Gp`] is fitted.
#[derive(Clone, Debug, PartialEq)]
pub struct GpConfig {
    /// Most samples the marginal likelihood is maximised on (evenly strided).
    pub fit_points: usize,
    /// Most samples the fitted process conditions on (evenly strided).
    pub predict_points: usize,
    /// Adam steps of the hyper-parameter ascent.
    pub iterations: usize,
    /// Adam step size on the log hyper-parameters.
    pub learning_rate: f64,
    /// Smallest noise variance, relative to the standardised outputs' unit variance: the
    /// demonstrations are noise-free, and without a floor the kernel matrix loses
    /// positive-definiteness in floating point.
    pub min_noise: f64,
}

impl Default for GpConfig {
    fn default() -> GpConfig {
        GpConfig {
            fit_points: 500,
            predict_points: 2000,
            iterations: 120,
            learning_rate: 0.05,
            min_noise: 1e-6,
        }
    }
}

/// A fitted Gaussian process, ready to predict.
#[derive(Clone, Debug)]
pub struct Gp {
    /// Standardised inputs it conditions on, `n × p` row-major.
    x: Vec<f64>,
    /// `K⁻¹ y` per output, `n × d` row-major.
    alpha: Vec<f64>,
    inputs: usize,
    outputs: usize,
    x_mean: Vec<f64>,
    x_scale: Vec<f64>,
    y_mean: Vec<f64>,
    y_scale: Vec<f64>,
    hyper: Hyper,
    log_likelihood: f64,
    fit_points: usize,
}

/// Kernel hyper-parameters in standardised units.
#[derive(Clone, Debug, PartialEq)]
pub struct Hyper {
    /// One length-scale per input.
    pub length_scales: Vec<f64>,
    /// Signal variance `σ_f²`.
    pub signal: f64,
    /// Noise variance `σ_n²`.
    pub noise: f64,
}

impl Hyper {
    fn from_log(theta: &[f64], p: usize, min_noise: f64) -> Hyper {
        Hyper {
            length_scales: theta[..p].iter().map(|v| v.exp()).collect(),
            signal: theta[p].exp(),
            noise: theta[p + 1].exp().max(min_noise),
        }
    }
}

/// Standardisation of each column of `rows`: (mean, scale), scale 1 for a constant column.
fn standardise(rows: &[Vec<f64>], width: usize) -> (Vec<f64>, Vec<f64>) {
    let n = rows.len().max(1) as f64;
    let mean: Vec<f64> = (0..width)
        .map(|j| rows.iter().map(|r| r[j]).sum::<f64>() / n)
        .collect();
    let scale = (0..width)
        .map(|j| {
            let v = rows.iter().map(|r| (r[j] - mean[j]).powi(2)).sum::<f64>() / n;
            if v > 1e-24 {
                v.sqrt()
            } else {
                1.0
            }
        })
        .collect();
    (mean, scale)
}

/// Every `ceil(n / most)`-th index.
fn strided(n: usize, most: usize) -> Vec<usize> {
    let step = n.div_ceil(most.max(1)).max(1);
    (0..n).step_by(step).collect()
}

/// `σ_f² exp(−½ Σ (aᵢ − bᵢ)² / ℓᵢ²)` with `inv_l2 = 1 / ℓ²`.
#[inline]
fn kernel(a: &[f64], b: &[f64], inv_l2: &[f64], signal: f64) -> f64 {
    let r2: f64 = a
        .iter()
        .zip(b)
        .zip(inv_l2)
        .map(|((x, y), w)| (x - y) * (x - y) * w)
        .sum();
    signal * (-0.5 * r2).exp()
}

/// The noise-free kernel matrix of the rows of `x` (`n × p`).
fn kernel_matrix(x: &[f64], n: usize, p: usize, hyper: &Hyper) -> DMatrix<f64> {
    let inv_l2: Vec<f64> = hyper.length_scales.iter().map(|l| 1.0 / (l * l)).collect();
    let mut k = DMatrix::zeros(n, n);
    for i in 0..n {
        for j in 0..=i {
            let v = kernel(
                &x[i * p..(i + 1) * p],
                &x[j * p..(j + 1) * p],
                &inv_l2,
                hyper.signal,
            );
            k[(i, j)] = v;
            k[(j, i)] = v;
        }
    }
    k
}

/// Cholesky factorisation (nalgebra's) of `k + noise·I`, adding jitter tenfold (up to 1e-4 of
/// the signal) when rounding makes the matrix indefinite. Returns it and the noise used.
fn factor(k: &DMatrix<f64>, noise: f64, signal: f64) -> Option<(Cholesky<f64, Dyn>, f64)> {
    if !k.iter().all(|v| v.is_finite()) || !noise.is_finite() {
        return None;
    }
    let mut extra = 0.0;
    loop {
        let mut a = k.clone();
        for i in 0..a.nrows() {
            a[(i, i)] += noise + extra;
        }
        if let Some(c) = Cholesky::new(a) {
            return Some((c, noise + extra));
        }
        extra = if extra == 0.0 {
            1e-10 * signal
        } else {
            extra * 10.0
        };
        if extra > 1e-4 * signal {
            return None;
        }
    }
}

/// `K⁻¹ y` for each column of `y` (`n × d` row-major), row-major again.
fn solve_columns(chol: &Cholesky<f64, Dyn>, n: usize, y: &[f64], d: usize) -> Vec<f64> {
    let alpha = chol.solve(&DMatrix::from_row_slice(n, d, y));
    (0..n)
        .flat_map(|i| (0..d).map(move |o| (i, o)))
        .map(|ij| alpha[ij])
        .collect()
}

/// Log marginal likelihood summed over the `d` outputs and its gradient with respect to
/// `[log ℓ₁ … log ℓ_p, log σ_f², log σ_n²]`; `None` if the kernel matrix cannot be factored.
fn likelihood_and_gradient(
    x: &[f64],
    y: &[f64],
    n: usize,
    p: usize,
    d: usize,
    hyper: &Hyper,
) -> Option<(f64, Vec<f64>)> {
    let kf = kernel_matrix(x, n, p, hyper);
    let (chol, noise) = factor(&kf, hyper.noise, hyper.signal)?;
    let alpha = solve_columns(&chol, n, y, d);
    let fit: f64 = alpha.iter().zip(y).map(|(a, b)| a * b).sum();
    let log_det = chol.ln_determinant();
    let value = -0.5 * fit
        - 0.5 * d as f64 * log_det
        - 0.5 * (n * d) as f64 * (2.0 * std::f64::consts::PI).ln();
    // dL/dθ = ½ tr(W ∂K/∂θ) with W = Σ_o α_o α_oᵀ − d K⁻¹.
    let inv = chol.inverse();
    let inv_l2: Vec<f64> = hyper.length_scales.iter().map(|v| 1.0 / (v * v)).collect();
    let mut grad = vec![0.0; p + 2];
    let mut trace_w = 0.0;
    for i in 0..n {
        for j in 0..=i {
            let aa: f64 = (0..d).map(|o| alpha[i * d + o] * alpha[j * d + o]).sum();
            let w = aa - d as f64 * inv[(i, j)];
            // Off-diagonal pairs appear twice in the trace.
            let m = if i == j { 1.0 } else { 2.0 };
            let wk = m * w * kf[(i, j)];
            grad[p] += 0.5 * wk;
            for k in 0..p {
                let diff = x[i * p + k] - x[j * p + k];
                grad[k] += 0.5 * wk * diff * diff * inv_l2[k];
            }
            if i == j {
                trace_w += w;
            }
        }
    }
    grad[p + 1] = 0.5 * noise * trace_w;
    Some((value, grad))
}

impl Gp {
    /// Fits the process to `inputs[i] → outputs[i]`. Deterministic: no random starts.
    pub fn fit_rows(inputs: &[Vec<f64>], outputs: &[Vec<f64>], config: &GpConfig) -> Result<Gp> {
        let bad = |reason: String| Error::InvalidConfig {
            field: "gaussian process",
            reason,
        };
        let p = inputs.first().map_or(0, Vec::len);
        let d = outputs.first().map_or(0, Vec::len);
        if inputs.is_empty() || inputs.len() != outputs.len() || d == 0 {
            return Err(bad(format!(
                "needs matching non-empty inputs and outputs (got {} and {})",
                inputs.len(),
                outputs.len()
            )));
        }
        let (x_mean, x_scale) = standardise(inputs, p);
        let (y_mean, y_scale) = standardise(outputs, d);
        let rows = |idx: &[usize]| -> (Vec<f64>, Vec<f64>) {
            let mut x = Vec::with_capacity(idx.len() * p);
            let mut y = Vec::with_capacity(idx.len() * d);
            for &i in idx {
                x.extend((0..p).map(|k| (inputs[i][k] - x_mean[k]) / x_scale[k]));
                y.extend((0..d).map(|o| (outputs[i][o] - y_mean[o]) / y_scale[o]));
            }
            (x, y)
        };
        let fit_idx = strided(inputs.len(), config.fit_points);
        let (fx, fy) = rows(&fit_idx);
        let nf = fit_idx.len();
        // Start: unit length-scales (the inputs are standardised), unit signal, 1 % noise.
        let mut theta = vec![0.0; p + 2];
        theta[p + 1] = (1e-2f64).ln();
        // The trainer's Adam, descending the negative log likelihood.
        let mut adam = Adam::new(p + 2);
        let mut best: Option<(f64, Vec<f64>)> = None;
        for _ in 0..config.iterations {
            let hyper = Hyper::from_log(&theta, p, config.min_noise);
            let Some((value, grad)) = likelihood_and_gradient(&fx, &fy, nf, p, d, &hyper) else {
                break;
            };
            if best.as_ref().is_none_or(|(b, _)| value > *b) {
                best = Some((value, theta.clone()));
            }
            let descent: Vec<f64> = grad.iter().map(|g| -g).collect();
            adam.step(&mut theta, &descent, config.learning_rate);
            // Keep the noise at its floor instead of letting log σ_n² run off.
            theta[p + 1] = theta[p + 1].max(config.min_noise.ln());
        }
        let (log_likelihood, theta) = best.ok_or_else(|| {
            bad("the kernel matrix could not be factored at the starting hyper-parameters".into())
        })?;
        let hyper = Hyper::from_log(&theta, p, config.min_noise);
        let idx = strided(inputs.len(), config.predict_points);
        let (x, y) = rows(&idx);
        let n = idx.len();
        let kf = kernel_matrix(&x, n, p, &hyper);
        let (chol, noise) = factor(&kf, hyper.noise, hyper.signal).ok_or_else(|| {
            bad(format!(
                "the kernel matrix of {n} samples is not positive definite at the fitted \
                 hyper-parameters"
            ))
        })?;
        let alpha = solve_columns(&chol, n, &y, d);
        Ok(Gp {
            x,
            alpha,
            inputs: p,
            outputs: d,
            x_mean,
            x_scale,
            y_mean,
            y_scale,
            hyper: Hyper { noise, ..hyper },
            log_likelihood,
            fit_points: nf,
        })
    }

    /// The posterior mean at `x`.
    pub fn predict(&self, x: &[f64]) -> Vec<f64> {
        let p = self.inputs;
        let d = self.outputs;
        let q: Vec<f64> = (0..p)
            .map(|k| (x[k] - self.x_mean[k]) / self.x_scale[k])
            .collect();
        let inv_l2: Vec<f64> = self
            .hyper
            .length_scales
            .iter()
            .map(|l| 1.0 / (l * l))
            .collect();
        let mut y = vec![0.0; d];
        for (i, row) in self.x.chunks_exact(p.max(1)).enumerate() {
            let k = kernel(&q, row, &inv_l2, self.hyper.signal);
            for o in 0..d {
                y[o] += k * self.alpha[i * d + o];
            }
        }
        for o in 0..d {
            y[o] = self.y_mean[o] + self.y_scale[o] * y[o];
        }
        y
    }

    /// The fitted hyper-parameters (standardised units).
    pub fn hyper(&self) -> &Hyper {
        &self.hyper
    }

    /// The log marginal likelihood reached on the fitting subset.
    pub fn log_likelihood(&self) -> f64 {
        self.log_likelihood
    }

    /// Samples the hyper-parameters were fitted on and samples the predictor conditions on.
    pub fn sizes(&self) -> (usize, usize) {
        (self.fit_points, self.x.len() / self.inputs.max(1))
    }
}

impl Predictor for Gp {
    fn predict_demo(&self, demo: &Demonstration) -> Vec<f64> {
        pointwise(demo, |row| self.predict(row))
    }
}

impl Baseline for Gp {
    type Config = GpConfig;

    fn fit(data: &TrainingData<'_>, config: &GpConfig) -> Result<Gp> {
        let (x, y) = data.rows();
        Gp::fit_rows(&x, &y, config)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn finite_difference_check(x: &[f64], y: &[f64], n: usize, p: usize, d: usize) {
        let theta = [0.3, -0.2, 0.1, (1e-2f64).ln()];
        let h = 1e-5;
        let at = |t: &[f64]| {
            likelihood_and_gradient(x, y, n, p, d, &Hyper::from_log(t, p, 0.0)).map(|r| r.0)
        };
        let grad = likelihood_and_gradient(x, y, n, p, d, &Hyper::from_log(&theta, p, 0.0))
            .map(|r| r.1)
            .unwrap_or_default();
        assert_eq!(grad.len(), p + 2);
        for k in 0..p + 2 {
            let mut up = theta;
            let mut down = theta;
            up[k] += h;
            down[k] -= h;
            let fd = (at(&up).unwrap_or(f64::NAN) - at(&down).unwrap_or(f64::NAN)) / (2.0 * h);
            assert!(
                (grad[k] - fd).abs() <= 1e-5 * (1.0 + fd.abs()),
                "dL/dθ{k} = {}, finite difference {fd}",
                grad[k]
            );
        }
    }

    #[test]
    fn gradient_matches_finite_differences() {
        let (n, p, d) = (30, 2, 2);
        let x: Vec<f64> = (0..n * p)
            .map(|i| ((i * 37 % 23) as f64) / 11.0 - 1.0)
            .collect();
        let y: Vec<f64> = (0..n)
            .flat_map(|i| {
                [
                    x[i * p].sin() + x[i * p + 1],
                    (x[i * p] * x[i * p + 1]).cos(),
                ]
            })
            .collect();
        finite_difference_check(&x, &y, n, p, d);
    }

    #[test]
    fn recovers_a_smooth_function_and_its_length_scales() {
        // y depends on the first input only: its length-scale must stay short, the second's
        // grow long.
        let inputs: Vec<Vec<f64>> = (0..200)
            .map(|i| vec![(i % 20) as f64 / 19.0 * 4.0 - 2.0, (i / 20) as f64 / 9.0])
            .collect();
        let outputs: Vec<Vec<f64>> = inputs.iter().map(|x| vec![x[0].sin()]).collect();
        let gp = Gp::fit_rows(&inputs, &outputs, &GpConfig::default());
        let gp = match gp {
            Ok(gp) => gp,
            Err(e) => panic!("fit failed: {e}"),
        };
        let ls = &gp.hyper().length_scales;
        assert!(ls[1] > 5.0 * ls[0], "length-scales {ls:?}");
        for q in [-1.7, -0.3, 0.55, 1.9] {
            let y = gp.predict(&[q, 0.37])[0];
            assert!((y - q.sin()).abs() < 1e-3, "f({q}) = {y}, want {}", q.sin());
        }
    }
}
