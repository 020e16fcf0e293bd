//! Batched forward and backward passes for training, on caller-owned buffers.
//!
//! Samples are stored sample-major (`[sample][feature]`), so each sample's inputs are contiguous
//! and the inner loops run over a weight row and a sample's vector together. The forward pass keeps
//! every layer's pre-activations, outputs and unit derivatives, so the backward pass needs no
//! transcendental call. Nothing here allocates once the workspace is sized.

use super::{dot, Network};
use crate::units::{sigmoid, UnitBlock, UnitCounts, UnitKind};

/// Buffers for a batched forward/backward pass of one network, sized for a batch capacity.
#[derive(Clone, Debug)]
pub struct BatchWorkspace {
    capacity: usize,
    /// Per hidden layer: pre-activations `[s][rows]`.
    pre: Vec<Vec<f64>>,
    /// Per hidden layer: outputs `[s][outs]`.
    out: Vec<Vec<f64>>,
    /// Per hidden layer: derivative of each (single-input) unit `[s][outs]`.
    deriv: Vec<Vec<f64>>,
    /// Network outputs `[s][outputs]`.
    result: Vec<f64>,
    /// Gradient with respect to the current layer's outputs.
    grad_out: Vec<f64>,
    /// Gradient with respect to the current layer's pre-activations.
    grad_pre: Vec<f64>,
}

impl BatchWorkspace {
    /// Buffers for batches of up to `capacity` samples through `network`.
    pub fn new(network: &Network, capacity: usize) -> BatchWorkspace {
        let hidden = &network.arch.hidden;
        let widest_out = hidden
            .iter()
            .map(|c| c.outputs())
            .max()
            .unwrap_or(0)
            .max(network.arch.outputs);
        let widest_pre = hidden
            .iter()
            .map(|c| c.pre_activations())
            .max()
            .unwrap_or(0);
        BatchWorkspace {
            capacity,
            pre: hidden
                .iter()
                .map(|c| vec![0.0; capacity * c.pre_activations()])
                .collect(),
            out: hidden
                .iter()
                .map(|c| vec![0.0; capacity * c.outputs()])
                .collect(),
            deriv: hidden
                .iter()
                .map(|c| vec![0.0; capacity * c.outputs()])
                .collect(),
            result: vec![0.0; capacity * network.arch.outputs],
            grad_out: vec![0.0; capacity * widest_out],
            grad_pre: vec![0.0; capacity * widest_pre],
        }
    }

    /// Largest batch these buffers hold.
    pub fn capacity(&self) -> usize {
        self.capacity
    }
}

impl Network {
    /// Forward pass over `n` samples of `x` (`[s][inputs]`), keeping what backward needs.
    ///
    /// Returns the outputs, `[s][outputs]`. Panics if `n` exceeds the workspace capacity or `x`
    /// is shorter than `n * inputs` (both are programming errors, not user input).
    pub fn forward_batch<'w>(&self, x: &[f64], n: usize, ws: &'w mut BatchWorkspace) -> &'w [f64] {
        assert!(n <= ws.capacity, "batch of {n} exceeds workspace capacity");
        for (l, counts) in self.arch.hidden.iter().enumerate() {
            let shape = self.shapes[l];
            let (rows, cols, outs) = (shape.rows, shape.cols, counts.outputs());
            let blocks = nonempty_blocks(counts);
            let w = &self.params[shape.weight_range()];
            let b = &self.params[shape.bias_range()];
            let (before, rest) = ws.out.split_at_mut(l);
            let input: &[f64] = if l == 0 { x } else { &before[l - 1] };
            let pre = &mut ws.pre[l];
            let out = &mut rest[0];
            let deriv = &mut ws.deriv[l];
            for s in 0..n {
                let xin = &input[s * cols..(s + 1) * cols];
                let z = &mut pre[s * rows..(s + 1) * rows];
                for ((zi, row), bi) in z.iter_mut().zip(w.chunks_exact(cols)).zip(b) {
                    *zi = bi + dot(row, xin);
                }
                let y = &mut out[s * outs..(s + 1) * outs];
                let d = &mut deriv[s * outs..(s + 1) * outs];
                for block in &blocks {
                    let (o, c, p) = (block.output, block.count, block.pre);
                    activate(
                        block.kind,
                        &z[p..p + c * block.width()],
                        &mut y[o..o + c],
                        &mut d[o..o + c],
                    );
                }
            }
        }
        let last = self.shapes[self.arch.hidden.len()];
        let w = &self.params[last.weight_range()];
        let b = &self.params[last.bias_range()];
        let input: &[f64] = ws.out.last().map_or(x, |v| v.as_slice());
        for s in 0..n {
            let xin = &input[s * last.cols..(s + 1) * last.cols];
            let r = &mut ws.result[s * last.rows..(s + 1) * last.rows];
            for ((ri, row), bi) in r.iter_mut().zip(w.chunks_exact(last.cols)).zip(b) {
                *ri = bi + dot(row, xin);
            }
        }
        &ws.result[..n * last.rows]
    }

    /// Backward pass after [`Network::forward_batch`] on the same `x`, `n` and workspace.
    ///
    /// `grad_result` is dLoss/dOutput (`[s][outputs]`); the parameter gradient is *added* to
    /// `grad` (one entry per parameter).
    pub fn backward_batch(
        &self,
        x: &[f64],
        n: usize,
        ws: &mut BatchWorkspace,
        grad_result: &[f64],
        grad: &mut [f64],
    ) {
        let layers = self.arch.hidden.len();
        for l in (0..=layers).rev() {
            let shape = self.shapes[l];
            let (rows, cols) = (shape.rows, shape.cols);
            // dLoss/dz for this layer's rows, [s][rows].
            let gz: &[f64] = if l == layers {
                grad_result
            } else {
                let counts = &self.arch.hidden[l];
                let outs = counts.outputs();
                let blocks = nonempty_blocks(counts);
                let gy = &ws.grad_out[..n * outs];
                let z = &ws.pre[l];
                let d = &ws.deriv[l];
                let gp = &mut ws.grad_pre[..n * rows];
                for s in 0..n {
                    let gys = &gy[s * outs..(s + 1) * outs];
                    let ds = &d[s * outs..(s + 1) * outs];
                    let zs = &z[s * rows..(s + 1) * rows];
                    let gps = &mut gp[s * rows..(s + 1) * rows];
                    for block in &blocks {
                        let (o, c, p) = (block.output, block.count, block.pre);
                        if block.kind == UnitKind::Mul {
                            for i in 0..c {
                                let g = gys[o + i];
                                gps[p + 2 * i] = g * zs[p + 2 * i + 1];
                                gps[p + 2 * i + 1] = g * zs[p + 2 * i];
                            }
                        } else {
                            for ((gp, &gy), &dv) in gps[p..p + c]
                                .iter_mut()
                                .zip(&gys[o..o + c])
                                .zip(&ds[o..o + c])
                            {
                                *gp = gy * dv;
                            }
                        }
                    }
                }
                &ws.grad_pre[..n * rows]
            };
            let input: &[f64] = if l == 0 { x } else { &ws.out[l - 1] };
            let (gw, gb) = grad[shape.weights..shape.bias + rows].split_at_mut(rows * cols);
            let w = &self.params[shape.weight_range()];
            let need_input_grad = l > 0;
            // The layer input's gradient goes to grad_out, which this layer no longer reads.
            let gx = &mut ws.grad_out[..if need_input_grad { n * cols } else { 0 }];
            gx.fill(0.0);
            for s in 0..n {
                let gzs = &gz[s * rows..(s + 1) * rows];
                let xs = &input[s * cols..(s + 1) * cols];
                for r in 0..rows {
                    let g = gzs[r];
                    if g == 0.0 {
                        continue;
                    }
                    gb[r] += g;
                    let gw_row = &mut gw[r * cols..(r + 1) * cols];
                    for (gwi, xi) in gw_row.iter_mut().zip(xs) {
                        *gwi += g * xi;
                    }
                    if need_input_grad {
                        let w_row = &w[r * cols..(r + 1) * cols];
                        let gxs = &mut gx[s * cols..(s + 1) * cols];
                        for (gxi, wi) in gxs.iter_mut().zip(w_row) {
                            *gxi += g * wi;
                        }
                    }
                }
            }
        }
    }
}

/// The blocks of a layer that have units, gathered once per layer and batch.
fn nonempty_blocks(counts: &UnitCounts) -> Vec<UnitBlock> {
    counts.blocks().filter(|b| b.count > 0).collect()
}

/// Applies one block's unit type to its pre-activations `z`, writing values to `y` and, for
/// single-input units, derivatives to `d`. The unit type is matched once per block so that
/// each inner loop is a single function.
#[inline]
fn activate(kind: UnitKind, z: &[f64], y: &mut [f64], d: &mut [f64]) {
    match kind {
        UnitKind::Id => {
            y.copy_from_slice(z);
            d.fill(1.0);
        }
        UnitKind::Sin => {
            for ((y, d), &z) in y.iter_mut().zip(d).zip(z) {
                (*y, *d) = z.sin_cos();
            }
        }
        UnitKind::Cos => {
            for ((y, d), &z) in y.iter_mut().zip(d).zip(z) {
                let (s, c) = z.sin_cos();
                (*y, *d) = (c, -s);
            }
        }
        UnitKind::Sigmoid => {
            for ((y, d), &z) in y.iter_mut().zip(d).zip(z) {
                let s = sigmoid(z);
                (*y, *d) = (s, s * (1.0 - s));
            }
        }
        UnitKind::Mul => {
            for (y, pair) in y.iter_mut().zip(z.chunks_exact(2)) {
                *y = pair[0] * pair[1];
            }
        }
        UnitKind::Sech => {
            for ((y, d), &z) in y.iter_mut().zip(d).zip(z) {
                let e = (-z.abs()).exp();
                let den = 1.0 + e * e;
                let sech = 2.0 * e / den;
                let tanh = (1.0 - e * e) / den;
                (*y, *d) = (sech, -sech * tanh.copysign(z));
            }
        }
    }
}
