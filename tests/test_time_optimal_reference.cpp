// The time-optimal profile against an independent solver of a different method: numerical integration
// of the extremal path accelerations in the phase plane (Bobrow, Dubowsky & Gibson 1985; Shin & McKay
// 1985; Pfeiffer & Johanni 1987). On a fine grid of s (1e5 steps), x = sd^2 obeys dx/ds = 2 sdd:
//   - the maximum velocity curve MVC(s): the largest x at which the limits leave some sdd, by bisection
//     (only where it is needed, see below);
//   - backward from the end speed, dx/ds = 2 sdd_min(s, x) (RK4 in s) wherever that curve is below the
//     MVC, and the MVC where it is not: the curve from which the end is still reached (it leaves the
//     MVC where the MVC falls faster than braking can follow: the switching points on the MVC);
//   - forward from the start speed, dx/ds = 2 sdd_max(s, x) until it meets that curve (a switch from
//     accelerating to braking), then along it.
// The admissible sdd at (s, x) is the exact interval of the limits, computed from inverse dynamics with
// the model's friction (two calls: sdd = 0 and sdd = 1): nothing of the production solver is used.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "scarasim/io/task_file.hpp"
#include "scarasim/model/dynamics.hpp"
#include "scarasim/model/presets.hpp"
#include "scarasim/motion/plan_check.hpp"
#include "scarasim/motion/planner.hpp"
#include "scarasim/motion/time_optimal.hpp"
#include "test_support.hpp"

namespace scarasim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Range {
    double lo = -kInf, hi = kInf;
    bool empty() const { return !(lo <= hi); }
};

// The sdd for which lo <= c + a sdd <= hi.
void restrict(Range& r, double c, double a, double lo, double hi) {
    if (a > 0.0) {
        r.hi = std::min(r.hi, (hi - c) / a);
        r.lo = std::max(r.lo, (lo - c) / a);
    } else if (a < 0.0) {
        r.hi = std::min(r.hi, (lo - c) / a);
        r.lo = std::max(r.lo, (hi - c) / a);
    } else if (c < lo || c > hi) {
        r = {kInf, -kInf};
    }
}

class PhasePlaneReference {
public:
    PhasePlaneReference(const RobotModel& model, const JointPath& path, double length, std::vector<double> breakpoints,
                        double v0 = 0.0, double v1 = 0.0, long steps = 100000)
        : model_(model) {
        // Nodes: each piece between breakpoints gets its share of the steps.
        std::vector<double> cuts = {0.0};
        for (double b : breakpoints)
            if (b > 1e-12 && b < length - 1e-12) cuts.push_back(b);
        cuts.push_back(length);
        for (size_t p = 0; p + 1 < cuts.size(); ++p) {
            const long n = std::max<long>(4, std::lround(static_cast<double>(steps) * (cuts[p + 1] - cuts[p]) / length));
            for (long k = 0; k < n; ++k) s_.push_back(cuts[p] + (cuts[p + 1] - cuts[p]) * static_cast<double>(k) / static_cast<double>(n));
        }
        s_.push_back(length);
        // At a rest end the speed grows like sqrt(s) and friction sets in at once: the steps next to it
        // are halved 40 times towards it, so that no RK4 step straddles the onset.
        std::vector<double> extra;
        for (int h = 1; h <= 40; ++h) {
            if (v0 == 0.0) extra.push_back(s_[0] + (s_[1] - s_[0]) * std::ldexp(1.0, -h));
            if (v1 == 0.0) extra.push_back(s_.back() - (s_.back() - s_[s_.size() - 2]) * std::ldexp(1.0, -h));
        }
        s_.insert(s_.end(), extra.begin(), extra.end());
        std::sort(s_.begin(), s_.end());
        s_.erase(std::unique(s_.begin(), s_.end()), s_.end());  // halvings below the resolution of s
        const size_t n = s_.size();
        // The path on both sides of every node and at the middle of every step.
        right_.resize(n);
        left_.resize(n);
        mid_.resize(n - 1);
        for (size_t k = 0; k < n; ++k) {
            const double h = 1e-10 * std::max(1.0, length);
            right_[k] = path(k + 1 < n ? s_[k] : s_[k]);
            left_[k] = k > 0 ? path(s_[k] - h) : right_[k];
            if (k + 1 < n) mid_[k] = path(0.5 * (s_[k] + s_[k + 1]));
        }
        for (size_t k = 1; k + 1 < n; ++k)  // away from breakpoints, one point serves both sides
            if (std::find(breakpoints.begin(), breakpoints.end(), s_[k]) == breakpoints.end()) left_[k] = right_[k];
        solve(v0 * v0, v1 * v1);
    }

    double duration() const { return duration_; }
    const std::vector<double>& s() const { return s_; }
    const std::vector<double>& x() const { return forward_; }

private:
    Range admissible(const JointPathPoint& p, double x) const {
        x = std::max(x, 0.0);
        const RobotParameters& lim = model_.parameters();
        Range r;
        const double sd = std::sqrt(x);
        if (lim.max_torque) {
            const Vec2 qd = p.dq * sd;
            const Vec2 t0 = inverse_dynamics(model_, p.q, qd, p.ddq * x);
            const Vec2 t1 = inverse_dynamics(model_, p.q, qd, p.dq + p.ddq * x);
            for (int j = 0; j < 2; ++j) restrict(r, t0[j], t1[j] - t0[j], -(*lim.max_torque)[j], (*lim.max_torque)[j]);
        }
        if (lim.max_acceleration)
            for (int j = 0; j < 2; ++j)
                restrict(r, p.ddq[j] * x, p.dq[j], -(*lim.max_acceleration)[j], (*lim.max_acceleration)[j]);
        return r;
    }
    double sdd_min(const JointPathPoint& p, double x) const { return admissible(p, x).lo; }
    double sdd_max(const JointPathPoint& p, double x) const { return admissible(p, x).hi; }
    // The joint-velocity limits bound x alone: the curve is held below them (not through sdd).
    bool within_velocity(const JointPathPoint& p, double x) const {
        const RobotParameters& lim = model_.parameters();
        if (lim.max_velocity)
            for (int j = 0; j < 2; ++j)
                if (std::abs(p.dq[j]) * std::sqrt(x) > (*lim.max_velocity)[j]) return false;
        return true;
    }
    bool feasible(size_t k, double x) const {
        return within_velocity(left_[k], x) && within_velocity(right_[k], x) && !admissible(left_[k], x).empty() &&
               !admissible(right_[k], x).empty();
    }

    // The largest x <= x_over at node k where the limits leave some sdd (x_over is not feasible).
    double mvc_below(size_t k, double x_over) const {
        double lo = 0.0, hi = x_over;
        if (!feasible(k, 0.0)) ADD_FAILURE() << "no motion at s = " << s_[k];
        for (int i = 0; i < 200 && hi - lo > 1e-15 * hi; ++i) {
            const double mid = 0.5 * (lo + hi);
            (feasible(k, mid) ? lo : hi) = mid;
        }
        return lo;
    }

    void solve(double x0, double x1) {
        const size_t n = s_.size();
        std::vector<double> back(n);
        back[n - 1] = x1;
        for (size_t k = n - 1; k-- > 0;) {
            const double h = s_[k + 1] - s_[k], b = back[k + 1];
            const double k1 = 2.0 * sdd_min(left_[k + 1], b);
            const double k2 = 2.0 * sdd_min(mid_[k], b - 0.5 * h * k1);
            const double k3 = 2.0 * sdd_min(mid_[k], b - 0.5 * h * k2);
            const double k4 = 2.0 * sdd_min(right_[k], b - h * k3);
            double xk = std::max(0.0, b - h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4));
            if (!std::isfinite(xk) || !feasible(k, xk)) xk = mvc_below(k, std::isfinite(xk) ? xk : 1e12);
            back[k] = xk;
        }
        forward_.assign(n, 0.0);
        forward_[0] = std::min(x0, back[0]);
        duration_ = 0.0;
        for (size_t k = 0; k + 1 < n; ++k) {
            const double h = s_[k + 1] - s_[k], f = forward_[k];
            const double k1 = 2.0 * sdd_max(right_[k], f);
            const double k2 = 2.0 * sdd_max(mid_[k], f + 0.5 * h * k1);
            const double k3 = 2.0 * sdd_max(mid_[k], f + 0.5 * h * k2);
            const double k4 = 2.0 * sdd_max(left_[k + 1], f + h * k3);
            double next = f + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
            if (!std::isfinite(next)) next = back[k + 1];
            forward_[k + 1] = std::clamp(next, 0.0, back[k + 1]);
            duration_ += 2.0 * h / (std::sqrt(forward_[k]) + std::sqrt(forward_[k + 1]));
        }
    }

    const RobotModel& model_;
    std::vector<double> s_, forward_;
    std::vector<JointPathPoint> right_, left_, mid_;
    double duration_ = 0.0;
};

// ---------------------------------------------------------------------------------------------------
// A task with one time-optimal segment; the production profile and the reference on the same path.

struct Case {
    const char* name;
    const char* robot;   // YAML map of robot keys
    const char* start;   // YAML start
    const char* motion;  // one motion entry without the profile
};

struct Planned {
    Task task;
    RobotModel model;
    Trajectory trajectory;
};

Planned plan_case(const Case& c, int grid) {
    const std::string text = std::string("robot: ") + c.robot + "\nstart: " + c.start + "\nmotion:\n  - {" + c.motion +
                             ", profile: time_optimal, grid: " + std::to_string(grid) + "}\n";
    Task task = parse_task(text, std::string(c.name) + ".yaml", TaskFormat::yaml);
    RobotModel model(task.robot);
    Trajectory t = task.in_file([&] { return plan_motion(model, resolve_start(model, task.start), task.motion); });
    return {std::move(task), std::move(model), std::move(t)};
}

double reference_duration(const Planned& p, long steps = 100000) {
    const Segment& seg = p.trajectory.segments().front();
    if (const auto* cart = std::get_if<CartesianMotion>(&seg.motion)) {
        std::vector<double> joints;
        double at = 0.0;
        for (const PathPiece& piece : cart->path.pieces()) joints.push_back(at += piece_length(piece));
        return PhasePlaneReference(p.model, cartesian_joint_path(p.model, cart->path, cart->branch), cart->path.length(),
                                   joints, 0.0, 0.0, steps)
            .duration();
    }
    const auto& joint = std::get<JointMotion>(seg.motion);
    const Vec2 q0 = joint.q0, dq = joint.q1 - joint.q0;
    return PhasePlaneReference(p.model, [q0, dq](double s) { return JointPathPoint{q0 + dq * s, dq, Vec2::Zero()}; }, 1.0,
                               {}, 0.0, 0.0, steps)
        .duration();
}

// The cycle's limits (configs/cycle_3kg.yaml) on the 0.55 and the 0.65 arm.
#define LIMITS "max_acceleration: [6000, 12000], max_torque: [60, 25]"
const Case kCases[] = {
    {"line_055_3kg_frictionless", "{preset: irb910sc-0.55, payload: 3, " LIMITS "}", "{xy: [0.40, -0.15], elbow: righty}",
     "type: line, to: [0.40, 0.15]"},
    {"line_055_3kg_viscous", "{preset: irb910sc-0.55, payload: 3, " LIMITS ", friction: {viscous: [1, 0.5]}}",
     "{xy: [0.40, -0.15], elbow: righty}", "type: line, to: [0.40, 0.15]"},
    {"line_055_0kg_viscous_coulomb_speed_limited",
     "{preset: irb910sc-0.55, payload: 0, " LIMITS ", friction: {viscous: [1, 0.5], coulomb: [2, 1]}}",
     "{xy: [0.40, -0.15], elbow: righty}", "type: line, to: [0.40, 0.15]"},
    {"line_065_5kg_viscous_coulomb",
     "{preset: irb910sc-0.65, payload: 5, " LIMITS ", friction: {viscous: [1.5, 0.8], coulomb: [2, 1]}}",
     "{xy: [0.50, -0.15], elbow: righty}", "type: line, to: [0.50, 0.15]"},
    {"line_065_5kg_coulomb", "{preset: irb910sc-0.65, payload: 5, " LIMITS ", friction: {coulomb: [2, 1]}}",
     "{xy: [0.50, -0.15], elbow: righty}", "type: line, to: [0.50, 0.15]"},
    {"line_065_3kg_coulomb_smooth_5degs",
     "{preset: irb910sc-0.65, payload: 3, " LIMITS ", friction: {coulomb: [3, 1.5], smoothing: 5}}",
     "{xy: [0.50, -0.15], elbow: righty}", "type: line, to: [0.50, 0.15]"},
    {"line_055_3kg_vertical_friction",
     "{preset: irb910sc-0.55, payload: 3, gravity: [0, -9.81], " LIMITS ", friction: {viscous: [1, 0.5], coulomb: [2, 1]}}",
     "{xy: [0.40, -0.15], elbow: righty}", "type: line, to: [0.30, 0.20]"},
    {"arc_055_3kg_viscous_coulomb",
     "{preset: irb910sc-0.55, payload: 3, " LIMITS ", friction: {viscous: [1, 0.5], coulomb: [2, 1]}}",
     "{xy: [0.40, -0.15], elbow: righty}", "type: arc, center: [0.30, -0.15], to: [0.30, -0.05]"},
    {"joint_055_0kg_viscous_coulomb",
     "{preset: irb910sc-0.55, payload: 0, " LIMITS ", friction: {viscous: [1, 0.5], coulomb: [2, 1]}}", "{q: [0, 90]}",
     "type: joint, to: {q: [60, 30]}"},
    {"joint_065_5kg_vertical_viscous",
     "{preset: irb910sc-0.65, payload: 5, gravity: [0, -9.81], max_acceleration: [3000, 6000], max_torque: [200, 80], "
     "friction: {viscous: [1.5, 0.8]}}",
     "{q: [-30, 60]}", "type: joint, to: {q: [45, -20]}"},
    {"joint_065_3kg_coulomb_acceleration_limited",
     "{preset: irb910sc-0.65, payload: 3, max_acceleration: [1500, 3000], max_torque: [100, 40], friction: {coulomb: [2, 1]}}",
     "{q: [-60, 100]}", "type: joint, to: {q: [80, 20]}"},
    {"rectangle_fillets_055_3kg_viscous_coulomb",
     "{preset: irb910sc-0.55, payload: 3, " LIMITS ", friction: {viscous: [1, 0.5], coulomb: [2, 1]}}",
     "{xy: [0.40, -0.15], elbow: righty}", "type: rectangle, size: [0.1, 0.2], corner_radius: 0.02"},
    {"line_055_5kg_vertical_viscous_no_speed_limit",
     "{preset: irb910sc-0.55, payload: 5, gravity: [0, -9.81], max_torque: [80, 30], friction: {viscous: [2, 1]}}",
     "{xy: [0.30, -0.30], elbow: lefty}", "type: line, to: [0.35, 0.25]"},
};

class TimeOptimalAgainstReference : public ::testing::TestWithParam<Case> {};

// Within 0.1 % of the true optimum at the default grid, and never faster than it: the production
// profile is a motion that holds the limits, so it cannot beat the optimum by more than the
// reference's own error.
TEST_P(TimeOptimalAgainstReference, WithinATenthOfAPercentOfTheOptimumAtTheDefaultGrid) {
    const Case& c = GetParam();
    const Planned p = plan_case(c, 1000);
    const double production = p.trajectory.duration();
    const double reference = reference_duration(p);
    const double gap = production / reference - 1.0;
    const auto& profile = std::get<TimeOptimalProfile>(p.trajectory.segments().front().scaling().profile());
    std::printf("%-48s production %.7f s  reference %.7f s  gap %+.4f %%  (%d passes, limits x %.9f)\n", c.name, production,
                reference, 100.0 * gap, profile.passes(), profile.limit_scale());
    EXPECT_LT(gap, 1e-3);
    EXPECT_GT(gap, -2e-5);
    // And the limits hold over continuous time.
    const PlanReport report = check_plan(p.trajectory, p.model);
    EXPECT_TRUE(report.feasible()) << (report.feasible() ? "" : p.task.describe(report.violations.front()));
}

INSTANTIATE_TEST_SUITE_P(Cases, TimeOptimalAgainstReference, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case>& info) { return std::string(info.param.name); });

// Refining the grid never makes the profile slower (beyond 0.01 %), and it converges to the optimum.
TEST_P(TimeOptimalAgainstReference, NeverSlowerWhenTheGridIsRefined) {
    const Case& c = GetParam();
    std::vector<double> times;
    double reference = 0.0;
    std::string line = c.name;
    for (int grid : {1000, 2000, 4000, 8000, 16000}) {
        const Planned p = plan_case(c, grid);
        if (grid == 1000) reference = reference_duration(p);
        times.push_back(p.trajectory.duration());
        char text[64];
        std::snprintf(text, sizeof text, "  %d: %+.4f %%", grid, 100.0 * (times.back() / reference - 1.0));
        line += text;
        if (grid == 16000) {
            const PlanReport report = check_plan(p.trajectory, p.model);
            EXPECT_TRUE(report.feasible()) << (report.feasible() ? "" : p.task.describe(report.violations.front()));
        }
    }
    std::printf("%s\n", line.c_str());
    for (size_t i = 1; i < times.size(); ++i) EXPECT_LE(times[i], times[i - 1] * (1.0 + 1e-4)) << "grid step " << i;
    EXPECT_LT(times.back() / reference - 1.0, 1e-4);
}

// The reference's own error: its durations on 25 000, 50 000 and 100 000 steps agree to 3e-7 and 1e-7
// (measured once against 200 000 steps: 100 000 are within 3e-8 of them).
TEST(TimeOptimalReference, ConvergesWithItsSteps) {
    for (const Case& c : {kCases[3], kCases[6]}) {
        const Planned p = plan_case(c, 1000);
        const double coarse = reference_duration(p, 25000), mid = reference_duration(p, 50000), fine = reference_duration(p, 100000);
        std::printf("%-40s %.10f %.10f %.10f s\n", c.name, coarse, mid, fine);
        EXPECT_LT(std::abs(mid / fine - 1.0), 1e-7) << c.name;
        EXPECT_LT(std::abs(coarse / fine - 1.0), 3e-7) << c.name;
    }
}

// Joint 2 alone with viscous and Coulomb friction and only its torque limited: bang-bang, whose time
// follows in closed form from M w' = +-T - F_v w - F_c (friction opposing the motion: it hinders the
// acceleration and helps the braking). Both solvers against it.
TEST(TimeOptimalReference, OneJointWithFrictionMatchesTheClosedForm) {
    RobotParameters params = *find_preset("irb910sc-0.55");
    params.max_velocity.reset();
    params.max_torque = Vec2(1000.0, 25.0);
    params.friction.viscous = Vec2(0.0, 0.5);
    params.friction.coulomb = Vec2(0.0, 1.0);
    const RobotModel model(params);
    const double distance = 0.3, torque = 25.0, fv = 0.5, fc = 1.0;
    const double m = mass_matrix(model, Vec2(0.0, 1.0))(1, 1);  // M22 does not depend on q
    const double a1 = (torque - fc) / m, a2 = (torque + fc) / m, k = fv / m;
    // Accelerating for t1, then braking to rest: the distance covered, and the time.
    auto run = [&](double t1, double& total) {
        const double wp = a1 / k * (1.0 - std::exp(-k * t1));
        const double accelerating = a1 / k * (t1 - (1.0 - std::exp(-k * t1)) / k);
        const double stop = std::log1p(k * wp / a2) / k;
        const double braking = (wp + a2 / k) * (1.0 - std::exp(-k * stop)) / k - a2 / k * stop;
        total = t1 + stop;
        return accelerating + braking;
    };
    double lo = 0.0, hi = 1.0, total = 0.0;
    for (int i = 0; i < 200; ++i) {
        const double mid = 0.5 * (lo + hi);
        (run(mid, total) < distance ? lo : hi) = mid;
    }
    run(lo, total);
    const Vec2 q0(0.3, 0.8), dq(0.0, distance);
    const JointPath along = [q0, dq](double s) { return JointPathPoint{q0 + dq * s, dq, Vec2::Zero()}; };
    const double reference = PhasePlaneReference(model, along, 1.0, {}).duration();
    const double production = TimeOptimalProfile(model, along, 1.0).duration();
    std::printf("closed form %.9f s, reference %.9f s, production %.9f s\n", total, reference, production);
    // The model's Coulomb friction is tanh-smoothed (1e-3 rad/s): a little less friction in the first and
    // last microseconds than the closed form's, which moves the time by ~1e-7 of it.
    EXPECT_NEAR(reference / total, 1.0, 1e-6);
    EXPECT_LT(production / total - 1.0, 1e-3);
    EXPECT_GT(production / total - 1.0, 0.0);
}


// Seeded random tasks (arm, payload, gravity, friction mix and smoothing, limits, lines, arcs and joint
// moves): within 0.1 % of the reference, never faster than it, and feasible over continuous time. A
// failure prints the task.
TEST(TimeOptimalRandom, WithinATenthOfAPercentOfTheReference) {
    test::Sampler rng(20240613);
    const char* presets[] = {"irb910sc-0.45", "irb910sc-0.55", "irb910sc-0.65"};
    for (int trial = 0; trial < 12; ++trial) {
        const char* preset = presets[trial % 3];
        const double reach = find_preset(preset)->links[0].length + 0.25;
        const bool vertical = rng.uniform(0.0, 1.0) < 0.4;
        const double payload = std::round(rng.uniform(0.0, 6.0) * 10.0) / 10.0;
        const int mix = static_cast<int>(rng.uniform(0.0, 4.0));  // none, viscous, Coulomb, both
        char robot[512];
        std::snprintf(robot, sizeof robot,
                      "{preset: %s, payload: %g, gravity: [0, %g], max_torque: [%.0f, %.0f], %s"
                      "friction: {viscous: [%.2f, %.2f], coulomb: [%.2f, %.2f], smoothing: %.4f}}",
                      preset, payload, vertical ? -9.81 : 0.0, rng.uniform(90.0, 150.0), rng.uniform(30.0, 50.0),
                      rng.uniform(0.0, 1.0) < 0.6 ? "max_acceleration: [6000, 12000], " : "",
                      (mix & 1) ? rng.uniform(0.2, 2.0) : 0.0, (mix & 1) ? rng.uniform(0.1, 1.0) : 0.0,
                      (mix & 2) ? rng.uniform(0.5, 3.0) : 0.0, (mix & 2) ? rng.uniform(0.2, 1.5) : 0.0,
                      std::pow(10.0, rng.uniform(-1.5, 0.5)));
        auto point = [&] {
            const double r = rng.uniform(0.45, 0.85) * reach, a = rng.uniform(-1.0, 1.0);
            return Vec2(r * std::cos(a), r * std::sin(a));
        };
        const Vec2 a = point(), b = point();
        char start[128], motion[256];
        std::snprintf(start, sizeof start, "{xy: [%.4f, %.4f], elbow: righty}", a[0], a[1]);
        const int kind = trial % 4;
        if (kind == 3) {
            std::snprintf(motion, sizeof motion, "type: joint, to: {xy: [%.4f, %.4f], elbow: righty}", b[0], b[1]);
        } else if (kind == 2) {
            Vec2 c = 0.5 * (a + b) * 0.9;  // an arc around a centre near the middle, as printed
            c = (c * 1e6).array().round() / 1e6;
            const double r = (a - c).norm(), ang = std::atan2(b[1] - c[1], b[0] - c[0]);
            const Vec2 to = c + r * Vec2(std::cos(ang), std::sin(ang));
            std::snprintf(motion, sizeof motion, "type: arc, center: [%.6f, %.6f], to: [%.9f, %.9f]", c[0], c[1], to[0], to[1]);
            std::snprintf(start, sizeof start, "{xy: [%.9f, %.9f], elbow: righty}", a[0], a[1]);
        } else {
            std::snprintf(motion, sizeof motion, "type: line, to: [%.4f, %.4f]", b[0], b[1]);
        }
        const Case c{"random", robot, start, motion};
        const std::string text = std::string("robot: ") + robot + "\nstart: " + start + "\nmotion: [{" + motion + ", profile: time_optimal}]";
        SCOPED_TRACE(text);
        Planned p = [&] {
            try {
                return plan_case(c, 1000);
            } catch (const std::exception& e) {
                ADD_FAILURE() << e.what();
                throw;
            }
        }();
        const PlanReport report = check_plan(p.trajectory, p.model);
        if (!report.feasible() && report.violations.front().kind != ViolationKind::torque &&
            report.violations.front().kind != ViolationKind::velocity && report.violations.front().kind != ViolationKind::acceleration)
            continue;  // the path itself leaves the joint limits or passes a singularity: not the profile's business
        EXPECT_TRUE(report.feasible()) << p.task.describe(report.violations.front());
        const double production = p.trajectory.duration(), reference = reference_duration(p, 50000);
        std::printf("trial %2d %-6s %s: production %.7f s reference %.7f s gap %+.4f %%\n", trial, motion, preset, production,
                    reference, 100.0 * (production / reference - 1.0));
        EXPECT_LT(production / reference - 1.0, 1e-3);
        EXPECT_GT(production / reference - 1.0, -2e-5);
    }
}


// A line and an arc tangent to it, blended: as fast as the optimum along the one path they make.
TEST(TimeOptimalBlendingAgainstReference, ALineIntoATangentArcIsOnePath) {
    const Case c{"blend", "{preset: irb910sc-0.55, payload: 3, " LIMITS ", friction: {viscous: [1, 0.5], coulomb: [2, 1]}}",
                 "{xy: [0.40, -0.15], elbow: righty}", "type: line, to: [0.40, 0.05]"};
    const std::string text = std::string("robot: ") + c.robot + "\nstart: " + c.start +
                             "\nmotion:\n  - {type: line, to: [0.40, 0.05], profile: time_optimal}\n"
                             "  - {type: arc, center: [0.30, 0.05], to: [0.30, 0.15], profile: time_optimal}\n";
    const Task task = parse_task(text, "blend.yaml", TaskFormat::yaml);
    const RobotModel model(task.robot);
    const Trajectory t = plan_motion(model, resolve_start(model, task.start), task.motion);
    ASSERT_TRUE(t.segments()[1].blended);
    const Path whole({LinePiece{Vec2(0.40, -0.15), Vec2(0.40, 0.05)}, ArcPiece{Vec2(0.30, 0.05), 0.10, 0.0, kPi / 2.0}});
    const PathBranch branch(model, whole, Elbow::righty, t.start_q()[0]);
    const double reference =
        PhasePlaneReference(model, cartesian_joint_path(model, whole, branch), whole.length(), {0.2, whole.length()}).duration();
    const double gap = t.duration() / reference - 1.0;
    std::printf("line + tangent arc: blended %.7f s, reference along the joined path %.7f s, gap %+.4f %%\n", t.duration(), reference,
                100.0 * gap);
    EXPECT_LT(gap, 1e-3);
    EXPECT_GT(gap, -2e-5);
    const PlanReport report = check_plan(t, model);
    EXPECT_TRUE(report.feasible()) << (report.feasible() ? "" : task.describe(report.violations.front()));
}

}  // namespace
}  // namespace scarasim
