#include "scarasim/core/types.hpp"

#include <cmath>

namespace scarasim {

double wrap_angle(double angle) {
    if (angle > kPi) angle -= 2.0 * kPi;
    else if (angle <= -kPi) angle += 2.0 * kPi;
    if (angle > kPi || angle <= -kPi) {  // more than a turn away: the exact (slower) reduction
        angle = std::remainder(angle, 2.0 * kPi);
        if (angle <= -kPi) angle += 2.0 * kPi;
    }
    return angle;
}

}  // namespace scarasim
