#include "scarasim/model/dynamics.hpp"

#include "scarasim/model/trig.hpp"

#include <cmath>
#include <limits>

namespace scarasim {

namespace {

// M(q) and b(q, qd) from one sine and cosine of q2 (the kernels share it).
struct InertialTerms {
    double m11, m12, m22;  ///< [kg m^2]
    Vec2 b;                ///< [N m]
};

InertialTerms inertial_terms(const RobotModel& model, double q2, const Vec2& qd) {
    const SinCos t = sin_cos(q2);
    const double cc = model.inertia_c() * t.c, h = model.inertia_c() * t.s;
    return {model.inertia_a() + 2.0 * cc, model.inertia_d() + cc, model.inertia_d(),
            Vec2(-h * qd[1] * (2.0 * qd[0] + qd[1]), h * qd[0] * qd[0])};
}

}  // namespace

Mat2 mass_matrix(const RobotModel& model, const Vec2& q) {
    const InertialTerms t = inertial_terms(model, q[1], Vec2::Zero());
    Mat2 m;
    m << t.m11, t.m12,  //
        t.m12, t.m22;
    return m;
}

Mat2 coriolis_matrix(const RobotModel& model, const Vec2& q, const Vec2& qd) {
    const double h = model.inertia_c() * sin_cos(q[1]).s;
    Mat2 c;
    c << -h * qd[1], -h * (qd[0] + qd[1]),  //
        h * qd[0], 0.0;
    return c;
}

Vec2 coriolis_vector(const RobotModel& model, const Vec2& q, const Vec2& qd) {
    return inertial_terms(model, q[1], qd).b;
}

Vec2 gravity_torque(const RobotModel& model, const Vec2& q) {
    if (model.gravity_free()) return Vec2::Zero();
    const Vec2& g = model.gravity();
    const double m1 = model.link(0).mass, lg1 = model.link(0).com;
    const CompositeLink& l2 = model.link2_with_payload();
    const UnitVectors2 u = unit_vectors(q[0], q[0] + q[1]);
    const double s1 = u.a.y(), c1 = u.a.x(), s12 = u.b.y(), c12 = u.b.x();
    // -J_com^T g for each body; the columns of J_com are d p_com / dq_i.
    const double tau2 = -l2.mass * l2.com * (-s12 * g.x() + c12 * g.y());
    const double tau1 = -m1 * lg1 * (-s1 * g.x() + c1 * g.y()) -
                        l2.mass * model.l1() * (-s1 * g.x() + c1 * g.y()) + tau2;
    return Vec2(tau1, tau2);
}

Vec2 friction_torque(const RobotModel& model, const Vec2& qd) {
    const Friction& f = model.friction();
    if (model.frictionless()) return Vec2::Zero();
    Vec2 tau = f.viscous.cwiseProduct(qd);
    for (int j = 0; j < 2; ++j)
        if (f.coulomb[j] != 0.0) tau[j] += f.coulomb[j] * std::tanh(qd[j] / f.coulomb_smoothing);
    return tau;
}

Vec2 inverse_dynamics(const RobotModel& model, const Vec2& q, const Vec2& qd, const Vec2& qdd) {
    const InertialTerms m = inertial_terms(model, q[1], qd);
    return Vec2(m.m11 * qdd[0] + m.m12 * qdd[1], m.m12 * qdd[0] + m.m22 * qdd[1]) + m.b + gravity_torque(model, q) +
           friction_torque(model, qd);
}

Vec2 forward_dynamics(const RobotModel& model, const Vec2& q, const Vec2& qd, const Vec2& tau) {
    const InertialTerms m = inertial_terms(model, q[1], qd);
    const Vec2 r = tau - m.b - gravity_torque(model, q) - friction_torque(model, qd);
    // M is symmetric positive definite; its 2x2 inverse is the adjugate over the determinant.
    const double inv_det = 1.0 / (m.m11 * m.m22 - m.m12 * m.m12);
    return Vec2(m.m22 * r[0] - m.m12 * r[1], m.m11 * r[1] - m.m12 * r[0]) * inv_det;
}

Vec2 motor_speeds(const RobotModel& model, const Vec2& qd) {
    return Vec2(motor_speed(model.drive(0), qd[0]), motor_speed(model.drive(1), qd[1]));
}

Vec2 motor_torques(const RobotModel& model, const Vec2& q, const Vec2& qd, const Vec2& qdd) {
    const Vec2 tau = inverse_dynamics(model, q, qd, qdd);
    const double s = model.friction().coulomb_smoothing;
    return Vec2(motor_torque(model.drive(0), tau[0], qd[0], qdd[0], s),
                motor_torque(model.drive(1), tau[1], qd[1], qdd[1], s));
}

DrivenMotion driven_forward_dynamics(const RobotModel& model, const Vec2& q, const Vec2& qd, const Vec2& tau_m) {
    const InertialTerms m = inertial_terms(model, q[1], qd);
    const Vec2 h = m.b + gravity_torque(model, q) + friction_torque(model, qd);
    const double s = model.friction().coulomb_smoothing;
    Vec2 drive_torque, reflected;  // tau_m - motor friction [N m]; N J_m [kg m^2]
    for (int j = 0; j < 2; ++j) {
        const DriveParameters& d = model.drive(j);
        drive_torque[j] = tau_m[j] - motor_friction(d, qd[j], s);
        reflected[j] = d.gear_ratio * d.rotor_inertia;
    }
    DrivenMotion best;
    double best_violation = std::numeric_limits<double>::infinity();
    // Modes: bit j set = joint j's gear input torque tau_g negative (its ratio k for that sign).
    for (int mode = 0; mode < 4; ++mode) {
        Vec2 k;
        for (int j = 0; j < 2; ++j) k[j] = gear_ratio_of_torque(model.drive(j), !((mode >> j) & 1), qd[j], s);
        const double a11 = m.m11 + k[0] * reflected[0], a22 = m.m22 + k[1] * reflected[1], a12 = m.m12;
        const Vec2 r = k.cwiseProduct(drive_torque) - h;
        const double inv_det = 1.0 / (a11 * a22 - a12 * a12);
        const Vec2 qdd((a22 * r[0] - a12 * r[1]) * inv_det, (a11 * r[1] - a12 * r[0]) * inv_det);
        const Vec2 tau_g = drive_torque - reflected.cwiseProduct(qdd);
        double violation = 0.0;  // how far tau_g's signs disagree with the mode [N m]
        for (int j = 0; j < 2; ++j) violation += ((mode >> j) & 1) ? std::max(tau_g[j], 0.0) : std::max(-tau_g[j], 0.0);
        if (violation < best_violation) {
            best_violation = violation;
            best.qdd = qdd;
            best.tau = k.cwiseProduct(tau_g);
            if (violation == 0.0) break;
        }
    }
    return best;
}

double kinetic_energy(const RobotModel& model, const Vec2& q, const Vec2& qd) {
    return 0.5 * qd.dot(mass_matrix(model, q) * qd);
}

double potential_energy(const RobotModel& model, const Vec2& q) {
    const Vec2& g = model.gravity();
    const UnitVectors2 u = unit_vectors(q[0], q[0] + q[1]);
    const CompositeLink& l2 = model.link2_with_payload();
    const Vec2 com1 = model.link(0).com * u.a;
    const Vec2 com2 = model.l1() * u.a + l2.com * u.b;
    return -(model.link(0).mass * com1.dot(g) + l2.mass * com2.dot(g));
}

double total_energy(const RobotModel& model, const Vec2& q, const Vec2& qd) {
    return kinetic_energy(model, q, qd) + potential_energy(model, q);
}

}  // namespace scarasim
