#include "scarasim/motion/planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "scarasim/core/error.hpp"
#include "scarasim/core/time_grid.hpp"
#include "scarasim/model/dynamics.hpp"
#include "scarasim/motion/motion_geometry.hpp"

namespace scarasim {

namespace {

Elbow elbow_of(const Vec2& q, std::optional<Elbow> fallback = std::nullopt) {
    if (q[1] > 0.0) return Elbow::righty;
    if (q[1] < 0.0) return Elbow::lefty;
    return fallback.value_or(Elbow::righty);
}

// Limits of the scalar s of a joint move q0 + (q1 - q0) s: the tightest joint sets them.
struct ScalarLimits {
    double v = std::numeric_limits<double>::infinity();
    double a = std::numeric_limits<double>::infinity();
    double j = std::numeric_limits<double>::infinity();
    bool has_v() const { return std::isfinite(v); }
    bool has_a() const { return std::isfinite(a); }
    bool has_j() const { return std::isfinite(j); }
};

// Peak |sd| and |sdd| of the rest-to-rest polynomials over unit distance and unit time.
constexpr double kCubicPeakV = 1.5, kCubicPeakA = 6.0;
constexpr double kQuinticPeakV = 1.875, kQuinticPeakA = 5.773502691896258;  // 10 / sqrt(3)

// The shortest duration of a rest-to-rest polynomial under the limits.
double polynomial_duration(double distance, const ScalarLimits& lim, double peak_v, double peak_a) {
    double t = 0.0;
    if (lim.has_v()) t = std::max(t, peak_v * distance / lim.v);
    if (lim.has_a()) t = std::max(t, std::sqrt(peak_a * distance / lim.a));
    return t;
}

// The time scaling of one segment; `m` passed validate_motion, so what each profile needs is there.
TimeScaling make_scaling(const RobotModel& model, const MotionSpec& m, size_t index, double distance,
                         const ScalarLimits& lim, const JointPath& path, const std::vector<double>& breakpoints = {}) {
    if (distance == 0.0) return HoldProfile(m.duration.value_or(0.0));
    switch (effective_profile(m)) {
        case ProfileKind::cubic:
        case ProfileKind::quintic: {
            const bool cubic = effective_profile(m) == ProfileKind::cubic;
            const double t = m.duration ? *m.duration
                                        : polynomial_duration(distance, lim, cubic ? kCubicPeakV : kQuinticPeakV,
                                                              cubic ? kCubicPeakA : kQuinticPeakA);
            if (cubic) return CubicProfile(distance, t);
            return QuinticProfile(distance, t);
        }
        case ProfileKind::trapezoid:
            if (m.duration) return TrapezoidProfile::from_duration(distance, *m.duration);
            return TrapezoidProfile::from_limits(distance, lim.v, lim.a);
        case ProfileKind::scurve: return SCurveProfile(distance, lim.v, lim.a, lim.j);
        case ProfileKind::time_optimal: {
            TimeOptimalOptions options;
            options.grid = m.grid;
            options.breakpoints = breakpoints;
            try {
                return TimeOptimalProfile(model, path, distance, options);
            } catch (const TaskFailure& e) {
                throw TaskFailure(motion_key(index), e.message());
            }
        }
        case ProfileKind::automatic: break;
    }
    throw std::logic_error("make_scaling: a motion entry that validate_motion did not check");
}

// Joint-space move: each joint's limit divided by its travel limits s.
ScalarLimits joint_scalar_limits(const RobotModel& model, const MotionSpec& m, const Vec2& dq) {
    const RobotParameters& p = model.parameters();
    ScalarLimits lim;
    for (int j = 0; j < 2; ++j) {
        const double d = std::abs(dq[j]);
        if (d == 0.0) continue;
        if (p.max_velocity) lim.v = std::min(lim.v, (*p.max_velocity)[j] / d);
        if (p.max_acceleration) lim.a = std::min(lim.a, (*p.max_acceleration)[j] / d);
        if (m.jerk) lim.j = std::min(lim.j, *m.jerk / d);
    }
    return lim;
}

ScalarLimits path_scalar_limits(const MotionSpec& m) {
    ScalarLimits lim;
    if (m.speed) lim.v = *m.speed;
    if (m.accel) lim.a = *m.accel;
    if (m.jerk) lim.j = *m.jerk;
    return lim;
}

std::string unreachable_target(const RobotModel& model, const Vec2& p, const IkSolution& ik) {
    const std::string point = "point " + point_text(p);
    if (ik.status == IkStatus::beyond_reach)
        return point + " is outside the workspace (reach " + format_significant(model.reach()) + " m)";
    if (ik.status == IkStatus::inside_inner_hole)
        return point + " is inside the inner hole of the workspace (radius " + format_significant(model.inner_radius()) + " m)";
    const IkSolution alternative = inverse_kinematics(model, p, other(ik.elbow));
    return point + " cannot be reached " + to_string(ik.elbow) + ": " + ik.describe() +
           (alternative.ok() ? std::string("; it can be reached ") + to_string(alternative.elbow) : std::string());
}

std::string angles_text(const Vec2& q) {
    return "(" + format_significant(rad_to_deg(q[0])) + ", " + format_significant(rad_to_deg(q[1])) + ") deg";
}

}  // namespace

Vec2 resolve_start(const RobotModel& model, const PoseTarget& start) {
    if (start.q) {
        const Vec2 q = *start.q;
        if (!within_joint_limits(model, q, 1e-12))
            throw TaskFailure("start.q", "joint angles " + angles_text(q) + " are outside the joint limits");
        return q;
    }
    if (!start.xy) return default_start_q();
    const IkSolution s = inverse_kinematics(model, *start.xy, start.elbow.value_or(Elbow::righty));
    if (!s.ok()) throw TaskFailure("start.xy", unreachable_target(model, *start.xy, s));
    return s.q;
}

Trajectory plan_motion(const RobotModel& model, const Vec2& start_q, const std::vector<MotionSpec>& motion) {
    Vec2 q = start_q;
    std::vector<Segment> segments;
    for (size_t i = 0; i < motion.size(); ++i) {
        const MotionSpec& m = motion[i];
        const std::string key = motion_key(i);
        Segment seg;
        seg.index = static_cast<int>(i);
        seg.type = m.type;
        if (m.type == MotionType::dwell) {
            seg.motion = JointMotion{q, q, HoldProfile(*m.duration)};
            segments.push_back(seg);
            continue;
        }
        if (m.type == MotionType::joint) {
            Vec2 target;
            if (m.to.q) {
                target = *m.to.q;
            } else {
                const IkSolution ik = inverse_kinematics(model, *m.to.xy, m.to.elbow.value_or(elbow_of(q)));
                if (!ik.ok()) throw TaskFailure(key + ".to", unreachable_target(model, *m.to.xy, ik));
                target = ik.q;
            }
            if (!within_joint_limits(model, target))
                throw TaskFailure(key + (m.to.q ? ".to.q" : ".to"), "joint angles " + angles_text(target) + " are outside the joint limits");
            const Vec2 dq = target - q;
            const double distance = dq.isZero(0.0) ? 0.0 : 1.0;
            const Vec2 q0 = q;
            const JointPath along = [q0, dq](double s) { return JointPathPoint{q0 + dq * s, dq, Vec2::Zero()}; };
            seg.motion = JointMotion{q, target, make_scaling(model, m, i, distance, joint_scalar_limits(model, m, dq), along)};
            segments.push_back(seg);
            q = target;
            continue;
        }
        const Elbow elbow = elbow_of(q, m.to.elbow);
        if (m.to.elbow && *m.to.elbow != elbow)
            throw TaskFailure(key + ".elbow", std::string("the arm is ") + to_string(elbow) +
                                                  " here and a path of the tip keeps its elbow; change it with a joint move first");
        for (Path& path : tip_paths(m, i, tip_position(model, q))) {
            Segment leg = seg;
            const double length = path.length();
            PathBranch branch(model, path, elbow, q[0]);
            const JointPath along = cartesian_joint_path(model, path, branch);
            std::vector<double> joints;  // where one path piece meets the next
            double at = 0.0;
            for (const PathPiece& piece : path.pieces()) joints.push_back(at += piece_length(piece));
            TimeScaling scaling = make_scaling(model, m, i, length, path_scalar_limits(m), along, joints);
            q = cartesian_joint_point(model, path, branch, length).joint.q;
            leg.motion = CartesianMotion{std::move(path), std::move(scaling), std::move(branch)};
            segments.push_back(leg);
        }
    }
    for (const Segment& s : segments) {
        const double d = s.duration();
        const bool moves = s.scaling().distance() > 0.0;
        if (!(d <= kLongestMove) || (moves && !(d >= kShortestMove)))
            throw TaskFailure(motion_key(static_cast<size_t>(s.index)),
                              "this move would last " + format_significant(d) + " s under its limits, " +
                                  (d > kLongestMove ? "more than " + format_number(kLongestMove)
                                                    : "less than " + format_number(kShortestMove)) +
                                  " s: check its speed and accel or the robot's limits");
    }
    return Trajectory(model, start_q, std::move(segments));
}

void sample_plan(const Trajectory& trajectory, const RobotModel& model, double rate,
                 const std::function<void(const PlanRow&)>& sink) {
    const TimeGrid grid(trajectory.duration(), rate);
    const double end = trajectory.duration();
    for (long k = 0; k < grid.rows(); ++k) {
        PlanRow row;
        const double t = grid.at(k);
        // The row at the plan's end T is the motion's last instant: its acceleration and torque as the
        // motion reaches T (the last segment at its end), not those of the rest that follows (0).
        if (t >= end && !trajectory.segments().empty()) {
            row.sample = trajectory.sample_segment(trajectory.segments().size() - 1, trajectory.segments().back().duration());
            row.sample.t = t;
            row.sample.qd += Vec2::Zero();  // -0 (a move of falling angle at rest) reads 0 (-0 + 0 = +0)
            row.sample.xd += Vec2::Zero();
        } else {
            row.sample = trajectory.sample(t);
        }
        row.tau = inverse_dynamics(model, row.sample.q, row.sample.qd, row.sample.qdd);
        row.det_j = jacobian_determinant(model, row.sample.q);
        sink(row);
    }
}

std::vector<PlanRow> sample_plan(const Trajectory& trajectory, const RobotModel& model, double rate) {
    std::vector<PlanRow> rows;
    rows.reserve(static_cast<size_t>(TimeGrid(trajectory.duration(), rate).rows()));
    sample_plan(trajectory, model, rate, [&](const PlanRow& row) { rows.push_back(row); });
    return rows;
}

}  // namespace scarasim
