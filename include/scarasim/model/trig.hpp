// Sine and cosine of one angle together (sin_cos) or of two as unit vectors (unit_vectors), and atan2,
// inline and branch-light, for the kinematics and dynamics kernels (glibc's sincos and atan2 are
// out-of-line calls of ~10 ns each).
// Accuracy against std::sin/cos (tested): within 1 ulp for |x| <= 40, 2 ulp for |x| < 1e5;
// larger or non-finite arguments fall back to std::sin/std::cos.
#pragma once

#include <cmath>

#include "scarasim/core/types.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace scarasim {

struct SinCos {
    double s;  ///< sin x
    double c;  ///< cos x
};

/// Minimax polynomials on |r| <= pi/4 (fitted by scripts/fit_trig_polynomials.py: Remez exchange in
/// 50 digits): sin r = r + r z S(z), cos r = 1 + z (-1/2 + z C(z)), z = r^2, with relative errors
/// 2^-58 and 2^-64.
namespace sin_cos_detail {
inline constexpr double s1 = -0x1.5555555555549p-3, s2 = 0x1.111111110f881p-7, s3 = -0x1.a01a019c126bfp-13,
                 s4 = 0x1.71de3578752d0p-19, s5 = -0x1.ae5e66d585d95p-26, s6 = 0x1.5d932f7839ebep-33;
inline constexpr double c1 = 0x1.555555555554bp-5, c2 = -0x1.6c16c16c14f91p-10, c3 = 0x1.a01a019c844f4p-16,
                 c4 = -0x1.27e4f7eac4b49p-22, c5 = 0x1.1ee9d7b4df119p-29, c6 = -0x1.8fa49a06094c6p-37;
inline constexpr double two_over_pi = 0.6366197723675814;
// pi/2 in three parts, the first two with 33 significant bits so that k * part is exact.
inline constexpr double pio2_hi = 1.5707963267341256;      // 0x1.921fb544p+0
inline constexpr double pio2_mid = 6.077100506303966e-11;  // 0x1.0b4611a6p-34
inline constexpr double pio2_lo = 2.0222662487959506e-21;
inline constexpr double round_magic = 6755399441055744.0;  // 1.5 * 2^52: adding it rounds to an integer
inline constexpr double one = 1.0, minus_half = -0.5, minus_zero = -0.0, limit = 1.0e5;
#if defined(__SSE2__)
/// The constant c in both lanes, read from memory: GCC builds a constant _mm_set1_pd by a load and a
/// shuffle each time, while this (not const, so not folded) is an operand of mulpd or addpd itself.
template <const double& c>
struct Lanes {
    static inline __m128d value = {c, c};
};
template <const double& c>
inline __m128d lanes() {
    return Lanes<c>::value;
}
#endif
}  // namespace sin_cos_detail

/// sin and cos by Cody–Waite reduction x = k pi/2 + r, the polynomials above in Estrin's scheme (pairs
/// of terms first: a shorter dependency chain than Horner's), and the quadrant k mod 4.
inline SinCos sin_cos(double x) {
    using namespace sin_cos_detail;
    if (!(std::abs(x) < limit)) return {std::sin(x), std::cos(x)};
    const double k = (x * two_over_pi + round_magic) - round_magic;
    const double r = ((x - k * pio2_hi) - k * pio2_mid) - k * pio2_lo;
    const double z = r * r, z2 = z * z, z4 = z2 * z2;
    const double sp = ((s1 + z * s2) + z2 * (s3 + z * s4)) + z4 * (s5 + z * s6);
    const double cp = ((c1 + z * c2) + z2 * (c3 + z * c4)) + z4 * (c5 + z * c6);
    const double s = r + (r * z) * sp;
    const double c = 1.0 + z * (-0.5 + z * cp);
    switch (static_cast<long>(k) & 3) {
        case 0: return {s, c};
        case 1: return {c, -s};
        case 2: return {-s, -c};
        default: return {-c, s};
    }
}

#if defined(__SSE2__)
namespace sin_cos_detail {
/// True when both lanes of x are below 1e5 in magnitude (NaN is not).
inline bool in_range(__m128d x) {
    return _mm_movemask_pd(_mm_cmplt_pd(_mm_andnot_pd(lanes<minus_zero>(), x), lanes<limit>())) == 3;
}

/// sin and cos of both lanes of x (each in_range): sin_cos's computation, lane by lane.
inline void sin_cos_lanes(__m128d x, __m128d& sin_x, __m128d& cos_x) {
    const auto add = [](__m128d u, __m128d v) { return _mm_add_pd(u, v); };
    const auto mul = [](__m128d u, __m128d v) { return _mm_mul_pd(u, v); };
    const __m128d shifted = add(mul(x, lanes<two_over_pi>()), lanes<round_magic>());  // k in its low bits
    const __m128d k = _mm_sub_pd(shifted, lanes<round_magic>());
    __m128d r = _mm_sub_pd(x, mul(k, lanes<pio2_hi>()));
    r = _mm_sub_pd(r, mul(k, lanes<pio2_mid>()));
    r = _mm_sub_pd(r, mul(k, lanes<pio2_lo>()));
    const __m128d z = mul(r, r), z2 = mul(z, z), z4 = mul(z2, z2);
    const __m128d sp = add(add(add(lanes<s1>(), mul(z, lanes<s2>())), mul(z2, add(lanes<s3>(), mul(z, lanes<s4>())))),
                           mul(z4, add(lanes<s5>(), mul(z, lanes<s6>()))));
    const __m128d cp = add(add(add(lanes<c1>(), mul(z, lanes<c2>())), mul(z2, add(lanes<c3>(), mul(z, lanes<c4>())))),
                           mul(z4, add(lanes<c5>(), mul(z, lanes<c6>()))));
    const __m128d s = add(r, mul(mul(r, z), sp));
    const __m128d c = add(lanes<one>(), mul(z, add(lanes<minus_half>(), mul(z, cp))));
    // Quadrant k mod 4 per lane as 64-bit masks: odd quadrants swap, 2 and 3 negate sin, 1 and 2 cos.
    const __m128i q = _mm_shuffle_epi32(_mm_castpd_si128(shifted), _MM_SHUFFLE(2, 2, 0, 0));
    const __m128i one_bit = _mm_set1_epi32(1), two_bit = _mm_set1_epi32(2);
    const __m128d swap = _mm_castsi128_pd(_mm_cmpeq_epi32(_mm_and_si128(q, one_bit), one_bit));
    const __m128d neg_s = _mm_castsi128_pd(_mm_cmpeq_epi32(_mm_and_si128(q, two_bit), two_bit));
    const __m128d neg_c =
        _mm_castsi128_pd(_mm_cmpeq_epi32(_mm_and_si128(_mm_add_epi32(q, one_bit), two_bit), two_bit));
    const __m128d sign = lanes<minus_zero>();
    sin_x = _mm_xor_pd(_mm_or_pd(_mm_andnot_pd(swap, s), _mm_and_pd(swap, c)), _mm_and_pd(neg_s, sign));
    cos_x = _mm_xor_pd(_mm_or_pd(_mm_andnot_pd(swap, c), _mm_and_pd(swap, s)), _mm_and_pd(neg_c, sign));
}
}  // namespace sin_cos_detail
#endif

/// The unit vectors (cos a, sin a) and (cos b, sin b), e.g. the directions of the two links: sin_cos of
/// both angles at once, on both SSE2 lanes where the target has them (every x86-64), else one after the
/// other. Bitwise equal to two sin_cos calls.
struct UnitVectors2 {
    Vec2 a, b;
};

inline UnitVectors2 unit_vectors(double a, double b) {
#if defined(__SSE2__)
    const __m128d x = _mm_set_pd(b, a);
    if (sin_cos_detail::in_range(x)) {
        __m128d s, c;
        sin_cos_detail::sin_cos_lanes(x, s, c);
        UnitVectors2 u;
        _mm_storeu_pd(u.a.data(), _mm_unpacklo_pd(c, s));
        _mm_storeu_pd(u.b.data(), _mm_unpackhi_pd(c, s));
        return u;
    }
#endif
    const SinCos sa = sin_cos(a), sb = sin_cos(b);
    return {Vec2(sa.c, sa.s), Vec2(sb.c, sb.s)};
}

/// atan2(y, x) in (-pi, pi]: a = min(|x|, |y|) / max(|x|, |y|) in [0, 1]; for a > tan(pi/12) the
/// identity atan a = pi/6 + atan((sqrt3 a - 1) / (sqrt3 + a)) brings the argument to
/// |t| <= tan(pi/12) = 0.268, where a minimax polynomial of degree 19 takes over; then the octant.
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
    const double top = big ? (sqrt3 * num - den) + sqrt3_lo * num : num, bottom = big ? sqrt3 * den + num : den;
    const double t = top / bottom;  // one division, whichever branch of the identity
    // atan t = t + t z A(z), z = t^2: the minimax A of scripts/fit_trig_polynomials.py (relative error
    // 2^-62), in Estrin's scheme; the small correction is added last.
    constexpr double a1 = -0x1.555555555554dp-2, a2 = 0x1.99999999976a4p-3, a3 = -0x1.24924922eae2ep-3,
                     a4 = 0x1.c71c708c828d5p-4, a5 = -0x1.745cd5070f2bcp-4, a6 = 0x1.3b0b3d5bed2f5p-4,
                     a7 = -0x1.1065f1291b8abp-4, a8 = 0x1.d15ec2e16cd50p-5, a9 = -0x1.3ae9ba5cb5feep-5;
    const double z = t * t, z2 = z * z, z4 = z2 * z2, z8 = z4 * z4;
    const double poly = ((a1 + z * a2) + z2 * (a3 + z * a4)) + z4 * ((a5 + z * a6) + z2 * (a7 + z * a8)) + z8 * a9;
    const double tail = (t * z) * poly;
    double r = big ? pi_6 + (t + (tail + pi_6_lo)) : t + tail;
    if (swap) r = pi_2 - r + pi_2_lo;
    if (x < 0.0) r = pi - r + pi_lo;
    return std::copysign(r, y);
}

}  // namespace scarasim
