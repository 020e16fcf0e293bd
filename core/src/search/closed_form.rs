//! The closed-form finalists: for every network, the polynomials and Laurent polynomials of its
//! inputs chosen by least squares ([`super::polynomial`], [`super::laurent`]), those of the
//! outputs' reciprocals ([`super::rational`]) and, last, those of the scaled bases
//! ([`super::scaled`]), each written as a network and finished like a bracket finalist, to
//! compete on the same front as every other finalist.

use std::sync::{Mutex, PoisonError};

use rayon::prelude::*;

use super::bracket::{finish_closed_form, finite_by_network, Finalist};
use super::data::SearchData;
use super::laurent::{laurent_basis, laurent_network};
use super::polynomial::{
    backward_elimination, backward_elimination_weighted, basis_degree, monomials, Polynomial,
};
use super::rational::{finite_over, rational_network, reciprocal_samples};
use super::scaled::{
    best_scales, extended, scaled_basis, scaled_network, uses_factor, Factor, Scaled, SCALED_DEGREE,
};
use super::small_subsets::best_small_subsets_weighted;
use super::SearchConfig;
use crate::data::Samples;
use crate::domain::Interval;
use crate::model::FrontEntry;

/// One network of the merged search, as the closed-form stage needs it.
pub(super) struct Fittable<'a> {
    /// The search's samples of the network.
    pub data: &'a SearchData,
    /// The model outputs it produces.
    pub outputs: &'a [usize],
    /// Its round-off floor.
    pub floor: f64,
    /// Where the model is used: the feature box, then the time range. An input whose interval
    /// excludes 0 may be divided by; a reciprocal finalist must be proved finite over it.
    pub domain: &'a [Interval],
}

/// Where a closed-form finalist came from.
#[derive(Clone, Copy)]
struct Source {
    /// The Laurent basis ([`laurent_basis`]), not the plain monomials ([`monomials`]).
    laurent: bool,
    /// The basis's degree.
    degree: usize,
    /// One of [`best_small_subsets`], not of backward elimination.
    best: bool,
    /// Fitted to the reciprocal of the outputs ([`super::rational`]).
    reciprocal: bool,
    /// The scaled basis of this factor ([`super::scaled`]).
    scaled: Option<Scaled>,
}

impl Source {
    /// The level check's random stream, apart from every other source's and stage's.
    fn stream(self) -> usize {
        if let Some(scaled) = self.scaled {
            let factor = match scaled.factor {
                Factor::Periodic => 0,
                Factor::Exponential => 2,
            };
            return 8 + factor + usize::from(self.best);
        }
        match (self.reciprocal, self.laurent, self.best) {
            (false, false, _) => 3,
            (false, true, false) => 4,
            (false, true, true) => 5,
            (true, _, false) => 6,
            (true, _, true) => 7,
        }
    }

    /// The family name on the front.
    fn family(self, size: usize) -> String {
        let of = if self.reciprocal {
            "reciprocal of a "
        } else {
            ""
        };
        let kind = if self.laurent {
            "Laurent polynomial"
        } else {
            "polynomial"
        };
        let best = if self.best { "best " } else { "" };
        if let Some(scaled) = self.scaled {
            return format!(
                "polynomial in the inputs and {} of degree ≤ {}, {best}{size} terms",
                scaled.label(),
                self.degree
            );
        }
        format!("{of}{kind} of degree ≤ {}, {best}{size} terms", self.degree)
    }
}

/// Backward elimination's subsets of `basis` on `s`, then the best small subsets not among
/// them (`true` marks those): a few demonstrations can alias the law's monomial out of
/// elimination's start ([`super::small_subsets`]).
fn subsets(
    basis: &[Vec<i8>],
    s: &Samples,
    terms: usize,
    weights: Option<&[f64]>,
) -> Vec<(Polynomial, bool)> {
    let eliminated = backward_elimination_weighted(basis, s, terms, weights);
    let best: Vec<Polynomial> = best_small_subsets_weighted(basis, s, weights)
        .into_iter()
        .filter(|p| eliminated.iter().all(|q| q.terms != p.terms))
        .collect();
    let tagged = |polys: Vec<Polynomial>, b: bool| polys.into_iter().map(move |p| (p, b));
    tagged(eliminated, false)
        .chain(tagged(best, true))
        .collect()
}

/// Every closed-form candidate of one network: the plain polynomials; where some input keeps
/// one sign, the Laurent polynomials that divide by one (those that do not are the plain
/// kind); where every output keeps one sign on the inner demonstrations, the polynomials of
/// the richer basis fitted to the outputs' reciprocals.
fn candidates(n: &Fittable<'_>, config: &SearchConfig) -> Vec<(Polynomial, Source)> {
    let (fit, terms) = (&n.data.fit, config.polynomial_terms);
    let degree = basis_degree(fit.inputs, config.polynomial_degree);
    let plain = monomials(fit.inputs, degree);
    let source = |laurent, degree, best, reciprocal| Source {
        laurent,
        degree,
        best,
        reciprocal,
        scaled: None,
    };
    let mut out: Vec<(Polynomial, Source)> = backward_elimination(&plain, fit, terms)
        .into_iter()
        .map(|p| (p, source(false, degree, false, false)))
        .collect();
    let invertible: Vec<bool> = n
        .domain
        .iter()
        .map(|&[lo, hi]| lo > 0.0 || hi < 0.0)
        .collect();
    let laurent = invertible
        .iter()
        .any(|&v| v)
        .then(|| laurent_basis(&invertible, config.polynomial_degree));
    if let Some((d, basis)) = &laurent {
        let divides = |p: &Polynomial| p.terms.iter().flatten().any(|&k| k < 0);
        out.extend(
            subsets(basis, fit, terms, None)
                .into_iter()
                .filter(|(p, _)| divides(p))
                .map(|(p, best)| (p, source(true, *d, best, false))),
        );
    }
    if let Some(reciprocal) = reciprocal_samples(fit) {
        let (is_laurent, d, basis) = match laurent {
            Some((d, basis)) => (true, d, basis),
            None => (false, degree, plain),
        };
        // Noise δ in y is δ/y² in 1/y: weighting each row by y⁴ (the inverse of that
        // variance, averaged over outputs) keeps the rows where |y| is small from ruling.
        let weights: Vec<f64> = reciprocal
            .y
            .chunks(reciprocal.outputs.max(1))
            .map(|r| r.len() as f64 / r.iter().map(|v| v.powi(4)).sum::<f64>())
            .collect();
        out.extend(
            subsets(&basis, &reciprocal, terms, Some(&weights))
                .into_iter()
                .map(|(p, best)| (p, source(is_laurent, d, best, true))),
        );
    }
    out
}

/// The scaled candidates of one network ([`super::scaled`]): for each factor worth a basis,
/// backward elimination's subsets and the best small subsets that use the factor.
fn scaled_candidates(
    n: &Fittable<'_>,
    config: &SearchConfig,
    heartbeat: &(dyn Fn() + Sync),
) -> Vec<(Polynomial, Source)> {
    let fit = &n.data.fit;
    let mut out = Vec::new();
    for scaled in best_scales(fit, heartbeat) {
        let basis = scaled_basis(fit.inputs, scaled.factor, SCALED_DEGREE);
        let samples = extended(fit, &scaled, 1);
        out.extend(
            subsets(&basis, &samples, config.polynomial_terms, None)
                .into_iter()
                .filter(|(p, _)| uses_factor(fit.inputs, p))
                .map(|(p, best)| {
                    let source = Source {
                        laurent: false,
                        degree: SCALED_DEGREE,
                        best,
                        reciprocal: false,
                        scaled: Some(scaled),
                    };
                    (p, source)
                }),
        );
    }
    out
}

/// Called with the closed-form finalists finished so far, per network, after each one.
pub(super) type Progress<'a> = &'a (dyn Fn(&[Vec<FrontEntry>]) + Sync);

/// The closed-form finalists of every network, in network order, each network's by source
/// and size. `families` keys the level check's random streams apart from every other stage's.
///
/// They are computed fewest terms first, so that `progress` (the search's checkpoints) holds
/// a law of one or two monomials long before the largest fits are polished; the result does
/// not depend on that order.
pub(super) fn polynomial_finalists(
    networks: &[Fittable<'_>],
    config: &SearchConfig,
    families: usize,
    progress: Option<Progress<'_>>,
    heartbeat: &(dyn Fn() + Sync),
) -> Vec<Vec<FrontEntry>> {
    let so_far = Mutex::new(vec![Vec::new(); networks.len()]);
    let run = |jobs: Vec<Vec<(Polynomial, Source)>>| {
        let jobs: Vec<(usize, Polynomial, Source)> = jobs
            .into_iter()
            .enumerate()
            .flat_map(|(g, js)| js.into_iter().map(move |(p, source)| (g, p, source)))
            .collect();
        let mut order: Vec<usize> = (0..jobs.len()).collect();
        order.sort_by_key(|&j| jobs[j].1.terms.len());
        let mut entries: Vec<(usize, usize, Option<FrontEntry>)> = order
            .par_iter()
            .map(|&j| {
                let (g, poly, source) = &jobs[j];
                let entry = finished(&networks[*g], poly, *source, config, families);
                heartbeat();
                if let (Some(report), Some(e)) = (progress, &entry) {
                    if e.score.is_finite() {
                        let mut so_far = so_far.lock().unwrap_or_else(PoisonError::into_inner);
                        so_far[*g].push(e.clone());
                        report(&so_far);
                    }
                }
                (j, *g, entry)
            })
            .collect();
        entries.sort_by_key(|&(j, _, _)| j);
        entries.into_iter().map(|(_, g, e)| (g, e))
    };
    // The scaled bases' scan adds tenths of a second where the other closed forms take
    // milliseconds, so they come second: a law those state is out before the scan starts.
    let mut entries: Vec<(usize, Option<FrontEntry>)> =
        run(networks.iter().map(|n| candidates(n, config)).collect()).collect();
    if config.scaled_factors {
        entries.extend(run(networks
            .par_iter()
            .map(|n| scaled_candidates(n, config, heartbeat))
            .collect()));
    }
    finite_by_network(networks.len(), entries)
}

/// One closed-form candidate of network `n` written as a network and finished; `None` where
/// it has no network, or a reciprocal one is not proved finite over the domain.
fn finished(
    n: &Fittable<'_>,
    poly: &Polynomial,
    source: Source,
    config: &SearchConfig,
    families: usize,
) -> Option<FrontEntry> {
    let inputs = n.data.fit.inputs;
    let net = match source.scaled {
        Some(scaled) => scaled_network(inputs, &scaled, poly),
        None if source.reciprocal => rational_network(inputs, poly),
        None => laurent_network(inputs, poly),
    }?;
    let size = poly.terms.len();
    let finalist = Finalist {
        outputs: n.outputs,
        floor: n.floor,
        restart: ((families + source.stream()) << 16) + size,
        family: source.family(size),
        l1: 0.0,
        start: size,
    };
    let entry = finish_closed_form(&net, n.data, config, &finalist);
    // Polishing may move a denominator's zero into the domain.
    let proved = !source.reciprocal || finite_over(&entry.network_for(inputs), n.domain);
    proved.then_some(entry)
}

#[cfg(test)]
mod tests {
    use super::*;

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

    /// The closed-form finalists of one network of `d` over `domain` (round-off floor 1e-26).
    fn finalists(d: &SearchData, domain: &[[f64; 2]], config: &SearchConfig) -> Vec<FrontEntry> {
        let networks = [Fittable {
            data: d,
            outputs: &[0],
            floor: 1e-26,
            domain,
        }];
        let mut entries = polynomial_finalists(&networks, config, 6, None, &|| ());
        // One list per network.
        assert_eq!(entries.len(), 1);
        entries.remove(0)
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
        let entries = [finalists(&d, &[[-1.0, 2.0], [-1.0, 1.0]], &config)];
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
        let entries = [finalists(&d, &[[0.2, 1.4], [1.0, 2.0]], &config)];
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
        let entries = [finalists(&d, &[[-1.0, 1.4], [-1.0, 2.0]], &config)];
        assert!(entries[0].iter().all(|e| !e.family.starts_with("Laurent")));
    }

    #[test]
    fn a_periodic_law_becomes_a_scaled_finalist_at_round_off() {
        // γ·cos(πt) − 0.5t: no polynomial or quotient states it; one period scale does.
        let pi = std::f64::consts::PI;
        let d = data(&|g, t| g * (pi * t).cos() - 0.5 * t);
        let config = SearchConfig::standard();
        let entries = [finalists(&d, &[[0.2, 1.4], [0.0, 1.0]], &config)];
        let best = simplest_at_round_off(&entries[0]);
        assert!(best.family.contains("sin/cos"), "{}", best.family);
        let got = best.network_for(2).forward(&[1.7, 2.5])[0];
        assert!(
            (got - (1.7 * (2.5 * pi).cos() - 1.25)).abs() < 1e-9,
            "{got}"
        );
        // Without the scaled bases no finalist reaches round-off.
        let config = SearchConfig {
            scaled_factors: false,
            ..config
        };
        let entries = finalists(&d, &[[0.2, 1.4], [0.0, 1.0]], &config);
        assert!(entries.iter().all(|e| e.score > 1e-20));
    }

    #[test]
    fn a_quotient_of_sums_becomes_a_reciprocal_finalist_at_round_off() {
        // γ/(2(1 + t)): its reciprocal 2/γ + 2t/γ is a Laurent polynomial of two monomials.
        let d = data(&|g, t| g / (2.0 * (1.0 + t)));
        let config = SearchConfig::standard();
        let entries = [finalists(&d, &[[0.2, 1.4], [0.0, 1.0]], &config)];
        let best = simplest_at_round_off(&entries[0]);
        assert!(
            best.family
                .starts_with("reciprocal of a Laurent polynomial"),
            "{}",
            best.family
        );
        let got = best.network_for(2).forward(&[1.7, 2.5])[0];
        assert!((got - 1.7 / 7.0).abs() < 1e-9, "{got}");
        // Where time may reach −1 the law's denominator reaches 0: the reciprocal finalists
        // left are those proved finite there, and none of them is the law.
        let domain = [[0.2, 1.4], [-2.0, 1.0]];
        let entries = [finalists(&d, &domain, &config)];
        for e in entries[0]
            .iter()
            .filter(|e| e.family.starts_with("reciprocal"))
        {
            assert!(finite_over(&e.network_for(2), &domain), "{e:?}");
            assert!(e.score > 1e-20, "{e:?}");
        }
    }
}
