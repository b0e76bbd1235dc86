#include <gtest/gtest.h>

#include <cmath>

#include "scarasim/model/kinematics.hpp"
#include "test_support.hpp"

namespace scarasim {
namespace {

RobotModel wide_model(const std::string& preset = "irb910sc-0.55") {
    RobotParameters p = test::preset_parameters(preset);
    p.q_min = Vec2::Constant(-kPi);
    p.q_max = Vec2::Constant(kPi);
    return RobotModel(p);
}

TEST(ForwardKinematics, HandValues) {
    const RobotModel model = wide_model();
    // q = (90, -90) deg: elbow straight up at (0, 0.30), link 2 along +x.
    const ArmPose pose = forward_kinematics(model, deg_to_rad(Vec2(90.0, -90.0)));
    EXPECT_NEAR(pose.elbow.x(), 0.0, 1e-15);
    EXPECT_NEAR(pose.elbow.y(), 0.30, 1e-15);
    EXPECT_NEAR(pose.tip.x(), 0.25, 1e-15);
    EXPECT_NEAR(pose.tip.y(), 0.30, 1e-15);
    // q = (30, 45) deg: x = 0.3 cos 30 + 0.25 cos 75, y = 0.3 sin 30 + 0.25 sin 75.
    const Vec2 tip = tip_position(model, deg_to_rad(Vec2(30.0, 45.0)));
    EXPECT_NEAR(tip.x(), 0.3 * std::sqrt(3.0) / 2.0 + 0.25 * (std::sqrt(6.0) - std::sqrt(2.0)) / 4.0, 1e-15);
    EXPECT_NEAR(tip.y(), 0.15 + 0.25 * (std::sqrt(6.0) + std::sqrt(2.0)) / 4.0, 1e-15);
}

TEST(ForwardKinematics, ClosedFormAgreesWithDhProduct) {
    const RobotModel model = wide_model();
    test::Sampler sampler(11);
    for (int i = 0; i < 2000; ++i) {
        const Vec2 q = sampler.uniform2(-2.0 * kPi, 2.0 * kPi);
        const Mat4 t = forward_kinematics_dh(model, q);
        const Vec2 tip = tip_position(model, q);
        ASSERT_NEAR(t(0, 3), tip.x(), 1e-14) << "q = " << q.transpose();
        ASSERT_NEAR(t(1, 3), tip.y(), 1e-14) << "q = " << q.transpose();
        ASSERT_NEAR(t(2, 3), 0.0, 1e-15);
        // Orientation of the tip frame: rotation by q1 + q2 about z.
        ASSERT_NEAR(std::atan2(t(1, 0), t(0, 0)), wrap_angle(q[0] + q[1]), 1e-12);
        const Vec2 elbow = dh_transform(model.l1(), 0.0, 0.0, q[0]).block<2, 1>(0, 3);
        ASSERT_LT((elbow - forward_kinematics(model, q).elbow).norm(), 1e-15);
    }
}

TEST(InverseKinematics, FkOfIkReturnsThePointForBothElbows) {
    for (const char* preset : {"irb910sc-0.45", "irb910sc-0.55", "irb910sc-0.65"}) {
        const RobotModel model = wide_model(preset);
        test::Sampler sampler(2024);
        int solved = 0;
        for (int i = 0; i < 5000; ++i) {
            // Uniform in the annulus (area-uniform radius).
            const double r2lo = std::pow(model.inner_radius(), 2), r2hi = std::pow(model.reach(), 2);
            const double r = std::sqrt(sampler.uniform(r2lo, r2hi));
            const double phi = sampler.uniform(-kPi, kPi);
            const Vec2 p(r * std::cos(phi), r * std::sin(phi));
            for (const IkSolution& s : inverse_kinematics(model, p)) {
                ASSERT_TRUE(s.ok()) << preset << " p = " << p.transpose() << " " << s.describe();
                ASSERT_LT((tip_position(model, s.q) - p).norm(), 1e-12) << preset << " p = " << p.transpose();
                if (s.elbow == Elbow::righty) ASSERT_GE(s.q[1], 0.0);
                else ASSERT_LE(s.q[1], 0.0);
                ++solved;
            }
        }
        EXPECT_EQ(solved, 10000);
    }
}

TEST(InverseKinematics, RecoversTheJointAnglesThatMadeThePoint) {
    const RobotModel model = wide_model();
    test::Sampler sampler(5);
    for (int i = 0; i < 2000; ++i) {
        const Vec2 q(sampler.uniform(-kPi + 1e-3, kPi), sampler.uniform(0.01, kPi - 0.01));
        for (double sign : {1.0, -1.0}) {
            const Vec2 qs(q[0], sign * q[1]);
            const IkSolution s = inverse_kinematics(model, tip_position(model, qs), sign > 0 ? Elbow::righty : Elbow::lefty);
            ASSERT_LT((s.q - qs).norm(), 1e-9) << "q = " << qs.transpose();
        }
    }
}

TEST(InverseKinematics, ClassifiesUnreachablePoints) {
    const RobotModel model = wide_model();  // reach 0.55, inner radius 0.05
    for (const IkSolution& s : inverse_kinematics(model, Vec2(0.56, 0.0))) {
        EXPECT_EQ(s.status, IkStatus::beyond_reach);
        EXPECT_TRUE(s.q.allFinite());
        EXPECT_NEAR(tip_position(model, s.q).x(), 0.55, 1e-15);  // nearest pose: stretched towards it
    }
    for (const IkSolution& s : inverse_kinematics(model, Vec2(0.0, -0.04))) {
        EXPECT_EQ(s.status, IkStatus::inside_inner_hole);
        EXPECT_TRUE(s.q.allFinite());
        EXPECT_NEAR(tip_position(model, s.q).y(), -0.05, 1e-15);
    }
    EXPECT_EQ(inverse_kinematics(model, Vec2(0.0, 0.0), Elbow::lefty).status, IkStatus::inside_inner_hole);
}

TEST(InverseKinematics, BoundaryPointsSolveToTheBoundaryPose) {
    const RobotModel model = wide_model();
    test::Sampler sampler(9);
    for (int i = 0; i < 1000; ++i) {
        const double phi = sampler.uniform(-kPi, kPi);
        const Vec2 dir(std::cos(phi), std::sin(phi));
        for (double r : {model.reach(), model.inner_radius()}) {
            for (double scale : {1.0, 1.0 + 1e-15, 1.0 - 1e-15}) {
                const Vec2 p = dir * r * scale;
                for (const IkSolution& s : inverse_kinematics(model, p)) {
                    ASSERT_TRUE(s.ok()) << "p = " << p.transpose() << " " << s.describe();
                    ASSERT_TRUE(s.q.allFinite());
                    ASSERT_LT((tip_position(model, s.q) - p).norm(), 1e-12);
                    ASSERT_LT(singularity_distance(s.q), 1e-6);  // stretched or folded
                }
            }
        }
    }
}

TEST(InverseKinematics, JointLimitsAreReportedWithJointAndAmount) {
    const RobotModel model(test::preset_parameters());  // +-140, +-150 deg
    // Behind the base at (-0.35, -0.05): the righty pose needs q1 = 144.1 deg, 4.1 deg beyond +140.
    const Vec2 p(-0.35, -0.05);
    const IkSolution righty = inverse_kinematics(model, p, Elbow::righty);
    const IkSolution lefty = inverse_kinematics(model, p, Elbow::lefty);
    // Independent: the unconstrained solution from the law of cosines in the source's form.
    const double l = p.norm(), l1 = 0.30, l2 = 0.25;
    const double beta = std::acos((l1 * l1 + l * l - l2 * l2) / (2.0 * l1 * l));
    const double gamma = std::atan2(p.y(), p.x());
    const double q1_righty = wrap_angle(gamma - beta), q1_lefty = wrap_angle(gamma + beta);
    ASSERT_GT(q1_righty, model.q_max()[0]);
    EXPECT_EQ(righty.status, IkStatus::outside_joint_limit);
    EXPECT_EQ(righty.violated_joint, 0);
    EXPECT_NEAR(righty.violation, q1_righty - model.q_max()[0], 1e-12);
    EXPECT_NEAR(rad_to_deg(righty.violation), 4.1, 0.05);
    EXPECT_NE(righty.describe().find("joint 1"), std::string::npos);
    ASSERT_LT(std::abs(q1_lefty), model.q_max()[0]);
    EXPECT_TRUE(lefty.ok());
    EXPECT_NEAR(lefty.q[0], q1_lefty, 1e-12);
}

TEST(InverseKinematics, NumericalAgreesWithClosedForm) {
    const RobotModel model(test::preset_parameters());
    test::Sampler sampler(77);
    for (int i = 0; i < 3000; ++i) {
        // Seeds near the answer, on the same elbow side and inside the limits.
        const Vec2 q_true(sampler.uniform(-2.1, 2.1), sampler.uniform(0.4, 2.2) * (i % 2 ? 1.0 : -1.0));
        const Vec2 p = tip_position(model, q_true);
        const Vec2 seed = q_true + sampler.uniform2(-0.3, 0.3);
        const NumericalIkResult numeric = inverse_kinematics_numerical(model, p, seed);
        ASSERT_TRUE(numeric.converged) << "p = " << p.transpose() << " seed = " << seed.transpose();
        ASSERT_LT(numeric.error, 1e-12);
        const IkSolution closed = inverse_kinematics(model, p, numeric.q[1] >= 0 ? Elbow::righty : Elbow::lefty);
        ASSERT_LT((closed.q - numeric.q).norm(), 1e-9) << "p = " << p.transpose();
    }
}

TEST(InverseKinematics, NumericalFromAnySeedFindsAnInLimitClosedFormSolution) {
    const RobotModel model(test::preset_parameters());
    test::Sampler sampler(78);
    const int n = 3000;
    int restarted = 0;
    for (int i = 0; i < n; ++i) {
        // Targets of in-limit joint angles: each has an in-limit solution, which the descent must reach
        // (with restarts where it stalls at a limit: before they existed 571 of these 3000 stopped there).
        const Vec2 p = tip_position(model, Vec2(sampler.uniform(-2.4, 2.4), sampler.uniform(-2.6, 2.6)));
        const Vec2 seed(sampler.uniform(-2.4, 2.4), sampler.uniform(-2.6, 2.6));
        const NumericalIkResult numeric = inverse_kinematics_numerical(model, p, seed);
        ASSERT_TRUE(within_joint_limits(model, numeric.q));
        ASSERT_TRUE(numeric.converged) << "p = " << p.transpose() << " seed = " << seed.transpose();
        restarted += numeric.restarts > 0;
        double nearest = INFINITY;
        for (const IkSolution& s : inverse_kinematics(model, p))
            if (s.ok()) nearest = std::min(nearest, (s.q - numeric.q).norm());
        ASSERT_LT(nearest, 1e-6) << "p = " << p.transpose() << " seed = " << seed.transpose();
    }
    EXPECT_GT(restarted, n / 10);  // the case this is about occurs
}

TEST(InverseKinematics, NumericalStaysInsideJointLimits) {
    const RobotModel model(test::preset_parameters());
    // The only solution with q1 in range for this point behind the base is lefty; a seed on the
    // righty side must not walk past the q1 limit.
    const NumericalIkResult r = inverse_kinematics_numerical(model, Vec2(-0.35, -0.05), Vec2(-2.4, 1.0));
    EXPECT_TRUE(within_joint_limits(model, r.q));
}

TEST(DifferentialKinematics, JacobianEqualsFiniteDifferencesOfFk) {
    const RobotModel model = wide_model();
    test::Sampler sampler(3);
    const double h = 1e-6;
    for (int i = 0; i < 2000; ++i) {
        const Vec2 q = sampler.uniform2(-kPi, kPi);
        Mat2 fd;
        for (int k = 0; k < 2; ++k) {
            const Vec2 dq = Vec2::Unit(k) * h;
            fd.col(k) = (tip_position(model, q + dq) - tip_position(model, q - dq)) / (2.0 * h);
        }
        ASSERT_LT((jacobian(model, q) - fd).norm(), 1e-9) << "q = " << q.transpose();
        ASSERT_NEAR(jacobian_determinant(model, q), jacobian(model, q).determinant(), 1e-15);
        ASSERT_NEAR(manipulability(model, q), std::sqrt((jacobian(model, q) * jacobian(model, q).transpose()).determinant()), 1e-12);
        Eigen::JacobiSVD<Mat2> svd(jacobian(model, q));
        ASSERT_NEAR(min_singular_value(model, q), svd.singularValues()[1], 1e-12);
    }
}

TEST(DifferentialKinematics, JacobianDerivativeEqualsFiniteDifferences) {
    const RobotModel model = wide_model();
    test::Sampler sampler(4);
    const double h = 1e-6;
    for (int i = 0; i < 1000; ++i) {
        const Vec2 q = sampler.uniform2(-kPi, kPi), qd = sampler.uniform2(-5.0, 5.0);
        const Mat2 fd = (jacobian(model, q + h * qd) - jacobian(model, q - h * qd)) / (2.0 * h);
        ASSERT_LT((jacobian_derivative(model, q, qd) - fd).norm(), 1e-7) << "q = " << q.transpose();
    }
}

TEST(DifferentialKinematics, VelocityAndAccelerationMapsMatchDifferencesOfFk) {
    const RobotModel model = wide_model();
    test::Sampler sampler(8);
    const double h = 1e-4;
    for (int i = 0; i < 1000; ++i) {
        const Vec2 q0(sampler.uniform(-kPi, kPi), sampler.uniform(0.2, 2.9));
        const Vec2 qd = sampler.uniform2(-3.0, 3.0), qdd = sampler.uniform2(-20.0, 20.0);
        // Tip path of q(t) = q0 + qd t + qdd t^2 / 2, differentiated numerically at t = 0.
        auto x = [&](double t) { return tip_position(model, q0 + qd * t + 0.5 * qdd * t * t); };
        const Vec2 xd = (x(h) - x(-h)) / (2.0 * h);
        const Vec2 xdd = (x(h) - 2.0 * x(0.0) + x(-h)) / (h * h);
        ASSERT_LT((tip_velocity(model, q0, qd) - xd).norm(), 1e-6);
        const JointRates v = joint_velocity(model, q0, xd);
        ASSERT_FALSE(v.damped);
        ASSERT_LT((v.value - qd).norm(), 1e-5) << "q = " << q0.transpose();
        const JointRates a = joint_acceleration(model, q0, qd, xdd);
        ASSERT_LT((a.value - qdd).norm(), 1e-3) << "q = " << q0.transpose();
    }
}

TEST(DifferentialKinematics, DampedLeastSquaresNearSingularity) {
    const RobotModel model = wide_model();
    const Vec2 q(0.3, 1e-9);  // nearly stretched
    const Vec2 xd(0.1, 0.2);
    const JointRates v = joint_velocity(model, q, xd);
    EXPECT_TRUE(v.damped);
    EXPECT_TRUE(v.value.allFinite());
    EXPECT_LT(v.value.norm(), 100.0);  // undamped, |qd| would be ~1e8 rad/s
    // Along the feasible direction (perpendicular to the stretched arm) the motion is reproduced up
    // to the damping's relative bias lambda^2 / (sigma_max^2 + lambda^2) <= 1e-4 / 0.3.
    const Vec2 feasible = jacobian(model, q) * Vec2(1.0, 0.0);
    const JointRates w = joint_velocity(model, q, feasible);
    EXPECT_LT((jacobian(model, q) * w.value - feasible).norm(), 4e-4 * feasible.norm());
    EXPECT_FALSE(joint_velocity(model, Vec2(0.3, 0.5), xd).damped);
    EXPECT_NEAR(singularity_distance(Vec2(0.0, kPi - 0.1)), 0.1, 1e-15);
    EXPECT_NEAR(singularity_distance(Vec2(0.0, -0.2)), 0.2, 1e-15);
}

}  // namespace
}  // namespace scarasim
