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

std::vector<EnvelopeCurve> envelope_boundary(const RobotModel& model, int samples_per_edge = 181);

}  // namespace scarasim
