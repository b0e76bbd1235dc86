#include "scarasim/io/task.hpp"

#include "scarasim/io/config_tree.hpp"
#include "scarasim/core/error.hpp"

namespace scarasim {

const char* to_string(ProfileKind kind) {
    switch (kind) {
        case ProfileKind::automatic: return "automatic";
        case ProfileKind::cubic: return "cubic";
        case ProfileKind::quintic: return "quintic";
        case ProfileKind::trapezoid: return "trapezoid";
        case ProfileKind::scurve: return "scurve";
        case ProfileKind::time_optimal: return "time_optimal";
    }
    return "?";
}

int Task::line_of(const std::string& key) const {
    std::string k = key;
    while (!k.empty()) {
        const auto it = lines.find(k);
        if (it != lines.end()) return it->second;
        const size_t cut = k.find_last_of(".[");
        if (cut == std::string::npos) break;
        k = k.substr(0, cut);
    }
    return 0;
}

InputError Task::error(const std::string& key, const std::string& message) const {
    return InputError(display_key(key), message, file, line_of(key));
}

std::string Task::display_key(const std::string& key) const {
    return format == TaskFormat::ini ? ini_key_of(key) : key;
}

}  // namespace scarasim
