// A task file read into one tree whatever its format: maps, lists and scalars, each with its line.
// YAML maps onto it directly; the INI form's sections and flat keys are mapped onto the same paths.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace scarasim {

struct ConfigNode {
    enum class Kind { scalar, list, map };
    Kind kind = Kind::scalar;
    std::string value;  ///< scalar text
    int line = 0;       ///< 1-based line in the file, 0 unknown
    std::vector<ConfigNode> items;                            ///< list elements
    std::vector<std::pair<std::string, ConfigNode>> entries;  ///< map entries, in file order

    const ConfigNode* find(const std::string& key) const;
    ConfigNode& entry(const std::string& key, int line);  ///< finds or appends a map entry
};

/// Parses YAML text (yaml-cpp). Throws InputError with file and line on a syntax error.
ConfigNode parse_yaml(const std::string& text, const std::string& file);

/// Parses INI text (inih) and maps it onto the YAML layout of the task format. Throws InputError with
/// file and line on a syntax error, an unknown section or a key given twice.
ConfigNode parse_ini(const std::string& text, const std::string& file);

/// A key of the YAML layout as the INI form writes it: "motion[2].to.q" -> "[motion.3] to_q",
/// "robot.links[1].mass" -> "[link2] mass", "simulate.gains.kp" -> "[simulate] kp".
std::string ini_key_of(const std::string& yaml_key);

}  // namespace scarasim
