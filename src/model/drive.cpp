#include "scarasim/model/drive.hpp"

#include <cmath>

#include "scarasim/core/error.hpp"
#include "scarasim/core/types.hpp"

namespace scarasim {

namespace {
constexpr double kRpm = 2.0 * kPi / 60.0;  // rad/s per rpm: the task file's unit of motor speed

void require_finite(double v, const std::string& key) {
    if (!std::isfinite(v)) throw InputError(key, format_number(v) + " is not a finite number");
}
}  // namespace

void validate_drive(const DriveParameters& d, const std::string& key) {
    require_finite(d.gear_ratio, key + ".gear_ratio");
    if (!(d.gear_ratio > 0.0))
        throw InputError(key + ".gear_ratio", format_number(d.gear_ratio) + " must be > 0 (motor turns per joint turn)");
    require_finite(d.efficiency, key + ".efficiency");
    if (!(d.efficiency > 0.0 && d.efficiency <= 1.0))
        throw InputError(key + ".efficiency", format_number(d.efficiency) + " is outside (0, 1]");
    require_finite(d.rotor_inertia, key + ".rotor_inertia");
    if (d.rotor_inertia < 0.0) throw InputError(key + ".rotor_inertia", format_number(d.rotor_inertia) + " kg m^2 must be >= 0");
    require_finite(d.viscous, key + ".friction.viscous");
    if (d.viscous < 0.0) throw InputError(key + ".friction.viscous", format_number(d.viscous) + " N m s/rad must be >= 0");
    require_finite(d.coulomb, key + ".friction.coulomb");
    if (d.coulomb < 0.0) throw InputError(key + ".friction.coulomb", format_number(d.coulomb) + " N m must be >= 0");
    const std::string table = key + ".torque_speed";
    if (d.torque_speed.empty()) throw InputError(table, "missing; expected [[rpm, N m], ...], the peak torque-speed curve");
    for (size_t i = 0; i < d.torque_speed.size(); ++i) {
        const TorqueSpeedPoint& p = d.torque_speed[i];
        const std::string k = table + "[" + std::to_string(i) + "]";
        require_finite(p.speed, k);
        require_finite(p.torque, k);
        if (p.speed < 0.0) throw InputError(k, "speed " + format_number(p.speed / kRpm) + " rpm must be >= 0");
        if (p.torque < 0.0) throw InputError(k, "torque " + format_number(p.torque) + " N m must be >= 0");
        if (i > 0 && !(p.speed > d.torque_speed[i - 1].speed))
            throw InputError(k, "speed " + format_number(p.speed / kRpm) + " rpm is not above the point before's " +
                                    format_number(d.torque_speed[i - 1].speed / kRpm) +
                                    " rpm: the table must increase in speed");
    }
    require_finite(d.rated_torque, key + ".rated_torque");
    if (!(d.rated_torque > 0.0)) throw InputError(key + ".rated_torque", format_number(d.rated_torque) + " N m must be > 0");
    const double stall = peak_torque(d, 0.0);
    if (d.rated_torque > stall)
        throw InputError(key + ".rated_torque", format_number(d.rated_torque) +
                                                    " N m is above the peak torque-speed curve (" + format_number(stall) +
                                                    " N m at standstill)");
    require_finite(d.max_speed, key + ".max_speed");
    if (!(d.max_speed > 0.0)) throw InputError(key + ".max_speed", format_number(d.max_speed / kRpm) + " rpm must be > 0");
}

double peak_torque(const DriveParameters& d, double motor_speed) {
    const double w = std::abs(motor_speed);
    const std::vector<TorqueSpeedPoint>& t = d.torque_speed;
    if (t.empty()) return 0.0;
    if (w <= t.front().speed) return t.front().torque;
    for (size_t i = 1; i < t.size(); ++i)
        if (w <= t[i].speed) {
            const double f = (w - t[i - 1].speed) / (t[i].speed - t[i - 1].speed);
            return t[i - 1].torque + f * (t[i].torque - t[i - 1].torque);
        }
    return t.back().torque;
}

double peak_torque_slope(const DriveParameters& d, double motor_speed) {
    const double w = std::abs(motor_speed);
    const std::vector<TorqueSpeedPoint>& t = d.torque_speed;
    for (size_t i = 1; i < t.size(); ++i)
        if (w >= t[i - 1].speed && w < t[i].speed) return (t[i].torque - t[i - 1].torque) / (t[i].speed - t[i - 1].speed);
    return 0.0;
}

double motor_friction(const DriveParameters& d, double qd, double smoothing) {
    const double w = motor_speed(d, qd);
    double f = d.viscous * w;
    if (d.coulomb != 0.0) f += d.coulomb * std::tanh(qd / smoothing);  // tanh(w_m / (N s))
    return f;
}

double gear_ratio_of_torque(const DriveParameters& d, bool positive, double qd, double smoothing) {
    const double sigma = (positive ? 1.0 : -1.0) * std::tanh(qd / smoothing);  // +1 motoring, -1 back-driven
    return d.gear_ratio * std::pow(d.efficiency, sigma);
}

double motor_torque(const DriveParameters& d, double tau, double qd, double qdd, double smoothing) {
    const double transmitted = tau == 0.0 ? 0.0 : tau / gear_ratio_of_torque(d, tau > 0.0, qd, smoothing);
    return d.rotor_inertia * d.gear_ratio * qdd + motor_friction(d, qd, smoothing) + transmitted;
}

double load_torque(const DriveParameters& d, double gear_input_torque, double qd, double smoothing) {
    return gear_ratio_of_torque(d, gear_input_torque >= 0.0, qd, smoothing) * gear_input_torque;
}

}  // namespace scarasim
