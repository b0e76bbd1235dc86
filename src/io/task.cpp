#include "scarasim/io/task.hpp"

#include "scarasim/core/error.hpp"
#include "scarasim/io/config_tree.hpp"
#include "scarasim/io/ini_keys.hpp"
#include "scarasim/motion/motion_geometry.hpp"

namespace scarasim {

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

InputError Task::locate(const InputError& e) const {
    if (!e.file().empty()) return e;
    return InputError(display_key(e.key()), e.message(), file, line_of(e.key()));
}

TaskFailure Task::locate(const TaskFailure& e) const {
    if (!e.file().empty()) return e;
    return TaskFailure(display_key(e.key()), e.message(), file, line_of(e.key()));
}

std::string Task::motion_label(int index) const {
    const size_t i = static_cast<size_t>(index);
    return display_key(motion_key(i)) + (i < motion.size() ? std::string(" (") + to_string(motion[i].type) + ")" : "");
}

std::string Task::describe(const Violation& v) const {
    return located_message(file, line_of(motion_key(static_cast<size_t>(v.motion))), motion_label(v.motion), v.describe());
}

}  // namespace scarasim
