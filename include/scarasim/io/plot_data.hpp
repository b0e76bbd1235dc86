// What a run's plots show, gathered while its rows stream to the CSV files: bounded whatever the number
// of rows, and shape-preserving, so that a plot of 1e7 rows looks as one of 1e4.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "scarasim/motion/planner.hpp"
#include "scarasim/sim/simulation.hpp"

namespace scarasim {

/// At most about `max_rows` of a stream of rows known to hold `total` rows, in order: all of them when
/// there are no more than that; else, for each bucket of consecutive rows, its first row and the rows
/// where each column reaches its minimum and its maximum over the bucket (so no peak is lost).
template <std::size_t N>
class RowDecimator {
public:
    using Row = std::array<double, N>;
    RowDecimator(std::size_t total, std::size_t max_rows);
    void add(const Row& row);
    /// The rows kept (the last bucket closed).
    const std::vector<Row>& rows();

private:
    void close_bucket();
    std::size_t bucket_ = 1, seen_ = 0;
    std::vector<Row> kept_;
    std::vector<std::pair<std::size_t, Row>> candidates_;  ///< this bucket's first, minima and maxima
    std::array<std::size_t, N> min_at_{}, max_at_{};
};

/// The data of a run's plots.
struct PlotData {
    /// Planned rows: t [s], q1, q2 [deg], qd1, qd2 [deg/s], tau1, tau2 [N m], x, y [m].
    std::vector<std::array<double, 9>> plan;
    /// Tip points the plan asks for that the robot cannot reach (at most kMaxMarks, spread in time).
    std::vector<Vec2> unreachable;
    /// Simulated rows: t, q1, q2, qd1, qd2, tau1, tau2, x, y, e_xy [mm], q1 - q1_ref, q2 - q2_ref [deg].
    std::vector<std::array<double, 12>> sim;
    /// The arm at 7 evenly spaced rows of the simulation [rad].
    std::vector<Vec2> sim_poses;
    /// Frames of the animation: (t [s], q [rad]) at evenly spaced rows of the simulation.
    std::vector<std::pair<double, Vec2>> frames;
};

/// Gathers PlotData from the rows as they stream by.
class PlotRecorder {
public:
    static constexpr std::size_t kMaxPlotRows = 10000;
    static constexpr std::size_t kMaxMarks = 2000;
    static constexpr std::size_t kPoses = 7;
    static constexpr std::size_t kFrames = 100;

    /// How many rows the plan and the simulation will have (for the decimation).
    PlotRecorder(std::size_t plan_rows, std::size_t sim_rows);
    void plan_row(const PlanRow& row);
    void sim_row(const SimRow& row);
    /// The data, every stream closed (call once the rows are through).
    const PlotData& data();

private:
    RowDecimator<9> plan_;
    RowDecimator<12> sim_;
    std::size_t plan_rows_, sim_rows_, plan_seen_ = 0, sim_seen_ = 0, unreachable_seen_ = 0;
    std::size_t next_pose_ = 0, next_frame_ = 0;  ///< the next pose and frame due
    Vec2 last_q_ = Vec2::Zero();
    double last_t_ = 0.0;
    PlotData data_;
};

}  // namespace scarasim
