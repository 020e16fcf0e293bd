//! The closed-form finalists: for every network, the polynomials and Laurent polynomials of its
//! inputs chosen by least squares ([`super::polynomial`], [`super::laurent`]), each written as a
//! network and finished like a bracket finalist, to compete on the same front as every other
//! finalist.

use rayon::prelude::*;

use super::bracket::{finish, finite_by_network, Finalist};
use super::data::SearchData;
use super::laurent::{laurent_basis, laurent_network};
use super::polynomial::{backward_elimination, basis_degree, monomials, Polynomial};
use super::SearchConfig;
use crate::model::FrontEntry;

/// One network of the merged search, as the polynomial stage needs it.
pub(super) struct Fittable<'a> {
    /// The search's samples of the network.
    pub data: &'a SearchData,
    /// The model outputs it produces.
    pub outputs: &'a [usize],
    /// Its round-off floor.
    pub floor: f64,
    /// Per input (the task parameters, then time): whether it keeps one sign over the feature
    /// box and the time range, so that a negative power of it is finite wherever the model is
    /// used.
    pub invertible: &'a [bool],
}

/// The basis a polynomial finalist came from, with its degree.
#[derive(Clone, Copy)]
enum Basis {
    /// Monomials with non-negative exponents ([`monomials`]).
    Plain(usize),
    /// Laurent monomials ([`super::laurent::laurent_monomials`]).
    Laurent(usize),
}

/// The polynomial finalists of every network, in network order, each network's by size.
/// `families` keys the level check's random streams apart from every other stage's.
pub(super) fn polynomial_finalists(
    networks: &[Fittable<'_>],
    config: &SearchConfig,
    families: usize,
) -> Vec<Vec<FrontEntry>> {
    let jobs: Vec<(usize, Polynomial, Basis)> = networks
        .iter()
        .enumerate()
        .flat_map(|(g, n)| {
            let inputs = n.data.fit.inputs;
            let degree = basis_degree(inputs, config.polynomial_degree);
            let plain = backward_elimination(
                &monomials(inputs, degree),
                &n.data.fit,
                config.polynomial_terms,
            )
            .into_iter()
            .map(move |poly| (g, poly, Basis::Plain(degree)));
            // Where some input keeps one sign, a second elimination over the monomials that
            // may divide by it; its subsets without a negative power are the first's kind.
            let laurent = if n.invertible.iter().any(|&v| v) {
                let (degree, basis) = laurent_basis(n.invertible, config.polynomial_degree);
                backward_elimination(&basis, &n.data.fit, config.polynomial_terms)
                    .into_iter()
                    .filter(|poly| poly.terms.iter().flatten().any(|&k| k < 0))
                    .map(|poly| (g, poly, Basis::Laurent(degree)))
                    .collect()
            } else {
                Vec::new()
            };
            plain.chain(laurent)
        })
        .collect();
    let entries: Vec<(usize, Option<FrontEntry>)> = jobs
        .par_iter()
        .map(|(g, poly, basis)| {
            let n = &networks[*g];
            let Some(net) = laurent_network(n.data.fit.inputs, poly) else {
                return (*g, None);
            };
            let size = poly.terms.len();
            let (stream, family) = match basis {
                Basis::Plain(d) => (3, format!("polynomial of degree ≤ {d}, {size} terms")),
                Basis::Laurent(d) => (
                    4,
                    format!("Laurent polynomial of degree ≤ {d}, {size} terms"),
                ),
            };
            let finalist = Finalist {
                outputs: n.outputs,
                floor: n.floor,
                restart: ((families + stream) << 16) + size,
                family,
                l1: 0.0,
                start: size,
            };
            (*g, Some(finish(&net, n.data, config, &finalist)))
        })
        .collect();
    finite_by_network(networks.len(), entries)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::Samples;

    /// The search's samples of `law` over γ in [0.2, 1] (inner) and [1.2, 1.4] (edge).
    fn data(law: &dyn Fn(f64, f64) -> f64) -> SearchData {
        let grid = |g0: f64, g1: f64| {
            let mut s = Samples::empty(2, 1);
            for i in 0..5 {
                for j in 0..40 {
                    let g = g0 + (g1 - g0) * f64::from(i) / 4.0;
                    let t = f64::from(j) / 39.0;
                    s.x.extend([g, t]);
                    s.y.push(law(g, t));
                }
            }
            s
        };
        let fit = grid(0.2, 1.0);
        SearchData {
            steps: fit.clone(),
            edge: grid(1.2, 1.4),
            all: fit.clone(),
            fit,
            faces: Vec::new(),
            cancellation_limit: 0.0,
        }
    }

    /// The entry with the fewest parameters among those that fit the edge to round-off.
    fn simplest_at_round_off(entries: &[FrontEntry]) -> &FrontEntry {
        entries
            .iter()
            .filter(|e| e.score < 1e-20)
            .min_by_key(|e| e.complexity)
            .expect("an entry at round-off")
    }

    #[test]
    fn a_polynomial_law_becomes_a_finalist_at_round_off() {
        let law = |g: f64, t: f64| 2.0 * g * t.powi(3) - 1.5 * t + 0.25;
        let d = data(&law);
        let config = SearchConfig::standard();
        let networks = [Fittable {
            data: &d,
            outputs: &[0],
            floor: 1e-26,
            invertible: &[false, false],
        }];
        let entries = polynomial_finalists(&networks, &config, 6);
        assert_eq!(entries.len(), 1);
        // The simplest entry at round-off is the law's network: γ·t³ in three layers of
        // products and carriers, and t.
        let best = simplest_at_round_off(&entries[0]);
        assert!(
            best.family.starts_with("polynomial of degree ≤ 6"),
            "{}",
            best.family
        );
        assert!(best.complexity <= 14, "{best:?}");
    }

    #[test]
    fn a_quotient_law_becomes_a_laurent_finalist_at_round_off() {
        // 3γ/t on the time range [1, 2] (the samples' t moved by 1 after the law saw it): no
        // polynomial states it, a Laurent monomial does.
        let mut d = data(&|g, t| 3.0 * g / (1.0 + t));
        for s in [&mut d.fit, &mut d.steps, &mut d.edge, &mut d.all] {
            for x in s.x.chunks_exact_mut(2) {
                x[1] += 1.0;
            }
        }
        let config = SearchConfig::standard();
        let floor = 1e-26;
        let networks = [Fittable {
            data: &d,
            outputs: &[0],
            floor,
            invertible: &[true, true],
        }];
        let entries = polynomial_finalists(&networks, &config, 6);
        let best = simplest_at_round_off(&entries[0]);
        assert!(
            best.family.starts_with("Laurent polynomial"),
            "{}",
            best.family
        );
        let net = best.network_for(2);
        let got = net.forward(&[1.7, 2.5])[0];
        assert!((got - 3.0 * 1.7 / 2.5).abs() < 1e-9, "{got}");
        // Without an input of one sign there is no Laurent finalist.
        let networks = [Fittable {
            invertible: &[false, false],
            ..networks[0]
        }];
        let entries = polynomial_finalists(&networks, &config, 6);
        assert!(entries[0].iter().all(|e| !e.family.starts_with("Laurent")));
    }
}
