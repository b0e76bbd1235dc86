#include <gtest/gtest.h>

#include <sstream>
#include <vector>

#include "binary_support.hpp"

namespace scarasim {
namespace {

using test::CliResult;
CliResult run(std::vector<std::string> args) { return test::run_cli_in_process(std::move(args)); }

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

TEST(Cli, EveryUsageErrorSaysScarasimErrorAndExitsTwo) {
    const std::vector<std::vector<std::string>> bad = {
        {},          {"rnu", "t.yaml"}, {"--bogus"}, {"run"},  {"run", "t.yaml", "--quite"}, {"run", "t.yaml", "-o", "-q"},
        {"fk", "1"}, {"fk", "", "0"},   {"fk", "0x10", "0"},   {"fk", "inf", "0"}, {"fk", "1e999", "0"}, {"fk", "1,5", "0"},
        {"fk", " 1", "0"}, {"fk", "1e308", "1e308", "--rad"}, {"ik", "nan", "0"}, {"ik", "0.4", "0.1", "--elbow", "up"},
        {"compare", "a", "b", "--rtol", "x"}, {"batch", "t.yaml", "-j", "300"}, {"presets", "x"}, {"envelope", "-o", "-x"},
    };
    for (const auto& args : bad) {
        const CliResult r = run(args);
        std::string shown;
        for (const auto& a : args) shown += "'" + a + "' ";
        EXPECT_EQ(r.code, 2) << shown << r.err;
        EXPECT_EQ(r.err.rfind("scarasim: error: ", 0), 0u) << shown << r.err;
        EXPECT_EQ(r.err.find("internal error"), std::string::npos) << shown << r.err;
        EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << shown << r.err;  // one line
        EXPECT_TRUE(r.out.empty()) << shown << r.out;
    }
    EXPECT_EQ(run({"rnu", "t.yaml"}).err, "scarasim: error: unknown command 'rnu'; did you mean 'run'?\n");
    EXPECT_EQ(run({"run", "t.yaml", "--quite"}).err, "scarasim: error: run: unknown option '--quite'; did you mean '--quiet'?\n");
}

TEST(Cli, NumbersAreReadStrictlyButNegativeOnesStillWork) {
    EXPECT_NE(run({"fk", "-90", "90"}).out.find("q            (-90, 90) deg"), std::string::npos);
    EXPECT_NE(run({"fk", "+90", "-.5"}).out.find("q            (90, -0.5) deg"), std::string::npos);
    EXPECT_EQ(run({"ik", "-0.35", "-0.05", "--elbow", "lefty"}).code, 0);
    const CliResult big = run({"fk", "1e308", "1e308", "--rad"});
    EXPECT_EQ(big.err.find("nan"), std::string::npos) << big.err;
    EXPECT_NE(big.err.find("not a plausible joint angle"), std::string::npos) << big.err;
    EXPECT_EQ(run({"fk", "1e6", "-1e6"}).code, 0);  // the bound itself is allowed
    const CliResult hex = run({"fk", "0x10", "0"});
    EXPECT_EQ(hex.err, "scarasim: error: fk Q1: '0x10' is not a number of degrees (a finite decimal number such as -90 or 12.5)\n");
}

TEST(Cli, VersionHelpAndPresets) {
    EXPECT_EQ(run({"--version"}).code, 0);
    EXPECT_EQ(run({"--help"}).code, 0);
    EXPECT_EQ(run({"--version"}).out.rfind("scarasim ", 0), 0u);
    EXPECT_NE(run({"--help"}).out.find("Subcommands:"), std::string::npos);
    EXPECT_NE(run({"fk", "--help"}).out.find("--rad"), std::string::npos);
    const CliResult p = run({"presets"});
    EXPECT_EQ(p.code, 0);
    for (const char* name : {"irb910sc-0.45", "irb910sc-0.55", "irb910sc-0.65", "assumed"})
        EXPECT_NE(p.out.find(name), std::string::npos) << name;
}

}  // namespace
}  // namespace scarasim
