// Extrema, excursions and integrals of quantities of a planned motion over continuous time, not over
// output samples: the one mechanism behind every verdict and figure of a plan (plan_check) and the
// between-grid check of the time-optimal profile.
//
// The motion is given as a function of time that is smooth between known breakpoints (the phases of a
// time scaling, the joints between path pieces). Each smooth piece is sampled on a grid that is
// refined until no joint moves more than `max_joint_step` between neighbours; every local maximum of
// the grid values is then refined by Brent's method inside its bracket, and every crossing of a level
// by bisection. So a quantity's maximum is found to ~1e-10 of its value whatever the output rate.
#pragma once

#include <functional>
#include <optional>
#include <vector>

#include "scarasim/core/types.hpp"

namespace scarasim {

/// What the limits of a plan are checked on, at one instant.
struct MotionState {
    double t = 0.0;                                                 ///< [s]
    Vec2 q = Vec2::Zero(), qd = Vec2::Zero(), qdd = Vec2::Zero();  ///< [rad], [rad/s], [rad/s^2]
    Vec2 tau = Vec2::Zero();  ///< inverse-dynamics torque [N m] (NaN where not solvable)
    Vec2 tip = Vec2::Zero();  ///< the tip point the motion asks for [m] (the path point; FK(q) for joint moves)
    /// With drives (else zero): motor speed w_m = N qd [rad/s] and motor torque tau_m [N m] (motor_torques).
    Vec2 w_m = Vec2::Zero(), tau_m = Vec2::Zero();
    /// q solves the asked tip point geometrically (false: beyond reach or inside the inner hole; q is
    /// then the nearest pose, and qd, qdd, tau mean nothing).
    bool solvable = true;
};

using MotionAt = std::function<MotionState(double t)>;
/// A scalar quantity of a state; NaN where it is not defined (it is then left out).
using Quantity = std::function<double(const MotionState&)>;

struct ScanOptions {
    int min_intervals = 64;             ///< grid intervals over the whole span at least (spread by time)
    double max_joint_step = 4.3633e-3;  ///< [rad] (0.25 deg): refine the grid until no joint moves more
    long max_points = 2000000;          ///< the grid stops refining beyond this many points
};

/// A quantity's largest value and where it is.
struct Extremum {
    double value = -std::numeric_limits<double>::infinity();
    double t = 0.0;  ///< [s]
    bool found() const { return value > -std::numeric_limits<double>::infinity(); }
};

/// Where a quantity is above a level: from its first to its last crossing, and its worst point.
struct Excursion {
    double first = 0.0, last = 0.0;  ///< [s]
    Extremum worst;
};

class ContinuousScan {
public:
    /// `breakpoints`: increasing times t_0 < ... < t_m [s]; the motion is smooth on each [t_i, t_i+1].
    ContinuousScan(MotionAt motion, std::vector<double> breakpoints, const ScanOptions& options = {});

    /// The largest value of `f` over the span (not found when f is NaN everywhere).
    Extremum maximum(const Quantity& f) const;
    /// The smallest value (as an Extremum of the value itself).
    Extremum minimum(const Quantity& f) const;
    /// Where f > level: each excursion over it, in time order (none: f stays at or below it).
    std::vector<Excursion> above(const Quantity& f, double level) const;
    /// The integral of f over the span, f taken as 0 where it is NaN (3-point Gauss–Legendre on each
    /// grid interval: exact for polynomials of degree 5, so to ~1e-10 on this grid).
    double integral(const Quantity& f) const;

    /// The integral of |g| over the span, split where g changes sign (so its kinks are integrated exactly).
    double integral_of_magnitude(const Quantity& g) const;

    /// Adds to the grid the instants where any of `crossings` changes sign between two grid points (by
    /// bisection): where a quantity has a corner there — e.g. a motor torque over its piecewise linear
    /// torque-speed curve, where the motor speed passes a corner of the curve — its value at the corner is
    /// then a grid value, seen by maximum() and above() however narrow the peak.
    void add_crossings(const std::vector<Quantity>& crossings);

    /// The states of the grid, in time order (pieces one after the other; a piece starts and ends one
    /// ulp inside its breakpoints, so each has its own one-sided state there).
    const std::vector<MotionState>& grid() const { return states_; }

private:
    struct Piece {
        size_t begin, end;  ///< [begin, end) into states_
    };
    void candidates(const std::vector<double>& values, double above,
                    std::vector<std::pair<size_t, size_t>>& brackets) const;
    double refine_maximum(const Quantity& f, double a, double b, double fa_hint, double& t_best) const;
    double crossing(const Quantity& f, double level, double below, double over) const;
    void gauss_points() const;

    MotionAt motion_;
    std::vector<MotionState> states_;
    std::vector<Piece> pieces_;
    mutable std::vector<MotionState> gauss_;  ///< 3 per grid interval, made on the first integral
};

}  // namespace scarasim
