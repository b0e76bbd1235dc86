// The control laws (sim/controller): Controller::torque for none, feedforward, pd and computed_torque
// against the formulas of controller.hpp evaluated here with dynamics written out in this file from
// README's equations (M, b, g of the two-link arm, the payload merged into link 2, smoothed friction) -
// scarasim's dynamics are not called. That reference is itself checked against a second, generic
// formulation (Jacobians of the centres of mass, Christoffel symbols of M, the payload as its own point
// mass). Then a controller whose model differs from the plant (it does not know the payload), and
// torque saturation through ArmOde::applied_torque and ArmOde::rhs.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "scarasim/io/task_file.hpp"
#include "scarasim/motion/planner.hpp"
#include "scarasim/sim/simulation.hpp"
#include "test_support.hpp"

namespace scarasim {
namespace {

// ------------------------------------------------------------------ the reference dynamics

struct Dyn {
    Mat2 M;
    Vec2 b, g, f;
};

// README, "Physics": tau = M(q) qdd + b(q, qd) + g(q) + tau_f(qd) with
//   M11 = I1 + I2 + m1 lg1^2 + m2 (L1^2 + lg2^2 + 2 L1 lg2 cos q2), M12 = I2 + m2 (lg2^2 + L1 lg2 cos q2),
//   M22 = I2 + m2 lg2^2, b = [-h qd2 (2 qd1 + qd2), h qd1^2], h = m2 L1 lg2 sin q2,
//   g(q) = -sum_k m_k J_com,k(q)^T g_vec, the payload a point mass at the tip merged into link 2,
//   tau_f = F_v qd + F_c tanh(qd / eps).
Dyn readme_dynamics(const RobotParameters& p, const Vec2& q, const Vec2& qd) {
    const double L1 = p.links[0].length, lg1 = p.links[0].com, m1 = p.links[0].mass, I1 = p.links[0].inertia;
    const double L2 = p.links[1].length, mp = p.payload;
    // Link 2 and the payload as one rigid body: mass, centre and inertia about that centre.
    const double m2 = p.links[1].mass + mp;
    const double lg2 = (p.links[1].mass * p.links[1].com + mp * L2) / m2;
    const double I2 = p.links[1].inertia + p.links[1].mass * std::pow(p.links[1].com - lg2, 2) + mp * std::pow(L2 - lg2, 2);
    const double c2 = std::cos(q[1]), s2 = std::sin(q[1]);
    Dyn d;
    d.M(0, 0) = I1 + I2 + m1 * lg1 * lg1 + m2 * (L1 * L1 + lg2 * lg2 + 2 * L1 * lg2 * c2);
    d.M(0, 1) = d.M(1, 0) = I2 + m2 * (lg2 * lg2 + L1 * lg2 * c2);
    d.M(1, 1) = I2 + m2 * lg2 * lg2;
    const double h = m2 * L1 * lg2 * s2;
    d.b = Vec2(-h * qd[1] * (2 * qd[0] + qd[1]), h * qd[0] * qd[0]);
    const double s1 = std::sin(q[0]), c1 = std::cos(q[0]), s12 = std::sin(q[0] + q[1]), c12 = std::cos(q[0] + q[1]);
    Mat2 J1, J2;  // Jacobians of the centres of mass
    J1 << -lg1 * s1, 0, lg1 * c1, 0;
    J2 << -L1 * s1 - lg2 * s12, -lg2 * s12, L1 * c1 + lg2 * c12, lg2 * c12;
    d.g = -(m1 * J1.transpose() * p.gravity + m2 * J2.transpose() * p.gravity);
    const Friction& fr = p.friction;
    for (int j = 0; j < 2; ++j) d.f[j] = fr.viscous[j] * qd[j] + fr.coulomb[j] * std::tanh(qd[j] / fr.coulomb_smoothing);
    return d;
}

// The same from first principles, to check the reference: three bodies (link 1, link 2, the payload as
// a point at the tip), M = sum m J^T J + rotational terms, b_i = sum_jk Gamma_ijk qd_j qd_k with the
// Christoffel symbols of M (its derivative by central differences), g = -sum m J^T g_vec.
Mat2 generic_mass_matrix(const RobotParameters& p, const Vec2& q) {
    const double L1 = p.links[0].length, L2 = p.links[1].length;
    auto jac = [&](double r1, double r2) {  // a point r1 along link 1 (r2 = 0) or at r2 along link 2 (r1 = L1)
        Mat2 J;
        J << -r1 * std::sin(q[0]) - r2 * std::sin(q[0] + q[1]), -r2 * std::sin(q[0] + q[1]),
            r1 * std::cos(q[0]) + r2 * std::cos(q[0] + q[1]), r2 * std::cos(q[0] + q[1]);
        return J;
    };
    const Mat2 J1 = jac(p.links[0].com, 0), J2 = jac(L1, p.links[1].com), Jp = jac(L1, L2);
    Mat2 rot1, rot2;
    rot1 << 1, 0, 0, 0;  // link 1 turns at qd1, link 2 at qd1 + qd2
    rot2 << 1, 1, 1, 1;
    return p.links[0].mass * J1.transpose() * J1 + p.links[0].inertia * rot1 + p.links[1].mass * J2.transpose() * J2 +
           p.links[1].inertia * rot2 + p.payload * Jp.transpose() * Jp;
}

Dyn generic_dynamics(const RobotParameters& p, const Vec2& q, const Vec2& qd) {
    Dyn d;
    d.M = generic_mass_matrix(p, q);
    const double e = 1e-6;
    Mat2 dM[2];
    for (int k = 0; k < 2; ++k) {
        Vec2 a = q, b = q;
        a[k] += e;
        b[k] -= e;
        dM[k] = (generic_mass_matrix(p, a) - generic_mass_matrix(p, b)) / (2 * e);
    }
    for (int i = 0; i < 2; ++i) {
        d.b[i] = 0;
        for (int j = 0; j < 2; ++j)
            for (int k = 0; k < 2; ++k) d.b[i] += 0.5 * (dM[k](i, j) + dM[j](i, k) - dM[i](j, k)) * qd[j] * qd[k];
    }
    // Gravity: -dU/dq with U = -sum m p_com . g_vec, by central differences.
    auto U = [&](const Vec2& x) {
        const double L1 = p.links[0].length, L2 = p.links[1].length;
        const Vec2 e1(std::cos(x[0]), std::sin(x[0])), e12(std::cos(x[0] + x[1]), std::sin(x[0] + x[1]));
        const Vec2 c1 = p.links[0].com * e1, c2 = L1 * e1 + p.links[1].com * e12, tip = L1 * e1 + L2 * e12;
        return -(p.links[0].mass * c1 + p.links[1].mass * c2 + p.payload * tip).dot(p.gravity);
    };
    for (int k = 0; k < 2; ++k) {
        Vec2 a = q, b = q;
        a[k] += e;
        b[k] -= e;
        d.g[k] = (U(a) - U(b)) / (2 * e);
    }
    d.f = readme_dynamics(p, q, qd).f;
    return d;
}

// ------------------------------------------------------------------ the arms and the reference motion

RobotParameters plant_arm() {
    RobotParameters p = test::lopsided_arm();  // gravity at an angle, a 1.3 kg payload, off-centre masses
    p.friction.viscous = Vec2(0.3, 0.2);
    p.friction.coulomb = Vec2(0.5, 0.25);
    p.friction.coulomb_smoothing = 0.05;
    return p;
}

// A joint move and a line, planned: a reference with non-zero qd and qdd on both joints.
Trajectory reference_motion(const RobotModel& model) {
    const Task task = parse_task(R"(start: {q: [-20, 30]}
motion:
  - {type: joint, to: {q: [40, 75]}, duration: 0.8, profile: quintic}
  - {type: line, to: [0.25, 0.35], duration: 0.7}
simulate: {duration: 1.5}
)", "control.yaml", TaskFormat::yaml);
    return plan_motion(model, resolve_start(model, task.start), task.motion);
}

struct State {
    double t;
    Vec2 q, qd;
};

// States near and away from the reference, during both segments and before and after the motion.
std::vector<State> states() {
    test::Sampler s(42);
    std::vector<State> out;
    for (double t : {-0.1, 0.0, 0.13, 0.4, 0.61, 0.8, 0.95, 1.2, 1.49, 2.0})
        for (int k = 0; k < 4; ++k) out.push_back({t, s.uniform2(-2.0, 2.0), s.uniform2(-3.0, 3.0)});
    return out;
}

::testing::AssertionResult near(const Vec2& actual, const Vec2& expected, double rel) {
    const double tol = rel * std::max(1.0, expected.cwiseAbs().maxCoeff());
    if ((actual - expected).cwiseAbs().maxCoeff() <= tol) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "(" << actual.transpose() << ") against (" << expected.transpose()
                                         << "), difference " << (actual - expected).cwiseAbs().maxCoeff() << " > " << tol;
}

// ------------------------------------------------------------------ tests

TEST(ControlReference, ReadmeDynamicsAgreeWithFirstPrinciples) {
    test::Sampler s(3);
    for (const RobotParameters& p : {plant_arm(), test::seed_vertical_arm(), test::preset_parameters()}) {
        for (int k = 0; k < 50; ++k) {
            const Vec2 q = s.uniform2(-3.0, 3.0), qd = s.uniform2(-4.0, 4.0);
            const Dyn a = readme_dynamics(p, q, qd), b = generic_dynamics(p, q, qd);
            EXPECT_LT((a.M - b.M).cwiseAbs().maxCoeff(), 1e-13);
            EXPECT_TRUE(near(a.b, b.b, 1e-8)) << "b at q = " << q.transpose();
            EXPECT_TRUE(near(a.g, b.g, 1e-8)) << "g at q = " << q.transpose();
        }
    }
}

TEST(Control, TorqueOfEachLawIsItsFormula) {
    const RobotParameters p = plant_arm();
    const RobotModel model(p);
    const Trajectory reference = reference_motion(model);
    const Vec2 kp(400, 250), kd(40, 25);
    const Controller none(ControllerKind::none, model, kp, kd, &reference, Vec2::Zero());
    const Controller ff(ControllerKind::feedforward, model, kp, kd, &reference, Vec2::Zero());
    const Controller pd(ControllerKind::pd, model, kp, kd, &reference, Vec2::Zero());
    const Controller ct(ControllerKind::computed_torque, model, kp, kd, &reference, Vec2::Zero());
    EXPECT_EQ(ct.kind(), ControllerKind::computed_torque);
    EXPECT_TRUE(ct.has_reference());
    int moving = 0;
    for (const State& x : states()) {
        SCOPED_TRACE("t = " + std::to_string(x.t));
        const TrajectorySample r = reference.sample(x.t);
        const TrajectorySample cr = ct.reference(x.t);
        EXPECT_EQ(cr.q, r.q);
        EXPECT_EQ(cr.qd, r.qd);
        EXPECT_EQ(cr.qdd, r.qdd);
        moving += r.qd.norm() > 0.1 && r.qdd.norm() > 0.1;
        const Vec2 e = r.q - x.q, ed = r.qd - x.qd;
        const Dyn at_ref = readme_dynamics(p, r.q, r.qd), at_state = readme_dynamics(p, x.q, x.qd);

        EXPECT_EQ(none.torque(x.t, x.q, x.qd), Vec2::Zero());
        // feedforward: the plan's inverse-dynamics torque, whatever the state.
        EXPECT_TRUE(near(ff.torque(x.t, x.q, x.qd), at_ref.M * r.qdd + at_ref.b + at_ref.g + at_ref.f, 1e-12));
        // pd: Kp e + Kd ed + g(q), gravity compensation at the actual pose, no friction term.
        EXPECT_TRUE(near(pd.torque(x.t, x.q, x.qd), kp.cwiseProduct(e) + kd.cwiseProduct(ed) + at_state.g, 1e-12));
        // computed torque: M(q) (qdd_r + Kd ed + Kp e) + b(q, qd) + g(q) + tau_f(qd).
        const Vec2 v = r.qdd + kd.cwiseProduct(ed) + kp.cwiseProduct(e);
        EXPECT_TRUE(near(ct.torque(x.t, x.q, x.qd), at_state.M * v + at_state.b + at_state.g + at_state.f, 1e-12));
    }
    EXPECT_GT(moving, 10) << "the reference moves at most of the states";
    // On the reference itself the laws agree: pd is then g alone plus nothing, computed torque is feedforward.
    for (double t : {0.2, 0.5, 1.1}) {
        const TrajectorySample r = reference.sample(t);
        EXPECT_TRUE(near(ct.torque(t, r.q, r.qd), ff.torque(t, r.q, r.qd), 1e-12)) << t;
        EXPECT_TRUE(near(pd.torque(t, r.q, r.qd), readme_dynamics(p, r.q, r.qd).g, 1e-12)) << t;
    }
}

TEST(Control, WithoutAPlanTheReferenceIsTheRestPose) {
    const RobotParameters p = plant_arm();
    const RobotModel model(p);
    const Vec2 rest(0.3, -0.7), kp(100, 50), kd(10, 5);
    const Controller pd(ControllerKind::pd, model, kp, kd, nullptr, rest);
    const Controller ct(ControllerKind::computed_torque, model, kp, kd, nullptr, rest);
    const Controller ff(ControllerKind::feedforward, model, kp, kd, nullptr, rest);
    EXPECT_FALSE(pd.has_reference());
    for (const State& x : states()) {
        const TrajectorySample r = pd.reference(x.t);
        EXPECT_EQ(r.q, rest);
        EXPECT_EQ(r.qd, Vec2::Zero());
        EXPECT_EQ(r.qdd, Vec2::Zero());
        const Dyn d = readme_dynamics(p, x.q, x.qd);
        EXPECT_TRUE(near(pd.torque(x.t, x.q, x.qd), kp.cwiseProduct(rest - x.q) - kd.cwiseProduct(x.qd) + d.g, 1e-12));
        EXPECT_TRUE(near(ct.torque(x.t, x.q, x.qd), d.M * (kp.cwiseProduct(rest - x.q) - kd.cwiseProduct(x.qd)) + d.b + d.g + d.f, 1e-12));
        // Holding the rest pose: g(rest) (friction at rest is 0).
        EXPECT_TRUE(near(ff.torque(x.t, x.q, x.qd), readme_dynamics(p, rest, Vec2::Zero()).g, 1e-12));
    }
}

// The controller's own model (simulate.controller_model, e.g. without the payload): every law uses it,
// not the plant's; the plant's model is what the ODE integrates.
TEST(Control, AControllerModelThatDiffersFromThePlantIsTheOneUsed) {
    const RobotParameters plant_p = plant_arm();
    RobotParameters model_p = plant_p;
    model_p.payload = 0.0;                     // it does not know the payload
    model_p.links[1].mass *= 0.8;              // and misjudges link 2
    model_p.friction.viscous = Vec2::Zero();   // and ignores viscous friction
    const RobotModel plant(plant_p), model(model_p);
    const Trajectory reference = reference_motion(plant);
    const Vec2 kp(300, 300), kd(30, 30);
    for (ControllerKind kind : {ControllerKind::feedforward, ControllerKind::pd, ControllerKind::computed_torque}) {
        SCOPED_TRACE(to_string(kind));
        const Controller c(kind, model, kp, kd, &reference, Vec2::Zero());
        ArmOde ode(plant, c, false);
        double largest_difference = 0.0;
        for (const State& x : states()) {
            const TrajectorySample r = reference.sample(x.t);
            const Vec2 e = r.q - x.q, ed = r.qd - x.qd;
            auto law = [&](const RobotParameters& p) -> Vec2 {
                const Dyn at_ref = readme_dynamics(p, r.q, r.qd), at_state = readme_dynamics(p, x.q, x.qd);
                switch (kind) {
                    case ControllerKind::feedforward: return at_ref.M * r.qdd + at_ref.b + at_ref.g + at_ref.f;
                    case ControllerKind::pd: return kp.cwiseProduct(e) + kd.cwiseProduct(ed) + at_state.g;
                    default: return at_state.M * (r.qdd + kd.cwiseProduct(ed) + kp.cwiseProduct(e)) + at_state.b + at_state.g + at_state.f;
                }
            };
            const Vec2 tau = c.torque(x.t, x.q, x.qd);
            EXPECT_TRUE(near(tau, law(model_p), 1e-12)) << "with the controller's model";
            largest_difference = std::max(largest_difference, (law(model_p) - law(plant_p)).cwiseAbs().maxCoeff());
            // The plant has no torque limit here: applied = commanded, and the ODE is the plant's forward dynamics.
            EXPECT_EQ(ode.applied_torque(x.t, x.q, x.qd), tau);
            const double y[4] = {x.q[0], x.q[1], x.qd[0], x.qd[1]};
            double ydot[4];
            ode.rhs(x.t, y, ydot);
            const Dyn d = readme_dynamics(plant_p, x.q, x.qd);
            const Vec2 qdd = d.M.inverse() * (tau - d.b - d.g - d.f);
            EXPECT_EQ(ydot[0], x.qd[0]);
            EXPECT_EQ(ydot[1], x.qd[1]);
            EXPECT_TRUE(near(Vec2(ydot[2], ydot[3]), qdd, 1e-10)) << "qdd of the plant, payload included";
        }
        EXPECT_GT(largest_difference, 0.1) << "the two models give visibly different torques";
    }
}

TEST(Control, SaturationClampsEachJointToThePlantsMaxTorque) {
    RobotParameters plant_p = plant_arm();
    plant_p.max_torque = Vec2(30.0, 10.0);
    const RobotModel plant(plant_p);
    RobotParameters model_p = plant_p;
    model_p.max_torque.reset();  // the controller's model has no limit: only the plant's counts
    const RobotModel model(model_p);
    const Trajectory reference = reference_motion(plant);
    const Controller c(ControllerKind::computed_torque, model, Vec2(2000, 2000), Vec2(100, 100), &reference, Vec2::Zero());
    ArmOde ode(plant, c, false);
    int clamped[2] = {0, 0}, free_[2] = {0, 0};
    std::vector<State> xs = states();
    for (double t = 0.0; t <= 1.5; t += 0.05) {  // and on the reference, where the torque is moderate
        const TrajectorySample r = reference.sample(t);
        xs.push_back({t, r.q, r.qd});
    }
    for (const State& x : xs) {
        const Vec2 commanded = c.torque(x.t, x.q, x.qd);
        const Vec2 applied = ode.applied_torque(x.t, x.q, x.qd);
        for (int j = 0; j < 2; ++j) {
            const double limit = (*plant_p.max_torque)[j];
            const double expected = commanded[j] > limit ? limit : commanded[j] < -limit ? -limit : commanded[j];
            EXPECT_EQ(applied[j], expected) << "joint " << j + 1 << ", commanded " << commanded[j];
            ++(std::abs(commanded[j]) > limit ? clamped : free_)[j];
        }
        EXPECT_EQ(ode.saturate(commanded), applied);
        // The ODE integrates the applied (clamped) torque.
        const double y[4] = {x.q[0], x.q[1], x.qd[0], x.qd[1]};
        double ydot[4];
        ode.rhs(x.t, y, ydot);
        const Dyn d = readme_dynamics(plant_p, x.q, x.qd);
        EXPECT_TRUE(near(Vec2(ydot[2], ydot[3]), d.M.inverse() * (applied - d.b - d.g - d.f), 1e-10));
    }
    for (int j = 0; j < 2; ++j) {
        EXPECT_GT(clamped[j], 3) << "joint " << j + 1 << " saturates at some states";
        EXPECT_GT(free_[j], 0) << "joint " << j + 1 << " is within its limit at some";
    }
    // Exactly at the limit and beyond, each sign; without a limit nothing is clamped.
    EXPECT_EQ(ode.saturate(Vec2(30.0, -10.0)), Vec2(30.0, -10.0));
    EXPECT_EQ(ode.saturate(Vec2(1e9, -1e9)), Vec2(30.0, -10.0));
    EXPECT_EQ(ode.saturate(Vec2(-31.0, 9.999)), Vec2(-30.0, 9.999));
    const ArmOde unlimited(model, c, false);
    EXPECT_EQ(unlimited.saturate(Vec2(1e9, -1e9)), Vec2(1e9, -1e9));
}

}  // namespace
}  // namespace scarasim
