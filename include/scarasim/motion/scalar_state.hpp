// The state of a scalar path coordinate at one instant.
#pragma once

namespace scarasim {

struct ScalarState {
    double s = 0.0;    ///< position [path unit]
    double sd = 0.0;   ///< velocity [path unit / s]
    double sdd = 0.0;  ///< acceleration [path unit / s^2]
};

}  // namespace scarasim
