#include "scarasim/app/run.hpp"

#include <filesystem>
#include <limits>
#include <ostream>
#include <sstream>

#include "scarasim/model/dynamics.hpp"
#include "scarasim/motion/motion_geometry.hpp"
#include "scarasim/core/error.hpp"
#include "scarasim/io/output_files.hpp"
#include "scarasim/io/output_folder.hpp"
#include "scarasim/io/plots.hpp"
#include "scarasim/io/task_file.hpp"
#include "scarasim/version.hpp"

namespace scarasim {

namespace {

std::vector<double> vec(const Vec2& v) { return {v[0], v[1]}; }

// x, y are FK of q on every row. Where a path point is out of reach, q is the nearest pose and the rates
// and torques are left empty (they describe nothing); `reachable` is 0 where the robot cannot be at the
// planned point within its joint limits.
void write_plan_csv(const std::string& path, const RobotModel& model, const std::vector<PlanRow>& rows) {
    CsvWriter csv(path, {"t", "q1", "q2", "qd1", "qd2", "qdd1", "qdd2", "tau1", "tau2", "x", "y", "xd", "yd", "det_j",
                         "reachable"});
    constexpr double empty = std::numeric_limits<double>::quiet_NaN();
    for (const PlanRow& r : rows) {
        const TrajectorySample& s = r.sample;
        if (s.solvable) {
            csv.row({s.t, s.q[0], s.q[1], s.qd[0], s.qd[1], s.qdd[0], s.qdd[1], r.tau[0], r.tau[1], s.x[0], s.x[1],
                     s.xd[0], s.xd[1], r.det_j, s.reachable ? 1.0 : 0.0});
        } else {
            const Vec2 x = tip_position(model, s.q);
            csv.row({s.t, s.q[0], s.q[1], empty, empty, empty, empty, empty, empty, x[0], x[1], empty, empty, r.det_j, 0.0});
        }
    }
    csv.commit();
}

void write_sim_csv(const std::string& path, const SimulationResult& sim, bool with_reference) {
    std::vector<std::string> columns = {"t", "q1", "q2", "qd1", "qd2", "qdd1", "qdd2", "tau1", "tau2",
                                        "x", "y", "xd", "yd", "energy"};
    if (with_reference) columns.insert(columns.end(), {"q1_ref", "q2_ref", "x_ref", "y_ref", "e_xy"});
    CsvWriter csv(path, columns);
    std::vector<double> values;
    for (const SimRow& r : sim.rows) {
        values = {r.t, r.q[0], r.q[1], r.qd[0], r.qd[1], r.qdd[0], r.qdd[1], r.tau[0], r.tau[1],
                  r.x[0], r.x[1], r.xd[0], r.xd[1], r.energy};
        if (with_reference) values.insert(values.end(), {r.q_ref[0], r.q_ref[1], r.x_ref[0], r.x_ref[1], r.e_xy});
        csv.row(values);
    }
    csv.commit();
}

void write_robot(JsonWriter& j, const RobotParameters& p) {
    j.begin_object("robot").value("name", p.name).begin_array("links");
    for (const Link& l : p.links)
        j.begin_object().value("length", l.length).value("com", l.com).value("mass", l.mass).value("inertia", l.inertia).end_object();
    j.end_array()
        .numbers("gravity", vec(p.gravity))
        .value("payload", p.payload)
        .numbers("joint_limits_min", vec(p.q_min))
        .numbers("joint_limits_max", vec(p.q_max));
    auto optional = [&](const char* key, const std::optional<Vec2>& v) {
        if (v) j.numbers(key, vec(*v));
        else j.null(key);
    };
    optional("max_velocity", p.max_velocity);
    optional("max_acceleration", p.max_acceleration);
    optional("max_torque", p.max_torque);
    j.begin_object("friction")
        .numbers("viscous", vec(p.friction.viscous))
        .numbers("coulomb", vec(p.friction.coulomb))
        .value("smoothing", p.friction.coulomb_smoothing)
        .end_object()
        .end_object();
}

void write_plots(JsonWriter& j, const PlotsOutcome& plots) {
    j.begin_object("plots").value("status", plots.status);
    if (!plots.reason.empty()) j.value("reason", plots.reason);
    if (plots.status == "ok") {
        j.begin_array("files");
        for (const std::string& f : plots.files) j.value("", f);
        j.end_array();
    }
    j.end_object();
}

void write_summary(const std::string& path, const Task& task, const RunResult& result, const Controller* controller,
                   const SimulationOptions* sim_options) {
    AtomicFile file(path);
    JsonWriter j(file.stream());
    j.begin_object()
        .value("scarasim_version", kVersion)
        .value("task", task.name)
        .value("file", task.file)
        .value("status", result.status)
        .value("exit_code", result.exit_code);
    if (!result.error.empty()) j.value("error", result.error);
    j.value("units", "SI; angles in rad");
    write_robot(j, task.robot);
    if (result.plan) {
        // The figures of a plan are true only of a feasible one: an infeasible plan's are null.
        const PlanReport& p = *result.plan;
        const PlanMetrics& m = p.metrics;
        const bool f = p.feasible();
        auto figure = [&](const char* key, double v) {
            if (f) j.value(key, v);
            else j.null(key);
        };
        auto figures = [&](const char* key, const Vec2& v) {
            if (f) j.numbers(key, vec(v));
            else j.null(key);
        };
        j.begin_object("plan");
        figure("duration", m.duration);
        j.value("segments", static_cast<long>(task.motion.size()));
        figure("path_length", m.path_length);
        figures("peak_qd", m.peak_qd);
        figures("peak_qdd", m.peak_qdd);
        figures("peak_tau", m.peak_tau);
        figures("rms_tau", m.rms_tau);
        figures("peak_power", m.peak_power);
        figures("energy", m.energy);
        figure("min_abs_det_j", m.min_abs_det_j);
        j.value("feasible", f).begin_array("violations");
        for (const Violation& v : p.violations) {
            j.begin_object()
                .value("kind", to_string(v.kind))
                .value("segment", v.motion)
                .value("line", task.line_of(motion_key(static_cast<size_t>(v.motion))));
            if (v.joint >= 0) j.value("joint", v.joint + 1);
            j.value("time", v.time)
                .value("time_end", v.time_end)
                .value("time_worst", v.worst_time)
                .value("value", v.value)
                .value("limit", v.limit)
                .numbers("point", vec(v.point))
                .value("message", task.describe(v))
                .end_object();
        }
        j.end_array().end_object();
    }
    if (result.simulation && controller && sim_options) {
        const SimulationResult& s = *result.simulation;
        j.begin_object("simulation")
            .value("controller", to_string(controller->kind()))
            .value("method", to_string(sim_options->method))
            .value("rtol", sim_options->rtol)
            .value("atol", sim_options->atol)
            .value("duration", sim_options->duration)
            .value("simulated_until", s.rows.empty() ? 0.0 : s.rows.back().t)
            .value("rows", static_cast<long>(s.rows.size()))
            .value("steps", s.stats.steps)
            .value("rhs_evaluations", s.stats.rhs_evaluations)
            .value("jacobian_evaluations", s.stats.jacobian_evaluations)
            .value("error_test_failures", s.stats.error_test_failures);
        if (controller->has_reference()) j.value("max_e_xy", s.max_e_xy).numbers("max_joint_error", vec(s.max_joint_error));
        else j.null("max_e_xy").null("max_joint_error");
        if (s.energy_drift) j.value("energy_drift", *s.energy_drift);
        else j.null("energy_drift");
        j.value("torque_saturated", s.saturated);
        if (s.limit_event)
            j.begin_object("joint_limit_event")
                .value("time", s.limit_event->time)
                .value("joint", s.limit_event->joint + 1)
                .value("position", s.limit_event->position)
                .value("velocity", s.limit_event->velocity)
                .end_object();
        j.value("wall_time", s.wall_time).end_object();
    }
    write_plots(j, result.plots);
    j.end_object();
    file.commit();
}

// The summary of a task file that could not be read: nothing stale beside it claims "ok".
void write_unreadable_summary(const std::string& path, const std::string& task_file, const RunResult& result) {
    AtomicFile file(path);
    JsonWriter j(file.stream());
    j.begin_object()
        .value("scarasim_version", kVersion)
        .null("task")
        .value("file", task_file)
        .value("status", result.status)
        .value("exit_code", result.exit_code)
        .value("error", result.error);
    write_plots(j, result.plots);
    j.end_object();
    file.commit();
}

std::string fmt(double v, int digits = 4) {
    std::ostringstream out;
    out.precision(digits);
    out << v;
    return out.str();
}

void print_plan_report(std::ostream& log, const Task& task, const PlanReport& report) {
    if (!report.feasible()) {
        for (const Violation& v : report.violations) log << "plan: " << task.describe(v) << "\n";
        log << "plan: infeasible: no figures (they would describe a motion the robot cannot make)\n";
        return;
    }
    const PlanMetrics& p = report.metrics;
    log << "plan: " << fmt(p.duration) << " s, tip path " << fmt(p.path_length) << " m, peak |qd| "
        << fmt(rad_to_deg(p.peak_qd[0])) << ", " << fmt(rad_to_deg(p.peak_qd[1])) << " deg/s, peak |tau| "
        << fmt(p.peak_tau[0]) << ", " << fmt(p.peak_tau[1]) << " N m, min |det J| " << fmt(p.min_abs_det_j) << " m^2\n";
    log << "motor sizing: cycle " << fmt(p.duration) << " s; joint 1 / 2: peak |tau| " << fmt(p.peak_tau[0]) << " / "
        << fmt(p.peak_tau[1]) << " N m, RMS tau " << fmt(p.rms_tau[0]) << " / " << fmt(p.rms_tau[1])
        << " N m, peak speed " << fmt(rad_to_deg(p.peak_qd[0])) << " / " << fmt(rad_to_deg(p.peak_qd[1]))
        << " deg/s, peak power " << fmt(p.peak_power[0]) << " / " << fmt(p.peak_power[1]) << " W, energy "
        << fmt(p.energy[0]) << " / " << fmt(p.energy[1]) << " J per cycle\n";
    log << "plan: feasible\n";
}

std::string infeasible_message(const Task& task, const PlanReport& report) {
    std::string message = "plan infeasible: " + task.describe(report.violations.front());
    if (report.violations.size() > 1) message += " (and " + std::to_string(report.violations.size() - 1) + " more)";
    return message;
}

}  // namespace

TaskPlan plan_task(const Task& task, const RobotModel& model) {
    TaskPlan p;
    p.start_q = task.in_file([&] { return resolve_start(model, task.start); });
    if (task.motion.empty()) return p;
    p.trajectory = task.in_file([&] { return plan_motion(model, p.start_q, task.motion); });
    const double rows = p.trajectory->duration() * task.simulate.integration.rate;
    if (rows > kMaxOutputRows)
        throw task.error("simulate.rate", "the plan lasts " + format_significant(p.trajectory->duration()) + " s: at this rate " +
                                              format_significant(rows) + " rows, more than " + format_number(kMaxOutputRows));
    p.rows = sample_plan(*p.trajectory, model, task.simulate.integration.rate);
    p.report = check_plan(*p.trajectory, model);
    return p;
}

std::string output_dir_of(const Task& task, const std::string& override_dir) {
    if (!override_dir.empty()) return override_dir;
    if (task.output.dir) return *task.output.dir;
    return "out/" + task.name;
}

RunResult check_task(const Task& task, std::ostream& log) {
    RunResult result;
    const RobotModel model(task.robot);
    const TaskPlan planned = plan_task(task, model);
    if (planned.trajectory) {
        result.plan = planned.report;
        print_plan_report(log, task, planned.report);
        if (!planned.report.feasible()) {
            result.exit_code = 1;
            result.status = "failed";
            result.error = infeasible_message(task, planned.report);
        }
    } else {
        log << "plan: no motion; start pose (" << fmt(rad_to_deg(planned.start_q[0])) << ", "
            << fmt(rad_to_deg(planned.start_q[1])) << ") deg\n";
    }
    return result;
}

RunResult run_task(const Task& task, const RunOptions& options, std::ostream& log) {
    RunResult result;
    result.output_dir = output_dir_of(task, options.output_dir);
    // Held until the end: no other scarasim process writes here meanwhile. Cleared before anything is
    // written, summary.json first, so that a killed run leaves no summary beside a partial set.
    std::optional<OutputFolder> held;
    try {
        held.emplace(result.output_dir, options.wait_for_folder ? OutputFolder::Wait::yes : OutputFolder::Wait::no,
                     options.warnings);
    } catch (const InputError& e) {
        if (options.output_dir.empty() && task.output.dir) throw task.error("output.dir", e.message());
        throw;
    }
    OutputFolder& folder = *held;
    folder.clear(run_output_names(), run_helper_names());
    auto warn = [&](const std::string& message) {
        if (options.warnings) *options.warnings << "scarasim: warning: " << message << "\n" << std::flush;
    };
    const bool plots_on = options.plots && task.output.plots;
    if (options.animate && !plots_on)
        warn(std::string("--animate has no effect: plots are off (") + (options.plots ? "output.plots: false" : "--no-plots") + ")");
    bool outputs_failed = false;  // an output could not be written (disk full): no plots then

    const RobotModel model(task.robot);
    std::optional<Controller> controller;
    SimulationOptions sim_options;
    PlotInput plot;
    plot.model = &model;
    plot.title = task.name;
    auto fail = [&](int code, const std::string& message) {
        result.exit_code = code;
        result.status = "failed";
        result.error = message;
    };
    TaskPlan planned;
    try {
        planned = plan_task(task, model);
        plot.start_q = planned.start_q;
        if (planned.trajectory) {
            result.plan = planned.report;
            plot.trajectory = &*planned.trajectory;
            plot.plan_rows = &planned.rows;
            plot.report = &*result.plan;
            write_plan_csv(folder.file("plan.csv"), model, planned.rows);
            if (!options.quiet) print_plan_report(log, task, planned.report);
        }
        if (result.plan && !result.plan->feasible()) {
            fail(1, infeasible_message(task, *result.plan));
        } else {
            const RobotModel controller_model(task.simulate.controller_robot.value_or(task.robot));
            const Vec2 q0 = task.simulate.initial_q.value_or(planned.start_q);
            const Vec2 qd0 = task.simulate.initial_qd.value_or(task.start_qd);
            if (!within_joint_limits(model, q0))
                throw task.locate(TaskFailure("simulate.initial.q", "the initial joint angles are outside the joint limits"));
            controller.emplace(task.simulate.controller, controller_model, task.simulate.kp, task.simulate.kd,
                               planned.trajectory ? &*planned.trajectory : nullptr, planned.start_q);
            sim_options = task.simulate.integration;
            sim_options.duration = task.simulate.duration.value_or(planned.trajectory ? planned.trajectory->duration() : 0.0);
            if (!(sim_options.duration > 0.0))
                throw task.error("simulate.duration", "the plan has zero duration; give simulate.duration [s]");
            result.simulation = simulate(model, *controller, q0, qd0, sim_options);
            const SimulationResult& sim = *result.simulation;
            write_sim_csv(folder.file("sim.csv"), sim, planned.trajectory.has_value());
            plot.simulation = &sim;
            if (!sim.error.empty()) {
                fail(1, "integrator failure at t = " + fmt(sim.rows.back().t) + " s: " + sim.error);
            } else if (sim.limit_event) {
                const JointLimitEvent& e = *sim.limit_event;
                fail(1, "joint " + std::to_string(e.joint + 1) + " reached its limit " + fmt(rad_to_deg(e.position)) +
                            " deg at t = " + fmt(e.time, 9) + " s with velocity " + fmt(rad_to_deg(e.velocity)) + " deg/s");
            }
            if (!options.quiet) {
                log << "simulation: " << to_string(task.simulate.controller) << ", " << sim.rows.size() << " rows to t = "
                    << fmt(sim.rows.back().t) << " s, " << sim.stats.steps << " steps, " << sim.stats.rhs_evaluations
                    << " rhs evaluations";
                if (controller->has_reference()) log << ", max tip error " << fmt(sim.max_e_xy) << " m";
                if (sim.energy_drift) log << ", energy drift " << fmt(*sim.energy_drift);
                log << "\n";
            }
        }
    } catch (...) {
        const ErrorOutcome o = outcome_of(std::current_exception());
        fail(o.exit_code, o.message);
        try {
            throw;
        } catch (const OutputError&) {
            outputs_failed = true;
        } catch (...) {
        }
    }
    if (result.exit_code == 2) {  // bad input: no CSV of it stays, whatever was written before the error
        for (const char* name : {"plan.csv", "sim.csv"}) folder.remove(name);
    }
    // Plots before the summary, so that it says what became of them. A plot that cannot be drawn does
    // not fail the run: its CSVs and summary are what it is for.
    if (!plots_on) {
        result.plots = {"disabled", options.plots ? "output.plots is false" : "--no-plots", {}};
    } else if (result.exit_code == 2) {
        result.plots = {"skipped", "the task is invalid", {}};
    } else if (outputs_failed) {
        result.plots = {"skipped", "the other outputs could not be written", {}};
    } else {
        try {
            plot.animate = options.animate;
            result.plots = {"ok", "", render_run_plots(plot, result.output_dir)};
        } catch (const GnuplotError& e) {
            result.plots = {"skipped", e.what(), {}};
            warn("plots skipped: " + result.plots.reason);
        } catch (...) {  // the plots cannot be written (disk full): the run cannot be done
            const ErrorOutcome o = outcome_of(std::current_exception());
            result.plots = {"skipped", o.message, {}};
            if (result.exit_code == 0) fail(o.exit_code, o.message);
        }
    }
    try {
        write_summary(folder.file("summary.json"), task, result, controller ? &*controller : nullptr, &sim_options);
    } catch (...) {
        const ErrorOutcome o = outcome_of(std::current_exception());
        if (result.exit_code == 0) fail(o.exit_code, o.message);
    }
    if (!options.quiet) {
        if (result.exit_code == 0) log << "ok: outputs in " << result.output_dir << "\n";
    }
    return result;
}

RunResult run_file(const std::string& file, const RunOptions& options, std::ostream& log, std::ostream& warnings) {
    RunOptions with_warnings = options;
    with_warnings.warnings = &warnings;
    std::optional<Task> task;
    try {
        task.emplace(load_task(file));
    } catch (...) {
        RunResult result;
        const ErrorOutcome o = outcome_of(std::current_exception());
        result.exit_code = o.exit_code;
        result.status = "failed";
        result.error = o.message;
        result.plots = {"skipped", "the task file could not be read", {}};
        if (!options.output_dir.empty()) {
            // The folder is known only from -o. Its old outputs would look like this task's: they go, and
            // a summary says why. The task's error is the one reported; a folder that cannot be used
            // (not a folder, disk full) shows once the task reads.
            result.output_dir = options.output_dir;
            try {
                OutputFolder folder(options.output_dir, OutputFolder::Wait::yes, &warnings);
                folder.clear(run_output_names(), run_helper_names());
                write_unreadable_summary(folder.file("summary.json"), file, result);
            } catch (...) {
            }
        }
        return result;
    }
    return run_task(*task, with_warnings, log);
}

}  // namespace scarasim
