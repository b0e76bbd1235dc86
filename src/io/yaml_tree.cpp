// The YAML reader of task files: yaml-cpp's events into a ConfigNode tree, within the tree's budget.
#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstring>
#include <optional>
#include <sstream>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "config_text.hpp"
#include "scarasim/core/error.hpp"
#include "scarasim/io/config_tree.hpp"
#include "scarasim/io/input_file.hpp"

namespace scarasim {

using namespace config_text;

namespace {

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
        node.key_line = parent.key_line;
        parent.node.entries.emplace_back(std::move(parent.key), std::move(node));
        parent.have_key = false;
        parent.key.clear();
    }

    const std::string& file_;
    std::vector<Frame> stack_;
    std::unordered_map<YAML::anchor_t, Stored> anchors_;
    size_t values_ = 0, text_ = 0;
};

// Sees whether another document follows the first ("---"): a task file holds one.
class DocumentProbe : public YAML::EventHandler {
public:
    int line = 0;  ///< where the next document starts, 0 if none
    void OnDocumentStart(const YAML::Mark& mark) override { line = mark.line + 1; }
    void OnDocumentEnd() override {}
    void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
    void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
    void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
    void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
    void OnSequenceEnd() override {}
    void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
    void OnMapEnd() override {}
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
        DocumentProbe next;
        if (parser.HandleNextDocument(next))
            throw InputError("", "a second YAML document starts here (---); a task file holds one task", file,
                             next.line > 0 ? next.line : 0);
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

}  // namespace scarasim
