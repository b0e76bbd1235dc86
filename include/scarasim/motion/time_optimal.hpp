// Time-optimal time scaling along a fixed path: the fastest s(t) under joint torque, velocity and
// acceleration limits with the full dynamics and the exact friction, by reachability analysis (TOPP-RA:
// Pham & Pham, "A New Approach to Time-Optimal Path Parameterization Based on Reachability Analysis",
// IEEE T-RO 2018), implemented here from the paper's method with friction treated exactly.
//
// On a grid s_0 .. s_N of the path, with x = sd^2 and u = sdd constant on each interval
// (x_{i+1} = x_i + 2 (s_{i+1} - s_i) u_i), the limits at a grid point are
//   tau = a(s) u + b(s) x + c(s) + f(q'(s) sqrt(x)),  a = M q',  b = M q'' + b(q, q'),  c = g(q),
//   f(qd) = F_v qd + F_c tanh(qd / eps) (the model's friction_torque),  |tau_j| <= tau_max_j,
//   |q'_j| sqrt(x) <= vmax_j,  |q'_j u + q''_j x| <= amax_j,
// with q' = dq/ds, q'' = d2q/ds2. Each interval holds them at both of its ends with its one u; for a
// fixed x the admissible u is an exact interval.
// With robot.drives the motors' limits too (model/drive.hpp): |tau_m| <= T(N |qd|), the torque-speed
// curve, with tau_m = J_m N qdd + b_m N qd + c_m tanh(qd / eps) + e tau, e = 1 / (N eta) where the motor
// drives the load and eta / N where the load drives back (the rows of both pieces, src/motion/time_optimal.cpp
// torque_forms), and |N qd| <= max_speed as a velocity limit; T piecewise linear in the motor speed is taken
// piece by piece. A backward pass computes the controllable sets K_i
// (the x from which the end can still be reached), a forward pass takes the largest admissible u at
// each point; the limits are then checked between grid points and, where one is exceeded there, that
// limit alone is tightened on that interval.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "scarasim/core/enum_names.hpp"
#include "scarasim/core/error.hpp"
#include "scarasim/model/robot_model.hpp"
#include "scarasim/motion/scalar_state.hpp"

namespace scarasim {

/// A point of a joint-space path q(s) with its derivatives by the path coordinate s.
struct JointPathPoint {
    Vec2 q;    ///< [rad]
    Vec2 dq;   ///< dq/ds [rad / path unit]
    Vec2 ddq;  ///< d2q/ds2 [rad / path unit^2]
};
using JointPath = std::function<JointPathPoint(double s)>;

struct TimeOptimalOptions {
    int grid = 1000;       ///< intervals of the path grid
    double v0 = 0.0;       ///< path speed at the start [path unit / s]
    double v1 = 0.0;       ///< path speed at the end
    /// Path positions where q'' may jump (the joints between path pieces); grid points are placed
    /// there, and the path is evaluated on both sides of them.
    std::vector<double> breakpoints;
    /// The grid itself when given [path unit]: increasing from 0 to the length (`grid` is then not used),
    /// e.g. one uniform grid per segment of a path blended from several. A breakpoint moves the grid
    /// point nearest to it onto it.
    std::vector<double> grid_points;
    /// Path speeds prescribed at inner points of the path: {s [path unit], speed [path unit / s]}; the
    /// grid point nearest to each s is moved onto it.
    std::vector<std::pair<double, double>> speeds;
    /// How messages name a path position (default "s = 0.123"): a path blended from several segments
    /// names it along the segment.
    std::function<std::string(double s)> describe_position;
    /// And a path speed there (default "0.5").
    std::function<std::string(double s, double speed)> describe_speed;
};

/// What a time-optimal profile cannot do (exit 1), and where along the path [path unit] (NaN: not at
/// one place).
class TimeOptimalFailure : public TaskFailure {
public:
    TimeOptimalFailure(std::string message, double s) : TaskFailure(std::move(message)), s_(s) {}
    double s() const { return s_; }

private:
    double s_;
};

/// The limits a time-optimal profile is held to: the joints' (robot.max_torque, max_velocity,
/// max_acceleration) and, with robot.drives, the motors' (the torque-speed curve, max_speed).
enum class LimitKind { none, torque, velocity, acceleration, motor_torque, motor_speed };
inline constexpr NameTable<LimitKind, 6> kLimitKindNames{{{LimitKind::none, "none"},
                                                         {LimitKind::torque, "torque"},
                                                         {LimitKind::velocity, "velocity"},
                                                         {LimitKind::acceleration, "acceleration"},
                                                         {LimitKind::motor_torque, "motor_torque"},
                                                         {LimitKind::motor_speed, "motor_speed"}}};
inline const char* to_string(LimitKind kind) { return name_in(kLimitKindNames, kind); }

/// A limit of one joint (joint -1 with LimitKind::none: no limit is near).
struct BindingLimit {
    LimitKind kind = LimitKind::none;
    int joint = -1;  ///< 0 or 1
};

/// One grid point of the phase plane (path speed against path position) with its limit curves.
struct PhasePoint {
    double s;                ///< [path unit]
    double sd;               ///< time-optimal path speed [path unit / s]
    double sd_velocity;      ///< the joint- and motor-speed limit curve (inf where none)
    double sd_dynamic;       ///< the largest speed at which torque (joint, motor) and acceleration limits leave some u
    double sd_controllable;  ///< the largest speed from which the end can still be reached
    BindingLimit binding;    ///< the limit closest to active there
};

class TimeOptimalProfile {
public:
    /// Throws TimeOptimalFailure when no motion along the path satisfies the limits (e.g. the torque
    /// limits cannot hold the arm against gravity, or the asked speeds cannot be reached or left), and
    /// std::invalid_argument for a robot without limits.
    TimeOptimalProfile(const RobotModel& model, const JointPath& path, double length,
                       const TimeOptimalOptions& options = {});

    double duration() const { return t_.back(); }
    double distance() const { return s_.back(); }
    ScalarState at(double t) const;
    /// The grid times: u = sdd is constant between them.
    const std::vector<double>& breakpoints() const { return t_; }
    const std::vector<PhasePoint>& phase() const { return phase_; }
    /// The grid positions [path unit].
    const std::vector<double>& grid() const { return s_; }
    /// The most any limit was tightened on an interval so that it holds between grid points too
    /// (1 = not at all; e.g. 0.99999 where one limit was lowered by 1e-5 on some interval).
    double limit_scale() const { return scale_; }
    /// Solve passes (each a backward and a forward pass) it took until every limit held between grid
    /// points.
    int passes() const { return passes_; }

    /// The part between the grid points nearest to s_begin and s_end as a profile of its own, along the
    /// path coordinate s' = (s - s_begin) scale from time 0 (one segment of a path blended from several).
    TimeOptimalProfile part(double s_begin, double s_end, double scale = 1.0) const;

private:
    TimeOptimalProfile() = default;
    std::vector<double> s_, x_, u_, t_;
    std::vector<PhasePoint> phase_;
    double scale_ = 1.0;
    int passes_ = 0;
};

}  // namespace scarasim
