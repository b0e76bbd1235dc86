// The task model: what a task file (YAML or INI) says, in SI units and radians, with the line of
// every key so that later checks can point at the file.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "scarasim/core/error.hpp"
#include "scarasim/model/kinematics.hpp"
#include "scarasim/model/robot_model.hpp"
#include "scarasim/sim/controller.hpp"

namespace scarasim {

enum class TaskFormat { yaml, ini };

/// A pose given either as joint angles or as a tip point with an elbow configuration.
struct PoseSpec {
    std::optional<Vec2> q;   ///< [rad]
    std::optional<Vec2> xy;  ///< [m]
    std::optional<Elbow> elbow;
};

enum class ProfileKind { automatic, cubic, quintic, trapezoid, scurve, time_optimal };
const char* to_string(ProfileKind kind);

struct MotionSpec {
    std::string type;   ///< joint, line, arc, dwell, circle, rectangle, polyline, bezier
    std::string key;    ///< "motion[2]"
    PoseSpec to;        ///< joint: target; line, arc: to.xy
    std::vector<Vec2> points;  ///< polyline: via points after the start; bezier: control points after the start [m]
    std::optional<Vec2> center;  ///< arc, circle, rectangle [m]
    bool clockwise = false;      ///< arc, circle direction
    double radius = 0.0;         ///< circle [m]
    Vec2 size = Vec2::Zero();    ///< rectangle width, height [m]
    double rotation = 0.0;       ///< rectangle [rad]
    double corner_radius = 0.0;  ///< polyline, rectangle: fillet radius [m]; 0: stop at every corner
    std::optional<double> duration;  ///< [s]
    std::optional<double> speed;     ///< path speed limit [m/s]
    std::optional<double> accel;     ///< path acceleration limit [m/s^2]
    std::optional<double> jerk;      ///< path jerk limit [m/s^3] (joint moves: [rad/s^3] per joint)
    ProfileKind profile = ProfileKind::automatic;
    int grid = 1000;  ///< time_optimal: intervals of the path grid
};

/// The most rows a plan or simulation may have (about 600 MB of CSV).
constexpr double kMaxOutputRows = 2.0e6;

enum class IntegratorMethod { bdf, adams };

struct SimulateSpec {
    ControllerKind controller = ControllerKind::computed_torque;
    Vec2 kp = Vec2(400.0, 400.0);  ///< [1/s^2] (computed torque) or [N m/rad] (pd)
    Vec2 kd = Vec2(40.0, 40.0);    ///< [1/s] (computed torque) or [N m s/rad] (pd)
    std::optional<double> duration;  ///< [s]; default: the plan's
    double rate = 1000.0;            ///< output rows per second [1/s]
    double rtol = 1.0e-8;
    double atol = 1.0e-10;
    IntegratorMethod method = IntegratorMethod::bdf;
    std::optional<Vec2> initial_q;   ///< [rad]; default: the start pose
    std::optional<Vec2> initial_qd;  ///< [rad/s]; default: the start velocity
    /// Robot the controller believes in (e.g. without the payload); default: the plant itself.
    std::optional<RobotParameters> controller_robot;
};

struct OutputSpec {
    std::optional<std::string> dir;  ///< default out/<task name>
    bool plots = true;
};

struct Task {
    std::string name = "task";
    std::string file;   ///< the task file it was read from ("" when built in code)
    TaskFormat format = TaskFormat::yaml;  ///< how keys are shown in messages
    RobotParameters robot;
    PoseSpec start;
    Vec2 start_qd = Vec2::Zero();  ///< [rad/s]
    std::vector<MotionSpec> motion;
    SimulateSpec simulate;
    OutputSpec output;
    std::map<std::string, int> lines;  ///< key ("motion[2].to") -> line in the file

    /// Line of `key` or of its nearest ancestor ("motion[2].to" -> "motion[2]" -> "motion"); 0 if unknown.
    int line_of(const std::string& key) const;
    /// An InputError for `key`, placed at its file and line, the key shown as the file's format writes
    /// it ("motion[2].speed" in YAML, "[motion.3] speed" in INI).
    InputError error(const std::string& key, const std::string& message) const;
    /// `key` as the file's format writes it.
    std::string display_key(const std::string& key) const;
};

}  // namespace scarasim
