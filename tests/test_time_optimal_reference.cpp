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
// The admissible sdd at (s, x) is the exact set of the limits, computed from inverse dynamics with the
// model's friction (two calls: sdd = 0 and sdd = 1): nothing of the production solver is used.
// With drive trains (robot.drives) it holds the motor limits exactly too. At fixed (s, x) the joint speed
// qd = q' sd is fixed, so the curve's peak torque T_j(|N qd_j|) is a number, and the motor torque
// tau_m_j(u) = J_m N qdd_j(u) + friction(qd_j) + tau_j(u) / k_j (model/dynamics.hpp's motor_torques, the
// model itself) is piecewise linear in u = sdd with one kink where the load torque tau_j(u) (affine in u)
// crosses 0 and the gear's ratio k = N eta^sigma switches with its sign. The line on each side is read off
// motor_torques at the kink and one unit either side of it; |tau_m_j| <= T_j on each side is an interval,
// and the union of the two is the joint's set: one interval, or two with a hole between them (where the
// reflected-inertia term and the link term pull in opposite directions, the sides' slopes differ in sign).
// The extremal integration takes the smallest and the largest u of the intersection over all limits, and
// the MVC is the largest x where it is not empty. The motor speed limit |N q' sd| <= max_speed caps x
// like the joint velocity limits.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "scarasim/io/task_file.hpp"
#include "scarasim/model/drive.hpp"
#include "scarasim/model/dynamics.hpp"
#include "scarasim/model/kinematics.hpp"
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

// An interval with open holes cut out of it (at most one a drive): the admissible sdd. Where it is empty
// (above the MVC) the ends are still finite numbers, lo > hi, as a plain interval's: the RK4 stages that
// step above the MVC use them (the integration is clipped to the MVC after the step).
struct Admissible {
    Range hull;
    std::array<Range, 2> holes{};  // open: (lo, hi) is not admissible, lo and hi are
    int n_holes = 0;
    bool blocked = false;  // a drive admits no sdd at all (its extremal motor torque beyond the curve)
    // The smallest and the largest admissible u (when not empty).
    double lowest() const {
        double u = hull.lo;
        for (int pass = 0; pass <= n_holes; ++pass)
            for (int i = 0; i < n_holes; ++i)
                if (holes[i].lo < u && u < holes[i].hi) u = holes[i].hi;
        return u;
    }
    double highest() const {
        double u = hull.hi;
        for (int pass = 0; pass <= n_holes; ++pass)
            for (int i = 0; i < n_holes; ++i)
                if (holes[i].lo < u && u < holes[i].hi) u = holes[i].lo;
        return u;
    }
    bool empty() const { return blocked || hull.empty() || !(lowest() <= hull.hi) || !(lowest() <= highest()); }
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
    /// The admissible sdd at a path point at x = sd^2 (the set the integration uses).
    Admissible admissible_at(const JointPathPoint& p, double x) const { return admissible(p, x); }
    const std::vector<double>& s() const { return s_; }
    const std::vector<double>& x() const { return forward_; }

private:
    Admissible admissible(const JointPathPoint& p, double x) const {
        x = std::max(x, 0.0);
        const RobotParameters& lim = model_.parameters();
        Admissible a;
        Range& r = a.hull;
        const double sd = std::sqrt(x);
        const Vec2 qd = p.dq * sd;
        const Vec2 t0 = inverse_dynamics(model_, p.q, qd, p.ddq * x);
        const Vec2 t1 = inverse_dynamics(model_, p.q, qd, p.dq + p.ddq * x);
        if (lim.max_torque)
            for (int j = 0; j < 2; ++j) restrict(r, t0[j], t1[j] - t0[j], -(*lim.max_torque)[j], (*lim.max_torque)[j]);
        if (lim.max_acceleration)
            for (int j = 0; j < 2; ++j)
                restrict(r, p.ddq[j] * x, p.dq[j], -(*lim.max_acceleration)[j], (*lim.max_acceleration)[j]);
        if (model_.has_drives())
            for (int j = 0; j < 2; ++j) restrict_motor(a, p, x, j, t0[j], t1[j] - t0[j]);
        return a;
    }
    // |tau_m_j(u)| <= T_j for the load torque tau_j(u) = c + b u.
    void restrict_motor(Admissible& a, const JointPathPoint& p, double x, int j, double c, double b) const {
        const double sd = std::sqrt(x);
        const Vec2 qd = p.dq * sd;
        const double peak = peak_torque(model_.drive(j), motor_speed(model_.drive(j), qd[j]));
        const auto tau_m = [&](double u) { return motor_torques(model_, p.q, qd, p.dq * u + p.ddq * x)[j]; };
        const double kink = -c / b;
        if (!(std::abs(kink) < 1e8)) {  // the load torque does not change sign at any sdd a motion can have
            const double m0 = tau_m(0.0);
            restrict(a.hull, m0, tau_m(1.0) - m0, -peak, peak);
            return;
        }
        const double at = tau_m(kink);
        Range left{-kInf, kink}, right{kink, kInf};
        restrict(left, at - (at - tau_m(kink - 1.0)) * kink, at - tau_m(kink - 1.0), -peak, peak);
        restrict(right, at - (tau_m(kink + 1.0) - at) * kink, tau_m(kink + 1.0) - at, -peak, peak);
        if (left.empty() && right.empty()) {  // nothing on either side: the kink is the nearest miss
            a.blocked = true;
            restrict_to(a.hull, Range{kink, kink});
        } else if (left.empty()) {
            restrict_to(a.hull, right);
        } else if (right.empty()) {
            restrict_to(a.hull, left);
        } else {
            restrict_to(a.hull, Range{left.lo, right.hi});
            if (left.hi < right.lo) a.holes[a.n_holes++] = Range{left.hi, right.lo};
        }
    }
    static void restrict_to(Range& r, const Range& to) {
        r.lo = std::max(r.lo, to.lo);
        r.hi = std::min(r.hi, to.hi);
    }
    double sdd_min(const JointPathPoint& p, double x) const { return admissible(p, x).lowest(); }
    double sdd_max(const JointPathPoint& p, double x) const { return admissible(p, x).highest(); }
    // The joint-velocity and motor-speed limits bound x alone: the curve is held below them (not through sdd).
    bool within_velocity(const JointPathPoint& p, double x) const {
        const RobotParameters& lim = model_.parameters();
        if (lim.max_velocity)
            for (int j = 0; j < 2; ++j)
                if (std::abs(p.dq[j]) * std::sqrt(x) > (*lim.max_velocity)[j]) return false;
        if (model_.has_drives())
            for (int j = 0; j < 2; ++j)
                if (std::abs(motor_speed(model_.drive(j), p.dq[j] * std::sqrt(x))) > model_.drive(j).max_speed) return false;
        return true;
    }
    // The largest x within the joint-velocity and motor-speed limits at p (rounded down onto them).
    double velocity_cap(const JointPathPoint& p) const {
        double cap = kInf;
        const RobotParameters& lim = model_.parameters();
        for (int j = 0; j < 2; ++j) {
            const double rate = std::abs(p.dq[j]);
            if (rate == 0.0) continue;
            if (lim.max_velocity) cap = std::min(cap, std::pow((*lim.max_velocity)[j] / rate, 2));
            if (model_.has_drives())
                cap = std::min(cap, std::pow(model_.drive(j).max_speed / (std::abs(model_.drive(j).gear_ratio) * rate), 2));
        }
        while (cap < kInf && !within_velocity(p, cap)) cap = std::nextafter(cap, 0.0);
        return cap;
    }
    bool feasible(size_t k, double x) const {
        return within_velocity(left_[k], x) && within_velocity(right_[k], x) && !admissible(left_[k], x).empty() &&
               !admissible(right_[k], x).empty();
    }

    // The largest x <= x_over at node k where the limits leave some sdd (x_over is not feasible).
    double mvc_below(size_t k, double x_over) const {
        double lo = 0.0, hi = x_over;
        if (!feasible(k, 0.0)) ADD_FAILURE() << "no motion at s = " << s_[k];
        // The velocity limits' own bound on x, in closed form: the MVC itself where the rest allow it.
        const double cap = std::min(velocity_cap(left_[k]), velocity_cap(right_[k]));
        if (cap < hi) {
            if (feasible(k, cap)) return cap;
            hi = cap;
        }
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

// The reference on the path of one segment of a plan (from rest to rest).
double reference_duration(const RobotModel& model, const Segment& seg, long steps) {
    if (const auto* cart = std::get_if<CartesianMotion>(&seg.motion)) {
        std::vector<double> joints;
        double at = 0.0;
        for (const PathPiece& piece : cart->path.pieces()) joints.push_back(at += piece_length(piece));
        return PhasePlaneReference(model, cartesian_joint_path(model, cart->path, cart->branch), cart->path.length(), joints, 0.0,
                                   0.0, steps)
            .duration();
    }
    const auto& joint = std::get<JointMotion>(seg.motion);
    const Vec2 q0 = joint.q0, dq = joint.q1 - joint.q0;
    return PhasePlaneReference(model, [q0, dq](double s) { return JointPathPoint{q0 + dq * s, dq, Vec2::Zero()}; }, 1.0, {}, 0.0,
                               0.0, steps)
        .duration();
}

double reference_duration(const Planned& p, long steps = 100000) {
    return reference_duration(p.model, p.trajectory.segments().front(), steps);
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

// ---------------------------------------------------------------------------------------------------
// Drive trains (robot.drives): the reference's motor limits checked against cases that do not share
// their derivation, then the production profile against the reference.

constexpr double kRpm = 2.0 * kPi / 60.0;  // rad/s per rpm

// A drive whose motor torque is its load torque / N: efficiency 1, no rotor, no motor friction, a flat
// curve T and no speed limit to speak of.
DriveParameters ideal_drive(double ratio, double torque) {
    DriveParameters d;
    d.gear_ratio = ratio;
    d.torque_speed = {{0.0, torque}};
    d.rated_torque = torque;
    d.max_speed = 1e9;
    return d;
}

// The 0.55 arm of the cycle with joint friction, no torque limits of its own.
RobotParameters cycle_arm(double payload) {
    RobotParameters p = *find_preset("irb910sc-0.55");
    p.payload = payload;
    p.max_acceleration = Vec2(6000.0, 12000.0) * kPi / 180.0;
    p.max_torque.reset();
    p.friction.viscous = Vec2(1.0, 0.5);
    p.friction.coulomb = Vec2(2.0, 1.0);
    return p;
}

// The reference on the cycle's 300 mm line from rest to rest.
double line_reference(const RobotParameters& params, long steps = 100000) {
    const RobotModel model(params);
    const Path line({LinePiece{Vec2(0.40, -0.15), Vec2(0.40, 0.15)}});
    const IkSolution start = inverse_kinematics(model, Vec2(0.40, -0.15), Elbow::righty);
    EXPECT_TRUE(start.ok());
    const PathBranch branch(model, line, Elbow::righty, start.q[0]);
    return PhasePlaneReference(model, cartesian_joint_path(model, line, branch), line.length(), {}, 0.0, 0.0, steps).duration();
}

// (1) An ideal drive is a joint torque limit N T: the same optimum with either.
TEST(TimeOptimalReferenceDrives, AnIdealDriveIsAJointTorqueLimit) {
    for (const double payload : {0.0, 6.0}) {
        RobotParameters joint_limited = cycle_arm(payload), driven = cycle_arm(payload);
        joint_limited.max_torque = Vec2(80.0 * 0.5, 50.0 * 0.25);
        driven.drives = std::array<DriveParameters, 2>{ideal_drive(80.0, 0.5), ideal_drive(50.0, 0.25)};
        // The same grid for both (the equivalence holds step by step).
        const double by_joint = line_reference(joint_limited, 20000), by_drive = line_reference(driven, 20000);
        std::printf("payload %g kg: joint torque limit %.9f s, ideal drive %.9f s\n", payload, by_joint, by_drive);
        EXPECT_NEAR(by_drive / by_joint, 1.0, 1e-6);
        // The limit binds: without it the line is faster.
        joint_limited.max_torque = Vec2(1e4, 1e4);
        EXPECT_LT(line_reference(joint_limited, 20000), 0.9 * by_joint);
    }
}

// (2) Rotor inertia J_m behind joint 1 (efficiency 1): tau_m1 = J_m N qdd1 + tau1 / N, so |tau_m1| <= T is
// |tau1 + N^2 J_m qdd1| <= N T, the inverse dynamics of the arm with N^2 J_m added to M11 alone, which is
// what adding it to link 1's own inertia I1 does (M11 = I1 + ..., M12 and M22 without I1). Joint 2's
// rotor would add to M22 alone, which no link's inertia does (I2 is in all three): no exact twin.
TEST(TimeOptimalReferenceDrives, RotorInertiaOfJointOneIsInertiaOfLinkOne) {
    const double ratio = 80.0, rotor = 0.39e-4, torque = 0.9;
    for (const double payload : {0.0, 6.0}) {
        RobotParameters heavier = cycle_arm(payload), driven = cycle_arm(payload);
        heavier.links[0].inertia += ratio * ratio * rotor;
        heavier.max_torque = Vec2(ratio * torque, 50.0 * 0.45);
        DriveParameters d1 = ideal_drive(ratio, torque);
        d1.rotor_inertia = rotor;
        driven.drives = std::array<DriveParameters, 2>{d1, ideal_drive(50.0, 0.45)};
        const double by_link = line_reference(heavier, 20000), by_rotor = line_reference(driven, 20000);
        std::printf("payload %g kg: link 1 inertia + N^2 J_m %.9f s, rotor inertia %.9f s\n", payload, by_link, by_rotor);
        EXPECT_NEAR(by_rotor / by_link, 1.0, 1e-6);
        // The rotor matters: N^2 J_m = 0.25 kg m^2 against the arm's M11 of about 1 kg m^2.
        driven.drives.reset();
        driven.max_torque = heavier.max_torque;
        EXPECT_LT(line_reference(driven, 20000), 0.99 * by_rotor);
    }
}

// (3) Joint 2 alone (joint 1 held: its drive never binds), no friction, a drive with rotor inertia and
// efficiency: with qd2 > 0 the motor torque is K_1 qdd2 accelerating (the motor drives the load, tau / (N eta))
// and K_2 qdd2 braking (the load drives back, tau eta / N), K_1 = J_m N + M22 / (N eta), K_2 = J_m N + M22 eta / N
// (M22 constant). Bang-bang in the phase plane v = qd2: qdd2 = T(N v) / K_1 up, -T(N v) / K_2 down, meeting at
// the peak speed V where the distances add up to D:
//   D = (K_1 + K_2) int_0^V v / T(N v) dv,   t = (K_1 + K_2) int_0^V dv / T(N v),
// closed form on each linear piece of the curve T = alpha - beta v: int dv / T = ln(T(v1) / T(v2)) / beta,
// int v dv / T = (alpha int dv / T - (v2 - v1)) / beta (beta = 0: dv / alpha, v dv / alpha). At the motor speed
// limit V_c = max_speed / N, if reached, a cruise at V_c covers the rest.
struct BangBang {
    double time = 0.0, peak_speed = 0.0;
};
BangBang by_hand(const DriveParameters& d, double m22, double distance) {
    const double n = d.gear_ratio, k1 = d.rotor_inertia * n + m22 / (n * d.efficiency),
                 k2 = d.rotor_inertia * n + m22 * d.efficiency / n;
    // The curve in joint speed: pieces [v_a, v_b] with T(v) = T_a + slope (v - v_a).
    struct Piece {
        double va, vb, ta, slope;
    };
    std::vector<Piece> pieces;
    const auto& t = d.torque_speed;
    pieces.push_back({0.0, t.front().speed / n, t.front().torque, 0.0});
    for (size_t i = 1; i < t.size(); ++i)
        pieces.push_back({t[i - 1].speed / n, t[i].speed / n, t[i - 1].torque,
                          (t[i].torque - t[i - 1].torque) / ((t[i].speed - t[i - 1].speed) / n)});
    pieces.push_back({t.back().speed / n, kInf, t.back().torque, 0.0});
    // int_0^V dv / T and int_0^V v dv / T.
    auto integrals = [&](double v, double& time_integral, double& distance_integral) {
        time_integral = distance_integral = 0.0;
        for (const Piece& p : pieces) {
            if (v <= p.va) break;
            const double v2 = std::min(v, p.vb), v1 = p.va;
            if (p.slope == 0.0) {
                time_integral += (v2 - v1) / p.ta;
                distance_integral += (v2 * v2 - v1 * v1) / (2.0 * p.ta);
            } else {
                const double beta = -p.slope, alpha = p.ta + beta * v1;
                const double i0 = std::log((alpha - beta * v1) / (alpha - beta * v2)) / beta;
                time_integral += i0;
                distance_integral += (alpha * i0 - (v2 - v1)) / beta;
            }
        }
    };
    const double cap = d.max_speed / n;
    double ti = 0.0, di = 0.0;
    integrals(cap, ti, di);
    if ((k1 + k2) * di <= distance)  // the speed limit is reached: cruise for the rest
        return {(k1 + k2) * ti + (distance - (k1 + k2) * di) / cap, cap};
    double lo = 0.0, hi = cap;
    for (int i = 0; i < 200; ++i) {
        const double mid = 0.5 * (lo + hi);
        integrals(mid, ti, di);
        ((k1 + k2) * di < distance ? lo : hi) = mid;
    }
    integrals(lo, ti, di);
    return {(k1 + k2) * ti, lo};
}

TEST(TimeOptimalReferenceDrives, OneJointDrivenMatchesTheHandWorkedBangBang) {
    RobotParameters params = *find_preset("irb910sc-0.55");
    params.payload = 3.0;
    params.max_velocity.reset();
    params.max_acceleration.reset();
    params.max_torque.reset();
    params.friction = Friction{};
    params.friction.coulomb_smoothing = 1e-7;  // the gear's efficiency switches within 1e-7 rad/s of rest
    params.max_torque = Vec2(1e6, 1e6);         // not binding (the production profile asks for a joint limit)
    DriveParameters d2;
    d2.gear_ratio = 50.0;
    d2.rotor_inertia = 0.16e-4;
    d2.efficiency = 0.8;
    d2.rated_torque = 0.6;
    struct Curve {
        const char* name;
        std::vector<TorqueSpeedPoint> points;
        double max_speed;  // [rpm]
    };
    const Curve curves[] = {
        {"flat curve", {{0.0, 2.23}}, 1e6},
        {"falling curve", {{0.0, 2.23}, {1000 * kRpm, 2.23}, {3000 * kRpm, 0.8}, {4000 * kRpm, 0.7}}, 1e6},
        {"flat, speed limited", {{0.0, 2.23}}, 1500},
    };
    const double distance = 2.0;  // [rad]
    for (const Curve& c : curves) {
        d2.torque_speed = c.points;
        d2.max_speed = c.max_speed * kRpm;
        params.drives = std::array<DriveParameters, 2>{ideal_drive(100.0, 1e3), d2};
        const RobotModel model(params);
        const double m22 = mass_matrix(model, Vec2(0.0, 1.0))(1, 1);
        const BangBang hand = by_hand(d2, m22, distance);
        const Vec2 q0(0.3, -1.0), dq(0.0, distance);
        const JointPath along = [q0, dq](double s) { return JointPathPoint{q0 + dq * s, dq, Vec2::Zero()}; };
        const double reference = PhasePlaneReference(model, along, 1.0, {}, 0.0, 0.0, 20000).duration();
        const double production = TimeOptimalProfile(model, along, 1.0).duration();
        std::printf("%-20s peak %7.1f rpm: by hand %.9f s, reference %.9f s, production %.9f s\n", c.name,
                    hand.peak_speed * d2.gear_ratio / kRpm, hand.time, reference, production);
        EXPECT_NEAR(reference / hand.time, 1.0, 1e-6) << c.name;
        std::string refined;  // the production profile on finer grids: it converges to the optimum
        for (const int grid : {4000, 16000}) {
            TimeOptimalOptions options;
            options.grid = grid;
            char text[64];
            std::snprintf(text, sizeof text, "  grid %d: %+.4f %%", grid,
                          100.0 * (TimeOptimalProfile(model, along, 1.0, options).duration() / hand.time - 1.0));
            refined += text;
        }
        std::printf("%-20s production at the default grid %+.4f %%%s\n", c.name, 100.0 * (production / hand.time - 1.0), refined.c_str());
        EXPECT_LT(production / hand.time - 1.0, 1e-3) << c.name;
        EXPECT_GT(production / hand.time - 1.0, -1e-6) << c.name;
    }
}

// The hole: where the rotor's term and the load's term of the motor torque pull in opposite directions,
// |tau_m(u)| <= T can leave two intervals of u. The admissible set of the reference at such a point
// against a brute-force scan of motor_torques over u.
TEST(TimeOptimalReferenceDrives, AdmissibleSetMatchesAScanOfTheMotorTorques) {
    RobotParameters params = cycle_arm(3.0);
    params.max_acceleration.reset();
    DriveParameters d1 = ideal_drive(80.0, 3.8), d2 = ideal_drive(50.0, 2.23);
    // Joint 2's rotor heavy (N^2 J_m = 2.5 kg m^2 against M22 of ~0.2), joint 1's motor strong: where the
    // coupling throws joint 2 back while its load torque is 0, its motor cannot decelerate its own rotor.
    d1.rotor_inertia = 1e-3;
    d2.rotor_inertia = 1e-3;
    d1.efficiency = d2.efficiency = 0.4;
    d1.viscous = 2e-5;
    d2.coulomb = 0.01;
    d1.torque_speed = {{0.0, 40.0}, {2000 * kRpm, 40.0}, {6000 * kRpm, 5.0}};
    d2.torque_speed = {{0.0, 2.23}, {2000 * kRpm, 2.23}, {6000 * kRpm, 0.5}};
    params.drives = std::array<DriveParameters, 2>{d1, d2};
    const RobotModel model(params);
    const JointPath still = [](double s) { return JointPathPoint{Vec2(0.0, 1.0 + s), Vec2(0.0, 1.0), Vec2::Zero()}; };
    const PhasePlaneReference reference(model, still, 1.0, {}, 0.0, 0.0, 8);
    test::Sampler rng(515);
    int holes = 0, nonempty = 0;
    int enclosed = 0;
    for (int trial = 0; trial < 400; ++trial) {
        auto component = [&](double decades) {
            return (rng.uniform(0.0, 1.0) < 0.5 ? -1.0 : 1.0) * std::pow(10.0, rng.uniform(-decades, 0.0));
        };
        const JointPathPoint p{rng.uniform2(-2.0, 2.0), Vec2(component(0.5), component(2.0)), rng.uniform2(-3.0, 3.0)};
        const double x = std::pow(10.0, rng.uniform(-2.0, 1.5));
        const Admissible a = reference.admissible_at(p, x);
        const Vec2 qd = p.dq * std::sqrt(x);
        auto admissible = [&](double u) {
            const Vec2 tm = motor_torques(model, p.q, qd, p.dq * u + p.ddq * x);
            for (int j = 0; j < 2; ++j)
                if (std::abs(tm[j]) > peak_torque(model.drive(j), motor_speed(model.drive(j), qd[j]))) return false;
            return true;
        };
        // The scan: u in steps of 1 over +-2e4, each change of admissibility then bisected to 1e-9.
        const double span = 2e4, step = 1.0;
        std::vector<double> edges;  // where admissibility changes, in order
        bool previous = admissible(-span);
        if (previous) continue;  // not enclosed by the scan
        for (double u = -span + step; u <= span; u += step) {
            const bool in = admissible(u);
            if (in != previous) {
                double lo = u - step, hi = u;
                while (hi - lo > 1e-9) {
                    const double mid = 0.5 * (lo + hi);
                    (admissible(mid) == previous ? lo : hi) = mid;
                }
                edges.push_back(0.5 * (lo + hi));
            }
            previous = in;
        }
        if (previous) continue;
        ++enclosed;
        if (edges.empty()) {
            EXPECT_TRUE(a.empty()) << trial;
            continue;
        }
        ++nonempty;
        ASSERT_FALSE(a.empty()) << trial;
        // The reference's set as intervals: its hull with the holes cut out.
        std::vector<Range> pieces = {a.hull};
        for (int h = 0; h < a.n_holes; ++h) {
            std::vector<Range> cut;
            for (const Range& r : pieces) {
                if (!(a.holes[h].hi > r.lo && a.holes[h].lo < r.hi)) {
                    cut.push_back(r);
                    continue;
                }
                if (r.lo <= a.holes[h].lo) cut.push_back({r.lo, a.holes[h].lo});
                if (a.holes[h].hi <= r.hi) cut.push_back({a.holes[h].hi, r.hi});
            }
            pieces = cut;
        }
        std::vector<double> ends;
        for (const Range& r : pieces)
            if (r.hi - r.lo > 1e-6) ends.insert(ends.end(), {r.lo, r.hi});
        EXPECT_NEAR(a.lowest(), edges.front(), 1e-7 * std::max(1.0, std::abs(edges.front()))) << trial;
        EXPECT_NEAR(a.highest(), edges.back(), 1e-7 * std::max(1.0, std::abs(edges.back()))) << trial;
        ASSERT_EQ(ends.size(), edges.size()) << trial;
        for (size_t e = 0; e < ends.size(); ++e) EXPECT_NEAR(ends[e], edges[e], 1e-7 * std::max(1.0, std::abs(edges[e]))) << trial;
        if (edges.size() > 2) ++holes;
    }
    std::printf("%d of 400 points enclosed by the scan, %d admit some sdd, %d of them two intervals\n", enclosed, nonempty, holes);
    EXPECT_GT(enclosed, 200);
    EXPECT_GT(nonempty, 100);
    EXPECT_GT(holes, 0);
}

// ---------------------------------------------------------------------------------------------------
// The production profile (through the planner) against the reference, with drives.

Task drives_config(const std::string& name) {
    return load_task(std::string(SCARASIM_SOURCE_DIR) + "/configs/" + name);
}

struct DriveStudyCase {
    std::string name;
    std::string config;                          // configs/<config>
    std::function<void(RobotParameters&)> change;  // of the config's robot
    std::string start_and_motion;                // YAML start and motion replacing the config's ("": its own)
};

struct DriveStudyRow {
    std::string name;
    int segment;
    double reference, production, gap, reference_error, peak_ratio, peak_speed;
};

// Every 1 kHz sample of the plan within the drive limits (1e-6 relative); the worst ratio |tau_m| / curve
// and |w_m| / max_speed seen.
void expect_samples_within_the_drives(const Trajectory& t, const RobotModel& model, const std::string& name, double& torque_ratio,
                                      double& speed_ratio) {
    torque_ratio = speed_ratio = 0.0;
    int bad = 0;
    sample_plan(t, model, 1000.0, [&](const PlanRow& row) {
        if (!row.sample.solvable) return;
        for (int j = 0; j < 2; ++j) {
            const DriveParameters& d = model.drive(j);
            const double ratio = std::abs(row.tau_m[j]) / peak_torque(d, row.w_m[j]);
            torque_ratio = std::max(torque_ratio, ratio);
            speed_ratio = std::max(speed_ratio, std::abs(row.w_m[j]) / d.max_speed);
            if ((ratio > 1.0 + 1e-6 || std::abs(row.w_m[j]) > d.max_speed * (1.0 + 1e-6)) && bad++ < 3)
                ADD_FAILURE() << name << ": at t = " << row.sample.t << " s joint " << j + 1 << " motor torque " << row.tau_m[j]
                              << " N m against the curve's " << peak_torque(d, row.w_m[j]) << " N m at "
                              << std::abs(row.w_m[j]) / kRpm << " rpm (max_speed " << d.max_speed / kRpm << " rpm)";
        }
    });
}

// The configs as they are (their joint limits max_torque [60, 25] N m and max_acceleration bind before the
// drives do), then the drives as the only limits ("drives only": robot.max_torque and max_acceleration
// removed), with the variations on them.
std::vector<DriveStudyCase> drive_study_cases() {
    std::vector<DriveStudyCase> cases;
    const auto keep = [](RobotParameters&) {};
    const auto only = [](RobotParameters& p) {
        p.max_torque.reset();
        p.max_acceleration.reset();
    };
    const auto falling = [](RobotParameters& p) {  // full torque to 1000 rpm, a third of it from 3000 rpm
        for (DriveParameters& d : *p.drives) {
            const double peak = d.torque_speed.front().torque;
            d.torque_speed = {{0.0, peak}, {1000 * kRpm, peak}, {3000 * kRpm, peak / 3.0}};
            d.rated_torque = std::min(d.rated_torque, peak / 3.0);
        }
    };
    for (const char* config : {"drives_0.45.yaml", "drives_0.55.yaml", "drives_0.65.yaml"})
        cases.push_back({std::string(config) + " as it is", config, keep, ""});
    for (const char* config : {"drives_0.45.yaml", "drives_0.65.yaml"})
        cases.push_back({std::string(config) + " drives only", config, only, ""});
    for (const double payload : {0.0, 3.0, 6.0}) {
        char name[64];
        std::snprintf(name, sizeof name, "0.55 %g kg drives only", payload);
        cases.push_back({name, "drives_0.55.yaml", [=](RobotParameters& p) { only(p); p.payload = payload; }, ""});
    }
    for (const double n : {40.0, 60.0, 120.0}) {
        char name[64];
        std::snprintf(name, sizeof name, "0.55 3 kg drives only, N1 = %g", n);
        cases.push_back({name, "drives_0.55.yaml", [=](RobotParameters& p) { only(p); (*p.drives)[0].gear_ratio = n; }, ""});
    }
    for (const double n : {30.0, 80.0}) {
        char name[64];
        std::snprintf(name, sizeof name, "0.55 3 kg drives only, N2 = %g", n);
        cases.push_back({name, "drives_0.55.yaml", [=](RobotParameters& p) { only(p); (*p.drives)[1].gear_ratio = n; }, ""});
    }
    cases.push_back({"0.55 3 kg drives only, efficiency 1", "drives_0.55.yaml", [=](RobotParameters& p) {
                         only(p);
                         for (DriveParameters& d : *p.drives) d.efficiency = 1.0;
                     }, ""});
    cases.push_back({"0.55 3 kg drives only, flat curves", "drives_0.55.yaml", [=](RobotParameters& p) {
                         only(p);
                         for (DriveParameters& d : *p.drives) d.torque_speed.resize(1);
                     }, ""});
    cases.push_back({"0.55 3 kg drives only, falling curves", "drives_0.55.yaml", [=](RobotParameters& p) { only(p); falling(p); }, ""});
    cases.push_back({"0.55 6 kg drives only, falling, no motor friction", "drives_0.55.yaml", [=](RobotParameters& p) {
                         only(p);
                         falling(p);
                         p.payload = 6.0;
                         for (DriveParameters& d : *p.drives) d.viscous = d.coulomb = 0.0;
                     }, ""});
    cases.push_back({"0.55 3 kg drives only, no motor friction", "drives_0.55.yaml", [=](RobotParameters& p) {
                         only(p);
                         for (DriveParameters& d : *p.drives) d.viscous = d.coulomb = 0.0;
                     }, ""});
    cases.push_back({"0.55 3 kg drives only, joint friction, eta 0.6", "drives_0.55.yaml", [=](RobotParameters& p) {
                         only(p);
                         p.friction.viscous = Vec2(1.0, 0.5);
                         p.friction.coulomb = Vec2(2.0, 1.0);
                         for (DriveParameters& d : *p.drives) d.efficiency = 0.6;
                     }, ""});
    // Seeded lines and joint moves inside the 0.55 arm's workspace, with the config's drives only.
    test::Sampler rng(4242);
    for (int k = 0; k < 4; ++k) {
        auto point = [&] {
            const double r = rng.uniform(0.30, 0.50), a = rng.uniform(-1.2, 1.2);
            return Vec2(r * std::cos(a), r * std::sin(a));
        };
        const Vec2 a = point(), b = point();
        char text[256], name[64];
        std::snprintf(text, sizeof text, "start: {xy: [%.4f, %.4f], elbow: righty}\nmotion: [{type: %s, to: %s[%.4f, %.4f]%s, profile: time_optimal}]\n",
                      a[0], a[1], k % 2 ? "joint" : "line", k % 2 ? "{xy: " : "", b[0], b[1], k % 2 ? ", elbow: righty}" : "");
        std::snprintf(name, sizeof name, "0.55 3 kg drives only, random %s %d", k % 2 ? "joint move" : "line", k);
        cases.push_back({name, "drives_0.55.yaml", only, text});
    }
    return cases;
}

// Within +0.1 % of the reference and not below it by more than the reference's own error (its change when
// its step is halved); every 1 kHz sample within the drive limits, and check_plan's continuous verdict
// feasible. The table's figures go into the README's study.
TEST(TimeOptimalDrivesAgainstReference, WithinATenthOfAPercentAndWithinTheDrivesOnEverySample) {
    const long steps = 8000;
    std::vector<DriveStudyRow> rows;
    for (const DriveStudyCase& c : drive_study_cases()) {
        SCOPED_TRACE(c.name);
        Task task = drives_config(c.config);
        c.change(task.robot);
        if (!c.start_and_motion.empty()) {
            const Task other = parse_task("robot: {preset: irb910sc-0.55}\n" + c.start_and_motion, c.name + ".yaml", TaskFormat::yaml);
            task.start = other.start;
            task.motion = other.motion;
        }
        const RobotModel model(task.robot);
        Trajectory t = [&] {
            try {
                return plan_motion(model, resolve_start(model, task.start), task.motion);
            } catch (const std::exception& e) {
                ADD_FAILURE() << c.name << ": " << e.what();
                throw;
            }
        }();
        double torque_ratio = 0.0, speed_ratio = 0.0;
        expect_samples_within_the_drives(t, model, c.name, torque_ratio, speed_ratio);
        const PlanReport report = check_plan(t, model);
        EXPECT_TRUE(report.feasible()) << c.name << ": " << (report.feasible() ? "" : task.describe(report.violations.front()));
        for (size_t k = 0; k < t.segments().size(); ++k) {
            const Segment& seg = t.segments()[k];
            const double fine = reference_duration(model, seg, steps), coarse = reference_duration(model, seg, steps / 2);
            const double error = std::abs(coarse / fine - 1.0), gap = seg.duration() / fine - 1.0;
            rows.push_back({c.name, static_cast<int>(k), fine, seg.duration(), gap, error, torque_ratio, speed_ratio});
            EXPECT_LT(gap, 1e-3) << c.name << " segment " << k;
            EXPECT_GT(gap, -std::max(error, 1e-7)) << c.name << " segment " << k;
        }
    }
    std::printf("| case | stroke | reference [s] | production [s] | difference | reference's error | max tau_m/curve | max w_m/max_speed |\n");
    std::printf("|---|---|---|---|---|---|---|---|\n");
    for (const DriveStudyRow& r : rows)
        std::printf("| %s | %d | %.6f | %.6f | %+.4f %% | %.1e | %.6f | %.4f |\n", r.name.c_str(), r.segment + 1, r.reference,
                    r.production, 100.0 * r.gap, r.reference_error, r.peak_ratio, r.peak_speed);
}

}  // namespace
}  // namespace scarasim
