// Kernel timings: FK, closed-form IK (both elbows), numerical IK, Jacobian, inverse and forward dynamics.
// Run: build/bench/bench_kernels --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "scarasim/model/dynamics.hpp"
#include "scarasim/model/kinematics.hpp"
#include "scarasim/motion/planner.hpp"
#include "scarasim/model/presets.hpp"
#include "scarasim/sim/simulation.hpp"
#include "scarasim/io/task_file.hpp"

namespace {

using namespace scarasim;

struct Inputs {
    RobotModel model{*find_preset("irb910sc-0.55")};
    std::vector<Vec2> q, qd, qdd, tau, points;
    Inputs() {
        std::mt19937_64 rng(1);
        std::uniform_real_distribution<double> angle(-2.4, 2.4), rate(-5.0, 5.0), acc(-50.0, 50.0);
        for (int i = 0; i < 1024; ++i) {
            q.emplace_back(angle(rng), angle(rng));
            qd.emplace_back(rate(rng), rate(rng));
            qdd.emplace_back(acc(rng), acc(rng));
            tau.emplace_back(acc(rng), acc(rng));
            points.push_back(tip_position(model, q.back()));
        }
    }
};

const Inputs& inputs() {
    static const Inputs in;
    return in;
}

template <typename F>
void loop(benchmark::State& state, F f) {
    size_t i = 0;
    for (auto _ : state) {
        benchmark::DoNotOptimize(f(i));
        i = (i + 1) & 1023;
    }
}

void BM_ForwardKinematics(benchmark::State& s) {
    const auto& in = inputs();
    loop(s, [&](size_t i) { return forward_kinematics(in.model, in.q[i]); });
}
void BM_InverseKinematicsBothElbows(benchmark::State& s) {
    const auto& in = inputs();
    loop(s, [&](size_t i) { return inverse_kinematics(in.model, in.points[i]); });
}
// The same along a path (consecutive points of a circle), as the planner calls it: the octant
// branches of atan2 are then predictable.
void BM_InverseKinematicsBothElbowsAlongAPath(benchmark::State& s) {
    const auto& in = inputs();
    std::vector<Vec2> circle;
    for (int i = 0; i < 1024; ++i) circle.push_back(Vec2(0.35, 0.0) + 0.12 * Vec2(std::cos(i * 2 * kPi / 1024), std::sin(i * 2 * kPi / 1024)));
    loop(s, [&](size_t i) { return inverse_kinematics(in.model, circle[i]); });
}
void BM_InverseKinematicsNumerical(benchmark::State& s) {
    const auto& in = inputs();
    loop(s, [&](size_t i) { return inverse_kinematics_numerical(in.model, in.points[i], in.q[(i + 1) & 1023]); });
}
void BM_Jacobian(benchmark::State& s) {
    const auto& in = inputs();
    loop(s, [&](size_t i) { return jacobian(in.model, in.q[i]); });
}
void BM_InverseDynamics(benchmark::State& s) {
    const auto& in = inputs();
    loop(s, [&](size_t i) { return inverse_dynamics(in.model, in.q[i], in.qd[i], in.qdd[i]); });
}
void BM_ForwardDynamics(benchmark::State& s) {
    const auto& in = inputs();
    loop(s, [&](size_t i) { return forward_dynamics(in.model, in.q[i], in.qd[i], in.tau[i]); });
}

// The ODE right-hand side CVODE calls: free motion, and computed torque following a planned line
// (the reference comes from the trajectory: closed-form IK, J^-1 and the time scaling at each call).
void BM_OdeRhs_FreeMotion(benchmark::State& s) {
    const auto& in = inputs();
    const Controller none(ControllerKind::none, in.model, Vec2::Zero(), Vec2::Zero(), nullptr, Vec2::Zero());
    ArmOde ode(in.model, none, true);
    double ydot[4];
    loop(s, [&](size_t i) {
        const double y[4] = {in.q[i][0], in.q[i][1], in.qd[i][0], in.qd[i][1]};
        ode.rhs(0.0, y, ydot);
        return ydot[3];
    });
}
void BM_OdeRhs_ComputedTorqueOnALine(benchmark::State& s) {
    const auto& in = inputs();
    const Task task = parse_task("start: {xy: [0.4, 0.0]}\nmotion: [{type: line, to: [0.2, 0.4], speed: 0.5, accel: 2}]\n",
                                 "bench.yaml", TaskFormat::yaml);
    const Trajectory plan = plan_motion(in.model, resolve_start(in.model, task.start), task.motion);
    const Controller ct(ControllerKind::computed_torque, in.model, Vec2(400, 400), Vec2(40, 40), &plan, plan.start_q());
    ArmOde ode(in.model, ct, true);
    double ydot[4];
    loop(s, [&](size_t i) {
        const double y[4] = {in.q[i][0], in.q[i][1], in.qd[i][0], in.qd[i][1]};
        ode.rhs(plan.duration() * static_cast<double>(i) / 1024.0, y, ydot);
        return ydot[3];
    });
}

// configs/free_swing.yaml in-process, as `scarasim run` simulates it: 10 s at rtol 1e-10 (Adams),
// 1001 rows.
void BM_SimulateFreeSwing10s(benchmark::State& s) {
    const Task task = load_task(SCARASIM_SOURCE_DIR "/configs/free_swing.yaml");
    const RobotModel model(task.robot);
    const Controller none(ControllerKind::none, model, Vec2::Zero(), Vec2::Zero(), nullptr, Vec2::Zero());
    SimulationOptions options = task.simulate.integration;
    options.duration = *task.simulate.duration;
    const Vec2 start = resolve_start(model, task.start);
    long steps = 0;
    for (auto _ : s) {
        const SimulationRecord result = simulate(model, none, start, task.start_qd, options);
        steps = result.stats.steps;
        benchmark::DoNotOptimize(result.rows.back().q[0]);
    }
    s.counters["steps"] = static_cast<double>(steps);
    s.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsIterationInvariantRate);
}

// Time-optimal scaling at 1000 grid intervals of one 300 mm stroke of configs/cycle_3kg.yaml on the robot `p`.
void time_optimal_stroke(benchmark::State& s, const RobotParameters& p) {
    const RobotModel model(p);
    const Path path = Path::line(Vec2(0.40, -0.15), Vec2(0.40, 0.15));
    const PathBranch branch(model, path, Elbow::righty, inverse_kinematics(model, path.start(), Elbow::righty).q[0]);
    const JointPath along = cartesian_joint_path(model, path, branch);
    for (auto _ : s) {
        const TimeOptimalProfile profile(model, along, path.length());
        benchmark::DoNotOptimize(profile.duration());
        s.counters["passes"] = profile.passes();
        s.counters["grid"] = static_cast<double>(profile.grid().size());
    }
}

// Under the limits of cycle_3kg.yaml, without friction and with viscous [1, 0.5] N m s/rad and Coulomb
// [2, 1] N m friction.
void time_optimal_line(benchmark::State& s, bool friction) {
    RobotParameters p = *find_preset("irb910sc-0.55");
    p.payload = 3.0;
    p.max_acceleration = deg_to_rad(Vec2(6000, 12000));
    p.max_torque = Vec2(60, 25);
    if (friction) {
        p.friction.viscous = Vec2(1.0, 0.5);
        p.friction.coulomb = Vec2(2.0, 1.0);
    }
    time_optimal_stroke(s, p);
}

// Under the assumed drives of configs/drives_0.55.yaml alone (no joint torque or acceleration limits;
// ABB's joint speeds): motor torque-speed curves, efficiency, rotor inertia, motor friction.
void BM_TimeOptimalLine300mmDrives(benchmark::State& s) {
    RobotParameters p = *find_preset("irb910sc-0.55");
    p.payload = 3.0;
    DriveParameters d1, d2;
    const double rpm = 2.0 * kPi / 60.0;
    d1.gear_ratio = 80, d1.rotor_inertia = 0.39e-4, d1.efficiency = 0.8, d1.viscous = 2.0e-5, d1.coulomb = 0.02;
    d1.torque_speed = {{0.0, 3.8}, {4000 * rpm, 3.8}, {6000 * rpm, 2.0}}, d1.rated_torque = 1.27, d1.max_speed = 6000 * rpm;
    d2.gear_ratio = 50, d2.rotor_inertia = 0.16e-4, d2.efficiency = 0.8, d2.viscous = 1.0e-5, d2.coulomb = 0.01;
    d2.torque_speed = {{0.0, 2.23}, {4000 * rpm, 2.23}, {6000 * rpm, 1.1}}, d2.rated_torque = 0.637, d2.max_speed = 6000 * rpm;
    p.drives = std::array<DriveParameters, 2>{d1, d2};
    time_optimal_stroke(s, p);
}

void BM_TimeOptimalLine300mm(benchmark::State& s) { time_optimal_line(s, false); }
void BM_TimeOptimalLine300mmFriction(benchmark::State& s) { time_optimal_line(s, true); }

BENCHMARK(BM_ForwardKinematics);
BENCHMARK(BM_InverseKinematicsBothElbows);
BENCHMARK(BM_InverseKinematicsBothElbowsAlongAPath);
BENCHMARK(BM_InverseKinematicsNumerical);
BENCHMARK(BM_Jacobian);
BENCHMARK(BM_InverseDynamics);
BENCHMARK(BM_ForwardDynamics);
BENCHMARK(BM_OdeRhs_FreeMotion);
BENCHMARK(BM_OdeRhs_ComputedTorqueOnALine);
BENCHMARK(BM_SimulateFreeSwing10s)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TimeOptimalLine300mm)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TimeOptimalLine300mmFriction)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TimeOptimalLine300mmDrives)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
