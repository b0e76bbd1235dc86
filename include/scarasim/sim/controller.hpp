// Joint-torque controllers. Each may use its own robot model, which can differ from the plant
// (e.g. it does not know the payload), to study model error.
#pragma once

#include <optional>

#include "scarasim/core/enum_names.hpp"
#include "scarasim/motion/trajectory.hpp"

namespace scarasim {

enum class ControllerKind { none, feedforward, pd, computed_torque };
inline constexpr NameTable<ControllerKind, 4> kControllerNames{{{ControllerKind::none, "none"},
                                                               {ControllerKind::feedforward, "feedforward"},
                                                               {ControllerKind::pd, "pd"},
                                                               {ControllerKind::computed_torque, "computed_torque"}}};
inline const char* to_string(ControllerKind kind) { return name_in(kControllerNames, kind); }

class Controller {
public:
    /// `reference` may be null (no plan: the reference is the start pose at rest).
    Controller(ControllerKind kind, const RobotModel& model, Vec2 kp, Vec2 kd, const Trajectory* reference,
               Vec2 rest_q);

    /// Commanded torque [N m] before saturation:
    ///   none:            0
    ///   feedforward:     M(q_r) qdd_r + b(q_r, qd_r) + g(q_r) + tau_f(qd_r)   (the plan's torque)
    ///   pd:              Kp e + Kd ed + g(q)                                   (gravity compensation)
    ///   computed_torque: M(q) (qdd_r + Kd ed + Kp e) + b(q, qd) + g(q) + tau_f(qd)
    /// with e = q_r - q, ed = qd_r - qd, all with the controller's model. With drives (the model's
    /// has_drives) the command is the motor torque tau_m [N m]: for feedforward and computed_torque the
    /// motor torque (motor_torque, drive.hpp) of that joint torque at the reference's (feedforward) or the
    /// measured (computed_torque) speed and the acceleration asked; for pd the joint torque over N.
    Vec2 torque(double t, const Vec2& q, const Vec2& qd) const;
    /// The reference at t (the plan, or the rest pose) [rad], [rad/s], [rad/s^2].
    TrajectorySample reference(double t) const;
    ControllerKind kind() const { return kind_; }
    /// Where the commanded torque is not smooth in time [s]: the reference's breakpoints (none without
    /// a reference, or for `none`).
    std::vector<double> breakpoints() const;
    bool has_reference() const { return reference_ != nullptr; }
    /// Whether the command is a motor torque (the controller's model has drives).
    bool drives() const { return model_.has_drives(); }

private:
    ControllerKind kind_;
    RobotModel model_;
    Vec2 kp_, kd_;
    const Trajectory* reference_;
    Vec2 rest_q_;
};

}  // namespace scarasim
