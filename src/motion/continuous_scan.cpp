#include "scarasim/motion/continuous_scan.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace scarasim {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kMaxRefinementRounds = 60;  // halvings of one grid interval at most
constexpr int kBisections = 60;

// Grid values: NaN (not defined there) counts as -inf for maxima.
double value_of(const Quantity& f, const MotionState& s) {
    const double v = f(s);
    return std::isnan(v) ? -kInf : v;
}

bool needs_split(const MotionState& a, const MotionState& b, double max_step) {
    if (a.solvable != b.solvable) return true;
    return (b.q - a.q).cwiseAbs().maxCoeff() > max_step || !std::isfinite((b.q - a.q).squaredNorm());
}

}  // namespace

ContinuousScan::ContinuousScan(MotionAt motion, std::vector<double> breakpoints, const ScanOptions& options)
    : motion_(std::move(motion)) {
    if (breakpoints.empty()) breakpoints.push_back(0.0);
    if (breakpoints.size() == 1) breakpoints.push_back(breakpoints.front());
    const double span = breakpoints.back() - breakpoints.front();
    auto base_intervals = [&](double a, double b) -> long {
        if (!(b > a)) return 1;
        return std::max<long>(2, static_cast<long>(std::ceil(options.min_intervals * (b - a) / span)));
    };
    long estimate = 0;
    for (size_t i = 0; i + 1 < breakpoints.size(); ++i) estimate += base_intervals(breakpoints[i], breakpoints[i + 1]) + 1;
    states_.reserve(static_cast<size_t>(std::min(estimate, options.max_points)) + 16);
    long budget = options.max_points;
    std::vector<MotionState> finer;
    for (size_t i = 0; i + 1 < breakpoints.size(); ++i) {
        const double a = breakpoints[i], b = breakpoints[i + 1];
        if (b < a) continue;
        const long n0 = base_intervals(a, b);
        const size_t begin = states_.size();
        for (long k = 0; k <= n0; ++k) {
            const double t = k == n0 ? b : a + (b - a) * static_cast<double>(k) / static_cast<double>(n0);
            // The state at a breakpoint is the same for the piece that ends there and the one that starts.
            if (k == 0 && begin > 0 && states_.back().t == t) states_.push_back(states_.back());
            else states_.push_back(motion_(t));
        }
        budget -= n0 + 1;
        // Halve every interval in which a joint moves too far (or the tip leaves the reach), round by round.
        for (int round = 0; round < kMaxRefinementRounds && budget > 0; ++round) {
            bool any = false;
            for (size_t k = begin; k + 1 < states_.size() && !any; ++k)
                any = needs_split(states_[k], states_[k + 1], options.max_joint_step);
            if (!any) break;
            finer.clear();
            bool split = false;
            for (size_t k = begin; k + 1 < states_.size(); ++k) {
                finer.push_back(states_[k]);
                const double t0 = states_[k].t, t1 = states_[k + 1].t, mid = 0.5 * (t0 + t1);
                if (budget > 0 && mid > t0 && mid < t1 && needs_split(states_[k], states_[k + 1], options.max_joint_step)) {
                    finer.push_back(motion_(mid));
                    --budget;
                    split = true;
                }
            }
            finer.push_back(states_.back());
            states_.resize(begin);
            states_.insert(states_.end(), finer.begin(), finer.end());
            if (!split) break;
        }
        pieces_.push_back({begin, states_.size()});
    }
}

// Brent's method for the maximum of f on [a, b] (golden sections with parabolic steps), from the
// best point known so far.
double ContinuousScan::refine_maximum(const Quantity& f, double a, double b, double start, double& t_best) const {
    auto g = [&](double t) { return -value_of(f, motion_(t)); };  // minimise -f
    constexpr double golden = 0.3819660112501051;
    double x = std::clamp(start, a, b), w = x, v = x;
    double fx = g(x), fw = fx, fv = fx;
    double d = 0.0, e = 0.0;
    // A maximum is flat: locating it to 1e-7 of the bracket gives its value to ~1e-14 of the variation.
    const double tol = 1e-7 * (b - a) + 1e-15 * std::abs(x);
    for (int iteration = 0; iteration < 80; ++iteration) {
        const double m = 0.5 * (a + b), tol1 = tol, tol2 = 2.0 * tol1;
        if (std::abs(x - m) <= tol2 - 0.5 * (b - a)) break;
        bool golden_step = true;
        if (std::abs(e) > tol1 && std::isfinite(fx) && std::isfinite(fw) && std::isfinite(fv)) {
            double r = (x - w) * (fx - fv), q = (x - v) * (fx - fw), p = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if (q > 0.0) p = -p;
            q = std::abs(q);
            const double e_old = e;
            e = d;
            if (std::abs(p) < std::abs(0.5 * q * e_old) && p > q * (a - x) && p < q * (b - x)) {
                d = p / q;
                const double u = x + d;
                if (u - a < tol2 || b - u < tol2) d = x < m ? tol1 : -tol1;
                golden_step = false;
            }
        }
        if (golden_step) {
            e = (x < m ? b : a) - x;
            d = golden * e;
        }
        const double u = std::abs(d) >= tol1 ? x + d : x + (d > 0.0 ? tol1 : -tol1);
        const double fu = g(u);
        if (fu <= fx) {
            (u < x ? b : a) = x;
            v = w, fv = fw;
            w = x, fw = fx;
            x = u, fx = fu;
        } else {
            (u < x ? a : b) = u;
            if (fu <= fw || w == x) {
                v = w, fv = fw;
                w = u, fw = fu;
            } else if (fu <= fv || v == x || v == w) {
                v = u, fv = fu;
            }
        }
    }
    t_best = x;
    return -fx;
}

// The local maxima of the grid values inside a piece that may hide a higher value between grid points:
// for each, the bracket to search. A parabola through the point and its neighbours tells how much higher
// the function rises there; where that is below `resolution` of its value the grid value stands (the
// grid is fine: no joint moves more than max_joint_step between points), and where the parabola's
// vertex lies beyond the end of the piece the maximum is the end point itself.
void ContinuousScan::candidates(const std::vector<double>& values, double above,
                                std::vector<std::pair<size_t, size_t>>& brackets) const {
    constexpr double resolution = 1e-9;
    for (const Piece& p : pieces_) {
        for (size_t k = p.begin; k < p.end; ++k) {
            const double vk = values[k];
            if (vk == -kInf) continue;
            const bool first = k == p.begin, last = k + 1 == p.end;
            const double left = first ? -kInf : values[k - 1], right = last ? -kInf : values[k + 1];
            if (vk < left || vk < right) continue;  // not a local maximum of the grid
            // Three points around k (at an end of the piece: the end and the two before or after it).
            size_t i0 = first ? k : k - 1, i2 = last ? k : k + 1;
            if (first && !last && k + 2 < p.end) i2 = k + 2;
            if (last && !first && k >= p.begin + 2) i0 = k - 2;
            const size_t i1 = first ? k + 1 : last ? k - 1 : k;
            double rise = kInf;  // how much higher the parabola goes than vk
            bool inside = true;  // its vertex lies within [t_i0, t_i2]
            if (i0 != i2 && i1 != i0 && i1 != i2 && values[i0] > -kInf && values[i1] > -kInf && values[i2] > -kInf) {
                const double x0 = states_[i0].t, x1 = states_[i1].t, x2 = states_[i2].t;
                const double y0 = values[i0], y1 = values[i1], y2 = values[i2];
                const double d01 = (y1 - y0) / (x1 - x0), d12 = (y2 - y1) / (x2 - x1);
                const double curvature = (d12 - d01) / (x2 - x0);  // half the second derivative
                if (curvature < 0.0) {
                    const double vertex = 0.5 * (x0 + x1) - d01 / (2.0 * curvature);
                    const double peak = y1 + d01 * (vertex - x1) + curvature * (vertex - x0) * (vertex - x1);
                    inside = vertex >= x0 && vertex <= x2;
                    rise = std::max(0.0, peak - vk);
                } else {
                    rise = 0.0;  // convex or straight through three points: the largest is one of them
                    inside = false;
                }
                if ((first || last) && !inside) continue;  // the maximum is the end point of the piece
                if (rise <= resolution * std::max(std::abs(vk), std::abs(y0 - y2))) continue;
            }
            if (vk + (std::isfinite(rise) ? 2.0 * rise : std::abs(vk) + 1.0) < above) continue;
            const size_t a = first ? k : k - 1, b = last ? k : k + 1;
            if (states_[b].t > states_[a].t) brackets.emplace_back(a, b);
        }
    }
}

Extremum ContinuousScan::maximum(const Quantity& f) const {
    Extremum best;
    std::vector<double> values(states_.size());
    for (size_t i = 0; i < states_.size(); ++i) {
        values[i] = value_of(f, states_[i]);
        if (values[i] > best.value) best = {values[i], states_[i].t};
    }
    if (!best.found()) return best;
    std::vector<std::pair<size_t, size_t>> brackets;
    candidates(values, best.value, brackets);
    for (const auto& [a, b] : brackets) {
        size_t k = a;
        for (size_t i = a; i <= b; ++i)
            if (values[i] > values[k]) k = i;
        double t = states_[k].t;
        const double v = refine_maximum(f, states_[a].t, states_[b].t, t, t);
        if (v > best.value) best = {v, t};
    }
    return best;
}

Extremum ContinuousScan::minimum(const Quantity& f) const {
    Extremum e = maximum([&](const MotionState& s) { return -f(s); });
    e.value = -e.value;
    return e;
}

// The time between `below` (f <= level) and `over` (f > level) where f crosses the level.
double ContinuousScan::crossing(const Quantity& f, double level, double below, double over) const {
    for (int i = 0; i < kBisections; ++i) {
        const double mid = 0.5 * (below + over);
        if (mid == below || mid == over) break;
        (value_of(f, motion_(mid)) > level ? over : below) = mid;
    }
    return over;
}

std::optional<Excursion> ContinuousScan::above(const Quantity& f, double level) const {
    // Every time known to be over the level: grid points, and refined maxima between them.
    std::vector<Extremum> over;
    std::vector<double> values(states_.size());
    for (size_t i = 0; i < states_.size(); ++i) {
        values[i] = value_of(f, states_[i]);
        if (values[i] > level) over.push_back({values[i], states_[i].t});
    }
    std::vector<std::pair<size_t, size_t>> brackets;
    candidates(values, level, brackets);
    for (const auto& [a, b] : brackets) {
        size_t k = a;
        for (size_t i = a; i <= b; ++i)
            if (values[i] > values[k]) k = i;
        if (values[k] > level) continue;  // already known to be over
        double t = states_[k].t;
        const double v = refine_maximum(f, states_[a].t, states_[b].t, t, t);
        if (v > level) over.push_back({v, t});
    }
    if (over.empty()) return std::nullopt;
    Excursion e;
    e.worst = *std::max_element(over.begin(), over.end(), [](const Extremum& x, const Extremum& y) { return x.value < y.value; });
    const auto earliest = std::min_element(over.begin(), over.end(), [](const Extremum& x, const Extremum& y) { return x.t < y.t; });
    const auto latest = std::max_element(over.begin(), over.end(), [](const Extremum& x, const Extremum& y) { return x.t < y.t; });
    // Bisect from the nearest grid time on the other side of the level.
    e.first = earliest->t;
    for (size_t i = states_.size(); i-- > 0;)
        if (states_[i].t < earliest->t && values[i] <= level) {
            e.first = crossing(f, level, states_[i].t, earliest->t);
            break;
        }
    e.last = latest->t;
    for (size_t i = 0; i < states_.size(); ++i)
        if (states_[i].t > latest->t && values[i] <= level) {
            e.last = crossing(f, level, states_[i].t, latest->t);
            break;
        }
    return e;
}

double ContinuousScan::integral(const Quantity& f) const {
    // Simpson's rule for uneven spacing on pairs of grid intervals (exact for quadratics); an odd last
    // interval by the parabola through the last three points. Where f is NaN it counts as 0.
    auto value = [&](size_t i) {
        const double v = f(states_[i]);
        return std::isnan(v) ? 0.0 : v;
    };
    double sum = 0.0;
    for (const Piece& p : pieces_) {
        const size_t n = p.end - p.begin;  // points
        if (n < 2) continue;
        if (n == 2) {
            sum += 0.5 * (states_[p.begin + 1].t - states_[p.begin].t) * (value(p.begin) + value(p.begin + 1));
            continue;
        }
        // The integral over [x0, x2] (or only over [x1, x2] when `last_only`) of the parabola through three points.
        auto parabola = [&](size_t i, bool last_only) {
            const double x0 = states_[i].t, x1 = states_[i + 1].t, x2 = states_[i + 2].t;
            const double y0 = value(i), y1 = value(i + 1), y2 = value(i + 2);
            const double h0 = x1 - x0, h1 = x2 - x1;
            if (!(h0 > 0.0) || !(h1 > 0.0)) return 0.5 * (h0 * (y0 + y1) * !last_only + h1 * (y1 + y2));
            if (!last_only)
                return (h0 + h1) / 6.0 * ((2.0 - h1 / h0) * y0 + (h0 + h1) * (h0 + h1) / (h0 * h1) * y1 + (2.0 - h0 / h1) * y2);
            // Over the second interval alone: integrate the Lagrange form from x1 to x2.
            return h1 / 6.0 * (-h1 * h1 / (h0 * (h0 + h1)) * y0 + (3.0 + h1 / h0) * y1 +
                               (3.0 * h0 + 2.0 * h1) / (h0 + h1) * y2);
        };
        size_t i = p.begin;
        for (; i + 2 < p.end; i += 2) sum += parabola(i, false);
        if (i + 1 < p.end) sum += parabola(i - 1, true);
    }
    return sum;
}

}  // namespace scarasim
