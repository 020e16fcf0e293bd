//! Symbolic pruning: dropping the terms of a polished network that do not earn their place.
//!
//! A term is a hidden unit (its input rows and its outgoing weights) or a single non-zero
//! weight or bias. Terms whose contribution over the fitted samples — the RMS change of the
//! outputs when the term is removed — is at most `tolerance` of the outputs' RMS are tried,
//! smallest first: the term goes, the network is polished again, and the drop is kept only if
//! the validation score stays within `slack` of the score before pruning (plus a round-off
//! floor). Comparing with the score before pruning, not the last one, keeps small losses from
//! adding up over many drops.

use super::polish::{nonzero_mask, polish, PolishConfig};
use crate::data::Samples;
use crate::network::Network;

/// How far pruning goes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PruneConfig {
    /// Largest contribution tried, as a fraction of the RMS of the fitted outputs.
    pub tolerance: f64,
    /// Relative growth of the validation score a drop may cause.
    pub slack: f64,
    /// Most drops tried.
    pub max_attempts: usize,
    /// Polishing after each drop.
    pub polish: PolishConfig,
    /// Keep a drop unpolished when it already scores within the slack. For a network that
    /// starts at a least-squares optimum (a closed form), polishing such a drop only chases
    /// round-off, for dozens of iterations, and the finish polishes to convergence anyway.
    pub keep_unpolished: bool,
}

/// A pruned network.
#[derive(Clone, Debug)]
pub struct Pruned {
    /// The network after every kept drop, polished.
    pub network: Network,
    /// Its validation score.
    pub score: f64,
    /// Drops kept.
    pub dropped: usize,
    /// Drops tried.
    pub attempts: usize,
}

/// The parameters one term consists of.
fn terms(net: &Network) -> Vec<Vec<usize>> {
    let mut out: Vec<Vec<usize>> = Vec::new();
    let shapes = net.shapes().to_vec();
    let hidden = net.architecture().hidden.clone();
    let p = net.params();
    for (l, counts) in hidden.iter().enumerate() {
        let next = shapes[l + 1];
        for block in counts.blocks() {
            for u in 0..block.count {
                let output = block.output + u;
                let mut ids: Vec<usize> = (0..next.rows)
                    .map(|r| next.weights + r * next.cols + output)
                    .collect();
                let first_row = block.pre + u * block.width();
                for row in first_row..first_row + block.width() {
                    let s = shapes[l];
                    ids.extend((0..s.cols).map(|c| s.weights + row * s.cols + c));
                    ids.push(s.bias + row);
                }
                ids.retain(|&i| p[i] != 0.0);
                if !ids.is_empty() {
                    out.push(ids);
                }
            }
        }
    }
    out.extend((0..p.len()).filter(|&i| p[i] != 0.0).map(|i| vec![i]));
    out
}

fn rms_change(net: &Network, dropped: &Network, samples: &Samples) -> f64 {
    let k = samples.inputs;
    let mut sum = 0.0;
    for x in samples.x.chunks_exact(k) {
        let (a, b) = (net.forward(x), dropped.forward(x));
        sum += a
            .iter()
            .zip(&b)
            .map(|(u, v)| (u - v) * (u - v))
            .sum::<f64>();
    }
    (sum / (samples.len() * samples.outputs).max(1) as f64).sqrt()
}

fn without(net: &Network, ids: &[usize]) -> Network {
    let mut n = net.clone();
    for &i in ids {
        n.params_mut()[i] = 0.0;
    }
    n
}

/// Prunes `net`, polishing on `fit` and scoring with `score` (lower is better; the validation
/// MSE). Scores up to `floor` count as equal (round-off).
pub fn prune(
    net: &Network,
    fit: &Samples,
    score: &dyn Fn(&Network) -> f64,
    floor: f64,
    config: &PruneConfig,
) -> Pruned {
    let base = score(net);
    let limit = base * (1.0 + config.slack) + floor;
    let rms_y = (fit.y.iter().map(|y| y * y).sum::<f64>() / fit.y.len().max(1) as f64).sqrt();
    let mut current = net.clone();
    let mut current_score = base;
    let mut dropped = 0;
    let mut attempts = 0;
    // A subset of the samples is enough to rank contributions.
    let probe = {
        let stride = fit.len().div_ceil(400).max(1);
        let mut s = Samples::empty(fit.inputs, fit.outputs);
        for (i, x) in fit.x.chunks_exact(fit.inputs).enumerate().step_by(stride) {
            s.x.extend_from_slice(x);
            s.y.extend_from_slice(&fit.y[i * fit.outputs..(i + 1) * fit.outputs]);
        }
        s
    };
    'passes: for _pass in 0..3 {
        let mut ranked: Vec<(f64, Vec<usize>)> = terms(&current)
            .into_iter()
            .map(|ids| (rms_change(&current, &without(&current, &ids), &probe), ids))
            .filter(|(c, _)| *c <= config.tolerance * rms_y)
            .collect();
        ranked.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let mut kept_any = false;
        for (_, ids) in ranked {
            if attempts >= config.max_attempts {
                break 'passes;
            }
            if ids.iter().all(|&i| current.params()[i] == 0.0) {
                continue;
            }
            attempts += 1;
            let trial = without(&current, &ids);
            let unpolished = config
                .keep_unpolished
                .then(|| score(&trial))
                .filter(|&s| s.is_finite() && s <= limit);
            let (network, s) = match unpolished {
                Some(s) => (trial, s),
                None => {
                    let polished = polish(&trial, &nonzero_mask(&trial), fit, &config.polish);
                    let s = score(&polished.network);
                    (polished.network, s)
                }
            };
            if s.is_finite() && s <= limit {
                current = network;
                current_score = s;
                dropped += 1;
                kept_any = true;
            }
        }
        if !kept_any {
            break;
        }
    }
    Pruned {
        network: current,
        score: current_score,
        dropped,
        attempts,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::network::Architecture;
    use crate::units::UnitCounts;
    use crate::units::UnitKind;

    /// y = 0.5·sin(1.1·g + 0.3·t) + 0.2·t, and the same with a planted 1e-9·cos(g).
    fn planted() -> (Network, Network) {
        let arch = Architecture {
            inputs: 2,
            hidden: vec![UnitCounts::of(&[
                UnitKind::Id,
                UnitKind::Sin,
                UnitKind::Cos,
            ])],
            outputs: 1,
        };
        // Rows id, sin, cos; columns g, t.
        let truth = vec![
            0.0, 1.0, 1.1, 0.3, 0.0, 0.0, // weights
            0.0, 0.0, 0.0, // biases
            0.2, 0.5, 0.0, // output weights
            0.0,
        ];
        let mut noisy = truth.clone();
        noisy[4] = 1.0; // cos(g) …
        noisy[11] = 1e-9; // … with a tiny output weight
        let truth = Network::from_params(arch.clone(), truth).expect("shape");
        let noisy = Network::from_params(arch, noisy).expect("shape");
        (truth, noisy)
    }

    fn samples(net: &Network, g0: f64, g1: f64) -> Samples {
        let mut s = Samples::empty(2, 1);
        for i in 0..6 {
            for j in 0..30 {
                let g = g0 + (g1 - g0) * i as f64 / 5.0;
                let t = 0.1 * j as f64;
                s.x.extend([g, t]);
                s.y.extend(net.forward(&[g, t]));
            }
        }
        s
    }

    fn config() -> PruneConfig {
        PruneConfig {
            tolerance: 0.05,
            slack: 0.02,
            max_attempts: 40,
            polish: PolishConfig::default(),
            keep_unpolished: false,
        }
    }

    /// The first output's MSE on `set`.
    fn mse_of(n: &Network, set: &Samples) -> f64 {
        set.x
            .chunks_exact(set.inputs)
            .zip(&set.y)
            .map(|(x, y)| (n.forward(x)[0] - y).powi(2))
            .sum::<f64>()
            / set.len() as f64
    }

    #[test]
    fn a_planted_tiny_term_goes_and_the_real_ones_stay() {
        let (truth, noisy) = planted();
        let fit = samples(&truth, 0.2, 1.0);
        let edge = samples(&truth, 1.2, 1.4);
        let score = |n: &Network| mse_of(n, &edge);
        let floor = 1e-24;
        let out = prune(&noisy, &fit, &score, floor, &config());
        let p = out.network.params();
        assert_eq!((p[4], p[11]), (0.0, 0.0), "the planted cos term is gone");
        // The id unit's t weight, the sine's weights and both real output weights stay.
        for (i, name) in [
            (1, "id·t"),
            (2, "sin·g"),
            (3, "sin·t"),
            (9, "out id"),
            (10, "out sin"),
        ] {
            assert!(p[i] != 0.0, "{name} was dropped");
        }
        assert!(out.score <= floor, "{:e}", out.score);
        assert_eq!(out.network.nonzero_count(), truth.nonzero_count());
    }

    #[test]
    fn a_drop_within_the_slack_is_kept_unpolished_only_when_asked() {
        let (truth, noisy) = planted();
        let fit = samples(&truth, 0.2, 1.0);
        let edge = samples(&truth, 1.2, 1.4);
        let score = |n: &Network| mse_of(n, &edge);
        // Off the optimum, so that polishing moves the sine's output weight.
        let mut start = noisy.clone();
        start.params_mut()[10] += 1e-6;
        let unpolished = PruneConfig {
            keep_unpolished: true,
            ..config()
        };
        let kept = prune(&start, &fit, &score, 1e-24, &unpolished);
        assert_eq!(
            kept.network.params()[11],
            0.0,
            "the planted cos term is gone"
        );
        for (i, (&a, &b)) in kept.network.params().iter().zip(start.params()).enumerate() {
            if i != 4 && i != 11 {
                assert_eq!(a, b, "parameter {i} moved without polishing");
            }
        }
        let polished = prune(&start, &fit, &score, 1e-24, &config());
        assert_eq!(polished.network.params()[11], 0.0);
        assert!(
            (polished.network.params()[10] - 0.5).abs() < 1e-9,
            "polishing after the drop refits the sine: {}",
            polished.network.params()[10]
        );
    }

    #[test]
    fn a_real_term_is_kept_when_dropping_it_costs_validation() {
        let (truth, _) = planted();
        let fit = samples(&truth, 0.2, 1.0);
        let edge = samples(&truth, 1.2, 1.4);
        let score = |n: &Network| mse_of(n, &edge);
        // Every term tried, however large.
        let all = PruneConfig {
            tolerance: f64::INFINITY,
            ..config()
        };
        let out = prune(&truth, &fit, &score, 1e-24, &all);
        assert_eq!(out.network.nonzero_count(), truth.nonzero_count());
        assert!(out.attempts > 0);
        assert_eq!(out.dropped, 0);
    }
}
