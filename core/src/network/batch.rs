//! Batched forward and backward passes for training, on caller-owned buffers.
//!
//! Samples are stored sample-major (`[sample][feature]`), so each sample's inputs are contiguous
//! and the inner loops run over a weight row and a sample's vector together. The forward pass keeps
//! every layer's pre-activations, outputs and unit derivatives, so the backward pass needs no
//! transcendental call. Nothing here allocates once the workspace is sized.

use super::{dot, Network};
use crate::units::{analytic_quotient, value_and_derivative, UnitBlock, UnitKind};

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
            .max(network.arch.outputs)
            // The input gradient of [`Network::input_gradient`] lands here too.
            .max(network.arch.inputs);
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

    /// The outputs of hidden layer `layer` from the last [`Network::forward_batch`], `[s][outs]`
    /// (longer than the batch when the buffers are).
    pub fn hidden_outputs(&self, layer: usize) -> &[f64] {
        &self.out[layer]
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
            let blocks = &self.blocks[l];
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
            }
            // One unit type at a time over the whole batch: the type is matched once per
            // block, not once per unit and sample (1x layers have one unit per block).
            let strides = Strides { n, rows, outs };
            for block in blocks {
                activate(block, strides, pre, out, deriv);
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
                let outs = self.arch.hidden[l].outputs();
                units_backward(
                    &self.blocks[l],
                    [n, outs, rows],
                    &ws.grad_out[..n * outs],
                    &ws.pre[l],
                    &ws.deriv[l],
                    &mut ws.grad_pre[..n * rows],
                );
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
                for (gbi, &g) in gb.iter_mut().zip(gzs) {
                    *gbi += g;
                }
                let rows_iter = gzs.iter().zip(gw.chunks_exact_mut(cols));
                if need_input_grad {
                    let gxs = &mut gx[s * cols..(s + 1) * cols];
                    for ((&g, gw_row), w_row) in rows_iter.zip(w.chunks_exact(cols)) {
                        if g == 0.0 {
                            continue;
                        }
                        for ((gwi, gxi), (&xi, &wi)) in gw_row
                            .iter_mut()
                            .zip(gxs.iter_mut())
                            .zip(xs.iter().zip(w_row))
                        {
                            *gwi += g * xi;
                            *gxi += g * wi;
                        }
                    }
                } else {
                    for (&g, gw_row) in rows_iter {
                        for (gwi, &xi) in gw_row.iter_mut().zip(xs) {
                            *gwi += g * xi;
                        }
                    }
                }
            }
        }
    }

    /// dLoss/dInput (`[s][inputs]`) after [`Network::backward_batch`] on the same `n`,
    /// workspace and `grad_result`, for a network whose inputs are another network's outputs
    /// (the CNMP baseline's decoder reads its encoder's latent).
    pub fn input_gradient<'w>(
        &self,
        n: usize,
        ws: &'w mut BatchWorkspace,
        grad_result: &[f64],
    ) -> &'w [f64] {
        let shape = self.shapes[0];
        let (rows, cols) = (shape.rows, shape.cols);
        // The first layer's dLoss/dz: what the backward pass left in grad_pre.
        let gz: &[f64] = if self.arch.hidden.is_empty() {
            grad_result
        } else {
            &ws.grad_pre[..n * rows]
        };
        let w = &self.params[shape.weight_range()];
        let gx = &mut ws.grad_out[..n * cols];
        gx.fill(0.0);
        for s in 0..n {
            let gxs = &mut gx[s * cols..(s + 1) * cols];
            for (&g, w_row) in gz[s * rows..(s + 1) * rows]
                .iter()
                .zip(w.chunks_exact(cols))
            {
                if g == 0.0 {
                    continue;
                }
                for (gxi, &wi) in gxs.iter_mut().zip(w_row) {
                    *gxi += g * wi;
                }
            }
        }
        &ws.grad_out[..n * cols]
    }
}

/// Row lengths of a layer's batch buffers.
#[derive(Clone, Copy)]
struct Strides {
    n: usize,
    rows: usize,
    outs: usize,
}

/// Applies `f` (value and derivative) to one block's pre-activations for every sample.
#[inline(always)]
fn map_block(
    b: &UnitBlock,
    st: Strides,
    pre: &[f64],
    y: &mut [f64],
    d: &mut [f64],
    f: impl Fn(f64) -> (f64, f64),
) {
    let (o, c, p) = (b.output, b.count, b.pre);
    for s in 0..st.n {
        let zs = &pre[s * st.rows + p..s * st.rows + p + c];
        let ys = &mut y[s * st.outs + o..s * st.outs + o + c];
        let ds = &mut d[s * st.outs + o..s * st.outs + o + c];
        for ((y, d), &z) in ys.iter_mut().zip(ds).zip(zs) {
            (*y, *d) = f(z);
        }
    }
}

/// Applies one block's unit type to its pre-activations for every sample, writing values to
/// `y` and, for single-input units, derivatives to `d` (as training computes them: `exp`'s
/// input clamped at [`crate::units::EXP_TRAINING_LIMIT`]).
fn activate(b: &UnitBlock, st: Strides, pre: &[f64], y: &mut [f64], d: &mut [f64]) {
    // Each arm passes a constant kind, so the match inside value_and_derivative folds away.
    match b.kind {
        UnitKind::Id => map_block(b, st, pre, y, d, |z| value_and_derivative(UnitKind::Id, z)),
        UnitKind::Sin => map_block(b, st, pre, y, d, |z| value_and_derivative(UnitKind::Sin, z)),
        UnitKind::Cos => map_block(b, st, pre, y, d, |z| value_and_derivative(UnitKind::Cos, z)),
        UnitKind::Sigmoid => map_block(b, st, pre, y, d, |z| {
            value_and_derivative(UnitKind::Sigmoid, z)
        }),
        UnitKind::Mul => {
            let (o, c, p) = (b.output, b.count, b.pre);
            for s in 0..st.n {
                let zs = &pre[s * st.rows + p..s * st.rows + p + 2 * c];
                let ys = &mut y[s * st.outs + o..s * st.outs + o + c];
                for (y, pair) in ys.iter_mut().zip(zs.chunks_exact(2)) {
                    *y = pair[0] * pair[1];
                }
            }
        }
        UnitKind::Div => {
            let (o, c, p) = (b.output, b.count, b.pre);
            for s in 0..st.n {
                let zs = &pre[s * st.rows + p..s * st.rows + p + 2 * c];
                let ys = &mut y[s * st.outs + o..s * st.outs + o + c];
                for (y, pair) in ys.iter_mut().zip(zs.chunks_exact(2)) {
                    *y = analytic_quotient(pair[0], pair[1]);
                }
            }
        }
        UnitKind::Sech => map_block(b, st, pre, y, d, |z| {
            value_and_derivative(UnitKind::Sech, z)
        }),
        UnitKind::Tanh => map_block(b, st, pre, y, d, |z| {
            value_and_derivative(UnitKind::Tanh, z)
        }),
        UnitKind::Exp => map_block(b, st, pre, y, d, |z| value_and_derivative(UnitKind::Exp, z)),
        UnitKind::Square => map_block(b, st, pre, y, d, |z| {
            value_and_derivative(UnitKind::Square, z)
        }),
        UnitKind::Gauss => map_block(b, st, pre, y, d, |z| {
            value_and_derivative(UnitKind::Gauss, z)
        }),
        UnitKind::Recip => map_block(b, st, pre, y, d, |z| {
            value_and_derivative(UnitKind::Recip, z)
        }),
    }
}

/// dLoss/dz of one hidden layer's pre-activations `gp` (`[sample][rows]`) from dLoss/dy of
/// its outputs `gy` (`[sample][outs]`), its pre-activations `z` and the unit derivatives `d`
/// of the forward pass.
fn units_backward(
    blocks: &[UnitBlock],
    [n, outs, rows]: [usize; 3],
    gy: &[f64],
    z: &[f64],
    d: &[f64],
    gp: &mut [f64],
) {
    for s in 0..n {
        let gys = &gy[s * outs..(s + 1) * outs];
        let ds = &d[s * outs..(s + 1) * outs];
        let zs = &z[s * rows..(s + 1) * rows];
        let gps = &mut gp[s * rows..(s + 1) * rows];
        for b in blocks {
            let (o, p, c) = (b.output, b.pre, b.count);
            match b.kind {
                UnitKind::Mul => {
                    for i in 0..c {
                        let g = gys[o + i];
                        let q = p + 2 * i;
                        gps[q] = g * zs[q + 1];
                        gps[q + 1] = g * zs[q];
                    }
                }
                UnitKind::Div => {
                    // y = a (1 + b²)^(-1/2): dy/da = r, dy/db = −a b r³.
                    for i in 0..c {
                        let g = gys[o + i];
                        let q = p + 2 * i;
                        let (a, bb) = (zs[q], zs[q + 1]);
                        let r = 1.0 / (1.0 + bb * bb).sqrt();
                        gps[q] = g * r;
                        gps[q + 1] = -g * a * bb * r * r * r;
                    }
                }
                _ => {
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
    }
}
