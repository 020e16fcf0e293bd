//! Evaluating a [`Function`] in-process with exactly the arithmetic the printed code performs:
//! the same operation order, precision (f64 or f32) and math library (the platform's or the
//! built-in one, compiled here from the very source text the backends emit). This is how the
//! deviation printed in every generated file's header is measured.

use eqln_core::expr::Func;

use crate::lower::{lower, Join, Lowered, Term};
use crate::options::{MathLib, Precision};
use crate::schedule::{Function, Operand};

#[allow(clippy::excessive_precision)]
mod builtin_f64 {
    include!("math/builtin_f64.rs");
    pub(crate) fn sin(x: f64) -> f64 {
        eqln_sin(x)
    }
    pub(crate) fn cos(x: f64) -> f64 {
        eqln_cos(x)
    }
    pub(crate) fn exp(x: f64) -> f64 {
        eqln_exp(x)
    }
    pub(crate) fn sqrt(x: f64) -> f64 {
        eqln_sqrt(x)
    }
}

#[allow(clippy::excessive_precision)]
mod builtin_f32 {
    include!("math/builtin_f32.rs");
    pub(crate) fn sin(x: f32) -> f32 {
        eqln_sin(x)
    }
    pub(crate) fn cos(x: f32) -> f32 {
        eqln_cos(x)
    }
    pub(crate) fn exp(x: f32) -> f32 {
        eqln_exp(x)
    }
    pub(crate) fn sqrt(x: f32) -> f32 {
        eqln_sqrt(x)
    }
}

/// The built-in math functions as compiled from the emitted source, for tests and benchmarks.
pub mod builtin {
    /// Built-in `sin` (f64).
    pub fn sin_f64(x: f64) -> f64 {
        super::builtin_f64::sin(x)
    }
    /// Built-in `cos` (f64).
    pub fn cos_f64(x: f64) -> f64 {
        super::builtin_f64::cos(x)
    }
    /// Built-in `exp` (f64).
    pub fn exp_f64(x: f64) -> f64 {
        super::builtin_f64::exp(x)
    }
    /// Built-in `sqrt` (f64).
    pub fn sqrt_f64(x: f64) -> f64 {
        super::builtin_f64::sqrt(x)
    }
    /// Built-in `sin` (f32).
    pub fn sin_f32(x: f32) -> f32 {
        super::builtin_f32::sin(x)
    }
    /// Built-in `cos` (f32).
    pub fn cos_f32(x: f32) -> f32 {
        super::builtin_f32::cos(x)
    }
    /// Built-in `exp` (f32).
    pub fn exp_f32(x: f32) -> f32 {
        super::builtin_f32::exp(x)
    }
    /// Built-in `sqrt` (f32).
    pub fn sqrt_f32(x: f32) -> f32 {
        super::builtin_f32::sqrt(x)
    }
}

/// The scalar arithmetic of generated code.
trait Real:
    Copy
    + PartialOrd
    + std::ops::Add<Output = Self>
    + std::ops::Sub<Output = Self>
    + std::ops::Mul<Output = Self>
    + std::ops::Div<Output = Self>
    + std::ops::Neg<Output = Self>
{
    /// A literal as printed (rounded to the precision).
    fn lit(v: f64) -> Self;
    fn to_f64(self) -> f64;
    fn sin(self, m: MathLib) -> Self;
    fn cos(self, m: MathLib) -> Self;
    fn exp(self, m: MathLib) -> Self;
    fn sqrt(self, m: MathLib) -> Self;
    fn std_tanh(self) -> Self;
}

impl Real for f64 {
    fn lit(v: f64) -> f64 {
        v
    }
    fn to_f64(self) -> f64 {
        self
    }
    fn sin(self, m: MathLib) -> f64 {
        match m {
            MathLib::Std => f64::sin(self),
            MathLib::Builtin => builtin_f64::sin(self),
        }
    }
    fn cos(self, m: MathLib) -> f64 {
        match m {
            MathLib::Std => f64::cos(self),
            MathLib::Builtin => builtin_f64::cos(self),
        }
    }
    fn exp(self, m: MathLib) -> f64 {
        match m {
            MathLib::Std => f64::exp(self),
            MathLib::Builtin => builtin_f64::exp(self),
        }
    }
    fn sqrt(self, m: MathLib) -> f64 {
        match m {
            MathLib::Std => f64::sqrt(self),
            MathLib::Builtin => builtin_f64::sqrt(self),
        }
    }
    fn std_tanh(self) -> f64 {
        f64::tanh(self)
    }
}

impl Real for f32 {
    fn lit(v: f64) -> f32 {
        v as f32
    }
    fn to_f64(self) -> f64 {
        f64::from(self)
    }
    fn sin(self, m: MathLib) -> f32 {
        match m {
            MathLib::Std => f32::sin(self),
            MathLib::Builtin => builtin_f32::sin(self),
        }
    }
    fn cos(self, m: MathLib) -> f32 {
        match m {
            MathLib::Std => f32::cos(self),
            MathLib::Builtin => builtin_f32::cos(self),
        }
    }
    fn exp(self, m: MathLib) -> f32 {
        match m {
            MathLib::Std => f32::exp(self),
            MathLib::Builtin => builtin_f32::exp(self),
        }
    }
    fn sqrt(self, m: MathLib) -> f32 {
        match m {
            MathLib::Std => f32::sqrt(self),
            MathLib::Builtin => builtin_f32::sqrt(self),
        }
    }
    fn std_tanh(self) -> f32 {
        f32::tanh(self)
    }
}

/// The unit functions exactly as the backends print their helpers.
fn call<R: Real>(f: Func, z: R, m: MathLib) -> R {
    let (zero, one, two) = (R::lit(0.0), R::lit(1.0), R::lit(2.0));
    match f {
        Func::Sin => z.sin(m),
        Func::Cos => z.cos(m),
        Func::Sigmoid => {
            if z >= zero {
                one / (one + (-z).exp(m))
            } else {
                let e = z.exp(m);
                e / (one + e)
            }
        }
        Func::Sech => {
            let a = if z < zero { -z } else { z };
            let e = (-a).exp(m);
            two * e / (one + e * e)
        }
        Func::Exp => z.exp(m),
        Func::InvSqrt => one / z.sqrt(m),
        Func::Tanh => match m {
            MathLib::Std => z.std_tanh(),
            MathLib::Builtin => {
                let a = if z < zero { -z } else { z };
                let e = (-(two * a)).exp(m);
                let r = (one - e) / (one + e);
                if z < zero {
                    -r
                } else {
                    r
                }
            }
        },
    }
}

fn run<R: Real>(f: &Function, gamma: &[R], t: R, state: &[R], m: MathLib) -> Vec<R> {
    let mut locals: Vec<R> = Vec::with_capacity(f.stmts.len());
    let read = |locals: &[R], o: &Operand| match o {
        Operand::Const(c) => R::lit(*c),
        Operand::Param(i) => gamma[*i],
        Operand::Time => t,
        Operand::State(k) => state[*k],
        Operand::Local(k) => locals[*k],
    };
    for op in &f.stmts {
        let v = match lower(op) {
            Lowered::Chain { first, rest } => {
                let term = |locals: &[R], t: Term| {
                    let a = read(locals, &t.operand);
                    let v = t.coefficient.map_or(a, |c| R::lit(c) * a);
                    if t.negated {
                        -v
                    } else {
                        v
                    }
                };
                let mut acc = term(&locals, first);
                for (join, t) in rest {
                    let b = term(&locals, t);
                    acc = match join {
                        Join::Add => acc + b,
                        Join::Sub => acc - b,
                        Join::Mul => acc * b,
                    };
                }
                acc
            }
            Lowered::Call(func, o) => call(func, read(&locals, &o), m),
        };
        locals.push(v);
    }
    f.outputs.iter().map(|o| read(&locals, o)).collect()
}

/// Runs `f` on f64 inputs in the given precision and math library, returning f64 results.
/// `state` is the output of the plan's `init` (empty for functions that read no state).
pub fn run_function(
    f: &Function,
    precision: Precision,
    math: MathLib,
    gamma: &[f64],
    t: f64,
    state: &[f64],
) -> Vec<f64> {
    match precision {
        Precision::F64 => run(f, gamma, t, state, math),
        Precision::F32 => {
            let g: Vec<f32> = gamma.iter().map(|&v| v as f32).collect();
            let s: Vec<f32> = state.iter().map(|&v| v as f32).collect();
            run(f, &g, t as f32, &s, math)
                .into_iter()
                .map(Real::to_f64)
                .collect()
        }
    }
}
