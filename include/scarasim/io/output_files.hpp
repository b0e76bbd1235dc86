// Writing result files safely: to a temporary name in the same folder, renamed when complete.
// CSV numbers in shortest round-trip form, so that identical runs give identical bytes.
#pragma once

#include <fstream>
#include <initializer_list>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace scarasim {

/// A file written under "<path>.tmp" and renamed to <path> by commit(); removed if never committed.
class AtomicFile {
public:
    explicit AtomicFile(std::string path);
    ~AtomicFile();
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    std::ostream& stream() { return out_; }
    void commit();  ///< flushes, checks for write errors and renames; throws std::runtime_error
    const std::string& path() const { return path_; }

private:
    std::string path_, temporary_;
    std::ofstream out_;
    bool committed_ = false;
};

/// CSV with a header line and rows of doubles; a NaN is written as an empty cell (not computed).
class CsvWriter {
public:
    CsvWriter(const std::string& path, const std::vector<std::string>& columns);
    void row(const std::vector<double>& values);
    void row(std::initializer_list<double> values);
    void commit();

private:
    void flush();
    AtomicFile file_;
    size_t columns_;
    std::string pending_;  ///< rows not yet handed to the stream, in blocks of ~64 KB
};

/// Minimal JSON writer: objects, arrays, strings (escaped), numbers (shortest form; non-finite as null).
class JsonWriter {
public:
    explicit JsonWriter(std::ostream& out) : out_(out) {}
    JsonWriter& begin_object(const std::string& key = {});
    JsonWriter& end_object();
    JsonWriter& begin_array(const std::string& key = {});
    JsonWriter& end_array();
    JsonWriter& value(const std::string& key, double v);
    JsonWriter& value(const std::string& key, long v);
    JsonWriter& value(const std::string& key, int v) { return value(key, static_cast<long>(v)); }
    JsonWriter& value(const std::string& key, bool v);
    JsonWriter& value(const std::string& key, const std::string& v);
    JsonWriter& value(const std::string& key, const char* v) { return value(key, std::string(v)); }
    JsonWriter& null(const std::string& key);
    JsonWriter& numbers(const std::string& key, const std::vector<double>& v);

private:
    void prefix(const std::string& key);
    void open(const std::string& key, char bracket);
    void close(char bracket);
    static std::string quoted(const std::string& s);
    std::ostream& out_;
    std::vector<bool> first_{true};
    int depth_ = 0;
};

/// A CSV file read back: the header, and each row's cells as numbers, except the cells that are not
/// numbers (text such as batch.csv's status, and empty cells), which are kept as text.
struct CsvTable {
    std::vector<std::string> columns;
    std::vector<std::vector<double>> rows;  ///< each cell's number (from_chars: decimal, inf, nan); NaN for text
    std::vector<int> lines;                 ///< the file's line of each row
    std::map<std::pair<size_t, size_t>, std::string> text;  ///< the cells that are not numbers, by (row, column)

    /// The text of cell (row, column) if it is not a number (an empty cell is the text ""), else nullptr.
    const std::string* text_of(size_t row, size_t column) const;
};

/// Reads a CSV file with a header line (RFC 4180: quoted cells with "" for a quote, LF or CRLF, an
/// optional UTF-8 byte order mark) through read_input_file (regular files only, at most
/// kMaxCsvFileBytes); throws InputError naming file and line on bad content.
CsvTable read_csv(const std::string& path);
/// The same from text already in memory; `path` names it in messages.
CsvTable parse_csv(const std::string& text, const std::string& path);

}  // namespace scarasim
