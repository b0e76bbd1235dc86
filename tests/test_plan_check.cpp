// The verdict and the figures of a plan come from its continuous motion: checked against closed forms,
// against a dense brute-force sampling that shares nothing with the scan but the motion itself, and for
// independence of the output rate.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include <unistd.h>

#include "scarasim/app/run.hpp"
#include "scarasim/io/task_file.hpp"
#include "scarasim/model/dynamics.hpp"
#include "scarasim/motion/continuous_scan.hpp"
#include "scarasim/motion/plan_check.hpp"
#include "scarasim/motion/planner.hpp"

namespace scarasim {
namespace {

namespace fs = std::filesystem;

Task yaml_task(const std::string& text) { return parse_task(text, "t.yaml", TaskFormat::yaml); }

struct Planned {
    Task task;
    RobotModel model;
    TaskPlan plan;
};

Planned plan(const std::string& text) {
    Task task = yaml_task(text);
    RobotModel model(task.robot);
    TaskPlan p = plan_task(task, model);
    return {std::move(task), std::move(model), std::move(p)};
}

const Violation* find(const PlanReport& r, ViolationKind kind, int joint = -1) {
    for (const Violation& v : r.violations)
        if (v.kind == kind && (joint < 0 || v.joint == joint)) return &v;
    return nullptr;
}

// ------------------------------------------------------------------ rate independence

TEST(PlanCheck, TheVerdictDoesNotDependOnTheOutputRate) {
    // A quintic joint move whose peak speed 1.875 * 58.3 deg / 0.25 s = 437.2 deg/s is 5.4 % over 415:
    // at 3 rows per second no sample comes near the peak.
    for (const char* rate : {"1", "3", "7", "1000", "100000"}) {
        SCOPED_TRACE(rate);
        const Planned p = plan(std::string("start: {q: [0, 90]}\nmotion:\n  - {type: joint, to: {q: [58.3, 90]}, duration: 0.25}\n"
                                           "simulate: {rate: ") + rate + "}\n");
        ASSERT_FALSE(p.plan.report.feasible());
        const Violation* v = find(p.plan.report, ViolationKind::velocity, 0);
        ASSERT_NE(v, nullptr);
        EXPECT_NEAR(rad_to_deg(v->value), 1.875 * 58.3 / 0.25, 1e-9);
        EXPECT_NEAR(v->worst_time, 0.125, 1e-9);
        // The excursion over 415 deg/s by hand: sd(tau) = 30 tau^2 (1 - tau)^2 / T for tau = t / T.
        const double level = deg_to_rad(415.0) * (1.0 + kLimitTolerance) / deg_to_rad(58.3) * 0.25 / 30.0;
        const double tau = 0.5 - std::sqrt(0.25 - std::sqrt(level));  // tau (1 - tau) = sqrt(level)
        EXPECT_NEAR(v->time, tau * 0.25, 1e-9);
        EXPECT_NEAR(v->time_end, (1.0 - tau) * 0.25, 1e-9);
    }
}

TEST(PlanCheck, AOneMillisecondMoveIsJudgedAtItsPeak) {
    // 84 deg in 1 ms: 1.875 * 84 / 0.001 = 157 500 deg/s, between the samples of every rate below 1 kHz.
    const Planned p = plan("start: {q: [0, 90]}\nmotion:\n  - {type: dwell, duration: 1}\n"
                           "  - {type: joint, to: {q: [84, 90]}, duration: 0.001}\n  - {type: dwell, duration: 1}\n"
                           "simulate: {rate: 10}\n");
    const Violation* v = find(p.plan.report, ViolationKind::velocity, 0);
    ASSERT_NE(v, nullptr);
    EXPECT_NEAR(rad_to_deg(v->value), 157500.0, 1e-6);
    EXPECT_EQ(v->motion, 1);
}

// ------------------------------------------------------------------ closed forms

TEST(PlanCheck, PeaksOfJointMovesAreTheProfilesClosedForms) {
    // Quintic: |sd| <= 1.875 D / T, |sdd| <= 10 / sqrt(3) D / T^2; trapezoid from limits: v, a exactly.
    const Planned q = plan("start: {q: [0, 90]}\nmotion:\n  - {type: joint, to: {q: [40, 60]}, duration: 0.8}\n");
    ASSERT_TRUE(q.plan.report.feasible());
    const PlanMetrics& m = q.plan.report.metrics;
    EXPECT_NEAR(m.peak_qd[0], 1.875 * deg_to_rad(40.0) / 0.8, 1e-12);
    EXPECT_NEAR(m.peak_qd[1], 1.875 * deg_to_rad(30.0) / 0.8, 1e-12);
    EXPECT_NEAR(m.peak_qdd[0], 10.0 / std::sqrt(3.0) * deg_to_rad(40.0) / 0.64, 1e-10);
    EXPECT_NEAR(m.duration, 0.8, 0.0);
    const Planned t = plan("robot: {max_velocity: [100, 400], max_acceleration: [1000, 4000]}\nstart: {q: [0, 90]}\n"
                           "motion:\n  - {type: joint, to: {q: [60, 30]}, profile: trapezoid}\n");
    ASSERT_TRUE(t.plan.report.feasible());
    EXPECT_NEAR(rad_to_deg(t.plan.report.metrics.peak_qd[0]), 100.0, 1e-9);
    EXPECT_NEAR(rad_to_deg(t.plan.report.metrics.peak_qdd[0]), 1000.0, 1e-9);
    // Path length of a line and of a joint move that runs along the tip's circle (joint 1 only).
    const Planned line = plan("start: {xy: [0.40, 0.0]}\nmotion:\n  - {type: line, to: [0.20, 0.40], speed: 0.5, accel: 2}\n");
    EXPECT_NEAR(line.plan.report.metrics.path_length, std::hypot(0.2, 0.4), 1e-12);
    const Planned arc = plan("start: {q: [0, 90]}\nmotion:\n  - {type: joint, to: {q: [90, 90]}, duration: 1}\n");
    EXPECT_NEAR(arc.plan.report.metrics.path_length, std::hypot(0.30, 0.25) * kPi / 2.0, 1e-9);
}

// ------------------------------------------------------------------ against brute force

// The largest value of each figure over a dense uniform sampling of every smooth piece of every segment
// (between its breakpoints, where the profile's phase or the path piece changes: each piece sampled up to
// one ulp from its ends, so both one-sided values at a jump count), and the integrals by Simpson's rule
// on each piece.
PlanMetrics brute_force(const Trajectory& tr, const RobotModel& model, int per_segment) {
    PlanMetrics m;
    m.min_abs_det_j = INFINITY;
    for (size_t i = 0; i < tr.segments().size(); ++i) {
        const Segment& seg = tr.segments()[i];
        const std::vector<double> cuts = seg.breakpoints();
        for (size_t c = 0; c + 1 < cuts.size(); ++c) {
            const double a = cuts[c], b = cuts[c + 1];
            if (!(b > a)) continue;
            const int n = 2 * std::max(100, static_cast<int>(per_segment * (b - a) / seg.duration() / 2));
            Vec2 sq_sum = Vec2::Zero(), power_sum = Vec2::Zero();
            for (int k = 0; k <= n; ++k) {
                const double tau = k == 0 ? std::nextafter(a, b) : k == n ? std::nextafter(b, a) : a + (b - a) * k / n;
                const TrajectorySample s = tr.sample_segment(i, tau);
                const Vec2 tau_id = inverse_dynamics(model, s.q, s.qd, s.qdd);
                const Vec2 power = tau_id.cwiseProduct(s.qd).cwiseAbs();
                m.peak_qd = m.peak_qd.cwiseMax(s.qd.cwiseAbs());
                m.peak_qdd = m.peak_qdd.cwiseMax(s.qdd.cwiseAbs());
                m.peak_tau = m.peak_tau.cwiseMax(tau_id.cwiseAbs());
                m.peak_power = m.peak_power.cwiseMax(power);
                m.min_abs_det_j = std::min(m.min_abs_det_j, std::abs(jacobian_determinant(model, s.q)));
                const double w = (k == 0 || k == n) ? 1.0 : (k % 2 ? 4.0 : 2.0);  // Simpson
                sq_sum += w * tau_id.cwiseProduct(tau_id);
                power_sum += w * power;
            }
            m.rms_tau += sq_sum * (b - a) / (3.0 * n);
            m.energy += power_sum * (b - a) / (3.0 * n);
        }
    }
    m.rms_tau = (m.rms_tau / tr.duration()).cwiseSqrt();
    return m;
}

class AgainstBruteForce : public ::testing::TestWithParam<const char*> {};

TEST_P(AgainstBruteForce, FiguresAreTheMaximaAndIntegralsOfTheContinuousMotion) {
    const std::string file = std::string(SCARASIM_SOURCE_DIR) + "/configs/" + GetParam();
    const Task task = load_task(file);
    const RobotModel model(task.robot);
    const TaskPlan p = plan_task(task, model);
    ASSERT_TRUE(p.trajectory);
    const PlanMetrics& m = p.report.metrics;
    const PlanMetrics b = brute_force(*p.trajectory, model, 120000);
    for (int j = 0; j < 2; ++j) {
        SCOPED_TRACE("joint " + std::to_string(j + 1));
        // A sampled maximum can only be below the true one: never above what the scan found, and within
        // what the spacing of the samples can miss.
        auto peak = [](double scan, double sampled) {
            EXPECT_GE(scan, sampled * (1.0 - 1e-12) - 1e-12);
            EXPECT_LE(scan, sampled * (1.0 + 2e-4) + 1e-9);
        };
        peak(m.peak_qd[j], b.peak_qd[j]);
        peak(m.peak_qdd[j], b.peak_qdd[j]);
        peak(m.peak_tau[j], b.peak_tau[j]);
        peak(m.peak_power[j], b.peak_power[j]);
        EXPECT_NEAR(m.rms_tau[j], b.rms_tau[j], 1e-7 * b.rms_tau[j] + 1e-12);
        EXPECT_NEAR(m.energy[j], b.energy[j], 1e-7 * b.energy[j] + 1e-12);
    }
    EXPECT_LE(m.min_abs_det_j, b.min_abs_det_j * (1.0 + 1e-12));
    EXPECT_GE(m.min_abs_det_j, b.min_abs_det_j * (1.0 - 1e-4));
}

INSTANTIATE_TEST_SUITE_P(Configs, AgainstBruteForce,
                         ::testing::Values("demo.yaml", "pick_and_place.yaml", "rectangle.yaml", "bezier.yaml",
                                           "circle.yaml", "three_lines.yaml", "cycle_3kg.yaml", "joint_move.yaml"),
                         [](const auto& info) {
                             std::string name = info.param;
                             return name.substr(0, name.find('.'));
                         });

// ------------------------------------------------------------------ geometry along paths

TEST(PlanCheck, AJointLimitInsideAPathIsFoundWhereItStarts) {
    // 0.55 preset, righty: the line (0.30, 0.10) -> (-0.30, 0.10) passes 0.1 m from the base, where
    // cos theta2 = (0.01 - 0.0625 - 0.09) / 0.15 = -0.95 asks for theta2 = 161.8 deg against 150 deg.
    const Planned p = plan("start: {xy: [0.30, 0.10], elbow: righty}\nmotion:\n"
                           "  - {type: line, to: [-0.30, 0.10], speed: 0.2, accel: 1}\nsimulate: {rate: 2}\n");
    ASSERT_FALSE(p.plan.report.feasible());
    const Violation* v = find(p.plan.report, ViolationKind::joint_limit, 1);
    ASSERT_NE(v, nullptr);
    EXPECT_NEAR(rad_to_deg(v->value), rad_to_deg(std::acos(-0.95)), 1e-6);
    EXPECT_NEAR(rad_to_deg(v->limit), 150.0, 1e-12);
    // It starts where theta2 = 150 deg: |p|^2 = L1^2 + L2^2 + 2 L1 L2 cos 150 deg, on the line y = 0.1.
    const double r2 = 0.09 + 0.0625 + 0.15 * std::cos(deg_to_rad(150.0));
    EXPECT_NEAR(v->point.x(), std::sqrt(r2 - 0.01), 1e-6);
    EXPECT_NEAR(v->point.y(), 0.10, 1e-12);
}

TEST(PlanCheck, AnArcThatLeavesTheWorkspaceBetweenSamplesIsUnreachable) {
    // Around (0.30, 0) with radius 0.26 from (0.30, -0.26) to (0.30, 0.26): its outermost point (0.56, 0)
    // is 1 cm beyond the reach while both ends are well inside.
    const Planned p = plan("start: {xy: [0.30, -0.26], elbow: righty}\nmotion:\n"
                           "  - {type: arc, center: [0.30, 0.0], to: [0.30, 0.26], speed: 0.5, accel: 2}\nsimulate: {rate: 3}\n");
    const Violation* v = find(p.plan.report, ViolationKind::unreachable);
    ASSERT_NE(v, nullptr);
    EXPECT_FALSE(v->inner_hole);
    EXPECT_NEAR(v->value, 0.56, 1e-9);
    EXPECT_NEAR(v->point.norm(), 0.55, 1e-9);  // where it leaves the workspace
    // A line through the inner hole (radius 0.05) with joint 2 free to fold.
    const Planned h = plan("robot: {joint_limits: [[-180, 180], [-180, 180]]}\nstart: {xy: [0.20, 0.03], elbow: righty}\n"
                           "motion:\n  - {type: line, to: [-0.20, 0.03], speed: 0.5, accel: 2}\n");
    const Violation* inner = find(h.plan.report, ViolationKind::unreachable);
    ASSERT_NE(inner, nullptr);
    EXPECT_TRUE(inner->inner_hole);
    EXPECT_NEAR(inner->value, 0.03, 1e-9);
}

TEST(PlanCheck, ThetaOneRunsOnContinuouslyAroundTheBase) {
    // A full circle around the base with joint 1 free: theta1 passes +-180 deg without a jump.
    const Planned p = plan("robot: {joint_limits: [[-400, 400], [-150, 150]]}\nstart: {xy: [-0.40, 0.05], elbow: righty}\n"
                           "motion:\n  - {type: circle, center: [0, 0], speed: 0.3, accel: 1, direction: cw}\n");
    ASSERT_TRUE(p.plan.report.feasible());
    const std::vector<PlanRow> rows = sample_plan(*p.plan.trajectory, p.model, 1000.0);
    ASSERT_GT(rows.size(), 100u);
    for (size_t k = 1; k < rows.size(); ++k)
        ASSERT_LT(std::abs(rows[k].sample.q[0] - rows[k - 1].sample.q[0]), 0.05) << "row " << k;
    const Vec2 start = rows.front().sample.q, end = rows.back().sample.q;
    EXPECT_NEAR(end[0] - start[0], -2.0 * kPi, 1e-9);  // one turn, clockwise
}

// ------------------------------------------------------------------ what cannot be done, and what is bad input

TEST(PlanCheck, AbsurdlySmallLimitsAreNotAZeroSecondPlan) {
    try {
        plan("robot: {max_velocity: [1e-200, 1e-200]}\nstart: {q: [0, 90]}\n"
             "motion:\n  - {type: joint, to: {q: [10, 80]}, profile: time_optimal}\n");
        FAIL() << "planned";
    } catch (const TaskFailure& e) {
        EXPECT_NE(std::string(e.what()).find("t.yaml:4: motion[0]"), std::string::npos) << e.what();
    }
    try {
        plan("robot: {max_velocity: [1e-200, 1e-200], max_acceleration: [1, 1]}\nstart: {q: [0, 90]}\n"
             "motion:\n  - {type: joint, to: {q: [10, 80]}}\n");
        FAIL() << "planned";
    } catch (const TaskFailure& e) {
        EXPECT_NE(std::string(e.what()).find("t.yaml:4: motion[0]: this move would last"), std::string::npos) << e.what();
    }
}

TEST(PlanCheck, AContradictoryMotionIsAnInputErrorWhereTheTaskIsRead) {
    struct Case {
        const char* text;
        const char* message;
    };
    const Case cases[] = {
        {"start: {xy: [0.35, 0.0]}\nmotion:\n  - {type: circle, center: [0.35, 0.0], speed: 0.5, accel: 2}\n",
         "t.yaml:3: motion[0].center: the tip (0.35, 0) is the centre of the circle"},
        {"start: {xy: [0.35, 0.0]}\nmotion:\n  - {type: line, to: [1e300, 0], speed: 0.5, accel: 2}\n",
         "t.yaml:3: motion[0].to[0]: '1e300' is out of range"},
        {"motion:\n  - {type: line, to: [0.3, 0.2], duration: 1, speed: 0.5}\n",
         "t.yaml:2: motion[0].duration: give either a duration or limits"},
        {"start: {xy: [0.35, 0.0]}\nmotion:\n  - {type: line, to: [0.3, 0.1], speed: 1, accel: 2}\n"
         "  - {type: arc, center: [0.3, 0.0], to: [0.25, 0.0], speed: 1, accel: 2}\n",
         "t.yaml:4: motion[1]: the target is 0.05 m from the centre but the start is 0.1 m"},
        {"motion:\n  - {type: joint, to: {q: [10, 20]}, profile: scurve}\n", "t.yaml:2: motion[0]: a scurve profile needs"},
    };
    for (const Case& c : cases) {
        try {
            yaml_task(c.text);
            ADD_FAILURE() << "read: " << c.text;
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
        }
    }
}

TEST(PlanCheck, ASingularMassMatrixIsAnInputError) {
    try {
        yaml_task("robot:\n  links:\n    - {length: 0.3, com: 0, mass: 1, inertia: 0}\n"
                  "    - {length: 0.25, com: 0.25, mass: 1, inertia: 0}\n");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("t.yaml:3: robot.links: the mass matrix M(q) is singular"), std::string::npos)
            << e.what();
    }
}

}  // namespace
}  // namespace scarasim

namespace scarasim {
namespace {

// What check calls feasible, a run with an exact-model controller carries out without hitting a joint
// limit: plans that run exactly to the limits, forth and back, under feedforward and computed torque.
TEST(PlanCheck, FeasiblePlansRunWithoutJointLimitEvents) {
    const char* motions[] = {
        "start: {q: [0, 90]}\nmotion:\n  - {type: joint, to: {q: [140, 150]}, duration: 0.8}\n"
        "  - {type: joint, to: {q: [-140, -150]}, duration: 1.5}\n  - {type: joint, to: {q: [140, 150]}, duration: 1.5}\n",
        "robot: {max_torque: [60, 25], max_acceleration: [6000, 12000]}\nstart: {q: [-140, 0]}\nmotion:\n"
        "  - {type: joint, to: {q: [140, 150]}, profile: time_optimal}\n  - {type: joint, to: {q: [-140, -150]}, profile: time_optimal}\n",
    };
    const fs::path dir = fs::temp_directory_path() / ("scarasim-limits-" + std::to_string(::getpid()));
    for (const char* motion : motions)
        for (const char* controller : {"feedforward", "computed_torque"}) {
            SCOPED_TRACE(std::string(controller) + "\n" + motion);
            const Task task = yaml_task(std::string(motion) + "simulate: {controller: " + controller + "}\n");
            ASSERT_TRUE(plan_task(task, RobotModel(task.robot)).report.feasible());
            RunOptions options;
            options.output_dir = dir.string();
            options.plots = false;
            options.quiet = true;
            std::ostringstream log;
            const RunResult r = run_task(task, options, log);
            EXPECT_EQ(r.exit_code, 0) << r.error;
            ASSERT_TRUE(r.simulation);
            EXPECT_FALSE(r.simulation->limit_event);
        }
    fs::remove_all(dir);
}

// A quantity with a corner narrower than the grid (a motor torque riding its limit over a torque-speed
// curve with a corner: a bump of one planner interval where the motor speed passes the corner) is seen
// once the instants where the speed passes the corner are grid points.
TEST(ContinuousScanCorners, ACornerBetweenGridPointsIsSeen) {
    constexpr double kCorner = 503.3, kHeight = 3e-5;  // motor speed of the corner [rad/s]; the bump
    auto motion = [](double t) {
        MotionState s;
        s.t = t;
        s.q = Vec2(t, 0.0);
        s.w_m = Vec2(1000.0 * t, 0.0);
        return s;
    };
    // On a plateau just below 1 that wiggles (so that grid maxima lie elsewhere), a tent 1e-4 s wide.
    const Quantity ratio = [](const MotionState& s) {
        return 1.0 - 1e-7 + 1e-9 * std::sin(2.0 * kPi * 37.0 * s.t) + kHeight * std::max(0.0, 1.0 - std::abs(s.w_m[0] - kCorner) / 0.05);
    };
    ContinuousScan scan(motion, {0.0, 1.0});
    scan.add_crossings({[](const MotionState& s) { return std::abs(s.w_m[0]) - kCorner; }});
    const std::vector<Excursion> over = scan.above(ratio, 1.0 + 1e-6);
    ASSERT_EQ(over.size(), 1u);
    EXPECT_NEAR(over[0].worst.t, kCorner / 1000.0, 1e-12);
    EXPECT_NEAR(over[0].worst.value, 1.0 - 1e-7 + 1e-9 * std::sin(2.0 * kPi * 37.0 * kCorner / 1000.0) + kHeight, 1e-12);
    EXPECT_NEAR(scan.maximum(ratio).value, over[0].worst.value, 1e-15);
    // The grid stays in time order.
    for (size_t k = 1; k < scan.grid().size(); ++k) ASSERT_LT(scan.grid()[k - 1].t, scan.grid()[k].t);
}

}  // namespace
}  // namespace scarasim
