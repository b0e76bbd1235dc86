#include <gtest/gtest.h>

#include <sstream>
#include <vector>

#include "cli.hpp"

namespace scarasim {
namespace {

struct CliResult {
    int code;
    std::string out, err;
};

CliResult run(std::vector<std::string> args) {
    args.insert(args.begin(), "scarasim");
    std::vector<const char*> argv;
    for (const auto& a : args) argv.push_back(a.c_str());
    std::ostringstream out, err;
    const int code = run_cli(static_cast<int>(argv.size()), argv.data(), out, err);
    return {code, out.str(), err.str()};
}

TEST(Cli, FkPrintsTheTip) {
    const CliResult r = run({"fk", "90", "-90"});
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("tip          (0.25, 0.3) m"), std::string::npos) << r.out;
    const CliResult rad = run({"fk", "0", "0", "--rad", "--robot", "irb910sc-0.65"});
    EXPECT_NE(rad.out.find("tip          (0.65, 0) m"), std::string::npos) << rad.out;
}

TEST(Cli, IkExitCodes) {
    EXPECT_EQ(run({"ik", "0.4", "0.1"}).code, 0);
    const CliResult far = run({"ik", "0.7", "0"});
    EXPECT_EQ(far.code, 1);
    EXPECT_NE(far.out.find("beyond reach"), std::string::npos);
    // Behind the base only lefty is inside the joint limits.
    const CliResult behind = run({"ik", "-0.35", "-0.05", "--elbow", "righty"});
    EXPECT_EQ(behind.code, 1);
    EXPECT_NE(behind.out.find("joint 1"), std::string::npos) << behind.out;
    EXPECT_EQ(run({"ik", "-0.35", "-0.05", "--elbow", "lefty"}).code, 0);
}

TEST(Cli, BadUsageIsExitTwo) {
    EXPECT_EQ(run({}).code, 2);
    EXPECT_EQ(run({"fk", "1"}).code, 2);
    EXPECT_EQ(run({"fk", "1", "x"}).code, 2);
    EXPECT_EQ(run({"ik", "0.4", "0.1", "--elbow", "up"}).code, 2);
    const CliResult preset = run({"fk", "0", "0", "--robot", "irb910"});
    EXPECT_EQ(preset.code, 2);
    EXPECT_NE(preset.err.find("irb910sc-0.55"), std::string::npos) << preset.err;
    EXPECT_EQ(run({"fk", "nan", "0"}).code, 2);
    EXPECT_EQ(run({"frobnicate"}).code, 2);
}

TEST(Cli, VersionHelpAndPresets) {
    EXPECT_EQ(run({"--version"}).code, 0);
    EXPECT_EQ(run({"--help"}).code, 0);
    const CliResult p = run({"presets"});
    EXPECT_EQ(p.code, 0);
    for (const char* name : {"irb910sc-0.45", "irb910sc-0.55", "irb910sc-0.65", "assumed"})
        EXPECT_NE(p.out.find(name), std::string::npos) << name;
}

}  // namespace
}  // namespace scarasim
