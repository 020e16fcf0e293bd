/* eqln:section bits */
/* Bit patterns of doubles without <math.h> or <string.h>. */
static double eqln_from_bits(uint64_t b) {
    union { uint64_t u; double d; } v;
    v.u = b;
    return v.d;
}

/* eqln:section exp */
/* e^x without a math library: x = k ln 2 + r (Cody-Waite, k * ln2_hi exact), then
 * e^r = 1 + r + r^2 q(r) from the Taylor series to r^15, then scaling by 2^k.
 * Within 1 ulp of the true value; 0 below -745.2, infinity above 709.8. */
static double eqln_exp(double x) {
    /* ln 2 split so that k * LN2_HI is exact for |k| < 2^11. */
    const double ln2_hi = 0.6931471805598903;
    const double ln2_lo = 5.497923018708371e-14;
    int k;
    double kf, hi, lo, r, q, y;
    if (x != x) {
        return x;
    }
    if (x > 709.8) {
        return eqln_from_bits(0x7ff0000000000000ULL);
    }
    if (x < -745.2) {
        return 0.0;
    }
    /* |x| <= 745.2, so the conversion is in range. */
    k = (int)(x * 1.4426950408889634 + (x < 0.0 ? -0.5 : 0.5));
    kf = (double)k;
    hi = x - kf * ln2_hi;
    lo = kf * ln2_lo;
    r = hi - lo;
    q = 1.0 / 1307674368000.0;
    q = q * r + 1.0 / 87178291200.0;
    q = q * r + 1.0 / 6227020800.0;
    q = q * r + 1.0 / 479001600.0;
    q = q * r + 1.0 / 39916800.0;
    q = q * r + 1.0 / 3628800.0;
    q = q * r + 1.0 / 362880.0;
    q = q * r + 1.0 / 40320.0;
    q = q * r + 1.0 / 5040.0;
    q = q * r + 1.0 / 720.0;
    q = q * r + 1.0 / 120.0;
    q = q * r + 1.0 / 24.0;
    q = q * r + 1.0 / 6.0;
    q = q * r + 0.5;
    y = 1.0 + (hi - (lo - r * r * q));
    /* 2^k in two steps where 2^k alone is not a normal number. */
    if (k > 1023) {
        return y * 2.0 * eqln_from_bits((uint64_t)(k - 1 + 1023) << 52);
    }
    if (k < -1022) {
        return y * eqln_from_bits((uint64_t)(k + 54 + 1023) << 52) * (1.0 / 18014398509481984.0);
    }
    return y * eqln_from_bits((uint64_t)(k + 1023) << 52);
}

/* eqln:section trig */
/* a + b = *s + *e exactly (Knuth's two-sum). */
static void eqln_two_sum(double a, double b, double *s, double *e) {
    const double sum = a + b;
    const double bb = sum - a;
    *s = sum;
    *e = (a - (sum - bb)) + (b - bb);
}

/* x - k pi/2 = *y0 + *y1 with k the nearest integer to x * 2/pi; returns k mod 4.
 * pi/2 is split in three (the first two of 33 bits, so that their products with k are exact
 * for |x| < 1.6e6) and the partial remainders are summed without rounding error. */
static int eqln_reduce(double x, double *y0, double *y1) {
    const double pio2_1 = 1.5707963267341256;
    const double pio2_2 = 6.077100506303966e-11;
    const double pio2_3 = 2.0222662487959506e-21;
    /* The callers pass |x| < 1e15, so the conversion is in range. */
    const long long k = (long long)(x * 0.6366197723675814 + (x < 0.0 ? -0.5 : 0.5));
    const double kf = (double)k;
    double hi = x - kf * pio2_1, e1, e2, lo;
    eqln_two_sum(hi, -(kf * pio2_2), &hi, &e1);
    eqln_two_sum(hi, -(kf * pio2_3), &hi, &e2);
    lo = e1 + e2;
    *y0 = hi + lo;
    *y1 = (hi - *y0) + lo;
    return (int)(((k % 4) + 4) % 4);
}

/* sin(x + y) for |x| <= pi/4 and |y| <= ulp(x): Taylor series to x^17. */
static double eqln_sin_kernel(double x, double y) {
    const double z = x * x;
    double s = -1.0 / 355687428096000.0;
    s = s * z + 1.0 / 1307674368000.0;
    s = s * z - 1.0 / 6227020800.0;
    s = s * z + 1.0 / 39916800.0;
    s = s * z - 1.0 / 362880.0;
    s = s * z + 1.0 / 5040.0;
    s = s * z - 1.0 / 120.0;
    s = s * z + 1.0 / 6.0;
    return x + (y * (1.0 - 0.5 * z) - x * z * s);
}

/* cos(x + y) for |x| <= pi/4 and |y| <= ulp(x): Taylor series to x^18, with the rounding
 * error of 1 - x^2/2 carried separately. */
static double eqln_cos_kernel(double x, double y) {
    const double z = x * x;
    double c = 1.0 / 6402373705728000.0, hz, w;
    c = c * z - 1.0 / 20922789888000.0;
    c = c * z + 1.0 / 87178291200.0;
    c = c * z - 1.0 / 479001600.0;
    c = c * z + 1.0 / 3628800.0;
    c = c * z - 1.0 / 40320.0;
    c = c * z + 1.0 / 720.0;
    c = c * z - 1.0 / 24.0;
    hz = 0.5 * z;
    w = 1.0 - hz;
    return w + (((1.0 - w) - hz) - (z * z * c + x * y));
}

/* eqln:section sin */
/* sin x without a math library: within 1 ulp for |x| < 1.6e6; beyond, the reduction loses
 * accuracy gradually, and for |x| >= 1e15 it returns 0. NaN and infinities give NaN. */
static double eqln_sin(double x) {
    const double a = x < 0.0 ? -x : x;
    double y0, y1;
    if (a != a || a == eqln_from_bits(0x7ff0000000000000ULL)) {
        return eqln_from_bits(0x7ff8000000000000ULL);
    }
    if (a >= 1e15) {
        return 0.0;
    }
    switch (eqln_reduce(x, &y0, &y1)) {
    case 0: return eqln_sin_kernel(y0, y1);
    case 1: return eqln_cos_kernel(y0, y1);
    case 2: return -eqln_sin_kernel(y0, y1);
    default: return -eqln_cos_kernel(y0, y1);
    }
}

/* eqln:section cos */
/* cos x without a math library: within 1 ulp for |x| < 1.6e6; beyond, the reduction loses
 * accuracy gradually, and for |x| >= 1e15 it returns 1. NaN and infinities give NaN. */
static double eqln_cos(double x) {
    const double a = x < 0.0 ? -x : x;
    double y0, y1;
    if (a != a || a == eqln_from_bits(0x7ff0000000000000ULL)) {
        return eqln_from_bits(0x7ff8000000000000ULL);
    }
    if (a >= 1e15) {
        return 1.0;
    }
    switch (eqln_reduce(x, &y0, &y1)) {
    case 0: return eqln_cos_kernel(y0, y1);
    case 1: return -eqln_sin_kernel(y0, y1);
    case 2: return -eqln_cos_kernel(y0, y1);
    default: return eqln_sin_kernel(y0, y1);
    }
}
