// Numeric comparison of two CSV files, for regression tests of outputs.
#pragma once

#include <string>

namespace scarasim {

struct CompareResult {
    bool equal = true;
    std::string message;  ///< what differs, or a summary of the agreement
    std::string worst_column;
    long worst_row = 0;         ///< 1-based data row
    double worst_difference = 0.0;
};

/// Cells agree when |a - b| <= atol + rtol max(|a|, |b|) (NaN agrees only with NaN). Columns must have
/// the same names in the same order and the files the same number of rows.
CompareResult compare_csv(const std::string& a, const std::string& b, double rtol, double atol);

}  // namespace scarasim
