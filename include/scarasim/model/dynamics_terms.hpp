// Every term of the equation of motion at one state, for a report of the dynamics at a pose:
//   tau = M(q) qdd + b(q, qd) + g(q) + tau_f(qd)
// q [rad], qd [rad/s]; the terms as model/dynamics defines them (its inverse_dynamics and
// forward_dynamics give tau and qdd).
#pragma once

#include "scarasim/model/robot_model.hpp"

namespace scarasim {

struct DynamicsTerms {
    Mat2 mass = Mat2::Zero();       ///< M(q) [kg m^2]
    Mat2 coriolis = Mat2::Zero();   ///< C(q, qd) with b = C qd [N m s]
    Vec2 bias = Vec2::Zero();       ///< b(q, qd), Coriolis and centrifugal [N m]
    Vec2 gravity = Vec2::Zero();    ///< g(q) [N m]
    Vec2 friction = Vec2::Zero();   ///< tau_f(qd) [N m]
    double kinetic_energy = 0.0;    ///< T = 1/2 qd^T M qd [J]
    double potential_energy = 0.0;  ///< U, zero at the base [J]
};

/// The terms at (q, qd).
DynamicsTerms dynamics_terms(const RobotModel& model, const Vec2& q, const Vec2& qd);

}  // namespace scarasim
