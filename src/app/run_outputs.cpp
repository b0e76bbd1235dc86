#include "scarasim/app/run_outputs.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <ostream>
#include <sstream>

#include "scarasim/app/analysis_reports.hpp"
#include "scarasim/core/error.hpp"
#include "scarasim/io/output_files.hpp"
#include "scarasim/model/kinematics.hpp"
#include "scarasim/motion/motion_geometry.hpp"
#include "scarasim/version.hpp"

namespace scarasim {

namespace {

void write_columns(JsonWriter& j, const std::string& file, const std::vector<std::string>& columns) {
    j.begin_array(file);
    for (const std::string& c : columns) j.begin_object().value("name", c).value("unit", csv_column_unit(c)).end_object();
    j.end_array();
}

std::vector<double> vec(const Vec2& v) { return {v[0], v[1]}; }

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

}  // namespace

std::string csv_column_unit(const std::string& column) {
    static const std::pair<const char*, const char*> units[] = {
        {"t", "s"},       {"q1", "rad"},     {"q2", "rad"},       {"qd1", "rad/s"},    {"qd2", "rad/s"},
        {"qdd1", "rad/s^2"}, {"qdd2", "rad/s^2"}, {"tau1", "N m"}, {"tau2", "N m"},     {"x", "m"},
        {"y", "m"},       {"xd", "m/s"},     {"yd", "m/s"},       {"det_j", "m^2"},    {"reachable", "1"},
        {"energy", "J"},  {"q1_ref", "rad"}, {"q2_ref", "rad"},   {"x_ref", "m"},      {"y_ref", "m"},
        {"e_xy", "m"},    {"w_m1", "rad/s"}, {"w_m2", "rad/s"},   {"tau_m1", "N m"},   {"tau_m2", "N m"}};
    for (const auto& [name, unit] : units)
        if (column == name) return unit;
    return "";
}

std::string fmt(double v, int digits) {
    std::ostringstream out;
    out.precision(digits);
    out << v;
    return out.str();
}

namespace {
// The columns a drive adds at the end of plan.csv and sim.csv.
const std::vector<std::string> kDriveColumns = {"w_m1", "w_m2", "tau_m1", "tau_m2"};

std::vector<std::string> with_drive_columns(std::vector<std::string> columns) {
    columns.insert(columns.end(), kDriveColumns.begin(), kDriveColumns.end());
    return columns;
}
}  // namespace

const std::vector<std::string>& plan_columns(bool drives) {
    static const std::vector<std::string> plain = {"t",  "q1",   "q2", "qd1", "qd2", "qdd1", "qdd2",     "tau1",
                                                   "tau2", "x", "y",  "xd",  "yd",  "det_j", "reachable"};
    static const std::vector<std::string> driven = with_drive_columns(plain);
    return drives ? driven : plain;
}

std::array<double, 19> plan_row_values(const PlanRow& r, const RobotModel& model) {
    constexpr double empty = std::numeric_limits<double>::quiet_NaN();
    const TrajectorySample& s = r.sample;
    if (s.solvable)
        return {s.t,    s.q[0], s.q[1],   s.qd[0], s.qd[1], s.qdd[0], s.qdd[1], r.tau[0],  r.tau[1],  s.x[0],
                s.x[1], s.xd[0], s.xd[1], r.det_j, s.reachable ? 1.0 : 0.0, r.w_m[0], r.w_m[1], r.tau_m[0], r.tau_m[1]};
    const Vec2 x = tip_position(model, s.q);
    return {s.t, s.q[0], s.q[1], empty, empty, empty, empty, empty, empty, x[0],
            x[1], empty, empty,  r.det_j, 0.0, empty, empty, empty, empty};
}

PlanCsv::PlanCsv(const std::string& path, const RobotModel& model, size_t expected_rows)
    : model_(model), csv_(path, plan_columns(model.has_drives()), expected_rows) {}

void PlanCsv::row(const PlanRow& r) {
    const std::array<double, 19> values = plan_row_values(r, model_);
    csv_.row(values.data(), model_.has_drives() ? 19 : 15);
}

void PlanCsv::commit() { csv_.commit(); }

const std::vector<std::string>& sim_columns(bool with_reference, bool drives) {
    static const std::vector<std::string> plain = {"t", "q1", "q2", "qd1", "qd2", "qdd1", "qdd2", "tau1", "tau2",
                                                   "x", "y",  "xd", "yd",  "energy"};
    static const std::vector<std::string> referenced = [] {
        std::vector<std::string> columns = plain;
        columns.insert(columns.end(), {"q1_ref", "q2_ref", "x_ref", "y_ref", "e_xy"});
        return columns;
    }();
    static const std::vector<std::string> plain_driven = with_drive_columns(plain);
    static const std::vector<std::string> referenced_driven = with_drive_columns(referenced);
    return with_reference ? (drives ? referenced_driven : referenced) : (drives ? plain_driven : plain);
}

size_t sim_row_values(const SimRow& r, bool with_reference, bool drives, std::array<double, 23>& values) {
    size_t n = 0;
    for (double v : {r.t, r.q[0], r.q[1], r.qd[0], r.qd[1], r.qdd[0], r.qdd[1], r.tau[0], r.tau[1], r.x[0], r.x[1], r.xd[0],
                     r.xd[1], r.energy})
        values[n++] = v;
    if (with_reference)
        for (double v : {r.q_ref[0], r.q_ref[1], r.x_ref[0], r.x_ref[1], r.e_xy}) values[n++] = v;
    if (drives)
        for (double v : {r.w_m[0], r.w_m[1], r.tau_m[0], r.tau_m[1]}) values[n++] = v;
    return n;
}

SimCsv::SimCsv(const std::string& path, bool with_reference, size_t expected_rows, bool drives)
    : with_reference_(with_reference), drives_(drives), csv_(path, sim_columns(with_reference, drives), expected_rows) {}

void SimCsv::row(const SimRow& r) {
    std::array<double, 23> values;
    const size_t n = sim_row_values(r, with_reference_, drives_, values);
    csv_.row(values.data(), n);
}

void SimCsv::commit() { csv_.commit(); }

void write_plan_json(JsonWriter& j, const Task& task, const PlanReport& report,
                     const std::function<void(JsonWriter&, const Violation&)>& violation) {
    // The figures of a plan are true only of a feasible one: an infeasible plan's are null.
    const PlanMetrics& m = report.metrics;
    const bool f = report.feasible();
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
    j.begin_array("blended");
    for (int index : report.blended) j.value("", static_cast<long>(index));
    j.end_array();
    figure("path_length", m.path_length);
    figures("peak_qd", m.peak_qd);
    figures("peak_qdd", m.peak_qdd);
    figures("peak_tau", m.peak_tau);
    figures("rms_tau", m.rms_tau);
    figures("peak_power", m.peak_power);
    figures("energy", m.energy);
    figure("min_abs_det_j", m.min_abs_det_j);
    if (report.drives) {
        // The sizing figures of each drive (README "Drive trains"), null for an infeasible plan.
        if (!f) {
            j.null("drives");
        } else {
            j.begin_array("drives");
            for (int k = 0; k < 2; ++k) {
                const DriveSizing& z = (*report.drives)[static_cast<size_t>(k)];
                j.begin_object()
                    .value("joint", k + 1)
                    .value("peak_torque", z.peak_torque)
                    .value("peak_ratio", z.peak_ratio)
                    .value("peak_ratio_speed", z.peak_ratio_speed)
                    .value("peak_ratio_time", z.peak_ratio_time)
                    .value("peak_speed", z.peak_speed)
                    .value("rms_torque", z.rms_torque)
                    .value("rated_torque", z.rated_torque)
                    .value("rms_ratio", z.rms_ratio)
                    .value("peak_power", z.peak_power)
                    .value("mean_power", z.mean_power);
                if (std::isfinite(z.inertia_ratio)) j.value("inertia_ratio", z.inertia_ratio);
                else j.null("inertia_ratio");
                j.value("overheats", z.overheats()).end_object();
            }
            j.end_array();
        }
    }
    j.value("feasible", f).begin_array("violations");
    for (const Violation& v : report.violations) {
        j.begin_object();
        violation(j, v);
        j.end_object();
    }
    j.end_array().end_object();
}

void write_summary(const std::string& path, const Task& task, const RunResult& result, const SimulationSetup* setup) {
    AtomicFile file(path);
    JsonWriter j(file.stream());
    j.begin_object()
        .value("scarasim_version", kVersion)
        .value("task", task.name)
        .value("file", task.file)
        .value("status", result.status())
        .value("exit_code", result.exit_code);
    if (!result.error.empty()) j.value("error", result.error);
    // What batch --resume compares: the task's content (its tree in canonical form, and its name).
    if (!task.hash.empty()) j.value("task_hash", task.hash);
    if (task.sweep) {
        j.begin_object("sweep")
            .value("variant", static_cast<long>(task.sweep->variant))
            .value("variants", static_cast<long>(task.sweep->count))
            .begin_object("values");
        for (const auto& [key, text] : task.sweep->values) j.value(key, text);
        j.end_object().end_object();
    }
    j.value("units", "SI; angles in rad");
    write_robot_json(j, task.robot);
    if (result.plan) {
        write_plan_json(j, task, *result.plan, [&](JsonWriter& w, const Violation& v) {
            w.value("kind", to_string(v.kind))
                .value("segment", v.motion)
                .value("line", task.line_of(motion_key(static_cast<size_t>(v.motion))));
            if (v.joint >= 0) w.value("joint", v.joint + 1);
            if (v.kind == ViolationKind::motor_torque) w.value("motor_speed", v.motor_speed);
            w.value("time", v.time)
                .value("time_end", v.time_end)
                .value("time_worst", v.worst_time)
                .value("value", v.value)
                .value("limit", v.limit)
                .numbers("point", vec(v.point))
                .value("message", task.describe(v));
        });
    }
    if (result.simulation && setup) {
        const Controller* controller = &setup->controller;
        const SimulationOptions* sim_options = &setup->options;
        const SimulationResult& s = *result.simulation;
        j.begin_object("simulation")
            .value("controller", to_string(controller->kind()))
            .value("method", to_string(s.method.method))
            .value("method_setting", to_string(s.method.setting))
            .value("method_reason", s.method.reason)
            .value("fastest_mode", s.method.fastest_mode)
            .value("rtol", sim_options->rtol)
            .value("atol", absolute_tolerance(*sim_options))
            .value("duration", sim_options->duration)
            .value("simulated_until", s.last_time)
            .value("rows", s.row_count)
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
        j.end_object();
    }
    write_plots(j, result.plots);
    // The CSV files written, each with its columns and their units.
    j.begin_object("columns");
    const bool drives = task.robot.drives.has_value();
    if (result.plan) write_columns(j, "plan.csv", plan_columns(drives));
    if (result.simulation) write_columns(j, "sim.csv", sim_columns(result.plan.has_value(), drives));
    j.end_object();
    // The one part that differs between two runs of the same task: how long it took.
    j.begin_object("timing");
    if (result.simulation) j.value("simulation_wall_time", result.simulation->wall_time);
    else j.null("simulation_wall_time");
    j.end_object();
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
        .value("status", result.status())
        .value("exit_code", result.exit_code)
        .value("error", result.error);
    write_plots(j, result.plots);
    j.begin_object("columns").end_object();
    j.begin_object("timing").null("simulation_wall_time").end_object();
    j.end_object();
    file.commit();
}

void print_plan_report(std::ostream& log, const Task& task, const PlanReport& report) {
    if (!report.blended.empty()) {
        log << "plan: blended junctions (no stop):";
        for (size_t k = 0; k < report.blended.size(); ++k)
            log << (k ? ";" : "") << " " << task.motion_label(report.blended[k] - 1) << " -> "
                << task.motion_label(report.blended[k]);
        log << "\n";
    }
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
    if (report.drives)
        for (int k = 0; k < 2; ++k) log << "drive " << k + 1 << ": " << describe_sizing((*report.drives)[static_cast<size_t>(k)]) << "\n";
    log << "plan: feasible\n";
}

std::string simulation_failure(const SimulationResult& sim) {
    if (!sim.error.empty()) return "integrator failure at t = " + fmt(sim.last_time) + " s: " + sim.error;
    if (!sim.limit_event) return "";
    const JointLimitEvent& e = *sim.limit_event;
    return "joint " + std::to_string(e.joint + 1) + " reached its limit " + fmt(rad_to_deg(e.position)) + " deg at t = " +
           fmt(e.time, 9) + " s with velocity " + fmt(rad_to_deg(e.velocity)) + " deg/s";
}

void print_simulation_report(std::ostream& log, const Controller& controller, const SimulationResult& sim) {
    log << "simulation: " << to_string(controller.kind()) << ", " << sim.row_count << " rows to t = "
        << fmt(sim.last_time) << " s, " << sim.stats.steps << " steps, " << sim.stats.rhs_evaluations
        << " rhs evaluations";
    if (controller.has_reference()) log << ", max tip error " << fmt(sim.max_e_xy) << " m";
    if (sim.energy_drift) log << ", energy drift " << fmt(*sim.energy_drift);
    log << "\n";
}

std::string describe_sizing(const DriveSizing& z) {
    constexpr double rpm = 60.0 / (2.0 * kPi);
    return "peak |tau_m| " + fmt(z.peak_torque) + " N m, peak/curve " + fmt(z.peak_ratio) + " at " +
           fmt(z.peak_ratio_speed * rpm) + " rpm (t = " + fmt(z.peak_ratio_time) + " s), peak speed " +
           fmt(z.peak_speed * rpm) + " rpm, RMS tau_m " + fmt(z.rms_torque) + " N m = " + fmt(z.rms_ratio) +
           " of rated " + fmt(z.rated_torque) + " N m" + (z.overheats() ? " (OVERHEATS)" : "") + ", motor power peak " +
           fmt(z.peak_power) + " W, mean " + fmt(z.mean_power) + " W, inertia ratio J_load/(N^2 J_m) " +
           (std::isfinite(z.inertia_ratio) ? fmt(z.inertia_ratio) : std::string("inf"));
}

std::string overheating_message(const PlanReport& report) {
    const int j = report.overheating_joint();
    if (j < 0) return "";
    const DriveSizing& z = (*report.drives)[static_cast<size_t>(j)];
    return "joint " + std::to_string(j + 1) + " motor overheats: RMS motor torque " + fmt(z.rms_torque) +
           " N m over the repeated cycle against its rated (continuous) " + fmt(z.rated_torque) + " N m (" +
           fmt(100.0 * z.rms_ratio, 4) + " %)";
}

std::string infeasible_message(const Task& task, const PlanReport& report) {
    std::string message = "plan infeasible: " + task.describe(report.violations.front());
    if (report.violations.size() > 1) message += " (and " + std::to_string(report.violations.size() - 1) + " more)";
    return message;
}

}  // namespace scarasim
