// libFuzzer target: the YAML task reader (yaml-cpp -> ConfigNode tree -> strict task reader).
#include "fuzz_guard.hpp"
#include "scarasim/io/task_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    return scarasim::fuzz::guarded(data, size, [](const std::string& text) {
        scarasim::parse_task(text, "fuzz.yaml", scarasim::TaskFormat::yaml);
    });
}
