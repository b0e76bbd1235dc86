// Reading JSON back (summary.json of an earlier run, for batch --resume): RFC 8259 text into a tree.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace scarasim {

/// A JSON value. Numbers are doubles (what JsonWriter writes reads back to the same double).
struct JsonValue {
    enum class Kind { null, boolean, number, string, array, object };
    Kind kind = Kind::null;
    bool boolean = false;
    double number = 0.0;
    std::string text;                                       ///< a string's characters (UTF-8)
    std::vector<JsonValue> items;                           ///< an array's elements
    std::vector<std::pair<std::string, JsonValue>> members;  ///< an object's members, in order

    /// The member `key` of an object (the last of that name), nullptr if absent or not an object.
    const JsonValue* find(const std::string& key) const;
    bool is_number() const { return kind == Kind::number; }
    bool is_string() const { return kind == Kind::string; }
};

/// Parses one JSON text (white space around it allowed, nothing else after it); at most 64 levels of
/// nesting. Throws InputError naming `file` and the line on malformed text.
JsonValue parse_json(const std::string& text, const std::string& file);

}  // namespace scarasim
