// NumPy arguments and results of the vectorised functions: one pose is shape (2,), n poses (n, 2).
// Arguments are checked here once (real dtype, shape, finite values), so that the loops over rows
// call the library's one-pose functions on plain doubles, without the GIL for long arrays.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <initializer_list>
#include <utility>

#include "scarasim/core/types.hpp"

namespace scarasim::python {

namespace py = pybind11;

using DoubleArray = py::array_t<double, py::array::c_style>;

/// A checked (2,) or (n, 2) argument as contiguous float64.
struct PairArray {
    DoubleArray array;
    const double* data = nullptr;
    py::ssize_t rows = 1;  ///< n, or 1 for a (2,) argument
    bool single = true;    ///< given as (2,)
    /// Row i as a Vec2; a (2,) argument is the same row for every i (broadcast).
    Vec2 at(py::ssize_t i) const {
        const double* p = single ? data : data + 2 * i;
        return Vec2(p[0], p[1]);
    }
};

/// `value` as a (2,) or (n, 2) array of finite real numbers: TypeError for a dtype that is not real
/// (complex, bool, strings, objects), ValueError naming the argument for another shape and for NaN or
/// infinity ("q[3, 1] is nan; expected finite numbers [rad]").
PairArray pair_array(py::handle value, const char* name, const char* unit);

/// The rows of arguments used together: each is (2,) or (n, 2) with the same n; ValueError otherwise.
/// Returns n and whether every argument was (2,) (the result is then one pose too).
std::pair<py::ssize_t, bool> common_rows(std::initializer_list<std::pair<const PairArray*, const char*>> arguments);

/// Results: (2,) or (n, 2); (2, 2) or (n, 2, 2); () as a Python float, or (n,).
DoubleArray new_pairs(py::ssize_t rows, bool single);
DoubleArray new_matrices(py::ssize_t rows, bool single);
DoubleArray new_scalars(py::ssize_t rows);

/// At least this many rows: the loop runs without the GIL, so other Python threads go on meanwhile.
constexpr py::ssize_t kRowsWithoutGil = 2048;

/// Runs body(i) for i in [0, rows), without the GIL for long arrays. The body must not touch Python.
template <typename Body>
void for_rows(py::ssize_t rows, Body&& body) {
    if (rows >= kRowsWithoutGil) {
        py::gil_scoped_release release;
        for (py::ssize_t i = 0; i < rows; ++i) body(i);
    } else {
        for (py::ssize_t i = 0; i < rows; ++i) body(i);
    }
}

/// Called for each row of a long computation run without the GIL: every 4096 rows it takes the GIL
/// and lets Python handle its signals, so that Ctrl-C (KeyboardInterrupt) stops a long plan or
/// simulation; the exception then ends the computation (the row sinks may throw) and reaches Python.
class InterruptCheck {
public:
    void operator()() {
        if (++rows_ % 4096 != 0) return;
        py::gil_scoped_acquire acquire;
        if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    }

private:
    unsigned long rows_ = 0;
};

/// An optional (2,) argument of finite numbers as a Vec2 (ValueError/TypeError as pair_array).
Vec2 one_pair(py::handle value, const char* name, const char* unit);

/// A std::vector's numbers as a 1-D array, without a copy (the array owns the vector).
py::array_t<double> array_of(std::vector<double>&& values);

}  // namespace scarasim::python
