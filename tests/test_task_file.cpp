#include <gtest/gtest.h>

#include <fstream>

#include "scarasim/core/error.hpp"
#include "scarasim/io/config_tree.hpp"
#include "scarasim/io/ini_keys.hpp"
#include "scarasim/io/task_file.hpp"

namespace scarasim {
namespace {

const std::string kConfigs = std::string(SCARASIM_SOURCE_DIR) + "/configs/";

TEST(TaskFile, DemoYamlReadsAsWritten) {
    const Task t = load_task(kConfigs + "demo.yaml");
    EXPECT_EQ(t.name, "demo");
    EXPECT_EQ(t.robot.name, "irb910sc-0.55 (modified)");
    EXPECT_NEAR(rad_to_deg((*t.robot.max_acceleration)[1]), 6000.0, 1e-9);
    ASSERT_TRUE(t.start.xy.has_value());
    EXPECT_EQ(t.start.elbow, Elbow::righty);
    ASSERT_EQ(t.motion.size(), 3u);
    EXPECT_EQ(t.motion[0].type, MotionType::joint);
    EXPECT_EQ(t.motion[0].profile, ProfileKind::quintic);
    EXPECT_EQ(*t.motion[0].to.xy, Vec2(0.40, 0.30));
    EXPECT_EQ(t.motion[1].type, MotionType::line);
    EXPECT_EQ(*t.motion[1].speed, 0.5);
    EXPECT_EQ(t.simulate.controller, ControllerKind::computed_torque);
    EXPECT_EQ(t.simulate.kp, Vec2(400, 400));
    EXPECT_EQ(t.line_of("motion[1]"), 10);
    EXPECT_EQ(t.line_of("motion[1].speed"), 10);
    EXPECT_EQ(t.line_of("simulate.rtol"), 16);
}

TEST(TaskFile, IniTwinGivesTheSameTask) {
    const Task y = load_task(kConfigs + "demo.yaml");
    const Task i = load_task(kConfigs + "demo.ini");
    EXPECT_EQ(i.name, y.name);
    EXPECT_EQ(i.robot.q_min, y.robot.q_min);
    EXPECT_EQ(*i.robot.max_acceleration, *y.robot.max_acceleration);
    EXPECT_EQ(*i.robot.max_torque, *y.robot.max_torque);
    EXPECT_EQ(*i.start.xy, *y.start.xy);
    ASSERT_EQ(i.motion.size(), y.motion.size());
    for (size_t k = 0; k < i.motion.size(); ++k) {
        EXPECT_EQ(i.motion[k].type, y.motion[k].type);
        EXPECT_EQ(i.motion[k].to.xy, y.motion[k].to.xy);
        EXPECT_EQ(i.motion[k].to.elbow, y.motion[k].to.elbow);
        EXPECT_EQ(i.motion[k].duration, y.motion[k].duration);
        EXPECT_EQ(i.motion[k].speed, y.motion[k].speed);
        EXPECT_EQ(i.motion[k].profile, y.motion[k].profile);
    }
    EXPECT_EQ(i.simulate.integration.rtol, y.simulate.integration.rtol);
    EXPECT_EQ(i.simulate.kd, y.simulate.kd);
    EXPECT_EQ(i.line_of("motion[1].speed"), 23);
    EXPECT_EQ(i.line_of("motion[1]"), 20);  // the [motion.2] header
}

TEST(TaskFile, ContractIniFormReads) {
    const Task t = parse_task(R"(name = contract
[robot]
preset = irb910sc-0.55
gravity = 0, 0
joint_limits = -140, 140, -150, 150     ; q1 min, q1 max, q2 min, q2 max
max_velocity = 415, 659
viscous = 0.1, 0.2
coulomb = 0, 0
payload = 1.5
[link1]
length = 0.30
com = 0.15
mass = 5.0
inertia = 0.0375
[link2]
length = 0.25
com = 0.125
mass = 4.0
inertia = 0.0208
[start]
q = 0, 90
[motion.1]
type = joint
to_q = 10, 45
duration = 1.0
[simulate]
controller = pd
initial_q = 18, 18                      ; deg
initial_qd = 0, 0                       ; deg/s
[output]
dir = out/x
plots = false
)", "c.ini", TaskFormat::ini);
    EXPECT_EQ(t.robot.friction.viscous, Vec2(0.1, 0.2));
    EXPECT_EQ(t.robot.payload, 1.5);
    EXPECT_EQ(t.robot.links[1].inertia, 0.0208);
    EXPECT_NEAR(rad_to_deg(t.robot.q_min[1]), -150.0, 1e-12);
    EXPECT_NEAR(rad_to_deg((*t.motion[0].to.q)[1]), 45.0, 1e-12);
    EXPECT_NEAR(rad_to_deg((*t.simulate.initial_q)[0]), 18.0, 1e-12);
    EXPECT_EQ(t.simulate.controller, ControllerKind::pd);
    EXPECT_EQ(*t.output.dir, "out/x");
    EXPECT_FALSE(t.output.plots);
}

TEST(TaskFile, IniControllerModelSections) {
    const Task t = parse_task(R"([robot]
payload = 3
[controller_model]
payload = 0
[controller_link2]
mass = 4.5
[simulate]
duration = 1
)", "c.ini", TaskFormat::ini);
    ASSERT_TRUE(t.simulate.controller_robot.has_value());
    EXPECT_EQ(t.robot.payload, 3.0);
    EXPECT_EQ(t.simulate.controller_robot->payload, 0.0);
    EXPECT_EQ(t.simulate.controller_robot->links[1].mass, 4.5);
    EXPECT_EQ(t.robot.links[1].mass, 4.0);
    EXPECT_EQ(t.simulate.controller_robot->links[0].mass, 5.0);  // the rest from the plant
}

struct Bad {
    const char* name;
    TaskFormat format;
    std::string text;
    std::string key;      // expected in the message
    int line;             // expected line (0: not checked)
};

// How GoogleTest prints a case (instead of its 88 bytes): its name, format and text.
void PrintTo(const Bad& b, std::ostream* os) {
    *os << b.name << " (" << (b.format == TaskFormat::yaml ? "yaml" : "ini") << "): " << ::testing::PrintToString(b.text);
}

class MalformedTask : public ::testing::TestWithParam<Bad> {};

TEST_P(MalformedTask, IsRejectedNamingKeyAndLine) {
    const Bad& b = GetParam();
    try {
        parse_task(b.text, b.format == TaskFormat::yaml ? "bad.yaml" : "bad.ini", b.format);
        FAIL() << "accepted: " << b.text;
    } catch (const InputError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find(b.key), std::string::npos) << what;
        if (b.line > 0) {
            EXPECT_EQ(e.line(), b.line) << what;
        }
        EXPECT_EQ(what.rfind("bad.", 0), 0u) << what;  // starts with the file
    }
}

INSTANTIATE_TEST_SUITE_P(
    Table, MalformedTask,
    ::testing::Values(
        Bad{"UnknownTopKey", TaskFormat::yaml, "name: x\nsimulat: {rate: 10}\n", "simulat", 2},
        Bad{"TypoInLink", TaskFormat::yaml, "robot:\n  links:\n    - {lenght: 0.3}\n    - {}\n", "robot.links[0].lenght", 3},
        Bad{"WrongType", TaskFormat::yaml, "simulate: {rate: fast}\nmotion: []\n", "simulate.rate", 1},
        Bad{"NaN", TaskFormat::yaml, "robot: {payload: .nan}\n", "robot.payload", 1},
        Bad{"NaNText", TaskFormat::yaml, "robot: {payload: nan}\n", "robot.payload", 1},
        Bad{"Infinity", TaskFormat::yaml, "robot:\n  gravity: [0, -inf]\n", "robot.gravity[1]", 2},
        Bad{"NegativeMass", TaskFormat::yaml, "robot:\n  links:\n    - {mass: -1}\n    - {}\n", "robot.links[0].mass", 3},
        Bad{"ComOutsideLink", TaskFormat::yaml, "robot:\n  links:\n    - {}\n    - {com: 0.3}\n", "robot.links[1].com", 4},
        Bad{"LimitsReversed", TaskFormat::yaml, "robot: {joint_limits: [[10, -10], [-150, 150]]}\n", "robot.joint_limits[0]", 1},
        Bad{"OneLink", TaskFormat::yaml, "robot:\n  links: [{length: 0.3}]\n", "robot.links", 2},
        Bad{"UnknownPreset", TaskFormat::yaml, "robot: {preset: irb999}\n", "irb910sc-0.55", 1},
        Bad{"MissingType", TaskFormat::yaml, "motion:\n  - {to: [0.3, 0.1]}\n", "motion[0].type", 2},
        Bad{"BadType", TaskFormat::yaml, "motion:\n  - {type: spline}\n", "motion[0].type", 2},
        Bad{"MissingTarget", TaskFormat::yaml, "motion:\n  - {type: line, speed: 1, accel: 1}\n", "motion[0].to", 2},
        Bad{"KeyOfOtherType", TaskFormat::yaml, "motion:\n  - {type: line, to: [0.3, 0.1], radius: 2}\n", "motion[0].radius", 2},
        Bad{"ThreeCoordinates", TaskFormat::yaml, "start: {xy: [0.3, 0.1, 0.0]}\nmotion: []\n", "start.xy", 1},
        Bad{"BothQAndXy", TaskFormat::yaml, "start: {xy: [0.3, 0.1], q: [0, 0]}\n", "start", 1},
        Bad{"NegativeDuration", TaskFormat::yaml, "motion:\n  - {type: dwell, duration: -1}\n", "motion[0].duration", 2},
        Bad{"NoneWithoutDuration", TaskFormat::yaml, "simulate: {controller: none}\n", "simulate.duration", 1},
        Bad{"BadBool", TaskFormat::yaml, "output: {plots: maybe}\nsimulate: {duration: 1}\n", "output.plots", 1},
        Bad{"Empty", TaskFormat::yaml, "", "empty", 0},
        Bad{"OnlyComment", TaskFormat::yaml, "# nothing\n", "empty", 0},
        Bad{"NotAMap", TaskFormat::yaml, "- 1\n- 2\n", "expected a map", 1},
        Bad{"YamlSyntax", TaskFormat::yaml, "robot: {payload: [1, 2}\n", "YAML syntax", 1},
        Bad{"Binary", TaskFormat::yaml, std::string("\x7f" "ELF\x02\x01\x01\0\0\0", 10), "not a text file", 0},
        Bad{"DuplicateKey", TaskFormat::yaml, "name: a\nname: b\n", "name", 2},
        Bad{"NameWithSlash", TaskFormat::yaml, "name: ../x\nsimulate: {duration: 1}\n", "name", 1},
        Bad{"IniUnknownKey", TaskFormat::ini, "[robot]\npaylod = 3\n", "[robot] paylod", 2},
        Bad{"IniUnknownSection", TaskFormat::ini, "[simulation]\nrate = 10\n", "[simulation]", 1},
        Bad{"IniBadNumber", TaskFormat::ini, "[simulate]\nduration = 1\nrate = 1O0\n", "[simulate] rate", 3},
        Bad{"IniDuplicate", TaskFormat::ini, "[simulate]\nduration = 1\nduration = 2\n", "[simulate] duration", 3},
        Bad{"IniSyntax", TaskFormat::ini, "[simulate\nduration = 1\n", "INI syntax", 1},
        Bad{"IniEmpty", TaskFormat::ini, "\n; nothing\n", "empty", 0},
        Bad{"IniBinary", TaskFormat::ini, std::string("ab\0cd", 5), "not a text file", 0},
        Bad{"IniLinkThree", TaskFormat::ini, "[link1]\nmass = 1\n[link3]\nmass = 2\n", "link3", 3},
        Bad{"IniLinkIndexNotANumber", TaskFormat::ini, "[robot]\nlinks[zz] = 1\n", "[robot] links[zz]", 2},
        Bad{"IniMotionNotANumber", TaskFormat::ini, "[simulate]\nduration = 1\n[motion.x]\ntype = dwell\n", "[motion.x]", 3},
        Bad{"IniDottedKey", TaskFormat::ini, "[motion.1]\ntype = joint\nto.q = 1, 2\n", "[motion.1] to.q", 3},
        Bad{"IniToAndToQ", TaskFormat::ini, "[motion.1]\ntype = joint\nto = 0.3, 0.1\nto_q = 1, 2\n", "[motion.1] to_q", 4},
        Bad{"IniValueAndGroup", TaskFormat::ini, "[simulate]\ninitial = 1\ninitial_q = 1, 2\n", "[simulate] initial_q", 3},
        Bad{"IniLatin1", TaskFormat::ini, "[output]\ndir = caf\xe9\n", "[output] dir", 2},
        Bad{"YamlLatin1", TaskFormat::yaml, "output:\n  dir: caf\xe9\n", "output.dir", 2},
        Bad{"YamlTooDeep", TaskFormat::yaml, "x: " + std::string(1000, '['), "nested deeper than 64 levels", 1},
        Bad{"YamlAliasBomb", TaskFormat::yaml, "a: &a [x, x, x, x, x, x, x, x, x, x]\nb: &b [*a, *a, *a, *a, *a, *a, *a, *a, *a, *a]\n"
                                               "c: &c [*b, *b, *b, *b, *b, *b, *b, *b, *b, *b]\nd: &d [*c, *c, *c, *c, *c, *c, *c, *c, *c, *c]\n"
                                               "e: &e [*d, *d, *d, *d, *d, *d, *d, *d, *d, *d]\nf: [*e, *e, *e, *e, *e, *e, *e, *e, *e, *e]\n",
            "more than 100000 values", 0},
        Bad{"YamlComplexKey", TaskFormat::yaml, "robot: {[a]: 1}\n", "robot: a key must be a plain value", 1},
        Bad{"Utf16", TaskFormat::yaml, std::string("\xFF\xFEn\0a\0", 6), "UTF-16", 1}),
    [](const ::testing::TestParamInfo<Bad>& info) { return std::string(info.param.name); });

TEST(TaskFile, IniKeysAreShownAsTheIniFileWritesThem) {
    EXPECT_EQ(ini_key_of("motion[2].speed"), "[motion.3] speed");
    EXPECT_EQ(ini_key_of("motion[0].to.q"), "[motion.1] to_q");
    EXPECT_EQ(ini_key_of("motion[0].to.elbow"), "[motion.1] elbow");
    EXPECT_EQ(ini_key_of("motion[4]"), "[motion.5]");
    EXPECT_EQ(ini_key_of("robot.links[1].mass"), "[link2] mass");
    EXPECT_EQ(ini_key_of("robot.friction.viscous[0]"), "[robot] viscous[0]");
    EXPECT_EQ(ini_key_of("robot.joint_limits[1]"), "[robot] joint_limits[1]");
    EXPECT_EQ(ini_key_of("simulate.gains.kd"), "[simulate] kd");
    EXPECT_EQ(ini_key_of("simulate.initial.qd"), "[simulate] initial_qd");
    EXPECT_EQ(ini_key_of("simulate.controller_model.links[0].inertia"), "[controller_link1] inertia");
    EXPECT_EQ(ini_key_of("simulate.controller_model.payload"), "[controller_model] payload");
    EXPECT_EQ(ini_key_of("start.xy"), "[start] xy");
    EXPECT_EQ(ini_key_of("name"), "name");
    // In messages: validation of the robot, planning.
    try {
        parse_task("[link2]\nmass = -1\n[simulate]\nduration = 1\n", "v.ini", TaskFormat::ini);
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), "v.ini:2: [link2] mass: -1 must be > 0");
    }
}

TEST(TaskFile, IniMessagesNameTheSectionsAsWritten) {
    try {
        parse_task("[motion.10]\ntype = dwell\nduration = 1\n[motion.20]\ntype = dwell\nduration = -1\n", "g.ini", TaskFormat::ini);
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), "g.ini:6: [motion.20] duration: -1 must be >= 0 [s]");
    }
}

TEST(TaskFile, YamlAliasesAreCopiesAtTheirPlace) {
    const Task t = parse_task("start: {q: &q [10, 20]}\nmotion:\n  - {type: joint, to: {q: [0, 0]}, duration: 1}\n"
                              "  - {type: joint, to: {q: *q}, duration: 1}\n",
                              "a.yaml", TaskFormat::yaml);
    ASSERT_EQ(t.motion.size(), 2u);
    EXPECT_NEAR(rad_to_deg((*t.motion[1].to.q)[1]), 20.0, 1e-12);
    EXPECT_EQ(t.line_of("motion[1].to.q"), 4);  // the alias's line, not the anchor's
}

TEST(TaskFile, IniLongLinesKeepInihsRules) {
    const std::string v(5000, 'v');
    const Task t = parse_task("[output]\ndir =   " + v + ";not a comment ; a comment " + std::string(5000, 'c') + "\n" +
                                  "; " + std::string(20000, ';') + "\nplots = no\n[simulate]\nduration = 1\n",
                              "l.ini", TaskFormat::ini);
    EXPECT_EQ(*t.output.dir, v + ";not a comment");
    EXPECT_FALSE(t.output.plots);
    EXPECT_EQ(t.line_of("output.plots"), 4);
}

TEST(TaskFile, UnknownExtensionAndMissingFile) {
    EXPECT_THROW(load_task("task.json"), InputError);
    try {
        load_task("/nonexistent/task.yaml");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent/task.yaml"), std::string::npos);
    }
}

TEST(TaskFile, EveryConfigLoads) {
    for (const char* name : {"demo.yaml", "demo.ini", "joint_move.yaml", "two_lines.yaml", "three_lines.yaml",
                             "circle.yaml", "rectangle.yaml", "bezier.yaml", "unreachable.yaml", "free_swing.yaml",
                             "pick_and_place.yaml", "cycle_0kg.yaml", "cycle_3kg.yaml", "cycle_6kg.yaml"}) {
        EXPECT_NO_THROW(load_task(kConfigs + name)) << name;
    }
}

}  // namespace
}  // namespace scarasim

namespace scarasim {
namespace {

// The INI <-> YAML key table read both ways: each INI key goes to a YAML path that comes back to it.
TEST(TaskFile, IniKeysGoThereAndBackThroughOneTable) {
    const std::pair<const char*, const char*> keys[] = {
        {"robot", "viscous"},       {"robot", "coulomb"},     {"robot", "smoothing"},       {"robot", "payload"},
        {"controller_model", "viscous"}, {"controller_model", "payload"}, {"simulate", "kp"}, {"simulate", "kd"},
        {"simulate", "initial_q"}, {"simulate", "initial_qd"}, {"simulate", "rate"},       {"start", "xy"},
        {"output", "dir"},
    };
    for (const auto& [section, key] : keys) {
        const auto path = yaml_path_of(section, key);
        ASSERT_TRUE(path) << section;
        std::string dotted;
        for (const std::string& p : *path) dotted += (dotted.empty() ? "" : ".") + p;
        EXPECT_EQ(ini_key_of(dotted), "[" + std::string(section) + "] " + key) << dotted;
    }
    EXPECT_EQ(*yaml_path_of("robot", "viscous"), (std::vector<std::string>{"robot", "friction", "viscous"}));
    EXPECT_EQ(*yaml_path_of("", "name"), (std::vector<std::string>{"name"}));
    EXPECT_FALSE(yaml_path_of("robots", "payload"));
    EXPECT_EQ(motion_path_of("to_q"), (std::vector<std::string>{"to", "q"}));
    EXPECT_EQ(ini_key_of("motion[0].to.q[1]"), "[motion.1] to_q[1]");
    EXPECT_EQ(ini_key_of("motion[0].to.xy"), "[motion.1] to");
    EXPECT_EQ(ini_key_of("robot.friction"), "[robot] viscous/coulomb/smoothing");
    EXPECT_EQ(ini_key_of("robot.links"), "[link1]/[link2]");
    EXPECT_EQ(ini_key_of("robot.links[7].mass"), "robot.links[7].mass");  // not an INI section: as it is
}

}  // namespace
}  // namespace scarasim
