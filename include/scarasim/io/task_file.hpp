// Reading task files (YAML or INI) into the task model, with strict checking: unknown keys, wrong
// types, non-finite numbers and out-of-range values are InputErrors naming file, line, key and value.
#pragma once

#include <string>

#include "scarasim/io/config_tree.hpp"
#include "scarasim/io/task.hpp"

namespace scarasim {

/// The format from the extension: .yaml/.yml or .ini; throws InputError otherwise.
TaskFormat task_format_of(const std::string& path);

/// Reads and checks a task file; the robot is validated too. A file with a `sweep` (io/sweep) stands for
/// many tasks: an InputError that says to run it with batch.
Task load_task(const std::string& path);

/// The same from text already in memory; `file` is used in messages and for the default name.
Task parse_task(const std::string& text, const std::string& file, TaskFormat format);

/// Interprets a parsed tree (exposed for tests). Keys in errors are the YAML layout's.
Task task_from_tree(const ConfigNode& root, const std::string& file);

/// The same for a tree read from a file of `format`: an INI file's errors name keys as INI writes them
/// ("[motion.3] speed").
Task task_from_tree(const ConfigNode& root, const std::string& file, TaskFormat format);

/// Reads a task file's tree, unchecked (read_input_file's rules; then YAML or INI by the extension, which
/// it sets `format` to).
ConfigNode read_task_tree(const std::string& path, TaskFormat& format);

}  // namespace scarasim
