#include "scarasim/sim/controller.hpp"

#include "scarasim/model/dynamics.hpp"

namespace scarasim {

Controller::Controller(ControllerKind kind, const RobotModel& model, Vec2 kp, Vec2 kd, const Trajectory* reference,
                       Vec2 rest_q)
    : kind_(kind), model_(model), kp_(kp), kd_(kd), reference_(reference), rest_q_(rest_q) {}

std::vector<double> Controller::breakpoints() const {
    if (kind_ == ControllerKind::none || !reference_) return {};
    return reference_->breakpoints();
}

TrajectorySample Controller::reference(double t) const {
    if (reference_) return reference_->sample(t);
    TrajectorySample rest;
    rest.t = t;
    rest.q = rest_q_;
    return rest;
}

Vec2 Controller::torque(double t, const Vec2& q, const Vec2& qd) const {
    if (kind_ == ControllerKind::none) return Vec2::Zero();
    const TrajectorySample r = reference(t);
    const bool drives = model_.has_drives();
    switch (kind_) {
        case ControllerKind::feedforward:
            return drives ? motor_torques(model_, r.q, r.qd, r.qdd) : inverse_dynamics(model_, r.q, r.qd, r.qdd);
        case ControllerKind::pd: {
            const Vec2 u = kp_.cwiseProduct(r.q - q) + kd_.cwiseProduct(r.qd - qd) + gravity_torque(model_, q);
            return drives ? Vec2(u[0] / model_.drive(0).gear_ratio, u[1] / model_.drive(1).gear_ratio) : u;
        }
        case ControllerKind::computed_torque: {
            const Vec2 v = r.qdd + kd_.cwiseProduct(r.qd - qd) + kp_.cwiseProduct(r.q - q);
            return drives ? motor_torques(model_, q, qd, v) : inverse_dynamics(model_, q, qd, v);
        }
        case ControllerKind::none: break;
    }
    return Vec2::Zero();
}

}  // namespace scarasim
