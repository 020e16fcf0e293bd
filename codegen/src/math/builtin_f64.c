/* eqln:section bits */
/* Bit patterns of doubles without <math.h> or <string.h>. */
static double eqln_from_bits(uint64_t b) {
    union { uint64_t u; double d; } v;
    v.u = b;
    return v.d;
}

/* eqln:section exp */
/* e^x = 2^m * hi * (1 + q), for |x| <= 745.2. */
static void eqln_exp_core(double x, int *m, double *hi, double *q) {
    /* ln2/32 split so that k * ln2_32_hi is exact for |k| < 2^16. */
    const double ln2_32_hi = 0.021660849392446835;
    const double ln2_32_lo = 5.145609244655338e-14;
    /* 2^(j/32) as hi * (1 + tail). */
    static const double exp2_32[32][2] = {
        {1.0, 0.0},
        {1.0218971486541166, 4.9997448722726326e-17},
        {1.0442737824274138, 8.189317638195515e-17},
        {1.0671404006768237, -7.402825309426177e-17},
        {1.0905077326652577, -2.7939114859515733e-17},
        {1.1143867425958924, 9.341710609905046e-17},
        {1.1387886347566916, 7.826573258636076e-17},
        {1.1637248587775775, 3.2904726646008416e-17},
        {1.189207115002721, 3.3484623336251524e-17},
        {1.215247359980469, -6.346552106729483e-17},
        {1.241857812073484, 3.750854201303127e-17},
        {1.2690509571917332, 2.1023049675215714e-18},
        {1.2968395546510096, 1.9572585293112036e-17},
        {1.3252366431597413, -2.1571477251208752e-17},
        {1.3542555469368927, 5.68648095791174e-17},
        {1.383909881963832, -4.8923067513522756e-17},
        {1.4142135623730951, -6.835808657661922e-17},
        {1.4451808069770467, -2.092304381843353e-17},
        {1.4768261459394993, -2.3591094770850053e-17},
        {1.5091644275934228, -6.735219232374683e-17},
        {1.5422108254079407, 5.1548301170786783e-17},
        {1.5759808451078865, -6.432131775424189e-18},
        {1.6104903319492543, 1.5341410053603723e-17},
        {1.645755478153965, -6.152602891550265e-17},
        {1.681792830507429, 4.875160526227062e-17},
        {1.718619298122478, -1.0772487078934056e-17},
        {1.7562521603732995, 1.685487290628973e-17},
        {1.7947090750031072, 1.01562190116415e-17},
        {1.8340080864093424, 1.790126907604513e-17},
        {1.8741676341103, -3.266924100901318e-17},
        {1.9152065613971474, -5.545065618639427e-17},
        {1.9571441241754002, 4.5784915277060095e-17}
    };
    /* Adding and subtracting 1.5 * 2^52 rounds to an integer without a conversion on the
     * critical path; |x| <= 745.2, so k is exact. */
    const double kf = (x * 46.16624130844683 + 6755399441055744.0) - 6755399441055744.0;
    const int k = (int)kf;
    const int j = ((k % 32) + 32) % 32;
    const double r = (x - kf * ln2_32_hi) - kf * ln2_32_lo;
    const double r2 = r * r;
    const double p = r + r2 * ((0.5 + r * (1.0 / 6.0)) + r2 * ((1.0 / 24.0 + r * (1.0 / 120.0)) + r2 * (1.0 / 720.0)));
    *m = (k - j) / 32;
    *hi = exp2_32[j][0];
    *q = exp2_32[j][1] + p;
}

/* e^x without a math library: x = (32 m + j) ln2/32 + r (Cody-Waite, k * ln2_32_hi exact),
 * e^x = 2^m * 2^(j/32) * e^r with 2^(j/32) from a table of hi * (1 + tail) pairs and e^r - 1
 * (|r| <= ln2/64) from its Taylor series to r^6. Within 1 ulp of the true value; 0 below
 * -745.2, infinity above 709.8. */
static double eqln_exp(double x) {
    int m;
    double hi, q, y;
    if (x > -708.0 && x < 708.0) {
        /* A normal result: the fast path. */
        union { uint64_t u; double d; } scaled;
        eqln_exp_core(x, &m, &hi, &q);
        scaled.d = hi;
        scaled.u += (uint64_t)(int64_t)m << 52;
        return scaled.d + scaled.d * q;
    }
    if (x != x) {
        return x;
    }
    if (x > 709.8) {
        return eqln_from_bits(0x7ff0000000000000ULL);
    }
    if (x < -745.2) {
        return 0.0;
    }
    eqln_exp_core(x, &m, &hi, &q);
    y = hi + hi * q;
    /* 2^m in two steps where 2^m alone is not a normal number. */
    if (m > 1023) {
        return y * 2.0 * eqln_from_bits((uint64_t)(m - 1 + 1023) << 52);
    }
    if (m < -1022) {
        return y * eqln_from_bits((uint64_t)(m + 54 + 1023) << 52) * (1.0 / 18014398509481984.0);
    }
    return y * eqln_from_bits((uint64_t)(m + 1023) << 52);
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
    /* Rounding by adding and subtracting 1.5 * 2^52; the callers pass |x| < 1e15, so k is
     * exact. */
    const double kf = (x * 0.6366197723675814 + 6755399441055744.0) - 6755399441055744.0;
    const long long k = (long long)kf;
    double hi = x - kf * pio2_1, e, lo;
    eqln_two_sum(hi, -(kf * pio2_2), &hi, &e);
    /* k * pio2_3 is below 2^-48 of the remainder's scale: it joins the low part directly. */
    lo = e - kf * pio2_3;
    *y0 = hi + lo;
    *y1 = (hi - *y0) + lo;
    return (int)(((k % 4) + 4) % 4);
}

/* sin(x + y) for |x| <= pi/4 and |y| <= ulp(x): Taylor series to x^17. */
static double eqln_sin_kernel(double x, double y) {
    const double z = x * x;
    const double z2 = z * z, z4 = z2 * z2;
    /* Estrin's scheme: four independent pairs, then two levels. */
    const double p01 = 1.0 / 6.0 - z * (1.0 / 120.0);
    const double p23 = 1.0 / 5040.0 - z * (1.0 / 362880.0);
    const double p45 = 1.0 / 39916800.0 - z * (1.0 / 6227020800.0);
    const double p67 = 1.0 / 1307674368000.0 - z * (1.0 / 355687428096000.0);
    const double s = (p01 + z2 * p23) + z4 * (p45 + z2 * p67);
    return x + (y * (1.0 - 0.5 * z) - x * z * s);
}

/* cos(x + y) for |x| <= pi/4 and |y| <= ulp(x): Taylor series to x^18, with the rounding
 * error of 1 - x^2/2 carried separately. */
static double eqln_cos_kernel(double x, double y) {
    const double z = x * x;
    const double z2 = z * z, z4 = z2 * z2;
    const double q01 = -1.0 / 24.0 + z * (1.0 / 720.0);
    const double q23 = -1.0 / 40320.0 + z * (1.0 / 3628800.0);
    const double q45 = -1.0 / 479001600.0 + z * (1.0 / 87178291200.0);
    const double q67 = -1.0 / 20922789888000.0 + z * (1.0 / 6402373705728000.0);
    const double c = (q01 + z2 * q23) + z4 * (q45 + z2 * q67);
    double hz, w;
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
    if (a <= 0.7853981633974483) {
        return eqln_sin_kernel(x, 0.0);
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
    if (a <= 0.7853981633974483) {
        return eqln_cos_kernel(x, 0.0);
    }
    switch (eqln_reduce(x, &y0, &y1)) {
    case 0: return eqln_cos_kernel(y0, y1);
    case 1: return -eqln_sin_kernel(y0, y1);
    case 2: return -eqln_cos_kernel(y0, y1);
    default: return eqln_sin_kernel(y0, y1);
    }
}
