#include <gyre/solver/incompressible_flow.h>

namespace gyre
{
  namespace
  {
    /// The gas alone: no particle equations; BDF2 along each cell's path,
    /// which a rotor needs (a flow steady in the fixed frame turns in a
    /// rotor cell, and backward Euler would leave an O(ω Δt) error in its
    /// steady state).
    TwoFluidParameters
    gas_alone(const FlowParameters &p)
    {
      TwoFluidParameters t;
      t.gas            = p;
      t.with_particles = false;
      t.bdf2           = true;
      return t;
    }
  } // namespace

  template <int dim>
  IncompressibleFlowProblem<dim>::IncompressibleFlowProblem(const MeshParameters &mp,
                                                            const FlowParameters &p,
                                                            const MPI_Comm        comm)
    : problem(mp, gas_alone(p), comm)
  {}

  template <int dim>
  FlowSummary
  IncompressibleFlowProblem<dim>::run(const ParameterHandler *echo)
  {
    problem.run(echo);
    return problem.flow_summary();
  }

  template class IncompressibleFlowProblem<2>;
  template class IncompressibleFlowProblem<3>;
} // namespace gyre
