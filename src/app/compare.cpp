#include "scarasim/app/compare.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <ostream>
#include <set>
#include <sstream>

#include "scarasim/core/error.hpp"
#include "scarasim/io/output_files.hpp"

namespace scarasim {

namespace fs = std::filesystem;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// How far two cells are apart, in units of what is allowed: 0 the same, > 1 different.
struct Cells {
    double ratio = 0.0;
    double difference = 0.0;  // |a - b| for numbers; NaN for text
};

Cells compare_cells(const CsvTable& a, const CsvTable& b, size_t row, size_t column, const Tolerance& tol) {
    const std::string* ta = a.text_of(row, column);
    const std::string* tb = b.text_of(row, column);
    if (ta || tb) {  // text (an empty cell too) equals only the same text
        const bool same = ta && tb && *ta == *tb;
        return {same ? 0.0 : kInf, same ? 0.0 : std::numeric_limits<double>::quiet_NaN()};
    }
    const double x = a.rows[row][column], y = b.rows[row][column];
    if (std::isnan(x) || std::isnan(y)) {
        const bool same = std::isnan(x) && std::isnan(y);
        return {same ? 0.0 : kInf, same ? 0.0 : kInf};
    }
    if (std::isinf(x) || std::isinf(y)) {  // an infinity equals only the same infinity
        const bool same = x == y;
        return {same ? 0.0 : kInf, same ? 0.0 : kInf};
    }
    const double diff = std::abs(x - y);  // inf when x - y overflows: different
    if (diff == 0.0) return {0.0, 0.0};
    if (!std::isfinite(diff)) return {kInf, kInf};
    const double allowed = tol.atol + tol.rtol * std::max(std::abs(x), std::abs(y));
    if (std::isinf(allowed)) return {0.0, diff};
    return {allowed > 0.0 ? diff / allowed : kInf, diff};
}

std::string cell_text(const CsvTable& t, size_t row, size_t column) {
    if (const std::string* s = t.text_of(row, column)) return "'" + *s + "'";
    return format_number(t.rows[row][column]);
}

void check_tolerance(const std::string& what, const Tolerance& t) {
    if (!(t.rtol >= 0.0) || !(t.atol >= 0.0) || !std::isfinite(t.rtol) || !std::isfinite(t.atol))
        throw InputError(what, "tolerances must be finite numbers >= 0");
}

void check_options(const CompareOptions& options) {
    check_tolerance("--rtol/--atol", options.tolerance);
    for (const auto& [column, t] : options.columns) check_tolerance("--tol " + column, t);
}

// The columns of options.columns that none of `known` is: a typo, refused with the columns there are.
void refuse_unknown_columns(const CompareOptions& options, const std::set<std::string>& known) {
    for (const auto& [column, t] : options.columns) {
        if (known.count(column)) continue;
        std::string list;
        for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
        throw InputError("--tol", "no column '" + column + "' in the files compared; their columns: " + list);
    }
}

FileComparison compare_tables(const CsvTable& a, const CsvTable& b, const std::string& path_a, const std::string& path_b,
                              const CompareOptions& options) {
    FileComparison r;
    r.path_a = path_a;
    r.path_b = path_b;
    r.name = path_a + " against " + path_b;
    std::ostringstream msg;
    msg.precision(6);
    if (a.columns != b.columns) {
        msg << "the columns differ: ";
        for (size_t i = 0; i < std::max(a.columns.size(), b.columns.size()); ++i) {
            const std::string ca = i < a.columns.size() ? a.columns[i] : "(none)";
            const std::string cb = i < b.columns.size() ? b.columns[i] : "(none)";
            if (ca != cb) {
                msg << "column " << i + 1 << " is '" << ca << "' in " << path_a << " and '" << cb << "' in " << path_b;
                break;
            }
        }
        r.problem = r.message = msg.str();
        return r;
    }
    if (a.rows.size() != b.rows.size()) {
        msg << path_a << " has " << a.rows.size() << " rows, " << path_b << " " << b.rows.size();
        r.problem = r.message = msg.str();
        return r;
    }
    r.rows = a.rows.size();
    const auto t_column = std::find(a.columns.begin(), a.columns.end(), "t");
    const size_t t_index = static_cast<size_t>(t_column - a.columns.begin());
    double worst_ratio = -1.0;
    long failing = 0;
    size_t worst_i = 0, worst_c = 0;
    double worst_difference = 0.0;
    for (size_t c = 0; c < a.columns.size(); ++c) {
        ColumnComparison col;
        col.name = a.columns[c];
        col.tolerance = options.of(col.name);
        bool located = false;
        for (size_t i = 0; i < a.rows.size(); ++i) {
            if (a.text_of(i, c) || b.text_of(i, c)) ++col.text_cells;
            const Cells d = compare_cells(a, b, i, c, col.tolerance);
            if (d.ratio > 1.0) ++col.failing;
            const bool text_difference = std::isnan(d.difference);
            bool larger = false;
            if (text_difference) larger = !col.text_differs;  // the first text difference
            else if (!col.text_differs) larger = !located ? d.difference > 0.0 : d.difference > col.difference;
            if (text_difference && !col.text_differs) col.text_differs = true;
            if (!text_difference) col.difference = std::max(col.difference, d.difference);
            if (larger) {
                located = true;
                col.row = static_cast<long>(i) + 1;
                col.line = i < a.lines.size() ? a.lines[i] : 0;
                col.a = cell_text(a, i, c);
                col.b = cell_text(b, i, c);
                if (t_column != a.columns.end() && !a.text_of(i, t_index)) col.t = a.rows[i][t_index];
                else col.t.reset();
            }
            if (d.ratio > worst_ratio) {
                worst_ratio = d.ratio;
                worst_i = i;
                worst_c = c;
                worst_difference = d.difference;
            }
        }
        col.text = col.text_cells > 0;
        col.cells = static_cast<long>(a.rows.size());
        failing += col.failing;
        r.columns.push_back(col);
    }
    const std::string worst_column = a.columns.empty() ? "" : a.columns[worst_c];
    const long worst_row = static_cast<long>(worst_i) + 1;
    std::string wa, wb;
    if (worst_ratio >= 0.0) {
        wa = cell_text(a, worst_i, worst_c);
        wb = cell_text(b, worst_i, worst_c);
    }
    const bool text = std::isnan(worst_difference);
    const bool own_tolerances = !options.columns.empty();
    auto tolerances = [&](std::ostream& o) {
        o << "rtol " << options.tolerance.rtol << ", atol " << options.tolerance.atol;
        if (own_tolerances) o << " (and --tol)";
    };
    if (failing == 0) {
        msg << a.rows.size() << " rows x " << a.columns.size() << " columns agree (";
        tolerances(msg);
        msg << ")";
        if (worst_ratio > 0.0)
            msg << "; largest difference " << worst_difference << " in column " << worst_column << ", row " << worst_row;
    } else {
        msg << failing << " values differ beyond ";
        tolerances(msg);
        msg << "; worst: column " << worst_column << ", row " << worst_row;
        if (text) msg << ", " << wa << " against " << wb;
        else msg << ", |difference| " << worst_difference << " (" << wa << " against " << wb << ")";
    }
    r.message = msg.str();
    return r;
}

std::set<std::string> column_names(const CsvTable& t) { return {t.columns.begin(), t.columns.end()}; }

std::vector<std::string> csv_files_under(const std::string& dir) {
    std::vector<std::string> files;
    std::error_code ec;
    fs::recursive_directory_iterator it(dir, fs::directory_options::none, ec), end;
    if (ec) throw InputError(dir, "cannot read the folder: " + ec.message());
    for (; it != end; it.increment(ec)) {
        if (ec) throw InputError(dir, "cannot read the folder: " + ec.message());
        const fs::path& p = it->path();
        if (p.extension() != ".csv") continue;
        std::error_code type_ec;
        if (it->is_directory(type_ec)) continue;
        files.push_back(fs::relative(p, dir).generic_string());
    }
    std::sort(files.begin(), files.end());
    return files;
}

void write_file_json(JsonWriter& j, const FileComparison& c, bool folder_mode) {
    j.begin_object();
    if (folder_mode) j.value("file", c.name);
    j.value("a", c.path_a).value("b", c.path_b).value("equal", c.equal());
    if (!c.problem.empty()) j.value("problem", c.problem);
    else j.null("problem");
    j.value("rows", static_cast<long>(c.rows)).value("message", c.message).begin_array("columns");
    for (const ColumnComparison& col : c.columns) {
        j.begin_object()
            .value("column", col.name)
            .value("kind", col.kind())
            .value("rtol", col.tolerance.rtol)
            .value("atol", col.tolerance.atol)
            .value("max_difference", col.difference)
            .value("text_differs", col.text_differs);
        if (col.row > 0) j.value("row", col.row).value("line", col.line);
        else j.null("row").null("line");
        if (col.t) j.value("t", *col.t);
        else j.null("t");
        if (col.row > 0) j.value("a_value", col.a).value("b_value", col.b);
        else j.null("a_value").null("b_value");
        j.value("failing", col.failing).value("passed", col.passed()).end_object();
    }
    j.end_array().end_object();
}

void print_table(std::ostream& out, const FileComparison& c) {
    if (!c.problem.empty()) return;
    char line[512];
    std::snprintf(line, sizeof line, "  %-12s %-6s %-14s %7s %-12s %-9s %-9s %s\n", "column", "kind", "largest |a-b|", "row",
                  "t", "rtol", "atol", "result");
    out << line;
    for (const ColumnComparison& col : c.columns) {
        std::string diff = col.text_differs ? col.a + " vs " + col.b : format_significant(col.difference, 4);
        if (diff.size() > 40) diff = diff.substr(0, 37) + "...";
        const std::string row = col.row > 0 ? std::to_string(col.row) : "-";
        const std::string t = col.t && col.row > 0 ? format_significant(*col.t, 6) : "-";
        const std::string result = col.passed() ? "ok" : "FAIL (" + std::to_string(col.failing) + " cells)";
        std::snprintf(line, sizeof line, "  %-12s %-6s %-14s %7s %-12s %-9s %-9s %s\n", col.name.c_str(),
                      col.kind(), diff.c_str(), row.c_str(), t.c_str(),
                      format_significant(col.tolerance.rtol, 3).c_str(), format_significant(col.tolerance.atol, 3).c_str(),
                      result.c_str());
        out << line;
    }
}

}  // namespace

Tolerance CompareOptions::of(const std::string& column) const {
    const auto it = columns.find(column);
    return it == columns.end() ? tolerance : it->second;
}

bool FileComparison::equal() const {
    if (!problem.empty()) return false;
    for (const ColumnComparison& c : columns)
        if (!c.passed()) return false;
    return true;
}

bool FolderComparison::equal() const {
    if (!only_in_a.empty() || !only_in_b.empty()) return false;
    for (const FileComparison& f : files)
        if (!f.equal()) return false;
    return true;
}

FileComparison compare_csv_files(const std::string& path_a, const std::string& path_b, const CompareOptions& options) {
    check_options(options);
    const CsvTable a = read_csv(path_a), b = read_csv(path_b);
    std::set<std::string> known = column_names(a);
    known.merge(column_names(b));
    refuse_unknown_columns(options, known);
    return compare_tables(a, b, path_a, path_b, options);
}

FolderComparison compare_csv_folders(const std::string& dir_a, const std::string& dir_b, const CompareOptions& options) {
    check_options(options);
    for (const std::string& d : {dir_a, dir_b}) {
        std::error_code ec;
        if (!fs::is_directory(d, ec)) throw InputError(d, "is not a folder (compare DIR_A DIR_B takes two folders)");
    }
    FolderComparison r;
    r.dir_a = dir_a;
    r.dir_b = dir_b;
    const std::vector<std::string> a = csv_files_under(dir_a), b = csv_files_under(dir_b);
    if (a.empty() && b.empty()) throw InputError(dir_a, "neither '" + dir_a + "' nor '" + dir_b + "' holds a CSV file");
    std::set_difference(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(r.only_in_a));
    std::set_difference(b.begin(), b.end(), a.begin(), a.end(), std::back_inserter(r.only_in_b));
    std::vector<std::string> both;
    std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(both));
    std::set<std::string> known;
    for (const std::string& name : both) {
        const std::string pa = (fs::path(dir_a) / name).string(), pb = (fs::path(dir_b) / name).string();
        const CsvTable ta = read_csv(pa), tb = read_csv(pb);
        known.merge(column_names(ta));
        known.merge(column_names(tb));
        FileComparison f = compare_tables(ta, tb, pa, pb, options);
        f.name = name;
        r.files.push_back(std::move(f));
    }
    if (!both.empty()) refuse_unknown_columns(options, known);
    return r;
}

void print_comparison(std::ostream& out, std::ostream& err, const FileComparison& c) {
    print_table(out, c);
    (c.equal() ? out : err) << (c.equal() ? "same: " : "different: ") << c.message << "\n";
}

void print_comparison(std::ostream& out, std::ostream& err, const FolderComparison& c) {
    for (const FileComparison& f : c.files) {
        out << f.name << ": " << (f.equal() ? "same" : "different") << "\n";
        print_table(out, f);
        out << "  " << f.message << "\n";
    }
    for (const std::string& f : c.only_in_a) out << f << ": only in " << c.dir_a << "\n";
    for (const std::string& f : c.only_in_b) out << f << ": only in " << c.dir_b << "\n";
    long differ = 0;
    for (const FileComparison& f : c.files) differ += f.equal() ? 0 : 1;
    (c.equal() ? out : err) << (c.equal() ? "same: " : "different: ") << c.files.size() << " CSV files compared, " << differ << " differ, "
        << c.only_in_a.size() << " only in " << c.dir_a << ", " << c.only_in_b.size() << " only in " << c.dir_b << "\n";
}

void write_comparison_json(std::ostream& out, const FileComparison& c) {
    JsonWriter j(out);
    j.begin_object().value("equal", c.equal()).begin_array("files");
    write_file_json(j, c, false);
    j.end_array().begin_array("only_in_a").end_array().begin_array("only_in_b").end_array().end_object();
}

void write_comparison_json(std::ostream& out, const FolderComparison& c) {
    JsonWriter j(out);
    j.begin_object().value("equal", c.equal()).value("a", c.dir_a).value("b", c.dir_b).begin_array("files");
    for (const FileComparison& f : c.files) write_file_json(j, f, true);
    j.end_array().begin_array("only_in_a");
    for (const std::string& f : c.only_in_a) j.value("", f);
    j.end_array().begin_array("only_in_b");
    for (const std::string& f : c.only_in_b) j.value("", f);
    j.end_array().end_object();
}

CompareResult compare_csv(const std::string& path_a, const std::string& path_b, double rtol, double atol) {
    CompareOptions options;
    options.tolerance = {rtol, atol};
    const FileComparison f = compare_csv_files(path_a, path_b, options);
    CompareResult r;
    r.equal = f.equal();
    r.message = f.message;
    double worst = -1.0;
    for (const ColumnComparison& c : f.columns) {
        const double d = c.text_differs ? kInf : c.difference;
        if (c.row > 0 && d > worst) {
            worst = d;
            r.worst_column = c.name;
            r.worst_row = c.row;
            r.worst_difference = c.text_differs ? std::numeric_limits<double>::quiet_NaN() : c.difference;
            r.worst_a = c.a;
            r.worst_b = c.b;
        }
    }
    return r;
}

}  // namespace scarasim
