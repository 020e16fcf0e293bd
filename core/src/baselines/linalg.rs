//! Dense row-major linear algebra for the baselines: Cholesky factors and the triangular
//! solves that use them. Written out because the baselines need only these few operations.

// Index loops address row-major arrays by (row, column); iterators would hide that.
#![allow(clippy::needless_range_loop)]

/// Lower Cholesky factor of the `n × n` row-major matrix `a`, or `None` if it is not positive
/// definite.
pub(crate) fn cholesky(a: &[f64], n: usize) -> Option<Vec<f64>> {
    let mut l = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..=i {
            let dot: f64 = l[i * n..i * n + j]
                .iter()
                .zip(&l[j * n..j * n + j])
                .map(|(a, b)| a * b)
                .sum();
            let s = a[i * n + j] - dot;
            if i == j {
                if s <= 0.0 || !s.is_finite() {
                    return None;
                }
                l[i * n + i] = s.sqrt();
            } else {
                l[i * n + j] = s / l[j * n + j];
            }
        }
    }
    Some(l)
}

/// Solves `L z = b` (forward substitution).
pub(crate) fn forward(l: &[f64], n: usize, b: &[f64]) -> Vec<f64> {
    let mut z = vec![0.0; n];
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= l[i * n + k] * z[k];
        }
        z[i] = s / l[i * n + i];
    }
    z
}

/// Solves `Lᵀ x = z` (back substitution).
pub(crate) fn backward(l: &[f64], n: usize, z: &[f64]) -> Vec<f64> {
    let mut x = vec![0.0; n];
    for i in (0..n).rev() {
        let mut s = z[i];
        for k in i + 1..n {
            s -= l[k * n + i] * x[k];
        }
        x[i] = s / l[i * n + i];
    }
    x
}

/// `log det A` from its Cholesky factor.
pub(crate) fn log_det(l: &[f64], n: usize) -> f64 {
    (0..n).map(|i| 2.0 * l[i * n + i].ln()).sum()
}

/// `A⁻¹` (full, row-major) from the Cholesky factor `L` of `A = L Lᵀ`.
pub(crate) fn inverse_from_cholesky(l: &[f64], n: usize) -> Vec<f64> {
    // Row c of `m` is column c of L⁻¹ (zero before index c); A⁻¹ = L⁻ᵀ L⁻¹ is then a sum of
    // products of rows of `m`, read contiguously.
    let mut m = vec![0.0; n * n];
    for c in 0..n {
        let row = &mut m[c * n..(c + 1) * n];
        for i in c..n {
            let dot: f64 = l[i * n + c..i * n + i]
                .iter()
                .zip(&row[c..i])
                .map(|(a, b)| a * b)
                .sum();
            let rhs = if i == c { 1.0 } else { 0.0 };
            row[i] = (rhs - dot) / l[i * n + i];
        }
    }
    let mut inv = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..=i {
            let v: f64 = m[i * n + i..(i + 1) * n]
                .iter()
                .zip(&m[j * n + i..(j + 1) * n])
                .map(|(a, b)| a * b)
                .sum();
            inv[i * n + j] = v;
            inv[j * n + i] = v;
        }
    }
    inv
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_times_matrix_is_identity() {
        let n = 5;
        // A = B Bᵀ + I is positive definite.
        let b: Vec<f64> = (0..n * n)
            .map(|i| ((i * 7 % 11) as f64 - 5.0) / 3.0)
            .collect();
        let mut a = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                a[i * n + j] = (0..n).map(|k| b[i * n + k] * b[j * n + k]).sum::<f64>()
                    + if i == j { 1.0 } else { 0.0 };
            }
        }
        let l = cholesky(&a, n).unwrap_or_default();
        assert_eq!(l.len(), n * n, "A is positive definite");
        let inv = inverse_from_cholesky(&l, n);
        for i in 0..n {
            for j in 0..n {
                let p: f64 = (0..n).map(|k| a[i * n + k] * inv[k * n + j]).sum();
                let want = if i == j { 1.0 } else { 0.0 };
                assert!((p - want).abs() < 1e-12, "(A A⁻¹)[{i}][{j}] = {p}");
            }
        }
        let x = backward(&l, n, &forward(&l, n, &a[..n]));
        assert!((x[0] - 1.0).abs() < 1e-12 && x[1..].iter().all(|v| v.abs() < 1e-12));
    }
}
