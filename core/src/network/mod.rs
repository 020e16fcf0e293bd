//! The TP-EQLN feed-forward network (paper §3.2): hidden layers of mixed units and a linear output.
//!
//! All parameters live in one flat vector, layer after layer, each layer's weight matrix row-major
//! (one row per pre-activation, as in the model file) followed by its bias. One flat vector keeps
//! the optimizer, the L1 term and the pruning mask a single loop each.

mod batch;

pub use batch::BatchWorkspace;

use crate::units::{apply_blocks, UnitBlock, UnitCounts};

/// The shape of a network: input count, hidden layers by unit counts, output count.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Architecture {
    /// Number of inputs: task parameters then time.
    pub inputs: usize,
    /// Hidden layers, first to last.
    pub hidden: Vec<UnitCounts>,
    /// Number of linear outputs.
    pub outputs: usize,
}

/// Where one layer's parameters sit in the flat parameter vector.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LayerShape {
    /// Rows of the weight matrix (pre-activations, or outputs for the output layer).
    pub rows: usize,
    /// Columns of the weight matrix (the layer's inputs).
    pub cols: usize,
    /// Offset of the row-major weight matrix.
    pub weights: usize,
    /// Offset of the bias vector.
    pub bias: usize,
}

impl LayerShape {
    /// Range of this layer's weights in the flat parameter vector.
    pub fn weight_range(&self) -> std::ops::Range<usize> {
        self.weights..self.weights + self.rows * self.cols
    }

    /// Range of this layer's biases in the flat parameter vector.
    pub fn bias_range(&self) -> std::ops::Range<usize> {
        self.bias..self.bias + self.rows
    }
}

impl Architecture {
    /// Parameter layout of every layer: hidden layers first, the output layer last.
    pub fn layer_shapes(&self) -> Vec<LayerShape> {
        let mut shapes = Vec::with_capacity(self.hidden.len() + 1);
        let mut offset = 0;
        let mut cols = self.inputs;
        let rows_per_layer = self
            .hidden
            .iter()
            .map(|c| (c.pre_activations(), c.outputs()))
            .chain(std::iter::once((self.outputs, self.outputs)));
        for (rows, outs) in rows_per_layer {
            shapes.push(LayerShape {
                rows,
                cols,
                weights: offset,
                bias: offset + rows * cols,
            });
            offset += rows * cols + rows;
            cols = outs;
        }
        shapes
    }

    /// Total number of weights and biases.
    pub fn parameter_count(&self) -> usize {
        self.layer_shapes().last().map_or(0, |s| s.bias + s.rows)
    }

    /// Widest vector any layer reads or writes (sizes the single-query scratch buffers).
    pub fn max_width(&self) -> usize {
        self.hidden
            .iter()
            .map(UnitCounts::pre_activations)
            .chain([self.inputs, self.outputs])
            .max()
            .unwrap_or(0)
    }
}

/// A network with its parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct Network {
    arch: Architecture,
    shapes: Vec<LayerShape>,
    /// Per hidden layer, its unit blocks that have units: the single-query forward walks
    /// these instead of every unit type.
    blocks: Vec<Vec<UnitBlock>>,
    params: Vec<f64>,
}

fn nonempty_blocks(arch: &Architecture) -> Vec<Vec<UnitBlock>> {
    arch.hidden
        .iter()
        .map(|c| c.blocks().filter(|b| b.count > 0).collect())
        .collect()
}

/// Reusable buffers for [`Network::forward_with`], so that a query allocates nothing.
#[derive(Clone, Debug)]
pub struct Scratch {
    a: Vec<f64>,
    b: Vec<f64>,
}

impl Scratch {
    /// Buffers large enough for `network`.
    pub fn new(network: &Network) -> Scratch {
        let w = network.arch.max_width();
        Scratch {
            a: vec![0.0; w],
            b: vec![0.0; w],
        }
    }
}

impl Network {
    /// A network of the given shape with every parameter zero.
    pub fn zeros(arch: Architecture) -> Network {
        let shapes = arch.layer_shapes();
        let params = vec![0.0; arch.parameter_count()];
        Network {
            blocks: nonempty_blocks(&arch),
            arch,
            shapes,
            params,
        }
    }

    /// A network of the given shape with the given flat parameters.
    ///
    /// Returns `None` when `params` does not have [`Architecture::parameter_count`] entries.
    pub fn from_params(arch: Architecture, params: Vec<f64>) -> Option<Network> {
        (params.len() == arch.parameter_count()).then(|| Network {
            shapes: arch.layer_shapes(),
            blocks: nonempty_blocks(&arch),
            arch,
            params,
        })
    }

    /// The network's shape.
    pub fn architecture(&self) -> &Architecture {
        &self.arch
    }

    /// Parameter layout of every layer (hidden layers, then the output layer).
    pub fn shapes(&self) -> &[LayerShape] {
        &self.shapes
    }

    /// All parameters, flat.
    pub fn params(&self) -> &[f64] {
        &self.params
    }

    /// All parameters, flat and mutable.
    pub fn params_mut(&mut self) -> &mut [f64] {
        &mut self.params
    }

    /// Number of inputs.
    pub fn inputs(&self) -> usize {
        self.arch.inputs
    }

    /// Number of outputs.
    pub fn outputs(&self) -> usize {
        self.arch.outputs
    }

    /// Number of parameters that are not exactly zero.
    pub fn nonzero_count(&self) -> usize {
        self.params.iter().filter(|&&p| p != 0.0).count()
    }

    /// Row `row` of layer `layer`'s weight matrix.
    pub fn weight_row(&self, layer: usize, row: usize) -> &[f64] {
        let s = self.shapes[layer];
        &self.params[s.weights + row * s.cols..s.weights + (row + 1) * s.cols]
    }

    /// Layer `layer`'s bias vector.
    pub fn bias(&self, layer: usize) -> &[f64] {
        &self.params[self.shapes[layer].bias_range()]
    }

    /// Copies every layer of `from` (weights and biases) into this network's layers from
    /// `offset` on; each pair of layers must have the same shape.
    pub fn copy_layers_from(&mut self, from: &Network, offset: usize) {
        for (old, new) in from.shapes.iter().zip(&self.shapes[offset..]) {
            self.params[new.weight_range()].copy_from_slice(&from.params[old.weight_range()]);
            self.params[new.bias_range()].copy_from_slice(&from.params[old.bias_range()]);
        }
    }

    /// Forward pass for one input, using caller-provided buffers; allocates nothing.
    ///
    /// `input` has [`Network::inputs`] entries and `out` has [`Network::outputs`].
    pub fn forward_with(&self, input: &[f64], scratch: &mut Scratch, out: &mut [f64]) {
        let Scratch { a: y, b: z } = scratch;
        y[..input.len()].copy_from_slice(input);
        for ((counts, shape), blocks) in self.arch.hidden.iter().zip(&self.shapes).zip(&self.blocks)
        {
            self.affine(shape, &y[..shape.cols], &mut z[..shape.rows]);
            apply_blocks(blocks, &z[..shape.rows], &mut y[..counts.outputs()]);
        }
        if let Some(shape) = self.shapes.last() {
            self.affine(shape, &y[..shape.cols], out);
        }
    }

    /// Forward pass for one input, allocating its buffers (convenient, not for hot loops).
    pub fn forward(&self, input: &[f64]) -> Vec<f64> {
        let mut scratch = Scratch::new(self);
        let mut out = vec![0.0; self.arch.outputs];
        self.forward_with(input, &mut scratch, &mut out);
        out
    }

    fn affine(&self, shape: &LayerShape, x: &[f64], z: &mut [f64]) {
        let w = &self.params[shape.weight_range()];
        let b = &self.params[shape.bias_range()];
        for ((zi, row), bi) in z.iter_mut().zip(w.chunks_exact(shape.cols)).zip(b) {
            *zi = bi + dot(row, x);
        }
    }
}

#[inline]
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::UnitKind;

    #[test]
    fn layout_matches_model_file_order() {
        let arch = Architecture {
            inputs: 2,
            hidden: vec![UnitCounts::uniform(1)],
            outputs: 1,
        };
        let shapes = arch.layer_shapes();
        assert_eq!(shapes[0].rows, 7);
        assert_eq!(shapes[0].cols, 2);
        assert_eq!(shapes[1].cols, 6);
        assert_eq!(arch.parameter_count(), 7 * 2 + 7 + 6 + 1);
    }

    #[test]
    fn forward_of_hand_built_network() {
        // One hidden layer: id, sin, mul; output = id + sin + mul.
        let arch = Architecture {
            inputs: 2,
            hidden: vec![UnitCounts::of(&[
                UnitKind::Id,
                UnitKind::Sin,
                UnitKind::Mul,
            ])],
            outputs: 1,
        };
        let mut net = Network::zeros(arch);
        let p = net.params_mut();
        // rows: id <- x0, sin <- x1, mul <- (x0, x1 + 1)
        p[..8].copy_from_slice(&[1.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 1.0]);
        p[8..12].copy_from_slice(&[0.0, 0.0, 0.0, 1.0]);
        p[12..15].copy_from_slice(&[1.0, 1.0, 1.0]);
        p[15] = 0.5;
        let (x0, x1) = (0.3_f64, -1.2_f64);
        let y = net.forward(&[x0, x1]);
        let expect = x0 + x1.sin() + x0 * (x1 + 1.0) + 0.5;
        assert!((y[0] - expect).abs() < 1e-15, "{} vs {expect}", y[0]);
    }
}
