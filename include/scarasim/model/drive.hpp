// A joint's drive train: a motor behind a gear of ratio N (README "Drive trains").
//   motor speed   w_m = N qd                                                    [rad/s]
//   motor torque  tau_m = J_m N qdd + b_m w_m + c_m tanh(w_m / eps) + tau / (N eta)   when tau qd > 0
//                 tau_m = J_m N qdd + b_m w_m + c_m tanh(w_m / eps) + tau eta / N     when tau qd < 0
// (the switch smoothed over |qd| ~ s: gear_ratio_of_torque)
// with tau the load torque the gear delivers to the link (the arm's inverse dynamics, joint friction
// included) and eps = N s, s the joint friction's Coulomb smoothing [rad/s]: the motor's Coulomb friction
// is smoothed over the same joint speed as the joint's own.
#pragma once

#include <string>
#include <vector>

namespace scarasim {

/// One point of a motor's peak torque-speed curve.
struct TorqueSpeedPoint {
    double speed = 0.0;   ///< motor speed [rad/s] (the task file writes rpm)
    double torque = 0.0;  ///< peak motor torque available at that speed [N m]
};

/// What a task file gives for one joint's drive (plain data; validate_drive checks it).
struct DriveParameters {
    double gear_ratio = 1.0;     ///< N: motor turns per joint turn [-]
    double rotor_inertia = 0.0;  ///< J_m, at the motor [kg m^2]
    double efficiency = 1.0;     ///< eta of the gear, in (0, 1] [-]
    double viscous = 0.0;        ///< b_m, motor-side viscous friction [N m s/rad]
    double coulomb = 0.0;        ///< c_m, motor-side Coulomb friction [N m]
    /// Peak torque against speed, strictly increasing in speed, torques >= 0; piecewise linear between
    /// the points, the first torque below the first speed and the last beyond the last.
    std::vector<TorqueSpeedPoint> torque_speed;
    double rated_torque = 0.0;  ///< continuous (S1) motor torque [N m]
    double max_speed = 0.0;     ///< motor speed limit [rad/s] (the task file writes rpm)
};

/// Throws InputError keyed `key` + ".gear_ratio" etc. for a ratio <= 0, an efficiency outside (0, 1],
/// a negative inertia or friction, a table that is empty, not strictly increasing in speed or has a
/// negative torque or speed, a rated torque <= 0 or above the peak curve at standstill, a max_speed <= 0.
void validate_drive(const DriveParameters& drive, const std::string& key);

/// The peak motor torque available at motor speed |w_m| [N m] (the curve, piecewise linear).
double peak_torque(const DriveParameters& drive, double motor_speed);

/// d peak_torque / d|w_m| at motor speed |w_m| [N m s/rad]: the slope of the curve's piece that starts at
/// or below |w_m| (0 below the first point and beyond the last).
double peak_torque_slope(const DriveParameters& drive, double motor_speed);

/// w_m = N qd [rad/s].
inline double motor_speed(const DriveParameters& drive, double qd) { return drive.gear_ratio * qd; }

/// Motor-side friction b_m w_m + c_m tanh(w_m / (N s)) [N m] at joint speed qd, s the joint friction's
/// smoothing [rad/s].
double motor_friction(const DriveParameters& drive, double qd, double smoothing);

/// The torque ratio of the gear, load torque over its input torque, for an input torque of that sign
/// (`positive`) at joint speed qd: k = N eta^sigma, sigma = sgn(tau_g) tanh(qd / s). For |qd| >> s it is
/// N eta when the motor drives the load (tau_g qd > 0) and N / eta when the load drives back; at rest N
/// (an ideal gear). The switch with the direction of power flow is smoothed over the joint speed s as
/// Coulomb friction is (the ODE stays Lipschitz: a digital servo's held torque at a reversal would
/// otherwise chatter on the switch); the gear dissipates at every speed (k <= N motoring, >= N back).
double gear_ratio_of_torque(const DriveParameters& drive, bool positive, double qd, double smoothing);

/// The motor torque for load torque tau at joint speed qd and acceleration qdd [N m]:
/// J_m N qdd + motor_friction + tau / k, k = gear_ratio_of_torque for tau's sign (tau / (N eta) motoring,
/// tau eta / N back-driven, away from rest); `smoothing` is the joint friction's Coulomb smoothing s [rad/s].
double motor_torque(const DriveParameters& drive, double tau, double qd, double qdd, double smoothing);

/// The load torque the gear delivers for the motor-side torque at the gear's input
/// tau_g = tau_m - J_m N qdd - friction: k tau_g, k = gear_ratio_of_torque for tau_g's sign [N m].
double load_torque(const DriveParameters& drive, double gear_input_torque, double qd, double smoothing);

}  // namespace scarasim
