//! Task-parameterized Gaussian mixture model (Calinon, "A tutorial on task-parameterized
//! movement learning and retrieval", 2016), the paper's first rival (§4).
//!
//! Each demonstration comes with the origins of its reference frames (translations: the paper
//! gives TP-GMM the frames' positions, [`eqln_core::data::FramePoint`]). The samples `[t, ξ(t)]` are
//! seen from every frame, `[t, ξ(t) − o_j]`, and one mixture is fitted by EM with, per
//! component, a mean and a covariance in each frame; a sample's likelihood under a component is
//! the product over frames. A new motion is retrieved for new frame origins by moving each
//! frame's Gaussian to the world, multiplying the frames' Gaussians per component, and
//! conditioning the product mixture on time (Gaussian mixture regression).

use nalgebra::{Cholesky, DMatrix, DVector, Dyn};

use eqln_core::data::frames::{origins, FramePoint};
use eqln_core::data::Demonstration;
use eqln_core::{Error, Result};

use super::{Baseline, Predictor, TrainingData};

/// The paper's number of components (§4: "For TP-GMM we used 30 Gaussian components").
pub const PAPER_COMPONENTS: usize = 30;
/// Most EM steps (ours); EM stops earlier once the mean log-likelihood gains less than
/// [`EM_TOLERANCE`] per step.
pub const EM_ITERATIONS: usize = 200;
/// See [`EM_ITERATIONS`].
pub const EM_TOLERANCE: f64 = 1e-10;
/// Added to every covariance diagonal, relative to the data's variance in that dimension and
/// frame, so that no component collapses where all demonstrations coincide in a frame (at its
/// origin).
const REGULARISATION: f64 = 1e-6;

/// One training demonstration with the origins of its frames (one vector of outputs' length
/// per frame, the same frames in the same order for every demonstration).
#[derive(Clone, Debug)]
pub struct FramedDemonstration<'a> {
    /// The demonstration.
    pub demo: &'a Demonstration,
    /// Origins of its frames.
    pub origins: Vec<Vec<f64>>,
}

impl<'a> FramedDemonstration<'a> {
    /// `demo` with the origins of the frames at `points` (of its `outputs` outputs), or `None`
    /// if a point is undefined in it.
    pub fn new(demo: &'a Demonstration, points: &[FramePoint], outputs: usize) -> Option<Self> {
        origins(points, demo, outputs).map(|origins| FramedDemonstration { demo, origins })
    }
}

/// How TP-GMM is fitted.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TpGmmConfig {
    /// Gaussian components.
    pub components: usize,
    /// Most EM steps.
    pub iterations: usize,
}

impl Default for TpGmmConfig {
    fn default() -> TpGmmConfig {
        TpGmmConfig {
            components: PAPER_COMPONENTS,
            iterations: EM_ITERATIONS,
        }
    }
}

/// A fitted TP-GMM.
#[derive(Clone, Debug)]
pub struct TpGmm {
    outputs: usize,
    weights: Vec<f64>,
    /// `[component][frame]`: mean of `[t, ξ − o_frame]`.
    means: Vec<Vec<DVector<f64>>>,
    /// `[component][frame]`: covariance of `[t, ξ − o_frame]`.
    covariances: Vec<Vec<DMatrix<f64>>>,
    /// EM steps taken.
    iterations: usize,
}

/// A Gaussian's log-density pieces: its Cholesky factor and log-determinant.
struct Factor {
    chol: Cholesky<f64, Dyn>,
    log_det: f64,
}

fn factor(cov: &DMatrix<f64>) -> Option<Factor> {
    if !cov.iter().all(|v| v.is_finite()) {
        return None;
    }
    Cholesky::new(cov.clone()).map(|chol| Factor {
        log_det: chol.ln_determinant(),
        chol,
    })
}

/// `log N(x; μ, Σ)` up to the `−d/2 log 2π` every component shares.
fn log_density(f: &Factor, x: &DVector<f64>, mean: &DVector<f64>) -> f64 {
    let diff = x - mean;
    f.chol
        .l_dirty()
        .solve_lower_triangular(&diff)
        .map_or(f64::NEG_INFINITY, |z| -0.5 * (f.log_det + z.norm_squared()))
}

impl TpGmm {
    /// Fits the mixture to `demos` by EM, from components that split the time range into
    /// equal parts (the usual time-based start, deterministic).
    pub fn fit_framed(
        demos: &[FramedDemonstration],
        outputs: usize,
        config: TpGmmConfig,
    ) -> Result<TpGmm> {
        let bad = |reason: String| Error::Mismatch { reason };
        let frames = demos.first().map_or(0, |d| d.origins.len());
        if demos.is_empty() || frames == 0 || outputs == 0 || config.components == 0 {
            return Err(bad(
                "TP-GMM needs demonstrations, at least one frame, one output and one component"
                    .into(),
            ));
        }
        for (i, d) in demos.iter().enumerate() {
            if d.origins.len() != frames || d.origins.iter().any(|o| o.len() != outputs) {
                return Err(bad(format!(
                    "demonstration {i}: {} frames of {:?} values, expected {frames} of {outputs}",
                    d.origins.len(),
                    d.origins.iter().map(Vec::len).collect::<Vec<_>>()
                )));
            }
            if d.demo.values.len() != d.demo.len() * outputs {
                return Err(bad(format!(
                    "demonstration {i}: {} values for {} samples of {outputs} outputs",
                    d.demo.values.len(),
                    d.demo.len()
                )));
            }
        }
        // Every sample seen from every frame: data[frame][sample] = [t, ξ − o].
        let dim = outputs + 1;
        let mut data: Vec<Vec<DVector<f64>>> = vec![Vec::new(); frames];
        for d in demos {
            for (i, &t) in d.demo.time.iter().enumerate() {
                let xi = d.demo.value(i, outputs);
                for (j, origin) in d.origins.iter().enumerate() {
                    data[j].push(DVector::from_iterator(
                        dim,
                        std::iter::once(t).chain(xi.iter().zip(origin).map(|(x, o)| x - o)),
                    ));
                }
            }
        }
        let n = data[0].len();
        if n == 0
            || data
                .iter()
                .flatten()
                .any(|x| !x.iter().all(|v| v.is_finite()))
        {
            return Err(bad("TP-GMM needs finite samples".into()));
        }
        let k = config.components.min(n);
        let ridge: Vec<DMatrix<f64>> = data
            .iter()
            .map(|rows| {
                let mean = rows.iter().fold(DVector::zeros(dim), |a, x| a + x) / n as f64;
                let var = rows.iter().fold(DVector::zeros(dim), |a, x| {
                    a + (x - &mean).component_mul(&(x - &mean))
                }) / n as f64;
                DMatrix::from_diagonal(&var.map(|v| REGULARISATION * v.max(1e-12)))
            })
            .collect();
        // Time-based start: responsibilities 1 for the component whose time slice holds the
        // sample.
        let (t_min, t_max) = data[0]
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
                (lo.min(x[0]), hi.max(x[0]))
            });
        let width = (t_max - t_min).max(f64::MIN_POSITIVE);
        let mut resp = vec![0.0; n * k];
        for (i, x) in data[0].iter().enumerate() {
            let c = (((x[0] - t_min) / width * k as f64) as usize).min(k - 1);
            resp[i * k + c] = 1.0;
        }
        let mut model = TpGmm {
            outputs,
            weights: vec![1.0 / k as f64; k],
            means: vec![vec![DVector::zeros(dim); frames]; k],
            covariances: vec![vec![DMatrix::identity(dim, dim); frames]; k],
            iterations: 0,
        };
        model.maximise(&data, &resp, &ridge);
        let mut last = f64::NEG_INFINITY;
        for step in 0..config.iterations {
            let ll = model.expect(&data, &mut resp);
            model.maximise(&data, &resp, &ridge);
            model.iterations = step + 1;
            if (ll - last).abs() < EM_TOLERANCE * ll.abs().max(1.0) {
                break;
            }
            last = ll;
        }
        Ok(model)
    }

    /// E step: responsibilities of every component for every sample; returns the mean
    /// log-likelihood (up to a constant).
    fn expect(&self, data: &[Vec<DVector<f64>>], resp: &mut [f64]) -> f64 {
        let k = self.weights.len();
        let factors: Vec<Vec<Option<Factor>>> = self
            .covariances
            .iter()
            .map(|per_frame| per_frame.iter().map(factor).collect())
            .collect();
        let n = data[0].len();
        let mut total_ll = 0.0;
        let mut logs = vec![0.0; k];
        for i in 0..n {
            for c in 0..k {
                let mut lp = self.weights[c].max(1e-300).ln();
                for (j, rows) in data.iter().enumerate() {
                    lp += match &factors[c][j] {
                        Some(f) => log_density(f, &rows[i], &self.means[c][j]),
                        None => f64::NEG_INFINITY,
                    };
                }
                logs[c] = lp;
            }
            let best = logs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let sum: f64 = logs.iter().map(|l| (l - best).exp()).sum();
            total_ll += best + sum.ln();
            for c in 0..k {
                resp[i * k + c] = (logs[c] - best).exp() / sum.max(f64::MIN_POSITIVE);
            }
        }
        total_ll / n as f64
    }

    /// M step: weights, and per frame the weighted means and covariances.
    fn maximise(&mut self, data: &[Vec<DVector<f64>>], resp: &[f64], ridge: &[DMatrix<f64>]) {
        let k = self.weights.len();
        let n = data[0].len();
        let dim = self.outputs + 1;
        for c in 0..k {
            let nk: f64 = (0..n).map(|i| resp[i * k + c]).sum::<f64>();
            self.weights[c] = nk / n as f64;
            let nk = nk.max(1e-300);
            for (j, rows) in data.iter().enumerate() {
                let mean = rows
                    .iter()
                    .enumerate()
                    .fold(DVector::zeros(dim), |a, (i, x)| a + x * resp[i * k + c])
                    / nk;
                let mut cov = DMatrix::zeros(dim, dim);
                for (i, x) in rows.iter().enumerate() {
                    let d = x - &mean;
                    cov.ger(resp[i * k + c], &d, &d, 1.0);
                }
                self.covariances[c][j] = cov / nk + &ridge[j];
                self.means[c][j] = mean;
            }
        }
    }

    /// EM steps the fit took.
    pub fn iterations(&self) -> usize {
        self.iterations
    }

    /// The motion for the frames at `points` read from `demo` (as the paper gives TP-GMM the
    /// frames of the demonstrations it reproduces), sampled at `demo`'s times.
    pub fn reproduce_demo(&self, points: &[FramePoint], demo: &Demonstration) -> Option<Vec<f64>> {
        let o = origins(points, demo, self.outputs)?;
        self.reproduce(&o, &demo.time)
    }

    /// The motion for frames at `origins` (as in training: one per frame, outputs' length),
    /// sampled at `time`, flattened `[sample][output]`. `None` if `origins` does not match the
    /// frames the model was fitted with.
    pub fn reproduce(&self, origins: &[Vec<f64>], time: &[f64]) -> Option<Vec<f64>> {
        let dy = self.outputs;
        let frames = self.means.first().map_or(0, Vec::len);
        if origins.len() != frames || origins.iter().any(|o| o.len() != dy) {
            return None;
        }
        // Per component, the product over frames of the frame's Gaussian moved to the world.
        let mut product = Vec::with_capacity(self.weights.len());
        for (means, covs) in self.means.iter().zip(&self.covariances) {
            let mut precision = DMatrix::<f64>::zeros(dy + 1, dy + 1);
            let mut info = DVector::<f64>::zeros(dy + 1);
            for ((mean, cov), origin) in means.iter().zip(covs).zip(origins) {
                let inv = Cholesky::new(cov.clone())?.inverse();
                let mut world = mean.clone();
                for (w, o) in world.iter_mut().skip(1).zip(origin) {
                    *w += o;
                }
                info += &inv * world;
                precision += inv;
            }
            let chol = Cholesky::new(precision)?;
            let cov = chol.inverse();
            let mean = chol.solve(&info);
            product.push((mean, cov));
        }
        // Gaussian mixture regression on time.
        let mut out = Vec::with_capacity(time.len() * dy);
        let mut logs = vec![0.0; product.len()];
        for &t in time {
            for (c, (mean, cov)) in product.iter().enumerate() {
                let var = cov[(0, 0)].max(f64::MIN_POSITIVE);
                logs[c] = self.weights[c].max(1e-300).ln()
                    - 0.5 * var.ln()
                    - 0.5 * (t - mean[0]).powi(2) / var;
            }
            let best = logs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let h: Vec<f64> = logs.iter().map(|l| (l - best).exp()).collect();
            let total: f64 = h.iter().sum::<f64>().max(f64::MIN_POSITIVE);
            let mut y = vec![0.0; dy];
            for ((mean, cov), hc) in product.iter().zip(&h) {
                let dt = (t - mean[0]) / cov[(0, 0)].max(f64::MIN_POSITIVE);
                for (o, yo) in y.iter_mut().enumerate() {
                    *yo += hc / total * (mean[o + 1] + cov[(o + 1, 0)] * dt);
                }
            }
            out.extend(y);
        }
        Some(out)
    }
}

/// TP-GMM as a rival: the frames it reads from every demonstration, and the mixture fitted in
/// them.
#[derive(Clone, Debug)]
pub struct FramedTpGmm {
    /// Where its frames are in a demonstration.
    pub frames: Vec<FramePoint>,
    /// The mixture.
    pub model: TpGmm,
}

/// How [`FramedTpGmm`] is fitted: its frames (TP-GMM's own input, besides the demonstrations)
/// and the mixture's configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct FramedConfig {
    /// Where the frames are in each demonstration.
    pub frames: Vec<FramePoint>,
    /// The mixture.
    pub mixture: TpGmmConfig,
}

impl Predictor for FramedTpGmm {
    /// The motion for the frames read from `demo`, as the paper gives TP-GMM the frames of the
    /// demonstrations it reproduces.
    fn predict_demo(&self, demo: &Demonstration) -> Vec<f64> {
        self.model
            .reproduce_demo(&self.frames, demo)
            .unwrap_or_else(|| vec![f64::NAN; demo.len() * self.model.outputs])
    }
}

impl Baseline for FramedTpGmm {
    type Config = FramedConfig;

    /// Fits on the demonstrations whose frames are all defined.
    fn fit(data: &TrainingData<'_>, config: &FramedConfig) -> Result<FramedTpGmm> {
        let framed: Vec<FramedDemonstration> = data
            .demos
            .iter()
            .filter_map(|demo| FramedDemonstration::new(demo, &config.frames, data.outputs))
            .collect();
        Ok(FramedTpGmm {
            model: TpGmm::fit_framed(&framed, data.outputs, config.mixture)?,
            frames: config.frames.clone(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A curved 3-D motion.
    fn motion(t: f64) -> [f64; 3] {
        [
            0.3 * t,
            0.1 * (3.0 * t).sin(),
            0.2 * (std::f64::consts::PI * t).sin(),
        ]
    }

    fn translated(offset: [f64; 3]) -> Demonstration {
        let time: Vec<f64> = (0..100).map(|i| i as f64 / 99.0).collect();
        let values = time
            .iter()
            .flat_map(|&t| {
                let m = motion(t);
                [m[0] + offset[0], m[1] + offset[1], m[2] + offset[2]]
            })
            .collect();
        Demonstration {
            gamma: vec![],
            time,
            values,
        }
    }

    /// Begin and end frames of a demonstration.
    fn framed(demo: &Demonstration) -> FramedDemonstration<'_> {
        let last = demo.len() - 1;
        FramedDemonstration {
            demo,
            origins: vec![demo.value(0, 3).to_vec(), demo.value(last, 3).to_vec()],
        }
    }

    #[test]
    fn a_translated_motion_is_reproduced_for_a_new_translation() {
        let offsets = [
            [0.0, 0.0, 0.0],
            [0.1, -0.2, 0.05],
            [-0.15, 0.1, 0.2],
            [0.2, 0.2, -0.1],
        ];
        let demos: Vec<Demonstration> = offsets.iter().map(|&o| translated(o)).collect();
        let framed_demos: Vec<FramedDemonstration> = demos.iter().map(framed).collect();
        let config = TpGmmConfig {
            components: 10,
            iterations: 100,
        };
        let model = TpGmm::fit_framed(&framed_demos, 3, config).expect("fits");
        let new = translated([0.5, -0.7, 0.9]);
        let new_frames = framed(&new).origins;
        let got = model
            .reproduce(&new_frames, &new.time)
            .expect("frames match");
        let first = model
            .reproduce(&framed_demos[0].origins, &demos[0].time)
            .expect("frames match");
        // Every demonstration is the same motion in both frames, so a new translation moves the
        // reproduction by exactly that translation ...
        for (i, (g, f)) in got.chunks(3).zip(first.chunks(3)).enumerate() {
            for o in 0..3 {
                let shift = new.value(i, 3)[o] - demos[0].value(i, 3)[o];
                assert!(
                    (g[o] - f[o] - shift).abs() < 1e-9,
                    "sample {i} output {o}: {} against {shift}",
                    g[o] - f[o]
                );
            }
        }
        // ... and the reproduction is the motion itself, to the mixture's resolution.
        let mse = got
            .iter()
            .zip(&new.values)
            .map(|(a, b)| (a - b).powi(2))
            .sum::<f64>()
            / got.len() as f64;
        assert!(mse < 1e-6, "MSE {mse}");
        assert_eq!(model.reproduce(&new_frames[..1], &new.time), None);
    }

    #[test]
    fn inconsistent_frames_are_refused() {
        let a = translated([0.0; 3]);
        let b = translated([0.1; 3]);
        let mut fb = framed(&b);
        fb.origins.pop();
        let err = TpGmm::fit_framed(&[framed(&a), fb], 3, TpGmmConfig::default());
        assert!(matches!(err, Err(Error::Mismatch { .. })), "{err:?}");
        assert!(TpGmm::fit_framed(&[], 3, TpGmmConfig::default()).is_err());
    }
}
