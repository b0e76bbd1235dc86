// Forward, inverse and differential kinematics of the planar two-link arm.
// Angles [rad], lengths [m]. q = (theta1, theta2): theta1 from the base x axis, theta2 relative to link 1.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "scarasim/core/enum_names.hpp"
#include "scarasim/model/robot_model.hpp"

namespace scarasim {

struct ArmPose {
    Vec2 elbow;  ///< end of link 1: L1 (cos q1, sin q1) [m]
    Vec2 tip;    ///< elbow + L2 (cos(q1+q2), sin(q1+q2)) [m]
};

/// Closed form: x = L1 cos q1 + L2 cos(q1+q2), y = L1 sin q1 + L2 sin(q1+q2) (elbow likewise).
ArmPose forward_kinematics(const RobotModel& model, const Vec2& q);
/// The tip of `forward_kinematics` alone [m].
Vec2 tip_position(const RobotModel& model, const Vec2& q);

/// Denavit–Hartenberg transform of one row (a, alpha, d, theta):
/// Rz(theta) Tz(d) Tx(a) Rx(alpha).
Mat4 dh_transform(double a, double alpha, double d, double theta);
/// Base-to-tip transform as the product of the DH rows (a_i = L_i, alpha_i = 0, d_i = 0, theta_i = q_i).
Mat4 forward_kinematics_dh(const RobotModel& model, const Vec2& q);

enum class Elbow { righty, lefty };  ///< righty: theta2 >= 0; lefty: theta2 <= 0
inline constexpr NameTable<Elbow, 2> kElbowNames{{{Elbow::righty, "righty"}, {Elbow::lefty, "lefty"}}};
inline const char* to_string(Elbow elbow) { return name_in(kElbowNames, elbow); }
inline Elbow other(Elbow elbow) { return elbow == Elbow::righty ? Elbow::lefty : Elbow::righty; }

enum class IkStatus {
    ok,
    beyond_reach,         ///< |p| > L1 + L2
    inside_inner_hole,    ///< |p| < |L1 - L2|
    outside_joint_limit,  ///< geometrically solvable, but a joint is beyond its limit
};
inline constexpr NameTable<IkStatus, 4> kIkStatusNames{{{IkStatus::ok, "ok"},
                                                       {IkStatus::beyond_reach, "beyond reach"},
                                                       {IkStatus::inside_inner_hole, "inside inner hole"},
                                                       {IkStatus::outside_joint_limit, "outside joint limit"}}};
inline const char* to_string(IkStatus status) { return name_in(kIkStatusNames, status); }

struct IkSolution {
    Elbow elbow = Elbow::righty;
    IkStatus status = IkStatus::ok;
    /// Joint angles [rad]. For an unreachable point: the pose whose tip is nearest to it
    /// (stretched or folded towards it), always finite.
    Vec2 q = Vec2::Zero();
    int violated_joint = -1;  ///< 0 or 1 with outside_joint_limit, else -1
    double violation = 0.0;   ///< how far beyond its limit that joint is [rad]

    bool ok() const { return status == IkStatus::ok; }
    std::string describe() const;  ///< e.g. "joint 2 is 12.3 deg beyond its limit"
};

/// Closed-form inverse kinematics for one elbow configuration:
///   cos q2 = (x^2 + y^2 - L1^2 - L2^2) / (2 L1 L2), q2 = +-acos(.) (righty +, lefty -),
///   q1 = atan2(y, x) - atan2(L2 sin q2, L1 + L2 cos q2)
/// (the source's theta1 = gamma -+ beta, theta2 = +-(pi - alpha)). A point on the workspace boundary
/// (acos argument within 1e-12 of +-1) solves to the boundary pose. q1 is taken in (-pi, pi] or
/// shifted by 2 pi when that brings it inside the joint limits.
IkSolution inverse_kinematics(const RobotModel& model, const Vec2& p, Elbow elbow);
/// Both configurations: [0] righty, [1] lefty.
std::array<IkSolution, 2> inverse_kinematics(const RobotModel& model, const Vec2& p);

/// One iteration of the numerical IK, for a trace (`NumericalIkOptions::trace`).
struct NumericalIkIteration {
    int start = 0;              ///< 0: from the seed; k: the k-th restart
    int iteration = 0;          ///< 1-based, counted over all starts (a start: the count before it)
    Vec2 q = Vec2::Zero();      ///< joint angles after the iteration [rad]
    double error = 0.0;         ///< |p - FK(q)| after it [m]
    Vec2 step = Vec2::Zero();   ///< the step tried, after the joint limits [rad]
    double damping = 0.0;       ///< lambda the step was computed with [m]
    bool accepted = false;      ///< the step reduced the error (else q stays and lambda grows)
    bool is_start = false;      ///< the start pose of a descent itself (no step; `iteration` as before it)
};

struct NumericalIkOptions {
    int max_iterations = 100;    ///< per start (the seed and each restart)
    double tolerance = 1.0e-13;  ///< tip position error to stop at [m]
    double damping = 1.0e-3;     ///< Levenberg–Marquardt lambda at each start [m]
    double max_step = 1.0;       ///< longest step |dq| of one iteration [rad] (a trust region)
    bool restarts = true;        ///< restart from the fixed seeds when a start stops short
    /// When set, every iteration is appended here (the only allocation; none without a trace).
    std::vector<NumericalIkIteration>* trace = nullptr;
};

/// How the numerical IK ended. Only `converged` gives a q at the point; the others say why not
/// (judged after every start stopped short, by the closed form's classification of the point).
enum class NumericalIkStatus { converged, beyond_reach, inside_inner_hole, outside_joint_limit, not_converged };
inline constexpr NameTable<NumericalIkStatus, 5> kNumericalIkStatusNames{
    {{NumericalIkStatus::converged, "ok"},
     {NumericalIkStatus::beyond_reach, "beyond reach"},
     {NumericalIkStatus::inside_inner_hole, "inside inner hole"},
     {NumericalIkStatus::outside_joint_limit, "no solution within the joint limits"},
     {NumericalIkStatus::not_converged, "not converged"}}};
inline const char* to_string(NumericalIkStatus status) { return name_in(kNumericalIkStatusNames, status); }

struct NumericalIkResult {
    Vec2 q = Vec2::Zero();  ///< [rad], inside the joint limits: the solution, or the best pose found
    bool converged = false;
    NumericalIkStatus status = NumericalIkStatus::not_converged;
    int iterations = 0;      ///< over all starts
    int restarts = 0;        ///< starts after the seed's (0 when the seed's descent converged)
    Vec2 start = Vec2::Zero();  ///< the start the result descended from (the seed clamped into the limits, or a restart) [rad]
    double error = 0.0;      ///< |FK(q) - p| [m]
    double damping = 0.0;    ///< lambda at the end [m]
};

/// Damped least squares (Levenberg–Marquardt) from `seed`, kept inside the joint limits:
///   dq = J^T (J J^T + lambda^2 I)^-1 (p - FK(q)), q <- clamp(q + dq, q_min, q_max),
/// with lambda adapted (halved after a step that reduced the error, quadrupled otherwise). A joint at
/// its limit that the step pushes outwards is frozen and the other takes the one-dimensional damped
/// step alone (limit-aware step). A descent can still stop at a constrained local minimum against a
/// limit (21 % of random seeds on the IRB 910SC do): then, with `restarts`, it starts again from
/// fixed seeds spread over the joint-limit box — q1 at 1/8, 3/8, 5/8, 7/8 of its range and at the
/// point's bearing, q2 at +-1/4 and +-3/4 of its range from the middle, nearest to `seed` first —
/// until one converges. None of them uses the closed form. When none converges the point has no
/// in-limit solution (status from the closed-form classification) or, never seen, `not_converged`.
NumericalIkResult inverse_kinematics_numerical(const RobotModel& model, const Vec2& p, const Vec2& seed,
                                               const NumericalIkOptions& options = {});

/// Tip Jacobian J = d(x, y)/dq =
///   [ -L1 s1 - L2 s12   -L2 s12 ]
///   [  L1 c1 + L2 c12    L2 c12 ]
Mat2 jacobian(const RobotModel& model, const Vec2& q);
/// dJ/dt = sum_i dJ/dq_i qd_i.
Mat2 jacobian_derivative(const RobotModel& model, const Vec2& q, const Vec2& qd);
/// det J = L1 L2 sin q2 [m^2].
double jacobian_determinant(const RobotModel& model, const Vec2& q);
/// Yoshikawa manipulability sqrt(det(J J^T)) = |det J| [m^2].
double manipulability(const RobotModel& model, const Vec2& q);
/// Smallest singular value of J [m]: 0 exactly at a singularity.
double min_singular_value(const RobotModel& model, const Vec2& q);
/// Angular distance of q2 to the nearest singular angle (0 stretched, +-pi folded) [rad].
double singularity_distance(const Vec2& q);

/// xd = J(q) qd [m/s].
Vec2 tip_velocity(const RobotModel& model, const Vec2& q, const Vec2& qd);

struct DampedSolveOptions {
    double singular_threshold = 1.0e-3;  ///< smallest singular value below which damping starts [m]
    double max_damping = 1.0e-2;         ///< lambda when the smallest singular value is 0 [m]
};

struct JointRates {
    Vec2 value = Vec2::Zero();  ///< qd [rad/s] or qdd [rad/s^2]
    bool damped = false;        ///< true when damped least squares was used (near a singularity)
};

/// qd = J^-1 xd; near a singularity (sigma_min < threshold) damped least squares
/// qd = J^T (J J^T + lambda^2 I)^-1 xd with lambda^2 = (1 - (sigma_min/threshold)^2) max_damping^2.
JointRates joint_velocity(const RobotModel& model, const Vec2& q, const Vec2& xd,
                          const DampedSolveOptions& options = {});
/// qdd = J^-1 (xdd - Jdot qd), with the same damping rule.
JointRates joint_acceleration(const RobotModel& model, const Vec2& q, const Vec2& qd, const Vec2& xdd,
                              const DampedSolveOptions& options = {});

/// True when every joint is inside its limits (with `tolerance` [rad]).
bool within_joint_limits(const RobotModel& model, const Vec2& q, double tolerance = 1.0e-12);

}  // namespace scarasim
