#include "cli.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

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
    const ReachRadii radii = reach_radii(model);
    out << "robot   " << model.parameters().name << "   point " << pair(point) << " m   reach "
        << fixed(radii.inner) << " .. " << fixed(radii.outer) << " m\n";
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

int command_envelope(const RobotChoice& robot, const std::string& png, const std::string& csv, bool manipulability,
                     std::ostream& out) {
    // "-" is standard output: the data alone goes there, the report to the error stream.
    if (png == "-" && csv == "-") throw InputError("--csv", "only one of -o and --csv can be '-' (standard output)");
    // Targets are checked before anything is computed: a folder, a disk or a socket is refused.
    if (!csv.empty()) OutputTarget::of(csv);
    if (!png.empty()) OutputTarget::of(png);
    std::ostream& report = png == "-" || csv == "-" ? std::cerr : out;
    const RobotModel model = robot.model();
    const EnvelopeRegions regions = envelope_regions(model);
    const double both = region_area(regions.both);
    const ReachRadii radii = reach_radii(model);
    report << "robot " << model.parameters().name << ": reach " << fixed(radii.inner, 6) << " .. "
           << fixed(radii.outer, 6) << " m\n"
           << "reachable area: both elbows " << fixed(both, 4) << " m^2, righty only " << fixed(region_area(regions.righty) - both, 4)
           << " m^2, lefty only " << fixed(region_area(regions.lefty) - both, 4)
           << " m^2 (polygons of the joint-limit boundary, 0.5 deg steps)\n";
    if (!csv.empty()) {
        CsvWriter w(csv, {"elbow", "edge", "q1", "q2", "x", "y"});
        for (const EnvelopeCurve& c : envelope_boundary(model))
            for (size_t k = 0; k < c.q.size(); ++k)
                w.row({double(c.elbow + 1), double(c.edge + 1), c.q[k][0], c.q[k][1], c.points[k].x(), c.points[k].y()});
        w.commit();
        report << "boundary curves: " << csv << "\n";
    }
    if (manipulability)
        report << "manipulability: |det J| = L1 L2 |sin q2| from 0 (stretched, folded) to " << fixed(model.l1() * model.l2(), 6)
               << " m^2 at q2 = +-90 deg\n";
    if (!png.empty()) {
        if (manipulability) render_manipulability_plot(model, png);
        else render_envelope_plot(model, png);
        report << "plot: " << png << "\n";
    }
    return 0;
}

int command_run(const std::string& file, const RunOptions& options, std::ostream& out, std::ostream& err) {
    const RunResult r = run_file(file, options, out, err);
    if (r.exit_code != 0) err << "scarasim: " << (r.exit_code == 2 ? "error: " : "failed: ") << printable(r.error) << "\n";
    return r.exit_code;
}

int command_check(const std::string& file, std::ostream& out, std::ostream& err) {
    const Task task = load_task(file);
    const RunResult r = check_task(task, out);
    if (r.exit_code != 0) err << "scarasim: failed: " << printable(r.error) << "\n";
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

// ---------------------------------------------------------------- arguments

// A usage error: printed as "scarasim: error: <what>", exit code 2 (it is an InputError without file).
InputError usage(const std::string& message) { return InputError("", message); }

// Optimal string alignment distance (Levenshtein with transpositions): "rnu" is 1 from "run".
size_t edit_distance(const std::string& a, const std::string& b) {
    std::vector<std::vector<size_t>> d(a.size() + 1, std::vector<size_t>(b.size() + 1));
    for (size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
    for (size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
    for (size_t i = 1; i <= a.size(); ++i)
        for (size_t j = 1; j <= b.size(); ++j) {
            const size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
            d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
        }
    return d[a.size()][b.size()];
}

// "; did you mean 'run'?" for the closest of `known` (at most 2 edits, fewer than the word has), else
// "; expected one of: ...".
std::string suggestion(const std::string& word, const std::vector<std::string>& known) {
    std::string best;
    size_t best_distance = 3;
    for (const std::string& k : known) {
        const size_t d = edit_distance(word, k);
        if (d < best_distance && d < std::max<size_t>(word.size(), 2)) best = k, best_distance = d;
    }
    if (!best.empty()) return "; did you mean '" + best + "'?";
    std::string list;
    for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
    return "; expected one of: " + list;
}

// A number given on the command line, parsed strictly: the whole text is one finite decimal number
// (std::from_chars; an optional '+'), so "0x10", "inf", "nan", "1e999", "1,5", " 1" and "" are refused.
double strict_number(const std::string& what, const std::string& text, const std::string& expected) {
    std::string_view s(text);
    if (s.size() > 1 && s[0] == '+' && s[1] != '-' && s[1] != '+') s.remove_prefix(1);
    double value = 0.0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
    if (s.empty() || ec != std::errc() || end != s.data() + s.size() || !std::isfinite(value))
        throw usage(what + ": '" + text + "' is not " + expected);
    return value;
}

long strict_integer(const std::string& what, const std::string& text, long lo, long hi) {
    long value = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (text.empty() || ec != std::errc() || end != text.data() + text.size() || value < lo || value > hi)
        throw usage(what + ": '" + text + "' is not a whole number from " + std::to_string(lo) + " to " + std::to_string(hi));
    return value;
}

// Joint angles beyond this are not joint angles (and q1 + q2 of two such overflows): fk refuses them.
constexpr double kMaxAngleDeg = 1e6;

Vec2 fk_angles(const std::vector<std::string>& args, bool radians) {
    const char* names[2] = {"fk Q1", "fk Q2"};
    Vec2 q;
    for (int k = 0; k < 2; ++k) {
        const std::string unit = radians ? "radians" : "degrees";
        q[k] = strict_number(names[k], args[static_cast<size_t>(k)], "a number of " + unit + " (a finite decimal number such as -90 or 12.5)");
        const double deg = radians ? q[k] * 180.0 / M_PI : q[k];
        if (!(std::abs(deg) <= kMaxAngleDeg))
            throw usage(std::string(names[k]) + ": " + format_number(q[k]) + " " + unit +
                        " is not a plausible joint angle (|q| <= 1e6 deg)");
    }
    return q;
}

Vec2 ik_point(const std::vector<std::string>& args) {
    return Vec2(strict_number("ik X", args[0], "a coordinate in metres (a finite decimal number)"),
                strict_number("ik Y", args[1], "a coordinate in metres (a finite decimal number)"));
}

// The names of a command's options, for "did you mean": --long names only (one letter is no hint).
std::vector<std::string> option_names(const CLI::App& command) {
    std::vector<std::string> names;
    for (const CLI::Option* o : command.get_options()) {
        for (const std::string& l : o->get_lnames()) names.push_back("--" + l);
        for (const std::string& s : o->get_snames()) names.push_back("-" + s);
    }
    return names;
}

// What CLI11 left over (allow_extras): an unknown option or a surplus argument is a usage error.
void refuse_leftovers(const CLI::App& command) {
    std::vector<std::string> left = command.remaining();
    left.erase(std::remove(left.begin(), left.end(), "--"), left.end());  // the end of the options
    if (left.empty()) return;
    const std::string& first = left.front();
    const std::string name = command.get_name();
    if (first.size() > 1 && first[0] == '-') {
        if (name == "fk" || name == "ik")
            if (first.find_first_of("0123456789.") == 1 || first == "-inf" || first == "-nan")
                throw usage(name + ": '" + first + "' is not a finite decimal number");
        const std::string option = first.substr(0, first.find('='));
        std::vector<std::string> known;
        for (const std::string& o : option_names(command))
            if (o.size() > 2) known.push_back(o);
        if (known.empty()) throw usage(name + ": unknown option '" + option + "'; " + name + " takes no options");
        throw usage(name + ": unknown option '" + option + "'" + suggestion(option, known));
    }
    throw usage(name + ": unexpected argument '" + first + "'");
}

// An option's value that starts with '-' is an option given where a value belongs (`run t.yaml -o -q`
// must not make a folder "-q"); `dash_is_stdout`: "-" alone is standard output there.
void require_value(const CLI::App& command, const std::string& option, const std::string& value, bool dash_is_stdout = false) {
    if (command.count(option) == 0) return;
    if (value.empty()) throw usage(command.get_name() + ": " + option + " needs a value, got an empty one");
    if (value[0] == '-' && !(dash_is_stdout && value == "-"))
        throw usage(command.get_name() + ": " + option + " needs a value, got '" + value +
                    "' (an option?); a file or folder whose name starts with '-' can be written ./" + value);
}

const std::vector<std::string> kCommands = {"run", "check", "fk", "ik", "envelope", "batch", "compare", "presets"};

// CLI11's own parse errors, worded for "scarasim: error: ...".
std::string parse_error_message(const CLI::ParseError& e, const std::vector<std::string>& args) {
    std::string what = e.what();
    const std::string command = !args.empty() && std::find(kCommands.begin(), kCommands.end(), args[0]) != kCommands.end()
                                    ? args[0] : std::string();
    if (what == "A subcommand is required") {
        std::string list;
        for (const auto& c : kCommands) list += (list.empty() ? "" : ", ") + c;
        return "a command is required: one of " + list + " (see scarasim --help)";
    }
    return (command.empty() ? "" : command + ": ") + what + " (see scarasim " + (command.empty() ? "" : command + " ") + "--help)";
}

}  // namespace

int run_cli(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
    CLI::App app{"scarasim: simulator of the planar two-link arm of the ABB IRB 910SC SCARA", "scarasim"};
    app.set_version_flag("--version", std::string("scarasim ") + kVersion);
    app.require_subcommand(1);
    app.allow_extras();  // inherited by the commands: what is left over is refused below, with a hint
    std::function<int()> action;

    RobotChoice fk_robot;
    std::vector<std::string> fk_args;
    bool fk_radians = false;
    auto* fk = app.add_subcommand("fk", "forward kinematics: tip and elbow position of joint angles");
    fk->add_option("Q1 Q2", fk_args, "joint angles (deg unless --rad; |q| <= 1e6 deg)")->expected(2)->required();
    fk->add_flag("--rad", fk_radians, "angles are in radians");
    fk_robot.add_to(*fk);
    fk->callback([&] {
        action = [&] { return command_fk(fk_robot, fk_angles(fk_args, fk_radians), fk_radians, out); };
    });

    RobotChoice ik_robot;
    std::vector<std::string> ik_args;
    std::string ik_elbow = "both";
    auto* ik = app.add_subcommand("ik", "inverse kinematics: joint angles of a tip position, both elbows");
    ik->add_option("X Y", ik_args, "tip position [m]")->expected(2)->required();
    ik->add_option("--elbow", ik_elbow, "righty (theta2 >= 0), lefty (theta2 <= 0) or both")
        ->check(CLI::IsMember({"righty", "lefty", "both"}));
    ik_robot.add_to(*ik);
    ik->callback([&] { action = [&] { return command_ik(ik_robot, ik_point(ik_args), ik_elbow, out); }; });

    std::string run_file;
    RunOptions run_options;
    bool run_no_plots = false;
    auto* run = app.add_subcommand("run", "plan, simulate and write CSV, summary.json and plots of a task");
    run->add_option("TASK", run_file, "task file (.yaml, .yml or .ini)")->required();
    run->add_option("-o,--output", run_options.output_dir, "output folder (default: output.dir, else out/<task name>)");
    run->add_flag("--no-plots", run_no_plots, "write no PNGs");
    run->add_flag("--animate", run_options.animate, "also write arm.gif, an animation of the arm in real time");
    std::string animate_speed;
    run->add_option("--animate-speed", animate_speed,
                    "arm.gif plays at this many times real time (> 0, at most 1000; implies --animate)");
    run->add_flag("--velocity-ellipses", run_options.velocity_ellipses,
                  "arm.png also draws the tip velocity ellipses J diag(qd_max) u, |u| = 1, at the poses it shows");
    run->add_flag("-q,--quiet", run_options.quiet, "print nothing but errors");
    run->callback([&] {
        action = [&] {
            run_options.plots = !run_no_plots;
            if (run->count("--animate-speed")) {
                run_options.animate_speed =
                    strict_number("run --animate-speed", animate_speed, "a speed factor (a decimal number > 0, at most 1000)");
                if (!(run_options.animate_speed > 0.0) || run_options.animate_speed > 1000.0)
                    throw usage("run --animate-speed: '" + animate_speed +
                                "' is not a speed factor; expected a decimal number > 0, at most 1000");
                run_options.animate = true;
            }
            return command_run(run_file, run_options, out, err);
        };
    });

    std::string check_file;
    auto* check = app.add_subcommand("check", "validate and plan a task, print the feasibility report; no simulation");
    check->add_option("TASK", check_file, "task file")->required();
    check->callback([&] { action = [&] { return command_check(check_file, out, err); }; });

    RobotChoice env_robot;
    std::string env_png, env_csv;
    bool env_manipulability = false;
    auto* envelope = app.add_subcommand("envelope", "the work envelope: reachable area per elbow, plot and boundary CSV");
    env_robot.add_to(*envelope);
    envelope->add_option("-o,--output", env_png, "PNG file (default envelope.png, or manipulability.png with --manipulability)");
    envelope->add_option("--csv", env_csv, "CSV of the boundary curves: elbow,edge,q1,q2,x,y");
    envelope->add_flag("--manipulability", env_manipulability,
                       "the PNG shows |det J| over the reachable area, per elbow (default manipulability.png)");
    envelope->callback([&] {
        action = [&] {
            if (env_png.empty() && (env_csv.empty() || env_manipulability))
                env_png = env_manipulability ? "manipulability.png" : "envelope.png";
            return command_envelope(env_robot, env_png, env_csv, env_manipulability, out);
        };
    });

    std::vector<std::string> batch_files;
    BatchOptions batch_options;
    std::string shard;
    bool batch_plots = false;
    auto* batch = app.add_subcommand("batch", "run many tasks, in parallel, into one sub-folder each, with batch.csv");
    batch->add_option("TASK", batch_files, "task files")->required();
    std::string batch_jobs;
    batch->add_option("-j,--jobs", batch_jobs, "tasks at once, 1 to 256 (default 1)");
    batch->add_option("-o,--output", batch_options.output_dir, "output folder (default out)");
    batch->add_option("--shard", shard, "i/N: run only the i-th of N interleaved shares of the tasks (1 <= i <= N)");
    batch->add_flag("--plots", batch_plots, "write the PNGs of every task too");
    batch->callback([&] {
        action = [&] {
            if (!batch_jobs.empty()) batch_options.jobs = static_cast<int>(strict_integer("batch -j", batch_jobs, 1, 256));
            if (batch->count("--shard")) parse_shard(shard, batch_options);
            batch_options.plots = batch_plots;
            batch_options.progress = isatty(2) != 0;
            return run_batch(batch_files, batch_options, out, err);
        };
    });

    std::vector<std::string> compare_files;
    std::string compare_rtol = "1e-9", compare_atol = "1e-12";
    auto* compare = app.add_subcommand("compare", "compare two CSV files numerically (exit 1 when they differ)");
    compare->add_option("A B", compare_files, "the two CSV files")->expected(2)->required();
    compare->add_option("--rtol", compare_rtol, "relative tolerance (default 1e-9)");
    compare->add_option("--atol", compare_atol, "absolute tolerance (default 1e-12)");
    compare->callback([&] {
        action = [&] {
            const char* expected = "a tolerance (a finite decimal number >= 0)";
            const double rtol = strict_number("compare --rtol", compare_rtol, expected);
            const double atol = strict_number("compare --atol", compare_atol, expected);
            return command_compare(compare_files[0], compare_files[1], rtol, atol, out, err);
        };
    });

    auto* list = app.add_subcommand("presets", "list the robot presets and their parameters");
    list->callback([&] { action = [&] { return command_presets(out); }; });

    // Arguments: the command first (an unknown one gets a "did you mean"), numbers parsed strictly by
    // the commands themselves, option values checked, leftovers refused; every error "scarasim: error: ".
    std::vector<std::string> args(argv + 1, argv + argc);
    if (!args.empty() && args[0] == "help") {  // `scarasim help [COMMAND]` is `scarasim [COMMAND] --help`
        args.erase(args.begin());
        args.resize(std::min<size_t>(args.size(), 1));
        args.push_back("--help");
    }
    try {
        if (!args.empty() && args[0].size() > 0 && args[0][0] != '-' &&
            std::find(kCommands.begin(), kCommands.end(), args[0]) == kCommands.end())
            throw usage("unknown command '" + args[0] + "'" + suggestion(args[0], kCommands));
        if (!args.empty() && args[0].size() > 1 && args[0][0] == '-' && args[0] != "-h" && args[0] != "--help" &&
            args[0] != "--version") {
            const std::string option = args[0].substr(0, args[0].find('='));
            throw usage("unknown option '" + option + "'" + suggestion(option, {"--help", "--version"}));
        }
        // "-.5" would read as an option to CLI11; it is the number -0.5 (the value stays the same).
        // "-inf" and "-nan" would read as options too: they are not numbers.
        if (!args.empty() && (args[0] == "fk" || args[0] == "ik"))
            for (std::string& a : args) {
                if (a.size() > 2 && a[0] == '-' && a[1] == '.' && a[2] >= '0' && a[2] <= '9') a.insert(1, "0");
                std::string lower;
                for (char c : a) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
                if (lower == "-inf" || lower == "-infinity" || lower == "-nan")
                    throw usage(args[0] + ": '" + a + "' is not a finite decimal number");
            }
        std::vector<const char*> pointers = {argc > 0 ? argv[0] : "scarasim"};
        for (const std::string& a : args) pointers.push_back(a.c_str());
        try {
            app.parse(static_cast<int>(pointers.size()), pointers.data());
        } catch (const CLI::ParseError& e) {
            if (e.get_exit_code() == 0) return app.exit(e, out, err) == 0 ? 0 : 2;  // --help, --version
            // An unknown option explains the error better than what CLI11 made of the arguments after it
            // (`ik 0.4 0.1 --elbwo righty`: "righty" is no third coordinate).
            for (CLI::App* command : app.get_subcommands([&](CLI::App* c) { return !args.empty() && c->get_name() == args[0]; }))
                for (const std::string& a : args)
                    if (a.size() > 2 && a[0] == '-' && a[1] == '-') {
                        const std::string option = a.substr(0, a.find('='));
                        const auto names = option_names(*command);
                        if (std::find(names.begin(), names.end(), option) == names.end())
                            throw usage(args[0] + ": unknown option '" + option + "'" + suggestion(option, names));
                    }
            throw usage(parse_error_message(e, args));
        }
        for (const CLI::App* command : app.get_subcommands()) refuse_leftovers(*command);
        refuse_leftovers(app);
        require_value(*run, "--output", run_options.output_dir);
        require_value(*batch, "--output", batch_options.output_dir);
        require_value(*batch, "--shard", shard);
        require_value(*envelope, "--output", env_png, true);
        require_value(*envelope, "--csv", env_csv, true);
        for (auto [command, choice] : {std::pair{fk, &fk_robot}, {ik, &ik_robot}, {envelope, &env_robot}}) {
            require_value(*command, "--robot", choice->preset);
            require_value(*command, "--task", choice->task);
        }
        require_value(*ik, "--elbow", ik_elbow);
    } catch (const InputError& e) {
        err << "scarasim: error: " << printable(e.what()) << "\n";
        return 2;
    }
    try {
        return action();
    } catch (...) {
        const ErrorOutcome o = outcome_of(std::current_exception());
        err << "scarasim: " << (o.exit_code == 2 ? "error: " : "failed: ") << printable(o.message) << "\n";
        return o.exit_code;
    }
}

}  // namespace scarasim
