// Kernel timings: FK, closed-form IK (both elbows), numerical IK, Jacobian, inverse and forward dynamics.
// Run: build/bench/bench_kernels --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "scarasim/dynamics.hpp"
#include "scarasim/kinematics.hpp"
#include "scarasim/presets.hpp"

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

BENCHMARK(BM_ForwardKinematics);
BENCHMARK(BM_InverseKinematicsBothElbows);
BENCHMARK(BM_InverseKinematicsNumerical);
BENCHMARK(BM_Jacobian);
BENCHMARK(BM_InverseDynamics);
BENCHMARK(BM_ForwardDynamics);

}  // namespace

BENCHMARK_MAIN();
