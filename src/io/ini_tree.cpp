// The INI reader of task files: inih's entries (lines of any length) into a ConfigNode tree in the
// YAML layout of the task format (io/ini_keys maps the keys).
#include <ini.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <map>
#include <new>
#include <optional>
#include <set>
#include <string_view>
#include <unordered_map>

#include "config_text.hpp"
#include "scarasim/core/error.hpp"
#include "scarasim/io/config_tree.hpp"
#include "scarasim/io/ini_keys.hpp"

namespace scarasim {

using namespace config_text;

namespace {

// inih's parsing of one line (ini.c, r55, with the options Debian builds it with: multi-line values,
// inline comments after ';', start comments ';' and '#', BOM), on a line of any length.
bool ini_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\v' || c == '\f' || c == '\r'; }

// find_chars_or_comment: the first character of `chars`, or an inline comment (';' after white space).
size_t ini_find(std::string_view s, const char* chars) {
    bool was_space = false;
    size_t i = 0;
    for (; i < s.size(); ++i) {
        if (chars && std::strchr(chars, s[i])) break;
        if (was_space && s[i] == ';') break;
        was_space = ini_space(s[i]);
    }
    return i;
}

std::string_view ini_trim(std::string_view s) {
    while (!s.empty() && ini_space(s.front())) s.remove_prefix(1);
    while (!s.empty() && ini_space(s.back())) s.remove_suffix(1);
    return s;
}

struct IniLine {
    enum class Kind { nothing, continuation, section, entry, error } kind = Kind::nothing;
    std::string_view section, name, value;
};

IniLine classify_ini_line(std::string_view line, bool first_line, bool continuation_possible) {
    IniLine out;
    size_t begin = first_line && line.size() >= 3 && line.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;
    size_t end = line.size();
    while (end > begin && ini_space(line[end - 1])) --end;
    while (begin < end && ini_space(line[begin])) ++begin;
    const std::string_view start = line.substr(begin, end - begin);
    if (start.empty() || start[0] == ';' || start[0] == '#') return out;
    if (continuation_possible && begin > 0) {
        out.kind = IniLine::Kind::continuation;
        out.value = start;  // r55 keeps a continuation line whole (no inline comment)
        return out;
    }
    if (start[0] == '[') {
        const std::string_view rest = start.substr(1);
        const size_t close = ini_find(rest, "]");
        if (close < rest.size() && rest[close] == ']') {
            out.kind = IniLine::Kind::section;
            out.section = rest.substr(0, close);
        } else {
            out.kind = IniLine::Kind::error;
        }
        return out;
    }
    const size_t separator = ini_find(start, "=:");
    if (separator == start.size() || (start[separator] != '=' && start[separator] != ':')) {
        out.kind = IniLine::Kind::error;
        return out;
    }
    out.kind = IniLine::Kind::entry;
    out.name = ini_trim(start.substr(0, separator));
    std::string_view value = start.substr(separator + 1);
    value = value.substr(0, ini_find(value, nullptr));
    out.value = ini_trim(value);
    return out;
}

// The reader inih calls for each line (fgets semantics). It hands inih each line whole when it fits,
// else a stand-in that inih parses into the same kind of line; it keeps what inih needs to be told
// back: the current line, its kind and text, the whole section name and the previous key.
struct IniReader {
    const std::string* text = nullptr;
    size_t inih_line = 0;  // longest line handed over as it is (with its '\n')
    size_t position = 0;
    int line = 0;
    bool stand_in = false;
    IniLine current;
    std::string section, previous_name;
    int section_line = 0;
    IniEntries result;
};

char* read_ini_line(char* buffer, int size, void* stream) {
    auto* r = static_cast<IniReader*>(stream);
    const std::string& text = *r->text;
    if (r->position >= text.size() || size < 8) return nullptr;
    const size_t end = text.find('\n', r->position);
    const size_t stop = end == std::string::npos ? text.size() : end + 1;
    const std::string_view whole(text.data() + r->position, stop - r->position);
    const std::string_view line = whole.substr(0, end == std::string::npos ? whole.size() : whole.size() - 1);
    r->position = stop;
    ++r->line;
    // inih continues a value only after a key with a name (it keeps that state itself: previous_name
    // mirrors it).
    r->current = classify_ini_line(line, r->line == 1, !r->previous_name.empty());
    using Kind = IniLine::Kind;
    if (r->current.kind == Kind::section) {
        r->section = std::string(r->current.section);
        r->section_line = r->line;
        r->previous_name.clear();
    }
    r->stand_in = whole.size() > std::min(r->inih_line, static_cast<size_t>(size - 1));
    if (!r->stand_in) {
        std::memcpy(buffer, whole.data(), whole.size());
        buffer[whole.size()] = '\0';
    } else {
        const char* s = "\n";
        switch (r->current.kind) {
            case Kind::nothing: s = "\n"; break;
            case Kind::continuation: s = " v\n"; break;
            case Kind::section: s = "[s]\n"; break;
            case Kind::entry: s = r->current.name.empty() ? "=v\n" : "k=v\n"; break;
            case Kind::error: s = "?\n"; break;
        }
        std::strcpy(buffer, s);
    }
    return buffer;
}

int on_ini_pair(void* user, const char*, const char* name, const char* value) {
    auto* r = static_cast<IniReader*>(user);
    IniEntry e;
    e.section = r->section;
    e.line = r->line;
    e.section_line = r->section_line;
    if (r->current.kind == IniLine::Kind::continuation) {
        e.name = r->previous_name;
        e.value = r->stand_in ? std::string(r->current.value) : std::string(value);
    } else {
        e.name = r->stand_in ? std::string(r->current.name) : std::string(name);
        e.value = r->stand_in ? std::string(r->current.value) : std::string(value);
        r->previous_name = e.name;
    }
    r->result.entries.push_back(std::move(e));
    return 1;
}

}  // namespace

IniEntries read_ini_entries(const std::string& text, size_t inih_line) {
    IniReader reader;
    reader.text = &text;
    reader.inih_line = inih_line;
    const int result = ini_parse_stream(&read_ini_line, &reader, &on_ini_pair, &reader);
    if (result < 0) throw std::bad_alloc();  // inih: its line buffer could not be allocated
    reader.result.error_line = result;
    return std::move(reader.result);
}

namespace {

ConfigNode scalar_or_list(const std::string& value, int line, size_t& values, const std::string& key, const std::string& file) {
    ConfigNode node;
    node.line = line;
    const size_t items = static_cast<size_t>(std::count(value.begin(), value.end(), ',')) + 1;
    if (items > kMaxConfigValues - values) throw InputError(key, kLimitValues, file, line);
    values += items;
    if (value.find(',') == std::string::npos) {
        node.value = value;
        return node;
    }
    node.kind = ConfigNode::Kind::list;
    size_t start = 0;
    while (true) {
        const size_t comma = value.find(',', start);
        const std::string_view item = ini_trim(std::string_view(value).substr(start, comma == std::string::npos ? std::string::npos : comma - start));
        ConfigNode element;
        element.line = line;
        element.value = std::string(item);
        node.items.push_back(std::move(element));
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    return node;
}

// A section "<prefix>N" (motion.N, linkN, controller_linkN): its number, if it is one.
enum class Numbered { no, yes, bad };
Numbered section_number(const std::string& section, const std::string& prefix, int& number) {
    if (section.rfind(prefix, 0) != 0) return Numbered::no;
    const std::string digits = section.substr(prefix.size());
    if (digits.empty() || digits.size() > 4 || !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
        return Numbered::bad;
    number = std::stoi(digits);  // 1 to 4 digits: cannot fail
    return Numbered::yes;
}

class IniTreeBuilder {
public:
    explicit IniTreeBuilder(const std::string& file) : file_(file) {
        root.kind = ConfigNode::Kind::map;
        root.line = 1;
    }

    ConfigNode root;

    void add(const IniEntry& e) {
        const std::string shown = e.section.empty() ? e.name : "[" + e.section + "] " + e.name;
        require_utf8(e.section, "", "the section name", file_, e.section_line);
        require_utf8(e.name, "", "the key", file_, e.line);
        require_utf8(e.value, shown, "the value", file_, e.line);
        if (e.name.empty()) throw InputError(e.section.empty() ? "" : "[" + e.section + "]", "a key name is missing before '='", file_, e.line);
        // [sweep] names task keys as paths: robot.payload, motion[0].speed (io/sweep checks them).
        const bool sweep = e.section == "sweep";
        if (!std::all_of(e.name.begin(), e.name.end(), [&](char c) {
                return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || (sweep && (c == '.' || c == '[' || c == ']'));
            }))
            throw InputError(shown, sweep ? "not a key of the task: write it as the YAML form does, e.g. robot.payload or motion[0].speed"
                                          : "not a key name: keys are letters, digits and _",
                             file_, e.line);
        if (!seen_.insert(e.section + "\n" + e.name).second)
            throw InputError(shown, "key given twice (or a continuation line)", file_, e.line);
        ConfigNode leaf = scalar_or_list(e.value, e.line, values_, shown, file_);

        int number = 0;
        const bool motion_section = e.section.rfind("motion.", 0) == 0;
        if (motion_section) {
            ConfigNode& motion = numbered(e, "motion.", motions_, "motion sections are [motion.N] with N a whole number below 10000");
            const std::vector<std::string> path = motion_path_of(e.name);  // to_q: {to, q}
            if (path.front() == "to" && motion.find("to"))
                throw InputError(shown, "give either to (a point) or to_q (joint angles), not both", file_, e.line);
            if (path.size() == 1) {
                motion.entries.emplace_back(e.name, std::move(leaf));
            } else {
                ConfigNode group;
                group.kind = ConfigNode::Kind::map;
                group.line = e.line;
                group.entries.emplace_back(path[1], std::move(leaf));
                motion.entries.emplace_back(path[0], std::move(group));
            }
            return;
        }
        for (auto [prefix, into] : {std::pair{"link", &links_}, std::pair{"controller_link", &controller_links_}}) {
            if (section_number(e.section, prefix, number) == Numbered::no) continue;
            ConfigNode& link = numbered(e, prefix, *into, "link sections are [" + std::string(prefix) + "1] and [" + prefix + "2]");
            if (number < 1 || number > 2) throw InputError("[" + e.section + "]", "links are numbered 1 and 2", file_, e.section_line);
            link.entries.emplace_back(e.name, std::move(leaf));
            return;
        }
        if (section_number(e.section, "drive", number) != Numbered::no) {
            ConfigNode& drive = numbered(e, "drive", drives_, "drive sections are [drive1] and [drive2]");
            if (number < 1 || number > 2) throw InputError("[" + e.section + "]", "drives are numbered 1 and 2", file_, e.section_line);
            const std::vector<std::string> path = drive_path_of(e.name);  // viscous: {friction, viscous}
            if (path.size() == 1) {
                drive.entries.emplace_back(e.name, std::move(leaf));
            } else {
                ConfigNode* group = nullptr;
                for (auto& [k, child] : drive.entries)
                    if (k == path[0]) group = &child;
                if (!group) {
                    ConfigNode g;
                    g.kind = ConfigNode::Kind::map;
                    g.line = e.line;
                    drive.entries.emplace_back(path[0], std::move(g));
                    group = &drive.entries.back().second;
                }
                group->entries.emplace_back(path[1], std::move(leaf));
            }
            return;
        }
        const auto path = yaml_path_of(e.section, e.name);
        if (!path)
            throw InputError("[" + e.section + "]", "unknown section; expected robot, link1, link2, start, motion.N, "
                                                    "simulate, controller_model, controller_link1/2, drive1/2, output or sweep",
                             file_, e.section_line);
        insert(*path, std::move(leaf), shown, e.line);
        if (sweep) {  // the section's own line is where the sweep is
            ConfigNode& group = root.entries[index_[""].at("sweep")].second;
            if (group.key_line == 0) group.key_line = e.section_line;
        }
    }

    // [link1] and [link2] become robot.links, [motion.N] the list motion, in the order of N.
    void finish() {
        put_links(links_, "robot", {"robot"});
        put_links(controller_links_, "simulate.controller_model", {"simulate", "controller_model"});
        put_links(drives_, "robot", {"robot"}, "drives");
        if (!motions_.empty()) {
            ConfigNode list;
            list.kind = ConfigNode::Kind::list;
            list.line = motions_.begin()->second.node.line;
            if (const ConfigNode* given = root.find("motion"))
                throw InputError("motion", "a key motion and [motion.N] sections: the motions are the sections", file_, given->line);
            for (auto& [n, m] : motions_) {
                shape_joint_target(m.node);
                list.items.push_back(std::move(m.node));
            }
            root.entries.emplace_back("motion", std::move(list));
        }
    }

private:
    struct Section {
        ConfigNode node;
        std::string name;  // as written
    };

    ConfigNode& numbered(const IniEntry& e, const std::string& prefix, std::map<int, Section>& into, const std::string& expected) {
        int number = 0;
        if (section_number(e.section, prefix, number) != Numbered::yes)
            throw InputError("[" + e.section + "]", "unknown section; " + expected, file_, e.section_line);
        Section& s = into[number];
        if (s.name.empty()) {
            s.name = e.section;
            s.node.kind = ConfigNode::Kind::map;
            s.node.line = e.section_line;
            s.node.section = e.section;
        } else if (s.name != e.section) {
            throw InputError("[" + e.section + "]", "the same section as [" + s.name + "]", file_, e.section_line);
        }
        return s.node;
    }

    // Puts a leaf at a path of map keys, refusing a key that is both a value and a group of keys
    // ([robot] friction = 1 with viscous = ..., [simulate] controller_model = 1 with [controller_model]).
    // Keys are found through an index of their places (a section of 75 000 keys took 11 s by search).
    void insert(const std::vector<std::string>& path, ConfigNode leaf, const std::string& shown, int line) {
        ConfigNode* node = &root;
        std::string prefix;
        for (size_t i = 0; i < path.size(); ++i) {
            auto& places = index_[prefix];
            const auto found = places.find(path[i]);
            const bool last = i + 1 == path.size();
            if (found != places.end()) {
                ConfigNode& existing = node->entries[found->second].second;
                if (last)
                    throw InputError(shown, existing.kind == ConfigNode::Kind::map
                                                ? "'" + path[i] + "' is a group of keys (line " + std::to_string(existing.line) +
                                                      "), not a single value"
                                                : "key given twice",
                                     file_, line);
                if (existing.kind != ConfigNode::Kind::map)
                    throw InputError(shown, "'" + path[i] + "' is given as a value on line " + std::to_string(existing.line) +
                                                " and as a group of keys here",
                                     file_, line);
                node = &existing;
            } else {
                node->kind = ConfigNode::Kind::map;
                places.emplace(path[i], node->entries.size());
                if (last) {
                    node->entries.emplace_back(path[i], std::move(leaf));
                    return;
                }
                ConfigNode group;
                group.kind = ConfigNode::Kind::map;
                group.line = line;
                node->entries.emplace_back(path[i], std::move(group));
                node = &node->entries.back().second;
            }
            prefix += path[i] + '\n';
        }
    }

    // [link1]/[link2] (or [drive1]/[drive2]: `name` "drives") become the list `name` at `where`.
    void put_links(std::map<int, Section>& links, const std::string& key, const std::vector<std::string>& where,
                   const std::string& name = "links") {
        if (links.empty()) return;
        ConfigNode list;
        list.kind = ConfigNode::Kind::list;
        list.line = links.begin()->second.node.line;
        for (int n = 1; n <= 2; ++n) {
            ConfigNode empty;
            empty.kind = ConfigNode::Kind::map;
            empty.line = list.line;
            list.items.push_back(links.count(n) ? links[n].node : empty);
        }
        ConfigNode* node = &root;
        for (const std::string& k : where) {
            const ConfigNode* existing = node->find(k);
            if (existing && existing->kind != ConfigNode::Kind::map)
                throw InputError(key, "given as a value on line " + std::to_string(existing->line) + " and with [" +
                                          name.substr(0, name.size() - 1) + "] sections",
                                 file_, existing->line);
            node = &node->entry(k, list.line);
        }
        const std::string one = name.substr(0, name.size() - 1);
        if (const ConfigNode* given = node->find(name))
            throw InputError(key + "." + name, "the " + name + " are the sections [" + one + "1] and [" + one + "2], not a key",
                             file_, given->line);
        node->entries.emplace_back(name, std::move(list));
    }

    // For a joint move, INI's `to = x, y` with `elbow = ...` is YAML's `to: {xy: [x, y], elbow: ...}`
    // (ini_keys: joint_target_path); to_q has already become `to: {q: ...}`.
    static void shape_joint_target(ConfigNode& motion) {
        const ConfigNode* type = motion.find("type");
        if (!type || type->value != "joint") return;
        ConfigNode target;
        target.kind = ConfigNode::Kind::map;
        std::vector<std::pair<std::string, ConfigNode>> kept;
        for (auto& [key, node] : motion.entries) {
            const auto path = joint_target_path(key);
            if (key == "to" && node.kind == ConfigNode::Kind::map) {  // from to_q
                target.line = node.line;
                for (auto& entry : node.entries) target.entries.push_back(std::move(entry));
            } else if (path) {
                if (target.line == 0 || key == "to") target.line = node.line;
                target.entries.emplace_back((*path)[1], std::move(node));
            } else {
                kept.emplace_back(key, std::move(node));
            }
        }
        if (!target.entries.empty()) kept.emplace_back("to", std::move(target));
        motion.entries = std::move(kept);
    }

    const std::string& file_;
    std::set<std::string> seen_;
    std::map<int, Section> motions_, links_, controller_links_, drives_;
    std::unordered_map<std::string, std::unordered_map<std::string, size_t>> index_;  // path -> key -> place in entries
    size_t values_ = 0;
};

}  // namespace

ConfigNode parse_ini(const std::string& raw, const std::string& file) {
    const std::string text = normalized_text(raw, file);
    const IniEntries read = read_ini_entries(text);
    auto syntax_error = [&] {
        return InputError("", "INI syntax error (expected [section], key = value or a comment)", file, read.error_line);
    };
    IniTreeBuilder builder(file);
    for (const IniEntry& e : read.entries) {  // the first error, whether of syntax or of content
        if (read.error_line > 0 && e.line > read.error_line) break;
        builder.add(e);
    }
    if (read.error_line > 0) throw syntax_error();
    builder.finish();
    ConfigNode& root = builder.root;
    if (root.entries.empty()) throw InputError("", "the task file is empty", file);
    return std::move(root);
}

}  // namespace scarasim
