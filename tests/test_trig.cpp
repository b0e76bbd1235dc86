#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "scarasim/model/trig.hpp"
#include "test_support.hpp"

namespace scarasim {
namespace {

int64_t ulp_distance(double a, double b) {
    if (a == b) return 0;
    int64_t x, y;
    std::memcpy(&x, &a, sizeof x);
    std::memcpy(&y, &b, sizeof y);
    if ((x < 0) != (y < 0)) return std::numeric_limits<int64_t>::max();
    return x > y ? x - y : y - x;
}

TEST(Trig, SinCosWithinAnUlpOrTwoOfTheLibrary) {
    test::Sampler sampler(99);
    for (double range : {1.0, 4.0, 40.0, 9.9e4}) {
        const int64_t allowed = range <= 40.0 ? 1 : 2;  // reduction error grows with k
        for (int i = 0; i < 200000; ++i) {
            const double x = sampler.uniform(-range, range);
            const SinCos v = sin_cos(x);
            ASSERT_LE(ulp_distance(v.s, std::sin(x)), allowed) << "x = " << x;
            ASSERT_LE(ulp_distance(v.c, std::cos(x)), allowed) << "x = " << x;
        }
    }
}

TEST(Trig, UnitVectorsAreBitwiseEqualToTwoSinCosCalls) {
    test::Sampler sampler(23);
    for (int i = 0; i < 100000; ++i) {
        const double a = sampler.uniform(-60.0, 60.0), b = i % 100 == 0 ? -3e5 : sampler.uniform(-60.0, 60.0);
        const UnitVectors2 u = unit_vectors(a, b);
        const SinCos x = sin_cos(a), y = sin_cos(b);
        ASSERT_TRUE(u.a == Vec2(x.c, x.s) && u.b == Vec2(y.c, y.s)) << a << " " << b;
    }
    EXPECT_TRUE(std::isnan(unit_vectors(0.5, std::numeric_limits<double>::quiet_NaN()).b.x()));
}

TEST(Trig, QuadrantBoundariesAndFallback) {
    for (int k = -8; k <= 8; ++k) {
        const double x = k * kPi / 4.0;
        EXPECT_LE(ulp_distance(sin_cos(x).s, std::sin(x)), 1) << k;
        EXPECT_LE(ulp_distance(sin_cos(x).c, std::cos(x)), 1) << k;
        for (double dx : {-1e-12, 1e-12}) EXPECT_LE(ulp_distance(sin_cos(x + dx).s, std::sin(x + dx)), 1) << k;
    }
    EXPECT_EQ(sin_cos(1e7).s, std::sin(1e7));
    EXPECT_TRUE(std::isnan(sin_cos(std::numeric_limits<double>::quiet_NaN()).s));
    EXPECT_TRUE(std::isnan(sin_cos(std::numeric_limits<double>::infinity()).c));
}

TEST(Trig, FastAtan2WithinThreeUlpOfTheLibrary) {
    test::Sampler sampler(5);
    int64_t worst = 0;
    for (int i = 0; i < 1000000; ++i) {
        const double scale = i % 3 == 0 ? 1e3 : (i % 3 == 1 ? 1e-3 : 1.0);
        const double x = sampler.uniform(-1.0, 1.0) * scale, y = sampler.uniform(-1.0, 1.0);
        const int64_t u = ulp_distance(fast_atan2(y, x), std::atan2(y, x));
        worst = std::max(worst, u);
        ASSERT_LE(u, 3) << "y = " << y << " x = " << x;
    }
    EXPECT_GE(worst, 1);  // it is an approximation, and the check can see that
    for (double y : {0.0, -0.0, 1.0, -1.0})
        for (double x : {0.0, -0.0, 1.0, -1.0}) EXPECT_EQ(fast_atan2(y, x), std::atan2(y, x)) << y << " " << x;
    EXPECT_LE(ulp_distance(fast_atan2(1.0, std::sqrt(3.0)), std::atan2(1.0, std::sqrt(3.0))), 1);
    EXPECT_EQ(fast_atan2(1.0, 1.0), std::atan2(1.0, 1.0));
}

}  // namespace
}  // namespace scarasim
