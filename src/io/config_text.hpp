// What both task-file readers (yaml_tree.cpp, ini_tree.cpp) share: the text they accept and the
// words of their limits. Private to the io layer.
#pragma once

#include <string>
#include <string_view>

namespace scarasim::config_text {

/// "more than 100000 values", "nested deeper than 64 levels" (kMaxConfigValues, kMaxConfigDepth).
extern const std::string kLimitValues;
extern const std::string kLimitDepth;

/// Refuses what is not text (NUL bytes, UTF-16), drops a UTF-8 byte order mark and makes every line
/// end (CRLF, CR) a LF, so that the parsers see the same text whatever editor wrote it.
std::string normalized_text(const std::string& text, const std::string& file);

/// A located InputError for text that is not UTF-8: which byte, where.
void require_utf8(std::string_view s, const std::string& key, const char* what, const std::string& file, int line);

}  // namespace scarasim::config_text
