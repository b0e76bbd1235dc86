#include <csignal>
#include <iostream>

#include "cli.hpp"

int main(int argc, char** argv) {
    // A reader that closes its pipe early is a write error (EPIPE: exit 1 with a message), not a signal.
    std::signal(SIGPIPE, SIG_IGN);
    return scarasim::run_cli(argc, argv, std::cout, std::cerr);
}
