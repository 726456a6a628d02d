/**
 * @file
 * A Trilinos Krylov solve of a system whose vectors are the FV space's
 * distributed vectors; non-convergence becomes a message that names the
 * system and the time. Returns the number of iterations. The target
 * residual is tolerance × max(|b|, reference_norm). A solver other than
 * GMRES that breaks down or does not converge is retried once with GMRES;
 * a solve given `rebuild` (which makes its preconditioner anew on this
 * matrix) is retried once with a fresh preconditioner.
 */
#ifndef gyre_fv_linear_solve_h
#define gyre_fv_linear_solve_h

#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/trilinos_solver.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <gyre/fv/scalar_operators.h>

#include <algorithm>
#include <functional>
#include <cstdio>
#include <string>
#include <type_traits>

namespace gyre
{
  /// A number in %g form (std::to_string prints 1e-9 as 0.000000).
  inline std::string
  to_string_g(const double x)
  {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%g", x);
    return buffer;
  }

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
        const double                          reference_norm = 0,
        const std::function<void()>          &rebuild        = {})
  {
    const auto                   &part = *solution.get_partitioner();
    TrilinosWrappers::MPI::Vector x(part.locally_owned_range(), part.get_mpi_communicator()),
      b(part.locally_owned_range(), part.get_mpi_communicator());
    // The start is the caller's solution, which stays untouched until the
    // end (so a retry can start from it again).
    // The owned cells are one contiguous range (FiniteVolumeSpace numbers
    // them so), in the same order in both vectors: a block copy. Element
    // by element through the global index, the copies cost a twentieth of
    // a rotor/stator drum step.
    Assert(part.locally_owned_range().is_contiguous(), ExcInternalError());
    const unsigned int n_owned = part.locally_owned_size();
    auto load = [&](TrilinosWrappers::MPI::Vector &v, const DistributedVector &from) {
      std::copy(from.begin(), from.begin() + n_owned, v.begin());
    };
    load(x, solution);
    load(b, rhs);
    // The residual is reduced to `tolerance` times the larger of |b| and
    // `reference_norm`: a caller whose b may vanish (a divergence in a
    // steady state) passes the scale against which it is small (the gross
    // flux), which keeps the target above round-off.
    SolverControl control(max_iterations,
                          std::max(tolerance * std::max(b.l2_norm(), reference_norm), 1e-300));
    auto no_convergence = [&](const SolverControl::NoConvergence &e) {
      return ExcMessage("the " + what + " solve did not converge at t = " + std::to_string(t) +
                        " s: residual " + to_string_g(e.last_residual) + " after " +
                        std::to_string(e.last_step) + " iterations (target " +
                        to_string_g(control.tolerance()) + ")");
    };
    // One more try with GMRES from the same start, after the first solver's
    // failure `first`.
    auto retry_with_gmres = [&](const std::string &first) {
      load(x, solution);
      try
        {
          TrilinosWrappers::SolverGMRES gmres(control);
          gmres.solve(matrix, x, b, preconditioner);
        }
      catch (const SolverControl::NoConvergence &e)
        {
          AssertThrow(false, no_convergence(e));
        }
      catch (const dealii::ExceptionBase &e)
        {
          AssertThrow(false,
                      ExcMessage("the " + what + " solve failed at t = " + std::to_string(t) +
                                 " s: " + first + ", then with GMRES " + e.get_exc_name()));
        }
    };
    constexpr bool is_gmres = std::is_same<Solver, TrilinosWrappers::SolverGMRES>::value;
    try
      {
        Solver solver(control);
        solver.solve(matrix, x, b, preconditioner);
      }
    catch (const SolverControl::NoConvergence &e)
      {
        // A preconditioner kept from earlier systems (ReusedPreconditioner)
        // can be too far from this one (a bed whose frictional viscosity
        // grew by orders of magnitude since it was built): `rebuild` makes
        // it anew on this matrix, and the solve starts again from the same
        // start, with GMRES, which does not stagnate as BiCGStab can.
        // Without `rebuild`, a solver other than GMRES still gets GMRES.
        if (!rebuild && is_gmres)
          AssertThrow(false, no_convergence(e));
        if (rebuild)
          rebuild();
        retry_with_gmres("no convergence");
      }
    catch (const dealii::ExceptionBase &e)
      {
        // A Krylov breakdown (AztecOO's "numerical breakdown" or "loss of
        // precision"). BiCGStab can break down on a regular system when its
        // shadow residual happens to become orthogonal to the residual
        // (seen at the first q2p solve of a drum whose interface faces
        // match one to one); GMRES cannot, so it is tried once from the
        // same start before giving up.
        AssertThrow(!is_gmres,
                    ExcMessage("the " + what + " solve failed at t = " + std::to_string(t) +
                               " s: " + e.get_exc_name()));
        retry_with_gmres(e.get_exc_name());
      }
    std::copy(x.begin(), x.begin() + n_owned, solution.begin());
    solution.update_ghost_values();
    return control.last_step();
  }

  /**
   * A preconditioner kept over several solves of a changing system: built
   * from a copy of the matrix (the caller's matrix may be reused for other
   * systems or change its pattern), rebuilt after `max_age` solves, or
   * sooner when a solve needed more than 1.5 times (+2) the iterations of
   * the first solve after the last build. max_age = 1 builds it every time.
   */
  template <typename Preconditioner>
  class ReusedPreconditioner
  {
  public:
    explicit ReusedPreconditioner(const unsigned int max_age = 1)
      : max_age(std::max(max_age, 1u))
    {}

    void
    set_max_age(const unsigned int n)
    {
      max_age = std::max(n, 1u);
    }

    /// The preconditioner to use for `matrix` now (rebuilt if due).
    const Preconditioner &
    get(const TrilinosWrappers::SparseMatrix                  &matrix,
        const typename Preconditioner::AdditionalData         &data = {})
    {
      if (!ready || age >= max_age || slowed(last, fresh))
        {
          // Always on a copy that only this object changes: a
          // preconditioner built on the caller's matrix refers to it, and
          // the caller frees it when the pattern changes (a rotor that
          // starts to turn reinitializes the matrix); rebuilding ML then
          // read the freed matrix (a segfault in libtrilinos_ml, the mixer
          // at the step its blades started). The old preconditioner goes
          // first, before copy_from() may reallocate the copy it refers to.
          preconditioner.clear();
          copy.copy_from(matrix);
          preconditioner.initialize(copy, data);
          ready = true;
          age   = 0;
          ++n_builds;
        }
      return preconditioner;
    }

    /// Whether a solve of `last` iterations has clearly slowed against the
    /// `fresh` ones of the first solve after the build: the criterion by
    /// which get() rebuilds, for callers that keep their own count.
    static bool
    slowed(const unsigned int last, const unsigned int fresh)
    {
      return last > 1.5 * fresh + 2;
    }

    /// Rebuild at the next get() (at a checkpoint, so that a run restarted
    /// from it builds its preconditioners where the uninterrupted run does).
    void
    reset()
    {
      ready = false;
    }

    /// Build the preconditioner anew on `matrix` now (a solve that did
    /// not converge with the kept one); the object get() returned is the
    /// one rebuilt.
    void
    rebuild(const TrilinosWrappers::SparseMatrix          &matrix,
            const typename Preconditioner::AdditionalData &data = {})
    {
      ready = false;
      get(matrix, data);
    }

    /// The preconditioner of the last get(), for further solves that
    /// should not count as uses (the Newton iterations of one step).
    const Preconditioner &
    current() const
    {
      Assert(ready, ExcMessage("ReusedPreconditioner::current() before get()"));
      return preconditioner;
    }

    /// The iterations of the solve that used get()'s preconditioner.
    void
    record(const unsigned int iterations)
    {
      if (age == 0)
        fresh = iterations;
      last = iterations;
      ++age;
    }

    unsigned long
    builds() const
    {
      return n_builds;
    }

  private:
    unsigned int                   max_age;
    unsigned int                   age = 0, fresh = 0, last = 0;
    bool                           ready    = false;
    unsigned long                  n_builds = 0;
    TrilinosWrappers::SparseMatrix copy;
    Preconditioner                 preconditioner;
  };

} // namespace gyre

#endif
