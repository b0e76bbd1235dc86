#include "scarasim/motion/planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <tuple>

#include "scarasim/model/dynamics.hpp"
#include "scarasim/core/error.hpp"

namespace scarasim {

namespace {

constexpr double kSingularityDistance = 1.0e-3;  // [rad] of theta2 from 0 or +-pi
constexpr double kLimitTolerance = 1.0e-6;       // relative, as the time-optimal profile promises

Elbow elbow_of(const Vec2& q, std::optional<Elbow> fallback = std::nullopt) {
    if (q[1] > 0.0) return Elbow::righty;
    if (q[1] < 0.0) return Elbow::lefty;
    return fallback.value_or(Elbow::righty);
}

std::string point_text(const Vec2& p) {
    std::ostringstream out;
    out.precision(6);
    out << "(" << p.x() << ", " << p.y() << ")";
    return out.str();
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

TimeScaling make_scaling(const Task& task, const RobotModel& model, const MotionSpec& m, double distance,
                         const ScalarLimits& lim, const std::string& limit_names, const JointPath& path,
                         const std::vector<double>& breakpoints = {}) {
    if (distance == 0.0) return HoldProfile(m.duration.value_or(0.0));
    const bool limits = lim.has_v() || lim.has_a();
    ProfileKind kind = m.profile;
    if (kind == ProfileKind::automatic)
        kind = m.duration ? ProfileKind::quintic : (lim.has_j() ? ProfileKind::scurve : ProfileKind::trapezoid);
    auto need = [&](bool ok, const std::string& what) {
        if (!ok) throw task.error(m.key, std::string("a ") + to_string(kind) + " profile needs " + what);
    };
    switch (kind) {
        case ProfileKind::cubic:
        case ProfileKind::quintic: {
            const bool cubic = kind == ProfileKind::cubic;
            need(m.duration || limits, "a duration or " + limit_names);
            const double t = m.duration ? *m.duration
                                        : polynomial_duration(distance, lim, cubic ? kCubicPeakV : kQuinticPeakV,
                                                              cubic ? kCubicPeakA : kQuinticPeakA);
            if (cubic) return CubicProfile(distance, t);
            return QuinticProfile(distance, t);
        }
        case ProfileKind::trapezoid:
            if (m.duration) return TrapezoidProfile::from_duration(distance, *m.duration);
            need(lim.has_v() && lim.has_a(), "a duration, or both " + limit_names);
            return TrapezoidProfile::from_limits(distance, lim.v, lim.a);
        case ProfileKind::scurve:
            need(lim.has_v() && lim.has_a() && lim.has_j(), "velocity, acceleration and jerk limits (" + limit_names +
                                                                 " and jerk)");
            if (m.duration) throw task.error(m.key + ".duration", "an scurve profile is set by its limits, not a duration");
            return SCurveProfile(distance, lim.v, lim.a, lim.j);
        case ProfileKind::time_optimal: {
            if (m.duration || m.speed || m.accel || m.jerk)
                throw task.error(m.key + ".profile", "a time_optimal profile is set by the robot's torque, velocity and "
                                                     "acceleration limits; leave out duration, speed, accel and jerk");
            const RobotParameters& p = model.parameters();
            if (!p.max_torque && !p.max_velocity && !p.max_acceleration)
                throw task.error(m.key + ".profile", "a time_optimal profile needs robot.max_torque, max_velocity or "
                                                     "max_acceleration");
            TimeOptimalOptions options;
            options.grid = m.grid;
            options.breakpoints = breakpoints;
            try {
                return TimeOptimalProfile(model, path, distance, options);
            } catch (const TaskFailure& e) {
                throw TaskFailure(task.error(m.key, e.what()).what());
            }
        }
        case ProfileKind::automatic: break;
    }
    throw task.error(m.key + ".profile", "unknown profile");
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

Vec2 rotate(const Vec2& v, double angle) {
    return Vec2(std::cos(angle) * v.x() - std::sin(angle) * v.y(), std::sin(angle) * v.x() + std::cos(angle) * v.y());
}

// Corners of a rectangle, counter-clockwise, starting at `first` (one of them).
std::vector<Vec2> rectangle_corners(const Task& task, const MotionSpec& m, const Vec2& tip) {
    if (!(m.size.array() > 0.0).all())
        throw task.error(m.key + ".size", "width and height must be > 0, got " + point_text(m.size));
    std::vector<Vec2> corners;
    if (m.center) {
        const Vec2 h = 0.5 * m.size;
        for (const Vec2& c : {Vec2(-h.x(), -h.y()), Vec2(h.x(), -h.y()), Vec2(h.x(), h.y()), Vec2(-h.x(), h.y())})
            corners.push_back(*m.center + rotate(c, m.rotation));
    } else {  // the tip is the first corner
        for (const Vec2& c : {Vec2(0, 0), Vec2(m.size.x(), 0), Vec2(m.size.x(), m.size.y()), Vec2(0, m.size.y())})
            corners.push_back(tip + rotate(c, m.rotation));
    }
    size_t first = corners.size();
    for (size_t i = 0; i < corners.size(); ++i)
        if ((corners[i] - tip).norm() <= 1e-9) first = i;
    if (first == corners.size()) {
        std::string list;
        for (const Vec2& c : corners) list += (list.empty() ? "" : ", ") + point_text(c);
        throw task.error(m.key + ".center", "the tip " + point_text(tip) +
                                                " is not on a corner of the rectangle; move it to one of " + list +
                                                " first (or leave out center to start the rectangle at the tip)");
    }
    std::rotate(corners.begin(), corners.begin() + static_cast<long>(first), corners.end());
    if (m.clockwise) std::reverse(corners.begin() + 1, corners.end());
    corners.push_back(corners.front());
    return corners;
}

// The Cartesian paths of one motion entry: one path, or one per leg when the corners are stops.
std::vector<Path> cartesian_paths(const Task& task, const MotionSpec& m, const Vec2& tip) {
    try {
        if (m.type == "line") return {Path::line(tip, *m.to.xy)};
        if (m.type == "arc") return {Path::arc(*m.center, tip, *m.to.xy, m.clockwise)};
        if (m.type == "circle") {
            if (!m.center) throw task.error(m.key + ".center", "a circle needs its center");
            const double r = (tip - *m.center).norm();
            if (m.radius > 0.0 && std::abs(r - m.radius) > 1e-9)
                throw task.error(m.key + ".radius",
                                 "the tip " + point_text(tip) + " is " + format_number(r) + " m from the centre, not " +
                                     format_number(m.radius) + " m: move it onto the circle first, e.g. to " +
                                     point_text(*m.center + Vec2(m.radius, 0.0)));
            return {Path::arc(*m.center, tip, tip, m.clockwise)};
        }
        std::vector<Vec2> points;
        if (m.type == "rectangle") {
            points = rectangle_corners(task, m, tip);
        } else if (m.type == "polyline") {
            points.push_back(tip);
            points.insert(points.end(), m.points.begin(), m.points.end());
        } else if (m.type == "bezier") {
            std::vector<Vec2> control{tip};
            control.insert(control.end(), m.points.begin(), m.points.end());
            return {Path({BezierPiece(control)})};
        }
        if (m.corner_radius > 0.0) return {Path::polyline(points, m.corner_radius)};
        std::vector<Path> legs;
        for (size_t i = 1; i < points.size(); ++i) legs.push_back(Path::line(points[i - 1], points[i]));
        return legs;
    } catch (const std::invalid_argument& e) {
        throw task.error(m.key, e.what());
    }
}

std::string unreachable_target(const RobotModel& model, const Vec2& p, const IkSolution& ik) {
    const std::string point = "point " + point_text(p);
    if (ik.status == IkStatus::beyond_reach)
        return point + " is outside the workspace (reach " + format_number(model.reach()) + " m)";
    if (ik.status == IkStatus::inside_inner_hole)
        return point + " is inside the inner hole of the workspace (radius " + format_number(model.inner_radius()) + " m)";
    const IkSolution other = inverse_kinematics(model, p, ik.elbow == Elbow::righty ? Elbow::lefty : Elbow::righty);
    return point + " cannot be reached " + to_string(ik.elbow) + ": " + ik.describe() +
           (other.ok() ? std::string("; it can be reached ") + to_string(other.elbow) : std::string());
}

}  // namespace

const char* to_string(ViolationKind kind) {
    switch (kind) {
        case ViolationKind::unreachable: return "unreachable";
        case ViolationKind::elbow_change: return "elbow change";
        case ViolationKind::singularity: return "singularity";
        case ViolationKind::joint_limit: return "joint limit";
        case ViolationKind::velocity: return "velocity limit";
        case ViolationKind::acceleration: return "acceleration limit";
        case ViolationKind::torque: return "torque limit";
    }
    return "?";
}

Vec2 resolve_start(const Task& task, const RobotModel& model) {
    if (task.start.q) {
        const Vec2 q = *task.start.q;
        if (!within_joint_limits(model, q, 1e-12))
            throw TaskFailure(task.error("start.q", "joint angles (" + format_number(rad_to_deg(q[0])) + ", " +
                                                        format_number(rad_to_deg(q[1])) +
                                                        ") deg are outside the joint limits").what());
        return q;
    }
    if (!task.start.xy) return Vec2(0.0, kPi / 2.0);  // the contract's default start pose
    const Vec2 xy = *task.start.xy;
    const Elbow elbow = task.start.elbow.value_or(Elbow::righty);
    const IkSolution s = inverse_kinematics(model, xy, elbow);
    if (!s.ok()) throw TaskFailure(task.error("start.xy", unreachable_target(model, xy, s)).what());
    return s.q;
}

Trajectory plan_motion(const Task& task, const RobotModel& model) {
    const Vec2 start = resolve_start(task, model);
    Vec2 q = start;
    std::vector<Segment> segments;
    for (size_t i = 0; i < task.motion.size(); ++i) {
        const MotionSpec& m = task.motion[i];
        Segment seg;
        seg.index = static_cast<int>(i);
        seg.line = task.line_of(m.key);
        seg.type = m.type;
        seg.key = task.display_key(m.key);
        if (m.type == "dwell") {
            if (!m.duration) throw task.error(m.key + ".duration", "a dwell needs a duration [s]");
            seg.motion = JointMotion{q, q, HoldProfile(*m.duration)};
            segments.push_back(seg);
            continue;
        }
        if (m.type == "joint") {
            Vec2 target;
            if (m.to.q) {
                target = *m.to.q;
            } else {
                const Elbow elbow = m.to.elbow.value_or(elbow_of(q));
                const IkSolution ik = inverse_kinematics(model, *m.to.xy, elbow);
                if (!ik.ok()) throw TaskFailure(task.error(m.key + ".to", unreachable_target(model, *m.to.xy, ik)).what());
                target = ik.q;
            }
            if (!within_joint_limits(model, target))
                throw TaskFailure(task.error(m.key + (m.to.q ? ".to.q" : ".to"), "joint angles (" + format_number(rad_to_deg(target[0])) + ", " +
                                                                format_number(rad_to_deg(target[1])) +
                                                                ") deg are outside the joint limits").what());
            const Vec2 dq = target - q;
            if (m.speed || m.accel)
                throw task.error(m.key, "speed and accel are for Cartesian paths; a joint move takes its limits from "
                                        "robot.max_velocity and robot.max_acceleration, or a duration");
            const ScalarLimits lim = joint_scalar_limits(model, m, dq);
            const double distance = dq.isZero(0.0) ? 0.0 : 1.0;
            const Vec2 q0 = q;
            const JointPath along = [q0, dq](double s) { return JointPathPoint{q0 + dq * s, dq, Vec2::Zero()}; };
            seg.motion = JointMotion{q, target,
                                     make_scaling(task, model, m, distance, lim,
                                                  "robot.max_velocity and robot.max_acceleration", along)};
            segments.push_back(seg);
            q = target;
            continue;
        }
        const Elbow elbow = elbow_of(q, m.to.elbow);
        if (m.to.elbow && *m.to.elbow != elbow)
            throw TaskFailure(task.error(m.key + ".elbow", std::string("the arm is ") + to_string(elbow) + " here and a path of "
                                                           "the tip keeps its elbow; change it with a joint move first").what());
        for (Path& path : cartesian_paths(task, m, tip_position(model, q))) {
            Segment leg = seg;
            const double length = path.length();
            const JointPath along = cartesian_joint_path(model, path, elbow);
            std::vector<double> joints;  // where one path piece meets the next
            double at = 0.0;
            for (const PathPiece& piece : path.pieces()) joints.push_back(at += piece_length(piece));
            TimeScaling scaling =
                make_scaling(task, model, m, length, path_scalar_limits(m), "speed and accel", along, joints);
            leg.motion = CartesianMotion{std::move(path), std::move(scaling), elbow};
            segments.push_back(leg);
            const auto& cart = std::get<CartesianMotion>(segments.back().motion);
            q = inverse_kinematics(model, cart.path.end(), elbow).q;
        }
    }
    return Trajectory(model, start, std::move(segments));
}

std::vector<PlanRow> sample_plan(const Trajectory& trajectory, const RobotModel& model, double rate) {
    const double duration = trajectory.duration();
    const long n = static_cast<long>(std::floor(duration * rate + 1e-9));
    std::vector<PlanRow> rows;
    rows.reserve(static_cast<size_t>(n) + 2);
    auto add = [&](double t) {
        PlanRow row;
        row.sample = trajectory.sample(t);
        row.tau = inverse_dynamics(model, row.sample.q, row.sample.qd, row.sample.qdd);
        row.det_j = jacobian_determinant(model, row.sample.q);
        rows.push_back(row);
    };
    for (long k = 0; k <= n; ++k) add(static_cast<double>(k) / rate);
    if (duration - static_cast<double>(n) / rate > 1e-9 / rate) add(duration);
    return rows;
}

std::string Violation::message() const {
    std::ostringstream out;
    out.precision(4);
    if (!file.empty()) out << file << (line > 0 ? ":" + std::to_string(line) : std::string()) << ": ";
    out << where << ": ";
    const bool angular = kind == ViolationKind::joint_limit || kind == ViolationKind::velocity ||
                         kind == ViolationKind::acceleration;
    const char* unit = kind == ViolationKind::joint_limit ? "deg"
                       : kind == ViolationKind::velocity   ? "deg/s"
                       : kind == ViolationKind::acceleration ? "deg/s^2"
                                                             : "N m";
    switch (kind) {
        case ViolationKind::unreachable:
            out << "point " << point_text(point) << " at t = " << time << " s is outside the workspace (reach "
                << limit << " m; " << samples << " samples outside, the farthest " << value << " m from the base)";
            break;
        case ViolationKind::elbow_change:
            out << "the path needs an elbow change near " << point_text(point) << " at t = " << time << " s (joint "
                << joint + 1 << " would pass its limit by " << rad_to_deg(value) << " deg); split it with a joint move";
            break;
        case ViolationKind::singularity:
            out << "the path passes through a singularity near " << point_text(point) << " at t = " << time
                << " s (theta2 within " << rad_to_deg(value) << " deg of the singular pose); use a joint move";
            break;
        default:
            out << "joint " << joint + 1 << " " << to_string(kind) << ": " << (angular ? rad_to_deg(value) : value)
                << " " << unit << " against " << (angular ? rad_to_deg(limit) : limit) << " " << unit << " from t = "
                << time << " s, worst at t = " << worst_time << " s (" << samples << " samples)";
    }
    return out.str();
}

PlanReport check_plan(const Trajectory& trajectory, const std::vector<PlanRow>& rows, const RobotModel& model,
                      const std::string& file) {
    const RobotParameters& p = model.parameters();
    PlanReport report;
    report.duration = trajectory.duration();
    report.min_abs_det_j = std::numeric_limits<double>::infinity();
    std::map<std::tuple<int, int, int>, Violation> found;  // (segment, kind, joint)
    auto flag = [&](ViolationKind kind, const TrajectorySample& s, int joint, double value, double limit, bool worse_if_larger) {
        const auto key = std::make_tuple(s.segment, static_cast<int>(kind), joint);
        auto it = found.find(key);
        if (it == found.end()) {
            Violation v;
            v.kind = kind;
            v.segment = s.segment;
            v.file = file;
            v.joint = joint;
            v.time = v.worst_time = s.t;
            v.value = value;
            v.limit = limit;
            v.point = s.x;
            if (s.segment >= 0) {
                const Segment& seg = trajectory.segments()[static_cast<size_t>(s.segment)];
                v.where = seg.label();
                v.line = seg.line;
            } else {
                v.where = "start";
            }
            it = found.emplace(key, v).first;
        }
        Violation& v = it->second;
        ++v.samples;
        if (worse_if_larger ? value > v.value : value < v.value) {
            v.value = value;
            v.worst_time = s.t;
        }
    };
    Vec2 sum_tau2 = Vec2::Zero();
    Vec2 previous_x = rows.empty() ? Vec2::Zero() : rows.front().sample.x;
    Vec2 previous_power = Vec2::Zero();
    double previous_t = rows.empty() ? 0.0 : rows.front().sample.t;
    for (const PlanRow& row : rows) {
        const TrajectorySample& s = row.sample;
        const Vec2 power = row.tau.cwiseProduct(s.qd).cwiseAbs();
        report.peak_power = report.peak_power.cwiseMax(power);
        report.energy += 0.5 * (power + previous_power) * (s.t - previous_t);  // trapezoidal rule
        previous_power = power;
        previous_t = s.t;
        report.peak_qd = report.peak_qd.cwiseMax(s.qd.cwiseAbs());
        report.peak_qdd = report.peak_qdd.cwiseMax(s.qdd.cwiseAbs());
        report.peak_tau = report.peak_tau.cwiseMax(row.tau.cwiseAbs());
        sum_tau2 += row.tau.cwiseProduct(row.tau);
        report.min_abs_det_j = std::min(report.min_abs_det_j, std::abs(row.det_j));
        report.path_length += (s.x - previous_x).norm();
        previous_x = s.x;
        const bool cartesian = s.segment >= 0 &&
                               std::holds_alternative<CartesianMotion>(trajectory.segments()[static_cast<size_t>(s.segment)].motion);
        if (cartesian && !s.reachable) {
            const auto& cart = std::get<CartesianMotion>(trajectory.segments()[static_cast<size_t>(s.segment)].motion);
            const IkSolution held = inverse_kinematics(model, s.x, cart.elbow);
            const IkSolution other = inverse_kinematics(model, s.x, cart.elbow == Elbow::righty ? Elbow::lefty : Elbow::righty);
            if (held.status == IkStatus::outside_joint_limit && other.ok())
                flag(ViolationKind::elbow_change, s, held.violated_joint, held.violation, 0.0, true);
            else if (held.status != IkStatus::outside_joint_limit)
                flag(ViolationKind::unreachable, s, -1, s.x.norm(), model.reach(), true);
        } else if (cartesian && singularity_distance(s.q) < kSingularityDistance) {
            flag(ViolationKind::singularity, s, -1, singularity_distance(s.q), kSingularityDistance, false);
        }
        if (!cartesian || s.reachable) {
            for (int j = 0; j < 2; ++j) {
                const double over = std::max(p.q_min[j] - s.q[j], s.q[j] - p.q_max[j]);
                if (over > 1e-9) flag(ViolationKind::joint_limit, s, j, s.q[j], s.q[j] > p.q_max[j] ? p.q_max[j] : p.q_min[j], s.q[j] > p.q_max[j]);
            }
        }
        auto check = [&](const std::optional<Vec2>& limit, const Vec2& value, ViolationKind kind) {
            if (!limit) return;
            for (int j = 0; j < 2; ++j)
                if (std::abs(value[j]) > (*limit)[j] * (1.0 + kLimitTolerance))
                    flag(kind, s, j, std::abs(value[j]), (*limit)[j], true);
        };
        check(p.max_velocity, s.qd, ViolationKind::velocity);
        check(p.max_acceleration, s.qdd, ViolationKind::acceleration);
        check(p.max_torque, row.tau, ViolationKind::torque);
    }
    if (!rows.empty()) report.rms_tau = (sum_tau2 / static_cast<double>(rows.size())).cwiseSqrt();
    if (rows.empty()) report.min_abs_det_j = 0.0;
    for (auto& [key, v] : found) report.violations.push_back(v);
    // Geometry first (it explains the rest), then in time order.
    std::sort(report.violations.begin(), report.violations.end(), [](const Violation& a, const Violation& b) {
        return std::make_tuple(static_cast<int>(a.kind), a.time, a.segment) < std::make_tuple(static_cast<int>(b.kind), b.time, b.segment);
    });
    return report;
}

}  // namespace scarasim
