//! Unit swaps: the same network with one hidden unit of one kind made a unit of another kind,
//! every weight kept where it was.
//!
//! A swap is one of symbolic refinement's edits ([`super::refine`]): `sin(z)` becomes `cos(z)`,
//! `exp(z)` becomes `gauss(z)`, and a unit that becomes `id` is its subtree replaced by its
//! child, the linear form `z` that fed it. Only units of one input swap with each other, so
//! the pre-activation rows and outgoing weights carry over one for one.

use crate::network::{Architecture, Network};
use crate::units::{UnitCounts, UnitKind};

/// The kinds of one input a unit may become, in canonical order. Not the reciprocal: a swap
/// cannot know that its unit's input keeps one sign, and a pole inside the feature box is a
/// model the exporter refuses.
pub(super) fn one_input_kinds() -> impl Iterator<Item = UnitKind> {
    UnitKind::ALL
        .into_iter()
        .filter(|&k| k.arity() == 1 && k != UnitKind::Recip)
}

/// Where one unit of a layer sits: its first output column and first pre-activation row.
#[derive(Clone, Copy)]
struct Place {
    output: usize,
    pre: usize,
    width: usize,
}

/// Every unit of `counts` in canonical order, as `(kind, index in its block, place)`.
fn places(counts: &UnitCounts) -> Vec<(UnitKind, usize, Place)> {
    counts
        .blocks()
        .flat_map(|b| {
            (0..b.count).map(move |i| {
                (
                    b.kind,
                    i,
                    Place {
                        output: b.output + i,
                        pre: b.pre + i * b.width(),
                        width: b.width(),
                    },
                )
            })
        })
        .collect()
}

/// `net` with the unit producing output `output` of hidden layer `layer` made a `to` unit;
/// `None` if there is no such unit, either kind takes two inputs, or the kinds are equal.
///
/// The swapped unit goes last in its new kind's block; every other unit keeps its weights.
pub(super) fn swapped(net: &Network, layer: usize, output: usize, to: UnitKind) -> Option<Network> {
    let arch = net.architecture();
    let old = arch.hidden.get(layer)?;
    let (from, index) = old.unit_of_output(output)?;
    if from == to || from.arity() != 1 || to.arity() != 1 {
        return None;
    }
    let mut counts = *old;
    *counts.get_mut(from) -= 1;
    *counts.get_mut(to) += 1;
    let mut hidden = arch.hidden.clone();
    hidden[layer] = counts;
    let mut out = Network::zeros(Architecture {
        hidden,
        ..arch.clone()
    });
    let new_places = places(&counts);
    let place_of = |kind: UnitKind, i: usize| {
        new_places
            .iter()
            .find(|(k, j, _)| *k == kind && *j == i)
            .map(|p| p.2)
    };
    // Old unit → new place.
    let mut moves = Vec::new();
    for (kind, i, p) in places(old) {
        let target = if kind == from && i == index {
            place_of(to, counts.get(to) - 1)
        } else if kind == from && i > index {
            place_of(kind, i - 1)
        } else {
            place_of(kind, i)
        }?;
        moves.push((p, target));
    }
    let (old_shapes, new_shapes) = (net.shapes().to_vec(), out.shapes().to_vec());
    let (src, dst) = (net.params(), out.params_mut());
    for (l, (a, b)) in old_shapes.iter().zip(&new_shapes).enumerate() {
        if l != layer && l != layer + 1 {
            dst[b.weights..b.bias + b.rows].copy_from_slice(&src[a.weights..a.bias + a.rows]);
        }
    }
    let (a, b) = (old_shapes[layer], new_shapes[layer]);
    for &(from_place, to_place) in &moves {
        for k in 0..from_place.width {
            let (r, s) = (from_place.pre + k, to_place.pre + k);
            dst[b.weights + s * b.cols..b.weights + (s + 1) * b.cols]
                .copy_from_slice(&src[a.weights + r * a.cols..a.weights + (r + 1) * a.cols]);
            dst[b.bias + s] = src[a.bias + r];
        }
    }
    let (a, b) = (old_shapes[layer + 1], new_shapes[layer + 1]);
    for row in 0..a.rows {
        for &(from_place, to_place) in &moves {
            dst[b.weights + row * b.cols + to_place.output] =
                src[a.weights + row * a.cols + from_place.output];
        }
        dst[b.bias + row] = src[a.bias + row];
    }
    Some(out)
}

/// Hidden units that reach an output: `(layer, output)` of every unit of one input with a
/// non-zero outgoing weight.
pub(super) fn live_units(net: &Network) -> Vec<(usize, usize)> {
    let shapes = net.shapes();
    let p = net.params();
    let mut out = Vec::new();
    for (l, counts) in net.architecture().hidden.iter().enumerate() {
        let next = shapes[l + 1];
        for (kind, _, place) in places(counts) {
            let used =
                (0..next.rows).any(|r| p[next.weights + r * next.cols + place.output] != 0.0);
            if kind.arity() == 1 && used {
                out.push((l, place.output));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn net() -> Network {
        let arch = Architecture {
            inputs: 2,
            hidden: vec![
                UnitCounts::of(&[UnitKind::Id, UnitKind::Sin, UnitKind::Sin, UnitKind::Mul]),
                UnitCounts::of(&[UnitKind::Id, UnitKind::Exp]),
            ],
            outputs: 2,
        };
        let n = arch.parameter_count();
        let params = (0..n).map(|i| 0.05 * (i as f64 + 1.0).sin()).collect();
        Network::from_params(arch, params).unwrap()
    }

    #[test]
    fn a_swap_changes_one_unit_and_swapping_back_restores_the_function() {
        let n = net();
        let x = [0.4, -1.3];
        // A swap moves the unit to its new kind's block, so compare the function, not the
        // parameter vector.
        let s = swapped(&n, 0, 1, UnitKind::Cos).unwrap();
        assert_eq!(s.architecture().hidden[0].sin, 1);
        assert_eq!(s.architecture().hidden[0].cos, 1);
        assert_ne!(s.forward(&x), n.forward(&x));
        // Swapping back gives the original function (the unit returns to sin's block, last).
        let back = swapped(
            &s,
            0,
            s.architecture().hidden[0].outputs() - 2,
            UnitKind::Sin,
        );
        let back = back.unwrap();
        let (a, b) = (n.forward(&x), back.forward(&x));
        // The two sines trade places, which changes nothing in the function.
        for (u, v) in a.iter().zip(&b) {
            assert!((u - v).abs() < 1e-15, "{u} vs {v}");
        }
        // exp → id in layer 2: the output becomes the exp's argument.
        let lin = swapped(&n, 1, 1, UnitKind::Id).unwrap();
        assert_eq!(lin.architecture().hidden[1].id, 2);
        assert_eq!(lin.nonzero_count(), n.nonzero_count());
        // Products and equal kinds do not swap.
        assert!(swapped(&n, 0, 3, UnitKind::Sin).is_none());
        assert!(swapped(&n, 0, 1, UnitKind::Sin).is_none());
        assert!(swapped(&n, 0, 1, UnitKind::Mul).is_none());
        assert!(swapped(&n, 5, 0, UnitKind::Sin).is_none());
    }

    #[test]
    fn a_swapped_unit_computes_its_new_function_of_the_same_argument() {
        let n = net();
        let x = [0.7, 0.2];
        // The second sine of layer 1 (output 2, pre-activation row 2) becomes a square.
        let s = swapped(&n, 0, 2, UnitKind::Square).unwrap();
        // Recompute the swapped unit's pre-activation from the original weights.
        let shapes = n.shapes();
        let l0 = shapes[0];
        let row = 2;
        let z: f64 = (0..2)
            .map(|c| n.params()[l0.weights + row * l0.cols + c] * x[c])
            .sum::<f64>()
            + n.params()[l0.bias + row];
        // A path that reads the square alone: layer 2's id takes it, the output takes that.
        let mut probe = s.clone();
        let sh = probe.shapes().to_vec();
        let square_out = s.architecture().hidden[0]
            .blocks()
            .find(|b| b.kind == UnitKind::Square);
        let square_out = square_out.unwrap().output;
        for i in sh[1].weights..probe.params().len() {
            probe.params_mut()[i] = 0.0;
        }
        probe.params_mut()[sh[1].weights + square_out] = 1.0;
        probe.params_mut()[sh[2].weights] = 1.0;
        let got = probe.forward(&x)[0];
        assert!((got - z * z).abs() < 1e-14, "{got} vs {}", z * z);
    }

    #[test]
    fn live_units_are_the_one_input_units_an_output_reads() {
        let mut n = net();
        assert_eq!(live_units(&n).len(), 3 + 2);
        // Cut layer 2's exp off from both outputs.
        let out = n.shapes()[2];
        for r in 0..out.rows {
            n.params_mut()[out.weights + r * out.cols + 1] = 0.0;
        }
        assert!(!live_units(&n).contains(&(1, 1)));
    }
}
