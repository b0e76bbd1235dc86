// Forward kinematics of the default preset, stretched and folded, against L1 + L2 and L1 - L2.
#include <cmath>
#include <cstdio>

#include "scarasim/model/kinematics.hpp"
#include "scarasim/model/presets.hpp"

int main() {
    const scarasim::RobotModel model(*scarasim::find_preset("irb910sc-0.55"));
    const scarasim::Vec2 stretched = scarasim::tip_position(model, scarasim::Vec2(0.0, 0.0));
    const scarasim::Vec2 bent = scarasim::tip_position(model, scarasim::Vec2(0.0, scarasim::kPi / 2.0));
    std::printf("stretched %.17g %.17g, bent %.17g %.17g\n", stretched.x(), stretched.y(), bent.x(), bent.y());
    const bool ok = std::abs(stretched.x() - 0.55) < 1e-15 && std::abs(stretched.y()) < 1e-15 &&
                    std::abs(bent.x() - 0.30) < 1e-15 && std::abs(bent.y() - 0.25) < 1e-15;
    return ok ? 0 : 1;
}
