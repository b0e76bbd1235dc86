#include "scarasim/model/workspace.hpp"

#include <algorithm>
#include <cmath>

// Boost.Geometry 1.74's rescale policy trips GCC's -Wmaybe-uninitialized once inlined here (a false
// positive inside Boost: the factor is set on every path that reads it).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <boost/geometry.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>
#include <boost/geometry/geometries/multi_polygon.hpp>

#include "scarasim/model/kinematics.hpp"

namespace scarasim {

EnvelopeGrid compute_envelope(const RobotModel& model, int n) {
    EnvelopeGrid grid;
    grid.n = n;
    const double r = model.reach() * 1.02;
    grid.step = 2.0 * r / n;
    grid.x0 = grid.y0 = -r + 0.5 * grid.step;
    grid.cells.resize(static_cast<size_t>(n) * static_cast<size_t>(n));
    for (int iy = 0; iy < n; ++iy)
        for (int ix = 0; ix < n; ++ix) {
            const Vec2 p(grid.x0 + ix * grid.step, grid.y0 + iy * grid.step);
            const auto both = inverse_kinematics(model, p);
            grid.cells[static_cast<size_t>(iy * n + ix)] =
                static_cast<unsigned char>((both[0].ok() ? 1 : 0) | (both[1].ok() ? 2 : 0));
        }
    return grid;
}

namespace {

// The q2 range an elbow has: its part of the joint-2 limits within [0, pi] (righty) or [-pi, 0] (lefty),
// as (near, far): near the stretched arm (q2 = 0: the largest radius), far towards the folded one.
struct ElbowRange {
    bool exists;
    double near, far;  ///< [rad]
};
ElbowRange elbow_range(const RobotModel& model, int elbow) {
    const Vec2 lo = model.q_min(), hi = model.q_max();
    if (elbow == 0) {
        const double a = std::max(lo[1], 0.0), b = std::min(hi[1], kPi);
        return {a <= b, a, b};
    }
    const double a = std::min(hi[1], 0.0), b = std::max(lo[1], -kPi);
    return {a >= b, a, b};
}

bool full_turn_q1(const RobotModel& model) { return model.q_max()[0] - model.q_min()[0] >= 2.0 * kPi; }

// |p| of the tip at joint-2 angle q2: |L1 + L2 e^{i q2}| [m].
double radius_at(const RobotModel& model, double q2) {
    return std::hypot(model.l1() + model.l2() * std::cos(q2), model.l2() * std::sin(q2));
}

namespace bg = boost::geometry;
using BgPoint = bg::model::d2::point_xy<double>;
using BgPolygon = bg::model::polygon<BgPoint>;  // clockwise outer rings, closed
using BgRegion = bg::model::multi_polygon<BgPolygon>;

std::vector<Vec2> circle(double r, double max_step, bool counter_clockwise) {
    const int n = std::max(16, static_cast<int>(std::ceil(2.0 * kPi / max_step)));
    std::vector<Vec2> ring;
    for (int k = 0; k <= n; ++k) {
        const double a = (counter_clockwise ? 2.0 : -2.0) * kPi * (k % n) / n;
        ring.emplace_back(r * std::cos(a), r * std::sin(a));
    }
    return ring;
}

BgRegion to_bg(const PlanarRegion& region) {
    BgRegion out;
    for (const PlanarPolygon& p : region) {
        BgPolygon poly;
        for (const Vec2& v : p.outer) poly.outer().emplace_back(v.x(), v.y());
        for (const auto& hole : p.holes) {
            poly.inners().emplace_back();
            for (const Vec2& v : hole) poly.inners().back().emplace_back(v.x(), v.y());
        }
        bg::correct(poly);
        out.push_back(std::move(poly));
    }
    return out;
}

// Boost's rings (outer clockwise) as PlanarRegion's (outer counter-clockwise).
PlanarRegion from_bg(const BgRegion& region) {
    PlanarRegion out;
    auto ring = [](const auto& r) {
        std::vector<Vec2> v;
        for (auto it = r.rbegin(); it != r.rend(); ++it) v.emplace_back(it->x(), it->y());
        return v;
    };
    for (const BgPolygon& p : region) {
        if (bg::area(p) <= 0.0) continue;
        PlanarPolygon q;
        q.outer = ring(p.outer());
        for (const auto& hole : p.inners()) q.holes.push_back(ring(hole));
        out.push_back(std::move(q));
    }
    return out;
}

// One elbow's region (see envelope_regions).
PlanarRegion elbow_region(const RobotModel& model, int elbow, double max_step) {
    const ElbowRange range = elbow_range(model, elbow);
    if (!range.exists || range.near == range.far) return {};
    PlanarPolygon p;
    if (full_turn_q1(model)) {
        p.outer = circle(radius_at(model, range.near), max_step, true);
        const double r_in = radius_at(model, range.far);
        if (r_in > 1e-12 * model.reach()) p.holes.push_back(circle(r_in, max_step, false));
        return {p};
    }
    const double lo = model.q_min()[0], hi = model.q_max()[0];
    // The rectangle's boundary: q2 = near with q1 rising, q1 = max towards q2 = far, q2 = far with
    // q1 falling, q1 = min back to q2 = near.
    auto edge = [&](Vec2 from, Vec2 to) {
        const double span = (to - from).cwiseAbs().maxCoeff();
        const int n = std::max(1, static_cast<int>(std::ceil(span / max_step)));
        for (int k = 0; k < n; ++k) p.outer.push_back(tip_position(model, from + (to - from) * (static_cast<double>(k) / n)));
    };
    edge({lo, range.near}, {hi, range.near});
    edge({hi, range.near}, {hi, range.far});
    edge({hi, range.far}, {lo, range.far});
    edge({lo, range.far}, {lo, range.near});
    p.outer.push_back(p.outer.front());
    BgRegion fixed = to_bg({p});
    return from_bg(fixed);
}

double ring_area(const std::vector<Vec2>& ring) {
    double a = 0.0;
    for (size_t k = 0; k + 1 < ring.size(); ++k) a += ring[k].x() * ring[k + 1].y() - ring[k + 1].x() * ring[k].y();
    return 0.5 * a;
}

}  // namespace

std::vector<EnvelopeCurve> envelope_boundary(const RobotModel& model, int samples) {
    std::vector<EnvelopeCurve> curves;
    const bool full_turn = full_turn_q1(model);
    const double q1_lo = full_turn ? -kPi : model.q_min()[0], q1_hi = full_turn ? kPi : model.q_max()[0];
    for (int elbow = 0; elbow < 2; ++elbow) {
        const ElbowRange range = elbow_range(model, elbow);
        if (!range.exists) continue;
        for (int edge = full_turn ? 2 : 0; edge < 4; ++edge) {
            EnvelopeCurve c{elbow, edge, {}, {}};
            for (int k = 0; k < samples; ++k) {
                const double u = static_cast<double>(k) / (samples - 1);
                Vec2 q;
                // edges 2 and 3: q2 at its bound away from 0 (far) and at the one nearest 0 (near)
                if (edge < 2) q = Vec2(edge == 0 ? q1_lo : q1_hi, range.near + u * (range.far - range.near));
                else q = Vec2(q1_lo + u * (q1_hi - q1_lo), edge == 2 ? range.far : range.near);
                c.q.push_back(q);
                c.points.push_back(tip_position(model, q));
            }
            curves.push_back(std::move(c));
        }
    }
    return curves;
}

ReachRadii reach_radii(const RobotModel& model) {
    ReachRadii r{0.0, 0.0};
    bool any = false;
    for (int elbow = 0; elbow < 2; ++elbow) {
        const ElbowRange range = elbow_range(model, elbow);
        if (!range.exists) continue;
        const double outer = radius_at(model, range.near), inner = radius_at(model, range.far);
        r.outer = any ? std::max(r.outer, outer) : outer;
        r.inner = any ? std::min(r.inner, inner) : inner;
        any = true;
    }
    return r;
}

double region_area(const PlanarRegion& region) {
    double a = 0.0;
    for (const PlanarPolygon& p : region) {
        a += std::abs(ring_area(p.outer));
        for (const auto& hole : p.holes) a -= std::abs(ring_area(hole));
    }
    return a;
}

EnvelopeRegions envelope_regions(const RobotModel& model, double max_step) {
    EnvelopeRegions out;
    out.righty = elbow_region(model, 0, max_step);
    out.lefty = elbow_region(model, 1, max_step);
    BgRegion both;
    bg::intersection(to_bg(out.righty), to_bg(out.lefty), both);
    out.both = from_bg(both);
    return out;
}

PlanarRegion clip_to_annulus(const PlanarRegion& region, double r_inner, double r_outer, double max_step) {
    PlanarPolygon ring;
    ring.outer = circle(r_outer, max_step, true);
    if (r_inner > 0.0) ring.holes.push_back(circle(r_inner, max_step, false));
    BgRegion out;
    bg::intersection(to_bg(region), to_bg({ring}), out);
    return from_bg(out);
}

}  // namespace scarasim
