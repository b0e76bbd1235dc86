#include <gtest/gtest.h>

#include <cmath>

#include "scarasim/model/dynamics.hpp"
#include "scarasim/model/kinematics.hpp"
#include "test_support.hpp"

namespace scarasim {
namespace {

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }
Vec2 perp(const Vec2& v) { return Vec2(-v.y(), v.x()); }

// Independent reference: the recursive Newton–Euler algorithm on the two bodies and a separate
// point-mass payload at the tip, written from Newton's and Euler's laws in the plane (no Lagrangian,
// no composite body). Friction is left out.
Vec2 newton_euler(const RobotParameters& p, const Vec2& q, const Vec2& qd, const Vec2& qdd) {
    const Link& a = p.links[0];
    const Link& b = p.links[1];
    const Vec2 u1(std::cos(q[0]), std::sin(q[0]));
    const Vec2 u12(std::cos(q[0] + q[1]), std::sin(q[0] + q[1]));
    const double w1 = qd[0], w2 = qd[0] + qd[1];
    const double al1 = qdd[0], al2 = qdd[0] + qdd[1];
    // Forward: accelerations (alpha x r = alpha perp(r), w x (w x r) = -w^2 r).
    const Vec2 acc_c1 = al1 * perp(a.com * u1) - w1 * w1 * a.com * u1;
    const Vec2 acc_e = al1 * perp(a.length * u1) - w1 * w1 * a.length * u1;
    const Vec2 acc_c2 = acc_e + al2 * perp(b.com * u12) - w2 * w2 * b.com * u12;
    const Vec2 acc_t = acc_e + al2 * perp(b.length * u12) - w2 * w2 * b.length * u12;
    // Backward: forces that the inner body exerts on the outer one, and joint torques.
    const Vec2 f_tip = p.payload * (acc_t - p.gravity);        // link 2 on the payload
    const Vec2 f2 = b.mass * (acc_c2 - p.gravity) + f_tip;     // link 1 on link 2, at the elbow
    const Vec2 f1 = a.mass * (acc_c1 - p.gravity) + f2;        // base on link 1
    // Euler about each centre of mass: I alpha = tau_in - tau_out + sum r x f.
    const double tau2 = b.inertia * al2 + cross(b.com * u12, f2) + cross((b.length - b.com) * u12, f_tip);
    const double tau1 = a.inertia * al1 + tau2 + cross(a.com * u1, f1) + cross((a.length - a.com) * u1, f2);
    return Vec2(tau1, tau2);
}

TEST(Dynamics, MassMatrixHandValueAndNotTheSourceTypo) {
    const RobotModel model(test::seed_vertical_arm());
    // q2 = 90 deg: M11 = I1 + I2 + m1 lg1^2 + m2 (L1^2 + lg2^2) with I = m L^2 / 3:
    //   0.03 + 0.0208333.. + 0.0225 + (0.09 + 0.015625) = 0.1789583..
    const Mat2 m = mass_matrix(model, Vec2(0.4, kPi / 2.0));
    EXPECT_NEAR(m(0, 0), 0.03 + 0.0625 / 3.0 + 0.0225 + 0.105625, 1e-15);
    EXPECT_NEAR(m(0, 1), 0.0625 / 3.0 + 0.015625, 1e-15);
    EXPECT_NEAR(m(1, 1), 0.0625 / 3.0 + 0.015625, 1e-15);
    // q2 = 0: M11 gains 2 m2 L1 lg2 = 0.075 once (the source's extra 2 L1 lg2 would give 0.15).
    EXPECT_NEAR(mass_matrix(model, Vec2(0.0, 0.0))(0, 0) - m(0, 0), 0.075, 1e-15);
}

TEST(Dynamics, GravityOfTheSourceVerticalArmByHand) {
    const RobotModel model(test::seed_vertical_arm());
    const Vec2 q = deg_to_rad(Vec2(18.0, 18.0));
    // g1 = m1 g lg1 cos q1 + m2 g (L1 cos q1 + lg2 cos(q1+q2)), g2 = m2 g lg2 cos(q1+q2).
    const double g = 9.81, c1 = std::cos(q[0]), c12 = std::cos(q[0] + q[1]);
    const Vec2 expected(g * 0.15 * c1 + g * (0.30 * c1 + 0.125 * c12), g * 0.125 * c12);
    EXPECT_LT((gravity_torque(model, q) - expected).norm(), 1e-14);
    EXPECT_TRUE(gravity_torque(RobotModel(test::preset_parameters()), q).isZero(0.0));  // horizontal SCARA
}

TEST(Dynamics, InverseDynamicsMatchesNewtonEuler) {
    test::Sampler sampler(42);
    for (const RobotParameters& p : {test::seed_vertical_arm(), test::lopsided_arm(), test::preset_parameters()}) {
        const RobotModel model(p);
        for (int i = 0; i < 2000; ++i) {
            const Vec2 q = sampler.uniform2(-kPi, kPi), qd = sampler.uniform2(-6.0, 6.0);
            const Vec2 qdd = sampler.uniform2(-40.0, 40.0);
            const Vec2 expected = newton_euler(p, q, qd, qdd);
            ASSERT_LT((inverse_dynamics(model, q, qd, qdd) - expected).norm(), 1e-11 * (1.0 + expected.norm()))
                << "q = " << q.transpose() << " qd = " << qd.transpose() << " qdd = " << qdd.transpose();
        }
    }
}

TEST(Dynamics, MassMatrixIsSymmetricPositiveDefinite) {
    test::Sampler sampler(1);
    const RobotModel model(test::lopsided_arm());
    for (int i = 0; i < 2000; ++i) {
        const Mat2 m = mass_matrix(model, sampler.uniform2(-kPi, kPi));
        ASSERT_EQ(m(0, 1), m(1, 0));
        Eigen::SelfAdjointEigenSolver<Mat2> eig(m);
        ASSERT_GT(eig.eigenvalues().minCoeff(), 0.0);
    }
}

TEST(Dynamics, MdotMinusTwoCIsSkewSymmetricAndCqdIsB) {
    test::Sampler sampler(2);
    const RobotModel model(test::lopsided_arm());
    const double h = 1e-6;
    for (int i = 0; i < 1000; ++i) {
        const Vec2 q = sampler.uniform2(-kPi, kPi), qd = sampler.uniform2(-5.0, 5.0);
        const Mat2 mdot = (mass_matrix(model, q + h * qd) - mass_matrix(model, q - h * qd)) / (2.0 * h);
        const Mat2 n = mdot - 2.0 * coriolis_matrix(model, q, qd);
        ASSERT_LT((n + n.transpose()).norm(), 1e-8) << "q = " << q.transpose();
        ASSERT_LT((coriolis_matrix(model, q, qd) * qd - coriolis_vector(model, q, qd)).norm(), 1e-13);
    }
}

TEST(Dynamics, ForwardDynamicsInvertsInverseDynamics) {
    test::Sampler sampler(6);
    RobotParameters p = test::lopsided_arm();
    p.friction.viscous = Vec2(0.3, 0.1);
    p.friction.coulomb = Vec2(1.2, 0.4);
    p.friction.coulomb_smoothing = 0.05;
    const RobotModel model(p);
    for (int i = 0; i < 2000; ++i) {
        const Vec2 q = sampler.uniform2(-kPi, kPi), qd = sampler.uniform2(-6.0, 6.0);
        const Vec2 qdd = sampler.uniform2(-40.0, 40.0);
        const Vec2 tau = inverse_dynamics(model, q, qd, qdd);
        ASSERT_LT((forward_dynamics(model, q, qd, tau) - qdd).norm(), 1e-10 * (1.0 + qdd.norm()))
            << "q = " << q.transpose() << " qd = " << qd.transpose();
    }
}

TEST(Dynamics, FrictionIsViscousPlusSmoothedCoulomb) {
    RobotParameters p = test::preset_parameters();
    p.friction.viscous = Vec2(0.5, 0.2);
    p.friction.coulomb = Vec2(2.0, 1.0);
    p.friction.coulomb_smoothing = 0.01;
    const RobotModel with(p), without(test::preset_parameters());
    const Vec2 q(0.2, 0.7), qd(0.3, -0.005), qdd(1.0, -2.0);
    const Vec2 diff = inverse_dynamics(with, q, qd, qdd) - inverse_dynamics(without, q, qd, qdd);
    EXPECT_NEAR(diff[0], 0.5 * 0.3 + 2.0 * std::tanh(30.0), 1e-14);
    EXPECT_NEAR(diff[1], 0.2 * -0.005 + 1.0 * std::tanh(-0.5), 1e-14);
    EXPECT_TRUE(friction_torque(with, Vec2::Zero()).isZero(0.0));
}

// dE/dt along the motion equals the power of the applied torque less friction:
// dE/dt = qd . (tau - tau_f). The derivative is taken numerically along the state's flow.
TEST(Dynamics, EnergyRateEqualsPowerOfNonConservativeTorques) {
    test::Sampler sampler(12);
    RobotParameters p = test::lopsided_arm();
    p.friction.viscous = Vec2(0.3, 0.1);
    p.friction.coulomb = Vec2(0.8, 0.2);
    p.friction.coulomb_smoothing = 0.05;
    const RobotModel model(p);
    const double h = 1e-6;
    for (int i = 0; i < 1000; ++i) {
        const Vec2 q = sampler.uniform2(-kPi, kPi), qd = sampler.uniform2(-4.0, 4.0);
        const Vec2 tau = sampler.uniform2(-20.0, 20.0);
        const Vec2 qdd = forward_dynamics(model, q, qd, tau);
        const double rate = (total_energy(model, q + h * qd, qd + h * qdd) -
                             total_energy(model, q - h * qd, qd - h * qdd)) / (2.0 * h);
        const double power = qd.dot(tau - friction_torque(model, qd));
        ASSERT_NEAR(rate, power, 1e-6 * (1.0 + std::abs(power))) << "q = " << q.transpose();
    }
}

TEST(Dynamics, PotentialEnergyGradientIsGravityTorque) {
    test::Sampler sampler(13);
    const RobotModel model(test::lopsided_arm());
    const double h = 1e-6;
    for (int i = 0; i < 1000; ++i) {
        const Vec2 q = sampler.uniform2(-kPi, kPi);
        Vec2 grad;
        for (int k = 0; k < 2; ++k)
            grad[k] = (potential_energy(model, q + h * Vec2::Unit(k)) - potential_energy(model, q - h * Vec2::Unit(k))) / (2.0 * h);
        ASSERT_LT((grad - gravity_torque(model, q)).norm(), 1e-7);
    }
}

TEST(Dynamics, KineticEnergyIsTheSumOverBodies) {
    // T = sum 1/2 m v_com^2 + 1/2 I w^2, with the payload as a point mass, from FK velocities.
    const RobotParameters p = test::lopsided_arm();
    const RobotModel model(p);
    const Vec2 q(0.4, -1.1), qd(1.7, -2.3);
    const Vec2 u1(std::cos(q[0]), std::sin(q[0])), u12(std::cos(q[0] + q[1]), std::sin(q[0] + q[1]));
    const double w1 = qd[0], w2 = qd[0] + qd[1];
    const Vec2 v_c1 = w1 * perp(p.links[0].com * u1);
    const Vec2 v_e = w1 * perp(p.links[0].length * u1);
    const Vec2 v_c2 = v_e + w2 * perp(p.links[1].com * u12);
    const Vec2 v_t = v_e + w2 * perp(p.links[1].length * u12);
    const double t = 0.5 * (p.links[0].mass * v_c1.squaredNorm() + p.links[0].inertia * w1 * w1 +
                            p.links[1].mass * v_c2.squaredNorm() + p.links[1].inertia * w2 * w2 +
                            p.payload * v_t.squaredNorm());
    EXPECT_NEAR(kinetic_energy(model, q, qd), t, 1e-13);
    EXPECT_LT((v_t - tip_velocity(model, q, qd)).norm(), 1e-14);
}

}  // namespace
}  // namespace scarasim
