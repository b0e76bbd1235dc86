#include "small_dense_solver.hpp"

#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/LU>

#include "sundials_compat.hpp"

namespace scarasim {

namespace {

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
        return sundials_compat::success;
    }
    static int solve(SUNLinearSolver s, SUNMatrix, N_Vector x, N_Vector b, sundials_compat::real) {
        Eigen::Map<Vector>(N_VGetArrayPointer(x)) = of(s).inverse * Eigen::Map<const Vector>(N_VGetArrayPointer(b));
        return sundials_compat::success;
    }
    static int free(SUNLinearSolver s) {
        delete &of(s);
        s->content = nullptr;
        SUNLinSolFreeEmpty(s);
        return sundials_compat::success;
    }

    static SUNLinearSolver create(SUNContext context) {
        SUNLinearSolver s = SUNLinSolNewEmpty(context);
        if (!s) return nullptr;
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

SUNLinearSolver small_dense_solver(int size, SUNContext context) {
    return size == 4 ? SmallDenseSolver<4>::create(context) : nullptr;
}

}  // namespace scarasim
