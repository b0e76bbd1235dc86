// A task file read into one tree whatever its format: maps, lists and scalars, each with its line.
// YAML maps onto it directly; the INI form's sections and flat keys are mapped onto the same paths.
//
// Both readers are safe on any bytes: text that is not UTF-8 in a key or value, NUL bytes, a UTF-16
// file, YAML alias bombs ("billion laughs"), deep nesting and lines of any length end in an InputError
// naming the file and line (or parse correctly), in time and memory proportional to the input.
#pragma once

#include <cstddef>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace scarasim {

/// At most this many values (scalars, lists and maps, keys included; what YAML aliases copy counts)
/// in one task file's tree.
constexpr std::size_t kMaxConfigValues = 100000;
/// At most this many levels of nested lists and maps.
constexpr int kMaxConfigDepth = 64;

struct ConfigNode {
    enum class Kind { scalar, list, map };
    Kind kind = Kind::scalar;
    std::string value;  ///< scalar text
    int line = 0;       ///< 1-based line in the file, 0 unknown
    int key_line = 0;   ///< YAML: the line of the map key whose value this is (0: none or unknown)
    std::vector<ConfigNode> items;                            ///< list elements
    std::vector<std::pair<std::string, ConfigNode>> entries;  ///< map entries, in file order
    std::string section;  ///< INI only: the section a map was read from as written ("motion.10"), else empty

    const ConfigNode* find(const std::string& key) const;
    ConfigNode& entry(const std::string& key, int line);  ///< finds or appends a map entry
};

/// Parses YAML text (yaml-cpp). Throws InputError with file and line on a syntax error, on more than
/// kMaxConfigValues values or kMaxConfigDepth levels, and on keys or values that are not UTF-8.
/// A UTF-8 byte order mark and CRLF (or CR) line ends are accepted.
ConfigNode parse_yaml(const std::string& text, const std::string& file);

/// Parses INI text (inih) and maps it onto the YAML layout of the task format. Throws InputError with
/// file and line on a syntax error, an unknown section, a key given twice, a key name that is not
/// letters, digits and _, and keys or values that are not UTF-8. Lines may be of any length (inih's own
/// buffer holds 200 characters; see read_ini_entries). A BOM and CRLF line ends are accepted.
ConfigNode parse_ini(const std::string& text, const std::string& file);

/// One `name = value` of an INI text, exactly as inih reports it (inline comments and surrounding
/// white space removed), but with the whole section name (inih keeps 49 characters of it).
struct IniEntry {
    std::string section, name, value;
    int line = 0;          ///< the line of the entry
    int section_line = 0;  ///< the line of its [section] header, 0 before the first
};
struct IniEntries {
    std::vector<IniEntry> entries;
    int error_line = 0;  ///< the first line inih could not parse, 0 none
};

/// The entries of INI text as inih reads it, lines of any length included: a line that does not fit
/// inih's buffer is handed to inih as a short stand-in of the same kind (comment, section, entry,
/// continuation, error) and the real text is restored in the callback. Lines longer than `inih_line`
/// characters (with their line end) are always sent as stand-ins: tests pass 0 to check that the
/// stand-ins parse as inih parses the real lines. `text` is taken as it is (no BOM or CRLF handling
/// beyond inih's own).
IniEntries read_ini_entries(const std::string& text, std::size_t inih_line = std::numeric_limits<std::size_t>::max());

}  // namespace scarasim
