#include <gtest/gtest.h>

#include <cmath>

#include "scarasim/model/dynamics.hpp"
#include "scarasim/core/error.hpp"
#include "scarasim/app/run.hpp"
#include "scarasim/io/task_file.hpp"
#include "scarasim/motion/planner.hpp"

namespace scarasim {
namespace {

Task yaml_task(const std::string& text) { return parse_task(text, "t.yaml", TaskFormat::yaml); }

struct Planned {
    Task task;
    RobotModel model;
    Trajectory trajectory;
    std::vector<PlanRow> rows;
    PlanReport report;
};

Planned plan(const std::string& text) {
    Task task = yaml_task(text);
    RobotModel model(task.robot);
    TaskPlan p = plan_task(task, model);
    std::vector<PlanRow> rows = sample_plan(*p.trajectory, model, task.simulate.integration.rate);
    return {task, model, *p.trajectory, rows, p.report};
}

// The task's plan_motion, with its errors placed in the file.
Trajectory plan_motion(const Task& task, const RobotModel& model) {
    return task.in_file([&] { return plan_motion(model, resolve_start(model, task.start), task.motion); });
}

const char* kFourSegments = R"(
robot: {preset: irb910sc-0.55, max_acceleration: [3000, 6000]}
start: {xy: [0.40, 0.0], elbow: righty}
motion:
  - {type: joint, to: {xy: [0.40, 0.30]}, duration: 1.0}
  - {type: line, to: [0.20, 0.40], speed: 0.5, accel: 2.0}
  - {type: arc, center: [0.20, 0.30], to: [0.30, 0.30], direction: cw, speed: 0.4, accel: 2.0}
  - {type: dwell, duration: 0.25}
  - {type: polyline, points: [[0.35, 0.10], [0.45, 0.15]], corner_radius: 0.03, speed: 0.5, accel: 3.0}
  - {type: joint, to: {q: [0, 90]}, profile: trapezoid}
simulate: {rate: 500}
)";

TEST(Planner, EverySampleIsConsistentWithKinematics) {
    const Planned p = plan(kFourSegments);
    ASSERT_TRUE(p.report.feasible()) << p.task.describe(p.report.violations.front());
    for (const PlanRow& row : p.rows) {
        const TrajectorySample& s = row.sample;
        ASSERT_TRUE(s.reachable);
        ASSERT_LT((tip_position(p.model, s.q) - s.x).norm(), 1e-12) << "t = " << s.t;
        ASSERT_LT((jacobian(p.model, s.q) * s.qd - s.xd).norm(), 1e-12) << "t = " << s.t;
        const Vec2 xdd = jacobian(p.model, s.q) * s.qdd + jacobian_derivative(p.model, s.q, s.qd) * s.qd;
        ASSERT_LT((xdd - s.xdd).norm(), 1e-9) << "t = " << s.t;
        ASSERT_LT((row.tau - inverse_dynamics(p.model, s.q, s.qd, s.qdd)).norm(), 1e-12);
    }
}

TEST(Planner, JointVelocitiesAndAccelerationsAreDerivativesOfPositions) {
    const Planned p = plan(kFourSegments);
    const double h = 1e-6;
    for (double t = 0.01; t < p.trajectory.duration(); t += 0.0137) {
        const TrajectorySample lo = p.trajectory.sample(t - h), mid = p.trajectory.sample(t), hi = p.trajectory.sample(t + h);
        if (lo.segment != hi.segment) continue;
        ASSERT_LT(((hi.q - lo.q) / (2 * h) - mid.qd).norm(), 1e-6) << "t = " << t;
        if ((hi.qdd - lo.qdd).norm() < 1e-3) {
            ASSERT_LT(((hi.qd - lo.qd) / (2 * h) - mid.qdd).norm(), 1e-4) << "t = " << t;
        }
    }
}

TEST(Planner, PositionAndVelocityAreContinuousAtJunctions) {
    const Planned p = plan(kFourSegments);
    const auto& segments = p.trajectory.segments();
    ASSERT_EQ(segments.size(), 6u);
    for (size_t k = 0; k + 1 < segments.size(); ++k) {
        const TrajectorySample end = p.trajectory.sample_segment(k, segments[k].duration());
        const TrajectorySample start = p.trajectory.sample_segment(k + 1, 0.0);
        EXPECT_LT((end.q - start.q).norm(), 1e-12) << "junction " << k;
        EXPECT_LT((end.qd - start.qd).norm(), 1e-12) << "junction " << k;
        EXPECT_LT((end.x - start.x).norm(), 1e-12) << "junction " << k;
    }
    EXPECT_LT((p.trajectory.end_q() - deg_to_rad(Vec2(0, 90))).norm(), 1e-15);
}

TEST(Planner, AccelerationIsContinuousWhereTheProfilesPromiseIt) {
    // Quintic joint moves and S-curve lines start and end with zero acceleration: qdd is continuous
    // across their junctions (a trapezoid makes no such promise).
    const Planned p = plan(R"(
start: {xy: [0.40, 0.0], elbow: righty}
motion:
  - {type: joint, to: {xy: [0.40, 0.20]}, duration: 0.8, profile: quintic}
  - {type: line, to: [0.25, 0.35], speed: 0.5, accel: 3.0, jerk: 60}
  - {type: joint, to: {q: [0, 90]}, duration: 0.8}
)");
    const auto& segments = p.trajectory.segments();
    ASSERT_EQ(segments.size(), 3u);
    for (size_t k = 0; k + 1 < segments.size(); ++k) {
        const TrajectorySample end = p.trajectory.sample_segment(k, segments[k].duration());
        const TrajectorySample start = p.trajectory.sample_segment(k + 1, 0.0);
        EXPECT_LT(end.qdd.norm(), 1e-9) << "junction " << k;
        EXPECT_LT(start.qdd.norm(), 1e-9) << "junction " << k;
        // and just inside each side it is small too (no jump hidden at the sample itself)
        EXPECT_LT(p.trajectory.sample(segments[k].end_time() - 1e-6).qdd.norm(), 1e-2) << "junction " << k;
        EXPECT_LT(p.trajectory.sample(segments[k].end_time() + 1e-6).qdd.norm(), 1e-2) << "junction " << k;
    }
}

TEST(Planner, LineStaysOnItsLineAndArcOnItsCircle) {
    const Planned p = plan(kFourSegments);
    const Vec2 a(0.40, 0.30), b(0.20, 0.40), n = Vec2(-(b - a).y(), (b - a).x()).normalized();
    int on_line = 0, on_arc = 0;
    for (const PlanRow& row : p.rows) {
        if (row.sample.segment == 1) {
            ASSERT_LT(std::abs((row.sample.x - a).dot(n)), 1e-9);
            ++on_line;
        }
        if (row.sample.segment == 2) {
            ASSERT_NEAR((row.sample.x - Vec2(0.20, 0.30)).norm(), 0.10, 1e-9);
            ++on_arc;
        }
    }
    EXPECT_GT(on_line, 100);
    EXPECT_GT(on_arc, 50);
}

TEST(Planner, JointMoveLetsTheSlowestJointSetTheTime) {
    const Planned p = plan(R"(
robot: {preset: irb910sc-0.55, max_velocity: [100, 400], max_acceleration: [1000, 4000]}
start: {q: [0, 90]}
motion: [{type: joint, to: {q: [60, 30]}, profile: trapezoid}]
)");
    // Joint 1 travels 60 deg at <= 100 deg/s, <= 1000 deg/s^2: T = 60/100 + 100/1000 = 0.7 s (by hand).
    // Joint 2 alone would need 60/400 + 400/4000 = 0.25 s.
    EXPECT_NEAR(p.trajectory.duration(), 0.7, 1e-12);
    EXPECT_NEAR(rad_to_deg(p.report.metrics.peak_qd[0]), 100.0, 1e-9);
    EXPECT_NEAR(rad_to_deg(p.report.metrics.peak_qd[1]), 100.0, 1e-9);  // same shape, same travel: both in step
    EXPECT_TRUE(p.report.feasible());
    const TrajectorySample half = p.trajectory.sample(0.35);
    EXPECT_NEAR(rad_to_deg(half.q[0]), 30.0, 1e-9);
    EXPECT_NEAR(rad_to_deg(half.q[1]), 60.0, 1e-9);
}

TEST(Planner, ViolationsNameSegmentLineJointAndLimit) {
    const Planned p = plan(R"(
robot: {preset: irb910sc-0.55, max_torque: [5, 2]}
start: {q: [0, 90]}
motion:
  - {type: joint, to: {q: [10, 80]}, duration: 1.0}
  - {type: joint, to: {q: [120, 10]}, duration: 0.3}
)");
    ASSERT_FALSE(p.report.feasible());
    bool velocity = false, torque = false;
    for (const Violation& v : p.report.violations) {
        EXPECT_EQ(v.segment, 1);
        EXPECT_EQ(p.task.line_of("motion[" + std::to_string(v.motion) + "]"), 6);
        const std::string m = p.task.describe(v);
        EXPECT_EQ(m.rfind("t.yaml:6: motion[1] (joint): joint ", 0), 0u) << m;
        if (v.kind == ViolationKind::velocity && v.joint == 0) {
            velocity = true;
            // Quintic peak 1.875 * 110 deg / 0.3 s = 687.5 deg/s against 415.
            EXPECT_NEAR(rad_to_deg(v.value), 687.5, 0.01);
            EXPECT_NEAR(rad_to_deg(v.limit), 415.0, 1e-9);
        }
        if (v.kind == ViolationKind::torque) torque = true;
    }
    EXPECT_TRUE(velocity);
    EXPECT_TRUE(torque);
}

TEST(Planner, UnreachablePathIsReportedWithItsPoints) {
    const Planned p = plan(R"(
start: {xy: [0.40, 0.0], elbow: righty}
motion: [{type: line, to: [0.60, 0.30], speed: 0.5, accel: 2.0}]
)");
    ASSERT_FALSE(p.report.feasible());
    const Violation& v = p.report.violations.front();
    EXPECT_EQ(v.kind, ViolationKind::unreachable);
    EXPECT_GT(v.point.norm(), 0.55 - 1e-3);
    EXPECT_NE(p.task.describe(v).find("outside the workspace (reach 0.55 m"), std::string::npos) << p.task.describe(v);
}

TEST(Planner, ElbowChangeIsRefusedWithAHint) {
    // Behind the base only the lefty pose is inside joint 1's range: a righty line cannot get there.
    const Planned p = plan(R"(
start: {xy: [-0.10, 0.40], elbow: righty}
motion: [{type: line, to: [-0.35, -0.05], speed: 0.5, accel: 2.0}]
)");
    ASSERT_FALSE(p.report.feasible());
    bool elbow = false;
    for (const Violation& v : p.report.violations)
        if (v.kind == ViolationKind::elbow_change) {
            elbow = true;
            EXPECT_NE(p.task.describe(v).find("split it with a joint move"), std::string::npos);
        }
    EXPECT_TRUE(elbow);
}

TEST(Planner, PassingThroughASingularityIsRefused) {
    // A line through the inner boundary circle radius 0.05 m of a 0.30/0.25 arm with wide joint-2 range:
    // at |p| = 0.05 m the arm is folded (theta2 = 180 deg).
    const Planned p = plan(R"(
robot: {joint_limits: [[-180, 180], [-180, 180]]}
start: {xy: [0.20, 0.05], elbow: righty}
motion: [{type: line, to: [-0.20, 0.05], speed: 0.5, accel: 2.0}]
)");
    ASSERT_FALSE(p.report.feasible());
    bool singular = false;
    for (const Violation& v : p.report.violations) singular = singular || v.kind == ViolationKind::singularity;
    EXPECT_TRUE(singular);
}

TEST(Planner, JointTargetOutsideTheWorkspaceFails) {
    const Task task = yaml_task(R"(
start: {q: [0, 90]}
motion:
  - {type: joint, to: {q: [10, 80]}, duration: 1.0}
  - {type: joint, to: {xy: [0.71, 0.10]}, duration: 1.0}
)");
    const RobotModel model(task.robot);
    try {
        plan_motion(task, model);
        FAIL() << "planned an unreachable target";
    } catch (const TaskFailure& e) {
        EXPECT_EQ(std::string(e.what()), "t.yaml:5: motion[1].to: point (0.71, 0.1) is outside the workspace (reach 0.55 m)");
    }
}

TEST(Planner, APathKeepsItsElbow) {
    const Task task = yaml_task(R"(
start: {xy: [0.40, 0.0], elbow: righty}
motion: [{type: line, to: [0.3, 0.2], speed: 0.5, accel: 2.0, elbow: lefty}]
)");
    const RobotModel model(task.robot);
    try {
        plan_motion(task, model);
        FAIL();
    } catch (const TaskFailure& e) {
        EXPECT_NE(std::string(e.what()).find("t.yaml:3: motion[0].elbow: the arm is righty"), std::string::npos) << e.what();
    }
    const Task same = yaml_task("start: {xy: [0.40, 0.0], elbow: righty}\nmotion: [{type: line, to: [0.3, 0.2], speed: 0.5, accel: 2.0, elbow: righty}]\n");
    EXPECT_NO_THROW(plan_motion(same, RobotModel(same.robot)));
}

TEST(Planner, MissingTimingIsAnInputError) {
    // Found where the task is read, before anything is planned.
    try {
        yaml_task("motion: [{type: line, to: [0.3, 0.2]}]\n");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(e.key(), "motion[0]");
        EXPECT_EQ(e.line(), 1);
        EXPECT_NE(std::string(e.what()).find("speed and accel"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace scarasim
