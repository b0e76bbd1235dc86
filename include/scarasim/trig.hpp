// Sine and cosine of one angle together, and atan2, inline and branch-light, for the kinematics and
// dynamics kernels (glibc's sincos and atan2 are out-of-line calls of ~10 ns each).
// Accuracy against std::sin/cos (tested): within 1 ulp for |x| <= 40, 2 ulp for |x| < 1e5;
// larger or non-finite arguments fall back to std::sin/std::cos.
#pragma once

#include <cmath>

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
    const double r2 = r * r;
    // 1/n! for the odd (sin) and even (cos) terms.
    const double s = r + r * r2 * (-1.0 / 6 + r2 * (1.0 / 120 + r2 * (-1.0 / 5040 + r2 * (1.0 / 362880 +
                     r2 * (-1.0 / 39916800 + r2 * (1.0 / 6227020800 + r2 * (-1.0 / 1307674368000 +
                     r2 * (1.0 / 355687428096000))))))));
    const double c = 1.0 + r2 * (-0.5 + r2 * (1.0 / 24 + r2 * (-1.0 / 720 + r2 * (1.0 / 40320 +
                     r2 * (-1.0 / 3628800 + r2 * (1.0 / 479001600 + r2 * (-1.0 / 87178291200 +
                     r2 * (1.0 / 20922789888000 + r2 * (-1.0 / 6402373705728000)))))))));
    switch (static_cast<long>(k) & 3) {
        case 0: return {s, c};
        case 1: return {c, -s};
        case 2: return {-s, -c};
        default: return {-c, s};
    }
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
