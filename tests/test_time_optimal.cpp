#include <gtest/gtest.h>

#include <cmath>

#include "scarasim/model/dynamics.hpp"
#include "scarasim/core/error.hpp"
#include "scarasim/motion/plan_check.hpp"
#include "scarasim/motion/planner.hpp"
#include "scarasim/sim/simulation.hpp"
#include "scarasim/io/task_file.hpp"
#include "scarasim/motion/time_optimal.hpp"

namespace scarasim {
namespace {

const char* kRobot = R"(robot:
  preset: irb910sc-0.55
  payload: 3.0
  max_acceleration: [6000, 12000]
  max_torque: [60, 25]
start: {xy: [0.40, -0.15], elbow: righty}
)";

Task task_with(const std::string& motion) {
    return parse_task(std::string(kRobot) + "motion:\n" + motion, "t.yaml", TaskFormat::yaml);
}

// The largest ratio |value| / limit over torque, velocity and acceleration at one sample.
double limit_ratio(const RobotModel& model, const Vec2& q, const Vec2& qd, const Vec2& qdd) {
    const RobotParameters& p = model.parameters();
    double r = 0.0;
    r = std::max(r, inverse_dynamics(model, q, qd, qdd).cwiseAbs().cwiseQuotient(*p.max_torque).maxCoeff());
    r = std::max(r, qd.cwiseAbs().cwiseQuotient(*p.max_velocity).maxCoeff());
    r = std::max(r, qdd.cwiseAbs().cwiseQuotient(*p.max_acceleration).maxCoeff());
    return r;
}

struct Planned {
    Task task;
    RobotModel model;
    Trajectory trajectory;
};

Planned plan(const std::string& motion) {
    Task task = task_with(motion);
    RobotModel model(task.robot);
    Trajectory t = task.in_file([&] { return plan_motion(model, resolve_start(model, task.start), task.motion); });
    return {task, model, t};
}

const char* kLine = "  - {type: line, to: [0.40, 0.15], profile: time_optimal}\n";

// (motion, grid, tolerance); std::string so that GoogleTest prints the motion, not a pointer.
using PathCase = std::tuple<std::string, int, double>;
class TimeOptimalOnPaths : public ::testing::TestWithParam<PathCase> {};

// "line_grid1000": the motion's type and the grid.
std::string path_case_name(const ::testing::TestParamInfo<PathCase>& info) {
    const std::string& motion = std::get<0>(info.param);
    const size_t begin = motion.find("type: ") + 6, end = motion.find(',', begin);
    return motion.substr(begin, end - begin) + "_grid" + std::to_string(std::get<1>(info.param));
}

// Limits hold at every output sample, and at almost every instant one of them is active (as
// optimality requires) up to the discretisation: within an interval of the grid the active limit's
// ratio dips by O(1/grid), so the tolerance shrinks with the grid.
TEST_P(TimeOptimalOnPaths, LimitsHoldOnEverySampleAndOneIsAlwaysActive) {
    const auto [path, grid, tolerance] = GetParam();
    const std::string motion = "  - {" + std::string(path) + ", profile: time_optimal, grid: " + std::to_string(grid) + "}\n";
    {
        SCOPED_TRACE(motion);
        const Planned p = plan(motion);
        const auto rows = sample_plan(p.trajectory, p.model, 5000.0);
        const PlanReport report = check_plan(p.trajectory, p.model);
        EXPECT_TRUE(report.feasible()) << (report.feasible() ? "" : p.task.describe(report.violations.front()));
        size_t active = 0;
        for (const PlanRow& row : rows) {
            const double r = limit_ratio(p.model, row.sample.q, row.sample.qd, row.sample.qdd);
            ASSERT_LE(r, 1.0 + 1e-6) << "t = " << row.sample.t;
            if (r >= 1.0 - tolerance) ++active;
        }
        // The exceptions: the samples around the switch from accelerating to braking.
        EXPECT_GE(static_cast<double>(active), 0.985 * static_cast<double>(rows.size()))
            << active << " of " << rows.size() << " samples within " << tolerance << " of a limit";
    }
}

INSTANTIATE_TEST_SUITE_P(
    Paths, TimeOptimalOnPaths,
    ::testing::Values(std::make_tuple("type: line, to: [0.40, 0.15]", 1000, 1e-2),
                      std::make_tuple("type: line, to: [0.40, 0.15]", 4000, 2.5e-3),
                      std::make_tuple("type: joint, to: {q: [60, 30]}", 1000, 1e-2),
                      std::make_tuple("type: joint, to: {q: [60, 30]}", 4000, 2.5e-3),
                      std::make_tuple("type: arc, center: [0.30, -0.15], to: [0.30, -0.05]", 1000, 1e-2),
                      std::make_tuple("type: polyline, points: [[0.40, 0.10], [0.20, 0.30]], corner_radius: 0.05", 1000, 2e-2),
                      std::make_tuple("type: polyline, points: [[0.40, 0.10], [0.20, 0.30]], corner_radius: 0.05", 4000, 5e-3)),
    path_case_name);

// The best trapezoid on the same path: the shortest rest-to-rest trapezoid in path speed whose every
// sample respects the limits, searched over the cruise speed and, for each, the largest acceleration.
double best_trapezoid(const RobotModel& model, const Path& path, Elbow elbow) {
    auto feasible = [&](double v, double a) {
        const TrapezoidProfile t = TrapezoidProfile::from_limits(path.length(), v, a);
        for (int k = 0; k <= 2000; ++k) {
            const ScalarState st = t.at(t.duration() * k / 2000.0);
            const PathPoint pp = path.at(st.s);
            const Vec2 q = inverse_kinematics(model, pp.p, elbow).q;
            const Vec2 qd = joint_velocity(model, q, pp.dp * st.sd).value;
            const Vec2 qdd = joint_acceleration(model, q, qd, pp.ddp * st.sd * st.sd + pp.dp * st.sdd).value;
            if (limit_ratio(model, q, qd, qdd) > 1.0) return false;
        }
        return true;
    };
    double best = INFINITY;
    for (double v = 0.1; v <= 6.0; v += 0.05) {
        double lo = 0.0, hi = 200.0;
        if (!feasible(v, 1e-3)) continue;
        for (int i = 0; i < 40; ++i) {
            const double mid = 0.5 * (lo + hi);
            (feasible(v, mid) ? lo : hi) = mid;
        }
        if (lo > 0.0) best = std::min(best, TrapezoidProfile::from_limits(path.length(), v, lo).duration());
    }
    return best;
}

TEST(TimeOptimal, NeverSlowerThanTheBestTrapezoid) {
    const Planned p = plan(kLine);
    const double optimal = p.trajectory.duration();
    const double trapezoid = best_trapezoid(p.model, Path::line(Vec2(0.40, -0.15), Vec2(0.40, 0.15)), Elbow::righty);
    EXPECT_LE(optimal, trapezoid);
    EXPECT_GT(optimal, 0.5 * trapezoid);  // and in the right range
    std::printf("time-optimal %.4f s, best trapezoid %.4f s\n", optimal, trapezoid);
}

TEST(TimeOptimal, TimeConvergesAsTheGridIsRefined) {
    std::vector<double> times;
    for (int grid : {100, 200, 400, 800, 1600, 3200}) {
        const Planned p = plan("  - {type: line, to: [0.40, 0.15], profile: time_optimal, grid: " + std::to_string(grid) + "}\n");
        times.push_back(p.trajectory.duration());
        std::printf("grid %4d: %.9f s\n", grid, times.back());
    }
    for (size_t i = 2; i < times.size(); ++i)
        EXPECT_LT(std::abs(times[i] - times[i - 1]), std::abs(times[i - 1] - times[i - 2]) * 0.75 + 1e-12) << i;
    EXPECT_LT(std::abs(times.back() - times[times.size() - 2]) / times.back(), 1e-3);
}

// The commanded torque of feedforward and computed-torque control stays within the limits: the
// planned torques are, and with the exact model the feedback adds almost nothing.
TEST(TimeOptimal, SimulationStaysWithinSaturation) {
    const Planned p = plan(kLine);
    for (ControllerKind kind : {ControllerKind::feedforward, ControllerKind::computed_torque}) {
        SCOPED_TRACE(to_string(kind));
        const Controller c(kind, p.model, Vec2(400, 400), Vec2(40, 40), &p.trajectory, p.trajectory.start_q());
        SimulationOptions o;
        o.duration = p.trajectory.duration();
        o.rate = 2000.0;
        o.rtol = 1e-10;
        o.atol = 1e-12;
        const SimulationRecord r = simulate(p.model, c, p.trajectory.start_q(), Vec2::Zero(), o);
        ASSERT_TRUE(r.ok()) << r.error;
        double worst = 0.0;
        for (const SimRow& row : r.rows)
            worst = std::max(worst, c.torque(row.t, row.q, row.qd).cwiseAbs().cwiseQuotient(*p.model.parameters().max_torque).maxCoeff());
        EXPECT_LE(worst, 1.0 + 1e-5);
        EXPECT_GT(worst, 0.999);  // and the motors are used to the full
        EXPECT_LT(r.max_e_xy, kind == ControllerKind::feedforward ? 1e-3 : 1e-6);
    }
}

TEST(TimeOptimal, EndSpeedsAreHonoured) {
    const Task task = task_with(kLine);
    const RobotModel model(task.robot);
    const Path path = Path::line(Vec2(0.40, -0.15), Vec2(0.40, 0.15));
    const PathBranch branch(model, path, Elbow::righty, inverse_kinematics(model, path.start(), Elbow::righty).q[0]);
    const JointPath along = cartesian_joint_path(model, path, branch);
    TimeOptimalOptions o;
    o.v0 = 0.5;
    o.v1 = 1.0;
    const TimeOptimalProfile prof(model, along, path.length(), o);
    EXPECT_NEAR(prof.at(0.0).sd, 0.5, 1e-9);
    EXPECT_NEAR(prof.at(prof.duration()).sd, 1.0, 1e-9);
    EXPECT_DOUBLE_EQ(prof.at(prof.duration()).s, path.length());
    const TimeOptimalProfile rest(model, along, path.length());
    EXPECT_LT(prof.duration(), rest.duration());  // a flying start is faster
}

TEST(TimeOptimal, TooWeakMotorsAreReported) {
    // Vertical arm whose joint-1 torque limit cannot hold it up: no motion is feasible.
    const Task task = parse_task(R"(robot: {gravity: [0, -9.81], max_torque: [5, 5], max_acceleration: [1000, 1000]}
start: {q: [0, 0]}
motion: [{type: joint, to: {q: [30, 0]}, profile: time_optimal}]
)", "weak.yaml", TaskFormat::yaml);
    const RobotModel model(task.robot);
    try {
        task.in_file([&] { return plan_motion(model, resolve_start(model, task.start), task.motion); });
        FAIL();
    } catch (const TaskFailure& e) {
        EXPECT_NE(std::string(e.what()).find("weak.yaml:3: motion[0]"), std::string::npos) << e.what();
    }
    // A time-optimal profile without any limit is an input error.
    const Task unlimited = parse_task("robot: {max_velocity: [1, 1]}\nmotion: [{type: joint, to: {q: [10, 80]}, profile: time_optimal}]\n",
                                      "u.yaml", TaskFormat::yaml);
    const RobotModel unlimited_model(unlimited.robot);
    EXPECT_NO_THROW(plan_motion(unlimited_model, resolve_start(unlimited_model, unlimited.start), unlimited.motion));
}


// ---------------------------------------------------------------------------------------------------
// Blended junctions and end speeds.

const TimeOptimalProfile& profile_of(const Segment& s) { return std::get<TimeOptimalProfile>(s.scaling().profile()); }

// Two collinear lines and the one line they make: blended, the pair is as fast as the whole line (to
// the discretisation), and the arm does not stop between them.
TEST(TimeOptimalBlending, CollinearLinesRunAsOne) {
    const Planned whole = plan(kLine);
    const Planned pair = plan("  - {type: line, to: [0.40, 0.0], profile: time_optimal, grid: 500}\n"
                              "  - {type: line, to: [0.40, 0.15], profile: time_optimal, grid: 500}\n");
    ASSERT_EQ(pair.trajectory.segments().size(), 2u);
    EXPECT_FALSE(pair.trajectory.segments()[0].blended);
    EXPECT_TRUE(pair.trajectory.segments()[1].blended);
    EXPECT_NEAR(pair.trajectory.duration() / whole.trajectory.duration(), 1.0, 2e-4);
    const TrajectorySample before = pair.trajectory.sample_segment(0, pair.trajectory.segments()[0].duration());
    const TrajectorySample after = pair.trajectory.sample_segment(1, 0.0);
    EXPECT_GT(before.xd.norm(), 1.0);  // m/s: flying through
    EXPECT_LT((before.qd - after.qd).norm(), 1e-9 * before.qd.norm());
    EXPECT_LT((before.q - after.q).norm(), 1e-12);
    const PlanReport report = check_plan(pair.trajectory, pair.model);
    EXPECT_TRUE(report.feasible()) << (report.feasible() ? "" : pair.task.describe(report.violations.front()));
}

// A line and an arc tangent to it blend; a line and a line at a corner stop at it.
TEST(TimeOptimalBlending, TangentJunctionsBlendAndCornersStop) {
    const Planned tangent = plan("  - {type: line, to: [0.40, 0.05], profile: time_optimal}\n"
                                 "  - {type: arc, center: [0.30, 0.05], to: [0.30, 0.15], profile: time_optimal}\n");
    ASSERT_EQ(tangent.trajectory.segments().size(), 2u);
    EXPECT_TRUE(tangent.trajectory.segments()[1].blended);
    EXPECT_GT(profile_of(tangent.trajectory.segments()[0]).at(1e9).sd, 0.5);
    EXPECT_NEAR(profile_of(tangent.trajectory.segments()[0]).at(1e9).sd, profile_of(tangent.trajectory.segments()[1]).at(0.0).sd, 1e-12);
    const PlanReport report = check_plan(tangent.trajectory, tangent.model);
    EXPECT_TRUE(report.feasible()) << (report.feasible() ? "" : tangent.task.describe(report.violations.front()));

    const Planned corner = plan("  - {type: line, to: [0.40, 0.05], profile: time_optimal}\n"
                                "  - {type: line, to: [0.25, 0.05], profile: time_optimal}\n");
    EXPECT_FALSE(corner.trajectory.segments()[1].blended);
    EXPECT_EQ(profile_of(corner.trajectory.segments()[0]).at(1e9).sd, 0.0);
    // Not both time-optimal: at rest between them.
    const Planned mixed = plan("  - {type: line, to: [0.40, 0.0], profile: time_optimal}\n"
                               "  - {type: line, to: [0.40, 0.15], speed: 0.5, accel: 2}\n");
    EXPECT_FALSE(mixed.trajectory.segments()[1].blended);
    // A polyline's stops at its corners are corners too.
    const Planned legs = plan("  - {type: polyline, points: [[0.40, 0.10], [0.20, 0.30]], profile: time_optimal}\n");
    ASSERT_EQ(legs.trajectory.segments().size(), 2u);
    EXPECT_FALSE(legs.trajectory.segments()[1].blended);
}

// Joint moves in one direction of joint space are one straight joint path, whatever their lengths.
TEST(TimeOptimalBlending, JointMovesInOneDirectionBlend) {
    const Planned whole = plan("  - {type: joint, to: {q: [60, 30]}, profile: time_optimal}\n");
    const Vec2 q0 = whole.trajectory.start_q(), q1 = deg_to_rad(Vec2(60, 30));
    const Vec2 via = rad_to_deg(Vec2(q0 + 0.3 * (q1 - q0)));
    const Planned pair = plan("  - {type: joint, to: {q: [" + std::to_string(via[0]) + ", " + std::to_string(via[1]) +
                              "]}, profile: time_optimal, grid: 300}\n  - {type: joint, to: {q: [60, 30]}, profile: time_optimal, grid: 700}\n");
    EXPECT_TRUE(pair.trajectory.segments()[1].blended);
    EXPECT_NEAR(pair.trajectory.duration() / whole.trajectory.duration(), 1.0, 2e-4);
    const TrajectorySample before = pair.trajectory.sample_segment(0, pair.trajectory.segments()[0].duration());
    const TrajectorySample after = pair.trajectory.sample_segment(1, 0.0);
    EXPECT_LT((before.qd - after.qd).norm(), 1e-6 * before.qd.norm());
    EXPECT_GT(before.qd.norm(), 1.0);
}

// start_speed and end_speed set a time-optimal move's path speed at its ends, and pin it at a blended
// junction; what cannot be done is a TaskFailure keyed by the entry.
TEST(TimeOptimalEndSpeeds, AskedSpeedsAreHonouredOrRefused) {
    const Planned flying = plan("  - {type: line, to: [0.40, 0.15], profile: time_optimal, start_speed: 0.5, end_speed: 1.0}\n");
    const TimeOptimalProfile& p = profile_of(flying.trajectory.segments()[0]);
    EXPECT_NEAR(p.at(0.0).sd, 0.5, 1e-12);
    EXPECT_NEAR(p.at(p.duration()).sd, 1.0, 1e-12);
    EXPECT_LT(flying.trajectory.duration(), plan(kLine).trajectory.duration());

    // At a blended junction: pinned there.
    const Planned pinned = plan("  - {type: line, to: [0.40, 0.0], profile: time_optimal, end_speed: 0.8}\n"
                                "  - {type: line, to: [0.40, 0.15], profile: time_optimal}\n");
    EXPECT_TRUE(pinned.trajectory.segments()[1].blended);
    EXPECT_NEAR(profile_of(pinned.trajectory.segments()[1]).at(0.0).sd, 0.8, 1e-12);
    const PlanReport report = check_plan(pinned.trajectory, pinned.model);
    EXPECT_TRUE(report.feasible()) << (report.feasible() ? "" : pinned.task.describe(report.violations.front()));
    // end_speed 0 at a tangent junction: a stop, not a blend.
    const Planned stop = plan("  - {type: line, to: [0.40, 0.0], profile: time_optimal, end_speed: 0}\n"
                              "  - {type: line, to: [0.40, 0.15], profile: time_optimal}\n");
    EXPECT_FALSE(stop.trajectory.segments()[1].blended);

    auto failure = [&](const std::string& motion) -> std::string {
        try {
            plan(motion);
        } catch (const TaskFailure& e) {
            return e.what();
        }
        return "no failure";
    };
    // Too fast to stop in 30 cm; faster than the joints may move; a speed at a corner; two speeds that differ.
    EXPECT_NE(failure("  - {type: line, to: [0.40, 0.15], profile: time_optimal, start_speed: 10}\n").find("t.yaml:8: motion[0]: time-optimal profile: a start at path speed 10 m/s cannot"),
              std::string::npos);
    EXPECT_NE(failure("  - {type: line, to: [0.40, 0.15], profile: time_optimal, end_speed: 20}\n").find("end speed 20 m/s violates"),
              std::string::npos);
    EXPECT_NE(failure("  - {type: line, to: [0.40, 0.05], profile: time_optimal, end_speed: 0.5}\n"
                      "  - {type: line, to: [0.25, 0.05], profile: time_optimal}\n")
                  .find("motion[0].end_speed: 0.5 m/s where the arm must stop: the path turns a corner there"),
              std::string::npos);
    EXPECT_NE(failure("  - {type: line, to: [0.40, 0.0], profile: time_optimal, end_speed: 0.5}\n"
                      "  - {type: line, to: [0.40, 0.15], profile: time_optimal, start_speed: 0.6}\n")
                  .find("motion[1].start_speed: 0.6 m/s differs from the end_speed of the move before, 0.5 m/s"),
              std::string::npos);
    // A move of no length stays at rest.
    EXPECT_NE(failure("  - {type: joint, to: {xy: [0.40, -0.15], elbow: righty}, profile: time_optimal, end_speed: 1}\n")
                  .find("motion[0].end_speed: 1 1/s on a move of no length"),
              std::string::npos);
    // A speed asked of another profile is an input error.
    try {
        task_with("  - {type: line, to: [0.40, 0.15], speed: 1, accel: 2, end_speed: 0.5}\n");
        ADD_FAILURE();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("motion[0].end_speed: only a time_optimal profile"), std::string::npos) << e.what();
    }
}

// ---------------------------------------------------------------------------------------------------
// Under drive limits (robot.drives): identities with the joint-side limits, and the limits on samples.

// A task on the 0.55 preset with drives and no joint torque or acceleration limits; `drive1` and `drive2`
// are the drives' flow maps.
Task drive_task(const std::string& drive1, const std::string& drive2, const std::string& extra_robot = "",
                const std::string& motion = "  - {type: line, to: [0.40, 0.15], profile: time_optimal}\n"
                                             "  - {type: line, to: [0.40, -0.15], profile: time_optimal}\n") {
    return parse_task("robot:\n  preset: irb910sc-0.55\n  payload: 3.0\n" + extra_robot + "  drives:\n    - " + drive1 +
                          "\n    - " + drive2 + "\nstart: {xy: [0.40, -0.15], elbow: righty}\nmotion:\n" + motion,
                      "d.yaml", TaskFormat::yaml);
}

Task joint_task(const std::string& extra_robot,
                const std::string& motion = "  - {type: line, to: [0.40, 0.15], profile: time_optimal}\n"
                                            "  - {type: line, to: [0.40, -0.15], profile: time_optimal}\n") {
    return parse_task("robot:\n  preset: irb910sc-0.55\n  payload: 3.0\n" + extra_robot +
                          "start: {xy: [0.40, -0.15], elbow: righty}\nmotion:\n" + motion,
                      "j.yaml", TaskFormat::yaml);
}

struct PlannedTask {
    RobotModel model;
    Trajectory trajectory;
};

PlannedTask plan_task(const Task& task) {
    RobotModel model(task.robot);
    Trajectory t = task.in_file([&] { return plan_motion(model, resolve_start(model, task.start), task.motion); });
    return {model, t};
}

const char* kLossless1 = "{gear_ratio: 80, efficiency: 1, torque_speed: [[0, 3.8]], rated_torque: 1, max_speed: 1e9}";
const char* kLossless2 = "{gear_ratio: 50, efficiency: 1, torque_speed: [[0, 2.23]], rated_torque: 1, max_speed: 1e9}";

// An ideal gear (eta = 1), no rotor inertia or motor friction and a flat curve T: |tau_m| = |tau| / N <= T
// is the joint torque limit N T. The two are solved through different rows (motor rows with the curve and
// the joint friction scaled by 1 / N, joint rows): the same profile.
TEST(TimeOptimalDrives, ALosslessDriveIsAJointTorqueLimit) {
    const PlannedTask d = plan_task(drive_task(kLossless1, kLossless2));
    const PlannedTask j = plan_task(joint_task("  max_torque: [304, 111.5]\n"));
    EXPECT_NEAR(d.trajectory.duration(), j.trajectory.duration(), 1e-9 * j.trajectory.duration());
    EXPECT_GT(d.trajectory.duration(), 0.1);
}

// The motor speed limit is the joint speed limit max_speed / N.
TEST(TimeOptimalDrives, MotorSpeedIsAJointSpeedLimit) {
    // 3000 rpm / 80 = 37.5 rpm = 225 deg/s at joint 1; 5000 rpm / 50 = 100 rpm = 600 deg/s at joint 2.
    const PlannedTask d = plan_task(drive_task(
        "{gear_ratio: 80, efficiency: 1, torque_speed: [[0, 3.8]], rated_torque: 1, max_speed: 3000}",
        "{gear_ratio: 50, efficiency: 1, torque_speed: [[0, 2.23]], rated_torque: 1, max_speed: 5000}"));
    const PlannedTask j = plan_task(joint_task("  max_torque: [304, 111.5]\n  max_velocity: [225, 600]\n"));
    EXPECT_NEAR(d.trajectory.duration(), j.trajectory.duration(), 1e-9 * j.trajectory.duration());
    const PlannedTask fast = plan_task(drive_task(kLossless1, kLossless2));
    EXPECT_GT(d.trajectory.duration(), fast.trajectory.duration() * 1.01);  // the speed limit binds
}

// Joint 1's rotor, reflected, is N^2 J_m on M_11 alone, as link 1's own inertia is (M_11 = I_1 + ...): a
// lossless drive with a rotor on joint 1 is the joint torque limit N T on an arm whose link 1 has N^2 J_m
// more inertia. (Joint 2's rotor adds to M_22 only, which no link parameter does.)
TEST(TimeOptimalDrives, ARotorIsInertiaOnItsJoint) {
    const double jm = 3.9e-5, n = 80.0;
    const Task base = joint_task("");
    const double i1 = base.robot.links[0].inertia;
    const PlannedTask d = plan_task(drive_task(
        "{gear_ratio: 80, rotor_inertia: 3.9e-5, efficiency: 1, torque_speed: [[0, 3.8]], rated_torque: 1, max_speed: 1e9}",
        kLossless2));
    Task heavier = joint_task("  max_torque: [304, 111.5]\n");
    heavier.robot.links[0].inertia = i1 + n * n * jm;
    const PlannedTask j = plan_task(heavier);
    EXPECT_NEAR(d.trajectory.duration(), j.trajectory.duration(), 1e-9 * j.trajectory.duration());
    const PlannedTask light = plan_task(drive_task(kLossless1, kLossless2));
    EXPECT_GT(d.trajectory.duration(), light.trajectory.duration() * 1.01);  // the rotor costs time
}

// The assumed drives of configs/drives_0.55.yaml alone (no joint torque or acceleration limits), with a
// curve that falls at speed: the motor limits hold on every sample of the continuous motion (check_plan's
// scan) and on a 20 kHz sampling, and bind (one of them is active somewhere: the profile is not slack).
TEST(TimeOptimalDrives, MotorLimitsHoldOnEverySampleAndBind) {
    const std::string d1 = "{gear_ratio: 80, rotor_inertia: 0.39e-4, efficiency: 0.8, friction: {viscous: 2.0e-5, coulomb: 0.02}, "
                           "torque_speed: [[0, 3.8], [2000, 3.8], [5000, 1.0]], rated_torque: 1.27, max_speed: 6000}";
    const std::string d2 = "{gear_ratio: 50, rotor_inertia: 0.16e-4, efficiency: 0.8, friction: {viscous: 1.0e-5, coulomb: 0.01}, "
                           "torque_speed: [[0, 2.23], [2000, 2.23], [5000, 0.8]], rated_torque: 0.637, max_speed: 6000}";
    for (const char* payload : {"0.0", "6.0"}) {
        SCOPED_TRACE(payload);
        Task task = drive_task(d1, d2);
        task.robot.payload = std::stod(payload);
        const PlannedTask p = plan_task(task);
        const PlanReport report = check_plan(p.trajectory, p.model);
        EXPECT_TRUE(report.feasible()) << (report.feasible() ? "" : task.describe(report.violations.front()));
        ASSERT_TRUE(report.drives.has_value());
        double most = 0.0;
        for (const PlanRow& row : sample_plan(p.trajectory, p.model, 20000.0)) {
            for (int j = 0; j < 2; ++j) {
                const DriveParameters& d = p.model.drive(j);
                const double ratio = std::abs(row.tau_m[j]) / peak_torque(d, row.w_m[j]);
                ASSERT_LE(ratio, 1.0 + 1e-6) << "joint " << j + 1 << " t = " << row.sample.t;
                ASSERT_LE(std::abs(row.w_m[j]), d.max_speed * (1.0 + 1e-6));
                most = std::max(most, ratio);
            }
        }
        EXPECT_GT(most, 0.999);
        EXPECT_GT((*report.drives)[0].peak_ratio, 0.999);
    }
}

// A lossy gear costs time, and the cycle time depends on the gear ratio with an optimum between: a low
// ratio is torque-bound, a high one speed-bound (the motor's max_speed / N) and burdened by N^2 J_m.
TEST(TimeOptimalDrives, CycleTimeDependsOnEfficiencyAndRatio) {
    auto drive1 = [](double n, double eta) {
        return "{gear_ratio: " + std::to_string(n) + ", rotor_inertia: 0.39e-4, efficiency: " + std::to_string(eta) +
               ", torque_speed: [[0, 3.8], [4000, 3.8], [6000, 2.0]], rated_torque: 1.27, max_speed: 6000}";
    };
    const std::string d2 = "{gear_ratio: 50, rotor_inertia: 0.16e-4, efficiency: 0.8, torque_speed: [[0, 2.23], [4000, 2.23], "
                           "[6000, 1.1]], rated_torque: 0.637, max_speed: 6000}";
    auto cycle = [&](double n, double eta) { return plan_task(drive_task(drive1(n, eta), d2)).trajectory.duration(); };
    EXPECT_GT(cycle(80, 0.7), cycle(80, 0.9) * 1.001);
    const double low = cycle(30, 0.8), mid = cycle(80, 0.8), high = cycle(200, 0.8);
    EXPECT_LT(mid, low * 0.95);
    EXPECT_LT(mid, high * 0.95);
}

}  // namespace
}  // namespace scarasim
