// End-to-end: the real scarasim binary on the configs, golden files, malformed input and batch runs.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace {

const std::string kBinary = SCARASIM_BINARY;
const std::string kSource = SCARASIM_SOURCE_DIR;

struct Result {
    int code;
    std::string out;  // stdout and stderr together
};

std::string quote(const std::string& s) {
    std::string out = "'";
    for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

Result scarasim(const std::string& args, const fs::path& cwd = {}) {
    const std::string command =
        (cwd.empty() ? std::string() : "cd " + quote(cwd.string()) + " && ") + quote(kBinary) + " " + args + " 2>&1";
    FILE* pipe = popen(command.c_str(), "r");
    EXPECT_NE(pipe, nullptr);
    std::string out;
    std::array<char, 4096> buffer{};
    size_t n;
    while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) out.append(buffer.data(), n);
    const int status = pclose(pipe);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

class EndToEnd : public ::testing::Test {
protected:
    fs::path dir;
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir = fs::temp_directory_path() / ("scarasim-e2e-" + std::to_string(getpid()) + "-" + info->name());
        fs::remove_all(dir);
        fs::create_directories(dir);
    }
    void TearDown() override {
        if (!HasFailure()) fs::remove_all(dir);
    }
    std::string config(const std::string& name) const { return quote(kSource + "/configs/" + name); }
    std::string out(const std::string& name) const { return quote((dir / name).string()); }
    fs::path write(const std::string& name, const std::string& text) const {
        const fs::path p = dir / name;
        std::ofstream(p, std::ios::binary) << text;
        return p;
    }
};

TEST_F(EndToEnd, DemoWritesEveryOutput) {
    const Result r = scarasim("run " + config("demo.yaml") + " -o " + out("demo"));
    ASSERT_EQ(r.code, 0) << r.out;
    for (const char* f : {"plan.csv", "sim.csv", "summary.json", "arm.png", "envelope.png", "joints.png", "torques.png", "error.png"}) {
        ASSERT_TRUE(fs::exists(dir / "demo" / f)) << f;
        EXPECT_GT(fs::file_size(dir / "demo" / f), 1000u) << f;
    }
    EXPECT_EQ(slurp(dir / "demo" / "arm.png").substr(1, 3), "PNG");
    for (const auto& e : fs::directory_iterator(dir / "demo")) {  // no temporary or gnuplot files left
        EXPECT_NE(e.path().extension(), ".tmp") << e.path();
        EXPECT_NE(e.path().filename().string()[0], '.') << e.path();
    }
    const std::string summary = slurp(dir / "demo" / "summary.json");
    EXPECT_NE(summary.find("\"status\": \"ok\""), std::string::npos);
    EXPECT_NE(summary.find("\"rhs_evaluations\""), std::string::npos);
    const std::string plan = slurp(dir / "demo" / "plan.csv");
    EXPECT_EQ(plan.substr(0, plan.find('\n')), "t,q1,q2,qd1,qd2,qdd1,qdd2,tau1,tau2,x,y,xd,yd,det_j,reachable");
    const std::string sim = slurp(dir / "demo" / "sim.csv");
    EXPECT_EQ(sim.substr(0, sim.find('\n')), "t,q1,q2,qd1,qd2,qdd1,qdd2,tau1,tau2,x,y,xd,yd,energy,q1_ref,q2_ref,x_ref,y_ref,e_xy");
}

TEST_F(EndToEnd, TimeOptimalCycleReportsMotorSizingAndDrawsThePhasePlane) {
    const Result r = scarasim("run " + config("cycle_3kg.yaml") + " -o " + out("cycle"));
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("motor sizing: cycle"), std::string::npos) << r.out;
    EXPECT_GT(fs::file_size(dir / "cycle" / "phase.png"), 1000u);
    const std::string summary = slurp(dir / "cycle" / "summary.json");
    for (const char* key : {"\"peak_tau\"", "\"rms_tau\"", "\"peak_power\"", "\"energy\"", "\"peak_qd\""})
        EXPECT_NE(summary.find(key), std::string::npos) << key;
    const Result c = scarasim("check " + config("cycle_6kg.yaml"));
    EXPECT_EQ(c.code, 0);
    EXPECT_NE(c.out.find("motor sizing"), std::string::npos);
}

TEST_F(EndToEnd, AnimateAddsAGif) {
    const Result r = scarasim("run " + config("circle.yaml") + " --animate -q -o " + out("circle"));
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_EQ(slurp(dir / "circle" / "arm.gif").substr(0, 6), "GIF89a");
}

TEST_F(EndToEnd, YamlAndIniTwinsGiveByteIdenticalCsv) {
    ASSERT_EQ(scarasim("run " + config("demo.yaml") + " --no-plots -q -o " + out("y")).code, 0);
    ASSERT_EQ(scarasim("run " + config("demo.ini") + " --no-plots -q -o " + out("i")).code, 0);
    for (const char* f : {"plan.csv", "sim.csv"}) EXPECT_TRUE(slurp(dir / "y" / f) == slurp(dir / "i" / f)) << f;
}

TEST_F(EndToEnd, RunsAreDeterministic) {
    ASSERT_EQ(scarasim("run " + config("pick_and_place.yaml") + " --no-plots -q -o " + out("a")).code, 0);
    ASSERT_EQ(scarasim("run " + config("pick_and_place.yaml") + " --no-plots -q -o " + out("b")).code, 0);
    for (const char* f : {"plan.csv", "sim.csv"}) EXPECT_TRUE(slurp(dir / "a" / f) == slurp(dir / "b" / f)) << f;
}

// The plan involves no integration: it must match to rounding. The simulation is integrated at
// rtol 1e-10; a change of the last bit anywhere moves it a little: measured, when sin/cos changed by up
// to one ulp, 2.7e-8 in qd and 1.2e-6 in qdd (where the smoothed Coulomb friction amplifies state
// differences, at the final row where qdd is near 0) - so such a change needs regenerated goldens
// (scripts/update_golden.sh) while a wrong formula moves them by orders of magnitude more.
TEST_F(EndToEnd, GoldenFilesStillMatch) {
    for (const char* name : {"two_lines_pd", "free_swing_2s", "rectangle_feedforward"}) {
        const std::string task = quote(kSource + "/tests/golden/" + name + ".yaml");
        ASSERT_EQ(scarasim("run " + task + " -q -o " + out(name)).code, 0) << name;
        for (const char* f : {"plan.csv", "sim.csv"}) {
            const fs::path golden = fs::path(kSource) / "tests/golden" / name / f;
            if (!fs::exists(golden)) continue;  // free swing has no plan
            const bool plan = std::string(f) == "plan.csv";
            const Result c = scarasim("compare " + quote(golden.string()) + " " + quote((dir / name / f).string()) +
                                      (plan ? " --rtol 1e-9 --atol 1e-12" : " --rtol 1e-6 --atol 1e-6"));
            EXPECT_EQ(c.code, 0) << name << "/" << f << ": " << c.out;
        }
    }
}

TEST_F(EndToEnd, ConfigsRunWithTheirExpectedOutcome) {
    const std::pair<const char*, int> expected[] = {
        {"joint_move.yaml", 0}, {"two_lines.yaml", 0}, {"three_lines.yaml", 0}, {"circle.yaml", 0},
        {"rectangle.yaml", 0},  {"bezier.yaml", 0},    {"free_swing.yaml", 0},  {"pick_and_place.yaml", 0},
        {"unreachable.yaml", 1}, {"cycle_0kg.yaml", 0}, {"cycle_3kg.yaml", 0}, {"cycle_6kg.yaml", 0}};
    for (const auto& [name, code] : expected) {
        const Result r = scarasim("run " + config(name) + " --no-plots -q -o " + out(name));
        EXPECT_EQ(r.code, code) << name << ": " << r.out;
        EXPECT_TRUE(fs::exists(dir / name / "summary.json")) << name;
    }
    const std::string summary = slurp(dir / "unreachable.yaml" / "summary.json");
    EXPECT_NE(summary.find("\"status\": \"failed\""), std::string::npos);
    EXPECT_NE(summary.find("outside the workspace"), std::string::npos);
    EXPECT_TRUE(fs::exists(dir / "unreachable.yaml" / "plan.csv"));  // what was computed is kept
    EXPECT_FALSE(fs::exists(dir / "unreachable.yaml" / "sim.csv"));
    const Result c = scarasim("check " + config("unreachable.yaml"));
    EXPECT_EQ(c.code, 1);
    EXPECT_NE(c.out.find("unreachable.yaml:8: motion[1] (line): point"), std::string::npos) << c.out;
    EXPECT_EQ(scarasim("check " + config("demo.yaml")).code, 0);
}

TEST_F(EndToEnd, JointLimitStopsTheRunAndKeepsTheRows) {
    const fs::path task = write("limit.yaml", R"(name: limit
robot:
  links:
    - {length: 0.30, com: 0.15, mass: 1.0, inertia: 0.03}
    - {length: 0.25, com: 0.125, mass: 1.0, inertia: 0.0208333}
  gravity: [0, -9.81]
  joint_limits: [[-60, 170], [-170, 170]]
start: {q: [18, 18]}
simulate: {controller: none, duration: 2.0, rate: 100}
)");
    const Result r = scarasim("run " + quote(task.string()) + " --no-plots -o " + out("limit"));
    EXPECT_EQ(r.code, 1) << r.out;
    EXPECT_NE(r.out.find("joint 1 reached its limit -60 deg"), std::string::npos) << r.out;
    const std::string summary = slurp(dir / "limit" / "summary.json");
    EXPECT_NE(summary.find("\"joint_limit_event\""), std::string::npos);
    EXPECT_NE(summary.find("\"status\": \"failed\""), std::string::npos);
    const std::string sim = slurp(dir / "limit" / "sim.csv");
    EXPECT_GT(std::count(sim.begin(), sim.end(), '\n'), 10);
}

TEST_F(EndToEnd, MalformedTasksGiveExitTwoOrOneAndLeaveNoCsv) {
    struct Case {
        const char* file;
        std::string text;
        int code;
        const char* expected;
    };
    const Case cases[] = {
        {"type.yaml", "simulate: {rate: [1, 2]}\nmotion: [{type: dwell, duration: 1}]\n", 2, "bad/type.yaml:1: simulate.rate"},
        {"unknown.yaml", "motion: [{type: dwell, duration: 1, speeed: 2}]\n", 2, "motion[0].speeed: unknown key"},
        {"nan.ini", "[simulate]\nduration = nan\n", 2, "bad/nan.ini:2: [simulate] duration"},
        {"nomotion.yaml", "name: x\n", 2, "simulate.duration"},
        {"empty.yaml", "", 2, "empty"},
        {"garbage.yaml", std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16), 2, "not a text file"},
        {"far.yaml", "motion:\n  - {type: joint, to: {q: [0, 60]}, duration: 1}\n  - {type: joint, to: {xy: [0.71, 0.10]}, duration: 1}\n",
         1, "bad/far.yaml:3: motion[1].to: point (0.71, 0.1) is outside the workspace (reach 0.55 m)"},
        {"start.yaml", "start: {xy: [0.9, 0]}\nmotion: [{type: dwell, duration: 1}]\n", 1, "bad/start.yaml:1: start.xy"},
    };
    fs::create_directories(dir / "bad");
    for (const Case& c : cases) {
        write("bad/" + std::string(c.file), c.text);
        const std::string folder = std::string("out-") + c.file;
        // Run from the test folder so that the message shows the relative path as given.
        const Result r = scarasim("run " + quote("bad/" + std::string(c.file)) + " -o " + out(folder), dir);
        EXPECT_EQ(r.code, c.code) << c.file << ": " << r.out;
        EXPECT_NE(r.out.find(c.expected), std::string::npos) << c.file << ": " << r.out;
        EXPECT_FALSE(fs::exists(dir / folder / "plan.csv")) << c.file;
        EXPECT_FALSE(fs::exists(dir / folder / "sim.csv")) << c.file;
    }
    EXPECT_EQ(scarasim("run " + out("missing.yaml")).code, 2);
    EXPECT_EQ(scarasim("run").code, 2);
    EXPECT_EQ(scarasim("run " + config("demo.yaml") + " --bogus").code, 2);
}

TEST_F(EndToEnd, CompareReportsTheWorstColumnAndRow) {
    write("a.csv", "t,x,y\n0,1,2\n1,1.5,2.5\n2,2,3\n");
    write("b.csv", "t,x,y\n0,1,2\n1,1.5,2.5000001\n2,2,3\n");
    write("c.csv", "t,x,z\n0,1,2\n");
    EXPECT_EQ(scarasim("compare " + out("a.csv") + " " + out("a.csv")).code, 0);
    const Result diff = scarasim("compare " + out("a.csv") + " " + out("b.csv"));
    EXPECT_EQ(diff.code, 1);
    EXPECT_NE(diff.out.find("column y, row 2"), std::string::npos) << diff.out;
    EXPECT_EQ(scarasim("compare " + out("a.csv") + " " + out("b.csv") + " --rtol 1e-6").code, 0);
    EXPECT_EQ(scarasim("compare " + out("a.csv") + " " + out("c.csv")).code, 1);
    EXPECT_EQ(scarasim("compare " + out("a.csv") + " " + out("nope.csv")).code, 2);
}

TEST_F(EndToEnd, BatchRunsInParallelWithShards) {
    std::string files;
    for (int k = 0; k < 5; ++k) {
        const fs::path t = write("sweep" + std::to_string(k) + ".yaml",
                                 "name: sweep" + std::to_string(k) + "\nrobot: {payload: " + std::to_string(k) +
                                     "}\nstart: {xy: [0.4, 0]}\nmotion: [{type: line, to: [0.2, 0.3], speed: 0.5, accel: 2}]\n");
        files += " " + quote(t.string());
    }
    const fs::path bad = write("broken.yaml", "robot: {payload: -1}\n");
    const Result all = scarasim("batch" + files + " " + quote(bad.string()) + " -j 2 -o " + out("all"));
    EXPECT_EQ(all.code, 2) << all.out;
    const std::string csv = slurp(dir / "all" / "batch.csv");
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 7);
    EXPECT_NE(csv.find("invalid"), std::string::npos);
    EXPECT_NE(csv.find("robot.payload"), std::string::npos);
    for (int k = 0; k < 5; ++k) EXPECT_TRUE(fs::exists(dir / "all" / ("sweep" + std::to_string(k)) / "sim.csv")) << k;
    // Shards split the list and together cover it once.
    const Result one = scarasim("batch" + files + " --shard 1/2 -o " + out("s1"));
    const Result two = scarasim("batch" + files + " --shard 2/2 -o " + out("s2"));
    EXPECT_EQ(one.code, 0) << one.out;
    EXPECT_EQ(two.code, 0) << two.out;
    EXPECT_TRUE(fs::exists(dir / "s1" / "sweep0") && fs::exists(dir / "s1" / "sweep2") && fs::exists(dir / "s1" / "sweep4"));
    EXPECT_TRUE(fs::exists(dir / "s2" / "sweep1") && fs::exists(dir / "s2" / "sweep3"));
    EXPECT_FALSE(fs::exists(dir / "s2" / "sweep0"));
    // The same task gives the same CSV in a batch as alone.
    ASSERT_EQ(scarasim("run " + quote((dir / "sweep3.yaml").string()) + " --no-plots -q -o " + out("alone")).code, 0);
    EXPECT_TRUE(slurp(dir / "alone" / "sim.csv") == slurp(dir / "all" / "sweep3" / "sim.csv"));
    EXPECT_EQ(scarasim("batch" + files + " --shard 3/2").code, 2);
}

TEST_F(EndToEnd, KinematicsVerbsTakeTheRobotOfATask) {
    const Result fk = scarasim("fk 0 0 --task " + config("free_swing.yaml"));
    EXPECT_EQ(fk.code, 0);
    EXPECT_NE(fk.out.find("tip          (0.55, 0) m"), std::string::npos) << fk.out;
    EXPECT_EQ(scarasim("ik 0.3 0.2 --task " + config("demo.ini")).code, 0);
    EXPECT_EQ(scarasim("fk 0 0 --task " + config("demo.yaml") + " --robot irb910sc-0.45").code, 2);
    const Result env = scarasim("envelope --robot irb910sc-0.45 -o " + out("env.png") + " --csv " + out("env.csv"));
    EXPECT_EQ(env.code, 0) << env.out;
    EXPECT_GT(fs::file_size(dir / "env.png"), 1000u);
    const std::string csv = slurp(dir / "env.csv");
    EXPECT_EQ(csv.substr(0, csv.find('\n')), "elbow,edge,q1,q2,x,y");
}

}  // namespace
