//! Conditional neural movement primitives (Seker et al., "Conditional Neural Movement
//! Primitives", RSS 2019), the paper's second rival (§4).
//!
//! An encoder maps each observation `(t, ξ(t), γ)` to a latent vector; the latents are averaged;
//! a decoder maps `(average, γ, query t)` to a mean and a standard deviation per output. Training
//! maximises the Gaussian log-likelihood of random targets given random observations of the
//! same training demonstration. Both networks are eqln's own [`Network`] (tanh hidden units, a
//! linear output layer), trained with eqln's [`Adam`]; the gradient reaches the encoder through
//! the decoder's input ([`Network::input_gradient`]).
//!
//! Inputs and outputs are standardised with the training data's mean and standard deviation, so
//! that the paper's learning rate suits every task's units.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use eqln_core::data::Demonstration;
use eqln_core::network::{Architecture, BatchWorkspace, Network};
use eqln_core::train::Adam;
use eqln_core::units::UnitCounts;
use eqln_core::{Error, Result};

use super::{Baseline, Predictor, TrainingData};

mod scale;
mod step;

use scale::Scale;

/// Units per layer of the encoder and the decoder (§4: "4 layers with 128 units per layer").
pub const PAPER_WIDTH: usize = 128;
/// Layers of the encoder and of the decoder (§4). The encoder's last layer is its linear
/// latent output; the decoder has this many tanh layers before its linear output.
pub const PAPER_LAYERS: usize = 4;
/// Adam's learning rate (§4: "an Adam optimizer with l_r = 10⁻⁴").
pub const PAPER_LEARNING_RATE: f64 = 1e-4;
/// The paper's training steps (§4: "3×10⁶ training steps"); this machine affords far fewer
/// (`eqln reproduce` states its budget).
pub const PAPER_STEPS: usize = 3_000_000;
/// Most observations per training step (ours; a step draws 1 to this many, as CNMP does).
pub const MAX_OBSERVATIONS: usize = 5;
/// Targets per training step (ours). At the paper's small learning rate progress is bounded
/// by the number of steps more than by each step's noise: 120 000 steps of 4 targets fit Φ3's
/// training demonstrations to 1.2e-5 where 40 000 of 16, the same time, reached 3.1e-3.
pub const TARGETS: usize = 4;
/// Floor of the predicted standard deviation, in standardised units (ours): keeps the
/// log-likelihood bounded where the demonstrations agree exactly.
pub const MIN_STD: f64 = 0.01;
/// Points of the recorded training-loss curve.
pub const CURVE_POINTS: usize = 200;

/// How CNMP is built and trained.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CnmpConfig {
    /// Units per layer.
    pub width: usize,
    /// Layers of each network.
    pub layers: usize,
    /// Adam's learning rate.
    pub learning_rate: f64,
    /// Training steps (one demonstration each).
    pub steps: usize,
    /// Targets per step.
    pub targets: usize,
    /// Seed of the initial weights and of the sampling.
    pub seed: u64,
}

impl CnmpConfig {
    /// The paper's network and optimiser with a step budget of `steps`.
    pub fn paper_network(steps: usize) -> CnmpConfig {
        CnmpConfig {
            width: PAPER_WIDTH,
            layers: PAPER_LAYERS,
            learning_rate: PAPER_LEARNING_RATE,
            steps,
            targets: TARGETS,
            seed: 0,
        }
    }
}

/// One point of the training-loss curve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LossPoint {
    /// Steps taken.
    pub step: usize,
    /// Mean negative log-likelihood per target output over the steps since the previous point
    /// (standardised units, without the constant ½ log 2π).
    pub loss: f64,
}

/// A fitted CNMP.
#[derive(Clone, Debug)]
pub struct Cnmp {
    encoder: Network,
    decoder: Network,
    outputs: usize,
    time: Scale,
    values: Vec<Scale>,
    gamma: Vec<Scale>,
    curve: Vec<LossPoint>,
}

fn tanh_layers(width: usize, layers: usize) -> Vec<UnitCounts> {
    vec![
        UnitCounts {
            tanh: width,
            ..UnitCounts::default()
        };
        layers
    ]
}

/// LeCun-normal weights (the usual start for tanh units), zero biases.
fn initialise(arch: Architecture, rng: &mut ChaCha8Rng) -> Network {
    let mut net = Network::zeros(arch);
    let shapes = net.shapes().to_vec();
    let params = net.params_mut();
    for s in shapes {
        let std = 1.0 / (s.cols.max(1) as f64).sqrt();
        for p in &mut params[s.weight_range()] {
            // Box–Muller.
            let u1: f64 = 1.0 - rng.random::<f64>();
            let u2: f64 = rng.random::<f64>();
            *p = std * (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos();
        }
    }
    net
}

impl Cnmp {
    /// An untrained CNMP for `outputs` outputs and `params` task parameters, with input and
    /// output scales from `demos`.
    fn new(demos: &[&Demonstration], outputs: usize, config: &CnmpConfig) -> Result<Cnmp> {
        let bad = |field, reason: String| Error::InvalidConfig { field, reason };
        if config.width == 0 || config.layers < 2 || config.targets == 0 {
            return Err(bad(
                "cnmp",
                "needs at least two layers of at least one unit and one target per step".into(),
            ));
        }
        if !(config.learning_rate.is_finite() && config.learning_rate > 0.0) {
            return Err(bad("cnmp", "the learning rate must be positive".into()));
        }
        let params = demos.first().map_or(0, |d| d.gamma.len());
        if demos.is_empty()
            || outputs == 0
            || demos.iter().any(|d| {
                d.is_empty() || d.gamma.len() != params || d.values.len() != d.len() * outputs
            })
        {
            return Err(Error::Mismatch {
                reason: "CNMP needs demonstrations with samples, the same task parameters and \
                         one value per output and sample"
                    .into(),
            });
        }
        let all_finite = demos.iter().all(|d| {
            d.gamma
                .iter()
                .chain(&d.time)
                .chain(&d.values)
                .all(|v| v.is_finite())
        });
        if !all_finite {
            return Err(Error::Mismatch {
                reason: "CNMP needs finite demonstrations".into(),
            });
        }
        let mut time = Scale::of(demos.iter().flat_map(|d| d.time.iter().copied()));
        Scale::fill_constant(std::slice::from_mut(&mut time));
        let mut values: Vec<Scale> = (0..outputs)
            .map(|o| {
                Scale::of(
                    demos
                        .iter()
                        .flat_map(move |d| d.values.iter().skip(o).step_by(outputs).copied()),
                )
            })
            .collect();
        Scale::fill_constant(&mut values);
        let mut gamma: Vec<Scale> = (0..params)
            .map(|g| Scale::of(demos.iter().map(move |d| d.gamma[g])))
            .collect();
        // Task parameters need not share units: each constant one gets a scale of 1.
        for g in &mut gamma {
            Scale::fill_constant(std::slice::from_mut(g));
        }
        let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
        let encoder = initialise(
            Architecture {
                inputs: 1 + outputs + params,
                hidden: tanh_layers(config.width, config.layers - 1),
                outputs: config.width,
            },
            &mut rng,
        );
        let decoder = initialise(
            Architecture {
                inputs: config.width + params + 1,
                hidden: tanh_layers(config.width, config.layers),
                outputs: 2 * outputs,
            },
            &mut rng,
        );
        Ok(Cnmp {
            encoder,
            decoder,
            outputs,
            time,
            values,
            gamma,
            curve: Vec::new(),
        })
    }

    /// [`Baseline::fit`], calling `progress` with the steps taken at every loss-curve point.
    pub fn fit_with_progress(
        data: &TrainingData<'_>,
        config: &CnmpConfig,
        progress: &mut dyn FnMut(usize),
    ) -> Result<Cnmp> {
        let (demos, outputs) = (data.demos.as_slice(), data.outputs);
        let mut model = Cnmp::new(demos, outputs, config)?;
        let mut rng = ChaCha8Rng::seed_from_u64(config.seed ^ 0x636e_6d70);
        let mut buffers = model.buffers(MAX_OBSERVATIONS, config.targets);
        let mut adam_encoder = Adam::new(model.encoder.params().len());
        let mut adam_decoder = Adam::new(model.decoder.params().len());
        let every = (config.steps / CURVE_POINTS).max(1);
        let (mut window, mut window_steps) = (0.0, 0);
        for step in 0..config.steps {
            let demo = demos[rng.random_range(0..demos.len())];
            let observed = rng.random_range(1..=MAX_OBSERVATIONS.min(demo.len()));
            let obs: Vec<usize> = (0..observed)
                .map(|_| rng.random_range(0..demo.len()))
                .collect();
            let tgt: Vec<usize> = (0..config.targets)
                .map(|_| rng.random_range(0..demo.len()))
                .collect();
            let mut data = model.step_data(demo, &obs, &tgt);
            let loss = model.loss_and_gradient(&mut data, &mut buffers);
            if !loss.is_finite() {
                return Err(Error::Diverged {
                    epoch: step,
                    restart: 0,
                    loss,
                });
            }
            adam_encoder.step(
                model.encoder.params_mut(),
                &buffers.encoder_grad,
                config.learning_rate,
            );
            adam_decoder.step(
                model.decoder.params_mut(),
                &buffers.decoder_grad,
                config.learning_rate,
            );
            window += loss;
            window_steps += 1;
            if (step + 1) % every == 0 || step + 1 == config.steps {
                model.curve.push(LossPoint {
                    step: step + 1,
                    loss: window / window_steps as f64,
                });
                (window, window_steps) = (0.0, 0);
                progress(step + 1);
            }
        }
        Ok(model)
    }

    /// The mean motion at task parameters `gamma` and times `time` given the observations
    /// `(t, ξ(t))` (CNMP's reproduction conditions on the start point), flattened
    /// `[sample][output]`. `None` if there is no observation or a length does not match.
    pub fn predict(
        &self,
        observations: &[(f64, &[f64])],
        gamma: &[f64],
        time: &[f64],
    ) -> Option<Vec<f64>> {
        let d = self.outputs;
        if observations.is_empty()
            || gamma.len() != self.gamma.len()
            || observations.iter().any(|(_, v)| v.len() != d)
        {
            return None;
        }
        let mut rows = Vec::with_capacity(observations.len() * self.encoder.inputs());
        for (t, v) in observations {
            self.observation_row(*t, v, gamma, &mut rows);
        }
        let mut ws_e = BatchWorkspace::new(&self.encoder, observations.len());
        let chunk = 256;
        let mut ws_d = BatchWorkspace::new(&self.decoder, chunk.min(time.len()).max(1));
        let mut out = Vec::with_capacity(time.len() * d);
        for times in time.chunks(chunk) {
            let mut queries = Vec::with_capacity(times.len() * self.decoder.inputs());
            for &t in times {
                self.query_row(t, gamma, &mut queries);
            }
            self.condition(&rows, observations.len(), &mut queries, &mut ws_e);
            let pred = self.decoder.forward_batch(&queries, times.len(), &mut ws_d);
            for row in pred.chunks_exact(2 * d) {
                out.extend(
                    row[..d]
                        .iter()
                        .zip(&self.values)
                        .map(|(m, s)| s.mean + s.std * m),
                );
            }
        }
        Some(out)
    }

    /// The training-loss curve.
    pub fn loss_curve(&self) -> &[LossPoint] {
        &self.curve
    }
}

impl Predictor for Cnmp {
    /// Conditioned on `demo`'s start point, as the paper's reproduction is.
    fn predict_demo(&self, demo: &Demonstration) -> Vec<f64> {
        let missing = || vec![f64::NAN; demo.len() * self.outputs];
        if demo.is_empty() {
            return missing();
        }
        let start = [(demo.time[0], demo.value(0, self.outputs))];
        self.predict(&start, &demo.gamma, &demo.time)
            .unwrap_or_else(missing)
    }

    fn loss_curve(&self) -> Option<&[LossPoint]> {
        Some(Cnmp::loss_curve(self))
    }
}

impl Baseline for Cnmp {
    type Config = CnmpConfig;

    /// Trains a CNMP for `config.steps` steps. Each step takes one demonstration at random, 1
    /// to [`MAX_OBSERVATIONS`] of its samples as observations and `config.targets` as
    /// targets. Deterministic for a seed.
    fn fit(data: &TrainingData<'_>, config: &CnmpConfig) -> Result<Cnmp> {
        Cnmp::fit_with_progress(data, config, &mut |_| {})
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn demo(g: f64) -> Demonstration {
        let time: Vec<f64> = (0..40).map(|i| i as f64 / 39.0).collect();
        let values = time
            .iter()
            .flat_map(|&t| [g * t, (3.0 * t).sin() + g])
            .collect();
        Demonstration {
            gamma: vec![g],
            time,
            values,
        }
    }

    #[test]
    fn the_gradient_matches_central_differences() {
        let demos = [demo(0.2), demo(0.5)];
        let refs: Vec<&Demonstration> = demos.iter().collect();
        let config = CnmpConfig {
            width: 6,
            layers: 3,
            learning_rate: 1e-3,
            steps: 0,
            targets: 4,
            seed: 3,
        };
        let mut model = Cnmp::new(&refs, 2, &config).expect("valid");
        let mut data = model.step_data(&demos[1], &[0, 7, 20], &[3, 11, 30, 39]);
        let mut buffers = model.buffers(3, 4);
        model.loss_and_gradient(&mut data, &mut buffers);
        let (ge, gd) = (buffers.encoder_grad.clone(), buffers.decoder_grad.clone());
        let h = 1e-6;
        let mut worst: f64 = 0.0;
        for which in 0..2 {
            let n = if which == 0 { ge.len() } else { gd.len() };
            for i in 0..n {
                let at = |delta: f64, model: &mut Cnmp| {
                    let p = if which == 0 {
                        model.encoder.params_mut()
                    } else {
                        model.decoder.params_mut()
                    };
                    p[i] += delta;
                };
                at(h, &mut model);
                let up = model.loss_and_gradient(&mut data, &mut buffers);
                at(-2.0 * h, &mut model);
                let down = model.loss_and_gradient(&mut data, &mut buffers);
                at(h, &mut model);
                let numeric = (up - down) / (2.0 * h);
                let analytic = if which == 0 { ge[i] } else { gd[i] };
                worst = worst.max((numeric - analytic).abs() / (1e-3 + analytic.abs()));
            }
        }
        assert!(worst < 1e-5, "worst relative gradient error {worst}");
    }

    #[test]
    fn training_lowers_the_loss_and_fits_the_demonstrations() {
        let demos: Vec<Demonstration> = [0.1, 0.3, 0.5, 0.7].map(demo).to_vec();
        let data = TrainingData {
            demos: demos.iter().collect(),
            outputs: 2,
        };
        let config = CnmpConfig {
            width: 32,
            layers: 3,
            learning_rate: 1e-3,
            steps: 3000,
            targets: 16,
            seed: 1,
        };
        let model = <Cnmp as Baseline>::fit(&data, &config).expect("trains");
        let curve = Cnmp::loss_curve(&model);
        assert_eq!(curve.last().map(|p| p.step), Some(3000));
        assert!(
            curve[curve.len() - 1].loss < curve[0].loss - 1.0,
            "{curve:?}"
        );
        let d = &demos[2];
        let pred = model
            .predict(&[(d.time[0], d.value(0, 2))], &d.gamma, &d.time)
            .expect("lengths match");
        let mse = pred
            .iter()
            .zip(&d.values)
            .map(|(a, b)| (a - b).powi(2))
            .sum::<f64>()
            / pred.len() as f64;
        assert!(mse < 1e-2, "MSE {mse}");
        assert_eq!(model.predict(&[], &d.gamma, &d.time), None);
        assert_eq!(
            model.predict_demo(d),
            pred,
            "the start point is read from the demonstration"
        );
    }
}
