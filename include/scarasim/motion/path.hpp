// Geometric paths of the tip in the plane, parametrised by arc length s [m]:
// line pieces, circular arcs and Bezier curves, joined into one path.
#pragma once

#include <variant>
#include <vector>

#include "scarasim/core/types.hpp"

namespace scarasim {

struct PathPoint {
    Vec2 p;    ///< position [m]
    Vec2 dp;   ///< dp/ds, the unit tangent [-]
    Vec2 ddp;  ///< d2p/ds2, curvature vector [1/m]
};

/// p(s) = a + s (b - a) / |b - a|.
struct LinePiece {
    Vec2 a, b;  ///< [m]
    double length() const { return (b - a).norm(); }
    PathPoint at(double s) const;
};

/// p(s) = c + r (cos(phi0 + k s / r), sin(phi0 + k s / r)), k = +1 counter-clockwise, -1 clockwise.
struct ArcPiece {
    Vec2 center;            ///< [m]
    double radius;          ///< [m], > 0
    double start_angle;     ///< phi0 [rad]
    double sweep;           ///< signed swept angle [rad]: > 0 counter-clockwise
    double length() const;  ///< r |sweep| [m]
    PathPoint at(double s) const;
};

/// Quadratic (3 control points) or cubic (4) Bezier curve, re-parametrised by arc length through a
/// table of Gauss–Legendre-integrated lengths inverted by Newton's method.
class BezierPiece {
public:
    explicit BezierPiece(std::vector<Vec2> control_points);  ///< 3 or 4 points [m]
    double length() const { return length_; }
    PathPoint at(double s) const;
    const std::vector<Vec2>& control_points() const { return ctrl_; }

private:
    Vec2 point(double u) const;
    Vec2 d1(double u) const;  ///< dB/du
    Vec2 d2(double u) const;  ///< d2B/du2
    double length_between(double u0, double u1) const;
    double parameter_at(double s) const;
    std::vector<Vec2> ctrl_;
    std::vector<double> table_u_, table_s_;
    double length_ = 0.0;
};

using PathPiece = std::variant<LinePiece, ArcPiece, BezierPiece>;

/// Pieces joined end to end; the tangent is continuous where the pieces were built so
/// (fillets), and may turn at a corner otherwise.
class Path {
public:
    Path() = default;
    explicit Path(std::vector<PathPiece> pieces);

    double length() const { return total_; }  ///< [m]
    PathPoint at(double s) const;             ///< s clamped to [0, length]
    Vec2 start() const { return at(0.0).p; }
    Vec2 end() const { return at(total_).p; }
    const std::vector<PathPiece>& pieces() const { return pieces_; }

    /// A straight line a -> b.
    static Path line(const Vec2& a, const Vec2& b);
    /// Arc around `center` from `from` to `to` (same radius within 1e-9 m relative, else throws
    /// std::invalid_argument); counter-clockwise unless `clockwise`; `to == from` gives a full circle.
    static Path arc(const Vec2& center, const Vec2& from, const Vec2& to, bool clockwise);
    /// Through `points` with each inner corner replaced by a circular fillet of `radius` [m] tangent to
    /// both legs (radius 0: sharp corners). Throws std::invalid_argument when a fillet does not fit.
    static Path polyline(const std::vector<Vec2>& points, double radius);

private:
    std::vector<PathPiece> pieces_;
    std::vector<double> starts_;  ///< arc length at the start of each piece [m]
    double total_ = 0.0;
};

double piece_length(const PathPiece& piece);

}  // namespace scarasim
