//! How much a candidate's terms cancel each other: an experiment on the law zoo's dev half
//! (docs/training.md, "Where it falls short": cancelling terms), off unless
//! `cancellation_limit` is set; on the dev laws it was tried on, rejecting such candidates made
//! the picks extrapolate worse, so it stays off.
//!
//! Every layer after the first, and the output layer, forms sums `Σ_k w_rk·h_k` of the units
//! before it. Where two of those terms are each far larger than their sum (`1110·cos(x −
//! 1.568) − 1109·sin(x)`, `10.44·(cos(6.242·t) − cos(6.242·t + 0.095·γ))`), the fit says what
//! their difference is at the demonstrated points and little about it elsewhere: such a pair
//! is a finite difference standing in for a term the network did not find. The ratio of the
//! terms' summed magnitudes to the magnitude of their sum measures it: 1 for a single term,
//! large where terms cancel. The first layer is left out: a difference of inputs (`γ − t`) is
//! a structure of its own, not a cancellation, and biases are left out of every sum, since an
//! offset (`t − 0.5`) is one too.

use crate::data::Samples;
use crate::network::{BatchWorkspace, Network};

/// Samples the ratio is measured on, at most (every k-th beyond).
const MAX_SAMPLES: usize = 256;

/// The largest over the sums of every layer after the first of `√(Σ_s (Σ_k |w_rk·h_k(s)|)² /
/// Σ_s (Σ_k w_rk·h_k(s))²)` on `samples`: 1 when no terms cancel (or a network has one
/// layer), ∞ when some terms sum to zero everywhere without all being zero.
pub fn cancellation(net: &Network, samples: &Samples) -> f64 {
    let n = samples.len();
    if n == 0 || samples.inputs != net.inputs() {
        return 1.0;
    }
    let stride = n.div_ceil(MAX_SAMPLES).max(1);
    let x: Vec<f64> = samples
        .x
        .chunks_exact(samples.inputs)
        .step_by(stride)
        .flatten()
        .copied()
        .collect();
    let rows = x.len() / samples.inputs;
    let mut ws = BatchWorkspace::new(net, rows);
    net.forward_batch(&x, rows, &mut ws);
    let hidden = &net.architecture().hidden;
    let mut worst = 1.0_f64;
    // Layer l's sums weigh the outputs of hidden layer l − 1.
    for l in 1..=hidden.len() {
        let width = hidden[l - 1].outputs();
        let h = &ws.hidden_outputs(l - 1)[..rows * width];
        let sums = net.shapes()[l].rows;
        for r in 0..sums {
            let w = net.weight_row(l, r);
            let (mut magnitude, mut sum) = (0.0, 0.0);
            for hs in h.chunks_exact(width) {
                let (mut abs, mut signed) = (0.0, 0.0);
                for (wk, hk) in w.iter().zip(hs) {
                    abs += (wk * hk).abs();
                    signed += wk * hk;
                }
                magnitude += abs * abs;
                sum += signed * signed;
            }
            let ratio = if magnitude == 0.0 {
                1.0
            } else if sum == 0.0 {
                f64::INFINITY
            } else {
                (magnitude / sum).sqrt()
            };
            worst = worst.max(ratio);
        }
    }
    worst
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::network::Architecture;
    use crate::units::UnitCounts;
    use crate::units::UnitKind;

    /// `a·sin(t + phase) + b·cos(t)` over t in [0, 1].
    fn two_terms(a: f64, b: f64, phase: f64) -> (Network, Samples) {
        let arch = Architecture {
            inputs: 2,
            hidden: vec![UnitCounts::of(&[UnitKind::Sin, UnitKind::Cos])],
            outputs: 1,
        };
        let mut net = Network::zeros(arch);
        let p = net.params_mut();
        // Rows sin, cos with weights [γ, t], then their biases; the output row and its bias.
        p[1] = 1.0;
        p[3] = 1.0;
        p[4] = phase;
        p[6] = a;
        p[7] = b;
        let mut s = Samples::empty(2, 1);
        for i in 0..50 {
            s.x.extend([0.5, i as f64 / 49.0]);
            s.y.push(0.0);
        }
        (net, s)
    }

    #[test]
    fn one_term_is_one_and_cancelling_terms_are_large() {
        let (net, s) = two_terms(1.0, 0.0, 0.0);
        assert!((cancellation(&net, &s) - 1.0).abs() < 1e-12);
        // Both terms positive on [0, 1]: nothing cancels, whatever the amplitudes.
        let (net, s) = two_terms(1000.0, 1.0, 0.0);
        assert!((cancellation(&net, &s) - 1.0).abs() < 1e-12);
        // 1000·cos(t + 0.001) − 1000·cos(t) ≈ −sin(t): a finite difference.
        let half_turn = std::f64::consts::FRAC_PI_2;
        let (net, s) = two_terms(1000.0, -1000.0, half_turn + 0.001);
        let r = cancellation(&net, &s);
        assert!(r > 1000.0, "{r}");
        // Two different shapes of opposite sign cancel only where they cross.
        let (net, s) = two_terms(1.0, -1.0, 0.0);
        let r = cancellation(&net, &s);
        assert!(r > 1.0 && r < 10.0, "{r}");
    }
}
