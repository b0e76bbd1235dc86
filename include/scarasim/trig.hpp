// Sine and cosine of one angle together, and atan2, inline and branch-light, for the kinematics and
// dynamics kernels (glibc's sincos and atan2 are out-of-line calls of ~10 ns each).
// Accuracy against std::sin/cos (tested): within 1 ulp for |x| <= 40, 2 ulp for |x| < 1e5;
// larger or non-finite arguments fall back to std::sin/std::cos.
#pragma once

#include <cmath>

#if defined(__SSE2__)
#include <emmintrin.h>

#include <initializer_list>
#endif

namespace scarasim {

struct SinCos {
    double s;  ///< sin x
    double c;  ///< cos x
};

/// sin and cos by Cody–Waite reduction x = k pi/2 + r (pi/2 split in three parts, the first two with
/// 33 significant bits so k * part is exact), then Taylor polynomials on |r| <= pi/4 to the terms
/// r^17 (sin) and r^18 (cos), whose truncation error is below 5e-17, and the quadrant k mod 4.
inline SinCos sin_cos(double x) {
    if (!(std::abs(x) < 1.0e5)) return {std::sin(x), std::cos(x)};
    constexpr double two_over_pi = 0.6366197723675814;
    constexpr double pio2_hi = 1.5707963267341256;      // 0x1.921fb544p+0
    constexpr double pio2_mid = 6.077100506303966e-11;  // 0x1.0b4611a6p-34
    constexpr double pio2_lo = 2.0222662487959506e-21;
    constexpr double round_magic = 6755399441055744.0;  // 1.5 * 2^52: adding it rounds to an integer
    const double k = (x * two_over_pi + round_magic) - round_magic;
    const double r = ((x - k * pio2_hi) - k * pio2_mid) - k * pio2_lo;
    const double z = r * r;
    // 1/n! for the odd (sin) and even (cos) terms.
    const double s = r + r * z * (-1.0 / 6 + z * (1.0 / 120 + z * (-1.0 / 5040 + z * (1.0 / 362880 +
                     z * (-1.0 / 39916800 + z * (1.0 / 6227020800 + z * (-1.0 / 1307674368000 +
                     z * (1.0 / 355687428096000))))))));
    const double c = 1.0 + z * (-0.5 + z * (1.0 / 24 + z * (-1.0 / 720 + z * (1.0 / 40320 +
                     z * (-1.0 / 3628800 + z * (1.0 / 479001600 + z * (-1.0 / 87178291200 +
                     z * (1.0 / 20922789888000 + z * (-1.0 / 6402373705728000)))))))));
    switch (static_cast<long>(k) & 3) {
        case 0: return {s, c};
        case 1: return {c, -s};
        case 2: return {-s, -c};
        default: return {-c, s};
    }
}

/// sin and cos of two angles at once: the same computation as sin_cos, on both SSE2 lanes where the
/// target has them (every x86-64), else one after the other. Bitwise equal to two sin_cos calls.
struct SinCos2 {
    SinCos a, b;
};

inline SinCos2 sin_cos2(double a, double b) {
#if defined(__SSE2__)
    if (!(std::abs(a) < 1.0e5) || !(std::abs(b) < 1.0e5)) return {sin_cos(a), sin_cos(b)};
    const __m128d x = _mm_set_pd(b, a);
    const __m128d magic = _mm_set1_pd(6755399441055744.0);
    const __m128d k = _mm_sub_pd(_mm_add_pd(_mm_mul_pd(x, _mm_set1_pd(0.6366197723675814)), magic), magic);
    __m128d r = _mm_sub_pd(x, _mm_mul_pd(k, _mm_set1_pd(1.5707963267341256)));
    r = _mm_sub_pd(r, _mm_mul_pd(k, _mm_set1_pd(6.077100506303966e-11)));
    r = _mm_sub_pd(r, _mm_mul_pd(k, _mm_set1_pd(2.0222662487959506e-21)));
    const __m128d z = _mm_mul_pd(r, r);
    auto madd = [](__m128d acc, __m128d zz, double coefficient) {  // coefficient + zz * acc
        return _mm_add_pd(_mm_set1_pd(coefficient), _mm_mul_pd(zz, acc));
    };
    __m128d sp = _mm_set1_pd(1.0 / 355687428096000);
    for (double coefficient : {-1.0 / 1307674368000, 1.0 / 6227020800, -1.0 / 39916800, 1.0 / 362880,
                               -1.0 / 5040, 1.0 / 120, -1.0 / 6})
        sp = madd(sp, z, coefficient);
    __m128d cp = _mm_set1_pd(-1.0 / 6402373705728000);
    for (double coefficient : {1.0 / 20922789888000, -1.0 / 87178291200, 1.0 / 479001600, -1.0 / 3628800,
                               1.0 / 40320, -1.0 / 720, 1.0 / 24, -0.5})
        cp = madd(cp, z, coefficient);
    const __m128d s = _mm_add_pd(r, _mm_mul_pd(_mm_mul_pd(r, z), sp));
    const __m128d c = _mm_add_pd(_mm_set1_pd(1.0), _mm_mul_pd(z, cp));
    // Quadrant k mod 4 per lane as 64-bit masks: odd quadrants swap, 2 and 3 negate sin, 1 and 2 cos.
    const __m128i q32 = _mm_cvtpd_epi32(k);                          // [k0, k1, 0, 0]
    const __m128i q = _mm_shuffle_epi32(q32, _MM_SHUFFLE(1, 1, 0, 0));  // each k in one 64-bit lane
    const __m128i one = _mm_set1_epi32(1), two = _mm_set1_epi32(2);
    const __m128d swap = _mm_castsi128_pd(_mm_cmpeq_epi32(_mm_and_si128(q, one), one));
    const __m128d neg_s = _mm_castsi128_pd(_mm_cmpeq_epi32(_mm_and_si128(q, two), two));
    const __m128d neg_c = _mm_castsi128_pd(_mm_cmpeq_epi32(_mm_and_si128(_mm_add_epi32(q, one), two), two));
    const __m128d sign = _mm_set1_pd(-0.0);
    __m128d out_s = _mm_or_pd(_mm_andnot_pd(swap, s), _mm_and_pd(swap, c));
    __m128d out_c = _mm_or_pd(_mm_andnot_pd(swap, c), _mm_and_pd(swap, s));
    out_s = _mm_xor_pd(out_s, _mm_and_pd(neg_s, sign));
    out_c = _mm_xor_pd(out_c, _mm_and_pd(neg_c, sign));
    alignas(16) double rs[2], rc[2];
    _mm_store_pd(rs, out_s);
    _mm_store_pd(rc, out_c);
    return {{rs[0], rc[0]}, {rs[1], rc[1]}};
#else
    return {sin_cos(a), sin_cos(b)};
#endif
}

/// atan2(y, x) in (-pi, pi]: a = min(|x|, |y|) / max(|x|, |y|) in [0, 1]; for a > tan(pi/12) the
/// identity atan a = pi/6 + atan((sqrt3 a - 1) / (sqrt3 + a)) brings the argument to
/// |t| <= tan(pi/12) = 0.268, where the Taylor series to t^27 is below 1e-18; then the octant.
/// Within 3 ulp of std::atan2 (tested; the rounding of the quotient a dominates); zero, tiny and
/// non-finite arguments go to std::atan2.
inline double fast_atan2(double y, double x) {
    const double ax = std::abs(x), ay = std::abs(y);
    const bool swap = ay > ax;
    const double num = swap ? ax : ay, den = swap ? ay : ax;
    if (!(den > 0.0) || !(den < 1e300) || num < 1e-300) return std::atan2(y, x);
    // Constants as hi + lo pairs (lo: the rounding error of hi) so that the reduction and the octant
    // shifts add no error of their own.
    constexpr double sqrt3 = 1.7320508075688772, sqrt3_lo = 1.0035084221806903e-16, tan_pi_12 = 0.2679491924311227;
    constexpr double pi = 3.141592653589793, pi_lo = 1.2246467991473532e-16;
    constexpr double pi_2 = 1.5707963267948966, pi_2_lo = 6.123233995736766e-17;
    constexpr double pi_6 = 0.5235987755982989, pi_6_lo = -5.360408832255455e-17;
    const bool big = num > tan_pi_12 * den;
    const double t = big ? ((sqrt3 * num - den) + sqrt3_lo * num) / (sqrt3 * den + num) : num / den;
    const double t2 = t * t, t4 = t2 * t2;
    // atan t = t (1 - t^2/3 + t^4/5 - ...), coefficient pairs grouped (Estrin) to shorten the chain.
    const double p0 = 1.0 - t2 * (1.0 / 3), p1 = 1.0 / 5 - t2 * (1.0 / 7), p2 = 1.0 / 9 - t2 * (1.0 / 11);
    const double p3 = 1.0 / 13 - t2 * (1.0 / 15), p4 = 1.0 / 17 - t2 * (1.0 / 19), p5 = 1.0 / 21 - t2 * (1.0 / 23);
    const double p6 = 1.0 / 25 - t2 * (1.0 / 27);
    const double t8 = t4 * t4;
    const double q0 = p0 + t4 * p1, q1 = p2 + t4 * p3, q2 = p4 + t4 * p5;
    const double poly = q0 + t8 * (q1 + t8 * (q2 + t8 * p6));
    // r = offset + t + t (poly - 1): the small correction is added last.
    const double tail = t * (poly - 1.0);
    double r = big ? pi_6 + (t + (tail + pi_6_lo)) : t + tail;
    if (swap) r = pi_2 - r + pi_2_lo;
    if (x < 0.0) r = pi - r + pi_lo;
    return std::copysign(r, y);
}

}  // namespace scarasim
