#include <gtest/gtest.h>

#include <cmath>
#include <ostream>
#include <string>

#include "scarasim/model/dynamics.hpp"
#include "scarasim/motion/planner.hpp"
#include "scarasim/sim/simulation.hpp"
#include "test_support.hpp"

namespace scarasim {

// The integrator method as GoogleTest prints a parameter ("adams", not "4-byte object <01-00 00-00>").
// In namespace scarasim, where argument-dependent lookup finds it; inline: defined in this file only.
inline void PrintTo(MethodSetting m, std::ostream* os) { *os << to_string(m); }

namespace {

// Independent reference: classical fixed-step RK4 on the same ODE, written here.
Vec4 rk4_free_motion(const RobotModel& model, Vec4 y, double duration, int steps) {
    auto f = [&](const Vec4& s) {
        const Vec2 q = s.head<2>(), qd = s.tail<2>();
        Vec4 out;
        out << qd, forward_dynamics(model, q, qd, Vec2::Zero());
        return out;
    };
    const double h = duration / steps;
    for (int i = 0; i < steps; ++i) {
        const Vec4 k1 = f(y), k2 = f(y + 0.5 * h * k1), k3 = f(y + 0.5 * h * k2), k4 = f(y + h * k3);
        y += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    return y;
}

SimulationOptions free_swing_options(double duration) {
    SimulationOptions o;
    o.duration = duration;
    o.rate = 100.0;
    o.rtol = 1e-10;  // atol: the default, 1e-3 rtol
    o.stop_at_joint_limits = false;
    return o;
}

class FreeSwing : public ::testing::TestWithParam<MethodSetting> {};

TEST_P(FreeSwing, SourceExampleMatchesRk4Reference) {
    const RobotModel model(test::seed_vertical_arm());
    const Vec2 q0 = deg_to_rad(Vec2(18.0, 18.0));
    const Controller none(ControllerKind::none, model, Vec2::Zero(), Vec2::Zero(), nullptr, q0);
    SimulationOptions o = free_swing_options(2.0);
    o.method = GetParam();
    const SimulationRecord r = simulate(model, none, q0, Vec2::Zero(), o);
    ASSERT_TRUE(r.ok()) << r.error;
    ASSERT_EQ(r.rows.size(), 201u);
    EXPECT_DOUBLE_EQ(r.rows.back().t, 2.0);
    Vec4 y0;
    y0 << q0, 0.0, 0.0;
    const Vec4 fine = rk4_free_motion(model, y0, 2.0, 40000);
    const Vec4 finer = rk4_free_motion(model, y0, 2.0, 80000);
    ASSERT_LT((fine - finer).head<2>().norm(), 1e-10);  // the reference itself has converged
    const Vec2 q_end = r.rows.back().q;
    // BDF at rtol 1e-10 ends ~1.5e-7 rad off (it damps: why `auto` takes Adams here), Adams 5.6e-9.
    const double bound = GetParam() == MethodSetting::bdf ? 5e-7 : 2e-8;
    EXPECT_LT((q_end - finer.head<2>()).cwiseAbs().maxCoeff(), bound)
        << "cvode " << q_end.transpose() << " rk4 " << finer.head<2>().transpose();
    EXPECT_GT(r.stats.steps, 10);
}

INSTANTIATE_TEST_SUITE_P(EveryMethod, FreeSwing,
                         ::testing::Values(MethodSetting::bdf, MethodSetting::adams, MethodSetting::automatic),
                         [](const auto& info) { return std::string(info.param == MethodSetting::automatic ? "automatic" : to_string(info.param)); });

// The default method: for this non-stiff problem auto chooses Adams (BDF at the same rtol drifts ~6e-8:
// it damps).
TEST(Simulation, FreeSwingConservesEnergy) {
    const RobotModel model(test::seed_vertical_arm());
    const Vec2 q0 = deg_to_rad(Vec2(18.0, 18.0));
    const Controller none(ControllerKind::none, model, Vec2::Zero(), Vec2::Zero(), nullptr, q0);
    const SimulationOptions o = free_swing_options(10.0);
    const SimulationRecord r = simulate(model, none, q0, Vec2::Zero(), o);
    ASSERT_TRUE(r.ok()) << r.error;
    EXPECT_EQ(r.method.method, IntegrationMethod::adams) << r.method.reason;
    ASSERT_TRUE(r.energy_drift.has_value());
    EXPECT_LT(*r.energy_drift, 1e-8);
    // The arm really moved: it fell through most of its height.
    double lowest = 0.0;
    for (const SimRow& row : r.rows) lowest = std::min(lowest, row.x.y());
    EXPECT_LT(lowest, -0.4);
}

TEST(Simulation, JointLimitStopsTheRunAtTheCrossing) {
    RobotParameters p = test::seed_vertical_arm();
    p.q_min = Vec2(deg_to_rad(-60.0), deg_to_rad(-170.0));
    p.q_max = Vec2(deg_to_rad(170.0), deg_to_rad(170.0));
    const RobotModel model(p);
    const Vec2 q0 = deg_to_rad(Vec2(18.0, 18.0));
    const Controller none(ControllerKind::none, model, Vec2::Zero(), Vec2::Zero(), nullptr, q0);
    SimulationOptions o = free_swing_options(2.0);
    o.stop_at_joint_limits = true;
    const SimulationRecord r = simulate(model, none, q0, Vec2::Zero(), o);
    ASSERT_TRUE(r.limit_event.has_value());
    EXPECT_EQ(r.limit_event->joint, 0);
    // The event is where joint 1 passes its limit by the tolerance.
    const double passed = deg_to_rad(-60.0) - joint_limit_tolerance(o);
    EXPECT_NEAR(r.rows.back().q[0], passed, 1e-9);
    EXPECT_LT(r.limit_event->velocity, 0.0);
    // Reference crossing: bisect the RK4 solution for q1(t) = -60 deg - tolerance.
    const RobotModel free(test::seed_vertical_arm());
    Vec4 y0;
    y0 << q0, 0.0, 0.0;
    double lo = 0.0, hi = r.limit_event->time + 0.05;
    ASSERT_LT(rk4_free_motion(free, y0, hi, 20000)[0], passed);
    for (int i = 0; i < 40; ++i) {
        const double mid = 0.5 * (lo + hi);
        (rk4_free_motion(free, y0, mid, 20000)[0] > passed ? lo : hi) = mid;
    }
    EXPECT_NEAR(r.limit_event->time, 0.5 * (lo + hi), 1e-7);
    // Rows up to the event are kept, on the output grid.
    ASSERT_GE(r.rows.size(), 3u);
    EXPECT_DOUBLE_EQ(r.rows[1].t, 0.01);
}

using test::plan_line;

double track_line(double payload_unknown_to_controller) {
    RobotParameters plant_parameters = test::preset_parameters();
    plant_parameters.payload = payload_unknown_to_controller;
    const RobotModel plant(plant_parameters);
    RobotParameters believed = plant_parameters;
    believed.payload = 0.0;
    const RobotModel controller_model(believed);
    const Trajectory plan = plan_line(plant);
    const Controller ct(ControllerKind::computed_torque, controller_model, Vec2(400, 400), Vec2(40, 40), &plan,
                        plan.start_q());
    SimulationOptions o;
    o.duration = plan.duration();
    o.rtol = 1e-10;
    o.atol = 1e-12;
    const SimulationRecord r = simulate(plant, ct, plan.start_q(), Vec2::Zero(), o);
    EXPECT_TRUE(r.ok()) << r.error;
    return r.max_e_xy;
}

TEST(Simulation, ComputedTorqueTracksALineWithTheExactModel) {
    EXPECT_LT(track_line(0.0), 1e-6);
}

TEST(Simulation, UnknownPayloadGivesVisiblyLargerError) {
    const double exact = track_line(0.0);
    const double unknown = track_line(3.0);
    EXPECT_GT(unknown, 1e-4);
    EXPECT_GT(unknown, 100.0 * exact);
}

TEST(Simulation, TorqueSaturationIsApplied) {
    RobotParameters p = test::preset_parameters();
    p.max_torque = Vec2(1.0, 0.5);
    const RobotModel model(p);
    const Trajectory plan = plan_line(model);
    const Controller ct(ControllerKind::computed_torque, model, Vec2(400, 400), Vec2(40, 40), &plan, plan.start_q());
    SimulationOptions o;
    o.duration = plan.duration();
    const SimulationRecord r = simulate(model, ct, plan.start_q(), Vec2::Zero(), o);
    EXPECT_TRUE(r.saturated);
    for (const SimRow& row : r.rows) {
        ASSERT_LE(std::abs(row.tau[0]), 1.0);
        ASSERT_LE(std::abs(row.tau[1]), 0.5);
    }
}

}  // namespace
}  // namespace scarasim
