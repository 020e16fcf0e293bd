//! One unit of the network, computed the way the generated code with `--math builtin`
//! computes it, `N` times over arguments in [−3, 3): `scripts/unit-cost.sh` runs it under
//! callgrind with N = 1 and N = 100 001 and reports the instructions per evaluation, so that
//! the units can be compared with `sin` (docs/benchmarks.md, "Instructions per unit").
//!
//! ```text
//! cargo run --release -p eqln-codegen --example unit_cost -- div 100001
//! ```
//!
//! Every unit is called through one function pointer, so each count includes the same loop
//! and call overhead: the `none` unit (the identity) measures it.

use std::hint::black_box;

use eqln_codegen::eval::builtin::{
    cos_f32, cos_f64, exp_f32, exp_f64, sin_f32, sin_f64, sqrt_f32, sqrt_f64,
};

/// The unit named `name`, as the backends emit it (sigmoid and sech from one `exp(−|z|)`,
/// the analytic quotient as `a·(1/√(1 + b²))` with a second pre-activation `a = z + 1`).
fn unit(name: &str) -> Option<fn(f64) -> f64> {
    Some(match name {
        "none" => |z| z,
        "sin" => sin_f64,
        "cos" => cos_f64,
        "exp" => exp_f64,
        "square" => |z| z * z,
        "gauss" => |z| exp_f64(-(z * z)),
        "div" => |z| (z + 1.0) * (1.0 / sqrt_f64(1.0 + z * z)),
        "sigmoid" => |z| {
            let e = exp_f64(-z.abs());
            if z >= 0.0 {
                1.0 / (1.0 + e)
            } else {
                e / (1.0 + e)
            }
        },
        "sech" => |z| {
            let e = exp_f64(-z.abs());
            2.0 * e / (1.0 + e * e)
        },
        "sin_f32" => |z| f64::from(sin_f32(z as f32)),
        "cos_f32" => |z| f64::from(cos_f32(z as f32)),
        "exp_f32" => |z| f64::from(exp_f32(z as f32)),
        "gauss_f32" => |z| {
            let z = z as f32;
            f64::from(exp_f32(-(z * z)))
        },
        "div_f32" => |z| {
            let z = z as f32;
            f64::from((z + 1.0) * (1.0 / sqrt_f32(1.0 + z * z)))
        },
        _ => return None,
    })
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let (Some(f), Some(Ok(n))) = (
        args.get(1).and_then(|name| unit(name)),
        args.get(2).map(|n| n.parse::<usize>()),
    ) else {
        eprintln!(
            "usage: unit_cost UNIT N (UNIT: none sin cos exp square gauss div sigmoid sech \
             sin_f32 cos_f32 exp_f32 gauss_f32 div_f32)"
        );
        std::process::exit(2);
    };
    let f = black_box(f);
    let mut acc = 0.0;
    for i in 0..n {
        let z = black_box(-3.0 + 6.0 * (i % 1000) as f64 / 1000.0);
        acc += f(z);
    }
    println!("{}", black_box(acc));
}
