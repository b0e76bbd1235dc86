#include "scarasim/io/output_files.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "scarasim/core/error.hpp"

namespace scarasim {

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)), temporary_(path_ + ".tmp") {
    out_.open(temporary_, std::ios::binary | std::ios::trunc);
    if (!out_) throw std::runtime_error("cannot write " + temporary_);
}

AtomicFile::~AtomicFile() {
    if (!committed_) {
        out_.close();
        std::remove(temporary_.c_str());
    }
}

void AtomicFile::commit() {
    out_.flush();
    if (!out_) throw std::runtime_error("writing " + temporary_ + " failed (disk full?)");
    out_.close();
    if (std::rename(temporary_.c_str(), path_.c_str()) != 0)
        throw std::runtime_error("cannot rename " + temporary_ + " to " + path_);
    committed_ = true;
}

namespace {
constexpr size_t kBlock = 1 << 16;  // [bytes] written at once: fewer stream calls and system calls
}  // namespace

CsvWriter::CsvWriter(const std::string& path, const std::vector<std::string>& columns)
    : file_(path), columns_(columns.size()) {
    pending_.reserve(kBlock + 4096);
    for (size_t i = 0; i < columns.size(); ++i) file_.stream() << (i ? "," : "") << columns[i];
    file_.stream() << '\n';
}

void CsvWriter::row(std::initializer_list<double> values) { row(std::vector<double>(values)); }

void CsvWriter::row(const std::vector<double>& values) {
    if (values.size() != columns_) throw std::logic_error("CSV row has the wrong number of values");
    char buffer[32];
    for (size_t i = 0; i < values.size(); ++i) {
        if (i) pending_ += ',';
        if (std::isnan(values[i])) continue;  // an empty cell: not computed
        const auto r = std::to_chars(buffer, buffer + sizeof buffer, values[i]);
        pending_.append(buffer, r.ptr);
    }
    pending_ += '\n';
    if (pending_.size() >= kBlock) flush();
}

void CsvWriter::flush() {
    file_.stream().write(pending_.data(), static_cast<std::streamsize>(pending_.size()));
    pending_.clear();
}

void CsvWriter::commit() {
    flush();
    file_.commit();
}

void JsonWriter::prefix(const std::string& key) {
    if (!first_.back()) out_ << ',';
    first_.back() = false;
    out_ << '\n' << std::string(static_cast<size_t>(2 * depth_), ' ');
    if (!key.empty()) out_ << quoted(key) << ": ";
}

std::string JsonWriter::quoted(const std::string& s) {
    std::string out = "\"";
    for (unsigned char c : s) {
        switch (c) {
            case '"': out += "\\\""; break;
            case '\\': out += "\\\\"; break;
            case '\n': out += "\\n"; break;
            case '\t': out += "\\t"; break;
            case '\r': out += "\\r"; break;
            default:
                if (c < 0x20) {
                    char b[8];
                    std::snprintf(b, sizeof b, "\\u%04x", c);
                    out += b;
                } else {
                    out += static_cast<char>(c);
                }
        }
    }
    return out + "\"";
}

void JsonWriter::open(const std::string& key, char bracket) {
    if (depth_ > 0 || !first_.back()) prefix(key);
    out_ << bracket;
    first_.push_back(true);
    ++depth_;
}

void JsonWriter::close(char bracket) {
    --depth_;
    const bool empty = first_.back();
    first_.pop_back();
    if (!empty) out_ << '\n' << std::string(static_cast<size_t>(2 * depth_), ' ');
    out_ << bracket;
    if (depth_ == 0) out_ << '\n';
}

JsonWriter& JsonWriter::begin_object(const std::string& key) {
    open(key, '{');
    return *this;
}

JsonWriter& JsonWriter::end_object() {
    close('}');
    return *this;
}

JsonWriter& JsonWriter::begin_array(const std::string& key) {
    open(key, '[');
    return *this;
}

JsonWriter& JsonWriter::end_array() {
    close(']');
    return *this;
}

JsonWriter& JsonWriter::value(const std::string& key, double v) {
    prefix(key);
    out_ << (std::isfinite(v) ? format_number(v) : "null");
    return *this;
}

JsonWriter& JsonWriter::value(const std::string& key, long v) {
    prefix(key);
    out_ << v;
    return *this;
}

JsonWriter& JsonWriter::value(const std::string& key, bool v) {
    prefix(key);
    out_ << (v ? "true" : "false");
    return *this;
}

JsonWriter& JsonWriter::value(const std::string& key, const std::string& v) {
    prefix(key);
    out_ << quoted(v);
    return *this;
}

JsonWriter& JsonWriter::null(const std::string& key) {
    prefix(key);
    out_ << "null";
    return *this;
}

JsonWriter& JsonWriter::numbers(const std::string& key, const std::vector<double>& v) {
    prefix(key);
    out_ << '[';
    for (size_t i = 0; i < v.size(); ++i) out_ << (i ? ", " : "") << (std::isfinite(v[i]) ? format_number(v[i]) : "null");
    out_ << ']';
    return *this;
}

CsvTable read_csv(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError("", "cannot open the CSV file", path);
    std::ostringstream text;
    text << in.rdbuf();
    return parse_csv(text.str(), path);
}

CsvTable parse_csv(const std::string& text, const std::string& path) {
    std::istringstream in(text);
    CsvTable table;
    std::string line;
    int number = 0;
    auto split = [](const std::string& s) {
        std::vector<std::string> cells;
        std::stringstream ss(s);
        std::string cell;
        while (std::getline(ss, cell, ',')) cells.push_back(cell);
        if (!s.empty() && s.back() == ',') cells.emplace_back();
        return cells;
    };
    while (std::getline(in, line)) {
        ++number;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (number == 1) {
            table.columns = split(line);
            if (table.columns.empty()) throw InputError("", "empty header line", path, 1);
            continue;
        }
        if (line.empty()) continue;
        const auto cells = split(line);
        if (cells.size() != table.columns.size())
            throw InputError("", "row has " + std::to_string(cells.size()) + " values, the header " +
                                     std::to_string(table.columns.size()), path, number);
        std::vector<double> row;
        for (size_t i = 0; i < cells.size(); ++i) {
            double v = 0.0;
            const auto r = std::from_chars(cells[i].data(), cells[i].data() + cells[i].size(), v);
            if (r.ec != std::errc() || r.ptr != cells[i].data() + cells[i].size())
                throw InputError(table.columns[i], "'" + cells[i] + "' is not a number", path, number);
            row.push_back(v);
        }
        table.rows.push_back(std::move(row));
    }
    if (number == 0) throw InputError("", "the CSV file is empty", path);
    return table;
}

}  // namespace scarasim
