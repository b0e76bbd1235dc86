// Plots (io/plots, io/plot_data) and the envelope regions they draw (model/workspace): the regions as
// polygons against the inverse kinematics point by point and against the known area, the true reach
// radii by hand, the script gnuplot gets (polygons, not a raster; every legend outside the data), the
// files a run writes and removes, arm.gif's frames and delays read from the GIF itself, and the last
// row of a plan (the motion's last instant, checked by finite differences of the rows before it).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <regex>
#include <set>
#include <sstream>

#include "binary_support.hpp"
#include "json_support.hpp"
#include "scarasim/app/run.hpp"
#include "scarasim/io/plot_data.hpp"
#include "scarasim/io/plots.hpp"
#include "scarasim/io/task_file.hpp"
#include "scarasim/model/kinematics.hpp"
#include "scarasim/model/workspace.hpp"
#include "test_support.hpp"

namespace scarasim {
namespace {

using namespace scarasim::test;
constexpr double kDeg = kPi / 180.0;

// Crossing-number test of a point against a ring (written here, not Boost's).
bool inside_ring(const std::vector<Vec2>& ring, const Vec2& p) {
    bool in = false;
    for (size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
        const Vec2 &a = ring[i], &b = ring[j];
        if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) in = !in;
    }
    return in;
}
bool inside(const PlanarRegion& region, const Vec2& p) {
    for (const PlanarPolygon& poly : region) {
        if (!inside_ring(poly.outer, p)) continue;
        bool in_hole = false;
        for (const auto& hole : poly.holes) in_hole = in_hole || inside_ring(hole, p);
        if (!in_hole) return true;
    }
    return false;
}

// How far p is from the region's outline [m] (to skip points too close to a boundary to judge).
double distance_to_outline(const PlanarRegion& region, const Vec2& p) {
    double d = 1e9;
    auto ring_distance = [&](const std::vector<Vec2>& ring) {
        for (size_t k = 0; k + 1 < ring.size(); ++k) {
            const Vec2 a = ring[k], b = ring[k + 1], ab = b - a;
            const double u = ab.squaredNorm() > 0.0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
            d = std::min(d, (a + u * ab - p).norm());
        }
    };
    for (const PlanarPolygon& poly : region) {
        ring_distance(poly.outer);
        for (const auto& h : poly.holes) ring_distance(h);
    }
    return d;
}

void expect_regions_match_ik(const RobotModel& model, const char* what) {
    const EnvelopeRegions regions = envelope_regions(model);
    std::mt19937 rng(18);
    std::uniform_real_distribution<double> u(-model.reach() * 1.05, model.reach() * 1.05);
    int judged = 0;
    for (int k = 0; k < 4000; ++k) {
        const Vec2 p(u(rng), u(rng));
        const auto ik = inverse_kinematics(model, p);
        for (int e = 0; e < 2; ++e) {
            const PlanarRegion& region = e == 0 ? regions.righty : regions.lefty;
            if (distance_to_outline(region, p) < 2e-3) continue;
            ++judged;
            ASSERT_EQ(inside(region, p), ik[static_cast<size_t>(e)].ok())
                << what << ": elbow " << e << " at (" << p.x() << ", " << p.y() << ")";
        }
        if (distance_to_outline(regions.both, p) >= 2e-3) {
            ASSERT_EQ(inside(regions.both, p), ik[0].ok() && ik[1].ok()) << what << " both at (" << p.x() << ", " << p.y() << ")";
        }
    }
    EXPECT_GT(judged, 6000) << what;
}

TEST(EnvelopeRegions, PolygonsContainExactlyThePointsTheInverseKinematicsReaches) {
    expect_regions_match_ik(RobotModel(preset_parameters()), "0.55 preset");
    expect_regions_match_ik(RobotModel(preset_parameters("irb910sc-0.45")), "0.45 preset");
    RobotParameters one_sided = preset_parameters();
    one_sided.q_min = Vec2(-60 * kDeg, 20 * kDeg);
    one_sided.q_max = Vec2(170 * kDeg, 135 * kDeg);
    expect_regions_match_ik(RobotModel(one_sided), "one-sided limits");
    RobotParameters free = preset_parameters();
    free.q_min = Vec2::Constant(-36000 * kDeg);
    free.q_max = Vec2::Constant(36000 * kDeg);
    expect_regions_match_ik(RobotModel(free), "free-turning joints");
}

TEST(EnvelopeRegions, AreaOfThe055PresetIsThePolarIntegral) {
    // test_workspace: 0.84185 m^2 by a polar integral and Monte Carlo; the union is righty + lefty - both.
    const EnvelopeRegions r = envelope_regions(RobotModel(preset_parameters()));
    const double total = region_area(r.righty) + region_area(r.lefty) - region_area(r.both);
    EXPECT_NEAR(total, 0.84185, 2e-4);
    // Mirror symmetry of the limits: righty only and lefty only have equal areas.
    EXPECT_NEAR(region_area(r.righty), region_area(r.lefty), 1e-9);
    // Free-turning joints: the full annulus pi ((L1 + L2)^2 - (L1 - L2)^2) = 4 pi L1 L2, the hole left empty.
    RobotParameters free = preset_parameters();
    free.q_min = Vec2::Constant(-36000 * kDeg);
    free.q_max = Vec2::Constant(36000 * kDeg);
    const EnvelopeRegions f = envelope_regions(RobotModel(free));
    EXPECT_NEAR(region_area(f.both), 4.0 * kPi * 0.30 * 0.25, 1e-4);
    ASSERT_EQ(f.both.size(), 1u);
    EXPECT_EQ(f.both.front().holes.size(), 1u);
}

TEST(EnvelopeRegions, ReachRadiiFollowTheJoint2Range) {
    // r^2 = L1^2 + L2^2 + 2 L1 L2 cos q2 at q2 = 150 deg: 0.0225 + ... worked out: 0.09 + 0.0625 - 0.15 * 0.8660254 = 0.02259619
    const ReachRadii r = reach_radii(RobotModel(preset_parameters()));
    EXPECT_NEAR(r.inner, std::sqrt(0.09 + 0.0625 - 0.15 * 0.86602540378), 1e-9);
    EXPECT_NEAR(r.inner, 0.150320, 1e-6);
    EXPECT_NEAR(r.outer, 0.55, 1e-12);
    RobotParameters free = preset_parameters();
    free.q_min = Vec2::Constant(-36000 * kDeg);
    free.q_max = Vec2::Constant(36000 * kDeg);
    EXPECT_NEAR(reach_radii(RobotModel(free)).inner, 0.05, 1e-12);
    RobotParameters bent = preset_parameters();  // q2 in [30, 90] deg: never stretched, never folded past 90
    bent.q_min[1] = 30 * kDeg;
    bent.q_max[1] = 90 * kDeg;
    const ReachRadii b = reach_radii(RobotModel(bent));
    EXPECT_NEAR(b.outer, std::sqrt(0.1525 + 0.15 * std::cos(30 * kDeg)), 1e-12);
    EXPECT_NEAR(b.inner, std::sqrt(0.1525), 1e-12);
}

TEST(EnvelopeBoundary, FreeTurningJointsAreSampledByAngleNotAcrossTheWorkspace) {
    RobotParameters free = preset_parameters();
    free.q_min = Vec2::Constant(-36000 * kDeg);
    free.q_max = Vec2::Constant(36000 * kDeg);
    const RobotModel model(free);
    const std::vector<EnvelopeCurve> curves = envelope_boundary(model);
    ASSERT_FALSE(curves.empty());
    for (const EnvelopeCurve& c : curves) {
        EXPECT_GE(c.edge, 2) << "a full turn of q1 has no q1 edge";
        for (size_t k = 1; k < c.points.size(); ++k)  // neighbours 2 deg of a circle of at most 0.55 m apart
            ASSERT_LT((c.points[k] - c.points[k - 1]).norm(), 0.55 * 2.1 * kDeg) << "edge " << c.edge << " point " << k;
        for (const Vec2& q : c.q) EXPECT_LE(std::abs(q[1]), kPi + 1e-12);
    }
}

TEST(EnvelopeTitle, ModifiedOnlyWhenWhatShapesTheEnvelopeDiffers) {
    RobotParameters p = preset_parameters();
    p.name = "irb910sc-0.55 (modified)";
    p.max_torque = Vec2(40, 20);
    p.payload = 3.0;
    EXPECT_EQ(envelope_title(RobotModel(p)), "irb910sc-0.55");
    p.q_max[1] = 120 * kDeg;
    EXPECT_EQ(envelope_title(RobotModel(p)), "irb910sc-0.55 (modified)");
    RobotParameters longer = preset_parameters();
    longer.name = "irb910sc-0.55 (modified)";
    longer.links[0].length = 0.31;
    EXPECT_EQ(envelope_title(RobotModel(longer)), "irb910sc-0.55 (modified)");
    RobotParameters custom = preset_parameters();
    custom.name = "custom";
    EXPECT_EQ(envelope_title(RobotModel(custom)), "custom");
}

TEST(AnimationTiming, FramesTimesDelayIsTheDurationWithinOneFrame) {
    for (double duration : {0.05, 0.4658, 1.9, 2.0, 10.0, 60.0, 1000.0})
        for (double speed : {0.25, 1.0, 2.0, 7.0}) {
            const AnimationTiming a = AnimationTiming::of(duration, speed);
            const double shown = a.frames * a.delay_cs / 100.0;
            EXPECT_LE(a.frames, AnimationTiming::kMaxFrames);
            EXPECT_GE(a.delay_cs, 4);
            EXPECT_GE(shown, duration / speed - 1e-9) << duration << " s at " << speed << "x";
            // (at least two frames: a motion shorter than one delay shows for two)
            EXPECT_LE(shown, std::max(duration / speed + a.delay_cs / 100.0, 2 * a.delay_cs / 100.0) + 1e-9)
                << duration << " s at " << speed << "x";
        }
}

// ------------------------------------------------------------------ the script gnuplot gets

class PlotScript : public TempFolderTest {
protected:
    Task task_of(const std::string& yaml) { return load_task(write("task.yaml", yaml).string()); }
};

// Every `plot` of a script draws its legend outside the data: the key is `outside`, `below`, off, or
// placed `at screen x` to the right of the plot area's right margin (`set rmargin at screen r`, x > r),
// or (xy plots) outside. Returns what it found wrong.
std::string legends_inside(const std::string& script) {
    std::istringstream in(script);
    std::string line, key = "default", problems;
    double rmargin = 1.0;
    const std::regex at_screen(R"(set key at screen ([0-9.]+),)"), margin(R"(set rmargin at screen ([0-9.]+))");
    std::smatch m;
    int n = 0;
    bool in_block = false;
    while (std::getline(in, line)) {
        ++n;
        if (line.find(" << EOD") != std::string::npos) in_block = true;
        if (line == "EOD") in_block = false;
        if (in_block) continue;
        if (std::regex_search(line, m, margin)) rmargin = std::stod(m[1]);
        if (line == "set rmargin -1") rmargin = 1.0;
        if (line.rfind("set key", 0) == 0 || line == "unset key") key = line;
        if (line.rfind("plot ", 0) != 0) continue;
        if (line.find(" title ") == std::string::npos && line.find(" title '") == std::string::npos) continue;  // no legend
        bool outside = key == "unset key" || key.find("outside") != std::string::npos || key.find("below") != std::string::npos ||
                       key.find("off") != std::string::npos;
        if (std::regex_search(key, m, at_screen)) outside = std::stod(m[1]) > rmargin;
        if (!outside) problems += "line " + std::to_string(n) + ": '" + key + "' for " + line.substr(0, 60) + "\n";
    }
    return problems;
}

TEST_F(PlotScript, EnvelopeIsPolygonsAndEveryLegendIsOutsideTheData) {
    const Task task = task_of(
        "name: t\nrobot: {preset: irb910sc-0.55, max_torque: [60, 25], max_acceleration: [6000, 12000]}\n"
        "start: {xy: [0.40, -0.15], elbow: righty}\n"
        "motion:\n  - {type: line, to: [0.40, 0.15], profile: time_optimal}\n"
        "  - {type: joint, to: {q: [10, 60]}, duration: 0.5}\n  - {type: line, to: [0.30, 0.10], speed: 0.5, accel: 2}\n");
    const RobotModel model(task.robot);
    const TaskPlan plan = plan_task(task, model);
    ASSERT_TRUE(plan.trajectory);
    const std::vector<PlanRow> rows = sample_plan(*plan.trajectory, model, 200.0);
    PlotRecorder recorder(rows.size(), 0, 10);
    for (const PlanRow& r : rows) recorder.plan_row(r);
    PlotInput input;
    input.model = &model;
    input.start_q = plan.start_q;
    input.trajectory = &*plan.trajectory;
    input.report = &plan.report;
    input.data = &recorder.data();
    input.title = "t";
    input.velocity_ellipses = true;
    const std::string script = run_plots_script(input, dir.string());
    EXPECT_EQ(script.find("with image"), std::string::npos) << "a raster";
    EXPECT_NE(script.find("$both with filledcurves closed"), std::string::npos);
    EXPECT_NE(script.find("$righty with filledcurves closed"), std::string::npos);
    EXPECT_NE(script.find("$ellipses with lines"), std::string::npos);
    // The regions' blocks hold closed rings: each polygon's first point is its last.
    const size_t begin = script.find("$both << EOD\n"), end = script.find("EOD\n", begin + 13);
    ASSERT_NE(begin, std::string::npos);
    std::istringstream both(script.substr(begin + 13, end - begin - 13));
    std::string line, first, last;
    int polygons = 0;
    while (std::getline(both, line)) {
        if (line.empty()) {
            EXPECT_EQ(first, last);
            first.clear();
            ++polygons;
            continue;
        }
        if (first.empty()) first = line;
        last = line;
    }
    EXPECT_GE(polygons, 1);
    EXPECT_EQ(legends_inside(script), "");
    // One phase panel (one time-optimal segment), in metres for a path of the tip.
    EXPECT_NE(script.find("set ylabel 'ds/dt [m/s]'"), std::string::npos);
    EXPECT_EQ(script.find("[unit/s]"), std::string::npos);
    // Segment junctions are marked in the time plots.
    EXPECT_NE(script.find("set label 'motion[1]'"), std::string::npos);
}

TEST_F(PlotScript, LegendCheckCatchesALegendInsideThePlot) {  // the check above can fail
    EXPECT_NE(legends_inside("set key inside top right\nplot x title 'x'\n"), "");
    EXPECT_NE(legends_inside("set rmargin at screen 0.7\nset key at screen 0.5, graph 1 left top\nplot x title 'x'\n"), "");
    EXPECT_EQ(legends_inside("set rmargin at screen 0.7\nset key at screen 0.72, graph 1 left top\nplot x title 'x'\n"), "");
}

TEST_F(PlotScript, InfeasiblePlanIsShownUpToWhereItFails) {
    const Task task = task_of(
        "name: u\nrobot: {preset: irb910sc-0.55}\nstart: {xy: [0.40, 0.00], elbow: righty}\n"
        "motion:\n  - {type: line, to: [0.30, 0.30], speed: 0.5, accel: 2.0}\n  - {type: line, to: [0.55, 0.35], speed: 0.5, accel: 2.0}\n");
    const RobotModel model(task.robot);
    const TaskPlan plan = plan_task(task, model);
    ASSERT_FALSE(plan.report.feasible());
    const std::vector<PlanRow> rows = sample_plan(*plan.trajectory, model, 500.0);
    PlotRecorder recorder(rows.size(), 0, 10);
    for (const PlanRow& r : rows) recorder.plan_row(r);
    PlotInput input;
    input.model = &model;
    input.start_q = plan.start_q;
    input.trajectory = &*plan.trajectory;
    input.report = &plan.report;
    input.data = &recorder.data();
    input.title = "u";
    const std::string script = run_plots_script(input, dir.string());
    double first = 1e9;
    for (const Violation& v : plan.report.violations) first = std::min(first, v.time);
    // The time plots draw $plan_feasible: rows up to the first violation and none after it.
    const size_t begin = script.find("$plan_feasible << EOD\n");
    ASSERT_NE(begin, std::string::npos);
    std::istringstream block(script.substr(begin + 22, script.find("EOD\n", begin + 22) - begin - 22));
    std::string line;
    double last_t = -1.0;
    while (std::getline(block, line)) last_t = std::stod(line.substr(0, line.find(' ')));
    EXPECT_LE(last_t, first);
    EXPECT_GT(last_t, first - 0.01);
    EXPECT_NE(script.find("plot $plan_feasible using 1:" + std::to_string(plan_col::tau1)), std::string::npos);
    EXPECT_NE(script.find("infeasible from t = "), std::string::npos);
    EXPECT_NE(script.find("$failure with points"), std::string::npos);
}

// ------------------------------------------------------------------ the plan's last row

TEST_F(PlotScript, LastRowOfARestToRestPlanIsTheMotionsLastInstant) {
    // A trapezoid line ends decelerating: qdd at T is the deceleration (a left limit), as finite
    // differences of qd over the rows before T say, and tau the torque that still needs (not 0).
    const Task task = task_of("name: l\nrobot: {preset: irb910sc-0.55}\nstart: {xy: [0.45, -0.10], elbow: righty}\n"
                              "motion:\n  - {type: line, to: [0.35, 0.25], speed: 0.8, accel: 4.0}\n");
    const RobotModel model(task.robot);
    const TaskPlan plan = plan_task(task, model);
    const double rate = 10000.0;
    const std::vector<PlanRow> rows = sample_plan(*plan.trajectory, model, rate);
    ASSERT_GT(rows.size(), 3u);
    const PlanRow &last = rows.back(), &before = rows[rows.size() - 2], &earlier = rows[rows.size() - 3];
    EXPECT_EQ(last.sample.t, plan.trajectory->duration());
    EXPECT_LT(last.sample.qd.norm(), 1e-9);  // at rest
    const double dt = before.sample.t - earlier.sample.t;
    const Vec2 fd = (before.sample.qd - earlier.sample.qd) / dt;
    EXPECT_GT(last.sample.qdd.norm(), 0.5 * fd.norm());
    EXPECT_LT((last.sample.qdd - fd).norm(), 0.05 * fd.norm() + 1e-9) << "qdd at T " << last.sample.qdd.transpose() << " vs " << fd.transpose();
    EXPECT_LT((last.tau - before.tau).norm(), 0.05 * before.tau.norm() + 1e-9);
    EXPECT_GT(last.tau.norm(), 0.5 * before.tau.norm());
}

// ------------------------------------------------------------------ drives.png

// The rows of a data block of a script ("$name << EOD" .. "EOD"), each split into numbers ("" for a blank line).
std::vector<std::vector<double>> data_block(const std::string& script, const std::string& name) {
    std::vector<std::vector<double>> out;
    const std::string head = name + " << EOD\n";
    const size_t begin = script.find(head);
    if (begin == std::string::npos) return out;
    std::istringstream in(script.substr(begin + head.size(), script.find("\nEOD\n", begin) - begin - head.size()));
    std::string line;
    while (std::getline(in, line)) {
        std::istringstream fields(line);
        std::vector<double> row;
        double v;
        while (fields >> v) row.push_back(v);
        out.push_back(row);
    }
    return out;
}

// The 300 mm cycle with drives whose curve starts at 500 rpm and whose max_speed lies beyond the table.
constexpr const char* kDrivesTask =
    "name: d\nrobot:\n  preset: irb910sc-0.55\n  payload: 3.0\n  max_acceleration: [6000, 12000]\n  max_torque: [60, 25]\n"
    "  drives:\n"
    "    - {gear_ratio: 80, rotor_inertia: 0.39e-4, efficiency: 0.8, friction: {viscous: 2.0e-5, coulomb: 0.02},\n"
    "       torque_speed: [[500, 3.8], [4000, 3.8], [6000, 2.0]], rated_torque: 1.27, max_speed: 6500}\n"
    "    - {gear_ratio: 50, rotor_inertia: 0.16e-4, efficiency: 0.8, friction: {viscous: 1.0e-5, coulomb: 0.01},\n"
    "       torque_speed: [[0, 2.23], [4000, 2.23], [6000, 1.1]], rated_torque: 0.637, max_speed: 6000}\n"
    "start: {xy: [0.40, -0.15], elbow: righty}\n"
    "motion:\n  - {type: line, to: [0.40, 0.15], profile: time_optimal}\n  - {type: line, to: [0.40, -0.15], profile: time_optimal}\n";

TEST_F(PlotScript, DrivesPlotIsThePlansOperatingPointsTheMirroredCurveAndTheSizingRmsPoint) {
    const Task task = task_of(kDrivesTask);
    const RobotModel model(task.robot);
    ASSERT_TRUE(model.has_drives());
    const TaskPlan plan = plan_task(task, model);
    ASSERT_TRUE(plan.trajectory);
    ASSERT_TRUE(plan.report.drives);
    const std::vector<PlanRow> rows = sample_plan(*plan.trajectory, model, 2000.0);
    ASSERT_LT(rows.size(), PlotRecorder::kMaxPlotRows);  // no decimation: every row is a point
    PlotRecorder recorder(rows.size(), 0, 10, true);
    for (const PlanRow& r : rows) recorder.plan_row(r);
    PlotInput input;
    input.model = &model;
    input.start_q = plan.start_q;
    input.trajectory = &*plan.trajectory;
    input.report = &plan.report;
    input.data = &recorder.data();
    input.title = "d";
    const std::string script = run_plots_script(input, dir.string());
    EXPECT_NE(script.find("drives.png"), std::string::npos);
    EXPECT_EQ(legends_inside(script), "");
    EXPECT_NE(script.find("set title 'motor 1 (N = 80, joint 1)' noenhanced"), std::string::npos);
    EXPECT_NE(script.find("set title 'motor 2 (N = 50, joint 2)' noenhanced"), std::string::npos);
    EXPECT_NE(script.find("set cblabel 't [s]'"), std::string::npos);
    EXPECT_NE(script.find("[rpm]'"), std::string::npos);
    EXPECT_NE(script.find("[N m]'"), std::string::npos);

    // The points: one per plan row, (t, w_m [rpm], tau_m [N m]) of both motors; 1 rad/s = 60 / (2 pi) rpm.
    const auto points = data_block(script, "$drives");
    ASSERT_EQ(points.size(), rows.size());
    const double rpm = 30.0 / kPi;
    for (size_t k = 0; k < rows.size(); ++k) {
        ASSERT_EQ(points[k].size(), 5u) << k;
        EXPECT_NEAR(points[k][0], rows[k].sample.t, 1e-8) << k;  // written to 9 digits
        for (int j = 0; j < 2; ++j) {
            EXPECT_NEAR(points[k][1 + j], rows[k].w_m[j] * rpm, 1e-7 * (1.0 + std::abs(rows[k].w_m[j] * rpm))) << k;
            EXPECT_NEAR(points[k][3 + j], rows[k].tau_m[j], 1e-8 * (1.0 + std::abs(rows[k].tau_m[j]))) << k;
        }
    }
    // The curve of motor 1, upper half from -w to +w through the table's corners and its ends (the first
    // torque from 0 rpm, the last on to max_speed), then the lower half mirrored.
    const std::vector<std::vector<double>> upper = {{-6500, 2.0}, {-6000, 2.0}, {-4000, 3.8}, {-500, 3.8}, {0, 3.8},
                                                    {500, 3.8},   {4000, 3.8},  {6000, 2.0},  {6500, 2.0}};
    std::vector<std::vector<double>> expected = upper;
    expected.push_back({});
    for (const auto& p : upper) expected.push_back({p[0], -p[1]});
    const auto curve = data_block(script, "$drive_curve1");
    ASSERT_EQ(curve.size(), expected.size());
    for (size_t k = 0; k < curve.size(); ++k) {
        ASSERT_EQ(curve[k].size(), expected[k].size()) << k;
        for (size_t c = 0; c < curve[k].size(); ++c) EXPECT_NEAR(curve[k][c], expected[k][c], 1e-6) << k;
    }
    // Motor 2's table ends at its max_speed: the curve ends there too.
    const auto curve2 = data_block(script, "$drive_curve2");
    ASSERT_FALSE(curve2.empty());
    EXPECT_NEAR(curve2.front()[0], -6000.0, 1e-6);
    EXPECT_NEAR(curve2.front()[1], 1.1, 1e-12);
    // The region allowed: a closed ring within +-max_speed whose corners are on the curve.
    const auto region = data_block(script, "$drive_region1");
    ASSERT_GE(region.size(), 8u);
    EXPECT_EQ(region.front(), region.back());
    for (const auto& p : region) {
        EXPECT_LE(std::abs(p[0]), 6500.0 + 1e-6);
        EXPECT_NEAR(std::abs(p[1]), peak_torque(model.drive(0), std::abs(p[0]) / rpm), 1e-9) << p[0];
    }
    // The rated lines at +-rated and the speed limits at +-max_speed.
    const auto rated = data_block(script, "$drive_rated2");
    ASSERT_EQ(rated.size(), 5u);
    EXPECT_EQ(rated[0][1], 0.637);
    EXPECT_EQ(rated[4][1], -0.637);
    const auto limits = data_block(script, "$drive_max_speed1");
    ASSERT_EQ(limits.size(), 5u);
    EXPECT_NEAR(limits[0][0], 6500.0, 1e-6);
    EXPECT_NEAR(limits[3][0], -6500.0, 1e-6);

    // The RMS point is check's sizing (rms_speed, rms_torque); those agree with the RMS of the rows
    // (trapezoid rule over the samples: a different integration than check's Gauss-Legendre scan).
    for (int j = 0; j < 2; ++j) {
        const DriveSizing& z = (*plan.report.drives)[static_cast<size_t>(j)];
        const auto rms = data_block(script, "$drive_rms" + std::to_string(j + 1));
        ASSERT_EQ(rms.size(), 1u);
        ASSERT_EQ(rms[0].size(), 2u);  // "RMS" is not a number
        EXPECT_NEAR(rms[0][0], z.rms_speed * rpm, 1e-6 * z.rms_speed * rpm);
        EXPECT_NEAR(rms[0][1], z.rms_torque, 1e-8 * z.rms_torque);
        double w2 = 0.0, t2 = 0.0;
        for (size_t k = 1; k < rows.size(); ++k) {
            const double dt = rows[k].sample.t - rows[k - 1].sample.t;
            w2 += 0.5 * dt * (rows[k].w_m[j] * rows[k].w_m[j] + rows[k - 1].w_m[j] * rows[k - 1].w_m[j]);
            t2 += 0.5 * dt * (rows[k].tau_m[j] * rows[k].tau_m[j] + rows[k - 1].tau_m[j] * rows[k - 1].tau_m[j]);
        }
        const double T = plan.trajectory->duration();
        EXPECT_GT(z.rms_speed, 10.0) << j;  // the motor turns
        EXPECT_NEAR(z.rms_speed, std::sqrt(w2 / T), 2e-3 * z.rms_speed) << j;
        EXPECT_NEAR(z.rms_torque, std::sqrt(t2 / T), 1e-2 * z.rms_torque) << j;
    }

    // The same task without drives: no drives.png, no motor data.
    Task plain = task;
    plain.robot.drives.reset();
    const RobotModel plain_model(plain.robot);
    const TaskPlan plain_plan = plan_task(plain, plain_model);
    const std::vector<PlanRow> plain_rows = sample_plan(*plain_plan.trajectory, plain_model, 2000.0);
    PlotRecorder plain_recorder(plain_rows.size(), 0, 10, false);
    for (const PlanRow& r : plain_rows) plain_recorder.plan_row(r);
    EXPECT_TRUE(plain_recorder.data().drives.empty());
    input.model = &plain_model;
    input.trajectory = &*plain_plan.trajectory;
    input.report = &plain_plan.report;
    input.data = &plain_recorder.data();
    const std::string plain_script = run_plots_script(input, dir.string());
    EXPECT_EQ(plain_script.find("drives.png"), std::string::npos);
    EXPECT_EQ(plain_script.find("$drive"), std::string::npos);
    EXPECT_NE(plain_script.find("torques.png"), std::string::npos);
}

TEST_F(PlotScript, DrivesPointsOfALongPlanAreBoundedAndKeepEveryExtreme) {
    const Task task = task_of(kDrivesTask);
    const RobotModel model(task.robot);
    const TaskPlan plan = plan_task(task, model);
    ASSERT_TRUE(plan.trajectory);
    std::vector<PlanRow> rows;
    sample_plan(*plan.trajectory, model, 200000.0, [&](const PlanRow& r) { rows.push_back(r); });
    ASSERT_GT(rows.size(), 5 * PlotRecorder::kMaxPlotRows);
    PlotRecorder recorder(rows.size(), 0, 10, true);
    for (const PlanRow& r : rows) recorder.plan_row(r);
    const auto& kept = recorder.data().drives;
    EXPECT_LE(kept.size(), PlotRecorder::kMaxPlotRows + 1 + 2 * drive_col::count);
    EXPECT_GT(kept.size(), PlotRecorder::kMaxPlotRows / 4);
    const double rpm = 30.0 / kPi;
    for (int j = 0; j < 2; ++j) {
        double w_lo = 1e300, w_hi = -1e300, t_lo = 1e300, t_hi = -1e300;
        for (const PlanRow& r : rows) {
            w_lo = std::min(w_lo, r.w_m[j] * rpm), w_hi = std::max(w_hi, r.w_m[j] * rpm);
            t_lo = std::min(t_lo, r.tau_m[j]), t_hi = std::max(t_hi, r.tau_m[j]);
        }
        double kw_lo = 1e300, kw_hi = -1e300, kt_lo = 1e300, kt_hi = -1e300;
        for (const auto& p : kept) {
            kw_lo = std::min(kw_lo, p[1 + j]), kw_hi = std::max(kw_hi, p[1 + j]);
            kt_lo = std::min(kt_lo, p[3 + j]), kt_hi = std::max(kt_hi, p[3 + j]);
        }
        EXPECT_NEAR(kw_lo, w_lo, 1e-9 * std::abs(w_lo)) << j;
        EXPECT_NEAR(kw_hi, w_hi, 1e-9 * std::abs(w_hi)) << j;
        EXPECT_EQ(kt_lo, t_lo) << j;
        EXPECT_EQ(kt_hi, t_hi) << j;
    }
    for (size_t k = 1; k < kept.size(); ++k) ASSERT_LT(kept[k - 1][0], kept[k][0]) << "in time order";
}

// ------------------------------------------------------------------ files of a run, arm.gif

class PlotFiles : public TempFolderTest {
protected:
    static bool have_gnuplot() { return run_shell("command -v gnuplot >/dev/null 2>&1").code == 0; }
    Result scarasim(const std::string& args) { return run_shell(quote(kBinary) + " " + args + " 2>&1"); }
    std::string config(const std::string& name) const { return quote(kSource + "/configs/" + name); }
    std::set<std::string> files(const fs::path& folder) const {
        std::set<std::string> out;
        for (const auto& e : fs::directory_iterator(folder)) out.insert(e.path().filename().string());
        return out;
    }
};

// The frames of a GIF and their delays [1/100 s], read from its blocks (GIF89a: header, logical screen,
// global colour table, then extension blocks 0x21 and images 0x2C until the trailer 0x3B).
struct GifFrames {
    int frames = 0;
    std::vector<int> delays;
};
GifFrames read_gif(const std::string& b) {
    GifFrames g;
    EXPECT_EQ(b.substr(0, 6), "GIF89a");
    if (b.size() < 13) return g;
    auto byte = [&](size_t i) { return i < b.size() ? static_cast<uint8_t>(b[i]) : uint8_t{0x3B}; };
    size_t i = 13;
    if (byte(10) & 0x80) i += 3u * (1u << ((byte(10) & 7) + 1));
    auto skip_sub_blocks = [&] {
        while (i < b.size() && byte(i) != 0) i += byte(i) + 1u;
        ++i;
    };
    while (i < b.size()) {
        const uint8_t kind = byte(i);
        if (kind == 0x3B) break;
        if (kind == 0x21) {
            const uint8_t label = byte(i + 1);
            if (label == 0xF9) g.delays.push_back(byte(i + 4) | (byte(i + 5) << 8));
            i += 2;
            skip_sub_blocks();
        } else if (kind == 0x2C) {
            ++g.frames;
            const uint8_t flags = byte(i + 9);
            i += 10;
            if (flags & 0x80) i += 3u * (1u << ((flags & 7) + 1));
            ++i;  // LZW minimum code size
            skip_sub_blocks();
        } else {
            ADD_FAILURE() << "unexpected GIF block 0x" << std::hex << int(kind) << " at " << std::dec << i;
            break;
        }
    }
    return g;
}

TEST_F(PlotFiles, ArmGifPlaysInRealTimeOrAtTheSpeedAsked) {
    if (!have_gnuplot()) GTEST_SKIP() << "gnuplot is not on PATH";
    // demo: 1.9 s of motion.
    for (double speed : {1.0, 2.5}) {
        const fs::path out = dir / ("demo" + std::to_string(static_cast<int>(speed * 10)));
        const std::string extra = speed == 1.0 ? " --animate" : " --animate-speed 2.5";
        const Result r = scarasim("run " + config("demo.yaml") + extra + " -q -o " + quote(out.string()));
        ASSERT_EQ(r.code, 0) << r.out;
        const std::string gif = slurp(out / "arm.gif");
        const GifFrames g = read_gif(gif);
        ASSERT_GT(g.frames, 10);
        ASSERT_EQ(g.delays.size(), static_cast<size_t>(g.frames));
        int total = 0;
        for (int d : g.delays) total += d;
        const double shown = total / 100.0, expected = 1.9 / speed;
        EXPECT_NEAR(shown, expected, g.delays.front() / 100.0 + 1e-9) << g.frames << " frames";
        if (speed == 1.0) {
            EXPECT_LE(gif.size(), 2u * 1024 * 1024) << "a 2 s motion";
        }
        Json summary;
        ASSERT_TRUE(parse_json_file(out / "summary.json", summary));
        const auto listed = summary.at("plots").at("files").get<std::vector<std::string>>();
        EXPECT_NE(std::find(listed.begin(), listed.end(), "arm.gif"), listed.end());
    }
}

TEST_F(PlotFiles, EachRunWritesItsOwnPlotsAndNoneOfAnEarlierTaskSurvives) {
    if (!have_gnuplot()) GTEST_SKIP() << "gnuplot is not on PATH";
    const fs::path out = dir / "shared";
    ASSERT_EQ(scarasim("run " + config("cycle_3kg.yaml") + " --animate -q -o " + quote(out.string())).code, 0);
    EXPECT_EQ(files(out), (std::set<std::string>{"plan.csv", "sim.csv", "summary.json", "arm.png", "envelope.png", "joints.png",
                                                 "torques.png", "tip_speed.png", "error.png", "phase.png", "arm.gif"}));
    // Free swing: no plan, no torque: energy.png instead of torques.png; the cycle's phase plane, error
    // plot, torques and GIF are gone.
    const Result r = scarasim("run " + config("free_swing.yaml") + " -q -o " + quote(out.string()));
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_EQ(files(out), (std::set<std::string>{"sim.csv", "summary.json", "arm.png", "envelope.png", "joints.png", "energy.png",
                                                 "tip_speed.png"}));
    for (const std::string& f : files(out))
        if (f.size() > 4 && f.substr(f.size() - 4) == ".png") {
            EXPECT_EQ(slurp(out / f).substr(1, 3), "PNG") << f;
        }
}

TEST_F(PlotFiles, GnuplotThatFailsDoesNotFailTheRun) {
    // A "gnuplot" on PATH that exits 1: the run succeeds, its plots are skipped and say why.
    const fs::path bin = dir / "bin";
    fs::create_directories(bin);
    write("bin/gnuplot", "#!/bin/sh\ncat >/dev/null\nexit 1\n");
    fs::permissions(bin / "gnuplot", fs::perms::owner_all);
    const fs::path out = dir / "o";
    const Result r = run_shell("PATH=" + quote(bin.string()) + ":/usr/bin:/bin " + quote(kBinary) + " run " + config("demo.yaml") +
                               " --animate -q -o " + quote(out.string()) + " 2>&1");
    EXPECT_EQ(r.code, 0) << r.out;
    Json summary;
    ASSERT_TRUE(parse_json_file(out / "summary.json", summary));
    EXPECT_EQ(summary.at("status"), "ok");
    EXPECT_EQ(summary.at("plots").at("status"), "skipped");
    for (const std::string& f : files(out)) EXPECT_EQ(f.find(".png"), std::string::npos) << f;
}

TEST_F(PlotFiles, ManipulabilityMapAndTrueInnerRadius) {
    const Result ik = scarasim("ik 0.3 0.1");
    EXPECT_NE(ik.out.find("reach 0.1503202895 .. 0.55 m"), std::string::npos) << ik.out;
    if (!have_gnuplot()) GTEST_SKIP() << "gnuplot is not on PATH";
    const fs::path png = dir / "m.png";
    const Result r = scarasim("envelope --manipulability -o " + quote(png.string()));
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("reach 0.15032 .. 0.55 m"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("to 0.075 m^2"), std::string::npos) << r.out;
    EXPECT_EQ(slurp(png).substr(1, 3), "PNG");
}

TEST_F(PlotFiles, DrivesPngOnlyWithDrivesAndNotUnderNoPlots) {
    if (!have_gnuplot()) GTEST_SKIP() << "gnuplot is not on PATH";
    const fs::path out = dir / "drives";
    const Result r = scarasim("run " + config("drives_0.55.yaml") + " -q -o " + quote(out.string()));
    ASSERT_EQ(r.code, 0) << r.out;
    const std::string png = slurp(out / "drives.png");
    ASSERT_GT(png.size(), 1000u);
    EXPECT_EQ(png.substr(1, 3), "PNG");
    Json summary;
    ASSERT_TRUE(parse_json_file(out / "summary.json", summary));
    const auto listed = summary.at("plots").at("files").get<std::vector<std::string>>();
    EXPECT_NE(std::find(listed.begin(), listed.end(), "drives.png"), listed.end());
    // A task without drives in the same folder: drives.png of the earlier run is gone, none is written.
    ASSERT_EQ(scarasim("run " + config("cycle_3kg.yaml") + " -q -o " + quote(out.string())).code, 0);
    EXPECT_FALSE(fs::exists(out / "drives.png"));
    // --no-plots: none.
    const fs::path off = dir / "off";
    ASSERT_EQ(scarasim("run " + config("drives_0.55.yaml") + " --no-plots -q -o " + quote(off.string())).code, 0);
    EXPECT_FALSE(fs::exists(off / "drives.png"));
    EXPECT_TRUE(fs::exists(off / "plan.csv"));
}

TEST_F(PlotFiles, AnimateSpeedMustBeAPositiveNumber) {
    for (const char* bad : {"0", "-1", "x", "1e9", "nan"}) {
        const Result r = scarasim("run " + config("demo.yaml") + " --animate-speed " + bad + " -q -o " + quote((dir / "x").string()));
        EXPECT_EQ(r.code, 2) << bad << ": " << r.out;
        EXPECT_NE(r.out.find("--animate-speed"), std::string::npos) << r.out;
    }
}

}  // namespace
}  // namespace scarasim
