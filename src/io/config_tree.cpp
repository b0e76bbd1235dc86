#include "scarasim/io/config_tree.hpp"

#include <cstdio>
#include <cstring>

#include "config_text.hpp"
#include "scarasim/core/error.hpp"
#include "scarasim/io/input_file.hpp"

namespace scarasim {

const ConfigNode* ConfigNode::find(const std::string& key) const {
    for (const auto& [k, v] : entries)
        if (k == key) return &v;
    return nullptr;
}

ConfigNode& ConfigNode::entry(const std::string& key, int at_line) {
    for (auto& [k, v] : entries)
        if (k == key) return v;
    kind = Kind::map;
    ConfigNode child;
    child.kind = Kind::map;
    child.line = at_line;
    entries.emplace_back(key, std::move(child));
    return entries.back().second;
}

namespace config_text {

const std::string kLimitValues = "more than " + std::to_string(kMaxConfigValues) + " values";
const std::string kLimitDepth = "nested deeper than " + std::to_string(kMaxConfigDepth) + " levels";

std::string normalized_text(const std::string& text, const std::string& file) {
    auto starts = [&](const char* prefix, size_t n) { return text.size() >= n && std::memcmp(text.data(), prefix, n) == 0; };
    if (starts("\xFF\xFE", 2) || starts("\xFE\xFF", 2))
        throw InputError("", "the file is UTF-16 (or UTF-32) encoded; save it as UTF-8", file, 1);
    if (text.find('\0') != std::string::npos) throw InputError("", "not a text file (it contains NUL bytes)", file);
    const size_t from = starts("\xEF\xBB\xBF", 3) ? 3 : 0;
    if (text.find('\r', from) == std::string::npos) return from == 0 ? text : text.substr(from);
    std::string out;
    out.reserve(text.size() - from);
    for (size_t i = from; i < text.size(); ++i) {
        if (text[i] != '\r') out += text[i];
        else if (i + 1 >= text.size() || text[i + 1] != '\n') out += '\n';
    }
    return out;
}

void require_utf8(std::string_view s, const std::string& key, const char* what, const std::string& file, int line) {
    const size_t bad = invalid_utf8_offset(s);
    if (bad == std::string_view::npos) return;
    char byte[8];
    std::snprintf(byte, sizeof byte, "0x%02X", static_cast<unsigned char>(s[bad]));
    throw InputError(key, std::string(what) + " is not valid UTF-8 (byte " + byte + " at offset " + std::to_string(bad) +
                              "); save the file as UTF-8",
                     file, line);
}

}  // namespace config_text

}  // namespace scarasim
