// Motion planning: turns a task's motion list into a Trajectory, samples it with the inverse-dynamics
// torques it needs, and checks every sample against the robot's limits.
#pragma once

#include <string>
#include <vector>

#include "scarasim/io/task.hpp"
#include "scarasim/motion/trajectory.hpp"

namespace scarasim {

/// The start joint angles of a task [rad]: start.q, or the IK of start.xy with start.elbow
/// (default righty). Throws TaskFailure when the start pose cannot be reached.
Vec2 resolve_start(const Task& task, const RobotModel& model);

/// Builds the segments. Throws InputError for a motion entry that is incomplete or contradictory
/// (missing duration/limits, a circle whose centre is not given, ...), naming its key and line.
/// What is geometrically impossible (unreachable targets, elbow changes) is left to `check_plan`.
Trajectory plan_motion(const Task& task, const RobotModel& model);

struct PlanRow {
    TrajectorySample sample;
    Vec2 tau = Vec2::Zero();  ///< inverse-dynamics torque the motion needs [N m]
    double det_j = 0.0;       ///< det J [m^2]
};

/// Samples at t_k = k / rate, k = 0..floor(T rate), and at T when that is not on the grid.
std::vector<PlanRow> sample_plan(const Trajectory& trajectory, const RobotModel& model, double rate);

enum class ViolationKind { unreachable, elbow_change, singularity, joint_limit, velocity, acceleration, torque };
const char* to_string(ViolationKind kind);

/// One kind of violation in one segment (and one joint, where it applies): its first and worst sample.
struct Violation {
    ViolationKind kind = ViolationKind::unreachable;
    int segment = -1;     ///< index into the trajectory's segments
    std::string file;     ///< task file ("" unknown)
    std::string where;    ///< segment label, "motion[2] (line)"
    int line = 0;         ///< line of the motion entry in the task file
    int joint = -1;       ///< 0 or 1; -1 where it is not about one joint
    double time = 0.0;    ///< first sample that violates [s]
    Vec2 point = Vec2::Zero();  ///< tip position at `time` [m]
    double value = 0.0;   ///< worst value (SI): [m] from the base, [rad], [rad/s], [rad/s^2], [N m]
    double worst_time = 0.0;    ///< [s]
    double limit = 0.0;   ///< the limit it is held against (SI)
    int samples = 0;      ///< how many samples violate
    /// "task.yaml:14: motion[2] (line): point (0.71, 0.1) at t = 0.5 s is outside the workspace ..."
    std::string message() const;
};

struct PlanReport {
    double duration = 0.0;                    ///< [s]
    Vec2 peak_qd = Vec2::Zero();              ///< max |qd| per joint [rad/s]
    Vec2 peak_qdd = Vec2::Zero();             ///< max |qdd| per joint [rad/s^2]
    Vec2 peak_tau = Vec2::Zero();             ///< max |tau| per joint [N m]
    Vec2 rms_tau = Vec2::Zero();              ///< RMS torque per joint over the samples [N m]
    Vec2 peak_power = Vec2::Zero();           ///< max |tau_j qd_j|, mechanical power per joint [W]
    Vec2 energy = Vec2::Zero();               ///< integral of |tau_j qd_j| dt over the plan [J]
    double min_abs_det_j = 0.0;               ///< [m^2]
    double path_length = 0.0;                 ///< tip path length over the plan [m]
    std::vector<Violation> violations;
    bool feasible() const { return violations.empty(); }
};

/// Checks every sample: reachable, elbow held, away from singularity (Cartesian segments), inside joint,
/// velocity, acceleration and torque limits.
PlanReport check_plan(const Trajectory& trajectory, const std::vector<PlanRow>& rows, const RobotModel& model,
                      const std::string& file = {});

}  // namespace scarasim
