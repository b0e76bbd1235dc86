#include "scarasim/cvode_integrator.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace scarasim {

namespace {

void check_flag(int flag, const char* call, const std::string& detail = {}) {
    if (flag < 0)
        throw std::runtime_error(std::string(call) + " failed with flag " + std::to_string(flag) +
                                 (detail.empty() ? "" : ": " + detail));
}

template <typename T>
T* check_pointer(T* pointer, const char* call) {
    if (pointer == nullptr) throw std::runtime_error(std::string(call) + " returned no object");
    return pointer;
}

// Owners of each SUNDIALS object, released in reverse order of creation.
struct ContextDeleter { void operator()(SUNContext c) const { SUNContext_Free(&c); } };
struct VectorDeleter { void operator()(_generic_N_Vector* v) const { N_VDestroy(v); } };
struct MatrixDeleter { void operator()(_generic_SUNMatrix* m) const { SUNMatDestroy(m); } };
struct SolverDeleter { void operator()(_generic_SUNLinearSolver* s) const { SUNLinSolFree(s); } };
struct CvodeDeleter { void operator()(void* mem) const { CVodeFree(&mem); } };


// CVODE spends most of its time for a 4-state system in vector operations of 4 elements (its Nordsieck
// prediction alone makes q(q+1)/2 linear sums per step). The serial N_Vector reaches each through
// N_VLinearSum -> N_VLinearSum_Serial -> one of seven special cases; these replace the hot entries of
// the vector's operation table (which SUNDIALS allows, and which clones inherit) with one plain loop
// each. The data layout stays that of the serial vector, so the dense matrix and solver still apply.
namespace small_vector {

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
    return 0;
}
/// z_j = a_j x + y_j
int scale_add_multi(int count, double* a, N_Vector x, N_Vector* y, N_Vector* z) {
    const double* xd = data(x);
    for (int j = 0; j < count; ++j) {
        const double* yd = data(y[j]);
        double* zd = data(z[j]);
        for (sunindextype i = 0, n = length(x); i < n; ++i) zd[i] = a[j] * xd[i] + yd[i];
    }
    return 0;
}

void install(N_Vector v) {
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

}  // namespace small_vector

// The Newton iteration solves (I - gamma J) x = b with the matrix CVODE assembles in a SUNDenseMatrix,
// several times for each factorisation. For a fixed small size N, setup factors it by Eigen's
// fixed-size LU with partial pivoting and keeps the inverse, so that each solve is one N x N product.
template <int N>
struct SmallDenseSolver {
    using Matrix = Eigen::Matrix<double, N, N>;
    using Vector = Eigen::Matrix<double, N, 1>;
    Matrix inverse;

    static SmallDenseSolver& of(SUNLinearSolver s) { return *static_cast<SmallDenseSolver*>(s->content); }
    static SUNLinearSolver_Type type(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
    static SUNLinearSolver_ID id(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
    static int setup(SUNLinearSolver s, SUNMatrix a) {
        const Eigen::PartialPivLU<Matrix> lu(Eigen::Map<const Matrix>(SM_DATA_D(a)));  // column-major, as SUNDIALS
        if (!(lu.matrixLU().diagonal().array() != 0.0).all()) return SUNLS_LUFACT_FAIL;  // > 0: CVODE retries, smaller h
        of(s).inverse = lu.inverse();
        return SUNLS_SUCCESS;
    }
    static int solve(SUNLinearSolver s, SUNMatrix, N_Vector x, N_Vector b, double) {
        Eigen::Map<Vector>(N_VGetArrayPointer(x)) = of(s).inverse * Eigen::Map<const Vector>(N_VGetArrayPointer(b));
        return SUNLS_SUCCESS;
    }
    static int free(SUNLinearSolver s) {
        delete &of(s);
        s->content = nullptr;
        SUNLinSolFreeEmpty(s);
        return SUNLS_SUCCESS;
    }

    static SUNLinearSolver create(SUNContext context) {
        SUNLinearSolver s = check_pointer(SUNLinSolNewEmpty(context), "SUNLinSolNewEmpty");
        s->content = new SmallDenseSolver;
        s->ops->gettype = &type;
        s->ops->getid = &id;
        s->ops->setup = &setup;
        s->ops->solve = &solve;
        s->ops->free = &free;
        return s;
    }
};

}  // namespace

struct CvodeIntegrator::Impl {
    OdeSystem& system;
    std::unique_ptr<_SUNContext, ContextDeleter> context;
    std::unique_ptr<_generic_N_Vector, VectorDeleter> y;
    std::unique_ptr<_generic_SUNMatrix, MatrixDeleter> matrix;
    std::unique_ptr<_generic_SUNLinearSolver, SolverDeleter> solver;
    std::unique_ptr<void, CvodeDeleter> cvode;
    std::string last_error;
    bool initialised = false;
    double rtol, atol;
    int method;
    long max_steps = 100000;

    explicit Impl(OdeSystem& s) : system(s) {}

    static int rhs(realtype t, N_Vector y, N_Vector ydot, void* user) {
        static_cast<Impl*>(user)->system.rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
        return 0;
    }
    static int roots(realtype t, N_Vector y, realtype* g, void* user) {
        static_cast<Impl*>(user)->system.roots(t, N_VGetArrayPointer(y), g);
        return 0;
    }
    static void on_error(int, const char* module, const char* function, char* message, void* user) {
        static_cast<Impl*>(user)->last_error = std::string(module) + "/" + function + ": " + message;
    }
};

CvodeIntegrator::CvodeIntegrator(OdeSystem& system, Method method, double rtol, double atol)
    : impl_(std::make_unique<Impl>(system)) {
    SUNContext context = nullptr;
    check_flag(SUNContext_Create(nullptr, &context), "SUNContext_Create");
    impl_->context.reset(context);
    impl_->rtol = rtol;
    impl_->atol = atol;
    impl_->method = method == Method::bdf ? CV_BDF : CV_ADAMS;
    const int n = system.size();
    impl_->y.reset(check_pointer(N_VNew_Serial(n, context), "N_VNew_Serial"));
    small_vector::install(impl_->y.get());
    impl_->matrix.reset(check_pointer(SUNDenseMatrix(n, n, context), "SUNDenseMatrix"));
    impl_->solver.reset(n == 4 ? SmallDenseSolver<4>::create(context)
                               : check_pointer(SUNLinSol_Dense(impl_->y.get(), impl_->matrix.get(), context),
                                               "SUNLinSol_Dense"));
}

CvodeIntegrator::~CvodeIntegrator() = default;

void CvodeIntegrator::set_max_steps(long steps) { impl_->max_steps = steps; }

void CvodeIntegrator::reset(double t0, const double* y0) {
    Impl& d = *impl_;
    std::copy(y0, y0 + d.system.size(), N_VGetArrayPointer(d.y.get()));
    d.cvode.reset(check_pointer(CVodeCreate(d.method, d.context.get()), "CVodeCreate"));
    void* mem = d.cvode.get();
    check_flag(CVodeSetErrHandlerFn(mem, &Impl::on_error, &d), "CVodeSetErrHandlerFn");
    check_flag(CVodeInit(mem, &Impl::rhs, t0, d.y.get()), "CVodeInit");
    check_flag(CVodeSetUserData(mem, &d), "CVodeSetUserData");
    check_flag(CVodeSStolerances(mem, d.rtol, d.atol), "CVodeSStolerances");
    check_flag(CVodeSetLinearSolver(mem, d.solver.get(), d.matrix.get()), "CVodeSetLinearSolver");
    check_flag(CVodeSetMaxNumSteps(mem, d.max_steps), "CVodeSetMaxNumSteps");
    if (d.system.root_count() > 0) check_flag(CVodeRootInit(mem, d.system.root_count(), &Impl::roots), "CVodeRootInit");
    d.initialised = true;
}

CvodeIntegrator::Outcome CvodeIntegrator::advance(double t_out, double& t, double* y, int* root_signs) {
    Impl& d = *impl_;
    if (!d.initialised) throw std::logic_error("CvodeIntegrator::advance before reset");
    realtype reached = 0.0;
    const int flag = CVode(d.cvode.get(), t_out, d.y.get(), &reached, CV_NORMAL);
    check_flag(flag, "CVode", d.last_error);
    t = reached;
    std::copy(N_VGetArrayPointer(d.y.get()), N_VGetArrayPointer(d.y.get()) + d.system.size(), y);
    if (flag == CV_ROOT_RETURN) {
        if (root_signs) check_flag(CVodeGetRootInfo(d.cvode.get(), root_signs), "CVodeGetRootInfo");
        return Outcome::root;
    }
    return Outcome::reached;
}

IntegratorStats CvodeIntegrator::stats() const {
    IntegratorStats s;
    void* mem = impl_->cvode.get();
    if (!mem) return s;
    long lin_rhs = 0;
    check_flag(CVodeGetNumSteps(mem, &s.steps), "CVodeGetNumSteps");
    check_flag(CVodeGetNumRhsEvals(mem, &s.rhs_evaluations), "CVodeGetNumRhsEvals");
    check_flag(CVodeGetNumLinRhsEvals(mem, &lin_rhs), "CVodeGetNumLinRhsEvals");
    check_flag(CVodeGetNumJacEvals(mem, &s.jacobian_evaluations), "CVodeGetNumJacEvals");
    check_flag(CVodeGetNumErrTestFails(mem, &s.error_test_failures), "CVodeGetNumErrTestFails");
    check_flag(CVodeGetNumNonlinSolvConvFails(mem, &s.nonlinear_failures), "CVodeGetNumNonlinSolvConvFails");
    s.rhs_evaluations += lin_rhs;
    return s;
}

}  // namespace scarasim
