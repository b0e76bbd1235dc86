// libFuzzer target: the INI task reader (inih -> ConfigNode tree in the YAML layout -> strict task
// reader, whose error keys are rewritten in the INI form by ini_key_of).
#include "fuzz_guard.hpp"
#include "scarasim/io/ini_keys.hpp"
#include "scarasim/io/task_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    return scarasim::fuzz::guarded(data, size, [](const std::string& text) {
        scarasim::parse_task(text, "fuzz.ini", scarasim::TaskFormat::ini);
    });
}
