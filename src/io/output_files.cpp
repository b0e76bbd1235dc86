#include "scarasim/io/output_files.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <deque>
#include <limits>
#include <optional>
#include <string_view>
#include <sstream>
#include <stdexcept>

#include "scarasim/core/error.hpp"
#include "scarasim/io/input_file.hpp"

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

// JSON text is UTF-8: bytes that are not (a Latin-1 task file's name or value in a message, say)
// become U+FFFD, one for each byte; control characters are escaped.
std::string JsonWriter::quoted(const std::string& s) {
    std::string out = "\"";
    out.reserve(s.size() + 2);
    for (size_t i = 0; i < s.size();) {
        const unsigned char c = static_cast<unsigned char>(s[i]);
        if (c >= 0x80) {
            const size_t n = utf8_sequence_length(s, i);
            if (n == 0) {
                out += "\xEF\xBF\xBD";  // U+FFFD REPLACEMENT CHARACTER
                ++i;
            } else {
                out.append(s, i, n);
                i += n;
            }
            continue;
        }
        ++i;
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

const std::string* CsvTable::text_of(size_t row, size_t column) const {
    const auto it = text.find({row, column});
    return it == text.end() ? nullptr : &it->second;
}

CsvTable read_csv(const std::string& path) { return parse_csv(read_input_file(path, "CSV file", kMaxCsvFileBytes), path); }

namespace {

// A cell's number if the whole cell is one: what from_chars reads (decimal, inf, nan), with an optional '+'.
std::optional<double> csv_number(std::string_view cell) {
    if (cell.size() > 1 && cell[0] == '+' && cell[1] != '-' && cell[1] != '+') cell.remove_prefix(1);
    if (cell.empty()) return std::nullopt;
    double v = 0.0;
    const auto r = std::from_chars(cell.data(), cell.data() + cell.size(), v);
    if (r.ec != std::errc() || r.ptr != cell.data() + cell.size()) return std::nullopt;
    return v;
}

}  // namespace

CsvTable parse_csv(const std::string& text, const std::string& path) {
    CsvTable table;
    const size_t n = text.size();
    size_t i = text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
    int line = 1;
    bool header = true;
    std::deque<std::string> quoted;  // quoted cells of the current record (a deque: the views stay valid)
    std::vector<std::string_view> cells;
    auto at_line_end = [&](size_t k) { return k >= n || text[k] == '\n' || (text[k] == '\r' && (k + 1 >= n || text[k + 1] == '\n')); };
    while (i < n) {
        const int record_line = line;
        if (at_line_end(i)) {  // a blank line
            i += text[i] == '\r' ? 2 : 1;
            ++line;
            continue;
        }
        cells.clear();
        quoted.clear();
        while (true) {
            if (i < n && text[i] == '"') {
                std::string cell;
                for (++i;; ++i) {
                    if (i >= n) throw InputError("", "a quoted cell is not closed", path, record_line);
                    if (text[i] == '"') {
                        if (i + 1 < n && text[i + 1] == '"') {
                            cell += '"';
                            ++i;
                            continue;
                        }
                        ++i;
                        break;
                    }
                    if (text[i] == '\n') ++line;
                    cell += text[i];
                }
                if (i < n && text[i] != ',' && !at_line_end(i))
                    throw InputError("", "text after the closing quote of a cell", path, line);
                quoted.push_back(std::move(cell));
                cells.emplace_back(quoted.back());
            } else {
                const size_t start = i;
                while (i < n && text[i] != ',' && !at_line_end(i)) ++i;
                cells.emplace_back(text.data() + start, i - start);
            }
            if (i < n && text[i] == ',') {
                ++i;
                continue;
            }
            if (i < n && text[i] == '\r') ++i;
            if (i < n && text[i] == '\n') ++i;
            ++line;
            break;
        }
        if (header) {
            for (const auto& c : cells) table.columns.emplace_back(c);
            header = false;
            continue;
        }
        if (cells.size() != table.columns.size())
            throw InputError("", "row has " + std::to_string(cells.size()) + " values, the header " +
                                     std::to_string(table.columns.size()), path, record_line);
        std::vector<double> row(cells.size());
        const size_t r = table.rows.size();
        for (size_t c = 0; c < cells.size(); ++c) {
            if (const auto v = csv_number(cells[c])) {
                row[c] = *v;
            } else {
                row[c] = std::numeric_limits<double>::quiet_NaN();
                table.text.emplace(std::make_pair(r, c), std::string(cells[c]));
            }
        }
        table.rows.push_back(std::move(row));
        table.lines.push_back(record_line);
    }
    if (header) throw InputError("", "the CSV file is empty", path);
    return table;
}

}  // namespace scarasim
