// Faster vector operations for CVODE's small serial N_Vectors.
#pragma once

#include <nvector/nvector_serial.h>

namespace scarasim {

/// Replaces the hot entries of a serial vector's operation table (which SUNDIALS allows, and which
/// clones inherit) with one plain loop each. For a 4-state system CVODE spends most of its time in
/// vector operations of 4 elements (its Nordsieck prediction alone makes q(q+1)/2 linear sums a step),
/// which the serial N_Vector reaches through N_VLinearSum -> N_VLinearSum_Serial -> one of seven special
/// cases. The data layout stays that of the serial vector, so dense matrices and solvers still apply;
/// results differ from the serial operations' by rounding only.
void use_small_vector_operations(N_Vector v);

}  // namespace scarasim
