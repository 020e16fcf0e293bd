//! Prints the built-in sin, cos and exp at pseudo-random arguments, as bit patterns, for
//! `scripts/math_accuracy.py` to compare with 200-bit references:
//!
//! ```text
//! cargo run --release -p eqln-codegen --example math_samples | python3 scripts/math_accuracy.py
//! ```
//!
//! Each line is `precision function x y` with `x` and `y` in hexadecimal bits. Arguments:
//! |x| ≤ 20 and ≤ 1e4 for sin and cos; for exp |x| ≤ 708 and ≤ 1 in f64, an eighth of those
//! (|x| ≤ 88.5, the finite range, and ≤ 0.125) in f32.

use eqln_codegen::eval::builtin;

/// xorshift64: reproducible without a dependency.
struct Xorshift(u64);

impl Xorshift {
    /// Uniform in [-half, half).
    fn symmetric(&mut self, half: f64) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 2.0 * half
    }
}

fn main() {
    let mut rng = Xorshift(0x1234_5678);
    let per_case = 10_000;
    for (name, halves) in [
        ("sin", [20.0, 1e4]),
        ("cos", [20.0, 1e4]),
        ("exp", [708.0, 1.0]),
    ] {
        for half in halves {
            for _ in 0..per_case {
                let x = rng.symmetric(half);
                let y = match name {
                    "sin" => builtin::sin_f64(x),
                    "cos" => builtin::cos_f64(x),
                    _ => builtin::exp_f64(x),
                };
                println!("f64 {name} {:016x} {:016x}", x.to_bits(), y.to_bits());
                let x32 = (if name == "exp" { x / 8.0 } else { x }) as f32;
                let y32 = match name {
                    "sin" => builtin::sin_f32(x32),
                    "cos" => builtin::cos_f32(x32),
                    _ => builtin::exp_f32(x32),
                };
                println!("f32 {name} {:08x} {:08x}", x32.to_bits(), y32.to_bits());
            }
        }
    }
}
