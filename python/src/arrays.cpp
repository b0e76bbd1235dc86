#include "arrays.hpp"

#include <cmath>
#include <string>
#include <vector>

namespace scarasim::python {

namespace {

std::string shape_text(const py::array& a) {
    std::string s = "(";
    for (py::ssize_t d = 0; d < a.ndim(); ++d) s += (d ? ", " : "") + std::to_string(a.shape(d));
    return s + (a.ndim() == 1 ? ",)" : ")");
}

std::string number_text(double v) {
    if (std::isnan(v)) return "nan";
    return v > 0 ? "inf" : "-inf";
}

}  // namespace

PairArray pair_array(py::handle value, const char* name, const char* unit) {
    py::array raw;
    if (py::isinstance<py::array>(value)) {
        raw = py::reinterpret_borrow<py::array>(value);
    } else {
        if (value.is_none()) throw py::type_error(std::string(name) + " is None; expected an array of shape (2,) or (n, 2) " + unit);
        try {
            raw = py::module_::import("numpy").attr("asarray")(value);
        } catch (py::error_already_set& e) {
            throw py::value_error(std::string(name) + " is not an array of numbers: " + e.what());
        }
    }
    const char kind = raw.dtype().kind();
    if (kind != 'f' && kind != 'i' && kind != 'u')
        throw py::type_error(std::string(name) + " must hold real numbers (float64) " + unit + "; got dtype " +
                             py::str(raw.dtype()).cast<std::string>());
    if (!((raw.ndim() == 1 && raw.shape(0) == 2) || (raw.ndim() == 2 && raw.shape(1) == 2)))
        throw py::value_error(std::string(name) + " must have shape (2,) or (n, 2); got shape " + shape_text(raw));
    PairArray p;
    p.array = DoubleArray::ensure(raw);  // float64, C order: no copy when it is already
    if (!p.array) throw py::error_already_set();
    p.data = p.array.data();
    p.single = raw.ndim() == 1;
    p.rows = p.single ? 1 : raw.shape(0);
    const py::ssize_t count = 2 * p.rows;
    for (py::ssize_t k = 0; k < count; ++k)
        if (!std::isfinite(p.data[k])) {
            const std::string where = p.single ? "[" + std::to_string(k) + "]"
                                               : "[" + std::to_string(k / 2) + ", " + std::to_string(k % 2) + "]";
            throw py::value_error(std::string(name) + where + " is " + number_text(p.data[k]) +
                                  "; expected finite numbers " + unit);
        }
    return p;
}

std::pair<py::ssize_t, bool> common_rows(std::initializer_list<std::pair<const PairArray*, const char*>> arguments) {
    py::ssize_t rows = -1;
    const char* first = nullptr;
    for (const auto& [a, name] : arguments) {
        if (a->single) continue;
        if (rows < 0) {
            rows = a->rows;
            first = name;
        } else if (a->rows != rows) {
            throw py::value_error(std::string("the arguments must have the same number of rows (or one be of shape (2,)): ") +
                                  first + " has " + std::to_string(rows) + ", " + name + " has " + std::to_string(a->rows));
        }
    }
    if (rows < 0) return {1, true};
    return {rows, false};
}

DoubleArray new_pairs(py::ssize_t rows, bool single) {
    if (single) return DoubleArray({py::ssize_t{2}});
    return DoubleArray({rows, py::ssize_t{2}});
}

DoubleArray new_matrices(py::ssize_t rows, bool single) {
    if (single) return DoubleArray({py::ssize_t{2}, py::ssize_t{2}});
    return DoubleArray({rows, py::ssize_t{2}, py::ssize_t{2}});
}

DoubleArray new_scalars(py::ssize_t rows) { return DoubleArray({rows}); }

Vec2 one_pair(py::handle value, const char* name, const char* unit) {
    const PairArray p = pair_array(value, name, unit);
    if (!p.single) throw py::value_error(std::string(name) + " must have shape (2,); got " + std::to_string(p.rows) + " rows");
    return p.at(0);
}

py::array_t<double> array_of(std::vector<double>&& values) {
    auto* owned = new std::vector<double>(std::move(values));
    py::capsule owner(owned, [](void* p) { delete static_cast<std::vector<double>*>(p); });
    return py::array_t<double>({static_cast<py::ssize_t>(owned->size())}, {sizeof(double)}, owned->data(), owner);
}

}  // namespace scarasim::python
