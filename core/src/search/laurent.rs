//! Laurent monomials: the polynomial stage's second basis, where a monomial may divide by an
//! input that keeps one sign over the feature box and time range (`γ/t`, `γ₁/(γ₂·t²)`, the
//! quotients of the Feynman laws), and the network of reciprocal, identity and product units
//! that computes such a polynomial exactly.
//!
//! Only an input whose box excludes 0 is inverted, so every monomial is finite wherever the
//! model is used and the exporter's interval proof can show it; the stage itself
//! ([`super::polynomial`]) fits and eliminates over this basis as over the plain one.

use super::polynomial::{polynomial_network, prefixed_network, Polynomial, MAX_BASIS};
use crate::network::Network;
use crate::units::UnitCounts;

/// The exponents of every Laurent monomial of degree `|e|₁` from 1 to `degree`, where input
/// `i` may have a negative exponent only if `invertible[i]`: lowest degree first, then in
/// lexicographic order of the exponents (descending).
pub fn laurent_monomials(invertible: &[bool], degree: usize) -> Vec<Vec<i8>> {
    let mut out = Vec::new();
    for d in 1..=degree {
        let mut current = vec![0i8; invertible.len()];
        push_laurent(&mut out, &mut current, invertible, 0, d);
    }
    out
}

fn push_laurent(
    out: &mut Vec<Vec<i8>>,
    current: &mut [i8],
    invertible: &[bool],
    at: usize,
    left: usize,
) {
    let top = i8::try_from(left).unwrap_or(i8::MAX);
    if at + 1 == current.len() {
        current[at] = top;
        out.push(current.to_vec());
        if top > 0 && invertible[at] {
            current[at] = -top;
            out.push(current.to_vec());
        }
        current[at] = 0;
        return;
    }
    let low = if invertible[at] { -top } else { 0 };
    for e in (low..=top).rev() {
        current[at] = e;
        push_laurent(
            out,
            current,
            invertible,
            at + 1,
            left - usize::from(e.unsigned_abs()),
        );
    }
    current[at] = 0;
}

/// The Laurent basis of [`laurent_monomials`] at `degree`, lowered until it has at most
/// [`MAX_BASIS`] monomials, with the degree it has.
pub fn laurent_basis(invertible: &[bool], degree: usize) -> (usize, Vec<Vec<i8>>) {
    let mut d = degree;
    loop {
        let basis = laurent_monomials(invertible, d);
        if d <= 1 || basis.len() <= MAX_BASIS {
            return (d, basis);
        }
        d -= 1;
    }
}

/// A network of `inputs` inputs that computes `poly`, whose monomials may have negative
/// exponents: a first layer of identity units (the inputs some monomial raises to a positive
/// power) and reciprocal units (those it raises to a negative one), then the network of
/// [`polynomial_network`] over those values. `None` without terms.
pub fn laurent_network(inputs: usize, poly: &Polynomial) -> Option<Network> {
    let used = |keep: fn(i8) -> bool| -> Vec<usize> {
        (0..inputs)
            .filter(|&i| poly.terms.iter().any(|e| keep(e[i])))
            .collect()
    };
    let (plain, inverted) = (used(|k| k > 0), used(|k| k < 0));
    if inverted.is_empty() {
        return polynomial_network(inputs, poly);
    }
    let atoms = plain.len() + inverted.len();
    let terms = poly
        .terms
        .iter()
        .map(|e| {
            let up = plain.iter().map(|&i| e[i].max(0));
            up.chain(inverted.iter().map(|&i| e[i].min(0).saturating_neg()))
                .collect()
        })
        .collect();
    let inner = polynomial_network(
        atoms,
        &Polynomial {
            terms,
            ..poly.clone()
        },
    )?;
    let first = UnitCounts {
        id: plain.len(),
        recip: inverted.len(),
        ..UnitCounts::default()
    };
    let mut net = prefixed_network(inputs, &[first], &inner);
    let shapes = net.shapes().to_vec();
    let p = net.params_mut();
    for (row, &i) in plain.iter().chain(&inverted).enumerate() {
        p[shapes[0].weights + row * shapes[0].cols + i] = 1.0;
    }
    Some(net)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_laurent_basis_divides_only_by_inputs_of_one_sign() {
        // Two inputs, both invertible: the lattice points of the L1 ball of radius d but 0.
        let both = laurent_monomials(&[true, true], 3);
        assert_eq!(both.len(), 2 * 3 * 3 + 2 * 3);
        let mut sorted = both.clone();
        sorted.sort();
        sorted.dedup();
        assert_eq!(sorted.len(), both.len());
        assert!(both.contains(&vec![1, -2]) && both.contains(&vec![-1, -1]));
        // Only the first invertible: the second's exponents stay non-negative.
        let first = laurent_monomials(&[true, false], 3);
        assert!(first.iter().all(|e| e[1] >= 0));
        assert!(first.contains(&vec![-3, 0]) && first.contains(&vec![-1, 2]));
        let degrees: Vec<usize> = first
            .iter()
            .map(|e| e.iter().map(|k| usize::from(k.unsigned_abs())).sum())
            .collect();
        assert!(degrees.windows(2).all(|w| w[0] <= w[1]));
        assert!(laurent_basis(&[true; 3], 6).1.len() <= MAX_BASIS);
        assert_eq!(laurent_basis(&[true, true], 6).0, 6);
    }

    #[test]
    fn a_network_of_reciprocals_computes_its_laurent_polynomial() {
        let poly = Polynomial {
            terms: vec![vec![1, -1, -2], vec![0, 0, 1], vec![-1, 0, 0]],
            coefficients: vec![vec![0.25, -1.5, 2.0]],
            intercepts: vec![0.5],
        };
        let net = laurent_network(3, &poly).unwrap();
        assert_eq!(net.architecture().hidden[0].recip, 3);
        for x in [[0.3, 1.7, 0.9], [1.5, 0.2, 2.4], [2.1, 3.0, 1.6]] {
            let want = 0.5 + 0.25 * x[0] / (x[1] * x[2] * x[2]) - 1.5 * x[2] + 2.0 / x[0];
            let got = net.forward(&x)[0];
            assert!((want - got).abs() < 1e-12, "{x:?}: {want} against {got}");
        }
    }
}
