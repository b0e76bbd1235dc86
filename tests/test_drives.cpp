// Drive trains (model/drive.hpp, dynamics.hpp's driven functions, robot.drives in the task file): each
// formula against a hand-worked value, an identity or a finite difference.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "scarasim/app/run.hpp"
#include "scarasim/core/error.hpp"
#include "scarasim/io/task_file.hpp"
#include "scarasim/model/drive.hpp"
#include "scarasim/model/dynamics.hpp"
#include "scarasim/motion/motion_geometry.hpp"
#include "scarasim/motion/plan_check.hpp"
#include "scarasim/motion/planner.hpp"
#include "scarasim/sim/simulation.hpp"
#include "test_support.hpp"

namespace scarasim {
namespace {

constexpr double kRpm = 2.0 * kPi / 60.0;

DriveParameters hand_drive() {
    DriveParameters d;
    d.gear_ratio = 10.0;
    d.rotor_inertia = 1e-4;
    d.efficiency = 0.5;
    d.viscous = 1e-3;
    d.coulomb = 0.1;
    d.torque_speed = {{0.0, 1.3}, {3000 * kRpm, 1.3}, {6000 * kRpm, 0.4}};
    d.rated_torque = 0.64;
    d.max_speed = 6000 * kRpm;
    return d;
}

TEST(Drive, MotorTorqueByHandInBothDirectionsOfPowerFlow) {
    const DriveParameters d = hand_drive();
    // qd = 2 rad/s: w_m = 20 rad/s; tanh(2 / 1e-3) = 1 to double precision.
    // Motoring (tau qd > 0): J N qdd = 1e-4 * 10 * 100 = 0.1, b w = 0.02, c = 0.1, tau / (N eta) = 20 / 5 = 4.
    EXPECT_NEAR(motor_torque(d, 20.0, 2.0, 100.0, 1e-3), 4.22, 1e-12);
    // Back-driven (tau qd < 0): tau eta / N = -20 * 0.5 / 10 = -1.
    EXPECT_NEAR(motor_torque(d, -20.0, 2.0, 100.0, 1e-3), 0.1 + 0.02 + 0.1 - 1.0, 1e-12);
    // At rest an ideal gear, k = N: -20 / 10; no friction.
    EXPECT_NEAR(motor_torque(d, -20.0, 0.0, 0.0, 1e-3), -2.0, 1e-12);
    // Within the smoothing of the switch: qd = 1e-3 = s, sigma = tanh(1) for a positive tau.
    const double sigma = std::tanh(1.0);
    EXPECT_NEAR(motor_torque(d, 20.0, 1e-3, 0.0, 1e-3) - motor_friction(d, 1e-3, 1e-3),
                20.0 / (10.0 * std::pow(0.5, sigma)), 1e-12);
    // Within the smoothing: c tanh(0.5) at qd = 0.5e-3 rad/s.
    EXPECT_NEAR(motor_torque(d, 0.0, 0.5e-3, 0.0, 1e-3), 1e-3 * 5e-3 + 0.1 * std::tanh(0.5), 1e-15);
    EXPECT_DOUBLE_EQ(motor_speed(d, 2.0), 20.0);
}

TEST(Drive, LoadTorqueInvertsTheGear) {
    const DriveParameters d = hand_drive();
    EXPECT_DOUBLE_EQ(load_torque(d, 4.0, 2.0, 1e-3), 20.0);    // N eta tau_g
    EXPECT_DOUBLE_EQ(load_torque(d, -1.0, 2.0, 1e-3), -20.0);  // N tau_g / eta
    EXPECT_DOUBLE_EQ(load_torque(d, -1.0, 0.0, 1e-3), -10.0);  // at rest: N
}

TEST(Drive, PeakCurveIsPiecewiseLinearInTheSpeedsMagnitude) {
    const DriveParameters d = hand_drive();
    EXPECT_DOUBLE_EQ(peak_torque(d, 0.0), 1.3);
    EXPECT_DOUBLE_EQ(peak_torque(d, 2000 * kRpm), 1.3);
    EXPECT_NEAR(peak_torque(d, 4500 * kRpm), 0.85, 1e-12);   // half-way from 1.3 to 0.4
    EXPECT_NEAR(peak_torque(d, -4500 * kRpm), 0.85, 1e-12);  // either direction
    EXPECT_DOUBLE_EQ(peak_torque(d, 9000 * kRpm), 0.4);      // the last torque beyond the table
}

RobotParameters driven_arm(double efficiency) {
    RobotParameters p = test::lopsided_arm();
    p.friction.viscous = Vec2(0.3, 0.1);
    p.friction.coulomb = Vec2(0.5, 0.2);
    p.friction.coulomb_smoothing = 0.05;
    DriveParameters d1 = hand_drive(), d2 = hand_drive();
    d1.gear_ratio = 80.0;
    d1.rotor_inertia = 1.2e-4;
    d1.efficiency = efficiency;
    d2.gear_ratio = 50.0;
    d2.rotor_inertia = 0.4e-4;
    d2.efficiency = efficiency;
    d2.viscous = 2e-5;
    d2.coulomb = 0.02;
    p.drives = std::array<DriveParameters, 2>{d1, d2};
    return p;
}

TEST(Drive, WithoutGearLossesTheDrivenArmIsTheArmWithReflectedInertiaAndFriction) {
    const RobotModel model(driven_arm(1.0));
    test::Sampler rng(15);
    for (int k = 0; k < 200; ++k) {
        const Vec2 q = rng.uniform2(-3, 3), qd = rng.uniform2(-4, 4), tau_m = rng.uniform2(-2, 2);
        const DrivenMotion m = driven_forward_dynamics(model, q, qd, tau_m);
        // The joint-side equation written out: N tau_m = (M + diag(N^2 J_m)) qdd + b + g + tau_f
        //   + N^2 b_m qd + N c_m tanh(qd / s).
        Mat2 mm = mass_matrix(model, q);
        Vec2 rhs = coriolis_vector(model, q, qd) + gravity_torque(model, q) + friction_torque(model, qd);
        Vec2 lhs;
        for (int j = 0; j < 2; ++j) {
            const DriveParameters& d = model.drive(j);
            const double n = d.gear_ratio;
            mm(j, j) += n * n * d.rotor_inertia;
            rhs[j] += n * n * d.viscous * qd[j] + n * d.coulomb * std::tanh(qd[j] / model.friction().coulomb_smoothing);
            lhs[j] = n * tau_m[j];
        }
        const Vec2 qdd = mm.fullPivLu().solve(lhs - rhs);
        EXPECT_NEAR((m.qdd - qdd).norm(), 0.0, 1e-9 * (1.0 + qdd.norm())) << "q " << q.transpose() << " qd " << qd.transpose();
        EXPECT_NEAR((m.tau - inverse_dynamics(model, q, qd, m.qdd)).norm(), 0.0, 1e-9 * (1.0 + m.tau.norm()));
    }
}

TEST(Drive, ForwardDynamicsUnderTheMotorTorquesAMotionNeedsReturnsIt) {
    for (double eta : {0.9, 0.6}) {
        const RobotModel model(driven_arm(eta));
        test::Sampler rng(7);
        int back_driven = 0;
        for (int k = 0; k < 400; ++k) {
            const Vec2 q = rng.uniform2(-3, 3), qd = rng.uniform2(-4, 4), qdd = rng.uniform2(-60, 60);
            const Vec2 tau = inverse_dynamics(model, q, qd, qdd);
            for (int j = 0; j < 2; ++j) back_driven += tau[j] * qd[j] < 0.0;
            const DrivenMotion m = driven_forward_dynamics(model, q, qd, motor_torques(model, q, qd, qdd));
            EXPECT_NEAR((m.qdd - qdd).norm(), 0.0, 1e-8 * (1.0 + qdd.norm())) << "eta " << eta << " " << "q " << q.transpose() << " qd " << qd.transpose();
            EXPECT_NEAR((m.tau - tau).norm(), 0.0, 1e-8 * (1.0 + tau.norm()));
        }
        EXPECT_GT(back_driven, 100);  // both directions of power flow were exercised
    }
}

// Power: tau_m w_m = tau qd + d/dt (J_m w_m^2 / 2) + b_m w_m^2 + c_m tanh(.) w_m + gear loss, the gear
// loss |tau qd| (1 / eta - 1) when the motor drives, |tau qd| (1 - eta) when the load drives back. The
// rotor's kinetic energy is differentiated numerically along a motion.
TEST(Drive, MotorPowerIsLoadPowerPlusRotorEnergyRatePlusLosses) {
    RobotParameters p = driven_arm(0.7);
    p.friction.coulomb_smoothing = 1e-7;  // the switch of the gear's ratio sharp at these speeds
    const RobotModel model(p);
    const double s = model.friction().coulomb_smoothing;
    auto q_of = [](double t) { return Vec2(1.2 * std::sin(3.0 * t), -0.8 * std::cos(2.0 * t) + 0.3); };
    const double h = 1e-5;
    int modes[2] = {0, 0};
    for (double t = 0.05; t < 2.0; t += 0.0731) {
        const Vec2 q = q_of(t);
        const Vec2 qd = (q_of(t + h) - q_of(t - h)) / (2 * h);
        const Vec2 qdd = (q_of(t + h) - 2 * q + q_of(t - h)) / (h * h);
        const Vec2 tau = inverse_dynamics(model, q, qd, qdd);
        const Vec2 tau_m = motor_torques(model, q, qd, qdd);
        const Vec2 w = motor_speeds(model, qd);
        for (int j = 0; j < 2; ++j) {
            const DriveParameters& d = model.drive(j);
            auto rotor_energy = [&](double tt) {
                const double wm = d.gear_ratio * (q_of(tt + h)[j] - q_of(tt - h)[j]) / (2 * h);
                return 0.5 * d.rotor_inertia * wm * wm;
            };
            const double rotor_rate = (rotor_energy(t + 1e-4) - rotor_energy(t - 1e-4)) / 2e-4;
            const double friction_loss = d.viscous * w[j] * w[j] + d.coulomb * std::tanh(qd[j] / s) * w[j];
            const double load = tau[j] * qd[j];
            const double gear_loss = load >= 0 ? load * (1 / d.efficiency - 1) : -load * (1 - d.efficiency);
            ++modes[load >= 0];
            const double motor = tau_m[j] * w[j];
            EXPECT_NEAR(motor, load + rotor_rate + friction_loss + gear_loss, 1e-5 * (1 + std::abs(motor))) << "t " << t;
            EXPECT_GE(gear_loss, 0.0);
        }
    }
    EXPECT_GT(modes[0], 3);
    EXPECT_GT(modes[1], 3);
}

TEST(Drive, TheGearDissipatesAtEverySpeedEvenWhereItsSwitchIsSmoothed) {
    const DriveParameters d = hand_drive();
    for (double qd : {-3e-3, -1e-3, -1e-4, 0.0, 1e-4, 1e-3, 3e-3, 1.0})
        for (double tau : {-5.0, 5.0}) {
            // Input power tau_g w_m against the output tau qd, tau_g = tau / k (no rotor, no friction).
            const double tau_g = tau / gear_ratio_of_torque(d, tau > 0.0, qd, 1e-3);
            const double in = tau_g * d.gear_ratio * qd, out = tau * qd;
            if (out >= 0.0) EXPECT_GE(in, out - 1e-15) << qd;  // motoring: the motor gives at least the load's power
            else EXPECT_LE(-in, -out + 1e-15) << qd;             // back-driven: the motor gets at most what the load gives
        }
}

TEST(Drive, SimulationUnderFeedforwardFollowsThePlanThroughTheGears) {
    // The plant's driven dynamics and the controller's motor torques are one model: open loop, a
    // trajectory's motor torques reproduce it.
    RobotParameters p = driven_arm(0.8);
    p.gravity = Vec2::Zero();
    const RobotModel model(p);
    const Trajectory traj = test::plan_line(model);
    const Controller c(ControllerKind::feedforward, model, Vec2::Zero(), Vec2::Zero(), &traj, traj.start_q());
    SimulationOptions o;
    o.duration = traj.duration();
    o.rtol = 1e-10;
    o.atol = 1e-12;
    const SimulationRecord r = simulate(model, c, traj.start_q(), Vec2::Zero(), o);
    ASSERT_TRUE(r.ok()) << r.error;
    EXPECT_LT(r.max_joint_error.maxCoeff(), 1e-6);
    // The rows carry the motor's speed and torque, and the load torque of the arm.
    ASSERT_GT(r.rows.size(), 300u);
    const SimRow& mid = r.rows[300];
    EXPECT_NEAR(mid.w_m[0], 80.0 * mid.qd[0], 1e-12 * std::abs(mid.w_m[0]) + 1e-12);
    EXPECT_NEAR((mid.tau - inverse_dynamics(model, mid.q, mid.qd, mid.qdd)).norm(), 0.0, 1e-8);
}

TEST(Drive, ReflectedRotorInertiaSlowsThePlant) {
    // From rest, no friction, eta = 1: qdd(0) = (M + diag(N^2 J_m))^-1 N tau_m.
    RobotParameters p = test::preset_parameters();
    DriveParameters d = hand_drive();
    d.efficiency = 1.0;
    d.viscous = d.coulomb = 0.0;
    d.gear_ratio = 100.0;
    d.rotor_inertia = 2e-4;  // N^2 J_m = 2 kg m^2
    p.drives = std::array<DriveParameters, 2>{d, d};
    const RobotModel model(p);
    const Vec2 q(0.3, 1.1);
    const DrivenMotion m = driven_forward_dynamics(model, q, Vec2::Zero(), Vec2(0.5, 0.2));
    const Mat2 mm = mass_matrix(model, q) + 2.0 * Mat2::Identity();
    const Vec2 expected = mm.inverse() * Vec2(50.0, 20.0);
    EXPECT_NEAR((m.qdd - expected).norm(), 0.0, 1e-12 * expected.norm());
}

const char* kDriveYamlForCheck = R"(name: drives
robot:
  preset: irb910sc-0.55
  drives:
    - {gear_ratio: 80, rotor_inertia: 0.39e-4, efficiency: 0.8, torque_speed: [[0, 3.8], [4000, 3.8], [6000, 2.0]],
       rated_torque: 1.27, max_speed: 6000}
    - {gear_ratio: 50, rotor_inertia: 0.16e-4, efficiency: 0.8, torque_speed: [[0, 2.23]], rated_torque: 0.637, max_speed: 6000}
motion:
  - {type: joint, to: {q: [40, 60]}, duration: 1}
)";

// A quintic joint move from (0.2, 0.9) rad by `delta` in 1 s on the 0.55 preset, with the given drives.
struct JointMovePlan {
    RobotModel model;
    Trajectory trajectory;
};
JointMovePlan joint_move(const std::array<DriveParameters, 2>& drives, Vec2 delta, double joint_coulomb = 1.0) {
    RobotParameters p = test::preset_parameters();
    p.payload = 3.0;
    p.friction.viscous = Vec2(0.5, 0.2);
    p.friction.coulomb = Vec2(1.0, 0.4) * joint_coulomb;
    p.drives = drives;
    RobotModel model(p);
    PoseTarget start;
    start.q = Vec2(0.2, 0.9);
    MotionSpec m;
    m.type = MotionType::joint;
    m.to.q = Vec2(0.2, 0.9) + delta;
    m.duration = 1.0;
    m.profile = ProfileKind::quintic;
    validate_motion(model, start, {m});
    Trajectory t = plan_motion(model, resolve_start(model, start), {m});
    return {model, t};
}

std::array<DriveParameters, 2> catalogue_drives() {
    DriveParameters d1 = hand_drive(), d2 = hand_drive();
    d1.gear_ratio = 80.0;
    d1.rotor_inertia = 0.39e-4;
    d1.efficiency = 0.8;
    d1.torque_speed = {{0.0, 3.8}, {4000 * kRpm, 3.8}, {6000 * kRpm, 2.0}};
    d1.rated_torque = 1.27;
    d2.gear_ratio = 50.0;
    d2.rotor_inertia = 0.16e-4;
    d2.efficiency = 0.8;
    d2.torque_speed = {{0.0, 2.23}, {4000 * kRpm, 2.23}, {6000 * kRpm, 1.1}};
    d2.rated_torque = 0.637;
    return {d1, d2};
}

TEST(DriveCheck, MotorSpeedLimitIsJudgedAtThePeakOfTheMotion) {
    std::array<DriveParameters, 2> drives = catalogue_drives();
    drives[0].max_speed = 1000 * kRpm;
    const JointMovePlan plan = joint_move(drives, Vec2(1.0, 0.0));
    const PlanReport r = check_plan(plan.trajectory, plan.model);
    ASSERT_EQ(r.violations.size(), 1u);
    const Violation& v = r.violations[0];
    EXPECT_EQ(v.kind, ViolationKind::motor_speed);
    EXPECT_EQ(v.joint, 0);
    // Quintic: peak qd = 15/8 delta / T = 1.875 rad/s at t = T/2, w_m = 80 * 1.875 = 150 rad/s.
    EXPECT_NEAR(v.value, 150.0, 1e-6);
    EXPECT_NEAR(v.worst_time, 0.5, 1e-5);
    EXPECT_NEAR(v.limit, 1000 * kRpm, 1e-9);
    EXPECT_NE(v.describe().find("motor speed limit: 1432 rpm against 1000 rpm"), std::string::npos) << v.describe();
}

// The sizing figures against sums over a fine sampling of plan.csv's own columns (tau_m, w_m).
// (Without Coulomb friction: its tanh over 1e-3 rad/s at the start and the end is not resolved by the
// scan's grid, which is refined by joint steps; the RMS figures then agree to ~1e-4 only.)
TEST(DriveCheck, SizingFiguresAgreeWithAFineSampling) {
    std::array<DriveParameters, 2> drives = catalogue_drives();
    for (DriveParameters& d : drives) d.coulomb = 0.0;
    const JointMovePlan plan = joint_move(drives, Vec2(1.5, -1.2), 0.0);
    const PlanReport r = check_plan(plan.trajectory, plan.model);
    ASSERT_TRUE(r.feasible());
    ASSERT_TRUE(r.drives.has_value());
    const std::vector<PlanRow> rows = sample_plan(plan.trajectory, plan.model, 200000.0);
    for (int j = 0; j < 2; ++j) {
        double sq = 0.0, power = 0.0, peak = 0.0, peak_power = 0.0, ratio = 0.0, speed = 0.0, inertia = 0.0;
        for (size_t k = 0; k + 1 < rows.size(); ++k) {
            const PlanRow &a = rows[k], &b = rows[k + 1];
            const double dt = b.sample.t - a.sample.t;
            sq += 0.5 * dt * (a.tau_m[j] * a.tau_m[j] + b.tau_m[j] * b.tau_m[j]);
            power += 0.5 * dt * (std::abs(a.tau_m[j] * a.w_m[j]) + std::abs(b.tau_m[j] * b.w_m[j]));
        }
        for (const PlanRow& row : rows) {
            peak = std::max(peak, std::abs(row.tau_m[j]));
            peak_power = std::max(peak_power, std::abs(row.tau_m[j] * row.w_m[j]));
            ratio = std::max(ratio, std::abs(row.tau_m[j]) / peak_torque(plan.model.drive(j), row.w_m[j]));
            speed = std::max(speed, std::abs(row.w_m[j]));
            inertia = std::max(inertia, mass_matrix(plan.model, row.sample.q)(j, j));
        }
        const DriveSizing& z = (*r.drives)[static_cast<size_t>(j)];
        const DriveParameters& d = plan.model.drive(j);
        EXPECT_NEAR(z.rms_torque, std::sqrt(sq / 1.0), 1e-6 * z.rms_torque) << "joint " << j;
        EXPECT_NEAR(z.rms_ratio, z.rms_torque / d.rated_torque, 1e-15);
        EXPECT_NEAR(z.mean_power, power, 1e-6 * z.mean_power);
        EXPECT_NEAR(z.peak_torque, peak, 1e-6 * peak);
        EXPECT_NEAR(z.peak_power, peak_power, 1e-6 * peak_power);
        EXPECT_NEAR(z.peak_ratio, ratio, 1e-6 * ratio);
        EXPECT_NEAR(z.peak_speed, speed, 1e-6 * speed);
        EXPECT_NEAR(z.inertia_ratio, inertia / (d.gear_ratio * d.gear_ratio * d.rotor_inertia), 1e-6 * z.inertia_ratio);
        EXPECT_FALSE(z.overheats());
    }
}

TEST(DriveCheck, MotorTorqueAboveTheCurveNamesItsSpeedAndTime) {
    std::array<DriveParameters, 2> drives = catalogue_drives();
    drives[1].torque_speed = {{0.0, 2.23}, {200 * kRpm, 2.23}, {600 * kRpm, 0.1}};
    drives[1].rated_torque = 0.1;
    const JointMovePlan plan = joint_move(drives, Vec2(1.5, -1.2));
    const PlanReport r = check_plan(plan.trajectory, plan.model);
    ASSERT_FALSE(r.violations.empty());
    const Violation& v = r.violations[0];
    EXPECT_EQ(v.kind, ViolationKind::motor_torque);
    EXPECT_EQ(v.joint, 1);
    const TrajectorySample s = plan.trajectory.sample(v.worst_time);
    const double w = std::abs(50.0 * s.qd[1]);
    EXPECT_NEAR(v.motor_speed, w, 1e-9 * w);
    EXPECT_NEAR(v.value, std::abs(motor_torques(plan.model, s.q, s.qd, s.qdd)[1]), 1e-9);
    EXPECT_NEAR(v.limit, peak_torque(drives[1], w), 1e-12);
    EXPECT_GT(v.value, v.limit);
    // The worst point is the largest ratio of a fine sampling.
    double worst = 0.0, at = 0.0;
    for (const PlanRow& row : sample_plan(plan.trajectory, plan.model, 100000.0)) {
        const double ratio = std::abs(row.tau_m[1]) / peak_torque(drives[1], row.w_m[1]);
        if (ratio > worst) worst = ratio, at = row.sample.t;
    }
    EXPECT_NEAR(v.worst_time, at, 2e-5);
    EXPECT_NEAR(v.value / v.limit, worst, 1e-6 * worst);
}

TEST(DriveCheck, AnRmsTorqueAboveRatedFailsCheckWithExitOne) {
    std::array<DriveParameters, 2> drives = catalogue_drives();
    const JointMovePlan plan = joint_move(drives, Vec2(1.5, -1.2));
    const double rms = (*check_plan(plan.trajectory, plan.model).drives)[0].rms_torque;
    drives[0].rated_torque = 0.99 * rms;
    const JointMovePlan hot = joint_move(drives, Vec2(1.5, -1.2));
    const PlanReport r = check_plan(hot.trajectory, hot.model);
    EXPECT_TRUE(r.feasible());
    EXPECT_EQ(r.overheating_joint(), 0);
    drives[0].rated_torque = 1.01 * rms;
    const JointMovePlan cool = joint_move(drives, Vec2(1.5, -1.2));
    EXPECT_EQ(check_plan(cool.trajectory, cool.model).overheating_joint(), -1);
}

TEST(DriveCheck, CheckExitsOneWhenAMotorOverheats) {
    std::string text = kDriveYamlForCheck;
    std::ostringstream log;
    const RunResult ok = check_task(parse_task(text, "d.yaml", TaskFormat::yaml), log);
    EXPECT_EQ(ok.exit_code, 0) << ok.error;
    EXPECT_NE(log.str().find("drive 1: peak |tau_m|"), std::string::npos) << log.str();
    const size_t at = text.find("rated_torque: 1.27");
    text.replace(at, 18, "rated_torque: 0.01");
    const RunResult hot = check_task(parse_task(text, "d.yaml", TaskFormat::yaml), log);
    EXPECT_EQ(hot.exit_code, 1);
    EXPECT_NE(hot.error.find("joint 1 motor overheats: RMS motor torque"), std::string::npos) << hot.error;
}

const char* kDriveYaml = R"(name: drives
robot:
  preset: irb910sc-0.55
  drives:
    - {gear_ratio: 80, rotor_inertia: 1.2e-4, efficiency: 0.85,
       friction: {viscous: 2.0e-5, coulomb: 0.02},
       torque_speed: [[0, 1.3], [3000, 1.3], [6000, 0.4]],
       rated_torque: 0.64, max_speed: 6000}
    - {gear_ratio: 50, rotor_inertia: 0.4e-4, torque_speed: [[0, 0.9]], rated_torque: 0.32, max_speed: 5000}
motion:
  - {type: joint, to: {q: [10, 10]}, duration: 1}
)";

const char* kDriveIni = R"(name = drives
[robot]
preset = irb910sc-0.55
[drive1]
gear_ratio = 80
rotor_inertia = 1.2e-4
efficiency = 0.85
viscous = 2.0e-5
coulomb = 0.02
torque_speed = 0, 1.3, 3000, 1.3, 6000, 0.4
rated_torque = 0.64
max_speed = 6000
[drive2]
gear_ratio = 50
rotor_inertia = 0.4e-4
torque_speed = 0, 0.9
rated_torque = 0.32
max_speed = 5000
[motion.1]
type = joint
to_q = 10, 10
duration = 1
)";

TEST(DriveTaskFile, YamlAndIniFormsReadTheSameDrives) {
    const Task y = parse_task(kDriveYaml, "d.yaml", TaskFormat::yaml);
    const Task i = parse_task(kDriveIni, "d.ini", TaskFormat::ini);
    for (const Task* t : {&y, &i}) {
        ASSERT_TRUE(t->robot.drives.has_value());
        const DriveParameters& d1 = (*t->robot.drives)[0];
        EXPECT_EQ(d1.gear_ratio, 80.0);
        EXPECT_EQ(d1.rotor_inertia, 1.2e-4);
        EXPECT_EQ(d1.efficiency, 0.85);
        EXPECT_EQ(d1.viscous, 2.0e-5);
        EXPECT_EQ(d1.coulomb, 0.02);
        ASSERT_EQ(d1.torque_speed.size(), 3u);
        EXPECT_NEAR(d1.torque_speed[2].speed, 6000.0 * 2.0 * kPi / 60.0, 1e-9);
        EXPECT_EQ(d1.torque_speed[2].torque, 0.4);
        EXPECT_NEAR(d1.max_speed, 200.0 * kPi, 1e-9);
        const DriveParameters& d2 = (*t->robot.drives)[1];
        EXPECT_EQ(d2.efficiency, 1.0);  // defaults
        EXPECT_EQ(d2.viscous, 0.0);
    }
}

void expect_refused(const std::string& text, TaskFormat format, const std::string& key, int line, const std::string& words) {
    try {
        parse_task(text, format == TaskFormat::yaml ? "d.yaml" : "d.ini", format);
        ADD_FAILURE() << "accepted; expected an error at " << key;
    } catch (const InputError& e) {
        EXPECT_EQ(e.key(), key) << e.what();
        EXPECT_EQ(e.line(), line) << e.what();
        EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return text.replace(at, from.size(), to);
}

TEST(DriveTaskFile, BadDrivesAreLocatedErrors) {
    const std::string y = kDriveYaml, i = kDriveIni;
    expect_refused(replaced(y, "gear_ratio: 80", "gear_ratio: 0"), TaskFormat::yaml, "robot.drives[0].gear_ratio", 5, "must be > 0");
    expect_refused(replaced(y, "gear_ratio: 50", "gear_ratio: -3"), TaskFormat::yaml, "robot.drives[1].gear_ratio", 9, "must be > 0");
    expect_refused(replaced(y, "efficiency: 0.85", "efficiency: 0"), TaskFormat::yaml, "robot.drives[0].efficiency", 5, "outside (0, 1]");
    expect_refused(replaced(y, "efficiency: 0.85", "efficiency: 1.2"), TaskFormat::yaml, "robot.drives[0].efficiency", 5, "outside (0, 1]");
    expect_refused(replaced(y, "[3000, 1.3], [6000", "[3000, 1.3], [3000"), TaskFormat::yaml, "robot.drives[0].torque_speed[2]", 7,
                   "must increase in speed");
    expect_refused(replaced(y, "[6000, 0.4]", "[6000, -0.4]"), TaskFormat::yaml, "robot.drives[0].torque_speed[2]", 7, "must be >= 0");
    expect_refused(replaced(y, "rated_torque: 0.32", "rated_torque: 0.95"), TaskFormat::yaml, "robot.drives[1].rated_torque", 9,
                   "above the peak torque-speed curve");
    expect_refused(replaced(y, "    - {gear_ratio: 50", "#"), TaskFormat::yaml, "robot.drives", 5, "exactly two drives");
    expect_refused(replaced(y, "rated_torque: 0.32, ", ""), TaskFormat::yaml, "robot.drives[1].rated_torque", 9, "missing");
    expect_refused(replaced(y, "rotor_inertia: 0.4e-4", "rotor: 0.4e-4"), TaskFormat::yaml, "robot.drives[1].rotor", 9, "unknown key");
    // INI: the keys as the INI form writes them.
    expect_refused(replaced(i, "gear_ratio = 50", "gear_ratio = 0"), TaskFormat::ini, "[drive2] gear_ratio", 14, "must be > 0");
    expect_refused(replaced(i, "viscous = 2.0e-5", "viscous = -1"), TaskFormat::ini, "[drive1] viscous", 8, ">= 0");
    expect_refused(replaced(i, "efficiency = 0.85", "efficiency = 2"), TaskFormat::ini, "[drive1] efficiency", 7, "outside (0, 1]");
    expect_refused(replaced(i, "torque_speed = 0, 0.9", "torque_speed = 0, 0.9, 10"), TaskFormat::ini, "[drive2] torque_speed", 16,
                   "pairs");
    expect_refused(replaced(i, "[drive2]", "[drive3]"), TaskFormat::ini, "[drive3]", 13, "numbered 1 and 2");
}

}  // namespace
}  // namespace scarasim

namespace scarasim {
namespace {

// A line tracked by computed torque on the driven arm, rows at 10 kHz, with the given servo.
SimulationRecord servo_run(std::optional<double> servo_rate, std::optional<double> counts, bool drives = true) {
    RobotParameters p = test::preset_parameters();
    p.payload = 3.0;
    if (drives) {
        std::array<DriveParameters, 2> d = catalogue_drives();
        for (DriveParameters& x : d) x.max_speed = 6000 * kRpm;
        p.drives = d;
    }
    const RobotModel model(p);
    static std::vector<Trajectory> keep;  // the controller holds a pointer
    keep.push_back(test::plan_line(model, 1.0, 8.0));
    const Trajectory& traj = keep.back();
    const Controller c(ControllerKind::computed_torque, model, Vec2(2500, 2500), Vec2(100, 100), &traj, traj.start_q());
    SimulationOptions o;
    o.duration = traj.duration();
    o.rate = 10000.0;
    o.servo_rate = servo_rate;
    o.encoder_counts = counts;
    SimulationRecord r = simulate(model, c, traj.start_q(), Vec2::Zero(), o);
    EXPECT_TRUE(r.ok()) << r.error;
    return r;
}

TEST(DigitalServo, TorqueIsHeldOnEachServoInterval) {
    for (bool drives : {true, false}) {
        const SimulationRecord r = servo_run(1000.0, std::nullopt, drives);
        std::map<long, std::set<std::pair<double, double>>> by_interval;  // (k - 1 ms, k ms] -> torques
        for (const SimRow& row : r.rows) {
            const Vec2 tau = drives ? row.tau_m : row.tau;
            by_interval[static_cast<long>(std::ceil(row.t * 1000.0 - 1e-6))].insert({tau[0], tau[1]});
        }
        ASSERT_GT(by_interval.size(), 100u);
        int changed = 0;
        std::pair<double, double> before{0.0, 0.0};
        for (const auto& [k, torques] : by_interval) {
            EXPECT_EQ(torques.size(), 1u) << "interval " << k << (drives ? " with" : " without") << " drives";
            changed += *torques.begin() != before;
            before = *torques.begin();
        }
        EXPECT_GT(changed, static_cast<int>(by_interval.size()) * 9 / 10);  // a new torque each instant
    }
}

TEST(DigitalServo, TrackingErrorGrowsAsTheRateFalls) {
    const double continuous = servo_run(std::nullopt, std::nullopt).max_e_xy;
    double before = continuous;
    for (double rate : {8000.0, 2000.0, 500.0}) {
        const double e = servo_run(rate, std::nullopt).max_e_xy;
        EXPECT_GT(e, 1.5 * before) << rate << " Hz";
        before = e;
    }
}

TEST(DigitalServo, ACoarseEncoderTracksWorse) {
    const double fine = servo_run(2000.0, 1 << 22).max_e_xy;
    const double coarse = servo_run(2000.0, 500).max_e_xy;
    EXPECT_GT(coarse, 2.0 * fine);
    // Position steps of 2 pi / (N counts) at joint 1: 1.57e-4 rad with 500 counts and N = 80.
    EXPECT_GT(coarse, 0.5 * 1.57e-4 * 0.3);
}

TEST(DigitalServo, KeysAreReadAndChecked) {
    const std::string base = "name: s\nmotion:\n  - {type: joint, to: {q: [10, 10]}, duration: 1}\nsimulate: {";
    const Task t = parse_task(base + "servo_rate: 1000, encoder_counts: 4096}\n", "s.yaml", TaskFormat::yaml);
    EXPECT_EQ(*t.simulate.integration.servo_rate, 1000.0);
    EXPECT_EQ(*t.simulate.integration.encoder_counts, 4096.0);
    expect_refused(base + "servo_rate: 0}\n", TaskFormat::yaml, "simulate.servo_rate", 4, "must be > 0");
    expect_refused(base + "servo_rate: 100, encoder_counts: 10.5}\n", TaskFormat::yaml, "simulate.encoder_counts", 4, "whole number");
    expect_refused(base + "encoder_counts: 4096}\n", TaskFormat::yaml, "simulate.encoder_counts", 4, "goes with simulate.servo_rate");
}

}  // namespace
}  // namespace scarasim
