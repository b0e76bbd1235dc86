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

/// Columns of PlotData::plan (1-based, as gnuplot's `using` counts).
namespace plan_col {
enum : int { t = 1, q1, q2, qd1, qd2, qdd1, qdd2, tau1, tau2, x, y, tip_speed, count = tip_speed };
}
/// Columns of PlotData::sim (1-based, as gnuplot's `using` counts).
namespace sim_col {
enum : int { t = 1, q1, q2, qd1, qd2, qdd1, qdd2, tau1, tau2, x, y, tip_speed, e_xy, dq1, dq2, energy, count = energy };
}

/// Columns of PlotData::drives (1-based, as gnuplot's `using` counts).
namespace drive_col {
enum : int { t = 1, w_m1, w_m2, tau_m1, tau_m2, count = tau_m2 };
}

/// The data of a run's plots.
struct PlotData {
    /// Planned rows (plan_col): t [s], q1, q2 [deg], qd1, qd2 [deg/s], qdd1, qdd2 [deg/s^2], tau1, tau2
    /// [N m], x, y [m], tip speed |(xd, yd)| [m/s]; rows where the plan has no joint motion are left out.
    std::vector<std::array<double, plan_col::count>> plan;
    /// Tip points the plan asks for that the robot cannot reach (at most kMaxMarks, spread in time).
    std::vector<Vec2> unreachable;
    /// Simulated rows (sim_col): t, q1, q2, qd1, qd2, qdd1, qdd2, tau1, tau2, x, y, tip speed, e_xy [mm],
    /// q1 - q1_ref, q2 - q2_ref [deg], energy T + U [J].
    std::vector<std::array<double, sim_col::count>> sim;
    /// With drives (PlotRecorder's `drives`), else empty: the plan's motor operating points (drive_col):
    /// t [s], w_m1, w_m2 [rpm], tau_m1, tau_m2 [N m] (PlanRow::w_m, tau_m), rows as `plan` keeps them.
    std::vector<std::array<double, drive_col::count>> drives;
    /// Frames of the animation: (t [s], q [rad]) at evenly spaced rows of the simulation.
    std::vector<std::pair<double, Vec2>> frames;
};

/// The frames of arm.gif and their delay: real time divided by `speed` (a GIF's delay is a whole number
/// of 1/100 s, at least 4; at most kMaxFrames frames, a longer motion gets a longer delay).
struct AnimationTiming {
    static constexpr std::size_t kMaxFrames = 400;
    std::size_t frames = 0;    ///< frame k shows t = duration k / (frames - 1)
    int delay_cs = 4;          ///< [1/100 s] per frame; duration / speed <= frames x delay < it + delay
    double speed = 1.0;        ///< played at `speed` times real time
    static AnimationTiming of(double duration, double speed);
};

/// Gathers PlotData from the rows as they stream by.
class PlotRecorder {
public:
    static constexpr std::size_t kMaxPlotRows = 10000;
    static constexpr std::size_t kMaxMarks = 2000;

    /// How many rows the plan and the simulation will have (for the decimation), and the animation's frames;
    /// `drives`: the robot has drives (RobotModel::has_drives), its plan rows' motor speeds and torques kept.
    PlotRecorder(std::size_t plan_rows, std::size_t sim_rows, std::size_t frames = 100, bool drives = false);
    void plan_row(const PlanRow& row);
    void sim_row(const SimRow& row);
    /// The data, every stream closed (call once the rows are through).
    const PlotData& data();

private:
    RowDecimator<plan_col::count> plan_;
    RowDecimator<sim_col::count> sim_;
    RowDecimator<drive_col::count> drives_;
    bool has_drives_;
    std::size_t plan_rows_, sim_rows_, frame_count_, plan_seen_ = 0, sim_seen_ = 0, unreachable_seen_ = 0;
    std::size_t next_frame_ = 0;  ///< the next frame due
    Vec2 last_q_ = Vec2::Zero();
    double last_t_ = 0.0;
    PlotData data_;
};

}  // namespace scarasim
