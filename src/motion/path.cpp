#include "scarasim/motion/path.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "scarasim/core/error.hpp"

namespace scarasim {

namespace {
Vec2 left_normal(const Vec2& v) { return Vec2(-v.y(), v.x()); }
double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// 5-point Gauss–Legendre nodes and weights on [-1, 1].
constexpr double kGaussNodes[5] = {0.0, -0.5384693101056831, 0.5384693101056831, -0.9061798459386640,
                                   0.9061798459386640};
constexpr double kGaussWeights[5] = {0.5688888888888889, 0.4786286704993665, 0.4786286704993665,
                                     0.2369268850561891, 0.2369268850561891};
constexpr int kBezierTableIntervals = 64;
}  // namespace

PathPoint LinePiece::at(double s) const {
    const Vec2 t = (b - a).normalized();
    return {a + s * t, t, Vec2::Zero()};
}

double ArcPiece::length() const { return radius * std::abs(sweep); }

PathPoint ArcPiece::at(double s) const {
    const double k = sweep >= 0.0 ? 1.0 : -1.0;
    const double phi = start_angle + k * s / radius;
    const Vec2 u(std::cos(phi), std::sin(phi));
    return {center + radius * u, k * left_normal(u), -u / radius};
}

BezierPiece::BezierPiece(std::vector<Vec2> control_points) : ctrl_(std::move(control_points)) {
    if (ctrl_.size() != 3 && ctrl_.size() != 4)
        throw std::invalid_argument("a Bezier curve needs 3 (quadratic) or 4 (cubic) control points");
    table_u_.resize(kBezierTableIntervals + 1);
    table_s_.resize(kBezierTableIntervals + 1);
    table_u_[0] = table_s_[0] = 0.0;
    for (int i = 1; i <= kBezierTableIntervals; ++i) {
        table_u_[i] = static_cast<double>(i) / kBezierTableIntervals;
        table_s_[i] = table_s_[i - 1] + length_between(table_u_[i - 1], table_u_[i]);
    }
    length_ = table_s_.back();
}

Vec2 BezierPiece::point(double u) const {
    const double v = 1.0 - u;
    if (ctrl_.size() == 3) return v * v * ctrl_[0] + 2.0 * u * v * ctrl_[1] + u * u * ctrl_[2];
    return v * v * v * ctrl_[0] + 3.0 * u * v * v * ctrl_[1] + 3.0 * u * u * v * ctrl_[2] + u * u * u * ctrl_[3];
}

Vec2 BezierPiece::d1(double u) const {
    const double v = 1.0 - u;
    if (ctrl_.size() == 3) return 2.0 * v * (ctrl_[1] - ctrl_[0]) + 2.0 * u * (ctrl_[2] - ctrl_[1]);
    return 3.0 * v * v * (ctrl_[1] - ctrl_[0]) + 6.0 * u * v * (ctrl_[2] - ctrl_[1]) + 3.0 * u * u * (ctrl_[3] - ctrl_[2]);
}

Vec2 BezierPiece::d2(double u) const {
    if (ctrl_.size() == 3) return 2.0 * (ctrl_[2] - 2.0 * ctrl_[1] + ctrl_[0]);
    return 6.0 * (1.0 - u) * (ctrl_[2] - 2.0 * ctrl_[1] + ctrl_[0]) + 6.0 * u * (ctrl_[3] - 2.0 * ctrl_[2] + ctrl_[1]);
}

double BezierPiece::length_between(double u0, double u1) const {
    const double half = 0.5 * (u1 - u0), mid = 0.5 * (u1 + u0);
    double sum = 0.0;
    for (int k = 0; k < 5; ++k) sum += kGaussWeights[k] * d1(mid + half * kGaussNodes[k]).norm();
    return sum * half;
}

double BezierPiece::parameter_at(double s) const {
    if (s <= 0.0) return 0.0;
    if (s >= length_) return 1.0;
    const auto it = std::upper_bound(table_s_.begin(), table_s_.end(), s);
    const size_t i = static_cast<size_t>(it - table_s_.begin()) - 1;
    double lo = table_u_[i], hi = table_u_[i + 1];
    double u = lo + (hi - lo) * (s - table_s_[i]) / (table_s_[i + 1] - table_s_[i]);
    for (int iteration = 0; iteration < 30; ++iteration) {
        const double f = table_s_[i] + length_between(table_u_[i], u) - s;
        if (std::abs(f) < 1e-15 * std::max(1.0, length_)) break;
        if (f > 0.0) hi = u;
        else lo = u;
        const double speed = d1(u).norm();
        double next = speed > 0.0 ? u - f / speed : 0.5 * (lo + hi);
        if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);  // safeguarded Newton
        u = next;
    }
    return u;
}

PathPoint BezierPiece::at(double s) const {
    const double u = parameter_at(s);
    const Vec2 v = d1(u);
    const double speed = v.norm();
    if (speed == 0.0) return {point(u), Vec2::Zero(), Vec2::Zero()};
    const Vec2 t = v / speed;
    const Vec2 a = d2(u);
    return {point(u), t, (a - t * t.dot(a)) / (speed * speed)};
}

double piece_length(const PathPiece& piece) {
    return std::visit([](const auto& p) { return p.length(); }, piece);
}

Path::Path(std::vector<PathPiece> pieces) {
    for (PathPiece& piece : pieces) {
        const double length = piece_length(piece);
        if (!(length > 0.0)) continue;
        starts_.push_back(total_);
        total_ += length;
        pieces_.push_back(std::move(piece));
    }
    if (pieces_.empty() && !pieces.empty()) {  // all of zero length: keep a point
        pieces_.push_back(pieces.front());
        starts_.push_back(0.0);
    }
}

PathPoint Path::at(double s) const {
    if (pieces_.empty()) return {Vec2::Zero(), Vec2::Zero(), Vec2::Zero()};
    s = std::clamp(s, 0.0, total_);
    size_t i = static_cast<size_t>(std::upper_bound(starts_.begin(), starts_.end(), s) - starts_.begin());
    i = i == 0 ? 0 : i - 1;
    const double local = std::min(s - starts_[i], piece_length(pieces_[i]));
    return std::visit([local](const auto& p) { return p.at(local); }, pieces_[i]);
}

Path Path::line(const Vec2& a, const Vec2& b) { return Path({LinePiece{a, b}}); }

Path Path::arc(const Vec2& center, const Vec2& from, const Vec2& to, bool clockwise) {
    const double r = (from - center).norm(), r_to = (to - center).norm();
    if (!(r > 0.0)) throw std::invalid_argument("the arc's start point is its centre");
    if (std::abs(r_to - r) > 1e-9 * std::max(r, 1.0))
        throw std::invalid_argument("the target is " + format_significant(r_to) + " m from the centre but the start is " +
                                    format_significant(r) + " m: not on one circle");
    const double phi0 = std::atan2(from.y() - center.y(), from.x() - center.x());
    const double phi1 = std::atan2(to.y() - center.y(), to.x() - center.x());
    double sweep = phi1 - phi0;
    const bool full = (to - from).norm() <= 1e-12 * std::max(r, 1.0);
    if (clockwise) {
        while (sweep >= 0.0) sweep -= 2.0 * kPi;
        if (full) sweep = -2.0 * kPi;
    } else {
        while (sweep <= 0.0) sweep += 2.0 * kPi;
        if (full) sweep = 2.0 * kPi;
    }
    return Path({ArcPiece{center, r, phi0, sweep}});
}

Path Path::polyline(const std::vector<Vec2>& points, double radius) {
    if (points.size() < 2) throw std::invalid_argument("a polyline needs at least two points");
    if (!(radius >= 0.0)) throw std::invalid_argument("the corner radius must be >= 0");
    std::vector<PathPiece> pieces;
    Vec2 cursor = points.front();
    double used_on_leg = 0.0;  // length of the current leg taken by the previous fillet [m]
    for (size_t i = 1; i + 1 < points.size(); ++i) {
        const Vec2 in = points[i] - points[i - 1], out = points[i + 1] - points[i];
        if (in.norm() == 0.0 || out.norm() == 0.0) throw std::invalid_argument("two consecutive via points coincide");
        const Vec2 a = in.normalized(), b = out.normalized();
        const double turn = std::atan2(std::abs(cross(a, b)), a.dot(b));  // [0, pi]
        double d = radius * std::tan(0.5 * turn);                           // tangent length
        if (radius == 0.0 || turn < 1e-12) d = 0.0;
        if (turn > kPi - 1e-9 && radius > 0.0)
            throw std::invalid_argument("the path turns back on itself at via point " + std::to_string(i + 1) +
                                        ": no corner radius fits");
        if (used_on_leg + d > in.norm() + 1e-12 || d > out.norm() + 1e-12)
            throw std::invalid_argument("corner radius " + format_number(radius) + " m does not fit at via point " +
                                        std::to_string(i + 1) + " (legs too short)");
        const Vec2 t1 = points[i] - a * d, t2 = points[i] + b * d;
        pieces.push_back(LinePiece{cursor, t1});
        if (d > 0.0) {
            const double side = cross(a, b) > 0.0 ? 1.0 : -1.0;  // left turn: centre on the left
            const Vec2 center = t1 + side * radius * left_normal(a);
            const double phi0 = std::atan2(t1.y() - center.y(), t1.x() - center.x());
            pieces.push_back(ArcPiece{center, radius, phi0, side * turn});
        }
        cursor = t2;
        used_on_leg = d;
    }
    pieces.push_back(LinePiece{cursor, points.back()});
    return Path(std::move(pieces));
}

}  // namespace scarasim
