// eqln:section exp
/// `e^x` in single precision without a math library: `x = k ln 2 + r` (Cody–Waite,
/// `k ln2_hi` exact), then `e^r = 1 + r + r² q(r)` from the Taylor series to `r⁸`, then
/// scaling by `2^k`. Within 1 ulp of the true value; 0 below −104, infinity above 88.8.
#[inline]
fn eqln_exp(x: f32) -> f32 {
    // ln 2 split so that `k * LN2_HI` is exact for |k| < 2⁸.
    const LN2_HI: f32 = 0.69314575;
    const LN2_LO: f32 = 1.4286068e-06;
    if x.is_nan() {
        return x;
    }
    if x > 88.8 {
        return f32::INFINITY;
    }
    if x < -104.0 {
        return 0.0;
    }
    let half = if x < 0.0 { -0.5 } else { 0.5 };
    // |x| ≤ 104, so the conversion cannot saturate.
    let k = (x * core::f32::consts::LOG2_E + half) as i32;
    let kf = k as f32;
    let hi = x - kf * LN2_HI;
    let lo = kf * LN2_LO;
    let r = hi - lo;
    let mut q = 1.0 / 40_320.0;
    q = q * r + 1.0 / 5_040.0;
    q = q * r + 1.0 / 720.0;
    q = q * r + 1.0 / 120.0;
    q = q * r + 1.0 / 24.0;
    q = q * r + 1.0 / 6.0;
    q = q * r + 0.5;
    let y = 1.0 + (hi - (lo - r * r * q));
    // 2^k in two steps where 2^k alone is not a normal number.
    if k > 127 {
        y * 2.0 * f32::from_bits(((k - 1 + 127) as u32) << 23)
    } else if k < -126 {
        y * f32::from_bits(((k + 24 + 127) as u32) << 23) * (1.0 / 16_777_216.0)
    } else {
        y * f32::from_bits(((k + 127) as u32) << 23)
    }
}

// eqln:section trig
/// `x − k π/2 = y0 + y1` with `k` the nearest integer to `x · 2/π`, and `k mod 4`.
/// π/2 is split in four (`PIO2_1` to `PIO2_3` of 11 bits, so that their products with `k`
/// are exact for |x| < 12 868) and the partial remainders are summed without rounding error.
#[inline]
fn eqln_reduce(x: f32) -> (i32, f32, f32) {
    const PIO2_1: f32 = 1.5703125;
    const PIO2_2: f32 = 0.0004837513;
    const PIO2_3: f32 = 7.5495336e-08;
    const PIO2_4: f32 = 2.563344e-12;
    let half = if x < 0.0 { -0.5 } else { 0.5 };
    // The callers pass |x| < 1e9, so the conversion cannot saturate.
    let k = (x * core::f32::consts::FRAC_2_PI + half) as i32;
    let kf = k as f32;
    let hi = x - kf * PIO2_1;
    let (hi, e1) = eqln_two_sum(hi, -(kf * PIO2_2));
    let (hi, e2) = eqln_two_sum(hi, -(kf * PIO2_3));
    let (hi, e3) = eqln_two_sum(hi, -(kf * PIO2_4));
    let lo = e1 + e2 + e3;
    let y0 = hi + lo;
    let y1 = (hi - y0) + lo;
    (k & 3, y0, y1)
}

/// `a + b = s + e` exactly (Knuth's two-sum).
#[inline]
fn eqln_two_sum(a: f32, b: f32) -> (f32, f32) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// `sin(x + y)` for |x| ≤ π/4 and |y| ≤ ulp(x): Taylor series to `x¹¹`.
#[inline]
fn eqln_sin_kernel(x: f32, y: f32) -> f32 {
    let z = x * x;
    let mut s = 1.0 / 39_916_800.0;
    s = s * z - 1.0 / 362_880.0;
    s = s * z + 1.0 / 5_040.0;
    s = s * z - 1.0 / 120.0;
    s = s * z + 1.0 / 6.0;
    x + (y * (1.0 - 0.5 * z) - x * z * s)
}

/// `cos(x + y)` for |x| ≤ π/4 and |y| ≤ ulp(x): Taylor series to `x¹²`, with the rounding
/// error of `1 − x²/2` carried separately.
#[inline]
fn eqln_cos_kernel(x: f32, y: f32) -> f32 {
    let z = x * x;
    let mut c = -1.0 / 479_001_600.0;
    c = c * z + 1.0 / 3_628_800.0;
    c = c * z - 1.0 / 40_320.0;
    c = c * z + 1.0 / 720.0;
    c = c * z - 1.0 / 24.0;
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) - (z * z * c + x * y))
}

// eqln:section sin
/// `sin x` in single precision without a math library: within 1 ulp for |x| < 12 868;
/// beyond, the reduction loses accuracy gradually, and for |x| ≥ 1e9 it returns 0. NaN and
/// infinities give NaN.
#[inline]
fn eqln_sin(x: f32) -> f32 {
    let a = if x < 0.0 { -x } else { x };
    if a.is_nan() || a == f32::INFINITY {
        return f32::NAN;
    }
    if a >= 1e9 {
        return 0.0;
    }
    let (n, y0, y1) = eqln_reduce(x);
    match n {
        0 => eqln_sin_kernel(y0, y1),
        1 => eqln_cos_kernel(y0, y1),
        2 => -eqln_sin_kernel(y0, y1),
        _ => -eqln_cos_kernel(y0, y1),
    }
}

// eqln:section cos
/// `cos x` in single precision without a math library: within 1 ulp for |x| < 12 868;
/// beyond, the reduction loses accuracy gradually, and for |x| ≥ 1e9 it returns 1. NaN and
/// infinities give NaN.
#[inline]
fn eqln_cos(x: f32) -> f32 {
    let a = if x < 0.0 { -x } else { x };
    if a.is_nan() || a == f32::INFINITY {
        return f32::NAN;
    }
    if a >= 1e9 {
        return 1.0;
    }
    let (n, y0, y1) = eqln_reduce(x);
    match n {
        0 => eqln_cos_kernel(y0, y1),
        1 => -eqln_sin_kernel(y0, y1),
        2 => -eqln_cos_kernel(y0, y1),
        _ => eqln_sin_kernel(y0, y1),
    }
}
