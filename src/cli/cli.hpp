// The scarasim command line: parses argv, runs the command, returns the exit code
// (0 success, 1 valid task that cannot be done, 2 bad usage or input).
#pragma once

#include <iosfwd>

namespace scarasim {

int run_cli(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

}  // namespace scarasim
