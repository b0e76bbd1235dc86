#include "scarasim/model/robot_model.hpp"

#include <cmath>

#include "scarasim/core/error.hpp"

namespace scarasim {

namespace {

void require_finite(double value, const std::string& key) {
    if (!std::isfinite(value)) throw InputError(key, format_number(value) + " is not a finite number");
}

void require_positive(double value, const std::string& key) {
    require_finite(value, key);
    if (value <= 0.0) throw InputError(key, format_number(value) + " must be > 0");
}

void require_positive(const std::optional<Vec2>& limits, const std::string& key) {
    if (!limits) return;
    for (int j = 0; j < 2; ++j) require_positive((*limits)[j], key + "[" + std::to_string(j) + "]");
}

}  // namespace

void validate(const RobotParameters& p) {
    for (int i = 0; i < 2; ++i) {
        const Link& link = p.links[static_cast<size_t>(i)];
        const std::string key = "robot.links[" + std::to_string(i) + "].";
        require_positive(link.length, key + "length");
        require_positive(link.mass, key + "mass");
        require_finite(link.com, key + "com");
        if (link.com < 0.0 || link.com > link.length)
            throw InputError(key + "com", format_number(link.com) + " is outside [0, length] = [0, " +
                                              format_number(link.length) + "] m");
        require_finite(link.inertia, key + "inertia");
        if (link.inertia < 0.0)
            throw InputError(key + "inertia", format_number(link.inertia) + " must be >= 0");
    }
    for (int j = 0; j < 2; ++j) {
        require_finite(p.gravity[j], "robot.gravity[" + std::to_string(j) + "]");
        const std::string key = "robot.joint_limits[" + std::to_string(j) + "]";
        require_finite(p.q_min[j], key);
        require_finite(p.q_max[j], key);
        if (p.q_min[j] >= p.q_max[j])
            throw InputError(key, "lower limit " + format_number(rad_to_deg(p.q_min[j])) +
                                      " deg must be below upper limit " +
                                      format_number(rad_to_deg(p.q_max[j])) + " deg");
        require_finite(p.friction.viscous[j], "robot.friction.viscous[" + std::to_string(j) + "]");
        require_finite(p.friction.coulomb[j], "robot.friction.coulomb[" + std::to_string(j) + "]");
        if (p.friction.viscous[j] < 0.0)
            throw InputError("robot.friction.viscous[" + std::to_string(j) + "]",
                             format_number(p.friction.viscous[j]) + " must be >= 0");
        if (p.friction.coulomb[j] < 0.0)
            throw InputError("robot.friction.coulomb[" + std::to_string(j) + "]",
                             format_number(p.friction.coulomb[j]) + " must be >= 0");
    }
    require_finite(p.payload, "robot.payload");
    if (p.payload < 0.0) throw InputError("robot.payload", format_number(p.payload) + " kg must be >= 0");
    require_positive(p.friction.coulomb_smoothing, "robot.friction.smoothing");
    require_positive(p.max_velocity, "robot.max_velocity");
    require_positive(p.max_acceleration, "robot.max_acceleration");
    require_positive(p.max_torque, "robot.max_torque");
}

namespace {
RobotParameters validated(const RobotParameters& p) {
    validate(p);
    return p;
}
}  // namespace

RobotModel::RobotModel(const RobotParameters& parameters) : p_(validated(parameters)) {
    const Link& l1 = p_.links[0];
    const Link& l2 = p_.links[1];
    const double mp = p_.payload;
    link2_.mass = l2.mass + mp;
    link2_.com = (l2.mass * l2.com + mp * l2.length) / link2_.mass;
    link2_.inertia = l2.inertia + l2.mass * std::pow(l2.com - link2_.com, 2) +
                     mp * std::pow(l2.length - link2_.com, 2);
    const double m2 = link2_.mass, lg2 = link2_.com, i2 = link2_.inertia;
    a_ = l1.inertia + i2 + l1.mass * l1.com * l1.com + m2 * (l1.length * l1.length + lg2 * lg2);
    c_ = m2 * l1.length * lg2;
    d_ = i2 + m2 * lg2 * lg2;
    frictionless_ = p_.friction.viscous.isZero(0.0) && p_.friction.coulomb.isZero(0.0);
    gravity_free_ = p_.gravity.isZero(0.0);
    l1_l2_squared_ = l1.length * l1.length + l2.length * l2.length;
    inv_2l1l2_ = 1.0 / (2.0 * l1.length * l2.length);
}

}  // namespace scarasim
