//! One training start: initialisation, the three phases (§3.4), the penalty epochs (§3.3),
//! magnitude pruning, and divergence detection.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::adam::Adam;
use super::config::TrainConfig;
use super::loss::{data_term, l1_term, penalty_term};
use super::{HistoryPoint, Progress};
use crate::data::{Samples, Task};
use crate::domain::{Domain, Workspace};
use crate::evaluate::mse;
use crate::network::{Architecture, BatchWorkspace, Network};

/// What one network is trained on.
pub struct TrainData<'a> {
    /// Samples the optimizer fits.
    pub fit: &'a Samples,
    /// Held-out samples from the training domain, for selection (may be empty).
    pub holdout: &'a Samples,
    /// Domain from which penalty inputs are drawn.
    pub domain: &'a Domain,
    /// Workspace bounds of this network's outputs, if the penalty applies.
    pub workspace: Option<&'a Workspace>,
    /// Index of the network within the model (for progress reports).
    pub network: usize,
}

impl<'a> TrainData<'a> {
    /// The data of a model with one network over every output of `task`: its domain and its
    /// whole workspace.
    pub fn whole(task: &'a Task, fit: &'a Samples, holdout: &'a Samples) -> TrainData<'a> {
        TrainData {
            fit,
            holdout,
            domain: &task.domain,
            workspace: task.workspace.as_ref(),
            network: 0,
        }
    }
}

/// How a start ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Outcome {
    /// All epochs ran.
    Completed,
    /// The loss stopped being finite in this epoch.
    Diverged {
        /// 0-based epoch.
        epoch: usize,
        /// The loss value.
        loss: f64,
    },
}

/// The result of one start.
pub(crate) struct RunResult {
    pub network: Network,
    pub outcome: Outcome,
    pub history: Vec<HistoryPoint>,
    pub fit_mse: f64,
    pub holdout_mse: Option<f64>,
}

/// Draws a standard normal number (Box–Muller; one of the pair is discarded for simplicity).
fn standard_normal(rng: &mut ChaCha8Rng) -> f64 {
    let u1: f64 = 1.0 - rng.random::<f64>();
    let u2: f64 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// A network with weights `N(0, gain² / fan_in)` and biases `N(0, bias_std²)`.
pub(crate) fn initial_network(
    arch: Architecture,
    config: &TrainConfig,
    rng: &mut ChaCha8Rng,
) -> Network {
    let mut net = Network::zeros(arch);
    let shapes = net.shapes().to_vec();
    let params = net.params_mut();
    for s in shapes {
        let std = config.schedule.init.weight_gain / (s.cols.max(1) as f64).sqrt();
        for p in &mut params[s.weight_range()] {
            *p = std * standard_normal(rng);
        }
        for p in &mut params[s.bias_range()] {
            *p = config.schedule.init.bias_std * standard_normal(rng);
        }
    }
    net
}

/// MSE of `net` on `samples` (0 for no samples).
pub(crate) fn mse_on(net: &Network, samples: &Samples) -> f64 {
    if samples.is_empty() {
        return 0.0;
    }
    let mut ws = BatchWorkspace::new(net, 256);
    mse(&predict(net, samples, &mut ws), &samples.y)
}

/// Network outputs for every sample, computed in chunks through a batch workspace.
pub(crate) fn predict(net: &Network, samples: &Samples, ws: &mut BatchWorkspace) -> Vec<f64> {
    let mut out = Vec::with_capacity(samples.len() * net.outputs());
    let cap = ws.capacity().max(1);
    let k = samples.inputs;
    for start in (0..samples.len()).step_by(cap) {
        let m = cap.min(samples.len() - start);
        out.extend_from_slice(net.forward_batch(&samples.x[start * k..(start + m) * k], m, ws));
    }
    out
}

/// The losses of one epoch.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EpochLoss {
    /// Everything that was minimised: data term, plus L1 and penalty where they were on.
    pub total: f64,
    /// The data term alone (eq. 3's first term).
    pub data: f64,
}

/// One start in progress: the network, optimizer state, pruning mask and buffers.
///
/// [`run`] drives it through every epoch; benchmarks drive single epochs.
pub struct Trainer<'a> {
    data: &'a TrainData<'a>,
    config: &'a TrainConfig,
    rng: ChaCha8Rng,
    net: Network,
    ws: BatchWorkspace,
    grad: Vec<f64>,
    grad_out: Vec<f64>,
    alive: Vec<bool>,
    adam: Adam,
    order: Vec<usize>,
    bx: Vec<f64>,
    by: Vec<f64>,
    px: Vec<f64>,
    batch: usize,
    penalty_n: usize,
    epoch: usize,
}

impl<'a> Trainer<'a> {
    /// Initialises start `restart`: its random stream is `(config.seed, restart, network)`.
    pub fn new(data: &'a TrainData<'a>, config: &'a TrainConfig, restart: usize) -> Trainer<'a> {
        let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
        rng.set_stream(restart as u64 + ((data.network as u64) << 32));
        let (fit, d, k) = (data.fit, data.fit.outputs, data.fit.inputs);
        let arch = Architecture {
            inputs: k,
            hidden: config.hidden.clone(),
            outputs: d,
        };
        let net = initial_network(arch, config, &mut rng);
        let n = fit.len();
        let batch = config.schedule.batch_size.min(n).max(1);
        let penalty_n = if data.workspace.is_some() && config.penalty > 0.0 {
            config.penalty_samples
        } else {
            0
        };
        let p = net.params().len();
        Trainer {
            data,
            config,
            rng,
            ws: BatchWorkspace::new(&net, batch.max(penalty_n)),
            grad: vec![0.0; p],
            grad_out: vec![0.0; batch.max(penalty_n) * d],
            alive: vec![true; p],
            adam: Adam::new(p),
            order: (0..n).collect(),
            bx: vec![0.0; batch * k],
            by: vec![0.0; batch * d],
            px: vec![0.0; penalty_n * k],
            net,
            batch,
            penalty_n,
            epoch: 0,
        }
    }

    /// The network as it is now.
    pub fn network(&self) -> &Network {
        &self.net
    }

    /// Runs the next epoch (its phase, learning rate and penalty follow from its index) and
    /// returns its losses: sample-weighted means over the mini-batches.
    pub fn epoch(&mut self) -> EpochLoss {
        let config = self.config;
        let data = self.data;
        let epoch = self.epoch;
        self.epoch += 1;
        let (fit, d, k) = (data.fit, data.fit.outputs, data.fit.inputs);
        let n = fit.len();
        let phase = config.schedule.phase(epoch);
        let lr = config.schedule.learning_rate_at(epoch);
        let l1 = if phase == 2 { config.l1 } else { 0.0 };
        let penalty_on = self.penalty_n > 0 && (epoch + 1) % config.penalty_every == 0;
        // Fisher–Yates shuffle of the sample order.
        for i in (1..n).rev() {
            let j = self.rng.random_range(0..=i);
            self.order.swap(i, j);
        }
        let mut epoch_loss = 0.0;
        let mut epoch_data = 0.0;
        for chunk in self.order.chunks(self.batch) {
            let m = chunk.len();
            for (slot, &s) in chunk.iter().enumerate() {
                self.bx[slot * k..(slot + 1) * k].copy_from_slice(&fit.x[s * k..(s + 1) * k]);
                self.by[slot * d..(slot + 1) * d].copy_from_slice(&fit.y[s * d..(s + 1) * d]);
            }
            self.grad.fill(0.0);
            let (bx, gout) = (&self.bx[..m * k], &mut self.grad_out[..m * d]);
            let pred = self.net.forward_batch(bx, m, &mut self.ws);
            let data_loss = data_term(pred, &self.by[..m * d], m, gout);
            let mut loss = data_loss;
            self.net
                .backward_batch(bx, m, &mut self.ws, gout, &mut self.grad);
            if penalty_on {
                if let Some(bounds) = data.workspace {
                    let pn = self.penalty_n;
                    for row in self.px.chunks_exact_mut(k) {
                        data.domain.sample_extrapolation_input(&mut self.rng, row);
                    }
                    let gout = &mut self.grad_out[..pn * d];
                    let pred = self.net.forward_batch(&self.px, pn, &mut self.ws);
                    loss += penalty_term(pred, bounds, config.penalty, gout);
                    self.net
                        .backward_batch(&self.px, pn, &mut self.ws, gout, &mut self.grad);
                }
            }
            if l1 > 0.0 {
                loss += l1_term(self.net.params(), l1, &mut self.grad);
            }
            for (g, &a) in self.grad.iter_mut().zip(&self.alive) {
                if !a {
                    *g = 0.0;
                }
            }
            self.adam.step(self.net.params_mut(), &self.grad, lr);
            if phase == 3 {
                let threshold = config.schedule.prune_threshold;
                for (i, w) in self.net.params_mut().iter_mut().enumerate() {
                    if self.alive[i] && w.abs() < threshold {
                        self.alive[i] = false;
                        self.adam.reset(i);
                    }
                    if !self.alive[i] {
                        *w = 0.0;
                    }
                }
            }
            epoch_loss += loss * m as f64 / n as f64;
            epoch_data += data_loss * m as f64 / n as f64;
        }
        EpochLoss {
            total: epoch_loss,
            data: epoch_data,
        }
    }
}

/// Trains one start through every epoch. Deterministic in `(config, restart, data)`.
pub(crate) fn run(
    data: &TrainData<'_>,
    config: &TrainConfig,
    restart: usize,
    progress: &(dyn Fn(&Progress) + Sync),
) -> RunResult {
    let mut trainer = Trainer::new(data, config, restart);
    let mut history = Vec::new();
    let record_every = (config.schedule.epochs / 100).max(1);
    let report_every = (config.schedule.epochs / 200).max(1);
    let mut outcome = Outcome::Completed;
    for epoch in 0..config.schedule.epochs {
        let EpochLoss {
            total: loss,
            data: data_loss,
        } = trainer.epoch();
        if !loss.is_finite() {
            outcome = Outcome::Diverged { epoch, loss };
            break;
        }
        let phase = config.schedule.phase(epoch);
        if epoch % record_every == 0 || epoch + 1 == config.schedule.epochs {
            history.push(HistoryPoint {
                epoch,
                phase,
                loss,
                data_loss,
                nonzero: trainer.net.nonzero_count(),
            });
        }
        if epoch % report_every == 0 || epoch + 1 == config.schedule.epochs {
            progress(&Progress {
                network: data.network,
                restart,
                epoch,
                epochs: config.schedule.epochs,
                phase,
                loss,
            });
        }
    }
    let Trainer { net, mut ws, .. } = trainer;
    let fit_mse = mse(&predict(&net, data.fit, &mut ws), &data.fit.y);
    let holdout_mse = (!data.holdout.is_empty())
        .then(|| mse(&predict(&net, data.holdout, &mut ws), &data.holdout.y));
    RunResult {
        network: net,
        outcome,
        history,
        fit_mse,
        holdout_mse,
    }
}
