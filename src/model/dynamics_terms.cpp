#include "scarasim/model/dynamics_terms.hpp"

#include "scarasim/model/dynamics.hpp"

namespace scarasim {

DynamicsTerms dynamics_terms(const RobotModel& model, const Vec2& q, const Vec2& qd) {
    DynamicsTerms t;
    t.mass = mass_matrix(model, q);
    t.coriolis = coriolis_matrix(model, q, qd);
    t.bias = coriolis_vector(model, q, qd);
    t.gravity = gravity_torque(model, q);
    t.friction = friction_torque(model, qd);
    t.kinetic_energy = 0.5 * qd.dot(t.mass * qd);
    t.potential_energy = potential_energy(model, q) + 0.0;  // + 0.0: no "-0" without gravity
    return t;
}

}  // namespace scarasim
