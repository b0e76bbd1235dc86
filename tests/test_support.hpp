// Helpers shared by the tests: seeded random sampling and models used across files.
#pragma once

#include <random>

#include "scarasim/model/presets.hpp"
#include "scarasim/model/robot_model.hpp"
#include "scarasim/motion/planner.hpp"

namespace scarasim::test {

// A line of the tip from (0.40, 0) to (0.20, 0.40), righty, trapezoid in path speed [m/s, m/s^2], planned
// for `model`.
inline Trajectory plan_line(const RobotModel& model, double speed = 0.5, double accel = 2.0) {
    PoseTarget start;
    start.xy = Vec2(0.40, 0.0);
    start.elbow = Elbow::righty;
    MotionSpec line;
    line.type = MotionType::line;
    line.to.xy = Vec2(0.20, 0.40);
    line.speed = speed;
    line.accel = accel;
    validate_motion(model, start, {line});
    return plan_motion(model, resolve_start(model, start), {line});
}

inline RobotParameters preset_parameters(const std::string& name = "irb910sc-0.55") {
    return *find_preset(name);
}

/// The source document's vertical arm: 0.30/0.25 m, 1/1 kg, centres at mid-link,
/// inertias entered as m L^2 / 3, gravity [0, -9.81], wide joint limits.
inline RobotParameters seed_vertical_arm() {
    RobotParameters p;
    p.name = "seed";
    p.links[0] = {0.30, 0.15, 1.0, 1.0 * 0.30 * 0.30 / 3.0};
    p.links[1] = {0.25, 0.125, 1.0, 1.0 * 0.25 * 0.25 / 3.0};
    p.gravity = Vec2(0.0, -9.81);
    p.q_min = Vec2::Constant(-10.0);
    p.q_max = Vec2::Constant(10.0);
    return p;
}

/// A deliberately lopsided arm: gravity at an angle, a payload, friction, off-centre masses.
inline RobotParameters lopsided_arm() {
    RobotParameters p;
    p.links[0] = {0.42, 0.11, 3.7, 0.061};
    p.links[1] = {0.27, 0.19, 1.9, 0.013};
    p.gravity = Vec2(2.5, -9.3);
    p.payload = 1.3;
    p.q_min = Vec2::Constant(-10.0);
    p.q_max = Vec2::Constant(10.0);
    return p;
}

struct Sampler {
    std::mt19937_64 rng;
    explicit Sampler(uint64_t seed) : rng(seed) {}
    double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
    Vec2 uniform2(double lo, double hi) { return Vec2(uniform(lo, hi), uniform(lo, hi)); }
};

}  // namespace scarasim::test
