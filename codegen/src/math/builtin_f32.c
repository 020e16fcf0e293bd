/* eqln:section bits */
/* Bit patterns of floats without <math.h> or <string.h>. */
static float eqln_from_bits(uint32_t b) {
    union { uint32_t u; float f; } v;
    v.u = b;
    return v.f;
}

/* eqln:section exp */
/* e^x in single precision without a math library: x = k ln 2 + r (Cody-Waite, k * ln2_hi
 * exact), then e^r = 1 + r + r^2 q(r) from the Taylor series to r^8, then scaling by 2^k.
 * Within 1 ulp of the true value; 0 below -104, infinity above 88.8. */
static float eqln_exp(float x) {
    /* ln 2 split so that k * LN2_HI is exact for |k| < 2^8. */
    const float ln2_hi = 0.69314575f;
    const float ln2_lo = 1.4286068e-06f;
    int k;
    float kf, hi, lo, r, q, y;
    if (x != x) {
        return x;
    }
    if (x > 88.8f) {
        return eqln_from_bits(0x7f800000UL);
    }
    if (x < -104.0f) {
        return 0.0f;
    }
    /* |x| <= 104, so the conversion is in range. */
    k = (int)(x * 1.442695f + (x < 0.0f ? -0.5f : 0.5f));
    kf = (float)k;
    hi = x - kf * ln2_hi;
    lo = kf * ln2_lo;
    r = hi - lo;
    q = 1.0f / 40320.0f;
    q = q * r + 1.0f / 5040.0f;
    q = q * r + 1.0f / 720.0f;
    q = q * r + 1.0f / 120.0f;
    q = q * r + 1.0f / 24.0f;
    q = q * r + 1.0f / 6.0f;
    q = q * r + 0.5f;
    y = 1.0f + (hi - (lo - r * r * q));
    /* 2^k in two steps where 2^k alone is not a normal number. */
    if (k > 127) {
        return y * 2.0f * eqln_from_bits((uint32_t)(k - 1 + 127) << 23);
    }
    if (k < -126) {
        return y * eqln_from_bits((uint32_t)(k + 24 + 127) << 23) * (1.0f / 16777216.0f);
    }
    return y * eqln_from_bits((uint32_t)(k + 127) << 23);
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
    /* The callers pass |x| < 1e9, so the conversion is in range. */
    const long k = (long)(x * 0.63661975f + (x < 0.0f ? -0.5f : 0.5f));
    const float kf = (float)k;
    float hi = x - kf * pio2_1, e1, e2, e3, lo;
    eqln_two_sum(hi, -(kf * pio2_2), &hi, &e1);
    eqln_two_sum(hi, -(kf * pio2_3), &hi, &e2);
    eqln_two_sum(hi, -(kf * pio2_4), &hi, &e3);
    lo = e1 + e2 + e3;
    *y0 = hi + lo;
    *y1 = (hi - *y0) + lo;
    return (int)(((k % 4) + 4) % 4);
}

/* sin(x + y) for |x| <= pi/4 and |y| <= ulp(x): Taylor series to x^11. */
static float eqln_sin_kernel(float x, float y) {
    const float z = x * x;
    float s = 1.0f / 39916800.0f;
    s = s * z - 1.0f / 362880.0f;
    s = s * z + 1.0f / 5040.0f;
    s = s * z - 1.0f / 120.0f;
    s = s * z + 1.0f / 6.0f;
    return x + (y * (1.0f - 0.5f * z) - x * z * s);
}

/* cos(x + y) for |x| <= pi/4 and |y| <= ulp(x): Taylor series to x^12, with the rounding
 * error of 1 - x^2/2 carried separately. */
static float eqln_cos_kernel(float x, float y) {
    const float z = x * x;
    float c = -1.0f / 479001600.0f, hz, w;
    c = c * z + 1.0f / 3628800.0f;
    c = c * z - 1.0f / 40320.0f;
    c = c * z + 1.0f / 720.0f;
    c = c * z - 1.0f / 24.0f;
    hz = 0.5f * z;
    w = 1.0f - hz;
    return w + (((1.0f - w) - hz) - (z * z * c + x * y));
}

/* eqln:section sin */
/* sin x in single precision without a math library: within 1 ulp for |x| < 12868; beyond,
 * the reduction loses accuracy gradually, and for |x| >= 1e9 it returns 0. NaN and
 * infinities give NaN. */
static float eqln_sin(float x) {
    const float a = x < 0.0f ? -x : x;
    float y0, y1;
    if (a != a || a == eqln_from_bits(0x7f800000UL)) {
        return eqln_from_bits(0x7fc00000UL);
    }
    if (a >= 1e9f) {
        return 0.0f;
    }
    switch (eqln_reduce(x, &y0, &y1)) {
    case 0: return eqln_sin_kernel(y0, y1);
    case 1: return eqln_cos_kernel(y0, y1);
    case 2: return -eqln_sin_kernel(y0, y1);
    default: return -eqln_cos_kernel(y0, y1);
    }
}

/* eqln:section cos */
/* cos x in single precision without a math library: within 1 ulp for |x| < 12868; beyond,
 * the reduction loses accuracy gradually, and for |x| >= 1e9 it returns 1. NaN and
 * infinities give NaN. */
static float eqln_cos(float x) {
    const float a = x < 0.0f ? -x : x;
    float y0, y1;
    if (a != a || a == eqln_from_bits(0x7f800000UL)) {
        return eqln_from_bits(0x7fc00000UL);
    }
    if (a >= 1e9f) {
        return 1.0f;
    }
    switch (eqln_reduce(x, &y0, &y1)) {
    case 0: return eqln_cos_kernel(y0, y1);
    case 1: return -eqln_sin_kernel(y0, y1);
    case 2: return -eqln_cos_kernel(y0, y1);
    default: return eqln_sin_kernel(y0, y1);
    }
}
