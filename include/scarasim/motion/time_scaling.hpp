// Time scalings s(t) of a scalar path coordinate from s = 0 to s = distance: what a motion segment runs
// along (the path length of a Cartesian move [m], or the fraction 0..1 of a joint move).
// Every profile is exact at both ends: at(0) and at(duration()) return the boundary values.
#pragma once

#include <variant>
#include <vector>

#include "scarasim/motion/scalar_state.hpp"
#include "scarasim/motion/time_optimal.hpp"

namespace scarasim {

/// s(t) = c0 + c1 t + c2 t^2 + c3 t^3 with s(0) = 0, s(T) = D, sd(0) = v0, sd(T) = v1.
class CubicProfile {
public:
    CubicProfile(double distance, double duration, double v0 = 0.0, double v1 = 0.0);
    double duration() const { return duration_; }
    double distance() const { return distance_; }
    ScalarState at(double t) const;
    std::vector<double> breakpoints() const { return {0.0, duration_}; }

private:
    double distance_, duration_, v0_, v1_, c2_ = 0.0, c3_ = 0.0;
};

/// Quintic s(t) with s, sd, sdd given at both ends: s(0) = 0, s(T) = D, sd = v0, v1, sdd = a0, a1.
class QuinticProfile {
public:
    QuinticProfile(double distance, double duration, double v0 = 0.0, double v1 = 0.0, double a0 = 0.0,
                   double a1 = 0.0);
    double duration() const { return duration_; }
    double distance() const { return distance_; }
    ScalarState at(double t) const;
    std::vector<double> breakpoints() const { return {0.0, duration_}; }

private:
    double distance_, duration_, end_v_, end_a_;
    double c_[6] = {0, 0, 0, 0, 0, 0};
};

/// Trapezoidal velocity (linear segment with parabolic blends, LSPB), rest to rest:
/// accelerate at a for ta, cruise at v, decelerate at a for ta; T = D / v + v / a.
/// Falls back to a triangle (v = sqrt(D a), T = 2 sqrt(D / a)) when vmax is not reached.
class TrapezoidProfile {
public:
    /// The fastest profile under |sd| <= vmax, |sdd| <= amax.
    static TrapezoidProfile from_limits(double distance, double vmax, double amax);
    /// The profile of a given duration that accelerates for a third of it (v = 1.5 D / T).
    static TrapezoidProfile from_duration(double distance, double duration);

    double duration() const { return 2.0 * ta_ + tc_; }
    double distance() const { return distance_; }
    double peak_velocity() const { return v_; }       ///< [path unit / s]
    double acceleration() const { return a_; }        ///< [path unit / s^2]
    ScalarState at(double t) const;
    std::vector<double> breakpoints() const;

private:
    TrapezoidProfile(double distance, double v, double a, double ta, double tc);
    double distance_, v_, a_, ta_, tc_;
};

/// Jerk-limited S-curve, 7 phases (jerk +j, 0, -j, cruise, -j, 0, +j), rest to rest, the fastest under
/// |sd| <= vmax, |sdd| <= amax, |sddd| <= jmax. Degenerate cases: amax not reached (no constant-
/// acceleration phases), vmax not reached (no cruise), zero distance (zero duration).
class SCurveProfile {
public:
    SCurveProfile(double distance, double vmax, double amax, double jmax);
    double duration() const { return duration_; }
    double distance() const { return distance_; }
    double peak_velocity() const { return v_; }       ///< [path unit / s]
    double peak_acceleration() const { return a_; }   ///< [path unit / s^2]
    double jerk() const { return j_; }                ///< [path unit / s^3]
    ScalarState at(double t) const;
    std::vector<double> breakpoints() const;

private:
    ScalarState accelerate(double t) const;  ///< the first half, t in [0, duration / 2]
    double distance_, v_, a_, j_, tj_, ta_, tv_, duration_;
};

/// Rest for a given time at s = 0 (a dwell, or a zero-length move).
class HoldProfile {
public:
    explicit HoldProfile(double duration) : duration_(duration) {}
    double duration() const { return duration_; }
    double distance() const { return 0.0; }
    ScalarState at(double) const { return {}; }
    std::vector<double> breakpoints() const { return {0.0, duration_}; }

private:
    double duration_;
};

/// Any of the profiles above.
class TimeScaling {
public:
    using Variant = std::variant<HoldProfile, CubicProfile, QuinticProfile, TrapezoidProfile, SCurveProfile,
                                 TimeOptimalProfile>;
    TimeScaling() : profile_(HoldProfile(0.0)) {}
    template <typename Profile>
    TimeScaling(Profile profile) : profile_(std::move(profile)) {}  // NOLINT: implicit on purpose

    double duration() const;
    double distance() const;
    /// Clamped to [0, duration]: before the start it rests at 0, after the end at distance.
    ScalarState at(double t) const;
    /// The times, from 0 to duration() in increasing order, between which s(t) is one polynomial: its
    /// derivatives may jump only there (the phases of a trapezoid or S-curve, the grid of a
    /// time-optimal profile).
    std::vector<double> breakpoints() const;
    /// The first time at which s(t) reaches `s` [s] (s(t) is non-decreasing from rest to rest);
    /// clamped to [0, duration].
    double time_at(double s) const;
    const Variant& profile() const { return profile_; }

private:
    Variant profile_;
};

}  // namespace scarasim
