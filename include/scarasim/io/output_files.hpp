// Writing result files safely. A file is written under a hidden temporary name in the folder it
// goes to and renamed when complete, so that a reader (or a killed run) never sees half a file; a
// device, FIFO or standard output is written through instead, never replaced. Write errors are
// detected at every write and at close, with errno ("disk full" for ENOSPC).
// CSV numbers in shortest round-trip form, so that identical runs give identical bytes.
#pragma once

#include <fstream>
#include <initializer_list>
#include <memory>
#include <map>
#include <optional>
#include <ostream>
#include <streambuf>
#include <string>
#include <utility>
#include <vector>

namespace scarasim {

/// Where an output path really leads, decided before anything is written:
/// - "-": standard output, written through;
/// - a regular file, or a name that does not exist yet: replaced (temporary + rename); a symbolic link
///   is followed: the file it points to is replaced and the link kept;
/// - a character device or FIFO (/dev/null, a named pipe): opened and written through, never replaced.
/// A folder, block device or socket is refused (InputError); so is a path whose folder does not exist.
struct OutputTarget {
    enum class Kind { replace, through, standard_output };
    Kind kind = Kind::replace;
    std::string path;      ///< as given, for messages
    std::string resolved;  ///< the file that is written, symbolic links followed ("-" for standard output)

    static OutputTarget of(const std::string& path);
};

/// A hidden temporary name in `folder` for the output `name`, unique to this process and call:
/// "<folder>/.<name>.<pid>.<n>.tmp". OutputFolder::clear recognises these of earlier processes.
std::string temporary_name(const std::string& folder, const std::string& name);

/// The process id in a temporary name that temporary_name made for `name` (`file_name` without folder).
std::optional<long> temporary_owner(const std::string& file_name, const std::string& name);

/// What an errno means for an output, for messages: "disk full (no space left on device)" for ENOSPC.
std::string describe_write_error(int errnum);

/// An output file (see OutputTarget) written through stream() or write() and completed by commit();
/// a temporary that was never committed is removed. Errors are OutputError ("cannot write 'x': disk
/// full ...") or InputError (a target that cannot be a file).
class AtomicFile {
public:
    explicit AtomicFile(std::string path);
    ~AtomicFile();
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    std::ostream& stream() { return out_; }
    void write(const char* data, size_t size);  ///< throws OutputError at the first failed write
    void commit();  ///< flushes, closes and renames (or closes the device); throws OutputError
    const std::string& path() const { return target_.path; }
    bool failed() const { return error_ != 0; }

    /// Moves a finished file that someone else wrote (gnuplot's PNG) to `path` by the rules of
    /// OutputTarget: renamed when `path` is a regular file in the same folder, copied otherwise.
    static void publish(const std::string& finished, const std::string& path);

private:
    class Buffer : public std::streambuf {
    public:
        explicit Buffer(AtomicFile& file);
        bool drain();
    protected:
        int_type overflow(int_type c) override;
        std::streamsize xsputn(const char* s, std::streamsize n) override;
        int sync() override;
    private:
        AtomicFile& file_;
        std::unique_ptr<char[]> space_;  ///< not zero-filled: a page is touched only when written
    };
    bool write_all(const char* data, size_t size);
    [[noreturn]] void fail(int errnum) const;

    OutputTarget target_;
    std::string temporary_;  ///< "" when written through
    int fd_ = -1;
    int error_ = 0;  ///< errno of the first failed write
    bool committed_ = false;
    Buffer buffer_;
    std::ostream out_;
};

/// CSV with a header line and rows of doubles; a NaN is written as an empty cell (not computed).
/// A long file (more than kPipelinedRows expected) is formatted and written by a second thread while the
/// rows are produced (the numbers' shortest form is most of a row's cost): rows go to it in chunks
/// through a queue of at most a few, so memory stays bounded; the bytes are the same either way.
class CsvWriter {
public:
    static constexpr size_t kPipelinedRows = 20000;

    /// `expected_rows`: about how many rows will come (0: unknown, written in this thread).
    CsvWriter(const std::string& path, const std::vector<std::string>& columns, size_t expected_rows = 0);
    ~CsvWriter();
    CsvWriter(const CsvWriter&) = delete;
    CsvWriter& operator=(const CsvWriter&) = delete;
    void row(const double* values, size_t count);
    void row(const std::vector<double>& values) { row(values.data(), values.size()); }
    void row(std::initializer_list<double> values) { row(values.begin(), values.size()); }
    /// Writes what is left and renames the file into place; throws OutputError on a write error (a
    /// write error of the second thread shows here, or at the next row()).
    void commit();

private:
    struct Pipeline;
    void flush();
    AtomicFile file_;
    size_t columns_;
    void append(const char* text, size_t size);
    size_t block_;  ///< [bytes] handed to the file at once: 16 KB for a short file, else 64 KB
    /// Rows not yet handed to the file: room for a block and one more row, not zero-filled, so that
    /// only the pages written to are touched (a new page costs ~10 us here).
    std::unique_ptr<char[]> pending_;
    size_t pending_size_ = 0, pending_capacity_ = 0;
    std::unique_ptr<Pipeline> pipeline_;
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
