#include "scarasim/sim/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "scarasim/core/error.hpp"
#include "scarasim/core/time_grid.hpp"
#include "scarasim/model/dynamics.hpp"
#include "scarasim/model/kinematics.hpp"

namespace scarasim {

namespace {
constexpr double kStepsPerSecond = 1.0e5;  // of simulated time, at most (and at least 1e6 in all)
}  // namespace

ArmOde::ArmOde(const RobotModel& plant, const Controller& controller, bool joint_limit_roots, double band)
    : plant_(plant), controller_(controller), limits_(joint_limit_roots), band_(band) {}

double joint_limit_tolerance(const SimulationOptions& options) {
    return options.joint_limit_tolerance.value_or(std::clamp(1.0e4 * options.rtol, 1.0e-5, 1.0e-3));
}

Vec2 ArmOde::saturate(const Vec2& tau) const {
    const auto& max = plant_.parameters().max_torque;
    return max ? Vec2(tau.cwiseMax(-*max).cwiseMin(*max)) : tau;
}

Vec2 ArmOde::applied_torque(double t, const Vec2& q, const Vec2& qd) const {
    return saturate(controller_.torque(t, q, qd));
}

void ArmOde::rhs(double t, const double* y, double* ydot) {
    const Vec2 q(y[0], y[1]), qd(y[2], y[3]);
    const Vec2 qdd = forward_dynamics(plant_, q, qd, applied_torque(t, q, qd));
    ydot[0] = qd[0];
    ydot[1] = qd[1];
    ydot[2] = qdd[0];
    ydot[3] = qdd[1];
}

void ArmOde::roots(double, const double* y, double* g) {
    for (int j = 0; j < 2; ++j) {
        g[2 * j] = y[j] - (plant_.q_min()[j] - band_);
        g[2 * j + 1] = (plant_.q_max()[j] + band_) - y[j];
    }
}

SimulationRecord simulate(const RobotModel& plant, const Controller& controller, const Vec2& q0, const Vec2& qd0,
                          const SimulationOptions& options) {
    SimulationRecord record;
    record.rows.reserve(static_cast<size_t>(std::clamp<long>(TimeGrid(options.duration, options.rate).rows(), 0, 1 << 20)));
    static_cast<SimulationResult&>(record) =
        simulate(plant, controller, q0, qd0, options, [&](const SimRow& row) { record.rows.push_back(row); });
    return record;
}

SimulationResult simulate(const RobotModel& plant, const Controller& controller, const Vec2& q0, const Vec2& qd0,
                          const SimulationOptions& options, const RowSink& sink) {
    const auto started = std::chrono::steady_clock::now();
    SimulationResult result;
    const bool limits = options.stop_at_joint_limits;
    const double band = joint_limit_tolerance(options);
    if (limits && !within_joint_limits(plant, q0, band))
        throw std::invalid_argument("the initial joint angles are outside the joint limits");
    ArmOde ode(plant, controller, limits, band);
    CvodeIntegrator integrator(ode, options.method, options.rtol, options.atol);
    double y[4] = {q0[0], q0[1], qd0[0], qd0[1]};
    integrator.reset(0.0, y);

    const bool torque_free = controller.kind() == ControllerKind::none && plant.friction().viscous.isZero(0.0) &&
                             plant.friction().coulomb.isZero(0.0);
    const double e0 = total_energy(plant, q0, qd0);
    double max_energy_error = 0.0, max_kinetic = 0.0;

    auto record = [&](double t) {
        SimRow row;
        row.t = t;
        row.q = Vec2(y[0], y[1]);
        row.qd = Vec2(y[2], y[3]);
        const Vec2 commanded = controller.torque(t, row.q, row.qd);
        row.tau = ode.saturate(commanded);
        if (commanded != row.tau) result.saturated = true;
        row.qdd = forward_dynamics(plant, row.q, row.qd, row.tau);
        row.x = tip_position(plant, row.q);
        row.xd = jacobian(plant, row.q) * row.qd;
        row.energy = total_energy(plant, row.q, row.qd);
        if (controller.has_reference()) {
            const TrajectorySample ref = controller.reference(t);
            row.q_ref = ref.q;
            row.x_ref = tip_position(plant, ref.q);
            row.e_xy = (row.x - row.x_ref).norm();
            result.max_e_xy = std::max(result.max_e_xy, row.e_xy);
            result.max_joint_error = result.max_joint_error.cwiseMax((row.q - row.q_ref).cwiseAbs());
        }
        max_energy_error = std::max(max_energy_error, std::abs(row.energy - e0));
        max_kinetic = std::max(max_kinetic, kinetic_energy(plant, row.q, row.qd));
        ++result.row_count;
        result.last_time = t;
        sink(row);
    };

    const TimeGrid grid(options.duration, options.rate);
    // Where the commanded torque is not smooth, the integration stops exactly and restarts the method,
    // so that no step (and no multistep history) straddles the kink.
    // Breakpoints closer than 1e-9 s (relative) to the one before are one: CVODE cannot stop twice there.
    std::vector<double> breaks;
    if (options.restart_at_breakpoints)
        for (double b : controller.breakpoints())
            if (b > 0.0 && b < options.duration && (breaks.empty() || b > breaks.back() + 1e-9 * std::max(1.0, b)))
                breaks.push_back(b);
    size_t next_break = 0;
    // A root (a joint past its limit) ends the run: the event, and true.
    auto stop_at = [&](const CvodeIntegrator::Outcome outcome, double t, const int* signs) {
        if (outcome != CvodeIntegrator::Outcome::root) return false;
        for (int i = 0; i < 4; ++i) {
            if (signs[i] == 0) continue;
            const int joint = i / 2;
            const double position = i % 2 == 0 ? plant.q_min()[joint] : plant.q_max()[joint];
            result.limit_event = JointLimitEvent{t, joint, position, y[2 + joint]};
            break;
        }
        return true;
    };
    record(0.0);
    try {
        // The solver never steps past the next breakpoint (or the end); there it restarts, with the next
        // as its stop (a stop time stays set across CVODE's re-initialisation: one is always set).
        auto next_stop = [&] { return next_break < breaks.size() ? breaks[next_break] : options.duration; };
        if (!breaks.empty()) integrator.set_stop_time(next_stop());
        auto pass_break = [&](double t) {
            integrator.restart(t, y);
            ++next_break;
            integrator.set_stop_time(next_stop());
        };
        const double gap = 1e-9;  // relative: a breakpoint this close to an output time is at it
        // A loop too stiff or too fast to follow (gains of 1e12) would take hours: a budget of steps.
        const long budget = static_cast<long>(std::max(1.0e6, kStepsPerSecond * options.duration));
        auto within_budget = [&] {
            if (integrator.steps() > budget)
                throw IntegratorFailure("more than " + std::to_string(budget) + " integration steps for " +
                                         format_significant(options.duration) +
                                         " s of motion: is the closed loop too stiff or too fast to follow (simulate.gains)?");
        };
        bool stopped = false;
        for (long k = 1; k < grid.rows() && !stopped; ++k) {
            const double t_out = grid.at(k);
            double t = 0.0;
            int signs[4] = {0, 0, 0, 0};
            while (!stopped && next_break < breaks.size() && breaks[next_break] < t_out - gap * std::max(1.0, t_out)) {
                const double b = breaks[next_break];
                if (integrator.current_time() >= b * (1.0 - gap)) {  // a step already ended on it
                    integrator.state_at(b, y);
                    pass_break(b);
                    continue;
                }
                const auto outcome = integrator.advance(b, t, y, signs);
                if ((stopped = stop_at(outcome, t, signs))) record(t);
                else pass_break(t);
            }
            if (stopped) break;
            const bool on_break =
                next_break < breaks.size() && breaks[next_break] <= t_out + gap * std::max(1.0, t_out);
            CvodeIntegrator::Outcome outcome = CvodeIntegrator::Outcome::reached;
            if (on_break && integrator.current_time() >= breaks[next_break] * (1.0 - gap)) {
                integrator.state_at(breaks[next_break], y);
                t = breaks[next_break];
            } else {
                outcome = integrator.advance(on_break ? breaks[next_break] : t_out, t, y, signs);
            }
            if (on_break && !stop_at(outcome, t, signs)) t = t_out;  // the output time is the breakpoint's
            record(t);
            stopped = stop_at(outcome, t, signs);
            if (on_break && !stopped) pass_break(t);
            within_budget();
        }
    } catch (const IntegratorFailure& e) {
        result.error = e.what();
    }
    result.stats = integrator.stats();
    if (torque_free) result.energy_drift = max_energy_error / std::max({std::abs(e0), max_kinetic, 1e-300});
    result.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    return result;
}

}  // namespace scarasim
