#include "scarasim/cli.hpp"

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <functional>
#include <ostream>
#include <string>

#include "scarasim/dynamics.hpp"
#include "scarasim/error.hpp"
#include "scarasim/kinematics.hpp"
#include "scarasim/presets.hpp"
#include "scarasim/version.hpp"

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

// --robot P (a preset name); the default preset otherwise.
struct RobotChoice {
    std::string preset;

    void add_to(CLI::App& command) {
        command.add_option("--robot", preset, "robot preset (see 'scarasim presets'); default " +
                                                  default_preset_name());
    }

    RobotModel model() const {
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
    } catch (const InputError& e) {
        err << "scarasim: error: " << e.what() << "\n";
        return 2;
    } catch (const TaskFailure& e) {
        err << "scarasim: failed: " << e.what() << "\n";
        return 1;
    } catch (const std::exception& e) {
        err << "scarasim: internal error: " << e.what() << "\n";
        return 1;
    }
}

}  // namespace scarasim
