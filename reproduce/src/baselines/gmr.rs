//! Gaussian Mixture Regression: a Gaussian mixture fitted by EM on the joint samples
//! `[gamma, t, outputs]`, conditioned on `[gamma, t]` to predict the outputs (the regression
//! the paper's TP-GMM baseline performs; it used 30 components).

// Index loops address several parallel row-major arrays at once; iterators would hide that.
#![allow(clippy::needless_range_loop)]

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use nalgebra::{Cholesky, DMatrix, DVector, Dyn};

use eqln_core::data::Demonstration;
use eqln_core::{Error, Result};

use super::{pointwise, Baseline, Predictor, TrainingData};

/// Added to every covariance diagonal, relative to the data's variance in that dimension, so
/// that no component collapses onto a few samples.
const REGULARISATION: f64 = 1e-6;

/// Cholesky factorisation (nalgebra's) of the symmetric `d × d` row-major matrix `a`, or
/// `None` if it is not finite and positive definite.
fn factor(a: &[f64], d: usize) -> Option<Cholesky<f64, Dyn>> {
    if !a.iter().all(|v| v.is_finite()) {
        return None;
    }
    Cholesky::new(DMatrix::from_row_slice(d, d, a))
}

/// `vᵀ Σ⁻¹ v = |L⁻¹ v|²` for `Σ = L Lᵀ`.
fn mahalanobis(chol: &Cholesky<f64, Dyn>, v: &[f64]) -> f64 {
    chol.l_dirty()
        .solve_lower_triangular(&DVector::from_column_slice(v))
        .map_or(f64::INFINITY, |z| z.norm_squared())
}

/// A fitted mixture, ready to predict.
#[derive(Clone, Debug)]
pub struct Gmr {
    inputs: usize,
    weights: Vec<f64>,
    means: Vec<Vec<f64>>,
    /// Per component: Cholesky factor of the input block `Σ_xx`.
    chol_xx: Vec<Cholesky<f64, Dyn>>,
    /// Per component: `Σ_yx Σ_xx⁻¹` (outputs × inputs, row-major).
    gain: Vec<Vec<f64>>,
    /// Per component: `log(π_k) − ½ log det Σ_xx`.
    log_norm: Vec<f64>,
}

/// The joint mixture over `[inputs, outputs]` that EM refines.
struct Mixture {
    /// Per component: its weight π_k.
    weights: Vec<f64>,
    /// Per component: its mean.
    means: Vec<Vec<f64>>,
    /// Per component: its covariance (d × d, row-major).
    covs: Vec<Vec<f64>>,
    /// The dimension d of a row.
    d: usize,
}

impl Mixture {
    /// `k` components at distinct random rows (seeded), each with the data's variances
    /// shrunk by `k^(2/d)`, and equal weights.
    fn initial(rows: &[Vec<f64>], var: &[f64], k: usize, seed: u64) -> Mixture {
        let (n, d) = (rows.len(), var.len());
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut means: Vec<Vec<f64>> = Vec::with_capacity(k);
        let mut picked = Vec::new();
        while means.len() < k {
            let i = rng.random_range(0..n);
            if !picked.contains(&i) || picked.len() >= n {
                picked.push(i);
                means.push(rows[i].clone());
            }
        }
        let init_scale = 1.0 / (k as f64).powf(2.0 / d.max(1) as f64);
        let covs: Vec<Vec<f64>> = (0..k)
            .map(|_| {
                let mut c = vec![0.0; d * d];
                for j in 0..d {
                    c[j * d + j] = var[j] * init_scale;
                }
                c
            })
            .collect();
        Mixture {
            weights: vec![1.0 / k as f64; k],
            means,
            covs,
            d,
        }
    }

    /// The E step: every row's responsibilities (`resp[i * k + c]`), computed in log space.
    fn e_step(&self, rows: &[Vec<f64>], resp: &mut [f64]) {
        let (k, d) = (self.weights.len(), self.d);
        let factors: Vec<Option<(Cholesky<f64, Dyn>, f64)>> = self
            .covs
            .iter()
            .map(|c| {
                factor(c, d).map(|chol| {
                    let ld = chol.ln_determinant();
                    (chol, ld)
                })
            })
            .collect();
        for (i, r) in rows.iter().enumerate() {
            let mut best = f64::NEG_INFINITY;
            for c in 0..k {
                let lp = match &factors[c] {
                    Some((chol, ld)) => {
                        let diff: Vec<f64> =
                            r.iter().zip(&self.means[c]).map(|(a, b)| a - b).collect();
                        self.weights[c].ln() - 0.5 * ld - 0.5 * mahalanobis(chol, &diff)
                    }
                    None => f64::NEG_INFINITY,
                };
                resp[i * k + c] = lp;
                best = best.max(lp);
            }
            let mut total = 0.0;
            for c in 0..k {
                let w = (resp[i * k + c] - best).exp();
                resp[i * k + c] = w;
                total += w;
            }
            for c in 0..k {
                resp[i * k + c] /= total.max(f64::MIN_POSITIVE);
            }
        }
    }

    /// The M step: weights, means and regularised covariances from the responsibilities.
    fn m_step(&mut self, rows: &[Vec<f64>], var: &[f64], resp: &[f64]) {
        let (n, k, d) = (rows.len(), self.weights.len(), self.d);
        for c in 0..k {
            let nk: f64 = (0..n).map(|i| resp[i * k + c]).sum::<f64>().max(1e-12);
            self.weights[c] = nk / n as f64;
            let mu: Vec<f64> = (0..d)
                .map(|j| (0..n).map(|i| resp[i * k + c] * rows[i][j]).sum::<f64>() / nk)
                .collect();
            let mut cov = vec![0.0; d * d];
            for (i, r) in rows.iter().enumerate() {
                let w = resp[i * k + c];
                for a in 0..d {
                    for b in 0..=a {
                        cov[a * d + b] += w * (r[a] - mu[a]) * (r[b] - mu[b]);
                    }
                }
            }
            for a in 0..d {
                for b in 0..=a {
                    let v = cov[a * d + b] / nk;
                    cov[a * d + b] = v;
                    cov[b * d + a] = v;
                }
                cov[a * d + a] += REGULARISATION * var[a];
            }
            self.means[c] = mu;
            self.covs[c] = cov;
        }
    }

    /// The regression of the outputs on the first `dx` dimensions: per component, the
    /// factored input block, the gain and the log normaliser.
    fn conditioned(self, var: &[f64], dx: usize) -> Gmr {
        let (k, d) = (self.weights.len(), self.d);
        let covs = &self.covs;
        let mut chol_xx = Vec::with_capacity(k);
        let mut gain = Vec::with_capacity(k);
        let mut log_norm = Vec::with_capacity(k);
        let dy = d - dx;
        for c in 0..k {
            let sxx: Vec<f64> = (0..dx * dx)
                .map(|i| covs[c][(i / dx) * d + i % dx])
                .collect();
            // A collapsed block falls back to the data's own variances.
            let chol = factor(&sxx, dx)
                .or_else(|| {
                    Cholesky::new(DMatrix::from_diagonal(&DVector::from_column_slice(
                        &var[..dx],
                    )))
                })
                .unwrap_or_else(|| Cholesky::new_unchecked(DMatrix::identity(dx, dx)));
            // gain row o = Σ_yx[o] Σ_xx⁻¹ = solve(Σ_xx, Σ_xy[:, o])ᵀ
            let mut g = vec![0.0; dy * dx];
            for o in 0..dy {
                let col = DVector::from_iterator(dx, (0..dx).map(|a| covs[c][(dx + o) * d + a]));
                let x = chol.solve(&col);
                g[o * dx..(o + 1) * dx].copy_from_slice(x.as_slice());
            }
            log_norm.push(self.weights[c].max(1e-300).ln() - 0.5 * chol.ln_determinant());
            chol_xx.push(chol);
            gain.push(g);
        }
        Gmr {
            inputs: dx,
            weights: self.weights,
            means: self.means,
            chol_xx,
            gain,
            log_norm,
        }
    }
}

/// How GMR is fitted.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GmrConfig {
    /// Gaussian components.
    pub components: usize,
    /// EM steps.
    pub iterations: usize,
    /// Seed of the initial means.
    pub seed: u64,
}

/// Components of the GMR baseline: as many as the paper's TP-GMM (§4: 30).
pub const COMPONENTS: usize = super::tpgmm::PAPER_COMPONENTS;
/// EM steps of the GMR baseline (ours).
pub const ITERATIONS: usize = 100;

impl Default for GmrConfig {
    /// [`COMPONENTS`], [`ITERATIONS`], seed 0.
    fn default() -> GmrConfig {
        GmrConfig {
            components: COMPONENTS,
            iterations: ITERATIONS,
            seed: 0,
        }
    }
}

impl Gmr {
    /// Fits `config.components` Gaussians to the rows `inputs[i] ++ outputs[i]` with
    /// `config.iterations` EM steps from means at distinct random samples (seeded, so
    /// deterministic).
    pub fn fit_rows(inputs: &[Vec<f64>], outputs: &[Vec<f64>], config: &GmrConfig) -> Gmr {
        let GmrConfig {
            components,
            iterations,
            seed,
        } = *config;
        let n = inputs.len();
        let dx = inputs.first().map_or(0, Vec::len);
        let d = dx + outputs.first().map_or(0, Vec::len);
        let rows: Vec<Vec<f64>> = inputs
            .iter()
            .zip(outputs)
            .map(|(x, y)| x.iter().chain(y).copied().collect())
            .collect();
        let k = components.clamp(1, n.max(1));
        // Data variance per dimension, for the regularisation and the initial covariances.
        let mean: Vec<f64> = (0..d)
            .map(|j| rows.iter().map(|r| r[j]).sum::<f64>() / n.max(1) as f64)
            .collect();
        let var: Vec<f64> = (0..d)
            .map(|j| {
                (rows.iter().map(|r| (r[j] - mean[j]).powi(2)).sum::<f64>() / n.max(1) as f64)
                    .max(1e-12)
            })
            .collect();
        let mut mixture = Mixture::initial(&rows, &var, k, seed);
        let mut resp = vec![0.0; n * k];
        for _ in 0..iterations {
            mixture.e_step(&rows, &mut resp);
            mixture.m_step(&rows, &var, &resp);
        }
        mixture.conditioned(&var, dx)
    }

    /// `E[outputs | inputs = x]`.
    pub fn predict(&self, x: &[f64]) -> Vec<f64> {
        let dx = self.inputs;
        let k = self.weights.len();
        let dy = self.means.first().map_or(0, |m| m.len() - dx);
        let mut logs = Vec::with_capacity(k);
        for c in 0..k {
            let diff: Vec<f64> = x.iter().zip(&self.means[c]).map(|(a, b)| a - b).collect();
            logs.push(self.log_norm[c] - 0.5 * mahalanobis(&self.chol_xx[c], &diff));
        }
        let best = logs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let h: Vec<f64> = logs.iter().map(|l| (l - best).exp()).collect();
        let total: f64 = h.iter().sum::<f64>().max(f64::MIN_POSITIVE);
        let mut y = vec![0.0; dy];
        for c in 0..k {
            let diff: Vec<f64> = x.iter().zip(&self.means[c]).map(|(a, b)| a - b).collect();
            for (o, yo) in y.iter_mut().enumerate() {
                let g = &self.gain[c][o * dx..(o + 1) * dx];
                let cond =
                    self.means[c][dx + o] + g.iter().zip(&diff).map(|(a, b)| a * b).sum::<f64>();
                *yo += h[c] / total * cond;
            }
        }
        y
    }
}

impl Predictor for Gmr {
    fn predict_demo(&self, demo: &Demonstration) -> Vec<f64> {
        pointwise(demo, |row| self.predict(row))
    }
}

impl Baseline for Gmr {
    type Config = GmrConfig;

    fn fit(data: &TrainingData<'_>, config: &GmrConfig) -> Result<Gmr> {
        let (x, y) = data.rows();
        if x.is_empty() || data.outputs == 0 {
            return Err(Error::Mismatch {
                reason: "GMR needs training samples with at least one output".into(),
            });
        }
        Ok(Gmr::fit_rows(&x, &y, config))
    }
}
