//! The built-in sin, cos, exp and sqrt that `--math builtin` emits, against the platform's:
//! 10⁶ points per function and precision, across the arguments models use and far beyond
//! (|x| up to 1e4; sqrt up to 1e300), within 2 ulp. The Rust functions are compiled from the very text the
//! backend emits; the C ones are compiled with cc from theirs and checked the same way.

use eqln_codegen::eval::builtin;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::export::{compile, run, strict_cc};

const POINTS: usize = 1_000_000;

/// Distance in units in the last place: the number of representable values between `a` and
/// `b` (0 when both are the same NaN-ness or bit pattern).
fn ulps64(a: f64, b: f64) -> u64 {
    if a.is_nan() && b.is_nan() || a == b {
        return 0;
    }
    let key = |x: f64| {
        let b = x.to_bits() as i64;
        if b < 0 {
            i64::MIN - b
        } else {
            b
        }
    };
    key(a).abs_diff(key(b))
}

fn ulps32(a: f32, b: f32) -> u64 {
    if a.is_nan() && b.is_nan() || a == b {
        return 0;
    }
    let key = |x: f32| {
        let b = i64::from(x.to_bits() as i32);
        if b < 0 {
            i64::from(i32::MIN) - b
        } else {
            b
        }
    };
    key(a).abs_diff(key(b))
}

/// Arguments: a quarter where models evaluate (|x| ≤ 20), a quarter up to 1e4, a quarter up
/// to `wide` (the range where the function is neither 0 nor infinite, for exp), a quarter
/// log-uniform between 1e-30 and 1e4 in magnitude (tiny arguments, both signs).
fn arguments(seed: u64, wide: f64) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..POINTS)
        .map(|i| {
            let sign = if rng.random::<bool>() { 1.0 } else { -1.0 };
            match i % 4 {
                0 => rng.random_range(-20.0..=20.0),
                1 => rng.random_range(-1e4..=1e4),
                2 => rng.random_range(-wide..=wide),
                _ => sign * 10f64.powf(rng.random_range(-30.0..4.0)),
            }
        })
        .collect()
}

type Pair64 = (&'static str, fn(f64) -> f64, fn(f64) -> f64, f64);
type Pair32 = (&'static str, fn(f32) -> f32, fn(f32) -> f32, f64);

#[test]
fn rust_builtin_math_is_within_2_ulp_of_std() {
    let f64s: [Pair64; 4] = [
        ("sin", builtin::sin_f64, f64::sin, 1e4),
        ("cos", builtin::cos_f64, f64::cos, 1e4),
        ("exp", builtin::exp_f64, f64::exp, 746.0),
        ("sqrt", builtin::sqrt_f64, f64::sqrt, 1e300),
    ];
    for (k, (name, ours, std, wide)) in f64s.into_iter().enumerate() {
        let mut worst = (0, 0.0);
        for x in arguments(k as u64, wide) {
            let d = ulps64(ours(x), std(x));
            if d > worst.0 {
                worst = (d, x);
            }
        }
        eprintln!("f64 {name}: max {} ulp (at {:e})", worst.0, worst.1);
        assert!(worst.0 <= 2, "f64 {name}: {} ulp at {:e}", worst.0, worst.1);
    }
    let f32s: [Pair32; 4] = [
        ("sin", builtin::sin_f32, f32::sin, 1e4),
        ("cos", builtin::cos_f32, f32::cos, 1e4),
        ("exp", builtin::exp_f32, f32::exp, 104.0),
        ("sqrt", builtin::sqrt_f32, f32::sqrt, 3e38),
    ];
    for (k, (name, ours, std, wide)) in f32s.into_iter().enumerate() {
        let mut worst = (0, 0.0);
        for x in arguments(10 + k as u64, wide) {
            let x = x as f32;
            let d = ulps32(ours(x), std(x));
            if d > worst.0 {
                worst = (d, x);
            }
        }
        eprintln!("f32 {name}: max {} ulp (at {:e})", worst.0, worst.1);
        assert!(worst.0 <= 2, "f32 {name}: {} ulp at {:e}", worst.0, worst.1);
    }
}

#[test]
fn builtin_math_special_values() {
    for f in [builtin::sin_f64, builtin::cos_f64, builtin::exp_f64] {
        assert!(f(f64::NAN).is_nan());
    }
    assert!(builtin::sin_f64(f64::INFINITY).is_nan());
    assert!(builtin::cos_f64(f64::NEG_INFINITY).is_nan());
    assert_eq!(builtin::exp_f64(f64::INFINITY), f64::INFINITY);
    assert_eq!(builtin::exp_f64(f64::NEG_INFINITY), 0.0);
    assert_eq!(builtin::exp_f64(710.0), f64::INFINITY);
    assert_eq!(builtin::exp_f64(0.0), 1.0);
    assert_eq!(builtin::sin_f64(0.0), 0.0);
    assert_eq!(builtin::cos_f64(0.0), 1.0);
    // Subnormal results, and beyond the reduction's range: finite.
    assert!(ulps64(builtin::exp_f64(-740.0), (-740f64).exp()) <= 1);
    assert!(builtin::sin_f64(1e300).is_finite());
    assert!(builtin::cos_f32(1e30).is_finite());
    assert_eq!(builtin::exp_f32(89.0), f32::INFINITY);
    assert!(ulps32(builtin::exp_f32(-100.0), (-100f32).exp()) <= 1);
    // sqrt: zeros keep their sign, negatives and NaN give NaN, infinity and subnormals.
    assert_eq!(builtin::sqrt_f64(0.0).to_bits(), 0f64.to_bits());
    assert_eq!(builtin::sqrt_f64(-0.0).to_bits(), (-0f64).to_bits());
    assert!(builtin::sqrt_f64(-1.0).is_nan() && builtin::sqrt_f64(f64::NAN).is_nan());
    assert_eq!(builtin::sqrt_f64(f64::INFINITY), f64::INFINITY);
    assert!(builtin::sqrt_f64(f64::NEG_INFINITY).is_nan());
    for x in [5e-324, 1e-310, 2.2e-308, f64::MAX, 1.0, 4.0, 2.0] {
        assert!(ulps64(builtin::sqrt_f64(x), x.sqrt()) <= 1, "sqrt({x:e})");
    }
    assert!(builtin::sqrt_f32(-1.0).is_nan());
    assert_eq!(builtin::sqrt_f32(f32::INFINITY), f32::INFINITY);
    for x in [1e-45f32, 1e-40, 1.2e-38, f32::MAX, 1.0, 4.0, 2.0] {
        assert!(ulps32(builtin::sqrt_f32(x), x.sqrt()) <= 1, "sqrtf({x:e})");
    }
}

/// Next to a multiple of π/2 the result is tiny and the two-part reduction would lose
/// accuracy: the exact three-part one must take over. Multiples up to the end of the accurate
/// range (|x| < 1.6e6), and their neighbours a few ulp away.
#[test]
fn builtin_trig_is_accurate_next_to_multiples_of_half_pi() {
    let mut worst = (0, 0.0);
    let mut ks: Vec<f64> = (1..=2000).map(f64::from).collect();
    ks.extend((0..2000).map(|i| 1e6 - f64::from(i) * 97.0));
    for k in ks {
        let centre = k * std::f64::consts::FRAC_PI_2;
        for step in -3i64..=3 {
            let x = f64::from_bits((centre.to_bits() as i64 + step) as u64);
            for (ours, std) in [
                (
                    builtin::sin_f64 as fn(f64) -> f64,
                    f64::sin as fn(f64) -> f64,
                ),
                (builtin::cos_f64, f64::cos),
            ] {
                for x in [x, -x] {
                    let d = ulps64(ours(x), std(x));
                    if d > worst.0 {
                        worst = (d, x);
                    }
                }
            }
        }
    }
    eprintln!(
        "f64 sin/cos next to multiples of π/2: max {} ulp (at {:e})",
        worst.0, worst.1
    );
    assert!(worst.0 <= 2, "{} ulp at {:e}", worst.0, worst.1);
    let mut worst32 = (0, 0.0f32);
    for k in 1..=4000 {
        let centre = k as f32 * std::f32::consts::FRAC_PI_2;
        for step in -3i32..=3 {
            let x = f32::from_bits((centre.to_bits() as i32 + step) as u32);
            for (ours, std) in [
                (
                    builtin::sin_f32 as fn(f32) -> f32,
                    f32::sin as fn(f32) -> f32,
                ),
                (builtin::cos_f32, f32::cos),
            ] {
                let d = ulps32(ours(x), std(x));
                if d > worst32.0 {
                    worst32 = (d, x);
                }
            }
        }
    }
    eprintln!(
        "f32 sin/cos next to multiples of π/2: max {} ulp (at {:e})",
        worst32.0, worst32.1
    );
    assert!(worst32.0 <= 2, "{} ulp at {:e}", worst32.0, worst32.1);
}

/// The C text, compiled with cc: a driver reads the same arguments and prints the worst ulp
/// distance from `<math.h>` for each function, and the bit patterns of a sample so that the
/// Rust and C built-ins can be compared with each other.
#[test]
fn c_builtin_math_is_within_2_ulp_of_libm() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("codegen/src/math");
    for (prec, file) in [("f64", "builtin_f64.c"), ("f32", "builtin_f32.c")] {
        let text = std::fs::read_to_string(root.join(file)).unwrap();
        std::fs::write(d.join(format!("{prec}.c")), &text).unwrap();
    }
    let driver = r#"
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#define eqln_from_bits eqln_from_bits_64
#define eqln_to_bits eqln_to_bits_64
#include "f64.c"
#undef eqln_from_bits
#undef eqln_to_bits
#define eqln_from_bits eqln_from_bits_32
#define eqln_to_bits eqln_to_bits_32
#define eqln_exp eqln_exp_32
#define eqln_exp_far eqln_exp_far_32
#define eqln_two_sum eqln_two_sum_32
#define eqln_reduce eqln_reduce_32
#define eqln_sin_poly eqln_sin_poly_32
#define eqln_cos_poly eqln_cos_poly_32
#define eqln_sin_kernel eqln_sin_kernel_32
#define eqln_cos_kernel eqln_cos_kernel_32
#define eqln_trig_far eqln_trig_far_32
#define eqln_quadrant eqln_quadrant_32
#define eqln_sin eqln_sin_32
#define eqln_cos eqln_cos_32
#define eqln_sqrt eqln_sqrt_32
#define eqln_sqrt_far eqln_sqrt_far_32
#include "f32.c"
#undef eqln_exp
#undef eqln_sin
#undef eqln_cos
#undef eqln_sqrt
static long long key64(double x) { int64_t b; memcpy(&b, &x, 8); return b < 0 ? INT64_MIN - b : b; }
static long long key32(float x) { int32_t b; memcpy(&b, &x, 4); return b < 0 ? (long long)INT32_MIN - b : b; }
static unsigned long long d64(double a, double b) { long long x, y; if ((a != a && b != b) || a == b) return 0; x = key64(a); y = key64(b); return x > y ? (unsigned long long)(x - y) : (unsigned long long)(y - x); }
static unsigned long long d32(float a, float b) { long long x, y; if ((a != a && b != b) || a == b) return 0; x = key32(a); y = key32(b); return x > y ? (unsigned long long)(x - y) : (unsigned long long)(y - x); }
int main(void) {
    char line[256]; unsigned long long w[8] = {0, 0, 0, 0, 0, 0, 0, 0}; long n = 0;
    while (fgets(line, sizeof line, stdin)) {
        int f = abs(atoi(line)) % 8; double x = strtod(strchr(line, ' ') + 1, NULL); float xf = (float)x;
        unsigned long long e = 0;
        switch (f) {
        case 0: e = d64(eqln_sin(x), sin(x)); break;
        case 1: e = d64(eqln_cos(x), cos(x)); break;
        case 2: e = d64(eqln_exp(x), exp(x)); break;
        case 3: e = d64(eqln_sqrt(x), sqrt(x)); break;
        case 4: e = d32(eqln_sin_32(xf), sinf(xf)); break;
        case 5: e = d32(eqln_cos_32(xf), cosf(xf)); break;
        case 6: e = d32(eqln_exp_32(xf), expf(xf)); break;
        case 7: e = d32(eqln_sqrt_32(xf), sqrtf(xf)); break;
        }
        if (f >= 0 && e > w[f]) w[f] = e;
        if (n++ % 1000 == 0) {
            double y = 0; float yf = 0;
            switch (f) {
            case 0: y = eqln_sin(x); break; case 1: y = eqln_cos(x); break; case 2: y = eqln_exp(x); break;
            case 3: y = eqln_sqrt(x); break;
            case 4: yf = eqln_sin_32(xf); break; case 5: yf = eqln_cos_32(xf); break; case 6: yf = eqln_exp_32(xf); break;
            case 7: yf = eqln_sqrt_32(xf); break;
            }
            printf("sample %d %.17e %.17e %.9e\n", f, x, y, (double)yf);
        }
    }
    printf("worst %llu %llu %llu %llu %llu %llu %llu %llu\n", w[0], w[1], w[2], w[3], w[4], w[5], w[6], w[7]);
    return 0;
}
"#;
    std::fs::write(d.join("main.c"), driver).unwrap();
    compile(strict_cc(d).args(["-Wno-unused-function", "-o", "math_bin", "main.c", "-lm"]));
    let wides = [1e4, 1e4, 746.0, 1e300, 1e4, 1e4, 104.0, 3e38];
    let mut input = String::new();
    for (f, wide) in wides.into_iter().enumerate() {
        for x in arguments(20 + f as u64, wide) {
            let x = if f >= 4 { f64::from(x as f32) } else { x };
            input.push_str(&format!("{f} {x:e}\n"));
        }
    }
    let out = run(&d.join("math_bin"), &input);
    let mut samples = 0;
    for line in out.lines() {
        let parts: Vec<&str> = line.split_whitespace().collect();
        match parts[0] {
            "sample" => {
                let f: usize = parts[1].parse().unwrap();
                let x: f64 = parts[2].parse().unwrap();
                let (y, yf): (f64, f64) = (parts[3].parse().unwrap(), parts[4].parse().unwrap());
                let xf = x as f32;
                let rust = [
                    builtin::sin_f64(x),
                    builtin::cos_f64(x),
                    builtin::exp_f64(x),
                    builtin::sqrt_f64(x),
                    f64::from(builtin::sin_f32(xf)),
                    f64::from(builtin::cos_f32(xf)),
                    f64::from(builtin::exp_f32(xf)),
                    f64::from(builtin::sqrt_f32(xf)),
                ];
                let c = if f < 4 { y } else { f64::from(yf as f32) };
                assert!(
                    rust[f] == c || rust[f].is_nan() && c.is_nan(),
                    "function {f} at {x:e}: Rust built-in {} but C built-in {c}",
                    rust[f]
                );
                samples += 1;
            }
            "worst" => {
                let w: Vec<u64> = parts[1..].iter().map(|v| v.parse().unwrap()).collect();
                eprintln!(
                    "C built-in math, worst ulp: sin/cos/exp/sqrt f64 {:?}, f32 {:?}",
                    &w[..4],
                    &w[4..]
                );
                assert!(
                    w.iter().all(|&u| u <= 2),
                    "C built-in math beyond 2 ulp: {w:?}"
                );
            }
            other => panic!("unexpected driver output {other}"),
        }
    }
    assert_eq!(samples, 8 * POINTS / 1000);
}
