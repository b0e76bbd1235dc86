// Comparison of CSV files (two files, or every CSV of two folders), for regression tests of outputs
// in CI: numbers within tolerances (per column if asked), text cells for equality.
#pragma once

#include <iosfwd>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace scarasim {

/// Numeric cells agree when |a - b| <= atol + rtol max(|a|, |b|).
struct Tolerance {
    double rtol = 1.0e-9;   ///< relative [1]
    double atol = 1.0e-12;  ///< absolute, in the column's unit
};

struct CompareOptions {
    Tolerance tolerance;                         ///< for every column without its own
    std::map<std::string, Tolerance> columns;   ///< `--tol COLUMN=RTOL[,ATOL]`
    Tolerance of(const std::string& column) const;
};

/// One column of a comparison: the largest difference, where it is, and whether the column passed.
struct ColumnComparison {
    std::string name;
    bool text = false;        ///< a cell of the column is text (or empty) in either file: such cells compare for equality
    long text_cells = 0;      ///< rows where a cell is text in either file
    long cells = 0;           ///< rows compared
    /// "number" (no text cell), "text" (every row has one), "mixed" (numbers and empty cells, say).
    const char* kind() const { return text_cells == 0 ? "number" : (text_cells == cells ? "text" : "mixed"); }
    Tolerance tolerance;
    long failing = 0;         ///< cells beyond the tolerance (or text that differs)
    bool passed() const { return failing == 0; }
    /// The largest |a - b| over the numeric cells [the column's unit]; infinity for an infinity against
    /// a number or a NaN against a number; 0 when all agree exactly. Text that differs counts as larger
    /// than any number: then `text_differs` and `difference` stays what the numbers gave.
    double difference = 0.0;
    bool text_differs = false;
    long row = 0;              ///< 1-based data row of the largest difference (the first text difference); 0 if none
    int line = 0;              ///< its line in the first file
    std::optional<double> t;   ///< column t of the first file at that row, if there is one
    std::string a, b;          ///< the two cells there (numbers as read, text quoted)
};

/// Two CSV files compared. When their columns or row counts differ, `problem` says how and `columns` is
/// empty.
struct FileComparison {
    std::string name;    ///< the file's path relative to the folders (folder mode), else "A against B"
    std::string path_a, path_b;
    std::string problem;
    size_t rows = 0;
    std::vector<ColumnComparison> columns;
    bool equal() const;
    /// One line: "N rows x M columns agree ..." or "K values differ ...; worst: column c, row r, ...".
    std::string message;
};

/// Compares two CSV files (read with read_csv: regular files only). Throws InputError for a file that
/// cannot be read, and for a column named in options.columns that neither file has (a typo).
FileComparison compare_csv_files(const std::string& path_a, const std::string& path_b, const CompareOptions& options);

/// Every CSV file (*.csv, searched recursively, symbolic links not followed into folders) of two
/// folders: the ones present in both compared, the others listed.
struct FolderComparison {
    std::string dir_a, dir_b;
    std::vector<FileComparison> files;    ///< in order of their relative paths
    std::vector<std::string> only_in_a, only_in_b;  ///< relative paths
    bool equal() const;
};

/// Throws InputError when either is not a folder, when neither holds a CSV file, and for a column named
/// in options.columns that no compared file has.
FolderComparison compare_csv_folders(const std::string& dir_a, const std::string& dir_b, const CompareOptions& options);

/// The reports: a table per file (column, kind, largest difference, row, t, tolerances, result) and a
/// last line "same: ..." (on `out`) or "different: ..." (on `err`); or one JSON object (README "compare").
void print_comparison(std::ostream& out, std::ostream& err, const FileComparison& c);
void print_comparison(std::ostream& out, std::ostream& err, const FolderComparison& c);
void write_comparison_json(std::ostream& out, const FileComparison& c);
void write_comparison_json(std::ostream& out, const FolderComparison& c);

/// Earlier interface: one pair of files, one tolerance. Kept for programs built on it.
struct CompareResult {
    bool equal = true;
    std::string message;  ///< what differs, or a summary of the agreement
    std::string worst_column;
    long worst_row = 0;         ///< 1-based data row
    double worst_difference = 0.0;  ///< |a - b|; inf for inf against a number; NaN for text cells
    std::string worst_a, worst_b;   ///< the two cells of the worst difference, as numbers or 'text'
};

/// Numeric cells agree when |a - b| <= atol + rtol max(|a|, |b|); an infinity agrees only with the same
/// infinity, NaN only with NaN. Cells that are not numbers (text, empty cells) agree only with the same
/// text. Columns must have the same names in the same order and the files the same number of rows.
/// Reads both files with read_csv (regular files only); tolerances must be finite and >= 0.
CompareResult compare_csv(const std::string& a, const std::string& b, double rtol, double atol);

}  // namespace scarasim
