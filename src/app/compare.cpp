#include "scarasim/app/compare.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "scarasim/core/error.hpp"
#include "scarasim/io/output_files.hpp"

namespace scarasim {

namespace {

// How far two cells are apart, in units of what is allowed: 0 the same, > 1 different.
struct Cells {
    double ratio = 0.0;
    double difference = 0.0;  // |a - b| for numbers; NaN for text
};

Cells compare_cells(const CsvTable& a, const CsvTable& b, size_t row, size_t column, double rtol, double atol) {
    constexpr double inf = std::numeric_limits<double>::infinity();
    const std::string* ta = a.text_of(row, column);
    const std::string* tb = b.text_of(row, column);
    if (ta || tb) {  // text (an empty cell too) equals only the same text
        const bool same = ta && tb && *ta == *tb;
        return {same ? 0.0 : inf, same ? 0.0 : std::numeric_limits<double>::quiet_NaN()};
    }
    const double x = a.rows[row][column], y = b.rows[row][column];
    if (std::isnan(x) || std::isnan(y)) {
        const bool same = std::isnan(x) && std::isnan(y);
        return {same ? 0.0 : inf, same ? 0.0 : inf};
    }
    if (std::isinf(x) || std::isinf(y)) {  // an infinity equals only the same infinity
        const bool same = x == y;
        return {same ? 0.0 : inf, same ? 0.0 : inf};
    }
    const double diff = std::abs(x - y);  // inf when x - y overflows: different
    if (diff == 0.0) return {0.0, 0.0};
    if (!std::isfinite(diff)) return {inf, inf};
    const double allowed = atol + rtol * std::max(std::abs(x), std::abs(y));
    if (std::isinf(allowed)) return {0.0, diff};
    return {allowed > 0.0 ? diff / allowed : inf, diff};
}

std::string cell_text(const CsvTable& t, size_t row, size_t column) {
    if (const std::string* s = t.text_of(row, column)) return "'" + *s + "'";
    return format_number(t.rows[row][column]);
}

}  // namespace

CompareResult compare_csv(const std::string& path_a, const std::string& path_b, double rtol, double atol) {
    if (!(rtol >= 0.0) || !(atol >= 0.0) || !std::isfinite(rtol) || !std::isfinite(atol))
        throw InputError("--rtol/--atol", "tolerances must be finite numbers >= 0");
    const CsvTable a = read_csv(path_a), b = read_csv(path_b);
    CompareResult r;
    std::ostringstream msg;
    msg.precision(6);
    if (a.columns != b.columns) {
        r.equal = false;
        msg << "the columns differ: ";
        for (size_t i = 0; i < std::max(a.columns.size(), b.columns.size()); ++i) {
            const std::string ca = i < a.columns.size() ? a.columns[i] : "(none)";
            const std::string cb = i < b.columns.size() ? b.columns[i] : "(none)";
            if (ca != cb) {
                msg << "column " << i + 1 << " is '" << ca << "' in " << path_a << " and '" << cb << "' in " << path_b;
                break;
            }
        }
        r.message = msg.str();
        return r;
    }
    if (a.rows.size() != b.rows.size()) {
        r.equal = false;
        msg << path_a << " has " << a.rows.size() << " rows, " << path_b << " " << b.rows.size();
        r.message = msg.str();
        return r;
    }
    double worst_ratio = -1.0;
    long failing = 0;
    size_t worst_i = 0, worst_c = 0;
    for (size_t i = 0; i < a.rows.size(); ++i)
        for (size_t c = 0; c < a.columns.size(); ++c) {
            const Cells d = compare_cells(a, b, i, c, rtol, atol);
            if (d.ratio > 1.0) ++failing;
            if (d.ratio > worst_ratio) {
                worst_ratio = d.ratio;
                worst_i = i;
                worst_c = c;
                r.worst_column = a.columns[c];
                r.worst_row = static_cast<long>(i) + 1;
                r.worst_difference = d.difference;
            }
        }
    if (worst_ratio >= 0.0) {
        r.worst_a = cell_text(a, worst_i, worst_c);
        r.worst_b = cell_text(b, worst_i, worst_c);
    }
    r.equal = failing == 0;
    const bool text = std::isnan(r.worst_difference);
    if (r.equal) {
        msg << a.rows.size() << " rows x " << a.columns.size() << " columns agree (rtol " << rtol << ", atol " << atol << ")";
        if (worst_ratio > 0.0)
            msg << "; largest difference " << r.worst_difference << " in column " << r.worst_column << ", row " << r.worst_row;
    } else {
        msg << failing << " values differ beyond rtol " << rtol << ", atol " << atol << "; worst: column "
            << r.worst_column << ", row " << r.worst_row;
        if (text) msg << ", " << r.worst_a << " against " << r.worst_b;
        else msg << ", |difference| " << r.worst_difference << " (" << r.worst_a << " against " << r.worst_b << ")";
    }
    r.message = msg.str();
    return r;
}

}  // namespace scarasim
