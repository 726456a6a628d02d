/**
 * @file
 * A Trilinos Krylov solve of a system whose vectors are the FV space's
 * distributed vectors; non-convergence becomes a message that names the
 * system and the time. Returns the number of iterations. The target
 * residual is tolerance × max(|b|, reference_norm).
 */
#ifndef gyre_fv_linear_solve_h
#define gyre_fv_linear_solve_h

#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <gyre/fv/scalar_operators.h>

#include <string>

namespace gyre
{
  template <typename Solver, typename Preconditioner>
  unsigned int
  krylov_solve(const std::string                    &what,
        const double                          t,
        const TrilinosWrappers::SparseMatrix &matrix,
        const DistributedVector              &rhs,
        DistributedVector                    &solution,
        const Preconditioner                 &preconditioner,
        const double                          tolerance,
        const unsigned int                    max_iterations,
        const double                          reference_norm = 0)
  {
    const auto                   &part = *solution.get_partitioner();
    TrilinosWrappers::MPI::Vector x(part.locally_owned_range(), part.get_mpi_communicator()),
      b(part.locally_owned_range(), part.get_mpi_communicator());
    for (unsigned int i = 0; i < part.locally_owned_size(); ++i)
      {
        x[part.local_to_global(i)] = solution.local_element(i);
        b[part.local_to_global(i)] = rhs.local_element(i);
      }
    x.compress(VectorOperation::insert);
    b.compress(VectorOperation::insert);
    // The residual is reduced to `tolerance` times the larger of |b| and
    // `reference_norm`: a caller whose b may vanish (a divergence in a
    // steady state) passes the scale against which it is small (the gross
    // flux), which keeps the target above round-off.
    SolverControl control(max_iterations,
                          std::max(tolerance * std::max(b.l2_norm(), reference_norm), 1e-300));
    Solver        solver(control);
    try
      {
        solver.solve(matrix, x, b, preconditioner);
      }
    catch (const SolverControl::NoConvergence &e)
      {
        AssertThrow(false,
                    ExcMessage("the " + what + " solve did not converge at t = " +
                               std::to_string(t) + " s: residual " +
                               std::to_string(e.last_residual) + " after " +
                               std::to_string(e.last_step) + " iterations"));
      }
    catch (const dealii::ExceptionBase &e)
      {
        // A Krylov breakdown (AztecOO's "loss of precision", ...).
        AssertThrow(false,
                    ExcMessage("the " + what + " solve failed at t = " + std::to_string(t) +
                               " s after " + std::to_string(control.last_step()) +
                               " iterations: " + e.get_exc_name()));
      }
    for (unsigned int i = 0; i < part.locally_owned_size(); ++i)
      solution.local_element(i) = x[part.local_to_global(i)];
    solution.update_ghost_values();
    return control.last_step();
  }

} // namespace gyre

#endif
