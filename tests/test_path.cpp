#include <gtest/gtest.h>

#include <cmath>

#include "scarasim/motion/path.hpp"

namespace scarasim {
namespace {

// p'(s) is a unit tangent and the derivative of p; p'' the derivative of p'.
void check_arc_length_parametrisation(const Path& path, double tol = 1e-6) {
    const double h = 1e-6;
    for (int i = 1; i < 500; ++i) {
        const double s = path.length() * i / 500;
        const PathPoint x = path.at(s);
        ASSERT_NEAR(x.dp.norm(), 1.0, 1e-9) << "s = " << s;
        const Vec2 fd = (path.at(s + h).p - path.at(s - h).p) / (2 * h);
        ASSERT_LT((fd - x.dp).norm(), tol) << "s = " << s;
        const Vec2 fd2 = (path.at(s + h).dp - path.at(s - h).dp) / (2 * h);
        if ((path.at(s + h).ddp - path.at(s - h).ddp).norm() < 1e-3) {  // away from curvature jumps
            ASSERT_LT((fd2 - x.ddp).norm(), 1e-4 * (1.0 + x.ddp.norm())) << "s = " << s;
        }
    }
}

TEST(Path, LineStaysOnItsLine) {
    const Vec2 a(0.4, -0.1), b(0.1, 0.35);
    const Path line = Path::line(a, b);
    EXPECT_NEAR(line.length(), (b - a).norm(), 1e-15);
    const Vec2 n = Vec2(-(b - a).y(), (b - a).x()).normalized();
    for (int i = 0; i <= 1000; ++i) {
        const Vec2 p = line.at(line.length() * i / 1000).p;
        ASSERT_LT(std::abs((p - a).dot(n)), 1e-15);
    }
    EXPECT_LT((line.end() - b).norm(), 1e-15);
    check_arc_length_parametrisation(line);
}

TEST(Path, ArcStaysOnItsCircleInBothDirections) {
    const Vec2 c(0.3, 0.1), from(0.4, 0.1), to(0.3, 0.2);
    const Path ccw = Path::arc(c, from, to, false), cw = Path::arc(c, from, to, true);
    EXPECT_NEAR(ccw.length(), 0.1 * kPi / 2.0, 1e-15);
    EXPECT_NEAR(cw.length(), 0.1 * 3.0 * kPi / 2.0, 1e-15);
    for (const Path* p : {&ccw, &cw}) {
        for (int i = 0; i <= 1000; ++i) ASSERT_NEAR((p->at(p->length() * i / 1000).p - c).norm(), 0.1, 1e-15);
        EXPECT_LT((p->end() - to).norm(), 1e-15);
        check_arc_length_parametrisation(*p);
    }
    EXPECT_GT(ccw.at(0.01).p.y(), 0.1);  // counter-clockwise leaves upwards
    EXPECT_LT(cw.at(0.01).p.y(), 0.1);
    const Path full = Path::arc(c, from, from, false);
    EXPECT_NEAR(full.length(), 0.2 * kPi, 1e-15);
    EXPECT_THROW(Path::arc(c, from, Vec2(0.3, 0.25), false), std::invalid_argument);
}

TEST(Path, BezierIsParametrisedByArcLength) {
    const Path quad({BezierPiece({Vec2(0, 0), Vec2(0.2, 0.3), Vec2(0.4, 0)})});
    const Path cubic({BezierPiece({Vec2(0.45, -0.15), Vec2(0.5, 0.2), Vec2(0.1, 0.15), Vec2(0.2, 0.4)})});
    for (const Path* p : {&quad, &cubic}) {
        check_arc_length_parametrisation(*p);
        // Length by brute-force polyline of the curve's own points.
        double polyline = 0.0;
        Vec2 previous = p->start();
        for (int i = 1; i <= 20000; ++i) {
            const Vec2 x = p->at(p->length() * i / 20000).p;
            polyline += (x - previous).norm();
            previous = x;
        }
        EXPECT_NEAR(polyline, p->length(), 1e-8);
    }
    // A quadratic Bezier's own midpoint (u = 1/2) is (0.2, 0.15); by symmetry it is at half the length.
    EXPECT_LT((quad.at(quad.length() / 2).p - Vec2(0.2, 0.15)).norm(), 1e-12);
    EXPECT_LT((cubic.end() - Vec2(0.2, 0.4)).norm(), 1e-15);
}

TEST(Path, FilletedPolylineIsTangentContinuousAndTouchesEachLeg) {
    const std::vector<Vec2> pts = {Vec2(0.4, 0.0), Vec2(0.3, 0.25), Vec2(0.05, 0.35), Vec2(0.05, 0.1)};
    const double r = 0.04;
    const Path path = Path::polyline(pts, r);
    EXPECT_EQ(path.pieces().size(), 5u);  // 3 lines, 2 arcs
    for (int i = 1; i < 4000; ++i) {
        const double s = path.length() * i / 4000, ds = path.length() / 4000;
        ASSERT_LT((path.at(s).dp - path.at(s - ds).dp).norm(), 2.0 * ds / r + 1e-9) << "s = " << s;
    }
    check_arc_length_parametrisation(path);
    EXPECT_LT((path.start() - pts.front()).norm(), 1e-15);
    EXPECT_LT((path.end() - pts.back()).norm(), 1e-15);
    // Shorter than the sharp polyline by the corner cut: sum over corners 2 r tan(theta/2) - r theta.
    double sharp = 0.0, cut = 0.0;
    for (size_t i = 1; i < pts.size(); ++i) sharp += (pts[i] - pts[i - 1]).norm();
    for (size_t i = 1; i + 1 < pts.size(); ++i) {
        const Vec2 a = (pts[i] - pts[i - 1]).normalized(), b = (pts[i + 1] - pts[i]).normalized();
        const double theta = std::acos(a.dot(b));
        cut += 2 * r * std::tan(theta / 2) - r * theta;
    }
    EXPECT_NEAR(path.length(), sharp - cut, 1e-12);
    EXPECT_THROW(Path::polyline(pts, 1.0), std::invalid_argument);  // fillet does not fit
    EXPECT_EQ(Path::polyline(pts, 0.0).pieces().size(), 3u);
}

}  // namespace
}  // namespace scarasim
