// A direct linear solver for CVODE's Newton iteration on small dense systems.
#pragma once

#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>

namespace scarasim {

/// The Newton iteration solves (I - gamma J) x = b with the matrix CVODE assembles in a SUNDenseMatrix,
/// several times for each factorisation. For a fixed small size N, setup factors it by Eigen's
/// fixed-size LU with partial pivoting and keeps the inverse, so that each solve is one N x N product.
/// Returns nullptr for a size it has no fixed-size version of (all but 4: the arm's state) or when
/// SUNDIALS cannot allocate; CVODE frees it with SUNLinSolFree.
SUNLinearSolver small_dense_solver(int size, SUNContext context);

}  // namespace scarasim
