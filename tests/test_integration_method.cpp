// simulate.method: what `auto` chooses and why, and that the default integration is as accurate as the
// tolerance asks. References independent of CVODE: the plan itself (the true motion of an exact model
// under feed-forward) and the closed loop's linearisation written out by hand.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <string>

#include "scarasim/io/task_file.hpp"
#include "scarasim/model/dynamics.hpp"
#include "scarasim/motion/planner.hpp"
#include "scarasim/sim/method_choice.hpp"
#include "scarasim/sim/simulation.hpp"
#include "test_support.hpp"

namespace scarasim {
namespace {

// The vertical 0.55 arm with 2 kg: a quintic joint move, then a quintic line. Under feed-forward of its
// own exact model the true motion is the plan.
const char* kExactModelTask = R"(name: exact
robot: {preset: irb910sc-0.55, gravity: [0, -9.81], payload: 2}
start: {q: [0, 90]}
motion:
  - {type: joint, to: {xy: [0.40, 0.20], elbow: righty}, duration: 0.8, profile: quintic}
  - {type: line, to: [0.20, 0.35], duration: 0.6, profile: quintic}
)";

struct Planned {
    RobotModel model;
    Trajectory trajectory;
};

Planned plan_task(const std::string& text) {
    const Task task = parse_task(text, "t.yaml", TaskFormat::yaml);
    RobotModel model(task.robot);
    Trajectory t = task.in_file([&] { return plan_motion(model, resolve_start(model, task.start), task.motion); });
    return {model, t};
}

SimulationRecord run(const Planned& p, const Controller& c, double rtol, double rate = 200.0,
                     MethodSetting method = MethodSetting::automatic) {
    SimulationOptions o;
    o.duration = p.trajectory.duration();
    o.rate = rate;
    o.rtol = rtol;
    o.method = method;  // atol: the default, 1e-3 rtol
    return simulate(p.model, c, p.trajectory.start_q(), Vec2::Zero(), o);
}

// Largest |q_sim - q_plan| over the output rows [rad].
double distance_from_plan(const Planned& p, const SimulationRecord& r) {
    double worst = 0.0;
    for (const SimRow& row : r.rows)
        worst = std::max(worst, (row.q - p.trajectory.sample(row.t).q).cwiseAbs().maxCoeff());
    return worst;
}

TEST(IntegrationMethod, FeedForwardOfAnExactModelConvergesToThePlan) {
    const Planned p = plan_task(kExactModelTask);
    const Controller ff(ControllerKind::feedforward, p.model, Vec2::Zero(), Vec2::Zero(), &p.trajectory,
                        p.trajectory.start_q());
    const SimulationRecord loose = run(p, ff, 1e-10), tight = run(p, ff, 1e-12);
    ASSERT_TRUE(loose.ok()) << loose.error;
    ASSERT_TRUE(tight.ok()) << tight.error;
    EXPECT_EQ(loose.method.method, IntegrationMethod::adams) << loose.method.reason;
    const double e_loose = distance_from_plan(p, loose), e_tight = distance_from_plan(p, tight);
    EXPECT_LT(e_loose, 1e-7);
    EXPECT_LT(e_tight, 2e-9);
    EXPECT_LT(e_tight, e_loose / 10.0);  // the error follows the tolerance
    EXPECT_GT(e_tight, 0.0);             // a real integration, not the plan copied
}

// A PD loop about a pose at rest, no gravity or friction: the state matrix is [[0, I], [-M^-1 Kp, -M^-1 Kd]]
// (b and its derivatives vanish at qd = 0), its spectral radius the loop's fastest mode.
TEST(IntegrationMethod, FastestModeIsTheLinearisedLoopsSpectralRadius) {
    RobotParameters params = test::preset_parameters();
    params.payload = 1.5;
    params.friction = Friction{};
    params.gravity = Vec2::Zero();
    const RobotModel model(params);
    const Vec2 q0 = deg_to_rad(Vec2(30.0, 70.0));
    const Vec2 kp(1e5, 2e4), kd(500.0, 200.0);
    const Controller pd(ControllerKind::pd, model, kp, kd, nullptr, q0);  // holds q0
    ArmOde ode(model, pd, false);
    const double y[4] = {q0[0], q0[1], 0.0, 0.0};

    const Mat2 m_inv = mass_matrix(model, q0).inverse();
    Eigen::Matrix4d a = Eigen::Matrix4d::Zero();
    a.topRightCorner<2, 2>().setIdentity();
    a.bottomLeftCorner<2, 2>() = -m_inv * kp.asDiagonal();
    a.bottomRightCorner<2, 2>() = -m_inv * kd.asDiagonal();
    const double expected = Eigen::EigenSolver<Eigen::Matrix4d>(a, false).eigenvalues().cwiseAbs().maxCoeff();
    EXPECT_NEAR(fastest_mode(ode, 0.0, y), expected, 1e-5 * expected);
    EXPECT_GT(expected, kStiffMode);
}

// Coulomb friction c tanh(qd / eps) at rest adds c / eps to the damping: a mode of about c / (eps m).
TEST(IntegrationMethod, AutoChoosesBdfWhereTheLoopIsStiffAndSaysWhy) {
    const Planned p = plan_task(kExactModelTask);
    const Controller ff(ControllerKind::feedforward, p.model, Vec2::Zero(), Vec2::Zero(), &p.trajectory,
                        p.trajectory.start_q());
    const Controller stiff_pd(ControllerKind::pd, p.model, Vec2(1e4, 1e4), Vec2(200, 200), &p.trajectory,
                              p.trajectory.start_q());
    const SimulationRecord smooth = run(p, ff, 1e-8), gains = run(p, stiff_pd, 1e-8);
    EXPECT_EQ(smooth.method.method, IntegrationMethod::adams);
    EXPECT_LT(smooth.method.fastest_mode, kStiffMode);
    EXPECT_NE(smooth.method.reason.find("not stiff"), std::string::npos) << smooth.method.reason;
    EXPECT_EQ(gains.method.method, IntegrationMethod::bdf);
    EXPECT_NE(gains.method.reason.find("controller's gains"), std::string::npos) << gains.method.reason;

    RobotParameters rough = p.model.parameters();
    rough.friction.coulomb = Vec2(2.0, 1.0);
    rough.friction.coulomb_smoothing = 1e-3;
    const Planned with_friction{RobotModel(rough), p.trajectory};
    const Controller ff_friction(ControllerKind::feedforward, with_friction.model, Vec2::Zero(), Vec2::Zero(),
                                 &p.trajectory, p.trajectory.start_q());
    const SimulationRecord coulomb = run(with_friction, ff_friction, 1e-8);
    ASSERT_TRUE(coulomb.ok()) << coulomb.error;
    EXPECT_EQ(coulomb.method.method, IntegrationMethod::bdf);
    EXPECT_NE(coulomb.method.reason.find("Coulomb friction smoothed over 0.001 rad/s"), std::string::npos)
        << coulomb.method.reason;
    // At rest the friction's stiffness c/eps acts through M^-1: a mode of at least its smallest eigenvalue.
    const double m_max = mass_matrix(with_friction.model, p.trajectory.start_q())
                             .selfadjointView<Eigen::Upper>().eigenvalues().maxCoeff();
    EXPECT_GT(coulomb.method.fastest_mode, 1.0 / 1e-3 / m_max);

    // Explicit settings run as given, whatever the loop.
    EXPECT_EQ(run(p, stiff_pd, 1e-8, 200.0, MethodSetting::adams).method.method, IntegrationMethod::adams);
    EXPECT_EQ(run(p, ff, 1e-8, 200.0, MethodSetting::bdf).method.method, IntegrationMethod::bdf);
}

}  // namespace
}  // namespace scarasim
