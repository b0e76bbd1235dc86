#include "scarasim/io/config_tree.hpp"

#include <ini.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <optional>
#include <set>

#include "scarasim/core/error.hpp"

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

// ---------------------------------------------------------------- YAML

namespace {

ConfigNode from_yaml(const YAML::Node& node, const std::string& file) {
    ConfigNode out;
    out.line = node.Mark().line >= 0 ? node.Mark().line + 1 : 0;
    switch (node.Type()) {
        case YAML::NodeType::Map:
            out.kind = ConfigNode::Kind::map;
            for (const auto& kv : node) {
                const std::string key = kv.first.Scalar();
                if (out.find(key))
                    throw InputError(key, "key given twice", file, kv.first.Mark().line + 1);
                ConfigNode child = from_yaml(kv.second, file);
                if (child.line == 0 || kv.second.IsNull()) child.line = kv.first.Mark().line + 1;
                out.entries.emplace_back(key, std::move(child));
            }
            break;
        case YAML::NodeType::Sequence:
            out.kind = ConfigNode::Kind::list;
            for (const auto& item : node) out.items.push_back(from_yaml(item, file));
            break;
        case YAML::NodeType::Scalar: out.value = node.Scalar(); break;
        case YAML::NodeType::Null:
        case YAML::NodeType::Undefined: out.value = ""; break;
    }
    return out;
}

}  // namespace

ConfigNode parse_yaml(const std::string& text, const std::string& file) {
    if (text.find('\0') != std::string::npos)
        throw InputError("", "not a text file (it contains NUL bytes)", file);
    try {
        const YAML::Node root = YAML::Load(text);
        if (!root.IsMap())
            throw InputError("", root.IsNull() ? "the task file is empty" : "expected a map of task keys at the top level",
                             file, root.IsNull() ? 0 : root.Mark().line + 1);
        return from_yaml(root, file);
    } catch (const YAML::Exception& e) {
        throw InputError("", "YAML syntax error: " + e.msg, file, e.mark.line >= 0 ? e.mark.line + 1 : 0);
    }
}

// ---------------------------------------------------------------- INI

namespace {

struct LineReader {
    const std::string* text;
    size_t position = 0;
    int line = 0;
    int section_line = 0;  ///< line of the latest [section] header
};

// inih's reader callback (fgets semantics) that counts lines, so every key knows its line.
char* read_line(char* buffer, int size, void* stream) {
    auto* r = static_cast<LineReader*>(stream);
    if (r->position >= r->text->size()) return nullptr;
    const size_t end = r->text->find('\n', r->position);
    const size_t stop = end == std::string::npos ? r->text->size() : end + 1;
    const size_t count = std::min(stop - r->position, static_cast<size_t>(size - 1));
    std::memcpy(buffer, r->text->data() + r->position, count);
    buffer[count] = '\0';
    const bool line_start = r->position == 0 || (*r->text)[r->position - 1] == '\n';
    r->position += count;
    if (r->position == stop) ++r->line;
    if (line_start) {
        const char* p = buffer;
        while (*p == ' ' || *p == '\t') ++p;
        if (*p == '[') r->section_line = r->line + (r->position == stop ? 0 : 1);
    }
    return buffer;
}

ConfigNode scalar_or_list(const std::string& value, int line) {
    ConfigNode node;
    node.line = line;
    if (value.find(',') == std::string::npos) {
        node.value = value;
        return node;
    }
    node.kind = ConfigNode::Kind::list;
    size_t start = 0;
    while (true) {
        const size_t comma = value.find(',', start);
        std::string item = value.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        const auto first = item.find_first_not_of(" \t"), last = item.find_last_not_of(" \t");
        ConfigNode element;
        element.line = line;
        element.value = first == std::string::npos ? "" : item.substr(first, last - first + 1);
        node.items.push_back(element);
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    return node;
}

// Where a key of an INI section goes in the YAML layout: a path of map keys below the root.
std::optional<std::vector<std::string>> ini_path(const std::string& section, const std::string& key) {
    using Path = std::vector<std::string>;
    if (section.empty()) return Path{key};
    if (section == "robot" || section == "controller_model") {
        const Path base = section == "robot" ? Path{"robot"} : Path{"simulate", "controller_model"};
        static const std::map<std::string, std::string> friction = {
            {"viscous", "viscous"}, {"coulomb", "coulomb"}, {"smoothing", "smoothing"}};
        Path p = base;
        if (friction.count(key)) p.push_back("friction");
        p.push_back(key);
        return p;
    }
    if (section == "start" || section == "output") return Path{section, key};
    if (section == "simulate") {
        if (key == "kp" || key == "kd") return Path{"simulate", "gains", key};
        if (key == "initial_q") return Path{"simulate", "initial", "q"};
        if (key == "initial_qd") return Path{"simulate", "initial", "qd"};
        return Path{"simulate", key};
    }
    return std::nullopt;
}

struct IniState {
    const std::string* file;
    LineReader reader;
    ConfigNode root;
    std::set<std::string> seen;
    std::map<int, ConfigNode> motions;  // [motion.N], ordered by N
    std::map<int, ConfigNode> links;    // [linkN] (robot or controller model)
    std::map<int, ConfigNode> controller_links;
    std::optional<InputError> error;
};

int on_ini_entry(void* user, const char* section_c, const char* key_c, const char* value_c) {
    auto* st = static_cast<IniState*>(user);
    if (st->error) return 1;
    const std::string section = section_c, key = key_c, value = value_c;
    const int line = st->reader.line;
    try {
        const std::string full = section + "." + key;
        if (!st->seen.insert(full).second)
            throw InputError(section.empty() ? key : full, "key given twice (or a continuation line)", *st->file, line);
        ConfigNode leaf = scalar_or_list(value, line);
        auto numbered = [&](const std::string& prefix, std::map<int, ConfigNode>& into) -> ConfigNode* {
            if (section.rfind(prefix, 0) != 0) return nullptr;
            const std::string digits = section.substr(prefix.size());
            if (digits.empty() || digits.size() > 4 || !std::all_of(digits.begin(), digits.end(), ::isdigit))
                return nullptr;
            ConfigNode& node = into[std::stoi(digits)];
            node.kind = ConfigNode::Kind::map;
            if (node.line == 0) node.line = st->reader.section_line;
            return &node;
        };
        ConfigNode* target = nullptr;
        if ((target = numbered("motion.", st->motions))) {
            // A joint move's point target and elbow form the map `to: {xy, elbow}`; to_q is `to: {q}`.
            if (key == "to_q") target->entry("to", line).entries.emplace_back("q", leaf);
            else target->entries.emplace_back(key, leaf);
            return 1;
        }
        if ((target = numbered("link", st->links)) || (target = numbered("controller_link", st->controller_links))) {
            target->entries.emplace_back(key, leaf);
            return 1;
        }
        const auto path = ini_path(section, key);
        if (!path)
            throw InputError("[" + section + "]", "unknown section; expected robot, link1, link2, start, motion.N, "
                                                  "simulate, controller_model, controller_link1/2 or output",
                             *st->file, st->reader.section_line);
        ConfigNode* node = &st->root;
        for (size_t i = 0; i + 1 < path->size(); ++i) node = &node->entry((*path)[i], line);
        node->kind = ConfigNode::Kind::map;
        node->entries.emplace_back(path->back(), leaf);
    } catch (const InputError& e) {
        st->error = e;
    }
    return 1;
}

// For a joint move, INI's `to = x, y` with `elbow = ...` is YAML's `to: {xy: [x, y], elbow: ...}`.
void shape_joint_target(ConfigNode& motion) {
    const ConfigNode* type = motion.find("type");
    if (!type || type->value != "joint") return;
    auto& entries = motion.entries;
    auto take = [&](const std::string& key) -> std::optional<ConfigNode> {
        for (auto it = entries.begin(); it != entries.end(); ++it)
            if (it->first == key) {
                ConfigNode n = it->second;
                entries.erase(it);
                return n;
            }
        return std::nullopt;
    };
    auto point = take("to");
    const bool has_q = point && point->kind == ConfigNode::Kind::map;  // built from to_q
    auto elbow = take("elbow");
    ConfigNode to;
    to.kind = ConfigNode::Kind::map;
    if (has_q) to = *point;
    else if (point) {
        to.line = point->line;
        to.entries.emplace_back("xy", *point);
    }
    if (elbow) to.entries.emplace_back("elbow", *elbow);
    if (!to.entries.empty()) entries.emplace_back("to", to);
}

}  // namespace

ConfigNode parse_ini(const std::string& text, const std::string& file) {
    if (text.find('\0') != std::string::npos)
        throw InputError("", "not a text file (it contains NUL bytes)", file);
    IniState st;
    st.file = &file;
    st.reader.text = &text;
    st.root.kind = ConfigNode::Kind::map;
    st.root.line = 1;
    const int result = ini_parse_stream(&read_line, &st.reader, &on_ini_entry, &st);
    if (st.error) throw *st.error;
    if (result > 0) throw InputError("", "INI syntax error (expected [section], key = value or a comment)", file, result);
    if (result < 0) throw InputError("", "could not parse the INI file", file);
    if (st.root.entries.empty() && st.motions.empty() && st.links.empty())
        throw InputError("", "the task file is empty", file);
    // [link1] and [link2] (either may be left out: the preset's link stays) become robot.links.
    auto put_links = [&](std::map<int, ConfigNode>& links, ConfigNode& robot) {
        if (links.empty()) return;
        ConfigNode list;
        list.kind = ConfigNode::Kind::list;
        list.line = links.begin()->second.line;
        for (auto& [n, node] : links)
            if (n < 1 || n > 2)
                throw InputError("[link" + std::to_string(n) + "]",
                                 "links are numbered 1 and 2", file, node.line);
        for (int n = 1; n <= 2; ++n) {
            ConfigNode empty;
            empty.kind = ConfigNode::Kind::map;
            empty.line = list.line;
            list.items.push_back(links.count(n) ? links[n] : empty);
        }
        robot.entries.emplace_back("links", list);
    };
    put_links(st.links, st.root.entry("robot", st.links.empty() ? 0 : st.links.begin()->second.line));
    if (!st.controller_links.empty()) {
        ConfigNode& sim = st.root.entry("simulate", st.controller_links.begin()->second.line);
        put_links(st.controller_links, sim.entry("controller_model", st.controller_links.begin()->second.line));
    }
    if (const ConfigNode* robot = st.root.find("robot"); robot && robot->entries.empty())
        st.root.entries.erase(std::remove_if(st.root.entries.begin(), st.root.entries.end(),
                                             [](const auto& e) { return e.first == "robot"; }),
                              st.root.entries.end());
    if (!st.motions.empty()) {
        ConfigNode list;
        list.kind = ConfigNode::Kind::list;
        list.line = st.motions.begin()->second.line;
        for (auto& [n, node] : st.motions) {
            shape_joint_target(node);
            list.items.push_back(node);
        }
        st.root.entries.emplace_back("motion", list);
    }
    return st.root;
}

std::string ini_key_of(const std::string& key) {
    if (key.empty() || key[0] == '[') return key;
    auto starts = [&](const std::string& prefix) { return key.rfind(prefix, 0) == 0; };
    auto section = [](const std::string& name, const std::string& rest) {
        return "[" + name + "]" + (rest.empty() ? std::string() : " " + rest);
    };
    auto numbered = [](const std::string& k, const std::string& prefix, size_t& number, std::string& rest) {
        const size_t close = k.find(']', prefix.size());
        if (close == std::string::npos) return false;
        number = std::stoul(k.substr(prefix.size(), close - prefix.size())) + 1;
        rest = close + 1 < k.size() && k[close + 1] == '.' ? k.substr(close + 2) : k.substr(close + 1);
        return true;
    };
    // A robot map below `base` ("robot" or "simulate.controller_model"), its sections named by `name`.
    auto robot_key = [&](const std::string& base, const std::string& name, const std::string& link) -> std::string {
        std::string rest = key.size() > base.size() ? key.substr(base.size() + 1) : std::string();
        size_t n = 0;
        std::string tail;
        if (rest.rfind("links[", 0) == 0 && numbered(rest, "links[", n, tail)) return section(link + std::to_string(n), tail);
        if (rest == "links") return section(link + "1", "") + "/" + section(link + "2", "");
        if (rest.rfind("friction.", 0) == 0) rest = rest.substr(9);
        return section(name, rest);
    };
    size_t n = 0;
    std::string rest;
    if (starts("motion[") && numbered(key, "motion[", n, rest)) {
        if (rest == "to.xy") rest = "to";
        else if (rest == "to.q") rest = "to_q";
        else if (rest == "to.elbow") rest = "elbow";
        return section("motion." + std::to_string(n), rest);
    }
    if (starts("simulate.controller_model")) return robot_key("simulate.controller_model", "controller_model", "controller_link");
    if (starts("robot")) return robot_key("robot", "robot", "link");
    if (starts("simulate.gains.")) return section("simulate", key.substr(15));
    if (starts("simulate.initial.")) return section("simulate", "initial_" + key.substr(17));
    for (const char* s : {"simulate", "start", "output"}) {
        const std::string name = s;
        if (key == name) return section(name, "");
        if (starts(name + ".")) return section(name, key.substr(name.size() + 1));
    }
    return key;
}

}  // namespace scarasim
