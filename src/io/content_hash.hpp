// What makes two tasks the same task: a hash of a task file's tree in canonical form. Private to io.
#pragma once

#include <string>

#include "scarasim/io/config_tree.hpp"

namespace scarasim::content_hash {

/// The tree as unambiguous text: scalars as written (length-prefixed), list elements in order, map
/// entries sorted by key; no lines, sections or comments. Equal texts are equal trees.
std::string canonical_text(const ConfigNode& node);

/// SHA-256 of `bytes`, as 64 lowercase hex digits.
std::string sha256_hex(const std::string& bytes);

/// The hash a task is known by (Task::hash): SHA-256 of the canonical tree and the task's name.
std::string task_hash(const ConfigNode& root, const std::string& name);

}  // namespace scarasim::content_hash
