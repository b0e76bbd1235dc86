// The analysis the verbs print, against computations that do not share its derivation: the Jacobian's
// SVD against finite differences of FK and Eigen's JacobiSVD, the dynamics against a Newton–Euler
// recursion written here, forward(inverse(qdd)) = qdd, and the numerical IK over random starts.
#include <gtest/gtest.h>

#include <cmath>

#include "scarasim/model/dynamics.hpp"
#include "scarasim/model/dynamics_terms.hpp"
#include "scarasim/model/jacobian_analysis.hpp"
#include "scarasim/model/kinematics.hpp"
#include "test_support.hpp"

namespace scarasim {
namespace {

// ---------------------------------------------------------------- Jacobian

TEST(JacobianAnalysis, JEqualsFiniteDifferencesOfFkAndTheSvdReconstructsIt) {
    const RobotModel model(test::lopsided_arm());
    test::Sampler sampler(161);
    const double h = 1e-6;
    for (int i = 0; i < 2000; ++i) {
        const Vec2 q = sampler.uniform2(-kPi, kPi);
        const JacobianAnalysis a = analyse_jacobian(model, q);
        Mat2 fd;
        for (int k = 0; k < 2; ++k) {
            const Vec2 dq = Vec2::Unit(k) * h;
            fd.col(k) = (tip_position(model, q + dq) - tip_position(model, q - dq)) / (2.0 * h);
        }
        ASSERT_LT((a.j - fd).cwiseAbs().maxCoeff(), 1e-8) << "q = " << q.transpose();
        // The determinant of the finite-difference Jacobian, and |det| as the manipulability.
        ASSERT_NEAR(a.det, fd.determinant(), 1e-8);
        ASSERT_NEAR(a.manipulability, std::abs(fd.determinant()), 1e-8);
        // An independent SVD (Eigen's Jacobi rotations) gives the same singular values.
        const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Eigen::MatrixXd(a.j), Eigen::ComputeFullU | Eigen::ComputeFullV);
        ASSERT_NEAR(a.singular_values[0], svd.singularValues()[0], 1e-12);
        ASSERT_NEAR(a.singular_values[1], svd.singularValues()[1], 1e-12);
        // U and V orthonormal, J v_i = sigma_i u_i, and U S V^T = J.
        const Mat2& u = a.task_directions;
        const Mat2& v = a.joint_directions;
        ASSERT_LT((u.transpose() * u - Mat2::Identity()).norm(), 1e-12);
        ASSERT_LT((v.transpose() * v - Mat2::Identity()).norm(), 1e-12);
        for (int k = 0; k < 2; ++k)
            ASSERT_LT((a.j * v.col(k) - a.singular_values[k] * u.col(k)).norm(), 1e-12) << "q = " << q.transpose();
        ASSERT_LT((u * a.singular_values.asDiagonal() * v.transpose() - a.j).norm(), 1e-12);
        // The damped inverse as V diag(sigma / (sigma^2 + lambda^2)) U^T from Eigen's factors.
        const double l2 = a.damping * a.damping;
        Mat2 d = Mat2::Zero();
        for (int k = 0; k < 2; ++k) {
            const double s = svd.singularValues()[k];
            d += (s / (s * s + l2)) * Vec2(svd.matrixV().col(k)) * Vec2(svd.matrixU().col(k)).transpose();
        }
        ASSERT_LT((a.damped_inverse - d).norm(), 1e-9 * (1.0 + d.norm()));
        if (a.inverse) {
            ASSERT_FALSE(a.singular);
            ASSERT_LT((*a.inverse * fd - Mat2::Identity()).norm(), 1e-6);
            ASSERT_NEAR(a.condition, svd.singularValues()[0] / svd.singularValues()[1], 1e-9 * a.condition);
        }
    }
}

TEST(JacobianAnalysis, SingularStretchedAndFoldedWithTheStatedThreshold) {
    const RobotModel model(test::preset_parameters());  // L1 0.30, L2 0.25
    for (double q2 : {0.0, kPi, -kPi, 1e-5}) {
        const JacobianAnalysis a = analyse_jacobian(model, Vec2(0.3, q2));
        EXPECT_TRUE(a.singular) << q2;
        EXPECT_FALSE(a.inverse.has_value()) << q2;
        EXPECT_LT(a.singular_values[1], kSingularThreshold);
        // Stretched or folded, the tip moves only perpendicular to the arm: the large direction u_1 is
        // perpendicular to the line base-tip; the small one u_2 along it.
        const Vec2 tip = tip_position(model, Vec2(0.3, q2));
        EXPECT_NEAR(std::abs(a.task_directions.col(1).dot(tip.normalized())), 1.0, 1e-4) << q2;
        // The damped inverse is finite and bounded by 1 / (2 lambda) in norm.
        EXPECT_TRUE(a.damped_inverse.allFinite());
        EXPECT_LE(a.damped_inverse.norm(), 1.0 / (2.0 * a.damping) * std::sqrt(2.0) + 1e-9);
    }
    // sin q2 = 1: sigma_min by hand. J at q = (0, 90 deg): [[-0.25, -0.25], [0.30, 0]], det 0.075.
    const JacobianAnalysis a = analyse_jacobian(model, Vec2(0.0, kPi / 2));
    EXPECT_NEAR(a.det, 0.30 * 0.25, 1e-15);
    // J J^T = [[0.125, -0.075], [-0.075, 0.09]]: sigma^2 = (0.215 +- sqrt(0.215^2 - 4 * 0.075^2)) / 2.
    const double t = 0.215, disc = std::sqrt(t * t - 4 * 0.075 * 0.075);
    EXPECT_NEAR(a.singular_values[0], std::sqrt((t + disc) / 2), 1e-12);
    EXPECT_NEAR(a.singular_values[1], std::sqrt((t - disc) / 2), 1e-12);
    EXPECT_FALSE(a.singular);
}

// ---------------------------------------------------------------- dynamics by Newton–Euler

Vec2 unit(double angle) { return Vec2(std::cos(angle), std::sin(angle)); }
Vec2 perp(const Vec2& v) { return Vec2(-v.y(), v.x()); }
double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

struct NewtonEuler {
    Vec2 tau;        // joint torques without friction [N m]
    double kinetic;  // [J]
    double potential;
};

// The arm as three bodies: link 1, link 2 and the payload as a point mass at the tip; velocities and
// accelerations outwards, forces and moments inwards (moments about each joint, which is allowed for
// any point when the centre's absolute acceleration is used: M_P = I alpha + (r_c - P) x m a_c).
NewtonEuler newton_euler(const RobotParameters& p, const Vec2& q, const Vec2& qd, const Vec2& qdd) {
    const Link& l1 = p.links[0];
    const Link& l2 = p.links[1];
    const Vec2 g = p.gravity;
    const Vec2 u1 = unit(q[0]), u12 = unit(q[0] + q[1]);
    const double w1 = qd[0], w2 = qd[0] + qd[1], a1 = qdd[0], a2 = qdd[0] + qdd[1];
    const Vec2 c1 = l1.com * u1, e = l1.length * u1, c2 = e + l2.com * u12, tip = e + l2.length * u12;
    const Vec2 v_c1 = l1.com * w1 * perp(u1), v_e = l1.length * w1 * perp(u1);
    const Vec2 v_c2 = v_e + l2.com * w2 * perp(u12), v_tip = v_e + l2.length * w2 * perp(u12);
    const Vec2 acc_c1 = l1.com * (a1 * perp(u1) - w1 * w1 * u1);
    const Vec2 acc_e = l1.length * (a1 * perp(u1) - w1 * w1 * u1);
    const Vec2 acc_c2 = acc_e + l2.com * (a2 * perp(u12) - w2 * w2 * u12);
    const Vec2 acc_tip = acc_e + l2.length * (a2 * perp(u12) - w2 * w2 * u12);
    // Link 2 and the payload: the force the elbow joint exerts on them, and the torque of joint 2.
    const Vec2 f_c2 = l2.mass * (acc_c2 - g), f_tip = p.payload * (acc_tip - g);
    const Vec2 f2 = f_c2 + f_tip;
    const double tau2 = l2.inertia * a2 + cross(c2 - e, f_c2) + cross(tip - e, f_tip);
    // Link 1: about the base, with the reaction of link 2 at the elbow.
    const double tau1 = l1.inertia * a1 + cross(c1, l1.mass * (acc_c1 - g)) + cross(e, f2) + tau2;
    NewtonEuler r;
    r.tau = Vec2(tau1, tau2);
    r.kinetic = 0.5 * (l1.mass * v_c1.squaredNorm() + l1.inertia * w1 * w1 + l2.mass * v_c2.squaredNorm() +
                       l2.inertia * w2 * w2 + p.payload * v_tip.squaredNorm());
    r.potential = -(l1.mass * c1 + l2.mass * c2 + p.payload * tip).dot(g);
    return r;
}

Vec2 friction_by_hand(const RobotParameters& p, const Vec2& qd) {
    Vec2 f;
    for (int k = 0; k < 2; ++k)
        f[k] = p.friction.viscous[k] * qd[k] + p.friction.coulomb[k] * std::tanh(qd[k] / p.friction.coulomb_smoothing);
    return f;
}

RobotParameters with_friction(RobotParameters p) {
    p.friction.viscous = Vec2(0.7, 0.2);
    p.friction.coulomb = Vec2(0.4, 0.15);
    return p;
}

TEST(DynamicsTerms, EveryTermAgreesWithNewtonEuler) {
    for (const RobotParameters& p : {test::lopsided_arm(), with_friction(test::seed_vertical_arm()), test::preset_parameters()}) {
        const RobotModel model(p);
        test::Sampler sampler(162);
        for (int i = 0; i < 500; ++i) {
            const Vec2 q = sampler.uniform2(-kPi, kPi), qd = sampler.uniform2(-3, 3), qdd = sampler.uniform2(-10, 10);
            const DynamicsTerms t = dynamics_terms(model, q, qd);
            RobotParameters no_gravity = p;
            no_gravity.gravity = Vec2::Zero();
            // M column k: the torque for qdd = e_k at rest without gravity; b: the torque at qdd = 0
            // without gravity; g: the torque at rest with gravity alone.
            for (int k = 0; k < 2; ++k) {
                const Vec2 column = newton_euler(no_gravity, q, Vec2::Zero(), Vec2::Unit(k)).tau;
                ASSERT_LT((t.mass.col(k) - column).norm(), 1e-12) << "q = " << q.transpose();
            }
            ASSERT_LT((t.bias - newton_euler(no_gravity, q, qd, Vec2::Zero()).tau).norm(), 1e-11) << "q = " << q.transpose();
            ASSERT_LT((t.coriolis * qd - t.bias).norm(), 1e-12);
            ASSERT_LT((t.gravity - newton_euler(p, q, Vec2::Zero(), Vec2::Zero()).tau).norm(), 1e-11) << "q = " << q.transpose();
            ASSERT_LT((t.friction - friction_by_hand(p, qd)).norm(), 1e-13);
            const NewtonEuler ne = newton_euler(p, q, qd, qdd);
            ASSERT_NEAR(t.kinetic_energy, ne.kinetic, 1e-12);
            ASSERT_NEAR(t.potential_energy, ne.potential, 1e-12);
            // The whole equation: tau = M qdd + b + g + tau_f.
            const Vec2 tau = inverse_dynamics(model, q, qd, qdd);
            ASSERT_LT((tau - (ne.tau + friction_by_hand(p, qd))).norm(), 1e-10) << "q = " << q.transpose();
            ASSERT_LT((tau - (t.mass * qdd + t.bias + t.gravity + t.friction)).norm(), 1e-10);
        }
    }
}

TEST(DynamicsTerms, ForwardOfInverseReturnsTheAcceleration) {
    const RobotModel model(with_friction(test::lopsided_arm()));
    test::Sampler sampler(163);
    for (int i = 0; i < 2000; ++i) {
        const Vec2 q = sampler.uniform2(-kPi, kPi), qd = sampler.uniform2(-5, 5), qdd = sampler.uniform2(-50, 50);
        const Vec2 back = forward_dynamics(model, q, qd, inverse_dynamics(model, q, qd, qdd));
        ASSERT_LT((back - qdd).norm(), 1e-9 * (1.0 + qdd.norm())) << "q = " << q.transpose() << " qd = " << qd.transpose();
    }
}

// ---------------------------------------------------------------- numerical IK

// The in-limit closed-form solutions of p (none, one or two).
std::vector<Vec2> in_limit_solutions(const RobotModel& model, const Vec2& p) {
    std::vector<Vec2> out;
    for (const IkSolution& s : inverse_kinematics(model, p))
        if (s.ok()) out.push_back(s.q);
    return out;
}

TEST(NumericalIk, ReachesEveryInLimitTargetFromAnyStart) {
    // 10 000 random (start, target) pairs per preset, the targets FK of random in-limit joint angles.
    // Before restarts the descent stopped at a joint limit for 19.8 % of them.
    for (const Preset& preset : presets()) {
        const RobotModel model(preset.parameters);
        test::Sampler sampler(164);
        const Vec2 lo = model.q_min(), hi = model.q_max();
        int restarted = 0;
        for (int i = 0; i < 10000; ++i) {
            const Vec2 q_true(sampler.uniform(lo[0], hi[0]), sampler.uniform(lo[1], hi[1]));
            const Vec2 start(sampler.uniform(lo[0], hi[0]), sampler.uniform(lo[1], hi[1]));
            const Vec2 p = tip_position(model, q_true);
            const NumericalIkResult r = inverse_kinematics_numerical(model, p, start);
            ASSERT_TRUE(r.converged) << preset.name << ": p = " << p.transpose() << " start = " << start.transpose()
                                     << " error " << r.error << " " << to_string(r.status);
            ASSERT_EQ(r.status, NumericalIkStatus::converged);
            ASSERT_LE((tip_position(model, r.q) - p).norm(), 1e-13);
            ASSERT_TRUE(within_joint_limits(model, r.q, 0.0));
            double nearest = INFINITY;
            for (const Vec2& s : in_limit_solutions(model, p)) nearest = std::min(nearest, (s - r.q).norm());
            ASSERT_LT(nearest, 1e-6) << "p = " << p.transpose() << " start = " << start.transpose();
            restarted += r.restarts > 0;
        }
        EXPECT_GT(restarted, 1000) << "the restarts are what this test is about";  // ~2000 of 10 000 need one
    }
}

TEST(NumericalIk, TargetsAtTheEdgesOfTheJointRangesAndTheReach) {
    const RobotModel model(test::preset_parameters());
    test::Sampler sampler(165);
    const Vec2 lo = model.q_min(), hi = model.q_max();
    for (int i = 0; i < 4000; ++i) {
        Vec2 q_true(sampler.uniform(lo[0], hi[0]), sampler.uniform(lo[1], hi[1]));
        switch (i % 4) {
            case 0: q_true[1] = sampler.uniform(-1e-4, 1e-4); break;    // nearly stretched
            case 1: q_true[0] = i % 8 == 1 ? lo[0] : hi[0]; break;      // q1 at a limit
            case 2: q_true[1] = i % 8 == 2 ? lo[1] : hi[1]; break;      // q2 at a limit
            default: q_true = Vec2(i % 8 == 3 ? lo[0] : hi[0], i % 16 < 8 ? lo[1] : hi[1]);  // a corner
        }
        const Vec2 start(sampler.uniform(lo[0], hi[0]), sampler.uniform(lo[1], hi[1]));
        const NumericalIkResult r = inverse_kinematics_numerical(model, tip_position(model, q_true), start);
        ASSERT_TRUE(r.converged) << "q_true = " << q_true.transpose() << " start = " << start.transpose();
        ASSERT_TRUE(within_joint_limits(model, r.q, 0.0));
    }
}

TEST(NumericalIk, SaysWhyWhenThereIsNoInLimitSolution) {
    const RobotModel model(test::preset_parameters());
    EXPECT_EQ(inverse_kinematics_numerical(model, Vec2(0.7, 0.0), Vec2::Zero()).status, NumericalIkStatus::beyond_reach);
    EXPECT_EQ(inverse_kinematics_numerical(model, Vec2(0.01, 0.0), Vec2::Zero()).status, NumericalIkStatus::inside_inner_hole);
    // Joint 1 limited to +-10 deg: a point straight ahead of the base at 90 deg is out of its reach in
    // both elbows, although inside the annulus.
    RobotParameters narrow = test::preset_parameters();
    narrow.q_min = Vec2(deg_to_rad(-10.0), deg_to_rad(-150.0));
    narrow.q_max = Vec2(deg_to_rad(10.0), deg_to_rad(150.0));
    const RobotModel tight(narrow);
    const NumericalIkResult r = inverse_kinematics_numerical(tight, Vec2(0.0, -0.4), Vec2::Zero());
    EXPECT_FALSE(r.converged);
    EXPECT_EQ(r.status, NumericalIkStatus::outside_joint_limit);
    EXPECT_TRUE(within_joint_limits(tight, r.q, 0.0));
    EXPECT_EQ(r.restarts, 16);  // every seed: q1 at 4 places (the bearing, -90 deg, is beyond the limits) x q2 at 4
}

TEST(NumericalIk, TheTraceIsTheDescent) {
    const RobotModel model(test::preset_parameters());
    std::vector<NumericalIkIteration> trace;
    NumericalIkOptions options;
    options.trace = &trace;
    // A start whose own descent stalls at the q1 limit (the righty solution is beyond it): a restart.
    const Vec2 p(-0.35, -0.05), from = deg_to_rad(Vec2(-130.0, 60.0));
    const NumericalIkResult r = inverse_kinematics_numerical(model, p, from, options);
    ASSERT_TRUE(r.converged);
    ASSERT_GE(r.restarts, 1);
    int steps = 0, starts = 0;
    double previous = INFINITY;
    for (const NumericalIkIteration& it : trace) {
        if (it.is_start) {
            ++starts;
            previous = it.error;
            EXPECT_EQ(it.step, Vec2::Zero());
            continue;
        }
        ++steps;
        EXPECT_EQ(it.iteration, steps);
        // Accepted steps lower the error; rejected ones leave it; the error is the tip's at q.
        EXPECT_LE(it.error, previous);
        if (!it.accepted) {
            EXPECT_EQ(it.error, previous);
        }
        EXPECT_NEAR(it.error, (p - tip_position(model, it.q)).norm(), 1e-15);
        EXPECT_LE(it.step.norm(), options.max_step + 1e-12);
        EXPECT_TRUE(within_joint_limits(model, it.q, 0.0));
        previous = it.error;
    }
    EXPECT_EQ(steps, r.iterations);
    EXPECT_EQ(starts, r.restarts + 1);
    EXPECT_EQ(trace.front().q, from);
    EXPECT_EQ(trace.back().q, r.q);
    EXPECT_EQ(trace.back().error, r.error);
}

}  // namespace
}  // namespace scarasim
