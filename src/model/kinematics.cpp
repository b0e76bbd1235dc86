#include "scarasim/model/kinematics.hpp"

#include "scarasim/model/trig.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace scarasim {

ArmPose forward_kinematics(const RobotModel& model, const Vec2& q) {
    const UnitVectors2 u = unit_vectors(q[0], q[0] + q[1]);
    ArmPose pose;
    pose.elbow = model.l1() * u.a;
    pose.tip = pose.elbow + model.l2() * u.b;
    return pose;
}

Vec2 tip_position(const RobotModel& model, const Vec2& q) { return forward_kinematics(model, q).tip; }

Mat4 dh_transform(double a, double alpha, double d, double theta) {
    const double ct = std::cos(theta), st = std::sin(theta);
    const double ca = std::cos(alpha), sa = std::sin(alpha);
    Mat4 t;
    t << ct, -st * ca, st * sa, a * ct,  //
        st, ct * ca, -ct * sa, a * st,   //
        0.0, sa, ca, d,                  //
        0.0, 0.0, 0.0, 1.0;
    return t;
}

Mat4 forward_kinematics_dh(const RobotModel& model, const Vec2& q) {
    return dh_transform(model.l1(), 0.0, 0.0, q[0]) * dh_transform(model.l2(), 0.0, 0.0, q[1]);
}

std::string IkSolution::describe() const {
    if (status != IkStatus::outside_joint_limit) return to_string(status);
    std::ostringstream out;
    out.precision(4);
    out << "joint " << violated_joint + 1 << " would be " << rad_to_deg(violation)
        << " deg beyond its limit";
    return out.str();
}

bool within_joint_limits(const RobotModel& model, const Vec2& q, double tolerance) {
    return (q.array() >= model.q_min().array() - tolerance).all() &&
           (q.array() <= model.q_max().array() + tolerance).all();
}

namespace {

constexpr double kBoundaryTolerance = 1.0e-12;  // on the acos argument
constexpr double kLimitTolerance = 1.0e-12;     // [rad]

double beyond_limit(double value, double lo, double hi) {
    const double below = lo - value, above = value - hi;
    return below > 0.0 ? below : (above > 0.0 ? above : 0.0);
}

// q1 (in (-pi, pi]), or shifted by a turn when that brings it inside the joint limits.
double fit_turn(double q1, double lo, double hi) {
    if (beyond_limit(q1, lo, hi) <= kLimitTolerance) return q1;
    for (double shifted : {q1 + 2.0 * kPi, q1 - 2.0 * kPi})
        if (beyond_limit(shifted, lo, hi) <= kLimitTolerance) return shifted;
    return q1;
}

void classify_limits(const RobotModel& model, IkSolution& s) {
    for (int j = 0; j < 2; ++j) {
        const double over = beyond_limit(s.q[j], model.q_min()[j], model.q_max()[j]);
        if (over > kLimitTolerance && over > s.violation) {
            s.status = IkStatus::outside_joint_limit;
            s.violated_joint = j;
            s.violation = over;
        }
    }
}

}  // namespace

namespace {

// The elbow-independent part of the closed form: gamma = atan2(y, x), cos q2 and, for a reachable point,
// |q2| = acos(cos q2) and k = (L1 + L2 cos q2, L2 |sin q2|), the elbow-to-tip offset in link 1's frame.
struct IkGeometry {
    IkStatus reach;
    Vec2 p;
    double abs_q2, k1, k2;
};

IkGeometry solve_geometry(const RobotModel& model, const Vec2& p) {
    const double l1 = model.l1(), l2 = model.l2();
    IkGeometry g{IkStatus::ok, p, 0.0, 0.0, 0.0};
    const double cos_q2 = (p.squaredNorm() - model.link_lengths_squared()) * model.inverse_two_l1_l2();
    if (cos_q2 > 1.0 + kBoundaryTolerance) {
        g.reach = IkStatus::beyond_reach;
    } else if (cos_q2 < -1.0 - kBoundaryTolerance) {
        g.reach = IkStatus::inside_inner_hole;
    } else {
        const double c2 = std::clamp(cos_q2, -1.0, 1.0);
        g.abs_q2 = std::acos(c2);
        g.k1 = l1 + l2 * c2;
        g.k2 = l2 * std::sqrt((1.0 - c2) * (1.0 + c2));
    }
    return g;
}

IkSolution solution_for(const RobotModel& model, const IkGeometry& g, Elbow elbow) {
    const double sign = elbow == Elbow::righty ? 1.0 : -1.0;
    IkSolution s;
    s.elbow = elbow;
    s.status = g.reach;
    const double x = g.p.x(), y = g.p.y();
    // q1 = atan2(y, x) - atan2(+-k2, k1), as one atan2 of p rotated back by the offset angle.
    double q1 = fast_atan2(g.k1 * y - sign * g.k2 * x, g.k1 * x + sign * g.k2 * y), q2 = sign * g.abs_q2;
    if (g.reach == IkStatus::beyond_reach) {
        q1 = std::atan2(y, x);  // stretched towards the point
        q2 = 0.0;
    } else if (g.reach == IkStatus::inside_inner_hole) {
        q1 = wrap_angle(std::atan2(y, x) + (model.l1() >= model.l2() ? 0.0 : kPi));  // folded towards the point
        q2 = sign * kPi;
    }
    s.q = Vec2(fit_turn(q1, model.q_min()[0], model.q_max()[0]), q2);
    if (s.status == IkStatus::ok) classify_limits(model, s);
    return s;
}

}  // namespace

IkSolution inverse_kinematics(const RobotModel& model, const Vec2& p, Elbow elbow) {
    return solution_for(model, solve_geometry(model, p), elbow);
}

std::array<IkSolution, 2> inverse_kinematics(const RobotModel& model, const Vec2& p) {
    const IkGeometry g = solve_geometry(model, p);
    return {solution_for(model, g, Elbow::righty), solution_for(model, g, Elbow::lefty)};
}

namespace {

struct Descent {
    Vec2 q;
    double error;
    double lambda;
    int iterations;
};

// Iterations in a row without 0.1 % progress after which a descent is taken to be stuck.
constexpr int kStallIterations = 8;

// One damped-least-squares descent from `start` (inside the limits), at most `max_iterations` steps.
Descent descend(const RobotModel& model, const Vec2& p, const Vec2& start, const NumericalIkOptions& options,
                int start_index, int iterations_before) {
    const Vec2 lo = model.q_min(), hi = model.q_max();
    Descent d{start, (p - tip_position(model, start)).norm(), options.damping, 0};
    int stalled = 0;  // iterations in a row that reduced the error by less than 0.1 %
    if (options.trace) options.trace->push_back({start_index, iterations_before, start, d.error, Vec2::Zero(), d.lambda, true, true});
    while (d.error > options.tolerance && d.iterations < options.max_iterations) {
        ++d.iterations;
        const Mat2 j = jacobian(model, d.q);
        const Vec2 e = p - tip_position(model, d.q);
        const double lambda2 = d.lambda * d.lambda;
        const Mat2 a = j * j.transpose() + lambda2 * Mat2::Identity();
        Vec2 step = j.transpose() * a.inverse() * e;
        // Active set: a joint at its limit that the step pushes further out is frozen, and the
        // other joint takes the one-dimensional damped step alone.
        for (int k = 0; k < 2; ++k) {
            const bool blocked = (d.q[k] <= lo[k] && step[k] < 0.0) || (d.q[k] >= hi[k] && step[k] > 0.0);
            if (!blocked) continue;
            const int other = 1 - k;
            step[k] = 0.0;
            step[other] = j.col(other).dot(e) / (j.col(other).squaredNorm() + lambda2);
        }
        // Trust region: a step longer than max_step is shortened to it (the linearisation holds only
        // near q; a long step lands on a limit far from any solution).
        const double length = step.norm();
        if (length > options.max_step) step *= options.max_step / length;
        const Vec2 candidate = (d.q + step).cwiseMax(lo).cwiseMin(hi);
        const double error = (p - tip_position(model, candidate)).norm();
        const bool accepted = error < d.error;
        if (options.trace)
            options.trace->push_back({start_index, iterations_before + d.iterations, accepted ? candidate : d.q,
                                      accepted ? error : d.error, candidate - d.q, d.lambda, accepted, false});
        if (accepted) {
            // A descent that no longer moves is at a constrained minimum: stop (a restart follows).
            stalled = (error > d.error * 0.999) ? stalled + 1 : 0;
            d.q = candidate;
            d.error = error;
            d.lambda = std::max(d.lambda * 0.5, 1.0e-12);
        } else {
            ++stalled;
            d.lambda = std::min(d.lambda * 4.0, 1.0e3);
        }
        if (stalled >= kStallIterations) break;
    }
    return d;
}

// The restart seeds: q1 at 1/8, 3/8, 5/8, 7/8 of its range and at the point's bearing (when inside the
// limits), q2 at 1/8, 3/8, 5/8, 7/8 of its range; sorted by distance from the caller's seed.
constexpr int kRestartSeeds = 20;

std::array<Vec2, kRestartSeeds> restart_seeds(const RobotModel& model, const Vec2& p, const Vec2& seed, int& count) {
    const Vec2 lo = model.q_min(), hi = model.q_max();
    std::array<double, 5> q1s;
    int n1 = 0;
    for (int k = 1; k <= 7; k += 2) q1s[static_cast<size_t>(n1++)] = lo[0] + (hi[0] - lo[0]) * k / 8.0;
    const double bearing = fit_turn(std::atan2(p.y(), p.x()), lo[0], hi[0]);
    if (bearing >= lo[0] && bearing <= hi[0]) q1s[static_cast<size_t>(n1++)] = bearing;
    std::array<Vec2, kRestartSeeds> seeds;
    count = 0;
    for (int i = 0; i < n1; ++i)
        for (int k = 1; k <= 7; k += 2) seeds[static_cast<size_t>(count++)] = Vec2(q1s[static_cast<size_t>(i)], lo[1] + (hi[1] - lo[1]) * k / 8.0);
    std::stable_sort(seeds.begin(), seeds.begin() + count,
                     [&](const Vec2& a, const Vec2& b) { return (a - seed).squaredNorm() < (b - seed).squaredNorm(); });
    return seeds;
}

NumericalIkStatus classify_failure(const RobotModel& model, const Vec2& p) {
    const std::array<IkSolution, 2> closed = inverse_kinematics(model, p);
    if (closed[0].status == IkStatus::beyond_reach) return NumericalIkStatus::beyond_reach;
    if (closed[0].status == IkStatus::inside_inner_hole) return NumericalIkStatus::inside_inner_hole;
    if (!closed[0].ok() && !closed[1].ok()) return NumericalIkStatus::outside_joint_limit;
    return NumericalIkStatus::not_converged;
}

}  // namespace

NumericalIkResult inverse_kinematics_numerical(const RobotModel& model, const Vec2& p, const Vec2& seed,
                                               const NumericalIkOptions& options) {
    const Vec2 lo = model.q_min(), hi = model.q_max();
    NumericalIkResult r;
    r.start = seed.cwiseMax(lo).cwiseMin(hi);
    Descent best = descend(model, p, r.start, options, 0, 0);
    r.iterations = best.iterations;
    if (best.error > options.tolerance && options.restarts) {
        int count = 0;
        std::array<Vec2, kRestartSeeds> seeds = restart_seeds(model, p, seed, count);
        // The other elbow first: a descent stalls against a limit when its own elbow's solution is
        // beyond it.
        const bool righty = best.q[1] >= 0.5 * (lo[1] + hi[1]);
        std::stable_partition(seeds.begin(), seeds.begin() + count,
                              [&](const Vec2& s) { return (s[1] >= 0.5 * (lo[1] + hi[1])) != righty; });
        for (int k = 0; k < count && best.error > options.tolerance; ++k) {
            ++r.restarts;
            const Descent d = descend(model, p, seeds[static_cast<size_t>(k)], options, r.restarts, r.iterations);
            r.iterations += d.iterations;
            if (d.error < best.error) {
                best = d;
                r.start = seeds[static_cast<size_t>(k)];
            }
        }
    }
    r.q = best.q;
    r.error = best.error;
    r.damping = best.lambda;
    r.converged = r.error <= options.tolerance;
    r.status = r.converged ? NumericalIkStatus::converged : classify_failure(model, p);
    return r;
}

Mat2 jacobian(const RobotModel& model, const Vec2& q) {
    const double l1 = model.l1(), l2 = model.l2();
    const UnitVectors2 u = unit_vectors(q[0], q[0] + q[1]);
    const double s1 = u.a.y(), c1 = u.a.x(), s12 = u.b.y(), c12 = u.b.x();
    Mat2 j;
    j << -l1 * s1 - l2 * s12, -l2 * s12,  //
        l1 * c1 + l2 * c12, l2 * c12;
    return j;
}

Mat2 jacobian_derivative(const RobotModel& model, const Vec2& q, const Vec2& qd) {
    const double l1 = model.l1(), l2 = model.l2();
    const UnitVectors2 u = unit_vectors(q[0], q[0] + q[1]);
    const double s1 = u.a.y(), c1 = u.a.x(), s12 = u.b.y(), c12 = u.b.x();
    const double w1 = qd[0], w12 = qd[0] + qd[1];
    Mat2 jd;
    jd << -l1 * c1 * w1 - l2 * c12 * w12, -l2 * c12 * w12,  //
        -l1 * s1 * w1 - l2 * s12 * w12, -l2 * s12 * w12;
    return jd;
}

double jacobian_determinant(const RobotModel& model, const Vec2& q) {
    return model.l1() * model.l2() * sin_cos(q[1]).s;
}

double manipulability(const RobotModel& model, const Vec2& q) {
    return std::abs(jacobian_determinant(model, q));
}

namespace {
// Singular values of a 2x2 matrix: sigma_max^2 = (T + sqrt(T^2 - 4 D^2)) / 2, sigma_min = |D| / sigma_max,
// T = |J|_F^2, D = det J.
double min_singular_value(const Mat2& j) {
    const double t = j.squaredNorm();
    const double d = std::abs(j.determinant());
    const double sigma_max = std::sqrt(0.5 * (t + std::sqrt(std::max(t * t - 4.0 * d * d, 0.0))));
    return sigma_max > 0.0 ? d / sigma_max : 0.0;
}

JointRates damped_solve(const Mat2& j, const Vec2& rhs, const DampedSolveOptions& options) {
    const double sigma = min_singular_value(j);
    JointRates r;
    if (sigma >= options.singular_threshold) {
        r.value = j.inverse() * rhs;
        return r;
    }
    const double ratio = sigma / options.singular_threshold;
    const double lambda2 = (1.0 - ratio * ratio) * options.max_damping * options.max_damping;
    r.value = j.transpose() * (j * j.transpose() + lambda2 * Mat2::Identity()).inverse() * rhs;
    r.damped = true;
    return r;
}
}  // namespace

double min_singular_value(const RobotModel& model, const Vec2& q) {
    return min_singular_value(jacobian(model, q));
}

double singularity_distance(const Vec2& q) {
    const double q2 = std::abs(wrap_angle(q[1]));
    return std::min(q2, kPi - q2);
}

Vec2 tip_velocity(const RobotModel& model, const Vec2& q, const Vec2& qd) { return jacobian(model, q) * qd; }

JointRates joint_velocity(const RobotModel& model, const Vec2& q, const Vec2& xd,
                          const DampedSolveOptions& options) {
    return damped_solve(jacobian(model, q), xd, options);
}

JointRates joint_acceleration(const RobotModel& model, const Vec2& q, const Vec2& qd, const Vec2& xdd,
                              const DampedSolveOptions& options) {
    return damped_solve(jacobian(model, q), xdd - jacobian_derivative(model, q, qd) * qd, options);
}

}  // namespace scarasim
