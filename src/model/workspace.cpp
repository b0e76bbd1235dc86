#include "scarasim/model/workspace.hpp"

#include <algorithm>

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

std::vector<EnvelopeCurve> envelope_boundary(const RobotModel& model, int samples) {
    std::vector<EnvelopeCurve> curves;
    const Vec2 lo = model.q_min(), hi = model.q_max();
    for (int elbow = 0; elbow < 2; ++elbow) {
        // Joint-2 range of this elbow: righty [max(min, 0), max], lefty [min, min(max, 0)].
        const double q2_outer = elbow == 0 ? hi[1] : lo[1];
        const double q2_inner = elbow == 0 ? std::max(lo[1], 0.0) : std::min(hi[1], 0.0);
        if ((elbow == 0 && q2_outer < q2_inner) || (elbow == 1 && q2_outer > q2_inner)) continue;
        for (int edge = 0; edge < 4; ++edge) {
            EnvelopeCurve c{elbow, edge, {}, {}};
            for (int k = 0; k < samples; ++k) {
                const double u = static_cast<double>(k) / (samples - 1);
                Vec2 q;
                if (edge < 2) q = Vec2(edge == 0 ? lo[0] : hi[0], q2_inner + u * (q2_outer - q2_inner));
                else q = Vec2(lo[0] + u * (hi[0] - lo[0]), edge == 2 ? q2_outer : q2_inner);
                c.q.push_back(q);
                c.points.push_back(tip_position(model, q));
            }
            curves.push_back(std::move(c));
        }
    }
    return curves;
}

}  // namespace scarasim
