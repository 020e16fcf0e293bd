/* eqln:section bits */
/* Bit patterns of floats without <math.h> or <string.h>. */
static float eqln_from_bits(uint32_t b) {
    union { uint32_t u; float f; } v;
    v.u = b;
    return v.f;
}

static uint32_t eqln_to_bits(float f) {
    union { uint32_t u; float f; } v;
    v.f = f;
    return v.u;
}

/* eqln:section exp */
/* e^x = 2^m * hi * (1 + q), k = 32 m + j, for |x| >= 87 or NaN: infinity, zero, NaN, or a
 * result that 2^m alone cannot scale. */
static float eqln_exp_far(float x, float kf, float hi, float q) {
    int k, m;
    float y;
    if (x != x) {
        return x;
    }
    if (x > 88.8f) {
        return eqln_from_bits(0x7f800000UL);
    }
    if (x < -104.0f) {
        return 0.0f;
    }
    /* |x| <= 104, so k is exact and small. */
    k = (int)kf;
    m = (k - ((k % 32) + 32) % 32) / 32;
    y = hi + hi * q;
    /* 2^m in two steps where 2^m alone is not a normal number. */
    if (m > 127) {
        return y * 2.0f * eqln_from_bits((uint32_t)(m - 1 + 127) << 23);
    }
    if (m < -126) {
        return y * eqln_from_bits((uint32_t)(m + 30 + 127) << 23) * (1.0f / 1073741824.0f);
    }
    return y * eqln_from_bits((uint32_t)(m + 127) << 23);
}

/* e^x in single precision without a math library: x = (32 m + j) ln2/32 + r (Cody-Waite,
 * k * ln2_32_hi exact), e^x = 2^m * 2^(j/32) * e^r with 2^(j/32) from a table of hi * (1 + tail)
 * pairs and e^r - 1 (|r| <= ln2/64) from its Taylor series to r^3. Within 1 ulp of the true
 * value; 0 below -104, infinity above 88.8. */
static float eqln_exp(float x) {
    /* ln2/32 split so that k * ln2_32_hi is exact for |k| < 2^13. */
    const float ln2_32_hi = 0.02166748f;
    const float ln2_32_lo = -6.6310763e-06f;
    /* 2^(j/32) as hi * (1 + tail). */
    static const float exp2_32[32][2] = {
        {1.0f, 0.0f},
        {1.0218972f, -4.7084576e-08f},
        {1.0442737f, 4.628547e-08f},
        {1.0671405f, -5.5604225e-08f},
        {1.0905077f, -1.19921575e-08f},
        {1.1143868f, -4.8776062e-08f},
        {1.1387886f, 4.7297824e-08f},
        {1.1637249f, -3.4814427e-08f},
        {1.1892071f, 3.193418e-08f},
        {1.2152474f, -2.6886665e-08f},
        {1.2418578f, 3.6210572e-08f},
        {1.269051f, 1.118421e-09f},
        {1.2968396f, -3.099072e-08f},
        {1.3252367f, -2.638301e-08f},
        {1.3542556f, -7.475213e-09f},
        {1.38391f, -4.2456357e-08f},
        {1.4142135f, 1.7114271e-08f},
        {1.4451808f, 2.3001967e-08f},
        {1.4768262f, -3.0476834e-08f},
        {1.5091645f, -1.6538538e-08f},
        {1.5422108f, 5.233334e-09f},
        {1.5759809f, -3.5920646e-08f},
        {1.6104903f, 6.1075918e-09f},
        {1.6457555f, -3.1140544e-08f},
        {1.6817929f, -1.4719605e-08f},
        {1.7186193f, -2.8218102e-08f},
        {1.7562522f, -5.258795e-09f},
        {1.7947091f, -6.3603873e-09f},
        {1.8340081f, -6.1282597e-09f},
        {1.8741677f, -2.4880409e-08f},
        {1.9152066f, 5.1406093e-09f},
        {1.9571441f, -8.697267e-09f}
    };
    /* Adding 1.5 * 2^23 rounds to an integer whose low bits are then k: no conversion on the
     * critical path (for NaN and large |x| it is meaningless, but masked to a valid index). */
    const float t = x * 46.16624f + 12582912.0f;
    const float kf = t - 12582912.0f;
    const uint32_t k = eqln_to_bits(t);
    const float r = (x - kf * ln2_32_hi) - kf * ln2_32_lo;
    const float r2 = r * r;
    /* e^r - 1 = r + r^2 a. */
    const float a = 0.5f + r * (1.0f / 6.0f);
    const float hi = exp2_32[k & 31][0];
    const float q = exp2_32[k & 31][1] + (r + r2 * a);
    if (eqln_from_bits(eqln_to_bits(x) & 0x7fffffffUL) < 87.0f) {
        /* A normal result: 2^m * hi by adding m = k >> 5 to the exponent of hi (the shifts
         * drop the bits of 1.5 * 2^23), then times 1 + q. */
        const float scaled = eqln_from_bits(eqln_to_bits(hi) + (uint32_t)((k >> 5) << 23));
        return scaled + scaled * q;
    }
    return eqln_exp_far(x, kf, hi, q);
}

/* eqln:section trig */
/* a + b = *s + *e exactly (Knuth's two-sum). */
static void eqln_two_sum(float a, float b, float *s, float *e) {
    const float sum = a + b;
    const float bb = sum - a;
    *s = sum;
    *e = (a - (sum - bb)) + (b - bb);
}

/* x - k pi/2 = *y0 + *y1 with k the nearest integer to x * 2/pi; returns k mod 4.
 * pi/2 is split in four (the first three of 11 bits, so that their products with k are exact
 * for |x| < 12868) and the partial remainders are summed without rounding error. */
static int eqln_reduce(float x, float *y0, float *y1) {
    const float pio2_1 = 1.5703125f;
    const float pio2_2 = 0.0004837513f;
    const float pio2_3 = 7.5495336e-08f;
    const float pio2_4 = 2.563344e-12f;
    /* Adding 1.5 * 2^23 rounds to an integer whose low bits are k; the callers pass
     * |x| < 6e6, so k is exact. */
    const float t = x * 0.63661975f + 12582912.0f;
    const float kf = t - 12582912.0f;
    float hi = x - kf * pio2_1, e1, e2, lo;
    eqln_two_sum(hi, -(kf * pio2_2), &hi, &e1);
    eqln_two_sum(hi, -(kf * pio2_3), &hi, &e2);
    /* k * pio2_4 is below 2^-24 of the remainder's scale: it joins the low part directly. */
    lo = (e1 + e2) - kf * pio2_4;
    *y0 = hi + lo;
    *y1 = (hi - *y0) + lo;
    return (int)(eqln_to_bits(t) & 3);
}

/* s(z) with sin x = x - x z s(z) for z = x^2 <= (pi/4)^2: a minimax polynomial (relative
 * error 2^-25 with these rounded coefficients, under 2^-28 of sin x). */
static float eqln_sin_poly(float z) {
    return (0.16666667f - 0.008333476f * z) + (z * z) * (0.00019902168f - 3.3937167e-6f * z);
}

/* c(z) with cos x = 1 - z/2 + z^2 c(z) for z = x^2 <= (pi/4)^2: a minimax polynomial
 * (relative error 2^-24, under 2^-29 of cos x). */
static float eqln_cos_poly(float z) {
    return (0.041666664f - 0.0013888215f * z) + (z * z) * 2.4529807e-5f;
}

/* sin(x + y) for |x| <= pi/4 and |y| <= ulp(x). */
static float eqln_sin_kernel(float x, float y) {
    const float z = x * x;
    return x + (y * (1.0f - 0.5f * z) - x * z * eqln_sin_poly(z));
}

/* cos(x + y) for |x| <= pi/4 and |y| <= ulp(x), with the rounding error of 1 - x^2/2
 * carried separately. */
static float eqln_cos_kernel(float x, float y) {
    const float z = x * x;
    const float hz = 0.5f * z;
    const float w = 1.0f - hz;
    return w + (((1.0f - w) - hz) + (z * z * eqln_cos_poly(z) - x * y));
}

/* sin(y0 + y1 + n pi/2): one kernel, then the sign. */
static float eqln_quadrant(int n, float y0, float y1) {
    const float v = (n & 1) == 0 ? eqln_sin_kernel(y0, y1) : eqln_cos_kernel(y0, y1);
    return (n & 2) == 0 ? v : -v;
}

/* sin x, or cos x if want_cos is set, for |x| >= 6e6 (where consecutive floats are 0.5
 * apart: 0, or 1 for cos), infinities and NaN. */
static float eqln_trig_far(float x, int want_cos) {
    if (x != x || x == eqln_from_bits(0x7f800000UL) || x == eqln_from_bits(0xff800000UL)) {
        return eqln_from_bits(0x7fc00000UL);
    }
    return want_cos ? 1.0f : 0.0f;
}

/* eqln:section sin */
/* sin x in single precision without a math library: within 1 ulp for |x| < 12868; beyond,
 * the reduction loses accuracy gradually, and for |x| >= 6e6 it returns 0. NaN and
 * infinities give NaN. */
static float eqln_sin(float x) {
    const float a = eqln_from_bits(eqln_to_bits(x) & 0x7fffffffUL);
    float y0, y1;
    if (a <= 0.7853982f) {
        const float z = x * x;
        return x - x * z * eqln_sin_poly(z);
    }
    if (a < 6e6f) {
        /* y0 and y1 are set before they are read. */
        const int n = eqln_reduce(x, &y0, &y1);
        return eqln_quadrant(n, y0, y1);
    }
    /* Large, infinite or NaN. */
    return eqln_trig_far(x, 0);
}

/* eqln:section cos */
/* cos x in single precision without a math library: within 1 ulp for |x| < 12868; beyond,
 * the reduction loses accuracy gradually, and for |x| >= 6e6 it returns 1. NaN and
 * infinities give NaN. */
static float eqln_cos(float x) {
    const float a = eqln_from_bits(eqln_to_bits(x) & 0x7fffffffUL);
    float y0, y1;
    if (a <= 0.7853982f) {
        return eqln_cos_kernel(x, 0.0f);
    }
    if (a < 6e6f) {
        /* cos x = sin(x + pi/2): one quadrant on; y0 and y1 are set before they are read. */
        const int n = eqln_reduce(x, &y0, &y1);
        return eqln_quadrant(n + 1, y0, y1);
    }
    /* Large, infinite or NaN. */
    return eqln_trig_far(x, 1);
}

/* eqln:section sqrt */
/* sqrtf(x) for zero, subnormal, infinite, negative and NaN x. */
static float eqln_sqrt(float x);
static float eqln_sqrt_far(float x) {
    if (x == 0.0f || x != x || x == eqln_from_bits(0x7f800000U)) {
        return x;
    }
    if (x < 0.0f) {
        return eqln_from_bits(0x7fc00000U);
    }
    /* Subnormal: sqrt(x * 2^50) * 2^-25. */
    return eqln_sqrt(x * 1125899906842624.0f) * (1.0f / 33554432.0f);
}

/* sqrtf(x) without a math library: 1/sqrt(x) estimated from the bit pattern, two Newton
 * steps y <- y (3/2 - x y^2 / 2) (relative error 3.4e-2 -> 2e-3 -> 5e-6), then s = x y
 * corrected once from the residual x - s^2, which squares the error (to ~4e-11).
 * Within 1 ulp of the true value; zero, subnormals, infinity, negatives and NaN take the
 * cold path. */
static float eqln_sqrt(float x) {
    const uint32_t bits = eqln_to_bits(x);
    float h, y, s;
    /* Positive normal numbers: 0x0080... <= bits < 0x7f80.... */
    if (bits - 0x00800000U >= 0x7f000000U) {
        return eqln_sqrt_far(x);
    }
    h = 0.5f * x;
    y = eqln_from_bits(0x5f375a86U - (bits >> 1));
    y *= 1.5f - h * y * y;
    y *= 1.5f - h * y * y;
    s = x * y;
    return s + (0.5f * y) * (x - s * s);
}
