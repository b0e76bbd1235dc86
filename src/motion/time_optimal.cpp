#include "scarasim/motion/time_optimal.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "scarasim/model/dynamics.hpp"
#include "scarasim/motion/continuous_scan.hpp"
#include "scarasim/core/error.hpp"

namespace scarasim {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// alpha u + beta x <= gamma
struct Constraint {
    double alpha, beta, gamma;
};

// The limits of one grid interval, linear in (u, x): those of its start point (2 joints x (2 torque +
// 2 acceleration) + velocity + x >= 0), those of its end point reached with the same u, and 2 for the
// next controllable set.
template <int Capacity>
struct ConstraintSet {
    Constraint c[Capacity];
    int n = 0;
    void add(double alpha, double beta, double gamma) { c[n++] = {alpha, beta, gamma}; }
    /// The constraints of the interval's end point, x_end = x + 2 delta u, in terms of (u, x).
    template <int Other>
    void add_end(const ConstraintSet<Other>& end, double delta) {
        for (int k = 0; k < end.n; ++k) add(end.c[k].alpha + 2.0 * delta * end.c[k].beta, end.c[k].beta, end.c[k].gamma);
    }
    template <int Other>
    void add_all(const ConstraintSet<Other>& other) {
        for (int k = 0; k < other.n; ++k) c[n++] = other.c[k];
    }
};
using PointLimits = ConstraintSet<10>;       // one grid point
using PointConstraints = ConstraintSet<24>;  // one interval: both ends and the next controllable set

// The constraints of grid point `p` at scale `scale` of the limits; `sd_hint` > 0 linearises viscous
// friction F_v |q'| sd <= F_v |q'| (x / (2 sd_hint) + sd_hint / 2) (the tangent of sqrt at the hint: an
// over-estimate, so the result stays feasible).
PointLimits constraints_at(const RobotModel& model, const JointPathPoint& p, double scale, double sd_hint) {
    const RobotParameters& lim = model.parameters();
    PointLimits pc;
    if (lim.max_torque) {
        const Mat2 m = mass_matrix(model, p.q);
        const Vec2 a = m * p.dq;
        const Vec2 b = m * p.ddq + coriolis_vector(model, p.q, p.dq);
        Vec2 c = gravity_torque(model, p.q);
        const Friction& f = model.friction();
        for (int j = 0; j < 2; ++j) {
            const double dir = p.dq[j] > 0.0 ? 1.0 : (p.dq[j] < 0.0 ? -1.0 : 0.0);
            const double coulomb = f.coulomb[j] * dir;  // |tanh| <= 1: the full value bounds it
            double viscous_x = 0.0, viscous_0 = 0.0;    // viscous torque <= viscous_x x + viscous_0 (towards dir)
            if (f.viscous[j] != 0.0 && dir != 0.0) {
                const double hint = std::max(sd_hint, 1e-6);
                viscous_x = f.viscous[j] * std::abs(p.dq[j]) / (2.0 * hint);
                viscous_0 = f.viscous[j] * std::abs(p.dq[j]) * hint / 2.0;
            }
            const double tmax = (*lim.max_torque)[j] * scale;
            // Friction acts along dir with magnitude in [0, |coulomb| + viscous bound]; each side of the
            // torque limit takes its worst case.
            if (dir >= 0.0) {
                pc.add(a[j], b[j] + viscous_x, tmax - c[j] - coulomb - viscous_0);
                pc.add(-a[j], -b[j], tmax + c[j]);
            } else {
                pc.add(a[j], b[j], tmax - c[j]);
                pc.add(-a[j], -b[j] + viscous_x, tmax + c[j] + coulomb - viscous_0);
            }
        }
    }
    if (lim.max_acceleration)
        for (int j = 0; j < 2; ++j) {
            const double amax = (*lim.max_acceleration)[j] * scale;
            pc.add(p.dq[j], p.ddq[j], amax);
            pc.add(-p.dq[j], -p.ddq[j], amax);
        }
    double x_max = kInf;
    if (lim.max_velocity)
        for (int j = 0; j < 2; ++j)
            if (p.dq[j] != 0.0) x_max = std::min(x_max, std::pow((*lim.max_velocity)[j] * scale / std::abs(p.dq[j]), 2));
    if (std::isfinite(x_max)) pc.add(0.0, 1.0, x_max);
    pc.add(0.0, -1.0, 0.0);  // x >= 0
    return pc;
}

// The interval of x for which some u satisfies every constraint: each constraint bounds u from
// above (alpha > 0) or below (alpha < 0) by a line in x; a pair of them bounds x.
struct Interval {
    double lo, hi;
    bool empty() const { return !(lo <= hi); }
};

template <int Capacity>
Interval feasible_x(const ConstraintSet<Capacity>& pc) {
    Interval x{0.0, kInf};
    // Bounds on u as lines p + r x: lower bounds from alpha < 0, upper bounds from alpha > 0.
    double lo_p[Capacity], lo_r[Capacity], hi_p[Capacity], hi_r[Capacity];
    int n_lo = 0, n_hi = 0;
    for (int k = 0; k < pc.n; ++k) {
        const Constraint& a = pc.c[k];
        if (a.alpha < 0.0) {
            lo_p[n_lo] = a.gamma / a.alpha;
            lo_r[n_lo++] = -a.beta / a.alpha;
        } else if (a.alpha > 0.0) {
            hi_p[n_hi] = a.gamma / a.alpha;
            hi_r[n_hi++] = -a.beta / a.alpha;
        } else if (a.beta > 0.0) {
            x.hi = std::min(x.hi, a.gamma / a.beta);
        } else if (a.beta < 0.0) {
            x.lo = std::max(x.lo, a.gamma / a.beta);
        } else if (a.gamma < 0.0) {
            return {1.0, 0.0};
        }
    }
    // Each pair: p_lo + r_lo x <= p_hi + r_hi x  <=>  (r_lo - r_hi) x <= p_hi - p_lo.
    for (int k = 0; k < n_lo; ++k)
        for (int l = 0; l < n_hi; ++l) {
            const double slope = lo_r[k] - hi_r[l], rhs = hi_p[l] - lo_p[k];
            if (slope > 0.0) x.hi = std::min(x.hi, rhs / slope);
            else if (slope < 0.0) x.lo = std::max(x.lo, rhs / slope);
            else if (rhs < 0.0) return {1.0, 0.0};
        }
    return x;
}

// The admissible u at a given x: [max of lower bounds, min of upper bounds].
template <int Capacity>
Interval feasible_u(const ConstraintSet<Capacity>& pc, double x) {
    Interval u{-kInf, kInf};
    for (int k = 0; k < pc.n; ++k) {
        const Constraint& a = pc.c[k];
        const double bound = (a.gamma - a.beta * x);
        if (a.alpha > 0.0) u.hi = std::min(u.hi, bound / a.alpha);
        else if (a.alpha < 0.0) u.lo = std::max(u.lo, bound / a.alpha);
    }
    return u;
}

// The limit a motion sample uses most: the largest |value| / limit over torque, velocity and
// acceleration (in that order on ties), and which.
struct LimitUse {
    double ratio = -1.0;
    BindingLimit limit;
};

// The largest |value| / limit over the scanned motion, for torque, velocity and acceleration: each
// ratio is scanned on its own (a maximum of several would have kinks the scan cannot bracket).
double largest_limit_ratio(const RobotModel& model, const ContinuousScan& scan) {
    const RobotParameters& p = model.parameters();
    double worst = 0.0;
    auto consider = [&](const std::optional<Vec2>& limit, Vec2 MotionState::*value) {
        if (!limit) return;
        for (int j = 0; j < 2; ++j) {
            const double l = (*limit)[j];
            const Extremum e = scan.maximum([&](const MotionState& m) { return std::abs((m.*value)[j]) / l; });
            if (e.found()) worst = std::max(worst, e.value);
        }
    };
    consider(p.max_torque, &MotionState::tau);
    consider(p.max_velocity, &MotionState::qd);
    consider(p.max_acceleration, &MotionState::qdd);
    return worst;
}

LimitUse most_used_limit(const RobotModel& model, const Vec2& q, const Vec2& qd, const Vec2& qdd) {
    const RobotParameters& p = model.parameters();
    LimitUse use;
    auto consider = [&](const std::optional<Vec2>& limit, const Vec2& value, LimitKind kind) {
        if (!limit) return;
        for (int j = 0; j < 2; ++j) {
            const double r = std::abs(value[j]) / (*limit)[j];
            if (r > use.ratio) use = {r, {kind, j}};
        }
    };
    if (p.max_torque) consider(p.max_torque, inverse_dynamics(model, q, qd, qdd), LimitKind::torque);
    consider(p.max_velocity, qd, LimitKind::velocity);
    consider(p.max_acceleration, qdd, LimitKind::acceleration);
    return use;
}

}  // namespace

TimeOptimalProfile::TimeOptimalProfile(const RobotModel& model, const JointPath& path, double length,
                                       const TimeOptimalOptions& options) {
    const RobotParameters& p = model.parameters();
    if (!p.max_torque && !p.max_velocity && !p.max_acceleration)
        throw std::invalid_argument("a time-optimal profile needs robot.max_torque, max_velocity or max_acceleration");
    if (!(length > 0.0) || options.grid < 2) throw std::invalid_argument("a time-optimal profile needs a path and a grid");
    s_.resize(static_cast<size_t>(options.grid) + 1);
    for (size_t i = 0; i < s_.size(); ++i) s_[i] = length * static_cast<double>(i) / options.grid;
    s_.back() = length;
    // Move the nearest inner grid point onto each breakpoint.
    breaks_.assign(s_.size(), false);
    for (double b : options.breakpoints) {
        if (!(b > 0.0 && b < length)) continue;
        const size_t i = std::clamp<size_t>(static_cast<size_t>(std::lround(b / length * options.grid)), 1, s_.size() - 2);
        s_[i] = b;
        breaks_[i] = true;
    }
    // Viscous friction is linearised around the previous solution's speed: a few passes.
    const bool viscous = !p.friction.viscous.isZero(0.0) && p.max_torque;
    std::vector<double> hint(s_.size(), 0.0);
    double scale = 1.0;
    for (int pass = 0; pass < 8; ++pass) {
        solve(model, path, options, scale, hint);
        // The limits hold at the grid points; check them in between, over continuous time, and tighten
        // them when the profile overshoots there.
        const ContinuousScan scan(
            [&](double t) {
                const ScalarState st = at(t);
                const JointPathPoint jp = path(st.s);
                MotionState m;
                m.t = t;
                m.q = jp.q;
                m.qd = jp.dq * st.sd;
                m.qdd = jp.dq * st.sdd + jp.ddq * (st.sd * st.sd);
                m.tau = inverse_dynamics(model, m.q, m.qd, m.qdd);
                return m;
            },
            t_, ScanOptions{2, ScanOptions{}.max_joint_step, ScanOptions{}.max_points});
        const double worst = largest_limit_ratio(model, scan);
        const bool hint_settled = !viscous || pass >= 2;
        if (worst <= 1.0 + 1e-7 && hint_settled) break;
        if (worst > 1.0 + 1e-7) scale *= std::max(0.5, 1.0 - 1.5 * (worst - 1.0) - 1e-9);
        for (size_t i = 0; i < s_.size(); ++i) hint[i] = std::sqrt(x_[i]);
    }
    scale_ = scale;
}

void TimeOptimalProfile::solve(const RobotModel& model, const JointPath& path, const TimeOptimalOptions& options,
                               double scale, const std::vector<double>& hint) {
    const RobotParameters& rp = model.parameters();
    const size_t n = s_.size();
    std::vector<JointPathPoint> points(n);
    std::vector<PointLimits> base(n);  // the limits at each point (right-hand limits at a breakpoint)
    std::vector<std::pair<size_t, PointLimits>> left;  // the left-hand limits at breakpoints
    std::vector<Interval> own(n);
    for (size_t i = 0; i < n; ++i) {
        points[i] = path(s_[i]);
        base[i] = constraints_at(model, points[i], scale, hint[i]);
        if (breaks_[i])
            left.emplace_back(i, constraints_at(model, path(s_[i] - 1e-9 * std::max(1.0, std::abs(s_[i]))), scale, hint[i]));
        own[i] = feasible_x(base[i]);
    }
    auto limits_left_of = [&](size_t i) -> const PointLimits& {
        if (breaks_[i])
            for (const auto& [at, limits] : left)
                if (at == i) return limits;
        return base[i];
    };
    // Backward pass: controllable sets K_i.
    std::vector<Interval> k(n);
    const double x_end = options.v1 * options.v1, x_start = options.v0 * options.v0;
    k[n - 1] = {x_end, x_end};
    if (own[n - 1].empty() || x_end > own[n - 1].hi * (1 + 1e-12) || x_end < own[n - 1].lo)
        throw TaskFailure("time-optimal profile: the end speed violates the limits at the end of the path [" + format_significant(own[n - 1].lo) + ", " + format_significant(own[n - 1].hi) + "]");
    // Each interval holds the limits at both of its ends with its one u (first-order interpolation in
    // the paper's terms), so that between grid points they are exceeded by O(delta^2) only.
    auto interval_constraints = [&](size_t i) {
        PointConstraints pc;
        pc.add_all(base[i]);
        pc.add_end(limits_left_of(i + 1), s_[i + 1] - s_[i]);
        return pc;
    };
    for (size_t i = n - 1; i-- > 0;) {
        PointConstraints pc = interval_constraints(i);
        const double delta = s_[i + 1] - s_[i];
        pc.add(2.0 * delta, 1.0, k[i + 1].hi);     // x + 2 delta u <= K_{i+1}.hi
        pc.add(-2.0 * delta, -1.0, -k[i + 1].lo);  // x + 2 delta u >= K_{i+1}.lo
        k[i] = feasible_x(pc);
        if (k[i].empty())
            throw TaskFailure("time-optimal profile: no motion satisfies the limits at s = " + format_significant(s_[i]) +
                              " (are the torque limits too low to hold the arm?)");
    }
    if (x_start > k[0].hi * (1 + 1e-9) || x_start < k[0].lo * (1 - 1e-9))
        throw TaskFailure("time-optimal profile: the start speed cannot be brought to the end within the limits");
    // Forward pass: the largest admissible u that keeps x_{i+1} controllable.
    x_.assign(n, 0.0);
    u_.assign(n, 0.0);
    t_.assign(n, 0.0);
    x_[0] = std::clamp(x_start, k[0].lo, k[0].hi);
    for (size_t i = 0; i + 1 < n; ++i) {
        PointConstraints pc = interval_constraints(i);
        const double delta = s_[i + 1] - s_[i];
        pc.add(2.0 * delta, 1.0, k[i + 1].hi);
        pc.add(-2.0 * delta, -1.0, -k[i + 1].lo);
        // x_i lies in K_i, so some u is admissible; on the boundary of K_i rounding can leave the interval
        // empty by a hair, and the midpoint of the two crossing bounds is then the admissible u.
        const Interval u = feasible_u(pc, x_[i]);
        const double ui = u.empty() ? 0.5 * (u.lo + u.hi) : u.hi;
        x_[i + 1] = std::clamp(x_[i] + 2.0 * delta * ui, k[i + 1].lo, k[i + 1].hi);
        x_[i + 1] = std::max(x_[i + 1], 0.0);
        u_[i] = (x_[i + 1] - x_[i]) / (2.0 * delta);  // consistent with the clamped x
        const double v_sum = std::sqrt(x_[i]) + std::sqrt(x_[i + 1]);
        // The path speed is 0 at both ends of an interval only where the limits allow no motion at all
        // (e.g. a velocity limit so small that its square underflows): the arm would never get there.
        if (!(v_sum > 0.0) || !std::isfinite(2.0 * delta / v_sum))
            throw TaskFailure("time-optimal profile: the limits allow no motion along the path at s = " +
                              format_significant(s_[i]) + " (the largest path speed there is 0); check robot.max_velocity, "
                              "max_acceleration and max_torque");
        t_[i + 1] = t_[i] + 2.0 * delta / v_sum;
    }
    u_[n - 1] = u_[n - 2];

    // The phase plane and the limit closest to binding at each point.
    phase_.assign(n, PhasePoint{});
    for (size_t i = 0; i < n; ++i) {
        const JointPathPoint& jp = points[i];
        PhasePoint& ph = phase_[i];
        ph.s = s_[i];
        ph.sd = std::sqrt(x_[i]);
        ph.sd_velocity = kInf;
        if (rp.max_velocity)
            for (int j = 0; j < 2; ++j)
                if (jp.dq[j] != 0.0) ph.sd_velocity = std::min(ph.sd_velocity, (*rp.max_velocity)[j] * scale / std::abs(jp.dq[j]));
        ph.sd_dynamic = std::sqrt(std::max(own[i].hi, 0.0));
        ph.sd_controllable = std::sqrt(std::max(k[i].hi, 0.0));
        ph.binding = most_used_limit(model, jp.q, jp.dq * ph.sd, jp.dq * u_[i] + jp.ddq * x_[i]).limit;
    }
}

ScalarState TimeOptimalProfile::at(double t) const {
    if (t <= 0.0) return {0.0, std::sqrt(x_.front()), u_.front()};
    if (t >= t_.back()) return {s_.back(), std::sqrt(x_.back()), u_[u_.size() - 2]};
    const size_t i = static_cast<size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin()) - 1;
    const double tau = t - t_[i], v = std::sqrt(x_[i]), a = u_[i];
    return {std::min(s_[i] + v * tau + 0.5 * a * tau * tau, s_[i + 1]), v + a * tau, a};
}

}  // namespace scarasim
