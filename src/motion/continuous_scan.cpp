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
    const double step = (b.q - a.q).cwiseAbs().maxCoeff();
    return std::isfinite(step) && step > max_step;  // a non-finite state cannot be resolved by halving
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
            // The ends one ulp inside: the motion's own formulas decide which side a breakpoint itself
            // belongs to, and each piece needs its own one-sided value there.
            const double t = k == 0 ? std::nextafter(a, b) : k == n0 ? std::nextafter(b, a)
                                    : a + (b - a) * static_cast<double>(k) / static_cast<double>(n0);
            states_.push_back(motion_(b > a ? t : a));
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

std::vector<Excursion> ContinuousScan::above(const Quantity& f, double level) const {
    std::vector<double> values(states_.size());
    for (size_t i = 0; i < states_.size(); ++i) values[i] = value_of(f, states_[i]);
    // What lies over the level between grid points that are not: refined maxima of their brackets.
    std::vector<std::pair<size_t, Extremum>> hidden;  // (grid index after which it lies, the point)
    std::vector<std::pair<size_t, size_t>> brackets;
    candidates(values, level, brackets);
    for (const auto& [a, b] : brackets) {
        size_t k = a;
        for (size_t i = a; i <= b; ++i)
            if (values[i] > values[k]) k = i;
        if (values[k] > level) continue;  // the grid sees it already
        double t = states_[k].t;
        const double v = refine_maximum(f, states_[a].t, states_[b].t, t, t);
        if (v > level) hidden.push_back({t < states_[k].t ? k - 1 : k, {v, t}});
    }
    std::sort(hidden.begin(), hidden.end(), [](const auto& x, const auto& y) { return x.second.t < y.second.t; });
    // Walk the grid in time order: an excursion runs over consecutive points over the level and ends at
    // the first point that is not (a refined point between two that are not is one of its own).
    std::vector<Excursion> out;
    std::optional<size_t> open_from;  // first grid index of the open excursion
    Extremum worst;
    double first = 0.0;
    size_t h = 0;
    auto close = [&](size_t below_after) {  // the excursion ends before grid point below_after
        Excursion e;
        e.first = first;
        e.worst = worst;
        const size_t last_over = below_after - 1;
        e.last = below_after < states_.size() ? crossing(f, level, states_[below_after].t, states_[last_over].t)
                                              : states_[last_over].t;
        out.push_back(e);
        open_from.reset();
    };
    for (size_t i = 0; i < states_.size(); ++i) {
        const bool over = values[i] > level;
        if (over && !open_from) {
            open_from = i;
            first = i > 0 && values[i - 1] <= level ? crossing(f, level, states_[i - 1].t, states_[i].t) : states_[i].t;
            worst = {};
        }
        if (over && values[i] > worst.value) worst = {values[i], states_[i].t};
        if (!over && open_from) close(i);
        while (h < hidden.size() && hidden[h].first == i) {  // a point over the level just after grid point i
            const Extremum& p = hidden[h++].second;
            if (open_from) {
                if (p.value > worst.value) worst = p;
                continue;
            }
            Excursion e;
            e.worst = p;
            e.first = crossing(f, level, states_[i].t, p.t);
            e.last = i + 1 < states_.size() ? crossing(f, level, states_[i + 1].t, p.t) : p.t;
            out.push_back(e);
        }
    }
    if (open_from) close(states_.size());
    // The worst of each excursion, refined between the grid points around it.
    for (Excursion& e : out) {
        size_t k = 0;
        while (k + 1 < states_.size() && states_[k].t < e.worst.t) ++k;
        if (states_[k].t != e.worst.t) continue;  // a refined point already
        const size_t a = k > 0 ? k - 1 : k, b = k + 1 < states_.size() ? k + 1 : k;
        if (!(states_[b].t > states_[a].t)) continue;
        double t = e.worst.t;
        const double v = refine_maximum(f, states_[a].t, states_[b].t, t, t);
        if (v > e.worst.value) e.worst = {v, t};
    }
    std::sort(out.begin(), out.end(), [](const Excursion& x, const Excursion& y) { return x.first < y.first; });
    return out;
}

void ContinuousScan::add_crossings(const std::vector<Quantity>& crossings) {
    if (crossings.empty()) return;
    std::vector<MotionState> states;
    std::vector<Piece> pieces;
    std::vector<double> at;
    states.reserve(states_.size() + 16);
    for (const Piece& piece : pieces_) {
        const size_t begin = states.size();
        for (size_t k = piece.begin; k < piece.end; ++k) {
            states.push_back(states_[k]);
            if (k + 1 == piece.end) break;
            at.clear();
            for (const Quantity& g : crossings) {
                const double a = g(states_[k]), b = g(states_[k + 1]);
                if (!std::isfinite(a) || !std::isfinite(b) || (a > 0.0) == (b > 0.0)) continue;
                double lo = states_[k].t, hi = states_[k + 1].t;  // g(lo) on a's side
                for (int i = 0; i < kBisections; ++i) {
                    const double mid = 0.5 * (lo + hi);
                    if (mid == lo || mid == hi) break;
                    const double v = g(motion_(mid));
                    if (!std::isfinite(v)) break;
                    ((v > 0.0) == (a > 0.0) ? lo : hi) = mid;
                }
                if (lo > states_[k].t) at.push_back(lo);
                if (hi < states_[k + 1].t) at.push_back(hi);  // both sides of the corner
            }
            std::sort(at.begin(), at.end());
            at.erase(std::unique(at.begin(), at.end()), at.end());
            for (double t : at) states.push_back(motion_(t));
        }
        pieces.push_back({begin, states.size()});
    }
    states_.swap(states);
    pieces_.swap(pieces);
    gauss_.clear();
}

void ContinuousScan::gauss_points() const {
    if (!gauss_.empty()) return;
    const double node = std::sqrt(0.6);
    for (const Piece& p : pieces_)
        for (size_t k = p.begin; k + 1 < p.end; ++k) {
            const double a = states_[k].t, b = states_[k + 1].t, mid = 0.5 * (a + b), half = 0.5 * (b - a);
            for (double x : {-node, 0.0, node}) gauss_.push_back(motion_(mid + half * x));
        }
}

double ContinuousScan::integral(const Quantity& f) const {
    gauss_points();
    const double weights[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
    double sum = 0.0;
    size_t g = 0;
    for (const Piece& p : pieces_)
        for (size_t k = p.begin; k + 1 < p.end; ++k) {
            const double half = 0.5 * (states_[k + 1].t - states_[k].t);
            for (int i = 0; i < 3; ++i, ++g) {
                const double v = f(gauss_[g]);
                if (!std::isnan(v)) sum += weights[i] * half * v;
            }
        }
    return sum;
}

double ContinuousScan::integral_of_magnitude(const Quantity& g) const {
    // Where g changes sign inside a grid interval, |g| has a kink that a Gauss rule across it integrates
    // poorly: split the interval at the zero (by bisection) and integrate each side on its own.
    gauss_points();
    const double node = std::sqrt(0.6);
    const double weights[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
    auto value = [&](const MotionState& s) {
        const double v = g(s);
        return std::isnan(v) ? 0.0 : v;
    };
    auto gauss = [&](double a, double b) {
        const double mid = 0.5 * (a + b), half = 0.5 * (b - a);
        double sum = 0.0;
        for (int i = 0; i < 3; ++i) sum += weights[i] * half * std::abs(value(motion_(mid + half * (i - 1) * node)));
        return sum;
    };
    double sum = 0.0;
    size_t n = 0;
    for (const Piece& p : pieces_)
        for (size_t k = p.begin; k + 1 < p.end; ++k, n += 3) {
            const double a = states_[k].t, b = states_[k + 1].t;
            const double ga = value(states_[k]), gb = value(states_[k + 1]);
            if ((ga > 0.0 && gb < 0.0) || (ga < 0.0 && gb > 0.0)) {
                double lo = a, hi = b;  // g(lo) has the sign of ga
                for (int i = 0; i < kBisections; ++i) {
                    const double mid = 0.5 * (lo + hi);
                    if (mid == lo || mid == hi) break;
                    ((value(motion_(mid)) > 0.0) == (ga > 0.0) ? lo : hi) = mid;
                }
                sum += gauss(a, lo) + gauss(lo, b);
                continue;
            }
            const double half = 0.5 * (b - a);
            for (int i = 0; i < 3; ++i) sum += weights[i] * half * std::abs(value(gauss_[n + static_cast<size_t>(i)]));
        }
    return sum;
}

}  // namespace scarasim
