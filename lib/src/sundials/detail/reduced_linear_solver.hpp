// SPDX-License-Identifier: BSD-3-Clause
// The SUNLinearSolver behind --linsol reduced-klu and reduced-cg: a shell of SUNDIALS' type
// SUNLINEARSOLVER_ITERATIVE whose setup and solve call the preconditioner setup and solve that
// CVODE / ARKODE attach to it (CVodeSetPreconditioner / ARKStepSetPreconditioner). Those
// callbacks (SystemBridge::reduced_setup / reduced_solve) solve the Newton system with
// ordo::NewtonSystem, exactly (reduced-klu) or to the solver's tolerance (reduced-cg).
//
// Why this interface: it is the one through which SUNDIALS 6.4 hands a linear solver gamma, the
// state and its Jacobian-reuse decision (jok), with the matrix-based interface's setup schedule,
// and needs no SUNMatrix. The matrix-embedded type (SUNLINEARSOLVER_MATRIX_EMBEDDED) would have
// to evaluate and factor the Jacobian in every solve.
#pragma once

#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_nvector.h>

#include "sundials/detail/nvector_eigen.hpp"

namespace ordo::sundials_detail {

/// @brief A new shell linear solver. Its solve reports iterations_of_last_solve() from *iterations
/// (set by the preconditioner solve) and uses the scaling vector SUNDIALS gives it.
/// @param[in] iterations where the owner writes the inner iterations of each solve (CG), so
///            that CVodeGetNumLinIters counts them; must outlive the solver.
LinearSolverPtr make_shell_linear_solver(SUNContext ctx, const int* iterations);

/// The weight vector SUNDIALS last passed to SUNLinSolSetScalingVectors (nullptr before).
N_Vector shell_scaling_vector(SUNLinearSolver solver);

}  // namespace ordo::sundials_detail
