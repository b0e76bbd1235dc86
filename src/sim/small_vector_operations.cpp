#include "small_vector_operations.hpp"

#include <cmath>

#include "sundials_compat.hpp"

namespace scarasim {

namespace {

inline double* data(N_Vector v) { return NV_DATA_S(v); }
inline sunindextype length(N_Vector v) { return NV_LENGTH_S(v); }

void linear_sum(double a, N_Vector x, double b, N_Vector y, N_Vector z) {
    const double *xd = data(x), *yd = data(y);
    double* zd = data(z);
    for (sunindextype i = 0, n = length(x); i < n; ++i) zd[i] = a * xd[i] + b * yd[i];
}
void constant(double c, N_Vector z) {
    double* zd = data(z);
    for (sunindextype i = 0, n = length(z); i < n; ++i) zd[i] = c;
}
void product(N_Vector x, N_Vector y, N_Vector z) {
    const double *xd = data(x), *yd = data(y);
    double* zd = data(z);
    for (sunindextype i = 0, n = length(x); i < n; ++i) zd[i] = xd[i] * yd[i];
}
void scale(double c, N_Vector x, N_Vector z) {
    const double* xd = data(x);
    double* zd = data(z);
    for (sunindextype i = 0, n = length(x); i < n; ++i) zd[i] = c * xd[i];
}
void absolute(N_Vector x, N_Vector z) {
    const double* xd = data(x);
    double* zd = data(z);
    for (sunindextype i = 0, n = length(x); i < n; ++i) zd[i] = std::abs(xd[i]);
}
void inverse(N_Vector x, N_Vector z) {
    const double* xd = data(x);
    double* zd = data(z);
    for (sunindextype i = 0, n = length(x); i < n; ++i) zd[i] = 1.0 / xd[i];
}
void add_constant(N_Vector x, double b, N_Vector z) {
    const double* xd = data(x);
    double* zd = data(z);
    for (sunindextype i = 0, n = length(x); i < n; ++i) zd[i] = xd[i] + b;
}
/// sqrt(sum (x_i w_i)^2 / n)
double wrms_norm(N_Vector x, N_Vector w) {
    const double *xd = data(x), *wd = data(w);
    double sum = 0.0;
    const sunindextype n = length(x);
    for (sunindextype i = 0; i < n; ++i) sum += (xd[i] * wd[i]) * (xd[i] * wd[i]);
    return std::sqrt(sum / static_cast<double>(n));
}
/// z = sum_j c_j x_j
int linear_combination(int count, double* c, N_Vector* x, N_Vector z) {
    double* zd = data(z);
    for (sunindextype i = 0, n = length(z); i < n; ++i) {
        double sum = 0.0;
        for (int j = 0; j < count; ++j) sum += c[j] * data(x[j])[i];
        zd[i] = sum;
    }
    return sundials_compat::success;
}
/// z_j = a_j x + y_j
int scale_add_multi(int count, double* a, N_Vector x, N_Vector* y, N_Vector* z) {
    const double* xd = data(x);
    for (int j = 0; j < count; ++j) {
        const double* yd = data(y[j]);
        double* zd = data(z[j]);
        for (sunindextype i = 0, n = length(x); i < n; ++i) zd[i] = a[j] * xd[i] + yd[i];
    }
    return sundials_compat::success;
}

}  // namespace

void use_small_vector_operations(N_Vector v) {
    N_Vector_Ops ops = v->ops;
    ops->nvlinearsum = &linear_sum;
    ops->nvconst = &constant;
    ops->nvprod = &product;
    ops->nvscale = &scale;
    ops->nvabs = &absolute;
    ops->nvinv = &inverse;
    ops->nvaddconst = &add_constant;
    ops->nvwrmsnorm = &wrms_norm;
    ops->nvlinearcombination = &linear_combination;
    ops->nvscaleaddmulti = &scale_add_multi;
}


}  // namespace scarasim
