#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "scarasim/motion/time_scaling.hpp"

namespace scarasim {
namespace {

// Checks s(0) = 0, s(T) = D, that sd and sdd are the derivatives of s and sd (central differences),
// and returns the peaks of |sd|, |sdd| and of the numerical jerk.
struct Peaks {
    double v = 0, a = 0, j = 0;
};

Peaks check_profile(const TimeScaling& p, double v0 = 0.0, double v1 = 0.0) {
    const double t_end = p.duration(), d = p.distance();
    EXPECT_EQ(p.at(0.0).s, 0.0);
    EXPECT_DOUBLE_EQ(p.at(t_end).s, d);
    EXPECT_NEAR(p.at(0.0).sd, v0, 1e-12);
    EXPECT_NEAR(p.at(t_end).sd, v1, 1e-12);
    Peaks peaks;
    const int n = 4000;
    const double h = t_end * 1e-6;
    for (int i = 1; i < n; ++i) {
        const double t = t_end * i / n;
        const ScalarState x = p.at(t), lo = p.at(t - h), hi = p.at(t + h);
        EXPECT_NEAR((hi.s - lo.s) / (2 * h), x.sd, 1e-5 * (1.0 + std::abs(x.sd))) << "t = " << t;
        // sdd may jump at phase boundaries: compare only where it is continuous around t.
        if (std::abs(hi.sdd - lo.sdd) < 1e-3 * (1.0 + std::abs(x.sdd))) {
            EXPECT_NEAR((hi.sd - lo.sd) / (2 * h), x.sdd, 1e-4 * (1.0 + std::abs(x.sdd))) << "t = " << t;
        }
        if (v0 == 0.0 && v1 == 0.0) {  // rest to rest: monotonic, no overshoot
            EXPECT_GE(x.s, -1e-12);
            EXPECT_LE(x.s, d + 1e-12);
            EXPECT_GE(x.sd, -1e-12);
        }
        peaks.v = std::max(peaks.v, std::abs(x.sd));
        peaks.a = std::max(peaks.a, std::abs(x.sdd));
        peaks.j = std::max(peaks.j, std::abs(hi.sdd - lo.sdd) / (2 * h));
    }
    return peaks;
}

TEST(TimeScaling, CubicRestToRestAndWithEndVelocities) {
    const Peaks p = check_profile(CubicProfile(2.0, 1.5));
    EXPECT_NEAR(p.v, 1.5 * 2.0 / 1.5, 1e-6);  // peak 3 D / (2 T) at mid-time
    check_profile(CubicProfile(1.0, 2.0, 0.3, -0.1), 0.3, -0.1);
    EXPECT_NEAR(CubicProfile(1.0, 2.0).at(1.0).s, 0.5, 1e-15);
}

TEST(TimeScaling, QuinticHasZeroEndAccelerationAndKnownPeaks) {
    const QuinticProfile q(1.0, 1.0);
    const Peaks p = check_profile(q);
    EXPECT_NEAR(p.v, 1.875, 1e-6);
    EXPECT_NEAR(p.a, 10.0 / std::sqrt(3.0), 1e-3);
    EXPECT_NEAR(q.at(0.0).sdd, 0.0, 1e-12);
    EXPECT_NEAR(q.at(1.0).sdd, 0.0, 1e-12);
    EXPECT_NEAR(q.at(1e-9).sdd, 0.0, 1e-6);
    const QuinticProfile g(0.8, 1.3, 0.2, 0.1, 0.5, -0.4);
    check_profile(g, 0.2, 0.1);
    EXPECT_NEAR(g.at(1e-12).sdd, 0.5, 1e-9);
    EXPECT_NEAR(g.at(1.3 - 1e-12).sdd, -0.4, 1e-9);
}

TEST(TimeScaling, TrapezoidFromLimitsIsFastestAndRespectsThem) {
    const TrapezoidProfile t = TrapezoidProfile::from_limits(1.0, 0.5, 2.0);
    // By hand: ta = 0.25 s, cruise (1 - 0.125) / 0.5 = 1.75 s, T = 2.25 s.
    EXPECT_NEAR(t.duration(), 2.25, 1e-15);
    const Peaks p = check_profile(t);
    EXPECT_LE(p.v, 0.5 * (1 + 1e-12));
    EXPECT_LE(p.a, 2.0 * (1 + 1e-12));
    EXPECT_NEAR(p.v, 0.5, 1e-12);
}

TEST(TimeScaling, TrapezoidFallsBackToTriangle) {
    const TrapezoidProfile t = TrapezoidProfile::from_limits(0.1, 1.0, 2.0);
    EXPECT_NEAR(t.peak_velocity(), std::sqrt(0.1 * 2.0), 1e-15);
    EXPECT_NEAR(t.duration(), 2.0 * std::sqrt(0.1 / 2.0), 1e-15);
    const Peaks p = check_profile(t);
    EXPECT_LT(p.v, 1.0);
    EXPECT_LE(p.a, 2.0 * (1 + 1e-12));
}

TEST(TimeScaling, TrapezoidFromDuration) {
    const TrapezoidProfile t = TrapezoidProfile::from_duration(0.6, 1.2);
    EXPECT_DOUBLE_EQ(t.duration(), 1.2);
    EXPECT_NEAR(t.peak_velocity(), 1.5 * 0.6 / 1.2, 1e-15);
    check_profile(t);
}

TEST(TimeScaling, SCurveRespectsJerkAccelerationAndVelocity) {
    struct Case {
        double d, v, a, j;
        bool reaches_v, reaches_a;
    };
    const Case cases[] = {
        {1.0, 0.5, 2.0, 20.0, true, true},     // all seven phases
        {1.0, 0.5, 2.0, 5.0, true, false},     // v reached before a: no constant-acceleration phase
        {0.05, 0.5, 2.0, 20.0, false, true},   // short: no cruise
        {0.002, 0.5, 2.0, 20.0, false, false}, // very short: jerk phases only
    };
    for (const Case& c : cases) {
        SCOPED_TRACE("D = " + std::to_string(c.d) + " j = " + std::to_string(c.j));
        const SCurveProfile s(c.d, c.v, c.a, c.j);
        const Peaks p = check_profile(s);
        EXPECT_LE(p.v, c.v * (1 + 1e-9));
        EXPECT_LE(p.a, c.a * (1 + 1e-9));
        EXPECT_LE(p.j, c.j * (1 + 1e-3));
        if (c.reaches_v) EXPECT_NEAR(p.v, c.v, 1e-9); else EXPECT_LT(p.v, c.v * 0.999);
        if (c.reaches_a) EXPECT_NEAR(p.a, c.a, 1e-9); else EXPECT_LT(p.a, c.a * 0.999);
        EXPECT_NEAR(s.at(0.0).sdd, 0.0, 1e-15);
        EXPECT_NEAR(s.at(s.duration()).sdd, 0.0, 1e-15);
        // Continuity of the acceleration (the S-curve's promise): no jumps between fine samples.
        for (int i = 1; i <= 2000; ++i) {
            const double t0 = s.duration() * (i - 1) / 2000, t1 = s.duration() * i / 2000;
            ASSERT_LE(std::abs(s.at(t1).sdd - s.at(t0).sdd), c.j * (t1 - t0) * (1 + 1e-6) + 1e-12);
        }
    }
    // All phases present: T = 2 ta + tv with ta = a/j + v/a, tv = (D - v ta) / v.
    const SCurveProfile full(1.0, 0.5, 2.0, 20.0);
    const double ta = 2.0 / 20.0 + 0.5 / 2.0;
    EXPECT_NEAR(full.duration(), 2.0 * ta + (1.0 - 0.5 * ta) / 0.5, 1e-12);
}

TEST(TimeScaling, ZeroLengthMovesAreValid) {
    for (const TimeScaling& p : {TimeScaling(CubicProfile(0.0, 0.0)), TimeScaling(QuinticProfile(0.0, 1.0)),
                                 TimeScaling(TrapezoidProfile::from_limits(0.0, 1.0, 1.0)),
                                 TimeScaling(SCurveProfile(0.0, 1.0, 1.0, 1.0)), TimeScaling(HoldProfile(0.5))}) {
        for (double t : {0.0, 0.25, 1.0}) {
            const ScalarState x = p.at(t);
            EXPECT_EQ(x.s, 0.0);
            EXPECT_TRUE(std::isfinite(x.sd) && std::isfinite(x.sdd));
        }
    }
    EXPECT_EQ(TrapezoidProfile::from_limits(0.0, 1.0, 1.0).duration(), 0.0);
    EXPECT_THROW(CubicProfile(1.0, 0.0), std::invalid_argument);
    EXPECT_THROW(TrapezoidProfile::from_limits(1.0, 0.0, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace scarasim
