// The output grid of a plan or a simulation: t_k = k / rate for k = 0 .. floor(T rate), and T itself
// when it is not on that grid. One rule for plan.csv and sim.csv.
#pragma once

#include <cmath>

namespace scarasim {

class TimeGrid {
public:
    /// `duration` T [s] >= 0, `rate` [rows/s] > 0.
    TimeGrid(double duration, double rate)
        : duration_(duration),
          rate_(rate),
          last_on_grid_(static_cast<long>(std::floor(duration * rate + 1e-9))),
          extra_end_(duration - static_cast<double>(last_on_grid_) / rate > 1e-9 / rate) {}

    /// How many rows: floor(T rate) + 1, and one more when T is off the grid.
    long rows() const { return last_on_grid_ + 1 + (extra_end_ ? 1 : 0); }
    /// The time of row k, 0 <= k < rows() [s].
    double at(long k) const { return k <= last_on_grid_ ? static_cast<double>(k) / rate_ : duration_; }

private:
    double duration_, rate_;
    long last_on_grid_;
    bool extra_end_;
};

/// The rows of a plan or simulation of `duration` at `rate` without building the grid (a huge product
/// does not overflow a long: it is returned as a double).
inline double row_count(double duration, double rate) { return std::floor(duration * rate + 1e-9) + 2.0; }

}  // namespace scarasim
