// One table of names per enum: it drives parsing, to_string and the list of allowed values in messages.
//   inline constexpr NameTable<Elbow, 2> kElbowNames{{{Elbow::righty, "righty"}, {Elbow::lefty, "lefty"}}};
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace scarasim {

template <typename Enum>
struct NamedValue {
    Enum value;
    const char* name;
};

template <typename Enum, std::size_t N>
using NameTable = std::array<NamedValue<Enum>, N>;

/// The name of `value` in `table` ("?" for a value not in it).
template <typename Enum, std::size_t N>
constexpr const char* name_in(const NameTable<Enum, N>& table, Enum value) {
    for (const auto& entry : table)
        if (entry.value == value) return entry.name;
    return "?";
}

/// The value named `name`, or nullopt.
template <typename Enum, std::size_t N>
std::optional<Enum> value_named(const NameTable<Enum, N>& table, std::string_view name) {
    for (const auto& entry : table)
        if (name == entry.name) return entry.value;
    return std::nullopt;
}

/// "a, b or c" (with `last` between the last two).
template <typename Enum, std::size_t N>
std::string names_of(const NameTable<Enum, N>& table, const char* last = " or ") {
    std::string out;
    for (std::size_t i = 0; i < N; ++i) {
        if (i > 0) out += i + 1 == N ? last : ", ";
        out += table[i].name;
    }
    return out;
}

}  // namespace scarasim
