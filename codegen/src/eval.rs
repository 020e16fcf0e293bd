//! Evaluating a [`Function`] in-process with exactly the arithmetic the printed code performs:
//! the same operation order, precision (f64 or f32) and math library (the platform's or the
//! built-in one, compiled here from the very source text the backends emit). This is how the
//! deviation printed in every generated file's header is measured.

use eqln_core::expr::Func;

use crate::lower::{lower, Join, Lowered, Term};
use crate::options::{MathLib, Precision};
use crate::schedule::{Function, Operand};

/// The built-in math of one precision, compiled from the very source text the backends emit.
macro_rules! builtin_math {
    ($module:ident, $file:literal, $ty:ident) => {
        #[allow(clippy::excessive_precision)]
        mod $module {
            include!($file);
            #[doc = concat!("Built-in `sin` (", stringify!($ty), ").")]
            pub fn sin(x: $ty) -> $ty {
                eqln_sin(x)
            }
            #[doc = concat!("Built-in `cos` (", stringify!($ty), ").")]
            pub fn cos(x: $ty) -> $ty {
                eqln_cos(x)
            }
            #[doc = concat!("Built-in `exp` (", stringify!($ty), ").")]
            pub fn exp(x: $ty) -> $ty {
                eqln_exp(x)
            }
            #[doc = concat!("Built-in `sqrt` (", stringify!($ty), ").")]
            pub fn sqrt(x: $ty) -> $ty {
                eqln_sqrt(x)
            }
        }
    };
}

builtin_math!(builtin_f64, "math/builtin_f64.rs", f64);
builtin_math!(builtin_f32, "math/builtin_f32.rs", f32);

/// The built-in math functions as compiled from the emitted source, for tests and benchmarks.
pub mod builtin {
    pub use super::builtin_f32::{
        cos as cos_f32, exp as exp_f32, sin as sin_f32, sqrt as sqrt_f32,
    };
    pub use super::builtin_f64::{
        cos as cos_f64, exp as exp_f64, sin as sin_f64, sqrt as sqrt_f64,
    };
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
    /// `f(self)` from the math library `m`.
    fn math(self, f: Basic, m: MathLib) -> Self;
    fn std_tanh(self) -> Self;
}

/// The functions a math library provides.
#[derive(Clone, Copy)]
enum Basic {
    Sin,
    Cos,
    Exp,
    Sqrt,
}

/// [`Real`] for one precision: literals rounded to it, math from the platform or built in.
macro_rules! real {
    ($ty:ident, $module:ident, $lit:expr, $wide:expr) => {
        impl Real for $ty {
            fn lit(v: f64) -> $ty {
                $lit(v)
            }
            fn to_f64(self) -> f64 {
                $wide(self)
            }
            fn math(self, f: Basic, m: MathLib) -> $ty {
                type Unary = fn($ty) -> $ty;
                let (std, builtin): (Unary, Unary) = match f {
                    Basic::Sin => ($ty::sin, $module::sin),
                    Basic::Cos => ($ty::cos, $module::cos),
                    Basic::Exp => ($ty::exp, $module::exp),
                    Basic::Sqrt => ($ty::sqrt, $module::sqrt),
                };
                match m {
                    MathLib::Std => std(self),
                    MathLib::Builtin => builtin(self),
                }
            }
            fn std_tanh(self) -> $ty {
                $ty::tanh(self)
            }
        }
    };
}

real!(f64, builtin_f64, |v: f64| v, |v: f64| v);
real!(f32, builtin_f32, |v: f64| v as f32, f64::from);

/// The unit functions exactly as the backends print their helpers.
fn call<R: Real>(f: Func, z: R, m: MathLib) -> R {
    let (zero, one, two) = (R::lit(0.0), R::lit(1.0), R::lit(2.0));
    match f {
        Func::Sin => z.math(Basic::Sin, m),
        Func::Cos => z.math(Basic::Cos, m),
        Func::Sigmoid => {
            if z >= zero {
                one / (one + (-z).math(Basic::Exp, m))
            } else {
                let e = z.math(Basic::Exp, m);
                e / (one + e)
            }
        }
        Func::Sech => {
            let a = if z < zero { -z } else { z };
            let e = (-a).math(Basic::Exp, m);
            two * e / (one + e * e)
        }
        Func::Exp => z.math(Basic::Exp, m),
        Func::InvSqrt => one / z.math(Basic::Sqrt, m),
        Func::Recip => one / z,
        Func::Tanh => match m {
            MathLib::Std => z.std_tanh(),
            MathLib::Builtin => {
                let a = if z < zero { -z } else { z };
                let e = (-(two * a)).math(Basic::Exp, m);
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
