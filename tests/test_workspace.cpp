// The work envelope (model/workspace): compute_envelope's cells against reachability worked out here
// from the geometry (annulus radii from L1, L2 and the joint-2 range, the angle of the tip from the
// joint-1 range, by the law of cosines), envelope_boundary's curves against forward kinematics of the
// joint-range edges written out here, and the reachable area against a Monte Carlo integral over
// random joint angles within the limits.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "scarasim/model/workspace.hpp"
#include "test_support.hpp"

namespace scarasim {
namespace {

constexpr double kDeg = kPi / 180.0;

// Reachability of a point for one elbow, from the triangle base-elbow-tip alone (no IK formula):
// |p| = r fixes |theta2| by the law of cosines, r^2 = L1^2 + L2^2 + 2 L1 L2 cos theta2; the tip then
// lies at angle beta = angle(link 1, tip direction) from link 1, cos beta = (L1^2 + r^2 - L2^2) / (2 L1 r),
// on the side of the elbow: theta1 = phi - beta (righty, theta2 >= 0) or phi + beta (lefty). Reachable
// iff theta2 is within its limits and theta1 (up to whole turns) within its limits.
// `margin` [rad] measures how far inside (> 0) or outside (< 0) the nearest of these limits the point is.
struct Reach {
    bool ok = false;
    double margin = 0.0;
};

Reach reachable(double l1, double l2, const Vec2& lo, const Vec2& hi, double x, double y, bool righty) {
    const double r = std::hypot(x, y), phi = std::atan2(y, x);
    const double c2 = (r * r - l1 * l1 - l2 * l2) / (2 * l1 * l2);
    if (c2 > 1.0 || c2 < -1.0 || r == 0.0) return {false, -(std::abs(c2) - 1.0) * 1e3};  // beyond the reach or in the hole
    const double t2 = (righty ? 1.0 : -1.0) * std::acos(c2);
    const double cb = std::clamp((l1 * l1 + r * r - l2 * l2) / (2 * l1 * r), -1.0, 1.0);
    const double beta = std::acos(cb);
    double t1 = righty ? phi - beta : phi + beta;
    // The turn of theta1 nearest to the middle of its range.
    const double mid = 0.5 * (lo[0] + hi[0]);
    t1 -= 2 * kPi * std::round((t1 - mid) / (2 * kPi));
    double margin = std::min({t1 - lo[0], hi[0] - t1, t2 - lo[1], hi[1] - t2});
    // The outer rim (theta2 = 0) belongs to both elbows: the margin there is the radial one (in cos theta2).
    margin = std::min(margin, std::min(1.0 - c2, c2 + 1.0) * 1e3);
    return {margin >= 0.0, margin};
}

TEST(Workspace, EnvelopeCellsAreTheGeometricallyReachablePoints) {
    for (const char* preset : {"irb910sc-0.45", "irb910sc-0.55", "irb910sc-0.65"}) {
        SCOPED_TRACE(preset);
        const RobotParameters p = test::preset_parameters(preset);
        const RobotModel model(p);
        const double l1 = p.links[0].length, l2 = p.links[1].length, reach = l1 + l2;
        const int n = 161;
        const EnvelopeGrid g = compute_envelope(model, n);
        ASSERT_EQ(g.n, n);
        ASSERT_EQ(g.cells.size(), static_cast<size_t>(n) * n);
        // A square of n x n cells centred on the base, covering the whole reach.
        EXPECT_NEAR(g.x0, -(g.x0 + (n - 1) * g.step), 1e-12) << "centred";
        EXPECT_EQ(g.x0, g.y0);
        EXPECT_LE(g.x0 - 0.5 * g.step, -reach);
        EXPECT_GE(g.x0 + (n - 0.5) * g.step, reach);
        EXPECT_LE(g.step * n, 2.2 * reach) << "not much wider than the reach";
        int counts[4] = {0, 0, 0, 0}, skipped = 0;
        for (int iy = 0; iy < n; ++iy)
            for (int ix = 0; ix < n; ++ix) {
                const double x = g.x0 + ix * g.step, y = g.y0 + iy * g.step;
                const Reach right = reachable(l1, l2, p.q_min, p.q_max, x, y, true);
                const Reach left = reachable(l1, l2, p.q_min, p.q_max, x, y, false);
                const unsigned char cell = g.at(ix, iy);
                ASSERT_LE(cell, 3) << ix << "," << iy;
                ++counts[cell];
                if (std::abs(right.margin) < 1e-9 || std::abs(left.margin) < 1e-9) {
                    ++skipped;  // on a boundary to rounding: either answer is right
                    continue;
                }
                EXPECT_EQ((cell & 1) != 0, right.ok) << "righty at (" << x << ", " << y << "), r = " << std::hypot(x, y);
                EXPECT_EQ((cell & 2) != 0, left.ok) << "lefty at (" << x << ", " << y << "), r = " << std::hypot(x, y);
            }
        EXPECT_LT(skipped, 5);
        // Both elbows, each alone, and neither (beyond the reach, the hole, behind the base) all occur.
        for (int k = 0; k < 4; ++k) EXPECT_GT(counts[k], n) << "cells of value " << k;
        // Symmetric limits: the lefty region is the mirror image (y -> -y) of the righty one.
        if (p.q_min == -p.q_max) {
            for (int iy = 0; iy < n; ++iy)
                for (int ix = 0; ix < n; ++ix) {
                    const double x = g.x0 + ix * g.step, y = g.y0 + iy * g.step;
                    if (std::abs(reachable(l1, l2, p.q_min, p.q_max, x, y, true).margin) < 1e-9) continue;
                    EXPECT_EQ(g.at(ix, iy) & 1, (g.at(ix, n - 1 - iy) & 2) >> 1) << ix << "," << iy;
                }
        }
    }
    // Made-up limits that are not symmetric, and a q2 range on one side of 0 (only righty reaches).
    RobotParameters p = test::preset_parameters();
    p.q_min = Vec2(-30 * kDeg, 20 * kDeg);
    p.q_max = Vec2(170 * kDeg, 120 * kDeg);
    const RobotModel model(p);
    const EnvelopeGrid g = compute_envelope(model, 121);
    int righty = 0;
    for (int iy = 0; iy < g.n; ++iy)
        for (int ix = 0; ix < g.n; ++ix) {
            const double x = g.x0 + ix * g.step, y = g.y0 + iy * g.step;
            const Reach right = reachable(0.30, 0.25, p.q_min, p.q_max, x, y, true);
            EXPECT_EQ(g.at(ix, iy) & 2, 0) << "no lefty pose with theta2 in [20, 120] deg";
            if (std::abs(right.margin) < 1e-9) continue;
            EXPECT_EQ((g.at(ix, iy) & 1) != 0, right.ok) << "(" << x << ", " << y << ")";
            righty += right.ok;
        }
    EXPECT_GT(righty, 100);
}

// The annulus by hand for the 0.55 preset: outer radius L1 + L2 = 0.55 m (theta2 = 0), inner radius at
// |theta2| = 150 deg: sqrt(0.3^2 + 0.25^2 + 2 0.3 0.25 cos 150 deg) = 0.15032 m. Along the +x axis (theta1
// well inside its range) the cells change value exactly there.
TEST(Workspace, RadiiAlongTheAxisAreTheAnnulusByHand) {
    const RobotModel model(test::preset_parameters("irb910sc-0.55"));
    const double inner = std::sqrt(0.09 + 0.0625 + 2 * 0.3 * 0.25 * std::cos(150 * kDeg));
    EXPECT_NEAR(inner, 0.150320, 1e-6);
    const int n = 1101;  // odd: a row of cells through y = 0
    const EnvelopeGrid g = compute_envelope(model, n);
    const int iy = n / 2;
    ASSERT_NEAR(g.y0 + iy * g.step, 0.0, 1e-12);
    for (int ix = n / 2; ix < n; ++ix) {
        const double x = g.x0 + ix * g.step;
        if (std::abs(x - inner) < g.step || std::abs(x - 0.55) < g.step) continue;
        const unsigned char expected = x > inner && x < 0.55 ? 3 : 0;
        EXPECT_EQ(g.at(ix, iy), expected) << "x = " << x;
    }
}

TEST(Workspace, BoundaryCurvesAreTheImagesOfTheJointRangeEdges) {
    const RobotParameters p = test::preset_parameters("irb910sc-0.55");
    const RobotModel model(p);
    const double l1 = 0.30, l2 = 0.25, a = 140 * kDeg, b = 150 * kDeg;
    auto fk = [&](double q1, double q2) { return Vec2(l1 * std::cos(q1) + l2 * std::cos(q1 + q2), l1 * std::sin(q1) + l2 * std::sin(q1 + q2)); };
    const int samples = 37;
    const std::vector<EnvelopeCurve> curves = envelope_boundary(model, samples);
    ASSERT_EQ(curves.size(), 8u) << "two elbows, four edges each";
    // The joint-range edges of each elbow: q1 at its min and max (q2 from 0 to +-150), q2 at +-150 and at 0
    // (q1 from -140 to 140).
    struct Edge {
        int elbow, edge;
        Vec2 q_first, q_last;
    };
    const Edge edges[] = {
        {0, 0, {-a, 0}, {-a, b}}, {0, 1, {a, 0}, {a, b}}, {0, 2, {-a, b}, {a, b}}, {0, 3, {-a, 0}, {a, 0}},
        {1, 0, {-a, 0}, {-a, -b}}, {1, 1, {a, 0}, {a, -b}}, {1, 2, {-a, -b}, {a, -b}}, {1, 3, {-a, 0}, {a, 0}},
    };
    for (const Edge& e : edges) {
        SCOPED_TRACE("elbow " + std::to_string(e.elbow) + " edge " + std::to_string(e.edge));
        const EnvelopeCurve* c = nullptr;
        for (const EnvelopeCurve& k : curves)
            if (k.elbow == e.elbow && k.edge == e.edge) c = &k;
        ASSERT_NE(c, nullptr);
        ASSERT_EQ(c->q.size(), static_cast<size_t>(samples));
        ASSERT_EQ(c->points.size(), static_cast<size_t>(samples));
        EXPECT_NEAR((c->q.front() - e.q_first).norm(), 0.0, 1e-15);
        EXPECT_NEAR((c->q.back() - e.q_last).norm(), 0.0, 1e-15);
        for (int k = 0; k < samples; ++k) {
            const Vec2& q = c->q[static_cast<size_t>(k)];
            // Evenly spaced along the edge, the other coordinate held at its limit.
            const Vec2 expected_q = e.q_first + (e.q_last - e.q_first) * (static_cast<double>(k) / (samples - 1));
            EXPECT_NEAR((q - expected_q).norm(), 0.0, 1e-14) << k;
            EXPECT_NEAR((c->points[static_cast<size_t>(k)] - fk(q[0], q[1])).norm(), 0.0, 1e-15) << k;
        }
    }
    // End points by hand (cos/sin of round angles): the stretched arm at q1 = +-140 deg is at 0.55 m in that
    // direction; righty edge 0 ends at the elbow (0.3 at -140 deg) plus link 2 at -140 + 150 = 10 deg.
    const auto find = [&](int elbow, int edge) -> const EnvelopeCurve& {
        for (const EnvelopeCurve& k : curves)
            if (k.elbow == elbow && k.edge == edge) return k;
        return curves.front();
    };
    const double c140 = -0.7660444431189779, s140 = 0.6427876096865395, c10 = 0.984807753012208, s10 = 0.17364817766693033;
    EXPECT_NEAR(find(0, 0).points.front().x(), 0.55 * c140, 1e-15);
    EXPECT_NEAR(find(0, 0).points.front().y(), -0.55 * s140, 1e-15);
    EXPECT_NEAR(find(0, 0).points.back().x(), 0.3 * c140 + 0.25 * c10, 1e-15);
    EXPECT_NEAR(find(0, 0).points.back().y(), -0.3 * s140 + 0.25 * s10, 1e-15);
    EXPECT_NEAR(find(1, 1).points.back().x(), 0.3 * c140 + 0.25 * c10, 1e-15);  // lefty at q1 = 140: the mirror image
    EXPECT_NEAR(find(1, 1).points.back().y(), 0.3 * s140 - 0.25 * s10, 1e-15);
    // q2 = 0 edge: an arc of radius 0.55; q2 = +-150 edge: an arc of the inner radius.
    for (const Vec2& pt : find(0, 3).points) EXPECT_NEAR(pt.norm(), 0.55, 1e-15);
    for (const Vec2& pt : find(1, 2).points) EXPECT_NEAR(pt.norm(), 0.15032028948992276, 1e-12);
    // Default sampling: 181 points an edge.
    EXPECT_EQ(envelope_boundary(model).front().points.size(), 181u);
    // A q2 range entirely positive: lefty has no region, righty's inner edge is q2 = its minimum.
    RobotParameters one_sided = p;
    one_sided.q_min[1] = 20 * kDeg;
    const std::vector<EnvelopeCurve> only_righty = envelope_boundary(RobotModel(one_sided), 5);
    ASSERT_EQ(only_righty.size(), 4u);
    for (const EnvelopeCurve& c : only_righty) {
        EXPECT_EQ(c.elbow, 0);
        if (c.edge == 3) {
            for (const Vec2& q : c.q) EXPECT_DOUBLE_EQ(q[1], 20 * kDeg);
        }
    }
}

// The reachable area of the IRB 910SC-0.55, three ways:
//  - Monte Carlo over random joint angles (uniform within the limits): the image's area is
//      integral over the joint box of |det J(q)| / m(FK(q)) dq,   |det J| = L1 L2 |sin q2|,
//    m(p) = the number of elbows that reach p (1 or 2), each elbow's map being one-to-one;
//    2 000 000 samples: standard error 0.04 %;
//  - in polar coordinates: at radius r the righty poses cover tip angles [-140 + beta, 140 + beta] deg and
//    the lefty ones [-140 - beta, 140 - beta], beta(r) from the law of cosines, so the reachable angle is
//    min(360, 280 + 2 beta) deg, integrated (times r dr) from the inner radius to 0.55 m: 0.84185 m^2;
//  - compute_envelope's cells (251 a side, 4.5 mm), which should be within 0.2 % of it (measured: 0.05 %).
TEST(Workspace, ReachableAreaMatchesAMonteCarloEstimateOverJointAngles) {
    const RobotParameters p = test::preset_parameters("irb910sc-0.55");
    const RobotModel model(p);
    const double l1 = 0.30, l2 = 0.25, reach = 0.55;
    std::mt19937_64 rng(910);
    std::uniform_real_distribution<double> u1(p.q_min[0], p.q_max[0]), u2(p.q_min[1], p.q_max[1]);
    const double box = (p.q_max[0] - p.q_min[0]) * (p.q_max[1] - p.q_min[1]);
    const int samples = 2000000;
    double sum = 0.0, sum_sq = 0.0;
    for (int k = 0; k < samples; ++k) {
        const double q1 = u1(rng), q2 = u2(rng);
        const double x = l1 * std::cos(q1) + l2 * std::cos(q1 + q2), y = l1 * std::sin(q1) + l2 * std::sin(q1 + q2);
        const int m = (reachable(l1, l2, p.q_min, p.q_max, x, y, true).margin >= -1e-12 ? 1 : 0) +
                      (reachable(l1, l2, p.q_min, p.q_max, x, y, false).margin >= -1e-12 ? 1 : 0);
        ASSERT_GE(m, 1) << "the image of a pose within the limits is reachable: q = " << q1 << ", " << q2;
        const double f = box * l1 * l2 * std::abs(std::sin(q2)) / m;
        sum += f;
        sum_sq += f * f;
    }
    const double monte_carlo = sum / samples;
    const double standard_error = std::sqrt((sum_sq / samples - monte_carlo * monte_carlo) / samples);
    EXPECT_LT(standard_error / monte_carlo, 5e-4);

    const double inner = std::sqrt(l1 * l1 + l2 * l2 + 2 * l1 * l2 * std::cos(p.q_max[1]));
    const double span = p.q_max[0] - p.q_min[0];  // 280 deg
    const int pieces = 200000;
    double polar = 0.0;
    for (int k = 0; k < pieces; ++k) {  // midpoint rule
        const double r = inner + (k + 0.5) * (reach - inner) / pieces;
        const double beta = std::acos(std::clamp((l1 * l1 + r * r - l2 * l2) / (2 * l1 * r), -1.0, 1.0));
        polar += std::min(2 * kPi, span + 2 * beta) * r * (reach - inner) / pieces;
    }
    EXPECT_NEAR(polar, 0.84185, 1e-5);
    EXPECT_NEAR(monte_carlo, polar, 4 * standard_error) << "Monte Carlo " << monte_carlo << " +- " << standard_error;

    const EnvelopeGrid g = compute_envelope(model, 251);
    size_t reachable_cells = 0, both = 0;
    for (unsigned char c : g.cells) {
        reachable_cells += c != 0;
        both += c == 3;
    }
    const double grid_area = static_cast<double>(reachable_cells) * g.step * g.step;
    EXPECT_NEAR(grid_area, polar, 2e-3 * polar);
    EXPECT_NEAR(grid_area, monte_carlo, 3e-3 * monte_carlo) << "Monte Carlo " << monte_carlo << " +- " << standard_error;
    // Bounds by hand: at most the annulus between 0.1503 and 0.55 m; at least one elbow's image, whose
    // area is the integral of L1 L2 sin q2 over the box: L1 L2 (280 deg) (1 - cos 150 deg).
    const double annulus = kPi * (0.55 * 0.55 - 0.15032028948992276 * 0.15032028948992276);
    const double one_elbow = l1 * l2 * (280 * kDeg) * (1 - std::cos(150 * kDeg));
    EXPECT_LT(grid_area, annulus);
    EXPECT_GT(grid_area, one_elbow);
    EXPECT_GT(both, 0u);
}

}  // namespace
}  // namespace scarasim
