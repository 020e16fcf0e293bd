//! The six unit types of TP-EQLN (paper §3.2, eq. 2), tanh for the MLP baseline, and the wider
//! library of symbolic regression (`exp`, square, a safe division, the Gaussian bell and the
//! reciprocal:
//! docs/training.md, "Unit library"), and how a hidden layer is described by them.
//!
//! A layer is given by a count per unit type, in the canonical order identity, sin, cos,
//! sigmoid, product, sech, tanh, exp, square, division, Gaussian, reciprocal. Every unit consumes one pre-activation
//! except the product and the division, which consume two, so a layer with `n` outputs has
//! `n + mul + div` pre-activations.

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
    /// `e^z`. Training and polishing clamp its input at [`EXP_TRAINING_LIMIT`] so that a
    /// wandering weight cannot overflow the loss; the model itself computes `e^z`.
    Exp,
    /// `z²`.
    Square,
    /// The analytic quotient `z0 / √(1 + z1²)` (Ni, Drieberg & Rockett 2013): division that
    /// is smooth and bounded for every denominator; consumes two pre-activations.
    Div,
    /// The Gaussian bell `e^(−z²)`: a bump in one unit (the `exp` of a `square` in two).
    Gauss,
    /// The reciprocal `1/z`. No family of the search space trains it: the polynomial stage
    /// writes a negative power of an input with it, and only of an input that keeps one sign
    /// over the feature box and time range, so the exporter can prove it finite. Training and
    /// polishing hold `|z|` at [`RECIP_TRAINING_LIMIT`] or more.
    Recip,
}

/// Smallest `|z|` of a `recip` unit in training and polishing: nearer the pole the unit is held
/// at `±1/RECIP_TRAINING_LIMIT` with zero slope, so that one step across it cannot overflow the
/// loss. The model and generated code compute `1/z` itself.
pub const RECIP_TRAINING_LIMIT: f64 = 1e-8;

/// Largest input of an `exp` unit in training and polishing (`e^50 ≈ 5·10²¹`): beyond it the
/// unit is held at `e^50` with zero slope. The model and generated code compute `e^z` itself.
pub const EXP_TRAINING_LIMIT: f64 = 50.0;

/// `a / √(1 + b²)`.
#[inline]
pub fn analytic_quotient(a: f64, b: f64) -> f64 {
    a / (1.0 + b * b).sqrt()
}

impl UnitKind {
    /// All unit kinds in the canonical order of a layer.
    pub const ALL: [UnitKind; 12] = [
        UnitKind::Id,
        UnitKind::Sin,
        UnitKind::Cos,
        UnitKind::Sigmoid,
        UnitKind::Mul,
        UnitKind::Sech,
        UnitKind::Tanh,
        UnitKind::Exp,
        UnitKind::Square,
        UnitKind::Div,
        UnitKind::Gauss,
        UnitKind::Recip,
    ];

    /// Pre-activations one unit consumes: 2 for the product and the division, else 1.
    pub fn arity(self) -> usize {
        match self {
            UnitKind::Mul | UnitKind::Div => 2,
            _ => 1,
        }
    }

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
            UnitKind::Exp => "exp",
            UnitKind::Square => "square",
            UnitKind::Div => "div",
            UnitKind::Gauss => "gauss",
            UnitKind::Recip => "recip",
        }
    }

    /// Parses a unit name as written in model files (`id`, `sin`, `cos`, `sigmoid`, `mul`, `sech`,
    /// `tanh`, `exp`, `square`, `div`, `gauss`, `recip`).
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

/// A unit's value and its derivative with respect to its (single) pre-activation, as training
/// and polishing compute them (`exp` clamped at [`EXP_TRAINING_LIMIT`]).
///
/// The product and the division have two inputs and are handled by the layer code directly.
#[inline(always)]
pub fn value_and_derivative(kind: UnitKind, z: f64) -> (f64, f64) {
    match kind {
        UnitKind::Id | UnitKind::Mul | UnitKind::Div => (z, 1.0),
        UnitKind::Exp => {
            if z < EXP_TRAINING_LIMIT {
                let e = z.exp();
                (e, e)
            } else {
                (EXP_TRAINING_LIMIT.exp(), 0.0)
            }
        }
        UnitKind::Square => (z * z, 2.0 * z),
        UnitKind::Gauss => {
            let e = (-(z * z)).exp();
            (e, -2.0 * z * e)
        }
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
        UnitKind::Recip => {
            if z.abs() >= RECIP_TRAINING_LIMIT {
                let r = 1.0 / z;
                (r, -r * r)
            } else {
                ((1.0 / RECIP_TRAINING_LIMIT).copysign(z), 0.0)
            }
        }
    }
}

/// A unit's value at pre-activation `z` as the model computes it (not for the two-input
/// [`UnitKind::Mul`] and [`UnitKind::Div`]).
#[inline]
pub fn value(kind: UnitKind, z: f64) -> f64 {
    match kind {
        UnitKind::Id | UnitKind::Mul | UnitKind::Div => z,
        UnitKind::Exp => z.exp(),
        UnitKind::Square => z * z,
        UnitKind::Gauss => (-(z * z)).exp(),
        UnitKind::Sin => z.sin(),
        UnitKind::Cos => z.cos(),
        UnitKind::Sigmoid => sigmoid(z),
        UnitKind::Sech => sech(z),
        UnitKind::Tanh => z.tanh(),
        UnitKind::Recip => 1.0 / z,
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
    /// Exponential units.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub exp: usize,
    /// Square units.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub square: usize,
    /// Analytic-quotient division units (two pre-activations each).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub div: usize,
    /// Gaussian units `e^(−z²)`.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub gauss: usize,
    /// Reciprocal units `1/z`.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub recip: usize,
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
            ..UnitCounts::default()
        }
    }

    /// One unit of every kind listed, a kind listed twice counting twice.
    pub fn of(kinds: &[UnitKind]) -> UnitCounts {
        let mut counts = UnitCounts::default();
        for &kind in kinds {
            *counts.get_mut(kind) += 1;
        }
        counts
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
            UnitKind::Exp => self.exp,
            UnitKind::Square => self.square,
            UnitKind::Div => self.div,
            UnitKind::Gauss => self.gauss,
            UnitKind::Recip => self.recip,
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
            UnitKind::Exp => &mut self.exp,
            UnitKind::Square => &mut self.square,
            UnitKind::Div => &mut self.div,
            UnitKind::Gauss => &mut self.gauss,
            UnitKind::Recip => &mut self.recip,
        }
    }

    /// Number of layer outputs (one per unit).
    pub fn outputs(&self) -> usize {
        UnitKind::ALL.iter().map(|&k| self.get(k)).sum()
    }

    /// Number of pre-activations (rows of the layer's weight matrix): products and divisions
    /// take two.
    pub fn pre_activations(&self) -> usize {
        self.outputs() + self.mul + self.div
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
            pre += kind.arity() * count;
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
    /// Pre-activations each unit of the block consumes (2 for products and divisions, else 1).
    pub fn width(&self) -> usize {
        self.kind.arity()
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
            UnitKind::Div => {
                for (o, pair) in outs.iter_mut().zip(pre.chunks_exact(2)) {
                    *o = analytic_quotient(pair[0], pair[1]);
                }
            }
            UnitKind::Id => outs.copy_from_slice(pre),
            UnitKind::Exp => map_into(outs, pre, f64::exp),
            UnitKind::Square => map_into(outs, pre, |z| z * z),
            UnitKind::Gauss => map_into(outs, pre, |z| (-(z * z)).exp()),
            UnitKind::Sin => map_into(outs, pre, f64::sin),
            UnitKind::Cos => map_into(outs, pre, f64::cos),
            UnitKind::Sigmoid => map_into(outs, pre, sigmoid),
            UnitKind::Sech => map_into(outs, pre, sech),
            UnitKind::Tanh => map_into(outs, pre, f64::tanh),
            UnitKind::Recip => map_into(outs, pre, f64::recip),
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
            UnitKind::Exp,
            UnitKind::Square,
            UnitKind::Gauss,
            UnitKind::Recip,
        ] {
            for &z in &[-30.0, -3.1, -0.7, -1e-3, 0.0, 0.2, 1.9, 12.0] {
                // Near its pole a central difference is not accurate enough to compare.
                if kind == UnitKind::Recip && f64::abs(z) < 0.1 {
                    continue;
                }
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
    fn exp_is_clamped_in_training_only() {
        let (v, d) = value_and_derivative(UnitKind::Exp, 800.0);
        assert_eq!((v, d), (EXP_TRAINING_LIMIT.exp(), 0.0));
        assert!(value(UnitKind::Exp, 800.0).is_infinite());
        assert_eq!(value(UnitKind::Exp, 1.5), 1.5f64.exp());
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
            ..UnitCounts::default()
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

    #[test]
    fn the_wider_library_lays_out_after_the_paper_units() {
        let c = UnitCounts::of(&[
            UnitKind::Id,
            UnitKind::Mul,
            UnitKind::Exp,
            UnitKind::Square,
            UnitKind::Square,
            UnitKind::Div,
        ]);
        assert_eq!(c.outputs(), 6);
        assert_eq!(c.pre_activations(), 8);
        let blocks: Vec<UnitBlock> = c.blocks().filter(|b| b.count > 0).collect();
        let kinds: Vec<UnitKind> = blocks.iter().map(|b| b.kind).collect();
        assert_eq!(
            kinds,
            [
                UnitKind::Id,
                UnitKind::Mul,
                UnitKind::Exp,
                UnitKind::Square,
                UnitKind::Div
            ]
        );
        // Rows: id, mul a, mul b, exp, square, square, div a, div b.
        let z = [1.0, 2.0, 3.0, 0.5, -3.0, 0.25, 6.0, 0.75];
        let mut y = [0.0; 6];
        apply_blocks(&blocks, &z, &mut y);
        assert_eq!(y[..2], [1.0, 6.0]);
        assert_eq!(y[2], 0.5f64.exp());
        assert_eq!(y[3..5], [9.0, 0.0625]);
        assert_eq!(y[5], 6.0 / 1.5625f64.sqrt());
        assert_eq!(c.unit_of_output(5), Some((UnitKind::Div, 0)));
    }
}
