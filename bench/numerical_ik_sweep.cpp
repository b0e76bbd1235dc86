// How often the numerical IK fails: random (start, target) pairs, the targets FK of random in-limit
// joint angles, for every preset; with and without the restarts (the descent from the start alone).
//   build/bench/numerical_ik_sweep [pairs per preset, default 10000] [seed, default 2026]
#include <cstdio>
#include <cstdlib>
#include <random>

#include "scarasim/model/kinematics.hpp"
#include "scarasim/model/presets.hpp"

using namespace scarasim;

int main(int argc, char** argv) {
    const long n = argc > 1 ? std::atol(argv[1]) : 10000;
    const unsigned long seed = argc > 2 ? std::strtoul(argv[2], nullptr, 10) : 2026;
    if (n <= 0) {
        std::fprintf(stderr, "usage: numerical_ik_sweep [pairs > 0] [seed]\n");
        return 2;
    }
    for (const Preset& preset : presets()) {
        const RobotModel model(preset.parameters);
        std::mt19937_64 rng(seed);
        auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
        const Vec2 lo = model.q_min(), hi = model.q_max();
        NumericalIkOptions alone;
        alone.restarts = false;
        long failed_alone = 0, failed = 0, iterations_alone = 0, iterations = 0;
        for (long i = 0; i < n; ++i) {
            const Vec2 target_q(uniform(lo[0], hi[0]), uniform(lo[1], hi[1]));
            const Vec2 start(uniform(lo[0], hi[0]), uniform(lo[1], hi[1]));
            const Vec2 p = tip_position(model, target_q);
            const NumericalIkResult a = inverse_kinematics_numerical(model, p, start, alone);
            const NumericalIkResult r = inverse_kinematics_numerical(model, p, start);
            failed_alone += a.converged ? 0 : 1;
            failed += r.converged && within_joint_limits(model, r.q, 0.0) ? 0 : 1;
            iterations_alone += a.iterations;
            iterations += r.iterations;
        }
        std::printf("%s: %ld pairs; descent from the start alone: %ld failed (%.2f %%), %.1f iterations on average; "
                    "with restarts: %ld failed (%.2f %%), %.1f iterations on average\n",
                    preset.name.c_str(), n, failed_alone, 100.0 * failed_alone / n, double(iterations_alone) / n, failed,
                    100.0 * failed / n, double(iterations) / n);
    }
    return 0;
}
