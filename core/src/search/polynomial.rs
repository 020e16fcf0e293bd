//! Polynomials for the closed-form finalists ([`super::closed_form`]): sparse polynomials in a
//! network's inputs (the task parameters and time), chosen by backward elimination in least
//! squares and written as networks of identity and product units.
//!
//! Gradient descent on a network of products reaches a polynomial law rarely: the zoo's dev
//! half missed `γ³/5 + t³/2 − t − γ` (`keijzer-15`) and `γ₁·(10t³ − 15t⁴ + 6t⁵)`
//! (`robot-reach-2d`, a minimum-jerk reach) with every family of the space, although products
//! can state both. A polynomial is linear in its coefficients, so the rule here fits it
//! directly: every monomial of the inputs up to `polynomial_degree` (lowered until the basis
//! has at most [`MAX_BASIS`] monomials) is a column; backward elimination drops, one at a time,
//! the monomial whose loss raises the least-squares residual of the inner demonstrations
//! least; and each of the last `polynomial_terms` subsets becomes a network that is finished like a
//! bracket finalist ([`super::bracket::finish`]: term drops, Levenberg–Marquardt, the edge
//! score and the level check, the refit). Nothing here knows the task; the edge score decides
//! whether a polynomial is the law or only a fit, as it does for every finalist.

use crate::data::Samples;
use crate::network::{Architecture, Network};
use crate::units::UnitCounts;

/// Most monomials in a basis: more inputs lower the degree until the basis fits (4 inputs at
/// degree 6 have 209).
pub const MAX_BASIS: usize = 300;

/// A pivot of the normal equations below this fraction of its diagonal entry means the
/// monomial is (numerically) a combination of those already chosen.
pub(super) const COLLINEAR: f64 = 1e-12;

/// The exponent of every input in each monomial of degree 1 to `degree` in `inputs`
/// variables, lowest degree first, then in lexicographic order of the exponents (descending).
pub fn monomials(inputs: usize, degree: usize) -> Vec<Vec<i8>> {
    let mut out = Vec::new();
    for d in 1..=degree {
        let mut current = vec![0i8; inputs];
        push_of_degree(&mut out, &mut current, 0, d);
    }
    out
}

fn push_of_degree(out: &mut Vec<Vec<i8>>, current: &mut [i8], at: usize, left: usize) {
    if at + 1 == current.len() {
        current[at] = i8::try_from(left).unwrap_or(i8::MAX);
        out.push(current.to_vec());
        current[at] = 0;
        return;
    }
    for e in (0..=left).rev() {
        current[at] = i8::try_from(e).unwrap_or(i8::MAX);
        push_of_degree(out, current, at + 1, left - e);
    }
    current[at] = 0;
}

/// `degree`, lowered until the basis of `inputs` variables has at most [`MAX_BASIS`] monomials.
pub fn basis_degree(inputs: usize, degree: usize) -> usize {
    let mut d = degree;
    while d > 1 && basis_size(inputs, d) > MAX_BASIS {
        d -= 1;
    }
    d
}

/// Monomials of degree 1 to `degree` in `inputs` variables: C(inputs + degree, degree) − 1.
fn basis_size(inputs: usize, degree: usize) -> usize {
    let mut c: usize = 1;
    for k in 1..=degree {
        c = c.saturating_mul(inputs + k) / k;
    }
    c.saturating_sub(1)
}

/// The value of monomial `e` at input `x`.
fn monomial_value(e: &[i8], x: &[f64]) -> f64 {
    e.iter()
        .zip(x)
        .map(|(&k, &v)| v.powi(i32::from(k)))
        .product()
}

/// A polynomial fitted to every output: the chosen monomials, a coefficient per output and
/// monomial (`[output][term]`), and the intercepts.
#[derive(Clone, Debug, PartialEq)]
pub struct Polynomial {
    /// Exponents of each chosen monomial.
    pub terms: Vec<Vec<i8>>,
    /// `[output][term]`.
    pub coefficients: Vec<Vec<f64>>,
    /// One per output.
    pub intercepts: Vec<f64>,
}

/// The standardised columns of a basis on a sample set: centred, unit norm, with the Gram
/// matrix and the projections of the centred outputs.
pub(super) struct Standardised {
    mean: Vec<f64>,
    /// Per column; 0 for a column constant on the samples.
    pub(super) norm: Vec<f64>,
    y_mean: Vec<f64>,
    /// `[p][q]`, `p, q` over the basis.
    pub(super) gram: Vec<Vec<f64>>,
    /// `[p][output]`.
    pub(super) proj: Vec<Vec<f64>>,
}

/// The basis standardised on `s`; with `weights` (one per sample), for weighted least
/// squares: weighted means, and every centred row scaled by the root of its weight. `None` is
/// the unweighted fit, computed exactly as before weights existed.
pub(super) fn standardised_weighted(
    basis: &[Vec<i8>],
    s: &Samples,
    weights: Option<&[f64]>,
) -> Standardised {
    let (n, k, m) = (s.len(), s.inputs, s.outputs);
    let p = basis.len();
    let mut cols = vec![vec![0.0; n]; p];
    for i in 0..n {
        let x = &s.x[i * k..(i + 1) * k];
        for (col, e) in cols.iter_mut().zip(basis) {
            col[i] = monomial_value(e, x);
        }
    }
    let nf = n.max(1) as f64;
    let wsum = weights.map(|w| w.iter().sum::<f64>());
    let roots: Option<Vec<f64>> = weights.map(|w| w.iter().map(|v| v.sqrt()).collect());
    let mut mean = vec![0.0; p];
    let mut norm = vec![0.0; p];
    for (j, col) in cols.iter_mut().enumerate() {
        mean[j] = match (weights, wsum) {
            (Some(w), Some(t)) => col.iter().zip(w).map(|(c, w)| c * w).sum::<f64>() / t,
            _ => col.iter().sum::<f64>() / nf,
        };
        for v in col.iter_mut() {
            *v -= mean[j];
        }
        if let Some(r) = &roots {
            for (v, r) in col.iter_mut().zip(r) {
                *v *= r;
            }
        }
        norm[j] = col.iter().map(|v| v * v).sum::<f64>().sqrt();
        if norm[j] > 0.0 {
            for v in col.iter_mut() {
                *v /= norm[j];
            }
        }
    }
    let mut y_mean = vec![0.0; m];
    for i in 0..n {
        for (o, ym) in y_mean.iter_mut().enumerate() {
            *ym += match (weights, wsum) {
                (Some(w), Some(t)) => w[i] * s.y[i * m + o] / t,
                _ => s.y[i * m + o] / nf,
            };
        }
    }
    let root = |i: usize| roots.as_ref().map_or(1.0, |r| r[i]);
    let mut gram = vec![vec![0.0; p]; p];
    for a in 0..p {
        for b in a..p {
            let g: f64 = cols[a].iter().zip(&cols[b]).map(|(u, v)| u * v).sum();
            gram[a][b] = g;
            gram[b][a] = g;
        }
    }
    let proj = cols
        .iter()
        .map(|col| {
            (0..m)
                .map(|o| {
                    (0..n)
                        .map(|i| col[i] * (s.y[i * m + o] - y_mean[o]) * root(i))
                        .sum()
                })
                .collect()
        })
        .collect();
    Standardised {
        mean,
        norm,
        y_mean,
        gram,
        proj,
    }
}

/// The next row of the Cholesky factor of `G[S,S]` when column `c` joins `chosen`, whose
/// factor rows are `rows`; `None` if `c` is (numerically) a combination of them.
fn next_row(st: &Standardised, chosen: &[usize], rows: &[Vec<f64>], c: usize) -> Option<Vec<f64>> {
    let i = rows.len();
    let mut row = vec![0.0; i + 1];
    for j in 0..i {
        let dot: f64 = row[..j].iter().zip(&rows[j][..j]).map(|(a, b)| a * b).sum();
        row[j] = (st.gram[c][chosen[j]] - dot) / rows[j][j];
    }
    let dot: f64 = row[..i].iter().map(|a| a * a).sum();
    let v = st.gram[c][c] - dot;
    if v <= COLLINEAR * st.gram[c][c] {
        return None;
    }
    row[i] = v.sqrt();
    Some(row)
}

/// The Cholesky factor of `G[S,S]` (row `i` holds its first `i + 1` entries); `None` if the
/// chosen columns are (numerically) dependent.
fn cholesky(st: &Standardised, chosen: &[usize]) -> Option<Vec<Vec<f64>>> {
    let mut rows = Vec::with_capacity(chosen.len());
    for (i, &c) in chosen.iter().enumerate() {
        let row = next_row(st, &chosen[..i], &rows, c)?;
        rows.push(row);
    }
    Some(rows)
}

/// Least squares on the columns `chosen`: `β` as `[output][term]`, and the rise of the
/// residual sum of squares (over every output) that dropping each column would cost,
/// `Σ_o β_oj² / (G[S,S]⁻¹)_jj`. `None` if the columns are dependent.
fn least_squares(st: &Standardised, chosen: &[usize]) -> Option<(Vec<Vec<f64>>, Vec<f64>)> {
    let l = cholesky(st, chosen)?;
    let s = chosen.len();
    // L⁻¹, lower triangular, column by column.
    let mut inv = vec![vec![0.0; s]; s];
    for c in 0..s {
        inv[c][c] = 1.0 / l[c][c];
        for i in c + 1..s {
            let v: f64 = (c..i).map(|q| l[i][q] * inv[q][c]).sum();
            inv[i][c] = -v / l[i][i];
        }
    }
    let diag: Vec<f64> = (0..s)
        .map(|j| (j..s).map(|i| inv[i][j] * inv[i][j]).sum())
        .collect();
    let m = st.y_mean.len();
    let mut betas = Vec::with_capacity(m);
    let mut cost = vec![0.0; s];
    for o in 0..m {
        let b: Vec<f64> = chosen.iter().map(|&c| st.proj[c][o]).collect();
        // β = L⁻ᵀ L⁻¹ b.
        let z: Vec<f64> = (0..s)
            .map(|i| (0..=i).map(|q| inv[i][q] * b[q]).sum())
            .collect();
        let beta: Vec<f64> = (0..s)
            .map(|j| (j..s).map(|i| inv[i][j] * z[i]).sum())
            .collect();
        for j in 0..s {
            cost[j] += beta[j] * beta[j] / diag[j];
        }
        betas.push(beta);
    }
    Some((betas, cost))
}

/// The sum of squares of the centred outputs (over every output) that least squares on all
/// of `basis` explains on `s`: the columns independent of those before them, as backward
/// elimination starts from. 0 for an empty basis or sample set.
pub(super) fn explained_sum_of_squares(basis: &[Vec<i8>], s: &Samples) -> f64 {
    if s.is_empty() || basis.is_empty() {
        return 0.0;
    }
    let st = standardised_weighted(basis, s, None);
    let chosen = independent_columns(&st, basis.len());
    let Some((betas, _)) = least_squares(&st, &chosen) else {
        return 0.0;
    };
    betas
        .iter()
        .enumerate()
        .map(|(o, beta)| {
            chosen
                .iter()
                .zip(beta)
                .map(|(&c, b)| b * st.proj[c][o])
                .sum::<f64>()
        })
        .sum()
}

/// The columns of the first `p` that are independent of those before them.
fn independent_columns(st: &Standardised, p: usize) -> Vec<usize> {
    // One row of the factor per column taken, not a factorisation per column tried.
    let (mut chosen, mut rows): (Vec<usize>, Vec<Vec<f64>>) = (Vec::new(), Vec::new());
    for c in (0..p).filter(|&c| st.norm[c] > 0.0) {
        if let Some(row) = next_row(st, &chosen, &rows, c) {
            chosen.push(c);
            rows.push(row);
        }
    }
    chosen
}

/// Backward elimination by least squares on `s` over `basis`: from every monomial that is
/// independent of the lower-degree ones before it, the monomial whose removal raises the
/// residual least is dropped, one at a time; the polynomial of each size `terms` down to 1.
///
/// Elimination and not forward selection: the monomials of a law are often strongly
/// correlated over a short time range (`t³`, `t⁴` and `t⁵` of a minimum-jerk reach), and a
/// forward step then picks one lower-degree monomial that approximates their sum and never
/// undoes it.
pub fn backward_elimination(basis: &[Vec<i8>], s: &Samples, terms: usize) -> Vec<Polynomial> {
    backward_elimination_weighted(basis, s, terms, None)
}

/// [`backward_elimination`] with least squares weighted by `weights`, one per sample.
pub fn backward_elimination_weighted(
    basis: &[Vec<i8>],
    s: &Samples,
    terms: usize,
    weights: Option<&[f64]>,
) -> Vec<Polynomial> {
    if s.is_empty() || basis.is_empty() || terms == 0 {
        return Vec::new();
    }
    let st = standardised_weighted(basis, s, weights);
    let mut chosen = independent_columns(&st, basis.len());
    let mut out = Vec::new();
    while let Some((betas, cost)) = least_squares(&st, &chosen) {
        if chosen.len() <= terms {
            out.push(raw_polynomial(&st, basis, &chosen, &betas));
        }
        if chosen.len() == 1 {
            break;
        }
        let weakest = (0..chosen.len())
            .min_by(|&a, &b| cost[a].total_cmp(&cost[b]))
            .unwrap_or(0);
        chosen.remove(weakest);
    }
    out.reverse();
    out
}

/// The polynomial in raw inputs of standardised coefficients `betas` on `chosen`.
pub(super) fn raw_polynomial(
    st: &Standardised,
    basis: &[Vec<i8>],
    chosen: &[usize],
    betas: &[Vec<f64>],
) -> Polynomial {
    let coefficients: Vec<Vec<f64>> = betas
        .iter()
        .map(|beta| {
            chosen
                .iter()
                .zip(beta)
                .map(|(&c, &b)| b / st.norm[c])
                .collect()
        })
        .collect();
    let intercepts = coefficients
        .iter()
        .zip(&st.y_mean)
        .map(|(coef, &ym)| {
            ym - chosen
                .iter()
                .zip(coef)
                .map(|(&c, &a)| a * st.mean[c])
                .sum::<f64>()
        })
        .collect();
    Polynomial {
        terms: chosen.iter().map(|&c| basis[c].clone()).collect(),
        coefficients,
        intercepts,
    }
}

/// The inputs a monomial multiplies, each as often as its exponent, in input order.
fn factors(e: &[i8]) -> Vec<usize> {
    e.iter()
        .enumerate()
        .flat_map(|(i, &k)| std::iter::repeat_n(i, usize::try_from(k).unwrap_or(0)))
        .collect()
}

/// Where a value sits in a layer's output: a monomial's (partial) product or a carried input.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Value {
    Term(usize),
    Input(usize),
}

/// A network of `inputs` inputs whose first hidden layers are `prefix` (their weights zero,
/// for the caller to set) and whose later layers are a copy of `inner`'s: how the Laurent and
/// scaled closed forms put their first layer before a polynomial's products.
pub(super) fn prefixed_network(inputs: usize, prefix: &[UnitCounts], inner: &Network) -> Network {
    let mut hidden = prefix.to_vec();
    hidden.extend(inner.architecture().hidden.iter().copied());
    let mut net = Network::zeros(Architecture {
        inputs,
        hidden,
        outputs: inner.architecture().outputs,
    });
    net.copy_layers_from(inner, prefix.len());
    net
}

/// A network of `inputs` inputs that computes `poly` exactly: layer ℓ multiplies the partial
/// product of every monomial of degree above ℓ by its next factor (a product unit), and
/// carries the finished monomials and the inputs later products need (identity units). The
/// output layer weights the monomials and adds the intercepts. `None` without terms.
pub fn polynomial_network(inputs: usize, poly: &Polynomial) -> Option<Network> {
    let f: Vec<Vec<usize>> = poly.terms.iter().map(|e| factors(e)).collect();
    let top = f.iter().map(Vec::len).max()?;
    let depth = top.saturating_sub(1).max(1);
    // layers[l]: the values layer l's identity units carry, then those its products make.
    let mut layers: Vec<(Vec<Value>, Vec<usize>)> = Vec::with_capacity(depth);
    for l in 1..=depth {
        let mut ids: Vec<Value> = (0..f.len())
            .filter(|&j| f[j].len() <= l)
            .map(Value::Term)
            .collect();
        let mut carried: Vec<usize> = f
            .iter()
            .flat_map(|fj| fj.iter().enumerate().skip(l + 1).map(|(_, &i)| i))
            .collect();
        carried.sort_unstable();
        carried.dedup();
        ids.extend(carried.into_iter().map(Value::Input));
        let muls = (0..f.len()).filter(|&j| f[j].len() > l).collect();
        layers.push((ids, muls));
    }
    let hidden = layers
        .iter()
        .map(|(ids, muls)| UnitCounts {
            id: ids.len(),
            mul: muls.len(),
            ..UnitCounts::default()
        })
        .collect();
    let outputs = poly.intercepts.len();
    let mut net = Network::zeros(Architecture {
        inputs,
        hidden,
        outputs,
    });
    let shapes = net.shapes().to_vec();
    let p = net.params_mut();
    // Where each value sits in the previous layer's output (layer 0: the inputs).
    let place_prev = |v: Value, l: usize, layers: &[(Vec<Value>, Vec<usize>)]| -> usize {
        if l == 0 {
            return match v {
                Value::Input(i) => i,
                // A monomial's first factor stands for its partial product before layer 1.
                Value::Term(j) => f[j][0],
            };
        }
        let (ids, muls) = &layers[l - 1];
        match v {
            Value::Input(_) => ids.iter().position(|&u| u == v).unwrap_or(0),
            Value::Term(j) => ids
                .iter()
                .position(|&u| u == v)
                .or_else(|| muls.iter().position(|&u| u == j).map(|k| ids.len() + k))
                .unwrap_or(0),
        }
    };
    for (l, (ids, muls)) in layers.iter().enumerate() {
        let shape = shapes[l];
        let mut set = |row: usize, col: usize| p[shape.weights + row * shape.cols + col] = 1.0;
        for (r, &v) in ids.iter().enumerate() {
            set(r, place_prev(v, l, &layers));
        }
        for (u, &j) in muls.iter().enumerate() {
            let row = ids.len() + 2 * u;
            set(row, place_prev(Value::Term(j), l, &layers));
            set(row + 1, place_prev(Value::Input(f[j][l + 1]), l, &layers));
        }
    }
    let out = shapes[depth];
    for o in 0..outputs {
        for (j, &c) in poly.coefficients[o].iter().enumerate() {
            let col = place_prev(Value::Term(j), depth, &layers);
            p[out.weights + o * out.cols + col] = c;
        }
        p[out.bias + o] = poly.intercepts[o];
    }
    Some(net)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn samples(law: &dyn Fn(&[f64]) -> Vec<f64>, inputs: usize, outputs: usize) -> Samples {
        let mut s = Samples::empty(inputs, outputs);
        let mut k = 0u32;
        for i in 0..7 {
            for j in 0..30 {
                let g = -1.0 + 2.0 * f64::from(i) / 6.0;
                let t = f64::from(j) / 29.0;
                let g2 = 0.5 + 0.1 * f64::from(k % 5);
                k += 1;
                let x = if inputs == 2 {
                    vec![g, t]
                } else {
                    vec![g, g2, t]
                };
                s.y.extend(law(&x));
                s.x.extend(x);
            }
        }
        s
    }

    #[test]
    fn the_basis_has_every_monomial_once() {
        let b = monomials(3, 6);
        assert_eq!(b.len(), basis_size(3, 6));
        assert_eq!(b.len(), 83);
        let mut sorted = b.clone();
        sorted.sort();
        sorted.dedup();
        assert_eq!(sorted.len(), b.len());
        assert!(b.iter().all(|e| (1..=6).contains(
            &e.iter()
                .map(|&k| usize::from(k.unsigned_abs()))
                .sum::<usize>()
        )));
        assert_eq!(basis_size(4, 6), 209);
        assert_eq!(basis_degree(4, 6), 6);
        assert_eq!(basis_degree(6, 6), 4);
        assert_eq!(basis_degree(1, 6), 6);
    }

    #[test]
    fn a_network_computes_its_polynomial() {
        let poly = Polynomial {
            terms: vec![vec![1, 0, 3], vec![0, 0, 1], vec![2, 1, 0], vec![0, 1, 5]],
            coefficients: vec![vec![10.0, -1.5, 0.25, 6.0], vec![0.0, 2.0, 0.0, -1.0]],
            intercepts: vec![0.5, -0.25],
        };
        let net = polynomial_network(3, &poly).unwrap();
        assert_eq!(net.architecture().hidden.len(), 5);
        for x in [[0.3, -0.7, 0.9], [1.5, 0.2, -0.4], [-1.1, 2.0, 0.6]] {
            let want: Vec<f64> = (0..2)
                .map(|o| {
                    poly.intercepts[o]
                        + poly
                            .terms
                            .iter()
                            .zip(&poly.coefficients[o])
                            .map(|(e, c)| c * monomial_value(e, &x))
                            .sum::<f64>()
                })
                .collect();
            let got = net.forward(&x);
            for (a, b) in want.iter().zip(&got) {
                assert!((a - b).abs() < 1e-12, "{x:?}: {want:?} against {got:?}");
            }
        }
    }

    /// The one-term fit of `fits` (elimination's subsets run from many terms to few).
    fn one_term(fits: &[Polynomial]) -> &Polynomial {
        fits.iter()
            .find(|p| p.terms.len() == 1)
            .expect("elimination reaches one term")
    }

    #[test]
    fn weighted_least_squares_keeps_an_exact_law_and_down_weights_a_bad_row() {
        let law = |x: &[f64]| vec![0.5 + 2.0 * x[0] * x[1]];
        let mut s = samples(&law, 2, 1);
        let basis = monomials(2, 3);
        // Any positive weights leave an exact law exact.
        let uneven: Vec<f64> = (0..s.len()).map(|i| 0.1 + (i % 7) as f64).collect();
        let exact = one_term(&backward_elimination_weighted(&basis, &s, 4, Some(&uneven))).clone();
        assert_eq!(exact.terms, vec![vec![1, 1]]);
        assert!((exact.coefficients[0][0] - 2.0).abs() < 1e-12, "{exact:?}");
        assert!((exact.intercepts[0] - 0.5).abs() < 1e-12, "{exact:?}");
        // Uniform weights are the unweighted fit (on a law outside the basis, so that no
        // step is a tie of round-off residuals).
        let ones = vec![3.0; s.len()];
        let other = samples(&|x: &[f64]| vec![(3.0 * x[0] * x[1]).sin() + x[1]], 2, 1);
        let (a, b) = (
            backward_elimination(&basis, &other, 4),
            backward_elimination_weighted(&basis, &other, 4, Some(&ones)),
        );
        assert_eq!(a.len(), b.len());
        for (p, q) in a.iter().zip(&b) {
            assert_eq!(p.terms, q.terms);
            for (c, d) in p.coefficients[0].iter().zip(&q.coefficients[0]) {
                assert!((c - d).abs() < 1e-9, "{p:?} against {q:?}");
            }
        }
        // One row thrown far off: unweighted, it drags the fit; weighted near zero, it
        // barely moves it.
        s.y[17] += 40.0;
        let mut weights = vec![1.0; s.len()];
        weights[17] = 1e-12;
        let plain = one_term(&backward_elimination(&basis, &s, 4)).clone();
        let weighted = one_term(&backward_elimination_weighted(
            &basis,
            &s,
            4,
            Some(&weights),
        ))
        .clone();
        assert_eq!(weighted.terms, vec![vec![1, 1]]);
        assert!(
            (weighted.coefficients[0][0] - 2.0).abs() < 1e-6,
            "{weighted:?}"
        );
        assert!((weighted.intercepts[0] - 0.5).abs() < 1e-6, "{weighted:?}");
        let off = |p: &Polynomial| (p.intercepts[0] - 0.5).abs();
        assert!(
            off(&plain) > 0.1,
            "the bad row should move the plain fit: {plain:?}"
        );
    }

    #[test]
    fn backward_elimination_finds_a_sparse_cubic_and_a_minimum_jerk_reach() {
        let cubic = |x: &[f64]| vec![x[0].powi(3) / 5.0 + x[1].powi(3) / 2.0 - x[1] - x[0]];
        let s = samples(&cubic, 2, 1);
        let fits = backward_elimination(&monomials(2, 6), &s, 6);
        let four = &fits[3];
        let mut terms = four.terms.clone();
        terms.sort();
        assert_eq!(terms, vec![vec![0, 1], vec![0, 3], vec![1, 0], vec![3, 0]]);
        assert!(four.intercepts[0].abs() < 1e-9);
        let reach = |x: &[f64]| {
            let mj = 10.0 * x[2].powi(3) - 15.0 * x[2].powi(4) + 6.0 * x[2].powi(5);
            vec![x[0] * mj, x[1] * mj]
        };
        let s = samples(&reach, 3, 2);
        let fits = backward_elimination(&monomials(3, 6), &s, 8);
        let net = polynomial_network(3, &fits[5]).unwrap();
        for i in 0..s.len() {
            let x = &s.x[i * 3..i * 3 + 3];
            let got = net.forward(x);
            for (a, b) in got.iter().zip(&s.y[i * 2..i * 2 + 2]) {
                assert!((a - b).abs() < 1e-9, "{x:?}");
            }
        }
    }
}
