// Helpers of the tests that run the real scarasim binary and look at the files it writes.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"

namespace scarasim::test {

namespace fs = std::filesystem;

inline const std::string kBinary = SCARASIM_BINARY;
inline const std::string kSource = SCARASIM_SOURCE_DIR;

/// `s` as one word of a POSIX shell.
inline std::string quote(const std::string& s) {
    std::string out = "'";
    for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

struct Result {
    int code;         ///< exit code, -1 when killed by a signal
    std::string out;  ///< what the command writes to its stdout (and stderr, where it redirects them there)
};

/// Runs a shell command and collects its output.
inline Result run_shell(const std::string& command) {
    FILE* pipe = popen(command.c_str(), "r");
    EXPECT_NE(pipe, nullptr) << command;
    if (!pipe) return {-1, ""};
    std::string out;
    std::array<char, 4096> buffer{};
    size_t n;
    while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) out.append(buffer.data(), n);
    const int status = pclose(pipe);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

/// What `scarasim ARGS...` does in-process (run_cli): its exit code and its two streams.
struct CliResult {
    int code;
    std::string out, err;
};
inline CliResult run_cli_in_process(std::vector<std::string> args) {
    args.insert(args.begin(), "scarasim");
    std::vector<const char*> argv;
    for (const auto& a : args) argv.push_back(a.c_str());
    std::ostringstream out, err;
    const int code = run_cli(static_cast<int>(argv.size()), argv.data(), out, err);
    return {code, out.str(), err.str()};
}

/// A file's bytes ("" when it cannot be read).
inline std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

/// A test in a fresh folder of its own (removed when the test passes, kept to look at when it fails).
class TempFolderTest : public ::testing::Test {
protected:
    fs::path dir;
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir = fs::temp_directory_path() / ("scarasim-" + std::string(info->test_suite_name()) + "-" +
                                           std::to_string(getpid()) + "-" + info->name());
        fs::remove_all(dir);
        fs::create_directories(dir);
    }
    void TearDown() override {
        if (!HasFailure()) fs::remove_all(dir);
    }
    /// Writes `text` to dir/name and returns the path.
    fs::path write(const std::string& name, const std::string& text) const {
        const fs::path p = dir / name;
        std::ofstream(p, std::ios::binary) << text;
        return p;
    }
};

}  // namespace scarasim::test
