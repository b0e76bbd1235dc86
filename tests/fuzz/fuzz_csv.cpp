// libFuzzer target: the numeric CSV reader of `scarasim compare`.
#include "fuzz_guard.hpp"
#include "scarasim/io/output_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    return scarasim::fuzz::guarded(data, size, [](const std::string& text) {
        scarasim::parse_csv(text, "fuzz.csv");
    });
}
