// eqln:section exp
/// `e^x` without a math library: `x = k ln 2 + r` (Cody–Waite, `k ln2_hi` exact), then
/// `e^r = 1 + r + r² q(r)` from the Taylor series to `r¹⁵`, then scaling by `2^k`.
/// Within 1 ulp of the true value; 0 below −745.2, infinity above 709.8.
#[inline]
fn eqln_exp(x: f64) -> f64 {
    // ln 2 split so that `k * LN2_HI` is exact for |k| < 2¹¹.
    const LN2_HI: f64 = 0.6931471805598903;
    const LN2_LO: f64 = 5.497923018708371e-14;
    if x.is_nan() {
        return x;
    }
    if x > 709.8 {
        return f64::INFINITY;
    }
    if x < -745.2 {
        return 0.0;
    }
    let half = if x < 0.0 { -0.5 } else { 0.5 };
    // |x| ≤ 745.2, so the conversion cannot saturate.
    let k = (x * core::f64::consts::LOG2_E + half) as i32;
    let kf = f64::from(k);
    let hi = x - kf * LN2_HI;
    let lo = kf * LN2_LO;
    let r = hi - lo;
    let mut q = 1.0 / 1_307_674_368_000.0;
    q = q * r + 1.0 / 87_178_291_200.0;
    q = q * r + 1.0 / 6_227_020_800.0;
    q = q * r + 1.0 / 479_001_600.0;
    q = q * r + 1.0 / 39_916_800.0;
    q = q * r + 1.0 / 3_628_800.0;
    q = q * r + 1.0 / 362_880.0;
    q = q * r + 1.0 / 40_320.0;
    q = q * r + 1.0 / 5_040.0;
    q = q * r + 1.0 / 720.0;
    q = q * r + 1.0 / 120.0;
    q = q * r + 1.0 / 24.0;
    q = q * r + 1.0 / 6.0;
    q = q * r + 0.5;
    let y = 1.0 + (hi - (lo - r * r * q));
    // 2^k in two steps where 2^k alone is not a normal number.
    if k > 1023 {
        y * 2.0 * f64::from_bits(((k - 1 + 1023) as u64) << 52)
    } else if k < -1022 {
        y * f64::from_bits(((k + 54 + 1023) as u64) << 52) * (1.0 / 18_014_398_509_481_984.0)
    } else {
        y * f64::from_bits(((k + 1023) as u64) << 52)
    }
}

// eqln:section trig
/// `x − k π/2 = y0 + y1` with `k` the nearest integer to `x · 2/π`, and `k mod 4`.
/// π/2 is split in three (`PIO2_1`, `PIO2_2` of 33 bits, so that their products with `k` are
/// exact for |x| < 1.6e6) and the partial remainders are summed without rounding error.
#[inline]
fn eqln_reduce(x: f64) -> (i64, f64, f64) {
    const PIO2_1: f64 = 1.5707963267341256;
    const PIO2_2: f64 = 6.077100506303966e-11;
    const PIO2_3: f64 = 2.0222662487959506e-21;
    let half = if x < 0.0 { -0.5 } else { 0.5 };
    // The callers pass |x| < 1e15, so the conversion cannot saturate.
    let k = (x * core::f64::consts::FRAC_2_PI + half) as i64;
    let kf = k as f64;
    let hi = x - kf * PIO2_1;
    let (hi, e1) = eqln_two_sum(hi, -(kf * PIO2_2));
    let (hi, e2) = eqln_two_sum(hi, -(kf * PIO2_3));
    let lo = e1 + e2;
    let y0 = hi + lo;
    let y1 = (hi - y0) + lo;
    (k & 3, y0, y1)
}

/// `a + b = s + e` exactly (Knuth's two-sum).
#[inline]
fn eqln_two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// `sin(x + y)` for |x| ≤ π/4 and |y| ≤ ulp(x): Taylor series to `x¹⁷`.
#[inline]
fn eqln_sin_kernel(x: f64, y: f64) -> f64 {
    let z = x * x;
    let mut s = -1.0 / 355_687_428_096_000.0;
    s = s * z + 1.0 / 1_307_674_368_000.0;
    s = s * z - 1.0 / 6_227_020_800.0;
    s = s * z + 1.0 / 39_916_800.0;
    s = s * z - 1.0 / 362_880.0;
    s = s * z + 1.0 / 5_040.0;
    s = s * z - 1.0 / 120.0;
    s = s * z + 1.0 / 6.0;
    x + (y * (1.0 - 0.5 * z) - x * z * s)
}

/// `cos(x + y)` for |x| ≤ π/4 and |y| ≤ ulp(x): Taylor series to `x¹⁸`, with the rounding
/// error of `1 − x²/2` carried separately.
#[inline]
fn eqln_cos_kernel(x: f64, y: f64) -> f64 {
    let z = x * x;
    let mut c = 1.0 / 6_402_373_705_728_000.0;
    c = c * z - 1.0 / 20_922_789_888_000.0;
    c = c * z + 1.0 / 87_178_291_200.0;
    c = c * z - 1.0 / 479_001_600.0;
    c = c * z + 1.0 / 3_628_800.0;
    c = c * z - 1.0 / 40_320.0;
    c = c * z + 1.0 / 720.0;
    c = c * z - 1.0 / 24.0;
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) - (z * z * c + x * y))
}

// eqln:section sin
/// `sin x` without a math library: within 1 ulp for |x| < 1.6e6; beyond, the reduction
/// loses accuracy gradually, and for |x| ≥ 1e15 (where consecutive doubles are further apart
/// than 0.1) it returns 0. NaN and infinities give NaN.
#[inline]
fn eqln_sin(x: f64) -> f64 {
    let a = if x < 0.0 { -x } else { x };
    if a.is_nan() || a == f64::INFINITY {
        return f64::NAN;
    }
    if a >= 1e15 {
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
/// `cos x` without a math library: within 1 ulp for |x| < 1.6e6; beyond, the reduction
/// loses accuracy gradually, and for |x| ≥ 1e15 it returns 1. NaN and infinities give NaN.
#[inline]
fn eqln_cos(x: f64) -> f64 {
    let a = if x < 0.0 { -x } else { x };
    if a.is_nan() || a == f64::INFINITY {
        return f64::NAN;
    }
    if a >= 1e15 {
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
