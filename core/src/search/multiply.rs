//! Products with an input: the same network with one term of its output multiplied by one of
//! the network's inputs (a task parameter or time), every other weight kept where it was, and
//! the refinement edit that tries them ([`multiply_edit`]).
//!
//! A product is one of symbolic refinement's edits ([`super::refine`]). The law zoo's dev half
//! showed the near miss it is for three times: a law `γ₁·f(…)` that a network without the
//! product wrote as the difference of two nearly equal terms, e.g.
//! `10720·sin(γ₂·t + 9.3e-5·γ₁ − 1.571) + 10720·cos(γ₂·t)` for `γ₁·sin(γ₂·t)` (a finite
//! difference in γ₁), or as `0.401·exp(1.05·γ₁ − 4·t)` plus corrections for `γ₁·e^(−4t)`.
//! Multiplying the right term by γ₁ and re-polishing turns such a network into the law.
//!
//! The edit appends one hidden layer to the network: an identity unit per output carries the
//! rest of that output unchanged, and a product unit multiplies the chosen term (or, for a
//! network of one output, the whole output) by the input, which one more identity unit in
//! every earlier layer carries forward. The output layer adds the two. Every other unit keeps
//! its weights, so before polishing the network computes the old outputs with the term
//! multiplied by the input.
//!
//! The edit tries every term (with the rest of the output and without it) and the whole
//! output, times every input, polishes each, keeps the best if it at least halves the score,
//! and drops terms again; twice at most (γ₁·γ₂·t needs two products). It runs on the simplest
//! points of each network's front, and judges by the score a finalist ranks by, the level
//! check included: see docs/training.md, step 8.

use super::data::SearchData;
use super::polish::{best_polished, nonzero_mask, PolishConfig};
use super::prune::{prune, PruneConfig};
use super::SearchConfig;
use crate::model::FrontEntry;
use crate::network::{Architecture, LayerShape, Network};
use crate::units::{UnitCounts, UnitKind};

/// Rounds of products with an input, each followed by term drops (γ₁·γ₂·f needs two).
const PRODUCT_ROUNDS: usize = 2;

/// A product is kept only if it at least halves the score (above the floor): it adds
/// parameters, so it has to be clearly better, as a unit swap has to be.
const PRODUCT_GAIN: f64 = 0.5;

/// Which part of a network's output the product multiplies.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Factor {
    /// The term of the last hidden layer's output `usize` in every output that reads it,
    /// the rest of each output kept beside the product.
    Term(usize),
    /// That term alone: the rest of the outputs dropped.
    Alone(usize),
    /// The whole output (networks of one output only).
    Whole,
}

impl Factor {
    /// The last hidden layer's output the product multiplies, if one term.
    fn term(self) -> Option<usize> {
        match self {
            Factor::Term(o) | Factor::Alone(o) => Some(o),
            Factor::Whole => None,
        }
    }

    /// Whether the rest of each output stays beside the product.
    fn keeps_rest(self) -> bool {
        matches!(self, Factor::Term(_))
    }
}

/// Old place → new place of every pre-activation row and every output of a layer that gains
/// one identity unit (it goes last in the identity block).
struct Grown {
    counts: UnitCounts,
    /// New output index of each old output.
    outputs: Vec<usize>,
    /// New pre-activation row of each old row.
    rows: Vec<usize>,
    /// The added identity unit's output and pre-activation row.
    carrier: (usize, usize),
}

fn grown(old: &UnitCounts) -> Grown {
    debug_assert_eq!(UnitKind::ALL[0], UnitKind::Id);
    let mut counts = *old;
    counts.id += 1;
    // Only the identity block is longer; it comes first, so every other unit moves by one.
    let shift = |i: usize, first_after_id: usize| if i < first_after_id { i } else { i + 1 };
    Grown {
        outputs: (0..old.outputs()).map(|o| shift(o, old.id)).collect(),
        rows: (0..old.pre_activations())
            .map(|r| shift(r, old.id))
            .collect(),
        carrier: (old.id, old.id),
        counts,
    }
}

/// The units of the last hidden layer that some output reads: their output indices.
pub(super) fn read_terms(net: &Network) -> Vec<usize> {
    let Some(last) = net.architecture().hidden.last() else {
        return Vec::new();
    };
    let Some(&out) = net.shapes().last() else {
        return Vec::new();
    };
    let p = net.params();
    (0..last.outputs())
        .filter(|&o| (0..out.rows).any(|r| p[out.weights + r * out.cols + o] != 0.0))
        .collect()
}

/// `net` with `factor` multiplied by input `input`, and the mask of its free parameters: the
/// non-zero ones and every bias, so that an offset (`(γ + c)·f`) or a phase can grow where the
/// old network had pruned one. `None` if the network has no hidden layer, the input or the
/// term does not exist, or `Whole` is asked of a network with more than one output.
pub(super) fn multiplied(
    net: &Network,
    factor: Factor,
    input: usize,
) -> Option<(Network, Vec<bool>)> {
    let arch = net.architecture();
    let depth = arch.hidden.len();
    let last = arch.hidden.last()?;
    if input >= arch.inputs {
        return None;
    }
    match factor.term() {
        Some(o) if o >= last.outputs() => return None,
        None if arch.outputs != 1 => return None,
        _ => {}
    }
    let layers: Vec<Grown> = arch.hidden.iter().map(grown).collect();
    let m = arch.outputs;
    let product = UnitCounts {
        id: m,
        mul: 1,
        ..UnitCounts::default()
    };
    let mut hidden: Vec<UnitCounts> = layers.iter().map(|g| g.counts).collect();
    hidden.push(product);
    let mut out = Network::zeros(Architecture {
        inputs: arch.inputs,
        hidden,
        outputs: m,
    });
    let (old_shapes, new_shapes) = (net.shapes().to_vec(), out.shapes().to_vec());
    let src = net.params();
    let dst = out.params_mut();
    copy_hidden_layers(&layers, [&old_shapes, &new_shapes], input, src, dst);
    // The product layer: rows 0..m the identity units (the rest of each output), then the
    // product's two rows (the carried input, the factor).
    let (a, b) = (old_shapes[depth], new_shapes[depth]);
    let lastg = &layers[depth - 1];
    if factor.keeps_rest() {
        for r in 0..m {
            for c in 0..a.cols {
                if factor.term() != Some(c) {
                    dst[b.weights + r * b.cols + lastg.outputs[c]] =
                        src[a.weights + r * a.cols + c];
                }
            }
            dst[b.bias + r] = src[a.bias + r];
        }
    }
    let (carried, factor_row) = (m, m + 1);
    dst[b.weights + carried * b.cols + lastg.carrier.0] = 1.0;
    match factor.term() {
        Some(o) => dst[b.weights + factor_row * b.cols + lastg.outputs[o]] = 1.0,
        None => {
            for c in 0..a.cols {
                dst[b.weights + factor_row * b.cols + lastg.outputs[c]] = src[a.weights + c];
            }
            dst[b.bias + factor_row] = src[a.bias];
        }
    }
    // The output layer: each output adds its identity unit and the product, weighted as the
    // term was (the whole output: 1).
    let b = new_shapes[depth + 1];
    let product_output = m;
    for r in 0..m {
        if factor.keeps_rest() {
            dst[b.weights + r * b.cols + r] = 1.0;
        }
        dst[b.weights + r * b.cols + product_output] = match factor.term() {
            Some(o) => src[a.weights + r * a.cols + o],
            None => 1.0,
        };
    }
    let mask = free_mask(&out, depth, m, factor.keeps_rest());
    Some((out, mask))
}

/// Copies the hidden layers of `src` into the grown network's `dst`: old rows to their new
/// places, old columns to the previous layer's new outputs, and the carrier of `input`.
fn copy_hidden_layers(
    layers: &[Grown],
    [old_shapes, new_shapes]: [&[LayerShape]; 2],
    input: usize,
    src: &[f64],
    dst: &mut [f64],
) {
    for (l, g) in layers.iter().enumerate() {
        let (a, b) = (old_shapes[l], new_shapes[l]);
        let col = |c: usize| if l == 0 { c } else { layers[l - 1].outputs[c] };
        for (r, &s) in g.rows.iter().enumerate() {
            for c in 0..a.cols {
                dst[b.weights + s * b.cols + col(c)] = src[a.weights + r * a.cols + c];
            }
            dst[b.bias + s] = src[a.bias + r];
        }
        let from = if l == 0 {
            input
        } else {
            layers[l - 1].carrier.0
        };
        dst[b.weights + g.carrier.1 * b.cols + from] = 1.0;
    }
}

/// The parameters polishing may move in the grown network: its non-zero weights and every
/// bias of the hidden and product layers, but not the identity units that died when the rest
/// of the output moved into the product (`keeps_rest` false).
fn free_mask(out: &Network, depth: usize, m: usize, keeps_rest: bool) -> Vec<bool> {
    let new_shapes = out.shapes();
    let mut mask = nonzero_mask(out);
    for s in &new_shapes[..depth + 1] {
        mask[s.bias_range()].iter_mut().for_each(|f| *f = true);
    }
    // Dead identity units (the rest moved into the product, or dropped) stay dead.
    if !keeps_rest {
        mask[new_shapes[depth].bias_range()][..m]
            .iter_mut()
            .for_each(|f| *f = false);
    }
    mask
}

/// How refinement's products judge a network: its validation score, or its level score where
/// the level check applies and that is larger (as a finalist is ranked). A product fixes the
/// near miss the level check exists for, a function of a parameter pinned at its grid
/// levels (`sin(0.316·γ₁ + 1.4)` for `γ₁`), which the edge score alone does not see.
pub(super) type Judge<'a> = dyn Fn(&Network) -> f64 + Sync + 'a;

/// The best of at most `budget` products of a term (or the whole output) of `net` with an
/// input, each polished: its score by `judge`, the network, and the number tried.
pub(super) fn best_product(
    net: &Network,
    budget: usize,
    data: &SearchData,
    floor: f64,
    polish_config: &PolishConfig,
    judge: &Judge<'_>,
) -> Option<(f64, Network, usize)> {
    let mut factors: Vec<Factor> = read_terms(net)
        .into_iter()
        .flat_map(|o| [Factor::Term(o), Factor::Alone(o)])
        .collect();
    if net.outputs() == 1 {
        factors.push(Factor::Whole);
    }
    let trials: Vec<(Network, Vec<bool>)> = factors
        .iter()
        .flat_map(|&f| (0..net.inputs()).filter_map(move |k| multiplied(net, f, k)))
        .take(budget)
        .collect();
    let tried = trials.len();
    best_polished(trials, &data.fit, polish_config, judge, floor).map(|(s, n)| (s, n, tried))
}

/// Products of one candidate with inputs, each followed by drops, all judged by `judge`.
/// `None` if no product was kept.
pub(super) fn multiply_edit(
    start: Network,
    data: &SearchData,
    floor: f64,
    config: &SearchConfig,
    drops: &PruneConfig,
    judge: &Judge<'_>,
) -> Option<Network> {
    let mut current_score = judge(&start);
    let mut current = start;
    let mut changed = false;
    let mut budget = config.refine_attempts;
    for _ in 0..PRODUCT_ROUNDS {
        let Some((s, net, tried)) =
            best_product(&current, budget, data, floor, &drops.polish, judge)
        else {
            break;
        };
        budget -= tried;
        if s.max(floor) >= current_score.max(floor) * PRODUCT_GAIN {
            break;
        }
        let after = prune(&net, &data.fit, judge, floor, drops);
        (current, current_score) = (after.network, after.score);
        changed = true;
        if budget == 0 {
            break;
        }
    }
    changed.then_some(current)
}

/// Indices of the `count` simplest points of the front of `finalists`.
pub(super) fn simplest(finalists: &[FrontEntry], floor: f64, count: usize) -> Vec<usize> {
    let points: Vec<super::front::Point> = finalists
        .iter()
        .map(|e| super::front::Point {
            complexity: e.complexity,
            error: e.score,
        })
        .collect();
    let mut out = super::front::front(&points, floor);
    out.truncate(count);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn net(outputs: usize) -> Network {
        let arch = Architecture {
            inputs: 3,
            hidden: vec![
                UnitCounts::of(&[UnitKind::Id, UnitKind::Sin, UnitKind::Mul]),
                UnitCounts::of(&[UnitKind::Id, UnitKind::Cos, UnitKind::Exp]),
            ],
            outputs,
        };
        let n = arch.parameter_count();
        let params = (0..n).map(|i| 0.3 * (i as f64 + 1.0).sin()).collect();
        Network::from_params(arch, params).unwrap()
    }

    /// The outputs of `net`'s last hidden layer at `x`, read by a probe network.
    fn last_layer(net: &Network, x: &[f64]) -> Vec<f64> {
        let arch = net.architecture();
        let k = arch.hidden.last().unwrap().outputs();
        (0..k)
            .map(|o| {
                let mut probe = net.clone();
                let s = *probe.shapes().last().unwrap();
                for i in s.weights..probe.params().len() {
                    probe.params_mut()[i] = 0.0;
                }
                probe.params_mut()[s.weights + o] = 1.0;
                probe.forward(x)[0]
            })
            .collect()
    }

    #[test]
    fn a_term_times_an_input_is_the_old_output_with_that_term_multiplied() {
        for outputs in [1, 2] {
            let n = net(outputs);
            let x = [0.4, -1.3, 0.8];
            let before = n.forward(&x);
            let units = last_layer(&n, &x);
            let s = *n.shapes().last().unwrap();
            for term in read_terms(&n) {
                for input in 0..3 {
                    let (m, mask) = multiplied(&n, Factor::Term(term), input).unwrap();
                    assert_eq!(mask.len(), m.params().len());
                    assert_eq!(m.architecture().hidden.len(), 3);
                    let after = m.forward(&x);
                    for r in 0..outputs {
                        let w = n.params()[s.weights + r * s.cols + term];
                        let want = before[r] + w * units[term] * (x[input] - 1.0);
                        assert!((after[r] - want).abs() < 1e-12, "{} vs {want}", after[r]);
                    }
                }
            }
        }
    }

    #[test]
    fn the_whole_output_times_an_input() {
        let n = net(1);
        let x = [0.2, 0.5, -0.7];
        let (m, mask) = multiplied(&n, Factor::Whole, 1).unwrap();
        let got = m.forward(&x)[0];
        let want = n.forward(&x)[0] * x[1];
        assert!((got - want).abs() < 1e-12, "{got} vs {want}");
        // The dead identity unit's bias is not freed.
        let s = m.shapes()[2];
        assert!(!mask[s.bias]);
        assert!(mask[s.bias + 1]);
        assert!(multiplied(&net(2), Factor::Whole, 0).is_none());
    }

    #[test]
    fn missing_parts_are_refused_and_biases_are_free() {
        let n = net(1);
        assert!(multiplied(&n, Factor::Term(3), 0).is_none());
        assert!(multiplied(&n, Factor::Term(0), 3).is_none());
        let (m, mask) = multiplied(&n, Factor::Term(1), 2).unwrap();
        for s in &m.shapes()[..3] {
            assert!(mask[s.bias_range()].iter().all(|&f| f));
        }
        // Nothing else that is zero is free.
        let out = *m.shapes().last().unwrap();
        for (i, (&free, &p)) in mask.iter().zip(m.params()).enumerate().take(out.weights) {
            let is_bias = m.shapes()[..3].iter().any(|s| s.bias_range().contains(&i));
            if !is_bias {
                assert_eq!(free, p != 0.0, "parameter {i}");
            }
        }
        let none = Network::zeros(Architecture {
            inputs: 2,
            hidden: Vec::new(),
            outputs: 1,
        });
        assert!(multiplied(&none, Factor::Whole, 0).is_none());
    }
}
