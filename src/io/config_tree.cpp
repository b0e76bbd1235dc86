#include "scarasim/io/config_tree.hpp"

#include <ini.h>
#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <map>
#include <new>
#include <optional>
#include <set>
#include <sstream>
#include <string_view>
#include <unordered_map>
#include <unordered_set>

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

namespace {

// ---------------------------------------------------------------- text common to both formats

const std::string kLimitValues = "more than " + std::to_string(kMaxConfigValues) + " values";
const std::string kLimitDepth = "nested deeper than " + std::to_string(kMaxConfigDepth) + " levels";

// Refuses what is not text, drops a UTF-8 byte order mark and makes every line end (CRLF, CR) a LF,
// so that the parsers see the same text whatever editor wrote it.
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

// A located error for text that is not UTF-8: which byte, where.
void require_utf8(std::string_view s, const std::string& key, const char* what, const std::string& file, int line) {
    const size_t bad = invalid_utf8_offset(s);
    if (bad == std::string_view::npos) return;
    char byte[8];
    std::snprintf(byte, sizeof byte, "0x%02X", static_cast<unsigned char>(s[bad]));
    throw InputError(key, std::string(what) + " is not valid UTF-8 (byte " + byte + " at offset " + std::to_string(bad) +
                              "); save the file as UTF-8",
                     file, line);
}

// ---------------------------------------------------------------- YAML

// yaml-cpp queues every token of a flow collection ("[...]", "{...}") until it knows whether the
// collection is a key: 16 MiB of '[' took 23 s and 3.9 GB before any event arrived. So before yaml-cpp
// sees the text, this scan counts the nesting of flow collections and their commas (each comma is one
// more value) and stops at the limits the tree has anyway. It knows enough YAML to skip comments,
// quoted scalars and block scalars (| and >), and to tell a '[' that opens a collection from one inside
// a plain scalar (which only happens outside flow collections, where '[' opens one only where a value
// starts). What it does not catch, the tree builder below still does, exactly.
void prescan_yaml(const std::string& text, const std::string& file) {
    const size_t n = text.size();
    int depth = 0, line = 1;
    size_t commas = 0;
    bool value_start = true;  // block context: a value may start here (line start, after ": ", "- ", "? ")
    size_t line_start = 0;
    auto indent_of = [&](size_t at) {
        size_t k = at;
        while (k < n && text[k] == ' ') ++k;
        return k - at;
    };
    auto space_or_end = [&](size_t at) { return at >= n || text[at] == ' ' || text[at] == '\t' || text[at] == '\n'; };
    for (size_t i = 0; i < n; ++i) {
        const char c = text[i];
        if (c == '\n') {
            ++line;
            line_start = i + 1;
            value_start = true;
            continue;
        }
        if (c == ' ' || c == '\t') continue;
        if (c == '#' && (i == line_start || text[i - 1] == ' ' || text[i - 1] == '\t')) {
            while (i + 1 < n && text[i + 1] != '\n') ++i;
            continue;
        }
        const bool token_start = depth > 0 ? (i == line_start || std::strchr(" \t[{,:?", text[i - 1]) != nullptr) : value_start;
        if ((c == '"' || c == '\'') && token_start) {
            for (++i; i < n; ++i) {
                if (text[i] == '\n') ++line, line_start = i + 1;
                else if (c == '"' && text[i] == '\\') ++i;
                else if (text[i] == c) {
                    if (c == '\'' && i + 1 < n && text[i + 1] == '\'') ++i;
                    else break;
                }
            }
            value_start = false;
            continue;
        }
        if (depth > 0) {
            if (c == '[' || c == '{') {
                if (++depth > kMaxConfigDepth) throw InputError("", kLimitDepth, file, line);
            } else if (c == ']' || c == '}') {
                --depth;
            } else if (c == ',') {
                if (++commas >= kMaxConfigValues) throw InputError("", kLimitValues, file, line);
            }
            continue;
        }
        if (!value_start) {
            if (c == ':' && space_or_end(i + 1)) value_start = true;
            continue;
        }
        if (c == '[' || c == '{') {
            depth = 1;
            continue;
        }
        if ((c == '-' || c == '?' || c == ':') && space_or_end(i + 1)) continue;  // still where a value starts
        if (c == '&' || c == '!') {  // an anchor or tag before the value
            while (i + 1 < n && !space_or_end(i + 1)) ++i;
            continue;
        }
        if (c == '|' || c == '>') {  // block scalar: skip the lines indented more than this one
            const size_t parent = indent_of(line_start);
            while (i + 1 < n && text[i + 1] != '\n') ++i;
            while (i + 1 < n) {
                const size_t next = i + 2, ind = indent_of(next);
                const bool blank = next + ind >= n || text[next + ind] == '\n';
                if (!blank && ind <= parent) break;
                i = text.find('\n', next);
                if (i == std::string::npos) i = n - 1;
                ++line;
                line_start = next;
            }
            continue;
        }
        value_start = false;
    }
}

// Builds the tree from yaml-cpp's events, never from a YAML::Node: an alias is copied where it is used,
// and each copy counts against the budget before it is made, so an alias bomb ends at the limit in
// milliseconds (YAML::Load shares aliased nodes; copying them all took 20 s and 1.9 GB for 417 bytes).
class TreeBuilder : public YAML::EventHandler {
public:
    explicit TreeBuilder(const std::string& file) : file_(file) {}

    std::optional<ConfigNode> root;
    int root_line = 0;

    void OnDocumentStart(const YAML::Mark&) override {}
    void OnDocumentEnd() override {}

    void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override {
        ConfigNode node;
        node.line = line_of(mark);
        node.value = "";
        add(std::move(node), anchor, true, 0, mark);
    }

    void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor, const std::string& value) override {
        const bool key = !stack_.empty() && stack_.back().node.kind == ConfigNode::Kind::map && !stack_.back().have_key;
        require_utf8(value, path(), key ? "the key" : "the value", file_, line_of(mark));
        ConfigNode node;
        node.line = line_of(mark);
        node.value = value;
        add(std::move(node), anchor, false, value.size(), mark);
    }

    void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
        const auto it = anchors_.find(anchor);
        if (it == anchors_.end())
            throw InputError(path(), "an alias to the collection that contains it (a recursive alias)", file_, line_of(mark));
        const Stored& stored = it->second;
        if (depth() + stored.height > kMaxConfigDepth) throw InputError(path(), kLimitDepth, file_, line_of(mark));
        charge(stored.values, stored.text, line_of(mark));
        ConfigNode copy = stored.node;
        copy.line = line_of(mark);
        place(std::move(copy), stored.height, stored.node.kind == ConfigNode::Kind::scalar, stored.null);
    }

    void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor, YAML::EmitterStyle::value) override {
        open(ConfigNode::Kind::list, mark, anchor);
    }
    void OnSequenceEnd() override { close(); }

    void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor, YAML::EmitterStyle::value) override {
        open(ConfigNode::Kind::map, mark, anchor);
    }
    void OnMapEnd() override { close(); }

private:
    struct Frame {
        ConfigNode node;
        YAML::anchor_t anchor = 0;
        size_t values_before = 0, text_before = 0;  // the budget used before this collection
        int height = 1;                             // levels of collections in it, itself included
        bool have_key = false;                      // maps: a key waits for its value
        std::string key;
        int key_line = 0;
        std::unordered_set<std::string> keys;
    };
    struct Stored {
        ConfigNode node;
        int height = 0;
        size_t values = 0, text = 0;
        bool null = false;
    };

    static int line_of(const YAML::Mark& mark) { return mark.line >= 0 ? mark.line + 1 : 0; }
    int depth() const { return static_cast<int>(stack_.size()); }

    // The key path of what comes next, for messages: "motion[2].to".
    std::string path() const {
        std::string p;
        for (const Frame& f : stack_) {
            if (f.node.kind == ConfigNode::Kind::list) p += "[" + std::to_string(f.node.items.size()) + "]";
            else if (f.have_key) p += (p.empty() ? "" : ".") + f.key;
        }
        return p;
    }

    void charge(size_t values, size_t text, int line) {
        if (values > kMaxConfigValues - values_) throw InputError(path(), kLimitValues, file_, line);
        // Text is bounded too, so that aliases of one long scalar cannot fill the memory.
        if (text > 16 * kMaxTaskFileBytes - text_)
            throw InputError(path(), "more than " + format_size(16.0 * kMaxTaskFileBytes) + " of text", file_, line);
        values_ += values;
        text_ += text;
    }

    void add(ConfigNode node, YAML::anchor_t anchor, bool null, size_t text, const YAML::Mark& mark) {
        charge(1, text, line_of(mark));
        if (anchor != YAML::NullAnchor) {
            charge(1, text, line_of(mark));  // the stored copy
            anchors_[anchor] = Stored{node, 0, 1, text, null};
        }
        place(std::move(node), 0, true, null);
    }

    void open(ConfigNode::Kind kind, const YAML::Mark& mark, YAML::anchor_t anchor) {
        if (!stack_.empty() && stack_.back().node.kind == ConfigNode::Kind::map && !stack_.back().have_key)
            throw InputError(path(), "a key must be a plain value, not a list or map", file_, line_of(mark));
        if (depth() + 1 > kMaxConfigDepth) throw InputError(path(), kLimitDepth, file_, line_of(mark));
        charge(1, 0, line_of(mark));
        Frame f;
        f.node.kind = kind;
        f.node.line = line_of(mark);
        f.anchor = anchor;
        f.values_before = values_ - 1;
        f.text_before = text_;
        stack_.push_back(std::move(f));
    }

    void close() {
        Frame f = std::move(stack_.back());
        stack_.pop_back();
        const size_t values = values_ - f.values_before, text = text_ - f.text_before;
        if (f.anchor != YAML::NullAnchor) {
            charge(values, text, f.node.line);  // the stored copy
            anchors_[f.anchor] = Stored{f.node, f.height, values, text, false};
        }
        place(std::move(f.node), f.height, false, false);
    }

    // Puts a finished node where it belongs: the root, a list element, a map key or a map value.
    void place(ConfigNode node, int height, bool scalar, bool null) {
        if (stack_.empty()) {
            root = std::move(node);
            return;
        }
        Frame& parent = stack_.back();
        parent.height = std::max(parent.height, height + 1);
        if (parent.node.kind == ConfigNode::Kind::list) {
            parent.node.items.push_back(std::move(node));
            return;
        }
        if (!parent.have_key) {
            if (!scalar) throw InputError(path(), "a key must be a plain value, not a list or map", file_, node.line);
            const std::string where = path();
            const std::string full = (where.empty() ? "" : where + ".") + node.value;
            if (node.value.empty()) throw InputError(where, "a key is empty", file_, node.line);
            if (!parent.keys.insert(node.value).second) throw InputError(full, "key given twice", file_, node.line);
            parent.have_key = true;
            parent.key = node.value;
            parent.key_line = node.line;
            return;
        }
        if (node.line == 0 || null) node.line = parent.key_line;
        parent.node.entries.emplace_back(std::move(parent.key), std::move(node));
        parent.have_key = false;
        parent.key.clear();
    }

    const std::string& file_;
    std::vector<Frame> stack_;
    std::unordered_map<YAML::anchor_t, Stored> anchors_;
    size_t values_ = 0, text_ = 0;
};

}  // namespace

ConfigNode parse_yaml(const std::string& raw, const std::string& file) {
    const std::string text = normalized_text(raw, file);
    prescan_yaml(text, file);
    TreeBuilder builder(file);
    try {
        std::istringstream in(text);
        YAML::Parser parser(in);
        parser.HandleNextDocument(builder);
    } catch (const YAML::DeepRecursion& e) {
        throw InputError("", kLimitDepth, file, e.mark.line >= 0 ? e.mark.line + 1 : 0);
    } catch (const YAML::Exception& e) {
        throw InputError("", "YAML syntax error: " + e.msg, file, e.mark.line >= 0 ? e.mark.line + 1 : 0);
    }
    if (!builder.root || (builder.root->kind == ConfigNode::Kind::scalar && builder.root->value.empty()))
        throw InputError("", "the task file is empty", file);
    if (builder.root->kind != ConfigNode::Kind::map)
        throw InputError("", "expected a map of task keys at the top level", file, builder.root->line);
    return std::move(*builder.root);
}

// ---------------------------------------------------------------- INI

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

// Where a key of an INI section goes in the YAML layout: a path of map keys below the root.
std::optional<std::vector<std::string>> ini_path(const std::string& section, const std::string& key) {
    using Path = std::vector<std::string>;
    if (section.empty()) return Path{key};
    if (section == "robot" || section == "controller_model") {
        const Path base = section == "robot" ? Path{"robot"} : Path{"simulate", "controller_model"};
        Path p = base;
        if (key == "viscous" || key == "coulomb" || key == "smoothing") p.push_back("friction");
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
        if (!std::all_of(e.name.begin(), e.name.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }))
            throw InputError(shown, "not a key name: keys are letters, digits and _", file_, e.line);
        if (!seen_.insert(e.section + "\n" + e.name).second)
            throw InputError(shown, "key given twice (or a continuation line)", file_, e.line);
        ConfigNode leaf = scalar_or_list(e.value, e.line, values_, shown, file_);

        int number = 0;
        const bool motion_section = e.section.rfind("motion.", 0) == 0;
        if (motion_section) {
            ConfigNode& motion = numbered(e, "motion.", motions_, "motion sections are [motion.N] with N a whole number below 10000");
            if (e.name == "to_q" || e.name == "to") {
                if (motion.find("to")) {
                    throw InputError(shown, "give either to (a point) or to_q (joint angles), not both", file_, e.line);
                }
            }
            if (e.name == "to_q") {
                ConfigNode to;
                to.kind = ConfigNode::Kind::map;
                to.line = e.line;
                to.entries.emplace_back("q", std::move(leaf));
                motion.entries.emplace_back("to", std::move(to));
            } else {
                motion.entries.emplace_back(e.name, std::move(leaf));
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
        const auto path = ini_path(e.section, e.name);
        if (!path)
            throw InputError("[" + e.section + "]", "unknown section; expected robot, link1, link2, start, motion.N, "
                                                    "simulate, controller_model, controller_link1/2 or output",
                             file_, e.section_line);
        insert(*path, std::move(leaf), shown, e.line);
    }

    // [link1] and [link2] become robot.links, [motion.N] the list motion, in the order of N.
    void finish() {
        put_links(links_, "robot", {"robot"});
        put_links(controller_links_, "simulate.controller_model", {"simulate", "controller_model"});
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

    void put_links(std::map<int, Section>& links, const std::string& key, const std::vector<std::string>& where) {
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
                throw InputError(key, "given as a value on line " + std::to_string(existing->line) + " and with [link] sections",
                                 file_, existing->line);
            node = &node->entry(k, list.line);
        }
        if (const ConfigNode* given = node->find("links"))
            throw InputError(key + ".links", "the links are the sections [link1] and [link2], not a key", file_, given->line);
        node->entries.emplace_back("links", std::move(list));
    }

    // For a joint move, INI's `to = x, y` with `elbow = ...` is YAML's `to: {xy: [x, y], elbow: ...}`.
    static void shape_joint_target(ConfigNode& motion) {
        const ConfigNode* type = motion.find("type");
        if (!type || type->value != "joint") return;
        auto& entries = motion.entries;
        auto take = [&](const std::string& key) -> std::optional<ConfigNode> {
            for (auto it = entries.begin(); it != entries.end(); ++it)
                if (it->first == key) {
                    ConfigNode n = std::move(it->second);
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

    const std::string& file_;
    std::set<std::string> seen_;
    std::map<int, Section> motions_, links_, controller_links_;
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

// ---------------------------------------------------------------- INI names of keys in messages

namespace {

// "<prefix><digits>]<rest>": the number and what follows "]" (and its '.'); false if it is not that.
bool indexed(const std::string& key, const std::string& prefix, size_t& index, std::string& rest) {
    if (key.rfind(prefix, 0) != 0) return false;
    const size_t close = key.find(']', prefix.size());
    if (close == std::string::npos || close == prefix.size()) return false;
    const char* first = key.data() + prefix.size();
    const char* last = key.data() + close;
    const auto [end, ec] = std::from_chars(first, last, index);
    if (ec != std::errc() || end != last) return false;
    rest = key.substr(close + 1);
    if (!rest.empty() && rest[0] == '.') rest.erase(0, 1);
    return true;
}

std::string ini_key(const std::string& key, const ConfigNode* root) {
    if (key.empty() || key[0] == '[') return key;
    auto starts = [&](const std::string& prefix) { return key.rfind(prefix, 0) == 0; };
    auto section = [](const std::string& name, const std::string& rest) {
        return "[" + name + "]" + (rest.empty() ? std::string() : " " + rest);
    };
    // A robot map below `base` ("robot" or "simulate.controller_model"), its sections named by `name`.
    auto robot_key = [&](const std::string& base, const std::string& name, const std::string& link) -> std::string {
        if (key.size() > base.size() && key[base.size()] != '.') return key;
        std::string rest = key.size() > base.size() ? key.substr(base.size() + 1) : std::string();
        size_t n = 0;
        std::string tail;
        if (indexed(rest, "links[", n, tail) && n < 2) return section(link + std::to_string(n + 1), tail);
        if (rest == "links") return section(link + "1", "") + "/" + section(link + "2", "");
        if (rest.rfind("friction.", 0) == 0) rest = rest.substr(9);
        else if (rest == "friction") rest = "viscous/coulomb/smoothing";
        return section(name, rest);
    };
    size_t n = 0;
    std::string rest;
    if (indexed(key, "motion[", n, rest)) {
        std::string name = "motion." + std::to_string(n + 1);
        if (root) {
            const ConfigNode* motion = root->find("motion");
            if (!motion || n >= motion->items.size() || motion->items[n].section.empty()) return key;
            name = motion->items[n].section;
        }
        if (rest == "to.xy") rest = "to";
        else if (rest == "to.q") rest = "to_q";
        else if (rest == "to.elbow") rest = "elbow";
        return section(name, rest);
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

}  // namespace

std::string ini_key_of(const std::string& key) { return ini_key(key, nullptr); }

std::string ini_key_of(const std::string& key, const ConfigNode& root) { return ini_key(key, &root); }

}  // namespace scarasim
