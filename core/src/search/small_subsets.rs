//! The best polynomials of one and of two monomials over a whole basis, by least squares on the
//! inner demonstrations: the polynomial stage's answer to a basis that a few demonstrations
//! alias.
//!
//! Backward elimination ([`super::polynomial::backward_elimination`]) starts from the monomials
//! independent of the lower-degree ones before them. On a few demonstrations that set can miss
//! the law's own monomial: on a 3 × 3 grid's five inner demonstrations (a cross) every function
//! of two task parameters is a combination of `1, γ₁, γ₂, 1/γ₁, 1/γ₂`, so `γ₁/γ₂` is dropped
//! before elimination starts (`feynman-I.12.4` of the zoo's dev half). With noise, elimination
//! can drop it later. A law of one or two monomials is then found by trying them all: every
//! column on its own, and every pair whose columns are not collinear.

use super::polynomial::{
    raw_polynomial, standardised_weighted, Polynomial, Standardised, COLLINEAR,
};
use crate::data::Samples;

/// The single monomial and the pair of monomials of `basis` with the least residual of least
/// squares on `s` (every output's summed), in that order; empty without samples or columns.
pub fn best_small_subsets(basis: &[Vec<i8>], s: &Samples) -> Vec<Polynomial> {
    best_small_subsets_weighted(basis, s, None)
}

/// [`best_small_subsets`] with least squares weighted by `weights`, one per sample.
pub fn best_small_subsets_weighted(
    basis: &[Vec<i8>],
    s: &Samples,
    weights: Option<&[f64]>,
) -> Vec<Polynomial> {
    if s.is_empty() || basis.is_empty() {
        return Vec::new();
    }
    let st = standardised_weighted(basis, s, weights);
    let live: Vec<usize> = (0..basis.len()).filter(|&c| st.norm[c] > 0.0).collect();
    let mut out = Vec::new();
    if let Some(a) = best_single(&st, &live) {
        let betas: Vec<Vec<f64>> = st.proj[a].iter().map(|&p| vec![p]).collect();
        out.push(raw_polynomial(&st, basis, &[a], &betas));
    }
    if let Some((a, b)) = best_pair(&st, &live) {
        let g = st.gram[a][b];
        let det = 1.0 - g * g;
        // The 2 × 2 normal equations of unit-norm columns with correlation g.
        let betas: Vec<Vec<f64>> = st.proj[a]
            .iter()
            .zip(&st.proj[b])
            .map(|(&pa, &pb)| vec![(pa - g * pb) / det, (pb - g * pa) / det])
            .collect();
        out.push(raw_polynomial(&st, basis, &[a, b], &betas));
    }
    out
}

/// The column whose fit removes the most of the centred outputs' sum of squares, `Σ_o p_o²`.
fn best_single(st: &Standardised, live: &[usize]) -> Option<usize> {
    let gain = |a: usize| st.proj[a].iter().map(|p| p * p).sum::<f64>();
    live.iter()
        .copied()
        .max_by(|&a, &b| gain(a).total_cmp(&gain(b)))
}

/// The pair of columns whose fit removes the most, `Σ_o (p_a² − 2g·p_a·p_b + p_b²)/(1 − g²)`;
/// pairs with `1 − g² ≤ COLLINEAR` are skipped, as elimination skips dependent columns.
fn best_pair(st: &Standardised, live: &[usize]) -> Option<(usize, usize)> {
    let mut best: Option<(f64, usize, usize)> = None;
    for (i, &a) in live.iter().enumerate() {
        for &b in &live[i + 1..] {
            let g = st.gram[a][b];
            let det = 1.0 - g * g;
            if det <= COLLINEAR {
                continue;
            }
            let gain: f64 = st.proj[a]
                .iter()
                .zip(&st.proj[b])
                .map(|(&pa, &pb)| (pa * pa - 2.0 * g * pa * pb + pb * pb) / det)
                .sum();
            if best.is_none_or(|(v, _, _)| gain > v) {
                best = Some((gain, a, b));
            }
        }
    }
    best.map(|(_, a, b)| (a, b))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::search::laurent::laurent_monomials;
    use crate::search::polynomial::backward_elimination;

    /// A cross of five demonstrations in (γ₁, γ₂), as a 3 × 3 grid's inner ones, each sampled
    /// at 20 times in [1, 2].
    fn cross(law: &dyn Fn(f64, f64, f64) -> f64) -> Samples {
        let mut s = Samples::empty(3, 1);
        for (g1, g2) in [(1.0, 2.0), (2.0, 2.0), (3.0, 2.0), (2.0, 1.5), (2.0, 2.5)] {
            for j in 0..20 {
                let t = 1.0 + f64::from(j) / 19.0;
                s.x.extend([g1, g2, t]);
                s.y.push(law(g1, g2, t));
            }
        }
        s
    }

    #[test]
    fn a_monomial_the_cross_aliases_is_the_best_single_term() {
        let law = |g1: f64, g2: f64, t: f64| 0.25 * g1 / (g2 * t * t);
        let s = cross(&law);
        let basis = laurent_monomials(&[true, true, true], 4);
        let law_term: Vec<i8> = vec![1, -1, -2];
        // Elimination never holds the law's monomial; the exhaustive single term is it.
        let eliminated = backward_elimination(&basis, &s, 8);
        assert!(eliminated.iter().all(|p| !p.terms.contains(&law_term)));
        let best = best_small_subsets(&basis, &s);
        assert_eq!(best.len(), 2);
        assert_eq!(best[0].terms, vec![law_term]);
        assert!((best[0].coefficients[0][0] - 0.25).abs() < 1e-12);
        assert!(best[0].intercepts[0].abs() < 1e-12);
    }

    #[test]
    fn a_row_weighted_near_zero_cannot_move_the_best_single_term() {
        let law = |g1: f64, g2: f64, t: f64| 0.25 * g1 / (g2 * t * t);
        let mut s = cross(&law);
        s.y[3] *= 50.0;
        let basis = laurent_monomials(&[true, true, true], 4);
        let mut weights = vec![1.0; s.len()];
        weights[3] = 1e-14;
        let best = best_small_subsets_weighted(&basis, &s, Some(&weights));
        assert_eq!(best[0].terms, vec![vec![1, -1, -2]]);
        assert!(
            (best[0].coefficients[0][0] - 0.25).abs() < 1e-6,
            "{:?}",
            best[0]
        );
        let plain = best_small_subsets(&basis, &s);
        assert!(
            (plain[0].coefficients[0][0] - 0.25).abs() > 1e-3,
            "{:?}",
            plain[0]
        );
    }

    #[test]
    fn a_law_of_two_monomials_is_the_best_pair() {
        let law = |g1: f64, _g2: f64, t: f64| 1.5 * g1 / t - 0.5 * t * t + 0.1;
        let s = cross(&law);
        let basis = laurent_monomials(&[true, true, true], 3);
        let best = best_small_subsets(&basis, &s);
        let pair = &best[1];
        let mut found: Vec<(Vec<i8>, f64)> = pair
            .terms
            .iter()
            .cloned()
            .zip(pair.coefficients[0].iter().copied())
            .collect();
        found.sort_by(|a, b| a.0.cmp(&b.0));
        assert_eq!(found[0].0, vec![0, 0, 2]);
        assert!((found[0].1 + 0.5).abs() < 1e-10);
        assert_eq!(found[1].0, vec![1, 0, -1]);
        assert!((found[1].1 - 1.5).abs() < 1e-10);
        assert!((pair.intercepts[0] - 0.1).abs() < 1e-10);
    }

    #[test]
    fn no_samples_or_no_basis_give_nothing() {
        let s = cross(&|g1: f64, _: f64, _: f64| g1);
        assert!(best_small_subsets(&[], &s).is_empty());
        assert!(best_small_subsets(&[vec![1, 0, 0]], &Samples::empty(3, 1)).is_empty());
    }
}
