// eqln:section exp
/// `e^x` in single precision without a math library: `x = (32 m + j) ln2/32 + r`
/// (Cody–Waite, `k ln2_32_hi` exact), `e^x = 2^m · 2^(j/32) · e^r` with `2^(j/32)` from a table
/// of `hi · (1 + tail)` pairs and `e^r − 1` (|r| ≤ ln2/64) from its Taylor series to `r³`.
/// Within 1 ulp of the true value; 0 below −104, infinity above 88.8.
#[inline]
fn eqln_exp(x: f32) -> f32 {
    // ln2/32 split so that `k * LN2_32_HI` is exact for |k| < 2¹³.
    const LN2_32_HI: f32 = 0.02166748;
    const LN2_32_LO: f32 = -6.6310763e-06;
    const INV_LN2_32: f32 = 46.16624;
    /// `2^(j/32)` as `hi · (1 + tail)`.
    const EXP2_32: [(f32, f32); 32] = [
        (1.0, 0.0),
        (1.0218972, -4.7084576e-08),
        (1.0442737, 4.628547e-08),
        (1.0671405, -5.5604225e-08),
        (1.0905077, -1.19921575e-08),
        (1.1143868, -4.8776062e-08),
        (1.1387886, 4.7297824e-08),
        (1.1637249, -3.4814427e-08),
        (1.1892071, 3.193418e-08),
        (1.2152474, -2.6886665e-08),
        (1.2418578, 3.6210572e-08),
        (1.269051, 1.118421e-09),
        (1.2968396, -3.099072e-08),
        (1.3252367, -2.638301e-08),
        (1.3542556, -7.475213e-09),
        (1.38391, -4.2456357e-08),
        (core::f32::consts::SQRT_2, 1.7114271e-08),
        (1.4451808, 2.3001967e-08),
        (1.4768262, -3.0476834e-08),
        (1.5091645, -1.6538538e-08),
        (1.5422108, 5.233334e-09),
        (1.5759809, -3.5920646e-08),
        (1.6104903, 6.1075918e-09),
        (1.6457555, -3.1140544e-08),
        (1.6817929, -1.4719605e-08),
        (1.7186193, -2.8218102e-08),
        (1.7562522, -5.258795e-09),
        (1.7947091, -6.3603873e-09),
        (1.8340081, -6.1282597e-09),
        (1.8741677, -2.4880409e-08),
        (1.9152066, 5.1406093e-09),
        (1.9571441, -8.697267e-09),
    ];
    // Adding 1.5·2²³ rounds to an integer whose low bits are then k: no conversion on the
    // critical path (for NaN and large |x| it is meaningless, but masked to a valid index).
    let t = x * INV_LN2_32 + 12_582_912.0;
    let kf = t - 12_582_912.0;
    let k = t.to_bits();
    let r = (x - kf * LN2_32_HI) - kf * LN2_32_LO;
    let r2 = r * r;
    // e^r − 1 = r + r² a.
    let a = 0.5 + r * (1.0 / 6.0);
    let (hi, tail) = EXP2_32[(k & 31) as usize];
    // In single precision, summing the small terms separately (as the f64 version does, for
    // a shorter critical path) costs accuracy: 0.84 instead of 0.72 ulp at worst.
    let q = tail + (r + r2 * a);
    if f32::from_bits(x.to_bits() & 0x7fff_ffff) < 87.0 {
        // A normal result: 2^m · hi by adding m = k >> 5 to the exponent of `hi` (the shifts
        // drop the bits of 1.5·2²³), then times 1 + q.
        let scaled = f32::from_bits(hi.to_bits().wrapping_add((k >> 5) << 23));
        return scaled + scaled * q;
    }
    // The low 23 bits of `t` are 2²² + k.
    let m = (((k & 0x7f_ffff) as i32) - (1 << 22)) >> 5;
    eqln_exp_far(x, m, hi, q)
}

/// `e^x = 2^m · hi · (1 + q)` for |x| ≥ 87 or NaN: infinity, zero, NaN, or a result that
/// `2^m` alone cannot scale.
#[cold]
fn eqln_exp_far(x: f32, m: i32, hi: f32, q: f32) -> f32 {
    if x.is_nan() {
        return x;
    }
    if x > 88.8 {
        return f32::INFINITY;
    }
    if x < -104.0 {
        return 0.0;
    }
    let y = hi + hi * q;
    // 2^m in two steps where 2^m alone is not a normal number.
    if m > 127 {
        y * 2.0 * f32::from_bits(((m - 1 + 127) as u32) << 23)
    } else if m < -126 {
        y * f32::from_bits(((m + 30 + 127) as u32) << 23) * (1.0 / 1_073_741_824.0)
    } else {
        y * f32::from_bits(((m + 127) as u32) << 23)
    }
}

// eqln:section trig
/// `x − k π/2 = y0 + y1` with `k` the nearest integer to `x · 2/π`, and `k mod 4`.
/// π/2 is split in four (`PIO2_1` to `PIO2_3` of 11 bits, so that their products with `k`
/// are exact for |x| < 12 868) and the partial remainders are summed without rounding error.
#[inline]
fn eqln_reduce(x: f32) -> (u32, f32, f32) {
    const PIO2_1: f32 = 1.5703125;
    const PIO2_2: f32 = 0.0004837513;
    const PIO2_3: f32 = 7.5495336e-08;
    const PIO2_4: f32 = 2.563344e-12;
    // Adding 1.5·2²³ rounds to an integer whose low bits are k; the callers pass |x| < 6e6,
    // so `k` is exact.
    let t = x * core::f32::consts::FRAC_2_PI + 12_582_912.0;
    let kf = t - 12_582_912.0;
    let hi = x - kf * PIO2_1;
    let (hi, e1) = eqln_two_sum(hi, -(kf * PIO2_2));
    let (hi, e2) = eqln_two_sum(hi, -(kf * PIO2_3));
    // k·PIO2_4 is below 2⁻²⁴ of the remainder's scale: it joins the low part directly.
    let lo = (e1 + e2) - kf * PIO2_4;
    let y0 = hi + lo;
    let y1 = (hi - y0) + lo;
    (t.to_bits() & 3, y0, y1)
}

/// `a + b = s + e` exactly (Knuth's two-sum).
#[inline]
fn eqln_two_sum(a: f32, b: f32) -> (f32, f32) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// `s(z)` with `sin x = x − x z s(z)` for z = x² ≤ (π/4)²: a minimax polynomial (relative
/// error 2⁻²⁵ with these rounded coefficients, under 2⁻²⁸ of sin x).
#[inline]
fn eqln_sin_poly(z: f32) -> f32 {
    (0.16666667 - 0.008333476 * z) + (z * z) * (0.00019902168 - 3.3937167e-6 * z)
}

/// `c(z)` with `cos x = 1 − z/2 + z² c(z)` for z = x² ≤ (π/4)²: a minimax polynomial
/// (relative error 2⁻²⁴, under 2⁻²⁹ of cos x).
#[inline]
fn eqln_cos_poly(z: f32) -> f32 {
    (0.041666664 - 0.0013888215 * z) + (z * z) * 2.4529807e-5
}

/// `sin(x + y)` for |x| ≤ π/4 and |y| ≤ ulp(x).
#[inline]
fn eqln_sin_kernel(x: f32, y: f32) -> f32 {
    let z = x * x;
    x + (y * (1.0 - 0.5 * z) - x * z * eqln_sin_poly(z))
}

/// `cos(x + y)` for |x| ≤ π/4 and |y| ≤ ulp(x), with the rounding error of `1 − x²/2`
/// carried separately.
#[inline]
fn eqln_cos_kernel(x: f32, y: f32) -> f32 {
    let z = x * x;
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + (z * z * eqln_cos_poly(z) - x * y))
}

/// `sin(y0 + y1 + n π/2)`: one kernel, then the sign.
#[inline]
fn eqln_quadrant(n: u32, y0: f32, y1: f32) -> f32 {
    let v = if n & 1 == 0 {
        eqln_sin_kernel(y0, y1)
    } else {
        eqln_cos_kernel(y0, y1)
    };
    if n & 2 == 0 {
        v
    } else {
        -v
    }
}

/// `sin x`, or `cos x` if `want_cos` is set, for |x| ≥ 6e6 (where consecutive floats are 0.5
/// apart: 0, or 1 for cos), infinities and NaN.
#[cold]
fn eqln_trig_far(x: f32, want_cos: bool) -> f32 {
    if x.is_nan() || x == f32::INFINITY || x == f32::NEG_INFINITY {
        return f32::NAN;
    }
    if want_cos {
        1.0
    } else {
        0.0
    }
}

// eqln:section sin
/// `sin x` in single precision without a math library: within 1 ulp for |x| < 12 868;
/// beyond, the reduction loses accuracy gradually, and for |x| ≥ 6e6 (where consecutive floats
/// are 0.5 apart) it returns 0. NaN and infinities give NaN.
#[inline]
fn eqln_sin(x: f32) -> f32 {
    let a = f32::from_bits(x.to_bits() & 0x7fff_ffff);
    if a <= core::f32::consts::FRAC_PI_4 {
        let z = x * x;
        return x - x * z * eqln_sin_poly(z);
    }
    if a < 6e6 {
        let (n, y0, y1) = eqln_reduce(x);
        return eqln_quadrant(n, y0, y1);
    }
    // Large, infinite or NaN.
    eqln_trig_far(x, false)
}

// eqln:section cos
/// `cos x` in single precision without a math library: within 1 ulp for |x| < 12 868;
/// beyond, the reduction loses accuracy gradually, and for |x| ≥ 6e6 it returns 1. NaN and
/// infinities give NaN.
#[inline]
fn eqln_cos(x: f32) -> f32 {
    let a = f32::from_bits(x.to_bits() & 0x7fff_ffff);
    if a <= core::f32::consts::FRAC_PI_4 {
        return eqln_cos_kernel(x, 0.0);
    }
    if a < 6e6 {
        let (n, y0, y1) = eqln_reduce(x);
        // cos x = sin(x + π/2): one quadrant on.
        return eqln_quadrant(n + 1, y0, y1);
    }
    // Large, infinite or NaN.
    eqln_trig_far(x, true)
}

// eqln:section sqrt
/// `√x` in single precision without a math library: `1/√x` estimated from the bit pattern,
/// two Newton steps `y ← y (3/2 − x y²/2)` (relative error 3.4·10⁻² → 2·10⁻³ → 5·10⁻⁶), then
/// `s = x y` corrected once from the residual `x − s²`, which squares the error (to ~4·10⁻¹¹).
/// Within 1 ulp of the true value; zero, subnormals, infinity, negatives and NaN take the
/// cold path.
#[inline]
fn eqln_sqrt(x: f32) -> f32 {
    let bits = x.to_bits();
    // Positive normal numbers: 0x0080… ≤ bits < 0x7f80….
    if bits.wrapping_sub(0x0080_0000) >= 0x7f00_0000 {
        return eqln_sqrt_far(x);
    }
    let h = 0.5 * x;
    let mut y = f32::from_bits(0x5f37_5a86 - (bits >> 1));
    y *= 1.5 - h * y * y;
    y *= 1.5 - h * y * y;
    let s = x * y;
    s + (0.5 * y) * (x - s * s)
}

/// `√x` for zero, subnormal, infinite, negative and NaN `x`.
#[cold]
fn eqln_sqrt_far(x: f32) -> f32 {
    if x == 0.0 || x.is_nan() || x == f32::INFINITY {
        return x;
    }
    if x < 0.0 {
        return f32::NAN;
    }
    // Subnormal: √(x·2⁵⁰) · 2⁻²⁵.
    eqln_sqrt(x * 1_125_899_906_842_624.0) * (1.0 / 33_554_432.0)
}
