//! The six unit types of TP-EQLN (paper §3.2, eq. 2), plus tanh for the MLP baseline, and how a
//! hidden layer is described by them.
//!
//! A layer is given by a count per unit type, in the canonical order identity, sin, cos, sigmoid,
//! product, sech, tanh. Every unit consumes one pre-activation except the product unit, which consumes
//! two, so a layer with `n` outputs has `n + mul` pre-activations.

use serde::{Deserialize, Serialize};

/// One of the six activation functions of the paper's eq. 2.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum UnitKind {
    /// `f0(z) = z`.
    Id,
    /// `f1(z) = sin z`.
    Sin,
    /// `f2(z) = cos z`.
    Cos,
    /// `f3(z) = 1 / (1 + e^-z)`.
    Sigmoid,
    /// `f4(z0, z1) = z0 * z1`; consumes two pre-activations.
    Mul,
    /// `f5(z) = 2 / (e^z + e^-z)`.
    Sech,
    /// `tanh z`: not one of the paper's units; it makes a plain MLP (the reproduction's
    /// baseline) trainable by the same trainer.
    Tanh,
}

impl UnitKind {
    /// All unit kinds in the canonical order of a layer.
    pub const ALL: [UnitKind; 7] = [
        UnitKind::Id,
        UnitKind::Sin,
        UnitKind::Cos,
        UnitKind::Sigmoid,
        UnitKind::Mul,
        UnitKind::Sech,
        UnitKind::Tanh,
    ];

    /// The name used in model files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            UnitKind::Id => "id",
            UnitKind::Sin => "sin",
            UnitKind::Cos => "cos",
            UnitKind::Sigmoid => "sigmoid",
            UnitKind::Mul => "mul",
            UnitKind::Sech => "sech",
            UnitKind::Tanh => "tanh",
        }
    }

    /// Parses a unit name as written in model files (`id`, `sin`, `cos`, `sigmoid`, `mul`, `sech`,
    /// `tanh`).
    pub fn from_name(name: &str) -> Option<UnitKind> {
        UnitKind::ALL.into_iter().find(|k| k.name() == name)
    }
}

/// Logistic sigmoid, computed without overflow for large |z|.
#[inline]
pub fn sigmoid(z: f64) -> f64 {
    if z >= 0.0 {
        1.0 / (1.0 + (-z).exp())
    } else {
        let e = z.exp();
        e / (1.0 + e)
    }
}

/// Hyperbolic secant `2 / (e^z + e^-z)`, computed from `e^-|z|` so that it never overflows.
#[inline]
pub fn sech(z: f64) -> f64 {
    let e = (-z.abs()).exp();
    2.0 * e / (1.0 + e * e)
}

/// A unit's value and its derivative with respect to its (single) pre-activation.
///
/// Used by training, which needs both; the product unit has two inputs and is handled by the
/// layer code directly.
#[inline(always)]
pub fn value_and_derivative(kind: UnitKind, z: f64) -> (f64, f64) {
    match kind {
        UnitKind::Id | UnitKind::Mul => (z, 1.0),
        UnitKind::Sin => {
            let (s, c) = z.sin_cos();
            (s, c)
        }
        UnitKind::Cos => {
            let (s, c) = z.sin_cos();
            (c, -s)
        }
        UnitKind::Sigmoid => {
            let s = sigmoid(z);
            (s, s * (1.0 - s))
        }
        UnitKind::Sech => {
            // sech' = -sech * tanh; both from e = exp(-|z|) so nothing overflows.
            let e = (-z.abs()).exp();
            let d = 1.0 + e * e;
            let sech = 2.0 * e / d;
            let tanh = (1.0 - e * e) / d;
            (sech, -sech * tanh.copysign(z))
        }
        UnitKind::Tanh => {
            let t = z.tanh();
            (t, 1.0 - t * t)
        }
    }
}

/// A unit's value at pre-activation `z` (not for [`UnitKind::Mul`], which takes two).
#[inline]
pub fn value(kind: UnitKind, z: f64) -> f64 {
    match kind {
        UnitKind::Id | UnitKind::Mul => z,
        UnitKind::Sin => z.sin(),
        UnitKind::Cos => z.cos(),
        UnitKind::Sigmoid => sigmoid(z),
        UnitKind::Sech => sech(z),
        UnitKind::Tanh => z.tanh(),
    }
}

/// How many units of each type a hidden layer has, in canonical order.
///
/// In model files this is the `units` object; zero counts may be omitted there.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UnitCounts {
    /// Identity units.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub id: usize,
    /// Sine units.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub sin: usize,
    /// Cosine units.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub cos: usize,
    /// Sigmoid units.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub sigmoid: usize,
    /// Product units (two pre-activations each).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub mul: usize,
    /// Hyperbolic secant units.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub sech: usize,
    /// Hyperbolic tangent units (not the paper's; the MLP baseline's).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub tanh: usize,
}

fn is_zero(n: &usize) -> bool {
    *n == 0
}

impl UnitCounts {
    /// `k x {I, sin, cos, sigma, x, sech}`: `k` units of every type (the paper's Table 2 notation).
    pub fn uniform(k: usize) -> UnitCounts {
        UnitCounts {
            id: k,
            sin: k,
            cos: k,
            sigmoid: k,
            mul: k,
            sech: k,
            tanh: 0,
        }
    }

    /// The count of one unit type.
    pub fn get(&self, kind: UnitKind) -> usize {
        match kind {
            UnitKind::Id => self.id,
            UnitKind::Sin => self.sin,
            UnitKind::Cos => self.cos,
            UnitKind::Sigmoid => self.sigmoid,
            UnitKind::Mul => self.mul,
            UnitKind::Sech => self.sech,
            UnitKind::Tanh => self.tanh,
        }
    }

    /// A mutable reference to the count of one unit type.
    pub fn get_mut(&mut self, kind: UnitKind) -> &mut usize {
        match kind {
            UnitKind::Id => &mut self.id,
            UnitKind::Sin => &mut self.sin,
            UnitKind::Cos => &mut self.cos,
            UnitKind::Sigmoid => &mut self.sigmoid,
            UnitKind::Mul => &mut self.mul,
            UnitKind::Sech => &mut self.sech,
            UnitKind::Tanh => &mut self.tanh,
        }
    }

    /// Number of layer outputs (one per unit).
    pub fn outputs(&self) -> usize {
        UnitKind::ALL.iter().map(|&k| self.get(k)).sum()
    }

    /// Number of pre-activations (rows of the layer's weight matrix): product units take two.
    pub fn pre_activations(&self) -> usize {
        self.outputs() + self.mul
    }

    /// Blocks of units in canonical order: `(kind, count, first output, first pre-activation)`.
    pub fn blocks(&self) -> impl Iterator<Item = UnitBlock> + '_ {
        let mut out = 0;
        let mut pre = 0;
        UnitKind::ALL.into_iter().map(move |kind| {
            let count = self.get(kind);
            let block = UnitBlock {
                kind,
                count,
                output: out,
                pre,
            };
            out += count;
            pre += if kind == UnitKind::Mul {
                2 * count
            } else {
                count
            };
            block
        })
    }

    /// The unit that produces layer output `index`, and that unit's index within its block.
    pub fn unit_of_output(&self, index: usize) -> Option<(UnitKind, usize)> {
        self.blocks()
            .find(|b| index >= b.output && index < b.output + b.count)
            .map(|b| (b.kind, index - b.output))
    }
}

impl UnitBlock {
    /// Pre-activations each unit of the block consumes (2 for products, else 1).
    pub fn width(&self) -> usize {
        if self.kind == UnitKind::Mul {
            2
        } else {
            1
        }
    }
}

/// A run of units of one type inside a layer, as yielded by [`UnitCounts::blocks`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct UnitBlock {
    /// Unit type of the block.
    pub kind: UnitKind,
    /// Number of units in the block.
    pub count: usize,
    /// Index of the block's first output in the layer's outputs.
    pub output: usize,
    /// Index of the block's first pre-activation row.
    pub pre: usize,
}

/// Applies a layer's units to its pre-activations `z`, writing one value per unit to `y`;
/// `blocks` are the layer's non-empty [`UnitCounts::blocks`], one loop per block with its
/// function known (the single-query forward of [`crate::network::Network`]).
///
/// `z` has the layer's pre-activations and `y` one entry per unit.
#[inline]
pub fn apply_blocks(blocks: &[UnitBlock], z: &[f64], y: &mut [f64]) {
    for b in blocks {
        let outs = &mut y[b.output..b.output + b.count];
        let pre = &z[b.pre..b.pre + b.width() * b.count];
        match b.kind {
            UnitKind::Mul => {
                for (o, pair) in outs.iter_mut().zip(pre.chunks_exact(2)) {
                    *o = pair[0] * pair[1];
                }
            }
            UnitKind::Id => outs.copy_from_slice(pre),
            UnitKind::Sin => map_into(outs, pre, f64::sin),
            UnitKind::Cos => map_into(outs, pre, f64::cos),
            UnitKind::Sigmoid => map_into(outs, pre, sigmoid),
            UnitKind::Sech => map_into(outs, pre, sech),
            UnitKind::Tanh => map_into(outs, pre, f64::tanh),
        }
    }
}

#[inline(always)]
fn map_into(outs: &mut [f64], pre: &[f64], f: impl Fn(f64) -> f64) {
    for (o, &zi) in outs.iter_mut().zip(pre) {
        *o = f(zi);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn central_difference(kind: UnitKind, z: f64) -> f64 {
        let h = 1e-6 * z.abs().max(1.0);
        (value(kind, z + h) - value(kind, z - h)) / (2.0 * h)
    }

    #[test]
    fn derivatives_match_central_differences() {
        for kind in [
            UnitKind::Id,
            UnitKind::Sin,
            UnitKind::Cos,
            UnitKind::Sigmoid,
            UnitKind::Sech,
            UnitKind::Tanh,
        ] {
            for &z in &[-30.0, -3.1, -0.7, -1e-3, 0.0, 0.2, 1.9, 12.0] {
                let (v, d) = value_and_derivative(kind, z);
                assert_eq!(v, value(kind, z), "{kind:?} value at {z}");
                let fd = central_difference(kind, z);
                assert!(
                    (d - fd).abs() <= 1e-7 * (1.0 + fd.abs()),
                    "{kind:?}'({z}) = {d}, finite difference {fd}"
                );
            }
        }
    }

    #[test]
    fn sigmoid_and_sech_do_not_overflow() {
        assert_eq!(sigmoid(-1000.0), 0.0);
        assert_eq!(sigmoid(1000.0), 1.0);
        assert_eq!(sech(1000.0), 0.0);
        assert_eq!(sech(0.0), 1.0);
        let (_, d) = value_and_derivative(UnitKind::Sech, -800.0);
        assert!(d.is_finite());
    }

    #[test]
    fn counts_describe_layout() {
        let c = UnitCounts {
            id: 2,
            sin: 1,
            cos: 0,
            sigmoid: 1,
            mul: 2,
            sech: 1,
            tanh: 1,
        };
        assert_eq!(c.outputs(), 8);
        assert_eq!(c.pre_activations(), 10);
        let blocks: Vec<_> = c.blocks().collect();
        assert_eq!(blocks[4].kind, UnitKind::Mul);
        assert_eq!((blocks[4].output, blocks[4].pre), (4, 4));
        assert_eq!((blocks[5].output, blocks[5].pre), (6, 8));
        assert_eq!(c.unit_of_output(5), Some((UnitKind::Mul, 1)));
        let z = [1.0, 2.0, 0.5, 0.0, 3.0, 4.0, -2.0, 5.0, 0.0, 0.5];
        let mut y = [0.0; 8];
        let blocks: Vec<UnitBlock> = c.blocks().filter(|b| b.count > 0).collect();
        apply_blocks(&blocks, &z, &mut y);
        assert_eq!(y[0..2], [1.0, 2.0]);
        assert_eq!(y[2], 0.5f64.sin());
        assert_eq!(y[3], 0.5);
        assert_eq!(y[4..6], [12.0, -10.0]);
        assert_eq!(y[6], 1.0);
        assert_eq!(y[7], 0.5f64.tanh());
    }
}
