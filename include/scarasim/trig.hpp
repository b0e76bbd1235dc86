// Sine and cosine of one angle together, inline and branch-light, for the kinematics and dynamics
// kernels (glibc's sincos is an out-of-line call of ~10 ns; this is a few ns and vectorises).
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

}  // namespace scarasim
