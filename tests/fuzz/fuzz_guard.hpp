// What every fuzz target checks: a reader given any bytes returns normally or throws InputError
// (bad input) or TaskFailure (a valid but impossible task). Any other exception is a bug: it is
// printed with its type and the target aborts, so that libFuzzer saves the input as a crash.
#pragma once

#include <cxxabi.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <typeinfo>

#include "scarasim/core/error.hpp"

namespace scarasim::fuzz {

inline std::string type_name(const std::type_info& type) {
    int status = 0;
    char* name = abi::__cxa_demangle(type.name(), nullptr, nullptr, &status);
    std::string out = status == 0 && name ? name : type.name();
    std::free(name);
    return out;
}

/// SCARASIM_FUZZ_VERBOSE=1 prints what each input gave (for triage: `fuzz_yaml_task FILE...`).
inline bool verbose() {
    static const bool on = std::getenv("SCARASIM_FUZZ_VERBOSE") != nullptr;
    return on;
}

template <class Read>
int guarded(const uint8_t* data, size_t size, Read read) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        read(text);
        if (verbose()) std::fprintf(stderr, "==scarasim-fuzz== accepted\n");
    } catch (const InputError& e) {
        if (verbose()) std::fprintf(stderr, "==scarasim-fuzz== InputError: %s\n", e.what());
    } catch (const TaskFailure& e) {
        if (verbose()) std::fprintf(stderr, "==scarasim-fuzz== TaskFailure: %s\n", e.what());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "==scarasim-fuzz== uncaught %s: %s\n", type_name(typeid(e)).c_str(), e.what());
        std::abort();
    } catch (...) {
        std::fprintf(stderr, "==scarasim-fuzz== uncaught exception of a type not derived from std::exception\n");
        std::abort();
    }
    return 0;
}

}  // namespace scarasim::fuzz
