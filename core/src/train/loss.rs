//! The three terms of the paper's loss (eq. 3): data fit, L1 on weights and biases, and the
//! workspace penalty (eq. 4), each with its gradient.

use crate::domain::Workspace;

/// Data term `(1/n) Σ_s ||ŷ_s − y_s||²` (eq. 3, first term: squared norm over outputs, mean over
/// samples). Writes dTerm/dŷ into `grad_out` and returns the term.
pub fn data_term(pred: &[f64], target: &[f64], n: usize, grad_out: &mut [f64]) -> f64 {
    let scale = 1.0 / n as f64;
    let mut sum = 0.0;
    for ((g, &p), &t) in grad_out.iter_mut().zip(pred).zip(target) {
        let e = p - t;
        sum += e * e;
        *g = 2.0 * scale * e;
    }
    sum * scale
}

/// Penalty term `lambda Σ_s Σ_d max(dmin_d − ŷ, 0) + max(ŷ − dmax_d, 0)` (eq. 4). Writes
/// dTerm/dŷ into `grad_out` and returns the weighted term.
pub fn penalty_term(pred: &[f64], ws: &Workspace, lambda: f64, grad_out: &mut [f64]) -> f64 {
    let d = ws.min.len();
    let mut sum = 0.0;
    for (sample, grads) in pred.chunks_exact(d).zip(grad_out.chunks_exact_mut(d)) {
        for (((&y, g), &lo), &hi) in sample.iter().zip(grads).zip(&ws.min).zip(&ws.max) {
            if y < lo {
                sum += lo - y;
                *g = -lambda;
            } else if y > hi {
                sum += y - hi;
                *g = lambda;
            } else {
                *g = 0.0;
            }
        }
    }
    lambda * sum
}

/// L1 term `lambda Σ |p|` over every weight and bias; adds its (sub)gradient to `grad`.
pub fn l1_term(params: &[f64], lambda: f64, grad: &mut [f64]) -> f64 {
    let mut sum = 0.0;
    for (g, &p) in grad.iter_mut().zip(params) {
        sum += p.abs();
        if p != 0.0 {
            *g += lambda * p.signum();
        }
    }
    lambda * sum
}
