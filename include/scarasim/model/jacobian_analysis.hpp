// What the tip Jacobian says about a pose: its singular values and directions (the velocity and force
// ellipses), conditioning, inverse and the damped least-squares inverse, and whether the pose is singular.
// Angles [rad], lengths [m].
#pragma once

#include <optional>

#include "scarasim/model/kinematics.hpp"

namespace scarasim {

/// sigma_min below which a pose counts as singular [m]: the threshold at which joint_velocity and
/// joint_acceleration switch to damped least squares (DampedSolveOptions::singular_threshold).
inline constexpr double kSingularThreshold = DampedSolveOptions{}.singular_threshold;

struct JacobianAnalysis {
    Mat2 j = Mat2::Zero();          ///< J = d(x, y)/dq [m/rad]
    double det = 0.0;               ///< det J = L1 L2 sin q2 [m^2]
    double manipulability = 0.0;    ///< Yoshikawa sqrt(det(J J^T)) = |det J| [m^2]
    Vec2 singular_values = Vec2::Zero();  ///< sigma_max >= sigma_min >= 0 [m]
    /// Columns u_1, u_2: the task-space directions of sigma_max and sigma_min (J = U S V^T). The velocity
    /// ellipse {J qd : |qd| = 1} has semi-axes sigma_i u_i [m/s per rad/s]; the force ellipse
    /// {f : |J^T f| = 1} has semi-axes u_i / sigma_i [N per N m].
    Mat2 task_directions = Mat2::Identity();
    /// Columns v_1, v_2: the joint-space directions with J v_i = sigma_i u_i.
    Mat2 joint_directions = Mat2::Identity();
    double condition = 0.0;   ///< sigma_max / sigma_min (infinity at a singularity) [1]
    bool singular = false;    ///< sigma_min < kSingularThreshold
    std::optional<Mat2> inverse;  ///< J^-1 [rad/m], only when not singular
    double damping = 0.0;         ///< lambda of the damped inverse [m]
    /// J^T (J J^T + lambda^2 I)^-1 [rad/m], the damped least-squares inverse of the numerical IK's step
    /// (lambda = NumericalIkOptions::damping, its value at the start of a descent); equal to
    /// V diag(sigma_i / (sigma_i^2 + lambda^2)) U^T.
    Mat2 damped_inverse = Mat2::Zero();
};

/// The analysis of J(q); `damping`: lambda of the damped inverse [m].
JacobianAnalysis analyse_jacobian(const RobotModel& model, const Vec2& q,
                                  double damping = NumericalIkOptions{}.damping);

}  // namespace scarasim
