// PNG plots through one gnuplot process (gnuplot-iostream, pngcairo): arm, envelope, joints,
// torques, error, and optionally an animated GIF of the arm.
#pragma once

#include <string>
#include <vector>

#include "scarasim/motion/plan_check.hpp"
#include "scarasim/motion/planner.hpp"
#include "scarasim/sim/simulation.hpp"

namespace scarasim {

struct PlotInput {
    const RobotModel* model = nullptr;
    Vec2 start_q = Vec2::Zero();                    ///< [rad]
    const Trajectory* trajectory = nullptr;         ///< may be null (no motion)
    const std::vector<PlanRow>* plan_rows = nullptr;
    const PlanReport* report = nullptr;
    const SimulationResult* simulation = nullptr;   ///< may be null (not simulated)
    std::string title;
    bool animate = false;
};

/// Writes arm.png, envelope.png, joints.png, torques.png and error.png (those that have data) into
/// `dir`, each under a temporary name renamed when gnuplot has finished. Throws std::runtime_error
/// with gnuplot's message when gnuplot fails.
void render_run_plots(const PlotInput& input, const std::string& dir);

/// The envelope plot alone (scarasim envelope).
void render_envelope_plot(const RobotModel& model, const std::string& png_path);

}  // namespace scarasim
