// eqln:section exp
/// `e^x` without a math library: `x = (32 m + j) ln2/32 + r` (Cody–Waite, `k ln2_32_hi`
/// exact), `e^x = 2^m · 2^(j/32) · e^r` with `2^(j/32)` from a table of `hi · (1 + tail)`
/// pairs and `e^r − 1` (|r| ≤ ln2/64) from its Taylor series to `r⁶`. Within 1 ulp of the true
/// value; 0 below −745.2, infinity above 709.8.
#[inline]
fn eqln_exp(x: f64) -> f64 {
    // ln2/32 split so that `k * LN2_32_HI` is exact for |k| < 2¹⁶.
    const LN2_32_HI: f64 = 0.021660849392446835;
    const LN2_32_LO: f64 = 5.145609244655338e-14;
    const INV_LN2_32: f64 = 46.16624130844683;
    /// `2^(j/32)` as `hi · (1 + tail)`.
    const EXP2_32: [(f64, f64); 32] = [
        (1.0, 0.0),
        (1.0218971486541166, 4.9997448722726326e-17),
        (1.0442737824274138, 8.189317638195515e-17),
        (1.0671404006768237, -7.402825309426177e-17),
        (1.0905077326652577, -2.7939114859515733e-17),
        (1.1143867425958924, 9.341710609905046e-17),
        (1.1387886347566916, 7.826573258636076e-17),
        (1.1637248587775775, 3.2904726646008416e-17),
        (1.189207115002721, 3.3484623336251524e-17),
        (1.215247359980469, -6.346552106729483e-17),
        (1.241857812073484, 3.750854201303127e-17),
        (1.2690509571917332, 2.1023049675215714e-18),
        (1.2968395546510096, 1.9572585293112036e-17),
        (1.3252366431597413, -2.1571477251208752e-17),
        (1.3542555469368927, 5.68648095791174e-17),
        (1.383909881963832, -4.8923067513522756e-17),
        (core::f64::consts::SQRT_2, -6.835808657661922e-17),
        (1.4451808069770467, -2.092304381843353e-17),
        (1.4768261459394993, -2.3591094770850053e-17),
        (1.5091644275934228, -6.735219232374683e-17),
        (1.5422108254079407, 5.1548301170786783e-17),
        (1.5759808451078865, -6.432131775424189e-18),
        (1.6104903319492543, 1.5341410053603723e-17),
        (1.645755478153965, -6.152602891550265e-17),
        (1.681792830507429, 4.875160526227062e-17),
        (1.718619298122478, -1.0772487078934056e-17),
        (1.7562521603732995, 1.685487290628973e-17),
        (1.7947090750031072, 1.01562190116415e-17),
        (1.8340080864093424, 1.790126907604513e-17),
        (1.8741676341103, -3.266924100901318e-17),
        (1.9152065613971474, -5.545065618639427e-17),
        (1.9571441241754002, 4.5784915277060095e-17),
    ];
    // Adding 1.5·2⁵² rounds to an integer whose low bits are then k: no conversion on the
    // critical path (for NaN and large |x| it is meaningless, but masked to a valid index).
    let t = x * INV_LN2_32 + 6_755_399_441_055_744.0;
    let kf = t - 6_755_399_441_055_744.0;
    let k = t.to_bits();
    let r = (x - kf * LN2_32_HI) - kf * LN2_32_LO;
    let r2 = r * r;
    // e^r − 1 = r + r² a, with `a` by Estrin's scheme.
    let a = ((0.5 + r * (1.0 / 6.0)) + r2 * (1.0 / 24.0 + r * (1.0 / 120.0)))
        + (r2 * r2) * (1.0 / 720.0);
    let (hi, tail) = EXP2_32[(k & 31) as usize];
    if f64::from_bits(x.to_bits() & 0x7fff_ffff_ffff_ffff) < 708.0 {
        // A normal result: 2^m · hi by adding m = k >> 5 to the exponent of `hi` (the shifts
        // drop the bits of 1.5·2⁵²), then times 1 + tail + r + r² a, the small terms first.
        let scaled = f64::from_bits(hi.to_bits().wrapping_add((k >> 5) << 52));
        return scaled + (scaled * (tail + r) + (scaled * r2) * a);
    }
    eqln_exp_far(x, (k as i32) >> 5, hi, tail + (r + r2 * a))
}

/// `e^x = 2^m · hi · (1 + q)` for |x| ≥ 708 or NaN: infinity, zero, NaN, or a result that
/// `2^m` alone cannot scale.
#[cold]
fn eqln_exp_far(x: f64, m: i32, hi: f64, q: f64) -> f64 {
    if x.is_nan() {
        return x;
    }
    if x > 709.8 {
        return f64::INFINITY;
    }
    if x < -745.2 {
        return 0.0;
    }
    let y = hi + hi * q;
    // 2^m in two steps where 2^m alone is not a normal number.
    if m > 1023 {
        y * 2.0 * f64::from_bits(((m - 1 + 1023) as u64) << 52)
    } else if m < -1022 {
        y * f64::from_bits(((m + 54 + 1023) as u64) << 52) * (1.0 / 18_014_398_509_481_984.0)
    } else {
        y * f64::from_bits(((m + 1023) as u64) << 52)
    }
}

// eqln:section trig
/// All bits but the sign: `f64::from_bits(x.to_bits() & EQLN_ABS)` is |x| (`abs` is not in
/// `core` on every toolchain this code supports).
const EQLN_ABS: u64 = 0x7fff_ffff_ffff_ffff;

/// `x − k π/2 = y0 + y1` for π/4 < |x| < 1.6e6, with `k` the nearest integer to `x · 2/π`;
/// returns `k mod 4`. `PIO2_1` holds the first 33 bits of π/2, so `k · PIO2_1` and the first
/// difference are exact, and `PIO2_1T` the next 53: the remainder is within 2⁻⁶⁶ of the true
/// one, a fraction of an ulp as long as it is at least 2⁻¹⁰; closer to a multiple of π/2,
/// [`eqln_reduce_exact`] takes over.
#[inline]
fn eqln_reduce(x: f64) -> (u64, f64, f64) {
    const PIO2_1: f64 = 1.5707963267341256;
    const PIO2_1T: f64 = 6.077100506506192e-11;
    // Adding 1.5·2⁵² rounds to an integer whose low bits are k.
    let t = x * core::f64::consts::FRAC_2_PI + 6_755_399_441_055_744.0;
    let kf = t - 6_755_399_441_055_744.0;
    let hi = x - kf * PIO2_1;
    let w = kf * PIO2_1T;
    let y0 = hi - w;
    if f64::from_bits(y0.to_bits() & EQLN_ABS) < 1.0 / 1024.0 {
        return eqln_reduce_exact(x);
    }
    (t.to_bits() & 3, y0, (hi - y0) - w)
}

/// [`eqln_reduce`] for any |x| < 1e15: π/2 split in three (`PIO2_1`, `PIO2_2` of 33 bits, so
/// that their products with `k` are exact for |x| < 1.6e6) and the partial remainders summed
/// without rounding error.
#[cold]
fn eqln_reduce_exact(x: f64) -> (u64, f64, f64) {
    const PIO2_1: f64 = 1.5707963267341256;
    const PIO2_2: f64 = 6.077100506303966e-11;
    const PIO2_3: f64 = 2.0222662487959506e-21;
    // The callers pass |x| < 1e15, so `k` is exact.
    let t = x * core::f64::consts::FRAC_2_PI + 6_755_399_441_055_744.0;
    let kf = t - 6_755_399_441_055_744.0;
    let hi = x - kf * PIO2_1;
    let (hi, e) = eqln_two_sum(hi, -(kf * PIO2_2));
    // k·PIO2_3 is below 2⁻⁴⁸ of the remainder's scale: it joins the low part directly.
    let lo = e - kf * PIO2_3;
    let y0 = hi + lo;
    let y1 = (hi - y0) + lo;
    (t.to_bits() & 3, y0, y1)
}

/// `a + b = s + e` exactly (Knuth's two-sum).
#[inline]
fn eqln_two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// `s(z)` with `sin x = x − x z s(z)` for z = x² ≤ (π/4)²: a minimax polynomial (relative
/// error 2⁻⁵²·⁷ with these rounded coefficients, under 2⁻⁵⁵·⁹ of sin x), by Estrin's scheme.
#[inline]
fn eqln_sin_poly(z: f64) -> f64 {
    let z2 = z * z;
    (0.16666666666666666 - 0.008333333333331309 * z)
        + z2 * (0.000198412698370808 - 2.7557316220222e-6 * z)
        + (z2 * z2) * (2.5051150678189028e-8 - 1.5919227377216745e-10 * z)
}

/// `c(z)` with `cos x = 1 − z/2 + z² c(z)` for z = x² ≤ (π/4)²: a minimax polynomial
/// (relative error 2⁻⁵⁴, under 2⁻⁵⁹ of cos x).
#[inline]
fn eqln_cos_poly(z: f64) -> f64 {
    let z2 = z * z;
    (0.041666666666666664 - 0.0013888888888886446 * z)
        + z2 * (2.48015872974017e-5 - 2.755731660012534e-7 * z)
        + (z2 * z2) * (2.0876013183001614e-9 - 1.1373502549743052e-11 * z)
}

/// `sin(x + y)` for |x| ≤ π/4 and |y| ≤ ulp(x).
#[inline]
fn eqln_sin_kernel(x: f64, y: f64) -> f64 {
    let z = x * x;
    x + (y * (1.0 - 0.5 * z) - x * z * eqln_sin_poly(z))
}

/// `cos(x + y)` for |x| ≤ π/4 and |y| ≤ ulp(x), with the rounding error of `1 − x²/2`
/// carried separately.
#[inline]
fn eqln_cos_kernel(x: f64, y: f64) -> f64 {
    let z = x * x;
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + (z * z * eqln_cos_poly(z) - x * y))
}

/// `sin(y0 + y1 + n π/2)`: one kernel, then the sign.
#[inline]
fn eqln_quadrant(n: u64, y0: f64, y1: f64) -> f64 {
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

/// `sin x`, or `cos x` if `want_cos` is set, for |x| ≥ 1.6e6, infinities and NaN.
#[cold]
fn eqln_trig_far(x: f64, want_cos: bool) -> f64 {
    let a = f64::from_bits(x.to_bits() & EQLN_ABS);
    if a.is_nan() || a == f64::INFINITY {
        return f64::NAN;
    }
    if a >= 1e15 {
        return if want_cos { 1.0 } else { 0.0 };
    }
    let (n, y0, y1) = eqln_reduce_exact(x);
    // cos x = sin(x + π/2): one quadrant on.
    eqln_quadrant(n + u64::from(want_cos), y0, y1)
}

// eqln:section sin
/// `sin x` without a math library: within 1 ulp for |x| < 1.6e6; beyond, the reduction
/// loses accuracy gradually, and for |x| ≥ 1e15 (where consecutive doubles are further apart
/// than 0.1) it returns 0. NaN and infinities give NaN.
#[inline]
fn eqln_sin(x: f64) -> f64 {
    let a = f64::from_bits(x.to_bits() & EQLN_ABS);
    if a <= core::f64::consts::FRAC_PI_4 {
        let z = x * x;
        return x - x * z * eqln_sin_poly(z);
    }
    if a < 1.6e6 {
        let (n, y0, y1) = eqln_reduce(x);
        return eqln_quadrant(n, y0, y1);
    }
    // Large, infinite or NaN.
    eqln_trig_far(x, false)
}

// eqln:section cos
/// `cos x` without a math library: within 1 ulp for |x| < 1.6e6; beyond, the reduction
/// loses accuracy gradually, and for |x| ≥ 1e15 it returns 1. NaN and infinities give NaN.
#[inline]
fn eqln_cos(x: f64) -> f64 {
    let a = f64::from_bits(x.to_bits() & EQLN_ABS);
    if a <= core::f64::consts::FRAC_PI_4 {
        return eqln_cos_kernel(x, 0.0);
    }
    if a < 1.6e6 {
        let (n, y0, y1) = eqln_reduce(x);
        // cos x = sin(x + π/2): one quadrant on.
        return eqln_quadrant(n + 1, y0, y1);
    }
    // Large, infinite or NaN.
    eqln_trig_far(x, true)
}

// eqln:section sqrt
/// `√x` without a math library: `1/√x` estimated from the bit pattern, three Newton steps
/// `y ← y (3/2 − x y²/2)` (relative error 3.4·10⁻² → 2·10⁻³ → 5·10⁻⁶ → 3·10⁻¹¹), then
/// `s = x y` corrected once from the residual `x − s²`, which squares the error (to ~10⁻²¹):
/// a fourth Newton step would cost four instructions and gain nothing. Within 1 ulp of the
/// true value; zero, subnormals, infinity, negatives and NaN take the cold path.
#[inline]
fn eqln_sqrt(x: f64) -> f64 {
    let bits = x.to_bits();
    // Positive normal numbers: 0x0010… ≤ bits < 0x7ff0….
    if bits.wrapping_sub(0x0010_0000_0000_0000) >= 0x7fe0_0000_0000_0000 {
        return eqln_sqrt_far(x);
    }
    let h = 0.5 * x;
    let mut y = f64::from_bits(0x5fe6_eb50_c7b5_37a9 - (bits >> 1));
    y *= 1.5 - h * y * y;
    y *= 1.5 - h * y * y;
    y *= 1.5 - h * y * y;
    let s = x * y;
    s + (0.5 * y) * (x - s * s)
}

/// `√x` for zero, subnormal, infinite, negative and NaN `x`.
#[cold]
fn eqln_sqrt_far(x: f64) -> f64 {
    if x == 0.0 || x.is_nan() || x == f64::INFINITY {
        return x;
    }
    if x < 0.0 {
        return f64::NAN;
    }
    // Subnormal: √(x·2¹⁰⁸) · 2⁻⁵⁴.
    eqln_sqrt(x * 324_518_553_658_426_726_783_156_020_576_256.0) * (1.0 / 18_014_398_509_481_984.0)
}
