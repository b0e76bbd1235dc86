// scarasim's kernels side by side with Orocos KDL on the same two-link arm and the same random inputs.
// Built only when KDL is found (Debian: liborocos-kdl-dev). Before timing, it checks that both libraries
// agree (an independent check of scarasim's kinematics and Newton–Euler-free dynamics).
// Run: build/bench/bench_kdl --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <kdl/chain.hpp>
#include <kdl/chainfdsolver_recursive_newton_euler.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "scarasim/model/dynamics.hpp"
#include "scarasim/model/kinematics.hpp"
#include "scarasim/model/presets.hpp"
#include "scarasim/sim/simulation.hpp"

namespace {

using namespace scarasim;

// KDL expresses a segment's inertia in the segment's tip frame: the centre of mass lies at lg - L.
KDL::Chain kdl_chain(const RobotModel& m) {
    KDL::Chain chain;
    for (int i = 0; i < 2; ++i) {
        const Link& l = m.link(i);
        chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ), KDL::Frame(KDL::Vector(l.length, 0, 0)),
                                      KDL::RigidBodyInertia(l.mass, KDL::Vector(l.com - l.length, 0, 0),
                                                            KDL::RotationalInertia(0, 0, l.inertia))));
    }
    return chain;
}

struct Setup {
    RobotModel model;
    KDL::Chain chain;
    KDL::Vector gravity;
    KDL::ChainFkSolverPos_recursive fk;
    KDL::ChainJntToJacSolver jac;
    KDL::ChainIdSolver_RNE id;
    KDL::ChainFdSolver_RNE fd;
    KDL::ChainIkSolverPos_LMA ik;
    std::vector<Vec2> q, qd, qdd, tau, points, seeds;

    explicit Setup(const RobotParameters& p)
        : model(p), chain(kdl_chain(model)), gravity(p.gravity.x(), p.gravity.y(), 0.0), fk(chain), jac(chain),
          id(chain, gravity), fd(chain, gravity),
          ik(chain, (Eigen::Matrix<double, 6, 1>() << 1, 1, 1, 0, 0, 0).finished(), 1e-12, 500) {
        std::mt19937_64 rng(7);
        std::uniform_real_distribution<double> u(0.0, 1.0), rate(-5.0, 5.0), acc(-50.0, 50.0);
        for (int i = 0; i < 1024; ++i) {
            const Vec2 qi(p.q_min[0] + u(rng) * (p.q_max[0] - p.q_min[0]), p.q_min[1] + u(rng) * (p.q_max[1] - p.q_min[1]));
            q.push_back(qi);
            qd.emplace_back(rate(rng), rate(rng));
            qdd.emplace_back(acc(rng), acc(rng));
            tau.emplace_back(acc(rng), acc(rng));
            points.push_back(tip_position(model, qi));
            seeds.emplace_back(p.q_min[0] + u(rng) * (p.q_max[0] - p.q_min[0]), p.q_min[1] + u(rng) * (p.q_max[1] - p.q_min[1]));
        }
    }
};

const Setup& setup() {
    static const Setup s(*find_preset("irb910sc-0.55"));
    return s;
}

KDL::JntArray jnt(const Vec2& v) {
    KDL::JntArray a(2);
    a(0) = v[0];
    a(1) = v[1];
    return a;
}

// Both libraries on the same inputs; exits with a message if they disagree.
void check_agreement(const RobotParameters& p, const char* name) {
    Setup s(p);
    double fk_err = 0, jac_err = 0, id_err = 0, fd_err = 0;
    for (size_t i = 0; i < s.q.size(); ++i) {
        KDL::Frame f;
        s.fk.JntToCart(jnt(s.q[i]), f);
        fk_err = std::max(fk_err, (Vec2(f.p.x(), f.p.y()) - tip_position(s.model, s.q[i])).norm());
        KDL::Jacobian j(2);
        s.jac.JntToJac(jnt(s.q[i]), j);
        const Mat2 ours = jacobian(s.model, s.q[i]);
        for (int r = 0; r < 2; ++r)
            for (int c = 0; c < 2; ++c) jac_err = std::max(jac_err, std::abs(j(r, c) - ours(r, c)));
        KDL::JntArray t(2), a(2);
        KDL::Wrenches none(2, KDL::Wrench::Zero());
        s.id.CartToJnt(jnt(s.q[i]), jnt(s.qd[i]), jnt(s.qdd[i]), none, t);
        id_err = std::max(id_err, (Vec2(t(0), t(1)) - inverse_dynamics(s.model, s.q[i], s.qd[i], s.qdd[i])).norm());
        s.fd.CartToJnt(jnt(s.q[i]), jnt(s.qd[i]), jnt(s.tau[i]), none, a);
        fd_err = std::max(fd_err, (Vec2(a(0), a(1)) - forward_dynamics(s.model, s.q[i], s.qd[i], s.tau[i])).norm());
    }
    std::fprintf(stderr, "agreement with KDL (%s): FK %.1e m, Jacobian %.1e m, inverse dynamics %.1e N m, forward dynamics %.1e rad/s^2\n",
                 name, fk_err, jac_err, id_err, fd_err);
    if (fk_err > 1e-12 || jac_err > 1e-12 || id_err > 1e-9 || fd_err > 1e-8) {
        std::fprintf(stderr, "scarasim and KDL disagree\n");
        std::exit(1);
    }
}

template <typename F>
void loop(benchmark::State& state, F f) {
    size_t i = 0;
    for (auto _ : state) {
        f(i);
        i = (i + 1) & 1023;
    }
}

void BM_Fk_scarasim(benchmark::State& st) {
    const auto& s = setup();
    loop(st, [&](size_t i) { benchmark::DoNotOptimize(tip_position(s.model, s.q[i])); });
}
void BM_Fk_kdl(benchmark::State& st) {
    auto& s = const_cast<Setup&>(setup());
    KDL::JntArray q(2);
    KDL::Frame f;
    loop(st, [&](size_t i) {
        q(0) = s.q[i][0];
        q(1) = s.q[i][1];
        s.fk.JntToCart(q, f);
        benchmark::DoNotOptimize(f);
    });
}
void BM_Jacobian_scarasim(benchmark::State& st) {
    const auto& s = setup();
    loop(st, [&](size_t i) { benchmark::DoNotOptimize(jacobian(s.model, s.q[i])); });
}
void BM_Jacobian_kdl(benchmark::State& st) {
    auto& s = const_cast<Setup&>(setup());
    KDL::JntArray q(2);
    KDL::Jacobian j(2);
    loop(st, [&](size_t i) {
        q(0) = s.q[i][0];
        q(1) = s.q[i][1];
        s.jac.JntToJac(q, j);
        benchmark::DoNotOptimize(j.data.data());
    });
}
void BM_InverseDynamics_scarasim(benchmark::State& st) {
    const auto& s = setup();
    loop(st, [&](size_t i) { benchmark::DoNotOptimize(inverse_dynamics(s.model, s.q[i], s.qd[i], s.qdd[i])); });
}
void BM_InverseDynamics_kdl(benchmark::State& st) {
    auto& s = const_cast<Setup&>(setup());
    KDL::JntArray q(2), qd(2), qdd(2), t(2);
    KDL::Wrenches none(2, KDL::Wrench::Zero());
    loop(st, [&](size_t i) {
        q(0) = s.q[i][0], q(1) = s.q[i][1], qd(0) = s.qd[i][0], qd(1) = s.qd[i][1], qdd(0) = s.qdd[i][0], qdd(1) = s.qdd[i][1];
        s.id.CartToJnt(q, qd, qdd, none, t);
        benchmark::DoNotOptimize(t.data.data());
    });
}
void BM_ForwardDynamics_scarasim(benchmark::State& st) {
    const auto& s = setup();
    loop(st, [&](size_t i) { benchmark::DoNotOptimize(forward_dynamics(s.model, s.q[i], s.qd[i], s.tau[i])); });
}
void BM_ForwardDynamics_kdl(benchmark::State& st) {
    auto& s = const_cast<Setup&>(setup());
    KDL::JntArray q(2), qd(2), t(2), a(2);
    KDL::Wrenches none(2, KDL::Wrench::Zero());
    loop(st, [&](size_t i) {
        q(0) = s.q[i][0], q(1) = s.q[i][1], qd(0) = s.qd[i][0], qd(1) = s.qd[i][1], t(0) = s.tau[i][0], t(1) = s.tau[i][1];
        s.fd.CartToJnt(q, qd, t, none, a);
        benchmark::DoNotOptimize(a.data.data());
    });
}

// The right-hand side y' = f(y) that CVODE calls, y = (q, qd), with no torque: scarasim's ArmOde
// (controller "none", saturation, forward dynamics) against KDL's forward dynamics packed the same way.
void BM_OdeRhs_scarasim(benchmark::State& st) {
    const auto& s = setup();
    const Controller none(ControllerKind::none, s.model, Vec2::Zero(), Vec2::Zero(), nullptr, Vec2::Zero());
    ArmOde ode(s.model, none, true);
    double ydot[4];
    loop(st, [&](size_t i) {
        const double y[4] = {s.q[i][0], s.q[i][1], s.qd[i][0], s.qd[i][1]};
        ode.rhs(0.0, y, ydot);
        benchmark::DoNotOptimize(ydot);
    });
}
void BM_OdeRhs_kdl(benchmark::State& st) {
    auto& s = const_cast<Setup&>(setup());
    KDL::JntArray q(2), qd(2), t(2), a(2);
    KDL::Wrenches none(2, KDL::Wrench::Zero());
    double ydot[4];
    loop(st, [&](size_t i) {
        const double y[4] = {s.q[i][0], s.q[i][1], s.qd[i][0], s.qd[i][1]};
        q(0) = y[0], q(1) = y[1], qd(0) = y[2], qd(1) = y[3];
        s.fd.CartToJnt(q, qd, t, none, a);
        ydot[0] = y[2], ydot[1] = y[3], ydot[2] = a(0), ydot[3] = a(1);
        benchmark::DoNotOptimize(ydot);
    });
}

// IK over the same reachable targets (FK of random in-limit poses); a failure is a target for which no
// returned solution lies within 1e-9 m of it (and, for scarasim, inside the joint limits).
void BM_Ik_scarasim_closed_form(benchmark::State& st) {
    const auto& s = setup();
    long failures = 0;
    loop(st, [&](size_t i) {
        const auto both = inverse_kinematics(s.model, s.points[i]);
        benchmark::DoNotOptimize(both);
        if (!both[0].ok() && !both[1].ok()) ++failures;
    });
    st.counters["failure_rate"] = benchmark::Counter(static_cast<double>(failures), benchmark::Counter::kAvgIterations);
}
void BM_Ik_scarasim_numerical(benchmark::State& st) {
    const auto& s = setup();
    long failures = 0;
    loop(st, [&](size_t i) {
        const NumericalIkResult r = inverse_kinematics_numerical(s.model, s.points[i], s.seeds[i]);
        benchmark::DoNotOptimize(r);
        if (r.error > 1e-9) ++failures;
    });
    st.counters["failure_rate"] = benchmark::Counter(static_cast<double>(failures), benchmark::Counter::kAvgIterations);
}
void BM_Ik_kdl_lma(benchmark::State& st) {
    auto& s = const_cast<Setup&>(setup());
    KDL::JntArray seed(2), out(2);
    long failures = 0;
    loop(st, [&](size_t i) {
        seed(0) = s.seeds[i][0];
        seed(1) = s.seeds[i][1];
        const KDL::Frame goal(KDL::Vector(s.points[i].x(), s.points[i].y(), 0.0));
        s.ik.CartToJnt(seed, goal, out);
        if ((tip_position(s.model, Vec2(out(0), out(1))) - s.points[i]).norm() > 1e-9) ++failures;
    });
    st.counters["failure_rate"] = benchmark::Counter(static_cast<double>(failures), benchmark::Counter::kAvgIterations);
}

BENCHMARK(BM_Fk_scarasim);
BENCHMARK(BM_Fk_kdl);
BENCHMARK(BM_Jacobian_scarasim);
BENCHMARK(BM_Jacobian_kdl);
BENCHMARK(BM_InverseDynamics_scarasim);
BENCHMARK(BM_InverseDynamics_kdl);
BENCHMARK(BM_ForwardDynamics_scarasim);
BENCHMARK(BM_ForwardDynamics_kdl);
BENCHMARK(BM_OdeRhs_scarasim);
BENCHMARK(BM_OdeRhs_kdl);
BENCHMARK(BM_Ik_scarasim_closed_form);
BENCHMARK(BM_Ik_scarasim_numerical);
BENCHMARK(BM_Ik_kdl_lma);

}  // namespace

int main(int argc, char** argv) {
    RobotParameters vertical = *find_preset("irb910sc-0.55");
    vertical.gravity = Vec2(1.5, -9.81);
    check_agreement(*find_preset("irb910sc-0.55"), "horizontal SCARA");
    check_agreement(vertical, "tilted gravity");
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
