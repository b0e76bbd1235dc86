#include "scarasim/app/compare.hpp"

#include <cmath>
#include <sstream>

#include "scarasim/io/output_files.hpp"

namespace scarasim {

CompareResult compare_csv(const std::string& path_a, const std::string& path_b, double rtol, double atol) {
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
    for (size_t i = 0; i < a.rows.size(); ++i)
        for (size_t c = 0; c < a.columns.size(); ++c) {
            const double x = a.rows[i][c], y = b.rows[i][c];
            double diff, ratio;
            if (std::isnan(x) || std::isnan(y)) {
                diff = std::isnan(x) && std::isnan(y) ? 0.0 : INFINITY;
                ratio = diff == 0.0 ? 0.0 : INFINITY;
            } else {
                diff = std::abs(x - y);
                const double allowed = atol + rtol * std::max(std::abs(x), std::abs(y));
                ratio = allowed > 0.0 ? diff / allowed : (diff == 0.0 ? 0.0 : INFINITY);
            }
            if (ratio > 1.0) ++failing;
            if (ratio > worst_ratio) {
                worst_ratio = ratio;
                r.worst_column = a.columns[c];
                r.worst_row = static_cast<long>(i) + 1;
                r.worst_difference = diff;
            }
        }
    r.equal = failing == 0;
    if (r.equal) {
        msg << a.rows.size() << " rows x " << a.columns.size() << " columns agree (rtol " << rtol << ", atol " << atol << ")";
        if (worst_ratio > 0.0)
            msg << "; largest difference " << r.worst_difference << " in column " << r.worst_column << ", row " << r.worst_row;
    } else {
        msg << failing << " values differ beyond rtol " << rtol << ", atol " << atol << "; worst: column "
            << r.worst_column << ", row " << r.worst_row << ", |difference| " << r.worst_difference;
    }
    r.message = msg.str();
    return r;
}

}  // namespace scarasim
