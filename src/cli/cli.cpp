#include "cli.hpp"

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>
#include <ostream>
#include <string>

#include "scarasim/model/dynamics.hpp"
#include "scarasim/core/error.hpp"
#include "scarasim/model/kinematics.hpp"
#include "scarasim/app/batch.hpp"
#include "scarasim/app/compare.hpp"
#include "scarasim/io/output_files.hpp"
#include "scarasim/io/plots.hpp"
#include "scarasim/model/presets.hpp"
#include "scarasim/app/run.hpp"
#include "scarasim/io/task_file.hpp"
#include "scarasim/version.hpp"
#include "scarasim/model/workspace.hpp"

#include <unistd.h>

namespace scarasim {

namespace {

std::string fixed(double value, int significant = 10) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.*g", significant, value);
    return buffer;
}

std::string pair(const Vec2& v, int significant = 10) {
    return "(" + fixed(v[0], significant) + ", " + fixed(v[1], significant) + ")";
}

// --robot P (a preset name) or --task T (the robot of a task file); the default preset otherwise.
struct RobotChoice {
    std::string preset, task;

    void add_to(CLI::App& command) {
        auto* robot = command.add_option("--robot", preset, "robot preset (see 'scarasim presets'); default " +
                                                                default_preset_name());
        command.add_option("--task", task, "use the robot of this task file")->excludes(robot);
    }

    RobotModel model() const {
        if (!task.empty()) return RobotModel(load_task(task).robot);
        const std::string name = preset.empty() ? default_preset_name() : preset;
        auto parameters = find_preset(name);
        if (!parameters) {
            std::string names;
            for (const Preset& p : presets()) names += (names.empty() ? "" : ", ") + p.name;
            throw InputError("--robot", "unknown preset '" + name + "'; expected one of " + names);
        }
        return RobotModel(*parameters);
    }
};

int command_fk(const RobotChoice& robot, const Vec2& angles, bool radians, std::ostream& out) {
    if (!angles.allFinite()) throw InputError("fk", "joint angles must be finite numbers");
    const RobotModel model = robot.model();
    const Vec2 q = radians ? angles : deg_to_rad(angles);
    const ArmPose pose = forward_kinematics(model, q);
    out << "robot        " << model.parameters().name << "\n"
        << "q            " << pair(rad_to_deg(q)) << " deg = " << pair(q) << " rad\n"
        << "elbow        " << pair(pose.elbow) << " m\n"
        << "tip          " << pair(pose.tip) << " m\n"
        << "det J        " << fixed(jacobian_determinant(model, q)) << " m^2\n"
        << "in limits    " << (within_joint_limits(model, q) ? "yes" : "no") << "\n";
    return 0;
}

int command_ik(const RobotChoice& robot, const Vec2& point, const std::string& elbow, std::ostream& out) {
    if (!point.allFinite()) throw InputError("ik", "point coordinates must be finite numbers");
    const RobotModel model = robot.model();
    out << "robot   " << model.parameters().name << "   point " << pair(point) << " m   reach "
        << fixed(model.inner_radius()) << " .. " << fixed(model.reach()) << " m\n";
    bool any_ok = false;
    for (const IkSolution& s : inverse_kinematics(model, point)) {
        if (elbow != "both" && elbow != to_string(s.elbow)) continue;
        any_ok = any_ok || s.ok();
        out << (s.elbow == Elbow::righty ? "righty  " : "lefty   ");
        if (s.status == IkStatus::beyond_reach || s.status == IkStatus::inside_inner_hole)
            out << "unreachable: " << s.describe() << "\n";
        else
            out << "q = " << pair(rad_to_deg(s.q)) << " deg   " << (s.ok() ? "ok" : s.describe()) << "\n";
    }
    return any_ok ? 0 : 1;
}

int command_presets(std::ostream& out) {
    for (const Preset& preset : presets()) {
        const RobotParameters& p = preset.parameters;
        out << preset.name << (preset.name == default_preset_name() ? " (default)" : "") << "\n"
            << "  " << preset.description << "\n";
        for (int i = 0; i < 2; ++i) {
            const Link& l = p.links[static_cast<size_t>(i)];
            out << "  link " << i + 1 << ": length " << fixed(l.length) << " m, com " << fixed(l.com)
                << " m, mass " << fixed(l.mass) << " kg (assumed), inertia " << fixed(l.inertia, 6)
                << " kg m^2 (assumed, uniform rod m L^2/12)\n";
        }
        out << "  joint limits: " << pair(rad_to_deg(Vec2(p.q_min[0], p.q_max[0]))) << " deg, "
            << pair(rad_to_deg(Vec2(p.q_min[1], p.q_max[1]))) << " deg\n";
        if (p.max_velocity) out << "  max velocity: " << pair(rad_to_deg(*p.max_velocity)) << " deg/s\n";
        out << "  gravity: " << pair(p.gravity) << " m/s^2 (horizontal plane), payload " << fixed(p.payload)
            << " kg (rated 3, max 6)\n";
    }
    return 0;
}

int command_envelope(const RobotChoice& robot, const std::string& png, const std::string& csv, std::ostream& out) {
    // "-" is standard output: the data alone goes there, the report to the error stream.
    if (png == "-" && csv == "-") throw InputError("--csv", "only one of -o and --csv can be '-' (standard output)");
    // Targets are checked before anything is computed: a folder, a disk or a socket is refused.
    if (!csv.empty()) OutputTarget::of(csv);
    if (!png.empty()) OutputTarget::of(png);
    std::ostream& report = png == "-" || csv == "-" ? std::cerr : out;
    const RobotModel model = robot.model();
    const EnvelopeGrid grid = compute_envelope(model, 401);
    double area[4] = {0, 0, 0, 0};
    for (unsigned char c : grid.cells) area[c] += grid.step * grid.step;
    report << "robot " << model.parameters().name << ": reach " << fixed(model.inner_radius(), 6) << " .. "
           << fixed(model.reach(), 6) << " m\n"
           << "reachable area: both elbows " << fixed(area[3], 4) << " m^2, righty only " << fixed(area[1], 4)
           << " m^2, lefty only " << fixed(area[2], 4) << " m^2 (grid " << grid.n << " x " << grid.n << ")\n";
    if (!csv.empty()) {
        CsvWriter w(csv, {"elbow", "edge", "q1", "q2", "x", "y"});
        for (const EnvelopeCurve& c : envelope_boundary(model))
            for (size_t k = 0; k < c.q.size(); ++k)
                w.row({double(c.elbow + 1), double(c.edge + 1), c.q[k][0], c.q[k][1], c.points[k].x(), c.points[k].y()});
        w.commit();
        report << "boundary curves: " << csv << "\n";
    }
    if (!png.empty()) {
        render_envelope_plot(model, png);
        report << "plot: " << png << "\n";
    }
    return 0;
}

int command_run(const std::string& file, const RunOptions& options, std::ostream& out, std::ostream& err) {
    const RunResult r = run_file(file, options, out, err);
    if (r.exit_code != 0) err << "scarasim: " << (r.exit_code == 2 ? "error: " : "failed: ") << r.error << "\n";
    return r.exit_code;
}

int command_check(const std::string& file, std::ostream& out, std::ostream& err) {
    const Task task = load_task(file);
    const RunResult r = check_task(task, out);
    if (r.exit_code != 0) err << "scarasim: failed: " << r.error << "\n";
    else out << "ok: " << file << " is valid and its plan feasible\n";
    return r.exit_code;
}

int command_compare(const std::string& a, const std::string& b, double rtol, double atol, std::ostream& out,
                    std::ostream& err) {
    if (!(rtol >= 0.0) || !(atol >= 0.0)) throw InputError("--rtol/--atol", "tolerances must be >= 0");
    const CompareResult r = compare_csv(a, b, rtol, atol);
    (r.equal ? out : err) << (r.equal ? "same: " : "different: ") << r.message << "\n";
    return r.equal ? 0 : 1;
}

}  // namespace

int run_cli(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
    CLI::App app{"scarasim: simulator of the planar two-link arm of the ABB IRB 910SC SCARA", "scarasim"};
    app.set_version_flag("--version", std::string("scarasim ") + kVersion);
    app.require_subcommand(1);
    std::function<int()> action;

    RobotChoice fk_robot;
    std::vector<double> fk_angles;
    bool fk_radians = false;
    auto* fk = app.add_subcommand("fk", "forward kinematics: tip and elbow position of joint angles");
    fk->add_option("Q1 Q2", fk_angles, "joint angles (deg unless --rad)")->expected(2)->required();
    fk->add_flag("--rad", fk_radians, "angles are in radians");
    fk_robot.add_to(*fk);
    fk->callback([&] { action = [&] { return command_fk(fk_robot, Vec2(fk_angles[0], fk_angles[1]), fk_radians, out); }; });

    RobotChoice ik_robot;
    std::vector<double> ik_point;
    std::string ik_elbow = "both";
    auto* ik = app.add_subcommand("ik", "inverse kinematics: joint angles of a tip position, both elbows");
    ik->add_option("X Y", ik_point, "tip position [m]")->expected(2)->required();
    ik->add_option("--elbow", ik_elbow, "righty (theta2 >= 0), lefty (theta2 <= 0) or both")
        ->check(CLI::IsMember({"righty", "lefty", "both"}));
    ik_robot.add_to(*ik);
    ik->callback([&] { action = [&] { return command_ik(ik_robot, Vec2(ik_point[0], ik_point[1]), ik_elbow, out); }; });

    std::string run_file;
    RunOptions run_options;
    bool run_no_plots = false;
    auto* run = app.add_subcommand("run", "plan, simulate and write CSV, summary.json and plots of a task");
    run->add_option("TASK", run_file, "task file (.yaml, .yml or .ini)")->required();
    run->add_option("-o,--output", run_options.output_dir, "output folder (default: output.dir, else out/<task name>)");
    run->add_flag("--no-plots", run_no_plots, "write no PNGs");
    run->add_flag("--animate", run_options.animate, "also write arm.gif, an animation of the arm");
    run->add_flag("-q,--quiet", run_options.quiet, "print nothing but errors");
    run->callback([&] {
        action = [&] {
            run_options.plots = !run_no_plots;
            return command_run(run_file, run_options, out, err);
        };
    });

    std::string check_file;
    auto* check = app.add_subcommand("check", "validate and plan a task, print the feasibility report; no simulation");
    check->add_option("TASK", check_file, "task file")->required();
    check->callback([&] { action = [&] { return command_check(check_file, out, err); }; });

    RobotChoice env_robot;
    std::string env_png, env_csv;
    auto* envelope = app.add_subcommand("envelope", "the work envelope: reachable area per elbow, plot and boundary CSV");
    env_robot.add_to(*envelope);
    envelope->add_option("-o,--output", env_png, "PNG file (default envelope.png)");
    envelope->add_option("--csv", env_csv, "CSV of the boundary curves: elbow,edge,q1,q2,x,y");
    envelope->callback([&] {
        action = [&] {
            if (env_png.empty() && env_csv.empty()) env_png = "envelope.png";
            return command_envelope(env_robot, env_png, env_csv, out);
        };
    });

    std::vector<std::string> batch_files;
    BatchOptions batch_options;
    std::string shard;
    bool batch_plots = false;
    auto* batch = app.add_subcommand("batch", "run many tasks, in parallel, into one sub-folder each, with batch.csv");
    batch->add_option("TASK", batch_files, "task files")->required();
    batch->add_option("-j,--jobs", batch_options.jobs, "tasks at once (default 1)")->check(CLI::Range(1, 256));
    batch->add_option("-o,--output", batch_options.output_dir, "output folder (default out)");
    batch->add_option("--shard", shard, "i/N: run only the i-th of N interleaved shares of the tasks (1 <= i <= N)");
    batch->add_flag("--plots", batch_plots, "write the PNGs of every task too");
    batch->callback([&] {
        action = [&] {
            if (!shard.empty()) parse_shard(shard, batch_options);
            batch_options.plots = batch_plots;
            batch_options.progress = isatty(2) != 0;
            return run_batch(batch_files, batch_options, out, err);
        };
    });

    std::vector<std::string> compare_files;
    double compare_rtol = 1e-9, compare_atol = 1e-12;
    auto* compare = app.add_subcommand("compare", "compare two CSV files numerically (exit 1 when they differ)");
    compare->add_option("A B", compare_files, "the two CSV files")->expected(2)->required();
    compare->add_option("--rtol", compare_rtol, "relative tolerance (default 1e-9)");
    compare->add_option("--atol", compare_atol, "absolute tolerance (default 1e-12)");
    compare->callback([&] {
        action = [&] { return command_compare(compare_files[0], compare_files[1], compare_rtol, compare_atol, out, err); };
    });

    auto* list = app.add_subcommand("presets", "list the robot presets and their parameters");
    list->callback([&] { action = [&] { return command_presets(out); }; });

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int code = app.exit(e, out, err);
        return code == 0 ? 0 : 2;
    }
    try {
        return action();
    } catch (...) {
        const ErrorOutcome o = outcome_of(std::current_exception());
        err << "scarasim: " << (o.exit_code == 2 ? "error: " : "failed: ") << o.message << "\n";
        return o.exit_code;
    }
}

}  // namespace scarasim
