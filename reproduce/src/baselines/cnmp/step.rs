//! One training step of the CNMP: the standardised rows of a step's observations and queries,
//! the encoders' mean latent written into the queries, and the Gaussian negative
//! log-likelihood with its gradient back through the decoder into the encoder.

use eqln_core::data::Demonstration;
use eqln_core::network::BatchWorkspace;

use super::{Cnmp, MIN_STD};

/// One training step's data, standardised: encoder rows `[t, ξ, γ]` and decoder rows
/// `[latent (filled in), γ, t]` with their targets.
pub(super) struct StepData {
    observations: Vec<f64>,
    observed: usize,
    queries: Vec<f64>,
    targets: Vec<f64>,
    queried: usize,
}

/// Buffers of a training step.
pub(super) struct StepBuffers {
    pub(super) encoder: BatchWorkspace,
    pub(super) decoder: BatchWorkspace,
    pub(super) encoder_grad: Vec<f64>,
    pub(super) decoder_grad: Vec<f64>,
    pub(super) decoder_out_grad: Vec<f64>,
    pub(super) encoder_out_grad: Vec<f64>,
}

fn softplus(s: f64) -> f64 {
    if s > 30.0 {
        s
    } else {
        s.exp().ln_1p()
    }
}

fn sigmoid(s: f64) -> f64 {
    1.0 / (1.0 + (-s).exp())
}

impl Cnmp {
    pub(super) fn buffers(&self, observed: usize, queried: usize) -> StepBuffers {
        StepBuffers {
            encoder: BatchWorkspace::new(&self.encoder, observed),
            decoder: BatchWorkspace::new(&self.decoder, queried),
            encoder_grad: vec![0.0; self.encoder.params().len()],
            decoder_grad: vec![0.0; self.decoder.params().len()],
            decoder_out_grad: vec![0.0; queried * self.decoder.outputs()],
            encoder_out_grad: vec![0.0; observed * self.encoder.outputs()],
        }
    }

    /// The encoder row of sample `i` of `demo`: standardised `[t, ξ, γ]`.
    pub(super) fn observation_row(
        &self,
        t: f64,
        values: &[f64],
        gamma: &[f64],
        row: &mut Vec<f64>,
    ) {
        row.push(self.time.to_unit(t));
        row.extend(values.iter().zip(&self.values).map(|(v, s)| s.to_unit(*v)));
        row.extend(gamma.iter().zip(&self.gamma).map(|(v, s)| s.to_unit(*v)));
    }

    /// The decoder row for query time `t`, latent left zero: `[0…, γ, t]`.
    pub(super) fn query_row(&self, t: f64, gamma: &[f64], row: &mut Vec<f64>) {
        row.extend(std::iter::repeat_n(0.0, self.encoder.outputs()));
        row.extend(gamma.iter().zip(&self.gamma).map(|(v, s)| s.to_unit(*v)));
        row.push(self.time.to_unit(t));
    }

    pub(super) fn step_data(&self, demo: &Demonstration, obs: &[usize], tgt: &[usize]) -> StepData {
        let d = self.outputs;
        let mut observations = Vec::with_capacity(obs.len() * self.encoder.inputs());
        for &i in obs {
            self.observation_row(
                demo.time[i],
                demo.value(i, d),
                &demo.gamma,
                &mut observations,
            );
        }
        let mut queries = Vec::with_capacity(tgt.len() * self.decoder.inputs());
        let mut targets = Vec::with_capacity(tgt.len() * d);
        for &i in tgt {
            self.query_row(demo.time[i], &demo.gamma, &mut queries);
            targets.extend(
                demo.value(i, d)
                    .iter()
                    .zip(&self.values)
                    .map(|(v, s)| s.to_unit(*v)),
            );
        }
        StepData {
            observations,
            observed: obs.len(),
            queries,
            targets,
            queried: tgt.len(),
        }
    }

    /// Writes the observations' mean latent into every query row.
    pub(super) fn condition(
        &self,
        observations: &[f64],
        observed: usize,
        queries: &mut [f64],
        ws: &mut BatchWorkspace,
    ) {
        let latent = self.encoder.outputs();
        let encoded = self.encoder.forward_batch(observations, observed, ws);
        let mut mean = vec![0.0; latent];
        for row in encoded.chunks_exact(latent) {
            for (m, v) in mean.iter_mut().zip(row) {
                *m += v / observed as f64;
            }
        }
        for row in queries.chunks_exact_mut(self.decoder.inputs()) {
            row[..latent].copy_from_slice(&mean);
        }
    }

    /// The step's mean negative log-likelihood per target output; the parameter gradients are
    /// left in `buffers.encoder_grad` and `buffers.decoder_grad`.
    pub(super) fn loss_and_gradient(&self, data: &mut StepData, buffers: &mut StepBuffers) -> f64 {
        let (d, latent) = (self.outputs, self.encoder.outputs());
        self.condition(
            &data.observations,
            data.observed,
            &mut data.queries,
            &mut buffers.encoder,
        );
        let out = self
            .decoder
            .forward_batch(&data.queries, data.queried, &mut buffers.decoder);
        let scale = 1.0 / (data.queried * d) as f64;
        let mut loss = 0.0;
        let g = &mut buffers.decoder_out_grad;
        for ((row, target), grow) in out
            .chunks_exact(2 * d)
            .zip(data.targets.chunks_exact(d))
            .zip(g.chunks_exact_mut(2 * d))
        {
            for o in 0..d {
                let (mu, s) = (row[o], row[d + o]);
                let sigma = MIN_STD + softplus(s);
                let r = (target[o] - mu) / sigma;
                loss += scale * (sigma.ln() + 0.5 * r * r);
                grow[o] = -scale * r / sigma;
                grow[d + o] = scale * (1.0 - r * r) / sigma * sigmoid(s);
            }
        }
        buffers.decoder_grad.fill(0.0);
        let grad_out = &buffers.decoder_out_grad[..data.queried * 2 * d];
        self.decoder.backward_batch(
            &data.queries,
            data.queried,
            &mut buffers.decoder,
            grad_out,
            &mut buffers.decoder_grad,
        );
        let grad_in = self
            .decoder
            .input_gradient(data.queried, &mut buffers.decoder, grad_out);
        // Each observation's latent enters the mean with weight 1/observed.
        let mut latent_grad = vec![0.0; latent];
        for row in grad_in.chunks_exact(self.decoder.inputs()) {
            for (a, b) in latent_grad.iter_mut().zip(&row[..latent]) {
                *a += b / data.observed as f64;
            }
        }
        for row in buffers.encoder_out_grad[..data.observed * latent].chunks_exact_mut(latent) {
            row.copy_from_slice(&latent_grad);
        }
        buffers.encoder_grad.fill(0.0);
        // The encoder's forward pass from `condition` is still in its workspace.
        self.encoder.backward_batch(
            &data.observations,
            data.observed,
            &mut buffers.encoder,
            &buffers.encoder_out_grad[..data.observed * latent],
            &mut buffers.encoder_grad,
        );
        loss
    }
}
