// The work envelope: which points each elbow configuration reaches within the joint limits.
#pragma once

#include <vector>

#include "scarasim/model/robot_model.hpp"

namespace scarasim {

/// Reachability on a square grid over [-R, R]^2 (R = reach): cell value bit 0 righty, bit 1 lefty.
struct EnvelopeGrid {
    double x0 = 0.0, y0 = 0.0;  ///< centre of cell (0, 0) [m]
    double step = 0.0;          ///< cell size [m]
    int n = 0;                  ///< cells per side
    std::vector<unsigned char> cells;  ///< row-major, n * n; index iy * n + ix
    unsigned char at(int ix, int iy) const { return cells[static_cast<size_t>(iy * n + ix)]; }
};

EnvelopeGrid compute_envelope(const RobotModel& model, int cells_per_side = 241);

/// One boundary curve of the envelope: the image of a joint-range edge (q1 or q2 at a limit, or q2 at
/// the singular angle 0 that separates the elbows).
struct EnvelopeCurve {
    int elbow;                 ///< 0 righty, 1 lefty
    int edge;                  ///< 0: q1 = min, 1: q1 = max, 2: q2 = its outer bound, 3: q2 = its inner bound
    std::vector<Vec2> q;       ///< [rad]
    std::vector<Vec2> points;  ///< FK of q [m]
};

/// The joint-range edges of each elbow, `samples_per_edge` points each, over the joint angles the inverse
/// kinematics can give: q2 within [0, pi] (righty) or [-pi, 0] (lefty) as well as its limits; a joint-1
/// range of a whole turn or more has no q1 edges (they bound nothing), and its q2 edges then span one
/// turn of q1, [-pi, pi].
std::vector<EnvelopeCurve> envelope_boundary(const RobotModel& model, int samples_per_edge = 181);

/// The range of tip distances |p| from the base that some elbow reaches within the joint limits [m]:
/// r(q2)^2 = L1^2 + L2^2 + 2 L1 L2 cos q2 over the q2 the joint-2 range allows (0.150 .. 0.550 m for
/// the 0.55 preset's +-150 deg, not |L1 - L2| .. L1 + L2).
struct ReachRadii {
    double inner = 0.0;  ///< [m]
    double outer = 0.0;  ///< [m]
};
ReachRadii reach_radii(const RobotModel& model);

/// A region of the plane: a polygon (outer ring counter-clockwise) with holes (clockwise); rings closed
/// (the last point repeats the first) [m].
struct PlanarPolygon {
    std::vector<Vec2> outer;
    std::vector<std::vector<Vec2>> holes;
};
using PlanarRegion = std::vector<PlanarPolygon>;

/// Signed-free area of a region [m^2] (outer rings minus holes, shoelace formula).
double region_area(const PlanarRegion& region);

/// The envelope as vector regions. Each elbow's region is the image under forward kinematics of its
/// joint rectangle, q1 in [q1 min, q1 max] x q2 in its elbow's range (see envelope_boundary): its outline
/// is the image of the rectangle's boundary (no self-overlap while the q1 range is under a turn: at
/// each radius the reached angles are one arc of that width), or, for a q1 range of a turn or more, the
/// annulus between r at the q2 edges. Outlines are sampled by joint angle, at most `max_step` [rad]
/// between neighbouring points, whatever the range. `both` is their intersection (Boost.Geometry).
struct EnvelopeRegions {
    PlanarRegion righty, lefty, both;
};
EnvelopeRegions envelope_regions(const RobotModel& model, double max_step = 0.5 * kPi / 180.0);

/// `region` restricted to the annulus r_inner <= |p| <= r_outer [m] (circles of `max_step` [rad]).
PlanarRegion clip_to_annulus(const PlanarRegion& region, double r_inner, double r_outer,
                             double max_step = 0.5 * kPi / 180.0);

}  // namespace scarasim
