// Reading task files (YAML or INI) into the task model, with strict checking: unknown keys, wrong
// types, non-finite numbers and out-of-range values are InputErrors naming file, line, key and value.
#pragma once

#include <string>

#include "scarasim/io/config_tree.hpp"
#include "scarasim/io/task.hpp"

namespace scarasim {

/// The format from the extension: .yaml/.yml or .ini; throws InputError otherwise.
TaskFormat task_format_of(const std::string& path);

/// Reads and checks a task file; the robot is validated too.
Task load_task(const std::string& path);

/// The same from text already in memory; `file` is used in messages and for the default name.
Task parse_task(const std::string& text, const std::string& file, TaskFormat format);

/// Interprets a parsed tree (exposed for tests).
Task task_from_tree(const ConfigNode& root, const std::string& file);

}  // namespace scarasim
