// PNG plots through one gnuplot process (pngcairo, a script file it is given): arm, envelope, joints,
// torques, error, and optionally an animated GIF of the arm.
#pragma once

#include <string>
#include <vector>

#include "scarasim/core/error.hpp"
#include "scarasim/io/plot_data.hpp"
#include "scarasim/motion/plan_check.hpp"
#include "scarasim/motion/planner.hpp"
#include "scarasim/sim/simulation.hpp"

namespace scarasim {

struct PlotInput {
    const RobotModel* model = nullptr;
    Vec2 start_q = Vec2::Zero();                    ///< [rad]
    const Trajectory* trajectory = nullptr;         ///< may be null (no motion)
    const PlanReport* report = nullptr;
    const PlotData* data = nullptr;                 ///< the plan's and the simulation's rows, decimated
    std::string title;
    bool animate = false;
};

/// gnuplot is not on PATH, failed, or drew no complete image: a run goes on without its plots.
/// (An output that cannot be written, a full disk, is an OutputError: the run fails.)
class GnuplotError : public OutputError {
public:
    using OutputError::OutputError;
};

/// Writes arm.png, envelope.png, joints.png, torques.png, error.png, phase.png and arm.gif (those that
/// have data) into `dir`, each under a temporary name (temporary_name) published when gnuplot has
/// finished and the image is whole; returns the names written. Throws GnuplotError saying why when
/// gnuplot is not on PATH, fails, or leaves an image incomplete (OutputError "disk full" when the disk
/// is), and then publishes nothing.
std::vector<std::string> render_run_plots(const PlotInput& input, const std::string& dir);

/// The envelope plot alone (scarasim envelope), to a file, device, FIFO or "-" (standard output) as
/// AtomicFile writes them.
void render_envelope_plot(const RobotModel& model, const std::string& png_path);

}  // namespace scarasim
