/**
 * @file
 * Pressure-based incompressible flow on the composite mesh: the gas of the
 * two-fluid solver (TwoFluidProblem) alone, at volume fraction 1 — one code
 * for one phase and for two. Its fractional step (design §3): rotation of
 * the rotor and rebuild of the interface, implicit momentum prediction with
 * the forces of t_n, pressure equation from volumetric continuity of the
 * mesh-relative fluxes, flux and velocity correction.
 */
#ifndef gyre_solver_incompressible_flow_h
#define gyre_solver_incompressible_flow_h

#include <gyre/solver/flow_parameters.h>
#include <gyre/solver/two_fluid.h>

namespace gyre
{
  template <int dim>
  class IncompressibleFlowProblem
  {
  public:
    IncompressibleFlowProblem(const MeshParameters &mesh_parameters,
                              const FlowParameters &parameters,
                              const MPI_Comm        comm);

    FlowSummary
    run(const ParameterHandler *echo = nullptr);

  private:
    TwoFluidProblem<dim> problem;
  };
} // namespace gyre

#endif
