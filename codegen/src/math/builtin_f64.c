/* eqln:section bits */
/* Bit patterns of doubles without <math.h> or <string.h>. */
static double eqln_from_bits(uint64_t b) {
    union { uint64_t u; double d; } v;
    v.u = b;
    return v.d;
}

static uint64_t eqln_to_bits(double d) {
    union { uint64_t u; double d; } v;
    v.d = d;
    return v.u;
}

/* eqln:section exp */
/* e^x = 2^m * hi * (1 + q), k = 32 m + j, for |x| >= 708 or NaN: infinity, zero, NaN, or a
 * result that 2^m alone cannot scale. */
static double eqln_exp_far(double x, double kf, double hi, double q) {
    int k, m;
    double y;
    if (x != x) {
        return x;
    }
    if (x > 709.8) {
        return eqln_from_bits(0x7ff0000000000000ULL);
    }
    if (x < -745.2) {
        return 0.0;
    }
    /* |x| <= 745.2, so k is exact and small. */
    k = (int)kf;
    m = (k - ((k % 32) + 32) % 32) / 32;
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

/* e^x without a math library: x = (32 m + j) ln2/32 + r (Cody-Waite, k * ln2_32_hi exact),
 * e^x = 2^m * 2^(j/32) * e^r with 2^(j/32) from a table of hi * (1 + tail) pairs and e^r - 1
 * (|r| <= ln2/64) from its Taylor series to r^6. Within 1 ulp of the true value; 0 below
 * -745.2, infinity above 709.8. */
static double eqln_exp(double x) {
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
    /* Adding 1.5 * 2^52 rounds to an integer whose low bits are then k: no conversion on the
     * critical path (for NaN and large |x| it is meaningless, but masked to a valid index). */
    const double t = x * 46.16624130844683 + 6755399441055744.0;
    const double kf = t - 6755399441055744.0;
    const uint64_t k = eqln_to_bits(t);
    const double r = (x - kf * ln2_32_hi) - kf * ln2_32_lo;
    const double r2 = r * r;
    /* e^r - 1 = r + r^2 a, with a by Estrin's scheme. */
    const double a = ((0.5 + r * (1.0 / 6.0)) + r2 * (1.0 / 24.0 + r * (1.0 / 120.0)))
        + (r2 * r2) * (1.0 / 720.0);
    const double hi = exp2_32[k & 31][0];
    const double tail = exp2_32[k & 31][1];
    if (eqln_from_bits(eqln_to_bits(x) & 0x7fffffffffffffffULL) < 708.0) {
        /* A normal result: 2^m * hi by adding m = k >> 5 to the exponent of hi (the shifts
         * drop the bits of 1.5 * 2^52), then times 1 + tail + r + r^2 a, the small terms
         * first. */
        const double scaled = eqln_from_bits(eqln_to_bits(hi) + ((k >> 5) << 52));
        return scaled + (scaled * (tail + r) + (scaled * r2) * a);
    }
    return eqln_exp_far(x, kf, hi, tail + (r + r2 * a));
}

/* eqln:section trig */
/* a + b = *s + *e exactly (Knuth's two-sum). */
static void eqln_two_sum(double a, double b, double *s, double *e) {
    const double sum = a + b;
    const double bb = sum - a;
    *s = sum;
    *e = (a - (sum - bb)) + (b - bb);
}

/* eqln_reduce for any |x| < 1e15: pi/2 split in three (the first two of 33 bits, so that
 * their products with k are exact for |x| < 1.6e6) and the partial remainders summed without
 * rounding error. */
static int eqln_reduce_exact(double x, double *y0, double *y1) {
    const double pio2_1 = 1.5707963267341256;
    const double pio2_2 = 6.077100506303966e-11;
    const double pio2_3 = 2.0222662487959506e-21;
    /* The callers pass |x| < 1e15, so k is exact. */
    const double t = x * 0.6366197723675814 + 6755399441055744.0;
    const double kf = t - 6755399441055744.0;
    double hi = x - kf * pio2_1, e, lo;
    eqln_two_sum(hi, -(kf * pio2_2), &hi, &e);
    /* k * pio2_3 is below 2^-48 of the remainder's scale: it joins the low part directly. */
    lo = e - kf * pio2_3;
    *y0 = hi + lo;
    *y1 = (hi - *y0) + lo;
    return (int)(eqln_to_bits(t) & 3);
}

/* x - k pi/2 = *y0 + *y1 for pi/4 < |x| < 1.6e6, with k the nearest integer to x * 2/pi;
 * returns k mod 4. pio2_1 holds the first 33 bits of pi/2, so k * pio2_1 and the first
 * difference are exact, and pio2_1t the next 53: the remainder is within 2^-66 of the true
 * one, a fraction of an ulp as long as it is at least 2^-10; closer to a multiple of pi/2,
 * eqln_reduce_exact takes over. */
static int eqln_reduce(double x, double *y0, double *y1) {
    const double pio2_1 = 1.5707963267341256;
    const double pio2_1t = 6.077100506506192e-11;
    /* Adding 1.5 * 2^52 rounds to an integer whose low bits are k. */
    const double t = x * 0.6366197723675814 + 6755399441055744.0;
    const double kf = t - 6755399441055744.0;
    const double hi = x - kf * pio2_1;
    const double w = kf * pio2_1t;
    const double r = hi - w;
    if (eqln_from_bits(eqln_to_bits(r) & 0x7fffffffffffffffULL) < 1.0 / 1024.0) {
        return eqln_reduce_exact(x, y0, y1);
    }
    *y0 = r;
    *y1 = (hi - r) - w;
    return (int)(eqln_to_bits(t) & 3);
}

/* s(z) with sin x = x - x z s(z) for z = x^2 <= (pi/4)^2: a minimax polynomial (relative
 * error 2^-52.7 with these rounded coefficients, under 2^-55.9 of sin x), by Estrin's
 * scheme. */
static double eqln_sin_poly(double z) {
    const double z2 = z * z;
    return (0.16666666666666666 - 0.008333333333331309 * z)
        + z2 * (0.000198412698370808 - 2.7557316220222e-6 * z)
        + (z2 * z2) * (2.5051150678189028e-8 - 1.5919227377216745e-10 * z);
}

/* c(z) with cos x = 1 - z/2 + z^2 c(z) for z = x^2 <= (pi/4)^2: a minimax polynomial
 * (relative error 2^-54, under 2^-59 of cos x). */
static double eqln_cos_poly(double z) {
    const double z2 = z * z;
    return (0.041666666666666664 - 0.0013888888888886446 * z)
        + z2 * (2.48015872974017e-5 - 2.755731660012534e-7 * z)
        + (z2 * z2) * (2.0876013183001614e-9 - 1.1373502549743052e-11 * z);
}

/* sin(x + y) for |x| <= pi/4 and |y| <= ulp(x). */
static double eqln_sin_kernel(double x, double y) {
    const double z = x * x;
    return x + (y * (1.0 - 0.5 * z) - x * z * eqln_sin_poly(z));
}

/* cos(x + y) for |x| <= pi/4 and |y| <= ulp(x), with the rounding error of 1 - x^2/2
 * carried separately. */
static double eqln_cos_kernel(double x, double y) {
    const double z = x * x;
    const double hz = 0.5 * z;
    const double w = 1.0 - hz;
    return w + (((1.0 - w) - hz) + (z * z * eqln_cos_poly(z) - x * y));
}

/* sin(y0 + y1 + n pi/2): one kernel, then the sign. */
static double eqln_quadrant(int n, double y0, double y1) {
    const double v = (n & 1) == 0 ? eqln_sin_kernel(y0, y1) : eqln_cos_kernel(y0, y1);
    return (n & 2) == 0 ? v : -v;
}

/* sin x, or cos x if want_cos is set, for |x| >= 1.6e6, infinities and NaN. */
static double eqln_trig_far(double x, int want_cos) {
    const double a = eqln_from_bits(eqln_to_bits(x) & 0x7fffffffffffffffULL);
    double y0, y1;
    if (a != a || a == eqln_from_bits(0x7ff0000000000000ULL)) {
        return eqln_from_bits(0x7ff8000000000000ULL);
    }
    if (a >= 1e15) {
        return want_cos ? 1.0 : 0.0;
    }
    /* cos x = sin(x + pi/2): one quadrant on; y0 and y1 are set before they are read. */
    const int n = eqln_reduce_exact(x, &y0, &y1);
    return eqln_quadrant(n + want_cos, y0, y1);
}

/* eqln:section sin */
/* sin x without a math library: within 1 ulp for |x| < 1.6e6; beyond, the reduction loses
 * accuracy gradually, and for |x| >= 1e15 it returns 0. NaN and infinities give NaN. */
static double eqln_sin(double x) {
    const double a = eqln_from_bits(eqln_to_bits(x) & 0x7fffffffffffffffULL);
    double y0, y1;
    if (a <= 0.7853981633974483) {
        const double z = x * x;
        return x - x * z * eqln_sin_poly(z);
    }
    if (a < 1.6e6) {
        /* y0 and y1 are set before they are read. */
        const int n = eqln_reduce(x, &y0, &y1);
        return eqln_quadrant(n, y0, y1);
    }
    /* Large, infinite or NaN. */
    return eqln_trig_far(x, 0);
}

/* eqln:section cos */
/* cos x without a math library: within 1 ulp for |x| < 1.6e6; beyond, the reduction loses
 * accuracy gradually, and for |x| >= 1e15 it returns 1. NaN and infinities give NaN. */
static double eqln_cos(double x) {
    const double a = eqln_from_bits(eqln_to_bits(x) & 0x7fffffffffffffffULL);
    double y0, y1;
    if (a <= 0.7853981633974483) {
        return eqln_cos_kernel(x, 0.0);
    }
    if (a < 1.6e6) {
        /* cos x = sin(x + pi/2): one quadrant on; y0 and y1 are set before they are read. */
        const int n = eqln_reduce(x, &y0, &y1);
        return eqln_quadrant(n + 1, y0, y1);
    }
    /* Large, infinite or NaN. */
    return eqln_trig_far(x, 1);
}

/* eqln:section sqrt */
/* sqrt(x) for zero, subnormal, infinite, negative and NaN x. */
static double eqln_sqrt(double x);
static double eqln_sqrt_far(double x) {
    if (x == 0.0 || x != x || x == eqln_from_bits(0x7ff0000000000000ULL)) {
        return x;
    }
    if (x < 0.0) {
        return eqln_from_bits(0x7ff8000000000000ULL);
    }
    /* Subnormal: sqrt(x * 2^108) * 2^-54. */
    return eqln_sqrt(x * 324518553658426726783156020576256.0) * (1.0 / 18014398509481984.0);
}

/* sqrt(x) without a math library: 1/sqrt(x) estimated from the bit pattern, three Newton steps
 * y <- y (3/2 - x y^2 / 2) (relative error 3.4e-2 -> 2e-3 -> 5e-6 -> 3e-11), then s = x y
 * corrected once from the residual x - s^2, which squares the error (to ~1e-21). Within
 * 1 ulp of the true value; zero, subnormals, infinity, negatives and NaN take the cold path. */
static double eqln_sqrt(double x) {
    const uint64_t bits = eqln_to_bits(x);
    double h, y, s;
    /* Positive normal numbers: 0x0010... <= bits < 0x7ff0.... */
    if (bits - 0x0010000000000000ULL >= 0x7fe0000000000000ULL) {
        return eqln_sqrt_far(x);
    }
    h = 0.5 * x;
    y = eqln_from_bits(0x5fe6eb50c7b537a9ULL - (bits >> 1));
    y *= 1.5 - h * y * y;
    y *= 1.5 - h * y * y;
    y *= 1.5 - h * y * y;
    s = x * y;
    return s + (0.5 * y) * (x - s * s);
}
