// Numeric comparison of two CSV files, for regression tests of outputs.
#pragma once

#include <string>

namespace scarasim {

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
