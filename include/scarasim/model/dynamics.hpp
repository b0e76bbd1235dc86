// Euler–Lagrange dynamics of the planar two-link arm:
//   tau = M(q) qdd + b(q, qd) + g(q) + tau_f(qd)
// q [rad], qd [rad/s], qdd [rad/s^2], tau [N m]. Link 2 includes the payload (RobotModel::link2_with_payload).
#pragma once

#include "scarasim/model/robot_model.hpp"

namespace scarasim {

/// M11 = I1 + I2 + m1 lg1^2 + m2 (L1^2 + lg2^2 + 2 L1 lg2 cos q2),
/// M12 = M21 = I2 + m2 (lg2^2 + L1 lg2 cos q2), M22 = I2 + m2 lg2^2  [kg m^2].
Mat2 mass_matrix(const RobotModel& model, const Vec2& q);

/// Coriolis/centrifugal matrix with b = C qd, h = m2 L1 lg2 sin q2:
///   C = [ -h qd2  -h (qd1 + qd2) ]
///       [  h qd1   0             ]   [N m s]. With it, dM/dt - 2 C is skew-symmetric.
Mat2 coriolis_matrix(const RobotModel& model, const Vec2& q, const Vec2& qd);

/// b = [ -h qd2 (2 qd1 + qd2), h qd1^2 ] [N m].
Vec2 coriolis_vector(const RobotModel& model, const Vec2& q, const Vec2& qd);

/// g(q) = -sum_k m_k J_com_k(q)^T g_vec [N m], for the in-plane gravity vector g_vec of the model
/// (zero for a horizontal SCARA; [0, -9.81] gives the source's vertical arm).
Vec2 gravity_torque(const RobotModel& model, const Vec2& q);

/// tau_f = viscous .* qd + coulomb .* tanh(qd / coulomb_smoothing) [N m].
Vec2 friction_torque(const RobotModel& model, const Vec2& qd);

/// tau = M(q) qdd + b(q, qd) + g(q) + tau_f(qd) [N m].
Vec2 inverse_dynamics(const RobotModel& model, const Vec2& q, const Vec2& qd, const Vec2& qdd);

/// qdd = M(q)^-1 (tau - b(q, qd) - g(q) - tau_f(qd)) [rad/s^2].
Vec2 forward_dynamics(const RobotModel& model, const Vec2& q, const Vec2& qd, const Vec2& tau);

/// With drives (RobotModel::has_drives): the motor speeds w_m = N qd [rad/s].
Vec2 motor_speeds(const RobotModel& model, const Vec2& qd);

/// With drives: the motor torques the motion needs [N m], motor_torque (drive.hpp) of the load torque
/// tau = inverse_dynamics(q, qd, qdd), joint by joint.
Vec2 motor_torques(const RobotModel& model, const Vec2& q, const Vec2& qd, const Vec2& qdd);

/// The arm driven by motor torques: joint accelerations and the load torques the gears deliver.
struct DrivenMotion {
    Vec2 qdd = Vec2::Zero();  ///< [rad/s^2]
    Vec2 tau = Vec2::Zero();  ///< load torque delivered to each link [N m]
};

/// With drives: forward dynamics under motor torques tau_m [N m]. Solves
///   M(q) qdd + b(q, qd) + g(q) + tau_f(qd) = tau,
///   tau_j = load_torque(drive_j, tau_m_j - J_m N qdd_j - motor_friction_j(qd_j), qd_j),
/// i.e. per sign of each gear input torque tau_g, k_j = gear_ratio_of_torque (N eta when the motor drives
/// the load, N / eta when the load drives back, away from rest):
/// (M + diag(k N J_m)) qdd = diag(k) (tau_m - friction_m) - b - g - tau_f, taking the sign pair that
/// agrees with the tau_g it gives (unique: the map is piecewise linear with P-matrix pieces).
/// With eta = 1 this is the arm with N^2 J_m on M's diagonal, N^2 b_m added to the viscous and N c_m
/// to the Coulomb friction of the joint (joint-side equivalents of the motor-side losses).
DrivenMotion driven_forward_dynamics(const RobotModel& model, const Vec2& q, const Vec2& qd, const Vec2& motor_torque);

/// T = 1/2 qd^T M(q) qd [J].
double kinetic_energy(const RobotModel& model, const Vec2& q, const Vec2& qd);

/// U = -sum_k m_k p_com_k(q) . g_vec [J], zero at the base.
double potential_energy(const RobotModel& model, const Vec2& q);

/// T + U [J].
double total_energy(const RobotModel& model, const Vec2& q, const Vec2& qd);

}  // namespace scarasim
